//! The kinds of muscle as the model file describes them: each kind's geometry and parameters.
//! The rigs that pose them frame by frame are in `muscle`.
//!
//! - [`Ellipsoid`]: one ellipsoidal belly on a straight line (Scheepers et al. 1997).
//! - [`Bellies`]: several ellipsoidal bellies along a Bézier, each keeping its own volume.
//! - [`Cylinder`]: a generalised cylinder whose sections scale by sqrt(l_n / l) (Wilhelms & Van
//!   Gelder 1997).
//! - [`MeshMuscle`]: any closed mesh, shortened along an axis with a bulge that keeps its
//!   volume, or a relaxed/contracted pair that is only ever morphed.

use glam::{DVec3, Vec3};

use crate::mesh::{Mesh, TopologyError};
use crate::morph::MorphError;

use super::path::MusclePath;

/// The geometry of one muscle, by kind.
#[derive(Clone, Debug, PartialEq)]
pub enum MuscleShape {
    /// `ellipsoid`: one belly on the straight line between the ends.
    Ellipsoid(Ellipsoid),
    /// `bellies`: several bellies along a Bézier.
    Bellies(Bellies),
    /// `cylinder`: a generalised cylinder along a Bézier.
    Cylinder(Cylinder),
    /// `mesh`: a closed mesh, or a relaxed/contracted pair of meshes.
    Mesh(MeshMuscle),
}

impl MuscleShape {
    /// The line of action of a path-based kind; `None` for a mesh muscle.
    pub fn path(&self) -> Option<&MusclePath> {
        match self {
            MuscleShape::Ellipsoid(e) => Some(&e.path),
            MuscleShape::Bellies(b) => Some(&b.path),
            MuscleShape::Cylinder(c) => Some(&c.path),
            MuscleShape::Mesh(_) => None,
        }
    }

    /// The kind's name as the model format spells it.
    pub fn kind_name(&self) -> &'static str {
        match self {
            MuscleShape::Ellipsoid(_) => "ellipsoid",
            MuscleShape::Bellies(_) => "bellies",
            MuscleShape::Cylinder(_) => "cylinder",
            MuscleShape::Mesh(_) => "mesh",
        }
    }
}

/// A belly's relaxed cross-section at its widest, and which way is "across".
#[derive(Clone, Debug, PartialEq)]
pub struct BellySize {
    /// Full width (m), twice the semi-axis a.
    pub width: f64,
    /// Full thickness (m), twice the semi-axis b.
    pub thickness: f64,
    /// The width is measured along this direction, projected off the muscle's axis.
    pub width_axis: DVec3,
}

/// One ellipsoidal belly filling the straight line between the tendons.
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipsoid {
    /// The line of action; an ellipsoid's is straight and never wraps.
    pub path: MusclePath,
    /// The belly's relaxed cross-section.
    pub belly: BellySize,
}

/// Several ellipsoidal bellies sharing the span between the tendons equally, each keeping its
/// own volume.
#[derive(Clone, Debug, PartialEq)]
pub struct Bellies {
    /// The line of action the bellies follow.
    pub path: MusclePath,
    /// Width and thickness where the profile is 1.
    pub belly: BellySize,
    /// How many bellies, from 1 to 16.
    pub count: usize,
    /// Relative size at evenly spaced stations from origin to insertion; each belly takes the
    /// value at its centre.
    pub profile: Vec<f64>,
    /// How much longer each belly is than its equal share of the span, in [1, count].
    pub overlap: f64,
}

/// A generalised cylinder: elliptical sections along the path, joined into one closed mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Cylinder {
    /// The line of action the sections are centred on.
    pub path: MusclePath,
    /// Width and thickness where the profile is 1.
    pub belly: BellySize,
    /// Relative section size at evenly spaced stations from origin to insertion.
    pub profile: Vec<f64>,
}

/// A muscle that is any closed mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshMuscle {
    /// The relaxed mesh, closed and wound outward.
    pub mesh: Mesh,
    /// The contraction axis; the mesh's principal axis when `None`.
    pub axis: Option<DVec3>,
    /// For a morph-only muscle: the contracted mesh that the last frame shows.
    pub contracted: Option<Mesh>,
}

/// Why a mesh cannot be a muscle.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// The mesh is not closed or not consistently wound.
    Topology(TopologyError),
    /// Fewer triangles than any closed mesh has (the count given).
    TooFewTriangles(usize),
    /// A vertex has a coordinate that is infinite or not a number.
    NonFinite {
        /// Its index.
        vertex: usize,
    },
    /// The mesh encloses no volume or is wound inward.
    NotPositive {
        /// The signed volume it encloses (m³).
        volume: f64,
    },
    /// The contraction axis given is the zero vector.
    ZeroAxis,
    /// The relaxed and contracted meshes cannot be morphed into each other.
    Morph(MorphError),
}

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshError::Topology(e) => e.fmt(f),
            MeshError::TooFewTriangles(n) => write!(f, "a closed mesh needs at least 4 triangles, got {n}"),
            MeshError::NonFinite { vertex } => write!(f, "vertex {vertex} has a coordinate that is not a finite number"),
            MeshError::NotPositive { volume } => write!(
                f,
                "the mesh encloses a volume of {volume:e}; it must be positive (wound counter-clockwise seen from outside)"
            ),
            MeshError::ZeroAxis => write!(f, "the contraction axis must not be the zero vector"),
            MeshError::Morph(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for MeshError {}

/// Checks that a mesh can enclose a muscle: finite, closed, consistently and outward wound.
pub fn check_muscle_mesh(mesh: &Mesh) -> Result<(), MeshError> {
    if mesh.triangles.len() < 4 {
        return Err(MeshError::TooFewTriangles(mesh.triangles.len()));
    }
    if let Some(vertex) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(MeshError::NonFinite { vertex });
    }
    mesh.check_closed().map_err(MeshError::Topology)?;
    let volume = mesh.volume();
    if volume <= 0.0 {
        return Err(MeshError::NotPositive { volume });
    }
    Ok(())
}

impl MeshMuscle {
    /// A muscle from one closed mesh, contracted by the law above.
    pub fn new(mesh: Mesh, axis: Option<Vec3>) -> Result<MeshMuscle, MeshError> {
        check_muscle_mesh(&mesh)?;
        let axis = match axis {
            Some(a) => Some(a.as_dvec3().try_normalize().ok_or(MeshError::ZeroAxis)?),
            None => None,
        };
        Ok(MeshMuscle {
            mesh,
            axis,
            contracted: None,
        })
    }

    /// A morph-only muscle from a relaxed and a contracted mesh (two OBJ files, or a glTF mesh
    /// and its morph target).
    pub fn pair(relaxed: Mesh, contracted: Mesh) -> Result<MeshMuscle, MeshError> {
        check_muscle_mesh(&relaxed)?;
        check_muscle_mesh(&contracted)?;
        Ok(MeshMuscle {
            mesh: relaxed,
            axis: None,
            contracted: Some(contracted),
        })
    }
}
