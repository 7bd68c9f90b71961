//! The scenes of `myomorph_core::reference_scenes`, rendered natively and compared pixel for
//! pixel with reviewed PNGs in `tests/reference/`. Native rendering is deterministic, so the
//! match is exact.
//!
//! `MYOMORPH_UPDATE_REFERENCES=1 cargo test -p myomorph-core --test reference_images` rewrites
//! the references; look at every one before committing it.

mod common;

use common::compare_with_reference;
use myomorph_core::{reference_scene, reference_scene_names};

#[test]
fn every_reference_scene_matches_its_png() {
    let failures: Vec<String> = reference_scene_names()
        .into_iter()
        .filter_map(|name| {
            let scene = reference_scene(name).expect("every named scene builds");
            compare_with_reference(name, scene.render().framebuffer()).err()
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} reference scenes differ:\n{}",
        failures.len(),
        reference_scene_names().len(),
        failures.join("\n")
    );
}

#[test]
fn every_reference_png_belongs_to_a_scene() {
    let names = reference_scene_names();
    let orphans: Vec<String> = common::reference_pngs()
        .into_iter()
        .filter(|stem| !names.contains(&stem.as_str()))
        .collect();
    assert!(
        orphans.is_empty(),
        "tests/reference/ holds PNGs that no scene renders: {orphans:?}"
    );
}

#[test]
fn near_plane_floor_crosses_a_clip_plane() {
    let scene = reference_scene("near_plane_floor").unwrap();
    let stats = scene.render().stats();
    assert!(
        stats.triangles_clipped > 0,
        "no triangle crossed a clip plane: {stats:?}"
    );
}
