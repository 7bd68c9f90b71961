// The contraction panel: isotonic or isometric, how far (degree or tension, whose label follows
// the type), how the in-between frames are made, the isometric bulge, and how long the
// contraction takes (its duration, or quasi-static, which a tick box chooses in one step).

import type { MessageKey, Translate } from '../../i18n';
import { LIMITS, type Store, type ViewState } from '../../state';
import { checkbox, fixed, h, panel, percent, range, select, setText, type Control } from '../dom';

/** A duration as the panel shows it: seconds, to at most two decimals, or quasi-static for 0. */
export function formatDuration(seconds: number, t: Translate): string {
  return seconds === 0 ? t('quasiStatic') : t('durationSeconds', { seconds: Number(seconds.toFixed(2)) });
}

/**
 * The duration slider and the quasi-static tick box. Unticking goes back to the last duration
 * other than quasi-static this page showed (the default, if none).
 */
function durationControl(store: Store, t: Translate): Control {
  const { min, max, default: fallback } = LIMITS.duration;
  let lastTimed = fallback > 0 ? fallback : max;
  const slider = range(store, t, {
    id: 'duration',
    label: 'duration',
    min,
    max,
    step: 0.1,
    get: (s) => s.duration,
    set: (duration) => ({ duration }),
    format: (d) => formatDuration(d, t),
  });
  slider.element.querySelector('input')?.setAttribute('aria-describedby', 'duration-hint');
  const quasiStatic = checkbox(store, t, {
    id: 'quasi-static',
    label: 'quasiStaticCheck',
    get: (s) => s.duration === 0,
    set: (on) => ({ duration: on ? 0 : lastTimed }),
  });
  return {
    element: h('div', { class: 'duration' }, slider.element, quasiStatic.element, h('p', { class: 'hint', id: 'duration-hint' }, t('durationHint'))),
    sync(s) {
      if (s.duration > 0) lastTimed = s.duration;
      slider.sync(s);
      quasiStatic.sync(s);
    },
  };
}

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
        setText(degreeText, t(degreeLabel(s)));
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
    durationControl(store, t),
  );
}
