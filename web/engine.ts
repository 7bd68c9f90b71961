// The page's handle on the renderer. Where the browser can hand the canvas to a module worker,
// the renderer (RenderCore) runs there and the main thread never renders or parses; elsewhere the
// same RenderCore runs on the main thread behind the same asynchronous interface.
//
// State and size changes are only noted here, and sent just before the next call that depends on
// them (a frame, a thumbnail, opening a model), so a burst of changes while a frame renders
// costs the renderer one update, not one per change. The camera framing the model is the
// renderer's; the engine only remembers the one the last frame was drawn with.

import type { FirstLook } from './warm-up';
import { Projection } from './projection';
import { errorMessage } from './errors';
import type { Args, ForceCurve, FrameReport, FromWorker, Method, MomentCurves, OpenedModel, Result, ToWorker } from './render-protocol';
import type { Camera, MeshUnits, ViewState } from './state';
import { chooseWasmBuild, type WasmBuild } from './wasm-build';

/** An error from the viewer, carrying its message as the page shows it. */
export class ViewerError extends Error {}

/** Carries calls to the renderer, wherever it runs, and brings back one answer for each. */
export interface RenderChannel {
  call<M extends Method>(method: M, args: Args<M>, transfer: Transferable[]): Promise<Result<M>>;
}

class WorkerChannel implements RenderChannel {
  readonly #worker: Worker;
  readonly #pending = new Map<number, { resolve(value: unknown): void; reject(error: Error): void }>();
  #nextId = 1;

  constructor(worker: Worker) {
    this.#worker = worker;
    worker.addEventListener('message', ({ data }: MessageEvent<FromWorker>) => {
      if (data.type !== 'reply') return;
      const pending = this.#pending.get(data.id);
      this.#pending.delete(data.id);
      if (data.ok) pending?.resolve(data.value);
      else pending?.reject(new Error(data.error));
    });
  }

  call<M extends Method>(method: M, args: Args<M>, transfer: Transferable[]): Promise<Result<M>> {
    const id = this.#nextId++;
    return new Promise((resolve, reject) => {
      // The worker answers `method` with that method's result (render-worker.ts).
      this.#pending.set(id, { resolve: (value) => resolve(value as Result<M>), reject });
      const message: ToWorker = { type: 'call', id, method, args };
      this.#worker.postMessage(message, transfer);
    });
  }
}

function canRenderInWorker(): boolean {
  return (
    typeof Worker !== 'undefined' &&
    typeof OffscreenCanvas !== 'undefined' &&
    typeof HTMLCanvasElement.prototype.transferControlToOffscreen === 'function'
  );
}

/**
 * Starts the render worker and waits until its module has loaded; null where it cannot start (a
 * browser without module workers fails to load it). Only then may the canvas be handed over,
 * since a canvas whose control was transferred can never be drawn on by the page again.
 */
function bootWorker(): Promise<Worker | null> {
  if (!canRenderInWorker()) return Promise.resolve(null);
  return booted(new Worker(new URL('./render-worker.ts', import.meta.url), { type: 'module' }));
}

/** Most workers that draw a frame together. */
export const MAX_WORKERS = 8;

/**
 * How many workers should draw: `asked` (a link's `workers=`) when it is a whole number from 1 to
 * MAX_WORKERS, else one for each core the browser reports, up to MAX_WORKERS; with what to tell
 * the user when `asked` was given but could not be followed.
 */
export function workerCount(asked: string | null, cores: number | undefined): { count: number; refused: string | null } {
  const fallback = Math.max(1, Math.min(MAX_WORKERS, Math.floor(cores ?? 1) || 1));
  if (asked === null) return { count: fallback, refused: null };
  const n = Number(asked);
  if (asked.trim() !== '' && Number.isInteger(n) && n >= 1 && n <= MAX_WORKERS) return { count: n, refused: null };
  return { count: fallback, refused: `"${asked}" is not a whole number from 1 to ${MAX_WORKERS}; drawing with ${fallback}` };
}

/**
 * Starts `count` band workers (band-worker.ts) and gives each one end of a channel; the other ends
 * are for the render worker. Band workers that do not start are left out.
 */
async function bootBandWorkers(count: number): Promise<{ workers: Worker[]; ports: MessagePort[] }> {
  const booting = await Promise.all(
    Array.from({ length: count }, () => booted(new Worker(new URL('./band-worker.ts', import.meta.url), { type: 'module' }))),
  );
  const workers = booting.filter((worker) => worker !== null);
  const ports = workers.map((worker) => {
    const channel = new MessageChannel();
    worker.postMessage(channel.port1, [channel.port1]);
    return channel.port2;
  });
  return { workers, ports };
}

/** Waits until `worker`'s module has loaded and said `booted`; null (and the worker ended) if it fails to. */
async function booted(worker: Worker): Promise<Worker | null> {
  const booted = await new Promise<boolean>((resolve) => {
    worker.addEventListener('message', ({ data }: MessageEvent<FromWorker>) => resolve(data.type === 'booted'), { once: true });
    worker.addEventListener(
      'error',
      (event) => {
        event.preventDefault();
        resolve(false);
      },
      { once: true },
    );
  });
  if (booted) return worker;
  worker.terminate();
  return null;
}

function openWorker(worker: Worker, canvas: HTMLCanvasElement, width: number, height: number, build: WasmBuild, bands: MessagePort[], look: FirstLook): Promise<RenderChannel> {
  const offscreen = canvas.transferControlToOffscreen();
  return new Promise((resolve, reject) => {
    const listen = ({ data }: MessageEvent<FromWorker>): void => {
      if (data.type !== 'opened' && data.type !== 'failed') return;
      worker.removeEventListener('message', listen);
      if (data.type === 'opened') resolve(new WorkerChannel(worker));
      else reject(new Error(data.error));
    };
    worker.addEventListener('message', listen);
    const message: ToWorker = { type: 'open', canvas: offscreen, width, height, build, bands, look };
    worker.postMessage(message, [offscreen, ...bands]);
  });
}

async function openOnMainThread(canvas: HTMLCanvasElement, width: number, height: number, build: WasmBuild): Promise<RenderChannel> {
  const { CallQueue, RenderCore } = await import('./render-core');
  const core = await RenderCore.create(canvas, width, height, build);
  const queue = new CallQueue(core, () => core.settle());
  return { call: (method, args) => queue.run(method, args) };
}

export class Engine {
  /** The wasm build the renderer runs. */
  readonly build: WasmBuild;
  readonly #channel: RenderChannel;
  readonly #onRefused: (error: ViewerError) => void;
  #state: Readonly<ViewState> | null = null;
  #sentState: Readonly<ViewState> | null = null;
  #size: [number, number];
  #sentSize: [number, number];
  /** The frame last drawn: its projection, and the camera framing its model. */
  #shown: { projection: Projection; fit: Readonly<Camera> } | null = null;

  /**
   * `channel` reaches a renderer already sized `width`×`height` and running `build`; `onRefused`
   * hears of a state or size the viewer refused (it keeps the previous one).
   */
  constructor(channel: RenderChannel, build: WasmBuild, width: number, height: number, onRefused: (error: ViewerError) => void) {
    this.build = build;
    this.#channel = channel;
    this.#size = this.#sentSize = [width, height];
    this.#onRefused = onRefused;
  }

  /**
   * Starts the renderer of a `width` × `height` canvas, in a worker when the browser allows, with
   * the wasm build this browser can run. In a worker it draws with `workers` − 1 band workers.
   * `look` is how its first frames will look (see warm-up.ts).
   */
  static async create(canvas: HTMLCanvasElement, width: number, height: number, workers: number, look: FirstLook, onRefused: (error: ViewerError) => void): Promise<Engine> {
    const build = chooseWasmBuild();
    // The band workers load beside the render worker; they are ended if it cannot start.
    const [worker, bands] = await Promise.all([bootWorker(), canRenderInWorker() ? bootBandWorkers(workers - 1) : null]);
    if (!worker) for (const band of bands?.workers ?? []) band.terminate();
    const channel = worker ? await openWorker(worker, canvas, width, height, build, bands?.ports ?? [], look) : await openOnMainThread(canvas, width, height, build);
    return new Engine(channel, build, width, height, onRefused);
  }

  /** Notes the state to show; it reaches the renderer with the next call that needs it. */
  setState(state: Readonly<ViewState>): void {
    this.#state = state;
  }

  /** Notes the frame size in pixels; it reaches the renderer with the next call that needs it. */
  resize(width: number, height: number): void {
    this.#size = [width, height];
  }

  /**
   * The camera `state` is shown with: its own, or the one framing the model of the frame last
   * drawn; null before the first frame.
   */
  camera(state: Readonly<ViewState>): Readonly<Camera> | null {
    return state.cam ?? this.#shown?.fit ?? null;
  }

  /** Projects points onto the frame last drawn; null before the first frame. */
  get view(): Projection | null {
    return this.#shown?.projection ?? null;
  }

  /** Shows the built-in model `id`. */
  usePreset(id: string): Promise<OpenedModel> {
    return this.#open(this.#call('usePreset', [id]));
  }

  /**
   * Opens a model file (JSON, OBJ, glTF, GLB; a mesh's coordinates read in `units`), handing its
   * bytes over; the current model stays when it fails.
   */
  loadFile(name: string, bytes: Uint8Array, contracted: boolean, units: MeshUnits): Promise<OpenedModel> {
    return this.#open(this.#call('loadFile', [name, bytes, contracted, units], [bytes.buffer]));
  }

  /** Reads the current mesh file again in `units`; null when the model is not from a mesh file. */
  async rereadIn(units: MeshUnits): Promise<OpenedModel | null> {
    const opened = await this.#call('rereadIn', [units]);
    return opened && this.#open(Promise.resolve(opened));
  }

  /**
   * Renders the latest state and shows it. A preview skips antialiasing. With `poseAhead`, a
   * frame of the contraction, every worker poses that frame once this one is drawn, before the
   * report comes.
   */
  async draw(preview: boolean, poseAhead: number | null = null): Promise<FrameReport> {
    const report = await this.#call('draw', [preview, poseAhead]);
    if (report.view) this.#shown = { projection: new Projection(report.view), fit: report.view.fit };
    return report;
  }

  /** Frame `frame` of the current contraction, rendered small. */
  async thumbnail(frame: number, width: number, height: number): Promise<ImageData> {
    const thumbnail = await this.#call('thumbnail', [frame, width, height]);
    return new ImageData(new Uint8ClampedArray(thumbnail.pixels), thumbnail.width, thumbnail.height);
  }

  /** The id of the part drawn at pixel (x, y) of the frame last shown; -1 for none. */
  async pick(x: number, y: number): Promise<number> {
    const shown = this.#shown?.projection;
    if (!shown) return -1;
    return this.#call('pick', [x, y, shown.width, shown.height]);
  }

  /** The frame last shown, as a PNG. */
  snapshot(): Promise<Blob> {
    return this.#call('snapshot', ['image/png']);
  }

  /** Renders the latest state at full quality, shows it, and returns it for a video. */
  capture(): Promise<ImageBitmap> {
    return this.#call('capture', []);
  }

  /** The force and moment curves of model `serial` (null: none, or no longer open). */
  momentCurves(serial: number): Promise<MomentCurves | null> {
    return this.#call('momentCurves', [serial]);
  }

  forceCurve(samples: number): Promise<ForceCurve> {
    return this.#call('forceCurve', [samples]);
  }

  #open(opened: Promise<OpenedModel>): Promise<OpenedModel> {
    // The state goes again after the model, because the camera framing the new model may differ.
    this.#sentState = null;
    return opened;
  }

  /** Sends what changed since the last call, ahead of a call that depends on it. */
  #flush(): void {
    const [width, height] = this.#size;
    if (this.#size !== this.#sentSize) {
      this.#sentSize = this.#size;
      this.#channel.call('resize', [width, height], []).catch((error: unknown) => this.#onRefused(new ViewerError(errorMessage(error))));
    }
    const state = this.#state;
    if (state && state !== this.#sentState) {
      this.#sentState = state;
      this.#channel.call('setState', [state], []).catch((error: unknown) => this.#onRefused(new ViewerError(errorMessage(error))));
    }
  }

  #call<M extends Method>(method: M, args: Args<M>, transfer: Transferable[] = []): Promise<Result<M>> {
    this.#flush();
    return this.#channel.call(method, args, transfer).catch((error: unknown) => {
      throw new ViewerError(errorMessage(error));
    });
  }
}
