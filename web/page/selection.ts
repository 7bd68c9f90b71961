// Selecting a part, as a user does it: a tap on the view asks the renderer which part it drew
// there (its part-ID buffer, so a pick is exact at any frame and detail); a tap on empty space,
// the card's close button or Escape clears. With the view focused, `[` and `]` move a highlight
// through the visible parts (muscles, then bones, then surfaces) and Enter selects it. A small
// card over the view names the highlighted or selected part, with one line about it from the
// model's notes in the page's language.
//
// The selection is the state's (`select`); what a user picks is also told to the listeners of
// `onUserSelect` (the embedding API's `select` event), and a link or a host changing it is not.
// While a pick is in flight the body carries `data-pick-pending`, for browser tests.

import type { Engine } from '../engine';
import type { MessageKey, Translate } from '../i18n';
import { cyclePart, visibleParts, type PartInfo, type PartKind, type PartText } from '../parts';
import type { Store } from '../state';
import { button, h } from '../ui/dom';
import type { ModelParts } from './parts';

const KIND_NAMES: Record<PartKind, MessageKey> = { muscle: 'kindMuscle', bone: 'kindBone', surface: 'kindSurface' };

/** One line about a part: a muscle's origin, insertion and action, else what the notes say of it. */
export function aboutLine(text: PartText, t: Translate): string {
  // Each message ends the sentence itself.
  const clause = (value: string) => ({ text: value.replace(/[.\s]+$/, '') });
  const fields = [
    text.origin && t('partOrigin', clause(text.origin)),
    text.insertion && t('partInsertion', clause(text.insertion)),
    text.action && t('partAction', clause(text.action)),
  ].filter((field): field is string => Boolean(field));
  return fields.length ? fields.join(' ') : (text.about ?? '');
}

export interface SelectionOptions {
  store: Store;
  engine: Engine;
  parts: ModelParts;
  t: Translate;
  canvas: HTMLCanvasElement;
  /** The view, which the card lies on. */
  stage: HTMLElement;
}

export class Selection {
  readonly #o: SelectionOptions;
  readonly #card: HTMLElement;
  readonly #kind = h('p', { class: 'part-card-kind', id: 'part-card-kind' });
  readonly #name = h('p', { class: 'part-card-name', id: 'part-card-name' });
  readonly #about = h('p', { class: 'part-card-about', id: 'part-card-about' });
  readonly #hint: HTMLElement;
  readonly #listeners: ((part: string | null) => void)[] = [];
  /** The part `[` and `]` moved to, which Enter selects; null when none. */
  #highlight: string | null = null;

  constructor(o: SelectionOptions) {
    this.#o = o;
    this.#hint = h('p', { class: 'part-card-hint' }, o.t('enterSelects'));
    const close = button('part-card-close', '×', () => this.#choose(null), { 'aria-label': o.t('clearSelection'), title: o.t('clearSelection') });
    this.#card = h('div', { id: 'part-card', class: 'part-card', 'aria-live': 'polite', hidden: '' }, this.#kind, this.#name, this.#about, this.#hint, close);
    o.stage.append(this.#card);
    o.canvas.addEventListener('keydown', (event) => this.#key(event));
    o.store.subscribe((_, changed) => {
      if (changed.has('select') || changed.has('hide') || changed.has('isolate')) this.#sync();
    });
    o.parts.onChange(() => {
      this.#highlight = null;
      this.#sync();
    });
    this.#sync();
  }

  /** Calls `listener` with the part a user selects (or null when they clear it). */
  onUserSelect(listener: (part: string | null) => void): void {
    this.#listeners.push(listener);
  }

  /** Selects the part drawn at pixel (x, y) of the frame shown, as a tap does; empty space clears. */
  async pickAt(x: number, y: number): Promise<void> {
    const marks = document.body.dataset;
    marks.pickPending = '';
    try {
      const id = await this.#o.engine.pick(x, y);
      this.#choose(this.#o.parts.list[id]?.name ?? null);
    } finally {
      delete marks.pickPending;
    }
  }

  #key(event: KeyboardEvent): void {
    const { parts, store } = this.#o;
    if (event.key === '[' || event.key === ']') {
      const from = this.#highlight ?? store.state.select;
      this.#highlight = cyclePart(visibleParts(store.state, parts.list), from, event.key === ']' ? 1 : -1)?.name ?? null;
      this.#sync();
    } else if (event.key === 'Enter' && this.#highlight !== null) {
      this.#choose(this.#highlight);
    } else if (event.key === 'Escape' && (this.#highlight !== null || store.state.select !== null)) {
      this.#choose(null);
    } else {
      return;
    }
    event.preventDefault();
  }

  /** Makes `name` the selection, as the user asked, and tells those listening when it changed. */
  #choose(name: string | null): void {
    const changed = name !== this.#o.store.state.select;
    this.#highlight = null;
    this.#o.store.update({ select: name });
    this.#sync();
    if (changed) for (const listener of this.#listeners) listener(name);
  }

  /** Shows the highlighted part on the card, else the selected one; hides the card for neither. */
  #sync(): void {
    const { parts, store, t } = this.#o;
    const highlighted = parts.byName(this.#highlight);
    const part: PartInfo | undefined = highlighted ?? parts.byName(store.state.select);
    this.#card.hidden = !part;
    if (!part) return;
    const text = parts.text(part);
    this.#card.dataset.part = part.name;
    this.#card.dataset.role = highlighted ? 'highlight' : 'selection';
    this.#kind.textContent = t(KIND_NAMES[part.kind]);
    this.#name.textContent = text.name;
    this.#about.textContent = aboutLine(text, t);
    this.#about.hidden = this.#about.textContent === '';
    this.#hint.hidden = !highlighted || highlighted.name === store.state.select;
  }
}
