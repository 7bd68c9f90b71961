//! The parameters the page and the command line send: their types, their validation, and what
//! they mean for the animation, the camera and the renderer.
//!
//! [`ViewParams`] holds everything a link can say about the view, named as in the link. The
//! page sends it whole, as JSON; the ranges it is checked against are `limits`, the ones the
//! page clamps a link to.

use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::Deserialize;

use crate::camera::{Camera, Projection};
use crate::contraction::ContractionKind;
use crate::detail::Detail;
use crate::framebuffer::linear_from_srgb;
use crate::limits::{
    Range, AMBIENT, BULGE, DEFAULT_DURATION, DEGREE, DISTANCE, DURATION, INTENSITY, MAX_DEPTH,
    MAX_FRAMES, MAX_LIGHTS, MIN_FRAMES,
};
use crate::render::RenderSettings;
use crate::scene::{FrameMode, SceneError, Settings};
use crate::shade::{Light, Shading};

/// Vertical field of view of the page's camera.
pub const FOV_Y_DEGREES: f32 = 40.0;

/// How in-between frames are made, as the link names it.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ModeParam {
    /// Every frame from the contraction law.
    Exact,
    /// Every frame a blend of the relaxed and final ones.
    Morph,
}

/// The shading mode, as the link names it.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ShadingParam {
    /// One colour per triangle.
    Flat,
    /// Light per vertex, interpolated.
    Gouraud,
    /// Light per sample.
    Phong,
}

/// The kind of contraction, as the link names it.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ContractionKindParam {
    /// The muscle shortens.
    Isotonic,
    /// The muscle holds its length and its tension rises.
    Isometric,
}

/// One point light, as the link gives it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LightParam {
    /// World position (m).
    pub position: [f32; 3],
    /// I_l.
    pub intensity: f32,
    /// sRGB colour as 0xRRGGBB.
    pub colour: u32,
}

/// Everything the page can set, named as in the link.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViewParams {
    /// Isotonic or isometric.
    #[serde(rename = "type")]
    pub kind: ContractionKindParam,
    /// The degree or tension reached at the last frame, in [`DEGREE`].
    pub degree: f64,
    /// The isometric bulge control, in [`BULGE`].
    pub k: f64,
    /// Frames in the contraction.
    pub frames: u32,
    /// The frame shown, from 0.
    pub frame: u32,
    /// How in-between frames are made.
    pub mode: ModeParam,
    /// The shading mode.
    pub shading: ShadingParam,
    /// Subdivision depth of the bellies: with `detail` auto, the deepest a part is drawn at.
    pub depth: u32,
    /// Whether each part's depth follows its size on screen (auto) or is `depth` (fixed);
    /// parameter sets from before it existed get auto.
    #[serde(default)]
    pub detail: Detail,
    /// Antialiasing.
    pub aa: bool,
    /// Stripes along the fibres.
    pub striation: bool,
    /// The wireframe over the shading.
    pub wire: bool,
    /// yaw°, pitch°, distance (m), target x, y, z (m).
    pub cam: [f32; 6],
    /// Model translation (m).
    pub pos: [f32; 3],
    /// Model rotation about x, y, z (degrees).
    pub rot: [f32; 3],
    /// Ambient intensity I_a.
    pub ambient: f32,
    /// The point lights, at most [`MAX_LIGHTS`].
    pub lights: Vec<LightParam>,
    /// The selected part, by name: drawn tinted.
    #[serde(default)]
    pub selection: Option<String>,
    /// Parts not drawn (so not picked either), by name.
    #[serde(default)]
    pub hidden: Vec<String>,
    /// Seconds the contraction takes from the first frame to the last, in [`DURATION`]; 0 is
    /// quasi-static. Parameter sets from before it existed get the default.
    #[serde(default = "default_duration")]
    pub duration: f64,
}

fn default_duration() -> f64 {
    DEFAULT_DURATION
}

/// A parameter the viewer cannot use, with the reason; the page shows it to the user.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// The JSON is not a set of parameters: a syntax error, or a field missing, unknown or of
    /// the wrong type (serde's message names it).
    Json(String),
    /// A number outside its range.
    OutOfRange {
        /// The parameter, as the link names it.
        name: &'static str,
        /// What was given.
        value: f64,
        /// What is allowed.
        range: Range,
    },
    /// A number that is infinite or not a number.
    NotFinite {
        /// The parameter, as the link names it.
        name: &'static str,
        /// What was given.
        value: f32,
    },
    /// More lights than a scene has.
    TooManyLights {
        /// How many were given.
        count: usize,
    },
    /// A light colour wider than 0xRRGGBB.
    LightColour {
        /// What was given.
        colour: u32,
    },
    /// The model cannot take the shape these parameters ask of it.
    Scene(SceneError),
    /// A thumbnail was asked for before any parameters arrived.
    NoParams,
    /// A thumbnail of a frame past the last.
    PastLastFrame {
        /// The frame asked for.
        frame: u32,
        /// How many frames there are.
        frames: u32,
    },
}

impl ParamError {
    /// The parameter at fault, as the link names it.
    pub fn name(&self) -> &'static str {
        match self {
            ParamError::Json(_) => "params",
            ParamError::OutOfRange { name, .. } | ParamError::NotFinite { name, .. } => name,
            ParamError::TooManyLights { .. } | ParamError::LightColour { .. } => "lights",
            ParamError::Scene(_) => "model",
            ParamError::NoParams | ParamError::PastLastFrame { .. } => "frame",
        }
    }
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: ", self.name())?;
        match self {
            ParamError::Json(message) => f.write_str(message),
            ParamError::OutOfRange { value, range, .. } => {
                write!(f, "must be in [{}, {}], got {value}", range.min, range.max)
            }
            ParamError::NotFinite { value, .. } => write!(f, "must be finite, got {value}"),
            ParamError::TooManyLights { count } => {
                write!(f, "at most {MAX_LIGHTS} lights, got {count}")
            }
            ParamError::LightColour { colour } => write!(f, "colour {colour:#x} is not RRGGBB"),
            ParamError::Scene(e) => e.fmt(f),
            ParamError::NoParams => f.write_str("no parameters set yet"),
            ParamError::PastLastFrame { frame, frames } => {
                write!(f, "frame {frame} is past the last frame {}", frames - 1)
            }
        }
    }
}

impl std::error::Error for ParamError {}

impl From<SceneError> for ParamError {
    fn from(e: SceneError) -> ParamError {
        ParamError::Scene(e)
    }
}

fn check_range(name: &'static str, value: f64, range: Range) -> Result<(), ParamError> {
    match range.contains(value) {
        true => Ok(()),
        false => Err(ParamError::OutOfRange { name, value, range }),
    }
}

fn check_finite(name: &'static str, values: &[f32]) -> Result<(), ParamError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(ParamError::NotFinite { name, value }),
        None => Ok(()),
    }
}

/// A count's range, for the range checks.
fn count_range(min: usize, max: usize) -> Range {
    Range {
        min: min as f64,
        max: max as f64,
    }
}

impl ViewParams {
    /// Parses the page's JSON; a syntax error or unknown field names its place.
    pub fn from_json(json: &str) -> Result<ViewParams, ParamError> {
        let params: ViewParams =
            serde_json::from_str(json).map_err(|e| ParamError::Json(e.to_string()))?;
        params.validate()?;
        Ok(params)
    }

    /// Checks every parameter against its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("degree", self.degree, DEGREE)?;
        check_range("k", self.k, BULGE)?;
        let frames = count_range(MIN_FRAMES, MAX_FRAMES);
        check_range("frames", self.frames as f64, frames)?;
        let frame = count_range(0, self.frames as usize - 1);
        check_range("frame", self.frame as f64, frame)?;
        check_range(
            "depth",
            self.depth as f64,
            count_range(0, MAX_DEPTH as usize),
        )?;
        check_range("ambient", self.ambient as f64, AMBIENT)?;
        check_range("duration", self.duration, DURATION)?;
        check_finite("cam", &self.cam)?;
        check_range("cam", self.cam[2] as f64, DISTANCE)?;
        check_finite("pos", &self.pos)?;
        check_finite("rot", &self.rot)?;
        if self.lights.len() > MAX_LIGHTS {
            return Err(ParamError::TooManyLights {
                count: self.lights.len(),
            });
        }
        for light in &self.lights {
            check_finite("lights", &light.position)?;
            check_range("lights", light.intensity as f64, INTENSITY)?;
            if light.colour > 0xFF_FFFF {
                return Err(ParamError::LightColour {
                    colour: light.colour,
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
            duration: self.duration,
        }
    }

    /// The orbiting camera the `cam` parameter describes.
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

    /// The model's placement: rotation about x, y, z in turn, then translation.
    pub fn model_transform(&self) -> Mat4 {
        let [rx, ry, rz] = self.rot.map(f32::to_radians);
        Mat4::from_rotation_translation(
            Quat::from_euler(EulerRot::XYZ, rx, ry, rz),
            Vec3::from(self.pos),
        )
    }

    /// How the renderer draws these parameters; the lights are drawn as markers when
    /// `light_markers` says so.
    pub fn render_settings(&self, light_markers: bool) -> RenderSettings {
        RenderSettings {
            shading: match self.shading {
                ShadingParam::Flat => Shading::Flat,
                ShadingParam::Gouraud => Shading::Gouraud,
                ShadingParam::Phong => Shading::Phong,
            },
            ambient: self.ambient,
            lights: self
                .lights
                .iter()
                .map(|l| Light {
                    position: Vec3::from(l.position),
                    colour: rgb_to_linear(l.colour),
                    intensity: l.intensity,
                    falloff: false,
                })
                .collect(),
            antialias: self.aa,
            wireframe: self.wire,
            striation: self.striation,
            model: self.model_transform(),
            show_lights: light_markers,
            ..RenderSettings::default()
        }
    }
}

/// 0xRRGGBB sRGB to linear RGB.
pub fn rgb_to_linear(rgb: u32) -> Vec3 {
    let channel = |shift: u32| linear_from_srgb(((rgb >> shift) & 0xFF) as f64 / 255.0) as f32;
    Vec3::new(channel(16), channel(8), channel(0))
}
