//! The vertex stage: every vertex of a drawable transformed and projected once per frame (world
//! position, clip position, outcodes, screen position and, for smooth shading, an area-weighted
//! normal), and the constants every triangle of the frame shares.
//!
//! Vertices inside every clip plane, almost all of them, are projected here rather than once
//! per triangle; the others are only ever used through the clipper. Four vertices go through at
//! a time: when all four are inside, which is almost always, the outcodes' inside test and the
//! projection run in SIMD lanes, with the same operations lane for lane as one vertex at a time,
//! so the same bits.

use glam::{Mat3, Mat4, Vec3, Vec3A, Vec4};

use crate::camera::{ndc_to_pixel, Camera, Projection};
use crate::clip::{outcodes, GUARD_BAND};
use crate::fixed::{FDot8, SUBPIXEL_ONE};
use crate::raster::ScreenVertex;
use crate::shade::{Eye, PreparedLights};
use crate::simd::{F32x4, I32x4};

use super::overlay::WIRE_HALF_WIDTH_PX;
use super::{GeometryKey, RenderSettings, Rows};

/// What every triangle of a frame shares.
pub(super) struct FrameConstants {
    pub view_proj: Mat4,
    pub model: Mat4,
    pub model_is_identity: bool,
    pub normal_matrix: Mat3,
    pub mirrored: bool,
    /// The whole image's size in samples, which the projection maps onto.
    pub width: f32,
    pub height: f32,
    /// The first sample row the target holds, as an FDot8 offset subtracted from every
    /// projected y: a whole number of samples, so that coverage, depth and every interpolated
    /// value in a band are those of the whole image's rows, bit for bit.
    pub row_offset: i32,
    /// The first sample row the target holds.
    pub first_row: u32,
    pub eye: Eye,
    pub lights: PreparedLights,
    pub ambient: f32,
    pub wire_half_width: Option<f32>,
    pub striation: bool,
}

impl FrameConstants {
    pub fn lights(&self) -> &PreparedLights {
        &self.lights
    }

    /// [`FrameConstants::project`] of four clip positions given by their x, y, z and w lanes: the same
    /// operations lane for lane, so the same bits.
    #[inline]
    pub fn project4(&self, [x, y, z, w]: [F32x4; 4]) -> [ScreenVertex; 4] {
        let half = F32x4::splat(0.5);
        let inv_w = F32x4::splat(1.0) / w;
        let sx = (x * inv_w * half + half) * F32x4::splat(self.width);
        let sy = (half - y * inv_w * half) * F32x4::splat(self.height);
        let fixed = |v: F32x4| F32x4::from_bits(FDot8::from_f32x4(v));
        let band = I32x4::from_array([self.row_offset.wrapping_neg(); 4]);
        let fy = F32x4::from_bits(FDot8::from_f32x4(sy) + band);
        F32x4::transpose4([fixed(sx), fy, z * inv_w, inv_w]).map(|v| {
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
    pub fn project(&self, clip: Vec4) -> ScreenVertex {
        let inv_w = 1.0 / clip.w;
        let (x, y) = ndc_to_pixel(clip.x * inv_w, clip.y * inv_w, self.width, self.height);
        ScreenVertex {
            x: FDot8::from_f32(x),
            y: FDot8(FDot8::from_f32(y).0 - self.row_offset),
            z: clip.z * inv_w,
            inv_w,
        }
    }
}

/// What every triangle of a frame shares, for a target of `width` samples and the image's rows
/// `rows` (in pixels; `factor` samples a pixel each way).
pub(super) fn frame_constants(
    camera: &Camera,
    settings: &RenderSettings,
    width: u32,
    rows: Rows,
    factor: u32,
) -> FrameConstants {
    let height = rows.of * factor;
    let first_row = rows.first * factor;
    let view_proj = camera.view_projection(width as f32 / height as f32);
    let eye = match camera.projection {
        Projection::Perspective => Eye::At(camera.eye()),
        Projection::Orthographic { .. } => {
            Eye::Direction((camera.eye() - camera.target).normalize_or(Vec3::Z))
        }
    };
    let linear = Mat3::from_mat4(settings.model);
    FrameConstants {
        view_proj,
        model: settings.model,
        model_is_identity: settings.model == Mat4::IDENTITY,
        normal_matrix: linear.inverse().transpose(),
        mirrored: linear.determinant() < 0.0,
        width: width as f32,
        height: height as f32,
        row_offset: first_row as i32 * SUBPIXEL_ONE,
        first_row,
        eye,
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
pub(super) fn vertex_stage(
    world: &[Vec3],
    frame: &FrameConstants,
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

/// The drawable's positions in world space: its own under the identity model transform (the
/// usual case), else transformed into `world`.
pub(super) fn world_positions<'a>(
    positions: &'a [Vec3],
    frame: &FrameConstants,
    world: &'a mut Vec<Vec3>,
) -> &'a [Vec3] {
    if frame.model_is_identity {
        return positions;
    }
    world.clear();
    world.extend(positions.iter().map(|&p| frame.model.transform_point3(p)));
    world
}

/// Unit world-space vertex normals for smooth shading, from the object-space mesh: from
/// `cache` where the drawable names its `geometry` (with a part number the cache keeps),
/// computed into `normals` otherwise.
pub(super) fn world_normals<'a>(
    mesh: (&[Vec3], &[[u32; 3]]),
    geometry: Option<GeometryKey>,
    cache: &'a mut NormalCache,
    frame: &FrameConstants,
    normals: &'a mut Vec<Vec3A>,
) -> &'a [Vec3A] {
    match geometry.filter(|&(_, part, _)| part < CACHED_PARTS) {
        Some(key) => cache.normals(key, mesh, frame),
        None => {
            unit_normals(mesh, frame, normals);
            normals
        }
    }
}

/// The area-weighted normals of a mesh's vertices, turned into world space and made unit.
fn unit_normals(
    (positions, triangles): (&[Vec3], &[[u32; 3]]),
    frame: &FrameConstants,
    normals: &mut Vec<Vec3A>,
) {
    vertex_normals(positions, triangles, normals);
    for n in normals {
        let world_normal = if frame.model_is_identity {
            *n
        } else {
            frame.normal_matrix * *n
        };
        *n = world_normal.normalize_or_zero();
    }
}

/// The world-space unit vertex normals of the drawables of the last frames, one entry for each
/// part a [`GeometryKey`] numbers, with the key and the model transform they were made for.
/// They depend on nothing else, so while the view moves and the pose does not (orbiting, and
/// the antialiased still after a preview) a frame does not compute them again; and the
/// renderer of each band of the page computes them once a pose rather than once a frame.
#[derive(Debug, Default)]
pub(super) struct NormalCache {
    entries: Vec<CachedNormals>,
}

/// Parts a [`NormalCache`] keeps normals for, by their number in a [`GeometryKey`]: as many as
/// a u16 part number tells apart. A drawable numbered beyond has its normals computed each frame.
const CACHED_PARTS: u32 = 1 << 16;

#[derive(Debug, Default)]
struct CachedNormals {
    /// The geometry and the bits of the normal matrix (`None`: the identity) they are for.
    key: Option<(GeometryKey, Option<[u32; 9]>)>,
    normals: Vec<Vec3A>,
}

impl NormalCache {
    /// The normals of the geometry `key` names (that of `mesh`; its part below
    /// [`CACHED_PARTS`]) in `frame`'s world, computed into its entry when they are new.
    pub fn normals(
        &mut self,
        key: GeometryKey,
        mesh: (&[Vec3], &[[u32; 3]]),
        frame: &FrameConstants,
    ) -> &[Vec3A] {
        let part = key.1;
        let turned = (!frame.model_is_identity)
            .then(|| frame.normal_matrix.to_cols_array().map(f32::to_bits));
        let key = Some((key, turned));
        if self.entries.len() <= part as usize {
            self.entries
                .resize_with(part as usize + 1, CachedNormals::default);
        }
        let entry = &mut self.entries[part as usize];
        // A key is the caller's promise; one broken by a mesh of another size only costs a
        // recomputation, never a normal missing for a vertex.
        if entry.key != key || entry.normals.len() != mesh.0.len() {
            unit_normals(mesh, frame, &mut entry.normals);
            entry.key = key;
        }
        &entry.normals
    }

    pub fn bytes(&self) -> usize {
        (self.entries.iter())
            .map(|e| e.normals.capacity() * std::mem::size_of::<Vec3A>())
            .sum::<usize>()
            + self.entries.capacity() * std::mem::size_of::<CachedNormals>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    /// The four-at-a-time vertex stage gives every vertex the clip position, outcodes and screen
    /// position the one-vertex operations give it, bit for bit, inside the frustum or not.
    #[test]
    fn vertex_stage_in_lanes_matches_one_vertex_at_a_time() {
        let camera = Camera {
            distance: 2.0,
            ..Camera::default()
        };
        let rows = Rows { first: 0, of: 360 };
        let frame = frame_constants(&camera, &RenderSettings::default(), 640, rows, 1);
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
