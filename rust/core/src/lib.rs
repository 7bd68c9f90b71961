//! Myomorph's core: muscle models and their contraction, meshes, morphing and a software
//! rasterizer. Plain Rust with no knowledge of the web; the wasm crate and the command-line tool
//! are thin layers over it.
//!
//! The modules follow the pipeline, and each imports only modules before it:
//!
//! - the model: `limits` (every range and default), `mesh`, `volume` (what several meshes
//!   enclose together), `curve` (a path's Bézier and its wrap), `model` (the file format and the
//!   kinds' parameters), `import` (OBJ and glTF), `presets`;
//! - the laws: `contraction` (the belly's shape), `force` (Hill-type force, force-velocity,
//!   activation dynamics), `arm26` (OpenSim's arm26, the arm's reference);
//! - posing: `posed` (posed geometry), `morph`, `muscle` (each kind's rig), `mechanics` (what a
//!   pose means for fibres, forces and moments), `scene` (the animation that drives the rigs
//!   frame by frame, and its readouts);
//! - rendering: `camera` → `clip` → `raster` → `shade` → `framebuffer`, with `render` running
//!   the stages in order;
//! - the session: `params` (what the page and the command line send), `open` (a file into a
//!   model) and `session` (one viewing session).
//!
//! The modules are private; what a caller may use is re-exported here. The benchmark and
//! reference scenes are behind the `scenes` feature, which the shipped wasm builds leave out.

#![warn(missing_docs)]

mod arm26;
mod camera;
mod clip;
mod contraction;
mod curve;
mod detail;
mod fixed;
mod force;
mod framebuffer;
mod import;
mod limits;
mod marks;
mod mechanics;
mod mesh;
mod model;
mod morph;
mod muscle;
mod open;
mod params;
mod parts;
mod posed;
mod presets;
mod raster;
mod render;
mod scene;
mod session;
mod shade;
mod simd;
mod volume;

#[cfg(feature = "scenes")]
mod bench_scenes;
#[cfg(feature = "scenes")]
mod reference_scenes;

pub use arm26::{
    arm26_muscle, Arm26Body, Arm26Muscle, ARM26_ELBOW_RANGE, ARM26_MUSCLES, ARM26_TABLE,
};
pub use camera::{ndc_to_pixel, pixel_to_ndc, Camera, Projection};
pub use contraction::{BellyShape, Contraction, ContractionKind};
pub use curve::{Curve, WrapCylinder};
pub use detail::{
    closest_on_triangle, edge_bound, Detail, Levels, ScreenScale, EDGE_PIXELS, ERROR_PIXELS,
};
pub use force::{
    activation_rate, force_length_curves, force_velocity, ramp_activation, CurvePoint, Fibres,
    ForceParams, MuscleForce,
};
pub use framebuffer::{Framebuffer, Rect, NO_PART};
pub use import::{
    detect_format, import_meshes, Format, GltfError, GltfInvalid, ImportError, ImportErrorKind,
    Imported, ImportedObject, MeshUnits, ObjError, MAX_FACE_CORNERS, MAX_VERTICES,
};
pub use limits::{
    DefaultLight, Lights, Limits, Max, Range, Setting, AMBIENT, BULGE, DEFAULT_AMBIENT,
    DEFAULT_BULGE, DEFAULT_DEGREE, DEFAULT_DEPTH, DEFAULT_DURATION, DEFAULT_FRAMES, DEFAULT_LIGHT,
    DEFAULT_SPEED, DEGREE, DISTANCE, DURATION, INTENSITY, MAX_DEPTH, MAX_DIMENSION, MAX_FILE_BYTES,
    MAX_FRAMES, MAX_LIGHTS, MAX_MODEL_BYTES, MAX_TRIANGLES, MIN_FRAMES, PITCH, POSITION, SPEED,
};
pub use mechanics::{MomentCurve, MomentCurves, ReferenceCurve};
pub use mesh::{bounds_of, enclosed_volume, longest_edge, Mesh, TopologyError};
pub use model::{
    Attachment, Bellies, BellySize, Bone, ContractionParams, Cylinder, Ellipsoid, FixedEnd, Hinge,
    MeshError, MeshMuscle, Model, ModelError, Muscle, MusclePath, MuscleShape, Notes, PartNotes,
    Tendons,
};
pub use morph::{Correspondence, Morph, MorphError};
pub use open::LoadError;
pub use params::{
    rgb_to_linear, ContractionKindParam, LightParam, ModeParam, ParamError, ShadingParam,
    ViewParams, FOV_Y_DEGREES,
};
pub use parts::{PartInfo, PartRole};
pub use posed::{Owner, PartKind, PosedPart};
pub use presets::{preset_json, PRESET_IDS};
pub use render::{
    Drawable, GeometryKey, RenderSettings, RenderStats, Renderer, Rows, SelfOverlap,
    AA_SAMPLES_PER_AXIS,
};
pub use scene::{Animation, FrameMode, Joint, MuscleReadout, PosedScene, SceneError, Settings};
pub use session::{
    draft_factor, fit_view, force_length_samples, ModelSummary, Session, DRAFT_PIXELS,
    POSE_AHEAD_MAX_TRIANGLES, SMALLEST_FRAMED,
};
pub use shade::{Light, Material, Shading};

#[cfg(feature = "scenes")]
pub use bench_scenes::{bench_scenario, bench_scenarios, BenchScene};
#[cfg(feature = "scenes")]
pub use reference_scenes::{reference_scene, reference_scene_names, ReferenceScene};

/// Re-exported so the wasm and command-line crates use the same vector types.
pub use glam;
