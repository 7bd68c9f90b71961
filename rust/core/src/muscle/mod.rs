//! The rigs: each kind of muscle (as `model::shape` describes it) posed frame by frame by its
//! own contraction law.
//!
//! - [`ellipsoid`]: one ellipsoidal belly on a straight line (Scheepers et al. 1997).
//! - [`bellies`]: several ellipsoidal bellies along a Bézier, each keeping its own volume.
//! - [`cylinder`]: a generalised cylinder whose sections scale by sqrt(l_n / l) (Wilhelms & Van
//!   Gelder 1997).
//! - [`mesh`]: any closed mesh, shortened along an axis with a bulge that keeps its volume, or a
//!   relaxed/contracted pair that is only ever morphed.
//! - [`path`]: where a frame puts a path-based muscle's path.
//!
//! A rig is built once per model and subdivision depth: it fixes every part's triangles, and
//! posing a frame only overwrites positions, so dragging a slider allocates nothing. A rig needs
//! only its muscle and a [`Pose`]: it can be built and posed without an animation.

pub(crate) mod bellies;
pub(crate) mod cylinder;
pub(crate) mod ellipsoid;
pub(crate) mod mesh;
pub(crate) mod path;

use std::sync::{Arc, OnceLock};

use glam::{DMat3, DVec3, Mat3, Vec3};

use crate::contraction::{BellyShape, Contraction, ContractionKind};
use crate::curve::{belly_frame, Curve};
use crate::detail::{sphere_errors, LevelErrors, Levels};
use crate::mesh::Mesh;
use crate::model::{Muscle, MusclePath, MuscleShape, Tendons};
use crate::posed::{MuscleLengths, PartKind, PartSpec, PosedPart};
use cylinder::{Tube, TubeLevel};
use path::Placement;

/// Unit spheres shared by every ellipsoidal part at one subdivision depth, and the topology
/// shared by every tube (cylinder bellies, bones).
pub(crate) struct Templates {
    pub depth: u32,
    pub belly: Mesh,
    /// The belly sphere at each shallower depth, over its vertices.
    pub belly_coarser: Arc<Levels>,
    pub tendon: Mesh,
    pub tendon_coarser: Arc<Levels>,
    /// Each level's error bound, relative to the part's bounding radius ([`sphere_errors`]).
    pub belly_errors: LevelErrors,
    pub tendon_errors: LevelErrors,
    /// A belly meshed at most [`PROXY_DEPTH`], for measuring what several enclose together.
    pub proxy: Mesh,
    /// Made for the first tube.
    tube: OnceLock<TubeTemplate>,
}

/// The tube of a subdivision depth ([`Tube::for_depth`]) and its shallower levels.
pub(crate) struct TubeTemplate {
    pub tube: Tube,
    pub levels: Vec<TubeLevel>,
    pub coarser: Arc<Levels>,
}

/// The depth of the meshes several bellies are measured on together, frame by frame: 768
/// triangles each follow the union's change to within 0.1% of the drawn meshes' (see
/// `scene::readout`), at a sixteenth of the cost of depth 5's.
pub(crate) const PROXY_DEPTH: u32 = 3;

impl Templates {
    pub fn new(depth: u32) -> Templates {
        let (belly, belly_coarser) = Mesh::unit_sphere_levels(depth);
        let (tendon, tendon_coarser) = Mesh::unit_sphere_levels(tendon_depth(depth));
        let (belly_coarser, tendon_coarser) = (
            Arc::new(Levels::by_depth(belly_coarser)),
            Arc::new(Levels::by_depth(tendon_coarser)),
        );
        let errors = |mesh: &Mesh, coarser: &Levels| {
            LevelErrors::Relative(sphere_errors(
                &mesh.positions,
                coarser.iter().chain([mesh.triangles.as_slice()]),
            ))
        };
        Templates {
            depth,
            belly_errors: errors(&belly, &belly_coarser),
            tendon_errors: errors(&tendon, &tendon_coarser),
            belly,
            belly_coarser,
            tendon,
            tendon_coarser,
            proxy: Mesh::unit_sphere(depth.min(PROXY_DEPTH)),
            tube: OnceLock::new(),
        }
    }

    /// The tube of this depth, made the first time a part needs it.
    pub fn tube(&self) -> &TubeTemplate {
        self.tube.get_or_init(|| {
            let tube = Tube::for_depth(self.depth);
            let levels = tube.levels(self.depth);
            let coarser = Arc::new(tube.coarser(&levels, self.depth));
            TubeTemplate {
                tube,
                levels,
                coarser,
            }
        })
    }
}

/// Tendons are thin: two levels coarser than the bellies look the same and cost a sixteenth.
pub(crate) fn tendon_depth(depth: u32) -> u32 {
    depth.saturating_sub(2).max(1)
}

/// What one frame asks of every muscle: where the hinge stands and how far the contraction has
/// gone.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pose<'a> {
    pub placement: Placement<'a>,
    pub contraction: Contraction,
}

impl Pose<'_> {
    pub const RELAXED: Pose<'static> = Pose {
        placement: Placement::RELAXED,
        contraction: Contraction {
            kind: ContractionKind::Isotonic,
            amount: 0.0,
            bulge: 1.0,
        },
    };
}

/// A path-based muscle's path in one pose, and its belly's length there.
pub(crate) fn pose_path(
    path: &MusclePath,
    pose: &Pose,
    max_shortening: f64,
) -> PoseResult<(Curve, f64)> {
    let posed = path::posed(path, &pose.placement, &pose.contraction, max_shortening)
        .map_err(|e| e.to_string())?;
    let belly = posed.length() - path.tendon_total();
    Ok((posed, belly))
}

/// A path-based muscle's lengths in one pose: along its path, and the belly's share of that.
pub(crate) fn path_lengths(
    path: &MusclePath,
    pose: &Pose,
    max_shortening: f64,
) -> PoseResult<MuscleLengths> {
    let (curve, belly) = pose_path(path, pose, max_shortening)?;
    Ok(MuscleLengths {
        path: curve.length(),
        belly,
    })
}

/// A posing error, with the muscle still to be named by the caller.
pub(crate) type PoseResult<T> = Result<T, String>;

pub(crate) enum Rig {
    Ellipsoid(ellipsoid::Rig),
    Bellies(bellies::Rig),
    Cylinder(cylinder::Rig),
    Mesh(mesh::Rig),
    MeshPair(mesh::PairRig),
}

impl Rig {
    pub fn new(muscle: &Muscle, templates: &Templates) -> PoseResult<Rig> {
        Ok(match &muscle.shape {
            MuscleShape::Ellipsoid(shape) => Rig::Ellipsoid(ellipsoid::Rig::new(shape, muscle)?),
            MuscleShape::Bellies(shape) => Rig::Bellies(bellies::Rig::new(shape, muscle)?),
            MuscleShape::Cylinder(shape) => {
                Rig::Cylinder(cylinder::Rig::new(shape, muscle, templates.tube())?)
            }
            MuscleShape::Mesh(shape) => match &shape.contracted {
                None => Rig::Mesh(mesh::Rig::new(shape, muscle)?),
                Some(contracted) => Rig::MeshPair(mesh::PairRig::new(&shape.mesh, contracted)?),
            },
        })
    }

    pub fn parts(&self, muscle: &Muscle, templates: &Templates) -> Vec<PartSpec> {
        match self {
            Rig::Ellipsoid(rig) => rig.parts(muscle, templates),
            Rig::Bellies(rig) => rig.parts(muscle, templates),
            Rig::Cylinder(rig) => rig.parts(muscle, templates),
            Rig::Mesh(rig) => rig.parts(muscle),
            Rig::MeshPair(rig) => rig.parts(muscle),
        }
    }

    /// The muscle's lengths in its relaxed pose.
    pub fn relaxed_lengths(&self) -> MuscleLengths {
        match self {
            Rig::Ellipsoid(rig) => rig.relaxed_lengths,
            Rig::Bellies(rig) => rig.relaxed_lengths,
            Rig::Cylinder(rig) => rig.relaxed_lengths,
            Rig::Mesh(rig) => rig.relaxed_lengths(),
            Rig::MeshPair(rig) => rig.relaxed_lengths(),
        }
    }

    /// The muscle's lengths in a pose, without posing its parts: what its path or mesh would
    /// measure there.
    pub fn lengths(&self, pose: &Pose) -> PoseResult<MuscleLengths> {
        match self {
            Rig::Ellipsoid(rig) => rig.lengths(pose),
            Rig::Bellies(rig) => rig.lengths(pose),
            Rig::Cylinder(rig) => rig.lengths(pose),
            Rig::Mesh(rig) => Ok(rig.lengths(pose)),
            Rig::MeshPair(rig) => Ok(rig.lengths(pose)),
        }
    }

    /// Overwrites the positions of this muscle's parts (in the order `parts` gave them).
    pub fn pose(
        &self,
        pose: &Pose,
        templates: &Templates,
        parts: &mut [PosedPart],
    ) -> PoseResult<MuscleLengths> {
        match self {
            Rig::Ellipsoid(rig) => rig.pose(pose, templates, parts),
            Rig::Bellies(rig) => rig.pose(pose, templates, parts),
            Rig::Cylinder(rig) => rig.pose(pose, templates, parts),
            Rig::Mesh(rig) => rig.pose(pose, parts),
            Rig::MeshPair(rig) => rig.pose(pose, parts),
        }
    }
}

/// Places a unit-sphere template as the ellipsoid `shape` centred at `centre`, its long axis
/// (c) along the frame's third column; returns the centre and linear map it placed it by.
pub(crate) fn pose_ellipsoid(
    template: &[Vec3],
    centre: DVec3,
    frame: DMat3,
    shape: &BellyShape,
    out: &mut [Vec3],
) -> (Vec3, Mat3) {
    let m = (frame * DMat3::from_diagonal(DVec3::new(shape.a, shape.b, shape.c))).as_mat3();
    let centre = centre.as_vec3();
    for (p, &q) in out.iter_mut().zip(template) {
        *p = centre + m * q;
    }
    (centre, m)
}

/// The fibres' direction in a belly whose frame is (across, through, along): the long axis
/// turned by the pennation angle about the through axis, towards `across`. Mirrored vanes (whose
/// width axes point apart) so get mirrored fibres, as in a bipennate muscle.
pub(crate) fn fibre_direction(frame: DMat3, pennation: f64) -> Vec3 {
    let (sin, cos) = pennation.sin_cos();
    (frame.z_axis * cos + frame.x_axis * sin).as_vec3()
}

/// An ellipsoid belly of `muscle`, named `name`: the templates' unit sphere, which the rig
/// scales and places as it poses it.
pub(crate) fn belly_part(name: String, muscle: &Muscle, templates: &Templates) -> PartSpec {
    PartSpec {
        kind: PartKind::Belly,
        name,
        colour: muscle.colour,
        vertices: templates.belly.positions.len(),
        triangles: templates.belly.triangles.clone(),
        coarser: templates.belly_coarser.clone(),
        errors: templates.belly_errors.clone(),
    }
}

/// The tendon parts a path-based muscle has: one per end whose tendon has length.
pub(crate) fn tendon_parts(
    muscle: &Muscle,
    tendons: &Tendons,
    templates: &Templates,
) -> Vec<PartSpec> {
    [
        ("origin", tendons.origin_length),
        ("insertion", tendons.insertion_length),
    ]
    .into_iter()
    .filter(|&(_, length)| length > 0.0)
    .map(|(end, _)| PartSpec {
        kind: PartKind::Tendon,
        name: format!("{} ({end} tendon)", muscle.name),
        colour: tendons.colour,
        vertices: templates.tendon.positions.len(),
        triangles: templates.tendon.triangles.clone(),
        coarser: templates.tendon_coarser.clone(),
        errors: templates.tendon_errors.clone(),
    })
    .collect()
}

/// Poses the tendons made by [`tendon_parts`]. Each reaches a little into the belly (`overlap`)
/// so that no gap opens at the belly's narrow end; its visible length is the tendon's length.
pub(crate) fn pose_tendons(
    path: &Curve,
    tendons: &Tendons,
    width_axis: DVec3,
    overlap: f64,
    templates: &Templates,
    parts: &mut [PosedPart],
) {
    let length = path.length();
    let ends = [
        (tendons.origin_length, 0.0, tendons.origin_length + overlap),
        (
            tendons.insertion_length,
            length - tendons.insertion_length - overlap,
            length,
        ),
    ];
    let mut parts = parts.iter_mut();
    for (tendon_length, from, to) in ends {
        if tendon_length <= 0.0 {
            continue;
        }
        let Some(part) = parts.next() else { return };
        part.bent_tightly = false;
        if path.wraps() {
            // Bent along the path, no linear image of the sphere: its levels go by their edges.
            part.errors = LevelErrors::Unknown;
            part.bent_tightly = bends_tighter_than(path, (from, to), tendons.radius);
            pose_bent_tendon(
                &templates.tendon.positions,
                path,
                (from, to),
                tendons.radius,
                width_axis,
                part,
            );
            continue;
        }
        part.errors = templates.tendon_errors.clone();
        let (a, b) = (path.point_at(from), path.point_at(to));
        let axis = (b - a).normalize_or(DVec3::X);
        let half = (0.5 * (b - a).length()).max(tendons.radius);
        let shape = BellyShape {
            a: tendons.radius,
            b: tendons.radius,
            c: half,
        };
        pose_ellipsoid(
            &templates.tendon.positions,
            0.5 * (a + b),
            belly_frame(axis, width_axis),
            &shape,
            &mut part.positions,
        );
        part.fibre_axis = axis.as_vec3();
    }
}

/// Stations along a tendon at which [`bends_tighter_than`] measures its path's bend.
const BEND_STATIONS: usize = 32;

/// Whether `path` may bend somewhere from arc length `span.0` to `span.1` with a radius of
/// curvature no larger than `radius` (to within a tenth): where it does, a tube of that radius
/// around it, its rings square to it, has rings that cut each other on the inside of the bend.
/// Round its wrap cylinder it bends as tightly as the cylinder's radius (wherever the wrap lies);
/// elsewhere, a Bézier, its bend is measured from the turn of its tangent between
/// [`BEND_STATIONS`] stations.
fn bends_tighter_than(path: &Curve, (from, to): (f64, f64), radius: f64) -> bool {
    if path.wrap_radius().is_some_and(|wrap| wrap <= radius / 0.9) {
        return true;
    }
    let step = (to - from) / BEND_STATIONS as f64;
    if step.is_nan() || step <= 0.0 {
        return false;
    }
    let tangent = |i: usize| path.tangent_at(from + step * i as f64);
    // Curvature: the turn of the tangent over the arc between two stations.
    (0..BEND_STATIONS).any(|i| tangent(i).angle_between(tangent(i + 1)) * radius >= 0.9 * step)
}

/// A tendon along a path that wraps its cylinder, from arc length `span.0` to `span.1`: the
/// tendon template bent along the path, each ring of it centred on the path and square to it, so
/// the tendon follows the cylinder rather than cutting through it. On a straight path this is
/// the straight tendon exactly.
fn pose_bent_tendon(
    template: &[Vec3],
    path: &Curve,
    (from, to): (f64, f64),
    radius: f64,
    width_axis: DVec3,
    part: &mut PosedPart,
) {
    for (p, &q) in part.positions.iter_mut().zip(template) {
        let s = from + 0.5 * (f64::from(q.z) + 1.0) * (to - from);
        let frame = belly_frame(path.tangent_at(s), width_axis);
        let offset =
            frame.x_axis * (f64::from(q.x) * radius) + frame.y_axis * (f64::from(q.y) * radius);
        *p = (path.point_at(s) + offset).as_vec3();
    }
    part.fibre_axis = path.tangent_at(0.5 * (from + to)).as_vec3();
}

/// Moves every vertex from `positions[i]` to `positions[i] + κ·offsets[i]`, with κ chosen (from
/// `start`) so that the mesh encloses `target`. The enclosed volume is a cubic in κ, whose
/// coefficients one pass over the triangles finds exactly; Newton's method then solves it.
/// Returns κ.
pub(crate) fn scale_offsets_to_volume(
    positions: &mut [Vec3],
    offsets: &[Vec3],
    triangles: &[[u32; 3]],
    target: f64,
    start: f64,
) -> f64 {
    // Volume does not depend on where the origin is; measuring from a vertex keeps the f64
    // products small.
    let reference = positions.first().map_or(DVec3::ZERO, |p| p.as_dvec3());
    let mut c = [0.0f64; 4];
    for &[i, j, k] in triangles {
        let (i, j, k) = (i as usize, j as usize, k as usize);
        let (p, q, r) = (
            positions[i].as_dvec3() - reference,
            positions[j].as_dvec3() - reference,
            positions[k].as_dvec3() - reference,
        );
        let (u, v, w) = (
            offsets[i].as_dvec3(),
            offsets[j].as_dvec3(),
            offsets[k].as_dvec3(),
        );
        let (qr, vr, qw, vw) = (q.cross(r), v.cross(r), q.cross(w), v.cross(w));
        c[0] += p.dot(qr);
        c[1] += u.dot(qr) + p.dot(vr) + p.dot(qw);
        c[2] += u.dot(vr) + u.dot(qw) + p.dot(vw);
        c[3] += u.dot(vw);
    }
    let volume = |x: f64| (c[0] + x * (c[1] + x * (c[2] + x * c[3]))) / 6.0;
    let slope = |x: f64| (c[1] + x * (2.0 * c[2] + x * 3.0 * c[3])) / 6.0;
    let mut kappa = start;
    for _ in 0..32 {
        let d = slope(kappa);
        if d.abs() < f64::MIN_POSITIVE {
            break;
        }
        let step = (volume(kappa) - target) / d;
        kappa -= step;
        if step.abs() <= 1e-12 * kappa.abs().max(1.0) {
            break;
        }
    }
    let k = kappa as f32;
    for (p, &o) in positions.iter_mut().zip(offsets) {
        *p += k * o;
    }
    kappa
}

/// A profile (relative sizes at evenly spaced stations from origin to insertion) read at `u` in
/// [0, 1] by linear interpolation.
pub(crate) fn profile_at(profile: &[f64], u: f64) -> f64 {
    match profile.len() {
        0 => 1.0,
        1 => profile[0],
        n => {
            let x = u.clamp(0.0, 1.0) * (n - 1) as f64;
            let i = (x.floor() as usize).min(n - 2);
            profile[i] + (profile[i + 1] - profile[i]) * (x - i as f64)
        }
    }
}

/// Kinds tested on their own: a model's muscles as rigs, posed with no animation around them.
#[cfg(test)]
pub(crate) mod testing {
    use std::ops::Range;

    use super::*;
    use crate::model::Model;
    use crate::posed::Owner;

    /// Every muscle of a hingeless model rigged at one depth, and the parts they pose.
    pub(crate) struct Rigged {
        templates: Templates,
        rigs: Vec<Rig>,
        muscles: Vec<Muscle>,
        /// Every muscle's parts, muscle by muscle, in the order their rigs make them.
        pub parts: Vec<PosedPart>,
        ranges: Vec<Range<usize>>,
    }

    impl Rigged {
        pub fn new(model: &Model, depth: u32) -> Rigged {
            assert!(model.hinge.is_none(), "posed without a hinge");
            let templates = Templates::new(depth);
            let rigs: Vec<Rig> = model
                .muscles
                .iter()
                .map(|m| Rig::new(m, &templates).unwrap_or_else(|e| panic!("{}: {e}", m.name)))
                .collect();
            let (mut parts, mut ranges) = (Vec::new(), Vec::new());
            for (i, (rig, muscle)) in rigs.iter().zip(&model.muscles).enumerate() {
                let start = parts.len();
                parts.extend(
                    rig.parts(muscle, &templates)
                        .into_iter()
                        .map(|spec| PosedPart::new(spec, Owner::Muscle(i), None)),
                );
                ranges.push(start..parts.len());
            }
            Rigged {
                templates,
                rigs,
                muscles: model.muscles.clone(),
                parts,
                ranges,
            }
        }

        /// Poses every muscle at `amount` of a contraction of kind `kind`, each with its own
        /// bulge control, as an animation's exact frames do; returns each muscle's lengths.
        pub fn pose(&mut self, kind: ContractionKind, amount: f64) -> Vec<MuscleLengths> {
            let mut lengths = Vec::new();
            for ((rig, muscle), range) in self.rigs.iter().zip(&self.muscles).zip(&self.ranges) {
                let pose = Pose {
                    placement: Placement::RELAXED,
                    contraction: Contraction {
                        kind,
                        amount,
                        bulge: muscle.contraction.bulge,
                    },
                };
                let parts = &mut self.parts[range.clone()];
                lengths.push(
                    rig.pose(&pose, &self.templates, parts)
                        .unwrap_or_else(|e| panic!("{}: {e}", muscle.name)),
                );
            }
            lengths
        }

        /// The volume muscle `muscle`'s bellies enclose in the last pose (m³).
        pub fn belly_volume(&self, muscle: usize) -> f64 {
            self.parts[self.ranges[muscle].clone()]
                .iter()
                .filter(|p| p.kind == PartKind::Belly)
                .map(PosedPart::volume)
                .sum()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::WrapCylinder;

    #[test]
    fn a_path_bends_tighter_than_a_tendon_wider_than_its_wrap_cylinder_or_its_bend() {
        let wrap = WrapCylinder {
            centre: DVec3::ZERO,
            axis: DVec3::Z,
            radius: 0.02,
        };
        // A straight path 1 cm below the axis of a cylinder of 2 cm: it wraps round it.
        let (a, b) = (DVec3::new(-0.1, -0.01, 0.0), DVec3::new(0.1, -0.01, 0.0));
        let points = [a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b];
        let wrapped = Curve::wrapping(points, Some(wrap));
        assert!(wrapped.wraps());
        let whole = (0.0, wrapped.length());
        assert!(!bends_tighter_than(&wrapped, whole, 0.01));
        assert!(bends_tighter_than(&wrapped, whole, 0.03));
        // Unwrapped, the path runs straight: no radius is too large.
        assert!(!bends_tighter_than(&Curve::new(points), (0.0, 0.2), 0.5));
        // A Bézier close to a quarter of a circle of 2 cm: its bend is measured.
        let k = 0.552_284_75 * 0.02;
        let quarter = Curve::new([
            DVec3::new(0.02, 0.0, 0.0),
            DVec3::new(0.02, k, 0.0),
            DVec3::new(k, 0.02, 0.0),
            DVec3::new(0.0, 0.02, 0.0),
        ]);
        let whole = (0.0, quarter.length());
        assert!(!bends_tighter_than(&quarter, whole, 0.015));
        assert!(bends_tighter_than(&quarter, whole, 0.025));
    }
}
