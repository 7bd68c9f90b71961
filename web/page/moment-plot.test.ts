import { describe, expect, it } from 'vitest';
import { translator } from '../i18n';
import type { MomentCurves } from '../render-protocol';
import { describeMomentPlot, jointAngle, muscleColour } from './moment-plot';

const CURVES: MomentCurves = {
  joint: 'elbow',
  angles: [0, Math.PI / 2],
  muscles: [
    {
      name: 'BIClong',
      force: [600, 500],
      momentArm: [0.02, 0.05],
      moment: [12, 25],
      fibreLength: [1.3, 0.9],
      reference: { angles: [0, Math.PI / 2], force: [597, 596], momentArm: [0.02, 0.049], moment: [11.9, 29.3], source: 'arm26' },
    },
    { name: 'mine', force: [100, 100], momentArm: [-0.02, -0.02], moment: [-2, -2], fibreLength: [1, 1], reference: null },
  ],
  netMoment: [10, 23],
};

describe('the moment plot', () => {
  it('says what each muscle and its arm26 reference give at the angle shown', () => {
    expect(describeMomentPlot(CURVES, Math.PI / 4, translator('en'))).toBe(
      'Elbow from 0° to 90°; solid lines: this model, dashed: OpenSim arm26. At 45.0°, the frame shown: ' +
        'BIClong 550 N, 18.5 N·m (arm26: 597 N, 20.6 N·m); mine 100 N, −2.0 N·m; net moment 16.5 N·m.',
    );
    expect(describeMomentPlot(CURVES, 0, translator('ru'))).toContain('BIClong 600 Н, 12.0 Н·м (arm26: 597 Н, 11.9 Н·м)');
  });

  it('marks the angle of the joint the curves are about', () => {
    expect(jointAngle(CURVES, [{ name: 'wrist', angle: 2 }, { name: 'elbow', angle: 1 }])).toBe(1);
    expect(jointAngle(CURVES, [{ name: 'hinge', angle: 0.5 }]), 'the model names its one hinge otherwise').toBe(0.5);
    expect(jointAngle(CURVES, []), 'no joint in the frame').toBeNaN();
  });

  it('gives each muscle its own colour, the same for its curve and its reference', () => {
    const colours = CURVES.muscles.map((_, i) => muscleColour(i));
    expect(new Set(colours).size).toBe(colours.length);
    expect(muscleColour(8), 'colours repeat after the palette').toBe(muscleColour(0));
  });
});
