//! What the page reads about each muscle, and about the hinge, in a frame: lengths, volume,
//! fibres, activation, forces and moments (`mechanics` says how each follows from the pose).
//!
//! Readouts are written in place into the frame's [`PosedScene`], so reading a frame allocates
//! nothing; the frame's neighbour, which fibre velocity compares with, is measured on its path
//! alone, without posing a mesh.

use glam::Vec3;
use serde::Serialize;

use super::{Animation, FrameMode, PosedScene, SceneError};
use crate::contraction::Contraction;
use crate::force::{Fibres, MuscleForce};
use crate::mechanics::{activation, fibre_velocity, moment_arm, musculotendon_length};
use crate::mesh::Mesh;
use crate::model::{Model, Muscle};
use crate::muscle::path::Placement;
use crate::muscle::{Pose, PoseResult};
use crate::posed::{MuscleLengths, PartKind, PosedPart};
use crate::volume::{cell_for, UnionVolume};

/// What the page shows about one muscle in the current frame, in SI units; the page reads it
/// as JSON with camel-case names.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct MuscleReadout {
    /// The muscle's name in the model.
    pub name: String,
    /// The muscle's kind as the model format names it (`ellipsoid`, `bellies`, ...).
    pub kind: &'static str,
    /// The musculotendon length L (m): the path from origin to insertion, tendons included,
    /// and for a muscle with a tendon slack length the part of its tendon the model does not
    /// draw.
    pub length: f64,
    /// [`MuscleReadout::length`] in frame 0.
    pub relaxed_length: f64,
    /// The belly's length along the path (m); with a tendon slack length, the fibres' length
    /// along the tendon.
    pub belly_length: f64,
    /// The belly's length relaxed (m).
    pub relaxed_belly_length: f64,
    /// What the muscle's bellies enclose together (their union, overlaps counted once),
    /// measured on the meshes (m³).
    pub volume: f64,
    /// [`MuscleReadout::volume`] in frame 0.
    pub relaxed_volume: f64,
    /// Fibre length over optimal fibre length.
    pub fibre_length: f64,
    /// The angle between the fibres and the tendon (rad).
    pub pennation: f64,
    /// Fibre velocity in optimal fibre lengths per second, negative while shortening; 0 when
    /// the contraction is quasi-static.
    pub velocity: f64,
    /// The excitation driving the muscle, in [0, 1]: the isometric tension.
    pub excitation: f64,
    /// In [0, 1]: the excitation, lagging behind it in an isometric ramp of some duration.
    pub activation: f64,
    /// The fibres' active force along the tendon (N).
    pub active_force: f64,
    /// The fibres' passive force along the tendon (N).
    pub passive_force: f64,
    /// Active and passive together: the Hill-type estimate of the tendon's force (N).
    pub force: f64,
    /// The force at full activation and optimal fibre length (N).
    pub max_force: f64,
    /// −dL/dθ about the hinge (m), positive for a muscle that flexes it; `None` without one.
    pub moment_arm: Option<f64>,
    /// Force times moment arm (N·m), positive flexing; `None` without a hinge.
    pub moment: Option<f64>,
}

impl MuscleReadout {
    /// A muscle's readout before any frame.
    pub(super) fn new(muscle: &Muscle) -> MuscleReadout {
        MuscleReadout {
            name: muscle.name.clone(),
            kind: muscle.shape.kind_name(),
            length: 0.0,
            relaxed_length: 0.0,
            belly_length: 0.0,
            relaxed_belly_length: 0.0,
            volume: 0.0,
            relaxed_volume: 0.0,
            fibre_length: 0.0,
            pennation: 0.0,
            velocity: 0.0,
            excitation: 0.0,
            activation: 0.0,
            active_force: 0.0,
            passive_force: 0.0,
            force: 0.0,
            max_force: muscle.force.max_force,
            moment_arm: None,
            moment: None,
        }
    }
}

/// A hinge in one frame, as the page names it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Joint {
    /// The hinge's name in the model (`"elbow"`).
    pub name: String,
    /// Its angle (rad).
    pub angle: f64,
}

/// One muscle's mechanics in a frame.
struct Reading {
    length: f64,
    fibres: Fibres,
    velocity: f64,
    excitation: f64,
    activation: f64,
    force: MuscleForce,
    moment_arm: Option<f64>,
}

/// The drawn tendons' length together (m); none for a mesh muscle.
fn drawn_tendons(muscle: &Muscle) -> f64 {
    muscle.shape.path().map_or(0.0, |p| p.tendon_total())
}

/// How a muscle of several bellies is measured together: rays along coordinate axis `axis`,
/// `cell` apart, through its bellies meshed again at `muscle::PROXY_DEPTH`, which enclosed
/// `relaxed_proxy` in frame 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Rays {
    axis: usize,
    cell: f64,
    relaxed_proxy: f64,
}

impl Rays {
    /// The axis and the spacing of the rays.
    pub(super) fn grid(&self) -> (usize, f64) {
        (self.axis, self.cell)
    }
}

/// What a muscle's bellies enclose together, by rays along `axis` `cell` apart through their
/// drawn meshes.
pub(super) fn drawn_union(
    parts: &[PosedPart],
    (axis, cell): (usize, f64),
    union: &mut UnionVolume,
) -> f64 {
    let bellies = parts.iter().filter(|p| p.kind == PartKind::Belly);
    union.measure(
        bellies.map(|p| (&p.positions[..], &p.triangles[..])),
        axis,
        cell,
    )
}

/// The same through the bellies meshed again from `proxy` (into `meshes`, reused), each by the
/// map that placed its drawn mesh; `None` where a belly is no image of the template (a morphed
/// frame's blend).
fn proxy_union(
    parts: &[PosedPart],
    (axis, cell): (usize, f64),
    proxy: &Mesh,
    union: &mut UnionVolume,
    meshes: &mut Vec<Vec<Vec3>>,
) -> Option<f64> {
    let bellies = parts.iter().filter(|p| p.kind == PartKind::Belly);
    let count = bellies.clone().count();
    if meshes.len() < count {
        meshes.resize_with(count, Vec::new);
    }
    for (mesh, part) in meshes.iter_mut().zip(bellies) {
        let (centre, m) = part.template_map?;
        mesh.clear();
        mesh.extend(proxy.positions.iter().map(|&q| centre + m * q));
    }
    let proxies = meshes[..count]
        .iter()
        .map(|m| (&m[..], &proxy.triangles[..]));
    Some(union.measure(proxies, axis, cell))
}

/// The rays through a muscle of several bellies: along the axis its relaxed bellies are
/// thinnest along, so that rays are short and few; with what the bellies meshed from `proxy`
/// enclose relaxed. `None` for one belly.
pub(super) fn rays_for(parts: &[PosedPart], proxy: &Mesh, union: &mut UnionVolume) -> Option<Rays> {
    let bellies = parts.iter().filter(|p| p.kind == PartKind::Belly);
    if bellies.clone().count() < 2 {
        return None;
    }
    let (mut lo, mut hi) = (Vec3::MAX, Vec3::MIN);
    for &p in bellies.flat_map(|b| b.positions.iter()) {
        (lo, hi) = (lo.min(p), hi.max(p));
    }
    let extent = hi - lo;
    let axis = (0..3)
        .min_by(|&a, &b| extent[a].total_cmp(&extent[b]))
        .unwrap_or(2);
    let cell = cell_for(extent, axis);
    let relaxed_proxy = proxy_union(parts, (axis, cell), proxy, union, &mut Vec::new())?;
    Some(Rays {
        axis,
        cell,
        relaxed_proxy,
    })
}

/// What muscle `parts`' bellies enclose: by the divergence theorem for one belly; for several,
/// which may overlap, the drawn meshes' union in frame 0 (`relaxed`) changed as much as the
/// union of the same bellies meshed at `muscle::PROXY_DEPTH` changes from frame 0, which
/// follows the drawn meshes' own to within 0.1% at a fraction of the cost; a morphed frame's
/// blended bellies are measured as drawn.
pub(super) fn belly_volume(
    parts: &[PosedPart],
    rays: Option<(Rays, f64)>,
    proxy: &Mesh,
    (union, meshes): (&mut UnionVolume, &mut Vec<Vec<Vec3>>),
) -> f64 {
    match rays {
        Some((r, relaxed)) => match proxy_union(parts, r.grid(), proxy, union, meshes) {
            Some(now) => relaxed * now / r.relaxed_proxy,
            None => drawn_union(parts, r.grid(), union),
        },
        None => parts
            .iter()
            .filter(|p| p.kind == PartKind::Belly)
            .map(PosedPart::volume)
            .sum(),
    }
}

impl Animation {
    /// The seconds from frame 0 to `frame`.
    pub(super) fn time_at(&self, frame: usize) -> f64 {
        self.settings.duration * frame as f64 / (self.settings.frames - 1) as f64
    }

    /// What a frame at degree or tension `amount` asks of `muscle`.
    pub(super) fn pose_of<'a>(&'a self, muscle: &Muscle, amount: f64) -> Pose<'a> {
        let kind = self.settings.contraction;
        Pose {
            placement: Placement {
                hinge: self
                    .model
                    .hinge
                    .as_ref()
                    .map(|h| (h, h.angle(kind, amount))),
            },
            contraction: Contraction {
                kind,
                amount,
                bulge: self.settings.bulge.unwrap_or(muscle.contraction.bulge),
            },
        }
    }

    /// Muscle `i`'s lengths in frame `frame`, as its exact or morphed frames give them, measured
    /// without posing its parts.
    fn lengths_at(&self, i: usize, frame: usize) -> PoseResult<MuscleLengths> {
        let (rig, muscle) = (&self.rigs[i], &self.model.muscles[i]);
        match self.settings.mode {
            FrameMode::Exact => rig.lengths(&self.pose_of(muscle, self.amount_at(frame))),
            FrameMode::Morph => {
                let a = rig.lengths(&self.pose_of(muscle, 0.0))?;
                let b = rig.lengths(&self.pose_of(muscle, self.settings.amount))?;
                let t = frame as f64 / (self.settings.frames - 1) as f64;
                Ok(MuscleLengths {
                    path: a.path + (b.path - a.path) * t,
                    belly: a.belly + (b.belly - a.belly) * t,
                })
            }
        }
    }

    /// Muscle `i`'s mechanics in frame `frame`, where its lengths are `lengths`.
    fn reading(&self, i: usize, frame: usize, lengths: MuscleLengths) -> PoseResult<Reading> {
        let (rig, muscle) = (&self.rigs[i], &self.model.muscles[i]);
        let force = &muscle.force;
        let relaxed = rig.relaxed_lengths();
        let fibres = force.fibres(lengths.belly, relaxed.belly);
        let s = &self.settings;
        // The neighbouring frame: the one before, or for frame 0 the one after.
        let other = if frame > 0 { frame - 1 } else { 1 };
        let velocity = match s.duration > 0.0 && s.amount > 0.0 {
            true => {
                let then = force.fibres(self.lengths_at(i, other)?.belly, relaxed.belly);
                fibre_velocity(fibres, then, self.time_at(frame) - self.time_at(other))
            }
            false => 0.0,
        };
        let amount = self.amount_at(frame);
        let (excitation, activation) = activation(
            force,
            s.contraction,
            (s.amount, amount),
            (s.duration, self.time_at(frame)),
        );
        let pose = self.pose_of(muscle, amount);
        let moment_arm = match pose.placement.hinge {
            Some((hinge, angle)) => Some(moment_arm(rig, hinge, angle, &pose)?),
            None => None,
        };
        Ok(Reading {
            length: musculotendon_length(force, drawn_tendons(muscle), lengths),
            fibres,
            velocity,
            excitation,
            activation,
            force: force.force(activation, fibres, velocity),
            moment_arm,
        })
    }

    /// What muscle `i`'s bellies enclose in `scene`, posed by this animation, which measures
    /// volumes.
    pub(super) fn volume_of(&self, i: usize, scene: &mut PosedScene) -> f64 {
        let parts = &scene.parts[self.ranges[i].clone()];
        let rays = self.ray_axes[i].map(|r| (r, self.relaxed_volumes[i]));
        let scratch = (&mut scene.union, &mut scene.proxies);
        belly_volume(parts, rays, &self.templates.proxy, scratch)
    }

    /// Writes every muscle's readouts, and the hinge's, for `frame` into `scene`, whose parts
    /// and lengths are posed for it; the bellies' volumes only where this animation measures
    /// them and `volumes` (NaN otherwise).
    pub(super) fn read(
        &self,
        frame: usize,
        scene: &mut PosedScene,
        volumes: bool,
    ) -> Result<(), SceneError> {
        let mut net = 0.0;
        for i in 0..self.rigs.len() {
            let muscle = &self.model.muscles[i];
            let lengths = scene.lengths[i];
            let r = self
                .reading(i, frame, lengths)
                .map_err(|message| SceneError::Muscle {
                    muscle: muscle.name.clone(),
                    message,
                })?;
            let volume = match self.volumes && volumes {
                true => self.volume_of(i, scene),
                false => f64::NAN,
            };
            let out = &mut scene.muscles[i];
            out.length = r.length;
            out.relaxed_length = self.relaxed_lengths[i];
            out.belly_length = lengths.belly;
            out.relaxed_belly_length = self.rigs[i].relaxed_lengths().belly;
            out.volume = volume;
            out.relaxed_volume = self.relaxed_volumes[i];
            out.fibre_length = r.fibres.length;
            out.pennation = r.fibres.pennation;
            out.velocity = r.velocity;
            out.excitation = r.excitation;
            out.activation = r.activation;
            out.active_force = r.force.active;
            out.passive_force = r.force.passive;
            out.force = r.force.total();
            out.max_force = muscle.force.max_force;
            out.moment_arm = r.moment_arm;
            out.moment = r.moment_arm.map(|arm| arm * r.force.total());
            net += out.moment.unwrap_or(0.0);
        }
        let kind = self.settings.contraction;
        let angle = self
            .model
            .hinge
            .as_ref()
            .map(|h| h.angle(kind, self.amount_at(frame)));
        if let (Some(joint), Some(angle)) = (&mut scene.joint, angle) {
            joint.angle = angle;
        }
        scene.net_moment = angle.map(|_| net);
        Ok(())
    }
}

/// The hinge of `model` as a joint readout, before any frame.
pub(super) fn joint_of(model: &Model) -> Option<Joint> {
    model.hinge.as_ref().map(|h| Joint {
        name: h.name.clone(),
        angle: 0.0,
    })
}
