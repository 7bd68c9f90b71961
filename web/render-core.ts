// The renderer: the wasm viewer and the canvas it draws on, implementing the `Renderer` contract
// of render-protocol.ts. One implementation for both homes it can have: a module worker drawing
// on an OffscreenCanvas (render-worker.ts), or, where the browser cannot hand a canvas to a
// worker, the main thread drawing on the page's canvas. The page talks to it only through
// `CallQueue`, so the two homes behave alike.
//
// Each model opened has force and moment curves against the hinge's angle, read once (they depend
// on the model, not on the frame) when the page asks for them after opening it, so that its first
// frame comes first. Each frame comes with its readouts, its joints' angles and the net moment.
//
// It alone keeps the camera that frames the current model (`#fit`): it applies it to a state
// without a camera, and reports it with every frame, so the page moves the camera it sees. It
// keeps the model's parts too, to send the viewer the parts hidden once isolation is expanded.
//
// Rust owns the frame buffer, allocated once. This module wraps that wasm memory in an ImageData
// once and re-wraps it only when the buffer moves (a resize, or memory growth detaching the old
// ArrayBuffer), so drawing a frame costs no allocation or copy beyond putImageData.
//
// In the render worker it may have band workers (bands.ts): then it draws the first band of each
// frame itself while they draw the others, and puts theirs on the canvas as they land. Every
// change to its viewer that succeeds is repeated to theirs, so all draw the same image (new
// parameters are sent to them first, so that all pose the new frame at once). Each band
// worker's pixels cross over in a buffer of their own (one copy of the rows its frame changed, the
// price of needing no cross-origin isolation), which goes back to it with the next frame. Each
// worker's pixels go on the canvas only where its frame changed them, unless the canvas does not
// show its last frame in those rows.

// The type only: the build that runs is loaded by wasm-build.ts.
import type { Viewer } from './pkg-simd128/myomorph_simd128.js';
import { effectiveHidden, type PartInfo } from './parts';
import { readMomentCurves } from './moment-curves';
import { BandWorkers } from './bands';
import { takeChanged, type Changed } from './band-protocol';
import type { Args, ForceCurve, FrameReport, FrameView, Joint, Method, ModelSummary, MomentCurves, MuscleReadout, OpenedModel, Renderer, Result, Thumbnail } from './render-protocol';
import { toViewParams, type Camera, type MeshUnits, type ViewState } from './state';
import { loadWasm, type LoadedWasm, type WasmBuild } from './wasm-build';
import { EVERY_LOOK, warmUp, type FirstLook } from './warm-up';
import { IdleWork, SETTLE_GROUPS, type Schedule } from './idle-work';

/** The step, in degrees, of the force and moment curves against the hinge's angle. */
const CURVE_STEP_DEGREES = 2;
/**
 * The first frame is drawn with the bellies no deeper than this, and the frame after it at the
 * state's depth: building and drawing a sixteenth of the triangles puts the model on screen
 * sooner, while the wasm engine still runs its first, unoptimised code. The page treats its
 * first frame as a preview and asks for the next at once.
 */
const FIRST_FRAME_DEPTH = 3;

/** Worker `worker` (0 the render worker, then the band workers) drew rows `first` to `first + rows`. */
function drewRows(worker: number, first: number, rows: number): string {
  return `${worker}:${first}:${rows}`;
}

type Canvas = OffscreenCanvas | HTMLCanvasElement;
type Context = OffscreenCanvasRenderingContext2D | CanvasRenderingContext2D;

function isOffscreen(canvas: Canvas): canvas is OffscreenCanvas {
  return typeof OffscreenCanvas !== 'undefined' && canvas instanceof OffscreenCanvas;
}

/**
 * The size the first frame of a `width` × `height` image is drawn at: a draft of at most a
 * million pixels (each side divided by the viewer's `draftFactor`, rounded up), which the
 * canvas's CSS box stretches over the page as it does every frame. The first frame runs the
 * drawing code for the first time, unoptimised, where every pixel costs several times what it
 * costs later: a retina laptop's 1856×1520 canvas is drafted at 928×760, one pixel a CSS pixel.
 */
function draftSize(wasm: LoadedWasm, width: number, height: number): [number, number] {
  const factor = wasm.glue.draftFactor(width, height);
  return [Math.ceil(width / factor), Math.ceil(height / factor)];
}

/** Resolves in a task of its own, after the browser has done what the current task asked of it. */
function nextTask(): Promise<void> {
  return new Promise((resolve) => setTimeout(resolve, 0));
}

/** The viewer's NaN (for "none") as null, which says so in the page's types. */
function finiteOrNull(value: number): number | null {
  return Number.isFinite(value) ? value : null;
}

export class RenderCore implements Renderer {
  readonly #wasm: LoadedWasm;
  readonly #viewer: Viewer;
  readonly #canvas: Canvas;
  readonly #context: Context;
  #image: ImageData | null = null;
  /** The image's size as the page asked for it; the viewer draws the first frame smaller (draftSize). */
  #size: [number, number];
  /** The size the viewer was last given, which it may have clamped (to 4096 a side). */
  #viewerSize: [number, number];
  #fit: Camera = [0, 0, 0.3, 0, 0, 0];
  #parts: PartInfo[] = [];
  /** The serial of the current model: how many models have been opened. */
  #model = 0;
  /** The mesh file (and contracted shape) the current model was read from, to read again in other units. */
  #source: { file: [string, Uint8Array]; contracted: [string, Uint8Array] | null } | null = null;
  /** How the first frames will look (see warm-up.ts). */
  readonly #look: FirstLook;
  /** The band workers drawing with this one; null where it draws alone. */
  readonly #bands: BandWorkers | null;
  /** When the wasm module was ready (performance.now()), until the first frame is drawn. */
  #readyAt: number | null;
  /** The parameters of the state, held back while the first frame is drawn shallower. */
  #deferred: string | null = null;
  /**
   * Milliseconds spent taking parameters since the last frame was drawn: posing a new frame of
   * the contraction, most of it. The next frame counts them (FrameReport.poseMs).
   */
  #poseMs = 0;
  /** Whether parameters taken since the last frame took a frame posed ahead (FrameReport.posedAhead). */
  #posedAhead = false;
  /**
   * Which worker drew which rows of the frame the canvas shows ([drewRows]); empty when the
   * canvas may show something else (it was resized, or its context lost and restored blank).
   */
  #onCanvas = new Set<string>();

  private constructor(wasm: LoadedWasm, readyAt: number, size: [number, number], viewerSize: [number, number], viewer: Viewer, canvas: Canvas, context: Context, bands: BandWorkers | null, look: FirstLook) {
    this.#look = look;
    this.#size = size;
    this.#viewerSize = viewerSize;
    this.#wasm = wasm;
    this.#readyAt = readyAt;
    this.#viewer = viewer;
    this.#canvas = canvas;
    this.#context = context;
    this.#bands = bands;
    // A context the browser restores is blank: the next frame is put whole.
    canvas.addEventListener('contextrestored', () => this.#onCanvas.clear());
  }

  /**
   * Streams and compiles the wasm `build`, then creates a viewer of the given size; each band
   * worker reached through `bandPorts` makes one from the same compiled module once the first
   * frame is drawn, and joins the drawing once it has (those that fail to start are left out).
   */
  static async create(canvas: Canvas, width: number, height: number, build: WasmBuild, bandPorts: readonly MessagePort[] = [], look: FirstLook = EVERY_LOOK[0]!): Promise<RenderCore> {
    const wasm = await loadWasm(build);
    const readyAt = performance.now();
    const bands = bandPorts.length ? BandWorkers.start(bandPorts, build, wasm.module, width, height, look) : null;
    const context = isOffscreen(canvas) ? canvas.getContext('2d', { alpha: false }) : canvas.getContext('2d', { alpha: false });
    if (!context) throw new Error('This browser cannot draw on a 2D canvas.');
    const draft = draftSize(wasm, width, height);
    const viewer = new wasm.glue.Viewer(...draft);
    // Each new frame of the contraction goes on screen before its bellies' volumes are measured
    // (most of what posing it costs), and its report after (draw).
    viewer.setVolumesLater(true);
    [canvas.width, canvas.height] = draft;
    return new RenderCore(wasm, readyAt, [width, height], draft, viewer, canvas, context, bands, look);
  }

  setState(state: Readonly<ViewState>): void {
    const hidden = effectiveHidden(state, this.#parts);
    const json = toViewParams(state, this.#fit, hidden);
    const draft = this.#readyAt !== null && state.depth > FIRST_FRAME_DEPTH;
    // The first frame is posed without its volumes, measured once it is on screen (draw).
    if (this.#readyAt !== null) this.#viewer.setVolumes(false);
    this.#setParams(draft ? toViewParams({ ...state, depth: FIRST_FRAME_DEPTH }, this.#fit, hidden) : json);
    this.#deferred = draft ? json : null;
  }

  #setParams(json: string): void {
    const began = performance.now();
    try {
      // Sent first, so that the band workers pose the new frame while this one does, not after
      // it. A value this viewer refuses, theirs refuse too, and all keep the parameters they had.
      this.#bands?.mirror({ op: 'params', json });
      this.#viewer.setParams(json);
      this.#posedAhead ||= this.#viewer.tookPoseAhead();
    } finally {
      this.#poseMs += performance.now() - began;
    }
  }

  /**
   * Sizes the image. The canvas keeps its frame, stretched to its CSS box, until the next frame
   * is put: sizing a canvas clears it.
   */
  resize(width: number, height: number): void {
    if (width === this.#size[0] && height === this.#size[1]) return;
    this.#size = [width, height];
    this.#bands?.mirror({ op: 'resize', width, height });
    this.#sizeViewer();
  }

  /** Sizes the viewer for the next frame: the image's size, or the draft's until the first frame is drawn. */
  #sizeViewer(): void {
    const [width, height] = this.#readyAt === null ? this.#size : draftSize(this.#wasm, ...this.#size);
    if (width === this.#viewerSize[0] && height === this.#viewerSize[1]) return;
    this.#viewerSize = [width, height];
    this.#viewer.resize(width, height);
    this.#image = null;
    this.#onCanvas.clear();
  }

  usePreset(id: string): OpenedModel {
    const opened = this.#opened(this.#viewer.usePreset(id));
    this.#bands?.mirror({ op: 'preset', preset: id });
    this.#source = null;
    return opened;
  }

  loadFile(name: string, bytes: Uint8Array, contracted: boolean, units: MeshUnits): OpenedModel {
    if (contracted) {
      const opened = this.#opened(this.#viewer.loadContracted(name, bytes));
      this.#bands?.mirror({ op: 'contracted', name, bytes });
      if (this.#source) this.#source.contracted = [name, bytes];
      return opened;
    }
    const opened = this.#opened(this.#viewer.loadFile(name, bytes, units));
    this.#bands?.mirror({ op: 'file', name, bytes, units });
    this.#source = opened.summary.units ? { file: [name, bytes], contracted: null } : null;
    return opened;
  }

  rereadIn(units: MeshUnits): OpenedModel | null {
    const source = this.#source;
    if (!source) return null;
    const opened = this.#opened(this.#viewer.loadFile(...source.file, units));
    this.#bands?.mirror({ op: 'file', name: source.file[0], bytes: source.file[1], units });
    if (!source.contracted) return opened;
    try {
      const [name, bytes] = source.contracted;
      const withContracted = this.#opened(this.#viewer.loadContracted(name, bytes));
      this.#bands?.mirror({ op: 'contracted', name, bytes });
      return withContracted;
    } catch (error) {
      source.contracted = null;
      throw error;
    }
  }

  #opened(json: string): OpenedModel {
    const summary = JSON.parse(json) as ModelSummary;
    this.#fit = summary.view;
    this.#parts = summary.parts;
    this.#model++;
    return { summary, serial: this.#model };
  }

  /**
   * The curves of model `serial` against its hinge's angle, if it is still open. Curves the
   * viewer cannot compute (a muscle's path failing at some angle) leave the model open without
   * the plot, rather than failing an open that has happened.
   */
  momentCurves(serial: number): MomentCurves | null {
    if (serial !== this.#model) return null;
    try {
      return readMomentCurves(this.#viewer.momentCurves(CURVE_STEP_DEGREES));
    } catch {
      return null;
    }
  }

  async draw(preview: boolean, poseAhead: number | null = null): Promise<FrameReport> {
    if (this.#deferred !== null && this.#readyAt === null) {
      // The frame after the first, in a task of its own, so that the first is on screen meanwhile.
      const json = this.#deferred;
      this.#deferred = null;
      this.#setParams(json);
    }
    // The frame shows the parameters taken since the last: what posing them took is its time too.
    const [poseMs, posedAhead] = [this.#poseMs, this.#posedAhead];
    this.#poseMs = 0;
    this.#posedAhead = false;
    const started = performance.now();
    this.#sizeViewer();
    const viewer = this.#viewer;
    // The first frame, a draft, is the render worker's alone: the band workers start once it is
    // drawn, as the cores have the page to build meanwhile.
    // Who drew which rows of the frame on the canvas: each worker's viewer says what changed
    // since its own last frame, which the canvas shows only where that worker drew the same rows.
    const onCanvas = this.#onCanvas;
    this.#onCanvas = new Set();
    const drewThere = (worker: number, first: number, rows: number) => onCanvas.has(drewRows(worker, first, rows));
    const bands = this.#bands && this.#bands.count > 1 && this.#readyAt === null ? this.#bands.request(preview, viewer.height(), drewThere) : null;
    const [first, rows] = bands?.own ?? [0, viewer.height()];
    if (viewer.bandFirst() !== first || viewer.bandRows() !== rows) {
      viewer.setBand(first, rows);
      this.#image = null;
    }
    const renderStarted = performance.now();
    if (preview) viewer.renderPreview();
    else viewer.render();
    const ownMs = performance.now() - renderStarted;
    // A resize or a new band of its own leaves no rows it drew on the canvas, so it puts all.
    const own = takeChanged(viewer, !drewThere(0, first, rows));
    // Sizing the canvas clears it: then every band goes on it in the same task, once all have
    // landed, so that the page never shows the others' rows blank.
    const fits = this.#canvasFits();
    if (fits) this.#put(this.#frameImage(), first, own);
    const drawn = new Set([drewRows(0, first, rows)]);
    const landed = bands ? await Promise.all(bands.others) : [];
    if (!fits) {
      this.#sizeCanvas();
      this.#put(this.#frameImage(), first, own);
    }
    const width = viewer.width();
    for (const band of landed) {
      const pixels = new Uint8ClampedArray(band.pixels, 0, width * band.rows * 4);
      this.#put(new ImageData(pixels, width, band.rows), band.first, band.changed);
      drawn.add(drewRows(band.worker, band.first, band.rows));
      this.#bands?.recycle(band);
    }
    this.#onCanvas = drawn;
    if (landed.length) this.#bands?.balance(ownMs, landed, viewer.rowTriangles());
    const done = performance.now();
    const startupMs = this.#readyAt === null ? null : done - this.#readyAt;
    if (this.#readyAt !== null) {
      this.#readyAt = null;
      this.#bands?.begin();
    }
    // What the frame's bellies enclose is measured in a task after the one that drew it, which
    // puts it on screen, and before its report: the readouts never show a frame without them.
    // For the first frame, most of what posing it cost was that code's first run; for the
    // others, 4–13 ms of posing a new frame of the arm in the page on two cores, against 2–3
    // without. An orbit poses nothing, and waits for nothing.
    // Where the page asks, after a step, the frame the next one is likely to ask for (the same
    // step again, past an end as the page's playback goes on there) is posed ahead then too, by
    // every worker at once, so that a step taken as soon as the page has this report finds it
    // posed (its volumes are measured between calls, the CallQueue's idle work).
    const due = startupMs !== null || viewer.volumesDue();
    if (due || poseAhead !== null) {
      await nextTask();
      if (due) viewer.measureVolumes();
      if (poseAhead !== null) {
        this.#bands?.mirror({ op: 'poseAhead', frame: poseAhead });
        viewer.poseAhead(poseAhead);
      }
    }
    return {
      ms: poseMs + done - started,
      poseMs,
      posedAhead,
      workers: bands ? bands.others.length + 1 : 1,
      startupMs,
      triangles: this.#viewer.trianglesInFrame(),
      readouts: JSON.parse(this.#viewer.readouts()) as MuscleReadout[],
      joints: JSON.parse(this.#viewer.joints()) as Joint[],
      netMoment: finiteOrNull(this.#viewer.netMoment()),
      view: this.#view(),
      model: this.#model,
      anchors: this.#viewer.labelAnchors(),
    };
  }

  async pick(x: number, y: number, width: number, height: number): Promise<number> {
    // The page's frame may be the draft while the viewer has drawn the next at the canvas's size.
    const [drawnX, drawnY] = [(x * this.#viewer.width()) / width, (y * this.#viewer.height()) / height];
    return (await this.#bands?.pick(drawnX, Math.floor(drawnY))) ?? this.#viewer.pick(drawnX, drawnY);
  }

  thumbnail(frame: number, width: number, height: number): Thumbnail {
    this.#viewer.renderThumbnail(frame, width, height);
    const view = new Uint8ClampedArray(this.#wasm.memory.buffer, this.#viewer.thumbnailPtr(), width * height * 4);
    return { width, height, pixels: view.slice().buffer };
  }

  snapshot(type: string): Promise<Blob> {
    const canvas = this.#canvas;
    if (isOffscreen(canvas)) return canvas.convertToBlob({ type });
    return new Promise((resolve, reject) =>
      canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the canvas could not be encoded'))), type),
    );
  }

  async capture(): Promise<ImageBitmap> {
    await this.draw(false);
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
    return { matrix: both.slice(0, 16), inverse: both.slice(16), width: this.#viewer.width(), height: this.#viewer.height(), fit: this.#fit };
  }

  /** Whether the canvas is the size of the viewer's frame. */
  #canvasFits(): boolean {
    return this.#canvas.width === this.#viewer.width() && this.#canvas.height === this.#viewer.height();
  }

  /** Sizes the canvas as the frame about to be put, which a resize left to it. */
  #sizeCanvas(): void {
    const [canvas, viewer] = [this.#canvas, this.#viewer];
    if (canvas.width !== viewer.width()) canvas.width = viewer.width();
    if (canvas.height !== viewer.height()) canvas.height = viewer.height();
  }

  /** Puts the rectangle `changed` of `image` (rows from `first` of the frame) on the canvas, which keeps the rest. */
  #put(image: ImageData, first: number, [x, y, width, height]: Changed): void {
    if (width > 0 && height > 0) this.#context.putImageData(image, 0, first, x, y, width, height);
  }

  /**
   * Compiles the drawing code the first frames (which look like `look`) need, in a worker of its
   * own, while the page builds itself. The band workers wait for the first frame
   * ([BandWorkers.begin]) and compile every look then.
   */
  warmUp(): void {
    warmUp(this.#wasm, [this.#look]);
  }

  /**
   * One slice of the work ahead of need that the viewer can do between frames: the clearing
   * ahead (`Viewer.settle`), then measuring the volumes of the frame posed ahead
   * (`Viewer.measureAhead`); says whether any is left. For the CallQueue's idle work.
   */
  settle(): boolean {
    return this.#viewer.settle(SETTLE_GROUPS) || this.#viewer.measureAhead();
  }

  #frameImage(): ImageData {
    const width = this.#viewer.width();
    const height = this.#viewer.bandRows();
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
  readonly #core: Renderer;
  readonly #idle: IdleWork | null;
  #tail: Promise<unknown> = Promise.resolve();

  /**
   * `idleSlice`, if given, does a slice of work ahead of need and says whether any is left: it
   * runs between calls, a slice a task (`schedule`'s; by default each in a task of its own),
   * never during one (IdleWork).
   */
  constructor(core: Renderer, idleSlice: (() => boolean) | null = null, schedule?: Schedule) {
    this.#core = core;
    this.#idle = idleSlice ? new IdleWork(idleSlice, schedule) : null;
  }

  run<M extends Method>(method: M, args: Args<M>): Promise<Result<M>> {
    // `method` names one of the core's methods and `args` are its parameters, as `Args` says.
    const call = this.#core[method] as unknown as (...args: Args<M>) => Result<M> | Promise<Result<M>>;
    this.#idle?.begin();
    const result = this.#tail.then(() => call.apply(this.#core, args));
    this.#tail = result.catch(() => undefined).then(() => this.#idle?.end());
    return result;
  }
}
