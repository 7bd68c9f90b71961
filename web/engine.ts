// Loads the wasm viewer and puts its frames on a canvas. The frame lives in wasm memory; this
// module wraps it in an ImageData once and re-wraps it only when the buffer moves (a resize, or
// memory growth detaching the old ArrayBuffer), so drawing a frame copies nothing but putImageData.

import init, { Viewer, forceLengthCurve } from './pkg/myomorph_wasm.js';
import type { Camera, ViewState } from './state';
import { toViewParams } from './state';

export interface FrameStats {
  ms: number;
  triangles: number;
}

export interface MuscleReadout {
  name: string;
  /** Metres, cubic metres and newtons. */
  length: number;
  relaxedLength: number;
  volume: number;
  relaxedVolume: number;
  force: number;
  maxForce: number;
  fibreLength: number;
  activation: number;
}

export interface ModelSummary {
  name: string;
  muscles: number;
  triangles: number;
  /** The camera that frames the relaxed model side-on. */
  view: Camera;
}

/** Samples of the normalised Hill force-length curves, for the plot. */
export interface ForceCurve {
  length: Float64Array;
  active: Float64Array;
  passive: Float64Array;
}

function message(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

/** An error from the viewer, carrying its message as the page shows it. */
export class ViewerError extends Error {}

function guard<T>(call: () => T): T {
  try {
    return call();
  } catch (error) {
    throw new ViewerError(message(error));
  }
}

export class Engine {
  readonly #viewer: Viewer;
  readonly #memory: WebAssembly.Memory;
  readonly #context: CanvasRenderingContext2D;
  #image: ImageData | null = null;
  #fit: Camera = [0, 0, 0.3, 0, 0, 0];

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
    guard(() => this.#viewer.setParams(toViewParams(state, this.#fit)));
  }

  /** The camera in use for `state`: its own, or the one framing the current model. */
  camera(state: Readonly<ViewState>): Camera {
    return state.cam ?? [...this.#fit];
  }

  usePreset(id: string): ModelSummary {
    return this.#opened(guard(() => this.#viewer.usePreset(id)));
  }

  /** Opens a model file (JSON, OBJ, glTF, GLB); the current model stays when it fails. */
  loadFile(name: string, bytes: Uint8Array): ModelSummary {
    return this.#opened(guard(() => this.#viewer.loadFile(name, bytes)));
  }

  /** Gives the current single-mesh model a contracted shape to morph to. */
  loadContracted(name: string, bytes: Uint8Array): ModelSummary {
    return this.#opened(guard(() => this.#viewer.loadContracted(name, bytes)));
  }

  #opened(json: string): ModelSummary {
    const summary = JSON.parse(json) as ModelSummary;
    this.#fit = summary.view;
    return summary;
  }

  resize(width: number, height: number): void {
    if (width === this.#viewer.width() && height === this.#viewer.height()) return;
    guard(() => this.#viewer.resize(width, height));
    this.#image = null;
  }

  /**
   * Renders the current state and draws it; returns how long the render took. A preview skips
   * antialiasing, for frames shown while the user drags or plays.
   */
  draw(preview = false): FrameStats {
    const started = performance.now();
    if (preview) this.#viewer.renderPreview();
    else this.#viewer.render();
    const ms = performance.now() - started;
    this.#context.putImageData(this.#frameImage(), 0, 0);
    return { ms, triangles: this.#viewer.triangleCount() };
  }

  readouts(): MuscleReadout[] {
    return JSON.parse(this.#viewer.readouts()) as MuscleReadout[];
  }

  /** Screen position (pixels) and depth of a world point; null when it is behind the camera. */
  project(x: number, y: number, z: number): { x: number; y: number; depth: number } | null {
    const p = this.#viewer.project(x, y, z);
    return p.length === 3 ? { x: p[0]!, y: p[1]!, depth: p[2]! } : null;
  }

  /** The world point at a screen position and a depth given by `project`. */
  unproject(x: number, y: number, depth: number): [number, number, number] {
    const p = this.#viewer.unproject(x, y, depth);
    return [p[0]!, p[1]!, p[2]!];
  }

  /** Renders frame `frame` of the current contraction at a small size and returns a copy. */
  thumbnail(frame: number, width: number, height: number): ImageData {
    guard(() => this.#viewer.renderThumbnail(frame, width, height));
    const view = new Uint8ClampedArray(this.#memory.buffer, this.#viewer.thumbnailPtr(), width * height * 4);
    return new ImageData(new Uint8ClampedArray(view), width, height);
  }

  static forceCurve(samples: number): ForceCurve {
    const flat = forceLengthCurve(samples);
    const pick = (offset: number) => Float64Array.from({ length: samples }, (_, i) => flat[i * 3 + offset]!);
    return { length: pick(0), active: pick(1), passive: pick(2) };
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
