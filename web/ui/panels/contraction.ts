// The contraction panel: isotonic or isometric, how far (degree or tension, whose label follows
// the type), how the in-between frames are made, and the isometric bulge.

import type { MessageKey, Translate } from '../../i18n';
import { LIMITS, type Store, type ViewState } from '../../state';
import { fixed, panel, percent, range, select, type Control } from '../dom';

export function contractionPanel(store: Store, t: Translate): Control {
  const degreeLabel = (s: Readonly<ViewState>): MessageKey => (s.type === 'isometric' ? 'tension' : 'degree');
  const degree = range(store, t, {
    id: 'degree',
    label: 'degree',
    min: LIMITS.degree.min,
    max: LIMITS.degree.max,
    step: 0.01,
    get: (s) => s.degree,
    // Moving the degree shows where it leads: the last frame.
    set: (d) => ({ degree: d, frame: store.state.frames - 1 }),
    format: percent,
  });
  const degreeText = degree.element.querySelector('label span') as HTMLElement;
  return panel(
    'contraction',
    t('panelContraction'),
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
    {
      element: degree.element,
      sync(s) {
        degree.sync(s);
        degreeText.textContent = t(degreeLabel(s));
      },
    },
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
  );
}
