//! Every range and default that a link, the page or the command line can set, written once.
//!
//! The core enforces these numbers, and `web/limits.json` carries them to the page: a test
//! (`tests/limits.rs`) writes that file from [`Limits::current`] and fails when the committed
//! copy is stale, so the TypeScript side never writes a limit of its own. The page's defaults
//! (what a link that does not name a parameter shows) are here for the same reason.

use serde::Serialize;

/// A closed range of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Range {
    /// The smallest value allowed.
    pub min: f64,
    /// The largest value allowed.
    pub max: f64,
}

impl Range {
    /// Whether `value` is a finite number in the range.
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && (self.min..=self.max).contains(&value)
    }
}

/// Fewest frames in a contraction: relaxed and final.
pub const MIN_FRAMES: usize = 2;
/// Most frames in a contraction: eight seconds at 30 frames per second.
pub const MAX_FRAMES: usize = 240;
/// Deepest subdivision the product offers: 12·4^7 = 196,608 triangles per belly.
pub const MAX_DEPTH: u32 = 7;
/// Most point lights in a scene.
pub const MAX_LIGHTS: usize = 8;
/// Largest output width or height in pixels. With 2×2 multisampling the samples' coordinates
/// stay within the rasterizer's fixed-point range.
pub const MAX_DIMENSION: u32 = 4096;
/// Largest mesh file (OBJ, glTF, GLB) Myomorph reads: the page refuses bigger ones before
/// reading them.
pub const MAX_FILE_BYTES: usize = 50 * 1024 * 1024;
/// Largest Myomorph model file: a model is muscles and a few small meshes, and the page should
/// not freeze on a wrong upload.
pub const MAX_MODEL_BYTES: usize = 32 << 20;
/// Most triangles an imported mesh file may hold.
pub const MAX_TRIANGLES: usize = 2_000_000;

/// Isotonic degree or isometric tension reached at the last frame.
pub const DEGREE: Range = Range { min: 0.0, max: 1.0 };
/// The isometric bulge control k.
pub const BULGE: Range = Range { min: 0.1, max: 4.0 };
/// Ambient light intensity I_a.
pub const AMBIENT: Range = Range { min: 0.0, max: 1.0 };
/// A point light's intensity I_l.
pub const INTENSITY: Range = Range {
    min: 0.0,
    max: 10.0,
};
/// The camera's distance from its target (m). A fitted view of the smallest model is about
/// 3 mm away, so the floor sits below that.
pub const DISTANCE: Range = Range {
    min: 0.001,
    max: 10_000.0,
};
/// The camera's pitch (degrees): short of straight up or down, where yaw would lose meaning.
pub const PITCH: Range = Range {
    min: -89.0,
    max: 89.0,
};
/// A model translation or light position coordinate (m): a mesh read in metres that was drawn
/// in millimetres is large.
pub const POSITION: Range = Range {
    min: -100_000.0,
    max: 100_000.0,
};
/// Playback speed, 1 being 30 frames per second.
pub const SPEED: Range = Range { min: 0.1, max: 4.0 };
/// How long the whole contraction takes (s), from which fibre velocities and activation follow;
/// 0 is quasi-static: no velocity, activation at once.
pub const DURATION: Range = Range {
    min: 0.0,
    max: 10.0,
};

/// The page's default degree or tension.
pub const DEFAULT_DEGREE: f64 = 0.0;
/// The page's default bulge control, also every muscle's default k.
pub const DEFAULT_BULGE: f64 = 1.5;
/// The page's default number of frames.
pub const DEFAULT_FRAMES: usize = 30;
/// The page's default subdivision depth.
pub const DEFAULT_DEPTH: u32 = 5;
/// The page's default ambient intensity.
pub const DEFAULT_AMBIENT: f64 = 0.15;
/// The page's default playback speed.
pub const DEFAULT_SPEED: f64 = 1.0;
/// The page's default contraction duration (s): an elbow flexion in a second.
pub const DEFAULT_DURATION: f64 = 1.0;
/// The page's default light: white, above and in front of the default model.
pub const DEFAULT_LIGHT: DefaultLight = DefaultLight {
    x: 0.12,
    y: 0.18,
    z: 0.3,
    intensity: 0.9,
    colour: "ffffff",
};

/// A light as the page's state holds it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DefaultLight {
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Position z (m).
    pub z: f64,
    /// Intensity I_l.
    pub intensity: f64,
    /// sRGB as six hex digits.
    pub colour: &'static str,
}

impl DefaultLight {
    /// The colour as 0xRRGGBB.
    pub fn rgb(&self) -> u32 {
        u32::from_str_radix(self.colour, 16).unwrap_or(0xFF_FFFF)
    }
}

/// A range with the page's default inside it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Setting {
    /// The smallest value allowed.
    pub min: f64,
    /// The largest value allowed.
    pub max: f64,
    /// What the page shows when a link does not say.
    pub default: f64,
}

impl Setting {
    fn new(range: Range, default: f64) -> Setting {
        Setting {
            min: range.min,
            max: range.max,
            default,
        }
    }
}

/// An upper bound alone.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Max {
    /// The largest value allowed.
    pub max: f64,
}

/// How many lights, and the default list.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Lights {
    /// The most lights a scene has.
    pub max: usize,
    /// The page's default lights.
    pub default: [DefaultLight; 1],
}

/// Every limit as `web/limits.json` holds it, in the order the file lists them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limits {
    /// Says where the file comes from.
    #[serde(rename = "$comment")]
    pub comment: &'static str,
    /// See [`DEGREE`].
    pub degree: Setting,
    /// See [`BULGE`].
    pub k: Setting,
    /// See [`MIN_FRAMES`].
    pub frames: Setting,
    /// See [`MAX_DEPTH`].
    pub depth: Setting,
    /// See [`AMBIENT`].
    pub ambient: Setting,
    /// See [`INTENSITY`].
    pub intensity: Range,
    /// See [`MAX_LIGHTS`].
    pub lights: Lights,
    /// See [`DISTANCE`].
    pub distance: Range,
    /// See [`PITCH`].
    pub pitch: Range,
    /// See [`POSITION`].
    pub position: Range,
    /// See [`SPEED`].
    pub speed: Setting,
    /// See [`DURATION`].
    pub duration: Setting,
    /// See [`MAX_DIMENSION`].
    #[serde(rename = "frameSize")]
    pub frame_size: Max,
    /// See [`MAX_FILE_BYTES`].
    #[serde(rename = "fileBytes")]
    pub file_bytes: Max,
    /// See [`MAX_MODEL_BYTES`].
    #[serde(rename = "modelBytes")]
    pub model_bytes: Max,
    /// See [`MAX_TRIANGLES`].
    pub triangles: Max,
}

impl Limits {
    /// The limits this code enforces.
    pub fn current() -> Limits {
        Limits {
            comment: "Written by `cargo test -p myomorph-core --test limits` from rust/core/src/limits.rs: do not edit by hand. `MYOMORPH_UPDATE_LIMITS=1 cargo test -p myomorph-core --test limits` rewrites it; review the change like a reference image.",
            degree: Setting::new(DEGREE, DEFAULT_DEGREE),
            k: Setting::new(BULGE, DEFAULT_BULGE),
            frames: Setting {
                min: MIN_FRAMES as f64,
                max: MAX_FRAMES as f64,
                default: DEFAULT_FRAMES as f64,
            },
            depth: Setting {
                min: 0.0,
                max: MAX_DEPTH as f64,
                default: DEFAULT_DEPTH as f64,
            },
            ambient: Setting::new(AMBIENT, DEFAULT_AMBIENT),
            intensity: INTENSITY,
            lights: Lights {
                max: MAX_LIGHTS,
                default: [DEFAULT_LIGHT],
            },
            distance: DISTANCE,
            pitch: PITCH,
            position: POSITION,
            speed: Setting::new(SPEED, DEFAULT_SPEED),
            duration: Setting::new(DURATION, DEFAULT_DURATION),
            frame_size: Max {
                max: MAX_DIMENSION as f64,
            },
            file_bytes: Max {
                max: MAX_FILE_BYTES as f64,
            },
            model_bytes: Max {
                max: MAX_MODEL_BYTES as f64,
            },
            triangles: Max {
                max: MAX_TRIANGLES as f64,
            },
        }
    }

    /// The limits as `web/limits.json` holds them: pretty JSON, ending with a newline.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }
}
