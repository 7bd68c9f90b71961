//! Detail that follows the screen (`detail=auto`, the default): every ellipsoid, tendon and tube
//! (cylinder bellies, bones) is drawn at the coarsest of its tessellations that still looks like
//! its finest one at its size on screen, up to the depth it was built at, so a far or small part
//! does not cost 12·4^7 triangles smaller than a pixel.
//!
//! A part built at depth D keeps, beside its triangles, those of its shallower levels over the
//! same vertices ([`Levels`]: a sphere's every shallower depth, a tube's every pair of shallower
//! depths along and around; `Mesh::unit_sphere_levels`, `Tube::coarser`): the rig poses it
//! once, at D, and choosing a level costs only a pass over its positions for their bounding
//! box. What "looks like" means depends on the shading:
//!
//! - **Phong** lights every pixel from an interpolated normal, so a coarser level changes the
//!   image only where its surface lies elsewhere: at the silhouette and where parts cross. Each
//!   level carries a bound on how far its surface lies from the part's finest surface
//!   ([`LevelErrors`]: for an ellipsoid, from the true ellipsoid; for a tube, computed from its
//!   rings as it is posed), and the coarsest level whose bound spans at most [`ERROR_PIXELS`]
//!   seen from the part's nearest point is drawn. Silhouettes then stay within half a pixel of
//!   the finest level's, as at depth 5 close up (a belly whose bounding sphere is 400 pixels in
//!   radius lies within 0.4 pixel of its ellipsoid there). A tendon bent round a wrapping
//!   surface is no linear image of the sphere and has no bound: it goes by its edges.
//! - **Flat and Gouraud** shading light a face or a vertex, so the size of the triangles on
//!   screen is what shows: the coarsest level whose edges span at most [`EDGE_PIXELS`] is
//!   drawn. A level-d unit sphere or tube has no edge longer than 2√2·2^−d times the radius of
//!   its bounding sphere (the diagonal of a quad at a cube face's centre; the tests hold spheres
//!   and every part of the presets to it, relaxed and contracted), so the bound, seen from the
//!   sphere's nearest point, keeps every edge within [`EDGE_PIXELS`].
//!
//! The difference is large for long bellies, whose edges along them are several times those
//! around: a belly whose bounding sphere is 90 pixels in radius has, at depth 5, edges of up to
//! 8 pixels along it and about 2 around, and lies within 0.09 pixel of its ellipsoid; Phong
//! draws it at depth 4, a quarter of the triangles, within 0.35 pixel. A tube's levels keep its
//! sections at one depth and its vertices around at another, no deeper ([`Levels`]): a bone
//! needs every section where its ends swell, and a quarter or an eighth of its vertices around.
//! (The arm on a laptop's retina canvas: 49,104 of its 214,272 triangles, for the same image;
//! 84,384 when a tube's two depths were one.)
//!
//! With `detail=fixed` every part is drawn at its depth, as the benchmark scenarios are.

use std::sync::Arc;

use glam::{Mat4, Vec3};

use crate::camera::{Camera, Projection};
use crate::mesh::bounds_of;

/// The farthest a Phong-shaded part's drawn surface may lie from its finest surface, in pixels
/// of the image, before a finer level is drawn.
pub const ERROR_PIXELS: f32 = 0.5;

/// The longest an edge of a flat- or Gouraud-shaded part may span on screen, in pixels of the
/// image, before a finer level is drawn: a few pixels, where Gouraud's highlights and the
/// silhouette are as smooth as at any finer level.
pub const EDGE_PIXELS: f32 = 4.0;

/// How deep the bellies are tessellated, as the link names it (`detail=auto` or `fixed`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Detail {
    /// Each part at the coarsest level that looks like its finest one on screen, up to the depth.
    #[default]
    Auto,
    /// Every part at the depth.
    Fixed,
}

/// The longest an edge of a level-`level` part can be, as a multiple of the radius of its
/// bounding sphere: 2√2·2^−level.
pub fn edge_bound(level: u32) -> f32 {
    std::f32::consts::SQRT_2 * 2f32.powi(1 - level as i32)
}

/// The first of a part's shallower levels, of `depths` ([`Levels::depths`]), whose edges span
/// at most [`EDGE_PIXELS`] where the part's bounding sphere has a radius of `radius_px` pixels;
/// the finest (`depths.len()`) where none does, or for a radius that is not finite.
pub fn level_for(radius_px: f32, depths: &[u32]) -> u32 {
    (depths.iter())
        .position(|&d| edge_bound(d) * radius_px <= EDGE_PIXELS)
        .unwrap_or(depths.len()) as u32
}

/// A part's shallower levels of detail, over its vertices: each one's triangles and the depth
/// whose [`edge_bound`] its edges keep within, in the order the level choice tries them, fewest
/// triangles first (the finest level, the part's own triangles, is not among them). Shared by
/// every part of one topology.
///
/// A subdivided sphere's level d is the sphere of depth d. A tube's levels keep its sections
/// along at one depth and its vertices around at another, no deeper (`Tube::levels`): a long
/// tube's vertices around are several times closer than its sections, so a bone with knobbed
/// ends keeps every section and a few vertices around. Such a level's edges are those of the
/// shallower depth's tube, or shorter.
#[derive(Debug, Default, PartialEq)]
pub struct Levels {
    triangles: Vec<Vec<[u32; 3]>>,
    depths: Vec<u32>,
    /// How many vertices each level's triangles reach: one past their greatest index.
    reaches: Vec<usize>,
    /// The depth of the finest level.
    depth: u32,
}

impl Levels {
    /// Levels of the depths their numbers say, 0 first, below a finest level of the next
    /// depth: a subdivided sphere's.
    pub fn by_depth(triangles: Vec<Vec<[u32; 3]>>) -> Levels {
        let depth = triangles.len() as u32;
        Levels::new(triangles.into_iter().zip(0..), depth)
    }

    /// Levels of the triangles and depths given, in the order the level choice is to try them,
    /// below a finest level of `depth`.
    pub fn new(levels: impl IntoIterator<Item = (Vec<[u32; 3]>, u32)>, depth: u32) -> Levels {
        let (triangles, depths): (Vec<_>, _) = levels.into_iter().unzip();
        let reaches = triangles.iter().map(|t| reach(t)).collect();
        Levels {
            triangles,
            depths,
            reaches,
            depth,
        }
    }

    /// How many there are: the number of the part's finest level.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether there are none: the part has one level.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Level `level`'s triangles; `None` beyond the shallower levels.
    pub fn triangles(&self, level: u32) -> Option<&[[u32; 3]]> {
        self.triangles.get(level as usize).map(Vec::as_slice)
    }

    /// Every level's triangles, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[[u32; 3]]> {
        self.triangles.iter().map(Vec::as_slice)
    }

    /// Each level's depth, whose [`edge_bound`] its edges keep within.
    pub fn depths(&self) -> &[u32] {
        &self.depths
    }

    /// How many vertices each level's triangles reach (one past their greatest index): a
    /// frame drawing the level transforms those.
    pub fn reaches(&self) -> &[usize] {
        &self.reaches
    }

    /// The depth of the finest level, which is not among them.
    pub fn depth(&self) -> u32 {
        self.depth
    }
}

/// How many vertices `triangles` reach: one past their greatest index, 0 for none.
pub fn reach(triangles: &[[u32; 3]]) -> usize {
    (triangles.iter().flatten().max()).map_or(0, |&i| i as usize + 1)
}

/// The centre and radius of the sphere about the bounding box of `positions`; `None` for none
/// or for positions that are not finite.
pub fn bounding_sphere(positions: &[Vec3]) -> Option<(Vec3, f32)> {
    let (lo, hi) = bounds_of(positions)?;
    let (centre, radius) = ((lo + hi) * 0.5, (hi - lo).length() * 0.5);
    (centre.is_finite() && radius.is_finite()).then_some((centre, radius))
}

/// How far the surface of each of a part's levels may lie from the part's finest surface: what
/// Phong shading chooses a level by.
#[derive(Debug, Default, PartialEq)]
pub enum LevelErrors {
    /// Not known (a mesh has one level): levels are chosen by their edges.
    #[default]
    Unknown,
    /// Level by level, as a multiple of the radius of the part's bounding sphere: a linear image
    /// of the unit sphere (ellipsoid bellies, tendons), whose levels' errors are
    /// [`sphere_errors`].
    Relative(Arc<[f32]>),
    /// Level by level, in metres: a tube, whose errors come from its posed rings.
    Absolute(Vec<f32>),
}

impl LevelErrors {
    /// The bound for `level` of a part whose bounding sphere has radius `radius`; `None` where
    /// it is not known.
    pub fn at(&self, level: u32, radius: f32) -> Option<f32> {
        match self {
            LevelErrors::Unknown => None,
            LevelErrors::Relative(e) => e.get(level as usize).map(|e| e * radius),
            LevelErrors::Absolute(e) => e.get(level as usize).copied(),
        }
    }

    /// Level by level the larger of this and `other`'s bounds, in place: the bound of any
    /// blend of the two parts (a blend of two tubes' rings is the blend of their rings, and
    /// each bound is convex in them; two linear images of the sphere blend into one). `Unknown`
    /// unless both are of one kind and length.
    pub fn keep_larger(&mut self, other: &LevelErrors) {
        match (&mut *self, other) {
            (LevelErrors::Absolute(a), LevelErrors::Absolute(b)) if a.len() == b.len() => {
                for (x, y) in a.iter_mut().zip(b) {
                    *x = x.max(*y);
                }
            }
            // One template's errors.
            (LevelErrors::Relative(a), LevelErrors::Relative(b)) if a == b => {}
            _ => *self = LevelErrors::Unknown,
        }
    }
}

impl Clone for LevelErrors {
    fn clone(&self) -> LevelErrors {
        match self {
            LevelErrors::Unknown => LevelErrors::Unknown,
            LevelErrors::Relative(e) => LevelErrors::Relative(e.clone()),
            LevelErrors::Absolute(e) => LevelErrors::Absolute(e.clone()),
        }
    }

    /// Reuses the buffer of a tube's errors: posing allocates nothing after the first frame.
    fn clone_from(&mut self, source: &LevelErrors) {
        match (&mut *self, source) {
            (LevelErrors::Absolute(a), LevelErrors::Absolute(b)) => a.clone_from(b),
            _ => *self = source.clone(),
        }
    }
}

/// For a unit sphere meshed at each level (`levels`, over `positions` on the sphere), how far
/// the level's surface lies from the sphere at most: one less the distance from the centre to
/// its nearest triangle. A linear image of the sphere by a map that stretches no length more
/// than `s` lies within `s` times that of the image of the sphere, and for the bellies' and
/// tendons' maps (a rotation of the semi-axes) `s` is the longest semi-axis, which the radius
/// of the bounding sphere bounds (the mesh has a vertex at each end of each axis).
pub fn sphere_errors<'a>(
    positions: &[Vec3],
    levels: impl IntoIterator<Item = &'a [[u32; 3]]>,
) -> Arc<[f32]> {
    levels
        .into_iter()
        .map(|triangles| {
            let nearest = triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| positions[i as usize]);
                    closest_on_triangle(Vec3::ZERO, a, b, c).length()
                })
                .fold(1.0, f32::min);
            1.0 - nearest
        })
        .collect()
}

/// The point of triangle `a b c` nearest `p` (Ericson, *Real-Time Collision Detection*, 5.1.5).
pub fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// The first level before `finest` whose error bound (`error(level)`, in pixels) is at most
/// [`ERROR_PIXELS`], the levels tried in order ([`Levels`]: fewest triangles first); `finest`
/// where none is, or where the bound is not finite.
pub fn level_for_error(finest: u32, error: impl Fn(u32) -> Option<f32>) -> u32 {
    (0..finest)
        .find(|&d| error(d).is_some_and(|e| e <= ERROR_PIXELS))
        .unwrap_or(finest)
}

/// How large object-space lengths look in an image: the camera, the model transform and the
/// image's height in pixels.
#[derive(Clone, Copy, Debug)]
pub struct ScreenScale {
    /// Object space to view space (the eye at the origin looking along −z).
    to_view: Mat4,
    /// The most the model transform stretches a length.
    stretch: f32,
    /// Perspective: pixels per metre at one metre from the eye; orthographic: pixels per metre.
    pixels: f32,
    /// The nearest a point can be and still be drawn, for a perspective view.
    near: Option<f32>,
    /// Levels are chosen by their error bounds where the parts have them (Phong shading),
    /// otherwise by their edges.
    by_error: bool,
}

impl ScreenScale {
    /// The scale of `camera`'s view of a model placed by `model`, in an image `image_height`
    /// pixels tall, choosing levels by their error bounds where `by_error` (Phong shading).
    pub fn new(camera: &Camera, model: Mat4, image_height: f32, by_error: bool) -> ScreenScale {
        let stretch = [model.x_axis, model.y_axis, model.z_axis]
            .iter()
            .map(|axis| axis.truncate().length())
            .fold(0.0, f32::max);
        let (pixels, near) = match camera.projection {
            Projection::Perspective => (
                image_height / (2.0 * (camera.fov_y * 0.5).tan()),
                Some(camera.near()),
            ),
            Projection::Orthographic { height } => (image_height / height, None),
        };
        ScreenScale {
            to_view: camera.view() * model,
            stretch,
            pixels,
            near,
            by_error,
        }
    }

    /// The radius in pixels that a sphere of `radius` about `centre` (object space) spans,
    /// seen from its point nearest the eye; infinite where it reaches the near plane.
    pub fn radius_px(&self, centre: Vec3, radius: f32) -> f32 {
        let radius = radius * self.stretch;
        match self.near {
            None => radius * self.pixels,
            Some(near) => {
                let nearest = -self.to_view.transform_point3(centre).z - radius;
                if nearest > near {
                    radius * self.pixels / nearest
                } else {
                    f32::INFINITY
                }
            }
        }
    }

    /// The level to draw of a part whose vertices are `positions`, whose shallower levels are
    /// `levels` (the finest is `levels.len()`), and whose levels lie within `errors` of its
    /// finest surface.
    pub fn level(&self, positions: &[Vec3], levels: &Levels, errors: &LevelErrors) -> u32 {
        let finest = levels.len() as u32;
        let Some((centre, radius)) = bounding_sphere(positions).filter(|_| finest > 0) else {
            return finest;
        };
        let radius_px = self.radius_px(centre, radius);
        if !self.by_error || *errors == LevelErrors::Unknown || radius <= 0.0 {
            return level_for(radius_px, levels.depths());
        }
        // Pixels a metre at the sphere's nearest point.
        let scale = radius_px / radius;
        level_for_error(finest, |d| errors.at(d, radius).map(|e| e * scale))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{longest_edge, Mesh};

    #[test]
    fn a_spheres_edges_keep_within_the_bound_at_every_level() {
        let (mesh, coarser) = Mesh::unit_sphere_levels(crate::limits::MAX_DEPTH);
        let levels = coarser.iter().chain(std::iter::once(&mesh.triangles));
        for (d, triangles) in levels.enumerate() {
            let longest = longest_edge(&mesh.positions, triangles);
            // Tight from depth 3 on: within 3% of the bound.
            assert_tight(d, longest, edge_bound(d as u32), 1.0, 0.97);
        }
    }

    /// `value` at depth `d` is within `slack` times `bound`, and from depth 3 on more than
    /// `tight` times it.
    fn assert_tight(d: usize, value: f32, bound: f32, slack: f32, tight: f32) {
        assert!(
            value > 0.0 && value <= slack * bound,
            "depth {d}: {value} against {bound}"
        );
        assert!(
            d < 3 || value > tight * bound,
            "depth {d}: {value} well within {bound}"
        );
    }

    #[test]
    fn a_spheres_level_d_lies_within_4_to_the_minus_d_of_it() {
        let (mesh, coarser) = Mesh::unit_sphere_levels(crate::limits::MAX_DEPTH);
        let levels = coarser.iter().map(Vec::as_slice);
        let errors = sphere_errors(&mesh.positions, levels.chain([mesh.triangles.as_slice()]));
        assert_eq!(errors.len() as u32, crate::limits::MAX_DEPTH + 1);
        for (d, &e) in errors.iter().enumerate() {
            // A level-d triangle's circumradius is at most half its longest edge, 2√2·2^−d, so
            // the sagitta is about (√2·2^−d)²/2 = 4^−d.
            // Within f32 rounding of it, and tight from depth 3 on.
            assert_tight(d, e, 0.25f32.powi(d as i32), 1.002, 0.9);
        }
    }

    #[test]
    fn the_nearest_point_of_a_triangle_is_found_in_every_region() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let near = |p: Vec3| closest_on_triangle(p, a, b, c);
        // Over the face, off each vertex, off each edge.
        assert_eq!(near(Vec3::new(0.25, 0.25, 3.0)), Vec3::new(0.25, 0.25, 0.0));
        assert_eq!(near(Vec3::new(-1.0, -1.0, 1.0)), a);
        assert_eq!(near(Vec3::new(2.0, -0.5, 0.0)), b);
        assert_eq!(near(Vec3::new(-0.5, 2.0, 0.0)), c);
        assert_eq!(near(Vec3::new(0.5, -1.0, 0.0)), Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(near(Vec3::new(-1.0, 0.5, 0.0)), Vec3::new(0.0, 0.5, 0.0));
        assert!((near(Vec3::new(1.0, 1.0, -2.0)) - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    }

    #[test]
    fn the_level_by_error_is_the_coarsest_within_half_a_pixel() {
        let errors = |d: u32| Some(4f32.powi(-(d as i32)) * 100.0);
        // 100·4^−d ≤ 0.5 from d = 4 (0.39).
        assert_eq!(level_for_error(7, errors), 4);
        assert_eq!(level_for_error(3, errors), 3);
        assert_eq!(level_for_error(7, |_| None), 7);
        assert_eq!(level_for_error(7, |_| Some(f32::NAN)), 7);
        assert_eq!(level_for_error(7, |_| Some(0.0)), 0);
    }

    #[test]
    fn level_errors_scale_with_the_part_and_blend_to_the_larger() {
        let relative = LevelErrors::Relative(vec![0.5, 0.1, 0.0].into());
        assert_eq!(relative.at(1, 2.0), Some(0.2));
        assert_eq!(relative.at(3, 2.0), None);
        assert_eq!(LevelErrors::Unknown.at(0, 1.0), None);
        let larger = |a: &LevelErrors, b: &LevelErrors| {
            let mut a = a.clone();
            a.keep_larger(b);
            a
        };
        let (a, b) = (
            LevelErrors::Absolute(vec![0.3, 0.1, 0.0]),
            LevelErrors::Absolute(vec![0.2, 0.2, 0.0]),
        );
        assert_eq!(larger(&a, &b), LevelErrors::Absolute(vec![0.3, 0.2, 0.0]));
        assert_eq!(larger(&relative, &relative), relative);
        assert_eq!(larger(&a, &relative), LevelErrors::Unknown);
        assert_eq!(
            larger(&a, &LevelErrors::Absolute(vec![0.0])),
            LevelErrors::Unknown
        );
    }

    #[test]
    fn the_level_is_the_coarsest_whose_edges_span_a_few_pixels() {
        let depths = |finest: u32| (0..finest).collect::<Vec<_>>();
        let level_for = |r: f32, finest: u32| level_for(r, &depths(finest));
        assert_eq!(level_for(f32::INFINITY, 5), 5);
        assert_eq!(level_for(f32::NAN, 5), 5);
        assert_eq!(level_for(0.0, 5), 0);
        assert_eq!(level_for(1.0, 5), 0);
        assert_eq!(level_for(2.0, 5), 1);
        // At depth d an edge spans at most 2√2·2^−d · r pixels.
        assert_eq!(level_for(45.0, 7), 5);
        assert_eq!(level_for(46.0, 7), 6);
        assert_eq!(level_for(1000.0, 5), 5);
        for r in [3.0, 17.0, 100.0, 900.0] {
            let d = level_for(r, 20);
            assert!(
                edge_bound(d) * r <= EDGE_PIXELS,
                "radius {r}: level {d} too coarse"
            );
            assert!(
                d == 0 || edge_bound(d - 1) * r > EDGE_PIXELS,
                "radius {r}: level {d} finer than needed"
            );
        }
    }

    #[test]
    fn a_sphere_looks_as_large_as_the_camera_makes_it() {
        let camera = Camera {
            distance: 1.0,
            fov_y: 90f32.to_radians(),
            ..Camera::default()
        };
        // 1080 rows over a field of view of 90°: 540 pixels a metre at 1 m.
        let scale = ScreenScale::new(&camera, Mat4::IDENTITY, 1080.0, false);
        let r = scale.radius_px(Vec3::ZERO, 0.1);
        assert!((r - 0.1 * 540.0 / 0.9).abs() < 1e-2, "{r}");
        // Twice as far, about half as large; moved and turned by the model, the same.
        let far = scale.radius_px(Vec3::new(0.0, 0.0, -1.0), 0.1);
        assert!((far - 0.1 * 540.0 / 1.9).abs() < 1e-2, "{far}");
        let turned = Mat4::from_rotation_translation(
            glam::Quat::from_rotation_y(1.0),
            Vec3::new(0.0, 0.0, -1.0),
        );
        let moved = ScreenScale::new(&camera, turned, 1080.0, false).radius_px(Vec3::ZERO, 0.1);
        assert!((moved - far).abs() < 1e-2, "{moved} against {far}");
        // Reaching the near plane, or the eye: as fine as the part goes.
        assert_eq!(scale.radius_px(Vec3::ZERO, 0.99), f32::INFINITY);
        let ortho = Camera {
            projection: Projection::Orthographic { height: 2.0 },
            ..camera
        };
        let flat = ScreenScale::new(&ortho, Mat4::IDENTITY, 1080.0, false);
        assert!((flat.radius_px(Vec3::new(0.0, 0.0, -5.0), 0.1) - 54.0).abs() < 1e-3);
    }
}
