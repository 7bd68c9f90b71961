//! Myomorph's core: muscle models and their contraction, meshes, morphing and a software
//! rasterizer. Plain Rust with no knowledge of the web; the wasm crate and the command-line tool
//! are thin layers over it.
//!
//! The modules follow the pipeline: model → contraction → mesh → morph → camera → clip → raster
//! → shade → framebuffer; `render` runs the rendering stages in order.

pub mod bench_scenes;
pub mod camera;
pub mod curve;
pub mod clip;
pub mod contraction;
pub mod fixed;
pub mod force;
pub mod framebuffer;
pub mod import;
pub mod mesh;
pub mod model;
pub mod morph;
pub mod muscle;
pub mod posed;
pub mod presets;
pub mod raster;
pub mod reference_scenes;
pub mod render;
pub mod scene;
pub mod shade;
pub mod simd;
pub mod viewer;

/// Re-exported so the wasm and command-line crates use the same vector types.
pub use glam;
