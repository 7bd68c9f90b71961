//! A contraction takes time: fibre velocity from frame to frame scales the active force by
//! Thelen's force-velocity curve, and activation follows an isometric ramp of tension with
//! Thelen's first-order lag. A duration of 0 is quasi-static.

use myomorph_core::{force_velocity, ContractionKind, MuscleReadout, PosedScene};

mod common;

use common::arm_animation;

fn frames(kind: ContractionKind, frames: usize, duration: f64) -> Vec<Vec<MuscleReadout>> {
    let animation = arm_animation(kind, frames, 1, duration);
    let mut scene = PosedScene::default();
    (0..frames)
        .map(|frame| {
            animation.pose(frame, &mut scene).unwrap();
            scene.muscles.clone()
        })
        .collect()
}

#[test]
fn fibre_velocity_is_the_change_in_fibre_length_between_frames_over_their_time_apart() {
    let (n, duration) = (14, 1.3);
    let sweep = frames(ContractionKind::Isotonic, n, duration);
    let dt = duration / (n - 1) as f64;
    for frame in 0..n {
        // Frame 0 has no frame before it: it looks ahead to frame 1.
        let (now, then) = if frame > 0 {
            (frame, frame - 1)
        } else {
            (1, 0)
        };
        for (i, m) in sweep[frame].iter().enumerate() {
            let want = (sweep[now][i].fibre_length - sweep[then][i].fibre_length) / dt;
            assert!(
                (m.velocity - want).abs() < 1e-9,
                "{} at frame {frame}: {:.4} l0/s, the fibre lengths give {want:.4}",
                m.name,
                m.velocity
            );
        }
    }
    // Flexing the elbow shortens the flexors' fibres and lengthens the triceps'.
    for m in &sweep[6] {
        let flexor = !m.name.starts_with("TRI");
        assert!(
            if flexor {
                m.velocity < 0.0
            } else {
                m.velocity > 0.0
            },
            "{} at frame 6: {:.3} l0/s",
            m.name,
            m.velocity
        );
    }
}

#[test]
fn thelens_force_velocity_curve_scales_the_active_force_and_quasi_static_has_none() {
    let moving = frames(ContractionKind::Isotonic, 14, 1.0);
    let still = frames(ContractionKind::Isotonic, 14, 0.0);
    for frame in [0, 6, 13] {
        for (m, q) in moving[frame].iter().zip(&still[frame]) {
            assert_eq!(q.velocity, 0.0, "{} quasi-static at frame {frame}", q.name);
            assert_eq!(m.fibre_length, q.fibre_length);
            let want = force_velocity(m.velocity, 1.0);
            let got = m.active_force / q.active_force;
            assert!(
                (got - want).abs() < 1e-9,
                "{} at frame {frame}, {:.3} l0/s: active force ×{got:.4}, f_V gives ×{want:.4}",
                m.name,
                m.velocity
            );
            assert_eq!(
                m.passive_force, q.passive_force,
                "{}: passive force",
                m.name
            );
        }
    }
}

#[test]
fn activation_lags_an_isometric_ramp_of_tension_and_equals_it_when_quasi_static() {
    let ramp = frames(ContractionKind::Isometric, 11, 1.0);
    let still = frames(ContractionKind::Isometric, 11, 0.0);
    for frame in 1..11 {
        let tension = frame as f64 / 10.0;
        for (m, q) in ramp[frame].iter().zip(&still[frame]) {
            assert_eq!(
                (m.excitation, q.excitation),
                (tension, tension),
                "{}",
                m.name
            );
            assert_eq!(
                q.activation, tension,
                "{} quasi-static at frame {frame}",
                q.name
            );
            // Behind by about τ_a·(0.5 + 1.5a) of a ramp rising 1 per second: 6 to 20 ms.
            let lag = tension - m.activation;
            assert!(
                (0.004..0.021).contains(&lag),
                "{} at frame {frame}: activation {:.4} under tension {tension}",
                m.name,
                m.activation
            );
            assert_eq!(m.velocity, 0.0, "{}: the held elbow's fibres move", m.name);
            let scaled = q.active_force * m.activation / q.activation;
            assert!((m.active_force - scaled).abs() < 1e-9 * scaled.max(1.0));
        }
    }
}

#[test]
fn the_same_instant_of_a_ramp_reads_the_same_whatever_the_frame_count() {
    let coarse = frames(ContractionKind::Isometric, 11, 2.0);
    let fine = frames(ContractionKind::Isometric, 21, 2.0);
    for (a, b) in coarse[5].iter().zip(&fine[10]) {
        assert!(
            (a.activation - b.activation).abs() < 1e-12,
            "{}: {} at frame 5 of 11, {} at frame 10 of 21",
            a.name,
            a.activation,
            b.activation
        );
    }
}
