//! Detail that follows the screen (`detail=auto`): every part of every preset keeps its edges
//! and its surface within the bounds the level choice relies on, a Gouraud close-up is the
//! fixed-depth frame pixel for pixel, a Phong frame on a retina canvas draws under a quarter of
//! the triangles for the same image, and a far one a fraction of them for nearly the same image.

mod common;

use myomorph_core::glam::Vec3;
use myomorph_core::{
    bench_scenario, bounds_of, closest_on_triangle, edge_bound, longest_edge, preset_json,
    Animation, Detail, Drawable, FrameMode, Model, PosedPart, PosedScene, RenderSettings, Renderer,
    Session, Settings, ShadingParam, ViewParams, PRESET_IDS,
};

use common::view_params;

/// Preset `id`'s default contraction over `frames` frames, its parts built at depth 5.
fn at_depth_5(id: &str, frames: usize) -> Animation {
    let model = Model::from_json(preset_json(id).unwrap()).unwrap();
    let settings = Settings {
        depth: 5,
        frames,
        ..Settings::default()
    };
    Animation::new(&model, settings).unwrap()
}

#[test]
fn every_parts_edges_keep_within_the_bound_at_every_level() {
    for id in PRESET_IDS {
        let animation = at_depth_5(id, 3);
        let mut scene = PosedScene::default();
        for frame in [0, 2] {
            animation.pose(frame, &mut scene).unwrap();
            for part in &scene.parts {
                let (lo, hi) = bounds_of(&part.positions).unwrap();
                let radius = (hi - lo).length() * 0.5;
                for level in 0..=part.finest_level() {
                    let longest = longest_edge(&part.positions, part.triangles_at(level));
                    let bound = edge_bound(part.level_depth(level)) * radius;
                    assert!(
                        longest <= bound * 1.001,
                        "{id}, frame {frame}, {}: level {level} has an edge of {longest} m > {bound} m",
                        part.name
                    );
                }
            }
        }
    }
}

/// A frame drawing a part at a level transforms only the vertices that level's triangles reach:
/// for every part of every preset, a prefix holding every index they use, and for the bellies
/// (subdivided spheres, which keep the coarser sphere's vertices first) the 6·4^d + 2 vertices
/// of the depth-d sphere, a sixteenth of the depth-5 sphere's two levels down.
#[test]
fn each_level_draws_from_the_vertices_its_triangles_reach() {
    let mut ellipsoid_levels = 0;
    for id in PRESET_IDS {
        let mut scene = PosedScene::default();
        at_depth_5(id, 2).pose(1, &mut scene).unwrap();
        for part in &scene.parts {
            for level in 0..=part.finest_level() + 1 {
                let drawn = part.positions_at(level);
                let reach = part.triangles_at(level).iter().flatten().max().unwrap() + 1;
                assert_eq!(
                    drawn.len(),
                    reach as usize,
                    "{id}, {}, level {level}",
                    part.name
                );
                assert_eq!(drawn, &part.positions[..drawn.len()]);
            }
            if part.positions.len() == 6 * 4usize.pow(5) + 2 {
                for level in 0..5 {
                    assert_eq!(part.positions_at(level).len(), 6 * 4usize.pow(level) + 2);
                    ellipsoid_levels += 1;
                }
            }
        }
    }
    assert!(
        ellipsoid_levels >= 5,
        "no belly was a depth-5 sphere: the test would prove little"
    );
    // And the frame is the one drawn from all the vertices: the arm, each part at its level 3
    // (two depths down for the spheres, sections and vertices around at two depths for tubes),
    // Phong-shaded with stripes, antialiased and not.
    let bench = bench_scenario("arm").unwrap();
    let mut scene = PosedScene::default();
    at_depth_5("arm", 3).pose(1, &mut scene).unwrap();
    for antialias in [false, true] {
        let render = RenderSettings {
            antialias,
            striation: true,
            ..bench.settings.clone()
        };
        let frame = |prefix: bool| {
            let mut renderer = Renderer::new(bench.width / 2, bench.height / 2);
            let drawables = scene.parts.iter().map(|part| {
                let positions = if prefix {
                    part.positions_at(3)
                } else {
                    &part.positions[..]
                };
                let mut d = Drawable::from_triangles(positions, part.triangles_at(3), part.colour);
                d.fibre_axis = Some(Vec3::Z);
                d
            });
            renderer.render(drawables, &bench.camera, &render);
            renderer.framebuffer().color().to_vec()
        };
        let all = frame(false);
        let shown = all.chunks(4).filter(|p| *p != &all[..4]).count();
        assert!(
            shown > 2000,
            "the arm hardly shows ({shown} pixels): the test would prove little"
        );
        assert!(
            frame(true) == all,
            "antialias {antialias}: the frame differs"
        );
    }
}

/// The farthest any vertex of `part` lies from the surface of its level `level`.
fn farthest_from_level(part: &PosedPart, level: u32) -> f32 {
    let triangles = part.triangles_at(level);
    let corners: Vec<[Vec3; 3]> = (triangles.iter())
        .map(|t| t.map(|i| part.positions[i as usize]))
        .collect();
    (part.positions.iter())
        .map(|&p| {
            (corners.iter())
                .map(|&[a, b, c]| (closest_on_triangle(p, a, b, c) - p).length_squared())
                .fold(f32::INFINITY, f32::min)
                .sqrt()
        })
        .fold(0.0, f32::max)
}

#[test]
fn every_parts_levels_lie_within_their_error_bounds() {
    for id in PRESET_IDS {
        let model = Model::from_json(preset_json(id).unwrap()).unwrap();
        for mode in [FrameMode::Exact, FrameMode::Morph] {
            let settings = Settings {
                depth: 3,
                frames: 3,
                mode,
                ..Settings::default()
            };
            let animation = Animation::new(&model, settings).unwrap();
            let mut scene = PosedScene::default();
            for frame in [0, 1, 2] {
                animation.pose(frame, &mut scene).unwrap();
                for part in &scene.parts {
                    for level in 0..=part.finest_level() {
                        // A tendon bent round a wrapping surface has none: its levels go by
                        // their edges.
                        let Some(bound) = part.level_error(level) else {
                            assert!(
                                part.name.contains("tendon"),
                                "{id}: {} has no bound",
                                part.name
                            );
                            continue;
                        };
                        let farthest = farthest_from_level(part, level);
                        assert!(
                            farthest <= bound * 1.001 + 1e-7,
                            "{id}, {mode:?} frame {frame}, {}: a vertex {farthest} m from level {level}, bound {bound} m",
                            part.name
                        );
                    }
                }
            }
        }
    }
}

/// The arm drawn at `detail` and `shading` in an image `size` pixels, from `distance` times the
/// distance that frames it: its pixels and the triangles drawn.
fn arm(detail: Detail, shading: ShadingParam, size: (u32, u32), distance: f32) -> (Vec<u8>, usize) {
    let mut session = Session::new(size.0, size.1);
    let summary = session.use_preset("arm").unwrap();
    let mut cam = summary.view;
    cam[2] *= distance;
    let params = ViewParams {
        cam,
        detail,
        shading,
        ..view_params(2, 5)
    };
    session.set_params(params).unwrap();
    session.render();
    let pixels = session.renderer().framebuffer().color().to_vec();
    (pixels, session.triangles_in_frame())
}

/// How many of `fixed`'s pixels the model covers, and how many of them `auto` has differing
/// by more than `levels` in a channel.
fn differing(fixed: &[u8], auto: &[u8], levels: u8) -> (usize, usize) {
    let background = &fixed[..4];
    let covered = fixed.chunks(4).filter(|p| *p != background).count();
    let differing = (fixed.chunks(4).zip(auto.chunks(4)))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > levels))
        .count();
    (covered, differing)
}

const PAGE: (u32, u32) = (928, 760);
const RETINA: (u32, u32) = (1856, 1520);

#[test]
fn a_gouraud_close_up_is_the_fixed_depths_frame() {
    // Flat and Gouraud shading go by edges: up close, every part at its depth.
    let (fixed, all) = arm(Detail::Fixed, ShadingParam::Gouraud, PAGE, 0.5);
    let (auto, drawn) = arm(Detail::Auto, ShadingParam::Gouraud, PAGE, 0.5);
    assert_eq!(drawn, all, "triangles drawn up close");
    assert!(
        fixed == auto,
        "the close-up differs from the fixed-depth frame"
    );
}

#[test]
fn a_phong_retina_frame_draws_under_a_quarter_of_the_triangles_for_the_same_image() {
    // A laptop's canvas at a device pixel ratio of 2, the arm framed: every part lies within
    // half a pixel of its finest surface, so only pixels where the silhouettes and crossings
    // moved by a fraction of a pixel change. (The bones keep their sections, for their knobbed
    // ends, and a quarter or an eighth of their vertices around.)
    let (fixed, all) = arm(Detail::Fixed, ShadingParam::Phong, RETINA, 1.0);
    let (auto, drawn) = arm(Detail::Auto, ShadingParam::Phong, RETINA, 1.0);
    assert!(drawn * 4 < all, "{drawn} of {all} triangles drawn");
    let (covered, moved) = differing(&fixed, &auto, 24);
    assert!(covered > 100_000, "the arm covers {covered} pixels");
    assert!(
        moved * 400 < covered,
        "{moved} of the arm's {covered} pixels differ by more than 24 levels"
    );
}

#[test]
fn a_far_model_draws_few_triangles_for_nearly_the_same_image() {
    for shading in [ShadingParam::Gouraud, ShadingParam::Phong] {
        let (fixed, all) = arm(Detail::Fixed, shading, PAGE, 8.0);
        let (auto, drawn) = arm(Detail::Auto, shading, PAGE, 8.0);
        assert!(
            drawn * 3 < all,
            "{shading:?}: {drawn} of {all} triangles drawn far away"
        );
        let (covered, moved) = differing(&fixed, &auto, 24);
        assert!(covered > 400, "the far arm covers {covered} pixels");
        assert!(
            moved * 20 < covered,
            "{shading:?}: {moved} of the arm's {covered} pixels differ by more than 24 levels"
        );
    }
}
