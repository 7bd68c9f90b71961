//! The `arm` preset against OpenSim's arm26: musculotendon length changes, moment arms, fibre
//! lengths and forces over the elbow's range, rigid tendon, full activation, quasi-static.
//!
//! The targets are the table, which `arm26`'s own computation of arm26's geometry
//! reproduces to the digits given (its unit test holds it to them); the preset's paths are cubic
//! Béziers fitted to that geometry, so each number here may differ from it by at most 10%.

use myomorph_core::{
    arm26_muscle, preset_json, Animation, ContractionKind, FrameMode, Model, MuscleReadout,
    PosedScene, Settings, ARM26_ELBOW_RANGE, ARM26_TABLE,
};

/// The arm's readouts every 10° from 0° to 130°, quasi-static at full activation.
fn sweep() -> Vec<Vec<MuscleReadout>> {
    let model = Model::from_json(preset_json("arm").unwrap()).unwrap();
    let animation = Animation::new(
        &model,
        Settings {
            contraction: ContractionKind::Isotonic,
            amount: 1.0,
            bulge: None,
            frames: 14,
            mode: FrameMode::Exact,
            depth: 2,
            duration: 0.0,
        },
    )
    .unwrap();
    let mut scene = PosedScene::default();
    (0..14)
        .map(|frame| {
            animation.pose(frame, &mut scene).unwrap();
            let angle = scene.joint.as_ref().unwrap().angle.to_degrees();
            assert!(
                (angle - 10.0 * frame as f64).abs() < 1e-6,
                "frame {frame} at {angle}°"
            );
            scene.muscles.clone()
        })
        .collect()
}

fn readout<'a>(frames: &'a [Vec<MuscleReadout>], frame: usize, name: &str) -> &'a MuscleReadout {
    frames[frame].iter().find(|m| m.name == name).unwrap()
}

fn within(what: &str, got: f64, want: f64, tolerance: f64) -> Option<String> {
    let error = (got - want).abs() / want.abs();
    (error > tolerance).then(|| {
        format!(
            "{what}: {got:.3}, arm26 {want} ({:+.1}%)",
            100.0 * (got / want - 1.0)
        )
    })
}

#[test]
fn the_elbow_ranges_over_arm26s_130_degrees() {
    let model = Model::from_json(preset_json("arm").unwrap()).unwrap();
    let hinge = model.hinge.unwrap();
    assert_eq!(hinge.name, "elbow");
    assert!(
        (hinge.max_angle - ARM26_ELBOW_RANGE).abs() < 1e-9,
        "the elbow turns to {}°, arm26's to 130°",
        hinge.max_angle.to_degrees()
    );
}

#[test]
fn length_changes_moment_arms_and_fibre_lengths_match_arm26_within_ten_percent() {
    let frames = sweep();
    let mut wrong = Vec::new();
    for (name, [d90, d130, arm90, fibre0], _) in ARM26_TABLE {
        let at = |frame| readout(&frames, frame, name);
        let checks = [
            ("ΔL 0→90° (cm)", 100.0 * (at(9).length - at(0).length), d90),
            (
                "ΔL 0→130° (cm)",
                100.0 * (at(13).length - at(0).length),
                d130,
            ),
            (
                "moment arm at 90° (cm)",
                100.0 * at(9).moment_arm.unwrap(),
                arm90,
            ),
            ("l_f/l0 at 0°", at(0).fibre_length, fibre0),
        ];
        wrong.extend(
            checks
                .iter()
                .filter_map(|&(what, got, want)| within(&format!("{name} {what}"), got, want, 0.1)),
        );
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn forces_at_0_90_and_130_degrees_match_arm26_within_ten_percent() {
    let frames = sweep();
    let mut wrong = Vec::new();
    for (name, _, forces) in ARM26_TABLE {
        for (frame, want) in [0, 9, 13].into_iter().zip(forces) {
            let got = readout(&frames, frame, name).force;
            wrong.extend(within(
                &format!("{name} at {}° (N)", 10 * frame),
                got,
                want,
                0.1,
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn moment_arms_follow_arm26s_over_the_whole_range() {
    // Every 10°, within 10% of arm26's or 1.5 mm, whichever is larger: the brachialis leaves
    // arm26's cylinder near 40°, where the fitted path turns a little later.
    let frames = sweep();
    let mut wrong = Vec::new();
    for (name, ..) in ARM26_TABLE {
        let reference = arm26_muscle(name).unwrap();
        for frame in 0..14 {
            let angle = (10.0 * frame as f64).to_radians();
            let got = readout(&frames, frame, name).moment_arm.unwrap();
            let want = reference.moment_arm(angle);
            if (got - want).abs() > (0.1 * want.abs()).max(0.0015) {
                wrong.push(format!(
                    "{name} at {}°: {:.2} cm, arm26 {:.2} cm",
                    10 * frame,
                    100.0 * got,
                    100.0 * want
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_drawn_belly_is_the_fibres_length_along_the_tendon() {
    let model = Model::from_json(preset_json("arm").unwrap()).unwrap();
    let frames = sweep();
    for muscle in &model.muscles {
        let force = &muscle.force;
        let slack = force.tendon_slack_length.unwrap();
        for frame in [0, 6, 13] {
            let r = readout(&frames, frame, &muscle.name);
            let along = r.fibre_length * force.optimal_fibre_length * r.pennation.cos();
            assert!(
                (along - r.belly_length).abs() < 1e-9 && (r.length - slack - along).abs() < 1e-9,
                "{} at {}°: belly {:.4} m, fibres along the tendon {along:.4} m, L − L_s {:.4} m",
                muscle.name,
                10 * frame,
                r.belly_length,
                r.length - slack
            );
        }
    }
}

#[test]
fn the_plots_curves_span_the_elbow_every_two_degrees_beside_arm26s_and_agree_with_the_readouts() {
    let model = Model::from_json(preset_json("arm").unwrap()).unwrap();
    let animation = Animation::new(
        &model,
        Settings {
            depth: 0,
            ..Settings::default()
        },
    )
    .unwrap();
    let curves = animation.moment_curves(2f64.to_radians()).unwrap().unwrap();
    assert_eq!(curves.joint, "elbow");
    assert_eq!(curves.angles.len(), 66, "0° to 130° every 2°");
    let frames = sweep();
    for (k, curve) in curves.muscles.iter().enumerate() {
        let reference = curve
            .reference
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no arm26 curve", curve.name));
        for (angle, frame) in [(0, 0), (45, 9), (65, 13)] {
            let r = readout(&frames, frame, &curve.name);
            let at = |v: &[f64]| v[angle];
            assert!(
                (at(&curve.force) - r.force).abs() < 1e-6
                    && (at(&curve.moment_arm) - r.moment_arm.unwrap()).abs() < 1e-9,
                "{} at {}°: the curve says {:.1} N at {:.2} cm, the readout {:.1} N at {:.2} cm",
                curve.name,
                2 * angle,
                at(&curve.force),
                100.0 * at(&curve.moment_arm),
                r.force,
                100.0 * r.moment_arm.unwrap()
            );
            let error = at(&curve.force) / at(&reference.force) - 1.0;
            assert!(
                error.abs() < 0.1,
                "{} at {}°: {:+.1}% off arm26's force",
                curve.name,
                2 * angle,
                100.0 * error
            );
        }
        for i in 0..curves.angles.len() {
            let want = curve.force[i] * curve.moment_arm[i];
            assert!(
                (curve.moment[i] - want).abs() < 1e-9,
                "{} moment",
                curve.name
            );
        }
        assert_eq!(model.muscles[k].name, curve.name);
    }
    for i in 0..curves.angles.len() {
        let sum: f64 = curves.muscles.iter().map(|m| m.moment[i]).sum();
        assert!(
            (curves.net_moment[i] - sum).abs() < 1e-9,
            "net moment at sample {i}"
        );
    }
}
