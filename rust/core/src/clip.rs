//! Homogeneous clipping of triangles (Sutherland–Hodgman), before the perspective divide.
//!
//! A triangle is clipped against the near plane (z ≥ 0, which for the perspective projection is
//! w ≥ near) so nothing at or behind the eye reaches the divide; against the far plane (z ≤ w);
//! and against a guard band |x|, |y| ≤ [`GUARD_BAND`]·w that keeps screen coordinates inside the
//! fixed-point range of the rasterizer. Triangles that only poke out of the view but stay in the
//! guard band are not clipped at the sides: the rasterizer's bounding box trims them for free.
//!
//! Most triangles lie wholly inside every plane; [`outcodes`] lets the caller skip clipping for
//! them. The clipper works in fixed arrays (a triangle clipped by six planes has at most nine
//! vertices), so it never allocates.

use glam::Vec4;

/// Most per-vertex attributes a drawable interpolates (normal, position, object position).
pub const MAX_VARYINGS: usize = 9;

/// The guard band's half-width in NDC units. With the largest sample buffer (8192 samples) the
/// band spans −0.5·8192 … 1.5·8192 samples, inside `fixed::MAX_COORD_PX`.
pub const GUARD_BAND: f32 = 2.0;

/// Most vertices of a clipped triangle: three plus one per plane.
pub const MAX_CLIPPED: usize = 3 + PLANES;

const PLANES: usize = 6;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClipVertex {
    pub clip: Vec4,
    pub varyings: [f32; MAX_VARYINGS],
}

/// Signed distance of `v` from plane `plane` (non-negative inside).
#[inline]
fn distance(plane: usize, v: Vec4) -> f32 {
    match plane {
        0 => v.z,
        1 => v.w - v.z,
        2 => v.x + GUARD_BAND * v.w,
        3 => GUARD_BAND * v.w - v.x,
        4 => v.y + GUARD_BAND * v.w,
        _ => GUARD_BAND * v.w - v.y,
    }
}

/// Set in an outcode when a coordinate is NaN or infinite (a broken mesh or transform): such a
/// vertex cannot be clipped meaningfully, so every triangle using it is dropped.
pub const NOT_FINITE: u8 = 1 << 7;

/// Bit `p` is set when `v` is outside plane `p`; [`NOT_FINITE`] when `v` is not finite.
#[inline]
pub fn outcodes(v: Vec4) -> u8 {
    // Almost every vertex is inside every plane: six comparisons without branches settle it.
    // A NaN fails every comparison, and an infinite coordinate fails one unless it is w = +∞,
    // so those all take the full path below.
    let g = GUARD_BAND * v.w;
    let inside = (v.z >= 0.0)
        & (v.w - v.z >= 0.0)
        & (v.x + g >= 0.0)
        & (g - v.x >= 0.0)
        & (v.y + g >= 0.0)
        & (g - v.y >= 0.0)
        & (v.w < f32::INFINITY);
    if inside {
        return 0;
    }
    if !v.is_finite() {
        return NOT_FINITE;
    }
    (0..PLANES).fold(0, |code, p| code | (((distance(p, v) < 0.0) as u8) << p))
}

/// A clipped polygon, convex, wound like the input triangle.
#[derive(Clone, Debug)]
pub struct Polygon {
    pub vertices: [ClipVertex; MAX_CLIPPED],
    pub len: usize,
}

impl Default for Polygon {
    fn default() -> Self {
        Polygon {
            vertices: [ClipVertex::default(); MAX_CLIPPED],
            len: 0,
        }
    }
}

impl Polygon {
    pub fn vertices(&self) -> &[ClipVertex] {
        &self.vertices[..self.len]
    }
}

/// Reusable clipper state: two polygons it ping-pongs between.
#[derive(Clone, Debug, Default)]
pub struct Clipper {
    a: Polygon,
    b: Polygon,
}

impl Clipper {
    /// Clips a triangle against every plane its vertices' combined outcode `mask` names; the
    /// result is empty when the triangle lies wholly outside. `n` varyings are interpolated.
    pub fn clip(&mut self, triangle: [&ClipVertex; 3], mask: u8, n: usize) -> &Polygon {
        self.a.len = 3;
        for (slot, v) in self.a.vertices.iter_mut().zip(triangle) {
            *slot = *v;
        }
        for plane in 0..PLANES {
            if mask & (1 << plane) == 0 {
                continue;
            }
            clip_polygon(&self.a, &mut self.b, plane, n);
            std::mem::swap(&mut self.a, &mut self.b);
            if self.a.len < 3 {
                self.a.len = 0;
                break;
            }
        }
        &self.a
    }
}

fn clip_polygon(input: &Polygon, output: &mut Polygon, plane: usize, n: usize) {
    output.len = 0;
    let vs = input.vertices();
    for (i, current) in vs.iter().enumerate() {
        let next = &vs[(i + 1) % vs.len()];
        let (dc, dn) = (distance(plane, current.clip), distance(plane, next.clip));
        if dc >= 0.0 {
            push(output, *current);
        }
        if (dc >= 0.0) != (dn >= 0.0) {
            // Always interpolate from the inside vertex so both triangles sharing a clipped edge
            // compute the same intersection point.
            let (inside, outside, di, d_o) = if dc >= 0.0 {
                (current, next, dc, dn)
            } else {
                (next, current, dn, dc)
            };
            let t = di / (di - d_o);
            let mut v = ClipVertex {
                clip: inside.clip + (outside.clip - inside.clip) * t,
                varyings: inside.varyings,
            };
            for k in 0..n {
                v.varyings[k] += (outside.varyings[k] - inside.varyings[k]) * t;
            }
            push(output, v);
        }
    }
}

#[inline]
fn push(polygon: &mut Polygon, v: ClipVertex) {
    debug_assert!(
        polygon.len < MAX_CLIPPED,
        "a convex polygon clipped by {PLANES} planes overflowed"
    );
    polygon.vertices[polygon.len] = v;
    polygon.len += 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f32, y: f32, z: f32, w: f32, attribute: f32) -> ClipVertex {
        let mut varyings = [0.0; MAX_VARYINGS];
        varyings[0] = attribute;
        ClipVertex {
            clip: Vec4::new(x, y, z, w),
            varyings,
        }
    }

    #[test]
    fn outcodes_follow_the_planes_for_every_kind_of_coordinate() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            -2.0,
            0.5,
            1e-30,
            3e38,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        let mut checked = 0;
        for &x in &special {
            for &y in &special {
                for &z in &special {
                    for &w in &special {
                        let v = Vec4::new(x, y, z, w);
                        let expected = if v.is_finite() {
                            (0..PLANES)
                                .fold(0, |code, p| code | (((distance(p, v) < 0.0) as u8) << p))
                        } else {
                            NOT_FINITE
                        };
                        assert_eq!(outcodes(v), expected, "outcodes of {v}");
                        checked += (expected == 0) as usize;
                    }
                }
            }
        }
        assert!(checked > 100, "only {checked} inside vertices were checked");
    }

    #[test]
    fn triangle_crossing_the_near_plane_becomes_a_quad_on_it() {
        // One vertex behind the near plane (z < 0), two in front.
        let (a, b, c) = (
            vertex(0.0, 0.0, -1.0, 1.0, 0.0),
            vertex(1.0, 0.0, 1.0, 3.0, 1.0),
            vertex(0.0, 1.0, 1.0, 3.0, 1.0),
        );
        let mask = outcodes(a.clip) | outcodes(b.clip) | outcodes(c.clip);
        assert_eq!(mask, 1, "only the near plane should be crossed");
        let mut clipper = Clipper::default();
        let polygon = clipper.clip([&a, &b, &c], mask, 1);
        assert_eq!(polygon.len, 4, "clipped polygon: {:?}", polygon.vertices());
        for v in polygon.vertices() {
            assert!(
                v.clip.z >= -1e-6,
                "vertex {} is behind the near plane",
                v.clip
            );
        }
        let on_plane: Vec<_> = polygon
            .vertices()
            .iter()
            .filter(|v| v.clip.z.abs() < 1e-6)
            .collect();
        assert_eq!(on_plane.len(), 2);
        for v in on_plane {
            assert!(
                (v.varyings[0] - 0.5).abs() < 1e-6,
                "attribute at the cut is {}",
                v.varyings[0]
            );
        }
    }

    #[test]
    fn triangle_wholly_behind_the_eye_vanishes() {
        let vs = [
            vertex(0.0, 0.0, -1.0, 0.5, 0.0),
            vertex(1.0, 0.0, -2.0, -1.0, 0.0),
            vertex(0.0, 1.0, -1.0, 0.5, 0.0),
        ];
        let mask = vs.iter().fold(0, |m, v| m | outcodes(v.clip));
        let mut clipper = Clipper::default();
        assert_eq!(clipper.clip([&vs[0], &vs[1], &vs[2]], mask, 0).len, 0);
    }
}
