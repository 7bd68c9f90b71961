// The filmstrip: every frame of the contraction as a thumbnail, rendered one at a time in the
// gaps between frames of the view, so that the view waits for one small thumbnail at most.
// Clicking a thumbnail shows that frame.

import type { Engine } from '../engine';
import type { Translate } from '../i18n';
import type { Store, ViewState } from '../state';
import { h } from '../ui/dom';
import type { Drawing } from './drawing';

const THUMB_WIDTH = 96;
const THUMB_HEIGHT = 60;
/** The filmstrip waits for a gap between frames, but never longer than this per thumbnail. */
const THUMB_WAIT_MS = 500;
/** Keys whose change alters the frames' shapes, so the filmstrip must be redrawn. */
const SHAPE_KEYS: readonly (keyof ViewState)[] = ['preset', 'model', 'type', 'degree', 'k', 'frames', 'mode', 'depth', 'shading', 'aa', 'striation', 'wire', 'cam', 'pos', 'rot', 'ambient', 'lights'];

export interface FilmstripOptions {
  store: Store;
  engine: Engine;
  drawing: Drawing;
  t: Translate;
  onError(error: unknown): void;
}

export class Filmstrip {
  /** The list of thumbnails, for the frames panel. */
  readonly element: HTMLDivElement;
  readonly #o: FilmstripOptions;
  /** Counts fillings, so that a filling a newer one replaced stops. */
  #job = 0;

  constructor(o: FilmstripOptions) {
    this.#o = o;
    this.element = h('div', { id: 'filmstrip', class: 'filmstrip', role: 'listbox', 'aria-label': o.t('filmstrip') });
    o.store.subscribe((state, changed) => {
      this.#mark(state.frame);
      if (SHAPE_KEYS.some((key) => changed.has(key))) this.invalidate();
    });
  }

  /** Makes a thumbnail for every frame and fills them in, unless the filmstrip is hidden. */
  invalidate(): void {
    const { store, t } = this.#o;
    const job = ++this.#job;
    const items = Array.from({ length: store.state.frames }, (_, i) => {
      const thumb = h('canvas', { width: String(THUMB_WIDTH), height: String(THUMB_HEIGHT) });
      const item = h('button', { type: 'button', class: 'thumb', role: 'option', 'data-frame': String(i), 'aria-label': t('thumbnail', { frame: i + 1 }) }, thumb);
      item.addEventListener('click', () => store.update({ frame: i, play: false }));
      return { item, thumb };
    });
    this.element.replaceChildren(...items.map(({ item }) => item));
    this.#mark(store.state.frame);
    if (this.element.closest('[hidden]')) return;
    // A newer filmstrip makes this one's errors moot: its frames may no longer exist.
    this.#fill(job, items.map(({ thumb }) => thumb)).catch((error: unknown) => {
      if (job === this.#job) this.#o.onError(error);
    });
  }

  async #fill(job: number, thumbs: readonly HTMLCanvasElement[]): Promise<void> {
    for (const [frame, thumb] of thumbs.entries()) {
      await this.#o.drawing.whenIdle(THUMB_WAIT_MS);
      if (job !== this.#job) return;
      const image = await this.#o.engine.thumbnail(frame, THUMB_WIDTH, THUMB_HEIGHT);
      if (job !== this.#job) return;
      thumb.getContext('2d')?.putImageData(image, 0, 0);
    }
  }

  #mark(frame: number): void {
    for (const item of this.element.children) {
      item.setAttribute('aria-selected', String(Number((item as HTMLElement).dataset.frame) === frame));
    }
  }
}
