// What the render worker says to its band workers, and what they answer. The render worker draws
// the first band of each frame itself and asks each band worker for one of the others; every band
// worker keeps a viewer with the same model, state and size as the render worker's, because the
// render worker sends it every change that succeeded there, in order, over a MessagePort of its
// own. The same wasm viewer given the same inputs draws the same pixels, so the stitched image is
// the one a single worker would draw.

import type { MeshUnits } from './state';
// The type only: the build that runs is loaded by wasm-build.ts.
import type { Viewer } from './pkg-simd128/myomorph_simd128.js';
import type { WasmBuild } from './wasm-build';
import type { FirstLook } from './warm-up';

/**
 * Render worker to band worker. `create` comes first and once, and `begin` once after it. `draw`
 * and `pick` carry an id that their answer repeats; the others change the viewer and are answered
 * when they fail (which the same change did not do in the render worker, so it means the two
 * have drifted), and a change of model (`preset`, `file`, `contracted`) with `opened` once it is
 * handled, so that the render worker draws without this worker while it opens a large file.
 * `params` alone comes before the render worker applies it, so both pose at once; a refusal is
 * silent here.
 */
export type ToBand =
  /**
   * `module`: the build, compiled once by the render worker for all (a module is shared, not
   * copied). `look`: how the first frames will look, whose drawing code it compiles first.
   */
  | { op: 'create'; build: WasmBuild; module: WebAssembly.Module; width: number; height: number; look: FirstLook }
  /**
   * The render worker has drawn its first frame: now instantiate the module and make the viewer.
   * Until then the worker only queues what it is sent, leaving the cores to the render worker's
   * first frame and the page building itself.
   */
  | { op: 'begin' }
  | { op: 'resize'; width: number; height: number }
  | { op: 'params'; json: string }
  /** After a step, pose ahead frame `frame`, the one the next step is likely to ask for, as the render worker does (`Viewer.poseAhead`). */
  | { op: 'poseAhead'; frame: number }
  | { op: 'preset'; preset: string }
  | { op: 'file'; name: string; bytes: Uint8Array; units: MeshUnits }
  | { op: 'contracted'; name: string; bytes: Uint8Array }
  /**
   * Draw rows `first` to `first + rows` of the image. `pixels` hands back the buffer of this worker's
   * previous band, for it to draw into again, so that drawing allocates nothing while the image
   * keeps its size, wherever the cuts move ([bandBuffer]). `whole`:
   * the canvas does not hold this worker's last frame in these rows (the bands moved), so all of
   * the band is needed, not only what changed since that frame.
   */
  | { op: 'draw'; id: number; preview: boolean; first: number; rows: number; whole: boolean; pixels: ArrayBuffer | null }
  | { op: 'pick'; id: number; x: number; y: number };

/** A rectangle of a frame or band, [x, y, width, height] in pixels; none when the width is 0. */
export type Changed = [number, number, number, number];

/**
 * What `viewer` drew anew in its last frame, in its own rows: what changed since the frame
 * before it (which it stops counting), or all of its band when `whole`.
 */
export function takeChanged(viewer: Viewer, whole: boolean): Changed {
  const [x = 0, y = 0, width = 0, height = 0] = viewer.takeChanged();
  return whole ? [0, 0, viewer.width(), viewer.bandRows()] : [x, y, width, height];
}

/** The changes of model, which a band worker answers with `opened`. */
export const MODEL_CHANGES: ReadonlySet<ToBand['op']> = new Set(['preset', 'file', 'contracted']);

/** Band worker to render worker. */
export type FromBand =
  | { op: 'ready' }
  | { op: 'failed'; error: string }
  /** A change of model ([MODEL_CHANGES]) is handled; if it failed, its `error` came first. */
  | { op: 'opened' }
  /**
   * `ms`: how long the viewer took to draw the band, for balancing the next frame's bands.
   * `pixels`: the band's rows, from the buffer's start, a row the image's width × 4 bytes long
   * (the buffer may be longer). `changed`: the rectangle of the band, [x, y, width, height] in
   * its own rows, that they hold anew (what changed since the worker's last frame, or all of it
   * when asked `whole`); outside it they hold nothing the canvas needs.
   */
  | { op: 'drawn'; id: number; first: number; rows: number; pixels: ArrayBuffer; changed: Changed; ms: number }
  | { op: 'picked'; id: number; part: number }
  | { op: 'error'; id: number | null; error: string };

/**
 * The buffer a band worker copies a band of `bytes` into: `spare`, the buffer of its last band
 * handed back, when that is large enough, else a new one with room for the whole image (`room`
 * bytes), so that cuts that move, as balancing moves them, keep the buffer. A new buffer's pages
 * are made as they are first written, which at 1856×1520 made copying a band of half the image
 * 4–5 ms instead of 0.5.
 */
export function bandBuffer(spare: ArrayBuffer | null, bytes: number, room: number): ArrayBuffer {
  return spare && spare.byteLength >= bytes ? spare : new ArrayBuffer(Math.max(bytes, room));
}
