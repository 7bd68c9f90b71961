// Work a thread does a slice at a time while nothing else is asked of it: each slice in a task of
// its own, none while a call is being handled, so a call that comes waits at most for the slice
// in progress. The viewers use it to clear ahead what their next frame would otherwise clear
// (`Viewer.settle`), and the render worker's then to measure the volumes of the frame of the
// contraction it posed ahead (`Viewer.measureAhead`).

/**
 * Groups of eight rows a slice of clearing ahead (`Viewer.settle`) clears between frames: at
 * 1856×1520, 8 × 8 rows of colour, depth and surfaces are 1.2 MB, well under a millisecond, the
 * most a call that comes meanwhile waits for it. The second frame of a retina canvas would
 * otherwise clear (and so have the system map) the rows its first did not reach itself. (The
 * multisampled pixels' samples, 113 MB of planes before they were kept for the marked pixels
 * alone, cost the first still after a new visitor's first drag about 80 ms that way.)
 */
export const SETTLE_GROUPS = 8;

/** Runs `run` in a later task. */
export type Schedule = (run: () => void) => void;

export class IdleWork {
  readonly #slice: () => boolean;
  readonly #schedule: Schedule;
  /** Calls begun and not yet ended. */
  #busy = 0;
  #scheduled = false;

  /** `slice` does one slice of the work and says whether any is left. */
  constructor(slice: () => boolean, schedule: Schedule = (run) => setTimeout(run, 0)) {
    this.#slice = slice;
    this.#schedule = schedule;
  }

  /** A call has come: no slice runs until it has ended. */
  begin(): void {
    this.#busy += 1;
  }

  /** A call has ended: the work goes on once no other is in progress. */
  end(): void {
    this.#busy = Math.max(0, this.#busy - 1);
    this.#soon();
  }

  #soon(): void {
    if (this.#busy > 0 || this.#scheduled) return;
    this.#scheduled = true;
    this.#schedule(() => {
      this.#scheduled = false;
      // A call that came meanwhile goes first; its end resumes the work.
      if (this.#busy > 0) return;
      let more = false;
      try {
        more = this.#slice();
      } catch {
        // Work ahead of need: a failure costs only the head start.
      }
      if (more) this.#soon();
    });
  }
}
