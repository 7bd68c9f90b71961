//! Where `myomorph render` gets its meshes. A source poses its parts for a contraction state;
//! presets and model files will be further sources beside the default fusiform.

use myomorph_core::scene::{ContractionState, Fusiform, Part};

pub trait SceneSource {
    /// A short name for messages.
    fn name(&self) -> &str;
    /// The posed parts at subdivision `depth` in contraction `state`.
    fn parts(&self, depth: u32, state: &ContractionState) -> Vec<Part>;
}

/// The default fusiform muscle with its two tendons.
pub struct DefaultFusiform(pub Fusiform);

impl SceneSource for DefaultFusiform {
    fn name(&self) -> &str {
        "default fusiform"
    }

    fn parts(&self, depth: u32, state: &ContractionState) -> Vec<Part> {
        self.0.parts(depth, state)
    }
}
