// The look panel: shading, subdivision depth and whether detail follows the screen, antialiasing, striation, wireframe, and the muscles'
// names over the view.

import type { Translate } from '../../i18n';
import { LIMITS, type Store } from '../../state';
import { checkbox, panel, range, select, type Control } from '../dom';

export function lookPanel(store: Store, t: Translate): Control {
  return panel(
    'look',
    t('panelLook'),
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
    checkbox(store, t, {
      id: 'detail',
      label: 'detailAuto',
      get: (s) => s.detail === 'auto',
      set: (auto) => ({ detail: auto ? 'auto' : 'fixed' }),
    }),
    checkbox(store, t, { id: 'aa', label: 'antialias', get: (s) => s.aa, set: (aa) => ({ aa }) }),
    checkbox(store, t, { id: 'striation', label: 'striation', get: (s) => s.striation, set: (striation) => ({ striation }) }),
    checkbox(store, t, { id: 'wire', label: 'wireframe', get: (s) => s.wire, set: (wire) => ({ wire }) }),
    checkbox(store, t, { id: 'labels', label: 'labels', get: (s) => s.labels, set: (labels) => ({ labels }) }),
  );
}
