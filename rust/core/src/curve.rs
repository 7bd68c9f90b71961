//! The curve a muscle's path takes in one frame: a cubic Bézier from origin to insertion, kept
//! out of a wrap cylinder and measured by arc length.
//!
//! Lengths along the curve are arc lengths, measured on a fixed table of samples so that the
//! relaxed and every contracted pose measure the same way. A straight muscle's controls sit at a
//! third and two thirds of the chord, which makes the Bézier's parameter proportional to arc
//! length.
//!
//! A curve may wrap a cylinder (the triceps over the back of the elbow): every point of the
//! Bézier that falls inside it is moved straight out from its axis onto its surface, so the curve
//! runs along the cylinder where the Bézier would cut through it, and is longer by as much.
//!
//! Plain geometry: it knows nothing of muscles, models or frames, so the model format can
//! measure a relaxed path with it and the rigs can pose one.

use glam::{DMat3, DVec3};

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

    /// `p` moved straight out from the axis onto the surface where it lies inside; as it is
    /// elsewhere, and on the axis itself, where no direction is straight out.
    pub fn push(&self, p: DVec3) -> DVec3 {
        let off = (p - self.centre).reject_from_normalized(self.axis);
        let d = off.length();
        if d >= self.radius || d < 1e-12 {
            p
        } else {
            p + off * ((self.radius - d) / d)
        }
    }
}

const ARC_SAMPLES: usize = 64;

/// A path's curve in one frame: four Bézier points, the cylinder it wraps in this frame if any,
/// and the arc-length table of the two together.
#[derive(Clone, Debug)]
pub struct Curve {
    points: [DVec3; 4],
    /// The wrap cylinder where the Bézier enters it in this frame; `None` where it stays clear,
    /// and the path is the plain Bézier.
    wrap: Option<WrapCylinder>,
    /// Arc length from the origin to sample i (Bézier parameter i / ARC_SAMPLES).
    arc: [f64; ARC_SAMPLES + 1],
}

impl Curve {
    /// The plain Bézier through `points`, with no wrap cylinder.
    pub fn new(points: [DVec3; 4]) -> Curve {
        Curve::wrapping(points, None)
    }

    /// The Bézier through `points`, kept out of `wrap`.
    pub fn wrapping(points: [DVec3; 4], wrap: Option<WrapCylinder>) -> Curve {
        // Around a cylinder the curve turns within a few samples: each interval is measured in
        // finer steps there, so the length does not cut the corner.
        const WRAP_STEPS: usize = 32;
        let samples = ARC_SAMPLES * WRAP_STEPS;
        let wrap = wrap.filter(|w| {
            (1..samples).any(|k| w.distance(bezier(&points, k as f64 / samples as f64)) < w.radius)
        });
        let mut path = Curve {
            points,
            wrap,
            arc: [0.0; ARC_SAMPLES + 1],
        };
        let steps = if wrap.is_some() { WRAP_STEPS } else { 1 };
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

    /// The point at Bézier parameter `u`, pushed out of the wrap cylinder.
    fn at(&self, u: f64) -> DVec3 {
        let p = bezier(&self.points, u);
        self.wrap.map_or(p, |w| w.push(p))
    }

    /// Whether any of the path lies on its wrap cylinder in this frame.
    pub fn wraps(&self) -> bool {
        self.wrap.is_some()
    }

    /// Arc length from origin to insertion, wrap included.
    pub fn length(&self) -> f64 {
        self.arc[ARC_SAMPLES]
    }

    /// The four Bézier points, origin first, before any push out of the cylinder.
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
            // On the cylinder the pushed curve has no closed-form derivative: a central
            // difference over a thousandth of the curve stands in.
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

    #[test]
    fn points_inside_the_wrap_cylinder_move_straight_out_onto_it() {
        let inside = DVec3::new(0.006, -0.008, 0.3);
        let pushed = WRAP.push(inside);
        assert!((WRAP.distance(pushed) - 0.02).abs() < 1e-15, "{pushed}");
        assert_eq!(pushed.z, 0.3, "moved along the axis");
        let out = DVec3::new(pushed.x, pushed.y, 0.0).normalize();
        assert!(
            out.dot(DVec3::new(0.6, -0.8, 0.0)) > 1.0 - 1e-12,
            "not straight out: {pushed}"
        );
        let outside = DVec3::new(0.03, 0.0, -1.0);
        assert_eq!(WRAP.push(outside), outside);
        assert_eq!(
            WRAP.push(DVec3::new(0.0, 0.0, 0.5)),
            DVec3::new(0.0, 0.0, 0.5),
            "on the axis"
        );
    }

    #[test]
    fn a_wrapped_path_runs_along_the_cylinder_and_is_longer_by_the_arc() {
        // A straight path 1 cm below the axis: the cylinder takes the 120° arc between the points
        // where the line meets it, in place of the chord between them.
        let line = |wrap| {
            let (a, b) = (DVec3::new(-0.1, -0.01, 0.0), DVec3::new(0.1, -0.01, 0.0));
            Curve::wrapping([a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b], wrap)
        };
        let half_chord = (0.02f64 * 0.02 - 0.01 * 0.01).sqrt();
        let want = 2.0 * (0.1 - half_chord) + 0.02 * 2.0 * std::f64::consts::FRAC_PI_3;
        let wrapped = line(Some(WRAP));
        // Where the line meets the cylinder the path turns a corner, which the arc-length table
        // cuts by a fraction of one of its steps (hundredths of a millimetre here).
        assert!(
            (wrapped.length() - want).abs() < 5e-5,
            "{} m, want {want}",
            wrapped.length()
        );
        assert!((line(None).length() - 0.2).abs() < 1e-12);
        assert!(wrapped.wraps() && !line(None).wraps());
        let steps = 400;
        for i in 0..=steps {
            let s = wrapped.length() * i as f64 / steps as f64;
            let p = wrapped.point_at(s);
            assert!(WRAP.distance(p) > 0.02 - 1e-12, "{p} at {s} m is inside");
            let t = wrapped.tangent_at(s);
            assert!(
                (t.length() - 1.0).abs() < 1e-9 && t.x > 0.0,
                "tangent {t} at {s} m"
            );
        }
        // Under the axis, the path runs along the bottom of the cylinder.
        assert!(
            (wrapped.point_at(0.5 * wrapped.length()) - DVec3::new(0.0, -0.02, 0.0)).length()
                < 1e-6
        );
    }
}
