// The readouts panel: each muscle's length, volume and force, and the force-length plot. The
// drawing part (page/drawing.ts) fills them with every frame it draws; this panel only places them.

import type { Translate } from '../../i18n';
import { panel, type Control } from '../dom';

export function readoutsPanel(t: Translate, readouts: readonly HTMLElement[]): Control {
  return panel('readouts', t('panelReadouts'), ...readouts);
}
