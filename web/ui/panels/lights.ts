// The lights panel: the ambient light, the list of point lights, and an editor for the one
// selected (its position, intensity and colour). Which light is selected is the panel's own,
// not the state's: dragging a light's marker on the view selects it too (`selectLight`).

import type { MessageKey, Translate } from '../../i18n';
import { LIMITS, type LightState, type Store, type ViewState } from '../../state';
import { button, fixed, h, numberField, panel, range, setProperty, type Control } from '../dom';

/** Where a light added with "Add light" starts. */
const NEW_LIGHT: LightState = { x: -0.15, y: 0.1, z: 0.25, intensity: 0.6, colour: 'ffffff' };

export interface LightsPanel extends Control {
  /** Selects light `index` for the editor, as dragging its marker does. */
  selectLight(index: number): void;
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

/** The editor's sliders and number fields for the light `selected()` names. */
function editorControls(store: Store, t: Translate, selected: () => number): Control[] {
  const axis = (key: 'x' | 'y' | 'z', label: MessageKey): Control[] => {
    const get = (s: Readonly<ViewState>) => s.lights[selected()]?.[key] ?? 0;
    const set = (v: number) => updateLight(store, selected(), { [key]: v });
    const p = LIMITS.position;
    return [
      range(store, t, { id: `light-${key}`, label, min: -1, max: 1, step: 0.005, get, set, format: fixed(3) }),
      numberField(store, { id: `light-${key}-number`, label: t(label), step: 0.001, min: p.min, max: p.max, get, set }),
    ];
  };
  return [
    ...axis('x', 'lightX'),
    ...axis('y', 'lightY'),
    ...axis('z', 'lightZ'),
    range(store, t, {
      id: 'light-intensity',
      label: 'intensity',
      min: LIMITS.intensity.min,
      max: 2,
      step: 0.01,
      get: (s) => s.lights[selected()]?.intensity ?? 0,
      set: (intensity) => updateLight(store, selected(), { intensity }),
      format: fixed(2),
    }),
  ];
}

export function lightsPanel(store: Store, t: Translate): LightsPanel {
  let selected = 0;
  const select = (index: number): void => {
    selected = index;
    syncLights(store.state);
  };
  const lightList = h('div', { id: 'light-list', class: 'light-list', role: 'radiogroup', 'aria-label': t('lightList') });
  const lightEditor = h('div', { id: 'light-editor', class: 'light-editor' });
  const controls = editorControls(store, t, () => selected);
  const colour = h('input', { id: 'light-colour', type: 'color' });
  colour.addEventListener('input', () => store.update(updateLight(store, selected, { colour: colour.value.slice(1) })));
  lightEditor.append(
    ...controls.map((c) => c.element),
    h('div', { class: 'field' }, h('label', { for: 'light-colour' }, t('colour')), colour),
    button('remove-light', t('removeLight'), () => {
      const lights = store.state.lights.filter((_, i) => i !== selected);
      selected = Math.max(0, Math.min(selected, lights.length - 1));
      store.update({ lights });
    }),
  );
  const addLight = button('add-light', t('addLight'), () => {
    const lights = [...store.state.lights, { ...NEW_LIGHT }];
    if (lights.length > LIMITS.lights.max) return;
    selected = lights.length - 1;
    store.update({ lights });
  });
  /** The lights and the selection the list shows, to make it again only when they change. */
  let listed = '';
  const syncLights = (s: Readonly<ViewState>): void => {
    if (selected >= s.lights.length) selected = Math.max(0, s.lights.length - 1);
    const shown = JSON.stringify([s.lights, selected]);
    if (shown !== listed) {
      listed = shown;
      lightList.replaceChildren(...s.lights.map((light, i) => lightChoice(t, light, i, i === selected, select)));
    }
    setProperty(lightEditor, 'hidden', s.lights.length === 0);
    setProperty(addLight, 'disabled', s.lights.length >= LIMITS.lights.max);
    setProperty(addLight, 'title', addLight.disabled ? t('maxLights', { n: LIMITS.lights.max }) : '');
    for (const c of controls) c.sync(s);
    const light = s.lights[selected];
    if (light) setProperty(colour, 'value', `#${light.colour}`);
  };
  const lights = panel(
    'lights',
    t('panelLights'),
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
    lightList,
    { element: lightEditor, sync: syncLights },
    addLight,
  );
  return { ...lights, selectLight: select };
}

/** One light's radio button in the list, with a swatch of its colour. */
function lightChoice(t: Translate, light: LightState, index: number, checked: boolean, onSelect: (index: number) => void): HTMLElement {
  const id = `light-${index}`;
  const input = h('input', { type: 'radio', name: 'light', id, value: String(index) });
  input.checked = checked;
  input.addEventListener('change', () => onSelect(index));
  return h('div', { class: 'check' }, input, h('label', { for: id }, swatch(light.colour), t('light', { n: index + 1 })));
}
