// The share panel: copying the link, the embed snippet, and exporting the frame (PNG) or the
// contraction (video). The video buttons belong to the video export (page/video.ts), which
// relabels them while it records; this panel only places them.

import type { Translate } from '../../i18n';
import { button, h, panel, type Control } from '../dom';

export interface ShareHooks {
  onCopyLink(): void;
  onEmbed(): void;
  onExportPng(): void;
}

export function sharePanel(t: Translate, hooks: ShareHooks, videoButtons: readonly HTMLButtonElement[]): Control {
  return panel(
    'share',
    t('panelShare'),
    h(
      'div',
      { class: 'row wrap' },
      button('copy-link', t('copyLink'), hooks.onCopyLink),
      button('embed', t('embed'), hooks.onEmbed),
      button('export-png', t('exportPng'), hooks.onExportPng),
      ...videoButtons,
    ),
  );
}
