import { describe, expect, it } from 'vitest';
import { Store, defaultState, toViewParams } from './state';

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
    const params = JSON.parse(toViewParams(defaultState(), [0, 0, 0.3, 0, 0, 0]));
    expect(Object.keys(params).sort()).toEqual(
      ['aa', 'ambient', 'cam', 'degree', 'depth', 'frame', 'frames', 'k', 'lights', 'mode', 'pos', 'rot', 'shading', 'striation', 'type', 'wire'].sort(),
    );
    expect(params.lights[0]).toEqual({ position: [0.12, 0.18, 0.3], intensity: 0.9, colour: 0xffffff });
  });
});
