//! A posed scene: the meshes of one frame of a contraction, ready for the renderer.
//!
//! World space is in metres, y up. A fusiform muscle lies along +x from its origin to its
//! insertion, so the default camera (looking along −z) sees it side-on.

use glam::{Mat3, Vec3};

use crate::contraction::BellyShape;
use crate::mesh::Mesh;

/// What a part of the scene is; the renderer colours and the page describes parts by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartKind {
    Belly,
    Tendon,
    Bone,
}

/// One closed mesh of the scene, in world space.
#[derive(Clone, Debug)]
pub struct Part {
    pub kind: PartKind,
    /// Linear RGB in [0, 1].
    pub colour: Vec3,
    pub mesh: Mesh,
    /// Unit direction of the muscle fibres, for striation; zero for bones.
    pub fibre_axis: Vec3,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContractionKind {
    Isotonic,
    Isometric,
}

/// How far a contraction has gone: `degree` is the isotonic degree or the isometric tension,
/// both in [0, 1]; `bulge` is the isometric k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContractionState {
    pub kind: ContractionKind,
    pub degree: f64,
    pub bulge: f64,
}

impl ContractionState {
    pub const RELAXED: ContractionState =
        ContractionState { kind: ContractionKind::Isotonic, degree: 0.0, bulge: 1.5 };
}

/// A single-belly muscle with a tendon at each end, fixed at its origin.
#[derive(Clone, Debug, PartialEq)]
pub struct Fusiform {
    pub origin: Vec3,
    pub relaxed: BellyShape,
    /// Length of each tendon, kept through any contraction.
    pub tendon_length: f64,
    pub tendon_radius: f64,
    /// Largest isotonic shortening, as a fraction of the relaxed belly length.
    pub max_shortening: f64,
    pub belly_colour: Vec3,
    pub tendon_colour: Vec3,
}

impl Default for Fusiform {
    /// The report's belly (a = 1.5, b = 1, c = 5) at a hundredth of the size: a 10 cm belly.
    fn default() -> Self {
        Fusiform {
            origin: Vec3::new(-0.07, 0.0, 0.0),
            relaxed: BellyShape { a: 0.015, b: 0.010, c: 0.050 },
            tendon_length: 0.02,
            tendon_radius: 0.0025,
            max_shortening: 0.3,
            belly_colour: Vec3::new(0.58, 0.08, 0.07),
            tendon_colour: Vec3::new(0.82, 0.78, 0.68),
        }
    }
}

/// Local belly axes → world: the belly's long axis (z) along world x, its width a along world y
/// (seen side-on) and its thickness b along world z. A cyclic permutation, so winding is kept.
const BELLY_TO_WORLD: Mat3 = Mat3::from_cols(Vec3::Y, Vec3::Z, Vec3::X);

impl Fusiform {
    /// The belly's shape in a given contraction state.
    pub fn belly(&self, state: &ContractionState) -> BellyShape {
        let degree = state.degree.clamp(0.0, 1.0);
        match state.kind {
            ContractionKind::Isotonic => {
                self.relaxed.isotonic(self.relaxed.length() * (1.0 - self.max_shortening * degree))
            }
            ContractionKind::Isometric => self.relaxed.isometric(degree, state.bulge),
        }
    }

    /// Where the insertion sits: origin + tendon + belly + tendon along +x.
    pub fn insertion(&self, state: &ContractionState) -> Vec3 {
        let length = 2.0 * self.tendon_length + self.belly(state).length();
        self.origin + Vec3::X * length as f32
    }

    /// The posed parts: belly (subdivision `depth`) and its two tendons.
    pub fn parts(&self, depth: u32, state: &ContractionState) -> Vec<Part> {
        let belly = self.belly(state);
        let centre = self.origin + Vec3::X * (self.tendon_length + belly.c) as f32;
        let mut belly_mesh = Mesh::ellipsoid(depth, belly.a as f32, belly.b as f32, belly.c as f32);
        for p in &mut belly_mesh.positions {
            *p = centre + BELLY_TO_WORLD * *p;
        }
        // Each tendon reaches from its attachment a little into the belly so no gap opens at the
        // belly's pointed ends; its visible length is the tendon length.
        let overlap = (0.25 * belly.c) as f32;
        let insertion = self.insertion(state);
        let tendons = [
            (self.origin, self.origin + Vec3::X * (self.tendon_length as f32 + overlap)),
            (insertion - Vec3::X * (self.tendon_length as f32 + overlap), insertion),
        ];
        let mut parts = vec![Part {
            kind: PartKind::Belly,
            colour: self.belly_colour,
            mesh: belly_mesh,
            fibre_axis: Vec3::X,
        }];
        for (from, to) in tendons {
            parts.push(Part {
                kind: PartKind::Tendon,
                colour: self.tendon_colour,
                mesh: Mesh::capsule_between(from, to, self.tendon_radius as f32, depth.clamp(2, 4)),
                fibre_axis: Vec3::X,
            });
        }
        parts
    }
}

impl Mesh {
    /// A closed, rounded rod from `from` to `to`: a subdivided sphere stretched along the segment,
    /// flattened at neither end so it joins whatever it touches without cracks.
    pub fn capsule_between(from: Vec3, to: Vec3, radius: f32, depth: u32) -> Mesh {
        let half = (to - from).length() * 0.5;
        let mut mesh = Mesh::ellipsoid(depth, radius, radius, half.max(radius));
        let axis = (to - from).normalize_or(Vec3::X);
        let rotation = glam::Quat::from_rotation_arc(Vec3::Z, axis);
        let centre = (from + to) * 0.5;
        for p in &mut mesh.positions {
            *p = centre + rotation * *p;
        }
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotonic_contraction_moves_the_insertion_but_keeps_tendon_length() {
        let muscle = Fusiform::default();
        let relaxed = muscle.insertion(&ContractionState::RELAXED);
        let full = ContractionState { degree: 1.0, ..ContractionState::RELAXED };
        let contracted = muscle.insertion(&full);
        let shortening = (relaxed.x - contracted.x) as f64;
        assert!((shortening - 0.3 * muscle.relaxed.length()).abs() < 1e-6, "shortened by {shortening}");
    }

    #[test]
    fn belly_parts_are_closed_and_keep_volume() {
        let muscle = Fusiform::default();
        let v0 = muscle.relaxed.volume();
        for degree in [0.0, 0.5, 1.0] {
            let state = ContractionState { degree, ..ContractionState::RELAXED };
            let parts = muscle.parts(4, &state);
            assert_eq!(parts.len(), 3);
            for part in &parts {
                part.mesh.check_closed().unwrap();
            }
            assert!((muscle.belly(&state).volume() - v0).abs() / v0 < 1e-9);
        }
    }
}
