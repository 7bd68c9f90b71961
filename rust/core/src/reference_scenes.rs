//! The reference scenes: small frames that each exercise one rendering feature, defined once so
//! the native test (`tests/reference_images.rs`) and the wasm build in a browser
//! (`tests/e2e/reference-images.test.ts`) render exactly the same frames and compare them with
//! the reviewed PNGs in `tests/reference/<name>.png`.
//!
//! Every scene shows the relaxed default fusiform preset at a low subdivision depth, so a frame
//! renders in milliseconds and a reviewer can judge a 96-pixel PNG at a glance.

use glam::{Mat4, Vec3};

use crate::camera::{Camera, Projection};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::posed::PosedPart;
use crate::presets;
use crate::render::{Drawable, RenderSettings, Renderer};
use crate::scene::{Animation, PosedScene, Settings};
use crate::shade::{Light, Shading};

/// Side of most reference frames, pixels.
const SIZE: u32 = 96;

/// Every scene's name, which is also its PNG's file stem, in the order the tests report them.
const NAMES: [&str; 11] = [
    "shading_flat",
    "shading_gouraud",
    "shading_phong",
    "near_plane_floor",
    "near_plane_phong",
    "coloured_lights",
    "antialias_off",
    "antialias_on",
    "striation",
    "wireframe",
    "orthographic_upright",
];

/// One reference scene: what to draw, from where, how, and at what size.
#[derive(Clone, Debug)]
pub struct ReferenceScene {
    /// The scene's name, also its PNG's file stem.
    pub name: &'static str,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Closed parts of the posed preset, striated along their fibres when striation is on.
    pub parts: Vec<PosedPart>,
    /// Open meshes, drawn after the parts and lit from both sides, with their linear colours.
    pub open_meshes: Vec<(Mesh, Vec3)>,
    /// Where the scene is seen from.
    pub camera: Camera,
    /// How it is drawn.
    pub settings: RenderSettings,
}

impl ReferenceScene {
    /// What the scene draws: the parts in the default material, striated along their fibres
    /// if they have any, then the open meshes.
    pub fn drawables(&self) -> impl Iterator<Item = Drawable<'_>> + Clone {
        let parts = self.parts.iter().map(|part| Drawable {
            fibre_axis: (part.fibre_axis != Vec3::ZERO).then_some(part.fibre_axis),
            self_overlap: part.self_overlap(),
            ..Drawable::from_triangles(&part.positions, &part.triangles, part.colour)
        });
        let open = self.open_meshes.iter().map(|(mesh, colour)| Drawable {
            closed: false,
            ..Drawable::from_mesh(mesh, *colour)
        });
        parts.chain(open)
    }

    /// Renders the scene into a fresh renderer of its size.
    pub fn render(&self) -> Renderer {
        let mut renderer = Renderer::new(self.width, self.height);
        renderer.render(self.drawables(), &self.camera, &self.settings);
        renderer
    }
}

/// Every scene's name, in report order.
pub fn reference_scene_names() -> Vec<&'static str> {
    NAMES.to_vec()
}

/// Builds the named scene; `None` for an unknown name.
pub fn reference_scene(name: &str) -> Option<ReferenceScene> {
    let name = *NAMES.iter().find(|n| **n == name)?;
    let scene = |parts, camera, settings| ReferenceScene {
        name,
        width: SIZE,
        height: SIZE,
        parts,
        open_meshes: Vec::new(),
        camera,
        settings,
    };
    // The eye so close to the muscle that the near plane cuts it and the floor beneath.
    let near_plane = |settings| ReferenceScene {
        open_meshes: chequered_floor(),
        ..scene(
            fusiform(3),
            Camera {
                pitch: -0.3,
                distance: 0.2,
                ..Camera::default()
            },
            settings,
        )
    };
    Some(match name {
        "shading_flat" => scene(fusiform(3), three_quarter(), lit(Shading::Flat)),
        "shading_gouraud" => scene(fusiform(3), three_quarter(), lit(Shading::Gouraud)),
        "shading_phong" => scene(fusiform(3), three_quarter(), lit(Shading::Phong)),
        "near_plane_floor" => near_plane(lit(Shading::Gouraud)),
        // The same cut, Phong shaded and striated: normals, positions and fibre coordinates
        // all pass through the clipper.
        "near_plane_phong" => near_plane(RenderSettings {
            striation: true,
            ..lit(Shading::Phong)
        }),
        "coloured_lights" => {
            let mut parts = fusiform(4);
            for part in &mut parts {
                part.colour = Vec3::splat(0.7);
            }
            let camera = Camera {
                distance: 0.22,
                ..Camera::default()
            };
            scene(parts, camera, coloured_lights())
        }
        "antialias_off" => scene(fusiform(2), three_quarter(), lit(Shading::Flat)),
        "antialias_on" => scene(
            fusiform(2),
            three_quarter(),
            RenderSettings {
                antialias: true,
                ..lit(Shading::Flat)
            },
        ),
        "striation" => ReferenceScene {
            width: 128,
            height: 128,
            ..scene(
                fusiform(4),
                Camera {
                    yaw: 0.3,
                    pitch: -0.2,
                    distance: 0.16,
                    ..Camera::default()
                },
                RenderSettings {
                    striation: true,
                    antialias: true,
                    ..lit(Shading::Phong)
                },
            )
        },
        "wireframe" => scene(
            fusiform(2),
            three_quarter(),
            RenderSettings {
                wireframe: true,
                ..lit(Shading::Gouraud)
            },
        ),
        // The model transform turns the muscle upright; an orthographic camera sees it
        // unforeshortened.
        "orthographic_upright" => scene(
            fusiform(4),
            Camera {
                yaw: 0.4,
                projection: Projection::Orthographic { height: 0.16 },
                ..Camera::default()
            },
            RenderSettings {
                model: Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2),
                ..lit(Shading::Phong)
            },
        ),
        _ => return None,
    })
}

/// The default fusiform preset, relaxed, at subdivision depth `depth`.
fn fusiform(depth: u32) -> Vec<PosedPart> {
    let model =
        Model::from_json(presets::preset_json("fusiform").expect("the fusiform preset exists"))
            .expect("the fusiform preset is valid");
    let animation = Animation::new(
        &model,
        Settings {
            depth,
            ..Settings::default()
        },
    )
    .expect("the fusiform preset animates");
    let mut posed = PosedScene::default();
    animation.pose(0, &mut posed).expect("frame 0 exists");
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

fn lit(shading: Shading) -> RenderSettings {
    RenderSettings {
        shading,
        lights: vec![Light::white(Vec3::new(-0.1, 0.2, 0.25), 1.0)],
        ..RenderSettings::default()
    }
}

/// Red, green and blue lights around the muscle, the blue one with distance falloff, all shown
/// as markers.
fn coloured_lights() -> RenderSettings {
    RenderSettings {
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
    }
}

/// A chequered floor of large triangles, in two meshes of dark and light squares, that runs under
/// and behind the eye, so its triangles cross the near plane; the muscle lies above it.
fn chequered_floor() -> Vec<(Mesh, Vec3)> {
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
    squares
        .into_iter()
        .zip([Vec3::splat(0.12), Vec3::splat(0.35)])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_scene_builds_under_its_own_name() {
        for name in reference_scene_names() {
            let scene = reference_scene(name).unwrap_or_else(|| panic!("{name} does not build"));
            assert_eq!(scene.name, name);
            assert!(!scene.parts.is_empty(), "{name} has no parts");
        }
        assert!(reference_scene("nope").is_none());
    }
}
