//! Where a frame puts a muscle's path: the hinge carries the attachments on the bones it moves,
//! and without a hinge an isotonic contraction shortens the belly by drawing the free end
//! towards the fixed one.

use glam::{DQuat, DVec3};

use crate::contraction::{Contraction, ContractionKind};
use crate::curve::Curve;
use crate::model::{Attachment, FixedEnd, Hinge, MusclePath};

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

impl std::error::Error for PathError {}

/// The path in one frame. With a hinge, the bones place the attachments and the belly takes
/// whatever length results. Without one, an isotonic contraction shortens the belly to
/// (1 − max_shortening·d) of its relaxed length by drawing the free end and the controls
/// towards the fixed end along the relaxed chord, keeping their offsets from the chord.
pub fn posed(
    path: &MusclePath,
    placement: &Placement,
    contraction: &Contraction,
    max_shortening: f64,
) -> Result<Curve, PathError> {
    let tendons = path.tendon_total();
    let placed = path.points(|a| placement.place(a));
    let curve = Curve::wrapping(placed, path.wrap);
    let belly = curve.length() - tendons;
    if belly <= 0.0 {
        return Err(PathError::NoBelly {
            path_length: curve.length(),
            tendons,
        });
    }
    if placement.hinge.is_some() || contraction.kind == ContractionKind::Isometric {
        return Ok(curve);
    }
    let target = belly * (1.0 - max_shortening * contraction.amount.clamp(0.0, 1.0));
    if target >= belly {
        return Ok(curve);
    }
    let fixed = match path.fixed_end {
        FixedEnd::Origin => placed[0],
        FixedEnd::Insertion => placed[3],
    };
    let chord = (placed[3] - placed[0]).normalize_or(DVec3::X);
    let squeezed = |mu: f64| {
        let points = placed.map(|p| {
            let along = (p - fixed).dot(chord);
            p + chord * (along * (mu - 1.0))
        });
        Curve::wrapping(points, path.wrap)
    };
    let belly_at = |mu: f64| squeezed(mu).length() - tendons;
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

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::model::Tendons;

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
    fn hingeless_shortening_reaches_the_target_belly_length() {
        let bowed = Some([DVec3::new(0.06, 0.03, 0.0), DVec3::new(0.14, 0.02, 0.0)]);
        for controls in [None, bowed] {
            let muscle = path(controls, (0.02, 0.03));
            let relaxed = muscle.relaxed().length() - 0.05;
            for degree in [0.25, 0.5, 1.0] {
                let posed = posed(&muscle, &Placement::RELAXED, &isotonic(degree), 0.3).unwrap();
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

    #[test]
    fn impossible_paths_are_errors() {
        let short = path(None, (0.12, 0.1));
        assert!(matches!(
            posed(&short, &Placement::RELAXED, &isotonic(0.0), 0.3),
            Err(PathError::NoBelly { .. })
        ));
        // Bowed so far that squeezing it flat along the chord cannot take 90% off its belly.
        let arched = path(
            Some([DVec3::new(0.0, 0.2, 0.0), DVec3::new(0.2, 0.2, 0.0)]),
            (0.0, 0.0),
        );
        assert!(matches!(
            posed(&arched, &Placement::RELAXED, &isotonic(1.0), 0.9),
            Err(PathError::CannotShorten { .. })
        ));
    }
}
