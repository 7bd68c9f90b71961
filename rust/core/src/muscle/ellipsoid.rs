//! `ellipsoid`: one ellipsoidal belly on the straight line from origin to insertion, with a
//! tendon at each end (Scheepers et al. 1997).
//!
//! The belly fills the line between the tendons: its long semi-axis is half that span, and its
//! two cross-section semi-axes follow from [`BellyShape::contracted`], which keeps the relaxed
//! volume exactly. The mesh is a linear image of a unit sphere, so the mesh's own volume scales
//! exactly as a·b·c does: what the law keeps, the mesh keeps.

use glam::DVec3;

use crate::contraction::BellyShape;
use crate::curve::belly_frame;
use crate::model::{Ellipsoid, Muscle};
use crate::posed::{MuscleLengths, PartSpec, PosedPart};

use super::{
    belly_part, fibre_direction, path_lengths, pose_ellipsoid, pose_path, pose_tendons,
    tendon_parts, Pose, PoseResult, Templates,
};

pub(crate) struct Rig {
    shape: Ellipsoid,
    max_shortening: f64,
    pennation: f64,
    relaxed: BellyShape,
    pub relaxed_lengths: MuscleLengths,
}

impl Rig {
    pub fn new(shape: &Ellipsoid, muscle: &Muscle) -> PoseResult<Rig> {
        let (path, belly) = pose_path(&shape.path, &Pose::RELAXED, 0.0)?;
        Ok(Rig {
            shape: shape.clone(),
            max_shortening: muscle.contraction.max_shortening,
            pennation: muscle.force.pennation,
            relaxed: BellyShape {
                a: shape.belly.width / 2.0,
                b: shape.belly.thickness / 2.0,
                c: belly / 2.0,
            },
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
        let mut parts = vec![belly_part(muscle.name.clone(), muscle, templates)];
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
        let belly = self.relaxed.contracted(length, &pose.contraction);
        let [origin, .., insertion] = *path.points();
        let axis = (insertion - origin).normalize_or(DVec3::X);
        let centre = path.point_at(tendons.origin_length + 0.5 * length);
        let (first, rest) = parts.split_first_mut().ok_or("no belly part")?;
        let frame = belly_frame(axis, self.shape.belly.width_axis);
        pose_ellipsoid(
            &templates.belly.positions,
            centre,
            frame,
            &belly,
            &mut first.positions,
        );
        first.fibre_axis = fibre_direction(frame, self.pennation);
        pose_tendons(
            &path,
            tendons,
            self.shape.belly.width_axis,
            0.25 * belly.c,
            templates,
            rest,
        );
        Ok(MuscleLengths {
            path: path.length(),
            belly: length,
        })
    }
}
