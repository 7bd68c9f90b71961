//! The viewer session: one scene, its contraction, camera and lights, drawn on request.
//!
//! The page describes everything it wants with [`ViewParams`] (the same parameters a link
//! carries) and hands them over whole; the viewer compares them with what it has and redoes only
//! the stages that changed: a new depth rebuilds meshes, a new degree re-poses them, a new camera
//! only re-renders. That keeps the page free of any knowledge of the pipeline.

use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::Deserialize;

use crate::contraction::ContractionKind;
use crate::force;
use crate::framebuffer::linear_from_srgb;
use crate::import::{self, Format, MeshUnits};
use crate::mesh::Mesh;
use crate::mesh::MAX_SUBDIVISION_DEPTH;
use crate::model::{Model, Muscle};
use crate::model::MuscleShape;
use crate::posed::{PartKind, PosedPart};
use crate::presets;
use crate::render::{
    Camera, Drawable, Light, Material, Projection, RenderSettings, Renderer, Shading,
};
use crate::scene::{
    Animation, FrameMode, PosedScene, SceneError, Settings, MAX_FRAMES,
    MIN_FRAMES,
};

pub const MAX_LIGHTS: usize = crate::shade::MAX_LIGHTS;

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ModeParam {
    Exact,
    Morph,
}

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
    pub mode: ModeParam,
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
        check_range("k", self.k, 0.1, 4.0)?;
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
        check_range("cam", self.cam[2] as f64, 1e-3, 10_000.0)?;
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

    /// The animation these parameters ask for: frame 0 relaxed, the last frame at the chosen
    /// degree or tension.
    pub fn animation_settings(&self) -> Settings {
        Settings {
            contraction: match self.kind {
                ContractionKindParam::Isotonic => ContractionKind::Isotonic,
                ContractionKindParam::Isometric => ContractionKind::Isometric,
            },
            amount: self.degree,
            bulge: Some(self.k),
            frames: self.frames as usize,
            mode: match self.mode {
                ModeParam::Exact => FrameMode::Exact,
                ModeParam::Morph => FrameMode::Morph,
            },
            depth: self.depth,
        }
    }

    pub fn camera(&self) -> Camera {
        let [yaw, pitch, distance, x, y, z] = self.cam;
        Camera {
            yaw: yaw.to_radians(),
            pitch: pitch.to_radians(),
            distance,
            target: Vec3::new(x, y, z),
            fov_y: FOV_Y_DEGREES.to_radians(),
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

/// 0xRRGGBB sRGB to linear RGB.
pub fn rgb_to_linear(rgb: u32) -> Vec3 {
    let channel = |shift: u32| linear_from_srgb(((rgb >> shift) & 0xFF) as f64 / 255.0) as f32;
    Vec3::new(channel(16), channel(8), channel(0))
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

/// Why a model could not be opened or shown; the page shows the message as it stands.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadError(pub String);

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LoadError {}

/// The model a viewer shows, as the page describes it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelSummary {
    pub name: String,
    pub muscles: usize,
    /// Open meshes of an uploaded file, shown as they are: without a closed surface they have no
    /// volume to keep, so they do not contract.
    pub surfaces: usize,
    pub triangles: usize,
    /// The camera that frames the relaxed model side-on: yaw°, pitch°, distance, target x, y, z.
    pub view: [f32; 6],
    /// The unit a mesh file was read in (`m`, `cm` or `mm`; a guess resolved); `None` for presets
    /// and Myomorph models, which say their own units.
    pub units: Option<&'static str>,
}

/// Vertical field of view of the page's camera.
pub const FOV_Y_DEGREES: f32 = 40.0;

/// The camera that frames `(min, max)` side-on with some margin: looking along −z at the box's
/// centre from 1.1 bounding-sphere radii beyond the field of view's edge. The distance is rounded
/// to two significant digits and the target to a hundredth of the radius's order of magnitude,
/// so the view, and the link that carries it, stay short and stable.
pub fn fit_view(min: Vec3, max: Vec3) -> [f32; 6] {
    // In f64, then rounded once to f32, so a value like 0.21 is the f32 nearest 0.21 and
    // prints as "0.21" rather than carrying f32 arithmetic's last-digit error.
    let (min, max) = (min.as_dvec3(), max.as_dvec3());
    let centre = (min + max) * 0.5;
    let radius = ((max - min) * 0.5).length().max(1e-3);
    let distance = 1.1 * radius / (f64::from(FOV_Y_DEGREES).to_radians() * 0.5).tan();
    let digits = |v: f64, exponent: i32| {
        let scale = 10f64.powi(-exponent);
        ((v * scale).round() / scale) as f32
    };
    let distance_exponent = distance.log10().floor() as i32 - 1;
    let target_exponent = radius.log10().floor() as i32 - 2;
    [
        0.0,
        0.0,
        digits(distance, distance_exponent),
        digits(centre.x, target_exponent),
        digits(centre.y, target_exponent),
        digits(centre.z, target_exponent),
    ]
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

/// Hill-type normalised force-length curves (Thelen 2003) from l̃ = 0.4 to 1.6: `n` triples
/// (l̃, active, passive), flat for the page's plot.
pub fn force_length_samples(n: usize) -> Vec<f64> {
    force::force_length_curves(0.4, 1.6, n)
        .into_iter()
        .flat_map(|p| [p.normalised_fibre_length, p.active, p.passive])
        .collect()
}

/// Thumbnails are small: subdivision beyond this depth adds nothing visible to them.
const THUMBNAIL_MAX_DEPTH: u32 = 4;

/// One viewing session: a model, its animation at the page's parameters, and the renderers.
pub struct Viewer {
    renderer: Renderer,
    /// Draws the filmstrip's thumbnails; separate buffers, so a thumbnail never disturbs the
    /// frame on screen.
    thumbnails: Renderer,
    model: Model,
    /// Open meshes of the uploaded file, drawn double-sided and never contracted.
    surfaces: Vec<Mesh>,
    animation: Option<Animation>,
    posed: PosedScene,
    thumbnail_animation: Option<Animation>,
    thumbnail_posed: PosedScene,
    /// Frame 0: each muscle's length, for the readouts' change from relaxed, and the view
    /// that frames the model.
    relaxed: Relaxed,
    params: Option<ViewParams>,
    settings: RenderSettings,
    light_markers: bool,
    /// The unit the current model's mesh file was read in; `None` unless it came from one.
    mesh_units: Option<MeshUnits>,
}

/// What frame 0, always relaxed, tells about a model.
#[derive(Clone, Debug, Default, PartialEq)]
struct Relaxed {
    lengths: Vec<f64>,
    view: [f32; 6],
}

/// Builds an animation and measures its relaxed frame.
/// The view frames the relaxed model and the file's open `surfaces` together.
fn build(
    model: &Model,
    surfaces: &[Mesh],
    settings: Settings,
) -> Result<(Animation, Relaxed), SceneError> {
    let animation = Animation::new(model, settings)?;
    let mut frame = PosedScene::default();
    animation.pose(0, &mut frame)?;
    let parts = frame.parts.iter().flat_map(|p| p.positions.iter());
    let (min, max) = parts
        .chain(surfaces.iter().flat_map(|s| s.positions.iter()))
        .fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
    let view = if min.x <= max.x {
        fit_view(min, max)
    } else {
        fit_view(Vec3::ZERO, Vec3::ZERO)
    };
    Ok((
        animation,
        Relaxed {
            lengths: frame.muscles.iter().map(|m| m.length).collect(),
            view,
        },
    ))
}

/// Poses `frame` of `model` at `settings` into `posed`, keeping the animation in `slot` when its
/// depth still fits (only settings change) and building it anew otherwise; returns the relaxed
/// frame's measurements when it built.
fn pose_frame(
    slot: &mut Option<Animation>,
    model: &Model,
    surfaces: &[Mesh],
    settings: Settings,
    frame: u32,
    posed: &mut PosedScene,
) -> Result<Option<Relaxed>, SceneError> {
    let (mut animation, rebuilt) = match slot.take() {
        Some(a) if a.settings().depth == settings.depth => (a, None),
        _ => {
            let (a, relaxed) = build(model, surfaces, settings)?;
            (a, Some(relaxed))
        }
    };
    let result = animation
        .set_settings(settings)
        .and_then(|()| animation.pose(frame as usize, posed));
    *slot = Some(animation);
    result.map(|()| rebuilt)
}

impl Viewer {
    /// A viewer showing the default preset; nothing is drawn until parameters arrive.
    pub fn new(width: u32, height: u32) -> Viewer {
        let model = preset_model("fusiform").expect("the fusiform preset is valid");
        Viewer {
            renderer: Renderer::new(width, height),
            thumbnails: Renderer::new(1, 1),
            model,
            surfaces: Vec::new(),
            animation: None,
            posed: PosedScene::default(),
            thumbnail_animation: None,
            thumbnail_posed: PosedScene::default(),
            relaxed: Relaxed::default(),
            params: None,
            settings: RenderSettings::default(),
            light_markers: true,
            mesh_units: None,
        }
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        self.renderer.resize(width, height);
    }

    /// Whether lights are drawn as small markers (the page shows them so they can be dragged).
    pub fn set_light_markers(&mut self, shown: bool) {
        self.light_markers = shown;
        self.settings.show_lights = shown;
    }

    /// Switches to a built-in preset by id.
    pub fn use_preset(&mut self, id: &str) -> Result<ModelSummary, LoadError> {
        let model = preset_model(id)?;
        self.show_model(model, Vec::new(), None)
    }

    /// Opens a model file: a Myomorph model (JSON), or meshes (OBJ, glTF, GLB) where each closed
    /// object becomes a `mesh` muscle (morphed to its first glTF morph target if it has one) and
    /// open ones are shown as surfaces. Mesh coordinates are read in `units` (a Myomorph model
    /// says its own). The current model stays on any error.
    pub fn load_file(
        &mut self,
        name: &str,
        bytes: &[u8],
        units: MeshUnits,
    ) -> Result<ModelSummary, LoadError> {
        let format = import::detect(name, bytes);
        if format == Format::MyomorphJson {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| LoadError(format!("{name}: not UTF-8 text ({e})")))?;
            let model = Model::from_json(text).map_err(|e| LoadError(format!("{name}: {e}")))?;
            return self.show_model(model, Vec::new(), None);
        }
        let mut imported = import::load(name, bytes).map_err(|e| LoadError(e.to_string()))?;
        let units = units.resolve(format, &imported);
        imported.scale(units.metres().unwrap_or(1.0));
        let mut muscles = Vec::new();
        let mut open = Mesh::default();
        let mut open_objects = Vec::new();
        for object in imported.objects {
            if !object.closed {
                open.append(&object.mesh);
                open_objects.push(object.mesh);
                continue;
            }
            let muscle = match object.contracted {
                Some(contracted) => {
                    let target = Mesh {
                        positions: contracted,
                        triangles: object.mesh.triangles.clone(),
                    };
                    Muscle::from_mesh_pair(&object.name, object.mesh, target)
                }
                None => Muscle::from_mesh(&object.name, object.mesh, None),
            };
            muscles.push(
                muscle
                    .map_err(|e| LoadError(format!("{name}, object \"{}\": {e}", object.name)))?,
            );
        }
        // Open groups often close up together (a cube written as six faces): then they are one muscle.
        let mut surfaces = Vec::new();
        if !open_objects.is_empty() {
            match Muscle::from_mesh(file_stem(name), open.welded(), None) {
                Ok(muscle) => muscles.push(muscle),
                Err(_) => surfaces = open_objects,
            }
        }
        self.show_model(
            Model::from_muscles(file_stem(name), muscles),
            surfaces,
            Some(units),
        )
    }

    /// Gives the current single-mesh model a contracted shape (OBJ, glTF or GLB; its objects are
    /// taken together as one mesh, in the unit the relaxed mesh was read in), morphed to over
    /// the frames.
    pub fn load_contracted(&mut self, name: &str, bytes: &[u8]) -> Result<ModelSummary, LoadError> {
        let relaxed = match self.model.muscles.as_slice() {
            [Muscle { shape: MuscleShape::Mesh(m), .. }] if self.surfaces.is_empty() => m.mesh.clone(),
            _ => {
                return Err(LoadError(format!(
                    "{name}: a contracted shape can only be given to a model opened from a file with one closed mesh"
                )))
            }
        };
        let units = self.mesh_units.unwrap_or(MeshUnits::Metres);
        let mut imported = import::load(name, bytes).map_err(|e| LoadError(e.to_string()))?;
        imported.scale(units.metres().unwrap_or(1.0));
        let mut contracted = Mesh::default();
        for object in &imported.objects {
            contracted.append(&object.mesh);
        }
        let muscle_name = self.model.muscles[0].name.clone();
        let muscle = Muscle::from_mesh_pair(&muscle_name, relaxed, contracted.welded())
            .map_err(|e| LoadError(format!("{name}: {e}")))?;
        let model_name = self.model.name.clone();
        self.show_model(
            Model::from_muscles(&model_name, vec![muscle]),
            Vec::new(),
            Some(units),
        )
    }

    /// Makes `model` current if an animation of it can be built with the current parameters.
    fn show_model(
        &mut self,
        model: Model,
        surfaces: Vec<Mesh>,
        mesh_units: Option<MeshUnits>,
    ) -> Result<ModelSummary, LoadError> {
        if let Some(params) = &self.params {
            let (animation, relaxed) = build(&model, &surfaces, params.animation_settings())
                .map_err(|e| LoadError(e.to_string()))?;
            let mut posed = PosedScene::default();
            animation
                .pose(params.frame as usize, &mut posed)
                .map_err(|e| LoadError(e.to_string()))?;
            self.animation = Some(animation);
            self.relaxed = relaxed;
            self.posed = posed;
        } else {
            let settings = Settings {
                depth: 0,
                ..Settings::default()
            };
            let (_, relaxed) =
                build(&model, &surfaces, settings).map_err(|e| LoadError(e.to_string()))?;
            self.relaxed = relaxed;
            self.animation = None;
        }
        self.thumbnail_animation = None;
        self.model = model;
        self.surfaces = surfaces;
        self.mesh_units = mesh_units;
        Ok(self.summary())
    }

    pub fn summary(&self) -> ModelSummary {
        ModelSummary {
            name: self.model.name.clone(),
            muscles: self.model.muscles.len(),
            surfaces: self.surfaces.len(),
            triangles: self.triangle_count(),
            view: self.relaxed.view,
            units: self.mesh_units.map(MeshUnits::name),
        }
    }

    /// Takes the page's parameters whole and redoes only what they change; on error the previous
    /// parameters and pose stay.
    pub fn set_params(&mut self, params: ViewParams) -> Result<(), ParamError> {
        params.validate()?;
        let scene_error = |e: SceneError| ParamError {
            name: "model",
            message: e.to_string(),
        };
        let settings = params.animation_settings();
        let reposition = match (&self.animation, &self.params) {
            (Some(animation), Some(old)) => {
                *animation.settings() != settings || old.frame != params.frame
            }
            _ => true,
        };
        if reposition {
            let rebuilt = pose_frame(
                &mut self.animation,
                &self.model,
                &self.surfaces,
                settings,
                params.frame,
                &mut self.posed,
            )
            .map_err(scene_error)?;
            if let Some(relaxed) = rebuilt {
                self.relaxed = relaxed;
            }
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
            show_lights: self.light_markers,
            ..RenderSettings::default()
        };
        self.params = Some(params);
        Ok(())
    }

    pub fn render(&mut self) {
        let Some(params) = &self.params else { return };
        let drawables = drawables(&self.posed.parts, &self.surfaces);
        self.renderer
            .render(&drawables, &params.camera(), &self.settings);
    }

    /// Renders without antialiasing whatever the parameters say: the page shows such a preview
    /// while the user drags or plays, when a full frame would take too long, then refines.
    pub fn render_preview(&mut self) {
        let antialias = std::mem::replace(&mut self.settings.antialias, false);
        self.render();
        self.settings.antialias = antialias;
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
        let settings = Settings {
            depth: params.depth.min(THUMBNAIL_MAX_DEPTH),
            ..params.animation_settings()
        };
        if frame as usize >= settings.frames {
            return Err(ParamError {
                name: "frame",
                message: format!(
                    "frame {frame} is past the last frame {}",
                    settings.frames - 1
                ),
            });
        }
        let scene_error = |e: SceneError| ParamError {
            name: "model",
            message: e.to_string(),
        };
        pose_frame(
            &mut self.thumbnail_animation,
            &self.model,
            &self.surfaces,
            settings,
            frame,
            &mut self.thumbnail_posed,
        )
        .map_err(scene_error)?;
        self.thumbnails.resize(width, height);
        let render = RenderSettings {
            show_lights: false,
            antialias: false,
            wireframe: false,
            ..self.settings.clone()
        };
        self.thumbnails.render(
            &drawables(&self.thumbnail_posed.parts, &self.surfaces),
            &params.camera(),
            &render,
        );
        Ok(())
    }

    pub fn thumbnail(&self) -> &Renderer {
        &self.thumbnails
    }

    /// The view-projection matrix of the parameters in force at the current size, which
    /// [`Viewer::project`] and [`Viewer::unproject`] use; `None` before the first parameters.
    pub fn view_projection(&self) -> Option<Mat4> {
        let params = self.params.as_ref()?;
        let (w, h) = self.size();
        Some(params.camera().view_projection(w / h))
    }

    /// Where a world point lands on screen: pixel x, y and a depth for [`Viewer::unproject`];
    /// `None` behind the camera.
    pub fn project(&self, world: Vec3) -> Option<Vec3> {
        let (w, h) = self.size();
        let clip = self.view_projection()? * world.extend(1.0);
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
        let (w, h) = self.size();
        let inverse = self.view_projection()?.inverse();
        let ndc = Vec3::new(x / w * 2.0 - 1.0, 1.0 - y / h * 2.0, depth);
        let p = inverse * ndc.extend(1.0);
        (p.w != 0.0).then(|| p.truncate() / p.w)
    }

    fn size(&self) -> (f32, f32) {
        let fb = self.renderer.framebuffer();
        (fb.width() as f32, fb.height() as f32)
    }

    pub fn readouts(&self) -> Vec<MuscleReadout> {
        self.posed
            .muscles
            .iter()
            .zip(&self.model.muscles)
            .zip(&self.relaxed.lengths)
            .map(|((r, muscle), &relaxed_length)| MuscleReadout {
                name: r.name.clone(),
                length: r.length,
                relaxed_length,
                volume: r.volume,
                relaxed_volume: r.relaxed_volume,
                force: r.force,
                max_force: muscle.force.max_force,
                fibre_length: r.normalised_fibre_length,
                activation: r.activation,
            })
            .collect()
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    pub fn triangle_count(&self) -> usize {
        self.posed.triangle_count()
            + self
                .surfaces
                .iter()
                .map(|s| s.triangles.len())
                .sum::<usize>()
    }
}

fn preset_model(id: &str) -> Result<Model, LoadError> {
    let text = presets::get(id).ok_or_else(|| {
        LoadError(format!(
            "unknown preset \"{id}\"; the presets are {}",
            presets::IDS.join(", ")
        ))
    })?;
    Model::from_json(text).map_err(|e| LoadError(format!("preset {id}: {e}")))
}

/// Colour of uploaded open surfaces: a neutral tissue grey.
const SURFACE_COLOUR: Vec3 = Vec3::new(0.55, 0.52, 0.5);

fn drawables<'a>(parts: &'a [PosedPart], surfaces: &'a [Mesh]) -> Vec<Drawable<'a>> {
    parts
        .iter()
        .map(|part| Drawable {
            material: match part.kind {
                PartKind::Belly => MUSCLE_MATERIAL,
                PartKind::Tendon => TENDON_MATERIAL,
                PartKind::Bone => BONE_MATERIAL,
            },
            ..Drawable::from_part(part)
        })
        .chain(surfaces.iter().map(|mesh| Drawable {
            material: BONE_MATERIAL,
            closed: false,
            ..Drawable::from_mesh(mesh, SURFACE_COLOUR)
        }))
        .collect()
}

/// A file name without its folder and extension, as a model name.
fn file_stem(name: &str) -> &str {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    base.rsplit_once('.')
        .map_or(base, |(stem, _)| if stem.is_empty() { base } else { stem })
}
