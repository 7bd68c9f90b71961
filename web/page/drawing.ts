// Drawing the view: one frame at a time, started on an animation frame, showing the latest state
// however many changes arrived while the previous one rendered. While the user drags or plays, a
// slow antialiased frame is previewed without antialiasing and refined once the changes stop.
//
// Everything that describes a frame is written when that frame arrives, in one go: the stats
// line, the canvas's description (naming the selection), the readouts, what the page says of a
// model just opened (`showModel`), and then what listens for frames (the labels, the embedding
// API). So the words and the numbers on screen always describe the same model.
//
// The page's first frame is a preview, refined at once: a new visitor sees the model as soon as
// it can be drawn (without antialiasing, and the renderer draws it with shallower bellies), and
// the full frame follows. The stats line's tooltip, and `data-first-frame-ms`,
// say how long after the wasm module was ready that first image came.
//
// For browser tests the body says what has been drawn: `data-frames` counts full-quality frames,
// `data-models` is the serial of the model the last of them showed (it grows with every model
// opened), `data-draw-pending` is present while a full-quality frame of the latest state is
// still to come, and `data-poses-ahead` counts the frames whose frame of the contraction was
// posed ahead of them.

import type { Engine } from '../engine';
import { FrameScheduler } from '../frame-scheduler';
import { frameAfter } from '../player';
import type { Translate } from '../i18n';
import type { FrameReport, MomentCurves, OpenedModel } from '../render-protocol';
import { LIMITS, type Store, type ViewState } from '../state';
import type { ModelParts } from './parts';
import { ReadoutsView, type ShownModel } from './readouts';

/** While changes keep coming this recently, slow antialiased frames are previewed without it. */
const PREVIEW_MS = 200;
/**
 * A full frame slower than this is worth previewing while the user interacts. What counts is a
 * full frame drawn from scratch: one right after a preview of the same state only refines it
 * (the renderer multisamples the edges the preview shows), and costs the preview and itself.
 */
const SLOW_FRAME_MS = 12;
const MAX_DEVICE_PIXEL_RATIO = 2;
const FORCE_CURVE_SAMPLES = 121;

/**
 * The frame size in pixels for a canvas of `width`×`height` CSS pixels: at most two pixels to a
 * CSS pixel, and scaled down, keeping its shape, to the largest frame the core draws (which would
 * otherwise clamp it, and be asked to resize again with every call).
 */
export function frameSize(width: number, height: number, devicePixelRatio: number): [number, number] {
  const ratio = Math.min(devicePixelRatio || 1, MAX_DEVICE_PIXEL_RATIO);
  const scale = Math.min(1, LIMITS.frameSize.max / Math.max(width * ratio, height * ratio));
  return [Math.max(1, Math.round(width * ratio * scale)), Math.max(1, Math.round(height * ratio * scale))];
}

/** The frame size for `canvas` as laid out now. */
export function canvasFrameSize(canvas: HTMLCanvasElement): [number, number] {
  return frameSize(canvas.clientWidth, canvas.clientHeight, window.devicePixelRatio);
}

/** The canvas's description for screen readers: the model, how contracted, which frame, and what is selected. */
function describe(state: Readonly<ViewState>, modelName: string, parts: ModelParts, t: Translate): string {
  const degree = Math.round(state.degree * (state.frame / (state.frames - 1)) * 100);
  const contraction =
    degree === 0
      ? t('relaxed')
      : state.type === 'isotonic'
        ? t('contractedIsotonic', { degree })
        : t('contractedIsometric', { degree });
  const described = t('describe', { model: modelName, state: contraction, frame: state.frame + 1, frames: state.frames });
  const selected = parts.byName(state.select);
  return selected ? `${described} ${t('describeSelected', { part: parts.text(selected).name })}` : described;
}

/**
 * A preview drawn: how long the renderer took (its posing counted), when its work began (its state
 * sent, which the renderer poses as it comes, or the frame asked for, whichever came first) and
 * when the page had it shown.
 */
export interface PreviewTimes {
  ms: number;
  began: number;
  shown: number;
}

/**
 * The stats line's figure for a full frame that took `ms`: the time from the input stopping (at
 * `inputStopped`) to the final image, all passes included. A full frame that refined the
 * `previewed` frame before it (the renderer multisamples the edges the preview shows, over it)
 * counts what the preview took after the input stopped: all of it when the preview showed a
 * change made at once (a step of the frame, a key press let go meanwhile), none when a drag was
 * released after its last preview was shown.
 */
export function stillMs(ms: number, previewed: PreviewTimes | null, inputStopped: number): number {
  if (!previewed) return ms;
  const after = previewed.shown - Math.max(previewed.began, inputStopped);
  return ms + Math.min(previewed.ms, Math.max(0, after));
}

/** A model opened: its serial, name and curves against its joint's angle, and what to do when a frame first shows it. */
export interface OpeningModel {
  serial: number;
  name: string;
  curves: MomentCurves | null;
  onShown(): void;
}

/**
 * Which model is on screen. Every frame reports the serial of the model it shows; a model the
 * page opened is on screen from the first frame reporting its serial (or a later one), and not
 * before, however its opening and the frames in flight interleave.
 */
export class ModelOnScreen {
  /** The model the last frame showed: its serial, and the name and curves of the latest opened up to it. */
  #shown: { serial: number } & ShownModel = { serial: 0, name: '', curves: null };
  /** Models opened and not yet drawn, oldest first. */
  #opening: OpeningModel[] = [];

  /** The name of the model on screen. */
  get name(): string {
    return this.#shown.name;
  }

  /** The model on screen: its name and curves. */
  get shown(): ShownModel {
    const { name, curves } = this.#shown;
    return { name, curves };
  }

  /** Notes a model just opened; true when a frame has shown it already, false until one does. */
  opened(model: OpeningModel): boolean {
    if (this.#shown.serial < model.serial) {
      this.#opening.push(model);
      return false;
    }
    if (this.#shown.serial === model.serial) this.#shown = { serial: model.serial, name: model.name, curves: model.curves };
    return true;
  }

  /** Gives model `serial` its curves; true when it is the one on screen. */
  curvesCame(serial: number, curves: MomentCurves): boolean {
    for (const model of this.#opening) if (model.serial === serial) model.curves = curves;
    if (this.#shown.serial !== serial) return false;
    this.#shown = { ...this.#shown, curves };
    return true;
  }

  /** Notes a frame showing model `serial`; returns the opened models it shows for the first time. */
  drawn(serial: number): OpeningModel[] {
    const shown = this.#opening.filter((model) => model.serial <= serial);
    this.#opening = this.#opening.filter((model) => model.serial > serial);
    const latest = shown.at(-1) ?? this.#shown;
    this.#shown = { serial, name: latest.name, curves: latest.curves };
    return shown;
  }
}

/**
 * When to ask for an opened model's moment curves: once a frame has shown the model, but not
 * after the page's first frame, a draft. Computing the curves takes the renderer about as long
 * as a frame, and the full frame that replaces the draft comes first.
 */
export class CurvesDue {
  /** Models opened whose curves have not been asked for, by serial. */
  #due: number[] = [];
  #pastFirst = false;

  /** Notes model `serial` opened (`drawn`: a frame has shown it already); returns the serials to ask for now. */
  opened(serial: number, drawn: boolean): number[] {
    this.#due.push(serial);
    return drawn && this.#pastFirst ? this.#take(serial) : [];
  }

  /** Notes a frame showing model `serial` drawn (`first`: the page's first); returns the serials to ask for now. */
  drawn(serial: number, first: boolean): number[] {
    if (first) {
      this.#pastFirst = true;
      return [];
    }
    return this.#take(serial);
  }

  #take(serial: number): number[] {
    const due = this.#due.filter((s) => s <= serial);
    this.#due = this.#due.filter((s) => s > serial);
    return due;
  }
}

export interface DrawingOptions {
  engine: Engine;
  store: Store;
  t: Translate;
  canvas: HTMLCanvasElement;
  /** The statistics line over the view. */
  stats: HTMLElement;
  /** The frame size the engine was created with. */
  size: [number, number];
  /** The parts of the model, to name the selection. */
  parts: ModelParts;
  onError(error: unknown): void;
}

/** Hears of every frame drawn: the frame shown, whether it was a preview, and what the renderer reported. */
export type DrawListener = (frame: number, preview: boolean, report: FrameReport) => void;

export class Drawing {
  /** The readouts of the frame shown, for the readouts panel. */
  readonly readouts: ReadoutsView;
  readonly #engine: Engine;
  readonly #store: Store;
  readonly #t: Translate;
  readonly #canvas: HTMLCanvasElement;
  readonly #stats: HTMLElement;
  readonly #buildName: string;
  readonly #scheduler: FrameScheduler;
  readonly #parts: ModelParts;
  readonly #listeners: DrawListener[] = [];
  #size: [number, number];
  #suspended = false;
  #lastChange = 0;
  /**
   * When the input last stopped: a change of the state (each is an input done), or a drag
   * released or a key let go (settle).
   */
  #inputStopped = 0;
  /** When the engine was last sent a state, which it poses as it comes, before the frame showing it. */
  #stateSent = 0;
  #lastFullMs = 0;
  /**
   * The state the last frame previewed, how long that took, and when it began and was shown;
   * null after a full frame.
   */
  #previewed: ({ state: Readonly<ViewState> } & PreviewTimes) | null = null;
  #refine = 0;
  /** How many frames have been asked for, so a frame knows whether a later one is due. */
  #requests = 0;
  #fullFrames = 0;
  /** Full frames drawn right after a preview of their state, which refined it. */
  #refinedFrames = 0;
  /** Previews drawn. */
  #previews = 0;
  /** Frames whose frame of the contraction was posed ahead of them (FrameReport.posedAhead). */
  #posesAhead = 0;
  /**
   * The frame of the contraction the last frame drawn showed (null before the first), the last
   * step from one such frame to another (0 before one), and whether the frame that step taken
   * again shows is still to be posed ahead (once a step, not again after an orbit).
   */
  #contraction: { frame: number | null; step: number; due: boolean } = { frame: null, step: 0, due: false };
  /** Frames of any kind asked of the engine. */
  #frames = 0;
  /** The last frame described, to show its readouts again when curves come. */
  #lastFrame: FrameReport | null = null;
  /** The first frame, asked for before the drawing started; null once shown. */
  #firstFrame: Promise<FrameReport> | null = null;
  readonly #model = new ModelOnScreen();
  readonly #curvesDue = new CurvesDue();

  private constructor(o: DrawingOptions, readouts: ReadoutsView) {
    this.readouts = readouts;
    this.#engine = o.engine;
    this.#store = o.store;
    this.#t = o.t;
    this.#canvas = o.canvas;
    this.#stats = o.stats;
    this.#size = o.size;
    this.#parts = o.parts;
    this.#buildName = o.t(o.engine.build === 'simd128' ? 'buildSimd128' : 'buildScalar');
    this.#scheduler = new FrameScheduler(() => this.#draw(), o.onError);
  }

  /** Draws `store`'s state with `engine`, once `start` is called; fetches the force curve first. */
  static async create(o: DrawingOptions): Promise<Drawing> {
    const curve = await o.engine.forceCurve(FORCE_CURVE_SAMPLES);
    return new Drawing(o, new ReadoutsView(curve, o.t));
  }

  /**
   * Sends the state and asks for the first frame, then follows the state and the canvas's size.
   * `firstFrame`, a preview the page asked for before it was built, is shown as the first frame.
   * Called once the first model is open, so that no frame is asked for before the renderer has a
   * state to show. It follows the state after every other part of the page, as they may open a
   * model for the change (a preset), which the engine then sends the state after.
   */
  start(firstFrame?: Promise<FrameReport>): void {
    this.#firstFrame = firstFrame ?? null;
    this.#stateSent = performance.now();
    this.#engine.setState(this.#store.state);
    this.#store.subscribe((state) => {
      this.#lastChange = performance.now();
      this.#inputStopped = this.#lastChange;
      this.#stateSent = this.#lastChange;
      this.#engine.setState(state);
      if (!this.#suspended) this.request();
    });
    new ResizeObserver(() => this.#fitCanvas()).observe(this.#canvas);
    this.request();
  }

  /** Asks for a frame of the latest state; `after` runs once a frame started after this call is drawn. */
  request(after?: () => void): void {
    this.#requests++;
    document.body.dataset.drawPending = '';
    this.#scheduler.request(after);
  }

  /**
   * The input moving the view has stopped (a drag released, a key let go): the frame after a
   * preview comes at full quality at once, not once no change has come for PREVIEW_MS.
   */
  settle(): void {
    this.#lastChange = -Infinity;
    this.#inputStopped = performance.now();
    if (this.#refine === 0) return;
    clearTimeout(this.#refine);
    this.#refine = 0;
    this.request();
  }

  /** Resolves when no frame is drawing or due, or after `timeoutMs` at the latest. */
  whenIdle(timeoutMs: number): Promise<void> {
    return this.#scheduler.whenIdle(timeoutMs);
  }

  /** Calls `listener` after every frame drawn. */
  onDraw(listener: DrawListener): void {
    this.#listeners.push(listener);
  }

  /** Stops asking for frames when the state changes (a video's captures draw them) until `resume`. */
  suspend(): void {
    this.#suspended = true;
  }

  resume(): void {
    this.#suspended = false;
  }

  /**
   * Runs `onShown`, which says what the page opened, when the first frame of `opened` is drawn,
   * together with that frame's readouts; at once if such a frame has been drawn already.
   */
  showModel(opened: OpenedModel, onShown: () => void): void {
    const drawn = this.#model.opened({ serial: opened.serial, name: opened.summary.name, curves: null, onShown });
    if (drawn) onShown();
    this.#askCurves(this.#curvesDue.opened(opened.serial, drawn));
  }

  /** Asks for the curves of models `serials`, and shows them when they come. */
  #askCurves(serials: number[]): void {
    for (const serial of serials) {
      this.#engine.momentCurves(serial).then(
        (curves) => {
          if (curves && this.#model.curvesCame(serial, curves) && this.#lastFrame) {
            this.readouts.show(this.#lastFrame, this.#model.shown, this.#store.state.select);
          }
        },
        () => undefined,
      );
    }
  }

  async #draw(): Promise<void> {
    const state = this.#store.state;
    const requests = this.#requests;
    const first = this.#frames++ === 0;
    const busy = state.play || performance.now() - this.#lastChange < PREVIEW_MS;
    const preview = first || (state.aa && busy && this.#lastFullMs > SLOW_FRAME_MS);
    const primed = first ? this.#firstFrame : null;
    this.#firstFrame = null;
    const marks = document.body.dataset;
    marks.drawing = '';
    const began = Math.min(performance.now(), this.#stateSent);
    // The frame the same step again would show (past an end as playback goes on there) is posed
    // ahead once the step's last frame is drawn: while playing, every frame is; otherwise a still
    // follows its preview.
    const shown = this.#contraction;
    if (shown.frame !== null && shown.frame !== state.frame) [shown.step, shown.due] = [state.frame - shown.frame, true];
    shown.frame = state.frame;
    const ahead = shown.due && (!preview || state.play) ? frameAfter(state.frame, shown.step, state.frames, state.loop) : null;
    if (ahead !== null) shown.due = false;
    const frame = await (primed ?? this.#engine.draw(preview, ahead)).finally(() => delete marks.drawing);
    // A full frame of the state just previewed refined the preview: from scratch it would have
    // cost both (markFull), and the stats line counts what of the preview came after the input
    // stopped (stillMs).
    const previewed = !preview && this.#previewed?.state === state ? this.#previewed : null;
    this.#previewed = preview ? { state, ms: frame.ms, began, shown: performance.now() } : null;
    this.#describe(state, frame, preview ? frame.ms : stillMs(frame.ms, previewed, this.#inputStopped));
    this.#askCurves(this.#curvesDue.drawn(frame.model, first));
    clearTimeout(this.#refine);
    this.#refine = 0;
    if (first) {
      this.request();
    } else if (preview && !state.play) {
      // The frame at full quality, once no change has come for PREVIEW_MS (at once when the
      // input has settled since); while playing, the player asks for every frame.
      const wait = Math.max(0, this.#lastChange + PREVIEW_MS - performance.now());
      this.#refine = window.setTimeout(() => {
        this.#refine = 0;
        this.request();
      }, wait);
    }
    // What taking the last parameters cost (posing a new frame of the contraction), which the
    // figure of the frame that took them counts; a still refining its preview took none.
    if (frame.poseMs > 0) document.body.dataset.poseMs = frame.poseMs.toFixed(1);
    if (frame.posedAhead) document.body.dataset.posesAhead = String(++this.#posesAhead);
    if (preview) {
      document.body.dataset.previews = String(++this.#previews);
      // The renderer's time for the preview, which a still refining it is measured against.
      document.body.dataset.previewMs = frame.ms.toFixed(1);
    }
    if (!preview) this.#markFull(frame, requests, previewed);
    for (const listener of this.#listeners) listener(state.frame, preview, frame);
  }

  /** Writes everything that describes the frame just drawn, and what the page says of its model. */
  #describe(state: Readonly<ViewState>, frame: FrameReport, ms: number): void {
    const shown = this.#model.drawn(frame.model);
    const t = this.#t;
    const name = this.#model.name;
    this.#stats.textContent = t('trianglesMs', {
      triangles: frame.triangles.toLocaleString(),
      ms: ms.toFixed(1),
      workers: frame.workers,
      build: this.#buildName,
    });
    if (frame.startupMs !== null) {
      const ms = frame.startupMs.toFixed(0);
      this.#stats.title = t('firstFrame', { ms, width: frame.view?.width ?? 0, height: frame.view?.height ?? 0 });
      document.body.dataset.firstFrameMs = ms;
    }
    this.#canvas.setAttribute('aria-label', describe(state, name, this.#parts, t));
    this.readouts.show(frame, this.#model.shown, state.select);
    this.#lastFrame = frame;
    for (const model of shown) model.onShown();
  }

  #markFull(frame: FrameReport, requests: number, refined: PreviewTimes | null): void {
    this.#lastFullMs = frame.ms + (refined?.ms ?? 0);
    this.#fullFrames++;
    const marks = document.body.dataset;
    marks.frames = String(this.#fullFrames);
    if (refined) marks.refined = String(++this.#refinedFrames);
    marks.models = String(frame.model);
    if (this.#requests === requests) delete marks.drawPending;
  }

  // The renderer sizes the canvas's bitmap (the page may no longer own it); this only says when.
  #fitCanvas(): void {
    const next = canvasFrameSize(this.#canvas);
    if (next[0] === this.#size[0] && next[1] === this.#size[1]) return;
    this.#size = next;
    this.#engine.resize(...next);
    this.request();
  }
}
