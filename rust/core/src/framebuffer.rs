//! Colour and depth buffers, the samples of multisampled pixels ([`MarkedSamples`]), sRGB
//! encoding, and the multisample resolve.
//!
//! Colour is RGBA8 in sRGB, row-major, top row first: the layout a canvas `ImageData` and a PNG
//! both take, so the wasm layer can hand the bytes over without conversion. Depth is the
//! projection's z/w in [0, 1], nearer is smaller. A third plane says which surface covers each
//! sample (the renderer numbers a frame's drawables), so that a click picks exactly what the
//! image shows and antialiasing finds where one surface meets another.
//!
//! A clear only touches the rectangle drawn since the previous clear when the background is
//! unchanged, because a full clear at 900×900 costs as much as drawing a simple frame.
//!
//! A new or grown buffer is zeroed memory that the system maps only as it is first touched (the
//! system allocator's fresh pages natively; in the browser, the wasm crate's allocator hands
//! over the pages `memory.grow` adds without clearing them), and touching a retina frame's
//! 28 MB cost more than drawing it.
//! So each [`SPAN_ROWS`] rows of a new buffer stay *fresh*, their depth and surfaces not yet
//! cleared through the first frame drawn in it, which clears only the rows its drawables'
//! bounds reach ([`FreshRows::reach`]); the next frame clears the rest. So a new buffer's first
//! frame touches only the colour it puts on screen and the rows it draws in. A caller with time
//! between frames clears the rest ahead ([`Framebuffer::settle`]), so that the second frame
//! does not pay for it either.
//!
//! Shading works in linear light; [`SrgbTables`] converts with lookup tables instead of `powf`
//! per pixel. The tables are built once in f64, and a test checks that no entry lies near a
//! rounding tie, so a platform whose `powf` differs in the last bit still builds the same
//! tables and native and browser frames agree.

use glam::Vec3;

use crate::marks::Marked;
use crate::simd::F32x4;

/// The surface plane's value where no surface covers a sample; also a drawable's part where it
/// names none.
pub const NO_PART: u16 = u16::MAX;

/// Entries of the linear → sRGB table; steps of 1/4095 change the sRGB code by under one even
/// at the steep dark end of the curve.
pub const ENCODE_ENTRIES: usize = 4096;

/// An inclusive rectangle of samples; empty when `x0 > x1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Leftmost column.
    pub x0: i32,
    /// Top row.
    pub y0: i32,
    /// Rightmost column, included.
    pub x1: i32,
    /// Bottom row, included.
    pub y1: i32,
}

impl Rect {
    /// The empty rectangle that [`Rect::include`] grows from.
    pub const EMPTY: Rect = Rect {
        x0: i32::MAX,
        y0: i32::MAX,
        x1: i32::MIN,
        y1: i32::MIN,
    };

    /// Whether the rectangle holds no sample.
    pub fn is_empty(&self) -> bool {
        self.x0 > self.x1 || self.y0 > self.y1
    }

    /// Grows `self` to the smallest rectangle holding both it and `other`.
    #[inline]
    pub fn include(&mut self, other: Rect) {
        self.x0 = self.x0.min(other.x0);
        self.y0 = self.y0.min(other.y0);
        self.x1 = self.x1.max(other.x1);
        self.y1 = self.y1.max(other.y1);
    }
}

/// Rows of a frame that share one [`Span`] of columns drawn: one span a row would cost the
/// triangle loop an update for every row of every triangle, 3% of a frame of small triangles.
pub const SPAN_ROWS: usize = 8;

/// How many spans of [`SPAN_ROWS`] rows a frame `height` rows tall has.
pub fn span_count(height: u32) -> usize {
    (height as usize).div_ceil(SPAN_ROWS)
}

/// The columns of [`SPAN_ROWS`] rows drawn since the last clear, inclusive; empty when `x0 > x1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    pub x0: i32,
    pub x1: i32,
}

impl Span {
    /// The empty span that [`Span::include`] grows from.
    pub const EMPTY: Span = Span {
        x0: i32::MAX,
        x1: i32::MIN,
    };

    pub fn is_empty(&self) -> bool {
        self.x0 > self.x1
    }

    /// Grows `self` to hold columns `x0` to `x1` too.
    #[inline]
    pub fn include(&mut self, x0: i32, x1: i32) {
        self.x0 = self.x0.min(x0);
        self.x1 = self.x1.max(x1);
    }

    /// The columns of `self` clamped to `0..width`, as a range; empty where none are.
    fn columns(&self, width: usize) -> std::ops::Range<usize> {
        let x0 = self.x0.clamp(0, width as i32) as usize;
        let x1 = (self.x1.saturating_add(1)).clamp(0, width as i32) as usize;
        x0..x1.max(x0)
    }
}

/// A colour buffer (RGBA8 sRGB), a depth buffer and a surface buffer of `width` × `height`
/// samples.
#[derive(Clone, Debug)]
pub struct Framebuffer {
    width: u32,
    /// Rows of the planes, the margins' included.
    height: u32,
    /// Rows drawn above and below those shown ([`Framebuffer::set_margins`]).
    margins: (u32, u32),
    color: Vec<u8>,
    depth: Vec<f32>,
    surfaces: Vec<u16>,
    /// When set, every sample outside `written` holds this background and the far depth, so
    /// the next clear to the same background only has to clear `written`: at 900×900 a full
    /// clear measured 0.35 ms, most of a simple frame.
    cleared_to: Option<[u8; 4]>,
    written: Rect,
    /// Within `written`, the columns of each [`SPAN_ROWS`] rows drawn since the last clear: a
    /// model's silhouette covers a fraction of its bounding box, and the clear and the resolve
    /// touch only these.
    rows: Vec<Span>,
    /// One row of the background, the source of the clear's row copies.
    background_row: Vec<u8>,
    /// The pixels whose colour may have changed since [`Framebuffer::take_changed`] last
    /// said: the page puts only these on its canvas, which keeps the rest.
    changed: Rect,
    /// For each [`SPAN_ROWS`] rows, whether they are fresh: not cleared since the buffer was
    /// made or resized (see the module's comment).
    fresh: Vec<bool>,
    /// Whether a frame has drawn in this buffer since its rows became fresh.
    drawn_fresh: bool,
}

impl Framebuffer {
    /// A `width` × `height` buffer of transparent black, every row fresh (its depth and surfaces
    /// stand for the far depth and no surface until a frame reaches it).
    pub fn new(width: u32, height: u32) -> Framebuffer {
        let n = width as usize * height as usize;
        Framebuffer {
            width,
            height,
            margins: (0, 0),
            // Zeroed, so that the system maps the pages only as they are used.
            color: vec![0; n * 4],
            depth: vec![0.0; n],
            surfaces: vec![0; n],
            cleared_to: None,
            written: Rect::EMPTY,
            rows: vec![Span::EMPTY; span_count(height)],
            background_row: vec![0; width as usize * 4],
            changed: whole_rect(width, height),
            fresh: vec![true; span_count(height)],
            drawn_fresh: false,
        }
    }

    /// Changes the size, reallocating only when the buffers are too small for it: a band whose
    /// rows move from frame to frame, as the page's workers balance their work, settles into
    /// buffers it keeps. What a resized buffer holds is unspecified until the next clear, which
    /// then clears all of it.
    pub fn resize(&mut self, width: u32, height: u32) {
        let (top, bottom) = self.margins;
        self.resize_planes(width, height + top + bottom);
    }

    /// Draws `top` rows above those shown and `bottom` below, which no accessor shows (their
    /// pixels belong to another band of the image; see [`crate::Renderer::render_rows`]). What
    /// the buffer holds is unspecified until the next clear when they change, as after a
    /// resize.
    pub(crate) fn set_margins(&mut self, top: u32, bottom: u32) {
        if (top, bottom) == self.margins {
            return;
        }
        let shown = self.height();
        self.margins = (top, bottom);
        // Other rows of the planes stand for the shown ones: none holds what it did.
        self.height = u32::MAX;
        self.resize_planes(self.width, shown + top + bottom);
    }

    /// Rows drawn above and below those shown.
    pub(crate) fn margins(&self) -> (u32, u32) {
        self.margins
    }

    /// Rows of the planes, the margins' included.
    pub(crate) fn planes_height(&self) -> u32 {
        self.height
    }

    /// The colour plane, the margins' rows included.
    pub(crate) fn planes_color(&self) -> &[u8] {
        &self.color
    }

    /// The surface plane, the margins' rows included, as it is in the rows a frame has reached.
    pub(crate) fn planes_surfaces(&self) -> &[u16] {
        &self.surfaces
    }

    /// The columns of row `y` of the planes that may hold something drawn since the last
    /// clear (beyond them is the background); `None` where the row is fresh (see the module's
    /// comment): it stands for the background, whatever it holds.
    pub(crate) fn drawn_columns(&self, y: usize) -> Option<std::ops::Range<usize>> {
        match self.fresh.get(y / SPAN_ROWS) {
            Some(false) => Some(self.rows[y / SPAN_ROWS].columns(self.width as usize)),
            _ => None,
        }
    }

    /// The first and past-the-last index of the shown rows' samples in the planes.
    fn shown_samples(&self) -> (usize, usize) {
        let (top, bottom) = self.margins;
        let w = self.width as usize;
        (top as usize * w, (self.height - bottom) as usize * w)
    }

    fn resize_planes(&mut self, width: u32, height: u32) {
        if (width, height) == (self.width, self.height) {
            return;
        }
        let n = width as usize * height as usize;
        if n > self.depth.capacity() {
            // Zeroed anew (the old planes freed first) rather than grown, which would touch
            // every new sample.
            (self.color, self.depth, self.surfaces) = (Vec::new(), Vec::new(), Vec::new());
            (self.color, self.depth, self.surfaces) = (vec![0; n * 4], vec![0.0; n], vec![0; n]);
        }
        self.color.resize(n * 4, 0);
        self.depth.resize(n, 0.0);
        self.surfaces.resize(n, 0);
        self.background_row.resize(width as usize * 4, 0);
        self.rows.resize(span_count(height), Span::EMPTY);
        self.fresh.clear();
        self.fresh.resize(span_count(height), true);
        self.drawn_fresh = false;
        (self.width, self.height) = (width, height);
        self.cleared_to = None;
        self.written = Rect::EMPTY;
        self.changed = whole_rect(width, height);
    }

    /// Counts every pixel as changed for the next [`Framebuffer::take_changed`]: the buffer
    /// stands for other pixels of the image from now on (a band that moved).
    pub fn mark_all_changed(&mut self) {
        self.changed = whole_rect(self.width, self.height);
    }

    /// The pixels whose colour may have changed since the last call (or since the buffer was
    /// made or resized), clamped to the buffer; from now on, none. A frame changes what it
    /// draws and what the frame before it drew, which its clear undoes.
    pub fn take_changed(&mut self) -> Rect {
        let changed = std::mem::replace(&mut self.changed, Rect::EMPTY);
        if changed.is_empty() {
            return Rect::EMPTY;
        }
        let (w, top, h) = (
            self.width as i32,
            self.margins.0 as i32,
            self.height() as i32,
        );
        let clamped = Rect {
            x0: changed.x0.max(0),
            y0: (changed.y0 - top).max(0),
            x1: changed.x1.min(w - 1),
            y1: (changed.y1 - top).min(h - 1),
        };
        match clamped.is_empty() {
            true => Rect::EMPTY,
            false => clamped,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in rows shown, the margins' left out.
    pub fn height(&self) -> u32 {
        self.height - self.margins.0 - self.margins.1
    }

    /// RGBA8 sRGB, row-major, top row first.
    pub fn color(&self) -> &[u8] {
        let (from, to) = self.shown_samples();
        &self.color[from * 4..to * 4]
    }

    /// z/w per sample in [0, 1], nearer is smaller, row-major, top row first, in the rows a
    /// frame has reached since the buffer was made or resized ([`Framebuffer::reached`]); the
    /// others stand for the far depth, whatever they hold.
    pub fn depth(&self) -> &[f32] {
        let (from, to) = self.shown_samples();
        &self.depth[from..to]
    }

    /// Which surface covers each sample ([`NO_PART`] where none does), row-major, top row first,
    /// in the rows a frame has reached ([`Framebuffer::reached`]); the others stand for
    /// [`NO_PART`], whatever they hold. After a multisample resolve, each pixel's surface is the
    /// one nearest the eye among its samples.
    pub fn surfaces(&self) -> &[u16] {
        let (from, to) = self.shown_samples();
        &self.surfaces[from..to]
    }

    /// Whether a frame has reached row `y` since the buffer was made or resized: only there do
    /// its depth and surfaces hold what [`Framebuffer::depth`] and [`Framebuffer::surfaces`] say.
    pub fn reached(&self, y: u32) -> bool {
        let y = y + self.margins.0;
        !self
            .fresh
            .get(y as usize / SPAN_ROWS)
            .copied()
            .unwrap_or(true)
    }

    /// The surface covering sample (x, y); `None` where none does or outside the buffer.
    pub fn surface_at(&self, x: u32, y: u32) -> Option<u16> {
        if x >= self.width || y >= self.height() || !self.reached(y) {
            return None;
        }
        let surface = self.surfaces()[y as usize * self.width as usize + x as usize];
        (surface != NO_PART).then_some(surface)
    }

    /// The colour, depth and surface planes for a frame to draw in, and their fresh rows, which it
    /// clears as it reaches them. Rows stay fresh for one frame: the frame after it clears those
    /// its first did not reach, so that no later frame has to find out where its drawables reach
    /// (a pass over their vertices, 4% of the arm's frame).
    pub(crate) fn buffers_mut(&mut self) -> (&mut [u8], &mut [f32], &mut [u16], FreshRows<'_>) {
        let mut fresh = FreshRows::of(&mut self.fresh, &self.background_row, self.width);
        if std::mem::replace(&mut self.drawn_fresh, true) {
            fresh.reach_all((&mut self.color, &mut self.depth, &mut self.surfaces));
        }
        (&mut self.color, &mut self.depth, &mut self.surfaces, fresh)
    }

    /// Clears up to `budget` groups of `SPAN_ROWS` rows (taking those it clears from it)
    /// among the fresh rows that the next frame would otherwise clear whole (those the first
    /// frame since they became fresh did not reach; see `Framebuffer::buffers_mut`), and says
    /// whether any are left. The first writes to a new buffer's pages are where the system
    /// maps them, which would make the second frame at a new size slower than the frames
    /// after it; a caller with time to spare between frames spends it here instead. The frames are
    /// the same. Before that first frame it does nothing: a frame may never come, or come at
    /// another size.
    pub fn settle(&mut self, budget: &mut usize) -> bool {
        if !self.drawn_fresh {
            return false;
        }
        let mut fresh = FreshRows::of(&mut self.fresh, &self.background_row, self.width);
        let planes = (
            &mut self.color[..],
            &mut self.depth[..],
            &mut self.surfaces[..],
        );
        fresh.reach_some(budget, planes);
        fresh.any()
    }

    /// Records that samples inside `rect` were drawn since the last clear.
    #[cfg(test)]
    pub(crate) fn mark_written(&mut self, rect: Rect) {
        if rect.is_empty() {
            return;
        }
        self.written.include(rect);
        self.changed.include(rect);
        let spans = rect.y0.max(0) as usize / SPAN_ROWS..=rect.y1.max(0) as usize / SPAN_ROWS;
        for span in self
            .rows
            .iter_mut()
            .take(*spans.end() + 1)
            .skip(*spans.start())
        {
            span.include(rect.x0, rect.x1);
        }
    }

    /// Records that in each [`SPAN_ROWS`] rows the columns of `drawn` (one span each, in
    /// pixels) were drawn since the last clear, a pixel being `per_pixel` columns of this buffer
    /// (4 for the samples of a multisampled frame, side by side).
    pub(crate) fn mark_rows(&mut self, drawn: &[Span], per_pixel: i32) {
        let last_row = self.height as i32 - 1;
        for (k, (span, d)) in self.rows.iter_mut().zip(drawn).enumerate() {
            if d.is_empty() {
                continue;
            }
            let (x0, x1) = (d.x0 * per_pixel, d.x1 * per_pixel + per_pixel - 1);
            span.include(x0, x1);
            let y0 = (k * SPAN_ROWS) as i32;
            self.written.include(Rect {
                x0,
                y0,
                x1,
                y1: (y0 + SPAN_ROWS as i32 - 1).min(last_row),
            });
        }
        self.changed.include(self.written);
    }

    /// One pixel's RGBA.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        let color = self.color();
        [color[i], color[i + 1], color[i + 2], color[i + 3]]
    }

    /// Fills colour with `background` and depth with the far plane: only the samples drawn
    /// since the previous clear when that was to the same background, else all of them.
    pub fn clear(&mut self, background: [u8; 4]) {
        let whole = self.start_clear(background);
        let height = self.height as i32;
        let (y0, y1) = match whole {
            true => (0, self.height as usize),
            false => (
                self.written.y0.clamp(0, height) as usize,
                (self.written.y1.saturating_add(1)).clamp(0, height) as usize,
            ),
        };
        self.written = Rect::EMPTY;
        if y0 >= y1 {
            return;
        }
        for y in y0..y1 {
            let stale = self.stale_columns(y, whole);
            self.clear_row(y, stale);
        }
        for span in &mut self.rows[y0 / SPAN_ROWS..y1.div_ceil(SPAN_ROWS)] {
            *span = Span::EMPTY;
        }
    }

    /// Makes `background` what this frame is cleared to; whether all of it must be cleared (it
    /// was cleared to another, or never).
    fn start_clear(&mut self, background: [u8; 4]) -> bool {
        let whole = self.cleared_to != Some(background);
        // What the clear undoes changes too.
        self.changed.include(match whole {
            true => whole_rect(self.width, self.height),
            false => self.written,
        });
        if whole {
            for px in self.background_row.chunks_exact_mut(4) {
                px.copy_from_slice(&background);
            }
        }
        self.cleared_to = Some(background);
        whole
    }

    /// The columns of row `y` that may hold something drawn since the last clear: all of them
    /// when `whole`.
    fn stale_columns(&self, y: usize, whole: bool) -> std::ops::Range<usize> {
        match whole {
            true => 0..self.width as usize,
            false => self.rows[y / SPAN_ROWS].columns(self.width as usize),
        }
    }

    /// Clears columns `xs` of row `y` to the background row and the far depth, leaving what a
    /// fresh row need not have yet: its depth and surfaces.
    #[inline]
    fn clear_row(&mut self, y: usize, xs: std::ops::Range<usize>) {
        let row = y * self.width as usize;
        let (from, to) = (row + xs.start, row + xs.end);
        let fresh = self.fresh[y / SPAN_ROWS];
        if !fresh {
            self.depth[from..to].fill(1.0);
            self.surfaces[from..to].fill(NO_PART);
        }
        self.color[from * 4..to * 4]
            .copy_from_slice(&self.background_row[xs.start * 4..xs.end * 4]);
    }

    /// Averages the `marks`ed pixels of a multisampled frame, in linear light, over this buffer,
    /// which holds the same frame drawn a sample a pixel (its preview; see
    /// [`crate::marks::EdgeMarks`]). `samples` holds the marked pixels' samples, `drawn` the
    /// columns of pixels drawn in them in each [`SPAN_ROWS`] rows. The surface of a resolved pixel
    /// is the nearest of its samples' surfaces. Where the four samples agree, the pixel is theirs
    /// and nothing is decoded. Other pixels,
    /// and marked ones outside `drawn` (no triangle reached their samples), keep the preview's
    /// colour and surface. Depth is left as it was.
    pub(crate) fn resolve_marked(
        &mut self,
        samples: &MarkedSamples,
        tables: &SrgbTables,
        drawn: &[Span],
        marks: Marked,
    ) {
        self.mark_rows(drawn, 1);
        let w = self.width as usize;
        // The preview's frame is this one: its fresh rows stay fresh (see `buffers_mut`).
        let mut fresh = FreshRows::of(&mut self.fresh, &self.background_row, self.width);
        let (color, depth, surfaces) = (&mut self.color, &mut self.depth, &mut self.surfaces);
        for (k, d) in drawn.iter().enumerate() {
            if !d.is_empty() {
                // Nothing of the preview there: background, as the clear leaves it.
                fresh.reach(k, (&mut *color, &mut *depth, &mut *surfaces));
            }
        }
        for y in 0..self.height as usize {
            let columns = drawn.get(y / SPAN_ROWS).map_or(0..0, |d| d.columns(w));
            if columns.is_empty() {
                continue;
            }
            for (x, rank) in marks.columns(y, columns.start, columns.end - 1) {
                let p = y * w + x;
                let (c, surface) = samples.resolved(rank, tables);
                color[p * 4..p * 4 + 4].copy_from_slice(&c);
                surfaces[p] = surface;
            }
        }
    }
}

/// The samples of a multisampled frame's marked pixels ([`crate::marks::EdgeMarks`]): each
/// pixel's four side by side (top left, top right, bottom left, bottom right), the pixels in
/// the order of their ranks ([`Marked::rank`]). A fifth of a frame's covered pixels or so, in a few
/// megabytes that stay in cache, where planes of every pixel's samples would be four times the
/// frame.
#[derive(Clone, Debug, Default)]
pub struct MarkedSamples {
    pub(crate) color: Vec<u8>,
    pub(crate) depth: Vec<f32>,
    pub(crate) surfaces: Vec<u16>,
}

impl MarkedSamples {
    /// Holds the samples of `count` pixels, cleared to `background`, the far depth and no
    /// surface. Room is made for `room` pixels when there is less, as for a frame with every
    /// pixel marked, so that no frame of that size allocates again; only what is cleared is
    /// ever touched.
    pub(crate) fn clear(&mut self, count: usize, room: usize, background: [u8; 4]) {
        let (n, room) = (count * 4, room.max(count) * 4);
        self.color.clear();
        self.depth.clear();
        self.surfaces.clear();
        self.color.reserve_exact(room * 4);
        self.depth.reserve_exact(room);
        self.surfaces.reserve_exact(room);
        self.color.resize(n * 4, 0);
        for sample in self.color.chunks_exact_mut(4) {
            sample.copy_from_slice(&background);
        }
        self.depth.resize(n, 1.0);
        self.surfaces.resize(n, NO_PART);
    }

    /// Bytes held (capacity, not length).
    pub fn bytes(&self) -> usize {
        self.color.capacity() + self.depth.capacity() * 4 + self.surfaces.capacity() * 2
    }

    /// The colour and surface of the marked pixel of rank `p` (see
    /// [`Framebuffer::resolve_marked`]).
    #[inline]
    pub(crate) fn resolved(&self, p: usize, tables: &SrgbTables) -> ([u8; 4], u16) {
        let (c, d, surfaces) = (
            &self.color[p * 16..p * 16 + 16],
            &self.depth[p * 4..p * 4 + 4],
            &self.surfaces[p * 4..p * 4 + 4],
        );
        let surface = if surfaces[0] == surfaces[1]
            && surfaces[0] == surfaces[2]
            && surfaces[0] == surfaces[3]
        {
            surfaces[0]
        } else {
            let (mut nearest, mut found) = (f32::INFINITY, NO_PART);
            for k in 0..4 {
                if surfaces[k] != NO_PART && d[k] < nearest {
                    (nearest, found) = (d[k], surfaces[k]);
                }
            }
            found
        };
        if c[0..4] == c[4..8] && c[0..4] == c[8..12] && c[0..4] == c[12..16] {
            return ([c[0], c[1], c[2], c[3]], surface);
        }
        let mut sum = [0.0f32; 3];
        let mut alpha = 0u32;
        for s in c.chunks_exact(4) {
            for k in 0..3 {
                sum[k] += tables.decode[s[k] as usize];
            }
            alpha += s[3] as u32;
        }
        let [r, g, b] = tables.encode(Vec3::from_array(sum) * 0.25);
        ([r, g, b, ((alpha + 2) / 4) as u8], surface)
    }
}

/// The fresh rows of planes a frame draws into (see the module's comment), which it clears
/// where each drawable's bounds reach before it is drawn (and the resolve where it writes).
pub struct FreshRows<'a> {
    fresh: &'a mut [bool],
    /// How many of `fresh` are.
    left: usize,
    /// One row of what the planes are cleared to.
    background_row: &'a [u8],
    /// Samples a row of the planes.
    row_len: usize,
}

impl<'a> FreshRows<'a> {
    /// The rows `fresh` marks of planes `row_len` samples wide, cleared to `background_row`.
    fn of(fresh: &'a mut [bool], background_row: &'a [u8], row_len: u32) -> FreshRows<'a> {
        FreshRows {
            left: fresh.iter().filter(|&&f| f).count(),
            fresh,
            background_row,
            row_len: row_len as usize,
        }
    }

    /// No rows fresh: planes cleared whole.
    pub fn none() -> FreshRows<'static> {
        FreshRows {
            fresh: &mut [],
            left: 0,
            background_row: &[],
            row_len: 0,
        }
    }

    /// Whether any row is fresh.
    #[inline]
    pub fn any(&self) -> bool {
        self.left > 0
    }

    /// Clears the [`SPAN_ROWS`] rows `group` of `planes` (colour, depth, surfaces) if they are
    /// fresh, before something is drawn there.
    #[inline]
    pub fn reach(&mut self, group: usize, planes: (&mut [u8], &mut [f32], &mut [u16])) {
        if self.fresh.get(group) == Some(&true) {
            self.clear(group, planes);
        }
    }

    /// Clears the first `budget` fresh groups of rows of `planes` (all of them, if fewer),
    /// taking those it clears from `budget`.
    fn reach_some(
        &mut self,
        budget: &mut usize,
        (color, depth, surfaces): (&mut [u8], &mut [f32], &mut [u16]),
    ) {
        for k in 0..self.fresh.len() {
            if *budget == 0 {
                break;
            }
            if self.fresh[k] {
                self.clear(k, (&mut *color, &mut *depth, &mut *surfaces));
                *budget -= 1;
            }
        }
    }

    /// Clears every fresh row of `planes`.
    pub fn reach_all(&mut self, (color, depth, surfaces): (&mut [u8], &mut [f32], &mut [u16])) {
        for k in 0..self.fresh.len() {
            self.reach(k, (&mut *color, &mut *depth, &mut *surfaces));
        }
    }

    #[cold]
    #[inline(never)]
    fn clear(
        &mut self,
        group: usize,
        (color, depth, surfaces): (&mut [u8], &mut [f32], &mut [u16]),
    ) {
        self.fresh[group] = false;
        self.left -= 1;
        let from = (group * SPAN_ROWS * self.row_len).min(depth.len());
        let to = ((group + 1) * SPAN_ROWS * self.row_len).min(depth.len());
        depth[from..to].fill(1.0);
        surfaces[from..to].fill(NO_PART);
        for row in color[from * 4..to * 4].chunks_exact_mut(self.row_len * 4) {
            row.copy_from_slice(self.background_row);
        }
    }
}

/// Every sample of a `width` × `height` buffer (empty when either is 0).
fn whole_rect(width: u32, height: u32) -> Rect {
    Rect {
        x0: 0,
        y0: 0,
        x1: width as i32 - 1,
        y1: height as i32 - 1,
    }
}

/// Linear ↔ sRGB lookup tables.
#[derive(Clone, Debug)]
pub struct SrgbTables {
    encode: Box<[u8; ENCODE_ENTRIES]>,
    decode: [f32; 256],
}

impl Default for SrgbTables {
    fn default() -> Self {
        SrgbTables::new()
    }
}

/// The exact sRGB transfer function, linear → encoded, both in [0, 1].
pub fn srgb_from_linear(l: f64) -> f64 {
    if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// The exact sRGB transfer function, encoded → linear, both in [0, 1].
pub fn linear_from_srgb(s: f64) -> f64 {
    if s <= 0.040_45 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

impl SrgbTables {
    pub fn new() -> SrgbTables {
        let mut encode = Box::new([0u8; ENCODE_ENTRIES]);
        for (i, e) in encode.iter_mut().enumerate() {
            let l = i as f64 / (ENCODE_ENTRIES - 1) as f64;
            *e = (srgb_from_linear(l) * 255.0 + 0.5).floor() as u8;
        }
        let mut decode = [0.0f32; 256];
        for (i, d) in decode.iter_mut().enumerate() {
            *d = linear_from_srgb(i as f64 / 255.0) as f32;
        }
        SrgbTables { encode, decode }
    }

    /// Encodes one linear channel value, clamped to [0, 1].
    #[inline]
    pub fn encode_channel(&self, l: f32) -> u8 {
        // Through i32: the index is at most 4095.5 (or NaN, which both conversions send to 0),
        // and on x86-64 the saturating f32 → u64 conversion takes twice the instructions.
        let i = (l.clamp(0.0, 1.0) * (ENCODE_ENTRIES - 1) as f32 + 0.5) as i32 as usize;
        self.encode[i.min(ENCODE_ENTRIES - 1)]
    }

    #[inline]
    pub fn encode(&self, linear: Vec3) -> [u8; 3] {
        [
            self.encode_channel(linear.x),
            self.encode_channel(linear.y),
            self.encode_channel(linear.z),
        ]
    }

    /// Four linear colours at once, given as red, green and blue lanes: the same codes as
    /// [`SrgbTables::encode`] on each (clamped to [0, 1], NaN to 0).
    #[inline]
    pub fn encode4(&self, [r, g, b]: [F32x4; 3]) -> [[u8; 3]; 4] {
        let (zero, one) = (F32x4::ZERO, F32x4::splat(1.0));
        let scale = F32x4::splat((ENCODE_ENTRIES - 1) as f32);
        let half = F32x4::splat(0.5);
        let index = |l: F32x4| {
            // NaN fails the first comparison, as it becomes 0 in `encode_channel`.
            let l = l.gt(zero).select(l, zero);
            let l = one.gt(l).select(l, one);
            (l * scale + half).truncate().to_array()
        };
        let [r, g, b] = [index(r), index(g), index(b)];
        let code = |i: i32| self.encode[(i as usize).min(ENCODE_ENTRIES - 1)];
        [0, 1, 2, 3].map(|k| [code(r[k]), code(g[k]), code(b[k])])
    }

    /// Opaque RGBA8 of a linear colour.
    #[inline]
    pub fn encode_opaque(&self, linear: Vec3) -> [u8; 4] {
        let [r, g, b] = self.encode(linear);
        [r, g, b, 255]
    }

    #[cfg(test)]
    pub fn decode(&self, srgb: u8) -> f32 {
        self.decode[srgb as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::marks::EdgeMarks;

    #[test]
    fn encode_table_entries_are_far_from_rounding_ties() {
        // A last-bit difference in powf must not flip any entry between platforms.
        let worst = (0..ENCODE_ENTRIES)
            .map(|i| {
                let v = srgb_from_linear(i as f64 / (ENCODE_ENTRIES - 1) as f64) * 255.0;
                ((v - v.floor()) - 0.5).abs()
            })
            .fold(f64::MAX, f64::min);
        assert!(worst > 1e-9, "an entry is {worst:e} from a rounding tie");
    }

    #[test]
    fn four_at_a_time_encode_like_one() {
        let tables = SrgbTables::new();
        let mut values = vec![
            f32::NAN,
            -0.0,
            0.0,
            -1.0,
            1.0,
            1.5,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        values.extend((0..=40_000).map(|i| i as f32 / 40_000.0));
        values.extend((0..4096).map(|i| (i as f32 + 0.5) / 4095.0));
        for quad in values.chunks(4).filter(|q| q.len() == 4) {
            for rotation in 0..3 {
                let lane = |c: usize| {
                    F32x4::from_array([0, 1, 2, 3].map(|k| quad[(k + c + rotation) % 4]))
                };
                let four = tables.encode4([lane(0), lane(1), lane(2)]);
                for (k, rgb) in four.iter().enumerate() {
                    let one = Vec3::new(
                        quad[(k + rotation) % 4],
                        quad[(k + 1 + rotation) % 4],
                        quad[(k + 2 + rotation) % 4],
                    );
                    assert_eq!(*rgb, tables.encode(one), "{one}");
                }
            }
        }
    }

    #[test]
    fn encode_and_decode_round_trip_every_code() {
        let tables = SrgbTables::new();
        for code in 0..=255u8 {
            let back = tables.encode_channel(tables.decode(code));
            assert!(
                (back as i32 - code as i32).abs() <= 1,
                "code {code} came back as {back}"
            );
        }
        assert_eq!(tables.encode_channel(0.5), 188, "linear 0.5 is sRGB 188");
    }

    impl Framebuffer {
        /// Clears every fresh row, as a frame that reaches them all does.
        fn reach_all(&mut self) {
            let (color, depth, surfaces, mut fresh) = self.buffers_mut();
            fresh.reach_all((color, depth, surfaces));
        }
    }

    #[test]
    fn clear_fills_every_pixel_and_resets_depth() {
        let mut fb = Framebuffer::new(5, 3);
        fb.clear([1, 2, 3, 4]);
        fb.reach_all();
        assert!(fb.color().chunks(4).all(|p| p == [1, 2, 3, 4]));
        assert!(fb.depth().iter().all(|&d| d == 1.0));
        assert!(fb.surfaces().iter().all(|&p| p == NO_PART));
    }

    #[test]
    fn a_new_buffers_rows_stay_untouched_until_a_frame_reaches_them_or_the_next_frame() {
        let (w, h) = (5, 2 * SPAN_ROWS as u32 + 1);
        let mut fb = Framebuffer::new(w, h);
        fb.clear([1, 2, 3, 4]);
        // The colour is all background; the rest waits.
        assert!(fb.color().chunks(4).all(|p| p == [1, 2, 3, 4]));
        assert!(fb.depth().iter().all(|&d| d == 0.0) && fb.surfaces().iter().all(|&p| p == 0));
        assert!((0..h).all(|y| !fb.reached(y)));
        assert_eq!(
            fb.surface_at(0, 0),
            None,
            "no surface where no frame reached"
        );
        // A drawable reaching row 9 clears rows 8 to 15, colour and all.
        let (color, depth, surfaces, mut fresh) = fb.buffers_mut();
        fresh.reach(1, (color, depth, surfaces));
        let row = w as usize * SPAN_ROWS;
        let cleared = row..2 * row;
        assert!((0..h).all(|y| fb.reached(y) == (y as usize / SPAN_ROWS == 1)));
        for (i, (&d, &p)) in fb.depth().iter().zip(fb.surfaces()).enumerate() {
            let inside = cleared.contains(&i);
            assert_eq!((d == 1.0, p == NO_PART), (inside, inside), "sample {i}");
            let c = &fb.color()[i * 4..i * 4 + 4];
            assert_eq!(c, [1, 2, 3, 4], "sample {i}'s colour");
        }
        // Once reached, the clear clears it as ever.
        fb.depth[row + 2] = 0.5;
        fb.surfaces[row + 2] = 7;
        assert_eq!(fb.surface_at(2, SPAN_ROWS as u32), Some(7));
        fb.mark_written(Rect {
            x0: 2,
            y0: SPAN_ROWS as i32,
            x1: 2,
            y1: SPAN_ROWS as i32,
        });
        fb.clear([1, 2, 3, 4]);
        assert_eq!(
            (fb.depth[row + 2], fb.surface_at(2, SPAN_ROWS as u32)),
            (1.0, None)
        );
        // The next frame clears the rows the first did not reach.
        let _ = fb.buffers_mut();
        assert!((0..h).all(|y| fb.reached(y)));
        assert!(
            fb.depth().iter().all(|&d| d == 1.0) && fb.surfaces().iter().all(|&p| p == NO_PART)
        );
        assert!(fb.color().chunks(4).all(|c| c == [1, 2, 3, 4]));
        // A resize makes every row fresh again.
        fb.resize(w, h - 1);
        fb.resize(w, h);
        assert!((0..h).all(|y| !fb.reached(y)));
    }

    #[test]
    fn settling_clears_ahead_what_the_next_frame_would_and_nothing_before_a_first_frame() {
        let (w, h) = (5, 4 * SPAN_ROWS as u32);
        let mut fb = Framebuffer::new(w, h);
        fb.clear([1, 2, 3, 4]);
        // Before a frame has drawn: nothing to do, nothing touched.
        let mut budget = 2;
        assert!(!fb.settle(&mut budget));
        assert_eq!(budget, 2);
        assert!(fb.depth().iter().all(|&d| d == 0.0));
        // A first frame reaches rows 8 to 15 only.
        let (color, depth, surfaces, mut fresh) = fb.buffers_mut();
        fresh.reach(1, (color, depth, surfaces));
        assert!((0..h).all(|y| fb.reached(y) == (y as usize / SPAN_ROWS == 1)));
        // Two slices of two groups clear the other three, in order, taking from the budget.
        let mut budget = 2;
        assert!(fb.settle(&mut budget), "one group is left");
        assert_eq!(budget, 0);
        assert!((0..h).all(|y| fb.reached(y) == (y as usize / SPAN_ROWS <= 2)));
        let mut budget = 2;
        assert!(!fb.settle(&mut budget), "none is left");
        assert_eq!(budget, 1);
        assert!((0..h).all(|y| fb.reached(y)));
        assert!(
            fb.depth().iter().all(|&d| d == 1.0) && fb.surfaces().iter().all(|&p| p == NO_PART)
        );
        assert!(fb.color().chunks(4).all(|c| c == [1, 2, 3, 4]));
        // The next frame finds nothing fresh.
        let (_, _, _, fresh) = fb.buffers_mut();
        assert!(!fresh.any());
    }

    #[test]
    fn partial_clear_restores_exactly_what_was_drawn() {
        let mut fb = Framebuffer::new(6, 4);
        fb.clear([9, 9, 9, 255]);
        fb.reach_all();
        fb.color[(2 * 6 + 3) * 4] = 200;
        fb.depth[2 * 6 + 3] = 0.5;
        fb.mark_written(Rect {
            x0: 3,
            y0: 2,
            x1: 3,
            y1: 2,
        });
        fb.clear([9, 9, 9, 255]);
        assert!(
            fb.color().chunks(4).all(|p| p == [9, 9, 9, 255]),
            "a drawn pixel survived the clear"
        );
        assert!(fb.depth().iter().all(|&d| d == 1.0));
        fb.clear([1, 2, 3, 4]);
        assert!(
            fb.color().chunks(4).all(|p| p == [1, 2, 3, 4]),
            "a new background must clear everything"
        );
    }

    #[test]
    fn resize_to_the_same_size_keeps_the_allocation() {
        let mut fb = Framebuffer::new(8, 8);
        let ptr = fb.color().as_ptr();
        fb.resize(8, 8);
        assert_eq!(ptr, fb.color().as_ptr());
        fb.resize(9, 8);
        assert_eq!(fb.color().len(), 9 * 8 * 4);
    }

    #[test]
    fn a_band_that_shrinks_and_grows_back_keeps_its_buffers_and_clears_them_whole() {
        let mut fb = Framebuffer::new(8, 8);
        fb.clear([9, 9, 9, 255]);
        fb.color[..4].copy_from_slice(&[1, 2, 3, 4]);
        fb.depth[5] = 0.25;
        let ptrs = (
            fb.color().as_ptr(),
            fb.depth().as_ptr(),
            fb.surfaces().as_ptr(),
        );
        fb.resize(8, 3);
        assert_eq!(
            (fb.width(), fb.height(), fb.color().len()),
            (8, 3, 8 * 3 * 4)
        );
        fb.resize(8, 8);
        assert_eq!(
            ptrs,
            (
                fb.color().as_ptr(),
                fb.depth().as_ptr(),
                fb.surfaces().as_ptr()
            )
        );
        // The same background as before the resizes: the clear must not trust what it wrote then.
        fb.clear([9, 9, 9, 255]);
        assert!(fb.color().chunks(4).all(|p| p == [9, 9, 9, 255]));
        assert!((0..8).all(|y| !fb.reached(y)), "its rows are fresh again");
        fb.reach_all();
        assert!(fb.depth().iter().all(|&d| d == 1.0));
    }

    #[test]
    fn a_resolve_writes_the_marked_pixels_drawn_and_leaves_the_preview_elsewhere() {
        let tables = SrgbTables::new();
        // Three spans of rows, the last short.
        let (w, h) = (9usize, 2 * SPAN_ROWS + 3);
        let spans = span_count(h as u32);
        // The preview: every pixel its own grey, surface 1.
        let mut preview = Framebuffer::new(w as u32, h as u32);
        preview.clear([20, 30, 40, 255]);
        preview.reach_all();
        for (i, px) in preview.color.chunks_exact_mut(4).enumerate() {
            px.copy_from_slice(&[i as u8, i as u8, i as u8, 255]);
        }
        preview.surfaces.fill(1);
        let before = preview.clone();
        // Samples drawn in steps of columns, each sample of a pixel its own colour and surface.
        let drawn: Vec<Span> = (0..spans as i32)
            .map(|k| Span {
                x0: 1 + 2 * k,
                x1: 8 - k,
            })
            .collect();
        let mut marks = EdgeMarks::default();
        marks.reset(w as u32, h as u32);
        for y in 0..h {
            for x in (y % 3..w).step_by(3) {
                marks.set(x, y);
            }
        }
        marks.rank();
        let mut samples = MarkedSamples::default();
        samples.clear(marks.count(), w * h, [20, 30, 40, 255]);
        for i in 0..marks.count() {
            for k in 0..4 {
                let v = (i * 7 + k * 11) as u8;
                let at = (i * 4 + k) * 4;
                samples.color[at..at + 4].copy_from_slice(&[v, v / 2, 255 - v, 255]);
                samples.surfaces[i * 4 + k] = 2 + k as u16;
                samples.depth[i * 4 + k] = 0.9 - k as f32 * 0.1;
            }
        }
        preview.resolve_marked(&samples, &tables, &drawn, marks.view());
        let mut resolved = 0;
        for y in 0..h {
            let span = drawn[y / SPAN_ROWS];
            for x in 0..w {
                let p = y * w + x;
                let inside = (span.x0..=span.x1).contains(&(x as i32));
                if let (true, Some(rank)) = (inside, marks.view().rank(x, y)) {
                    assert_eq!(
                        preview.pixel(x as u32, y as u32),
                        samples.resolved(rank, &tables).0,
                        "({x}, {y})"
                    );
                    // The nearest sample's surface.
                    assert_eq!(preview.surfaces[p], 5, "({x}, {y})");
                    resolved += 1;
                } else {
                    let want = before.pixel(x as u32, y as u32);
                    assert_eq!(preview.pixel(x as u32, y as u32), want, "({x}, {y})");
                    assert_eq!(preview.surfaces[p], 1, "({x}, {y})");
                }
            }
        }
        assert!(resolved > 20, "only {resolved} pixels resolved");
        assert!(!preview.take_changed().is_empty());
    }

    #[test]
    fn resolve_averages_in_linear_light() {
        let tables = SrgbTables::new();
        // Two pixels, their four samples side by side.
        let mut samples = MarkedSamples::default();
        samples.clear(2, 2, [0, 0, 0, 255]);
        samples.color[0..4].copy_from_slice(&[255, 255, 255, 255]);
        samples.color[4..8].copy_from_slice(&[255, 255, 255, 255]);
        samples.color[16..32].copy_from_slice(&[7, 8, 9, 255].repeat(4));
        samples.surfaces[..4].copy_from_slice(&[3, 3, NO_PART, NO_PART]);
        samples.depth[..4].copy_from_slice(&[0.5, 0.5, 1.0, 1.0]);
        samples.surfaces[4..].copy_from_slice(&[5, 6, 6, 5]);
        samples.depth[4..].copy_from_slice(&[0.4, 0.3, 0.35, 0.6]);
        let mut out = Framebuffer::new(2, 1);
        out.clear([0, 0, 0, 255]);
        let both = [Span { x0: 0, x1: 1 }];
        out.resolve_marked(&samples, &tables, &both, EdgeMarks::all(2, 1).view());
        // Half white, half black is linear 0.5, which is sRGB 188, not 128.
        assert_eq!(out.pixel(0, 0), [188, 188, 188, 255]);
        // Four equal samples are the pixel, whatever the tables would round them to.
        assert_eq!(out.pixel(1, 0), [7, 8, 9, 255]);
        // A pixel's surface is its nearest sample's, never the background's.
        assert_eq!(out.surfaces(), [3, 6]);
    }
}
