// Loads the wasm viewer and puts its frames on a canvas. The frame lives in wasm memory; this
// module wraps it in an ImageData once and re-wraps it only when the buffer moves (a resize, or
// memory growth detaching the old ArrayBuffer), so drawing a frame copies nothing but putImageData.

import init, { Viewer } from './pkg/myomorph_wasm.js';
import type { ViewState } from './state';
import { toViewParams } from './state';

export interface FrameStats {
  ms: number;
  triangles: number;
}

export class Engine {
  readonly #viewer: Viewer;
  readonly #memory: WebAssembly.Memory;
  readonly #context: CanvasRenderingContext2D;
  #image: ImageData | null = null;

  private constructor(viewer: Viewer, memory: WebAssembly.Memory, context: CanvasRenderingContext2D) {
    this.#viewer = viewer;
    this.#memory = memory;
    this.#context = context;
  }

  /** Streams and compiles the wasm module, then creates a viewer sized to the canvas. */
  static async create(canvas: HTMLCanvasElement): Promise<Engine> {
    const exports = await init();
    const context = canvas.getContext('2d', { alpha: false });
    if (!context) throw new Error('This browser cannot draw on a 2D canvas.');
    const viewer = new Viewer(Math.max(1, canvas.width), Math.max(1, canvas.height));
    return new Engine(viewer, exports.memory, context);
  }

  /** Applies the state; throws with the viewer's message when it refuses a value. */
  setState(state: Readonly<ViewState>): void {
    this.#viewer.setParams(toViewParams(state));
  }

  resize(width: number, height: number): void {
    if (width === this.#viewer.width() && height === this.#viewer.height()) return;
    this.#viewer.resize(width, height);
    this.#image = null;
  }

  /** Renders the current state and draws it; returns how long the render took. */
  draw(): FrameStats {
    const started = performance.now();
    this.#viewer.render();
    const ms = performance.now() - started;
    this.#context.putImageData(this.#frameImage(), 0, 0);
    return { ms, triangles: this.#viewer.triangleCount() };
  }

  #frameImage(): ImageData {
    const width = this.#viewer.width();
    const height = this.#viewer.height();
    const ptr = this.#viewer.framePtr();
    const image = this.#image;
    if (image && image.data.buffer === this.#memory.buffer && image.data.byteOffset === ptr) return image;
    const view = new Uint8ClampedArray(this.#memory.buffer, ptr, this.#viewer.frameLen());
    this.#image = new ImageData(view, width, height);
    return this.#image;
  }
}
