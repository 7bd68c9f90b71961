//! The benchmark scenarios, defined once so the CLI (`myomorph bench`), the criterion benches
//! and the browser's benchmark page time exactly the same frames.
//!
//! - `report-depth-1` … `report-depth-7`: the report's ellipsoid (a = 1.5, b = 1, c = 5) at
//!   subdivision depth 1–7, seen in three-quarter view at 900×900, flat shaded, one light.
//! - `arm`: the `arm` preset at depth 5, about 200,000 triangles, at 1280×720, Phong shaded,
//!   three lights.
//! - `arm-retina`: the same at 1856×1520, the canvas of a laptop with a device pixel ratio of
//!   2, as the page draws it while the view moves (no antialiasing); `arm-retina-still`: the
//!   antialiased still the page draws once the input stops.

use glam::{Mat4, Vec3};

use crate::camera::Camera;
use crate::limits::MAX_DEPTH;
use crate::mesh::Mesh;
use crate::model::Model;
use crate::presets;
use crate::render::{Drawable, RenderSettings, SelfOverlap};
use crate::scene::{Animation, PosedScene, Settings};
use crate::shade::{Light, Shading};

/// One benchmark scenario: meshes, camera, settings and frame size.
#[derive(Clone, Debug)]
pub struct BenchScene {
    /// The scenario's name, as `myomorph bench --scenario` takes it.
    pub name: String,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Meshes with their linear colours, and where each may hide itself
    /// ([`Drawable::self_overlap`]), as the page's parts say.
    pub meshes: Vec<(Mesh, Vec3, SelfOverlap)>,
    /// Where the scenario is seen from.
    pub camera: Camera,
    /// How it is drawn.
    pub settings: RenderSettings,
}

impl BenchScene {
    /// What the scenario draws, made as the renderer draws it.
    pub fn drawables(&self) -> impl Iterator<Item = Drawable<'_>> + Clone {
        self.meshes
            .iter()
            .map(|(mesh, colour, self_overlap)| Drawable {
                self_overlap: *self_overlap,
                ..Drawable::from_mesh(mesh, *colour)
            })
    }

    /// Triangles in every frame.
    pub fn triangles(&self) -> usize {
        self.meshes.iter().map(|(m, ..)| m.triangles.len()).sum()
    }

    /// The shading mode's lower-case name, as the JSON reports it.
    pub fn shading_name(&self) -> &'static str {
        match self.settings.shading {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }
}

/// Every scenario's name, in report order.
pub fn bench_scenarios() -> Vec<String> {
    (1..=MAX_DEPTH)
        .map(|d| format!("report-depth-{d}"))
        .chain(["arm", "arm-retina", "arm-retina-still"].map(String::from))
        .collect()
}

/// Builds the named scenario; `None` for an unknown name.
pub fn bench_scenario(name: &str) -> Option<BenchScene> {
    match name {
        "arm" => return Some(arm()),
        "arm-retina" | "arm-retina-still" => {
            let mut scene = arm();
            scene.name = name.to_string();
            (scene.width, scene.height) = (1856, 1520);
            scene.settings.antialias = name == "arm-retina-still";
            return Some(scene);
        }
        _ => {}
    }
    let depth: u32 = name.strip_prefix("report-depth-")?.parse().ok()?;
    (1..=MAX_DEPTH).contains(&depth).then(|| report(depth))
}

const MUSCLE_RED: Vec3 = Vec3::new(0.58, 0.08, 0.07);

fn report(depth: u32) -> BenchScene {
    BenchScene {
        name: format!("report-depth-{depth}"),
        width: 900,
        height: 900,
        meshes: vec![(
            Mesh::ellipsoid(depth, 1.5, 1.0, 5.0),
            MUSCLE_RED,
            SelfOverlap::Never,
        )],
        camera: Camera {
            yaw: 0.3,
            pitch: -0.25,
            distance: 18.0,
            ..Camera::default()
        },
        settings: RenderSettings {
            shading: Shading::Flat,
            lights: vec![Light::white(Vec3::new(-6.0, 10.0, 14.0), 1.0)],
            // The long axis (z) turned to lie along x, as the muscle lies in the viewer.
            model: Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2),
            ..RenderSettings::default()
        },
    }
}

/// The `arm` preset at subdivision depth 5 (about 196,000 triangles), half-way through its
/// elbow flexion, seen from the front and above.
fn arm() -> BenchScene {
    let model = Model::from_json(presets::preset_json("arm").expect("the arm preset exists"))
        .expect("the arm preset is valid");
    let settings = Settings {
        depth: 5,
        frames: 3,
        ..Settings::default()
    };
    let animation = Animation::new(&model, settings).expect("the arm preset animates");
    let mut posed = PosedScene::default();
    animation.pose(1, &mut posed).expect("frame 1 exists");
    let meshes = posed
        .parts
        .iter()
        .map(|p| (p.to_mesh(), p.colour, p.self_overlap()))
        .collect();
    BenchScene {
        name: "arm".to_string(),
        width: 1280,
        height: 720,
        meshes,
        camera: Camera {
            yaw: 0.35,
            pitch: -0.3,
            distance: 0.75,
            target: Vec3::new(0.0, 0.0, 0.0),
            ..Camera::default()
        },
        settings: RenderSettings {
            shading: Shading::Phong,
            lights: vec![
                Light::white(Vec3::new(-0.3, 0.5, 0.6), 0.9),
                Light {
                    colour: Vec3::new(1.0, 0.85, 0.7),
                    ..Light::white(Vec3::new(0.7, 0.2, 0.4), 0.6)
                },
                Light {
                    colour: Vec3::new(0.6, 0.7, 1.0),
                    ..Light::white(Vec3::new(0.1, -0.5, -0.3), 0.4)
                },
            ],
            ..RenderSettings::default()
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_scenario_builds_with_its_advertised_size() {
        for name in bench_scenarios() {
            let scene = bench_scenario(&name).unwrap_or_else(|| panic!("{name} does not build"));
            assert_eq!(scene.name, name);
            if let Some(depth) = name.strip_prefix("report-depth-") {
                let depth: u32 = depth.parse().unwrap();
                assert_eq!(scene.triangles(), 12 * 4usize.pow(depth), "{name}");
                assert_eq!(
                    (scene.width, scene.height, scene.shading_name()),
                    (900, 900, "flat")
                );
            } else {
                assert!(
                    (180_000..=230_000).contains(&scene.triangles()),
                    "arm has {} triangles",
                    scene.triangles()
                );
                let size = match name.as_str() {
                    "arm" => (1280, 720),
                    _ => (1856, 1520),
                };
                assert_eq!(
                    (scene.width, scene.height, scene.shading_name()),
                    (size.0, size.1, "phong")
                );
                assert_eq!(scene.settings.lights.len(), 3);
                assert_eq!(scene.settings.antialias, name == "arm-retina-still");
            }
        }
        assert!(bench_scenario("report-depth-8").is_none() && bench_scenario("nope").is_none());
    }
}
