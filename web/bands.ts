// The render worker's side of its band workers (band-protocol.ts): it keeps their viewers equal
// to its own, splits each frame into bands of rows (the first is its own), and draws the others'
// pixels on the canvas as they land. Band workers join once their viewer is ready (the render
// worker draws alone until then, so their start-up is not the first frame's); one that fails to
// start is left out, and the frame is split among those that started. A band worker opening a
// model the render worker has opened (which for a large file takes seconds, after the render
// worker's own reading of it) leaves the drawing until it has, so the new model's first frames
// do not wait for it.

import { MODEL_CHANGES, type Changed, type FromBand, type ToBand } from './band-protocol';
import type { WasmBuild } from './wasm-build';
import type { FirstLook } from './warm-up';

/** The bands of an image `height` rows tall split `count` ways: [first, rows] each, in order. */
export function splitRows(height: number, count: number): [number, number][] {
  const n = Math.max(1, Math.min(count, height));
  const bands: [number, number][] = [];
  for (let i = 0; i < n; i++) {
    const first = Math.floor((i * height) / n);
    bands.push([first, Math.floor(((i + 1) * height) / n) - first]);
  }
  return bands;
}

/** Fewest rows a band gets, however cheap its rows have been. */
export const MIN_BAND_ROWS = 16;
/** Cuts move in steps of this many rows, so that small changes in timing leave them be. */
export const BAND_STEP = 8;
/**
 * Bands are left as they are while the slowest takes at most this much longer than the fastest:
 * a frame's time moves by a tenth from one frame to the next on a busy machine, and a preview's
 * cost is not spread over rows the way the model of RowCosts assumes (a part outside a band costs
 * that band nothing, wherever its rows are), so cutting again for less would chase noise.
 */
export const BALANCED = 1.25;

/**
 * What each row of the image costs to draw, learnt from the bands' times frame by frame: a band's
 * time is shared among its rows in proportion to what they were thought to cost, so that frames
 * cut in different places refine the estimate where the drawing is (a uniform share per band
 * would keep sending the cuts past the busy rows and back). The image is the same wherever the
 * cuts fall, so balancing by time changes only how soon it is ready.
 */
export class RowCosts {
  readonly #cost: Float64Array;

  constructor(height: number) {
    this.#cost = new Float64Array(height).fill(1);
  }

  get height(): number {
    return this.#cost.length;
  }

  /**
   * Learns from one frame: `bands` ([first, rows], covering the image in order) took `ms`.
   * `work`, where it is given (a value a row of the image), says where the frame's drawing lay:
   * the triangles the renderer estimated in each row ([estimatedWork]). A band's time is then
   * shared among its rows in proportion to that, and every earlier frame is forgotten; without
   * it, in proportion to what the rows were thought to cost.
   */
  learn(bands: readonly [number, number][], ms: readonly number[], work?: ArrayLike<number>): void {
    const weights = work && work.length === this.height ? estimatedWork(work) : null;
    bands.forEach(([first, rows], i) => {
      const row = this.#cost.subarray(first, first + rows);
      if (weights) row.set(weights.subarray(first, first + rows));
      const thought = row.reduce((sum, c) => sum + c, 0);
      const took = Math.max(ms[i] ?? 0, 1e-3);
      if (thought > 0) for (let y = 0; y < row.length; y++) row[y] = (row[y]! * took) / thought;
    });
  }

  /**
   * `count` bands that share the estimated cost evenly, cut on whole steps of BAND_STEP rows, each
   * at least `minRows` rows (fewer only where the image has too few rows for that).
   */
  split(count: number, minRows = MIN_BAND_ROWS): [number, number][] {
    const height = this.height;
    const n = Math.max(1, Math.min(count, height));
    const floor = Math.min(minRows, Math.floor(height / n));
    const total = this.#cost.reduce((sum, c) => sum + c, 0);
    const cuts = [0];
    let [y, running] = [0, 0];
    for (let i = 1; i < n; i++) {
      while (y < height && running + this.#cost[y]! <= (total * i) / n) running += this.#cost[y++]!;
      const wanted = Math.round(y / BAND_STEP) * BAND_STEP;
      cuts.push(Math.min(Math.max(wanted, cuts[i - 1]! + floor), height - (n - i) * floor));
    }
    cuts.push(height);
    return cuts.slice(0, n).map((first, i) => [first, cuts[i + 1]! - first]);
  }
}

/**
 * What a row with nothing drawn in it weighs beside one of the image's average work: it is still
 * cleared, resolved and put.
 */
export const EMPTY_ROW_WORK = 0.1;

/**
 * The work of each row, from the triangles the renderer estimated there (`triangles`, a value a
 * row): those, plus EMPTY_ROW_WORK of the average for what every row costs. A frame's triangles
 * are most of its cost in the bands' rows; shared by them rather than evenly over a band, a
 * band's time no longer moves a cut across the drawing and back (with the arm in the middle
 * rows, an even share took a cut from 760 of 1520 rows to 544, which left the render worker's
 * band empty, then to 872, which left the other's).
 */
export function estimatedWork(triangles: ArrayLike<number>): Float64Array {
  const work = Float64Array.from(triangles, (t) => (Number.isFinite(t) && t > 0 ? t : 0));
  const floor = EMPTY_ROW_WORK * (work.reduce((sum, t) => sum + t, 0) / Math.max(work.length, 1)) || 1;
  return work.map((t) => t + floor);
}

/**
 * The bands to draw next: `bands` as they are while their times `ms` are within BALANCED of each
 * other, else a new split of what `costs` has learnt from them (and from `work`, where the frame
 * lay: see [RowCosts.learn]).
 */
export function balanceRows(costs: RowCosts, bands: readonly [number, number][], ms: readonly number[], work?: ArrayLike<number>): [number, number][] {
  costs.learn(bands, ms, work);
  const spent = bands.map((_, i) => Math.max(ms[i] ?? 0, 1e-3));
  if (Math.max(...spent) <= BALANCED * Math.min(...spent)) return bands.map(([first, rows]) => [first, rows]);
  return costs.split(bands.length);
}

/** A band worker's pixels, landed. */
export interface BandPixels {
  /** Which band worker drew them: 1 for the first, and so on (the render worker is 0). */
  worker: number;
  first: number;
  rows: number;
  /** The band's rows from its start, each the image's width × 4 bytes (it may hold more). */
  pixels: ArrayBuffer;
  /** What `pixels` holds anew, in the band's rows; the canvas already shows the rest. */
  changed: Changed;
  /** How long the band worker took to draw them (ms). */
  ms: number;
}

/**
 * Whether worker `worker` (0 the render worker, 1 the first band worker...) drew rows `first` to
 * `first + rows` of the frame now on the canvas, and only those.
 */
export type OnCanvas = (worker: number, first: number, rows: number) => boolean;

class BandWorker {
  /** 1 for the first band worker, and so on (the render worker is 0). */
  readonly index: number;
  readonly #port: MessagePort;
  readonly #waiting = new Map<number, { resolve(value: FromBand): void; reject(error: Error): void }>();
  /** The buffer of the last band drawn, handed back with the next request. */
  #spare: ArrayBuffer | null = null;
  #nextId = 1;
  /** A change that failed here, which leaves this worker's viewer unlike the render worker's. */
  drifted: string | null = null;
  /** Whether its viewer exists: until then it only queues the changes it is sent. */
  ready = false;
  /** Why its viewer could not be made; it is left out for good. */
  failed: string | null = null;
  /** Changes of model sent that it has not yet said it has handled (`opened`). */
  #opening = 0;

  constructor(port: MessagePort, index: number) {
    this.index = index;
    this.#port = port;
    port.addEventListener('message', ({ data }: MessageEvent<FromBand>) => {
      if (data.op === 'opened') this.#opening--;
      if (!('id' in data)) return;
      const id = data.id;
      if (id === null) {
        if (data.op === 'error') this.drifted = data.error;
        return;
      }
      const waiting = this.#waiting.get(id);
      this.#waiting.delete(id);
      if (data.op === 'error') waiting?.reject(new Error(data.error));
      else waiting?.resolve(data);
    });
    port.start();
  }

  /** Asks the worker to create its viewer from `module`, a compiled `build`; it is `ready` once it has. */
  start(build: WasmBuild, module: WebAssembly.Module, width: number, height: number, look: FirstLook): void {
    const listen = ({ data }: MessageEvent<FromBand>): void => {
      if (data.op !== 'ready' && data.op !== 'failed') return;
      this.#port.removeEventListener('message', listen);
      if (data.op === 'ready') this.ready = true;
      else this.failed = data.error;
    };
    this.#port.addEventListener('message', listen);
    this.send({ op: 'create', build, module, width, height, look });
  }

  /**
   * Whether it draws bands: ready, its viewer still the render worker's, and showing the render
   * worker's model (it has handled every change of model sent).
   */
  get draws(): boolean {
    return this.ready && !this.drifted && this.#opening === 0;
  }

  send(message: ToBand, transfer: Transferable[] = []): void {
    if (MODEL_CHANGES.has(message.op)) this.#opening++;
    this.#port.postMessage(message, transfer);
  }

  /** Draws a band; `whole` when the canvas does not show this worker's last frame in its rows. */
  async draw(preview: boolean, first: number, rows: number, whole: boolean): Promise<BandPixels> {
    const pixels = this.#spare;
    this.#spare = null;
    const reply = await this.#ask({ op: 'draw', id: this.#nextId++, preview, first, rows, whole, pixels }, pixels ? [pixels] : []);
    if (reply.op !== 'drawn') throw new Error('a band worker answered a frame with something else');
    const { first: at, rows: of, changed, ms } = reply;
    return { worker: this.index, first: at, rows: of, pixels: reply.pixels, changed, ms };
  }

  /** Takes back a band's buffer once its pixels are on the canvas. */
  recycle(band: BandPixels): void {
    this.#spare = band.pixels;
  }

  async pick(x: number, y: number): Promise<number> {
    const reply = await this.#ask({ op: 'pick', id: this.#nextId++, x, y });
    return reply.op === 'picked' ? reply.part : -1;
  }

  #ask(message: Extract<ToBand, { id: number }>, transfer: Transferable[] = []): Promise<FromBand> {
    return new Promise((resolve, reject) => {
      this.#waiting.set(message.id, { resolve, reject });
      this.send(message, transfer);
    });
  }
}

/** The band workers of one render worker. */
export class BandWorkers {
  readonly #workers: BandWorker[];
  /** Which worker drew which band of the last frame: [first, rows, worker] (the render worker's own is absent). */
  #last: [number, number, BandWorker][] = [];
  /**
   * The bands of the next frame, the render worker's first, balanced by the frames before.
   * Previews and full frames share them: antialiasing moves the cost from the triangles to the
   * samples, so each kind alone would split a little differently, but moving the cuts at every
   * change of kind (each still after a preview) cost both workers a clear and a copy of their
   * whole band, about 5 ms a band at 1856×1520 on the 2-core machine, more than it saved.
   */
  #bands: [number, number][] = [];
  /**
   * The bands the last frame was drawn in. A full frame right after a preview is drawn in the
   * preview's bands, balanced or not: each worker then refines the preview it drew (its edges
   * multisampled over it), which costs a fraction of drawing its band anew.
   */
  #drawn: [number, number][] = [];
  /** What each row has cost to draw, learnt from frames of both kinds. */
  #costs = new RowCosts(0);
  /**
   * Whether a frame of the kind has been drawn at this size: the first takes far longer than the
   * rest (buffers grow, the code warms up) and says nothing of where the drawing is.
   */
  #warm = { preview: false, full: false };
  #kind: 'preview' | 'full' = 'full';

  private constructor(workers: BandWorker[]) {
    this.#workers = workers;
  }

  /**
   * Sends each port's band worker what it needs to make a viewer of `module` (a compiled
   * `build`), which it does once told to `begin`; each joins the drawing once it is ready, and
   * those that fail to start are left out. `look`: how the first frames will look, whose drawing
   * code they compile first.
   */
  static start(ports: readonly MessagePort[], build: WasmBuild, module: WebAssembly.Module, width: number, height: number, look: FirstLook): BandWorkers {
    const workers = ports.map((port, i) => new BandWorker(port, i + 1));
    for (const w of workers) w.start(build, module, width, height, look);
    return new BandWorkers(workers);
  }

  /**
   * Lets the band workers make their viewers, once the render worker has drawn its first frame.
   * That frame is the render worker's alone, and a band worker starting meanwhile took a core
   * from it and from the page building itself: with one worker a core, as by default, there is
   * one thread more than cores (on two cores, the first frame came 15–35 ms sooner without
   * them, and the full frame after it 10–40).
   */
  begin(): void {
    for (const w of this.#workers) if (!w.failed) w.send({ op: 'begin' });
  }

  /** How many workers would draw a frame now: the band workers that are ready and the render worker. */
  get count(): number {
    return this.#workers.filter((w) => w.draws).length + 1;
  }

  /** Repeats a change that succeeded in the render worker's viewer (a worker not yet ready takes it once it is). */
  mirror(message: ToBand): void {
    for (const w of this.#workers) if (!w.failed) w.send(message);
  }

  /**
   * Asks the band workers for every band of an image `height` rows tall but the first, which is
   * returned for the render worker to draw itself meanwhile; each sends all its band's pixels
   * unless it drew the same rows of the frame `onCanvas`, and else only what changed since.
   */
  request(preview: boolean, height: number, onCanvas: OnCanvas): { own: [number, number]; others: Promise<BandPixels>[] } {
    const ready = this.#workers.filter((w) => w.draws);
    const count = Math.min(ready.length + 1, height);
    const refining = !preview && this.#kind === 'preview';
    this.#kind = preview ? 'preview' : 'full';
    const planned = refining ? this.#drawn : this.#bands;
    const fits = planned.length === count && planned.reduce((sum, [, rows]) => sum + rows, 0) === height;
    if (this.#costs.height !== height) {
      this.#costs = new RowCosts(height);
      this.#warm = { preview: false, full: false };
    }
    const bands = fits ? planned : splitRows(height, count);
    // The plan stands for the frame after a refined one.
    if (!refining || !fits) this.#bands = bands;
    this.#drawn = bands;
    const own = bands[0]!;
    this.#last = bands.slice(1).map(([first, rows], i) => [first, rows, ready[i]!]);
    return { own, others: this.#last.map(([first, rows, w]) => w.draw(preview, first, rows, !onCanvas(w.index, first, rows))) };
  }

  /** Hands a band's buffer back to the worker that drew it. */
  recycle(band: BandPixels): void {
    this.#last.find(([first]) => first === band.first)?.[2].recycle(band);
  }

  /**
   * Balances the next frame's bands by how long each band of this one took: `own` the render
   * worker's, `landed` the band workers' in band order; `work`, the triangles the frame had in
   * each row of the image (the render worker's rowTriangles), says where in the bands the time
   * went.
   */
  balance(own: number, landed: readonly BandPixels[], work?: ArrayLike<number>): void {
    const bands = this.#drawn;
    if (landed.length + 1 !== bands.length) return;
    if (!this.#warm[this.#kind]) {
      this.#warm[this.#kind] = true;
      return;
    }
    this.#bands = balanceRows(this.#costs, bands, [own, ...landed.map((band) => band.ms)], work);
  }

  /** The part at pixel (x, y) if a band worker drew row y of the last frame; null if none did. */
  pick(x: number, y: number): Promise<number> | null {
    const owner = this.#last.find(([first, rows]) => y >= first && y < first + rows);
    return owner ? owner[2].pick(x, y) : null;
  }
}
