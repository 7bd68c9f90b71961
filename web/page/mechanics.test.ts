import { describe, expect, it } from 'vitest';
import { translator } from '../i18n';
import type { MuscleReadout } from '../render-protocol';
import { MECHANICS_COLUMNS, columnsFor, formatReading, netMomentText } from './mechanics';

/** A long head of biceps halfway through elbow flexion, as the core reports it. */
const BICEPS: MuscleReadout = {
  name: 'BIClong',
  kind: 'bellies',
  length: 0.31234,
  relaxedLength: 0.3635,
  bellyLength: 0.13,
  relaxedBellyLength: 0.16,
  volume: 8.2e-5,
  relaxedVolume: 8.2e-5,
  fibreLength: 1.04567,
  pennation: 0.05,
  velocity: -0.41234,
  excitation: 1,
  activation: 1,
  activeForce: 560.04,
  passiveForce: 0,
  force: 560.04,
  maxForce: 624.3,
  momentArm: 0.04876,
  moment: 27.3,
};

describe('mechanics readings', () => {
  it('are written at a fixed precision with a true minus sign, never as minus zero', () => {
    expect(formatReading(1.23456, 2)).toBe('1.23');
    expect(formatReading(-0.41234, 2)).toBe('−0.41');
    expect(formatReading(-0.001, 2), 'rounds to zero').toBe('0.00');
    expect(formatReading(-0, 1)).toBe('0.0');
    expect(formatReading(null, 2)).toBe('—');
    expect(formatReading(NaN, 2)).toBe('—');
  });

  it('give each column in its header unit: cm, l/l₀, degrees, l₀/s, N and N·m', () => {
    const cells = Object.fromEntries(MECHANICS_COLUMNS.map((c) => [c.field, formatReading(c.value(BICEPS), c.digits)]));
    expect(cells).toEqual({
      length: '31.23',
      fibre_length: '1.046',
      pennation: '2.9',
      velocity: '−0.41',
      active_force: '560.0',
      passive_force: '0.0',
      force: '560.0',
      moment_arm: '4.88',
      moment: '27.30',
    });
  });

  it('leave the moment arm and moment out for a model without a hinge', () => {
    const fusiform = { ...BICEPS, name: 'fusiform', momentArm: null, moment: null };
    expect(columnsFor([BICEPS]).map((c) => c.field)).toContain('moment');
    expect(columnsFor([fusiform]).map((c) => c.field)).toEqual(['length', 'fibre_length', 'pennation', 'velocity', 'active_force', 'passive_force', 'force']);
  });
});

describe('the net moment line', () => {
  const elbow = [{ name: 'elbow', angle: Math.PI / 2 }];

  it('names the joint, its angle and which way the net moment turns it, in English and Russian', () => {
    expect(netMomentText(elbow, 12.345, translator('en'))).toBe('Elbow at 90.0°: net moment 12.35 N·m, flexing.');
    expect(netMomentText(elbow, -3.2, translator('en'))).toBe('Elbow at 90.0°: net moment −3.20 N·m, extending.');
    expect(netMomentText(elbow, -0.001, translator('en'))).toBe('Elbow at 90.0°: net moment 0.00 N·m, balanced.');
    expect(netMomentText(elbow, 12.345, translator('ru'))).toBe('Локоть, угол 90.0°: суммарный момент 12.35 Н·м, сгибающий.');
  });

  it('is absent without a hinge', () => {
    expect(netMomentText([], null, translator('en'))).toBeNull();
    expect(netMomentText(elbow, null, translator('en'))).toBeNull();
  });
});
