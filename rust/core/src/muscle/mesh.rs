//! `mesh`: any closed triangle mesh (from OBJ or glTF, or inline in a model file), contracted
//! along its principal axis or an axis the model gives.
//!
//! Each vertex keeps its position along the axis as a fraction u in [0, 1] from the origin end
//! (the end of least axial coordinate, which stays put) and its offset from the axis. An
//! isotonic contraction scales axial positions by λ = 1 − max_shortening·d; an isometric one
//! stretches the offsets along the second principal axis by sqrt(f) and shrinks them along the
//! third by 1/sqrt(f), f = 1 − t + k·t, weighted by the bulge profile w(u) = sin²(πu). Then every
//! offset grows by (1 + β·w(u)), with β chosen so the mesh encloses its relaxed volume: the
//! enclosed volume is a quadratic in β, solved to rounding error. Because w and its slope vanish at u = 0
//! and u = 1, the ends keep their shape and the muscle bulges only between them.
//!
//! A relaxed/contracted pair of meshes is a morph-only muscle: its frames are always blends.

use glam::{DMat3, DVec3, Vec3};

use crate::detail::LevelErrors;
use crate::mesh::Mesh;
use crate::model::{check_muscle_mesh, MeshMuscle, Muscle};
use crate::morph::Morph;
use crate::posed::{MuscleLengths, PartKind, PartSpec, PosedPart};

use super::{scale_offsets_to_volume, Pose, PoseResult};

/// Centroid and principal axes (columns, by decreasing spread) of a set of points.
fn principal_axes(points: &[Vec3]) -> (DVec3, DMat3) {
    let n = points.len().max(1) as f64;
    let centre = points.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / n;
    let mut cov = DMat3::ZERO;
    for p in points {
        let d = p.as_dvec3() - centre;
        cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let cov = cov / n;
    // Power iteration for the largest axis, then again in the plane orthogonal to it.
    let dominant = |m: DMat3, start: DVec3| {
        let mut v = start;
        for _ in 0..200 {
            match (m * v).try_normalize() {
                Some(next) => v = next,
                None => break,
            }
        }
        v
    };
    let seed = [DVec3::X, DVec3::Y, DVec3::Z]
        .into_iter()
        .max_by(|a, b| (cov * *a).length().total_cmp(&(cov * *b).length()))
        .unwrap_or(DVec3::X);
    let first = dominant(cov, (seed + DVec3::new(1e-3, 2e-3, 3e-3)).normalize());
    let project =
        DMat3::IDENTITY - DMat3::from_cols(first * first.x, first * first.y, first * first.z);
    let second = dominant(project * cov * project, first.any_orthonormal_vector());
    let second = (second - first * second.dot(first))
        .try_normalize()
        .unwrap_or_else(|| first.any_orthonormal_vector());
    (centre, DMat3::from_cols(first, second, first.cross(second)))
}

/// Where a vertex sits relative to the contraction axis.
#[derive(Clone, Copy, Debug)]
struct Station {
    /// Axial distance from the origin end.
    along: f64,
    /// Offsets along the second and third axes.
    across: f64,
    through: f64,
    /// The bulge profile sin²(πu).
    weight: f64,
}

pub(crate) struct Rig {
    /// The origin end's point on the axis.
    start: DVec3,
    axes: DMat3,
    stations: Vec<Station>,
    triangles: Vec<[u32; 3]>,
    length: f64,
    relaxed_volume: f64,
    max_shortening: f64,
    pennation: f64,
}

impl Rig {
    /// Checks the mesh again: a model's fields are public, so it may not have come through
    /// [`MeshMuscle::new`], and posing indexes vertices by its triangles.
    pub fn new(shape: &MeshMuscle, muscle: &Muscle) -> PoseResult<Rig> {
        check_muscle_mesh(&shape.mesh).map_err(|e| e.to_string())?;
        let (centre, mut axes) = principal_axes(&shape.mesh.positions);
        if let Some(axis) = shape.axis {
            let across = (axes.y_axis - axis * axes.y_axis.dot(axis))
                .try_normalize()
                .unwrap_or_else(|| axis.any_orthonormal_vector());
            axes = DMat3::from_cols(axis, across, axis.cross(across));
        }
        let along: Vec<f64> = shape
            .mesh
            .positions
            .iter()
            .map(|p| (p.as_dvec3() - centre).dot(axes.x_axis))
            .collect();
        let lo = along.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = along.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let length = (hi - lo).max(f64::MIN_POSITIVE);
        let stations = shape
            .mesh
            .positions
            .iter()
            .zip(&along)
            .map(|(p, &a)| {
                let d = p.as_dvec3() - centre;
                let u = (a - lo) / length;
                Station {
                    along: a - lo,
                    across: d.dot(axes.y_axis),
                    through: d.dot(axes.z_axis),
                    weight: (std::f64::consts::PI * u).sin().powi(2),
                }
            })
            .collect();
        Ok(Rig {
            start: centre + axes.x_axis * lo,
            axes,
            stations,
            triangles: shape.mesh.triangles.clone(),
            length,
            relaxed_volume: shape.mesh.volume(),
            max_shortening: muscle.contraction.max_shortening,
            pennation: muscle.force.pennation,
        })
    }

    pub fn relaxed_lengths(&self) -> MuscleLengths {
        MuscleLengths {
            path: self.length,
            belly: self.length,
        }
    }

    /// The length along the axis in a pose: shortened by the isotonic degree.
    pub fn lengths(&self, pose: &Pose) -> MuscleLengths {
        let degree = pose.contraction.degree().clamp(0.0, 1.0);
        let length = self.length * (1.0 - self.max_shortening * degree);
        MuscleLengths {
            path: length,
            belly: length,
        }
    }

    pub fn parts(&self, muscle: &Muscle) -> Vec<PartSpec> {
        vec![PartSpec {
            kind: PartKind::Belly,
            name: muscle.name.clone(),
            colour: muscle.colour,
            vertices: self.stations.len(),
            triangles: self.triangles.clone(),
            coarser: Default::default(),
            errors: LevelErrors::Unknown,
        }]
    }

    pub fn pose(&self, pose: &Pose, parts: &mut [PosedPart]) -> PoseResult<MuscleLengths> {
        let c = &pose.contraction;
        let scale = 1.0 - self.max_shortening * c.degree().clamp(0.0, 1.0);
        let q = c.ratio_factor().sqrt();
        let part = parts.first_mut().ok_or("no belly part")?;
        let PosedPart {
            positions,
            offsets,
            triangles,
            ..
        } = part;
        for ((p, o), s) in positions
            .iter_mut()
            .zip(offsets.iter_mut())
            .zip(&self.stations)
        {
            let across = s.across * (1.0 + (q - 1.0) * s.weight);
            let through = s.through * (1.0 + (1.0 / q - 1.0) * s.weight);
            let radial = self.axes.y_axis * across + self.axes.z_axis * through;
            *p = (self.start + self.axes.x_axis * (s.along * scale) + radial).as_vec3();
            *o = (radial * s.weight).as_vec3();
        }
        scale_offsets_to_volume(positions, offsets, triangles, self.relaxed_volume, 0.0);
        part.fibre_axis = super::fibre_direction(
            DMat3::from_cols(self.axes.y_axis, self.axes.z_axis, self.axes.x_axis),
            self.pennation,
        );
        Ok(self.lengths(pose))
    }
}

/// A morph-only muscle: its frames blend the relaxed and contracted meshes in either mode.
pub(crate) struct PairRig {
    morph: Morph,
    axis: DVec3,
    lengths: (f64, f64),
}

fn extent(points: &[Vec3], axis: DVec3) -> f64 {
    let along = points.iter().map(|p| p.as_dvec3().dot(axis));
    let (lo, hi) = along.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
        (lo.min(a), hi.max(a))
    });
    hi - lo
}

impl PairRig {
    pub fn new(relaxed: &Mesh, contracted: &Mesh) -> PoseResult<PairRig> {
        let morph = Morph::between(relaxed, contracted).map_err(|e| e.to_string())?;
        let axis = principal_axes(&relaxed.positions).1.x_axis;
        let lengths = (
            extent(&relaxed.positions, axis),
            extent(&contracted.positions, axis),
        );
        Ok(PairRig {
            morph,
            axis,
            lengths,
        })
    }

    pub fn relaxed_lengths(&self) -> MuscleLengths {
        MuscleLengths {
            path: self.lengths.0,
            belly: self.lengths.0,
        }
    }

    pub fn parts(&self, muscle: &Muscle) -> Vec<PartSpec> {
        vec![PartSpec {
            kind: PartKind::Belly,
            name: muscle.name.clone(),
            colour: muscle.colour,
            vertices: self.morph.from.len(),
            triangles: self.morph.triangles.clone(),
            coarser: Default::default(),
            errors: LevelErrors::Unknown,
        }]
    }

    /// The lengths of the blend at the pose's degree or tension.
    pub fn lengths(&self, pose: &Pose) -> MuscleLengths {
        let t = pose.contraction.amount.clamp(0.0, 1.0);
        let length = self.lengths.0 + (self.lengths.1 - self.lengths.0) * t;
        MuscleLengths {
            path: length,
            belly: length,
        }
    }

    /// The blend at the frame's degree or tension.
    pub fn pose(&self, pose: &Pose, parts: &mut [PosedPart]) -> PoseResult<MuscleLengths> {
        let t = pose.contraction.amount.clamp(0.0, 1.0);
        let part = parts.first_mut().ok_or("no belly part")?;
        self.morph.at(t as f32, &mut part.positions);
        part.fibre_axis = self.axis.as_vec3();
        Ok(self.lengths(pose))
    }
}

#[cfg(test)]
mod tests {
    use glam::Quat;

    use super::*;
    use crate::contraction::ContractionKind;
    use crate::mesh::TopologyError;
    use crate::model::{MeshError, Model};
    use crate::morph::tests::assert_matched_back;
    use crate::muscle::testing::Rigged;

    /// A belly-like ellipsoid turned away from every coordinate axis.
    fn tilted_belly() -> (Mesh, Vec3) {
        let turn = Quat::from_euler(glam::EulerRot::XYZ, 0.4, -0.7, 0.2);
        let mut mesh = Mesh::ellipsoid(4, 0.015, 0.010, 0.05);
        for p in &mut mesh.positions {
            *p = turn * *p + Vec3::new(0.1, -0.02, 0.03);
        }
        (mesh, turn * Vec3::Z)
    }

    fn rig(muscle: Muscle) -> Rigged {
        Rigged::new(&Model::from_muscles("test", vec![muscle]), 4)
    }

    #[test]
    fn principal_axis_is_the_long_axis() {
        let (mesh, long) = tilted_belly();
        let (_, axes) = principal_axes(&mesh.positions);
        let alignment = axes.x_axis.dot(long.as_dvec3()).abs();
        assert!(
            alignment > 1.0 - 1e-9,
            "principal axis {} vs long axis {long}: |cos| = {alignment}",
            axes.x_axis
        );
        assert!(
            axes.determinant() > 0.999,
            "axes are not a right-handed frame: det {}",
            axes.determinant()
        );
    }

    #[test]
    fn mesh_muscle_shortens_keeps_volume_and_its_origin_end() {
        let (mesh, long) = tilted_belly();
        let mut rigged = rig(Muscle::from_mesh("m", mesh.clone(), None).unwrap());
        let relaxed_volume = mesh.volume();
        let relaxed = rigged.pose(ContractionKind::Isotonic, 0.0)[0];
        let mut lengths = relaxed;
        for step in 0..5 {
            let degree = step as f64 / 4.0;
            lengths = rigged.pose(ContractionKind::Isotonic, degree)[0];
            let drift = (rigged.parts[0].volume() - relaxed_volume).abs() / relaxed_volume;
            assert!(drift < 1e-5, "degree {degree}: volume drift {:.2e}", drift);
        }
        assert!(
            (lengths.belly / relaxed.belly - 0.7).abs() < 1e-9,
            "length ratio {}",
            lengths.belly / relaxed.belly
        );
        // The origin end is the vertex of least axial coordinate (the ellipsoid's tip, along
        // −long or +long); it must not move. The middle must widen.
        let axis = principal_axes(&mesh.positions).1.x_axis.as_vec3();
        let tip = (0..mesh.positions.len())
            .min_by(|&a, &b| {
                mesh.positions[a]
                    .dot(axis)
                    .total_cmp(&mesh.positions[b].dot(axis))
            })
            .unwrap();
        let moved = rigged.parts[0].positions[tip].distance(mesh.positions[tip]);
        assert!(moved < 1e-6, "the origin tip moved {moved} m");
        let centre = mesh.positions.iter().copied().sum::<Vec3>() / mesh.positions.len() as f32;
        let girth = |points: &[Vec3], centre: Vec3| {
            points
                .iter()
                .map(|p| (*p - centre).reject_from(long).length())
                .fold(0.0, f32::max)
        };
        let posed_centre =
            rigged.parts[0].positions.iter().copied().sum::<Vec3>() / mesh.positions.len() as f32;
        let (before, after) = (
            girth(&mesh.positions, centre),
            girth(&rigged.parts[0].positions, posed_centre),
        );
        assert!(
            after > before * 1.1,
            "widest offset from the axis {before} → {after}: no bulge"
        );
    }

    #[test]
    fn mesh_muscle_isometric_keeps_volume_and_length_and_changes_the_ratio() {
        let mesh = Mesh::ellipsoid(4, 0.015, 0.010, 0.05);
        let mut rigged = rig(Muscle::from_mesh("m", mesh.clone(), Some(Vec3::Z)).unwrap());
        rigged.pose(ContractionKind::Isometric, 1.0);
        let drift = (rigged.parts[0].volume() - mesh.volume()).abs() / mesh.volume();
        assert!(drift < 1e-5, "volume drift {drift:.2e}");
        let (lo, hi) = rigged.parts[0].to_mesh().bounds();
        assert!(((hi.z - lo.z) - 0.1).abs() < 1e-6, "length {}", hi.z - lo.z);
        let ratio = (hi.x - lo.x) / (hi.y - lo.y);
        assert!(
            ratio > 1.5 * 1.3,
            "width/thickness went from 1.5 to {ratio}; with k = 1.5 it should grow towards 2.25"
        );
    }

    #[test]
    fn broken_meshes_are_refused() {
        let mut open = Mesh::cube();
        open.triangles.pop();
        assert!(matches!(
            Muscle::from_mesh("m", open, None),
            Err(MeshError::Topology(TopologyError::OpenEdge { .. }))
        ));
        let mut inward = Mesh::cube();
        inward.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        assert!(matches!(
            Muscle::from_mesh("m", inward, None),
            Err(MeshError::NotPositive { .. })
        ));
        assert_eq!(
            Muscle::from_mesh("m", Mesh::cube(), Some(Vec3::ZERO)).unwrap_err(),
            MeshError::ZeroAxis
        );
    }

    #[test]
    fn mesh_pair_frames_blend_from_relaxed_to_contracted() {
        let relaxed = Mesh::ellipsoid(3, 0.015, 0.010, 0.05);
        let contracted = Mesh::ellipsoid(3, 0.018, 0.012, 0.035);
        let muscle = Muscle::from_mesh_pair("pair", relaxed.clone(), contracted.clone()).unwrap();
        let mut rigged = rig(muscle);
        rigged.pose(ContractionKind::Isotonic, 1.0);
        let worst = rigged.parts[0]
            .positions
            .iter()
            .zip(&contracted.positions)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f32::max);
        assert!(
            worst < 1e-7,
            "last frame is {worst} m from the contracted mesh"
        );
        let halfway = rigged.pose(ContractionKind::Isotonic, 0.5)[0];
        assert!(
            (halfway.belly - 0.085).abs() < 1e-6,
            "halfway length {}",
            halfway.belly
        );
    }

    #[test]
    fn inline_mesh_in_a_model_file_is_validated() {
        let cube = |triangles: &str| {
            format!(
                r#"{{"format": "myomorph", "version": 1, "muscles": [{{"name": "box", "kind": "mesh", "mesh": {{
                "positions": [[-1,-1,-1],[1,-1,-1],[-1,1,-1],[1,1,-1],[-1,-1,1],[1,-1,1],[-1,1,1],[1,1,1]],
                "triangles": [{triangles}] }}, "axis": [0, 0, 1] }}]}}"#
            )
        };
        let all = "[0,4,6],[0,6,2],[1,3,7],[1,7,5],[0,1,5],[0,5,4],[2,6,7],[2,7,3],[0,2,3],[0,3,1],[4,5,7],[4,7,6]";
        let model = Model::from_json(&cube(all)).unwrap();
        assert!(
            matches!(&model.muscles[0].shape, crate::model::MuscleShape::Mesh(m) if m.mesh.triangles.len() == 12)
        );
        let open = all.rsplit_once(",[4,7,6]").unwrap().0;
        let e = Model::from_json(&cube(open)).unwrap_err().to_string();
        assert!(
            e.starts_with("muscles[0].mesh.triangles: edge ")
                && e.ends_with("the mesh is not closed"),
            "{e}"
        );
        let e = Model::from_json(&cube(&all.replace("[4,7,6]", "[4,7,9]")))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "muscles[0].mesh.triangles[11][2]: must be a whole number from 0 to 7, got 9"
        );
    }

    #[test]
    fn shuffled_triangles_of_a_partly_contracted_mesh_muscle_are_matched_back_exactly() {
        // A mesh muscle's contraction is not affine: it bulges in the middle only. At degree 0.3
        // (9% shorter) every triangle is matched back; from about 0.5 the bulge carries some
        // triangles past their neighbours and greedy matching pairs a few wrongly.
        let relaxed = Mesh::ellipsoid(4, 0.015, 0.010, 0.05);
        let model = Model::from_muscles(
            "m",
            vec![Muscle::from_mesh("m", relaxed.clone(), None).unwrap()],
        );
        let mut rigged = Rigged::new(&model, 4);
        rigged.pose(ContractionKind::Isotonic, 0.3);
        assert_matched_back(&relaxed, &rigged.parts[0].to_mesh(), 11);
    }
}
