//! Phong shading: the normal and position interpolated per sample and lit there, four samples
//! at a time.

use glam::{Vec3, Vec3A};

use crate::clip::{ClipVertex, MAX_CLIPPED, MAX_VARYINGS};
use crate::framebuffer::SrgbTables;
use crate::raster::{colour_samples, Fragment, ScreenVertex, Target};
use crate::shade::{Eye, PreparedLights, Striation, SurfaceModel};
use crate::simd::F32x4;

use super::overlay::wire_over;
use super::triangles::{put, triangles, Geometry, SampleSink, Stage};
use super::RenderStats;

/// Samples waiting in a [`PhongBatch`] before it lights them.
pub(super) const PHONG_BATCH: usize = 64;

/// Room for the faces of a batch: a batch is written out before a clipped polygon could
/// overflow it, so that the faces of clipped triangles that cover no sample (made before their
/// samples are looked for) cannot pile up; every other face has a sample waiting.
pub(super) const FACE_ROOM: usize = 16 * (MAX_CLIPPED - 2);

/// One Phong sample waiting to be lit: where it is, its triangle's face, and its screen-space
/// weights and 1/w, from which the batch finds its perspective-correct weights four at a time.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PendingSample {
    /// Index of the sample in the target; in a multisampled target, of its pixel's first sample.
    index: u32,
    /// Which of the pixel's samples it colours ([`crate::raster::masked_samples`]); 1 for a single sample.
    mask: u8,
    /// Its face in [`PhongBatch::faces`].
    face: u32,
    /// [`Fragment`]'s weights of vertices 1 and 2 and its interpolated 1/w.
    w1: f32,
    w2: f32,
    inv_w: f32,
    edge_distance: f32,
}

/// A Phong triangle as its samples interpolate it: normal, world position and object position
/// at its first vertex (in rasterized order), and their steps to the second and third, taken
/// once a triangle rather than once a sample; and the 1/w of its second and third vertices.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PhongFaceData {
    first: [Vec3A; 3],
    to_second: [Vec3A; 3],
    to_third: [Vec3A; 3],
    inv_w: [f32; 2],
    flip: bool,
}

impl PhongFaceData {
    /// The face through vertices `a`, `b`, `c` (normal, world and object position of each),
    /// rasterized as `sv`.
    #[inline]
    fn new([a, b, c]: [[Vec3A; 3]; 3], sv: &[ScreenVertex; 3], flip: bool) -> PhongFaceData {
        PhongFaceData {
            first: a,
            to_second: [0, 1, 2].map(|j| b[j] - a[j]),
            to_third: [0, 1, 2].map(|j| c[j] - a[j]),
            inv_w: [sv[1].inv_w, sv[2].inv_w],
            flip,
        }
    }

    /// Attribute `j` at perspective-correct weights `b1`, `b2`: the same operations in the same
    /// order as `interpolate` on varyings.
    #[inline]
    fn at(&self, j: usize, b1: f32, b2: f32) -> Vec3A {
        self.first[j] + self.to_second[j] * b1 + self.to_third[j] * b2
    }
}

/// Phong shading four samples at a time. The rasterizer's part per sample is small: it queues
/// the sample's index, its face and its weights (its depth is already written), and each
/// triangle's face (its attributes and their steps) is made once, on its first covered sample.
/// The batch then divides the weights, interpolates normals and positions and lights four
/// samples per pass of [`SurfaceModel::phong4`], whose lanes share the long chain of square
/// roots and divisions each sample needs, and encodes their sRGB four at a time. Colours are
/// written in the order the samples came, so where two samples of a batch cover the same sample
/// the later one wins, as it does when shading at once. A batch is written out after a row once
/// it holds [`PHONG_BATCH`] samples, before a clipped polygon when its faces could overflow
/// [`FACE_ROOM`], and at the end of each drawable.
struct PhongBatch<'a> {
    queue: &'a mut Vec<PendingSample>,
    /// The faces of the samples queued, and the face being rasterized: `faces[0]` is face
    /// number `first_face` ([`PhongFace`]).
    faces: &'a mut Vec<PhongFaceData>,
    first_face: u32,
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

/// A Phong triangle's number among the faces its batch has made; its data is in
/// [`PhongBatch::faces`] until the batch is written out with it no longer being rasterized.
#[derive(Clone, Copy, Debug)]
struct PhongFace(u32);

impl PhongBatch<'_> {
    /// Adds a face and says its number.
    #[inline]
    fn add_face(&mut self, face: PhongFaceData) -> PhongFace {
        let number = self.first_face + self.faces.len() as u32;
        self.faces.push(face);
        PhongFace(number)
    }

    #[inline]
    fn queue(&mut self, face: &PhongFace, f: &Fragment, index: u32, mask: u8) {
        self.queue.push(PendingSample {
            index,
            mask,
            face: face.0 - self.first_face,
            w1: f.w1,
            w2: f.w2,
            inv_w: f.inv_w,
            edge_distance: f.edge_distance,
        });
    }

    /// Lights and writes the queue. The last face made is kept where `rasterizing` (a row's
    /// triangle may have more rows); the others go.
    fn flush(&mut self, color: &mut [u8], rasterizing: bool) {
        match (self.striation.is_some(), self.multisample) {
            (true, true) => self.flush_with::<true, true>(color),
            (true, false) => self.flush_with::<true, false>(color),
            (false, true) => self.flush_with::<false, true>(color),
            (false, false) => self.flush_with::<false, false>(color),
        }
        let made = self.faces.len() as u32;
        match (rasterizing, self.faces.last().copied()) {
            (true, Some(last)) => {
                self.faces.clear();
                self.faces.push(last);
                self.first_face += made - 1;
            }
            _ => {
                self.faces.clear();
                self.first_face += made;
            }
        }
    }

    /// Lights and writes the queue; object positions are interpolated only for `STRIPES`, and
    /// samples' masks read only for `MULTISAMPLE` (a test per sample measured 3% of the arm).
    fn flush_with<const STRIPES: bool, const MULTISAMPLE: bool>(&mut self, color: &mut [u8]) {
        for chunk in self.queue.chunks(4) {
            // A short last chunk repeats its first sample in the spare lanes.
            let pick = |i: usize| chunk[if i < chunk.len() { i } else { 0 }];
            let lane = [pick(0), pick(1), pick(2), pick(3)];
            let faces = lane.map(|s| &self.faces[s.face as usize]);
            // `Fragment::perspective`, lane for lane.
            let lanes = |f: fn(&PendingSample) -> f32| F32x4::from_array(lane.each_ref().map(f));
            let r = F32x4::splat(1.0) / lanes(|s| s.inv_w);
            let iw = |v: usize| F32x4::from_array(faces.map(|f| f.inv_w[v]));
            let b1 = (lanes(|s| s.w1) * iw(0) * r).to_array();
            let b2 = (lanes(|s| s.w2) * iw(1) * r).to_array();
            let mut normal = [Vec3A::ZERO; 4];
            let mut position = [Vec3A::ZERO; 4];
            let mut stripe = [1.0; 4];
            let mut flip = [false; 4];
            for (k, face) in faces.iter().enumerate() {
                normal[k] = face.at(0, b1[k], b2[k]);
                position[k] = face.at(1, b1[k], b2[k]);
                flip[k] = face.flip;
                if let (true, Some(st)) = (STRIPES, &self.striation) {
                    stripe[k] = st.factor(face.at(2, b1[k], b2[k]).into());
                }
            }
            let lit = self
                .surface
                .phong4(self.lights, self.eye, normal, position, flip, stripe);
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
    fn mesh_face(
        &mut self,
        t: [usize; 3],
        swapped: bool,
        back: bool,
        sv: &[ScreenVertex; 3],
    ) -> PhongFace {
        let order = if swapped { [t[0], t[2], t[1]] } else { t };
        let stripes = self.striation.is_some();
        // The triangle loop has checked `t` against the vertex count, which all three share.
        let at = |list: &[Vec3], i: usize| Vec3A::from(list.get(i).copied().unwrap_or_default());
        let vertex = |i: usize| {
            let object = match stripes {
                true => at(self.positions, i),
                false => Vec3A::ZERO,
            };
            let normal = self.normals.get(i).copied().unwrap_or_default();
            [normal, at(self.world, i), object]
        };
        let data = PhongFaceData::new(order.map(vertex), sv, back);
        self.add_face(data)
    }

    fn clipped_face(
        &mut self,
        _: [usize; 3],
        fan: [&ClipVertex; 3],
        back: bool,
        sv: &[ScreenVertex; 3],
    ) -> PhongFace {
        let vertex = |v: &ClipVertex| {
            let at = |o: usize| Vec3A::new(v.varyings[o], v.varyings[o + 1], v.varyings[o + 2]);
            [at(0), at(3), at(6)]
        };
        let data = PhongFaceData::new(fan.map(vertex), sv, back);
        self.add_face(data)
    }

    #[inline]
    fn sample(&mut self, face: &PhongFace, f: &Fragment, _: &[ScreenVertex; 3], _: &mut [u8]) {
        let index = f.y * self.width + f.x;
        self.queue(face, f, index, 1);
    }

    #[inline]
    fn pixel(
        &mut self,
        face: &PhongFace,
        f: &Fragment,
        _: &[ScreenVertex; 3],
        first: usize,
        mask: u8,
        _: &mut [u8],
    ) {
        self.queue(face, f, first as u32, mask);
    }

    #[inline]
    fn row_done(&mut self, color: &mut [u8]) {
        if self.queue.len() >= PHONG_BATCH {
            self.flush(color, true);
        }
    }

    fn before_clipped(&mut self, color: &mut [u8]) {
        if self.faces.len() + MAX_CLIPPED - 2 > FACE_ROOM {
            // No triangle is being rasterized: none of the faces is needed after.
            self.flush(color, false);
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
    faces: &mut Vec<PhongFaceData>,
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
    faces.clear();
    let mut batch = PhongBatch {
        queue: pending,
        faces,
        first_face: 0,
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
    batch.flush(target.color, false);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixed::FDot8;
    use crate::shade::{Light, Material};

    /// A batch over three vertices facing +z, lit from in front, written into `run`.
    fn with_batch<R>(run: impl FnOnce(&mut PhongBatch, &mut [u8]) -> R) -> R {
        let normals = [Vec3A::Z; 3];
        let world = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let surface = SurfaceModel::new(Vec3::splat(0.8), &Material::default(), 0.2);
        let lights = PreparedLights::new(&[Light::white(Vec3::new(0.2, 0.3, 1.0), 1.0)]);
        let eye = Eye::At(Vec3::new(0.0, 0.0, 2.0));
        let tables = SrgbTables::new();
        let (mut queue, mut faces) = (Vec::new(), Vec::new());
        let mut batch = PhongBatch {
            queue: &mut queue,
            faces: &mut faces,
            first_face: 0,
            normals: &normals,
            world: &world,
            positions: &world,
            width: 4,
            surface: &surface,
            lights: &lights,
            eye: &eye,
            tables: &tables,
            striation: None,
            wire: None,
            multisample: false,
        };
        let mut color = vec![0u8; 4 * 4];
        run(&mut batch, &mut color)
    }

    fn screen() -> [ScreenVertex; 3] {
        let at = |x: f32, y: f32, inv_w: f32| ScreenVertex {
            x: FDot8::from_f32(x),
            y: FDot8::from_f32(y),
            z: 0.5,
            inv_w,
        };
        [at(0.0, 0.0, 1.0), at(4.0, 0.0, 0.5), at(0.0, 4.0, 0.25)]
    }

    fn fragment(x: u32) -> Fragment {
        Fragment {
            x,
            y: 0,
            w1: 0.25,
            w2: 0.5,
            inv_w: 0.6,
            edge_distance: f32::INFINITY,
        }
    }

    #[test]
    fn a_triangle_written_out_between_its_rows_keeps_its_face() {
        let colours = with_batch(|batch, color| {
            let sv = screen();
            let face = batch.mesh_face([0, 1, 2], false, false, &sv);
            batch.sample(&face, &fragment(0), &sv, color);
            batch.flush(color, true);
            // A later triangle's face, then the same samples after the row's write-out.
            batch.sample(&face, &fragment(1), &sv, color);
            let other = batch.mesh_face([0, 2, 1], false, true, &sv);
            batch.sample(&other, &fragment(2), &sv, color);
            batch.flush(color, false);
            color.to_vec()
        });
        assert_eq!(colours[0..4], colours[4..8], "the face's second sample");
        assert_ne!(colours[0..4], [0; 4], "the face's first sample was lit");
        assert_ne!(
            colours[8..12],
            colours[0..4],
            "the other face, seen from behind"
        );
    }

    #[test]
    fn faces_of_clipped_triangles_that_cover_nothing_do_not_pile_up() {
        let most = with_batch(|batch, color| {
            let sv = screen();
            let vertex = ClipVertex::default();
            let mut most = 0;
            for _ in 0..100 {
                batch.before_clipped(color);
                for _ in 0..MAX_CLIPPED - 2 {
                    batch.clipped_face([0, 1, 2], [&vertex; 3], false, &sv);
                }
                most = most.max(batch.faces.len());
            }
            most
        });
        assert!(most <= FACE_ROOM, "{most} faces held at once");
    }
}
