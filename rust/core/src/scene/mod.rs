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
//! Frames are spread evenly over the contraction's duration (`Settings::duration`), from which
//! fibre velocities and activation follow (`mechanics`).
//!
//! Each [`PosedPart`] is one closed mesh (a belly, a tendon or a bone) with its kind, name,
//! linear-RGB colour, fibre axis and muscle index; [`PosedScene::muscles`] holds each muscle's
//! readouts for the frame (`readout`: musculotendon length, what the bellies enclose together,
//! fibres, velocity, activation, forces, moment about the hinge) and [`PosedScene::joint`] the
//! hinge's angle. `force::force_length_curves` and [`Animation::moment_curves`] give the curves
//! to plot them against.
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
use std::sync::Arc;

use glam::Vec3;

use crate::contraction::ContractionKind;
use crate::curve::belly_frame;
use crate::detail::{LevelErrors, Levels};
use crate::limits::{DEFAULT_DURATION, DURATION, MAX_DEPTH, MAX_FRAMES, MIN_FRAMES};
use crate::mechanics::{moment_curves, MomentCurves};
use crate::mesh::Mesh;
use crate::model::{Bone, Model};
use crate::muscle::cylinder::Section;
use crate::muscle::path::Placement;
use crate::muscle::{profile_at, Rig, Templates, TubeTemplate};
use crate::posed::{MuscleLengths, Owner, PartKind, PartSpec, PosedPart};
use crate::volume::UnionVolume;

mod readout;

use readout::{drawn_union, joint_of, rays_for, Rays};
pub use readout::{Joint, MuscleReadout};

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
    /// Seconds from the first frame to the last, over which fibre velocities and activation
    /// are reckoned; 0 is quasi-static.
    pub duration: f64,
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
            duration: DEFAULT_DURATION,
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
        if !DURATION.contains(self.duration) {
            return setting(
                "duration",
                format!(
                    "must be from {} to {} s, got {}",
                    DURATION.min, DURATION.max, self.duration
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

/// The relaxed and final positions that morph mode blends, kept while the settings that made
/// them stand.
#[derive(Clone, Debug, Default)]
struct MorphEnds {
    key: Option<(u64, ContractionKind, u64, Option<u64>)>,
    relaxed: Vec<Vec<Vec3>>,
    contracted: Vec<Vec<Vec3>>,
    relaxed_lengths: Vec<MuscleLengths>,
    contracted_lengths: Vec<MuscleLengths>,
    /// The relaxed pose's level errors (`detail`), merged into the contracted pose's.
    relaxed_errors: Vec<LevelErrors>,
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
    /// The hinge's name and angle in this frame, where the model has a hinge.
    pub joint: Option<Joint>,
    /// The muscles' moments about the hinge together (N·m), where the model has one.
    pub net_moment: Option<f64>,
    built: Option<u64>,
    /// Whether its bellies' volumes are yet to be measured: it was posed by
    /// [`Animation::pose_leaving_volumes`], and they read NaN until
    /// [`Animation::measure_volumes`].
    volumes_due: bool,
    /// Measures the union of a muscle's bellies, keeping its buffers between frames.
    union: UnionVolume,
    /// Each belly of a muscle meshed again coarsely, to measure their union on.
    proxies: Vec<Vec<Vec3>>,
    /// Each muscle's lengths in this frame, kept here so posing allocates nothing.
    lengths: Vec<MuscleLengths>,
    morph: MorphEnds,
}

impl PosedScene {
    /// Whether its bellies' volumes are yet to be measured ([`Animation::pose_leaving_volumes`]).
    pub fn volumes_due(&self) -> bool {
        self.volumes_due
    }

    /// Triangles in all parts.
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.triangles.len()).sum()
    }
}

/// A rigid bone, posed once relaxed and then only turned by the hinge.
struct BoneRig {
    relaxed: Mesh,
    /// The bone's shallower levels, over the same vertices: the tube's.
    coarser: Arc<Levels>,
    /// How far each level lies from the finest, in metres: the bone is rigid, so posing keeps it.
    errors: Vec<f32>,
    moving: bool,
}

impl BoneRig {
    /// Bones are capped with domes as round as their ends.
    const DOME: f64 = 1.0;

    fn new(bone: &Bone, moving: bool, template: &TubeTemplate) -> BoneRig {
        let tube = &template.tube;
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
        let mut errors = Vec::new();
        tube.level_errors(&template.levels, &relaxed.positions, &mut errors);
        BoneRig {
            coarser: template.coarser.clone(),
            relaxed,
            errors,
            moving,
        }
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
    /// Each muscle's musculotendon length and belly volume in frame 0.
    relaxed_lengths: Vec<f64>,
    relaxed_volumes: Vec<f64>,
    /// How a muscle's bellies are measured together, where it has several.
    ray_axes: Vec<Option<Rays>>,
    /// Whether the readouts measure what each muscle's bellies enclose (see
    /// [`Animation::measuring`]).
    volumes: bool,
    /// The box (least and greatest corners) frame 0 lies in; empty (least above greatest)
    /// where it has no vertex.
    relaxed_bounds: (Vec3, Vec3),
    /// Each part's triangles, in scene order, as the first scene made them: every scene made
    /// after shares them, so that a frame posed ahead beside the one shown (`Session`) holds
    /// its vertices only, about half of what a scene holds.
    triangles: Vec<Arc<[[u32; 3]]>>,
}

impl Animation {
    /// Checks `settings`, builds the rigs of `model`'s muscles and bones, and measures frame 0.
    pub fn new(model: &Model, settings: Settings) -> Result<Animation, SceneError> {
        Animation::measuring(model, settings, true)
    }

    /// [`Animation::new`], or with `volumes` false the same animation whose readouts leave out
    /// what the bellies enclose: their `volume` and `relaxed_volume` are NaN. Measuring the
    /// union of a muscle's bellies is most of what posing a frame costs, and a view whose
    /// readouts nobody reads (a band of a frame another worker reports, a thumbnail) needs none
    /// of it. Everything else is the same, the posed parts bit for bit.
    pub fn measuring(
        model: &Model,
        settings: Settings,
        volumes: bool,
    ) -> Result<Animation, SceneError> {
        let (mut animation, mut relaxed) = Animation::posed_relaxed(model, settings)?;
        animation.volumes = volumes;
        animation.measure_relaxed(&mut relaxed);
        Ok(animation)
    }

    /// Whether the readouts measure the bellies' volumes ([`Animation::measuring`]).
    pub fn measures_volumes(&self) -> bool {
        self.volumes
    }

    /// Starts measuring the bellies' volumes in an animation made without them
    /// ([`Animation::measuring`]), and measures them in `scene`, which it posed last: `scene`'s
    /// readouts then read as though the animation had measured them from the start, and so does
    /// every frame it poses from then on. In an animation that measures them already, measures
    /// those of `scene` only where [`Animation::pose_leaving_volumes`] left them due, and
    /// otherwise does nothing.
    pub fn measure_volumes(&mut self, scene: &mut PosedScene) -> Result<(), SceneError> {
        if self.volumes && !(scene.volumes_due && scene.built == Some(self.build)) {
            return Ok(());
        }
        if !self.volumes {
            let mut relaxed = self.allocate();
            self.pose_at(0.0, &mut relaxed.parts, &mut relaxed.lengths)?;
            self.volumes = true;
            self.measure_relaxed(&mut relaxed);
        }
        if scene.built == Some(self.build) {
            for i in 0..self.ranges.len() {
                scene.muscles[i].volume = self.volume_of(i, scene);
                scene.muscles[i].relaxed_volume = self.relaxed_volumes[i];
            }
            scene.volumes_due = false;
        }
        Ok(())
    }

    /// The box (least and greatest corners) that frame 0 of `model` at `settings` lies in,
    /// without the measuring of frame 0 that [`Animation::new`] does for the readouts: all that
    /// framing a model needs.
    pub fn bounds_of(model: &Model, settings: Settings) -> Result<(Vec3, Vec3), SceneError> {
        Ok(Animation::posed_relaxed(model, settings)?.0.relaxed_bounds)
    }

    /// The animation before it has measured frame 0, and frame 0 posed.
    fn posed_relaxed(
        model: &Model,
        settings: Settings,
    ) -> Result<(Animation, PosedScene), SceneError> {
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
                    templates.tube(),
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
            ray_axes: Vec::new(),
            volumes: true,
            relaxed_bounds: (Vec3::MAX, Vec3::MIN),
            triangles: Vec::new(),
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
        animation.triangles = relaxed.parts.iter().map(|p| p.triangles.clone()).collect();
        animation.pose_at(0.0, &mut relaxed.parts, &mut relaxed.lengths)?;
        let positions = relaxed.parts.iter().flat_map(|p| p.positions.iter());
        animation.relaxed_bounds = positions.fold((Vec3::MAX, Vec3::MIN), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
        Ok((animation, relaxed))
    }

    /// Measures frame 0 (`relaxed`, posed), which the readouts compare every frame with; its
    /// volumes only where the readouts measure them.
    fn measure_relaxed(&mut self, relaxed: &mut PosedScene) {
        self.relaxed_lengths = (self.model.muscles.iter().zip(&relaxed.lengths))
            .map(|(m, &l)| {
                let tendons = m.shape.path().map_or(0.0, |p| p.tendon_total());
                crate::mechanics::musculotendon_length(&m.force, tendons, l)
            })
            .collect();
        if !self.volumes {
            self.ray_axes = vec![None; self.ranges.len()];
            self.relaxed_volumes = vec![f64::NAN; self.ranges.len()];
            return;
        }
        let proxy = &self.templates.proxy;
        self.ray_axes = (self.ranges.iter())
            .map(|r| rays_for(&relaxed.parts[r.clone()], proxy, &mut relaxed.union))
            .collect();
        // Frame 0 is measured on the drawn meshes themselves, once.
        self.relaxed_volumes = (self.ranges.iter().zip(&self.ray_axes))
            .map(|(r, rays)| {
                let parts = &relaxed.parts[r.clone()];
                match rays {
                    Some(rays) => drawn_union(parts, rays.grid(), &mut relaxed.union),
                    None => parts
                        .iter()
                        .filter(|p| p.kind == PartKind::Belly)
                        .map(PosedPart::volume)
                        .sum(),
                }
            })
            .collect();
    }

    /// The box (least and greatest corners) that frame 0 lies in.
    pub fn relaxed_bounds(&self) -> (Vec3, Vec3) {
        self.relaxed_bounds
    }

    /// Every part in scene order (bones, then each muscle's parts) and its owner, made afresh
    /// for each new [`PosedScene`], which shares the triangles the first scene made instead of
    /// keeping these ([`Animation::scene_from`]).
    fn part_specs(&self) -> Vec<(PartSpec, Owner)> {
        let bones = self.model.bones.iter().zip(&self.bones).enumerate();
        let bones = bones.map(|(j, (bone, rig))| {
            let spec = PartSpec {
                kind: PartKind::Bone,
                name: bone.name.clone(),
                colour: bone.colour,
                vertices: rig.relaxed.positions.len(),
                triangles: rig.relaxed.triangles.clone(),
                coarser: rig.coarser.clone(),
                errors: LevelErrors::Absolute(rig.errors.clone()),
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
            *self = Animation::measuring(&self.model, settings, self.volumes)?;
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

    /// A scene of `specs`' parts, each sharing the triangles the first scene made where they
    /// are the same (always, but for that first scene, which has none to share).
    fn scene_from(&self, specs: Vec<(PartSpec, Owner)>) -> PosedScene {
        let parts = (specs.into_iter().enumerate())
            .map(|(i, (spec, muscle))| {
                let shared = (self.triangles.get(i)).filter(|t| ***t == spec.triangles[..]);
                PosedPart::new(spec, muscle, shared.cloned())
            })
            .collect();
        let muscles = self.model.muscles.iter().map(MuscleReadout::new).collect();
        let lengths = self.rigs.iter().map(Rig::relaxed_lengths).collect();
        PosedScene {
            parts,
            muscles,
            frame: 0,
            joint: joint_of(&self.model),
            net_moment: None,
            built: Some(self.build),
            volumes_due: false,
            union: UnionVolume::default(),
            proxies: Vec::new(),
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
            *out = rig
                .pose(
                    &self.pose_of(muscle, amount),
                    &self.templates,
                    &mut parts[range.clone()],
                )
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
        self.pose_measuring(frame, scene, true)
    }

    /// [`Animation::pose`], but leaving the bellies' volumes (most of what posing costs) to
    /// [`Animation::measure_volumes`]: until then they read NaN, and afterwards as though posed
    /// by [`Animation::pose`]. So a view can be drawn before its volumes are measured.
    pub fn pose_leaving_volumes(
        &self,
        frame: usize,
        scene: &mut PosedScene,
    ) -> Result<(), SceneError> {
        self.pose_measuring(frame, scene, false)
    }

    fn pose_measuring(
        &self,
        frame: usize,
        scene: &mut PosedScene,
        volumes: bool,
    ) -> Result<(), SceneError> {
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
        self.read(frame, scene, volumes)?;
        scene.volumes_due = self.volumes && !volumes;
        scene.frame = frame;
        Ok(())
    }

    /// Every muscle's force, moment arm and moment over the hinge's range every `step`
    /// radians, at full activation and quasi-static, with arm26's curve beside each muscle of
    /// one of its names; `None` for a model without a hinge.
    pub fn moment_curves(&self, step: f64) -> Result<Option<MomentCurves>, SceneError> {
        moment_curves(&self.model, &self.rigs, step)
            .map_err(|(muscle, message)| SceneError::Muscle { muscle, message })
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
            ends.relaxed_errors
                .resize_with(scene.parts.len(), Default::default);
            for (kept, part) in ends.relaxed_errors.iter_mut().zip(&scene.parts) {
                kept.clone_from(&part.errors);
            }
            self.pose_at(s.amount, &mut scene.parts, &mut scene.lengths)?;
            keep_positions(&scene.parts, &mut ends.contracted);
            ends.contracted_lengths.clone_from(&scene.lengths);
            // Every blend lies within the larger of the two ends' bounds.
            for (part, relaxed) in scene.parts.iter_mut().zip(&ends.relaxed_errors) {
                part.errors.keep_larger(relaxed);
            }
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
            // A blend is no image of the template any more.
            part.template_map = None;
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

#[cfg(test)]
mod tests;
