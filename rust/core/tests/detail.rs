//! Detail that follows the screen (`detail=auto`): every part of every preset keeps its edges
//! within the bound the level choice relies on, a close-up frame is the fixed-depth frame pixel
//! for pixel, and a far one draws a fraction of the triangles for nearly the same image.

mod common;

use myomorph_core::{
    bounds_of, edge_bound, longest_edge, preset_json, Animation, Detail, Model, PosedScene,
    Session, Settings, ViewParams, PRESET_IDS,
};

use common::view_params;

#[test]
fn every_parts_edges_keep_within_the_bound_at_every_level() {
    for id in PRESET_IDS {
        let model = Model::from_json(preset_json(id).unwrap()).unwrap();
        let settings = Settings {
            depth: 5,
            frames: 3,
            ..Settings::default()
        };
        let animation = Animation::new(&model, settings).unwrap();
        let mut scene = PosedScene::default();
        for frame in [0, 2] {
            animation.pose(frame, &mut scene).unwrap();
            for part in &scene.parts {
                let (lo, hi) = bounds_of(&part.positions).unwrap();
                let radius = (hi - lo).length() * 0.5;
                for level in 0..=part.finest_level() {
                    let longest = longest_edge(&part.positions, part.triangles_at(level));
                    let bound = edge_bound(level) * radius;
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

/// The arm drawn at `detail` from `distance` times the distance that frames it: its pixels and
/// the triangles drawn.
fn arm(detail: Detail, distance: f32) -> (Vec<u8>, usize) {
    let mut session = Session::new(928, 760);
    let summary = session.use_preset("arm").unwrap();
    let mut cam = summary.view;
    cam[2] *= distance;
    let params = ViewParams {
        cam,
        detail,
        ..view_params(2, 5)
    };
    session.set_params(params).unwrap();
    session.render();
    let pixels = session.renderer().framebuffer().color().to_vec();
    (pixels, session.triangles_in_frame())
}

#[test]
fn a_close_up_is_the_fixed_depths_frame() {
    let (fixed, all) = arm(Detail::Fixed, 0.5);
    let (auto, drawn) = arm(Detail::Auto, 0.5);
    assert_eq!(drawn, all, "triangles drawn up close");
    assert!(
        fixed == auto,
        "the close-up differs from the fixed-depth frame"
    );
}

#[test]
fn a_far_model_draws_few_triangles_for_nearly_the_same_image() {
    let (fixed, all) = arm(Detail::Fixed, 8.0);
    let (auto, drawn) = arm(Detail::Auto, 8.0);
    // The bones' along-edges keep them fine longest: a tube's level is one for both directions.
    assert!(drawn * 3 < all, "{drawn} of {all} triangles drawn far away");
    let background = &fixed[..4];
    let covered = fixed.chunks(4).filter(|p| *p != background).count();
    let differing = (fixed.chunks(4).zip(auto.chunks(4)))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 24))
        .count();
    assert!(covered > 400, "the far arm covers {covered} pixels");
    assert!(
        differing * 20 < covered,
        "{differing} of the arm's {covered} pixels differ by more than 24 levels"
    );
}
