//! The orbiting camera: where the eye is, and the view and projection matrices.
//!
//! The camera orbits `target` at `distance`. Its orientation is Ry(yaw)·Rx(pitch): yaw turns it
//! about the world's y axis, pitch then tilts it about its own x axis. At yaw 0, pitch 0 it sits
//! at `target + (0, 0, distance)` and looks along −z with +x to the right and +y up. Positive
//! pitch lifts the view direction (the eye moves below the target and looks up); positive yaw
//! turns the view to the left, as seen from above.
//!
//! Both projections map depth to [0, 1] (glam's `_rh` matrices), near → 0, so the clipper can
//! use one plane, z ≥ 0, for the near plane of either projection; for the perspective one it is
//! exactly w ≥ near.

use glam::{Mat3, Mat4, Vec3};

/// How the camera maps the view onto the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Perspective projection with the camera's `fov_y`.
    Perspective,
    /// Parallel projection showing `height` world units from the bottom of the view to the top.
    Orthographic {
        /// Height of the view, metres.
        height: f32,
    },
}

/// A camera orbiting a target point; see the module note for its orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Turn about the world's y axis, radians; positive turns the view to the left.
    pub yaw: f32,
    /// Tilt about the camera's own x axis, radians; positive lifts the view direction.
    pub pitch: f32,
    /// Distance from the eye to `target`, metres.
    pub distance: f32,
    /// The world point the camera orbits and looks at.
    pub target: Vec3,
    /// Vertical field of view of the perspective projection, radians.
    pub fov_y: f32,
    /// Perspective or orthographic.
    pub projection: Projection,
}

/// The near and far planes sit at these fractions of the orbit distance: the scene around the
/// target is what matters, and a fixed ratio keeps depth precision the same at every zoom
/// (far/near = 2500 leaves f32 depth steps far below a pixel's worth of depth at the target).
pub const NEAR_FRACTION: f32 = 0.02;
/// See [`NEAR_FRACTION`].
pub const FAR_FRACTION: f32 = 50.0;

/// Where normalised device coordinates land in a `width` × `height` image, in pixels: x from
/// its left edge, y down from its top edge. The one place the mapping is written (the
/// rasterizer's four-lane projection repeats it lane for lane, and a test holds them equal).
#[inline]
pub fn ndc_to_pixel(x: f32, y: f32, width: f32, height: f32) -> (f32, f32) {
    ((x * 0.5 + 0.5) * width, (0.5 - y * 0.5) * height)
}

/// The inverse of [`ndc_to_pixel`].
#[inline]
pub fn pixel_to_ndc(x: f32, y: f32, width: f32, height: f32) -> (f32, f32) {
    (x / width * 2.0 - 1.0, 1.0 - y / height * 2.0)
}

impl Default for Camera {
    /// Side-on view of the default fusiform muscle (about 0.14 m along x, centred near the
    /// origin) filling most of a square view.
    fn default() -> Self {
        Camera {
            yaw: 0.0,
            pitch: 0.0,
            distance: 0.3,
            target: Vec3::ZERO,
            fov_y: 35f32.to_radians(),
            projection: Projection::Perspective,
        }
    }
}

impl Camera {
    fn orientation(&self) -> Mat3 {
        Mat3::from_rotation_y(self.yaw) * Mat3::from_rotation_x(self.pitch)
    }

    /// The eye's world position.
    pub fn eye(&self) -> Vec3 {
        self.target + self.orientation() * Vec3::new(0.0, 0.0, self.distance)
    }

    /// Unit vectors of the view plane in world space: (right, up).
    pub fn view_plane_axes(&self) -> (Vec3, Vec3) {
        let r = self.orientation();
        (r * Vec3::X, r * Vec3::Y)
    }

    /// Moves the target (and with it the eye) by `dx` world units to the right and `dy` up, in
    /// the view plane.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let (right, up) = self.view_plane_axes();
        self.target += right * dx + up * dy;
    }

    /// Distance from the eye to the near clip plane.
    pub fn near(&self) -> f32 {
        self.distance * NEAR_FRACTION
    }

    /// Distance from the eye to the far clip plane.
    pub fn far(&self) -> f32 {
        self.distance * FAR_FRACTION
    }

    /// The world-to-view matrix: the eye at the origin looking along −z, +y up.
    pub fn view(&self) -> Mat4 {
        let (_, up) = self.view_plane_axes();
        Mat4::look_at_rh(self.eye(), self.target, up)
    }

    /// Projection for a view `aspect` = width / height.
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective => {
                Mat4::perspective_rh(self.fov_y, aspect, self.near(), self.far())
            }
            Projection::Orthographic { height } => {
                let (h, w) = (height * 0.5, height * 0.5 * aspect);
                Mat4::orthographic_rh(-w, w, -h, h, self.near(), self.far())
            }
        }
    }

    /// World to clip space for a view `aspect` = width / height: projection · view.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection_matrix(aspect) * self.view()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ndc_corners_land_on_the_image_corners_and_map_back() {
        let (w, h) = (640.0, 360.0);
        assert_eq!(ndc_to_pixel(-1.0, 1.0, w, h), (0.0, 0.0), "top left");
        assert_eq!(ndc_to_pixel(1.0, -1.0, w, h), (w, h), "bottom right");
        assert_eq!(ndc_to_pixel(0.0, 0.0, w, h), (w / 2.0, h / 2.0), "centre");
        for (x, y) in [(-0.75, 0.5), (0.3, -0.9), (1.0, 1.0)] {
            let (px, py) = ndc_to_pixel(x, y, w, h);
            let (bx, by) = pixel_to_ndc(px, py, w, h);
            assert!(
                (bx - x).abs() < 1e-6 && (by - y).abs() < 1e-6,
                "({x}, {y}) → ({px}, {py}) → ({bx}, {by})"
            );
        }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn default_orientation_looks_down_minus_z_with_x_right() {
        let camera = Camera {
            target: Vec3::new(1.0, 2.0, 3.0),
            distance: 2.0,
            ..Camera::default()
        };
        assert!(
            close(camera.eye(), Vec3::new(1.0, 2.0, 5.0)),
            "eye at {}",
            camera.eye()
        );
        let vp = camera.view_projection(1.0);
        let right = vp.project_point3(camera.target + Vec3::X * 0.1);
        let up = vp.project_point3(camera.target + Vec3::Y * 0.1);
        let centre = vp.project_point3(camera.target);
        assert!(
            centre.x.abs() < 1e-6 && centre.y.abs() < 1e-6,
            "target projects to {centre}"
        );
        assert!(
            right.x > 0.0 && right.y.abs() < 1e-6,
            "+x projects to {right}"
        );
        assert!(up.y > 0.0 && up.x.abs() < 1e-6, "+y projects to {up}");
    }

    #[test]
    fn yaw_and_pitch_orbit_the_target_at_the_same_distance() {
        let camera = Camera {
            yaw: 0.7,
            pitch: -0.4,
            distance: 1.5,
            ..Camera::default()
        };
        assert!(
            (camera.eye().length() - 1.5).abs() < 1e-5,
            "eye at {}",
            camera.eye()
        );
        // Negative pitch puts the eye above the target, looking down.
        assert!(camera.eye().y > 0.0, "eye at {}", camera.eye());
        let quarter = Camera {
            yaw: std::f32::consts::FRAC_PI_2,
            ..Camera::default()
        };
        assert!(
            close(quarter.eye(), Vec3::new(0.3, 0.0, 0.0)),
            "yaw 90° eye at {}",
            quarter.eye()
        );
    }

    #[test]
    fn pan_moves_target_within_the_view_plane() {
        let mut camera = Camera {
            yaw: 0.3,
            pitch: 0.2,
            ..Camera::default()
        };
        let before = camera.view_projection(1.0).project_point3(Vec3::ZERO);
        camera.pan(0.01, 0.0);
        let after = camera.view_projection(1.0).project_point3(Vec3::ZERO);
        assert!(
            after.x < before.x && (after.y - before.y).abs() < 1e-5,
            "{before} → {after}"
        );
        assert!(
            (after.z - before.z).abs() < 1e-6,
            "panning changed depth: {before} → {after}"
        );
    }

    #[test]
    fn orthographic_height_spans_the_view() {
        let camera = Camera {
            projection: Projection::Orthographic { height: 0.2 },
            ..Camera::default()
        };
        let top = camera
            .view_projection(2.0)
            .project_point3(Vec3::new(0.2, 0.1, 0.0));
        assert!(
            close(top, Vec3::new(1.0, 1.0, top.z)),
            "corner projects to {top}"
        );
    }
}
