// Dropping a file anywhere on the page opens it; a hint covers the page while a file is dragged.

import type { Translate } from '../i18n';
import { element } from '../ui/dom';

export function openDroppedFiles(t: Translate, onFile: (file: File) => void): void {
  const hint = element('drop-hint', HTMLDivElement);
  hint.textContent = t('dropHere');
  document.addEventListener('dragover', (event) => {
    if (!event.dataTransfer?.types.includes('Files')) return;
    event.preventDefault();
    hint.hidden = false;
  });
  document.addEventListener('dragleave', (event) => {
    if (event.relatedTarget === null) hint.hidden = true;
  });
  document.addEventListener('drop', (event) => {
    event.preventDefault();
    hint.hidden = true;
    const file = event.dataTransfer?.files[0];
    if (file) onFile(file);
  });
}
