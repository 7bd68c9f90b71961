// The model panel: the preset, opening a model file (or a contracted shape for the one open) and
// the unit a mesh file's coordinates are read in. The line naming the uploaded file is written by
// the part that opens models (page/models.ts), when the model is shown; this panel only places it.

import type { MessageKey, Translate } from '../../i18n';
import { PRESETS, defaultView, type Store } from '../../state';
import { h, panel, select, type Control } from '../dom';

export interface ModelHooks {
  onOpenFile(file: File): void;
  onOpenContracted(file: File): void;
}

const PRESET_NAMES: Record<(typeof PRESETS)[number], MessageKey> = {
  fusiform: 'presetFusiform',
  biceps: 'presetBiceps',
  bipennate: 'presetBipennate',
  arm: 'presetArm',
};

const MODEL_FILES = '.json,.obj,.gltf,.glb,application/json,model/gltf+json,model/gltf-binary';

function fileInput(id: string, label: string, accept: string, onFile: (file: File) => void): HTMLElement {
  const input = h('input', { id, type: 'file', accept, class: 'visually-hidden' });
  input.addEventListener('change', () => {
    const file = input.files?.[0];
    if (file) onFile(file);
    input.value = '';
  });
  return h('div', { class: 'field' }, input, h('label', { for: id, class: 'button' }, label));
}

export function modelPanel(store: Store, t: Translate, hooks: ModelHooks, modelLabel: HTMLElement): Control {
  return panel(
    'model',
    t('panelModel'),
    select(store, t, {
      id: 'preset',
      label: 'preset',
      options: PRESETS.map((id) => [id, PRESET_NAMES[id]] as const),
      get: (s) => s.preset as (typeof PRESETS)[number],
      set: (preset) => ({ preset, model: null, ...defaultView() }),
    }),
    modelLabel,
    fileInput('upload', t('uploadModel'), MODEL_FILES, hooks.onOpenFile),
    fileInput('upload-contracted', t('uploadContracted'), '.obj', hooks.onOpenContracted),
    h('p', { class: 'hint' }, t('uploadHint')),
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
  );
}
