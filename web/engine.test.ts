import { describe, expect, it } from 'vitest';
import { Engine, ViewerError, workerCount, type RenderChannel } from './engine';
import type { Args, FrameReport, Method, ModelSummary, OpenedModel, Result } from './render-protocol';
import { defaultState, type Camera } from './state';

interface Sent {
  method: Method;
  args: unknown[];
  transfer: Transferable[];
}

const SUMMARY: ModelSummary = { name: 'torus', muscles: 1, surfaces: 0, triangles: 12, view: [0, 0, 0.5, 0.1, 0, 0], units: 'mm', small: null, parts: [] };
const OPENED: OpenedModel = { summary: SUMMARY, serial: 1 };
const IDENTITY = Float64Array.from({ length: 16 }, (_, i) => (i % 5 === 0 ? 1 : 0));
/** A frame of the opened model, framed by its camera. */
const FRAME: FrameReport = {
  ms: 1,
  poseMs: 0,
  posedAhead: false,
  workers: 1,
  startupMs: null,
  triangles: 12,
  readouts: [],
  joints: [],
  netMoment: null,
  view: { matrix: IDENTITY, inverse: IDENTITY, width: 100, height: 50, fit: SUMMARY.view },
  model: 1,
  anchors: new Float32Array(0),
};

/** A renderer that records what it is sent and answers from `answers`, or refuses with `refuse`. */
function fakeRenderer(refuse: Partial<Record<Method, string>> = {}) {
  const sent: Sent[] = [];
  const answers: Partial<Record<Method, unknown>> = { draw: FRAME, usePreset: OPENED, loadFile: OPENED, pick: 3 };
  const channel: RenderChannel = {
    call<M extends Method>(method: M, args: Args<M>, transfer: Transferable[]): Promise<Result<M>> {
      sent.push({ method, args: [...args], transfer });
      const refusal = refuse[method];
      return refusal ? Promise.reject(new Error(refusal)) : Promise.resolve(answers[method] as Result<M>);
    },
  };
  const refused: ViewerError[] = [];
  const engine = new Engine(channel, 'scalar', 100, 50, (error) => refused.push(error));
  return { engine, sent, refused, methods: () => sent.map((s) => s.method) };
}

describe('engine', () => {
  it('sends only the latest state and size, once, ahead of the next frame', async () => {
    const { engine, sent, methods } = fakeRenderer();
    const states = [0.2, 0.5, 0.9].map((degree) => ({ ...defaultState(), degree }));
    for (const state of states) engine.setState(state);
    engine.resize(200, 100);
    engine.resize(300, 150);
    expect(sent, 'changes alone send nothing').toEqual([]);
    await engine.draw(false);
    expect(methods()).toEqual(['resize', 'setState', 'draw']);
    expect(sent[0]!.args).toEqual([300, 150]);
    expect(sent[1]!.args).toEqual([states[2]]);
    await engine.draw(true);
    expect(methods().slice(3), 'an unchanged state is not sent again').toEqual(['draw']);
    expect(sent[3]!.args).toEqual([true, null]);
  });

  it('sends the state again after opening a model, and moves the camera framing the model drawn', async () => {
    const { engine, methods } = fakeRenderer();
    const state = defaultState();
    engine.setState(state);
    expect(engine.camera(state), 'no camera before the first frame').toBeNull();
    await engine.draw(false);
    const opened = await engine.usePreset('arm');
    expect(opened.summary.name).toBe('torus');
    await engine.draw(false);
    expect(methods()).toEqual(['setState', 'draw', 'usePreset', 'setState', 'draw']);
    expect(engine.camera(state)).toEqual(SUMMARY.view);
    const own: Camera = [10, 0, 1, 0, 0, 0];
    expect(engine.camera({ ...state, cam: own })).toEqual(own);
  });

  it('asks the renderer which part lies under a pixel of the frame shown, and says the frame\'s size', async () => {
    const { engine, sent } = fakeRenderer();
    expect(await engine.pick(12.5, 40), 'before any frame is shown').toBe(-1);
    expect(sent, 'nothing asked before a frame is shown').toEqual([]);
    await engine.draw(false);
    expect(await engine.pick(12.5, 40)).toBe(3);
    expect(sent.at(-1)).toEqual({ method: 'pick', args: [12.5, 40, 100, 50], transfer: [] });
  });

  it('hands file bytes over instead of copying them', async () => {
    const { engine, sent } = fakeRenderer();
    const bytes = new Uint8Array([1, 2, 3]);
    await engine.loadFile('a.obj', bytes, true, 'mm');
    expect(sent[0]!.args).toEqual(['a.obj', bytes, true, 'mm']);
    expect(sent[0]!.transfer).toEqual([bytes.buffer]);
  });

  it('reports a refused state, still draws, and does not send the same refused state again', async () => {
    const { engine, refused, methods } = fakeRenderer({ setState: 'shading: unknown value' });
    engine.setState({ ...defaultState(), degree: 0.3 });
    await engine.draw(false);
    await engine.draw(false);
    expect(refused.map((e) => [e instanceof ViewerError, e.message])).toEqual([[true, 'shading: unknown value']]);
    expect(methods()).toEqual(['setState', 'draw', 'draw']);
  });

  it('rejects a failed call with a ViewerError carrying the viewer message', async () => {
    const { engine } = fakeRenderer({ loadFile: 'bad.obj: line 3: face index 0' });
    const failed = engine.loadFile('bad.obj', new Uint8Array(4), false, 'auto');
    await expect(failed).rejects.toBeInstanceOf(ViewerError);
    await expect(failed).rejects.toThrow('bad.obj: line 3: face index 0');
  });
});

describe('workerCount', () => {
  it('follows a link that asks for 1 to 8 workers', () => {
    expect(workerCount('1', 4)).toEqual({ count: 1, refused: null });
    expect(workerCount('8', 2)).toEqual({ count: 8, refused: null });
  });

  it('draws with one worker a core, up to 8, when the link does not ask', () => {
    expect(workerCount(null, 2)).toEqual({ count: 2, refused: null });
    expect(workerCount(null, 64)).toEqual({ count: 8, refused: null });
    expect(workerCount(null, undefined)).toEqual({ count: 1, refused: null });
    expect(workerCount(null, 0)).toEqual({ count: 1, refused: null });
  });

  it('says why it ignores a count it cannot follow', () => {
    for (const asked of ['0', '9', '2.5', 'many', '', ' ']) {
      const { count, refused } = workerCount(asked, 4);
      expect(count, asked).toBe(4);
      expect(refused, asked).toMatch(/not a whole number from 1 to 8; drawing with 4$/);
    }
  });
});
