//! Posed geometry: what a rig makes and what the renderer and readouts read. A leaf module, so
//! that the rigs (`muscle`), the animation that drives them (`scene`) and their callers can all
//! use it without importing each other.

use std::sync::Arc;

use glam::{Mat3, Vec3};

use crate::detail::{reach, LevelErrors, Levels};
use crate::mesh::{enclosed_volume, Mesh};
use crate::render::SelfOverlap;

/// What a part of the scene is; the renderer colours and the page describes parts by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartKind {
    /// A muscle belly (or a whole mesh muscle).
    Belly,
    /// A tendon at one end of a path-based muscle.
    Tendon,
    /// A rigid bone.
    Bone,
}

/// Which muscle or bone of the model a posed part belongs to, by its index there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// A belly or tendon of the model's muscle of this index.
    Muscle(usize),
    /// The model's bone of this index.
    Bone(usize),
}

/// What a rig makes: one part's fixed description and topology.
pub(crate) struct PartSpec {
    pub kind: PartKind,
    pub name: String,
    pub colour: Vec3,
    pub vertices: usize,
    pub triangles: Vec<[u32; 3]>,
    /// The same surface at every shallower level over the same vertices (`detail`); none for
    /// a mesh, which has one level.
    pub coarser: Arc<Levels>,
    /// How far each level lies from the finest (`detail`), where the rig knows before posing.
    pub errors: LevelErrors,
}

/// One closed mesh of a posed frame, in world space.
#[derive(Clone, Debug)]
pub struct PosedPart {
    /// Belly, tendon or bone.
    pub kind: PartKind,
    /// The muscle's or bone's name, with the part's role for tendons and extra bellies.
    pub name: String,
    /// Linear RGB in [0, 1].
    pub colour: Vec3,
    /// World-space vertex positions (m), overwritten by every pose.
    pub positions: Vec<Vec3>,
    /// Counter-clockwise seen from outside; fixed for the animation's life, and shared by every
    /// scene it poses (a frame posed ahead holds no copy of its own).
    pub triangles: Arc<[[u32; 3]]>,
    /// Unit direction of the muscle fibres, for striation; zero for bones.
    pub fibre_axis: Vec3,
    /// The muscle or bone it belongs to.
    pub owner: Owner,
    /// Each shallower level over the same vertices: what `detail=auto` draws where the part
    /// is small on screen.
    pub(crate) coarser: Arc<Levels>,
    /// How many of the vertices each level's triangles reach (one past the greatest index),
    /// the shallower levels in order, then the finest level's: subdividing keeps a mesh's
    /// vertices first, so a coarser ellipsoid's are the first few of the finest, and a tube's
    /// are ordered by the coarsest level around that keeps them; only those need transforming.
    level_vertices: Vec<usize>,
    /// How far each level's surface may lie from the finest level's, for choosing one: set
    /// when built, or by the rig as it poses the part.
    pub(crate) errors: LevelErrors,
    /// Scratch space for rigs that scale vertices about fixed points.
    pub(crate) offsets: Vec<Vec3>,
    /// For a part posed as a linear image of the unit-sphere template, the centre and linear
    /// map it was placed by: the same part can be meshed again more coarsely.
    pub(crate) template_map: Option<(Vec3, Mat3)>,
    /// For a tendon bent along its path: whether it bends tighter somewhere than its own
    /// radius, so that its rings may cut each other on the inside of the bend.
    pub(crate) bent_tightly: bool,
}

impl PosedPart {
    /// Where the part as posed may hide itself, which its level errors and kind say
    /// (`LevelErrors`): nowhere for a linear image of the unit-sphere template (an ellipsoidal
    /// belly, a straight tendon, or a blend of two such images of one template), whose errors
    /// are relative to its size; where it folds for a tube (a bone, a cylinder's belly) and for
    /// a tendon bent along its wrapping path no tighter than its radius (its rings, square to
    /// the path, never cut each other), which are closed and do not pass through themselves;
    /// anywhere for the rest (a tendon bent tighter, a mesh from a file, a morph between two
    /// meshes).
    pub fn self_overlap(&self) -> SelfOverlap {
        match (&self.errors, self.kind) {
            (LevelErrors::Relative(_), _) => SelfOverlap::Never,
            (LevelErrors::Absolute(_), _) => SelfOverlap::AtFolds,
            (LevelErrors::Unknown, PartKind::Tendon) if !self.bent_tightly => SelfOverlap::AtFolds,
            (LevelErrors::Unknown, _) => SelfOverlap::Anywhere,
        }
    }

    /// A part of `spec`'s topology with every vertex at the origin, ready to be posed: its
    /// triangles `shared`'s where given (the caller checks they are `spec`'s), else its own.
    pub(crate) fn new(spec: PartSpec, owner: Owner, shared: Option<Arc<[[u32; 3]]>>) -> PosedPart {
        let level_vertices = (spec.coarser.reaches().iter().copied())
            .chain([reach(&spec.triangles)])
            .map(|n| n.min(spec.vertices))
            .collect();
        PosedPart {
            kind: spec.kind,
            name: spec.name,
            colour: spec.colour,
            positions: vec![Vec3::ZERO; spec.vertices],
            triangles: shared.unwrap_or_else(|| spec.triangles.into()),
            coarser: spec.coarser,
            level_vertices,
            errors: spec.errors,
            fibre_axis: Vec3::ZERO,
            owner,
            offsets: vec![Vec3::ZERO; spec.vertices],
            template_map: None,
            bent_tightly: false,
        }
    }

    /// The number of the finest level of detail, the part's own triangles: after its
    /// shallower levels ([`PosedPart::levels`]; 0 for a mesh).
    pub fn finest_level(&self) -> u32 {
        self.coarser.len() as u32
    }

    /// Its shallower levels of detail.
    pub fn levels(&self) -> &Levels {
        &self.coarser
    }

    /// The depth whose edge bound ([`crate::edge_bound`]) level `level`'s edges keep within:
    /// for the finest, the depth the part was built at (0 for a mesh).
    pub fn level_depth(&self, level: u32) -> u32 {
        let levels = &self.coarser;
        levels
            .depths()
            .get(level as usize)
            .copied()
            .unwrap_or(levels.depth())
    }

    /// How far level `level`'s surface may lie from the finest level's, in metres (`detail`);
    /// `None` where it is not known.
    pub fn level_error(&self, level: u32) -> Option<f32> {
        let radius = crate::detail::bounding_sphere(&self.positions)?.1;
        self.errors.at(level, radius)
    }

    /// The triangles of level `level` (the finest beyond it), over [`PosedPart::positions`].
    pub fn triangles_at(&self, level: u32) -> &[[u32; 3]] {
        self.coarser.triangles(level).unwrap_or(&self.triangles)
    }

    /// The vertices level `level`'s triangles reach (the finest level's beyond it): a prefix of
    /// [`PosedPart::positions`], which is all a frame drawing that level transforms.
    pub fn positions_at(&self, level: u32) -> &[Vec3] {
        let levels = self.level_vertices.len();
        let reach = self.level_vertices[(level as usize).min(levels - 1)];
        &self.positions[..reach.min(self.positions.len())]
    }

    /// Enclosed volume, by the divergence theorem (m³).
    pub fn volume(&self) -> f64 {
        enclosed_volume(&self.positions, &self.triangles)
    }

    /// A copy as a plain mesh.
    pub fn to_mesh(&self) -> Mesh {
        Mesh {
            positions: self.positions.clone(),
            triangles: self.triangles.to_vec(),
        }
    }
}

/// Lengths of one muscle in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MuscleLengths {
    /// Along the path from origin to insertion.
    pub path: f64,
    pub belly: f64,
}
