import { describe, expect, it } from 'vitest';
import limits from '../limits.json';
import type { MomentCurves } from '../render-protocol';
import { CurvesDue, frameSize, ModelOnScreen, stillMs, type OpeningModel } from './drawing';

describe('frameSize', () => {
  it('is the canvas size in device pixels, at most two to a CSS pixel', () => {
    expect(frameSize(650, 400, 1)).toEqual([650, 400]);
    expect(frameSize(650, 400, 1.5)).toEqual([975, 600]);
    expect(frameSize(650, 400, 3)).toEqual([1300, 800]);
    expect(frameSize(0, 0, 1), 'a canvas not laid out yet').toEqual([1, 1]);
  });

  it('never exceeds the largest frame side in limits.json, keeping the shape', () => {
    const max = limits.frameSize.max;
    const [width, height] = frameSize(max, max / 2, 2);
    expect([width, height]).toEqual([max, max / 2]);
    expect(frameSize(300, max * 3, 1), 'a tall narrow canvas').toEqual([100, max]);
  });
});

describe('the model on screen', () => {
  const shown: string[] = [];
  const model = (serial: number, name: string): OpeningModel => ({ serial, name, curves: null, onShown: () => shown.push(name) });

  it('is a model opened from the first frame that shows it, not before', () => {
    const screen = new ModelOnScreen();
    expect(screen.opened(model(1, 'fusiform'))).toBe(false);
    expect(screen.drawn(1).map((m) => m.name)).toEqual(['fusiform']);
    expect(screen.opened(model(2, 'cube.obj'))).toBe(false);
    // A frame that was drawn before the new model reached the renderer shows the old one.
    expect(screen.drawn(1)).toEqual([]);
    expect(screen.name).toBe('fusiform');
    expect(screen.drawn(2).map((m) => m.name)).toEqual(['cube.obj']);
    expect(screen.name).toBe('cube.obj');
    expect(screen.drawn(2), 'each model is shown once').toEqual([]);
  });

  it('shows every model opened up to the one a frame shows, in order, and names the last', () => {
    const screen = new ModelOnScreen();
    screen.opened(model(1, 'a.obj'));
    screen.opened(model(3, 'b.obj'));
    screen.opened(model(4, 'c.obj'));
    expect(screen.drawn(3).map((m) => m.name)).toEqual(['a.obj', 'b.obj']);
    expect(screen.name).toBe('b.obj');
    expect(screen.drawn(4).map((m) => m.name)).toEqual(['c.obj']);
  });

  it('gives the curves of the model a frame shows, not of one opened after it', () => {
    const screen = new ModelOnScreen();
    const curves: MomentCurves = { joint: 'elbow', angles: [0, 1], muscles: [], netMoment: [0, 0] };
    screen.opened({ ...model(1, 'arm'), curves });
    screen.drawn(1);
    expect(screen.shown).toEqual({ name: 'arm', curves });
    screen.opened(model(2, 'fusiform'));
    screen.drawn(1);
    expect(screen.shown.curves, 'the arm is still on screen').toBe(curves);
    screen.drawn(2);
    expect(screen.shown).toEqual({ name: 'fusiform', curves: null });
  });

  it('takes curves that come after their model, whether or not a frame has shown it yet', () => {
    const screen = new ModelOnScreen();
    const curves: MomentCurves = { joint: 'elbow', angles: [0, 1], muscles: [], netMoment: [0, 0] };
    screen.opened(model(1, 'arm'));
    screen.drawn(1);
    expect(screen.curvesCame(1, curves), 'the arm is on screen').toBe(true);
    expect(screen.shown).toEqual({ name: 'arm', curves });
    screen.opened(model(2, 'arm again'));
    expect(screen.curvesCame(2, curves), 'not drawn yet').toBe(false);
    expect(screen.shown.name).toBe('arm');
    screen.drawn(2);
    expect(screen.shown).toEqual({ name: 'arm again', curves });
    expect(screen.curvesCame(1, { ...curves, joint: 'old' }), 'a model replaced').toBe(false);
    expect(screen.shown.curves).toBe(curves);
  });

  it('says at once when a frame of the model opened has been drawn already', () => {
    const screen = new ModelOnScreen();
    screen.drawn(5);
    expect(screen.opened(model(5, 'torus.obj'))).toBe(true);
    expect(screen.name).toBe('torus.obj');
    expect(screen.opened(model(4, 'older.obj')), 'an older model, long replaced').toBe(true);
    expect(screen.name).toBe('torus.obj');
  });
});

describe('when the moment curves are asked for', () => {
  it('waits past the first frame, a draft, for the full frame that follows it', () => {
    const due = new CurvesDue();
    expect(due.opened(1, false), 'the arm opened before any frame').toEqual([]);
    expect(due.drawn(1, true), 'the first frame, a draft, shows it').toEqual([]);
    expect(due.drawn(1, false), 'the full frame after it').toEqual([1]);
    expect(due.drawn(1, false), 'asked once').toEqual([]);
  });

  it('asks for a later model once a frame shows it, or at once when one has', () => {
    const due = new CurvesDue();
    due.drawn(1, true);
    expect(due.opened(2, false)).toEqual([]);
    expect(due.opened(3, false), 'opened before the frame for 2 came').toEqual([]);
    expect(due.drawn(2, false), 'a frame of model 2, a preview or not').toEqual([2]);
    expect(due.drawn(3, false)).toEqual([3]);
    expect(due.opened(3, true), 'model 3 again, on screen already').toEqual([3]);
  });
});

describe('the still\'s figure on the stats line', () => {
  const preview = { ms: 10, began: 100, shown: 112 };
  it('is the frame\'s own time when it refined no preview', () => {
    expect(stillMs(20, null, 105)).toBe(20);
  });

  it('counts none of a preview shown before the input stopped, as when a drag is let go after it', () => {
    expect(stillMs(12, preview, 150)).toBe(12);
    expect(stillMs(12, preview, 112)).toBe(12);
  });

  it('counts what the preview took after the input stopped, at most its own time', () => {
    expect(stillMs(12, preview, 108)).toBe(16);
    // A change made at once, before the preview began (a step of the frame): all of it.
    expect(stillMs(12, preview, 90)).toBe(22);
  });
});
