// Coalesces requests for frames. At most one frame renders at a time; requests that arrive while
// it renders only mark that another frame is wanted, and that one frame, started on the next
// animation frame, shows the latest state. A callback given with a request runs after the first
// frame that started after the request, so it sees what the request asked for.

export type Schedule = (run: () => void) => void;

export class FrameScheduler {
  readonly #render: () => Promise<void>;
  readonly #schedule: Schedule;
  readonly #onError: (error: unknown) => void;
  #wanted = false;
  #scheduled = false;
  #rendering = false;
  #waiting: (() => void)[] = [];
  #idle: (() => void)[] = [];

  /**
   * `render` draws one frame of the latest state; `schedule` runs its callback before the next
   * repaint (requestAnimationFrame in the page).
   */
  constructor(render: () => Promise<void>, onError: (error: unknown) => void, schedule: Schedule = (run) => requestAnimationFrame(run)) {
    this.#render = render;
    this.#onError = onError;
    this.#schedule = schedule;
  }

  /** Asks for a frame; `after` runs once a frame that started after this request has rendered. */
  request(after?: () => void): void {
    if (after) this.#waiting.push(after);
    this.#wanted = true;
    this.#pump();
  }

  /**
   * Resolves when no frame is rendering or wanted, or after `timeoutMs` at the latest, so work
   * that waits for a gap (the filmstrip) still gets a turn while frames keep coming.
   */
  whenIdle(timeoutMs: number): Promise<void> {
    if (this.#isIdle()) return Promise.resolve();
    return new Promise((resolve) => {
      this.#idle.push(resolve);
      setTimeout(resolve, timeoutMs);
    });
  }

  #isIdle(): boolean {
    return !this.#wanted && !this.#scheduled && !this.#rendering;
  }

  #pump(): void {
    if (!this.#wanted || this.#scheduled || this.#rendering) return;
    this.#scheduled = true;
    this.#schedule(() => void this.#run());
  }

  async #run(): Promise<void> {
    this.#scheduled = false;
    this.#wanted = false;
    this.#rendering = true;
    const callbacks = this.#waiting;
    this.#waiting = [];
    try {
      await this.#render();
    } catch (error) {
      this.#onError(error);
    }
    this.#rendering = false;
    for (const callback of callbacks) {
      try {
        callback();
      } catch (error) {
        this.#onError(error);
      }
    }
    this.#pump();
    if (this.#isIdle()) {
      const idle = this.#idle;
      this.#idle = [];
      for (const resolve of idle) resolve();
    }
  }
}
