//! Morphing: frames as linear blends V(t) = (1 − t)·V0 + t·V1 of a relaxed and a final mesh.
//!
//! This is the original method, kept for comparison with exact frames: blending does not keep
//! volume (a test reports how far it drifts).

use glam::Vec3;

/// Writes (1 − t)·from + t·to into `out`, vertex by vertex.
pub fn blend(from: &[Vec3], to: &[Vec3], t: f32, out: &mut [Vec3]) {
    for ((o, &a), &b) in out.iter_mut().zip(from).zip(to) {
        *o = a + (b - a) * t;
    }
}
