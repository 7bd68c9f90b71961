import { describe, expect, it } from 'vitest';
import { advance } from './player';

function run(frames: number, loop: 'loop' | 'pingpong' | 'once', steps: number): number[] {
  let state = { frame: 0, direction: 1 as 1 | -1, finished: false };
  const seen = [state.frame];
  for (let i = 0; i < steps && !state.finished; i++) {
    state = advance(state.frame, frames, state.direction, loop);
    if (!state.finished) seen.push(state.frame);
  }
  return seen;
}

describe('playback order', () => {
  it('loops back to the first frame', () => {
    expect(run(3, 'loop', 5)).toEqual([0, 1, 2, 0, 1, 2]);
  });
  it('ping-pongs without repeating the end frames', () => {
    expect(run(3, 'pingpong', 6)).toEqual([0, 1, 2, 1, 0, 1, 2]);
  });
  it('stops on the last frame when playing once', () => {
    expect(run(4, 'once', 10)).toEqual([0, 1, 2, 3]);
  });
});
