//! The triangle loop every shading mode shares: reject, clip, project, cull, rasterize, and hand
//! each covered sample that passed the depth test to the mode's sample sink.
//!
//! Each shading mode gets its own monomorphised loop (the sink is a type parameter), so flat
//! shading pays nothing for the attributes Phong shading interpolates. A triangle's per-face
//! data is made lazily, on its first covered sample: at depth 7 most triangles are smaller than
//! a pixel and many cover no sample centre at all.

use glam::Vec3;
use glam::Vec4;

use crate::clip::{ClipVertex, Clipper, MAX_VARYINGS, NOT_FINITE};
use crate::framebuffer::{Rect, SrgbTables};
use crate::raster::{
    doubled_area, fill_bounded, sample_bounds, Fragment, ScreenVertex, Shade, Target,
};
use crate::shade::{Striation, SurfaceModel};

use super::vertex::FrameConstants;
use super::{Drawable, RenderStats};

pub(super) type Varyings = [[f32; MAX_VARYINGS]; 3];

/// Perspective-correct weights of a triangle's vertices 1 and 2.
pub(super) type Weights = (f32, f32);

#[inline]
pub(super) fn interpolate(v: &Varyings, offset: usize, (b1, b2): Weights) -> Vec3 {
    let a = Vec3::new(v[0][offset], v[0][offset + 1], v[0][offset + 2]);
    let b = Vec3::new(v[1][offset], v[1][offset + 1], v[1][offset + 2]);
    let c = Vec3::new(v[2][offset], v[2][offset + 1], v[2][offset + 2]);
    a + (b - a) * b1 + (c - a) * b2
}

#[inline]
pub(super) fn put(out: &mut [f32; MAX_VARYINGS], offset: usize, v: Vec3) {
    out[offset..offset + 3].copy_from_slice(&v.to_array());
}

/// What every shading mode reads while it draws one drawable.
#[derive(Clone, Copy)]
pub(super) struct Stage<'a> {
    pub frame: &'a FrameConstants,
    pub tables: &'a SrgbTables,
    pub drawable: &'a Drawable<'a>,
    /// World-space positions: the drawable's own under the identity model transform.
    pub world: &'a [Vec3],
    pub surface: SurfaceModel,
    /// The stripes along the fibres, where the frame and the drawable have them.
    pub striation: Option<Striation>,
}

/// The per-vertex geometry the triangle loop reads, and the clipper it writes.
pub(super) struct Geometry<'s> {
    pub clip: &'s [Vec4],
    pub codes: &'s [u8],
    pub screen: &'s [ScreenVertex],
    pub clipper: &'s mut Clipper,
}

/// A projected triangle made ready for the rasterizer.
struct Oriented {
    /// Wound so that `area` is positive.
    sv: [ScreenVertex; 3],
    area: i64,
    bounds: Option<Rect>,
    /// Whether vertices 1 and 2 were swapped to make it so.
    swapped: bool,
    /// Whether it is seen from behind.
    back: bool,
}

/// Orients a projected triangle for the rasterizer (which takes positive area only), or rejects
/// it when it has no area or is a culled back face. Its sample box comes with it, `None` when no
/// sample centre lies in it (a fifth of the arm's triangles): such a triangle counts as drawn,
/// but costs no rasterizer set-up.
#[inline]
fn orient(
    sv: [ScreenVertex; 3],
    target: &Target,
    frame: &FrameConstants,
    closed: bool,
) -> Option<Oriented> {
    let area = doubled_area(&sv);
    if area == 0 {
        return None;
    }
    let swapped = area < 0;
    let back = swapped != frame.mirrored;
    if back && closed {
        return None;
    }
    Some(Oriented {
        sv: if swapped { [sv[0], sv[2], sv[1]] } else { sv },
        area: area.abs(),
        bounds: sample_bounds(&sv, target.width, target.height),
        swapped,
        back,
    })
}

/// Where the triangle loop sends a triangle's covered samples that passed the depth test. The
/// sink makes each triangle's per-triangle data (`Face`) itself, from the mesh's vertex indices
/// or from a clipped polygon's vertices, and colours the samples from it.
pub(super) trait SampleSink {
    type Face;

    /// The data of mesh triangle `t` (as stored, before orientation), rasterized with vertices
    /// 1 and 2 `swapped`, seen from behind when `back`.
    fn mesh_face(&mut self, t: [usize; 3], swapped: bool, back: bool) -> Self::Face;

    /// The data of one triangle of the clipped polygon of mesh triangle `t`, its vertices in
    /// rasterized order.
    fn clipped_face(&mut self, t: [usize; 3], fan: [&ClipVertex; 3], back: bool) -> Self::Face;

    fn sample(&mut self, face: &Self::Face, f: &Fragment, sv: &[ScreenVertex; 3], color: &mut [u8]);

    /// Colours the samples `mask` names of the pixel whose samples start at `first`, shaded
    /// once at `f`, in the whole colour plane (see [`Shade::pixel`]).
    fn pixel(
        &mut self,
        face: &Self::Face,
        f: &Fragment,
        sv: &[ScreenVertex; 3],
        first: usize,
        mask: u8,
        color: &mut [u8],
    );

    /// After each rasterized row, with the whole colour plane (see [`Shade::row_done`]).
    #[inline]
    fn row_done(&mut self, _color: &mut [u8]) {}

    /// Before a clipped polygon's faces are made, with the whole colour plane.
    #[inline]
    fn before_clipped(&mut self, _color: &mut [u8]) {}
}

/// How a triangle's face data is made: on its first covered sample from its mesh indices, or
/// already made (clipped triangles).
enum Pending<Face> {
    Mesh {
        t: [usize; 3],
        swapped: bool,
        back: bool,
    },
    Made(Face),
}

/// Hands one triangle's samples to a sink, making the triangle's face data on its first covered
/// sample: at depth 7 most triangles are smaller than a pixel and many cover no sample centre
/// at all, and per-face lighting of those measured an eighth of a flat frame.
struct Lazy<'a, K: SampleSink> {
    sv: &'a [ScreenVertex; 3],
    face: Pending<K::Face>,
    sink: &'a mut K,
}

impl<K: SampleSink> Shade for Lazy<'_, K> {
    #[inline]
    fn sample(&mut self, f: &Fragment, color: &mut [u8]) {
        if let Pending::Mesh { t, swapped, back } = self.face {
            self.face = Pending::Made(self.sink.mesh_face(t, swapped, back));
        }
        if let Pending::Made(face) = &self.face {
            self.sink.sample(face, f, self.sv, color);
        }
    }

    #[inline]
    fn pixel(&mut self, f: &Fragment, first: usize, mask: u8, color: &mut [u8]) {
        if let Pending::Mesh { t, swapped, back } = self.face {
            self.face = Pending::Made(self.sink.mesh_face(t, swapped, back));
        }
        if let Pending::Made(face) = &self.face {
            self.sink.pixel(face, f, self.sv, first, mask, color);
        }
    }

    #[inline]
    fn row_done(&mut self, color: &mut [u8]) {
        self.sink.row_done(color);
    }
}

/// Rasterizes one oriented triangle into `sink` (see [`Lazy`]); `MS`: the target multisamples.
#[inline]
fn fill_lazy<const MS: bool, K: SampleSink>(
    target: &mut Target,
    o: &Oriented,
    wire: bool,
    sink: &mut K,
    face: Pending<K::Face>,
) {
    let Some(bounds) = o.bounds else {
        return;
    };
    let lazy = Lazy {
        sv: &o.sv,
        face,
        sink,
    };
    fill_bounded::<MS, _>(target, &o.sv, o.area, bounds, wire, lazy);
}

/// The triangle loop shared by the shading modes: reject, clip, project, cull, rasterize.
/// `vary` writes a vertex's `n` varyings for the clipper to interpolate; `sink` makes each
/// triangle's face data and colours its samples. One loop is made for multisampled targets and
/// one for the others.
#[allow(clippy::too_many_arguments)]
pub(super) fn triangles<V, K>(
    g: Geometry,
    target: &mut Target,
    frame: &FrameConstants,
    d: &Drawable,
    n: usize,
    vary: &V,
    sink: &mut K,
    stats: &mut RenderStats,
) where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    K: SampleSink,
{
    if target.multisample() {
        triangle_loop::<true, V, K>(g, target, frame, d, n, vary, sink, stats);
    } else {
        triangle_loop::<false, V, K>(g, target, frame, d, n, vary, sink, stats);
    }
}

#[allow(clippy::too_many_arguments)]
fn triangle_loop<const MS: bool, V, K>(
    g: Geometry,
    target: &mut Target,
    frame: &FrameConstants,
    d: &Drawable,
    n: usize,
    vary: &V,
    sink: &mut K,
    stats: &mut RenderStats,
) where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    K: SampleSink,
{
    let vertex_count = g.clip.len();
    let wire = frame.wire_half_width.is_some();
    for tri in d.triangles {
        let t = tri.map(|i| i as usize);
        if t[0].max(t[1]).max(t[2]) >= vertex_count {
            continue;
        }
        let c = t.map(|i| g.codes[i]);
        if c[0] & c[1] & c[2] != 0 || (c[0] | c[1] | c[2]) & NOT_FINITE != 0 {
            continue;
        }
        if c[0] | c[1] | c[2] == 0 {
            let Some(o) = orient(t.map(|i| g.screen[i]), target, frame, d.closed) else {
                continue;
            };
            let face = Pending::Mesh {
                t,
                swapped: o.swapped,
                back: o.back,
            };
            fill_lazy::<MS, K>(target, &o, wire, sink, face);
            stats.triangles_drawn += 1;
            continue;
        }
        stats.triangles_clipped += 1;
        stats.triangles_drawn += fill_clipped::<MS, V, K>(
            &mut *g.clipper,
            g.clip,
            target,
            frame,
            d,
            t,
            c,
            n,
            vary,
            sink,
        ) as usize;
    }
}

/// Clips mesh triangle `t` (outcodes `c`) in homogeneous space and rasterizes the fan of its
/// clipped polygon; whether any of it was drawn.
#[allow(clippy::too_many_arguments)]
fn fill_clipped<const MS: bool, V, K>(
    clipper: &mut Clipper,
    clip: &[Vec4],
    target: &mut Target,
    frame: &FrameConstants,
    d: &Drawable,
    t: [usize; 3],
    c: [u8; 3],
    n: usize,
    vary: &V,
    sink: &mut K,
) -> bool
where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    K: SampleSink,
{
    let wire = frame.wire_half_width.is_some();
    let input = [0, 1, 2].map(|k| {
        let mut varyings = [0.0; MAX_VARYINGS];
        vary(t[k], &mut varyings);
        ClipVertex {
            clip: clip[t[k]],
            varyings,
        }
    });
    let polygon = clipper.clip([&input[0], &input[1], &input[2]], c[0] | c[1] | c[2], n);
    let vertices = polygon.vertices();
    sink.before_clipped(target.color);
    // Face data is per mesh triangle: every triangle of its polygon is seen from the side the
    // first one is.
    let mut back = None;
    for i in 1..vertices.len().saturating_sub(1) {
        let fan = [&vertices[0], &vertices[i], &vertices[i + 1]];
        let Some(o) = orient(fan.map(|v| frame.project(v.clip)), target, frame, d.closed) else {
            continue;
        };
        let order = if o.swapped {
            [fan[0], fan[2], fan[1]]
        } else {
            fan
        };
        let back = *back.get_or_insert(o.back);
        let face = Pending::Made(sink.clipped_face(t, order, back));
        fill_lazy::<MS, K>(target, &o, wire, sink, face);
    }
    back.is_some()
}
