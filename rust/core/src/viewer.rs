//! The viewer session: one scene, its contraction, camera and lights, drawn on request.
//!
//! The page describes everything it wants with [`ViewParams`] (the same parameters a link
//! carries) and hands them over whole; the viewer compares them with what it has and redoes only
//! the stages that changed: a new depth rebuilds meshes, a new degree re-poses them, a new camera
//! only re-renders. That keeps the page free of any knowledge of the pipeline.

use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::Deserialize;

use crate::mesh::MAX_SUBDIVISION_DEPTH;
use crate::render::{
    Camera, Drawable, Light, Material, Projection, RenderSettings, Renderer, Shading,
};
use crate::scene::{ContractionKind, ContractionState, Fusiform, Part, PartKind};

pub const MAX_LIGHTS: usize = 8;
pub const MIN_FRAMES: u32 = 2;
pub const MAX_FRAMES: u32 = 240;

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ShadingParam {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LightParam {
    pub position: [f32; 3],
    pub intensity: f32,
    /// sRGB colour as 0xRRGGBB.
    pub colour: u32,
}

/// Everything the page can set, named as in the link.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViewParams {
    #[serde(rename = "type")]
    pub kind: ContractionKindParam,
    pub degree: f64,
    pub k: f64,
    pub frames: u32,
    pub frame: u32,
    pub shading: ShadingParam,
    pub depth: u32,
    pub aa: bool,
    pub striation: bool,
    pub wire: bool,
    /// yaw°, pitch°, distance (m), target x, y, z (m).
    pub cam: [f32; 6],
    /// Model translation (m).
    pub pos: [f32; 3],
    /// Model rotation about x, y, z (degrees).
    pub rot: [f32; 3],
    pub ambient: f32,
    pub lights: Vec<LightParam>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ContractionKindParam {
    Isotonic,
    Isometric,
}

/// A parameter the viewer cannot use, with the reason; the page shows it to the user.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub name: &'static str,
    pub message: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.name, self.message)
    }
}

impl std::error::Error for ParamError {}

fn check_range(name: &'static str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ParamError {
            name,
            message: format!("must be in [{lo}, {hi}], got {value}"),
        })
    }
}

fn check_finite(name: &'static str, values: &[f32]) -> Result<(), ParamError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(ParamError {
            name,
            message: format!("must be finite, got {v}"),
        }),
        None => Ok(()),
    }
}

impl ViewParams {
    /// Parses the page's JSON; a syntax error or unknown field names its place.
    pub fn from_json(json: &str) -> Result<ViewParams, ParamError> {
        let params: ViewParams = serde_json::from_str(json).map_err(|e| ParamError {
            name: "params",
            message: e.to_string(),
        })?;
        params.validate()?;
        Ok(params)
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("degree", self.degree, 0.0, 1.0)?;
        check_range("k", self.k, 0.0, 4.0)?;
        check_range(
            "frames",
            self.frames as f64,
            MIN_FRAMES as f64,
            MAX_FRAMES as f64,
        )?;
        check_range("frame", self.frame as f64, 0.0, (self.frames - 1) as f64)?;
        check_range(
            "depth",
            self.depth as f64,
            0.0,
            MAX_SUBDIVISION_DEPTH as f64,
        )?;
        check_range("ambient", self.ambient as f64, 0.0, 1.0)?;
        check_finite("cam", &self.cam)?;
        check_range("cam", self.cam[2] as f64, 1e-3, 100.0)?;
        check_finite("pos", &self.pos)?;
        check_finite("rot", &self.rot)?;
        if self.lights.len() > MAX_LIGHTS {
            return Err(ParamError {
                name: "lights",
                message: format!("at most {MAX_LIGHTS} lights, got {}", self.lights.len()),
            });
        }
        for light in &self.lights {
            check_finite("lights", &light.position)?;
            check_range("lights", light.intensity as f64, 0.0, 10.0)?;
            if light.colour > 0xFF_FFFF {
                return Err(ParamError {
                    name: "lights",
                    message: format!("colour {:#x} is not RRGGBB", light.colour),
                });
            }
        }
        Ok(())
    }

    /// The contraction state shown at the current frame: frame 0 is relaxed, the last frame
    /// reaches the chosen degree or tension.
    pub fn contraction_at_frame(&self) -> ContractionState {
        let t = self.frame as f64 / (self.frames - 1) as f64;
        ContractionState {
            kind: match self.kind {
                ContractionKindParam::Isotonic => ContractionKind::Isotonic,
                ContractionKindParam::Isometric => ContractionKind::Isometric,
            },
            degree: self.degree * t,
            bulge: self.k,
        }
    }

    pub fn camera(&self) -> Camera {
        let [yaw, pitch, distance, x, y, z] = self.cam;
        Camera {
            yaw: yaw.to_radians(),
            pitch: pitch.to_radians(),
            distance,
            target: Vec3::new(x, y, z),
            fov_y: 40f32.to_radians(),
            projection: Projection::Perspective,
        }
    }

    pub fn model_transform(&self) -> Mat4 {
        let [rx, ry, rz] = self.rot.map(f32::to_radians);
        Mat4::from_rotation_translation(
            Quat::from_euler(EulerRot::XYZ, rx, ry, rz),
            Vec3::from(self.pos),
        )
    }
}

/// Converts an 8-bit sRGB channel to linear light.
pub fn srgb_to_linear(channel: u8) -> f32 {
    let c = channel as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

pub fn rgb_to_linear(rgb: u32) -> Vec3 {
    Vec3::new(
        srgb_to_linear((rgb >> 16) as u8),
        srgb_to_linear((rgb >> 8) as u8),
        srgb_to_linear(rgb as u8),
    )
}

const MUSCLE_MATERIAL: Material = Material {
    ka: 1.0,
    kd: 1.0,
    ks: 0.25,
    shininess: 40.0,
};
const TENDON_MATERIAL: Material = Material {
    ka: 1.0,
    kd: 1.0,
    ks: 0.4,
    shininess: 60.0,
};
const BONE_MATERIAL: Material = Material {
    ka: 1.0,
    kd: 1.0,
    ks: 0.1,
    shininess: 20.0,
};

/// One viewing session over the default fusiform muscle.
pub struct Viewer {
    renderer: Renderer,
    /// Draws the filmstrip's thumbnails; its buffers are separate so thumbnails never disturb
    /// the frame on screen.
    thumbnails: Renderer,
    muscle: Fusiform,
    params: Option<ViewParams>,
    parts: Vec<Part>,
    settings: RenderSettings,
}

/// What the page shows about each muscle at the current frame (SI units).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct MuscleReadout {
    pub name: String,
    pub length: f64,
    pub relaxed_length: f64,
    pub volume: f64,
    pub relaxed_volume: f64,
    pub force: f64,
    pub max_force: f64,
    pub fibre_length: f64,
    pub activation: f64,
}

impl Viewer {
    pub fn new(width: u32, height: u32) -> Viewer {
        Viewer {
            renderer: Renderer::new(width, height),
            thumbnails: Renderer::new(1, 1),
            muscle: Fusiform::default(),
            params: None,
            parts: Vec::new(),
            settings: RenderSettings::default(),
        }
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        self.renderer.resize(width, height);
    }

    /// Takes the page's parameters whole; the current ones stay when they are invalid.
    pub fn set_params(&mut self, params: ViewParams) -> Result<(), ParamError> {
        params.validate()?;
        let geometry_changed = self.params.as_ref().is_none_or(|old| {
            old.depth != params.depth
                || old.kind != params.kind
                || old.degree != params.degree
                || old.k != params.k
                || old.frames != params.frames
                || old.frame != params.frame
        });
        if geometry_changed {
            self.parts = self
                .muscle
                .parts(params.depth, &params.contraction_at_frame());
        }
        self.settings = RenderSettings {
            shading: match params.shading {
                ShadingParam::Flat => Shading::Flat,
                ShadingParam::Gouraud => Shading::Gouraud,
                ShadingParam::Phong => Shading::Phong,
            },
            ambient: params.ambient,
            lights: params
                .lights
                .iter()
                .map(|l| Light {
                    position: Vec3::from(l.position),
                    colour: rgb_to_linear(l.colour),
                    intensity: l.intensity,
                    falloff: false,
                })
                .collect(),
            antialias: params.aa,
            wireframe: params.wire,
            striation: params.striation,
            model: params.model_transform(),
            show_lights: true,
            ..RenderSettings::default()
        };
        self.params = Some(params);
        Ok(())
    }

    pub fn render(&mut self) {
        let Some(params) = &self.params else { return };
        let camera = params.camera();
        let drawables = drawables(&self.parts);
        self.renderer.render(&drawables, &camera, &self.settings);
    }

    /// Renders frame `frame` of the current contraction into the thumbnail buffer.
    pub fn render_thumbnail(
        &mut self,
        frame: u32,
        width: u32,
        height: u32,
    ) -> Result<(), ParamError> {
        let Some(params) = &self.params else {
            return Err(ParamError {
                name: "frame",
                message: "no parameters set yet".into(),
            });
        };
        let params = ViewParams {
            frame,
            ..params.clone()
        };
        params.validate()?;
        let parts = self
            .muscle
            .parts(params.depth.min(4), &params.contraction_at_frame());
        self.thumbnails.resize(width, height);
        let settings = RenderSettings {
            show_lights: false,
            antialias: false,
            wireframe: false,
            ..self.settings.clone()
        };
        self.thumbnails
            .render(&drawables(&parts), &params.camera(), &settings);
        Ok(())
    }

    pub fn thumbnail(&self) -> &Renderer {
        &self.thumbnails
    }

    /// Where a world point lands on screen: pixel x, y and its depth in [0, 1] for
    /// [`Viewer::unproject`]; `None` behind the camera.
    pub fn project(&self, world: Vec3) -> Option<Vec3> {
        let params = self.params.as_ref()?;
        let fb = self.renderer.framebuffer();
        let (w, h) = (fb.width() as f32, fb.height() as f32);
        let clip = params.camera().view_projection(w / h) * world.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec3::new(
            (ndc.x * 0.5 + 0.5) * w,
            (0.5 - ndc.y * 0.5) * h,
            ndc.z,
        ))
    }

    /// The world point at pixel (x, y) and depth `depth` as [`Viewer::project`] gives it.
    pub fn unproject(&self, x: f32, y: f32, depth: f32) -> Option<Vec3> {
        let params = self.params.as_ref()?;
        let fb = self.renderer.framebuffer();
        let (w, h) = (fb.width() as f32, fb.height() as f32);
        let inverse = params.camera().view_projection(w / h).inverse();
        let ndc = Vec3::new(x / w * 2.0 - 1.0, 1.0 - y / h * 2.0, depth);
        let p = inverse * ndc.extend(1.0);
        (p.w != 0.0).then(|| p.truncate() / p.w)
    }

    pub fn readouts(&self) -> Vec<MuscleReadout> {
        let Some(params) = &self.params else {
            return Vec::new();
        };
        let state = params.contraction_at_frame();
        let relaxed_length = self.muscle.relaxed.length() + 2.0 * self.muscle.tendon_length;
        let belly = self.parts.iter().find(|p| p.kind == PartKind::Belly);
        vec![MuscleReadout {
            name: "fusiform".into(),
            length: (self.muscle.insertion(&state) - self.muscle.origin).length() as f64,
            relaxed_length,
            volume: belly.map_or(0.0, |p| p.mesh.volume()),
            relaxed_volume: self.muscle.relaxed.volume(),
            force: 0.0,
            max_force: 0.0,
            fibre_length: 1.0,
            activation: 0.0,
        }]
    }
}

/// The model a viewer shows, as the page describes it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelSummary {
    pub name: String,
    pub muscles: usize,
    pub triangles: usize,
}

/// Why a model could not be opened; the page shows it as it stands.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadError(pub String);

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LoadError {}

/// Hill-type normalised force-length curves (Thelen 2003): `n` triples (l̃, active, passive).
pub fn force_length_samples(n: usize) -> Vec<f64> {
    const GAMMA: f64 = 0.5;
    const K_PE: f64 = 4.0;
    const E0: f64 = 0.6;
    (0..n)
        .flat_map(|i| {
            let l = 0.4 + 1.2 * i as f64 / (n - 1) as f64;
            let active = (-(l - 1.0).powi(2) / GAMMA).exp();
            let passive = if l > 1.0 {
                ((K_PE * (l - 1.0) / E0).exp() - 1.0) / (K_PE.exp() - 1.0)
            } else {
                0.0
            };
            [l, active, passive]
        })
        .collect()
}

fn drawables(parts: &[Part]) -> Vec<Drawable<'_>> {
    parts
        .iter()
        .map(|part| Drawable {
            positions: &part.mesh.positions,
            triangles: &part.mesh.triangles,
            colour: part.colour,
            material: match part.kind {
                PartKind::Belly => MUSCLE_MATERIAL,
                PartKind::Tendon => TENDON_MATERIAL,
                PartKind::Bone => BONE_MATERIAL,
            },
            fibre_axis: (part.kind != PartKind::Bone).then_some(part.fibre_axis),
            closed: true,
        })
        .collect()
}

impl Viewer {
    pub fn use_preset(&mut self, id: &str) -> Result<ModelSummary, LoadError> {
        if id != "fusiform" {
            return Err(LoadError(format!("unknown preset \"{id}\"")));
        }
        self.muscle = Fusiform::default();
        self.refresh();
        Ok(self.summary("Fusiform muscle"))
    }

    pub fn load_file(&mut self, name: &str, _bytes: &[u8]) -> Result<ModelSummary, LoadError> {
        Err(LoadError(format!(
            "{name}: opening model files is not available in this build"
        )))
    }

    pub fn load_contracted(&mut self, name: &str, bytes: &[u8]) -> Result<ModelSummary, LoadError> {
        self.load_file(name, bytes)
    }

    fn refresh(&mut self) {
        if let Some(params) = &self.params {
            self.parts = self
                .muscle
                .parts(params.depth, &params.contraction_at_frame());
        }
    }

    fn summary(&self, name: &str) -> ModelSummary {
        ModelSummary {
            name: name.into(),
            muscles: 1,
            triangles: self.triangle_count(),
        }
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.triangles.len()).sum()
    }
}
