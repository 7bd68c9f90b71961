//! What a pose means for each muscle's mechanics: its musculotendon length, its fibres, their
//! velocity, its activation, the Hill force (`force`) those give, and its moment about the
//! hinge.
//!
//! The musculotendon length L is the path's length plus the part of the tendon the model does
//! not draw: with a tendon slack length L_s, the belly between the drawn tendons is the fibres'
//! length along the tendon, L − L_s, so what is drawn and what is read out agree. A hinged
//! muscle's moment arm is −dL/dθ, by a central difference of its path's length about the
//! frame's hinge angle: positive for a muscle that flexes the joint, zero for one that does not
//! cross it. Fibre velocity compares the fibres with those of the neighbouring frame, the
//! frames being spread evenly over the contraction's duration; activation rises from rest
//! towards the excitation (the isometric tension) under Thelen's first-order dynamics,
//! integrated from the contraction's start. Both depend only on the frame and the settings, so
//! a frame reads the same however the viewer reached it.
//!
//! [`moment_curves`] samples force and moment over the hinge's whole range at full activation,
//! quasi-static, with arm26's own curves beside each muscle it has.

use serde::Serialize;

use crate::arm26;
use crate::contraction::{Contraction, ContractionKind};
use crate::force::{ramp_activation, Fibres, ForceParams, MuscleForce};
use crate::model::{Hinge, Model, Muscle};
use crate::muscle::path::Placement;
use crate::muscle::{Pose, PoseResult, Rig};
use crate::posed::MuscleLengths;

/// Half the angle (rad) over which a moment arm is differenced: small against the curves'
/// bends, large against the path table's rounding.
const MOMENT_ARM_STEP: f64 = 0.005;

/// L: the path's length, and with a tendon slack length the tendon the model does not draw.
pub(crate) fn musculotendon_length(
    force: &ForceParams,
    tendons: f64,
    lengths: MuscleLengths,
) -> f64 {
    match force.tendon_slack_length {
        Some(slack) => lengths.path + (slack - tendons).max(0.0),
        None => lengths.path,
    }
}

/// −dL/dθ (m) about the hinge at `angle`, the rest of the pose as `pose` has it.
pub(crate) fn moment_arm(rig: &Rig, hinge: &Hinge, angle: f64, pose: &Pose) -> PoseResult<f64> {
    let at = |theta: f64| {
        let turned = Pose {
            placement: Placement {
                hinge: Some((hinge, theta)),
            },
            ..*pose
        };
        rig.lengths(&turned).map(|l| l.path)
    };
    let h = MOMENT_ARM_STEP;
    Ok(-(at(angle + h)? - at(angle - h)?) / (2.0 * h))
}

/// The fibre velocity (optimal fibre lengths per second) from the fibres `now` and those
/// `then`, `elapsed` seconds apart (negative for a later frame); zero when no time passes.
pub(crate) fn fibre_velocity(now: Fibres, then: Fibres, elapsed: f64) -> f64 {
    if elapsed == 0.0 {
        return 0.0;
    }
    (now.length - then.length) / elapsed
}

/// A muscle's excitation and activation at `time` seconds into a contraction of kind `kind`
/// that reaches `amount` after `duration` seconds, the frame showing `frame_amount` of it.
/// Isotonic contractions hold the muscle's own activation; an isometric one's excitation is its
/// tension, which activation follows with Thelen's lag (none when quasi-static).
pub(crate) fn activation(
    force: &ForceParams,
    kind: ContractionKind,
    (amount, frame_amount): (f64, f64),
    (duration, time): (f64, f64),
) -> (f64, f64) {
    match kind {
        ContractionKind::Isotonic => (force.isotonic_activation, force.isotonic_activation),
        ContractionKind::Isometric if duration <= 0.0 => (frame_amount, frame_amount),
        ContractionKind::Isometric => (frame_amount, ramp_activation(amount, duration, time)),
    }
}

/// One muscle's curve over the hinge's range: at each angle, quasi-static at full activation.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct MomentCurve {
    /// The muscle's name in the model.
    pub name: String,
    /// Musculotendon force (N).
    pub force: Vec<f64>,
    /// −dL/dθ (m), positive for a flexor.
    pub moment_arm: Vec<f64>,
    /// Force times moment arm (N·m).
    pub moment: Vec<f64>,
    /// Fibre length over optimal fibre length.
    pub fibre_length: Vec<f64>,
    /// The same from OpenSim's arm26, for a muscle of one of its names, computed from arm26's
    /// own geometry and parameters (`arm26`).
    pub reference: Option<ReferenceCurve>,
}

/// arm26's curve for a muscle, at the same angles.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct ReferenceCurve {
    /// Where the curve comes from.
    pub source: &'static str,
    /// Musculotendon force (N).
    pub force: Vec<f64>,
    /// −dL/dθ (m).
    pub moment_arm: Vec<f64>,
    /// Force times moment arm (N·m).
    pub moment: Vec<f64>,
    /// Fibre length over optimal fibre length.
    pub fibre_length: Vec<f64>,
}

/// Every muscle's force and moment over the hinge's range, for the page's plot.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct MomentCurves {
    /// The hinge's name.
    pub joint: String,
    /// The angles sampled (rad), from 0 to the hinge's maximum.
    pub angles: Vec<f64>,
    /// Each muscle's curve, in model order.
    pub muscles: Vec<MomentCurve>,
    /// The sum of the muscles' moments (N·m).
    pub net_moment: Vec<f64>,
}

/// The angles from 0 to `max` every `step` radians, `max` included (a last step shorter than a
/// millionth of `step` is rounding, not a step).
fn angles(max: f64, step: f64) -> Vec<f64> {
    let steps = (max / step - 1e-6).ceil().max(1.0) as usize;
    (0..=steps).map(|i| (i as f64 * step).min(max)).collect()
}

/// The fibres and force at full activation, quasi-static, of a muscle whose lengths are
/// `lengths` and were `relaxed` relaxed.
fn isometric(
    muscle: &Muscle,
    lengths: MuscleLengths,
    relaxed: MuscleLengths,
) -> (Fibres, MuscleForce) {
    let fibres = muscle.force.fibres(lengths.belly, relaxed.belly);
    (fibres, muscle.force.force(1.0, fibres, 0.0))
}

/// A muscle that cannot take a pose the curves ask of it: its name, and why.
pub(crate) type Failure = (String, String);

/// Force and moment of every muscle of `model` (rigged as `rigs`) every `step` radians over
/// its hinge's range; `None` for a model without a hinge.
pub(crate) fn moment_curves(
    model: &Model,
    rigs: &[Rig],
    step: f64,
) -> Result<Option<MomentCurves>, Failure> {
    let Some(hinge) = &model.hinge else {
        return Ok(None);
    };
    let angles = angles(hinge.max_angle, step);
    let pose_at = |angle: f64| Pose {
        placement: Placement {
            hinge: Some((hinge, angle)),
        },
        contraction: Contraction {
            kind: ContractionKind::Isotonic,
            amount: 0.0,
            bulge: 1.0,
        },
    };
    let mut muscles = Vec::with_capacity(rigs.len());
    for (rig, muscle) in rigs.iter().zip(&model.muscles) {
        let relaxed = rig.relaxed_lengths();
        let mut curve = MomentCurve {
            name: muscle.name.clone(),
            force: Vec::new(),
            moment_arm: Vec::new(),
            moment: Vec::new(),
            fibre_length: Vec::new(),
            reference: arm26::arm26_muscle(&muscle.name).map(|m| reference(m, &angles)),
        };
        let failed = |message: String| (muscle.name.clone(), message);
        for &angle in &angles {
            let pose = pose_at(angle);
            let lengths = rig.lengths(&pose).map_err(failed)?;
            let (fibres, force) = isometric(muscle, lengths, relaxed);
            let arm = moment_arm(rig, hinge, angle, &pose).map_err(failed)?;
            curve.force.push(force.total());
            curve.moment_arm.push(arm);
            curve.moment.push(force.total() * arm);
            curve.fibre_length.push(fibres.length);
        }
        muscles.push(curve);
    }
    let net_moment = (0..angles.len())
        .map(|i| muscles.iter().map(|m| m.moment[i]).sum())
        .collect();
    Ok(Some(MomentCurves {
        joint: hinge.name.clone(),
        angles,
        muscles,
        net_moment,
    }))
}

/// arm26's curve for `muscle` at `angles`.
fn reference(muscle: &arm26::Arm26Muscle, angles: &[f64]) -> ReferenceCurve {
    let mut curve = ReferenceCurve {
        source: "OpenSim arm26 (opensim-models, Models/Arm26/arm26.osim), rigid tendon",
        force: Vec::new(),
        moment_arm: Vec::new(),
        moment: Vec::new(),
        fibre_length: Vec::new(),
    };
    for &angle in angles {
        let force = muscle.isometric_force(angle).total();
        let arm = muscle.moment_arm(angle);
        curve.force.push(force);
        curve.moment_arm.push(arm);
        curve.moment.push(force * arm);
        curve.fibre_length.push(muscle.fibres(angle).length);
    }
    curve
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_run_from_zero_to_the_maximum_included() {
        let a = angles(130f64.to_radians(), 2f64.to_radians());
        assert_eq!(a.len(), 66, "{a:?}");
        assert_eq!(a[0], 0.0);
        assert!((a[65] - 130f64.to_radians()).abs() < 1e-12, "{}", a[65]);
        let odd = angles(1.0, 0.3);
        assert_eq!(odd, vec![0.0, 0.3, 0.6, 0.8999999999999999, 1.0]);
    }

    #[test]
    fn quasi_static_isometric_activation_is_the_tension_and_a_ramp_lags_it() {
        let force = ForceParams::default();
        let kind = ContractionKind::Isometric;
        assert_eq!(activation(&force, kind, (1.0, 0.4), (0.0, 0.0)), (0.4, 0.4));
        let (excitation, lagging) = activation(&force, kind, (1.0, 0.5), (1.0, 0.5));
        assert_eq!(excitation, 0.5);
        assert!(
            lagging < 0.5 && lagging > 0.45,
            "activation {lagging} half-way up a 1 s ramp"
        );
        let isotonic = activation(&force, ContractionKind::Isotonic, (1.0, 0.5), (1.0, 0.5));
        assert_eq!(isotonic, (1.0, 1.0));
    }
}
