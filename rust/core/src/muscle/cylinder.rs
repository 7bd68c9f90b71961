//! `cylinder`: a generalised cylinder — elliptical cross-sections along a curved axis, joined
//! into one closed mesh — whose sections scale by sqrt(l_n / l) as it shortens (Wilhelms & Van
//! Gelder 1997).
//!
//! That rule keeps ∫A ds, the volume of a straight cylinder; along a curve, and on a mesh of
//! straight edges, the enclosed volume differs from it by a fraction of a percent that changes as
//! the curve does. A last step removes that difference: it scales every section about its centre
//! by the one factor that gives the mesh its relaxed volume again (the volume is a cubic in that
//! factor, solved to rounding error). Isometric tension keeps each section's area and changes its ratio by
//! `(1 − t + k·t)`, as for an ellipsoidal belly.
//!
//! Bones use the same tube, rigid, with round sections and rounder ends.

use glam::{DVec3, Vec3};

use crate::contraction::section_scale;
use crate::curve::{belly_frame, Curve};
use crate::detail::{LevelErrors, Levels};
use crate::limits::MAX_DEPTH;
use crate::mesh::Mesh;
use crate::model::{Cylinder, Muscle};
use crate::posed::{MuscleLengths, PartKind, PartSpec, PosedPart};

use super::{
    fibre_direction, path_lengths, pose_path, pose_tendons, profile_at, scale_offsets_to_volume,
    tendon_parts, Pose, PoseResult, Templates, TubeTemplate,
};

/// The topology of a closed tube: `sections` rings of `around` vertices along the axis, each end
/// rounded off by `cap_rings` shrinking rings and closed by a tip vertex.
///
/// The two tips come first, then the rings' vertices ordered by how coarse a level keeps them
/// ([`Tube::index`]): every ring's vertices at the angles of the fewest around, then those the
/// next level around adds, and so on. So a level whose vertices around are every 2^s-th reaches
/// a prefix of the vertices, and a frame that draws it transforms only those
/// ([`crate::PosedPart::positions_at`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tube {
    pub sections: usize,
    pub around: usize,
    pub cap_rings: usize,
    /// cos and sin of each ring vertex's angle.
    angles: Vec<(f64, f64)>,
    /// For each vertex around, where ring 0's lies past the tips, and how far each ring's lies
    /// beyond the ring before's: [`Tube::index`].
    columns: Vec<(usize, usize)>,
}

/// The sections of the tube of [`Tube::for_depth`] `depth`.
fn sections_for_depth(depth: u32) -> usize {
    (1 << depth) + 1
}

/// Where the tips are in a tube's vertices: first, the start's then the end's.
const TIPS: [usize; 2] = [0, 1];

/// One of a tube's shallower levels over its vertices: the rings it keeps (numbers into the
/// tube's, in order from the start tip) and every how many vertices around each it joins.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TubeLevel {
    pub rings: Vec<usize>,
    pub stride: usize,
    /// The depths of the tubes ([`Tube::for_depth`]) whose sections and whose vertices around
    /// it keeps: `around` is at most `along`.
    pub along: u32,
    pub around: u32,
}

impl TubeLevel {
    /// How many triangles it has, of a tube of `around` vertices a ring.
    fn triangle_count(&self, around: usize) -> usize {
        2 * (around / self.stride) * self.rings.len()
    }
}

/// A posed ring, `centre + a·cos φ + b·sin φ` at its vertices' angles φ; a tip has no size.
#[derive(Clone, Copy, Debug)]
struct Ring {
    centre: Vec3,
    a: Vec3,
    b: Vec3,
}

impl Ring {
    const TIP: Ring = Ring {
        centre: Vec3::ZERO,
        a: Vec3::ZERO,
        b: Vec3::ZERO,
    };
}

/// The rings and tips of the deepest tube, [`Tube::for_depth`] of [`MAX_DEPTH`].
const MAX_NODES: usize = (1 << MAX_DEPTH) + 1 + 2 * ((1 << MAX_DEPTH) / 8) + 2;

/// The most `a·cos φ + b·sin φ` reaches over every angle φ: the larger singular value of the
/// matrix with columns a and b.
fn reach(a: Vec3, b: Vec3) -> f32 {
    let (p, q, r) = (a.length_squared(), a.dot(b), b.length_squared());
    let half = 0.5 * (p - r);
    (0.5 * (p + r) + (half * half + q * q).sqrt()).sqrt()
}

/// One cross-section: its centre and the two semi-axis vectors (across and through).
pub(crate) struct Section {
    pub centre: DVec3,
    pub across: DVec3,
    pub through: DVec3,
}

impl Tube {
    /// A tube with about as many triangles as a subdivided-cube ellipsoid of the same depth:
    /// 2·around·rings = 12·2^d·(2^d + 1 + 2·cap_rings) against 12·4^d.
    pub fn for_depth(depth: u32) -> Tube {
        Tube::new(
            sections_for_depth(depth),
            6 << depth,
            ((1 << depth) / 8).max(1),
        )
    }

    pub fn new(sections: usize, around: usize, cap_rings: usize) -> Tube {
        let angles = (0..around)
            .map(|k| {
                let phi = std::f64::consts::TAU * k as f64 / around as f64;
                (phi.cos(), phi.sin())
            })
            .collect();
        // Vertex k around is in class c when every 2^(t − c)-th vertex keeps it and no coarser
        // stride does (2^t the largest power of two dividing `around`): class 0 first.
        let t = around.trailing_zeros();
        let class = |k: usize| match k {
            0 => 0,
            _ => (t - k.trailing_zeros().min(t)) as usize,
        };
        let mut counts = vec![0; t as usize + 1];
        let ranks: Vec<usize> = (0..around)
            .map(|k| {
                let c = &mut counts[class(k)];
                *c += 1;
                *c - 1
            })
            .collect();
        let rings = sections + 2 * cap_rings;
        let before: Vec<usize> = (counts.iter())
            .scan(0, |sum, &n| {
                *sum += n;
                Some(*sum - n)
            })
            .collect();
        let columns = (0..around)
            .map(|k| {
                let c = class(k);
                (TIPS.len() + rings * before[c] + ranks[k], counts[c])
            })
            .collect();
        Tube {
            sections,
            around,
            cap_rings,
            angles,
            columns,
        }
    }

    fn rings(&self) -> usize {
        self.sections + 2 * self.cap_rings
    }

    /// The number of the vertex `k` around ring `r`.
    #[inline]
    fn index(&self, r: usize, k: usize) -> usize {
        let (first, step) = self.columns[k];
        first + r * step
    }

    pub fn vertex_count(&self) -> usize {
        self.rings() * self.around + 2
    }

    /// Rings are joined by quads split into two triangles; each tip is a fan. Wound so that
    /// normals point out, given sections whose (across, through, axis) frames are right-handed.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        self.triangles_over(&(0..self.rings()).collect::<Vec<_>>(), 1)
    }

    /// The tube of `rings` (ring numbers, in order from the start tip) joined through every
    /// `stride`-th vertex of each, and the two tips: a closed mesh over some of this tube's
    /// vertices.
    fn triangles_over(&self, rings: &[usize], stride: usize) -> Vec<[u32; 3]> {
        let m = self.around;
        let around = (m / stride) as u32;
        let ring = |j: usize, k: u32| self.index(rings[j], (k as usize * stride) % m) as u32;
        let mut triangles = Vec::with_capacity(2 * around as usize * rings.len());
        for j in 0..rings.len() - 1 {
            for k in 0..around {
                let (a, b, c, d) = (
                    ring(j, k),
                    ring(j, k + 1),
                    ring(j + 1, k + 1),
                    ring(j + 1, k),
                );
                triangles.push([a, b, d]);
                triangles.push([b, c, d]);
            }
        }
        let [start, end] = TIPS.map(|t| t as u32);
        let last = rings.len() - 1;
        for k in 0..around {
            triangles.push([start, ring(0, k + 1), ring(0, k)]);
            triangles.push([end, ring(last, k), ring(last, k + 1)]);
        }
        triangles
    }

    /// For the tube of [`Tube::for_depth`] `depth` and its [`Tube::levels`], each level's
    /// triangles over its own vertices, and the depth that bounds its edges: the shallower of
    /// its two, whose tube's edges along and around are as long as its longest or longer.
    pub fn coarser(&self, levels: &[TubeLevel], depth: u32) -> Levels {
        // `around`, no deeper than `along`, is the shallower.
        let level = |l: &TubeLevel| (self.triangles_over(&l.rings, l.stride), l.around);
        Levels::new(levels.iter().map(level), depth)
    }

    /// The shallower levels of the tube of [`Tube::for_depth`] `depth`, for [`Tube::coarser`]
    /// and [`Tube::level_errors`], fewest triangles first: for each depth `along` up to `depth`
    /// and each depth `around` up to `along` (but not both `depth`, the tube itself), every
    /// 2^(depth − along)-th section, every 2^(depth − around)-th vertex around, and every ring
    /// of its ends' domes. So the level of depths d and d has that tube's sections and rings
    /// around, and this tube's domes. (The shallower tube's own domes have fewer rings: a
    /// bone's end would lie pixels from this one's where its sections and rings are as good as
    /// this one's.)
    ///
    /// Vertices around are never kept at a greater depth than sections: a tube of depth d has
    /// 6·2^d of them and 2^d + 1 sections, so the edges around are the shorter wherever the
    /// tube is longer than about twice its width, as a muscle or a bone is.
    pub fn levels(&self, depth: u32) -> Vec<TubeLevel> {
        let cap = self.cap_rings;
        let mut levels: Vec<TubeLevel> = (0..=depth)
            .flat_map(|along| (0..=along).map(move |around| (along, around)))
            .filter(|&pair| pair != (depth, depth))
            .map(|(along, around)| {
                let step = 1usize << (depth - along);
                let sections = (0..sections_for_depth(along)).map(|j| cap + j * step);
                let rings = (0..cap)
                    .chain(sections)
                    .chain(cap + self.sections..self.rings())
                    .collect();
                TubeLevel {
                    rings,
                    stride: 1 << (depth - around),
                    along,
                    around,
                }
            })
            .collect();
        // Stable: of two levels with as many triangles, the one of fewer sections first.
        levels.sort_by_key(|l| l.triangle_count(self.around));
        levels
    }

    /// Ring `r` of a posed tube, from its vertices: the mean and the first Fourier terms of
    /// `positions` around it, exact for a ring that [`Tube::write`] wrote (and then moved
    /// rigidly or scaled about its centre).
    fn ring(&self, r: usize, positions: &[Vec3]) -> Ring {
        let m = self.around;
        // About its first vertex, which keeps the sums small: the terms sum to the same.
        let origin = positions[self.index(r, 0)];
        let (mut centre, mut a, mut b) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
        for (k, &(cos, sin)) in self.angles.iter().enumerate() {
            let p = positions[self.index(r, k)] - origin;
            centre += p;
            a += p * cos as f32;
            b += p * sin as f32;
        }
        let n = m as f32;
        Ring {
            centre: origin + centre / n,
            a: a * (2.0 / n),
            b: b * (2.0 / n),
        }
    }

    /// For a posed tube (`positions`), a bound on how far each of `levels`' surfaces lies from
    /// every vertex of the tube, and 0 for the tube itself: into `out`, in metres.
    ///
    /// With `R(a, b)` the most `a·cos φ + b·sin φ` reaches ([`reach`]): a vertex of a ring left
    /// out between kept rings p and q, at angle φ, lies within `|c − c_t| + R(a − a_t, b − b_t)`
    /// of the point at t between p's and q's points at φ (`c_t` the centres' blend at t, and so
    /// on; t projects the ring's centre on theirs). That point lies within the blend of p's and
    /// q's chord errors of the bilinear patch over the four vertices about it, `R(a, b)·h²/8`
    /// for a ring turned by h between vertices (its second derivative reaches `R(a, b)`); and
    /// the patch lies within a quarter of its twist, at most `R(a_p − a_q, b_p − b_q)·h`, of
    /// its two triangles. A tip's fan is flat.
    ///
    /// Allocates nothing beyond `out`: the rigs call it for every frame.
    pub fn level_errors(&self, levels: &[TubeLevel], positions: &[Vec3], out: &mut Vec<f32>) {
        let count = self.rings();
        // Ring k − 1 for k in 1..=count, and the tips on either side of them.
        let make = |k: usize| match k == 0 || k == count + 1 {
            true => Ring {
                centre: positions[TIPS[k.min(1)]],
                a: Vec3::ZERO,
                b: Vec3::ZERO,
            },
            false => self.ring(k - 1, positions),
        };
        // Each level visits every ring: made once, on the stack, for tubes of the depths the
        // rigs build.
        let mut made = [Ring::TIP; MAX_NODES];
        let cached = count + 2 <= MAX_NODES;
        if cached {
            for (k, ring) in made.iter_mut().enumerate().take(count + 2) {
                *ring = make(k);
            }
        }
        let node = |k: usize| match cached {
            true => made[k],
            false => make(k),
        };
        out.clear();
        for level in levels {
            let h = std::f32::consts::TAU * level.stride as f32 / self.around as f32;
            let chord = |r: &Ring| reach(r.a, r.b) * h * h / 8.0;
            let mut worst = 0f32;
            let ends = level.rings.iter().map(|&r| r + 1).chain([count + 1]);
            let mut from = 0;
            for to in ends {
                let (p, q) = (node(from), node(to));
                let (chord_p, chord_q) = (chord(&p), chord(&q));
                let twist = match from == 0 || to == count + 1 {
                    true => 0.0,
                    false => reach(p.a - q.a, p.b - q.b) * h / 4.0,
                };
                worst = worst.max(chord_p).max(chord_q);
                let axis = q.centre - p.centre;
                for r in (from + 1..to).map(node) {
                    let t = match axis.length_squared() > 0.0 {
                        true => ((r.centre - p.centre).dot(axis) / axis.length_squared())
                            .clamp(0.0, 1.0),
                        false => 0.5,
                    };
                    let along = (r.centre - p.centre.lerp(q.centre, t)).length()
                        + reach(r.a - p.a.lerp(q.a, t), r.b - p.b.lerp(q.b, t));
                    let chords = chord_p + (chord_q - chord_p) * t;
                    worst = worst.max(along + chords + twist);
                }
                from = to;
            }
            out.push(worst);
        }
        out.push(0.0);
    }

    /// Writes each vertex as a fixed point (`positions`: its section's centre) and an offset from
    /// it (`offsets`), so that sections can then be scaled together about their centres. Each
    /// end is rounded into a half-ellipsoid reaching `dome` times its section's mean radius
    /// beyond the end.
    pub fn write(
        &self,
        section: impl Fn(usize) -> Section,
        dome: f64,
        positions: &mut [Vec3],
        offsets: &mut [Vec3],
    ) {
        let mut ring = |r: usize, centre: DVec3, across: DVec3, through: DVec3, lift: DVec3| {
            for (k, &(cos, sin)) in self.angles.iter().enumerate() {
                let i = self.index(r, k);
                positions[i] = centre.as_vec3();
                offsets[i] = (across * cos + through * sin + lift).as_vec3();
            }
        };
        let cap = self.cap_rings;
        for j in 0..self.sections {
            let s = section(j);
            ring(cap + j, s.centre, s.across, s.through, DVec3::ZERO);
        }
        let mut tips = [(DVec3::ZERO, DVec3::ZERO); 2];
        for (slot, (end, sign)) in [(section(0), -1.0), (section(self.sections - 1), 1.0)]
            .into_iter()
            .enumerate()
        {
            let radius = 0.5 * (end.across.length() + end.through.length());
            let lift =
                end.across.cross(end.through).normalize_or(DVec3::X) * (sign * dome * radius);
            for i in 1..=cap {
                let (sin, cos) =
                    (std::f64::consts::FRAC_PI_2 * i as f64 / (cap + 1) as f64).sin_cos();
                let r = if slot == 0 {
                    cap - i
                } else {
                    cap + self.sections - 1 + i
                };
                ring(
                    r,
                    end.centre,
                    end.across * cos,
                    end.through * cos,
                    lift * sin,
                );
            }
            tips[slot] = (end.centre, lift);
        }
        for (tip, (centre, lift)) in TIPS.into_iter().zip(tips) {
            positions[tip] = centre.as_vec3();
            offsets[tip] = lift.as_vec3();
        }
    }

    /// A tube as a mesh, for parts that are posed once (bones).
    pub fn mesh(&self, section: impl Fn(usize) -> Section, dome: f64) -> Mesh {
        let n = self.vertex_count();
        let mut positions = vec![Vec3::ZERO; n];
        let mut offsets = vec![Vec3::ZERO; n];
        self.write(section, dome, &mut positions, &mut offsets);
        for (p, o) in positions.iter_mut().zip(&offsets) {
            *p += *o;
        }
        Mesh {
            positions,
            triangles: self.triangles(),
        }
    }
}

/// Domes the cylinder's ends a little so the tendons enter a rounded tip.
const MUSCLE_DOME: f64 = 0.5;

pub(crate) struct Rig {
    shape: Cylinder,
    max_shortening: f64,
    pennation: f64,
    /// Relaxed semi-axes (across, through) of each section.
    relaxed_sections: Vec<(f64, f64)>,
    relaxed_volume: f64,
    pub relaxed_lengths: MuscleLengths,
}

impl Rig {
    pub fn new(shape: &Cylinder, muscle: &Muscle, template: &TubeTemplate) -> PoseResult<Rig> {
        let tube = &template.tube;
        let (path, belly) = pose_path(&shape.path, &Pose::RELAXED, 0.0)?;
        let relaxed_sections = (0..tube.sections)
            .map(|j| {
                let size = profile_at(&shape.profile, j as f64 / (tube.sections - 1) as f64);
                (
                    0.5 * shape.belly.width * size,
                    0.5 * shape.belly.thickness * size,
                )
            })
            .collect();
        let mut rig = Rig {
            shape: shape.clone(),
            max_shortening: muscle.contraction.max_shortening,
            pennation: muscle.force.pennation,
            relaxed_sections,
            relaxed_volume: 0.0,
            relaxed_lengths: MuscleLengths {
                path: path.length(),
                belly,
            },
        };
        let mut positions = vec![Vec3::ZERO; tube.vertex_count()];
        let mut offsets = positions.clone();
        rig.write_sections(tube, &path, belly, (1.0, 1.0), &mut positions, &mut offsets);
        for (p, o) in positions.iter_mut().zip(&offsets) {
            *p += *o;
        }
        rig.relaxed_volume = Mesh {
            positions,
            triangles: tube.triangles(),
        }
        .volume();
        Ok(rig)
    }

    /// Writes the sections of `tube` (the templates' of the rig's depth) along the `length` of
    /// belly on `path`, their relaxed semi-axes scaled by `across` and `through`.
    fn write_sections(
        &self,
        tube: &Tube,
        path: &Curve,
        length: f64,
        (across, through): (f64, f64),
        positions: &mut [Vec3],
        offsets: &mut [Vec3],
    ) {
        let start = self.shape.path.tendons.origin_length;
        let last = (tube.sections - 1) as f64;
        tube.write(
            |j| {
                let s = start + length * j as f64 / last;
                let frame = belly_frame(path.tangent_at(s), self.shape.belly.width_axis);
                let (a, b) = self.relaxed_sections[j];
                Section {
                    centre: path.point_at(s),
                    across: frame.x_axis * (a * across),
                    through: frame.y_axis * (b * through),
                }
            },
            MUSCLE_DOME,
            positions,
            offsets,
        );
    }

    pub fn lengths(&self, pose: &Pose) -> PoseResult<MuscleLengths> {
        path_lengths(&self.shape.path, pose, self.max_shortening)
    }

    pub fn parts(&self, muscle: &Muscle, templates: &Templates) -> Vec<PartSpec> {
        let tube = templates.tube();
        let mut parts = vec![PartSpec {
            kind: PartKind::Belly,
            name: muscle.name.clone(),
            colour: muscle.colour,
            vertices: tube.tube.vertex_count(),
            triangles: tube.tube.triangles(),
            coarser: tube.coarser.clone(),
            // Known once posed.
            errors: LevelErrors::Unknown,
        }];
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
        let scale = section_scale(self.relaxed_lengths.belly, length);
        let ratio = pose.contraction.ratio_factor().sqrt();
        let (first, rest) = parts.split_first_mut().ok_or("no belly part")?;
        let PosedPart {
            positions,
            offsets,
            triangles,
            errors,
            ..
        } = first;
        let tube = templates.tube();
        self.write_sections(
            &tube.tube,
            &path,
            length,
            (scale * ratio, scale / ratio),
            positions,
            offsets,
        );
        scale_offsets_to_volume(positions, offsets, triangles, self.relaxed_volume, 1.0);
        let mut bounds = match std::mem::take(errors) {
            LevelErrors::Absolute(kept) => kept,
            _ => Vec::new(),
        };
        tube.tube.level_errors(&tube.levels, positions, &mut bounds);
        *errors = LevelErrors::Absolute(bounds);
        let [origin, .., insertion] = *path.points();
        let chord = (insertion - origin).normalize_or(DVec3::X);
        first.fibre_axis = fibre_direction(
            belly_frame(chord, self.shape.belly.width_axis),
            self.pennation,
        );
        pose_tendons(
            &path,
            &self.shape.path.tendons,
            self.shape.belly.width_axis,
            0.05 * length,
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
    use super::*;
    use crate::contraction::ContractionKind;
    use crate::model::Model;
    use crate::muscle::testing::Rigged;

    #[test]
    fn the_deepest_tubes_rings_and_tips_fit_the_level_errors_stack() {
        assert_eq!(Tube::for_depth(MAX_DEPTH).rings() + 2, MAX_NODES);
    }

    #[test]
    fn tube_triangle_count_follows_depth() {
        for depth in 0..=5 {
            let tube = Tube::for_depth(depth);
            let n = 12 * (1usize << depth) * ((1usize << depth) + 1 + 2 * tube.cap_rings);
            assert_eq!(tube.triangles().len(), n, "depth {depth}");
        }
    }

    #[test]
    fn shallower_tubes_are_drawn_from_the_deepest_ones_vertices() {
        let section = |sections: usize| {
            move |j: usize| {
                let u = j as f64 / (sections - 1) as f64;
                Section {
                    centre: DVec3::new(0.0, 0.02 * (u * 3.0).sin(), u),
                    across: DVec3::X * (0.1 + 0.05 * (u * 3.0).sin()),
                    through: DVec3::Y * 0.08,
                }
            }
        };
        for depth in 0..=6 {
            let tube = Tube::for_depth(depth);
            let deep = tube.mesh(section(tube.sections), 0.5);
            let levels = tube.levels(depth);
            let coarser = tube.coarser(&levels, depth);
            // Every pair of depths with `around` no deeper than `along`, but the tube's own.
            let n = depth as usize + 1;
            assert_eq!(levels.len(), n * (n + 1) / 2 - 1);
            assert_eq!((coarser.len(), coarser.depth()), (levels.len(), depth));
            let counts: Vec<usize> = coarser.iter().map(<[_]>::len).collect();
            assert!(
                counts.is_sorted(),
                "depth {depth}: not fewest triangles first: {counts:?}"
            );
            for ((level, triangles), &edges) in
                levels.iter().zip(coarser.iter()).zip(coarser.depths())
            {
                let d = (level.along, level.around);
                assert!(d.1 <= d.0 && d != (depth, depth), "{depth} → {d:?}");
                assert_eq!(edges, d.1, "{depth} → {d:?}: the depth its edges keep to");
                // The shallower tube of `along`'s sections and `around`'s vertices around, with
                // this one's domes.
                let shallow = Tube::new(
                    Tube::for_depth(d.0).sections,
                    Tube::for_depth(d.1).around,
                    tube.cap_rings,
                );
                let own = shallow.mesh(section(shallow.sections), 0.5);
                assert_eq!(
                    triangles.len(),
                    own.triangles.len(),
                    "{depth} → {d:?}: count"
                );
                // It reaches the tips and every ring's vertices at its angles, which come first.
                let reach = crate::detail::reach(triangles);
                assert_eq!(
                    reach,
                    TIPS.len() + tube.rings() * shallow.around,
                    "{depth} → {d:?}: the vertices it reaches"
                );
                let drawn = Mesh {
                    positions: deep.positions.clone(),
                    triangles: triangles.to_vec(),
                };
                drawn
                    .check_closed()
                    .unwrap_or_else(|e| panic!("{depth} → {d:?}: {e}"));
                // The same shape as the shallower tube: the same sections and domes.
                let (v, w) = (drawn.volume(), own.volume());
                assert!(
                    (v - w).abs() < 1e-6 * w,
                    "{depth} → {d:?}: volume {v} against the shallower tube's {w}"
                );
            }
        }
    }

    #[test]
    fn every_ring_vertex_and_tip_has_a_number_of_its_own() {
        for tube in [Tube::for_depth(0), Tube::for_depth(5), Tube::new(4, 10, 1)] {
            let mut numbers: Vec<usize> = (0..tube.rings())
                .flat_map(|r| (0..tube.around).map(move |k| (r, k)))
                .map(|(r, k)| tube.index(r, k))
                .chain(TIPS)
                .collect();
            numbers.sort_unstable();
            assert!(
                numbers.iter().copied().eq(0..tube.vertex_count()),
                "{} around: numbers {numbers:?}",
                tube.around
            );
        }
    }

    #[test]
    fn a_long_bone_with_knobbed_ends_keeps_its_sections_and_drops_vertices_around() {
        // 30 cm long, 1 cm in radius, its ends swelling to 1.8 cm, its length spanning 1000
        // pixels: the level drawn keeps every section where the ends swell, and a quarter or
        // fewer of the vertices around, fewer triangles than any level keeping both at one depth.
        let depth = 5;
        let tube = Tube::for_depth(depth);
        let knob = |u: f64| 0.8 * (-(u / 0.08).powi(2)).exp();
        let last = (tube.sections - 1) as f64;
        let bone = tube.mesh(
            |j| {
                let u = j as f64 / last;
                let r = 0.01 * (1.0 + knob(u) + knob(1.0 - u));
                Section {
                    centre: DVec3::new(0.0, 0.0, 0.3 * u),
                    across: DVec3::X * r,
                    through: DVec3::Y * r,
                }
            },
            1.0,
        );
        let levels = tube.levels(depth);
        let mut errors = Vec::new();
        tube.level_errors(&levels, &bone.positions, &mut errors);
        let pixels = 1000.0 / 0.3;
        let within = |k: usize| errors[k] * pixels <= crate::detail::ERROR_PIXELS;
        let chosen = crate::detail::level_for_error(levels.len() as u32, |k| {
            Some(errors[k as usize] * pixels)
        }) as usize;
        let finest = tube.triangles().len();
        let count = |k: usize| {
            levels
                .get(k)
                .map_or(finest, |l| l.triangle_count(tube.around))
        };
        let level = &levels[chosen];
        assert_eq!(level.along, depth, "sections of depth {}", level.along);
        assert!(
            level.around + 2 <= level.along,
            "around at depth {}",
            level.around
        );
        let diagonal = (0..levels.len())
            .filter(|&k| levels[k].along == levels[k].around && within(k))
            .map(count)
            .min()
            .unwrap_or(finest);
        assert!(
            count(chosen) * 2 < diagonal,
            "{} triangles against {diagonal} at one depth",
            count(chosen)
        );
    }

    #[test]
    fn tube_mesh_is_closed_and_wound_outward() {
        let tube = Tube::new(5, 12, 3);
        let mesh = tube.mesh(
            |j| Section {
                centre: DVec3::new(0.0, 0.0, j as f64),
                across: DVec3::X * (1.0 + j as f64 * 0.1),
                through: DVec3::Y * 0.5,
            },
            0.5,
        );
        mesh.check_closed().unwrap();
        assert!(mesh.volume() > 0.0, "volume {}", mesh.volume());
    }

    /// How a contraction of kind `kind` changes the first muscle's belly: its width (across y,
    /// its width axis), thickness (across z), belly length and volume, each relaxed to full.
    fn widths(text: &str, kind: ContractionKind) -> (f64, f64, f64, f64) {
        let mut rigged = Rigged::new(&Model::from_json(text).unwrap(), 4);
        let width = |r: &Rigged| {
            let (lo, hi) = r.parts[0].to_mesh().bounds();
            ((hi.y - lo.y) as f64, (hi.z - lo.z) as f64)
        };
        let relaxed = rigged.pose(kind, 0.0)[0];
        let (w0, t0, v0) = (width(&rigged).0, width(&rigged).1, rigged.belly_volume(0));
        let contracted = rigged.pose(kind, 1.0)[0];
        let (w1, t1) = width(&rigged);
        (
            w1 / w0,
            t1 / t0,
            contracted.belly / relaxed.belly,
            rigged.belly_volume(0) / v0,
        )
    }

    const STRAIGHT: &str = r#"{"format": "myomorph", "version": 1, "muscles": [{"name": "c", "kind": "cylinder",
        "origin": [0, 0, 0], "insertion": [0.2, 0, 0], "belly": {"width": 0.04, "thickness": 0.02, "profile": [0.4, 1, 0.4]},
        "tendons": {"origin": 0.02, "insertion": 0.02}}]}"#;

    #[test]
    fn sections_scale_by_the_square_root_of_the_length_ratio() {
        let (width, thickness, length, volume) = widths(STRAIGHT, ContractionKind::Isotonic);
        assert!((length - 0.7).abs() < 1e-9, "length ratio {length}");
        let law = (1.0 / length).sqrt();
        for (what, ratio) in [("width", width), ("thickness", thickness)] {
            assert!(
                (ratio / law - 1.0).abs() < 0.01,
                "{what} grew by {ratio}, sqrt(l_n / l) = {law}"
            );
        }
        assert!((volume - 1.0).abs() < 1e-5, "volume ratio {volume}");
    }

    #[test]
    fn curved_cylinder_keeps_volume_with_a_small_correction() {
        let text = crate::presets::preset_json("bipennate").unwrap();
        let (width, _, length, volume) = widths(text, ContractionKind::Isotonic);
        let law = (1.0 / length).sqrt();
        assert!(
            (width / law - 1.0).abs() < 0.02,
            "width grew by {width}, sqrt(l_n / l) = {law}"
        );
        assert!((volume - 1.0).abs() < 1e-5, "volume ratio {volume}");
    }

    #[test]
    fn isometric_tension_keeps_section_area_and_multiplies_the_ratio() {
        let (width, thickness, length, volume) = widths(STRAIGHT, ContractionKind::Isometric);
        assert_eq!(length, 1.0);
        let ratio = width / thickness;
        assert!(
            (ratio - 1.5).abs() < 0.01,
            "width/thickness changed by {ratio}, k = 1.5 asks 1.5"
        );
        assert!(
            (width * thickness - 1.0).abs() < 0.01,
            "section area changed by {}",
            width * thickness
        );
        assert!((volume - 1.0).abs() < 1e-5, "volume ratio {volume}");
    }
}
