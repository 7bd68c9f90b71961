//! A path-based muscle's line of action as the model file gives it: where its ends and Bézier
//! controls attach, which end stays put, its tendons and the cylinder it wraps.
//!
//! How a frame places and shortens a path is the rigs' business (`muscle::path`); the curve
//! itself is `curve`.

use glam::{DVec3, Vec3};

use crate::curve::{Curve, WrapCylinder};

/// Where a path point is fixed: a point in the relaxed pose, carried by `bone` when the hinge
/// moves that bone.
#[derive(Clone, Debug, PartialEq)]
pub struct Attachment {
    /// The point in the relaxed pose (m).
    pub point: DVec3,
    /// The bone that carries it, by name; `None` for a point fixed in the world.
    pub bone: Option<String>,
}

/// Which end stays put when a muscle shortens without a hinge to move its bones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FixedEnd {
    /// The origin stays put; the insertion moves towards it.
    Origin,
    /// The insertion stays put; the origin moves towards it.
    Insertion,
}

/// The tendons at either end; their lengths never change.
#[derive(Clone, Debug, PartialEq)]
pub struct Tendons {
    /// Length of the origin's tendon along the path (m); 0 for none.
    pub origin_length: f64,
    /// Length of the insertion's tendon along the path (m); 0 for none.
    pub insertion_length: f64,
    /// The tendons' radius (m).
    pub radius: f64,
    /// Linear RGB in [0, 1].
    pub colour: Vec3,
}

/// A muscle's line of action: a cubic Bézier from origin to insertion, with a tendon at each
/// end and the belly between them.
#[derive(Clone, Debug, PartialEq)]
pub struct MusclePath {
    /// Where the muscle starts (the proximal attachment).
    pub origin: Attachment,
    /// Where the muscle ends (the distal attachment).
    pub insertion: Attachment,
    /// The Bézier's two inner control points; `None` for a straight muscle.
    pub controls: Option<[Attachment; 2]>,
    /// Which end stays put when the muscle shortens without a hinge.
    pub fixed_end: FixedEnd,
    /// The tendons at either end.
    pub tendons: Tendons,
    /// A cylinder the path stays out of, fixed in the model (it does not turn with the hinge).
    pub wrap: Option<WrapCylinder>,
}

impl MusclePath {
    /// Both tendons' lengths together (m).
    pub fn tendon_total(&self) -> f64 {
        self.tendons.origin_length + self.tendons.insertion_length
    }

    /// The Bézier's four points with every attachment placed by `place`. A straight muscle's
    /// controls sit at a third and two thirds of its chord, so that its Bézier parameter is
    /// proportional to arc length.
    pub fn points(&self, place: impl Fn(&Attachment) -> DVec3) -> [DVec3; 4] {
        let o = place(&self.origin);
        let i = place(&self.insertion);
        match &self.controls {
            Some([c1, c2]) => [o, place(c1), place(c2), i],
            None => [o, o + (i - o) / 3.0, o + (i - o) * (2.0 / 3.0), i],
        }
    }

    /// Every attachment: origin, the controls if any, insertion.
    pub fn attachments(&self) -> impl Iterator<Item = &Attachment> {
        let controls = self.controls.iter().flatten();
        std::iter::once(&self.origin)
            .chain(controls)
            .chain(std::iter::once(&self.insertion))
    }

    /// The relaxed path: every attachment where the model put it.
    pub fn relaxed(&self) -> Curve {
        Curve::wrapping(self.points(|a| a.point), self.wrap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_path_is_parametrised_by_arc_length() {
        let at = |point| Attachment { point, bone: None };
        let path = MusclePath {
            origin: at(DVec3::ZERO),
            insertion: at(DVec3::new(0.2, 0.0, 0.0)),
            controls: None,
            fixed_end: FixedEnd::Origin,
            tendons: Tendons {
                origin_length: 0.0,
                insertion_length: 0.0,
                radius: 0.002,
                colour: Vec3::ONE,
            },
            wrap: None,
        };
        let p = path.relaxed();
        assert!((p.length() - 0.2).abs() < 1e-12, "length {}", p.length());
        let mid = p.point_at(0.05);
        assert!(
            mid.distance(DVec3::new(0.05, 0.0, 0.0)) < 1e-12,
            "point at 5 cm: {mid}"
        );
    }
}
