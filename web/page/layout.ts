// The layout: embedded (`embed=1`) the viewer fills its frame and shows only the minimal bar and
// the panels `ui` asks for; on a phone, where the panels lie below the view, the same bar keeps
// play and the frame within reach.

import type { Translate } from '../i18n';
import type { Player } from '../player';
import { PANELS, defaultView, type Store, type ViewState } from '../state';
import { button, h, setAttribute, setProperty, setText } from '../ui/dom';

/** The width at which the style sheet puts the panels below the view. */
const NARROW = '(max-width: 720px)';

export interface LayoutOptions {
  store: Store;
  t: Translate;
  player: Player;
  /** The view, which the bar lies on. */
  stage: HTMLElement;
  /** The element holding the panels. */
  panelHost: HTMLElement;
}

export class Layout {
  readonly #o: LayoutOptions;
  readonly #bar: HTMLDivElement;
  readonly #play: HTMLButtonElement;
  readonly #scrub: HTMLInputElement;
  readonly #narrow = window.matchMedia(NARROW);

  constructor(o: LayoutOptions) {
    const { store, t } = o;
    this.#o = o;
    this.#play = button('mini-play', t('play'), () => o.player.toggle(), { 'aria-pressed': 'false' });
    this.#scrub = h('input', { id: 'mini-scrub', type: 'range', min: '0', step: '1', 'aria-label': t('frame') });
    this.#scrub.addEventListener('input', () => store.update({ frame: Number(this.#scrub.value), play: false }));
    const reset = button('mini-reset', t('resetView'), () => store.update(defaultView()));
    this.#bar = h('div', { class: 'mini-bar', id: 'mini-bar' }, this.#play, this.#scrub, reset);
    o.stage.append(this.#bar);
    this.#narrow.addEventListener('change', () => this.#apply(store.state));
    store.subscribe((state, changed) => {
      if (changed.has('embed') || changed.has('ui')) this.#apply(state);
      this.#sync(state);
    });
    this.#apply(store.state);
    this.#sync(store.state);
  }

  #apply(state: Readonly<ViewState>): void {
    document.body.classList.toggle('embedded', state.embed);
    this.#bar.hidden = !(state.embed || this.#narrow.matches);
    document.body.classList.toggle('with-mini-bar', !this.#bar.hidden);
    const shown = state.ui ?? (state.embed ? [] : PANELS);
    const host = this.#o.panelHost;
    for (const section of host.querySelectorAll<HTMLElement>('[data-panel]')) {
      section.hidden = !shown.includes(section.dataset.panel as (typeof PANELS)[number]);
    }
    host.hidden = shown.length === 0;
  }

  #sync(state: Readonly<ViewState>): void {
    setProperty(this.#scrub, 'max', String(state.frames - 1));
    setProperty(this.#scrub, 'value', String(state.frame));
    setText(this.#play, state.play ? this.#o.t('pause') : this.#o.t('play'));
    setAttribute(this.#play, 'aria-pressed', String(state.play));
  }
}
