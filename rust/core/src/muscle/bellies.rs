//! `bellies`: several ellipsoidal bellies placed along a cubic Bézier from origin to insertion,
//! sized by a thickness profile (Scheepers et al.'s multi-belly muscles).
//!
//! The bellies share the span between the tendons equally: `count` bellies, each `overlap` times
//! its share long, so that neighbours merge into one smooth muscle. Each belly spans the chord
//! between the curve points at its two ends and keeps its own relaxed volume through
//! [`BellyShape::contracted`]; the muscle's volume, their sum, is kept because each is.

use glam::DVec3;

use crate::contraction::BellyShape;
use crate::curve::{belly_frame, Curve};
use crate::model::{Bellies, Muscle};
use crate::posed::{MuscleLengths, PartSpec, PosedPart};

use super::{
    belly_part, fibre_direction, path_lengths, pose_ellipsoid, pose_path, pose_tendons, profile_at,
    tendon_parts, Pose, PoseResult, Templates,
};

pub(crate) struct Rig {
    shape: Bellies,
    max_shortening: f64,
    pennation: f64,
    relaxed: Vec<BellyShape>,
    pub relaxed_lengths: MuscleLengths,
}

/// One belly's ends on the path, as arc lengths.
fn belly_ends(shape: &Bellies, tendon: f64, length: f64, i: usize) -> (f64, f64) {
    let n = shape.count as f64;
    let half = 0.5 * shape.overlap * length / n;
    let centre = if shape.count == 1 {
        0.5 * length
    } else {
        half + (length - 2.0 * half) * i as f64 / (n - 1.0)
    };
    (tendon + centre - half, tendon + centre + half)
}

fn chord(path: &Curve, ends: (f64, f64)) -> (DVec3, DVec3) {
    (path.point_at(ends.0), path.point_at(ends.1))
}

impl Rig {
    pub fn new(shape: &Bellies, muscle: &Muscle) -> PoseResult<Rig> {
        let (path, belly) = pose_path(&shape.path, &Pose::RELAXED, 0.0)?;
        let tendon = shape.path.tendons.origin_length;
        let relaxed = (0..shape.count)
            .map(|i| {
                let (a, b) = chord(&path, belly_ends(shape, tendon, belly, i));
                let size = profile_at(&shape.profile, (i as f64 + 0.5) / shape.count as f64);
                BellyShape {
                    a: 0.5 * shape.belly.width * size,
                    b: 0.5 * shape.belly.thickness * size,
                    c: 0.5 * (b - a).length(),
                }
            })
            .collect();
        Ok(Rig {
            shape: shape.clone(),
            max_shortening: muscle.contraction.max_shortening,
            pennation: muscle.force.pennation,
            relaxed,
            relaxed_lengths: MuscleLengths {
                path: path.length(),
                belly,
            },
        })
    }

    pub fn lengths(&self, pose: &Pose) -> PoseResult<MuscleLengths> {
        path_lengths(&self.shape.path, pose, self.max_shortening)
    }

    pub fn parts(&self, muscle: &Muscle, templates: &Templates) -> Vec<PartSpec> {
        let mut parts: Vec<PartSpec> = (0..self.shape.count)
            .map(|i| {
                belly_part(
                    format!("{} (belly {})", muscle.name, i + 1),
                    muscle,
                    templates,
                )
            })
            .collect();
        parts.extend(tendon_parts(muscle, &self.shape.path.tendons, templates));
        parts
    }

    pub fn pose(
        &self,
        pose: &Pose,
        templates: &Templates,
        parts: &mut [PosedPart],
    ) -> PoseResult<MuscleLengths> {
        let (path, length) = pose_path(&self.shape.path, pose, self.max_shortening)?;
        let tendons = &self.shape.path.tendons;
        if parts.len() < self.shape.count {
            return Err(format!(
                "{} parts for {} bellies",
                parts.len(),
                self.shape.count
            ));
        }
        let (bellies, rest) = parts.split_at_mut(self.shape.count);
        let mut overlap = 0.0;
        for (i, (part, relaxed)) in bellies.iter_mut().zip(&self.relaxed).enumerate() {
            let (a, b) = chord(
                &path,
                belly_ends(&self.shape, tendons.origin_length, length, i),
            );
            let span = (b - a).length();
            let axis = (b - a).normalize_or(DVec3::X);
            let belly = relaxed.contracted(span, &pose.contraction);
            let frame = belly_frame(axis, self.shape.belly.width_axis);
            part.template_map = Some(pose_ellipsoid(
                &templates.belly.positions,
                0.5 * (a + b),
                frame,
                &belly,
                &mut part.positions,
            ));
            part.fibre_axis = fibre_direction(frame, self.pennation);
            if i == 0 {
                overlap = 0.25 * belly.c;
            }
        }
        pose_tendons(
            &path,
            tendons,
            self.shape.belly.width_axis,
            overlap,
            templates,
            rest,
        );
        Ok(MuscleLengths {
            path: path.length(),
            belly: length,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::contraction::ContractionKind;
    use crate::model::Model;
    use crate::muscle::testing::Rigged;
    use crate::posed::PartKind;

    fn biceps(depth: u32) -> Rigged {
        Rigged::new(
            &Model::from_json(crate::presets::preset_json("biceps").unwrap()).unwrap(),
            depth,
        )
    }

    #[test]
    fn each_belly_keeps_its_own_volume() {
        let mut rigged = biceps(3);
        for contraction in [ContractionKind::Isotonic, ContractionKind::Isometric] {
            rigged.pose(contraction, 0.0);
            let relaxed: Vec<f64> = rigged.parts.iter().map(|p| p.volume()).collect();
            for step in 1..6 {
                let amount = step as f64 / 5.0;
                rigged.pose(contraction, amount);
                for (part, v0) in rigged
                    .parts
                    .iter()
                    .zip(&relaxed)
                    .filter(|(p, _)| p.kind == PartKind::Belly)
                {
                    let drift = (part.volume() - v0).abs() / v0;
                    assert!(
                        drift < 1e-5,
                        "{contraction:?} at {amount} {}: drift {drift:.2e}",
                        part.name
                    );
                }
            }
        }
    }

    #[test]
    fn bellies_follow_the_thickness_profile() {
        let mut rigged = biceps(3);
        rigged.pose(ContractionKind::Isotonic, 0.0);
        // Long head, profile [0.4, 0.9, 1.0, 0.8, 0.4] read at the 4 belly centres 1/8, 3/8, 5/8, 7/8.
        let expected = [0.65, 0.975, 0.9, 0.6];
        let volumes: Vec<f64> = rigged.parts[..4].iter().map(|p| p.volume()).collect();
        for i in 1..4 {
            let ratio = (volumes[i] / volumes[0]).sqrt();
            let want = expected[i] / expected[0];
            // Volume ∝ a·b·c: the chords (c) differ a little along the curve, so compare roughly.
            assert!(
                (ratio / want - 1.0).abs() < 0.05,
                "belly {i}: size ratio {ratio:.3}, profile gives {want:.3}"
            );
        }
    }
}
