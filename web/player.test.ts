import { describe, expect, it } from 'vitest';
import { advance, stillPlayback } from './player';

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

describe('playback with nothing to play', () => {
  const playing = { play: true, degree: 0, type: 'isotonic' as const };
  it('names the degree, or for an isometric contraction the tension, when playing starts at 0', () => {
    expect(stillPlayback(playing, new Set(['play']))).toBe('degree');
    expect(stillPlayback({ ...playing, type: 'isometric' }, new Set(['play']))).toBe('tension');
    // Set to 0 while playing.
    expect(stillPlayback(playing, new Set(['degree']))).toBe('degree');
  });
  it('says nothing when paused, when there is a contraction to play, or for other changes', () => {
    expect(stillPlayback({ ...playing, play: false }, new Set(['play']))).toBeNull();
    expect(stillPlayback({ ...playing, degree: 0.5 }, new Set(['play']))).toBeNull();
    expect(stillPlayback(playing, new Set(['frame']))).toBeNull();
  });
});
