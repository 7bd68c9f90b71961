// What the page tells the user in words: the status line (what it is doing, what it opened) and
// the alert (what went wrong, until dismissed).

import type { Translate } from '../i18n';
import type { Notice } from '../link';
import { button, element, h } from '../ui/dom';

export class Status {
  readonly #alert = element('alert', HTMLDivElement);
  readonly #status = element('status', HTMLDivElement);
  readonly #t: Translate;
  readonly #notices: Notice[] = [];

  constructor(t: Translate) {
    this.#t = t;
    const dismiss = button('alert-dismiss', '×', () => this.clearAlert(), { 'aria-label': t('dismiss') });
    this.#alert.append(h('span', { id: 'alert-text' }), dismiss);
  }

  /** Shows `message` on the status line; an empty one hides it. */
  show(message: string): void {
    this.#status.textContent = message;
    this.#status.hidden = message === '';
  }

  alert(message: string): void {
    (this.#alert.querySelector('#alert-text') as HTMLElement).textContent = message;
    this.#alert.hidden = false;
  }

  clearAlert(): void {
    this.#alert.hidden = true;
  }

  /**
   * Says what the link had that the page did not take as it stood. Notices come in twice: those
   * of reading the link, then the part names the first model lacks; the line names them all.
   */
  notices(notices: readonly Notice[]): void {
    if (notices.length === 0) return;
    this.#notices.push(...notices);
    const list = this.#notices.map((n) => `${n.param} (${n.action}: ${n.detail})`).join('; ');
    this.show(this.#t('noticeLink', { list }));
  }
}
