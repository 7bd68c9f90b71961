//! The frame pipeline: vertex stage → clip → raster → shade → resolve, one stage a file.
//!
//! [`Renderer`] owns every buffer a frame needs (the framebuffer, the edge marks and the marked
//! pixels' samples, the transformed vertices and normals, per-vertex lighting) and reuses them:
//! once it has drawn a frame at a given size and mesh size, further frames allocate nothing,
//! which the browser's frame loop depends on to keep garbage out of wasm memory.
//!
//! - `vertex`: each vertex transformed and projected once; the frame's shared constants.
//! - `triangles`: the triangle loop every shading mode shares, and the sample sinks it feeds.
//! - `flat_gouraud`: flat and Gouraud shading, each sample shaded as it comes.
//! - `phong`: Phong shading, four samples at a time.
//! - `overlay`: the wireframe and the lights' markers.
//!
//! Triangles inside every clip plane (near, far and the guard band) — almost all of them — go
//! straight to the rasterizer; the rest are clipped in homogeneous space first. Antialiasing
//! multisamples where the frame shows an edge: the frame is drawn a sample a pixel, then in the
//! pixels its edges pass through ([`crate::marks`]) coverage and depth are decided at 2×2
//! samples a pixel (an ordered grid), each triangle is shaded once a pixel for all the samples
//! it wins, and the samples are averaged down in linear light over the first pass.

mod flat_gouraud;
mod overlay;
mod phong;
mod triangles;
mod vertex;

use glam::{Mat4, Vec3, Vec3A, Vec4};

use crate::camera::Camera;
use crate::clip::Clipper;
use crate::framebuffer::{
    span_count, Framebuffer, FreshRows, MarkedSamples, Rect, Span, SrgbTables, NO_PART,
};
use crate::limits::MAX_DIMENSION;
use crate::marks::{EdgeMarks, NO_INNER_EDGES, OVER_ITSELF, SURFACE_CLASS};
use crate::mesh::{bounds_of, Mesh};
use crate::raster::{ScreenVertex, Target};
use crate::shade::{Irradiance, Light, Material, Shading, Striation, SurfaceModel};

use phong::{ClippedVertex, PendingSample, CLIPPED_ROOM, PHONG_BATCH};
use triangles::{Geometry, Stage};
use vertex::{frame_constants, FrameConstants, NormalCache};

/// Samples per pixel along each axis when antialiasing.
pub const AA_SAMPLES_PER_AXIS: u32 = 2;

/// How a frame is drawn: shading, lighting, overlays, background and the model transform.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Where lighting is evaluated.
    pub shading: Shading,
    /// Ambient intensity I_a.
    pub ambient: f32,
    /// At most [`MAX_LIGHTS`](crate::MAX_LIGHTS); later ones are ignored.
    pub lights: Vec<Light>,
    /// Multisample at [`AA_SAMPLES_PER_AXIS`] samples a pixel along each axis where the frame
    /// shows an edge, shading each triangle once a pixel, and average down
    /// ([`Renderer::render_rows`]).
    pub antialias: bool,
    /// Lay the triangles' edges over the shading.
    pub wireframe: bool,
    /// Stripe drawables that have a `fibre_axis` along their fibres.
    pub striation: bool,
    /// Draw a marker disc at each light.
    pub show_lights: bool,
    /// sRGB RGBA.
    pub background: [u8; 4],
    /// Applied to every drawable; lights stay in world space.
    pub model: Mat4,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            shading: Shading::Phong,
            ambient: 0.12,
            lights: vec![Light::white(Vec3::new(0.15, 0.25, 0.35), 1.0)],
            antialias: false,
            wireframe: false,
            striation: false,
            show_lights: false,
            background: [24, 26, 30, 255],
            model: Mat4::IDENTITY,
        }
    }
}

/// Which rows of an image a framebuffer holds: rows `first` to `first` + its height of an image
/// `of` rows tall (pixels, with the framebuffer's width).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rows {
    /// The first row the framebuffer holds.
    pub first: u32,
    /// The whole image's height.
    pub of: u32,
}

/// Names a drawable's geometry, for the renderer's cache of its vertex normals: drawables with
/// the same key have the same positions and triangles, in every frame of a renderer's life. A
/// session makes them from the pose (every pose has a number of its own), the part's number
/// (which the cache keeps one entry for, so numbers should be small: those from 65,536 on are
/// not kept) and its level of detail.
pub type GeometryKey = (u64, u32, u32);

/// One triangle list to draw, with its colour and material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drawable<'a> {
    /// Vertex positions in object space, metres; [`RenderSettings::model`] places them.
    pub positions: &'a [Vec3],
    /// Three indices into `positions` for each triangle, counter-clockwise seen from outside.
    pub triangles: &'a [[u32; 3]],
    /// Linear RGB.
    pub colour: Vec3,
    /// The surface's lighting coefficients.
    pub material: Material,
    /// Object-space fibre direction for striation; `None` draws no stripes.
    pub fibre_axis: Option<Vec3>,
    /// A closed mesh has its back faces culled; an open one is drawn and lit from both sides.
    pub closed: bool,
    /// The part a pick finds where this drawable shows ([`NO_PART`] for nothing).
    pub part: u16,
    /// Where one part of it may hide another, which tells an antialiased frame where it may
    /// have edges inside ([`SelfOverlap`]).
    pub self_overlap: SelfOverlap,
    /// Names the positions and triangles, so that their vertex normals are computed once for
    /// all the frames that draw them ([`GeometryKey`]); `None`: computed in every frame.
    pub geometry: Option<GeometryKey>,
}

impl<'a> Drawable<'a> {
    /// A closed mesh in the default material, without stripes.
    pub fn from_mesh(mesh: &'a Mesh, colour: Vec3) -> Drawable<'a> {
        Drawable::from_triangles(&mesh.positions, &mesh.triangles, colour)
    }

    /// A closed triangle list in the default material, without stripes.
    pub fn from_triangles(
        positions: &'a [Vec3],
        triangles: &'a [[u32; 3]],
        colour: Vec3,
    ) -> Drawable<'a> {
        Drawable {
            positions,
            triangles,
            colour,
            material: Material::default(),
            fibre_axis: None,
            closed: true,
            part: NO_PART,
            self_overlap: SelfOverlap::Anywhere,
            geometry: None,
        }
    }
}

/// Where one part of a drawable's surface may hide another of it, seen from outside it. Where
/// it cannot, a smoothly shaded surface has no edges inside: its colour changes there with its
/// shading alone, fast only near its silhouette and at its highlights, where multisampling
/// shades as the preview does, once a pixel. So an antialiased frame multisamples it at its
/// silhouette only, and where it hides itself, at the edge of what it hides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SelfOverlap {
    /// Nowhere: a convex surface (an ellipsoid). Claiming it of a surface that does fold over
    /// itself leaves the edges of those folds unsmoothed.
    Never,
    /// Where it folds over itself: a closed surface that does not pass through itself (a bone,
    /// a tube, a tendon bent round its wrap cylinder no tighter than its radius). The preview
    /// finds those pixels as it draws: each covered twice by its own front faces. Claiming it
    /// of a surface that does pass through itself leaves the lines where it does unsmoothed;
    /// for an open one (drawn from both sides) it is `Anywhere`.
    AtFolds,
    /// Anywhere: a mesh that may pass through itself (from a file, a blend of two meshes, a
    /// tendon bent tighter than its radius).
    /// Every clear step of colour inside it is taken for an edge.
    Anywhere,
}

/// Triangle counts of the last frame drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    /// Triangles submitted in all drawables.
    pub triangles_in: usize,
    /// Triangles that survived rejection, clipping and culling and were rasterized.
    pub triangles_drawn: usize,
    /// Triangles that needed clipping against the near, far or guard-band planes.
    pub triangles_clipped: usize,
}

/// Per-vertex buffers, reused across frames.
#[derive(Debug, Default)]
struct Scratch {
    world: Vec<Vec3>,
    /// Vec3A: SIMD lanes for the cross products and sums (bit-identical to Vec3's, lane for
    /// lane, in the same order).
    normals: Vec<Vec3A>,
    clip: Vec<Vec4>,
    codes: Vec<u8>,
    screen: Vec<ScreenVertex>,
    vertex_light: Vec<Irradiance>,
    pending: Vec<PendingSample>,
    clipped: Vec<ClippedVertex>,
    clipper: Clipper,
    normal_cache: NormalCache,
    /// The columns of each row of pixels the frame drew in.
    drawn: Vec<Span>,
    /// The triangles of the last frame in each row of the whole image (see
    /// [`Renderer::row_triangles`]).
    row_triangles: Vec<f32>,
    /// The pixels an antialiased frame multisamples.
    marks: EdgeMarks,
}

impl Scratch {
    fn bytes(&self) -> usize {
        self.world.capacity() * 12
            + self.normals.capacity() * std::mem::size_of::<Vec3A>()
            + self.clip.capacity() * 16
            + self.codes.capacity()
            + self.screen.capacity() * std::mem::size_of::<ScreenVertex>()
            + self.vertex_light.capacity() * std::mem::size_of::<Irradiance>()
            + self.pending.capacity() * std::mem::size_of::<PendingSample>()
            + self.drawn.capacity() * std::mem::size_of::<Span>()
            + self.row_triangles.capacity() * 4
            + self.clipped.capacity() * std::mem::size_of::<ClippedVertex>()
            + self.normal_cache.bytes()
            + self.marks.bytes()
    }
}

/// What the surface plane records where a light's marker shows: no drawable's number, and
/// colour changes inside it (its rim) are edges.
pub(crate) const MARKER_SURFACE: u16 = NO_PART & !SURFACE_CLASS;

/// The number the surface plane records for the drawable at `index` of a frame's drawables:
/// the index, with [`NO_INNER_EDGES`] where no change of colour inside it is an edge
/// (`smooth_inside`); or [`NO_PART`] for those past the plane's range (16,383 drawables), which
/// count as the background. Where the surface covers itself, its pixels add [`OVER_ITSELF`].
fn surface_number(index: usize, smooth_inside: bool) -> u16 {
    match u16::try_from(index) {
        Ok(n) if n < MARKER_SURFACE => n | if smooth_inside { NO_INNER_EDGES } else { 0 },
        _ => NO_PART,
    }
}

/// Draws frames into a framebuffer it owns, reusing every buffer from frame to frame.
pub struct Renderer {
    framebuffer: Framebuffer,
    /// The part ([`Drawable::part`]) of each surface number of the last frame
    /// ([`surface_number`], without its [`SURFACE_CLASS`] bits).
    surface_parts: Vec<u16>,
    /// The marked pixels' samples; empty until a frame asks for antialiasing.
    samples: MarkedSamples,
    tables: SrgbTables,
    scratch: Scratch,
    stats: RenderStats,
}

impl Renderer {
    /// A renderer for `width` × `height` pixel frames; sizes are clamped to 1..=[`MAX_DIMENSION`].
    pub fn new(width: u32, height: u32) -> Renderer {
        let (width, height) = clamp_size(width, height);
        Renderer {
            framebuffer: Framebuffer::new(width, height),
            surface_parts: Vec::new(),
            samples: MarkedSamples::default(),
            tables: SrgbTables::new(),
            scratch: Scratch::default(),
            stats: RenderStats::default(),
        }
    }

    /// Reallocates only when the size changes; sizes are clamped to 1..=[`MAX_DIMENSION`].
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = clamp_size(width, height);
        self.framebuffer.resize(width, height);
    }

    /// The last frame drawn, one sample a pixel (resolved where antialiased).
    pub fn framebuffer(&self) -> &Framebuffer {
        &self.framebuffer
    }

    /// The part ([`Drawable::part`]) drawn at pixel (`x`, `y`) of the last frame; `None` over
    /// the background, a light marker or a drawable that names no part, or outside the frame.
    pub fn part_at(&self, x: u32, y: u32) -> Option<u16> {
        let surface = self.framebuffer.surface_at(x, y)? & !SURFACE_CLASS;
        let part = *self.surface_parts.get(usize::from(surface))?;
        (part != NO_PART).then_some(part)
    }

    /// The pixels of the framebuffer whose colour may have changed since the last call (all of
    /// them after a resize); from now on, none. See [`Framebuffer::take_changed`].
    pub fn take_changed(&mut self) -> Rect {
        self.framebuffer.take_changed()
    }

    /// Counts every pixel as changed for the next [`Renderer::take_changed`].
    pub fn mark_all_changed(&mut self) {
        self.framebuffer.mark_all_changed();
    }

    /// How many triangles of the last frame each pixel row of the whole image holds (not only
    /// the band's): each drawable's triangles spread evenly over the rows its bounding box
    /// projects to, within the image. An estimate of where the frame's work lies, made from what
    /// every frame computes anyway, for splitting the next frame into bands that cost the same.
    pub fn row_triangles(&self) -> &[f32] {
        &self.scratch.row_triangles
    }

    /// Triangle counts of the last frame drawn.
    pub fn stats(&self) -> RenderStats {
        self.stats
    }

    /// Clears ahead, up to `groups` groups of `SPAN_ROWS` (8) rows in all, what
    /// the next frame would otherwise clear of the rows its buffers' first frames did not reach
    /// ([`Framebuffer::settle`]). Says whether any are left. The frames are the same with or
    /// without it.
    pub fn settle(&mut self, groups: usize) -> bool {
        let mut budget = groups;
        self.framebuffer.settle(&mut budget)
    }

    /// Lets go of the vertex normals kept for the drawables that named their geometry
    /// ([`Drawable::geometry`]): for a caller whose drawables of those names are gone, as a
    /// session's are when it opens another model. Frames are the same with or without it.
    pub fn forget_geometry(&mut self) {
        self.scratch.normal_cache = NormalCache::default();
    }

    /// Bytes held by all buffers (capacity, not length): constant from frame to frame once the
    /// size and meshes stop changing.
    pub fn allocated_bytes(&self) -> usize {
        self.framebuffer.color().len()
            + self.framebuffer.depth().len() * 4
            + self.framebuffer.surfaces().len() * 2
            + self.samples.bytes()
            + self.scratch.bytes()
            + self.surface_parts.capacity() * 2
    }

    /// Draws `drawables` in order, seen by `camera`, into the framebuffer.
    pub fn render<'a, D>(&mut self, drawables: D, camera: &Camera, settings: &RenderSettings)
    where
        D: IntoIterator<Item = Drawable<'a>>,
        D::IntoIter: Clone,
    {
        let rows = Rows {
            first: 0,
            of: self.framebuffer.height(),
        };
        self.render_rows(drawables, camera, settings, rows);
    }

    /// Draws `drawables` as [`Renderer::render`] does, into a framebuffer that holds the rows
    /// `rows` of a taller image: several renderers, each with a band, draw the image together,
    /// and each band's pixels are those of the same rows drawn whole. A band draws a row more
    /// above and below its own where the image has them (its framebuffer's margins, never
    /// shown), so that it finds the edges of its first and last rows as the whole image does.
    ///
    /// An antialiased frame is drawn in two passes: the frame a sample a pixel, as a preview,
    /// then the pixels where the preview shows an edge multisampled over it
    /// ([`Renderer::refine_rows`]).
    pub fn render_rows<'a, D>(
        &mut self,
        drawables: D,
        camera: &Camera,
        settings: &RenderSettings,
        rows: Rows,
    ) where
        D: IntoIterator<Item = Drawable<'a>>,
        D::IntoIter: Clone,
    {
        let drawables = drawables.into_iter();
        let shown = self.framebuffer.height();
        self.framebuffer.set_margins(
            u32::from(rows.first > 0),
            u32::from(rows.first + shown < rows.of),
        );
        if settings.antialias {
            self.pass(drawables.clone(), camera, settings, rows, false);
            self.refine_rows(drawables, camera, settings, rows);
        } else {
            self.pass(drawables, camera, settings, rows, false);
        }
    }

    /// Antialiases the frame in the framebuffer, which must be the last one drawn and the
    /// preview (`settings` without antialiasing) of the same `drawables`, `camera`, `settings`
    /// and `rows`: marks the pixels where it shows an edge (`marks::EdgeMarks`), multisamples those
    /// alone and resolves them over it. After a drag, the preview of its last view is already
    /// drawn, and the still costs this only.
    pub fn refine_rows<'a>(
        &mut self,
        drawables: impl IntoIterator<Item = Drawable<'a>>,
        camera: &Camera,
        settings: &RenderSettings,
        rows: Rows,
    ) {
        let fb = &self.framebuffer;
        let (width, height) = (fb.width(), fb.planes_height());
        let columns = |y: usize| fb.drawn_columns(y);
        let planes = (fb.planes_color(), fb.planes_surfaces());
        (self.scratch.marks).mark_edges(planes, (width, height), columns);
        self.pass(drawables, camera, settings, rows, true);
    }

    /// Draws one pass of a frame into the framebuffer, or with `multisample` the marked pixels
    /// alone into their samples ([`MarkedSamples`]), and resolves them over the framebuffer.
    fn pass<'a>(
        &mut self,
        drawables: impl IntoIterator<Item = Drawable<'a>>,
        camera: &Camera,
        settings: &RenderSettings,
        rows: Rows,
        multisample: bool,
    ) {
        let Renderer {
            framebuffer,
            surface_parts,
            samples,
            tables,
            scratch,
            stats,
        } = self;
        *stats = RenderStats::default();
        let factor = if multisample { AA_SAMPLES_PER_AXIS } else { 1 };
        // The target's size in samples.
        let pixel_rows = framebuffer.planes_height();
        // The planes' first row, a margin's above the band's.
        let planes_rows = Rows {
            first: rows.first - framebuffer.margins().0,
            of: rows.of,
        };
        let (width, height) = (framebuffer.width() * factor, pixel_rows * factor);
        let marks = std::mem::take(&mut scratch.marks);
        if multisample {
            let pixels = framebuffer.width() as usize * pixel_rows as usize;
            samples.clear(marks.count(), pixels, settings.background);
        } else {
            framebuffer.clear(settings.background);
        }

        let frame = frame_constants(camera, settings, width, planes_rows, factor);
        // Room for a full batch of Phong samples plus the longest row, reserved whatever the
        // shading so that switching modes allocates nothing either.
        scratch.pending.reserve(PHONG_BATCH + width as usize);
        scratch.clipped.reserve(CLIPPED_ROOM);
        // Out of the scratch while the target holds it (its buffer is kept).
        let mut drawn = std::mem::take(&mut scratch.drawn);
        drawn.clear();
        drawn.resize(span_count(height / factor), Span::EMPTY);
        scratch.row_triangles.clear();
        scratch.row_triangles.resize(rows.of as usize, 0.0);
        let (color, depth, surface_plane, fresh) = match multisample {
            true => (
                &mut samples.color[..],
                &mut samples.depth[..],
                &mut samples.surfaces[..],
                FreshRows::none(),
            ),
            false => framebuffer.buffers_mut(),
        };
        let mut target = Target {
            width,
            height,
            color,
            depth,
            surfaces: surface_plane,
            surface: NO_PART,
            rows: &mut drawn,
            fresh,
            marks: multisample.then(|| marks.view()),
        };
        // The multisampled pass draws the preview's drawables: its table stands.
        if !multisample {
            surface_parts.clear();
        }
        // Flat shading gives each facet its own colour, and the wireframe lays lines over them:
        // there every clear step of colour is an edge.
        let smooth = settings.shading != Shading::Flat && !settings.wireframe;
        for (index, d) in drawables.into_iter().enumerate() {
            let overlap = match d.self_overlap {
                SelfOverlap::AtFolds if !d.closed => SelfOverlap::Anywhere,
                o => o,
            };
            let number = surface_number(index, smooth && overlap != SelfOverlap::Anywhere);
            // The preview records where the surface covers itself ([`Target::surface`]); the
            // multisampled pass draws the marks it left. A drawable past the plane's range
            // counts as the background, whose number has the bit already.
            let folds = smooth && overlap == SelfOverlap::AtFolds && !multisample;
            target.surface = if folds { number | OVER_ITSELF } else { number };
            if !multisample && target.surface != NO_PART {
                surface_parts.push(d.part);
            }
            draw(
                scratch,
                &mut target,
                &frame,
                tables,
                settings.shading,
                &d,
                stats,
            );
        }
        if settings.show_lights {
            overlay::draw_light_markers(&mut target, &frame, settings, tables, factor);
        }
        if multisample {
            framebuffer.resolve_marked(samples, tables, &drawn, marks.view());
        } else {
            framebuffer.mark_rows(&drawn, 1);
        }
        scratch.drawn = drawn;
        scratch.marks = marks;
    }
}

/// The sample rows of the whole image that a drawable's bounding box projects to, least and
/// greatest (not clamped to the image): `None` where it may reach any row (a corner behind or
/// beside the eye, or not finite); rows past each other where it has no vertex.
fn rows_reached(positions: &[Vec3], frame: &FrameConstants) -> Option<(f32, f32)> {
    let Some((lo, hi)) = bounds_of(positions) else {
        return Some((f32::INFINITY, f32::NEG_INFINITY));
    };
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let to_clip = frame.view_proj * frame.model;
    let (mut min_y, mut max_y) = (f32::INFINITY, f32::NEG_INFINITY);
    for corner in 0..8 {
        let pick = |bit: u32, a: f32, b: f32| if corner & bit == 0 { a } else { b };
        let p = Vec3::new(
            pick(1, lo.x, hi.x),
            pick(2, lo.y, hi.y),
            pick(4, lo.z, hi.z),
        );
        let clip = to_clip * p.extend(1.0);
        if clip.w.is_nan() || clip.w <= 1e-6 {
            return None;
        }
        let y = (0.5 - 0.5 * clip.y / clip.w) * frame.height;
        (min_y, max_y) = (min_y.min(y), max_y.max(y));
    }
    Some((min_y, max_y))
}

/// Whether a drawable whose bounding box reaches sample rows `reached` ([`rows_reached`]) lies
/// wholly above or below the rows a target of `rows` sample rows holds, when that is a band of a
/// taller image: its bounding box is in front of the eye and projects outside them. Then nothing
/// of it can show there, and the band skips its vertices and triangles, which are most of the
/// work in a frame of small triangles. Conservative by a sample, so a band still draws every
/// pixel of its rows that the whole image has.
fn misses_band(reached: Option<(f32, f32)>, frame: &FrameConstants, rows: u32) -> bool {
    let (top, bottom) = (frame.first_row as f32, (frame.first_row + rows) as f32);
    if top <= 0.0 && bottom >= frame.height {
        return false;
    }
    match reached {
        Some((min_y, max_y)) if min_y <= max_y => max_y < top - 1.0 || min_y > bottom + 1.0,
        _ => false,
    }
}

/// Adds a drawable's `triangles`, spread evenly over the pixel rows its bounding box reaches
/// (`reached`, in sample rows, `factor` a pixel), to `rows`, the whole image's; over every row
/// where it may reach any.
fn spread_triangles(rows: &mut [f32], reached: Option<(f32, f32)>, factor: u32, triangles: usize) {
    let last = rows.len() as f32 - 1.0;
    let (top, bottom) = match reached {
        Some((min_y, max_y)) if min_y <= max_y => (min_y / factor as f32, max_y / factor as f32),
        Some(_) => return,
        None => (0.0, last),
    };
    if triangles == 0 || bottom < 0.0 || top > last {
        return;
    }
    let (first, end) = (top.max(0.0) as usize, bottom.min(last) as usize + 1);
    let each = triangles as f32 / (end - first) as f32;
    for row in &mut rows[first..end] {
        *row += each;
    }
}

/// Clears the target's fresh rows (see [`FreshRows`]) that a drawable may reach, before it is
/// drawn: those its bounding box projects to (`reached`, [`rows_reached`]), a sample more each
/// way, or all of them.
///
/// [`FreshRows`]: crate::framebuffer::FreshRows
fn reach_rows_of(reached: Option<(f32, f32)>, frame: &FrameConstants, target: &mut Target) {
    if !target.fresh.any() {
        return;
    }
    let band = frame.first_row as f32;
    match reached {
        // The casts saturate, and the target clamps to its rows.
        Some((min_y, max_y)) if min_y <= max_y => target.reach_rows(
            ((min_y - band).floor() - 1.0) as i32,
            ((max_y - band).ceil() + 1.0) as i32,
        ),
        Some(_) => {}
        None => target.reach_rows(0, target.height as i32 - 1),
    }
}

fn clamp_size(width: u32, height: u32) -> (u32, u32) {
    (
        width.clamp(1, MAX_DIMENSION),
        height.clamp(1, MAX_DIMENSION),
    )
}

/// Draws one drawable: its vertex stage, then the triangle loop of its shading mode.
fn draw(
    scratch: &mut Scratch,
    target: &mut Target,
    frame: &FrameConstants,
    tables: &SrgbTables,
    shading: Shading,
    d: &Drawable,
    stats: &mut RenderStats,
) {
    stats.triangles_in += d.triangles.len();
    let reached = rows_reached(d.positions, frame);
    let factor = if target.multisample() {
        AA_SAMPLES_PER_AXIS
    } else {
        1
    };
    spread_triangles(
        &mut scratch.row_triangles,
        reached,
        factor,
        d.triangles.len(),
    );
    if misses_band(reached, frame, target.height) {
        return;
    }
    reach_rows_of(reached, frame, target);
    let Scratch {
        world,
        normals,
        clip,
        codes,
        screen,
        vertex_light,
        pending,
        clipped,
        clipper,
        normal_cache,
        ..
    } = scratch;
    let world = vertex::world_positions(d.positions, frame, world);
    vertex::vertex_stage(world, frame, clip, codes, screen);
    let normals: &[Vec3A] = match shading {
        Shading::Flat => &[],
        _ => {
            let mesh = (d.positions, d.triangles);
            vertex::world_normals(mesh, d.geometry, normal_cache, frame, normals)
        }
    };
    let stage = Stage {
        frame,
        tables,
        drawable: d,
        world,
        surface: SurfaceModel::new(d.colour, &d.material, frame.ambient),
        striation: match frame.striation {
            true => d.fibre_axis.and_then(Striation::new),
            false => None,
        },
    };
    let geometry = Geometry {
        clip,
        codes,
        screen,
        clipper,
    };
    match shading {
        Shading::Flat => flat_gouraud::draw_flat(stage, geometry, target, stats),
        Shading::Gouraud => {
            flat_gouraud::draw_gouraud(stage, geometry, normals, vertex_light, target, stats)
        }
        Shading::Phong => {
            phong::draw_phong(stage, geometry, normals, pending, clipped, target, stats)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_numbers_keep_their_class_bits_apart_and_run_out_into_the_background() {
        assert_eq!(surface_number(0, false), 0);
        assert_eq!(surface_number(5, true), 5 | NO_INNER_EDGES);
        assert_eq!(MARKER_SURFACE & SURFACE_CLASS, 0);
        // The last drawable with a number of its own: its index is whole beside either bit,
        // and it is neither the marker's nor the background's.
        let last = usize::from(MARKER_SURFACE) - 1;
        for smooth in [false, true] {
            let n = surface_number(last, smooth) | OVER_ITSELF;
            assert_eq!(usize::from(n & !SURFACE_CLASS), last);
            assert!(n != NO_PART && n & !SURFACE_CLASS != MARKER_SURFACE);
        }
        assert_eq!(surface_number(last + 1, false), NO_PART);
        assert_eq!(
            NO_PART | OVER_ITSELF,
            NO_PART,
            "the background takes no layer"
        );
        assert_eq!(surface_number(70_000, true), NO_PART);
    }
}
