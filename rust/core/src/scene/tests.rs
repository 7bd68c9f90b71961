//! The animation's frames: volumes, lengths and readouts of every preset, morph mode, and
//! posing without allocating.

use super::*;
use crate::presets;

fn preset(id: &str) -> Model {
    Model::from_json(presets::preset_json(id).unwrap()).unwrap_or_else(|e| panic!("{id}: {e}"))
}

fn settings(contraction: ContractionKind, mode: FrameMode, depth: u32, frames: usize) -> Settings {
    Settings {
        contraction,
        amount: 1.0,
        bulge: None,
        frames,
        mode,
        depth,
        duration: 0.0,
    }
}

#[test]
fn exact_frames_keep_every_muscles_volume_in_every_preset() {
    for id in presets::PRESET_IDS {
        let model = preset(id);
        for kind in [ContractionKind::Isotonic, ContractionKind::Isometric] {
            let animation = Animation::new(&model, settings(kind, FrameMode::Exact, 3, 9)).unwrap();
            let mut scene = PosedScene::default();
            for frame in 0..animation.frame_count() {
                animation.pose(frame, &mut scene).unwrap();
                for (i, m) in scene.muscles.iter().enumerate() {
                    // Every belly keeps its own volume exactly; what several enclose together is
                    // kept within 0.5% (and measured by rays, to about 0.1%).
                    let bellies = scene
                        .parts
                        .iter()
                        .filter(|p| p.owner == Owner::Muscle(i) && p.kind == PartKind::Belly)
                        .count();
                    let tolerance = if bellies > 1 { 5e-3 } else { 1e-3 };
                    let drift = (m.volume - m.relaxed_volume).abs() / m.relaxed_volume;
                    assert!(
                        drift < tolerance,
                        "{id} {kind:?} frame {frame} {}: volume {:e} vs relaxed {:e} (drift {:.4}%)",
                        m.name,
                        m.volume,
                        m.relaxed_volume,
                        100.0 * drift
                    );
                }
            }
        }
    }
}

#[test]
fn every_preset_poses_closed_meshes_with_sane_bounds() {
    for id in presets::PRESET_IDS {
        let model = preset(id);
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 3),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        for frame in [0, 2] {
            animation.pose(frame, &mut scene).unwrap();
            for part in &scene.parts {
                let mesh = part.to_mesh();
                mesh.check_closed()
                    .unwrap_or_else(|e| panic!("{id} frame {frame} {}: {e}", part.name));
                let (lo, hi) = mesh.bounds();
                let size = hi - lo;
                assert!(
                    lo.is_finite()
                        && hi.is_finite()
                        && lo.abs().max_element() < 1.0
                        && hi.abs().max_element() < 1.0,
                    "{id} frame {frame} {}: bounds {lo} .. {hi} leave the metre around the origin",
                    part.name
                );
                assert!(
                    size.min_element() > 1e-3,
                    "{id} frame {frame} {}: flat bounds {size}",
                    part.name
                );
                assert!(
                    part.volume() > 0.0,
                    "{id} frame {frame} {}: volume {}",
                    part.name,
                    part.volume()
                );
            }
        }
    }
}

#[test]
fn fusiform_isotonic_shortens_the_belly_by_its_maximum_and_keeps_tendon_length() {
    let model = preset("fusiform");
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Exact, 3, 5),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    animation.pose(0, &mut scene).unwrap();
    let relaxed = scene.muscles[0].clone();
    animation.pose(4, &mut scene).unwrap();
    let full = &scene.muscles[0];
    let shortening = relaxed.belly_length - full.belly_length;
    assert!(
        (shortening - 0.3 * 0.1).abs() < 1e-9,
        "belly shortened by {shortening} m, want 0.03"
    );
    let tendons = (
        relaxed.length - relaxed.belly_length,
        full.length - full.belly_length,
    );
    assert!(
        (tendons.0 - 0.04).abs() < 1e-9 && (tendons.1 - 0.04).abs() < 1e-9,
        "tendons {tendons:?}"
    );
    // The belly's tip reaches the insertion tendon: the insertion moved by the shortening.
    let belly_max_x = |s: &PosedScene| {
        s.parts[0]
            .positions
            .iter()
            .map(|p| p.x)
            .fold(f32::MIN, f32::max)
    };
    animation.pose(0, &mut scene).unwrap();
    let x0 = belly_max_x(&scene);
    animation.pose(4, &mut scene).unwrap();
    let moved = (x0 - belly_max_x(&scene)) as f64;
    assert!(
        (moved - 0.03).abs() < 1e-5,
        "the belly's far tip moved {moved} m, want 0.03"
    );
}

#[test]
fn isometric_contraction_keeps_length_and_widens_by_k() {
    let model = preset("fusiform");
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isometric, FrameMode::Exact, 3, 3),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    animation.pose(2, &mut scene).unwrap();
    let m = &scene.muscles[0];
    assert!(
        (m.belly_length - 0.1).abs() < 1e-12,
        "belly length {}",
        m.belly_length
    );
    let (lo, hi) = scene.parts[0].to_mesh().bounds();
    let ratio = ((hi.y - lo.y) / (hi.z - lo.z)) as f64;
    assert!(
        (ratio - 1.5 * 1.5).abs() < 1e-4,
        "width/thickness {ratio}, want (1 − 1 + 1.5)·1.5 = 2.25"
    );
    assert_eq!(m.activation, 1.0);
    let overridden = Settings {
        bulge: Some(2.0),
        ..*animation.settings()
    };
    let animation = Animation::new(&model, overridden).unwrap();
    animation.pose(1, &mut scene).unwrap();
    let (lo, hi) = scene.parts[0].to_mesh().bounds();
    let ratio = ((hi.y - lo.y) / (hi.z - lo.z)) as f64;
    assert!(
        (ratio - 1.5 * 1.5).abs() < 1e-4,
        "halfway with k = 2: width/thickness {ratio}, want (1 − 0.5 + 1)·1.5 = 2.25"
    );
}

/// Counts this thread's allocations, so a test can show that posing allocates nothing.
mod counting {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    thread_local!(static ALLOCATIONS: Cell<usize> = const { Cell::new(0) });

    pub struct Counting;

    // SAFETY: every call is forwarded unchanged to the system allocator.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            unsafe { System.dealloc(ptr, layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
            let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
            unsafe { System.realloc(ptr, layout, size) }
        }
    }

    #[global_allocator]
    static COUNTING: Counting = Counting;

    pub fn allocations() -> usize {
        ALLOCATIONS.with(Cell::get)
    }
}

#[test]
fn posing_allocates_nothing_after_the_first_frame() {
    for id in presets::PRESET_IDS {
        let model = preset(id);
        for mode in [FrameMode::Exact, FrameMode::Morph] {
            let mut animation =
                Animation::new(&model, settings(ContractionKind::Isotonic, mode, 2, 10)).unwrap();
            let mut scene = PosedScene::default();
            animation.pose(0, &mut scene).unwrap();
            // Morph mode keeps its end poses on the first change of contraction, too.
            animation
                .set_settings(Settings {
                    amount: 0.5,
                    ..*animation.settings()
                })
                .unwrap();
            animation.pose(1, &mut scene).unwrap();
            let before = counting::allocations();
            for (kind, amount) in [
                (ContractionKind::Isotonic, 0.8),
                (ContractionKind::Isometric, 0.3),
            ] {
                animation
                    .set_settings(Settings {
                        contraction: kind,
                        amount,
                        ..*animation.settings()
                    })
                    .unwrap();
                for frame in 0..10 {
                    animation.pose(frame, &mut scene).unwrap();
                }
            }
            let made = counting::allocations() - before;
            assert_eq!(
                made, 0,
                "{id} {mode:?}: posing 20 frames made {made} allocations"
            );
        }
    }
}

#[test]
fn posing_again_reuses_every_buffer() {
    let model = preset("arm");
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Exact, 3, 10),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    animation.pose(0, &mut scene).unwrap();
    let buffers: Vec<_> = scene
        .parts
        .iter()
        .map(|p| (p.positions.as_ptr(), p.triangles.as_ptr()))
        .collect();
    for frame in 1..10 {
        animation.pose(frame, &mut scene).unwrap();
    }
    let again: Vec<_> = scene
        .parts
        .iter()
        .map(|p| (p.positions.as_ptr(), p.triangles.as_ptr()))
        .collect();
    assert!(buffers == again, "posing moved a part's buffers");
}

#[test]
fn every_scene_an_animation_poses_shares_its_parts_triangles() {
    let model = preset("arm");
    let animate = || {
        let s = settings(ContractionKind::Isotonic, FrameMode::Exact, 3, 10);
        Animation::new(&model, s).unwrap()
    };
    let animation = animate();
    // The frame shown and one posed ahead beside it, as a session holds them.
    let (mut shown, mut ahead) = (PosedScene::default(), PosedScene::default());
    animation.pose(0, &mut shown).unwrap();
    animation.pose(5, &mut ahead).unwrap();
    assert_eq!(shown.parts.len(), ahead.parts.len());
    for (a, b) in shown.parts.iter().zip(&ahead.parts) {
        assert!(
            std::sync::Arc::ptr_eq(&a.triangles, &b.triangles),
            "{}: each scene holds its own triangles",
            a.name
        );
        assert_ne!(a.positions.as_ptr(), b.positions.as_ptr());
    }
    // Another animation of the same model has triangles of its own.
    let mut third = PosedScene::default();
    animate().pose(0, &mut third).unwrap();
    assert!(!std::sync::Arc::ptr_eq(
        &shown.parts[0].triangles,
        &third.parts[0].triangles
    ));
    assert_eq!(shown.parts[0].triangles, third.parts[0].triangles);
}

/// Arc length of a Bézier by fine sampling, independent of the path's own table.
fn bezier_length(p: [glam::DVec3; 4]) -> f64 {
    (1..=4000)
        .map(|i| {
            let at = |u: f64| crate::curve::bezier(&p, u);
            (at(i as f64 / 4000.0) - at((i - 1) as f64 / 4000.0)).length()
        })
        .sum()
}

#[test]
fn arm_lengths_follow_the_attachments_as_the_elbow_turns() {
    let model = preset("arm");
    let hinge = model.hinge.clone().unwrap();
    let frames = 8;
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Exact, 2, frames),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    let mut relaxed = Vec::new();
    for frame in 0..frames {
        animation.pose(frame, &mut scene).unwrap();
        let angle = hinge.max_angle * frame as f64 / (frames - 1) as f64;
        let joint = scene.joint.as_ref().unwrap();
        assert!(
            joint.name == "elbow" && (joint.angle - angle).abs() < 1e-9,
            "frame {frame}: {joint:?}"
        );
        // Turn the forearm's attachments by hand: about z through the pivot at the origin.
        let turn = |a: &crate::model::Attachment| match a.bone.as_deref() {
            Some("ulna" | "radius") => {
                let (s, c) = angle.sin_cos();
                glam::DVec3::new(
                    c * a.point.x - s * a.point.y,
                    s * a.point.x + c * a.point.y,
                    a.point.z,
                )
            }
            _ => a.point,
        };
        for (muscle, readout) in model.muscles.iter().zip(&scene.muscles) {
            let path = muscle.shape.path().unwrap();
            let points = path.points(turn);
            // Unwrapped paths are measured here on their own; wrapped ones by the curve, whose
            // tests hold the wrap to the taut string.
            let expected = match path.wrap {
                None => bezier_length(points),
                Some(wrap) => {
                    let wrapped = crate::curve::Curve::wrapping(points, Some(wrap)).length();
                    // The triceps wrap the back of the elbow once it bends far enough.
                    if muscle.name.starts_with("TRI") && frame == frames - 1 {
                        assert!(
                            wrapped > bezier_length(points) + 1e-4,
                            "{}: the path does not wrap the elbow at full flexion",
                            muscle.name
                        );
                    }
                    wrapped
                }
            };
            // The musculotendon length adds the tendon the model does not draw.
            let hidden = muscle.force.tendon_slack_length.unwrap() - path.tendon_total();
            let error = (readout.length - hidden - expected).abs() / expected;
            assert!(
                error < 2e-4,
                "frame {frame} ({:.0}°) {}: path {:.5} m, attachments give {expected:.5} m",
                angle.to_degrees(),
                readout.name,
                readout.length - hidden
            );
        }
        if frame == 0 {
            relaxed = scene.muscles.clone();
        }
    }
    assert_eq!(hinge.bones, ["ulna", "radius"]);
    for (before, after) in relaxed.iter().zip(&scene.muscles) {
        let change = after.belly_length / before.belly_length - 1.0;
        let flexor = !before.name.starts_with("TRI");
        assert!(
            if flexor { change < -0.1 } else { change > 0.05 },
            "{}: belly length changed by {:+.1}% from 0° to 130°",
            before.name,
            100.0 * change
        );
    }
}

#[test]
fn the_triceps_tendons_wrap_the_elbow_instead_of_cutting_through_it() {
    let model = preset("arm");
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 2),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    animation.pose(1, &mut scene).unwrap();
    let mut checked = 0;
    for muscle in &model.muscles {
        let crate::model::MuscleShape::Cylinder(c) = &muscle.shape else {
            continue;
        };
        let Some(wrap) = c.path.wrap else { continue };
        let name = format!("{} (insertion tendon)", muscle.name);
        let tendon = scene.parts.iter().find(|p| p.name == name).unwrap();
        // Each ring of the tendon is centred on the path, which runs on the cylinder or
        // outside it: no vertex is deeper inside than the tendon's radius.
        let deepest = tendon
            .positions
            .iter()
            .map(|p| wrap.distance(p.as_dvec3()))
            .fold(f64::INFINITY, f64::min);
        let limit = wrap.radius - c.path.tendons.radius - 1e-5;
        assert!(
            deepest > limit,
            "{name}: a vertex {deepest:.4} m from the axis (at least {limit:.4})"
        );
        checked += 1;
    }
    assert_eq!(checked, 3, "the three heads of the triceps wrap");
}

#[test]
fn arm_isometric_holds_the_elbow_and_raises_tension() {
    let model = preset("arm");
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isometric, FrameMode::Exact, 2, 5),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    animation.pose(0, &mut scene).unwrap();
    let first = scene.muscles.clone();
    animation.pose(4, &mut scene).unwrap();
    assert!(
        (scene.joint.as_ref().unwrap().angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
        "angle {:?}",
        scene.joint
    );
    for (a, b) in first.iter().zip(&scene.muscles) {
        assert_eq!(
            a.length, b.length,
            "{}: length changed under isometric contraction",
            a.name
        );
        assert_eq!(
            (a.activation, b.activation),
            (0.0, 1.0),
            "{}: activation",
            a.name
        );
        assert!(
            b.force > a.force,
            "{}: force {} N → {} N",
            a.name,
            a.force,
            b.force
        );
    }
}

#[test]
fn arm_at_depth_five_has_about_two_hundred_thousand_triangles() {
    let model = preset("arm");
    let counts: Vec<usize> = (3..=5)
        .map(|depth| {
            Animation::new(
                &model,
                settings(ContractionKind::Isotonic, FrameMode::Exact, depth, 2),
            )
            .unwrap()
            .triangle_count()
        })
        .collect();
    assert!(
        (180_000..=220_000).contains(&counts[2]),
        "depth 5: {} triangles",
        counts[2]
    );
    assert!(
        counts[0] * 12 < counts[2] && counts[2] < counts[0] * 20,
        "counts by depth 3..5: {counts:?}"
    );
}

/// The largest relative volume drift of any muscle over every frame of every preset.
fn largest_drift(mode: FrameMode) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for id in presets::PRESET_IDS {
        let model = preset(id);
        for kind in [ContractionKind::Isotonic, ContractionKind::Isometric] {
            let animation = Animation::new(&model, settings(kind, mode, 3, 11)).unwrap();
            let mut scene = PosedScene::default();
            for frame in 0..animation.frame_count() {
                animation.pose(frame, &mut scene).unwrap();
                for m in &scene.muscles {
                    let drift = (m.volume - m.relaxed_volume).abs() / m.relaxed_volume;
                    if drift > worst.0 {
                        worst = (drift, format!("{id} {kind:?} frame {frame} {}", m.name));
                    }
                }
            }
        }
    }
    worst
}

/// Morph mode's largest drift over the presets is 12.4%, in the arm's long head of biceps
/// halfway through flexion, whose belly shortens to less than half its length while it turns:
/// blending vertices along straight lines cuts across both. Exact mode keeps a single belly's
/// volume to 0.0001% and what several bellies enclose together to 0.5%.
#[test]
fn morph_mode_drifts_in_volume_by_up_to_thirteen_percent() {
    let (morph, at) = largest_drift(FrameMode::Morph);
    let (exact, exact_at) = largest_drift(FrameMode::Exact);
    println!(
        "largest volume drift: morph {:.3}% ({at}), exact {:.5}% ({exact_at})",
        100.0 * morph,
        100.0 * exact
    );
    assert!(
        (0.11..0.14).contains(&morph),
        "morph mode's largest drift is {:.3}% ({at})",
        100.0 * morph
    );
    assert!(
        exact < 5e-3,
        "exact mode's largest drift is {:.5}% ({exact_at})",
        100.0 * exact
    );
}

#[test]
fn morph_mode_blends_the_end_frames_linearly() {
    let model = preset("biceps");
    let exact = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 5),
    )
    .unwrap();
    let morph = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Morph, 2, 5),
    )
    .unwrap();
    let (mut first, mut last, mut middle) = (
        PosedScene::default(),
        PosedScene::default(),
        PosedScene::default(),
    );
    exact.pose(0, &mut first).unwrap();
    exact.pose(4, &mut last).unwrap();
    morph.pose(2, &mut middle).unwrap();
    for (part, (a, b)) in middle.parts.iter().zip(first.parts.iter().zip(&last.parts)) {
        let worst = part
            .positions
            .iter()
            .zip(a.positions.iter().zip(&b.positions))
            .map(|(p, (a, b))| p.distance((*a + *b) * 0.5))
            .fold(0.0, f32::max);
        assert!(
            worst < 1e-7,
            "{}: halfway frame is {worst} m from the midpoint of the end frames",
            part.name
        );
    }
    morph.pose(4, &mut middle).unwrap();
    let end = middle.parts[0].positions[10].distance(last.parts[0].positions[10]);
    assert!(
        end < 1e-7,
        "morph's last frame is {end} m from the exact last frame"
    );
}

#[test]
fn bipennate_vanes_have_mirrored_fibres_at_the_pennation_angle() {
    let model = preset("bipennate");
    let animation = Animation::new(
        &model,
        settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 2),
    )
    .unwrap();
    let mut scene = PosedScene::default();
    animation.pose(0, &mut scene).unwrap();
    let vanes: Vec<Vec3> = scene
        .parts
        .iter()
        .filter(|p| p.kind == PartKind::Belly)
        .map(|p| p.fibre_axis)
        .collect();
    assert_eq!(vanes.len(), 2);
    for fibre in &vanes {
        let angle = fibre.angle_between(Vec3::X).to_degrees();
        assert!(
            (angle - 14.0).abs() < 1e-3,
            "fibres at {angle}° to the line of action, want 14°"
        );
    }
    assert!(
        vanes[0].y * vanes[1].y < 0.0,
        "fibres {} and {} lean the same way",
        vanes[0],
        vanes[1]
    );
}

#[test]
fn frame_out_of_range_and_bad_settings_are_errors() {
    let model = preset("fusiform");
    let animation = Animation::new(
        &model,
        Settings {
            frames: 4,
            ..Settings::default()
        },
    )
    .unwrap();
    let mut scene = PosedScene::default();
    assert_eq!(
        animation.pose(4, &mut scene),
        Err(SceneError::FrameOutOfRange {
            frame: 4,
            frames: 4
        })
    );
    for bad in [
        Settings {
            frames: 1,
            ..Settings::default()
        },
        Settings {
            frames: 241,
            ..Settings::default()
        },
        Settings {
            amount: 1.5,
            ..Settings::default()
        },
        Settings {
            amount: f64::NAN,
            ..Settings::default()
        },
        Settings {
            bulge: Some(0.0),
            ..Settings::default()
        },
        Settings {
            depth: 8,
            ..Settings::default()
        },
    ] {
        assert!(
            matches!(Animation::new(&model, bad), Err(SceneError::Setting { .. })),
            "{bad:?} was accepted"
        );
    }
}

#[test]
fn a_broken_mesh_placed_in_a_model_by_hand_is_an_error_not_a_panic() {
    let mut bad = Mesh::cube();
    bad.triangles[0][0] = 99;
    let mut muscle = crate::model::Muscle::from_mesh("m", Mesh::cube(), None).unwrap();
    muscle.shape = crate::model::MuscleShape::Mesh(crate::model::MeshMuscle {
        mesh: bad,
        axis: None,
        contracted: None,
    });
    let result = Animation::new(
        &Model::from_muscles("test", vec![muscle]),
        Settings::default(),
    );
    assert!(
        matches!(&result, Err(SceneError::Muscle { message, .. }) if message.contains("vertex 99")),
        "{:?}",
        result.err()
    );
}
