// Plays the contraction: advances `frame` in the store at 30 frames per second times `speed`,
// looping, bouncing or stopping at the end as `loop` says.

import type { LoopMode, Store, ViewState } from './state';

export const BASE_FPS = 30;

/** The frame after `frame` when stepping in `direction`, and the direction after that step. */
export function advance(
  frame: number,
  frames: number,
  direction: 1 | -1,
  loop: LoopMode,
): { frame: number; direction: 1 | -1; finished: boolean } {
  const last = frames - 1;
  const next = frame + direction;
  if (next >= 0 && next <= last) return { frame: next, direction, finished: false };
  switch (loop) {
    case 'loop':
      return { frame: direction === 1 ? 0 : last, direction, finished: false };
    case 'pingpong': {
      const turned = direction === 1 ? -1 : 1;
      return { frame: Math.min(last, Math.max(0, frame + turned)), direction: turned, finished: false };
    }
    case 'once':
      return { frame, direction, finished: true };
  }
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
