//! Myomorph's core: muscle models and their contraction, meshes, morphing and a software
//! rasterizer. Plain Rust with no knowledge of the web; the wasm crate and the command-line tool
//! are thin layers over it.
//!
//! The modules follow the pipeline: model → contraction → mesh → morph → camera → clip → raster
//! → shade → framebuffer.

pub mod contraction;
pub mod import;
pub mod mesh;
pub mod scene;
