//! A muscle's line of action: a cubic Bézier from origin to insertion, with a tendon at each
//! end and the belly between them.
//!
//! Lengths along the path are arc lengths, measured on a fixed table of samples so that the
//! relaxed and every contracted pose measure the same way. A muscle without control points is
//! straight: its controls sit at a third and two thirds of the chord, which makes the Bézier's
//! parameter proportional to arc length.
//!
//! A path may wrap a cylinder (the triceps over the back of the elbow): every point of the
//! Bézier that falls inside it is moved straight out from its axis onto its surface, so the path
//! runs along the cylinder where the Bézier would cut through it, and is longer by as much.

use glam::{DMat3, DQuat, DVec3, Vec3};

use crate::contraction::{Contraction, ContractionKind};
use crate::model::Hinge;

/// Where a path point is fixed: a point in the relaxed pose, carried by `bone` when the hinge
/// moves that bone.
#[derive(Clone, Debug, PartialEq)]
pub struct Attachment {
    pub point: DVec3,
    pub bone: Option<String>,
}

/// Which end stays put when a muscle shortens without a hinge to move its bones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FixedEnd {
    Origin,
    Insertion,
}

/// The tendons at either end; their lengths never change.
#[derive(Clone, Debug, PartialEq)]
pub struct Tendons {
    pub origin_length: f64,
    pub insertion_length: f64,
    pub radius: f64,
    /// Linear RGB in [0, 1].
    pub colour: Vec3,
}

/// A belly's relaxed cross-section at its widest, and which way is "across".
#[derive(Clone, Debug, PartialEq)]
pub struct BellySize {
    pub width: f64,
    pub thickness: f64,
    /// The width is measured along this direction, projected off the muscle's axis.
    pub width_axis: DVec3,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MusclePath {
    pub origin: Attachment,
    pub insertion: Attachment,
    /// The Bézier's two inner control points; `None` for a straight muscle.
    pub controls: Option<[Attachment; 2]>,
    pub fixed_end: FixedEnd,
    pub tendons: Tendons,
    /// A cylinder the path stays out of, fixed in the model (it does not turn with the hinge).
    pub wrap: Option<WrapCylinder>,
}

/// An infinite cylinder: `axis` (unit) through `centre`, of `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrapCylinder {
    pub centre: DVec3,
    pub axis: DVec3,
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

/// Where the hinge stands in one frame; it places attachments on the bones it moves.
#[derive(Clone, Copy, Debug)]
pub struct Placement<'a> {
    pub hinge: Option<(&'a Hinge, f64)>,
}

impl Placement<'_> {
    pub const RELAXED: Placement<'static> = Placement { hinge: None };

    pub fn place(&self, attachment: &Attachment) -> DVec3 {
        match (self.hinge, &attachment.bone) {
            (Some((hinge, angle)), Some(bone)) if hinge.bones.contains(bone) => {
                hinge.rotate(attachment.point, angle)
            }
            _ => attachment.point,
        }
    }

    /// The hinge's rotation at this frame, for the bones it moves.
    pub fn rotation(&self) -> Option<(DVec3, DQuat)> {
        self.hinge
            .map(|(hinge, angle)| (hinge.pivot, DQuat::from_axis_angle(hinge.axis, angle)))
    }
}

const ARC_SAMPLES: usize = 64;

/// The path in one frame: four Bézier points, the cylinder it wraps in this frame if any, and
/// the arc-length table of the two together.
#[derive(Clone, Debug)]
pub struct PosedPath {
    points: [DVec3; 4],
    /// The wrap cylinder where the Bézier enters it in this frame; `None` where it stays clear,
    /// and the path is the plain Bézier.
    wrap: Option<WrapCylinder>,
    /// Arc length from the origin to sample i (Bézier parameter i / ARC_SAMPLES).
    arc: [f64; ARC_SAMPLES + 1],
}

impl PosedPath {
    pub fn new(points: [DVec3; 4]) -> PosedPath {
        PosedPath::wrapping(points, None)
    }

    /// The Bézier through `points`, kept out of `wrap`.
    pub fn wrapping(points: [DVec3; 4], wrap: Option<WrapCylinder>) -> PosedPath {
        // Around a cylinder the curve turns within a few samples: each interval is measured in
        // finer steps there, so the length does not cut the corner.
        const WRAP_STEPS: usize = 32;
        let samples = ARC_SAMPLES * WRAP_STEPS;
        let wrap = wrap.filter(|w| {
            (1..samples).any(|k| w.distance(bezier(&points, k as f64 / samples as f64)) < w.radius)
        });
        let mut path = PosedPath {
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

    pub fn length(&self) -> f64 {
        self.arc[ARC_SAMPLES]
    }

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

fn bezier(p: &[DVec3; 4], u: f64) -> DVec3 {
    let v = 1.0 - u;
    p[0] * (v * v * v) + p[1] * (3.0 * v * v * u) + p[2] * (3.0 * v * u * u) + p[3] * (u * u * u)
}

/// Why a path cannot take the shape a frame asks of it.
#[derive(Clone, Debug, PartialEq)]
pub enum PathError {
    /// The tendons are as long as the whole path, leaving nothing for the belly.
    NoBelly { path_length: f64, tendons: f64 },
    /// Squeezing the path flat along its chord still leaves it longer than the target.
    CannotShorten { target: f64, shortest: f64 },
}

impl std::fmt::Display for PathError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PathError::NoBelly { path_length, tendons } => write!(
                f,
                "the tendons ({tendons:.4} m together) leave no room for the belly on a {path_length:.4} m path"
            ),
            PathError::CannotShorten { target, shortest } => write!(
                f,
                "cannot shorten the belly to {target:.4} m: the curved path's belly is at least {shortest:.4} m"
            ),
        }
    }
}

impl MusclePath {
    pub fn tendon_total(&self) -> f64 {
        self.tendons.origin_length + self.tendons.insertion_length
    }

    /// The path's Bézier points as placed in one frame, before any hingeless shortening.
    fn placed(&self, placement: &Placement) -> [DVec3; 4] {
        let o = placement.place(&self.origin);
        let i = placement.place(&self.insertion);
        match &self.controls {
            Some([c1, c2]) => [o, placement.place(c1), placement.place(c2), i],
            None => [o, o + (i - o) / 3.0, o + (i - o) * (2.0 / 3.0), i],
        }
    }

    /// The relaxed path: every attachment where the model put it.
    pub fn relaxed(&self) -> PosedPath {
        PosedPath::wrapping(self.placed(&Placement::RELAXED), self.wrap)
    }

    /// The path in one frame. With a hinge, the bones place the attachments and the belly takes
    /// whatever length results. Without one, an isotonic contraction shortens the belly to
    /// (1 − max_shortening·d) of its relaxed length by drawing the free end and the controls
    /// towards the fixed end along the relaxed chord, keeping their offsets from the chord.
    pub fn posed(
        &self,
        placement: &Placement,
        contraction: &Contraction,
        max_shortening: f64,
    ) -> Result<PosedPath, PathError> {
        let placed = self.placed(placement);
        let path = PosedPath::wrapping(placed, self.wrap);
        let belly = path.length() - self.tendon_total();
        if belly <= 0.0 {
            return Err(PathError::NoBelly {
                path_length: path.length(),
                tendons: self.tendon_total(),
            });
        }
        if placement.hinge.is_some() || contraction.kind == ContractionKind::Isometric {
            return Ok(path);
        }
        let target = belly * (1.0 - max_shortening * contraction.amount.clamp(0.0, 1.0));
        if target >= belly {
            return Ok(path);
        }
        let fixed = match self.fixed_end {
            FixedEnd::Origin => placed[0],
            FixedEnd::Insertion => placed[3],
        };
        let chord = (placed[3] - placed[0]).normalize_or(DVec3::X);
        let squeezed = |mu: f64| {
            let points = placed.map(|p| {
                let along = (p - fixed).dot(chord);
                p + chord * (along * (mu - 1.0))
            });
            PosedPath::wrapping(points, self.wrap)
        };
        let belly_at = |mu: f64| squeezed(mu).length() - self.tendon_total();
        let shortest = belly_at(0.0);
        if shortest > target {
            return Err(PathError::CannotShorten { target, shortest });
        }
        // Belly length grows monotonically with the squeeze factor, so bisection finds it.
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if belly_at(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(squeezed(0.5 * (lo + hi)))
    }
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

    fn path(controls: Option<[DVec3; 2]>, tendons: (f64, f64)) -> MusclePath {
        let at = |point| Attachment { point, bone: None };
        MusclePath {
            origin: at(DVec3::ZERO),
            insertion: at(DVec3::new(0.2, 0.0, 0.0)),
            controls: controls.map(|[a, b]| [at(a), at(b)]),
            fixed_end: FixedEnd::Origin,
            tendons: Tendons {
                origin_length: tendons.0,
                insertion_length: tendons.1,
                radius: 0.002,
                colour: Vec3::ONE,
            },
            wrap: None,
        }
    }

    fn isotonic(degree: f64) -> Contraction {
        Contraction {
            kind: ContractionKind::Isotonic,
            amount: degree,
            bulge: 1.5,
        }
    }

    #[test]
    fn a_straight_path_is_parametrised_by_arc_length() {
        let p = path(None, (0.0, 0.0)).relaxed();
        assert!((p.length() - 0.2).abs() < 1e-12, "length {}", p.length());
        let mid = p.point_at(0.05);
        assert!(
            mid.distance(DVec3::new(0.05, 0.0, 0.0)) < 1e-12,
            "point at 5 cm: {mid}"
        );
    }

    #[test]
    fn hingeless_shortening_reaches_the_target_belly_length() {
        let bowed = Some([DVec3::new(0.06, 0.03, 0.0), DVec3::new(0.14, 0.02, 0.0)]);
        for controls in [None, bowed] {
            let muscle = path(controls, (0.02, 0.03));
            let relaxed = muscle.relaxed().length() - 0.05;
            for degree in [0.25, 0.5, 1.0] {
                let posed = muscle
                    .posed(&Placement::RELAXED, &isotonic(degree), 0.3)
                    .unwrap();
                let belly = posed.length() - 0.05;
                let want = relaxed * (1.0 - 0.3 * degree);
                assert!(
                    (belly - want).abs() < 1e-9,
                    "{controls:?} degree {degree}: belly {belly}, want {want}"
                );
                assert_eq!(posed.points()[0], DVec3::ZERO, "the fixed origin moved");
            }
        }
    }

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
            PosedPath::wrapping([a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b], wrap)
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

    #[test]
    fn impossible_paths_are_errors() {
        let short = path(None, (0.12, 0.1));
        assert!(matches!(
            short.posed(&Placement::RELAXED, &isotonic(0.0), 0.3),
            Err(PathError::NoBelly { .. })
        ));
        // Bowed so far that squeezing it flat along the chord cannot take 90% off its belly.
        let arched = path(
            Some([DVec3::new(0.0, 0.2, 0.0), DVec3::new(0.2, 0.2, 0.0)]),
            (0.0, 0.0),
        );
        assert!(matches!(
            arched.posed(&Placement::RELAXED, &isotonic(1.0), 0.9),
            Err(PathError::CannotShorten { .. })
        ));
    }
}
