//! Triangle rasterization by edge functions in fixed point, with early depth test.
//!
//! Guarantees:
//! - Coverage is decided at sample centres in exact [`FDot8`] integer arithmetic with the
//!   top-left fill rule, so triangles sharing an edge cover each sample along it exactly once,
//!   and a closed mesh has neither cracks nor double-blended seams.
//! - Depth (z/w) and the 1/w used for perspective-correct attributes are interpolated from the
//!   same integer edge values in a fixed order of f32 operations, so the same triangle drawn
//!   twice writes bit-identical depth. The depth test is `z <= stored`: a later draw of the same
//!   surface wins.
//!
//! Traversal is the bounding box (clamped to the target) walked row by row with incremental
//! edge steps, no multiplication in the inner loop: for triangles under 64 samples across (all
//! but a handful of a dense mesh's) the three edge values step together as one `i32x4` add,
//! exact at that size; larger triangles step three `i64` values.

use crate::fixed::{FDot8, SUBPIXEL_ONE};
use crate::framebuffer::{FreshRows, Rect, Span, SPAN_ROWS};
#[cfg(test)]
use crate::marks::EdgeMarks;
use crate::marks::{Marked, OVER_ITSELF};
use crate::simd::{F32x4, I32x4, Mask4};

/// A vertex after the perspective divide and viewport transform.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenVertex {
    pub x: FDot8,
    pub y: FDot8,
    /// z/w in [0, 1].
    pub z: f32,
    /// 1/w, for perspective-correct interpolation.
    pub inv_w: f32,
}

/// What the shading callback learns about one covered sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// The sample's column and row.
    pub x: u32,
    pub y: u32,
    /// Screen-space barycentric weights of vertices 1 and 2 (vertex 0 has 1 − w1 − w2).
    pub w1: f32,
    pub w2: f32,
    /// Interpolated 1/w.
    pub inv_w: f32,
    /// Distance in samples to the nearest edge of the triangle; only computed when asked for,
    /// otherwise infinite.
    pub edge_distance: f32,
}

impl Fragment {
    /// Perspective-correct weights of vertices 1 and 2 of triangle `v`. Left to the shader
    /// because flat shading needs none, and the division is the costliest step per sample.
    #[inline]
    pub fn perspective(&self, v: &[ScreenVertex; 3]) -> (f32, f32) {
        let r = 1.0 / self.inv_w;
        (self.w1 * v[1].inv_w * r, self.w2 * v[2].inv_w * r)
    }
}

/// The colour, depth and surface planes a triangle is drawn into.
pub struct Target<'a> {
    /// Width in samples.
    pub width: u32,
    /// Height in samples.
    pub height: u32,
    /// RGBA8 sRGB per sample.
    pub color: &'a mut [u8],
    /// z/w per sample, nearer is smaller.
    pub depth: &'a mut [f32],
    /// Which surface covers each sample ([`NO_PART`](crate::framebuffer::NO_PART) where none
    /// does): written with the depth, so picking is exact wherever the image is.
    pub surfaces: &'a mut [u16],
    /// The surface the triangles now being drawn belong to. Where it has [`OVER_ITSELF`], the
    /// samples a frame without antialiasing writes have it only where the surface covered them
    /// before (or, hidden, comes to cover them after), so that they say where it covers itself
    /// ([`walk`]).
    pub surface: u16,
    /// For each [`SPAN_ROWS`] rows of pixels, grows to cover every pixel a triangle may have
    /// written there (see [`Target::mark`]); rows it does not have are not recorded.
    pub rows: &'a mut [Span],
    /// The planes' rows not cleared yet, which [`Target::reach_rows`] clears before a drawable
    /// is drawn there.
    pub fresh: FreshRows<'a>,
    /// With marks the target multisamples ([`Target::multisample`]), and draws the marked
    /// pixels alone (see [`crate::marks`]): the samples of the others are left as they were,
    /// and no triangle that touches none of them is set up. Without, the planes are rows of
    /// samples and every sample is shaded.
    pub marks: Option<Marked<'a>>,
}

/// Twice the signed area in [`FDot8`]² units; positive for triangles that run counter-clockwise
/// as seen on the screen, as the front faces of outward-wound meshes do. (The y-down screen
/// flips the sign of the usual formula, so the edge function below is its negation.)
#[inline]
pub fn doubled_area(v: &[ScreenVertex; 3]) -> i64 {
    edge_value(&v[0], &v[1], v[2].x, v[2].y)
}

#[inline]
fn edge_value(a: &ScreenVertex, b: &ScreenVertex, px: FDot8, py: FDot8) -> i64 {
    let (dx, dy) = ((b.x.0 - a.x.0) as i64, (b.y.0 - a.y.0) as i64);
    dy * (px.0 - a.x.0) as i64 - dx * (py.0 - a.y.0) as i64
}

/// Top-left rule for a positively wound triangle on a y-down screen: a left edge runs downward,
/// a top edge runs exactly horizontally to the left (its triangle lies below it).
#[inline]
fn is_top_left(a: &ScreenVertex, b: &ScreenVertex) -> bool {
    let (dx, dy) = (b.x.0 - a.x.0, b.y.0 - a.y.0);
    dy > 0 || (dy == 0 && dx < 0)
}

/// The samples whose centres lie within a triangle's bounding box, clamped to a target of
/// `width` × `height` samples; `None` when there are none. Needs no orientation, so the triangle
/// loop rejects the many small triangles that miss every sample centre before it computes their
/// area.
#[inline]
pub fn sample_bounds(v: &[ScreenVertex; 3], width: u32, height: u32) -> Option<Rect> {
    let half = SUBPIXEL_ONE / 2;
    let (min_x, max_x) = (
        v[0].x.0.min(v[1].x.0).min(v[2].x.0),
        v[0].x.0.max(v[1].x.0).max(v[2].x.0),
    );
    let (min_y, max_y) = (
        v[0].y.0.min(v[1].y.0).min(v[2].y.0),
        v[0].y.0.max(v[1].y.0).max(v[2].y.0),
    );
    let x0 = ((min_x - half + SUBPIXEL_ONE - 1) >> 8).max(0);
    let x1 = ((max_x - half) >> 8).min(width as i32 - 1);
    let y0 = ((min_y - half + SUBPIXEL_ONE - 1) >> 8).max(0);
    let y1 = ((max_y - half) >> 8).min(height as i32 - 1);
    (x0 <= x1 && y0 <= y1).then_some(Rect { x0, y0, x1, y1 })
}

/// What the rasterizer does with the samples it finds.
pub trait Shade {
    /// Colours a covered sample that passed the depth test; `color` is its RGBA8.
    fn sample(&mut self, fragment: &Fragment, color: &mut [u8]);

    /// Colours the samples of one pixel of a multisampled target that a triangle covers and
    /// that passed the depth test, shaded once at `fragment` (one of them). The pixel's samples
    /// are the four from index `first` of the planes, in the order of [`PIXEL_SAMPLES`]; `mask`
    /// says which to colour; `color` is the whole colour plane. By default each is shaded as
    /// [`Shade::sample`] shades it, from the same fragment.
    #[inline]
    fn pixel(&mut self, fragment: &Fragment, first: usize, mask: u8, color: &mut [u8]) {
        for i in masked_samples(first, mask) {
            self.sample(fragment, &mut color[i * 4..i * 4 + 4]);
        }
    }

    /// Called after each row with the whole colour plane, so that a shader which batches its
    /// samples can write the colours it holds before its batch overflows.
    #[inline]
    fn row_done(&mut self, _color: &mut [u8]) {}
}

/// The offsets (column, row) within its pixel of each sample of a multisampled target, in the
/// order the planes hold them and a coverage mask's bits name them: 2×2, an ordered grid.
pub const PIXEL_SAMPLES: [(u32, u32); 4] = [(0, 0), (1, 0), (0, 1), (1, 1)];

/// The indices of the samples `mask` names of the pixel whose samples start at `first`.
#[inline]
pub fn masked_samples(first: usize, mask: u8) -> impl Iterator<Item = usize> {
    (0..4)
        .filter(move |k| mask & (1 << k) != 0)
        .map(move |k| first + k)
}

/// Writes `c` into the samples `mask` names of the pixel whose samples start at `first`, in a
/// colour plane: the pixel's four samples read and written whole, those `mask` leaves out as
/// they were, so that no branch depends on which samples a pixel's triangle covers (a branch
/// per sample, mispredicted at the pixels along the triangles' edges, measured a few per cent
/// of an antialiased frame).
#[inline(always)]
pub fn colour_samples(color: &mut [u8], first: usize, mask: u8, c: [u8; 4]) {
    let quad: &mut [u8; 16] = (&mut color[first * 4..first * 4 + 16])
        .try_into()
        .expect("a pixel's four samples are 16 bytes");
    // Two samples' worth in a u64 (wasm multiplies those natively, not a u128).
    let pair = u64::from(u32::from_le_bytes(c)) * 0x0000_0001_0000_0001;
    let new = u128::from(pair) << 64 | u128::from(pair);
    let keep = SAMPLE_BYTES[usize::from(mask & 0b1111)];
    *quad = ((new & keep) | (u128::from_le_bytes(*quad) & !keep)).to_le_bytes();
}

/// For each coverage mask, the bits of the samples it names among a pixel's four RGBA8 samples
/// read as one little-endian u128.
const SAMPLE_BYTES: [u128; 16] = {
    let mut bytes = [0u128; 16];
    let mut mask = 0;
    while mask < 16 {
        let mut k = 0;
        while k < 4 {
            if mask & (1 << k) != 0 {
                bytes[mask] |= 0xffff_ffff << (32 * k);
            }
            k += 1;
        }
        mask += 1;
    }
    bytes
};

/// Writes the depths `z` and `surface` into the samples `pass` names (`mask`, its bits) of the
/// pixel whose samples start at `at` of a pixel row's planes, whose stored depths were
/// `stored`: all four written, those left out as they were, with no branch on the mask.
#[inline(always)]
fn store_samples(
    (depth, surfaces): (&mut [f32], &mut [u16]),
    at: usize,
    (pass, mask): (Mask4, u8),
    (z, stored): (F32x4, F32x4),
    surface: u16,
) {
    depth[at..at + 4].copy_from_slice(&pass.select(z, stored).to_array());
    let quad: &mut [u16; 4] = (&mut surfaces[at..at + 4])
        .try_into()
        .expect("a pixel's four samples");
    for (k, p) in quad.iter_mut().enumerate() {
        *p = if mask & (1 << k) != 0 { surface } else { *p };
    }
}

/// Tests the four depths `z` of the pixel at sample column `px`, sample row `y`, whose samples
/// start at `at` of the planes, against those stored, in lanes, among the samples `covered`
/// names; writes those that pass, and shades the pixel once for them, at the first that passed,
/// from its weights `w1`, `w2` and its edge values (`edges(k)` for sample `k`). Returns how
/// many passed.
#[inline(always)]
fn depth_test_pixel<S: Shade>(
    (depth, surfaces, surface): (&mut [f32], &mut [u16], u16),
    (z, w1, w2, covered): (F32x4, F32x4, F32x4, u32),
    edges: impl FnOnce(usize) -> [f32; 3],
    (px, y, at): (usize, usize, usize),
    (plane, want_edge_distance): (&Plane, bool),
    (shade, color): (&mut S, &mut [u8]),
) -> u32 {
    let stored = F32x4::from_array([depth[at], depth[at + 1], depth[at + 2], depth[at + 3]]);
    let pass = stored.ge(z).and(Mask4::from_bitmask(covered));
    let mask = pass.bitmask() as u8;
    if mask == 0 {
        return 0;
    }
    store_samples((depth, surfaces), at, (pass, mask), (z, stored), surface);
    let k = mask.trailing_zeros() as usize;
    let weights = (w1.to_array()[k], w2.to_array()[k]);
    let pixel = (px as u32, y as u32, k);
    let fragment = plane.pixel_fragment(pixel, weights, edges(k), want_edge_distance);
    shade.pixel(&fragment, at, mask, color);
    mask.count_ones()
}

impl Target<'_> {
    /// Whether the samples are 2×2 a pixel (width and height even), the planes hold the marked
    /// pixels' alone, each pixel's four side by side in the order of their ranks
    /// ([`Target::sample_index`]), and each triangle is shaded once a pixel
    /// ([`Shade::pixel`]), as multisampling does: where the target has marks.
    #[inline]
    pub fn multisample(&self) -> bool {
        self.marks.is_some()
    }

    /// Clears the fresh rows (see [`FreshRows`]) among sample rows `y0` to `y1` (clamped to the
    /// target), before anything is drawn there.
    pub fn reach_rows(&mut self, y0: i32, y1: i32) {
        if !self.fresh.any() {
            return;
        }
        let shift = self.multisample() as i32;
        let last = ((self.height as i32 >> shift) - 1).max(0);
        let (a, b) = ((y0 >> shift).clamp(0, last), (y1 >> shift).clamp(0, last));
        if a > b {
            return;
        }
        for k in a as usize / SPAN_ROWS..=b as usize / SPAN_ROWS {
            let planes = (&mut *self.color, &mut *self.depth, &mut *self.surfaces);
            self.fresh.reach(k, planes);
        }
    }

    /// Records that samples in `rect` (clamped to the target) may be written.
    #[inline]
    pub fn mark(&mut self, rect: Rect) {
        // Samples to pixels.
        let shift = self.multisample() as i32;
        let (x0, x1) = (rect.x0 >> shift, rect.x1 >> shift);
        let first = (rect.y0 >> shift) as u32 as usize / SPAN_ROWS;
        let last = (rect.y1 >> shift) as u32 as usize / SPAN_ROWS;
        for span in self.rows.iter_mut().take(last + 1).skip(first) {
            span.include(x0, x1);
        }
    }

    /// The index in the planes of the sample at column `x`, row `y` (in samples): `None` in a
    /// multisampled target where its pixel is not marked.
    #[inline]
    pub fn sample_index(&self, x: u32, y: u32) -> Option<usize> {
        match self.marks {
            Some(marks) => marks
                .rank((x / 2) as usize, (y / 2) as usize)
                .map(|rank| rank * 4 + ((y & 1) * 2 + (x & 1)) as usize),
            None => Some(y as usize * self.width as usize + x as usize),
        }
    }
}

/// A closure from fragment to colour shades each sample as it comes.
impl<F: FnMut(&Fragment) -> [u8; 4]> Shade for F {
    #[inline]
    fn sample(&mut self, fragment: &Fragment, color: &mut [u8]) {
        color.copy_from_slice(&self(fragment));
    }
}

/// Fills a triangle whose [`doubled_area`] is positive (others are skipped), calling `shade`
/// for each covered sample that passes the depth test. Returns the number of samples written.
/// The triangle loop culls and bounds triangles itself and calls [`fill_bounded`]; the tests
/// use this.
#[cfg(test)]
pub fn fill_triangle<S: Shade>(
    target: &mut Target,
    v: &[ScreenVertex; 3],
    want_edge_distance: bool,
    shade: S,
) -> u32 {
    let area = doubled_area(v);
    if area <= 0 {
        return 0;
    }
    match sample_bounds(v, target.width, target.height) {
        Some(bounds) if target.multisample() => {
            fill_bounded::<true, S>(target, v, area, bounds, want_edge_distance, shade)
        }
        Some(bounds) => {
            fill_bounded::<false, S>(target, v, area, bounds, want_edge_distance, shade)
        }
        None => 0,
    }
}

/// `fill_triangle` (the tests') for a caller that has already computed the triangle's positive
/// `area` ([`doubled_area`]) and its [`sample_bounds`], as the triangle loop does to cull and
/// reject with them; computing them twice measured a tenth of the per-triangle cost.
///
/// `MULTISAMPLE` must be the target's [`Target::multisample`]: a constant, so that the triangle
/// loops of frames without antialiasing carry none of the pixel walk (inlined beside the sample
/// walk, it made them up to 9% slower).
#[inline(always)]
pub fn fill_bounded<const MULTISAMPLE: bool, S: Shade>(
    target: &mut Target,
    v: &[ScreenVertex; 3],
    area: i64,
    bounds: Rect,
    want_edge_distance: bool,
    mut shade: S,
) -> u32 {
    debug_assert!(
        area > 0 && area == doubled_area(v),
        "area {area} is not the triangle's positive doubled area {}",
        doubled_area(v)
    );
    debug_assert_eq!(Some(bounds), sample_bounds(v, target.width, target.height));
    // The edge distance is asked for by the wireframe overlay only.
    let wire = want_edge_distance;
    debug_assert_eq!(MULTISAMPLE, target.multisample());
    if MULTISAMPLE {
        // Whole pixels: the box grows to even rows and columns, at most a sample each way,
        // which keeps the lanes' edge values in range (see `I32_LANES_EXTENT`).
        let pixels = Rect {
            x0: bounds.x0 & !1,
            y0: bounds.y0 & !1,
            x1: bounds.x1 | 1,
            y1: bounds.y1 | 1,
        };
        let marks = target.marks.expect("a multisampled target has its marks");
        let (px0, px1) = ((pixels.x0 / 2) as usize, (pixels.x1 / 2) as usize);
        let mut rows = (pixels.y0 / 2) as usize..=(pixels.y1 / 2) as usize;
        if !rows.any(|py| marks.any(py, px0, px1)) {
            return 0;
        }
        target.mark(pixels);
        let (edges, plane) = set_up(v, area, pixels, want_edge_distance);
        // Only the marked pixels are visited: in lanes where the edge values fit them.
        return if fits_i32_lanes(v) {
            walk_marked::<PixelLanes, _>(target, pixels, edges, &plane, wire, &mut shade)
        } else {
            walk_marked::<PixelWide, _>(target, pixels, edges, &plane, wire, &mut shade)
        };
    }
    target.mark(bounds);
    let (edges, plane) = set_up(v, area, bounds, want_edge_distance);
    if fits_i32_lanes(v) {
        walk(target, bounds, edges.map(lanes), &plane, wire, &mut shade)
    } else {
        walk(target, bounds, edges, &plane, wire, &mut shade)
    }
}

/// A triangle's edge values at its box's top-left sample, and their steps along a row and down
/// a column.
#[derive(Clone, Copy)]
struct EdgeSteps<E> {
    top_left: E,
    step_x: E,
    step_y: E,
}

impl<E> EdgeSteps<E> {
    #[inline]
    fn map<F>(self, f: impl Fn(E) -> F) -> EdgeSteps<F> {
        EdgeSteps {
            top_left: f(self.top_left),
            step_x: f(self.step_x),
            step_y: f(self.step_y),
        }
    }
}

/// The edge values and steps of a triangle's box, and its interpolation plane.
#[inline(always)]
fn set_up(
    v: &[ScreenVertex; 3],
    area: i64,
    bounds: Rect,
    want_edge_distance: bool,
) -> (EdgeSteps<[i64; 3]>, Plane) {
    // Edge k is opposite vertex k, so its value is vertex k's barycentric weight times `area`.
    let edges = [(1, 2), (2, 0), (0, 1)];
    let (cx, cy) = (
        FDot8::sample_centre(bounds.x0),
        FDot8::sample_centre(bounds.y0),
    );
    let mut row = [0i64; 3];
    let mut step_x = [0i64; 3];
    let mut step_y = [0i64; 3];
    let mut inv_len = [0f32; 3];
    for (k, &(a, b)) in edges.iter().enumerate() {
        let (a, b) = (&v[a], &v[b]);
        let bias = if is_top_left(a, b) { 0 } else { -1 };
        row[k] = edge_value(a, b, cx, cy) + bias;
        step_x[k] = ((b.y.0 - a.y.0) as i64) * SUBPIXEL_ONE as i64;
        step_y[k] = -((b.x.0 - a.x.0) as i64) * SUBPIXEL_ONE as i64;
        if want_edge_distance {
            let (dx, dy) = ((b.x.0 - a.x.0) as f32, (b.y.0 - a.y.0) as f32);
            inv_len[k] = 1.0 / ((dx * dx + dy * dy).sqrt() * SUBPIXEL_ONE as f32);
        }
    }
    let plane = Plane {
        inv_area: 1.0 / area as f32,
        z0: v[0].z,
        dz1: v[1].z - v[0].z,
        dz2: v[2].z - v[0].z,
        iw0: v[0].inv_w,
        diw1: v[1].inv_w - v[0].inv_w,
        diw2: v[2].inv_w - v[0].inv_w,
        inv_len,
    };
    let edges = EdgeSteps {
        top_left: row,
        step_x,
        step_y,
    };
    (edges, plane)
}

/// What a triangle's samples interpolate: depth and 1/w over the screen-space weights, and the
/// edges' reciprocal lengths for the edge distance (zero when it is not wanted).
struct Plane {
    inv_area: f32,
    z0: f32,
    dz1: f32,
    dz2: f32,
    iw0: f32,
    diw1: f32,
    diw2: f32,
    inv_len: [f32; 3],
}

impl Plane {
    /// 1/area, z0, dz1 and dz2 in every lane, for interpolating a pixel's four depths at once.
    #[inline(always)]
    fn depth_lanes(&self) -> [F32x4; 4] {
        [self.inv_area, self.z0, self.dz1, self.dz2].map(F32x4::splat)
    }

    /// The fragment of sample `k` ([`PIXEL_SAMPLES`]) of the pixel whose top-left sample is at
    /// column `x`, row `y`, from its screen-space weights and (for the edge distance, when it is
    /// wanted) its three edge values as f32.
    #[inline(always)]
    fn pixel_fragment(
        &self,
        (x, y, k): (u32, u32, usize),
        (w1, w2): (f32, f32),
        f: [f32; 3],
        want_edge_distance: bool,
    ) -> Fragment {
        let edge_distance = if want_edge_distance {
            let inv_len = self.inv_len;
            (f[0] * inv_len[0])
                .min(f[1] * inv_len[1])
                .min(f[2] * inv_len[2])
        } else {
            f32::INFINITY
        };
        let (dx, dy) = PIXEL_SAMPLES[k];
        Fragment {
            x: x + dx,
            y: y + dy,
            w1,
            w2,
            inv_w: self.iw0 + w1 * self.diw1 + w2 * self.diw2,
            edge_distance,
        }
    }
}

/// Largest extent, in [`FDot8`] units along either axis, of a triangle whose edge values the
/// walk keeps in i32 lanes. At every sample centre inside its box, an edge value is a sum of two
/// products of coordinate differences no larger than the extent, so it stays under
/// 2·(2¹⁴)² = 2²⁹ in magnitude; values stepped past the box may wrap, but are never tested.
const I32_LANES_EXTENT: i32 = 1 << 14;

/// Whether a triangle is small enough for [`EdgeLanes`]: 64 samples along each axis, which all
/// but a handful of a dense mesh's triangles are.
#[inline]
fn fits_i32_lanes(v: &[ScreenVertex; 3]) -> bool {
    let extent = |c: [i32; 3]| c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2]);
    extent(v.map(|p| p.x.0)) < I32_LANES_EXTENT && extent(v.map(|p| p.y.0)) < I32_LANES_EXTENT
}

/// A sample's three edge values, stepped from sample to sample.
trait Edges: Copy {
    fn step(self, by: Self) -> Self;
    /// Whether every edge value is non-negative: the sample is covered.
    fn covers(self) -> bool;
    /// The values as f32.
    fn floats(self) -> [f32; 3];
}

/// Edge values of a triangle that [`fits_i32_lanes`] in the lanes of an [`EdgeLanes`].
#[inline]
fn lanes(e: [i64; 3]) -> EdgeLanes {
    EdgeLanes(I32x4::from_array([
        e[0] as i32,
        e[1] as i32,
        e[2] as i32,
        0,
    ]))
}

/// Exact for any triangle within the guard band.
impl Edges for [i64; 3] {
    #[inline]
    fn step(self, by: Self) -> Self {
        [self[0] + by[0], self[1] + by[1], self[2] + by[2]]
    }

    #[inline]
    fn covers(self) -> bool {
        (self[0] | self[1] | self[2]) >= 0
    }

    #[inline]
    fn floats(self) -> [f32; 3] {
        self.map(|e| e as f32)
    }
}

/// The three edge values in the lanes of one vector (the fourth lane stays zero), for
/// triangles that [`fits_i32_lanes`]. One register holds what three 64-bit ones held, which is
/// what the browser's compiler, short of registers in the whole triangle loop, needed; the
/// values and their f32 conversions are the same as the `i64` walk's.
#[derive(Clone, Copy)]
struct EdgeLanes(I32x4);

impl Edges for EdgeLanes {
    #[inline]
    fn step(self, by: Self) -> Self {
        EdgeLanes(self.0 + by.0)
    }

    #[inline]
    fn covers(self) -> bool {
        self.0.sign_mask() == 0
    }

    #[inline]
    fn floats(self) -> [f32; 3] {
        let [a, b, c, _] = self.0.to_f32().to_array();
        [a, b, c]
    }
}

/// Walks a triangle's sample box row by row from its edge values and steps.
#[inline(always)]
fn walk<E: Edges, S: Shade>(
    target: &mut Target,
    bounds: Rect,
    edges: EdgeSteps<E>,
    plane: &Plane,
    want_edge_distance: bool,
    shade: &mut S,
) -> u32 {
    let Rect { x0, y0, x1, y1 } = bounds;
    let width = target.width as usize;
    let surface = target.surface;
    // The surface alone, where a sample it is the first to cover is written, and what tells
    // whether it covered a sample before: only where `surface` asks for its layers.
    let layer = surface & OVER_ITSELF;
    let (first_cover, same) = (surface & !layer, |s: u16| s | layer == surface);
    let mut written = 0;
    // Exclusive ranges and per-row slices: `..=` loops and indexed stores measured slower.
    let (x0u, x1u) = (x0 as usize, x1 as usize + 1);
    let EdgeSteps {
        top_left: mut row,
        step_x,
        step_y,
    } = edges;
    for y in y0..y1 + 1 {
        let mut e = row;
        // The triangle is convex, so a row's covered samples are one run. Its start is found
        // by a loop that holds nothing but the edge values, which most of a small triangle's
        // box is spent in; the run is walked from there until the first sample outside.
        let mut start = x0u;
        while start < x1u && !e.covers() {
            e = e.step(step_x);
            start += 1;
        }
        let base = y as usize * width;
        let depth_row = &mut target.depth[base + start..base + x1u];
        let surface_row = &mut target.surfaces[base + start..base + x1u];
        let color_row = &mut target.color[(base + start) * 4..(base + x1u) * 4];
        for (dx, ((depth, covering), color)) in depth_row
            .iter_mut()
            .zip(surface_row.iter_mut())
            .zip(color_row.chunks_exact_mut(4))
            .enumerate()
        {
            if !e.covers() {
                break;
            }
            let f = e.floats();
            let w1 = f[1] * plane.inv_area;
            let w2 = f[2] * plane.inv_area;
            let z = plane.z0 + w1 * plane.dz1 + w2 * plane.dz2;
            if z <= *depth {
                let iw = plane.iw0 + w1 * plane.diw1 + w2 * plane.diw2;
                let edge_distance = if want_edge_distance {
                    let inv_len = plane.inv_len;
                    (f[0] * inv_len[0])
                        .min(f[1] * inv_len[1])
                        .min(f[2] * inv_len[2])
                } else {
                    f32::INFINITY
                };
                let fragment = Fragment {
                    x: (start + dx) as u32,
                    y: y as u32,
                    w1,
                    w2,
                    inv_w: iw,
                    edge_distance,
                };
                *depth = z;
                *covering = if same(*covering) {
                    surface
                } else {
                    first_cover
                };
                shade.sample(&fragment, color);
                written += 1;
            } else if layer != 0 && same(*covering) {
                // Hidden behind itself: the layer in front covers it.
                *covering = surface;
            }
            e = e.step(step_x);
        }
        shade.row_done(target.color);
        row = row.step(step_y);
    }
    written
}

/// A pixel's edge values at its four samples ([`PIXEL_SAMPLES`]), as [`walk_marked`] makes
/// them from its row's: exact `i64` values for any triangle within the guard band
/// ([`PixelWide`]), or, for a triangle that [`fits_i32_lanes`], each edge's four values in the
/// lanes of a vector ([`PixelLanes`]). Both give the same values and the same f32 conversions.
trait PixelEdges: Copy {
    /// The edge values of the pixel `dx` samples along a row whose top-left sample has `row`,
    /// from their steps a sample along the row (`step_x`) and down a column (`step_y`).
    fn at(row: [i64; 3], step_x: [i64; 3], step_y: [i64; 3], dx: i64) -> Self;
    /// Which of the four samples are covered: bit k for sample k.
    fn covered(&self) -> u32;
    /// Edges 1 and 2 at the four samples, as f32, in lanes.
    fn weight_lanes(&self) -> (F32x4, F32x4);
    /// The three edge values of sample `k`, as f32.
    fn floats(&self, k: usize) -> [f32; 3];
}

/// A pixel's three edge values at each of its four samples, exact for any triangle within the
/// guard band.
type PixelWide = [[i64; 3]; 4];

impl PixelEdges for PixelWide {
    #[inline(always)]
    fn at(row: [i64; 3], step_x: [i64; 3], step_y: [i64; 3], dx: i64) -> Self {
        let top = [0, 1, 2].map(|k| row[k] + step_x[k] * dx);
        let bottom = top.step(step_y);
        [top, top.step(step_x), bottom, bottom.step(step_x)]
    }

    #[inline(always)]
    fn covered(&self) -> u32 {
        (0..4)
            .filter(|&k| self[k].covers())
            .fold(0, |m, k| m | 1 << k)
    }

    #[inline(always)]
    fn weight_lanes(&self) -> (F32x4, F32x4) {
        let f = self.map(Edges::floats);
        (
            F32x4::from_array(f.map(|f| f[1])),
            F32x4::from_array(f.map(|f| f[2])),
        )
    }

    #[inline(always)]
    fn floats(&self, k: usize) -> [f32; 3] {
        self[k].floats()
    }
}

/// Each edge's values at a pixel's four samples in the lanes of a vector, made at once from the
/// row's, for a triangle that [`fits_i32_lanes`]: their signs give the pixel's coverage.
#[derive(Clone, Copy)]
struct PixelLanes([I32x4; 3]);

impl PixelEdges for PixelLanes {
    #[inline(always)]
    fn at(row: [i64; 3], step_x: [i64; 3], step_y: [i64; 3], dx: i64) -> Self {
        PixelLanes([0, 1, 2].map(|k| pixel_lanes(row[k] + step_x[k] * dx, step_x[k], step_y[k])))
    }

    #[inline(always)]
    fn covered(&self) -> u32 {
        let e = &self.0;
        !(e[0].sign_mask() | e[1].sign_mask() | e[2].sign_mask()) & 0b1111
    }

    #[inline(always)]
    fn weight_lanes(&self) -> (F32x4, F32x4) {
        (self.0[1].to_f32(), self.0[2].to_f32())
    }

    #[inline(always)]
    fn floats(&self, k: usize) -> [f32; 3] {
        self.0.map(|v| v.to_f32().to_array()[k])
    }
}

/// Walks the marked pixels of a multisampled triangle's box: the edge values at each are
/// computed from those at the box's row start, exactly (as `P` makes them), its covered
/// samples depth-tested in lanes and written with the values [`walk`] would give them, and the
/// pixel shaded once, at the first sample that passed, for all of them ([`Shade::pixel`]). Only
/// the marked pixels of the run a row may cover ([`row_pixels`]) are visited. `bounds` starts
/// and ends on whole pixels.
#[inline(always)]
fn walk_marked<P: PixelEdges, S: Shade>(
    target: &mut Target,
    bounds: Rect,
    edges: EdgeSteps<[i64; 3]>,
    plane: &Plane,
    want_edge_distance: bool,
    shade: &mut S,
) -> u32 {
    let Rect { x0, y0, x1, y1 } = bounds;
    let marks = target.marks.expect("a multisampled target has its marks");
    let surface = target.surface;
    let mut written = 0;
    let EdgeSteps {
        top_left: mut row,
        step_x,
        step_y,
    } = edges;
    let step_2y = step_y.step(step_y);
    let [inv_area, z0, dz1, dz2] = plane.depth_lanes();
    let first = x0 as usize / 2;
    let last = (x1 - x0) as usize / 2;
    let mut y = y0 as usize;
    while y < y1 as usize {
        if let Some((c0, c1)) = row_pixels(row, step_x, step_y, last) {
            for (p, rank) in marks.columns(y / 2, first + c0, first + c1) {
                let e = P::at(row, step_x, step_y, 2 * (p - first) as i64);
                let covered = e.covered();
                if covered == 0 {
                    continue;
                }
                let (e1, e2) = e.weight_lanes();
                let (w1, w2) = (e1 * inv_area, e2 * inv_area);
                let z = z0 + w1 * dz1 + w2 * dz2;
                let edges = |k: usize| match want_edge_distance {
                    true => e.floats(k),
                    false => [0.0; 3],
                };
                written += depth_test_pixel(
                    (&mut *target.depth, &mut *target.surfaces, surface),
                    (z, w1, w2, covered),
                    edges,
                    (p * 2, y, rank * 4),
                    (plane, want_edge_distance),
                    (&mut *shade, &mut *target.color),
                );
            }
        }
        shade.row_done(target.color);
        row = row.step(step_2y);
        y += 2;
    }
    written
}

/// The pixels of a row of a multisampled triangle's box, counted from the box's first, that a
/// triangle may cover a sample of, first and last (`None` for none): `row` holds the edge
/// values at the row's top-left sample, `step_x` and `step_y` their steps a sample, and the row
/// has `last + 1` pixels. A pixel is kept where each edge's greatest value over its four
/// samples is not negative; that holds wherever a sample is covered, and the pixels it keeps
/// are one run, each edge's values being linear along the row.
#[inline(always)]
fn row_pixels(
    row: [i64; 3],
    step_x: [i64; 3],
    step_y: [i64; 3],
    last: usize,
) -> Option<(usize, usize)> {
    let (mut lo, mut hi) = (0i64, last as i64);
    for k in 0..3 {
        // Edge k's greatest value over the first pixel's samples, and its step a pixel.
        let at = row[k] + step_x[k].max(0) + step_y[k].max(0);
        let step = 2 * step_x[k];
        match step.signum() {
            1 if at < 0 => lo = lo.max((-at + step - 1) / step),
            -1 if at < 0 => return None,
            -1 => hi = hi.min(at / -step),
            0 if at < 0 => return None,
            _ => {}
        }
    }
    (lo <= hi).then_some((lo as usize, hi as usize))
}

/// One edge's values at a pixel's four samples ([`PIXEL_SAMPLES`]), in the lanes of a vector.
#[inline(always)]
fn pixel_lanes(at: i64, step_x: i64, step_y: i64) -> I32x4 {
    let (at, sx, sy) = (at as i32, step_x as i32, step_y as i32);
    I32x4::from_array([at, at + sx, at + sy, at + sx + sy])
}

#[cfg(test)]
mod fill_rule;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::framebuffer::NO_PART;
    use glam::Vec3;

    fn vertex(x: f32, y: f32) -> ScreenVertex {
        ScreenVertex {
            x: FDot8::from_f32(x),
            y: FDot8::from_f32(y),
            z: 0.5,
            inv_w: 1.0,
        }
    }

    /// Every fragment a walk of `v` emits (depth test always passing), as bits for comparison.
    fn fragments<E: Edges>(
        v: &[ScreenVertex; 3],
        size: u32,
        wrap: impl Fn([i64; 3]) -> E,
    ) -> Vec<[u32; 6]> {
        let area = doubled_area(v);
        let Some(bounds) = sample_bounds(v, size, size) else {
            return Vec::new();
        };
        let mut color = vec![0u8; (size * size * 4) as usize];
        let mut depth = vec![f32::INFINITY; (size * size) as usize];
        let mut surfaces = vec![NO_PART; depth.len()];
        let mut target = Target {
            width: size,
            height: size,
            color: &mut color,
            depth: &mut depth,
            surfaces: &mut surfaces,
            surface: 0,
            rows: &mut [],
            fresh: FreshRows::none(),
            marks: None,
        };
        let (edges, plane) = set_up(v, area, bounds, true);
        let mut out = Vec::new();
        let mut record = |f: &Fragment| {
            out.push([
                f.x,
                f.y,
                f.w1.to_bits(),
                f.w2.to_bits(),
                f.inv_w.to_bits(),
                f.edge_distance.to_bits(),
            ]);
            [0; 4]
        };
        walk(
            &mut target,
            bounds,
            edges.map(wrap),
            &plane,
            true,
            &mut record,
        );
        out
    }

    /// The i32-lane walk that small triangles take emits exactly the fragments of the i64 walk,
    /// up to the largest extent it is used for. (Edge values are relative to a vertex, so where
    /// on the target the triangle lies does not matter.)
    /// `count` random counter-clockwise triangles small enough for the i32 lanes, in a square
    /// `room` samples a side: extents from `smallest` (in FDot8 units) up to the lanes' limit,
    /// placed anywhere, with random depths and 1/w.
    fn lane_sized_triangles(
        seed: u64,
        count: usize,
        room: i32,
        smallest: i32,
    ) -> Vec<[ScreenVertex; 3]> {
        let mut state = seed;
        let mut next = |n: i32| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as i32
        };
        let mut triangles = Vec::with_capacity(count);
        while triangles.len() < count {
            let extent = [smallest, 1024, I32_LANES_EXTENT - 1][next(3) as usize];
            let (ox, oy) = (next(room * 256 - extent), next(room * 256 - extent));
            let mut v = [0; 3].map(|_| ScreenVertex {
                x: FDot8(ox + next(extent)),
                y: FDot8(oy + next(extent)),
                z: next(1000) as f32 / 1000.0,
                inv_w: 1.0 + next(1000) as f32 / 100.0,
            });
            if doubled_area(&v) < 0 {
                v.swap(1, 2);
            }
            if doubled_area(&v) != 0 && fits_i32_lanes(&v) {
                triangles.push(v);
            }
        }
        triangles
    }

    /// The pixels a row of a triangle's box keeps ([`row_pixels`]) are one run that holds every
    /// pixel with a covered sample.
    #[test]
    fn a_rows_kept_pixels_hold_every_pixel_with_a_covered_sample() {
        let size = 40u32;
        let mut rows = 0;
        for v in lane_sized_triangles(0x9e37_79b9_7f4a_7c15, 400, size as i32 * 2, 64) {
            // A triangle between sample centres has no box.
            let Some(bounds) = sample_bounds(&v, size * 2, size * 2) else {
                continue;
            };
            let pixels = Rect {
                x0: bounds.x0 & !1,
                y0: bounds.y0 & !1,
                x1: bounds.x1 | 1,
                y1: bounds.y1 | 1,
            };
            let (edges, _) = set_up(&v, doubled_area(&v), pixels, false);
            let last = (pixels.x1 - pixels.x0) as usize / 2;
            let mut row = edges.top_left;
            for _ in (pixels.y0..pixels.y1).step_by(2) {
                let covered: Vec<usize> = (0..=last)
                    .filter(|&j| {
                        let top = [0, 1, 2].map(|k| row[k] + edges.step_x[k] * 2 * j as i64);
                        let bottom = top.step(edges.step_y);
                        [
                            top,
                            top.step(edges.step_x),
                            bottom,
                            bottom.step(edges.step_x),
                        ]
                        .iter()
                        .any(|e| e.covers())
                    })
                    .collect();
                match row_pixels(row, edges.step_x, edges.step_y, last) {
                    Some((lo, hi)) => {
                        assert!(lo <= hi && hi <= last, "{v:?}: {lo}..={hi} of {last}");
                        assert!(covered.iter().all(|j| (lo..=hi).contains(j)), "{v:?}");
                        rows += 1;
                    }
                    None => assert!(covered.is_empty(), "{v:?}: {covered:?} left out"),
                }
                row = row.step(edges.step_y).step(edges.step_y);
            }
        }
        assert!(rows > 1000, "only {rows} rows kept pixels");
    }

    #[test]
    fn lane_walk_matches_the_wide_walk() {
        let size = 160;
        let mut covered = 0;
        for v in lane_sized_triangles(0x2545_f491_4f6c_dd1d, 3000, size as i32, 64) {
            let wide = fragments(&v, size, |e| e);
            assert_eq!(fragments(&v, size, lanes), wide, "triangle {v:?}");
            covered += wide.len();
        }
        assert!(covered > 10_000, "only {covered} fragments compared");
        // A triangle one sample past the limit takes the i64 walk.
        let wide = [vertex(0.0, 0.0), vertex(64.0, 0.0), vertex(0.0, 64.0)];
        assert!(!fits_i32_lanes(&wide));
    }

    /// What a multisampled walk of `v` leaves in a `size` × `size` pixel target (depth test
    /// always passing): the depth and surface planes and every coloured sample's fragment, as bits.
    fn pixel_walk(
        v: &[ScreenVertex; 3],
        size: u32,
        lanes_walk: bool,
    ) -> (Vec<u32>, Vec<u16>, Vec<[u32; 6]>) {
        pixel_walk_marked(v, size, lanes_walk, &EdgeMarks::all(size, size))
    }

    /// [`pixel_walk`] of the pixels `marks` names, their samples laid out as every pixel's
    /// would be (those of the others left at the infinite depth and no surface).
    fn pixel_walk_marked(
        v: &[ScreenVertex; 3],
        size: u32,
        lanes_walk: bool,
        marks: &EdgeMarks,
    ) -> (Vec<u32>, Vec<u16>, Vec<[u32; 6]>) {
        let samples = (size * size * 4) as usize;
        let mut color = vec![0u8; samples * 4];
        let mut depth = vec![f32::INFINITY; samples];
        let mut surfaces = vec![NO_PART; samples];
        let mut target = Target {
            width: 2 * size,
            height: 2 * size,
            color: &mut color,
            depth: &mut depth,
            surfaces: &mut surfaces,
            surface: 7,
            rows: &mut [],
            fresh: FreshRows::none(),
            marks: Some(marks.view()),
        };
        let mut out = Vec::new();
        if let Some(b) = sample_bounds(v, 2 * size, 2 * size) {
            let pixels = Rect {
                x0: b.x0 & !1,
                y0: b.y0 & !1,
                x1: b.x1 | 1,
                y1: b.y1 | 1,
            };
            let (edges, plane) = set_up(v, doubled_area(v), pixels, true);
            let mut record = |f: &Fragment| {
                let bits = [f.w1, f.w2, f.inv_w, f.edge_distance].map(f32::to_bits);
                out.push([f.x, f.y, bits[0], bits[1], bits[2], bits[3]]);
                [0; 4]
            };
            if lanes_walk {
                walk_marked::<PixelLanes, _>(&mut target, pixels, edges, &plane, true, &mut record);
            } else {
                walk_marked::<PixelWide, _>(&mut target, pixels, edges, &plane, true, &mut record);
            }
        }
        let view = marks.view();
        let rank = |i: usize| view.rank(i / 4 % size as usize, i / 4 / size as usize);
        let sample = |i: usize| rank(i).map(|r| r * 4 + i % 4);
        let depth = (0..samples).map(|i| sample(i).map_or(f32::INFINITY, |j| depth[j]));
        let surfaces = (0..samples).map(|i| sample(i).map_or(NO_PART, |j| surfaces[j]));
        (depth.map(f32::to_bits).collect(), surfaces.collect(), out)
    }

    /// The pixel walk in lanes, which every triangle small enough takes, leaves exactly what the
    /// pixel walk for large triangles would: the same depths and surfaces at every sample, and each
    /// pixel shaded once at the same fragment for the same samples.
    #[test]
    fn pixel_lane_walk_matches_the_wide_pixel_walk() {
        let size = 48;
        let mut shaded = 0;
        for v in lane_sized_triangles(0x9e37_79b9_7f4a_7c15, 1500, 2 * size as i32, 96) {
            let wide = pixel_walk(&v, size, false);
            assert_eq!(pixel_walk(&v, size, true), wide, "triangle {v:?}");
            shaded += wide.2.len();
        }
        assert!(shaded > 10_000, "only {shaded} samples coloured");
    }

    /// Both pixel walks with only some pixels marked leave in the marked pixels exactly what
    /// they leave with every pixel marked, and nothing elsewhere.
    #[test]
    fn pixel_walks_of_marked_pixels_draw_those_alone_and_as_when_all_are_marked() {
        let size = 48;
        let mut marks = EdgeMarks::default();
        marks.reset(size, size);
        for y in 0..size as usize {
            for x in 0..size as usize {
                if (x * 7 + y * 13) % 5 < 2 {
                    marks.set(x, y);
                }
            }
        }
        marks.rank();
        let view = marks.view();
        let marked = |i: usize| view.has(i / 4 % size as usize, i / 4 / size as usize);
        let mut shaded = 0;
        for v in lane_sized_triangles(0x2545_f491_4f6c_dd1d, 600, 2 * size as i32, 96) {
            for lanes in [true, false] {
                let all = pixel_walk(&v, size, lanes);
                let some = pixel_walk_marked(&v, size, lanes, &marks);
                for (i, (a, b)) in all.0.iter().zip(&some.0).enumerate() {
                    let want = if marked(i) {
                        *a
                    } else {
                        f32::INFINITY.to_bits()
                    };
                    assert_eq!(*b, want, "depth of sample {i} of {v:?}, lanes {lanes}");
                }
                for (i, (a, b)) in all.1.iter().zip(&some.1).enumerate() {
                    let want = if marked(i) { *a } else { NO_PART };
                    assert_eq!(*b, want, "surface of sample {i} of {v:?}, lanes {lanes}");
                }
                let at_marks: Vec<_> = all
                    .2
                    .iter()
                    .filter(|f| view.has(f[0] as usize / 2, f[1] as usize / 2))
                    .copied()
                    .collect();
                assert_eq!(some.2, at_marks, "pixels shaded for {v:?}, lanes {lanes}");
                shaded += some.2.len();
            }
        }
        assert!(shaded > 2_000, "only {shaded} samples coloured");
    }

    /// The pixel walk of a triangle too large for the lanes (the i64 edges, each marked pixel's
    /// edge values computed from its row's) leaves what testing each sample alone does: every
    /// sample the sample walk covers holds the depth and surface it gives, and each pixel is
    /// shaded once, at the fragment of its first covered sample, for each of its covered samples.
    #[test]
    fn large_triangles_pixel_walk_matches_the_sample_walk() {
        let size = 160u32;
        let samples = 2 * size;
        let mut state = 0x853c_49e6_748f_ea9bu64;
        let mut next = |n: i32| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as i32
        };
        let mut compared = 0;
        let mut large = 0;
        while large < 60 {
            let room = samples as i32 * 256;
            let mut v = [0; 3].map(|_| ScreenVertex {
                x: FDot8(next(room)),
                y: FDot8(next(room)),
                z: next(1000) as f32 / 1000.0,
                inv_w: 1.0 + next(1000) as f32 / 100.0,
            });
            if doubled_area(&v) < 0 {
                v.swap(1, 2);
            }
            if doubled_area(&v) == 0 || fits_i32_lanes(&v) {
                continue;
            }
            large += 1;
            let (depth, surfaces, shaded) = pixel_walk(&v, size, false);
            let plane_index = |x: u32, y: u32| {
                ((y / 2) * samples * 2 + (x / 2) * 4 + (x % 2) + 2 * (y % 2)) as usize
            };
            let (_, plane) = set_up(
                &v,
                doubled_area(&v),
                Rect {
                    x0: 0,
                    y0: 0,
                    x1: 0,
                    y1: 0,
                },
                true,
            );
            let mut first_in_pixel = std::collections::BTreeMap::new();
            let mut covered = vec![false; depth.len()];
            for f in fragments(&v, samples, |e| e) {
                let (x, y) = (f[0], f[1]);
                let (w1, w2) = (f32::from_bits(f[2]), f32::from_bits(f[3]));
                let z = plane.z0 + w1 * plane.dz1 + w2 * plane.dz2;
                let i = plane_index(x, y);
                covered[i] = true;
                assert_eq!(depth[i], z.to_bits(), "depth at sample ({x}, {y}) of {v:?}");
                assert_eq!(surfaces[i], 7, "surface at sample ({x}, {y}) of {v:?}");
                let k = (x % 2) + 2 * (y % 2);
                let pixel = (y / 2, x / 2);
                let first = first_in_pixel.entry(pixel).or_insert((k, f, 0));
                if k < first.0 {
                    (first.0, first.1) = (k, f);
                }
                first.2 += 1;
                compared += 1;
            }
            for (i, &d) in depth.iter().enumerate() {
                if !covered[i] {
                    assert_eq!(
                        d,
                        f32::INFINITY.to_bits(),
                        "sample {i} of {v:?} is not covered"
                    );
                }
            }
            // The closure's `Shade::pixel` colours each of the pixel's covered samples from the
            // one fragment.
            let want: Vec<[u32; 6]> = first_in_pixel
                .into_values()
                .flat_map(|(_, f, n)| std::iter::repeat_n(f, n))
                .collect();
            assert_eq!(shaded, want, "pixels shaded for {v:?}");
        }
        assert!(compared > 100_000, "only {compared} samples compared");
    }

    /// How many times each sample of a `width` × `height` target the triangles cover.
    pub(super) fn coverage(width: u32, height: u32, triangles: &[[ScreenVertex; 3]]) -> Vec<u8> {
        let mut color = vec![0u8; (width * height * 4) as usize];
        let mut depth = vec![1.0f32; (width * height) as usize];
        let mut count = vec![0u8; (width * height) as usize];
        let mut surfaces = vec![NO_PART; depth.len()];
        let mut target = Target {
            width,
            height,
            color: &mut color,
            depth: &mut depth,
            surfaces: &mut surfaces,
            surface: 0,
            rows: &mut [],
            fresh: FreshRows::none(),
            marks: None,
        };
        for t in triangles {
            fill_triangle(&mut target, t, false, |f: &Fragment| {
                count[(f.y * width + f.x) as usize] += 1;
                [0; 4]
            });
        }
        count
    }

    #[test]
    fn axis_aligned_square_covers_exactly_its_pixels() {
        // A 4×3 rectangle from (1,1) to (5,4) as two triangles: exactly 12 sample centres inside.
        let (a, b, c, d) = (
            vertex(1.0, 1.0),
            vertex(5.0, 1.0),
            vertex(5.0, 4.0),
            vertex(1.0, 4.0),
        );
        let cov = coverage(8, 8, &[[a, c, b], [a, d, c]]);
        let covered: Vec<_> = (0..64)
            .filter(|&i| cov[i] > 0)
            .map(|i| (i % 8, i / 8))
            .collect();
        let expected: Vec<_> = (1..4).flat_map(|y| (1..5).map(move |x| (x, y))).collect();
        assert_eq!(covered, expected);
    }

    #[test]
    fn back_facing_triangles_are_skipped() {
        let (a, b, c) = (vertex(1.0, 1.0), vertex(5.0, 1.0), vertex(5.0, 4.0));
        let mut color = vec![0u8; 64 * 4];
        let mut depth = vec![1.0f32; 64];
        let mut surfaces = vec![NO_PART; depth.len()];
        let mut target = Target {
            width: 8,
            height: 8,
            color: &mut color,
            depth: &mut depth,
            surfaces: &mut surfaces,
            surface: 0,
            rows: &mut [],
            fresh: FreshRows::none(),
            marks: None,
        };
        assert_eq!(
            fill_triangle(&mut target, &[a, b, c], false, |_: &Fragment| [1; 4]),
            0
        );
        assert_eq!(
            fill_triangle(&mut target, &[a, c, b], false, |_: &Fragment| [1; 4]),
            6
        );
    }

    /// Perspective-correct weights must land on the point of the triangle that the sample's
    /// ray hits; screen-space weights would not (the second assertion shows the test can tell).
    #[test]
    fn perspective_weights_find_the_point_the_ray_hits() {
        // Camera space, looking down −z; screen x = c + f·X/−Z, y = c − f·Y/−Z.
        let (f, c) = (40.0f32, 32.0f32);
        let points = [
            Vec3::new(-1.0, -1.0, -2.0),
            Vec3::new(1.5, -0.5, -6.0),
            Vec3::new(-0.5, 1.2, -3.0),
        ];
        let project = |p: Vec3| ScreenVertex {
            x: FDot8::from_f32(c + f * p.x / -p.z),
            y: FDot8::from_f32(c - f * p.y / -p.z),
            z: 0.5,
            inv_w: 1.0 / -p.z,
        };
        let mut sv = points.map(project);
        let mut ps = points;
        if doubled_area(&sv) < 0 {
            sv.swap(1, 2);
            ps.swap(1, 2);
        }
        let normal = (ps[1] - ps[0]).cross(ps[2] - ps[0]);
        let (mut worst, mut worst_linear, mut samples) = (0.0f32, 0.0f32, 0);
        let mut color = vec![0u8; 64 * 64 * 4];
        let mut depth = vec![1.0f32; 64 * 64];
        let mut surfaces = vec![NO_PART; depth.len()];
        let mut target = Target {
            width: 64,
            height: 64,
            color: &mut color,
            depth: &mut depth,
            surfaces: &mut surfaces,
            surface: 0,
            rows: &mut [],
            fresh: FreshRows::none(),
            marks: None,
        };
        fill_triangle(&mut target, &sv, false, |frag: &Fragment| {
            let (b1, b2) = frag.perspective(&sv);
            let interpolated = ps[0] + (ps[1] - ps[0]) * b1 + (ps[2] - ps[0]) * b2;
            let linear = ps[0] + (ps[1] - ps[0]) * frag.w1 + (ps[2] - ps[0]) * frag.w2;
            let ray = Vec3::new(
                (frag.x as f32 + 0.5 - c) / f,
                -(frag.y as f32 + 0.5 - c) / f,
                -1.0,
            );
            let hit = ray * (normal.dot(ps[0]) / normal.dot(ray));
            worst = worst.max((interpolated - hit).length());
            worst_linear = worst_linear.max((linear - hit).length());
            samples += 1;
            [0; 4]
        });
        assert!(samples > 100, "only {samples} samples covered");
        assert!(
            worst < 2e-3,
            "perspective-correct point is {worst} from the ray hit"
        );
        assert!(
            worst_linear > 0.1,
            "screen-space weights were within {worst_linear}: the scene does not test perspective"
        );
    }
}
