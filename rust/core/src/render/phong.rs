//! Phong shading: the normal and position interpolated per sample and lit there, four samples
//! at a time.

use glam::{Vec3, Vec3A};

use crate::clip::{ClipVertex, MAX_CLIPPED, MAX_VARYINGS};
use crate::framebuffer::SrgbTables;
use crate::raster::{colour_samples, Fragment, ScreenVertex, Target};
use crate::shade::{Eye, PreparedLights, Striation, SurfaceModel};

use super::overlay::wire_over;
use super::triangles::{put, triangles, Geometry, SampleSink, Stage, Weights};
use super::RenderStats;

/// Samples waiting in a [`PhongBatch`] before it lights them.
pub(super) const PHONG_BATCH: usize = 64;

/// One Phong sample waiting to be lit: where it is, and the triangle and perspective-correct
/// weights to interpolate its normal and position from.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PendingSample {
    /// Index of the sample in the target; in a multisampled target, of its pixel's first sample.
    index: u32,
    /// Which of the pixel's samples it colours ([`crate::raster::masked_samples`]); 1 for a single sample.
    mask: u8,
    /// The triangle's vertices in rasterized order: indices into the drawable's vertices, or
    /// from the drawable's vertex count on, into [`PhongBatch::clipped`].
    vertices: [u32; 3],
    weights: Weights,
    edge_distance: f32,
    flip: bool,
}

/// A vertex a clipper made: normal, world position and object position.
pub(super) type ClippedVertex = [Vec3A; 3];

/// Room for the clipped vertices of a batch: a batch is written out before a clipped polygon
/// could overflow it, so it never grows.
pub(super) const CLIPPED_ROOM: usize = 16 * 3 * (MAX_CLIPPED - 2);

/// What a Phong triangle hands its samples.
#[derive(Clone, Copy, Debug)]
struct PhongFace {
    vertices: [u32; 3],
    flip: bool,
}

/// Phong shading four samples at a time. The rasterizer's part per sample is small: it queues
/// the sample's index, its triangle's vertices and its weights (its depth is already written).
/// The batch then interpolates normals and positions and lights four samples per pass of
/// [`SurfaceModel::phong4`], whose lanes share the long chain of square roots and divisions each
/// sample needs, and encodes their sRGB four at a time. Colours are written in the order the
/// samples came, so where two samples of a batch cover the same sample the later one wins, as
/// it does when shading at once. A batch is written out after a row once it holds
/// [`PHONG_BATCH`] samples, before a clipped polygon when the table of clipped vertices could
/// overflow ([`CLIPPED_ROOM`]), and at the end of each drawable.
struct PhongBatch<'a> {
    queue: &'a mut Vec<PendingSample>,
    /// Vertices of clipped triangles, this drawable's since the table was last emptied.
    clipped: &'a mut Vec<ClippedVertex>,
    normals: &'a [Vec3A],
    world: &'a [Vec3],
    positions: &'a [Vec3],
    width: u32,
    surface: &'a SurfaceModel,
    lights: &'a PreparedLights,
    eye: &'a Eye,
    tables: &'a SrgbTables,
    striation: Option<Striation>,
    wire: Option<f32>,
    /// The target multisamples: a sample may colour several of its pixel's samples.
    multisample: bool,
}

impl PhongBatch<'_> {
    /// Normal, world position and (with `STRIPES`, otherwise zero) object position of vertex
    /// `i` (see [`PendingSample`]).
    #[inline]
    fn vertex<const STRIPES: bool>(&self, i: u32) -> [Vec3A; 3] {
        let i = i as usize;
        match (self.normals.get(i), self.world.get(i)) {
            (Some(&n), Some(&w)) => {
                let object = match STRIPES {
                    true => self.positions.get(i).copied().unwrap_or_default().into(),
                    false => Vec3A::ZERO,
                };
                [n, w.into(), object]
            }
            _ => self.clipped[i - self.normals.len()],
        }
    }

    fn flush(&mut self, color: &mut [u8]) {
        match (self.striation.is_some(), self.multisample) {
            (true, true) => self.flush_with::<true, true>(color),
            (true, false) => self.flush_with::<true, false>(color),
            (false, true) => self.flush_with::<false, true>(color),
            (false, false) => self.flush_with::<false, false>(color),
        }
    }

    /// Lights and writes the queue; object positions are fetched only for `STRIPES`, and
    /// samples' masks read only for `MULTISAMPLE` (a test per sample measured 3% of the arm).
    fn flush_with<const STRIPES: bool, const MULTISAMPLE: bool>(&mut self, color: &mut [u8]) {
        for chunk in self.queue.chunks(4) {
            // A short last chunk repeats its first sample in the spare lanes.
            let pick = |i: usize| chunk[if i < chunk.len() { i } else { 0 }];
            let lane = [pick(0), pick(1), pick(2), pick(3)];
            let mut normal = [Vec3A::ZERO; 4];
            let mut position = [Vec3A::ZERO; 4];
            let mut stripe = [1.0; 4];
            for (k, s) in lane.iter().enumerate() {
                let [a, b, c] = s.vertices.map(|i| self.vertex::<STRIPES>(i));
                let (b1, b2) = s.weights;
                // The same operations in the same order as `interpolate` on varyings.
                let at = |j: usize| a[j] + (b[j] - a[j]) * b1 + (c[j] - a[j]) * b2;
                normal[k] = at(0);
                position[k] = at(1);
                if let (true, Some(st)) = (STRIPES, &self.striation) {
                    stripe[k] = st.factor(at(2).into());
                }
            }
            let lit = self.surface.phong4(
                self.lights,
                self.eye,
                normal,
                position,
                lane.map(|s| s.flip),
                stripe,
            );
            let encoded = self.tables.encode4(lit);
            for (s, &rgb) in chunk.iter().zip(&encoded) {
                let mut c = [rgb[0], rgb[1], rgb[2], 255];
                if let Some(half) = self.wire {
                    c = wire_over(c, s.edge_distance, half);
                }
                let i = s.index as usize;
                if !MULTISAMPLE {
                    color[i * 4..i * 4 + 4].copy_from_slice(&c);
                    continue;
                }
                colour_samples(color, i, s.mask, c);
            }
        }
        self.queue.clear();
    }
}

impl SampleSink for PhongBatch<'_> {
    type Face = PhongFace;

    #[inline]
    fn mesh_face(&mut self, t: [usize; 3], swapped: bool, back: bool) -> PhongFace {
        let order = if swapped { [t[0], t[2], t[1]] } else { t };
        PhongFace {
            vertices: order.map(|i| i as u32),
            flip: back,
        }
    }

    fn clipped_face(&mut self, _: [usize; 3], fan: [&ClipVertex; 3], back: bool) -> PhongFace {
        let base = (self.normals.len() + self.clipped.len()) as u32;
        for v in fan {
            let at = |o: usize| Vec3A::new(v.varyings[o], v.varyings[o + 1], v.varyings[o + 2]);
            self.clipped.push([at(0), at(3), at(6)]);
        }
        PhongFace {
            vertices: [base, base + 1, base + 2],
            flip: back,
        }
    }

    #[inline]
    fn sample(&mut self, face: &PhongFace, f: &Fragment, sv: &[ScreenVertex; 3], _: &mut [u8]) {
        self.queue.push(PendingSample {
            index: f.y * self.width + f.x,
            mask: 1,
            vertices: face.vertices,
            weights: f.perspective(sv),
            edge_distance: f.edge_distance,
            flip: face.flip,
        });
    }

    #[inline]
    fn pixel(
        &mut self,
        face: &PhongFace,
        f: &Fragment,
        sv: &[ScreenVertex; 3],
        first: usize,
        mask: u8,
        _: &mut [u8],
    ) {
        self.queue.push(PendingSample {
            index: first as u32,
            mask,
            vertices: face.vertices,
            weights: f.perspective(sv),
            edge_distance: f.edge_distance,
            flip: face.flip,
        });
    }

    #[inline]
    fn row_done(&mut self, color: &mut [u8]) {
        if self.queue.len() >= PHONG_BATCH {
            self.flush(color);
        }
    }

    fn before_clipped(&mut self, color: &mut [u8]) {
        if self.clipped.len() + 3 * (MAX_CLIPPED - 2) > CLIPPED_ROOM {
            self.flush(color);
            // No triangle is being rasterized and no sample waits: nothing refers to them.
            // (A flush after a row must keep them: the row's triangle may have more rows.)
            self.clipped.clear();
        }
    }
}

/// Phong shading: normals and world positions (and object positions, for stripes) interpolated
/// per sample and lit in a [`PhongBatch`].
pub(super) fn draw_phong(
    stage: Stage,
    g: Geometry,
    normals: &[Vec3A],
    pending: &mut Vec<PendingSample>,
    clipped: &mut Vec<ClippedVertex>,
    target: &mut Target,
    stats: &mut RenderStats,
) {
    let Stage {
        frame,
        tables,
        drawable: d,
        world,
        surface,
        striation,
    } = stage;
    let n = if striation.is_some() { 9 } else { 6 };
    let positions = d.positions;
    let vary = |i: usize, out: &mut [f32; MAX_VARYINGS]| {
        put(out, 0, normals[i].into());
        put(out, 3, world[i]);
        if n == 9 {
            put(out, 6, positions[i]);
        }
    };
    pending.clear();
    clipped.clear();
    let mut batch = PhongBatch {
        queue: pending,
        clipped,
        normals,
        world,
        positions,
        width: target.width,
        surface: &surface,
        lights: frame.lights(),
        eye: &frame.eye,
        tables,
        striation,
        wire: frame.wire_half_width,
        multisample: target.multisample(),
    };
    triangles(g, target, frame, d, n, &vary, &mut batch, stats);
    batch.flush(target.color);
}
