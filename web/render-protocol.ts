// What the page and its renderer say to each other. The renderer (`RenderCore`) runs in a module
// worker when the browser can hand it the canvas, else on the main thread; either way the page
// reaches it only through these messages' shapes, so both paths behave the same.

import type { RenderCore } from './render-core';
import type { Camera } from './state';
import type { WasmBuild } from './wasm-build';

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
  /** The unit a mesh file was read in (a guess resolved); null for presets and Myomorph models. */
  units: 'm' | 'cm' | 'mm' | null;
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
}

/** What drawing one frame reports back. */
export interface FrameReport {
  /** How long the render took, in milliseconds, not counting the hand-over. */
  ms: number;
  triangles: number;
  readouts: MuscleReadout[];
  /** Null until the viewer has parameters. */
  view: FrameView | null;
}

/** RGBA pixels of a filmstrip thumbnail, in a buffer of its own so that it can be transferred. */
export interface Thumbnail {
  width: number;
  height: number;
  pixels: ArrayBuffer;
}

/** The renderer's calls: every public method of `RenderCore`. */
export type Method = 'setState' | 'resize' | 'usePreset' | 'loadFile' | 'rereadIn' | 'draw' | 'thumbnail' | 'snapshot' | 'capture' | 'forceCurve';
export type Args<M extends Method> = Parameters<RenderCore[M]>;
export type Result<M extends Method> = Awaited<ReturnType<RenderCore[M]>>;

/**
 * Main thread to worker. `open` comes first and once, with the canvas the worker draws on and the
 * wasm build the page chose for this browser.
 */
export type ToWorker =
  | { type: 'open'; canvas: OffscreenCanvas; width: number; height: number; build: WasmBuild }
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

export function errorMessage(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

/** The buffers in a call's result that can move to the other thread instead of being copied. */
export function transferables(value: unknown): Transferable[] {
  if (typeof ImageBitmap !== 'undefined' && value instanceof ImageBitmap) return [value];
  if (typeof value === 'object' && value !== null && 'pixels' in value && value.pixels instanceof ArrayBuffer) return [value.pixels];
  return [];
}
