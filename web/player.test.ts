import { describe, expect, it } from 'vitest';
import { advance, frameAfter, stillPlayback } from './player';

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

describe('the frame after a step', () => {
  it('goes on past the ends as playback does: round in loop, back in pingpong, nowhere in once', () => {
    // [frame, step, frames] → [loop, pingpong, once]
    const cases: [[number, number, number], (number | null)[]][] = [
      [[3, 1, 8], [4, 4, 4]],
      [[7, 1, 8], [0, 6, null]],
      [[0, -1, 8], [7, 1, null]],
      // The step after the turn, and after the wrap (from the last frame to the first).
      [[6, -1, 8], [5, 5, 5]],
      [[0, -7, 8], [1, 7, null]],
      [[6, 2, 8], [0, null, null]],
      [[7, 2, 8], [1, 5, null]],
      // Several times round.
      [[2, 19, 8], [5, 7, null]],
      // No step, or one back to the same frame.
      [[3, 0, 8], [null, null, null]],
      [[3, 8, 8], [null, null, null]],
      [[0, 1, 2], [1, 1, 1]],
      [[1, 1, 2], [0, 0, null]],
    ];
    for (const [[frame, step, frames], want] of cases) {
      const got = (['loop', 'pingpong', 'once'] as const).map((loop) => frameAfter(frame, step, frames, loop));
      expect(got, `${step} on from frame ${frame} of ${frames}`).toEqual(want);
    }
  });
  it('is where playback goes one frame on, in either direction', () => {
    for (const loop of ['loop', 'pingpong', 'once'] as const) {
      for (const direction of [1, -1] as const) {
        for (let frame = 0; frame < 5; frame++) {
          const next = advance(frame, 5, direction, loop);
          expect(frameAfter(frame, direction, 5, loop), `${loop}: ${direction} on from ${frame}`).toBe(next.finished ? null : next.frame);
        }
      }
    }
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
