import { describe, expect, it } from 'vitest';
import limits from './limits.json';
import { LIMITS, Store, defaultState, toViewParams } from './state';

describe('Store', () => {
  it('tells subscribers exactly which keys changed', () => {
    const store = new Store();
    const seen: string[][] = [];
    store.subscribe((_, changed) => seen.push([...changed].sort()));
    store.update({ degree: 0.4, k: 1.5 });
    store.update({ degree: 0.4 });
    store.update({ cam: [10, 0, 0.3, 0, 0, 0] });
    expect(seen).toEqual([['degree'], ['cam']]);
    expect(store.state.degree).toBe(0.4);
  });

  it('keeps the frame inside the frame count when the count shrinks', () => {
    const store = new Store();
    store.update({ frames: 10 });
    expect(store.state.frame).toBe(9);
  });

  it('leaves the state it was given untouched (updates are copies)', () => {
    const initial = defaultState();
    const store = new Store(initial);
    store.update({ degree: 1 });
    expect(initial.degree).toBe(0);
  });
});

describe('toViewParams', () => {
  it('writes the JSON shape the core viewer parses, with lights as RGB integers', () => {
    const params = JSON.parse(toViewParams(defaultState(), [0, 0, 0.3, 0, 0, 0], []));
    expect(Object.keys(params).sort()).toEqual(
      ['aa', 'ambient', 'cam', 'degree', 'depth', 'detail', 'duration', 'frame', 'frames', 'hidden', 'k', 'lights', 'mode', 'pos', 'rot', 'selection', 'shading', 'striation', 'type', 'wire'].sort(),
    );
    expect(params.lights[0]).toEqual({ position: [0.12, 0.18, 0.3], intensity: 0.9, colour: 0xffffff });
  });

  it('sends the duration in seconds, 0 for quasi-static', () => {
    expect(JSON.parse(toViewParams({ ...defaultState(), duration: 2.5 }, [0, 0, 0.3, 0, 0, 0], [])).duration).toBe(2.5);
    expect(JSON.parse(toViewParams({ ...defaultState(), duration: 0 }, [0, 0, 0.3, 0, 0, 0], [])).duration).toBe(0);
  });

  it('sends the selection by name and the hidden parts it is given, not the hide list of the state', () => {
    const state = { ...defaultState(), select: 'BIClong', hide: ['ulna'], isolate: 'BIClong' };
    const params = JSON.parse(toViewParams(state, [0, 0, 0.3, 0, 0, 0], ['ulna', 'TRIlong']));
    expect(params.selection).toBe('BIClong');
    expect(params.hidden).toEqual(['ulna', 'TRIlong']);
    expect(JSON.parse(toViewParams(defaultState(), [0, 0, 0.3, 0, 0, 0], [])).selection, 'no selection').toBeNull();
  });
});

describe('defaultState', () => {
  it('takes every default that limits.json gives', () => {
    const state = defaultState();
    expect(state.degree).toBe(limits.degree.default);
    expect(state.k).toBe(limits.k.default);
    expect(state.duration).toBe(limits.duration.default);
    expect(state.frames).toBe(limits.frames.default);
    expect(state.frame, 'the last frame').toBe(limits.frames.default - 1);
    expect(state.depth).toBe(limits.depth.default);
    expect(state.ambient).toBe(limits.ambient.default);
    expect(state.speed).toBe(limits.speed.default);
    expect(state.lights).toEqual(limits.lights.default);
    expect(LIMITS.lights.max).toBe(limits.lights.max);
  });

  it('gives each state lights of its own', () => {
    defaultState().lights[0]!.x = 99;
    expect(defaultState().lights).toEqual(limits.lights.default);
    expect(limits.lights.default[0]!.x).not.toBe(99);
  });
});
