// The control panels. Each panel is named as in the link's `ui` parameter; every control in it
// reads the state and writes the store, nothing else.

import { LIMITS, PRESETS, defaultState, type LightState, type Store, type ViewState } from '../state';
import type { MessageKey, Translate } from '../i18n';
import type { VideoFormat } from '../share';
import { button, checkbox, h, icon, numberField, panel, range, select, type Control } from './dom';

export interface PanelHooks {
  onOpenFile(file: File): void;
  onOpenContracted(file: File): void;
  onTogglePlay(): void;
  onStep(delta: number): void;
  onResetView(): void;
  onCopyLink(): void;
  onEmbed(): void;
  onExportPng(): void;
  onExportVideo(format: VideoFormat): void;
}

export interface Panels {
  element: HTMLElement;
  controls: Control[];
  /** The light the light sliders move; dragging a marker selects it too. */
  selectedLight(): number;
  selectLight(index: number): void;
  setModelLabel(text: string | null): void;
}

const PRESET_NAMES: Record<(typeof PRESETS)[number], MessageKey> = {
  fusiform: 'presetFusiform',
  biceps: 'presetBiceps',
  bipennate: 'presetBipennate',
  arm: 'presetArm',
};

const percent = (v: number): string => `${Math.round(v * 100)}%`;
const fixed = (digits: number) => (v: number): string => v.toFixed(digits);

function fileInput(id: string, label: string, accept: string, onFile: (file: File) => void): HTMLElement {
  const input = h('input', { id, type: 'file', accept, class: 'visually-hidden' });
  input.addEventListener('change', () => {
    const file = input.files?.[0];
    if (file) onFile(file);
    input.value = '';
  });
  return h('div', { class: 'field' }, input, h('label', { for: id, class: 'button' }, label));
}

/** A dot in the light's colour, set through CSSOM so the strict style policy allows it. */
function swatch(colour: string): HTMLElement {
  const dot = h('span', { class: 'swatch' });
  dot.style.setProperty('--swatch', `#${colour}`);
  return dot;
}

function updateLight(store: Store, index: number, patch: Partial<LightState>): Partial<ViewState> {
  const lights = store.state.lights.map((l, i) => (i === index ? { ...l, ...patch } : l));
  return { lights };
}

export function buildPanels(store: Store, t: Translate, hooks: PanelHooks): Panels {
  const controls: Control[] = [];
  const add = <C extends Control>(c: C): HTMLElement => {
    controls.push(c);
    return c.element;
  };
  let selected = 0;

  // Model
  const modelLabel = h('p', { class: 'hint', id: 'model-label' });
  const model = panel(
    'model',
    t('panelModel'),
    add(
      select(store, t, {
        id: 'preset',
        label: 'preset',
        options: PRESETS.map((id) => [id, PRESET_NAMES[id]] as const),
        get: (s) => s.preset as (typeof PRESETS)[number],
        set: (preset) => ({ preset, model: null, ...defaultView() }),
      }),
    ),
    modelLabel,
    fileInput('upload', t('uploadModel'), '.json,.obj,.gltf,.glb,application/json,model/gltf+json,model/gltf-binary', hooks.onOpenFile),
    fileInput('upload-contracted', t('uploadContracted'), '.obj', hooks.onOpenContracted),
    h('p', { class: 'hint' }, t('uploadHint')),
    add(
      select(store, t, {
        id: 'units',
        label: 'meshUnits',
        options: [
          ['auto', 'unitsAuto'],
          ['m', 'unitsM'],
          ['cm', 'unitsCm'],
          ['mm', 'unitsMm'],
        ],
        get: (s) => s.units,
        set: (units) => ({ units }),
      }),
    ),
  );

  // Contraction
  const degreeLabel = (s: Readonly<ViewState>): MessageKey => (s.type === 'isometric' ? 'tension' : 'degree');
  const degree = range(store, t, {
    id: 'degree',
    label: 'degree',
    min: 0,
    max: 1,
    step: 0.01,
    get: (s) => s.degree,
    // Moving the degree shows where it leads: the last frame.
    set: (d) => ({ degree: d, frame: store.state.frames - 1 }),
    format: percent,
  });
  const degreeText = degree.element.querySelector('label span') as HTMLElement;
  const contraction = panel(
    'contraction',
    t('panelContraction'),
    add(
      select(store, t, {
        id: 'type',
        label: 'type',
        options: [
          ['isotonic', 'isotonic'],
          ['isometric', 'isometric'],
        ],
        get: (s) => s.type,
        set: (type) => ({ type }),
      }),
    ),
    add({
      element: degree.element,
      sync(s) {
        degree.sync(s);
        degreeText.textContent = t(degreeLabel(s));
      },
    }),
    add(
      select(store, t, {
        id: 'mode',
        label: 'mode',
        options: [
          ['exact', 'modeExact'],
          ['morph', 'modeMorph'],
        ],
        get: (s) => s.mode,
        set: (mode) => ({ mode }),
      }),
    ),
    add(
      range(store, t, {
        id: 'k',
        label: 'bulge',
        min: LIMITS.k.min,
        max: LIMITS.k.max,
        step: 0.05,
        get: (s) => s.k,
        set: (k) => ({ k }),
        format: fixed(2),
      }),
    ),
  );

  // Playback
  const playButton = button('play', t('play'), hooks.onTogglePlay, { 'aria-pressed': 'false' });
  const frameOutput = h('output', { id: 'frame-number', for: 'scrub', 'aria-live': 'off' });
  const scrub = h('input', { id: 'scrub', type: 'range', min: '0', step: '1' });
  scrub.addEventListener('input', () => store.update({ frame: Number(scrub.value), play: false }));
  const playback = panel(
    'playback',
    t('panelPlayback'),
    h(
      'div',
      { class: 'row' },
      button('prev-frame', icon('previous'), () => hooks.onStep(-1), { 'aria-label': t('previousFrame'), title: t('previousFrame') }),
      playButton,
      button('next-frame', icon('next'), () => hooks.onStep(1), { 'aria-label': t('nextFrame'), title: t('nextFrame') }),
    ),
    add({
      element: h('div', { class: 'field' }, h('label', { for: 'scrub' }, h('span', {}, t('frame')), frameOutput), scrub),
      sync(s) {
        scrub.max = String(s.frames - 1);
        if (Number(scrub.value) !== s.frame) scrub.value = String(s.frame);
        frameOutput.textContent = t('frameOf', { frame: s.frame + 1, frames: s.frames });
        playButton.textContent = s.play ? t('pause') : t('play');
        playButton.setAttribute('aria-pressed', String(s.play));
      },
    }),
    add(
      range(store, t, {
        id: 'frames',
        label: 'frames',
        min: LIMITS.frames.min,
        max: LIMITS.frames.max,
        step: 1,
        get: (s) => s.frames,
        set: (frames) => ({ frames, frame: Math.min(store.state.frame, frames - 1) }),
        format: String,
      }),
    ),
    add(
      select(store, t, {
        id: 'loop',
        label: 'loop',
        options: [
          ['loop', 'loopLoop'],
          ['pingpong', 'loopPingpong'],
          ['once', 'loopOnce'],
        ],
        get: (s) => s.loop,
        set: (loop) => ({ loop }),
      }),
    ),
    add(
      range(store, t, {
        id: 'speed',
        label: 'speed',
        min: LIMITS.speed.min,
        max: LIMITS.speed.max,
        step: 0.1,
        get: (s) => s.speed,
        set: (speed) => ({ speed }),
        format: (v) => `${v.toFixed(1)}×`,
      }),
    ),
  );

  // Frames (the filmstrip is filled by main.ts, which owns rendering)
  const frames = panel('frames', t('panelFrames'), h('div', { id: 'filmstrip', class: 'filmstrip', role: 'listbox', 'aria-label': t('filmstrip') }));

  // Lights
  const lightList = h('div', { id: 'light-list', class: 'light-list', role: 'radiogroup', 'aria-label': t('lightList') });
  const lightEditor = h('div', { id: 'light-editor', class: 'light-editor' });
  const axis = (key: 'x' | 'y' | 'z', label: MessageKey): Control[] => {
    const get = (s: Readonly<ViewState>) => s.lights[selected]?.[key] ?? 0;
    const set = (v: number) => updateLight(store, selected, { [key]: v });
    const p = LIMITS.position;
    return [
      range(store, t, { id: `light-${key}`, label, min: -1, max: 1, step: 0.005, get, set, format: fixed(3) }),
      numberField(store, { id: `light-${key}-number`, label: t(label), step: 0.001, min: p.min, max: p.max, get, set }),
    ];
  };
  const editorControls: Control[] = [
    ...axis('x', 'lightX'),
    ...axis('y', 'lightY'),
    ...axis('z', 'lightZ'),
    range(store, t, {
      id: 'light-intensity',
      label: 'intensity',
      min: LIMITS.intensity.min,
      max: 2,
      step: 0.01,
      get: (s) => s.lights[selected]?.intensity ?? 0,
      set: (intensity) => updateLight(store, selected, { intensity }),
      format: fixed(2),
    }),
  ];
  const colour = h('input', { id: 'light-colour', type: 'color' });
  colour.addEventListener('input', () => store.update(updateLight(store, selected, { colour: colour.value.slice(1) })));
  lightEditor.append(
    ...editorControls.map((c) => c.element),
    h('div', { class: 'field' }, h('label', { for: 'light-colour' }, t('colour')), colour),
    button('remove-light', t('removeLight'), () => {
      const lights = store.state.lights.filter((_, i) => i !== selected);
      selected = Math.max(0, Math.min(selected, lights.length - 1));
      store.update({ lights });
    }),
  );
  const addLight = button('add-light', t('addLight'), () => {
    const lights = [...store.state.lights, { x: -0.15, y: 0.1, z: 0.25, intensity: 0.6, colour: 'ffffff' }];
    if (lights.length > LIMITS.maxLights) return;
    selected = lights.length - 1;
    store.update({ lights });
  });
  const renderLightList = (s: Readonly<ViewState>): void => {
    lightList.replaceChildren(
      ...s.lights.map((light, i) => {
        const id = `light-${i}`;
        const input = h('input', { type: 'radio', name: 'light', id, value: String(i) });
        input.checked = i === selected;
        input.addEventListener('change', () => {
          selected = i;
          syncLights(store.state);
        });
        return h(
          'div',
          { class: 'check' },
          input,
          h('label', { for: id }, swatch(light.colour), t('light', { n: i + 1 })),
        );
      }),
    );
  };
  const syncLights = (s: Readonly<ViewState>): void => {
    if (selected >= s.lights.length) selected = Math.max(0, s.lights.length - 1);
    renderLightList(s);
    lightEditor.hidden = s.lights.length === 0;
    addLight.disabled = s.lights.length >= LIMITS.maxLights;
    addLight.title = addLight.disabled ? t('maxLights', { n: LIMITS.maxLights }) : '';
    for (const c of editorControls) c.sync(s);
    const light = s.lights[selected];
    if (light) colour.value = `#${light.colour}`;
  };
  const lights = panel(
    'lights',
    t('panelLights'),
    add(
      range(store, t, {
        id: 'ambient',
        label: 'ambient',
        min: LIMITS.ambient.min,
        max: LIMITS.ambient.max,
        step: 0.01,
        get: (s) => s.ambient,
        set: (ambient) => ({ ambient }),
        format: fixed(2),
      }),
    ),
    lightList,
    add({ element: lightEditor, sync: syncLights }),
    addLight,
  );

  // View and model transform
  const vector = (key: 'pos' | 'rot', step: number, bound: number): HTMLElement =>
    h(
      'div',
      { class: 'row' },
      ...(['axisX', 'axisY', 'axisZ'] as const).map((label, i) =>
        add(
          numberField(store, {
            id: `${key}-${'xyz'[i]}`,
            label: t(label),
            step,
            min: -bound,
            max: bound,
            get: (s) => s[key][i]!,
            set: (v) => {
              const next = [...store.state[key]] as [number, number, number];
              next[i] = v;
              return { [key]: next };
            },
          }),
        ),
      ),
    );
  const view = panel(
    'view',
    t('panelView'),
    button('reset-view', t('resetView'), hooks.onResetView),
    h('p', { class: 'hint' }, t('viewHelp')),
    h('fieldset', {}, h('legend', {}, t('position')), vector('pos', 0.005, LIMITS.position.max)),
    h('fieldset', {}, h('legend', {}, t('rotation')), vector('rot', 5, 180)),
  );

  // Look
  const look = panel(
    'look',
    t('panelLook'),
    add(
      select(store, t, {
        id: 'shading',
        label: 'shading',
        options: [
          ['flat', 'shadingFlat'],
          ['gouraud', 'shadingGouraud'],
          ['phong', 'shadingPhong'],
        ],
        get: (s) => s.shading,
        set: (shading) => ({ shading }),
      }),
    ),
    add(
      range(store, t, {
        id: 'depth',
        label: 'depth',
        min: LIMITS.depth.min,
        max: LIMITS.depth.max,
        step: 1,
        get: (s) => s.depth,
        set: (depth) => ({ depth }),
        format: (d) => `${d} · ${(12 * 4 ** d).toLocaleString()} ▲`,
      }),
    ),
    add(checkbox(store, t, { id: 'aa', label: 'antialias', get: (s) => s.aa, set: (aa) => ({ aa }) })),
    add(checkbox(store, t, { id: 'striation', label: 'striation', get: (s) => s.striation, set: (striation) => ({ striation }) })),
    add(checkbox(store, t, { id: 'wire', label: 'wireframe', get: (s) => s.wire, set: (wire) => ({ wire }) })),
  );

  // Readouts (filled by main.ts after each frame)
  const readouts = panel(
    'readouts',
    t('panelReadouts'),
    h('table', { id: 'readouts', class: 'readouts' }),
    h('canvas', { id: 'force-plot', class: 'force-plot', width: '320', height: '180', role: 'img' }),
  );

  // Share and export
  const share = panel(
    'share',
    t('panelShare'),
    h(
      'div',
      { class: 'row wrap' },
      button('copy-link', t('copyLink'), hooks.onCopyLink),
      button('embed', t('embed'), hooks.onEmbed),
      button('export-png', t('exportPng'), hooks.onExportPng),
      button('export-video', t('exportVideo'), () => hooks.onExportVideo('webm')),
      button('export-mp4', t('exportMp4'), () => hooks.onExportVideo('mp4')),
    ),
  );

  const element = h('div', { class: 'panels' }, model, contraction, playback, frames, lights, view, look, readouts, share);
  return {
    element,
    controls,
    selectedLight: () => selected,
    selectLight(index) {
      selected = index;
      syncLights(store.state);
    },
    setModelLabel(text) {
      modelLabel.textContent = text ?? '';
      modelLabel.hidden = text === null;
    },
  };
}

/** The camera and model placement a reset returns to: the model framed, unmoved. */
export function defaultView(): Pick<ViewState, 'cam' | 'pos' | 'rot'> {
  const { pos, rot } = defaultState();
  return { cam: null, pos, rot };
}
