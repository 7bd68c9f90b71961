//! The frame pipeline: vertex stage → clip → raster → shade → resolve.
//!
//! [`Renderer`] owns every buffer a frame needs (the framebuffer, the supersample buffer, the
//! transformed vertices and normals, per-vertex lighting) and reuses them: once it has drawn a
//! frame at a given size and mesh size, further frames allocate nothing, which the browser's
//! frame loop depends on to keep garbage out of wasm memory.
//!
//! Per drawable, every vertex is transformed and projected once (world position, clip position,
//! outcode, screen position and, for smooth shading, an area-weighted normal). Triangles inside
//! every clip plane (near, far and the guard band) — almost all of them — go straight to the
//! rasterizer; the rest are clipped in homogeneous space first.
//! Each shading mode gets its own monomorphised triangle loop, so flat shading pays nothing for
//! the attributes Phong shading interpolates.
//!
//! Antialiasing renders into a buffer twice the size in each direction (2×2 ordered grid
//! supersampling) and averages it down in linear light.

use glam::{Mat3, Mat4, Vec3, Vec3A, Vec4};

pub use crate::camera::{Camera, Projection};
use crate::clip::{
    outcodes, ClipVertex, Clipper, GUARD_BAND, MAX_CLIPPED, MAX_VARYINGS, NOT_FINITE,
};
use crate::fixed::FDot8;
use crate::framebuffer::{Framebuffer, Rect, SrgbTables};
use crate::mesh::Mesh;
use crate::raster::{
    doubled_area, fill_bounded, sample_bounds, Fragment, ScreenVertex, Shade, Target,
};
use crate::posed::PosedPart;
use crate::shade::{Irradiance, PreparedLights, Striation, SurfaceModel, Viewer, MAX_LIGHTS};
pub use crate::shade::{Light, Material, Shading};
use crate::simd::F32x4;

/// Largest output width or height; sizes beyond it are clamped. With 2×2 supersampling the
/// sample buffer stays within the rasterizer's fixed-point range.
pub const MAX_DIMENSION: u32 = 4096;

/// Samples per pixel along each axis when antialiasing.
pub const SUPERSAMPLING: u32 = 2;

/// Wireframe line colour (sRGB) and half-width in output pixels.
const WIRE_COLOUR: [u8; 4] = [238, 236, 225, 255];
const WIRE_HALF_WIDTH_PX: f32 = 0.5;

/// Radius of a light's marker disc, output pixels.
const LIGHT_MARKER_RADIUS_PX: f32 = 4.0;

#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub shading: Shading,
    /// Ambient intensity I_a.
    pub ambient: f32,
    /// At most [`MAX_LIGHTS`]; later ones are ignored.
    pub lights: Vec<Light>,
    pub antialias: bool,
    pub wireframe: bool,
    pub striation: bool,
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

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drawable<'a> {
    pub positions: &'a [Vec3],
    pub triangles: &'a [[u32; 3]],
    /// Linear RGB.
    pub colour: Vec3,
    pub material: Material,
    /// Object-space fibre direction for striation; `None` draws no stripes.
    pub fibre_axis: Option<Vec3>,
    /// A closed mesh has its back faces culled; an open one is drawn and lit from both sides.
    pub closed: bool,
}

impl<'a> Drawable<'a> {
    pub fn from_mesh(mesh: &'a Mesh, colour: Vec3) -> Drawable<'a> {
        Drawable {
            positions: &mesh.positions,
            triangles: &mesh.triangles,
            colour,
            material: Material::default(),
            fibre_axis: None,
            closed: true,
        }
    }

    /// A scene part, striated along its fibres if it has any.
    pub fn from_part(part: &'a PosedPart) -> Drawable<'a> {
        Drawable {
            positions: &part.positions,
            triangles: &part.triangles,
            colour: part.colour,
            material: Material::default(),
            fibre_axis: (part.fibre_axis != Vec3::ZERO).then_some(part.fibre_axis),
            closed: true,
        }
    }
}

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
            + self.clipped.capacity() * std::mem::size_of::<ClippedVertex>()
    }
}

pub struct Renderer {
    framebuffer: Framebuffer,
    /// The supersampled target; empty until a frame asks for antialiasing.
    samples: Framebuffer,
    tables: SrgbTables,
    scratch: Scratch,
    stats: RenderStats,
}

/// What every triangle of a frame shares.
struct Frame {
    view_proj: Mat4,
    model: Mat4,
    model_is_identity: bool,
    normal_matrix: Mat3,
    mirrored: bool,
    width: f32,
    height: f32,
    viewer: Viewer,
    lights: PreparedLights,
    ambient: f32,
    wire_half_width: Option<f32>,
    striation: bool,
}

impl Frame {
    fn lights(&self) -> &PreparedLights {
        &self.lights
    }

    /// [`Frame::project`] of four clip positions given by their x, y, z and w lanes: the same
    /// operations lane for lane, so the same bits.
    #[inline]
    fn project4(&self, [x, y, z, w]: [F32x4; 4]) -> [ScreenVertex; 4] {
        let half = F32x4::splat(0.5);
        let inv_w = F32x4::splat(1.0) / w;
        let sx = (x * inv_w * half + half) * F32x4::splat(self.width);
        let sy = (half - y * inv_w * half) * F32x4::splat(self.height);
        let fixed = |v: F32x4| F32x4::from_bits(FDot8::from_f32x4(v));
        F32x4::transpose4([fixed(sx), fixed(sy), z * inv_w, inv_w]).map(|v| {
            let [x, y, z, inv_w] = v.to_array();
            ScreenVertex {
                x: FDot8(x.to_bits() as i32),
                y: FDot8(y.to_bits() as i32),
                z,
                inv_w,
            }
        })
    }

    #[inline]
    fn project(&self, clip: Vec4) -> ScreenVertex {
        let inv_w = 1.0 / clip.w;
        ScreenVertex {
            x: FDot8::from_f32((clip.x * inv_w * 0.5 + 0.5) * self.width),
            y: FDot8::from_f32((0.5 - clip.y * inv_w * 0.5) * self.height),
            z: clip.z * inv_w,
            inv_w,
        }
    }
}

type Varyings = [[f32; MAX_VARYINGS]; 3];

/// Perspective-correct weights of a triangle's vertices 1 and 2.
type Weights = (f32, f32);

#[inline]
fn interpolate(v: &Varyings, offset: usize, (b1, b2): Weights) -> Vec3 {
    let a = Vec3::new(v[0][offset], v[0][offset + 1], v[0][offset + 2]);
    let b = Vec3::new(v[1][offset], v[1][offset + 1], v[1][offset + 2]);
    let c = Vec3::new(v[2][offset], v[2][offset + 1], v[2][offset + 2]);
    a + (b - a) * b1 + (c - a) * b2
}

#[inline]
fn put(out: &mut [f32; MAX_VARYINGS], offset: usize, v: Vec3) {
    out[offset..offset + 3].copy_from_slice(&v.to_array());
}

/// Mixes the wireframe colour over `c` by how much of a line of half-width `half` covers a
/// sample `distance` from the nearest edge.
#[inline]
fn wire_over(c: [u8; 4], distance: f32, half: f32) -> [u8; 4] {
    let coverage = (half + 0.5 - distance).clamp(0.0, 1.0);
    if coverage == 0.0 {
        return c;
    }
    let mut out = c;
    for k in 0..3 {
        out[k] = (c[k] as f32 + (WIRE_COLOUR[k] as f32 - c[k] as f32) * coverage + 0.5) as u8;
    }
    out
}

impl Renderer {
    pub fn new(width: u32, height: u32) -> Renderer {
        let (width, height) = clamp_size(width, height);
        Renderer {
            framebuffer: Framebuffer::new(width, height),
            samples: Framebuffer::new(0, 0),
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

    pub fn framebuffer(&self) -> &Framebuffer {
        &self.framebuffer
    }

    pub fn stats(&self) -> RenderStats {
        self.stats
    }

    /// Bytes held by all buffers (capacity, not length): constant from frame to frame once the
    /// size and meshes stop changing.
    pub fn allocated_bytes(&self) -> usize {
        self.framebuffer.color().len()
            + self.framebuffer.depth().len() * 4
            + self.samples.color().len()
            + self.samples.depth().len() * 4
            + self.scratch.bytes()
    }

    pub fn render(&mut self, drawables: &[Drawable], camera: &Camera, settings: &RenderSettings) {
        let Renderer {
            framebuffer,
            samples,
            tables,
            scratch,
            stats,
        } = self;
        *stats = RenderStats::default();
        let factor = if settings.antialias { SUPERSAMPLING } else { 1 };
        if settings.antialias {
            samples.resize(framebuffer.width() * factor, framebuffer.height() * factor);
        }
        let target_fb = if settings.antialias {
            &mut *samples
        } else {
            &mut *framebuffer
        };
        target_fb.clear(settings.background);

        let frame = frame_constants(
            camera,
            settings,
            target_fb.width(),
            target_fb.height(),
            factor,
        );
        let (width, height) = (target_fb.width(), target_fb.height());
        // Room for a full batch of Phong samples plus the longest row, reserved whatever the
        // shading so that switching modes allocates nothing either.
        scratch.pending.reserve(PHONG_BATCH + width as usize);
        scratch.clipped.reserve(CLIPPED_ROOM);
        let (color, depth) = target_fb.buffers_mut();
        let mut target = Target {
            width,
            height,
            color,
            depth,
            written: Rect::EMPTY,
        };
        for d in drawables {
            draw(
                scratch,
                &mut target,
                &frame,
                tables,
                settings.shading,
                d,
                stats,
            );
        }
        if settings.show_lights {
            draw_light_markers(&mut target, &frame, settings, tables, factor);
        }
        let written = target.written;
        target_fb.mark_written(written);
        if settings.antialias {
            framebuffer.resolve_from(samples, factor, tables);
        }
    }
}

fn clamp_size(width: u32, height: u32) -> (u32, u32) {
    (
        width.clamp(1, MAX_DIMENSION),
        height.clamp(1, MAX_DIMENSION),
    )
}

fn frame_constants(
    camera: &Camera,
    settings: &RenderSettings,
    width: u32,
    height: u32,
    factor: u32,
) -> Frame {
    let view_proj = camera.view_projection(width as f32 / height as f32);
    let viewer = match camera.projection {
        Projection::Perspective => Viewer::At(camera.eye()),
        Projection::Orthographic { .. } => {
            Viewer::Direction((camera.eye() - camera.target).normalize_or(Vec3::Z))
        }
    };
    let linear = Mat3::from_mat4(settings.model);
    Frame {
        view_proj,
        model: settings.model,
        model_is_identity: settings.model == Mat4::IDENTITY,
        normal_matrix: linear.inverse().transpose(),
        mirrored: linear.determinant() < 0.0,
        width: width as f32,
        height: height as f32,
        viewer,
        lights: PreparedLights::new(&settings.lights),
        ambient: settings.ambient,
        wire_half_width: settings
            .wireframe
            .then_some(WIRE_HALF_WIDTH_PX * factor as f32),
        striation: settings.striation,
    }
}

/// Clip position and outcodes of every vertex, and for vertices inside every clip plane the
/// screen position, projected once here rather than once per triangle (the others are only
/// ever used through the clipper). Four vertices at a time: when all four are inside, which is
/// almost always, the outcodes' inside test and the projection run in lanes.
fn vertex_stage(
    world: &[Vec3],
    frame: &Frame,
    clip: &mut Vec<Vec4>,
    codes: &mut Vec<u8>,
    screen: &mut Vec<ScreenVertex>,
) {
    clip.clear();
    codes.clear();
    screen.clear();
    let one_by_one = |c: Vec4, codes: &mut Vec<u8>, screen: &mut Vec<ScreenVertex>| {
        let code = outcodes(c);
        codes.push(code);
        screen.push(if code == 0 {
            frame.project(c)
        } else {
            ScreenVertex::default()
        });
    };
    let mut quads = world.chunks_exact(4);
    for quad in &mut quads {
        let c = [0, 1, 2, 3].map(|k| frame.view_proj * quad[k].extend(1.0));
        clip.extend_from_slice(&c);
        let [x, y, z, w] = F32x4::transpose4(c.map(F32x4::from_vec4));
        // `outcodes`' inside test, lane for lane.
        let (zero, g) = (F32x4::ZERO, F32x4::splat(GUARD_BAND) * w);
        let inside = z
            .ge(zero)
            .and((w - z).ge(zero))
            .and((x + g).ge(zero))
            .and((g - x).ge(zero))
            .and((y + g).ge(zero))
            .and((g - y).ge(zero))
            .and(F32x4::splat(f32::INFINITY).gt(w));
        if inside.bitmask() == 0b1111 {
            codes.extend_from_slice(&[0; 4]);
            screen.extend_from_slice(&frame.project4([x, y, z, w]));
        } else {
            for &c in &c {
                one_by_one(c, codes, screen);
            }
        }
    }
    for w in quads.remainder() {
        let c = frame.view_proj * w.extend(1.0);
        clip.push(c);
        one_by_one(c, codes, screen);
    }
}

/// Area-weighted vertex normals: each triangle adds its unnormalised cross product (twice its
/// area along its normal) to its three vertices.
fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]], normals: &mut Vec<Vec3A>) {
    normals.clear();
    normals.resize(positions.len(), Vec3A::ZERO);
    for t in triangles {
        let [a, b, c] = t.map(|i| i as usize);
        if a.max(b).max(c) >= positions.len() {
            continue;
        }
        let [pa, pb, pc] = [a, b, c].map(|i| Vec3A::from(positions[i]));
        let n = (pb - pa).cross(pc - pa);
        normals[a] += n;
        normals[b] += n;
        normals[c] += n;
    }
}

fn draw(
    scratch: &mut Scratch,
    target: &mut Target,
    frame: &Frame,
    tables: &SrgbTables,
    shading: Shading,
    d: &Drawable,
    stats: &mut RenderStats,
) {
    stats.triangles_in += d.triangles.len();
    // With the identity model transform (the usual case) object space is world space, and the
    // positions are used as they are.
    if !frame.model_is_identity {
        scratch.world.clear();
        scratch
            .world
            .extend(d.positions.iter().map(|&p| frame.model.transform_point3(p)));
    }
    let world: &[Vec3] = if frame.model_is_identity {
        d.positions
    } else {
        &scratch.world
    };
    vertex_stage(
        world,
        frame,
        &mut scratch.clip,
        &mut scratch.codes,
        &mut scratch.screen,
    );
    if shading != Shading::Flat {
        vertex_normals(d.positions, d.triangles, &mut scratch.normals);
        for n in &mut scratch.normals {
            let world_normal = if frame.model_is_identity {
                *n
            } else {
                frame.normal_matrix * *n
            };
            *n = world_normal.normalize_or_zero();
        }
    }
    let surface = SurfaceModel::new(d.colour, &d.material, frame.ambient);
    let striation = if frame.striation {
        d.fibre_axis.and_then(Striation::new)
    } else {
        None
    };
    // Object-space position goes last among the varyings, only when stripes need it.
    let stripe_at = |v: &Varyings, offset: usize, b: Weights| match &striation {
        Some(s) => s.factor(interpolate(v, offset, b)),
        None => 1.0,
    };
    let positions = d.positions;
    let wire = frame.wire_half_width;
    let geometry = Geometry {
        clip: &scratch.clip,
        codes: &scratch.codes,
        screen: &scratch.screen,
        clipper: &mut scratch.clipper,
    };
    match shading {
        Shading::Flat => {
            let face = |t: [usize; 3], flip: bool| {
                let [a, b, c] = t.map(|i| world[i]);
                let mut normal = (b - a).cross(c - a).normalize_or_zero();
                if flip {
                    normal = -normal;
                }
                let e =
                    surface.irradiance(frame.lights(), &frame.viewer, (a + b + c) / 3.0, normal);
                (e, tables.encode_opaque(surface.colour(&e, 1.0)))
            };
            if striation.is_some() {
                let vary = |i: usize, out: &mut [f32; MAX_VARYINGS]| put(out, 0, positions[i]);
                let shade = |face: &(Irradiance, [u8; 4]), v: &Varyings, b: Weights| {
                    tables.encode_opaque(surface.colour(&face.0, stripe_at(v, 0, b)))
                };
                immediate(geometry, target, frame, d, 3, vary, face, shade, stats);
            } else {
                // One colour per triangle: the sample loop only tests depth and stores it.
                let shade = |face: &(Irradiance, [u8; 4]), _: &Varyings, _: Weights| face.1;
                immediate(geometry, target, frame, d, 0, |_, _| {}, face, shade, stats);
            }
        }
        Shading::Gouraud => {
            let light = &mut scratch.vertex_light;
            light.clear();
            for (&p, &normal) in world.iter().zip(&scratch.normals) {
                let normal = Vec3::from(normal);
                let towards = frame.viewer.towards(p);
                // Open surfaces are lit on whichever side faces the viewer.
                let normal = if !d.closed && normal.dot(towards) < 0.0 {
                    -normal
                } else {
                    normal
                };
                light.push(surface.irradiance(frame.lights(), &frame.viewer, p, normal));
            }
            let n = if striation.is_some() { 9 } else { 6 };
            let light = &scratch.vertex_light;
            let vary = |i: usize, out: &mut [f32; MAX_VARYINGS]| {
                put(out, 0, light[i].diffuse);
                put(out, 3, light[i].specular);
                if n == 9 {
                    put(out, 6, positions[i]);
                }
            };
            let shade = |_: &(), v: &Varyings, b: Weights| {
                let e = Irradiance {
                    diffuse: interpolate(v, 0, b),
                    specular: interpolate(v, 3, b),
                };
                tables.encode_opaque(surface.colour(&e, stripe_at(v, 6, b)))
            };
            immediate(geometry, target, frame, d, n, vary, |_, _| (), shade, stats);
        }
        Shading::Phong => {
            let n = if striation.is_some() { 9 } else { 6 };
            let normals = &scratch.normals;
            let vary = |i: usize, out: &mut [f32; MAX_VARYINGS]| {
                put(out, 0, normals[i].into());
                put(out, 3, world[i]);
                if n == 9 {
                    put(out, 6, positions[i]);
                }
            };
            scratch.pending.clear();
            scratch.clipped.clear();
            let mut batch = PhongBatch {
                queue: &mut scratch.pending,
                clipped: &mut scratch.clipped,
                normals,
                world,
                positions,
                width: target.width,
                surface: &surface,
                lights: frame.lights(),
                viewer: &frame.viewer,
                tables,
                striation,
                wire,
            };
            triangles(geometry, target, frame, d, n, &vary, &mut batch, stats);
            batch.flush(target.color);
        }
    }
}

/// The per-vertex geometry the triangle loop reads, and the clipper it writes.
struct Geometry<'s> {
    clip: &'s [Vec4],
    codes: &'s [u8],
    screen: &'s [ScreenVertex],
    clipper: &'s mut Clipper,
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
fn orient(sv: [ScreenVertex; 3], target: &Target, frame: &Frame, closed: bool) -> Option<Oriented> {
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
trait SampleSink {
    type Face;

    /// The data of mesh triangle `t` (as stored, before orientation), rasterized with vertices
    /// 1 and 2 `swapped`, seen from behind when `back`.
    fn mesh_face(&mut self, t: [usize; 3], swapped: bool, back: bool) -> Self::Face;

    /// The data of one triangle of the clipped polygon of mesh triangle `t`, its vertices in
    /// rasterized order.
    fn clipped_face(&mut self, t: [usize; 3], fan: [&ClipVertex; 3], back: bool) -> Self::Face;

    fn sample(&mut self, face: &Self::Face, f: &Fragment, sv: &[ScreenVertex; 3], color: &mut [u8]);

    /// After each rasterized row, with the whole colour plane (see [`Shade::row_done`]).
    #[inline]
    fn row_done(&mut self, _color: &mut [u8]) {}

    /// Before a clipped polygon's faces are made, with the whole colour plane.
    #[inline]
    fn before_clipped(&mut self, _color: &mut [u8]) {}
}

/// Shades each sample as it comes with `shade`, from the triangle's `n` varyings (written per
/// vertex by `vary`) and its data from `face`; with `WIRE`, lays the wireframe of half-width
/// `half` over it. The overlay is a type parameter so that frames without it pay nothing per
/// sample (a run-time test there measured 7% of a flat frame).
struct Immediate<'v, V, F, S, const WIRE: bool> {
    n: usize,
    vary: &'v V,
    face: F,
    shade: S,
    half: f32,
}

impl<V, F, FaceData, S, const WIRE: bool> SampleSink for Immediate<'_, V, F, S, WIRE>
where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    F: Fn([usize; 3], bool) -> FaceData,
    FaceData: Copy,
    S: Fn(&FaceData, &Varyings, Weights) -> [u8; 4],
{
    type Face = (Varyings, FaceData);

    #[inline]
    fn mesh_face(&mut self, t: [usize; 3], swapped: bool, back: bool) -> Self::Face {
        let mut vs: Varyings = [[0.0; MAX_VARYINGS]; 3];
        let order = if swapped { [t[0], t[2], t[1]] } else { t };
        for k in 0..3 {
            (self.vary)(order[k], &mut vs[k]);
        }
        (vs, (self.face)(t, back))
    }

    #[inline]
    fn clipped_face(&mut self, t: [usize; 3], fan: [&ClipVertex; 3], back: bool) -> Self::Face {
        (fan.map(|v| v.varyings), (self.face)(t, back))
    }

    #[inline]
    fn sample(
        &mut self,
        (v, face): &Self::Face,
        f: &Fragment,
        sv: &[ScreenVertex; 3],
        color: &mut [u8],
    ) {
        let weights = if self.n > 0 {
            f.perspective(sv)
        } else {
            (0.0, 0.0)
        };
        let mut c = (self.shade)(face, v, weights);
        if WIRE {
            c = wire_over(c, f.edge_distance, self.half);
        }
        color.copy_from_slice(&c);
    }
}

/// The triangle loop with samples shaded as they come ([`Immediate`]).
#[allow(clippy::too_many_arguments)]
fn immediate<V, F, FaceData, S>(
    g: Geometry,
    target: &mut Target,
    frame: &Frame,
    d: &Drawable,
    n: usize,
    vary: V,
    face: F,
    shade: S,
    stats: &mut RenderStats,
) where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    F: Fn([usize; 3], bool) -> FaceData,
    FaceData: Copy,
    S: Fn(&FaceData, &Varyings, Weights) -> [u8; 4],
{
    match frame.wire_half_width {
        None => {
            let mut sink = Immediate::<V, F, S, false> {
                n,
                vary: &vary,
                face,
                shade,
                half: 0.0,
            };
            triangles(g, target, frame, d, n, &vary, &mut sink, stats);
        }
        Some(half) => {
            let mut sink = Immediate::<V, F, S, true> {
                n,
                vary: &vary,
                face,
                shade,
                half,
            };
            triangles(g, target, frame, d, n, &vary, &mut sink, stats);
        }
    }
}

/// Samples waiting in a [`PhongBatch`] before it lights them.
const PHONG_BATCH: usize = 64;

/// One Phong sample waiting to be lit: where it is, and the triangle and perspective-correct
/// weights to interpolate its normal and position from.
#[derive(Clone, Copy, Debug, Default)]
struct PendingSample {
    /// Index of the sample in the target.
    index: u32,
    /// The triangle's vertices in rasterized order: indices into the drawable's vertices, or
    /// from the drawable's vertex count on, into [`PhongBatch::clipped`].
    vertices: [u32; 3],
    weights: Weights,
    edge_distance: f32,
    flip: bool,
}

/// A vertex a clipper made: normal, world position and object position.
type ClippedVertex = [Vec3A; 3];

/// Room for the clipped vertices of a batch: a batch is written out before a clipped polygon
/// could overflow it, so it never grows.
const CLIPPED_ROOM: usize = 16 * 3 * (MAX_CLIPPED - 2);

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
    viewer: &'a Viewer,
    tables: &'a SrgbTables,
    striation: Option<Striation>,
    wire: Option<f32>,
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
        if self.striation.is_some() {
            self.flush_with::<true>(color)
        } else {
            self.flush_with::<false>(color)
        }
    }

    /// Lights and writes the queue; object positions are fetched only for `STRIPES`.
    fn flush_with<const STRIPES: bool>(&mut self, color: &mut [u8]) {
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
                self.viewer,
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
                let i = s.index as usize * 4;
                color[i..i + 4].copy_from_slice(&c);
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
    fn row_done(&mut self, color: &mut [u8]) {
        self.sink.row_done(color);
    }
}

/// Rasterizes one oriented triangle into `sink` (see [`Lazy`]).
#[inline]
fn fill_lazy<K: SampleSink>(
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
    fill_bounded(target, &o.sv, o.area, bounds, wire, lazy);
}

/// The triangle loop shared by the shading modes: reject, clip, project, cull, rasterize.
/// `vary` writes a vertex's `n` varyings for the clipper to interpolate; `sink` makes each
/// triangle's face data and colours its samples.
#[allow(clippy::too_many_arguments)]
fn triangles<V, K>(
    g: Geometry,
    target: &mut Target,
    frame: &Frame,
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
            fill_lazy(target, &o, wire, sink, face);
            stats.triangles_drawn += 1;
            continue;
        }
        stats.triangles_clipped += 1;
        let input = [0, 1, 2].map(|k| {
            let mut varyings = [0.0; MAX_VARYINGS];
            vary(t[k], &mut varyings);
            ClipVertex {
                clip: g.clip[t[k]],
                varyings,
            }
        });
        let polygon = g
            .clipper
            .clip([&input[0], &input[1], &input[2]], c[0] | c[1] | c[2], n);
        let vertices = polygon.vertices();
        sink.before_clipped(target.color);
        // Face data is per mesh triangle: every triangle of its polygon is seen from the side
        // the first one is.
        let mut back = None;
        for i in 1..vertices.len().saturating_sub(1) {
            let fan = [&vertices[0], &vertices[i], &vertices[i + 1]];
            let Some(o) = orient(fan.map(|v| frame.project(v.clip)), target, frame, d.closed)
            else {
                continue;
            };
            let order = if o.swapped {
                [fan[0], fan[2], fan[1]]
            } else {
                fan
            };
            let back = *back.get_or_insert(o.back);
            let face = Pending::Made(sink.clipped_face(t, order, back));
            fill_lazy(target, &o, wire, sink, face);
        }
        stats.triangles_drawn += back.is_some() as usize;
    }
}

/// Discs at the lights' positions in their colours (brightened to full scale so dim lights stay
/// visible), depth-tested against the scene.
fn draw_light_markers(
    target: &mut Target,
    frame: &Frame,
    settings: &RenderSettings,
    tables: &SrgbTables,
    factor: u32,
) {
    let radius = LIGHT_MARKER_RADIUS_PX * factor as f32;
    for light in settings.lights.iter().take(MAX_LIGHTS) {
        let clip = frame.view_proj * light.position.extend(1.0);
        // Behind the near plane, beyond the far one, or not a position at all.
        if outcodes(clip) & (0b11 | NOT_FINITE) != 0 {
            continue;
        }
        let (inv_w, w, h) = (1.0 / clip.w, target.width as i32, target.height as i32);
        let cx = (clip.x * inv_w * 0.5 + 0.5) * frame.width;
        let cy = (0.5 - clip.y * inv_w * 0.5) * frame.height;
        let z = clip.z * inv_w;
        let peak = light.colour.max_element();
        let fill = tables.encode_opaque(if peak > 0.0 {
            light.colour / peak
        } else {
            Vec3::ONE
        });
        let rim = [fill[0] / 3, fill[1] / 3, fill[2] / 3, 255];
        let (x0, x1) = (
            ((cx - radius).floor() as i32).max(0),
            ((cx + radius).ceil() as i32).min(w - 1),
        );
        let (y0, y1) = (
            ((cy - radius).floor() as i32).max(0),
            ((cy + radius).ceil() as i32).min(h - 1),
        );
        if x0 <= x1 && y0 <= y1 {
            target.written.include(Rect { x0, y0, x1, y1 });
        }
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
                let r = (dx * dx + dy * dy).sqrt();
                let i = (y * w + x) as usize;
                if r > radius || z > target.depth[i] {
                    continue;
                }
                target.depth[i] = z;
                let c = if r > radius - factor as f32 {
                    rim
                } else {
                    fill
                };
                target.color[i * 4..i * 4 + 4].copy_from_slice(&c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The four-at-a-time vertex stage gives every vertex the clip position, outcodes and screen
    /// position the one-vertex operations give it, bit for bit, inside the frustum or not.
    #[test]
    fn vertex_stage_in_lanes_matches_one_vertex_at_a_time() {
        let camera = Camera {
            distance: 2.0,
            ..Camera::default()
        };
        let frame = frame_constants(&camera, &RenderSettings::default(), 640, 360, 1);
        let mut state = 0x2545_f491_u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32 - 0.5
        };
        // Quads of vertices in view (which take the lanes), beside it, behind the eye or
        // beyond the far plane, a few that are not positions at all, and mixed quads; 4001 of
        // them, so the last quad is short.
        let mut world: Vec<Vec3> = (0..4001)
            .map(|i| {
                let spread = [1.0, 1.0, 1.0, 8.0, 500.0][(i / 4 + i / 1000) % 5];
                Vec3::new(next(), next(), next()) * spread
            })
            .collect();
        world[7] = Vec3::new(f32::NAN, 0.0, 0.0);
        world[13] = Vec3::new(0.0, f32::INFINITY, 0.0);
        let (mut clip, mut codes, mut screen) = (Vec::new(), Vec::new(), Vec::new());
        vertex_stage(&world, &frame, &mut clip, &mut codes, &mut screen);
        assert_eq!((clip.len(), codes.len(), screen.len()), (4001, 4001, 4001));
        let bits = |v: &ScreenVertex| (v.x, v.y, v.z.to_bits(), v.inv_w.to_bits());
        let mut inside = 0;
        for (i, w) in world.iter().enumerate() {
            let c = frame.view_proj * w.extend(1.0);
            let code = outcodes(c);
            assert_eq!(
                clip[i].to_array().map(f32::to_bits),
                c.to_array().map(f32::to_bits)
            );
            assert_eq!(codes[i], code, "vertex {i} at {w}");
            let expected = if code == 0 {
                inside += 1;
                frame.project(c)
            } else {
                ScreenVertex::default()
            };
            assert_eq!(bits(&screen[i]), bits(&expected), "vertex {i} at {w}");
        }
        assert!(inside > 2000 && inside < 3900, "{inside} of 4001 inside");
        // Both paths ran: quads wholly inside (lanes) and quads partly outside (one by one).
        let quads = codes.chunks_exact(4);
        let whole = quads.clone().filter(|q| q.iter().all(|&c| c == 0)).count();
        let mixed = quads.filter(|q| q.contains(&0) && q.iter().any(|&c| c != 0));
        assert!(
            whole > 300 && mixed.count() > 10,
            "{whole} quads wholly inside"
        );
    }
}
