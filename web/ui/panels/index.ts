// The control panels, assembled. Each panel is named as in the link's `ui` parameter and lives in
// a file of its own; every control in it reads the state and writes the store, nothing else. The
// few elements that other parts of the page fill (the model's label, the filmstrip, the readouts,
// the video buttons) are made by those parts and only placed here; the parts panel lists the
// model's parts, which the page's list of them (page/parts.ts) gives it.

import type { Translate } from '../../i18n';
import type { Store } from '../../state';
import { h } from '../dom';
import { contractionPanel } from './contraction';
import { framesPanel } from './frames';
import { lightsPanel } from './lights';
import { lookPanel } from './look';
import { modelPanel, type ModelHooks } from './model';
import { partsPanel, type PartsList } from './parts';
import { playbackPanel, type PlaybackHooks } from './playback';
import { readoutsPanel } from './readouts';
import { sharePanel, type ShareHooks } from './share';
import { viewPanel, type ViewHooks } from './view';

/** What the panels' buttons and file inputs ask the page to do. */
export type PanelHooks = ModelHooks & PlaybackHooks & ViewHooks & ShareHooks;

/** Elements other parts of the page make and fill, placed in the panels. */
export interface PanelParts {
  /** The line under the preset naming the uploaded file (page/models.ts). */
  modelLabel: HTMLElement;
  /** The filmstrip (page/filmstrip.ts). */
  filmstrip: HTMLElement;
  /** The readouts table and force plot, the mechanics table and the moment plot (page/readouts.ts). */
  readouts: readonly HTMLElement[];
  /** The buttons that record a video (page/video.ts). */
  videoButtons: readonly HTMLButtonElement[];
  /** The model's parts, for the parts panel (page/parts.ts). */
  parts: PartsList;
}

export interface Panels {
  element: HTMLElement;
  /** Selects the light the light sliders move, as dragging its marker does. */
  selectLight(index: number): void;
}

/** Builds the panels, shows the state in them, and keeps them showing it. */
export function buildPanels(store: Store, t: Translate, hooks: PanelHooks, parts: PanelParts): Panels {
  const lights = lightsPanel(store, t);
  const panels = [
    modelPanel(store, t, hooks, parts.modelLabel),
    contractionPanel(store, t),
    playbackPanel(store, t, hooks),
    framesPanel(t, parts.filmstrip),
    lights,
    viewPanel(store, t, hooks),
    lookPanel(store, t),
    partsPanel(store, t, parts.parts),
    readoutsPanel(t, parts.readouts),
    sharePanel(t, hooks, parts.videoButtons),
  ];
  const sync = (): void => {
    for (const panel of panels) panel.sync(store.state);
  };
  store.subscribe(sync);
  sync();
  return { element: h('div', { class: 'panels' }, ...panels.map((p) => p.element)), selectLight: lights.selectLight };
}
