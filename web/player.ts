// Plays the contraction: advances `frame` in the store at 30 frames per second times `speed`,
// looping, bouncing or stopping at the end as `loop` says.

import type { LoopMode, Store, ViewState } from './state';

export const BASE_FPS = 30;

/**
 * The frame an unbounded frame number `at` stands for, of `frames`, past an end as `loop` goes on
 * there: round from the other end in `loop`, back and forth in `pingpong` (a period of twice the
 * last frame), nowhere in `once` (null).
 */
function within(at: number, frames: number, loop: LoopMode): number | null {
  const last = frames - 1;
  if (at >= 0 && at <= last) return at;
  const mod = (a: number, n: number) => ((a % n) + n) % n;
  switch (loop) {
    case 'loop':
      return mod(at, frames);
    case 'pingpong': {
      if (last <= 0) return 0;
      const phase = mod(at, 2 * last);
      return phase > last ? 2 * last - phase : phase;
    }
    case 'once':
      return null;
  }
}

/** The frame after `frame` when stepping in `direction`, and the direction after that step. */
export function advance(
  frame: number,
  frames: number,
  direction: 1 | -1,
  loop: LoopMode,
): { frame: number; direction: 1 | -1; finished: boolean } {
  const at = frame + direction;
  const next = within(at, frames, loop);
  if (next === null) return { frame, direction, finished: true };
  const turned = loop === 'pingpong' && (at < 0 || at > frames - 1);
  return { frame: next, direction: turned ? (direction === 1 ? -1 : 1) : direction, finished: false };
}

/**
 * The frame `step` frames on from `frame`, of `frames`, past an end as playback in mode `loop`
 * goes on there (round in `loop`, back in `pingpong`, nowhere in `once`): the frame the same
 * step taken again shows, which the page poses ahead (Engine.draw). Null past an end that stops,
 * and where it is `frame` itself (no step, or a step round to the same frame).
 */
export function frameAfter(frame: number, step: number, frames: number, loop: LoopMode): number | null {
  const next = within(frame + step, frames, loop);
  return next === frame ? null : next;
}

/**
 * The control to raise when playback has nothing to show, or null: with the degree (isotonic) or
 * the tension (isometric) at 0, every frame is the relaxed muscle, so playing moves nothing.
 * Asked when `changed` starts playback or, while playing, sets the degree to 0.
 */
export function stillPlayback(state: Readonly<Pick<ViewState, 'play' | 'degree' | 'type'>>, changed: ReadonlySet<keyof ViewState>): 'degree' | 'tension' | null {
  if (!state.play || state.degree !== 0 || !(changed.has('play') || changed.has('degree'))) return null;
  return state.type === 'isometric' ? 'tension' : 'degree';
}

export class Player {
  readonly #store: Store;
  #direction: 1 | -1 = 1;
  #last = 0;
  #carry = 0;
  #handle = 0;

  constructor(store: Store) {
    this.#store = store;
    store.subscribe((state, changed) => {
      if (changed.has('play')) {
        if (state.play) this.#start();
        else this.#stop();
      }
    });
    if (store.state.play) this.#start();
  }

  toggle(): void {
    const { play, frame, frames, loop } = this.#store.state;
    // Playing "once" from the last frame starts over.
    if (!play && loop === 'once' && frame === frames - 1) this.#store.update({ frame: 0 });
    this.#store.update({ play: !play });
  }

  /** Steps one frame, pausing playback, as the previous/next buttons do. */
  step(delta: 1 | -1): void {
    const { frame, frames } = this.#store.state;
    this.#store.update({ play: false, frame: Math.min(frames - 1, Math.max(0, frame + delta)) });
  }

  #start(): void {
    if (this.#handle) return;
    this.#last = performance.now();
    this.#carry = 0;
    this.#handle = requestAnimationFrame(this.#tick);
  }

  #stop(): void {
    cancelAnimationFrame(this.#handle);
    this.#handle = 0;
  }

  readonly #tick = (now: number): void => {
    this.#handle = requestAnimationFrame(this.#tick);
    const state = this.#store.state;
    this.#carry += ((now - this.#last) / 1000) * BASE_FPS * state.speed;
    this.#last = now;
    let { frame } = state;
    let finished = false;
    while (this.#carry >= 1 && !finished) {
      this.#carry -= 1;
      const next = advance(frame, state.frames, this.#direction, state.loop);
      frame = next.frame;
      this.#direction = next.direction;
      finished = next.finished;
    }
    this.#carry = Math.min(this.#carry, 1);
    if (finished) this.#store.update({ frame, play: false });
    else if (frame !== state.frame) this.#store.update({ frame });
  };
}
