//! Small scenes rendered natively and compared pixel for pixel with reviewed PNGs in
//! `tests/reference/`. Native rendering is deterministic, so the match is exact.
//!
//! A browser build may differ slightly: `sin`/`cos` (camera set-up only) and `powf` (building
//! the sRGB tables, guarded against ties) come from different maths libraries there, and a
//! last-bit difference in a camera matrix can move an edge sample. Comparisons of wasm frames
//! with these references should allow 1 per channel and a few hundred edge pixels.
//!
//! `MYOMORPH_UPDATE_REFERENCES=1 cargo test -p myomorph-core --test reference_images` rewrites
//! the references; look at every one before committing it.

mod common;

use common::assert_matches_reference;
use glam::{Mat4, Vec3};
use myomorph_core::camera::{Camera, Projection};
use myomorph_core::mesh::Mesh;
use myomorph_core::render::{Drawable, RenderSettings, Renderer};
use myomorph_core::model::Model;
use myomorph_core::presets;
use myomorph_core::scene::{Animation, PosedPart as Part, PosedScene, Settings};
use myomorph_core::shade::{Light, Shading};

const SIZE: u32 = 96;

/// The default fusiform preset, relaxed.
fn fusiform(depth: u32) -> Vec<Part> {
    let model = Model::from_json(presets::get("fusiform").unwrap()).unwrap();
    let animation = Animation::new(&model, Settings { depth, ..Settings::default() }).unwrap();
    let mut posed = PosedScene::default();
    animation.pose(0, &mut posed).unwrap();
    posed.parts
}

/// Three-quarter view from above the muscle's near side.
fn three_quarter() -> Camera {
    Camera {
        yaw: 0.5,
        pitch: -0.35,
        distance: 0.17,
        ..Camera::default()
    }
}

fn key_light() -> Light {
    Light::white(Vec3::new(-0.1, 0.2, 0.25), 1.0)
}

fn render(size: u32, parts: &[Part], camera: &Camera, settings: &RenderSettings) -> Renderer {
    let drawables: Vec<Drawable> = parts.iter().map(Drawable::from_part).collect();
    let mut renderer = Renderer::new(size, size);
    renderer.render(&drawables, camera, settings);
    renderer
}

fn lit(shading: Shading) -> RenderSettings {
    RenderSettings {
        shading,
        lights: vec![key_light()],
        ..RenderSettings::default()
    }
}

#[test]
fn flat_shading_matches_reference() {
    let r = render(SIZE, &fusiform(3), &three_quarter(), &lit(Shading::Flat));
    assert_matches_reference("shading_flat", r.framebuffer());
}

#[test]
fn gouraud_shading_matches_reference() {
    let r = render(SIZE, &fusiform(3), &three_quarter(), &lit(Shading::Gouraud));
    assert_matches_reference("shading_gouraud", r.framebuffer());
}

#[test]
fn phong_shading_matches_reference() {
    let r = render(SIZE, &fusiform(3), &three_quarter(), &lit(Shading::Phong));
    assert_matches_reference("shading_phong", r.framebuffer());
}

/// A chequered floor of large triangles runs under and behind the eye, so its triangles cross
/// the near plane; the muscle lies above it.
#[test]
fn floor_through_the_near_plane_matches_reference() {
    let (n, half, y) = (6u32, 0.5f32, -0.02f32);
    let mut squares = [Mesh::default(), Mesh::default()];
    for j in 0..n {
        for i in 0..n {
            let mesh = &mut squares[((i + j) % 2) as usize];
            let base = mesh.positions.len() as u32;
            for (di, dj) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
                let (u, v) = ((i + di) as f32 / n as f32, (j + dj) as f32 / n as f32);
                mesh.positions
                    .push(Vec3::new(-half + 2.0 * half * u, y, -half + 2.0 * half * v));
            }
            mesh.triangles
                .extend([[base, base + 3, base + 2], [base, base + 2, base + 1]]);
        }
    }
    let parts = fusiform(3);
    let mut drawables: Vec<Drawable> = parts.iter().map(Drawable::from_part).collect();
    for (mesh, grey) in squares.iter().zip([0.12, 0.35]) {
        drawables.push(Drawable {
            closed: false,
            ..Drawable::from_mesh(mesh, Vec3::splat(grey))
        });
    }
    let camera = Camera {
        pitch: -0.3,
        distance: 0.2,
        ..Camera::default()
    };
    let mut renderer = Renderer::new(SIZE, SIZE);
    renderer.render(&drawables, &camera, &lit(Shading::Gouraud));
    let stats = renderer.stats();
    assert!(
        stats.triangles_clipped > 0,
        "no triangle crossed a clip plane: {stats:?}"
    );
    assert_matches_reference("near_plane_floor", renderer.framebuffer());
}

#[test]
fn coloured_lights_match_reference() {
    let settings = RenderSettings {
        ambient: 0.05,
        lights: vec![
            Light {
                colour: Vec3::new(1.0, 0.15, 0.1),
                ..Light::white(Vec3::new(-0.045, 0.025, 0.06), 1.2)
            },
            Light {
                colour: Vec3::new(0.1, 1.0, 0.2),
                ..Light::white(Vec3::new(0.045, 0.03, 0.05), 1.0)
            },
            Light {
                colour: Vec3::new(0.2, 0.3, 1.0),
                falloff: true,
                ..Light::white(Vec3::new(0.0, -0.03, 0.06), 2.0)
            },
        ],
        show_lights: true,
        ..lit(Shading::Phong)
    };
    let mut parts = fusiform(4);
    for part in &mut parts {
        part.colour = Vec3::splat(0.7);
    }
    let camera = Camera {
        distance: 0.22,
        ..Camera::default()
    };
    let r = render(SIZE, &parts, &camera, &settings);
    assert_matches_reference("coloured_lights", r.framebuffer());
}

#[test]
fn antialiasing_off_matches_reference() {
    let r = render(SIZE, &fusiform(2), &three_quarter(), &lit(Shading::Flat));
    assert_matches_reference("antialias_off", r.framebuffer());
}

#[test]
fn antialiasing_on_matches_reference() {
    let settings = RenderSettings {
        antialias: true,
        ..lit(Shading::Flat)
    };
    let r = render(SIZE, &fusiform(2), &three_quarter(), &settings);
    assert_matches_reference("antialias_on", r.framebuffer());
}

#[test]
fn striation_matches_reference() {
    let settings = RenderSettings {
        striation: true,
        antialias: true,
        ..lit(Shading::Phong)
    };
    let camera = Camera {
        yaw: 0.3,
        pitch: -0.2,
        distance: 0.16,
        ..Camera::default()
    };
    let r = render(128, &fusiform(4), &camera, &settings);
    assert_matches_reference("striation", r.framebuffer());
}

#[test]
fn wireframe_matches_reference() {
    let settings = RenderSettings {
        wireframe: true,
        ..lit(Shading::Gouraud)
    };
    let r = render(SIZE, &fusiform(2), &three_quarter(), &settings);
    assert_matches_reference("wireframe", r.framebuffer());
}

/// The model transform turns the muscle upright; an orthographic camera sees it unforeshortened.
#[test]
fn model_transform_and_orthographic_view_match_reference() {
    let settings = RenderSettings {
        model: Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2),
        ..lit(Shading::Phong)
    };
    let camera = Camera {
        yaw: 0.4,
        projection: Projection::Orthographic { height: 0.16 },
        ..Camera::default()
    };
    let r = render(SIZE, &fusiform(4), &camera, &settings);
    assert_matches_reference("orthographic_upright", r.framebuffer());
}
