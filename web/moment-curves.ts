// Force and moment against the hinge's angle, as the core viewer's `momentCurves` gives them:
// every muscle at full activation, quasi-static, over the hinge's whole range, with OpenSim
// arm26's curves beside the muscles that have one. They depend on the model alone, so the
// renderer reads them once when it opens a model.
//
// The JSON is read defensively: a curve whose length does not match its angles is dropped
// rather than drawn against the wrong angles, a reference may come with angles of its own, and
// a value that is not a finite number reads as NaN (a gap in the plot). Nothing here touches the
// DOM, so the reading and the sampling are unit-tested.

import type { MomentCurve, MomentCurves, ReferenceCurve } from './render-protocol';

function finiteArray(value: unknown): number[] | null {
  if (!Array.isArray(value)) return null;
  return value.map((v) => (typeof v === 'number' && Number.isFinite(v) ? v : NaN));
}

/** `value` as numbers over `angles`, or an empty curve when it is missing or of another length. */
function curveOver(value: unknown, angles: readonly number[]): number[] {
  const values = finiteArray(value);
  return values && values.length === angles.length ? values : [];
}

/** Angles usable for a plot: at least two, all finite, in increasing order. */
function readAngles(value: unknown): number[] | null {
  const angles = finiteArray(value);
  if (!angles || angles.length < 2 || angles.some((a, i) => Number.isNaN(a) || (i > 0 && a <= angles[i - 1]!))) return null;
  return angles;
}

function readReference(value: unknown, angles: readonly number[]): ReferenceCurve | null {
  if (typeof value !== 'object' || value === null) return null;
  const r = value as Record<string, unknown>;
  const own = readAngles(r.angles) ?? [...angles];
  const reference: ReferenceCurve = {
    angles: own,
    force: curveOver(r.force, own),
    momentArm: curveOver(r.momentArm, own),
    moment: curveOver(r.moment, own),
    source: typeof r.source === 'string' ? r.source : null,
  };
  return reference.force.length || reference.momentArm.length || reference.moment.length ? reference : null;
}

function readMuscle(value: unknown, angles: readonly number[]): MomentCurve | null {
  if (typeof value !== 'object' || value === null) return null;
  const m = value as Record<string, unknown>;
  if (typeof m.name !== 'string') return null;
  return {
    name: m.name,
    force: curveOver(m.force, angles),
    momentArm: curveOver(m.momentArm, angles),
    moment: curveOver(m.moment, angles),
    fibreLength: curveOver(m.fibreLength, angles),
    reference: readReference(m.reference, angles),
  };
}

/** The sum of the muscles' moments at each angle, for curves that came without one. */
function summedMoment(muscles: readonly MomentCurve[], count: number): number[] {
  return Array.from({ length: count }, (_, i) => muscles.reduce((sum, m) => sum + (m.moment[i] ?? NaN), 0));
}

/** Reads `momentCurves`' JSON; null for a model without a hinge, or curves that cannot be plotted. */
export function readMomentCurves(json: string): MomentCurves | null {
  let value: unknown;
  try {
    value = JSON.parse(json);
  } catch {
    return null;
  }
  if (typeof value !== 'object' || value === null) return null;
  const c = value as Record<string, unknown>;
  const angles = readAngles(c.angles);
  if (!angles || !Array.isArray(c.muscles)) return null;
  const muscles = c.muscles.map((m) => readMuscle(m, angles)).filter((m): m is MomentCurve => m !== null);
  const net = curveOver(c.netMoment, angles);
  return {
    joint: typeof c.joint === 'string' ? c.joint : '',
    angles,
    muscles,
    netMoment: net.length ? net : summedMoment(muscles, angles.length),
  };
}

/**
 * `values` (over `angles`, increasing) at `angle`, interpolated linearly; clamped to the ends
 * outside the range; NaN for an empty curve.
 */
export function valueAt(angles: readonly number[], values: readonly number[], angle: number): number {
  const n = Math.min(angles.length, values.length);
  if (n === 0 || !Number.isFinite(angle)) return NaN;
  if (angle <= angles[0]!) return values[0]!;
  if (angle >= angles[n - 1]!) return values[n - 1]!;
  let i = 1;
  while (angles[i]! < angle) i++;
  const [a0, a1] = [angles[i - 1]!, angles[i]!];
  const f = (angle - a0) / (a1 - a0);
  return values[i - 1]! + f * (values[i]! - values[i - 1]!);
}

/** The smallest and largest finite value among `curves`; [0, 1] when there is none. */
export function extent(curves: readonly (readonly number[])[]): [number, number] {
  let min = Infinity;
  let max = -Infinity;
  for (const curve of curves) {
    for (const v of curve) {
      if (!Number.isFinite(v)) continue;
      min = Math.min(min, v);
      max = Math.max(max, v);
    }
  }
  return min <= max ? [min, max] : [0, 1];
}

/**
 * Round tick values covering [min, max] (1, 2 or 5 times a power of ten apart, about `count` of
 * them), the first at or below `min` and the last at or above `max`, so the axis ends on a tick.
 */
export function niceTicks(min: number, max: number, count = 4): number[] {
  if (!(max > min)) return [min];
  const raw = (max - min) / Math.max(1, count);
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) ?? 10 * power;
  const first = Math.floor(min / step + 1e-9) * step;
  const ticks: number[] = [];
  for (let v = first; v < max + step - 1e-9 * step; v += step) ticks.push(Number(v.toPrecision(12)));
  return ticks;
}
