//! A muscle of several bellies reports what they enclose together, measured on the meshes:
//! checked against a quasi-Monte Carlo count of points inside any belly, and held over the
//! arm's whole flexion.

use myomorph_core::glam::{DVec3, Vec3};
use myomorph_core::{Animation, ContractionKind, Owner, PartKind, PosedPart, PosedScene};

mod common;

use common::arm_animation;

fn arm(depth: u32, frames: usize, kind: ContractionKind) -> Animation {
    arm_animation(kind, frames, depth, 0.0)
}

fn bellies(scene: &PosedScene, muscle: usize) -> Vec<&PosedPart> {
    scene
        .parts
        .iter()
        .filter(|p| p.owner == Owner::Muscle(muscle) && p.kind == PartKind::Belly)
        .collect()
}

/// The i-th point of the Halton sequence in bases 2, 3 and 5, in the unit cube.
fn halton(i: u64) -> DVec3 {
    let radical = |mut n: u64, base: u64| {
        let (mut x, mut f) = (0.0, 1.0 / base as f64);
        while n > 0 {
            x += f * (n % base) as f64;
            n /= base;
            f /= base as f64;
        }
        x
    };
    DVec3::new(radical(i, 2), radical(i, 3), radical(i, 5))
}

/// Whether `p` is inside the closed mesh `part`: a ray from it crosses the surface an odd
/// number of times (Möller–Trumbore, along a direction no edge of these meshes runs along).
fn inside(part: &PosedPart, p: DVec3) -> bool {
    let dir = DVec3::new(1.0, 0.001_3, 0.002_9).normalize();
    let mut crossings = 0;
    for t in part.triangles.iter() {
        let [a, b, c] = t.map(|i| part.positions[i as usize].as_dvec3());
        let (e1, e2) = (b - a, c - a);
        let h = dir.cross(e2);
        let det = e1.dot(h);
        if det.abs() < 1e-18 {
            continue;
        }
        let s = p - a;
        let u = s.dot(h) / det;
        let q = s.cross(e1);
        let v = dir.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 {
            continue;
        }
        if e2.dot(q) / det > 0.0 {
            crossings += 1;
        }
    }
    crossings % 2 == 1
}

#[test]
fn the_long_heads_bellies_enclose_what_a_monte_carlo_count_finds() {
    let animation = arm(2, 3, ContractionKind::Isotonic);
    let mut scene = PosedScene::default();
    let biclong = animation
        .model()
        .muscles
        .iter()
        .position(|m| m.name == "BIClong")
        .unwrap();
    for frame in [0, 2] {
        animation.pose(frame, &mut scene).unwrap();
        let parts = bellies(&scene, biclong);
        assert_eq!(parts.len(), 4, "the long head has four bellies");
        let (lo, hi) = parts
            .iter()
            .flat_map(|p| p.positions.iter())
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let (lo, size) = (lo.as_dvec3(), (hi - lo).as_dvec3());
        let samples = 20_000;
        let hits = (1..=samples)
            .filter(|&i| {
                let p = lo + halton(i) * size;
                parts.iter().any(|part| inside(part, p))
            })
            .count();
        let counted = hits as f64 / samples as f64 * size.x * size.y * size.z;
        let reported = scene.muscles[biclong].volume;
        let sum: f64 = parts.iter().map(|p| p.volume()).sum();
        assert!(
            (reported / counted - 1.0).abs() < 0.01,
            "frame {frame}: the bellies enclose {:.2} cm³ by rays, {:.2} cm³ by Monte Carlo",
            reported * 1e6,
            counted * 1e6
        );
        assert!(
            reported < 0.9 * sum,
            "frame {frame}: {:.2} cm³ together is not less than the bellies' sum {:.2} cm³",
            reported * 1e6,
            sum * 1e6
        );
    }
}

#[test]
fn what_the_bellies_enclose_together_stays_within_half_a_percent_over_the_motion() {
    for kind in [ContractionKind::Isotonic, ContractionKind::Isometric] {
        let animation = arm(4, 14, kind);
        let mut scene = PosedScene::default();
        let mut worst = (0.0, String::new());
        for frame in 0..14 {
            animation.pose(frame, &mut scene).unwrap();
            for m in &scene.muscles {
                let drift = (m.volume / m.relaxed_volume - 1.0).abs();
                if drift > worst.0 {
                    worst = (drift, format!("{} at frame {frame}", m.name));
                }
            }
        }
        assert!(
            worst.0 < 5e-3,
            "{kind:?}: the volume drifts by {:.3}% ({})",
            100.0 * worst.0,
            worst.1
        );
    }
}
