// The readouts panel: each muscle's length, volume and force, the force-length plot, the
// mechanics table and the plot of force and moment against the joint's angle. The drawing part
// (page/drawing.ts) fills them with every frame it draws; this panel only places them.

import type { Translate } from '../../i18n';
import { panel, type Control } from '../dom';

export function readoutsPanel(t: Translate, readouts: readonly HTMLElement[]): Control {
  return panel('readouts', t('panelReadouts'), ...readouts);
}
