//! Detail that follows the screen (`detail=auto`, the default): every ellipsoid, tendon and tube
//! (cylinder bellies, bones) is drawn at the coarsest of its tessellations whose edges span at
//! most [`EDGE_PIXELS`] pixels of the image, up to the depth it was built at, so a far or small
//! part does not cost 12·4^7 triangles smaller than a pixel.
//!
//! A part built at depth D keeps, beside its triangles, those of every shallower depth over the
//! same vertices (`Mesh::unit_sphere_levels`, `Tube::coarser`): the rig poses it once, at D,
//! and choosing a level costs only a pass over its positions for their bounding box. A level-d
//! unit sphere or tube has no edge longer than 2√2·2^−d times the radius of its bounding
//! sphere (the diagonal of a quad at a cube face's centre; the tests hold spheres and every part
//! of the presets to it, relaxed and contracted), so the bound, seen from the sphere's nearest
//! point, keeps every edge within [`EDGE_PIXELS`]. A belly up close stays at the chosen depth:
//! at depth 5, any part whose bounding sphere is more than 45 pixels in radius, so close-up
//! silhouettes are today's.
//!
//! With `detail=fixed` every part is drawn at its depth, as the benchmark scenarios are.

use glam::{Mat4, Vec3};

use crate::camera::{Camera, Projection};
use crate::mesh::bounds_of;

/// The longest an edge of a part may span on screen, in pixels of the image, before a finer
/// level is drawn: a few pixels, where Gouraud's highlights and the silhouette are as smooth as
/// at any finer level.
pub const EDGE_PIXELS: f32 = 4.0;

/// How deep the bellies are tessellated, as the link names it (`detail=auto` or `fixed`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Detail {
    /// Each part at the coarsest level whose edges span at most [`EDGE_PIXELS`], up to the depth.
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

/// The coarsest level up to `finest` whose edges span at most [`EDGE_PIXELS`] where the part's
/// bounding sphere has a radius of `radius_px` pixels; `finest` for a radius that is not finite.
pub fn level_for(radius_px: f32, finest: u32) -> u32 {
    (0..finest)
        .find(|&d| edge_bound(d) * radius_px <= EDGE_PIXELS)
        .unwrap_or(finest)
}

/// The centre and radius of the sphere about the bounding box of `positions`; `None` for none
/// or for positions that are not finite.
pub fn bounding_sphere(positions: &[Vec3]) -> Option<(Vec3, f32)> {
    let (lo, hi) = bounds_of(positions)?;
    let (centre, radius) = ((lo + hi) * 0.5, (hi - lo).length() * 0.5);
    (centre.is_finite() && radius.is_finite()).then_some((centre, radius))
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
}

impl ScreenScale {
    /// The scale of `camera`'s view of a model placed by `model`, in an image `image_height` pixels tall.
    pub fn new(camera: &Camera, model: Mat4, image_height: f32) -> ScreenScale {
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

    /// The level to draw a part of `finest` levels whose vertices are `positions`.
    pub fn level(&self, positions: &[Vec3], finest: u32) -> u32 {
        match bounding_sphere(positions) {
            Some((centre, radius)) if finest > 0 => {
                level_for(self.radius_px(centre, radius), finest)
            }
            _ => finest,
        }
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
            let bound = edge_bound(d as u32);
            assert!(
                longest <= bound,
                "depth {d}: an edge of {longest} > {bound}"
            );
            // Tight from depth 3 on: within 3% of the bound.
            assert!(
                d < 3 || longest > 0.97 * bound,
                "depth {d}: {longest} is well within {bound}"
            );
        }
    }

    #[test]
    fn the_level_is_the_coarsest_whose_edges_span_a_few_pixels() {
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
        let scale = ScreenScale::new(&camera, Mat4::IDENTITY, 1080.0);
        let r = scale.radius_px(Vec3::ZERO, 0.1);
        assert!((r - 0.1 * 540.0 / 0.9).abs() < 1e-2, "{r}");
        // Twice as far, about half as large; moved and turned by the model, the same.
        let far = scale.radius_px(Vec3::new(0.0, 0.0, -1.0), 0.1);
        assert!((far - 0.1 * 540.0 / 1.9).abs() < 1e-2, "{far}");
        let turned = Mat4::from_rotation_translation(
            glam::Quat::from_rotation_y(1.0),
            Vec3::new(0.0, 0.0, -1.0),
        );
        let moved = ScreenScale::new(&camera, turned, 1080.0).radius_px(Vec3::ZERO, 0.1);
        assert!((moved - far).abs() < 1e-2, "{moved} against {far}");
        // Reaching the near plane, or the eye: as fine as the part goes.
        assert_eq!(scale.radius_px(Vec3::ZERO, 0.99), f32::INFINITY);
        let ortho = Camera {
            projection: Projection::Orthographic { height: 2.0 },
            ..camera
        };
        let flat = ScreenScale::new(&ortho, Mat4::IDENTITY, 1080.0);
        assert!((flat.radius_px(Vec3::new(0.0, 0.0, -5.0), 0.1) - 54.0).abs() < 1e-3);
    }
}
