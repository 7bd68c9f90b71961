//! Splits one polygon face into triangles by ear clipping.
//!
//! OBJ faces may be any simple polygon, concave ones included, and are rarely exactly planar.
//! The outline is projected onto the plane of its Newell normal, which is the normal of the
//! best-fitting plane and points the way the corners wind; seen from that normal the projected
//! outline runs counter-clockwise, so every ear clipped from it keeps the face's winding.
//! The arithmetic is in f64 about the first corner, so faces far from the origin (surveyed
//! coordinates in the tens of thousands) keep their small features.
//!
//! Each ear test walks the remaining outline, so a face costs O(n²) in its corner count at best;
//! the OBJ reader caps corners at [`super::MAX_FACE_CORNERS`].

use glam::{DVec2, DVec3, Vec3};

/// Triangles over `corners` as indices into it, wound like the outline. A simple polygon of
/// n corners gives n - 2 triangles covering it exactly. A self-intersecting outline, for which
/// no correct answer exists, still gives n - 2 triangles so the face does not vanish; an outline
/// with no area gives a fan.
pub(crate) fn triangulate(corners: &[Vec3]) -> Vec<[usize; 3]> {
    let n = corners.len();
    if n < 3 {
        return Vec::new();
    }
    if n == 3 {
        return vec![[0, 1, 2]];
    }
    let origin = corners[0].as_dvec3();
    let normal = newell_normal(corners);
    let length = normal.length();
    // `!(length > 0)` also catches NaN from overflowing coordinates.
    if !(length > 0.0 && length.is_finite()) {
        return (1..n - 1).map(|i| [0, i, i + 1]).collect();
    }
    let w = normal / length;
    let u = w.any_orthonormal_vector();
    let v = w.cross(u);
    let points: Vec<DVec2> = corners
        .iter()
        .map(|p| {
            let d = p.as_dvec3() - origin;
            DVec2::new(d.dot(u), d.dot(v))
        })
        .collect();
    clip_ears(&points)
}

/// Twice the vector area of the outline: the sum of its edges' cross terms.
fn newell_normal(corners: &[Vec3]) -> DVec3 {
    let origin = corners[0].as_dvec3();
    let mut normal = DVec3::ZERO;
    for (i, p) in corners.iter().enumerate() {
        let a = p.as_dvec3() - origin;
        let b = corners[(i + 1) % corners.len()].as_dvec3() - origin;
        normal += a.cross(b);
    }
    normal
}

/// Positive when `a`, `b`, `c` turn counter-clockwise.
fn turn(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

fn clip_ears(points: &[DVec2]) -> Vec<[usize; 3]> {
    let n = points.len();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut triangles = Vec::with_capacity(n - 2);
    let mut remaining = n;
    let mut corner = 0;
    // Corners tested in a row without finding an ear; a whole lap of them means there is none.
    let mut misses = 0;
    while remaining > 3 {
        let (a, b, c) = (prev[corner], corner, next[corner]);
        if misses >= remaining || is_ear(points, &prev, &next, a, b, c) {
            triangles.push([a, b, c]);
            next[a] = c;
            prev[c] = a;
            remaining -= 1;
            misses = 0;
            // Clipping changes only the neighbours' ear status; retest from the one before.
            corner = a;
        } else {
            corner = c;
            misses += 1;
        }
    }
    triangles.push([prev[corner], corner, next[corner]]);
    triangles
}

/// `b` is an ear when it turns left and no other remaining corner lies in or on the triangle
/// `a b c`. Only corners that do not turn left can lie inside an ear of a simple polygon, so
/// convex ones are skipped; a corner sitting exactly on `a`, `b` or `c` (an outline that touches
/// itself) does not block the ear.
fn is_ear(points: &[DVec2], prev: &[usize], next: &[usize], a: usize, b: usize, c: usize) -> bool {
    let (pa, pb, pc) = (points[a], points[b], points[c]);
    if turn(pa, pb, pc) <= 0.0 {
        return false;
    }
    let mut q = next[c];
    while q != a {
        let p = points[q];
        let reflex = turn(points[prev[q]], p, points[next[q]]) <= 0.0;
        if reflex
            && p != pa
            && p != pb
            && p != pc
            && turn(pa, pb, p) >= 0.0
            && turn(pb, pc, p) >= 0.0
            && turn(pc, pa, p) >= 0.0
        {
            return false;
        }
        q = next[q];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shoelace(points: &[DVec2]) -> f64 {
        (0..points.len())
            .map(|i| points[i].perp_dot(points[(i + 1) % points.len()]))
            .sum::<f64>()
            / 2.0
    }

    /// Even-odd rule; the test points are triangle centroids, never on an edge.
    fn inside(points: &[DVec2], p: DVec2) -> bool {
        let mut inside = false;
        for i in 0..points.len() {
            let (a, b) = (points[i], points[(i + 1) % points.len()]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                inside = !inside;
            }
        }
        inside
    }

    /// Checks the triangulation of a planar outline in the z = 0 plane: n - 2 triangles, all
    /// counter-clockwise, centroids inside, areas adding up to the outline's.
    fn assert_covers(name: &str, outline: &[DVec2]) {
        let corners: Vec<Vec3> = outline
            .iter()
            .map(|p| Vec3::new(p.x as f32, p.y as f32, 0.0))
            .collect();
        let triangles = triangulate(&corners);
        assert_eq!(triangles.len(), outline.len() - 2, "{name}: triangle count");
        let mut total = 0.0;
        for (t, &[a, b, c]) in triangles.iter().enumerate() {
            let area = turn(outline[a], outline[b], outline[c]) / 2.0;
            assert!(
                area > 0.0,
                "{name}: triangle {t} {:?} has area {area}",
                [a, b, c]
            );
            let centroid = (outline[a] + outline[b] + outline[c]) / 3.0;
            assert!(
                inside(outline, centroid),
                "{name}: triangle {t} {:?} lies outside, centroid {centroid}",
                [a, b, c]
            );
            total += area;
        }
        let expected = shoelace(outline);
        assert!(
            (total - expected).abs() < 1e-9 * expected,
            "{name}: triangles cover {total}, outline {expected}"
        );
    }

    /// An L: two by three, with a one-by-two notch.
    const L_SHAPE: [(f64, f64); 6] = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ];

    fn outline(points: &[(f64, f64)]) -> Vec<DVec2> {
        points.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    #[test]
    fn concave_outlines_are_covered_exactly_from_inside() {
        assert_covers("L", &outline(&L_SHAPE));
        let star: Vec<DVec2> = (0..10)
            .map(|i| {
                let angle = i as f64 * std::f64::consts::PI / 5.0;
                let r = if i % 2 == 0 { 2.0 } else { 0.7 };
                DVec2::new(r * angle.cos(), r * angle.sin())
            })
            .collect();
        assert_covers("star", &star);
        assert_covers(
            "comb",
            &outline(&[
                (0.0, 0.0),
                (5.0, 0.0),
                (5.0, 3.0),
                (4.0, 3.0),
                (4.0, 1.0),
                (3.0, 1.0),
                (3.0, 3.0),
                (2.0, 3.0),
                (2.0, 1.0),
                (1.0, 1.0),
                (1.0, 3.0),
                (0.0, 3.0),
            ]),
        );
        assert_covers(
            "collinear corner",
            &outline(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]),
        );
    }

    #[test]
    fn tilted_faces_keep_their_winding() {
        // An L in a plane tilted about x, wound so that its normal points along (0, -1, 1).
        let corners: Vec<Vec3> = L_SHAPE
            .iter()
            .map(|&(x, y)| Vec3::new(x as f32, y as f32, y as f32))
            .collect();
        let expected_normal = Vec3::new(0.0, -1.0, 1.0).normalize();
        let triangles = triangulate(&corners);
        assert_eq!(triangles.len(), 4);
        for &[a, b, c] in &triangles {
            let n = (corners[b] - corners[a])
                .cross(corners[c] - corners[a])
                .normalize();
            assert!(
                n.dot(expected_normal) > 0.999,
                "triangle {:?} faces {n}",
                [a, b, c]
            );
        }
    }

    #[test]
    fn outlines_without_area_become_fans() {
        let line: Vec<Vec3> = (0..5).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect();
        assert_eq!(triangulate(&line), vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }

    #[test]
    fn self_intersecting_outlines_still_give_n_minus_2_triangles() {
        // A pentagram drawn in one stroke: every edge crosses two others.
        let pentagram: Vec<Vec3> = (0..5)
            .map(|i| {
                let angle = (i * 2) as f32 * std::f32::consts::TAU / 5.0;
                Vec3::new(angle.cos(), angle.sin(), 0.0)
            })
            .collect();
        assert_eq!(triangulate(&pentagram).len(), 3);
    }
}
