import { describe, expect, it } from 'vitest';
import { extent, niceTicks, readMomentCurves, valueAt } from './moment-curves';

const ANGLES = [0, 0.5, 1];

describe('reading the moment curves', () => {
  it('takes every muscle over the angles, with its reference over the same angles', () => {
    const curves = readMomentCurves(
      JSON.stringify({
        joint: 'elbow',
        angles: ANGLES,
        muscles: [
          {
            name: 'BIClong',
            force: [600, 590, 500],
            momentArm: [0.02, 0.04, 0.05],
            moment: [12, 23.6, 25],
            fibreLength: [1.3, 1.1, 0.9],
            reference: { source: 'arm26', force: [597, 596, 580], momentArm: [0.02, 0.045, 0.05], moment: [11.9, 26.8, 29], fibreLength: [1.29, 1.0, 0.8] },
          },
        ],
        netMoment: [12, 23.6, 25],
      }),
    );
    expect(curves).toEqual({
      joint: 'elbow',
      angles: ANGLES,
      muscles: [
        {
          name: 'BIClong',
          force: [600, 590, 500],
          momentArm: [0.02, 0.04, 0.05],
          moment: [12, 23.6, 25],
          fibreLength: [1.3, 1.1, 0.9],
          reference: { angles: ANGLES, source: 'arm26', force: [597, 596, 580], momentArm: [0.02, 0.045, 0.05], moment: [11.9, 26.8, 29] },
        },
      ],
      netMoment: [12, 23.6, 25],
    });
  });

  it('is null for a model without a hinge, and for JSON it cannot plot', () => {
    expect(readMomentCurves('null')).toBeNull();
    expect(readMomentCurves('not json')).toBeNull();
    expect(readMomentCurves(JSON.stringify({ joint: 'elbow', angles: [0], muscles: [] })), 'one angle').toBeNull();
    expect(readMomentCurves(JSON.stringify({ joint: 'elbow', angles: [0, 1, 0.5], muscles: [] })), 'angles out of order').toBeNull();
    expect(readMomentCurves(JSON.stringify({ joint: 'elbow', angles: ANGLES })), 'no muscles').toBeNull();
  });

  it('drops a curve of the wrong length, reads a non-number as a gap, and keeps a reference its own angles', () => {
    const curves = readMomentCurves(
      JSON.stringify({
        joint: 'elbow',
        angles: ANGLES,
        muscles: [
          { name: 'BRA', force: [1, null, 3], momentArm: [1, 2], moment: [1, 2, 3], reference: { angles: [0, 1], force: [5, 6], moment: [7, 8, 9] } },
          { name: 'TRIlong', force: [1, 2, 3], moment: [-1, -2, -3], reference: { force: [1] } },
          { force: [1, 2, 3] },
        ],
      }),
    )!;
    const [bra, tri] = curves.muscles;
    expect(curves.muscles.map((m) => m.name), 'a muscle without a name is left out').toEqual(['BRA', 'TRIlong']);
    expect(bra!.force).toEqual([1, NaN, 3]);
    expect(bra!.momentArm, 'two values over three angles').toEqual([]);
    expect(bra!.reference).toEqual({ angles: [0, 1], force: [5, 6], momentArm: [], moment: [], source: null });
    expect(tri!.reference, 'a reference with no usable curve').toBeNull();
    expect(curves.netMoment, 'summed when the JSON has none').toEqual([0, 0, 0]);
  });
});

describe('sampling a curve', () => {
  it('interpolates between the angles and holds the ends outside them', () => {
    expect(valueAt(ANGLES, [0, 10, 30], 0.25)).toBeCloseTo(5, 12);
    expect(valueAt(ANGLES, [0, 10, 30], 0.75)).toBeCloseTo(20, 12);
    expect(valueAt(ANGLES, [0, 10, 30], 1)).toBe(30);
    expect(valueAt(ANGLES, [0, 10, 30], -1)).toBe(0);
    expect(valueAt(ANGLES, [0, 10, 30], 2)).toBe(30);
    expect(valueAt(ANGLES, [], 0.5), 'an empty curve').toBeNaN();
    expect(valueAt(ANGLES, [0, 10, 30], NaN), 'no angle').toBeNaN();
  });

  it('spans the finite values of every curve', () => {
    expect(extent([[0], [3, NaN, -2], [7]])).toEqual([-2, 7]);
    expect(extent([[NaN]]), 'nothing to span').toEqual([0, 1]);
  });

  it('ticks an axis at round values that cover the range', () => {
    expect(niceTicks(0, 784)).toEqual([0, 200, 400, 600, 800]);
    expect(niceTicks(-38.2, 61)).toEqual([-50, 0, 50, 100]);
    expect(niceTicks(0, 1)).toEqual([0, 0.5, 1]);
    expect(niceTicks(0.02, 0.049, 3)).toEqual([0.02, 0.03, 0.04, 0.05]);
    expect(niceTicks(5, 5), 'a range of nothing').toEqual([5]);
  });
});
