// The filmstrip: every frame of the contraction as a thumbnail, rendered one at a time in the
// gaps between frames of the view, so that the view waits for one small thumbnail at most, and
// only once the look of the frames has stopped changing (a drag of the camera changes it at every
// step). Clicking a thumbnail shows that frame.

import type { Engine } from '../engine';
import type { Translate } from '../i18n';
import type { Store, ViewState } from '../state';
import { h, setAttribute } from '../ui/dom';
import type { Drawing } from './drawing';

const THUMB_WIDTH = 96;
const THUMB_HEIGHT = 60;
/** The filmstrip waits for a gap between frames, but never longer than this per thumbnail. */
const THUMB_WAIT_MS = 500;
/**
 * Thumbnails are drawn again once the frames' look has not changed for this long. Redrawn
 * between the steps of a camera drag, each of the thirty was drawn in the render worker and put
 * on the page, and then drawn again at the next step: on two cores that took the render worker
 * about 20 ms and the page's thread about 25 ms of every step (traced, orbiting the arm).
 */
const SETTLE_MS = 250;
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
  /** The thumbnails' canvases, one a frame. */
  #thumbs: HTMLCanvasElement[] = [];
  /** The timer that starts the next filling once the look has settled. */
  #settling = 0;

  constructor(o: FilmstripOptions) {
    this.#o = o;
    this.element = h('div', { id: 'filmstrip', class: 'filmstrip', role: 'listbox', 'aria-label': o.t('filmstrip') });
    o.store.subscribe((state, changed) => {
      this.#mark(state.frame);
      if (SHAPE_KEYS.some((key) => changed.has(key))) this.invalidate(changed.has('preset') || changed.has('model'));
    });
  }

  /**
   * Has a thumbnail for every frame and fills them in once the look has settled (SETTLE_MS),
   * unless the filmstrip is hidden. A contraction with as many frames keeps its thumbnails, which
   * show the old look until each is drawn again, unless `model`: another model was opened, and
   * they start blank.
   */
  invalidate(model = false): void {
    const { store } = this.#o;
    const job = ++this.#job;
    clearTimeout(this.#settling);
    if (model || this.#thumbs.length !== store.state.frames) this.#thumbs = this.#build(store.state.frames);
    this.#mark(store.state.frame);
    if (this.element.closest('[hidden]')) return;
    const thumbs = this.#thumbs;
    this.#settling = window.setTimeout(() => {
      // A newer filmstrip makes this one's errors moot: its frames may no longer exist.
      this.#fill(job, thumbs).catch((error: unknown) => {
        if (job === this.#job) this.#o.onError(error);
      });
    }, SETTLE_MS);
  }

  /** A blank thumbnail button for each of `frames` frames, in the list; their canvases. */
  #build(frames: number): HTMLCanvasElement[] {
    const { store, t } = this.#o;
    const items = Array.from({ length: frames }, (_, i) => {
      const thumb = h('canvas', { width: String(THUMB_WIDTH), height: String(THUMB_HEIGHT) });
      const item = h('button', { type: 'button', class: 'thumb', role: 'option', 'data-frame': String(i), 'aria-label': t('thumbnail', { frame: i + 1 }) }, thumb);
      item.addEventListener('click', () => store.update({ frame: i, play: false }));
      return { item, thumb };
    });
    this.element.replaceChildren(...items.map(({ item }) => item));
    return items.map(({ thumb }) => thumb);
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
      setAttribute(item, 'aria-selected', String(Number((item as HTMLElement).dataset.frame) === frame));
    }
  }
}
