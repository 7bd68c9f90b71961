// The view panel: resetting the view, and the model's position and rotation as numbers.

import type { Translate } from '../../i18n';
import { LIMITS, type Store } from '../../state';
import { button, group, h, numberField, panel, type Control } from '../dom';

export interface ViewHooks {
  onResetView(): void;
}

/** Number fields for the x, y and z of the state's `key`, each kept within ±`bound`. */
function vector(store: Store, t: Translate, key: 'pos' | 'rot', step: number, bound: number): Control {
  return group(
    'div',
    { class: 'row' },
    ...(['axisX', 'axisY', 'axisZ'] as const).map((label, i) =>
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
  );
}

export function viewPanel(store: Store, t: Translate, hooks: ViewHooks): Control {
  return panel(
    'view',
    t('panelView'),
    button('reset-view', t('resetView'), hooks.onResetView),
    h('p', { class: 'hint' }, t('viewHelp')),
    group('fieldset', {}, h('legend', {}, t('position')), vector(store, t, 'pos', 0.005, LIMITS.position.max)),
    group('fieldset', {}, h('legend', {}, t('rotation')), vector(store, t, 'rot', 5, 180)),
  );
}
