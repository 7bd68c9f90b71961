//! An animated scene: a model's muscles and bones posed frame by frame, ready for the renderer.
//!
//! [`Animation`] is built from a [`Model`] and [`Settings`]. Building fixes every part's
//! triangles (they depend on the model and the subdivision depth only); [`Animation::pose`] then
//! writes one frame's positions into a reusable [`PosedScene`] without allocating, so a slider
//! can re-pose 200k-triangle bellies every few milliseconds. Changing the contraction, frame
//! count or mode with [`Animation::set_settings`] keeps the rigs; changing the depth rebuilds
//! them.
//!
//! Frames run from relaxed (frame 0) to the chosen degree or tension (frame N − 1), in one of
//! two ways ([`FrameMode`]): `Exact` evaluates the contraction law at each frame's own degree,
//! so every frame keeps volume; `Morph` poses only the relaxed and final frames and blends
//! vertices linearly between them, as the original method did (see `morph`). Both ends come
//! from the same rig, so they share topology and correspond by index.
//!
//! World space is in metres, y up. Isotonic contraction of a hinged model turns its hinge, and
//! each attached muscle takes the length its attachments give; an isometric one holds the hinge
//! at its hold angle. In a model without a hinge each muscle shortens by its own maximum
//! shortening; so do `mesh` muscles, which have no attachments, in any model.
//!
//! Each [`PosedPart`] is one closed mesh (a belly, a tendon or a bone) with its kind, name,
//! linear-RGB colour, fibre axis and muscle index; [`PosedScene::muscles`] holds each muscle's
//! readouts for the frame (length, volume measured on the mesh, Hill force, normalised fibre
//! length, activation). `force::force_length_curves` gives the curves to plot them against.
//!
//! ```
//! use myomorph_core::{preset_json, Animation, FrameMode, Model, PosedScene, Settings};
//!
//! let model = Model::from_json(preset_json("arm").unwrap())?;
//! let mut animation = Animation::new(&model, Settings { depth: 3, frames: 30, ..Settings::default() })?;
//! let mut scene = PosedScene::default();
//! animation.pose(29, &mut scene)?; // allocates the parts once
//! animation.set_settings(Settings { mode: FrameMode::Morph, ..*animation.settings() })?;
//! animation.pose(15, &mut scene)?; // same depth: overwrites positions only
//! let biceps = &scene.muscles[0];
//! assert!(biceps.belly_length < biceps.relaxed_belly_length);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec3;
use serde::Serialize;

use crate::contraction::{Contraction, ContractionKind};
use crate::curve::belly_frame;
use crate::limits::{MAX_DEPTH, MAX_FRAMES, MIN_FRAMES};
use crate::mesh::Mesh;
use crate::model::{Bone, Model};
use crate::muscle::cylinder::{Section, Tube};
use crate::muscle::path::Placement;
use crate::muscle::{profile_at, Pose, Rig, Templates};
use crate::posed::{MuscleLengths, Owner, PartKind, PartSpec, PosedPart};

/// How the frames between relaxed and final are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrameMode {
    /// Every frame from the contraction law at its own degree or tension.
    #[default]
    Exact,
    /// Every frame a linear blend of the relaxed and final meshes.
    Morph,
}

/// Everything about an animation that is not the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Isotonic or isometric.
    pub contraction: ContractionKind,
    /// The final frame's degree (isotonic) or tension (isometric), in [0, 1].
    pub amount: f64,
    /// Overrides every muscle's isometric k when given.
    pub bulge: Option<f64>,
    /// N, from 2 to 240.
    pub frames: usize,
    /// How the frames between relaxed and final are made.
    pub mode: FrameMode,
    /// Subdivision depth, 0 to 7: a belly has 12·4^depth triangles.
    pub depth: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            contraction: ContractionKind::Isotonic,
            amount: 1.0,
            bulge: None,
            frames: 30,
            mode: FrameMode::Exact,
            depth: 4,
        }
    }
}

impl Settings {
    /// Checks every setting against its range, naming the first one out of it.
    pub fn validate(&self) -> Result<(), SceneError> {
        let setting = |name, message: String| Err(SceneError::Setting { name, message });
        if !(0.0..=1.0).contains(&self.amount) {
            return setting(
                "amount",
                format!("degree or tension must be in [0, 1], got {}", self.amount),
            );
        }
        if let Some(k) = self.bulge {
            if !(k > 0.0 && k <= 10.0) {
                return setting("bulge", format!("k must be in (0, 10], got {k}"));
            }
        }
        if !(MIN_FRAMES..=MAX_FRAMES).contains(&self.frames) {
            return setting(
                "frames",
                format!(
                    "must be from {MIN_FRAMES} to {MAX_FRAMES}, got {}",
                    self.frames
                ),
            );
        }
        if self.depth > MAX_DEPTH {
            return setting(
                "depth",
                format!("must be from 0 to {MAX_DEPTH}, got {}", self.depth),
            );
        }
        Ok(())
    }
}

/// Why an animation cannot be built or posed.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneError {
    /// A setting is out of its range.
    Setting {
        /// The setting's field name in [`Settings`].
        name: &'static str,
        /// What its range is, and the value given.
        message: String,
    },
    /// A muscle cannot take the shape a frame asks of it.
    Muscle {
        /// The muscle's name in the model.
        muscle: String,
        /// What goes wrong with it.
        message: String,
    },
    /// A frame past the animation's last.
    FrameOutOfRange {
        /// The frame asked for.
        frame: usize,
        /// Frames in the animation.
        frames: usize,
    },
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SceneError::Setting { name, message } => write!(f, "{name}: {message}"),
            SceneError::Muscle { muscle, message } => write!(f, "muscle {muscle:?}: {message}"),
            SceneError::FrameOutOfRange { frame, frames } => {
                write!(
                    f,
                    "frame {frame} does not exist: the animation has frames 0 to {}",
                    frames - 1
                )
            }
        }
    }
}

impl std::error::Error for SceneError {}

/// What the page shows about one muscle in the current frame, in SI units; the page reads it
/// as JSON with camel-case names.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct MuscleReadout {
    /// The muscle's name in the model.
    pub name: String,
    /// The muscle's kind as the model format names it (`ellipsoid`, `bellies`, ...).
    pub kind: &'static str,
    /// Length of the line of action from origin to insertion, tendons included (m).
    pub length: f64,
    /// [`MuscleReadout::length`] in frame 0.
    pub relaxed_length: f64,
    /// The belly's length along the path (m).
    pub belly_length: f64,
    /// The belly's length relaxed (m).
    pub relaxed_belly_length: f64,
    /// Enclosed by the muscle's bellies, measured on the meshes (m³).
    pub volume: f64,
    /// [`MuscleReadout::volume`] in frame 0.
    pub relaxed_volume: f64,
    /// The Hill-type estimate (N).
    pub force: f64,
    /// The force at full activation and optimal fibre length (N).
    pub max_force: f64,
    /// Fibre length over optimal fibre length.
    pub fibre_length: f64,
    /// In [0, 1].
    pub activation: f64,
}

/// The relaxed and final positions that morph mode blends, kept while the settings that made
/// them stand.
#[derive(Clone, Debug, Default)]
struct MorphEnds {
    key: Option<(u64, ContractionKind, u64, Option<u64>)>,
    relaxed: Vec<Vec<Vec3>>,
    contracted: Vec<Vec<Vec3>>,
    relaxed_lengths: Vec<MuscleLengths>,
    contracted_lengths: Vec<MuscleLengths>,
}

/// Copies every part's positions into `into`, reusing its buffers when they fit.
fn keep_positions(parts: &[PosedPart], into: &mut Vec<Vec<Vec3>>) {
    into.resize_with(parts.len(), Vec::new);
    for (kept, part) in into.iter_mut().zip(parts) {
        kept.clone_from(&part.positions);
    }
}

/// One frame of an animation. Make it once with `PosedScene::default()` and hand it to
/// [`Animation::pose`] for every frame: the first call allocates, later ones only overwrite.
#[derive(Clone, Debug, Default)]
pub struct PosedScene {
    /// Every part in scene order: the bones, then each muscle's parts in turn.
    pub parts: Vec<PosedPart>,
    /// Each muscle's readouts in this frame, in model order.
    pub muscles: Vec<MuscleReadout>,
    /// The frame posed, from 0.
    pub frame: usize,
    /// The hinge's angle in this frame (rad), where the model has a hinge.
    pub hinge_angle: Option<f64>,
    built: Option<u64>,
    /// Each muscle's lengths in this frame, kept here so posing allocates nothing.
    lengths: Vec<MuscleLengths>,
    morph: MorphEnds,
}

impl PosedScene {
    /// Triangles in all parts.
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.triangles.len()).sum()
    }
}

/// A rigid bone, posed once relaxed and then only turned by the hinge.
struct BoneRig {
    relaxed: Mesh,
    moving: bool,
}

impl BoneRig {
    /// Bones are capped with domes as round as their ends.
    const DOME: f64 = 1.0;

    fn new(bone: &Bone, moving: bool, depth: u32) -> BoneRig {
        let tube = Tube::for_depth(depth);
        let axis = (bone.to - bone.from).normalize();
        let frame = belly_frame(axis, axis.any_orthonormal_vector());
        let last = (tube.sections - 1) as f64;
        let relaxed = tube.mesh(
            |j| {
                let u = j as f64 / last;
                let r = bone.radius * profile_at(&bone.profile, u);
                Section {
                    centre: bone.from.lerp(bone.to, u),
                    across: frame.x_axis * r,
                    through: frame.y_axis * r,
                }
            },
            Self::DOME,
        );
        BoneRig { relaxed, moving }
    }
}

/// Identifies a build, so that a [`PosedScene`] knows whether its topology is current.
static BUILDS: AtomicU64 = AtomicU64::new(1);

/// A model's contraction as a sequence of frames.
pub struct Animation {
    model: Model,
    settings: Settings,
    build: u64,
    templates: Templates,
    rigs: Vec<Rig>,
    bones: Vec<BoneRig>,
    /// Each muscle's parts among the scene's (bones first, then each muscle's in turn).
    ranges: Vec<std::ops::Range<usize>>,
    triangle_count: usize,
    /// Each muscle's path length and belly volume in frame 0.
    relaxed_lengths: Vec<f64>,
    relaxed_volumes: Vec<f64>,
}

impl Animation {
    /// Checks `settings`, builds the rigs of `model`'s muscles and bones, and measures frame 0.
    pub fn new(model: &Model, settings: Settings) -> Result<Animation, SceneError> {
        settings.validate()?;
        let templates = Templates::new(settings.depth);
        let rigs = model
            .muscles
            .iter()
            .map(|m| {
                Rig::new(m, &templates).map_err(|message| SceneError::Muscle {
                    muscle: m.name.clone(),
                    message,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let bones: Vec<BoneRig> = model
            .bones
            .iter()
            .map(|b| {
                BoneRig::new(
                    b,
                    model
                        .hinge
                        .as_ref()
                        .is_some_and(|h| h.bones.contains(&b.name)),
                    settings.depth,
                )
            })
            .collect();
        let mut animation = Animation {
            model: model.clone(),
            settings,
            build: BUILDS.fetch_add(1, Ordering::Relaxed),
            templates,
            rigs,
            bones,
            ranges: Vec::new(),
            triangle_count: 0,
            relaxed_lengths: Vec::new(),
            relaxed_volumes: Vec::new(),
        };
        let specs = animation.part_specs();
        animation.triangle_count = specs.iter().map(|(s, _)| s.triangles.len()).sum();
        let mut start = animation.bones.len();
        for (i, _) in animation.rigs.iter().enumerate() {
            let end = start
                + specs[start..]
                    .iter()
                    .take_while(|(_, m)| *m == Owner::Muscle(i))
                    .count();
            animation.ranges.push(start..end);
            start = end;
        }
        let mut relaxed = animation.scene_from(specs);
        animation.pose_at(0.0, &mut relaxed.parts, &mut relaxed.lengths)?;
        animation.relaxed_lengths = relaxed.lengths.iter().map(|l| l.path).collect();
        animation.relaxed_volumes = animation
            .ranges
            .iter()
            .map(|r| belly_volume(&relaxed.parts[r.clone()]))
            .collect();
        Ok(animation)
    }

    /// Every part in scene order (bones, then each muscle's parts) and its owner. Made afresh
    /// for each new [`PosedScene`], so that the triangles live in the scenes only.
    fn part_specs(&self) -> Vec<(PartSpec, Owner)> {
        let bones = self.model.bones.iter().zip(&self.bones).enumerate();
        let bones = bones.map(|(j, (bone, rig))| {
            let spec = PartSpec {
                kind: PartKind::Bone,
                name: bone.name.clone(),
                colour: bone.colour,
                vertices: rig.relaxed.positions.len(),
                triangles: rig.relaxed.triangles.clone(),
            };
            (spec, Owner::Bone(j))
        });
        let muscles = self
            .rigs
            .iter()
            .zip(&self.model.muscles)
            .enumerate()
            .flat_map(|(i, (rig, muscle))| {
                rig.parts(muscle, &self.templates)
                    .into_iter()
                    .map(move |spec| (spec, Owner::Muscle(i)))
            });
        bones.chain(muscles).collect()
    }

    /// The model animated.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The settings in force.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Takes new settings; rebuilds the rigs only when the depth changes.
    pub fn set_settings(&mut self, settings: Settings) -> Result<(), SceneError> {
        settings.validate()?;
        if settings.depth != self.settings.depth {
            *self = Animation::new(&self.model, settings)?;
        } else {
            self.settings = settings;
        }
        Ok(())
    }

    /// N, the number of frames.
    pub fn frame_count(&self) -> usize {
        self.settings.frames
    }

    /// The degree or tension at `frame`: 0 at frame 0, the settings' amount at frame N − 1.
    pub fn amount_at(&self, frame: usize) -> f64 {
        self.settings.amount * frame as f64 / (self.settings.frames - 1) as f64
    }

    /// Total triangles in every frame.
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    fn allocate(&self) -> PosedScene {
        self.scene_from(self.part_specs())
    }

    fn scene_from(&self, specs: Vec<(PartSpec, Owner)>) -> PosedScene {
        let parts = specs
            .into_iter()
            .map(|(spec, muscle)| PosedPart::new(spec, muscle))
            .collect();
        let muscles = self
            .model
            .muscles
            .iter()
            .map(|m| MuscleReadout {
                name: m.name.clone(),
                kind: m.shape.kind_name(),
                length: 0.0,
                belly_length: 0.0,
                relaxed_belly_length: 0.0,
                volume: 0.0,
                relaxed_length: 0.0,
                relaxed_volume: 0.0,
                max_force: m.force.max_force,
                force: 0.0,
                fibre_length: 0.0,
                activation: 0.0,
            })
            .collect();
        let lengths = self.rigs.iter().map(Rig::relaxed_lengths).collect();
        PosedScene {
            parts,
            muscles,
            frame: 0,
            hinge_angle: None,
            built: Some(self.build),
            lengths,
            morph: MorphEnds::default(),
        }
    }

    /// Poses every part at degree or tension `amount`, writing each muscle's lengths.
    fn pose_at(
        &self,
        amount: f64,
        parts: &mut [PosedPart],
        lengths: &mut [MuscleLengths],
    ) -> Result<(), SceneError> {
        let kind = self.settings.contraction;
        let hinge = self
            .model
            .hinge
            .as_ref()
            .map(|h| (h, h.angle(kind, amount)));
        let placement = Placement { hinge };
        let rotation = placement.rotation();
        for (part, rig) in parts.iter_mut().zip(&self.bones) {
            match rotation {
                Some((pivot, q)) if rig.moving => {
                    let (pivot, q) = (pivot.as_vec3(), q.as_quat());
                    for (p, &r) in part.positions.iter_mut().zip(&rig.relaxed.positions) {
                        *p = pivot + q * (r - pivot);
                    }
                }
                _ => part.positions.copy_from_slice(&rig.relaxed.positions),
            }
        }
        for (((rig, muscle), range), out) in self
            .rigs
            .iter()
            .zip(&self.model.muscles)
            .zip(&self.ranges)
            .zip(lengths)
        {
            let contraction = Contraction {
                kind,
                amount,
                bulge: self.settings.bulge.unwrap_or(muscle.contraction.bulge),
            };
            let pose = Pose {
                placement,
                contraction,
            };
            *out = rig
                .pose(&pose, &self.templates, &mut parts[range.clone()])
                .map_err(|message| SceneError::Muscle {
                    muscle: muscle.name.clone(),
                    message,
                })?;
        }
        Ok(())
    }

    /// Writes frame `frame` into `scene`, allocating only when `scene` was made for another
    /// build (or is new).
    pub fn pose(&self, frame: usize, scene: &mut PosedScene) -> Result<(), SceneError> {
        if frame >= self.settings.frames {
            return Err(SceneError::FrameOutOfRange {
                frame,
                frames: self.settings.frames,
            });
        }
        if scene.built != Some(self.build) {
            *scene = self.allocate();
        }
        let amount = self.amount_at(frame);
        match self.settings.mode {
            FrameMode::Exact => self.pose_at(amount, &mut scene.parts, &mut scene.lengths)?,
            FrameMode::Morph => self.pose_morphed(frame, scene)?,
        }
        let kind = self.settings.contraction;
        for (i, ((readout, muscle), range)) in scene
            .muscles
            .iter_mut()
            .zip(&self.model.muscles)
            .zip(&self.ranges)
            .enumerate()
        {
            let relaxed = self.rigs[i].relaxed_lengths();
            let l = scene.lengths[i];
            let fibre = muscle.force.normalised_fibre_length(l.belly, relaxed.belly);
            let activation = match kind {
                ContractionKind::Isotonic => muscle.force.isotonic_activation,
                ContractionKind::Isometric => amount,
            };
            *readout = MuscleReadout {
                name: std::mem::take(&mut readout.name),
                kind: readout.kind,
                length: l.path,
                belly_length: l.belly,
                relaxed_belly_length: relaxed.belly,
                volume: belly_volume(&scene.parts[range.clone()]),
                relaxed_length: self.relaxed_lengths[i],
                relaxed_volume: self.relaxed_volumes[i],
                max_force: muscle.force.max_force,
                force: muscle.force.force(activation, fibre),
                fibre_length: fibre,
                activation,
            };
        }
        scene.frame = frame;
        scene.hinge_angle = self.model.hinge.as_ref().map(|h| h.angle(kind, amount));
        Ok(())
    }

    /// Morph mode: blends the relaxed and final poses, computing them only when the
    /// contraction settings change (into buffers allocated the first time).
    fn pose_morphed(&self, frame: usize, scene: &mut PosedScene) -> Result<(), SceneError> {
        let s = &self.settings;
        let key = (
            self.build,
            s.contraction,
            s.amount.to_bits(),
            s.bulge.map(f64::to_bits),
        );
        let ends = &mut scene.morph;
        if ends.key != Some(key) {
            ends.key = None;
            self.pose_at(0.0, &mut scene.parts, &mut scene.lengths)?;
            keep_positions(&scene.parts, &mut ends.relaxed);
            ends.relaxed_lengths.clone_from(&scene.lengths);
            self.pose_at(s.amount, &mut scene.parts, &mut scene.lengths)?;
            keep_positions(&scene.parts, &mut ends.contracted);
            ends.contracted_lengths.clone_from(&scene.lengths);
            ends.key = Some(key);
        }
        let t = frame as f64 / (s.frames - 1) as f64;
        for ((part, from), to) in scene
            .parts
            .iter_mut()
            .zip(&ends.relaxed)
            .zip(&ends.contracted)
        {
            crate::morph::blend(from, to, t as f32, &mut part.positions);
        }
        for ((l, a), b) in scene
            .lengths
            .iter_mut()
            .zip(&ends.relaxed_lengths)
            .zip(&ends.contracted_lengths)
        {
            *l = MuscleLengths {
                path: a.path + (b.path - a.path) * t,
                belly: a.belly + (b.belly - a.belly) * t,
            };
        }
        Ok(())
    }
}

fn belly_volume(parts: &[PosedPart]) -> f64 {
    parts
        .iter()
        .filter(|p| p.kind == PartKind::Belly)
        .map(PosedPart::volume)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    fn preset(id: &str) -> Model {
        Model::from_json(presets::preset_json(id).unwrap()).unwrap_or_else(|e| panic!("{id}: {e}"))
    }

    fn settings(
        contraction: ContractionKind,
        mode: FrameMode,
        depth: u32,
        frames: usize,
    ) -> Settings {
        Settings {
            contraction,
            amount: 1.0,
            bulge: None,
            frames,
            mode,
            depth,
        }
    }

    #[test]
    fn exact_frames_keep_every_muscles_volume_in_every_preset() {
        for id in presets::PRESET_IDS {
            let model = preset(id);
            for kind in [ContractionKind::Isotonic, ContractionKind::Isometric] {
                let animation =
                    Animation::new(&model, settings(kind, FrameMode::Exact, 3, 9)).unwrap();
                let mut scene = PosedScene::default();
                for frame in 0..animation.frame_count() {
                    animation.pose(frame, &mut scene).unwrap();
                    for m in &scene.muscles {
                        let drift = (m.volume - m.relaxed_volume).abs() / m.relaxed_volume;
                        assert!(
                            drift < 1e-3,
                            "{id} {kind:?} frame {frame} {}: volume {:e} vs relaxed {:e} (drift {:.4}%)",
                            m.name,
                            m.volume,
                            m.relaxed_volume,
                            100.0 * drift
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn every_preset_poses_closed_meshes_with_sane_bounds() {
        for id in presets::PRESET_IDS {
            let model = preset(id);
            let animation = Animation::new(
                &model,
                settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 3),
            )
            .unwrap();
            let mut scene = PosedScene::default();
            for frame in [0, 2] {
                animation.pose(frame, &mut scene).unwrap();
                for part in &scene.parts {
                    let mesh = part.to_mesh();
                    mesh.check_closed()
                        .unwrap_or_else(|e| panic!("{id} frame {frame} {}: {e}", part.name));
                    let (lo, hi) = mesh.bounds();
                    let size = hi - lo;
                    assert!(
                        lo.is_finite() && hi.is_finite() && lo.abs().max_element() < 1.0 && hi.abs().max_element() < 1.0,
                        "{id} frame {frame} {}: bounds {lo} .. {hi} leave the metre around the origin",
                        part.name
                    );
                    assert!(
                        size.min_element() > 1e-3,
                        "{id} frame {frame} {}: flat bounds {size}",
                        part.name
                    );
                    assert!(
                        part.volume() > 0.0,
                        "{id} frame {frame} {}: volume {}",
                        part.name,
                        part.volume()
                    );
                }
            }
        }
    }

    #[test]
    fn fusiform_isotonic_shortens_the_belly_by_its_maximum_and_keeps_tendon_length() {
        let model = preset("fusiform");
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 3, 5),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        animation.pose(0, &mut scene).unwrap();
        let relaxed = scene.muscles[0].clone();
        animation.pose(4, &mut scene).unwrap();
        let full = &scene.muscles[0];
        let shortening = relaxed.belly_length - full.belly_length;
        assert!(
            (shortening - 0.3 * 0.1).abs() < 1e-9,
            "belly shortened by {shortening} m, want 0.03"
        );
        let tendons = (
            relaxed.length - relaxed.belly_length,
            full.length - full.belly_length,
        );
        assert!(
            (tendons.0 - 0.04).abs() < 1e-9 && (tendons.1 - 0.04).abs() < 1e-9,
            "tendons {tendons:?}"
        );
        // The belly's tip reaches the insertion tendon: the insertion moved by the shortening.
        let belly_max_x = |s: &PosedScene| {
            s.parts[0]
                .positions
                .iter()
                .map(|p| p.x)
                .fold(f32::MIN, f32::max)
        };
        animation.pose(0, &mut scene).unwrap();
        let x0 = belly_max_x(&scene);
        animation.pose(4, &mut scene).unwrap();
        let moved = (x0 - belly_max_x(&scene)) as f64;
        assert!(
            (moved - 0.03).abs() < 1e-5,
            "the belly's far tip moved {moved} m, want 0.03"
        );
    }

    #[test]
    fn isometric_contraction_keeps_length_and_widens_by_k() {
        let model = preset("fusiform");
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isometric, FrameMode::Exact, 3, 3),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        animation.pose(2, &mut scene).unwrap();
        let m = &scene.muscles[0];
        assert!(
            (m.belly_length - 0.1).abs() < 1e-12,
            "belly length {}",
            m.belly_length
        );
        let (lo, hi) = scene.parts[0].to_mesh().bounds();
        let ratio = ((hi.y - lo.y) / (hi.z - lo.z)) as f64;
        assert!(
            (ratio - 1.5 * 1.5).abs() < 1e-4,
            "width/thickness {ratio}, want (1 − 1 + 1.5)·1.5 = 2.25"
        );
        assert_eq!(m.activation, 1.0);
        let overridden = Settings {
            bulge: Some(2.0),
            ..*animation.settings()
        };
        let animation = Animation::new(&model, overridden).unwrap();
        animation.pose(1, &mut scene).unwrap();
        let (lo, hi) = scene.parts[0].to_mesh().bounds();
        let ratio = ((hi.y - lo.y) / (hi.z - lo.z)) as f64;
        assert!(
            (ratio - 1.5 * 1.5).abs() < 1e-4,
            "halfway with k = 2: width/thickness {ratio}, want (1 − 0.5 + 1)·1.5 = 2.25"
        );
    }

    /// Counts this thread's allocations, so a test can show that posing allocates nothing.
    mod counting {
        use std::alloc::{GlobalAlloc, Layout, System};
        use std::cell::Cell;

        thread_local!(static ALLOCATIONS: Cell<usize> = const { Cell::new(0) });

        pub struct Counting;

        // SAFETY: every call is forwarded unchanged to the system allocator.
        unsafe impl GlobalAlloc for Counting {
            unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
                let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
                unsafe { System.alloc(layout) }
            }
            unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
                unsafe { System.dealloc(ptr, layout) }
            }
            unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
                let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
                unsafe { System.realloc(ptr, layout, size) }
            }
        }

        #[global_allocator]
        static COUNTING: Counting = Counting;

        pub fn allocations() -> usize {
            ALLOCATIONS.with(Cell::get)
        }
    }

    #[test]
    fn posing_allocates_nothing_after_the_first_frame() {
        for id in presets::PRESET_IDS {
            let model = preset(id);
            for mode in [FrameMode::Exact, FrameMode::Morph] {
                let mut animation =
                    Animation::new(&model, settings(ContractionKind::Isotonic, mode, 2, 10))
                        .unwrap();
                let mut scene = PosedScene::default();
                animation.pose(0, &mut scene).unwrap();
                // Morph mode keeps its end poses on the first change of contraction, too.
                animation
                    .set_settings(Settings {
                        amount: 0.5,
                        ..*animation.settings()
                    })
                    .unwrap();
                animation.pose(1, &mut scene).unwrap();
                let before = counting::allocations();
                for (kind, amount) in [
                    (ContractionKind::Isotonic, 0.8),
                    (ContractionKind::Isometric, 0.3),
                ] {
                    animation
                        .set_settings(Settings {
                            contraction: kind,
                            amount,
                            ..*animation.settings()
                        })
                        .unwrap();
                    for frame in 0..10 {
                        animation.pose(frame, &mut scene).unwrap();
                    }
                }
                let made = counting::allocations() - before;
                assert_eq!(
                    made, 0,
                    "{id} {mode:?}: posing 20 frames made {made} allocations"
                );
            }
        }
    }

    #[test]
    fn posing_again_reuses_every_buffer() {
        let model = preset("arm");
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 3, 10),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        animation.pose(0, &mut scene).unwrap();
        let buffers: Vec<_> = scene
            .parts
            .iter()
            .map(|p| (p.positions.as_ptr(), p.triangles.as_ptr()))
            .collect();
        for frame in 1..10 {
            animation.pose(frame, &mut scene).unwrap();
        }
        let again: Vec<_> = scene
            .parts
            .iter()
            .map(|p| (p.positions.as_ptr(), p.triangles.as_ptr()))
            .collect();
        assert!(buffers == again, "posing moved a part's buffers");
    }

    /// Arc length of a Bézier by fine sampling, independent of the path's own table; with a
    /// wrap cylinder about z (as the arm's), each sample inside it moved out to its surface.
    fn bezier_length(p: [glam::DVec3; 4], wrap: Option<&crate::curve::WrapCylinder>) -> f64 {
        let at = |u: f64| {
            let v = 1.0 - u;
            let q = p[0] * (v * v * v)
                + p[1] * (3.0 * v * v * u)
                + p[2] * (3.0 * v * u * u)
                + p[3] * (u * u * u);
            match wrap {
                Some(w) => {
                    assert_eq!(w.axis, glam::DVec3::Z);
                    let off = glam::DVec3::new(q.x - w.centre.x, q.y - w.centre.y, 0.0);
                    let d = off.length();
                    if d < w.radius {
                        q + off * (w.radius / d - 1.0)
                    } else {
                        q
                    }
                }
                None => q,
            }
        };
        (1..=4000)
            .map(|i| (at(i as f64 / 4000.0) - at((i - 1) as f64 / 4000.0)).length())
            .sum()
    }

    #[test]
    fn arm_lengths_follow_the_attachments_as_the_elbow_turns() {
        use crate::model::MuscleShape;
        let model = preset("arm");
        let hinge = model.hinge.clone().unwrap();
        let frames = 8;
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 2, frames),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        let mut relaxed = Vec::new();
        for frame in 0..frames {
            animation.pose(frame, &mut scene).unwrap();
            let angle = 140f64.to_radians() * frame as f64 / (frames - 1) as f64;
            assert!(
                (scene.hinge_angle.unwrap() - angle).abs() < 1e-9,
                "frame {frame}: angle {:?}",
                scene.hinge_angle
            );
            // Turn the forearm's attachments by hand: about z through the pivot at the origin.
            let turn = |a: &crate::model::Attachment| match a.bone.as_deref() {
                Some("ulna" | "radius") => {
                    let (s, c) = angle.sin_cos();
                    glam::DVec3::new(
                        c * a.point.x - s * a.point.y,
                        s * a.point.x + c * a.point.y,
                        a.point.z,
                    )
                }
                _ => a.point,
            };
            for (muscle, readout) in model.muscles.iter().zip(&scene.muscles) {
                let expected = match &muscle.shape {
                    MuscleShape::Ellipsoid(e) => {
                        turn(&e.path.insertion).distance(turn(&e.path.origin))
                    }
                    MuscleShape::Bellies(b) => {
                        let [c1, c2] = b.path.controls.as_ref().unwrap();
                        bezier_length(
                            [
                                turn(&b.path.origin),
                                turn(c1),
                                turn(c2),
                                turn(&b.path.insertion),
                            ],
                            b.path.wrap.as_ref(),
                        )
                    }
                    MuscleShape::Cylinder(c) => {
                        let [c1, c2] = c.path.controls.as_ref().unwrap();
                        let points = [
                            turn(&c.path.origin),
                            turn(c1),
                            turn(c2),
                            turn(&c.path.insertion),
                        ];
                        let wrapped = bezier_length(points, c.path.wrap.as_ref());
                        // The triceps wrap the back of the elbow once it bends far enough.
                        if c.path.wrap.is_some() && frame == frames - 1 {
                            assert!(
                                wrapped > bezier_length(points, None) + 1e-4,
                                "{}: the path does not wrap the elbow at full flexion",
                                muscle.name
                            );
                        }
                        wrapped
                    }
                    MuscleShape::Mesh(_) => panic!("{}: the arm has no mesh muscles", muscle.name),
                };
                let error = (readout.length - expected).abs() / expected;
                assert!(
                    error < 2e-4,
                    "frame {frame} ({:.0}°) {}: length {:.5} m, attachments give {expected:.5} m",
                    angle.to_degrees(),
                    readout.name,
                    readout.length
                );
            }
            if frame == 0 {
                relaxed = scene.muscles.clone();
            }
        }
        assert_eq!(hinge.bones, ["ulna", "radius"]);
        for (before, after) in relaxed.iter().zip(&scene.muscles) {
            let change = after.belly_length / before.belly_length - 1.0;
            let flexor = !before.name.starts_with("TRI");
            assert!(
                if flexor { change < -0.1 } else { change > 0.05 },
                "{}: belly length changed by {:+.1}% from 0° to 140°",
                before.name,
                100.0 * change
            );
        }
    }

    #[test]
    fn the_triceps_tendons_wrap_the_elbow_instead_of_cutting_through_it() {
        let model = preset("arm");
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 2),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        animation.pose(1, &mut scene).unwrap();
        let mut checked = 0;
        for muscle in &model.muscles {
            let crate::model::MuscleShape::Cylinder(c) = &muscle.shape else {
                continue;
            };
            let Some(wrap) = c.path.wrap else { continue };
            let name = format!("{} (insertion tendon)", muscle.name);
            let tendon = scene.parts.iter().find(|p| p.name == name).unwrap();
            // Each ring of the tendon is centred on the path, which runs on the cylinder or
            // outside it: no vertex is deeper inside than the tendon's radius.
            let deepest = tendon
                .positions
                .iter()
                .map(|p| wrap.distance(p.as_dvec3()))
                .fold(f64::INFINITY, f64::min);
            let limit = wrap.radius - c.path.tendons.radius - 1e-5;
            assert!(
                deepest > limit,
                "{name}: a vertex {deepest:.4} m from the axis (at least {limit:.4})"
            );
            checked += 1;
        }
        assert_eq!(checked, 3, "the three heads of the triceps wrap");
    }

    #[test]
    fn arm_isometric_holds_the_elbow_and_raises_tension() {
        let model = preset("arm");
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isometric, FrameMode::Exact, 2, 5),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        animation.pose(0, &mut scene).unwrap();
        let first = scene.muscles.clone();
        animation.pose(4, &mut scene).unwrap();
        assert!(
            (scene.hinge_angle.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
            "angle {:?}",
            scene.hinge_angle
        );
        for (a, b) in first.iter().zip(&scene.muscles) {
            assert_eq!(
                a.length, b.length,
                "{}: length changed under isometric contraction",
                a.name
            );
            assert_eq!(
                (a.activation, b.activation),
                (0.0, 1.0),
                "{}: activation",
                a.name
            );
            assert!(
                b.force > a.force,
                "{}: force {} N → {} N",
                a.name,
                a.force,
                b.force
            );
        }
    }

    #[test]
    fn arm_at_depth_five_has_about_two_hundred_thousand_triangles() {
        let model = preset("arm");
        let counts: Vec<usize> = (3..=5)
            .map(|depth| {
                Animation::new(
                    &model,
                    settings(ContractionKind::Isotonic, FrameMode::Exact, depth, 2),
                )
                .unwrap()
                .triangle_count()
            })
            .collect();
        assert!(
            (180_000..=220_000).contains(&counts[2]),
            "depth 5: {} triangles",
            counts[2]
        );
        assert!(
            counts[0] * 12 < counts[2] && counts[2] < counts[0] * 20,
            "counts by depth 3..5: {counts:?}"
        );
    }

    /// The largest relative volume drift of any muscle over every frame of every preset.
    fn largest_drift(mode: FrameMode) -> (f64, String) {
        let mut worst = (0.0, String::new());
        for id in presets::PRESET_IDS {
            let model = preset(id);
            for kind in [ContractionKind::Isotonic, ContractionKind::Isometric] {
                let animation = Animation::new(&model, settings(kind, mode, 3, 11)).unwrap();
                let mut scene = PosedScene::default();
                for frame in 0..animation.frame_count() {
                    animation.pose(frame, &mut scene).unwrap();
                    for m in &scene.muscles {
                        let drift = (m.volume - m.relaxed_volume).abs() / m.relaxed_volume;
                        if drift > worst.0 {
                            worst = (drift, format!("{id} {kind:?} frame {frame} {}", m.name));
                        }
                    }
                }
            }
        }
        worst
    }

    /// Morph mode's largest drift over the presets is 2.98%, in the arm's brachialis halfway
    /// through flexion, where blending the rotated ellipsoid's vertices along straight lines
    /// cuts across its turn. Exact mode stays below 0.0001%.
    #[test]
    fn morph_mode_drifts_in_volume_by_up_to_three_percent() {
        let (morph, at) = largest_drift(FrameMode::Morph);
        let (exact, _) = largest_drift(FrameMode::Exact);
        println!(
            "largest volume drift: morph {:.3}% ({at}), exact {:.5}%",
            100.0 * morph,
            100.0 * exact
        );
        assert!(
            (0.025..0.035).contains(&morph),
            "morph mode's largest drift is {:.3}% ({at})",
            100.0 * morph
        );
        assert!(
            exact < 1e-3,
            "exact mode's largest drift is {:.5}%",
            100.0 * exact
        );
    }

    #[test]
    fn morph_mode_blends_the_end_frames_linearly() {
        let model = preset("biceps");
        let exact = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 5),
        )
        .unwrap();
        let morph = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Morph, 2, 5),
        )
        .unwrap();
        let (mut first, mut last, mut middle) = (
            PosedScene::default(),
            PosedScene::default(),
            PosedScene::default(),
        );
        exact.pose(0, &mut first).unwrap();
        exact.pose(4, &mut last).unwrap();
        morph.pose(2, &mut middle).unwrap();
        for (part, (a, b)) in middle.parts.iter().zip(first.parts.iter().zip(&last.parts)) {
            let worst = part
                .positions
                .iter()
                .zip(a.positions.iter().zip(&b.positions))
                .map(|(p, (a, b))| p.distance((*a + *b) * 0.5))
                .fold(0.0, f32::max);
            assert!(
                worst < 1e-7,
                "{}: halfway frame is {worst} m from the midpoint of the end frames",
                part.name
            );
        }
        morph.pose(4, &mut middle).unwrap();
        let end = middle.parts[0].positions[10].distance(last.parts[0].positions[10]);
        assert!(
            end < 1e-7,
            "morph's last frame is {end} m from the exact last frame"
        );
    }

    #[test]
    fn bipennate_vanes_have_mirrored_fibres_at_the_pennation_angle() {
        let model = preset("bipennate");
        let animation = Animation::new(
            &model,
            settings(ContractionKind::Isotonic, FrameMode::Exact, 2, 2),
        )
        .unwrap();
        let mut scene = PosedScene::default();
        animation.pose(0, &mut scene).unwrap();
        let vanes: Vec<Vec3> = scene
            .parts
            .iter()
            .filter(|p| p.kind == PartKind::Belly)
            .map(|p| p.fibre_axis)
            .collect();
        assert_eq!(vanes.len(), 2);
        for fibre in &vanes {
            let angle = fibre.angle_between(Vec3::X).to_degrees();
            assert!(
                (angle - 14.0).abs() < 1e-3,
                "fibres at {angle}° to the line of action, want 14°"
            );
        }
        assert!(
            vanes[0].y * vanes[1].y < 0.0,
            "fibres {} and {} lean the same way",
            vanes[0],
            vanes[1]
        );
    }

    #[test]
    fn frame_out_of_range_and_bad_settings_are_errors() {
        let model = preset("fusiform");
        let animation = Animation::new(
            &model,
            Settings {
                frames: 4,
                ..Settings::default()
            },
        )
        .unwrap();
        let mut scene = PosedScene::default();
        assert_eq!(
            animation.pose(4, &mut scene),
            Err(SceneError::FrameOutOfRange {
                frame: 4,
                frames: 4
            })
        );
        for bad in [
            Settings {
                frames: 1,
                ..Settings::default()
            },
            Settings {
                frames: 241,
                ..Settings::default()
            },
            Settings {
                amount: 1.5,
                ..Settings::default()
            },
            Settings {
                amount: f64::NAN,
                ..Settings::default()
            },
            Settings {
                bulge: Some(0.0),
                ..Settings::default()
            },
            Settings {
                depth: 8,
                ..Settings::default()
            },
        ] {
            assert!(
                matches!(Animation::new(&model, bad), Err(SceneError::Setting { .. })),
                "{bad:?} was accepted"
            );
        }
    }

    #[test]
    fn a_broken_mesh_placed_in_a_model_by_hand_is_an_error_not_a_panic() {
        let mut bad = Mesh::cube();
        bad.triangles[0][0] = 99;
        let mut muscle = crate::model::Muscle::from_mesh("m", Mesh::cube(), None).unwrap();
        muscle.shape = crate::model::MuscleShape::Mesh(crate::model::MeshMuscle {
            mesh: bad,
            axis: None,
            contracted: None,
        });
        let result = Animation::new(
            &Model::from_muscles("test", vec![muscle]),
            Settings::default(),
        );
        assert!(
            matches!(&result, Err(SceneError::Muscle { message, .. }) if message.contains("vertex 99")),
            "{:?}",
            result.err()
        );
    }
}
