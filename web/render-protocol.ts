// What the page and its renderer say to each other. The renderer runs in a module worker when the
// browser can hand it the canvas, else on the main thread; either way the page reaches it only
// through the `Renderer` contract declared here, so both paths behave the same. `render-core.ts`
// implements the contract, and the calls the messages carry (`Method`, `Args`, `Result`) are
// derived from this declaration, not from that implementation.

import type { FirstLook } from './warm-up';
import type { PartInfo } from './parts';
import type { Camera, MeshUnits, ViewState } from './state';
import type { WasmBuild } from './wasm-build';

/** One muscle in the frame drawn (`MuscleReadout` in the core's scene/readout.rs), in SI units. */
export interface MuscleReadout {
  name: string;
  /** The muscle's kind as the model format names it (`ellipsoid`, `bellies`, ...). */
  kind: string;
  /** The musculotendon length (m): origin to insertion, tendons included. */
  length: number;
  relaxedLength: number;
  /** The belly's length along its path (m). */
  bellyLength: number;
  relaxedBellyLength: number;
  /** What the bellies enclose together (m³), overlaps counted once. */
  volume: number;
  relaxedVolume: number;
  /** Fibre length over optimal fibre length. */
  fibreLength: number;
  /** The angle between fibres and tendon (rad). */
  pennation: number;
  /** Fibre velocity in optimal fibre lengths per second, negative shortening; 0 quasi-static. */
  velocity: number;
  excitation: number;
  activation: number;
  /** Newtons: the fibres' active and passive force along the tendon, and both together. */
  activeForce: number;
  passiveForce: number;
  force: number;
  /** The force at full activation and optimal fibre length (N). */
  maxForce: number;
  /** −dL/dθ about the hinge (m), positive flexing; null without a hinge. */
  momentArm: number | null;
  /** Force times moment arm (N·m), positive flexing; null without a hinge. */
  moment: number | null;
}

/** A hinge in the frame drawn: its name in the model and its angle (rad). */
export interface Joint {
  name: string;
  angle: number;
}

/** arm26's curves for one muscle, over `angles` (rad); a curve it lacks is empty. */
export interface ReferenceCurve {
  angles: number[];
  /** Newtons, metres and newton-metres. */
  force: number[];
  momentArm: number[];
  moment: number[];
  /** Where the curves come from, as the core names it; null when it does not say. */
  source: string | null;
}

/** One muscle over the hinge's range, at full activation and quasi-static; a curve it lacks is empty. */
export interface MomentCurve {
  name: string;
  /** Newtons, metres and newton-metres, over `MomentCurves.angles`. */
  force: number[];
  momentArm: number[];
  moment: number[];
  /** Over optimal fibre length. */
  fibreLength: number[];
  /** OpenSim arm26's curves for a muscle of one of its names, else null. */
  reference: ReferenceCurve | null;
}

/** Every muscle's force and moment against the hinge's angle (moment-curves.ts reads them). */
export interface MomentCurves {
  /** The hinge's name in the model. */
  joint: string;
  /** The angles sampled (rad), increasing, over the hinge's whole range. */
  angles: number[];
  muscles: MomentCurve[];
  /** The muscles' moments together (N·m), over `angles`. */
  netMoment: number[];
}

/** What the core viewer says of the model it opened (`ModelSummary` in viewer.rs). */
export interface ModelSummary {
  name: string;
  muscles: number;
  /**
   * Open meshes of an uploaded file, shown as they are: without a closed surface they have no
   * volume to keep, so they do not contract.
   */
  surfaces: number;
  triangles: number;
  /** The camera that frames the relaxed model side-on. */
  view: Camera;
  /** The unit a mesh file was read in (a guess resolved); null for presets and Myomorph models. */
  units: 'm' | 'cm' | 'mm' | null;
  /**
   * Where the relaxed model is smaller than the view frames whole (2 mm), about how far across it
   * is (m); null otherwise. It shows small, and the status line says why.
   */
  small: number | null;
  /** Muscles in model order, then bones, then surfaces; a part's index is its id in `pick` and `anchors`. */
  parts: PartInfo[];
}

/** A model the renderer has opened. */
export interface OpenedModel {
  summary: ModelSummary;
  /**
   * Its number: each model the renderer opens gets the next one, and every frame reports the
   * number of the model it shows, so the page knows when a model it opened is on screen.
   */
  serial: number;
}

/** Samples of the normalised Hill force-length curves, for the plot. */
export interface ForceCurve {
  length: Float64Array;
  active: Float64Array;
  passive: Float64Array;
}

/** The camera of a drawn frame: what the main thread needs to project points onto it. */
export interface FrameView {
  /** Column-major view-projection matrix, as the core viewer's `project` uses it. */
  matrix: Float64Array;
  /** Its inverse, for unprojecting. */
  inverse: Float64Array;
  width: number;
  height: number;
  /**
   * The camera framing the model drawn, which a state without a camera of its own is shown with
   * (the renderer keeps it; the page learns it here, with the frame it moves the camera in).
   */
  fit: Camera;
}

/** What drawing one frame reports back. */
export interface FrameReport {
  /**
   * How long the frame took, in milliseconds: `poseMs`, then from the call to every band on the
   * canvas, with the band workers' hand-over, not counting the reply to the page.
   */
  ms: number;
  /**
   * Of `ms`, what the render worker spent taking the parameters the frame shows, since the frame
   * before it: posing a new frame of the contraction (the band workers pose it meanwhile), next
   * to nothing for a change of the camera.
   */
  poseMs: number;
  /**
   * Whether the frame of the contraction it shows was posed ahead of it, after the last step's
   * last frame, and this step was that step again (Viewer.poseAhead): then `poseMs` is next to
   * nothing.
   */
  posedAhead: boolean;
  /** How many workers drew the frame: the render worker and its band workers, or 1. */
  workers: number;
  /**
   * For the first frame the renderer draws, the milliseconds from its wasm module being ready
   * (compiled and instantiated) to that frame on the canvas; null for every later frame.
   */
  startupMs: number | null;
  /** Triangles drawn: each part at the level of detail its size on screen gave it, hidden parts left out. */
  triangles: number;
  readouts: MuscleReadout[];
  /** The model's hinges (its elbow), empty without one. */
  joints: Joint[];
  /** The muscles' moments about the hinge together (N·m, positive flexing); null without a hinge. */
  netMoment: number | null;
  /** Null until the viewer has parameters. */
  view: FrameView | null;
  /** The serial of the model drawn (`OpenedModel.serial`); 0 before any. */
  model: number;
  /**
   * Where each part's label points, by part id: x, y in the frame's pixels, NaN, NaN for parts
   * without a label there (bones, surfaces, hidden parts, anchors out of the frame).
   */
  anchors: Float32Array;
}

/** RGBA pixels of a filmstrip thumbnail, in a buffer of its own so that it can be transferred. */
export interface Thumbnail {
  width: number;
  height: number;
  pixels: ArrayBuffer;
}

/**
 * The renderer: the wasm viewer and the canvas it draws on. Every call may throw (or reject) with
 * the viewer's message; a call that fails leaves the renderer as it was, except where it says.
 */
export interface Renderer {
  /**
   * Applies the state; the camera framing the current model stands in for a state without one.
   * Throws when the viewer refuses a value, keeping the state it had.
   */
  setState(state: Readonly<ViewState>): void;
  /** Sizes the frame (and the canvas's bitmap) in pixels; does nothing when the size is the same. */
  resize(width: number, height: number): void;
  /** Shows the built-in model `id`. */
  usePreset(id: string): OpenedModel;
  /**
   * Opens a model file (JSON, OBJ, glTF, GLB; a mesh's coordinates read in `units`), or with
   * `contracted` gives the current single-mesh model a contracted shape to morph to; the current
   * model stays when it fails.
   */
  loadFile(name: string, bytes: Uint8Array, contracted: boolean, units: MeshUnits): OpenedModel;
  /**
   * Reads the current model's mesh file, and its contracted shape, again in `units`; null when
   * the model did not come from a mesh file. When the contracted shape fails in the new units, the
   * mesh stays read in them without it.
   */
  rereadIn(units: MeshUnits): OpenedModel | null;
  /**
   * Renders the current state and draws it on the canvas. A preview skips antialiasing. The
   * first frame is a draft, its bellies at most 3 deep (the page previews it and asks again).
   * With `poseAhead`, a frame of the contraction (the one the page's next step is likely to ask
   * for: the same step taken again, past an end as playback goes on there, frameAfter), every
   * worker poses that frame once this one is drawn, before the report comes
   * (FrameReport.posedAhead says when a later frame took it). The page asks once a step.
   */
  draw(preview: boolean, poseAhead?: number | null): Promise<FrameReport>;
  /** Renders frame `frame` of the current contraction at a small size, into a buffer of its own. */
  thumbnail(frame: number, width: number, height: number): Thumbnail;
  /**
   * The id of the part drawn at pixel (x, y) of a frame `width` × `height` pixels, the one the
   * page shows, in the frame last drawn (the same view, which may have been drawn at another
   * size since: the first frame is a smaller draft); -1 for none.
   */
  pick(x: number, y: number, width: number, height: number): Promise<number>;
  /** The frame last drawn, encoded as `type` (a MIME type such as image/png). */
  snapshot(type: string): Promise<Blob>;
  /** Draws the current state at full quality and returns the frame, for the video recorder. */
  capture(): Promise<ImageBitmap>;
  /**
   * Force and moment against the hinge's angle of model `serial`, asked for apart from opening
   * it so that its first frame need not wait for them; null for a model without a hinge, for one
   * whose curves cannot be computed, and for one no longer open.
   */
  momentCurves(serial: number): MomentCurves | null;
  /** `samples` points (at least 2) of the normalised force-length curves, for the plot. */
  forceCurve(samples: number): ForceCurve;
}

/** The renderer's calls, by name: every method of `Renderer`. */
export type Method = keyof Renderer;
export type Args<M extends Method> = Parameters<Renderer[M]>;
export type Result<M extends Method> = Awaited<ReturnType<Renderer[M]>>;

/**
 * Main thread to worker. `open` comes first and once, with the canvas the worker draws on, the
 * wasm build the page chose for this browser, and a port to each band worker the page started
 * (band-protocol.ts).
 */
export type ToWorker =
  /** `look`: how the first frames will look, for the render worker to compile their drawing code while the page builds itself. */
  | { type: 'open'; canvas: OffscreenCanvas; width: number; height: number; build: WasmBuild; bands: MessagePort[]; look: FirstLook }
  | { type: 'call'; id: number; method: Method; args: unknown[] };

/**
 * Worker to main thread. `booted` says the module loaded (so it is safe to give the worker the
 * canvas); every `call` gets exactly one `reply` with its id.
 */
export type FromWorker =
  | { type: 'booted' }
  | { type: 'opened' }
  | { type: 'failed'; error: string }
  | { type: 'reply'; id: number; ok: true; value: unknown }
  | { type: 'reply'; id: number; ok: false; error: string };

/** The buffers in a call's result that can move to the other thread instead of being copied. */
export function transferables(value: unknown): Transferable[] {
  if (typeof ImageBitmap !== 'undefined' && value instanceof ImageBitmap) return [value];
  if (typeof value === 'object' && value !== null && 'pixels' in value && value.pixels instanceof ArrayBuffer) return [value.pixels];
  return [];
}
