//! OpenSim's arm26 model, computed from its own geometry: the reference the `arm` preset is
//! fitted to and tested against, and the curves the page draws beside the preset's.
//!
//! Everything here is transcribed from `Models/Arm26/arm26.osim` in opensim-models: the
//! shoulder's place in the ground frame, the elbow's place and axis in the humerus, each
//! Thelen2003Muscle's path points (by body) and parameters, and the `TRI` wrap cylinder on the
//! humerus. The shoulder is held at 0, so points on the ground and the humerus stay put and
//! points on the forearm turn with the elbow. A path is arm26's polyline of points; where a
//! muscle wraps `TRI` (the triceps and brachialis), the first segment that crosses the cylinder
//! becomes the shortest path around it, as OpenSim's analytic cylinder wrap makes it: straight
//! to a tangent point, a helix on the surface, straight on; its length, unrolled, is
//! sqrt(l² + Δz²) with l the length in the cylinder's cross-section and Δz the rise along its
//! axis. The other wrap objects sit at the shoulder, whose angle is fixed, and are left out, as
//! the issue that set the targets left them out. The tendon is rigid.

use glam::{DMat3, DQuat, DVec3};

use crate::force::{Fibres, ForceParams, MuscleForce};

/// The elbow's range in arm26 (`r_elbow_flex`), 0 to 2.26892803 rad (130°).
pub const ARM26_ELBOW_RANGE: f64 = 2.268_928_03;

/// The humerus's origin (the shoulder) in the ground frame.
const SHOULDER: DVec3 = DVec3::new(-0.017545, 0.993, 0.17);
/// The elbow's centre in the humerus frame, and its axis.
const ELBOW: DVec3 = DVec3::new(0.0061, -0.2904, -0.0123);
const ELBOW_AXIS: DVec3 = DVec3::new(0.049_400_01, 0.036_600_01, 0.998_108_25);

/// The `TRI` cylinder on the humerus: its translation, body-fixed x-y-z rotation and radius.
const TRI_CENTRE: DVec3 = DVec3::new(0.0028, -0.2919, -0.0069);
const TRI_ROTATION: [f64; 3] = [-0.14015, -0.006_283_19, 0.154_985];
const TRI_RADIUS: f64 = 0.016;

/// The body a path point is fixed to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arm26Body {
    /// The ground (the scapula and clavicle in arm26).
    Ground,
    /// `r_humerus`.
    Humerus,
    /// `r_ulna_radius_hand`, turned by the elbow.
    Forearm,
}

/// One of arm26's Thelen2003 muscles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arm26Muscle {
    /// arm26's name for it.
    pub name: &'static str,
    /// `max_isometric_force` (N).
    pub max_force: f64,
    /// `optimal_fiber_length` (m).
    pub optimal_fibre_length: f64,
    /// `tendon_slack_length` (m).
    pub tendon_slack_length: f64,
    /// `pennation_angle_at_optimal` (rad).
    pub pennation: f64,
    /// Whether its path wraps the `TRI` cylinder.
    pub wraps: bool,
    points: &'static [(Arm26Body, [f64; 3])],
}

use Arm26Body::{Forearm, Ground, Humerus};

/// The six muscles, in arm26's order.
pub const ARM26_MUSCLES: [Arm26Muscle; 6] = [
    Arm26Muscle {
        name: "TRIlong",
        max_force: 798.52,
        optimal_fibre_length: 0.134,
        tendon_slack_length: 0.143,
        pennation: 0.209_439_51,
        wraps: true,
        points: &[
            (Ground, [-0.05365, 0.98627, 0.14723]),
            (Humerus, [-0.02714, -0.11441, -0.00664]),
            (Humerus, [-0.03184, -0.22637, -0.01217]),
            (Humerus, [-0.01743, -0.26757, -0.01208]),
            (Forearm, [-0.0219, 0.01046, -0.00078]),
        ],
    },
    Arm26Muscle {
        name: "TRIlat",
        max_force: 624.3,
        optimal_fibre_length: 0.1138,
        tendon_slack_length: 0.098,
        pennation: 0.157_079_63,
        wraps: true,
        points: &[
            (Humerus, [-0.00599, -0.12646, 0.00428]),
            (Humerus, [-0.02344, -0.14528, 0.00928]),
            (Humerus, [-0.03184, -0.22637, -0.01217]),
            (Humerus, [-0.01743, -0.26757, -0.01208]),
            (Forearm, [-0.0219, 0.01046, -0.00078]),
        ],
    },
    Arm26Muscle {
        name: "TRImed",
        max_force: 624.3,
        optimal_fibre_length: 0.1138,
        tendon_slack_length: 0.0908,
        pennation: 0.157_079_63,
        wraps: true,
        points: &[
            (Humerus, [-0.00838, -0.13695, -0.00906]),
            (Humerus, [-0.02601, -0.15139, -0.0108]),
            (Humerus, [-0.03184, -0.22637, -0.01217]),
            (Humerus, [-0.01743, -0.26757, -0.01208]),
            (Forearm, [-0.0219, 0.01046, -0.00078]),
        ],
    },
    Arm26Muscle {
        name: "BIClong",
        max_force: 624.3,
        optimal_fibre_length: 0.1157,
        tendon_slack_length: 0.2723,
        pennation: 0.0,
        wraps: false,
        points: &[
            (Ground, [-0.039235, 1.00347, 0.14795]),
            (Ground, [-0.028945, 1.01391, 0.15639]),
            (Humerus, [0.02131, 0.01793, 0.01028]),
            (Humerus, [0.02378, -0.00511, 0.01201]),
            (Humerus, [0.01345, -0.02827, 0.00136]),
            (Humerus, [0.01068, -0.07736, -0.00165]),
            (Humerus, [0.01703, -0.12125, 0.00024]),
            (Humerus, [0.0228, -0.1754, -0.0063]),
            (Forearm, [0.00751, -0.04839, 0.02179]),
        ],
    },
    Arm26Muscle {
        name: "BICshort",
        max_force: 435.56,
        optimal_fibre_length: 0.1321,
        tendon_slack_length: 0.1923,
        pennation: 0.0,
        wraps: false,
        points: &[
            (Ground, [0.004675, 0.98769, 0.13475]),
            (Ground, [-0.007075, 0.95996, 0.14507]),
            (Humerus, [0.01117, -0.07576, -0.01101]),
            (Humerus, [0.01703, -0.12125, -0.01079]),
            (Humerus, [0.0228, -0.1754, -0.0063]),
            (Forearm, [0.00751, -0.04839, 0.02179]),
        ],
    },
    Arm26Muscle {
        name: "BRA",
        max_force: 987.26,
        optimal_fibre_length: 0.0858,
        tendon_slack_length: 0.0535,
        pennation: 0.0,
        wraps: true,
        points: &[
            (Humerus, [0.0068, -0.1739, -0.0036]),
            (Forearm, [-0.0032, -0.0239, 0.0009]),
        ],
    },
];

/// arm26's muscle of this name.
pub fn arm26_muscle(name: &str) -> Option<&'static Arm26Muscle> {
    ARM26_MUSCLES.iter().find(|m| m.name == name)
}

/// A point of a body, in the humerus frame with the elbow at `elbow` radians.
fn in_humerus(body: Arm26Body, point: DVec3, elbow: f64) -> DVec3 {
    match body {
        Ground => point - SHOULDER,
        Humerus => point,
        Forearm => ELBOW + DQuat::from_axis_angle(ELBOW_AXIS.normalize(), elbow) * point,
    }
}

/// The `TRI` cylinder's axis in the humerus frame: its local z turned by the body-fixed x-y-z
/// rotation.
fn tri_axis() -> DVec3 {
    let [x, y, z] = TRI_ROTATION;
    DMat3::from_rotation_x(x) * DMat3::from_rotation_y(y) * DMat3::from_rotation_z(z) * DVec3::Z
}

/// The shortest path from `p` to `q` around the `TRI` cylinder, where the segment between them
/// crosses it; `None` where it stays clear (or an end lies inside).
fn wrapped_segment(p: DVec3, q: DVec3) -> Option<f64> {
    let axis = tri_axis();
    let e1 = axis.any_orthonormal_vector();
    let e2 = axis.cross(e1);
    let flat = |v: DVec3| {
        let d = v - TRI_CENTRE;
        (glam::DVec2::new(d.dot(e1), d.dot(e2)), d.dot(axis))
    };
    let ((p2, pz), (q2, qz)) = (flat(p), flat(q));
    let r = TRI_RADIUS;
    let d = q2 - p2;
    let t = (-p2.dot(d) / d.length_squared()).clamp(0.0, 1.0);
    if (p2 + d * t).length() >= r || p2.length() <= r || q2.length() <= r {
        return None;
    }
    let (rp, rq) = (p2.length(), q2.length());
    let (bp, bq) = ((r / rp).acos(), (r / rq).acos());
    let (fp, fq) = (p2.y.atan2(p2.x), q2.y.atan2(q2.x));
    let tangents = (rp * rp - r * r).sqrt() + (rq * rq - r * r).sqrt();
    let around = [1.0f64, -1.0]
        .map(|s| (s * ((fq - s * bq) - (fp + s * bp))).rem_euclid(std::f64::consts::TAU))
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    Some((tangents + r * around).hypot(qz - pz))
}

impl Arm26Muscle {
    /// The musculotendon length (m) with the elbow at `elbow` radians.
    pub fn length(&self, elbow: f64) -> f64 {
        let point = |i: usize| {
            let (body, p) = self.points[i];
            in_humerus(body, DVec3::from(p), elbow)
        };
        let mut wrapped = !self.wraps;
        (1..self.points.len())
            .map(|i| {
                let (p, q) = (point(i - 1), point(i));
                match wrapped {
                    false => match wrapped_segment(p, q) {
                        Some(length) => {
                            wrapped = true;
                            length
                        }
                        None => p.distance(q),
                    },
                    true => p.distance(q),
                }
            })
            .sum()
    }

    /// −dL/dθ (m): positive for a flexor.
    pub fn moment_arm(&self, elbow: f64) -> f64 {
        const H: f64 = 1e-6;
        -(self.length(elbow + H) - self.length(elbow - H)) / (2.0 * H)
    }

    /// Its parameters as the force law takes them.
    pub fn force_params(&self) -> ForceParams {
        ForceParams {
            max_force: self.max_force,
            optimal_fibre_length: self.optimal_fibre_length,
            pennation: self.pennation,
            tendon_slack_length: Some(self.tendon_slack_length),
            ..ForceParams::default()
        }
    }

    /// The fibres with the elbow at `elbow`: they take the length beyond the tendon.
    pub fn fibres(&self, elbow: f64) -> Fibres {
        let along = self.length(elbow) - self.tendon_slack_length;
        self.force_params().fibres(along, along)
    }

    /// The force at full activation, quasi-static (N).
    pub fn isometric_force(&self, elbow: f64) -> MuscleForce {
        self.force_params().force(1.0, self.fibres(elbow), 0.0)
    }
}

/// arm26's reference values for each muscle, as issue 12 gives them (computed from arm26's path
/// points, joint axes and the TRI cylinder, which this module reproduces):
/// ΔL 0→90° and 0→130° (cm), the moment arm at 90° (cm), l_f/l0 at 0°, and the forces at
/// 0°, 90° and 130° (N, rigid tendon, full activation).
pub const ARM26_TABLE: [(&str, [f64; 4], [f64; 3]); 6] = [
    ("TRIlong", [3.47, 4.85, -1.99, 1.03], [784.0, 754.0, 763.0]),
    ("TRIlat", [3.47, 4.85, -1.99, 0.62], [455.0, 608.0, 619.0]),
    ("TRImed", [3.47, 4.85, -1.99, 0.58], [422.0, 596.0, 617.0]),
    ("BIClong", [-5.09, -8.39, 4.88, 1.29], [597.0, 596.0, 425.0]),
    (
        "BICshort",
        [-5.09, -8.39, 4.88, 1.13],
        [432.0, 383.0, 262.0],
    ),
    ("BRA", [-2.50, -4.14, 2.27, 1.09], [986.0, 913.0, 730.0]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn this_computation_of_arm26_reproduces_the_issues_table() {
        let deg = |d: f64| d.to_radians();
        for (name, [d90, d130, arm90, fibre0], forces) in ARM26_TABLE {
            let m = arm26_muscle(name).unwrap();
            let got = [
                100.0 * (m.length(deg(90.0)) - m.length(0.0)),
                100.0 * (m.length(deg(130.0)) - m.length(0.0)),
                100.0 * m.moment_arm(deg(90.0)),
                m.fibres(0.0).length,
            ];
            for (what, g, w, tolerance) in [
                ("ΔL 0→90° (cm)", got[0], d90, 0.006),
                ("ΔL 0→130° (cm)", got[1], d130, 0.006),
                ("moment arm at 90° (cm)", got[2], arm90, 0.006),
                ("l_f/l0 at 0°", got[3], fibre0, 0.006),
            ] {
                assert!(
                    (g - w).abs() < tolerance,
                    "{name} {what}: computed {g:.3}, the table says {w}"
                );
            }
            for (angle, want) in [0.0, 90.0, 130.0].into_iter().zip(forces) {
                let got = m.isometric_force(deg(angle)).total();
                assert!(
                    (got - want).abs() < 0.6,
                    "{name} at {angle}°: {got:.1} N, the table says {want} N"
                );
            }
        }
    }

    #[test]
    fn the_triceps_wrap_the_cylinder_and_the_elbow_range_is_130_degrees() {
        assert!((ARM26_ELBOW_RANGE.to_degrees() - 130.0).abs() < 1e-6);
        let tri = arm26_muscle("TRIlong").unwrap();
        let straight: f64 = (1..tri.points.len())
            .map(|i| {
                let at = |j: usize| {
                    in_humerus(
                        tri.points[j].0,
                        DVec3::from(tri.points[j].1),
                        ARM26_ELBOW_RANGE,
                    )
                };
                at(i - 1).distance(at(i))
            })
            .sum();
        assert!(
            tri.length(ARM26_ELBOW_RANGE) > straight + 1e-3,
            "the flexed triceps does not wrap: {} m against {straight} m straight",
            tri.length(ARM26_ELBOW_RANGE)
        );
    }
}
