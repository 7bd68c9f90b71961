import { describe, expect, it } from 'vitest';
import type { PartInfo } from '../parts';
import { Store, defaultState } from '../state';
import type { MuscleReadout } from '../render-protocol';
import { jointState, muscleState, readCommand, stateChange, stateReply, type ApiHost } from './embed-api';

const PARTS: PartInfo[] = [
  { name: 'BIClong', kind: 'muscle', attached: [1], notes: {} },
  { name: 'humerus', kind: 'bone', attached: [0], notes: {} },
];

/** A host showing `PARTS`, with the state `store` holds. */
function host(store = new Store()): ApiHost {
  return {
    store,
    afterDraw: (callback) => callback(),
    onDraw: () => undefined,
    muscles: () => [],
    joints: () => [],
    parts: () => PARTS,
    onUserSelect: () => undefined,
    snapshot: () => Promise.resolve(''),
    pageUrl: () => 'https://localhost/',
  };
}

describe('reading commands', () => {
  it('takes every command the API declares, with its fields', () => {
    for (const type of ['getState', 'play', 'pause', 'snapshot'] as const) expect(readCommand({ myomorph: 1, type }, 30)).toEqual({ type });
    expect(readCommand({ myomorph: 1, type: 'seek', frame: 29 }, 30)).toEqual({ type: 'seek', frame: 29 });
    expect(readCommand({ myomorph: 1, id: 7, type: 'set', params: { degree: 1, shading: 'phong' } }, 30)).toEqual({
      type: 'set',
      params: { degree: 1, shading: 'phong' },
    });
    expect(readCommand({ myomorph: 1, type: 'select', part: 'BIClong' }, 30)).toEqual({ type: 'select', part: 'BIClong' });
    expect(readCommand({ myomorph: 1, type: 'select', part: null }, 30)).toEqual({ type: 'select', part: null });
    expect(readCommand({ myomorph: 1, type: 'hide', parts: ['humerus'] }, 30)).toEqual({ type: 'hide', parts: ['humerus'] });
    expect(readCommand({ myomorph: 1, type: 'show', parts: [] }, 30)).toEqual({ type: 'show', parts: [] });
    expect(readCommand({ myomorph: 1, type: 'labels', on: true }, 30)).toEqual({ type: 'labels', on: true });
  });

  it('says why a message is not a command it can carry out', () => {
    expect(readCommand({ myomorph: 1, type: 'seek', frame: 30 }, 30)).toBe('seek needs an integer frame from 0 to 29, got 30');
    expect(readCommand({ myomorph: 1, type: 'seek', frame: 1.5 }, 30)).toBe('seek needs an integer frame from 0 to 29, got 1.5');
    expect(readCommand({ myomorph: 1, type: 'set', params: 'degree=1' }, 30)).toBe('`params` must be an object');
    expect(readCommand({ myomorph: 1, type: 'set', params: { degree: Infinity } }, 30)).toBe('params.degree must be a string or a finite number');
    expect(readCommand({ myomorph: 1, type: 'select' }, 30)).toBe('select needs `part`, a part name or null');
    expect(readCommand({ myomorph: 1, type: 'hide', parts: 'humerus' }, 30)).toBe('hide needs `parts`, an array of part names');
    expect(readCommand({ myomorph: 1, type: 'show', parts: [1] }, 30)).toBe('show needs `parts`, an array of part names');
    expect(readCommand({ myomorph: 1, type: 'labels', on: 1 }, 30)).toBe('labels needs `on`, true or false');
    expect(readCommand({ myomorph: 1, type: 'explode' }, 30)).toBe(
      'unknown command "explode"; expected set, play, pause, seek, select, hide, show, labels, getState or snapshot',
    );
  });
});

describe('commands naming parts', () => {
  it('change the selection, the hidden parts and the labels', () => {
    const store = new Store({ ...defaultState(), select: 'BIClong' });
    expect(stateChange({ type: 'select', part: 'humerus' }, host(store))).toEqual({ select: 'humerus' });
    expect(stateChange({ type: 'select', part: null }, host(store))).toEqual({ select: null });
    expect(stateChange({ type: 'hide', parts: ['BIClong'] }, host(store)), 'hiding the selection clears it').toEqual({ hide: ['BIClong'], select: null });
    expect(stateChange({ type: 'labels', on: true }, host(store))).toEqual({ labels: true });
  });

  it('refuse a part the model lacks, naming it and the parts there are', () => {
    const why = "unknown part \"tibia\"; the model's parts are BIClong, humerus";
    expect(stateChange({ type: 'select', part: 'tibia' }, host())).toBe(why);
    expect(stateChange({ type: 'hide', parts: ['humerus', 'tibia'] }, host())).toBe(why);
    expect(stateChange({ type: 'show', parts: ['tibia'] }, host())).toBe(why);
    expect(stateChange({ type: 'set', params: { select: 'tibia' } }, host())).toBe(why);
    expect(stateChange({ type: 'set', params: { hide: 'humerus,tibia' } }, host())).toBe(why);
  });

  it('leave the names of a set that opens another model to that model', () => {
    const change = stateChange({ type: 'set', params: { preset: 'arm', select: 'TRIlong' } }, host());
    expect(change).toMatchObject({ preset: 'arm', select: 'TRIlong' });
  });
});

/** A readout as the core gives it, every field distinct. */
const BICEPS: MuscleReadout = {
  name: 'BIClong',
  kind: 'bellies',
  length: 0.31,
  relaxedLength: 0.36,
  bellyLength: 0.13,
  relaxedBellyLength: 0.16,
  volume: 8.2e-5,
  relaxedVolume: 8.3e-5,
  fibreLength: 1.04,
  pennation: 0.05,
  velocity: -0.41,
  excitation: 1,
  activation: 0.98,
  activeForce: 560,
  passiveForce: 3,
  force: 563,
  maxForce: 624.3,
  momentArm: 0.048,
  moment: 27.3,
};

describe('the state a host reads', () => {
  it('gives each muscle its mechanics under the API names, pennation in degrees', () => {
    const m = muscleState(BICEPS);
    expect(m).toEqual({
      name: 'BIClong',
      length: BICEPS.length,
      volume: BICEPS.volume,
      fibre_length: BICEPS.fibreLength,
      pennation: expect.closeTo((0.05 * 180) / Math.PI, 12),
      velocity: BICEPS.velocity,
      active_force: BICEPS.activeForce,
      passive_force: BICEPS.passiveForce,
      force: BICEPS.force,
      moment_arm: BICEPS.momentArm,
    });
    expect(muscleState({ ...BICEPS, momentArm: null }).moment_arm, 'no hinge').toBeNull();
  });

  it('gives the joints with their angles in degrees', () => {
    expect(jointState({ name: 'elbow', angle: Math.PI / 2 })).toEqual({ name: 'elbow', angle: 90 });
    const withJoints: ApiHost = { ...host(), muscles: () => [muscleState(BICEPS)], joints: () => [jointState({ name: 'elbow', angle: Math.PI })] };
    const { state } = stateReply(withJoints);
    expect(state.joints).toEqual([{ name: 'elbow', angle: 180 }]);
    expect(state.muscles.map((m) => m.name)).toEqual(['BIClong']);
  });
});
