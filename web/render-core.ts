// The renderer: the wasm viewer and the canvas it draws on. One implementation for both homes it
// can have: a module worker drawing on an OffscreenCanvas (render-worker.ts), or, where the
// browser cannot hand a canvas to a worker, the main thread drawing on the page's canvas. The page
// talks to it only through `CallQueue`, so the two homes behave alike.
//
// Rust owns the frame buffer, allocated once. This module wraps that wasm memory in an ImageData
// once and re-wraps it only when the buffer moves (a resize, or memory growth detaching the old
// ArrayBuffer), so drawing a frame costs no allocation or copy beyond putImageData.

// The type only: the build that runs is loaded by wasm-build.ts.
import type { Viewer } from './pkg-simd128/myomorph_simd128.js';
import type { Args, ForceCurve, FrameReport, FrameView, Method, ModelSummary, MuscleReadout, Result, Thumbnail } from './render-protocol';
import { toViewParams, type Camera, type MeshUnits, type ViewState } from './state';
import { loadWasm, type LoadedWasm, type WasmBuild } from './wasm-build';

type Canvas = OffscreenCanvas | HTMLCanvasElement;
type Context = OffscreenCanvasRenderingContext2D | CanvasRenderingContext2D;

function isOffscreen(canvas: Canvas): canvas is OffscreenCanvas {
  return typeof OffscreenCanvas !== 'undefined' && canvas instanceof OffscreenCanvas;
}

export class RenderCore {
  readonly #wasm: LoadedWasm;
  readonly #viewer: Viewer;
  readonly #canvas: Canvas;
  readonly #context: Context;
  #image: ImageData | null = null;
  #fit: Camera = [0, 0, 0.3, 0, 0, 0];
  /** The mesh file (and contracted shape) the current model was read from, to read again in other units. */
  #source: { file: [string, Uint8Array]; contracted: [string, Uint8Array] | null } | null = null;

  private constructor(wasm: LoadedWasm, viewer: Viewer, canvas: Canvas, context: Context) {
    this.#wasm = wasm;
    this.#viewer = viewer;
    this.#canvas = canvas;
    this.#context = context;
  }

  /** Streams and compiles the wasm `build`, then creates a viewer of the given size. */
  static async create(canvas: Canvas, width: number, height: number, build: WasmBuild): Promise<RenderCore> {
    const wasm = await loadWasm(build);
    const context = isOffscreen(canvas) ? canvas.getContext('2d', { alpha: false }) : canvas.getContext('2d', { alpha: false });
    if (!context) throw new Error('This browser cannot draw on a 2D canvas.');
    const viewer = new wasm.glue.Viewer(width, height);
    canvas.width = width;
    canvas.height = height;
    return new RenderCore(wasm, viewer, canvas, context);
  }

  /** Applies the state; throws with the viewer's message when it refuses a value. */
  setState(state: Readonly<ViewState>): void {
    this.#viewer.setParams(toViewParams(state, this.#fit));
  }

  resize(width: number, height: number): void {
    if (width === this.#viewer.width() && height === this.#viewer.height()) return;
    this.#viewer.resize(width, height);
    this.#canvas.width = width;
    this.#canvas.height = height;
    this.#image = null;
  }

  usePreset(id: string): ModelSummary {
    const summary = this.#opened(this.#viewer.usePreset(id));
    this.#source = null;
    return summary;
  }

  /**
   * Opens a model file (JSON, OBJ, glTF, GLB; a mesh's coordinates read in `units`), or with
   * `contracted` gives the current single-mesh model a contracted shape to morph to; the current
   * model stays when it fails.
   */
  loadFile(name: string, bytes: Uint8Array, contracted: boolean, units: MeshUnits): ModelSummary {
    if (contracted) {
      const summary = this.#opened(this.#viewer.loadContracted(name, bytes));
      if (this.#source) this.#source.contracted = [name, bytes];
      return summary;
    }
    const summary = this.#opened(this.#viewer.loadFile(name, bytes, units));
    this.#source = summary.units ? { file: [name, bytes], contracted: null } : null;
    return summary;
  }

  /**
   * Reads the current model's mesh file, and its contracted shape, again in `units`; null when
   * the model did not come from a mesh file.
   */
  rereadIn(units: MeshUnits): ModelSummary | null {
    const source = this.#source;
    if (!source) return null;
    const summary = this.#opened(this.#viewer.loadFile(...source.file, units));
    if (!source.contracted) return summary;
    try {
      return this.#opened(this.#viewer.loadContracted(...source.contracted));
    } catch (error) {
      source.contracted = null;
      throw error;
    }
  }

  #opened(json: string): ModelSummary {
    const summary = JSON.parse(json) as ModelSummary;
    this.#fit = summary.view;
    return summary;
  }

  /** Renders the current state and draws it. A preview skips antialiasing. */
  draw(preview: boolean): FrameReport {
    const started = performance.now();
    if (preview) this.#viewer.renderPreview();
    else this.#viewer.render();
    const ms = performance.now() - started;
    this.#context.putImageData(this.#frameImage(), 0, 0);
    return {
      ms,
      triangles: this.#viewer.triangleCount(),
      readouts: JSON.parse(this.#viewer.readouts()) as MuscleReadout[],
      view: this.#view(),
    };
  }

  /** Renders frame `frame` of the current contraction at a small size, into a buffer of its own. */
  thumbnail(frame: number, width: number, height: number): Thumbnail {
    this.#viewer.renderThumbnail(frame, width, height);
    const view = new Uint8ClampedArray(this.#wasm.memory.buffer, this.#viewer.thumbnailPtr(), width * height * 4);
    return { width, height, pixels: view.slice().buffer };
  }

  /** The frame last drawn, encoded (PNG unless `type` says otherwise). */
  snapshot(type: string): Promise<Blob> {
    const canvas = this.#canvas;
    if (isOffscreen(canvas)) return canvas.convertToBlob({ type });
    return new Promise((resolve, reject) =>
      canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the canvas could not be encoded'))), type),
    );
  }

  /** Draws the current state at full quality and returns the frame, for the video recorder. */
  capture(): Promise<ImageBitmap> {
    this.draw(false);
    return createImageBitmap(this.#canvas);
  }

  forceCurve(samples: number): ForceCurve {
    const flat = this.#wasm.glue.forceLengthCurve(samples);
    const pick = (offset: number) => Float64Array.from({ length: samples }, (_, i) => flat[i * 3 + offset]!);
    return { length: pick(0), active: pick(1), passive: pick(2) };
  }

  #view(): FrameView | null {
    const both = this.#viewer.viewProjection();
    if (both.length !== 32) return null;
    return { matrix: both.slice(0, 16), inverse: both.slice(16), width: this.#viewer.width(), height: this.#viewer.height() };
  }

  #frameImage(): ImageData {
    const width = this.#viewer.width();
    const height = this.#viewer.height();
    const ptr = this.#viewer.framePtr();
    const image = this.#image;
    if (image && image.data.buffer === this.#wasm.memory.buffer && image.data.byteOffset === ptr) return image;
    const view = new Uint8ClampedArray(this.#wasm.memory.buffer, ptr, this.#viewer.frameLen());
    this.#image = new ImageData(view, width, height);
    return this.#image;
  }
}

/**
 * Runs calls on a core strictly one after another, each once the one before has finished, as a
 * worker's messages would be: an asynchronous call (a snapshot) never overlaps the next.
 */
export class CallQueue {
  readonly #core: RenderCore;
  #tail: Promise<unknown> = Promise.resolve();

  constructor(core: RenderCore) {
    this.#core = core;
  }

  run<M extends Method>(method: M, args: Args<M>): Promise<Result<M>> {
    // `method` names one of the core's methods and `args` are its parameters, as `Args` says.
    const call = this.#core[method] as unknown as (...args: Args<M>) => Result<M> | Promise<Result<M>>;
    const result = this.#tail.then(() => call.apply(this.#core, args));
    this.#tail = result.catch(() => undefined);
    return result;
  }
}
