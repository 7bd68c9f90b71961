//! The curve a muscle's path takes in one frame: a cubic Bézier from origin to insertion, kept
//! out of a wrap cylinder and measured by arc length.
//!
//! Lengths along the curve are arc lengths, measured on a fixed table of samples so that the
//! relaxed and every contracted pose measure the same way. A straight muscle's controls sit at a
//! third and two thirds of the chord, which makes the Bézier's parameter proportional to arc
//! length.
//!
//! A curve may wrap a cylinder (the triceps over the back of the elbow) the way a taut string
//! does: where the Bézier dips into it, the path leaves the Bézier along a line tangent to the
//! cylinder, runs around it and rejoins the Bézier along another tangent. Seen down the
//! cylinder's axis the lines and the arc are straight and circular; along the axis the path
//! rises evenly, so unrolled onto the surface the wrapped stretch is the shortest path between
//! its ends, as in OpenSim's cylinder wrap. Each end is the point of the Bézier nearest the
//! cylinder, going out from it, where leaving along the tangent no longer shortens the path (a
//! point where the Bézier's own direction meets the tangent line, or the muscle's end), but no
//! further from the surface than [`BAND`] times the depth the Bézier dips to: a Bézier that
//! curves away from the cylinder would otherwise be pulled straight from far off the moment it
//! touched it. When the Bézier only just touches the cylinder the wrapped stretch is a point,
//! so the length, and its rate of change with a joint's angle (the moment arm), change smoothly
//! as the curve starts to wrap.
//!
//! Plain geometry: it knows nothing of muscles, models or frames, so the model format can
//! measure a relaxed path with it and the rigs can pose one.

use glam::{DMat3, DVec2, DVec3};

/// An infinite cylinder: `axis` (unit) through `centre`, of `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrapCylinder {
    /// A point on the axis.
    pub centre: DVec3,
    /// Unit direction of the axis.
    pub axis: DVec3,
    /// Radius, in the units of `centre` (metres in a model).
    pub radius: f64,
}

impl WrapCylinder {
    /// How far `p` lies from the axis.
    pub fn distance(&self, p: DVec3) -> f64 {
        (p - self.centre).reject_from_normalized(self.axis).length()
    }
}

const ARC_SAMPLES: usize = 64;
/// Around a cylinder the path turns within a few of the arc table's samples: each interval is
/// measured in this many finer steps there.
const WRAP_STEPS: usize = 8;

/// The stretch of a path that runs around its cylinder: from the Bézier at parameter `from`
/// along a tangent line, around the cylinder, and along another tangent line back to the Bézier
/// at `to`. Points are in the cylinder's cross-section (x along `e1`, y along `e2`, from the
/// axis) and rise evenly along the axis from `rise.0` to `rise.1`.
#[derive(Clone, Copy, Debug)]
struct Wrapped {
    cylinder: WrapCylinder,
    e1: DVec3,
    e2: DVec3,
    from: f64,
    to: f64,
    /// Where the path leaves the Bézier, the two tangent points, and where it rejoins it.
    leave: DVec2,
    first: DVec2,
    last: DVec2,
    rejoin: DVec2,
    /// The tangent points' angles about the axis; the path turns from the first to the second.
    angles: (f64, f64),
    rise: (f64, f64),
}

impl Wrapped {
    fn lengths(&self) -> [f64; 3] {
        [
            self.leave.distance(self.first),
            self.cylinder.radius * (self.angles.1 - self.angles.0).abs(),
            self.last.distance(self.rejoin),
        ]
    }

    /// The point a fraction `t` of the way along the wrapped stretch.
    fn at(&self, t: f64) -> DVec3 {
        let [a, b, c] = self.lengths();
        let d = t * (a + b + c);
        let flat = if d <= a {
            self.leave.lerp(self.first, d / a.max(f64::MIN_POSITIVE))
        } else if d <= a + b {
            let turned = (d - a) / b.max(f64::MIN_POSITIVE);
            let angle = self.angles.0 + turned * (self.angles.1 - self.angles.0);
            DVec2::from_angle(angle) * self.cylinder.radius
        } else {
            self.last
                .lerp(self.rejoin, (d - a - b) / c.max(f64::MIN_POSITIVE))
        };
        let rise = self.rise.0 + t * (self.rise.1 - self.rise.0);
        self.cylinder.centre + self.e1 * flat.x + self.e2 * flat.y + self.cylinder.axis * rise
    }
}

/// The Bézier seen down a cylinder's axis: each point's place in the cross-section (from the
/// axis) and its height along the axis, at Bézier parameter u.
struct Section<'a> {
    points: &'a [DVec3; 4],
    cylinder: WrapCylinder,
    e1: DVec3,
    e2: DVec3,
}

/// The wrap is looked for on this many samples of the Bézier, then found on [`FINE`] times as
/// many where the Bézier comes near the cylinder.
const COARSE: usize = 128;
const FINE: usize = 16;

/// How far from the surface, in depths of the dip, a wrapped stretch may leave the Bézier: at 3
/// the 1 cm deep straight path of the tests was 1 mm longer than the taut string; at 10 it is
/// the taut string, and the arm's moment arms still turn without a jump as paths start to wrap.
const BAND: f64 = 10.0;

/// Where the Bézier dips into a cylinder: its first and last parameters inside, and how far
/// inside it goes at its deepest.
struct Dip {
    first: f64,
    last: f64,
    depth: f64,
}

impl Section<'_> {
    fn offset(&self, u: f64) -> DVec3 {
        bezier(self.points, u) - self.cylinder.centre
    }

    fn flat(&self, u: f64) -> DVec2 {
        let d = self.offset(u);
        DVec2::new(d.dot(self.e1), d.dot(self.e2))
    }

    fn rise(&self, u: f64) -> f64 {
        self.offset(u).dot(self.cylinder.axis)
    }

    fn inside(&self, u: f64) -> bool {
        self.flat(u).length() < self.cylinder.radius
    }

    /// The first and last Bézier parameters, on the fine samples, inside the cylinder, and how
    /// deep inside the Bézier goes.
    fn dip(&self) -> Option<Dip> {
        // Between coarse samples the Bézier strays from its chord by far less than this.
        let near = 1.1 * self.cylinder.radius;
        let coarse = |j: usize| j as f64 / COARSE as f64;
        let first = (0..=COARSE).find(|&j| self.flat(coarse(j)).length() < near)?;
        let last = (first..=COARSE)
            .rev()
            .find(|&j| self.flat(coarse(j)).length() < near)?;
        let n = COARSE * FINE;
        let fine = |k: usize| k as f64 / n as f64;
        let (lo, hi) = (
            (first.saturating_sub(1) * FINE).max(1),
            ((last + 1) * FINE).min(n - 1),
        );
        let first_in = (lo..=hi).find(|&k| self.inside(fine(k)))?;
        let last_in = (first_in..=hi).rev().find(|&k| self.inside(fine(k)))?;
        let nearest = (first_in..=last_in)
            .map(|k| self.flat(fine(k)).length())
            .fold(f64::INFINITY, f64::min);
        Some(Dip {
            first: fine(first_in),
            last: fine(last_in),
            depth: self.cylinder.radius - nearest,
        })
    }

    /// Where the taut path leaves the Bézier (`step` −1, going back from the inside parameter
    /// `start`) or rejoins it (`step` 1, going on): the parameter, the tangent point on the
    /// circle and its angle, the path turning about the axis the way `turn` (±1) says.
    ///
    /// Leaving at u costs the Bézier up to u, the tangent line and the arc from its tangent
    /// point on. The path leaves at the first local minimum of that going out from the cylinder
    /// (the taut string's point, where the Bézier runs along the tangent line), placed between
    /// coarse steps by the parabola through its neighbours, but no further from the axis than
    /// [`BAND`] times the dip's depth beyond the surface: a Bézier that curves away from the
    /// cylinder would otherwise be pulled straight from far off the moment it touches it.
    fn tangent_end(&self, turn: f64, dip: &Dip, step: f64) -> (f64, DVec2, f64) {
        let r = self.cylinder.radius;
        let band = r + BAND * dip.depth;
        // Leaving, the tangent point lies ahead of the point the way the path turns; rejoining,
        // behind it.
        let side = -step * turn;
        let end = |u: f64, point: DVec2, unwrapped: f64| {
            let angle = unwrapped + side * (r / point.length().max(r)).acos();
            (u, DVec2::from_angle(angle) * r, angle)
        };
        // The Bézier is measured from the start (costs are only compared), and angles are
        // unwrapped from one step to the next, so that the arc never jumps by a turn.
        let h = step / COARSE as f64;
        let mut u = if step < 0.0 { dip.first } else { dip.last };
        let (mut walked, mut point) = (0.0, self.flat(u));
        let mut angle = point.to_angle();
        // The last two costs outside the cylinder, newest last, with their steps' parameters.
        let mut costs: [(f64, f64, DVec2, f64); 2] = [(f64::INFINITY, u, point, angle); 2];
        loop {
            // The last step stops at the muscle's end.
            let next = (u + h).clamp(0.0, 1.0);
            if next == u {
                return end(u, point, angle);
            }
            let p = self.flat(next);
            if p.length() >= band {
                // Where the Bézier crosses the band, between this step and the last.
                let (mut a, mut b) = (u, next);
                for _ in 0..30 {
                    let mid = 0.5 * (a + b);
                    if self.flat(mid).length() < band {
                        a = mid;
                    } else {
                        b = mid;
                    }
                }
                let crossing = self.flat(a);
                return end(a, crossing, angle + point.angle_to(crossing));
            }
            walked += point.distance(p);
            angle += point.angle_to(p);
            (u, point) = (next, p);
            let rho = p.length();
            if rho < r {
                continue;
            }
            let tangent_angle = angle + side * (r / rho).acos();
            let cost = -walked + (rho * rho - r * r).sqrt() + step * turn * r * tangent_angle;
            let [older, last] = costs;
            if cost > last.0 {
                // The minimum lies at the last step; between its neighbours where it has both.
                let (a, b, c) = (older.0, last.0, cost);
                let shift = match a.is_finite() {
                    true => (0.5 * (a - c) / (a - 2.0 * b + c)).clamp(-1.0, 1.0),
                    false => 0.0,
                };
                let at = (last.1 + shift * h).clamp(0.0, 1.0);
                let refined = self.flat(at);
                return end(at, refined, last.3 + last.2.angle_to(refined));
            }
            costs = [last, (cost, u, point, angle)];
        }
    }

    /// The angle the Bézier turns through about the axis from parameter `from` to `to`.
    fn turned(&self, from: f64, to: f64) -> f64 {
        let steps = ((to - from) * COARSE as f64).ceil().max(1.0) as usize;
        let at = |i: usize| self.flat(from + (to - from) * i as f64 / steps as f64);
        (0..steps).map(|i| at(i).angle_to(at(i + 1))).sum()
    }
}

/// How the path wraps `cylinder`, where the Bézier through `points` dips into it.
fn wrap_around(points: &[DVec3; 4], cylinder: WrapCylinder) -> Option<Wrapped> {
    let e1 = cylinder.axis.any_orthonormal_vector();
    let section = Section {
        points,
        cylinder,
        e1,
        e2: cylinder.axis.cross(e1),
    };
    let dip = section.dip()?;
    // The Bézier passes the axis turning one way about it; the path goes round that way.
    let turn = section.turned(dip.first, dip.last).signum();
    let (from, first, a0) = section.tangent_end(turn, &dip, -1.0);
    let (to, last, a1) = section.tangent_end(turn, &dip, 1.0);
    // The arc turns from the first tangent point to the second, less than a full turn.
    let angles = (
        a0,
        a0 + turn * (turn * (a1 - a0)).rem_euclid(std::f64::consts::TAU),
    );
    Some(Wrapped {
        cylinder,
        e1: section.e1,
        e2: section.e2,
        from,
        to,
        leave: section.flat(from),
        first,
        last,
        rejoin: section.flat(to),
        angles,
        rise: (section.rise(from), section.rise(to)),
    })
}

/// A path's curve in one frame: four Bézier points, how it wraps its cylinder in this frame if
/// it does, and the arc-length table of the two together.
#[derive(Clone, Debug)]
pub struct Curve {
    points: [DVec3; 4],
    /// The stretch around the wrap cylinder where the Bézier dips into it in this frame; `None`
    /// where it stays clear, and the path is the plain Bézier.
    wrap: Option<Wrapped>,
    /// Arc length from the origin to sample i (Bézier parameter i / ARC_SAMPLES).
    arc: [f64; ARC_SAMPLES + 1],
}

impl Curve {
    /// The plain Bézier through `points`, with no wrap cylinder.
    pub fn new(points: [DVec3; 4]) -> Curve {
        Curve::wrapping(points, None)
    }

    /// The Bézier through `points`, wrapping `wrap` where it dips into it.
    pub fn wrapping(points: [DVec3; 4], wrap: Option<WrapCylinder>) -> Curve {
        let mut path = Curve {
            points,
            wrap: wrap.and_then(|w| wrap_around(&points, w)),
            arc: [0.0; ARC_SAMPLES + 1],
        };
        let steps = if path.wrap.is_some() { WRAP_STEPS } else { 1 };
        let mut previous = points[0];
        for i in 1..=ARC_SAMPLES {
            let mut length = 0.0;
            for j in 1..=steps {
                let p = path.at(((i - 1) * steps + j) as f64 / (ARC_SAMPLES * steps) as f64);
                length += (p - previous).length();
                previous = p;
            }
            path.arc[i] = path.arc[i - 1] + length;
        }
        path
    }

    /// The point at Bézier parameter `u`, or on the wrapped stretch that takes its place.
    fn at(&self, u: f64) -> DVec3 {
        match self.wrap {
            Some(w) if u > w.from && u < w.to => w.at((u - w.from) / (w.to - w.from)),
            _ => bezier(&self.points, u),
        }
    }

    /// Whether any of the path lies on its wrap cylinder in this frame.
    pub fn wraps(&self) -> bool {
        self.wrap.is_some()
    }

    /// The radius of the cylinder the path wraps in this frame, if it wraps one: round it the
    /// path bends no tighter than that (a helix on a cylinder curves at most as its circle).
    pub fn wrap_radius(&self) -> Option<f64> {
        self.wrap.map(|w| w.cylinder.radius)
    }

    /// Arc length from origin to insertion, wrap included.
    pub fn length(&self) -> f64 {
        self.arc[ARC_SAMPLES]
    }

    /// The four Bézier points, origin first, whether or not the path wraps.
    pub fn points(&self) -> &[DVec3; 4] {
        &self.points
    }

    /// The Bézier parameter at arc length `s` from the origin, clamped to the path.
    fn parameter_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.length());
        let i = self.arc.partition_point(|&a| a < s).clamp(1, ARC_SAMPLES);
        let span = self.arc[i] - self.arc[i - 1];
        let within = if span > 0.0 {
            (s - self.arc[i - 1]) / span
        } else {
            0.0
        };
        (i as f64 - 1.0 + within) / ARC_SAMPLES as f64
    }

    /// The point at arc length `s` from the origin, clamped to the path.
    pub fn point_at(&self, s: f64) -> DVec3 {
        self.at(self.parameter_at(s))
    }

    /// Unit tangent at arc length `s`; the chord's direction where the curve has none.
    pub fn tangent_at(&self, s: f64) -> DVec3 {
        let u = self.parameter_at(s);
        if self.wrap.is_some() {
            // Around the cylinder the path is no Bézier: a central difference over a thousandth
            // of the curve stands in for its derivative.
            const H: f64 = 5e-4;
            let (a, b) = ((u - H).max(0.0), (u + H).min(1.0));
            if let Some(t) = (self.at(b) - self.at(a)).try_normalize() {
                return t;
            }
        }
        let [p0, p1, p2, p3] = self.points;
        let v = 1.0 - u;
        let d = 3.0 * v * v * (p1 - p0) + 6.0 * v * u * (p2 - p1) + 3.0 * u * u * (p3 - p2);
        d.try_normalize()
            .unwrap_or_else(|| (p3 - p0).normalize_or(DVec3::X))
    }
}

pub(crate) fn bezier(p: &[DVec3; 4], u: f64) -> DVec3 {
    let v = 1.0 - u;
    p[0] * (v * v * v) + p[1] * (3.0 * v * v * u) + p[2] * (3.0 * v * u * u) + p[3] * (u * u * u)
}

/// A right-handed frame whose columns are (across, through, along): the belly's width runs
/// along the first, its thickness along the second, its length along `axis`.
pub fn belly_frame(axis: DVec3, width_axis: DVec3) -> DMat3 {
    let across = (width_axis - axis * width_axis.dot(axis))
        .try_normalize()
        .unwrap_or_else(|| axis.any_orthonormal_vector());
    DMat3::from_cols(across, axis.cross(across), axis)
}

#[cfg(test)]
mod tests {
    use super::*;

    const WRAP: WrapCylinder = WrapCylinder {
        centre: DVec3::ZERO,
        axis: DVec3::Z,
        radius: 0.02,
    };

    /// A straight path from (−0.1, −0.01) to (0.1, −0.01), passing 1 cm below the axis.
    fn line(offset: f64, wrap: Option<WrapCylinder>) -> Curve {
        let (a, b) = (
            DVec3::new(-0.1, -offset, 0.0),
            DVec3::new(0.1, -offset, 0.0),
        );
        Curve::wrapping([a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b], wrap)
    }

    #[test]
    fn a_wrapped_path_is_the_taut_string_around_the_cylinder() {
        // From each end a line tangent to the cylinder, and the arc between the tangent points
        // under the axis.
        let r = 0.02f64;
        let rho = (0.1f64 * 0.1 + 0.01 * 0.01).sqrt();
        let tangent = (rho * rho - r * r).sqrt();
        let beta = (r / rho).acos();
        // Each end lies atan(0.01/0.1) below the x axis, seen from the axis; each tangent point
        // is β further round.
        let turned = std::f64::consts::PI - 2.0 * 0.01f64.atan2(0.1) - 2.0 * beta;
        let want = 2.0 * tangent + r * turned;
        let wrapped = line(0.01, Some(WRAP));
        assert!(
            (wrapped.length() - want).abs() < 2e-6,
            "{} m, want {want}",
            wrapped.length()
        );
        assert!((line(0.01, None).length() - 0.2).abs() < 1e-12);
        assert!(wrapped.wraps() && !line(0.01, None).wraps());
        let steps = 400;
        for i in 0..=steps {
            let s = wrapped.length() * i as f64 / steps as f64;
            let p = wrapped.point_at(s);
            assert!(WRAP.distance(p) > 0.02 - 1e-9, "{p} at {s} m is inside");
            let t = wrapped.tangent_at(s);
            assert!(
                (t.length() - 1.0).abs() < 1e-9 && t.x > 0.0,
                "tangent {t} at {s} m"
            );
        }
        // Under the axis, the path runs along the bottom of the cylinder.
        let bottom = wrapped.point_at(0.5 * wrapped.length());
        assert!(
            (bottom - DVec3::new(0.0, -0.02, 0.0)).length() < 1e-6,
            "{bottom}"
        );
    }

    #[test]
    fn a_path_starts_to_wrap_without_a_jump_in_length_or_its_rate_of_change() {
        // Lowering the line onto the cylinder, 20 µm at a time: its length grows from 0.2 m
        // with a slope that starts at zero, like a square root, and never jumps.
        let h = 2e-5;
        let lengths: Vec<f64> = (0..=100)
            .map(|i| line(0.021 - i as f64 * h, Some(WRAP)).length())
            .collect();
        let slopes: Vec<f64> = lengths.windows(2).map(|w| (w[1] - w[0]) / h).collect();
        assert!(
            (lengths[50] - 0.2).abs() < 1e-12,
            "{} m touching the cylinder",
            lengths[50]
        );
        let deep = slopes[99];
        assert!(
            slopes[50] < 0.2 * deep,
            "the slope starts at {:.4} (a millimetre in, {deep:.4})",
            slopes[50]
        );
        for (i, pair) in slopes.windows(2).enumerate() {
            assert!(
                (pair[1] - pair[0]).abs() < 0.02,
                "at {:.5} m below the axis the slope jumps from {:.4} to {:.4}",
                0.021 - (i + 1) as f64 * h,
                pair[0],
                pair[1]
            );
        }
    }
}
