// The frames panel: the filmstrip, every frame of the contraction as a thumbnail. The filmstrip
// part (page/filmstrip.ts) builds and fills it, since it renders; this panel only places it.

import type { Translate } from '../../i18n';
import { panel, type Control } from '../dom';

export function framesPanel(t: Translate, filmstrip: HTMLElement): Control {
  return panel('frames', t('panelFrames'), filmstrip);
}
