//! The top-left fill rule, proved by counting: triangles that share edges cover every sample of
//! their union exactly once, whatever their sub-sample positions.

use std::collections::HashMap;

use super::tests::coverage;
use super::{doubled_area, ScreenVertex};
use crate::fixed::{FDot8, SUBPIXEL_ONE};

/// Deterministic xorshift64, enough for property tests without a dependency.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in lo..hi.
    fn range(&mut self, lo: i32, hi: i32) -> i32 {
        lo + (self.next() % (hi - lo) as u64) as i32
    }
}

/// The target's side: small triangles, whose edge values the rasterizer keeps in i32 lanes.
const SIZE: u32 = 48;

/// A target on which most random triangles exceed the lane walk's 64 samples and take its i64
/// walk.
const WIDE_SIZE: u32 = 200;

/// An undirected edge by its endpoints' coordinates.
type EdgeKey = ((i32, i32), (i32, i32));

fn vertex(x: i32, y: i32) -> ScreenVertex {
    ScreenVertex {
        x: FDot8(x),
        y: FDot8(y),
        z: 0.5,
        inv_w: 1.0,
    }
}

/// A coordinate in FDot8 units, inside the target or a little beyond it; half the time on the
/// half-sample lattice so edges pass exactly through sample centres.
fn coordinate(rng: &mut XorShift, size: u32) -> i32 {
    let v = rng.range(-4 * SUBPIXEL_ONE, (size as i32 + 4) * SUBPIXEL_ONE);
    if rng.next() % 2 == 0 {
        v & !(SUBPIXEL_ONE / 2 - 1)
    } else {
        v
    }
}

fn edge(a: &ScreenVertex, b: &ScreenVertex, px: i32, py: i32) -> i64 {
    (b.y.0 - a.y.0) as i64 * (px - a.x.0) as i64 - (b.x.0 - a.x.0) as i64 * (py - a.y.0) as i64
}

/// Checks a set of positively wound triangles: no sample is covered twice, and every sample in
/// the closed union that is not on a boundary edge (one used by a single triangle) is covered.
fn check(triangles: &[[ScreenVertex; 3]], case: &str) {
    check_on(SIZE, triangles, case)
}

fn check_on(size: u32, triangles: &[[ScreenVertex; 3]], case: &str) {
    let count = coverage(size, size, triangles);
    let key = |v: &ScreenVertex| (v.x.0, v.y.0);
    let mut uses: HashMap<EdgeKey, u32> = HashMap::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (key(&t[k]), key(&t[(k + 1) % 3]));
            *uses.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    for y in 0..size as i32 {
        for x in 0..size as i32 {
            let (px, py) = (FDot8::sample_centre(x).0, FDot8::sample_centre(y).0);
            let c = count[(y as u32 * size + x as u32) as usize];
            assert!(c <= 1, "{case}: sample ({x},{y}) covered {c} times");
            let mut inside = false;
            let mut on_boundary = false;
            for t in triangles {
                let e: Vec<i64> = (0..3)
                    .map(|k| edge(&t[k], &t[(k + 1) % 3], px, py))
                    .collect();
                if e.iter().all(|&v| v >= 0) {
                    inside = true;
                    for k in 0..3 {
                        let (a, b) = (key(&t[k]), key(&t[(k + 1) % 3]));
                        on_boundary |= e[k] == 0 && uses[&(a.min(b), a.max(b))] == 1;
                    }
                }
            }
            if inside && !on_boundary {
                assert_eq!(
                    c, 1,
                    "{case}: sample ({x},{y}) inside the union is not covered"
                );
            }
        }
    }
}

/// `count` pairs of triangles sharing an edge, vertices anywhere on a `size` target or a little
/// beyond it.
fn check_pairs(size: u32, count: usize, seed: u64) {
    let mut rng = XorShift(seed);
    let mut checked = 0;
    while checked < count {
        let mut point = || vertex(coordinate(&mut rng, size), coordinate(&mut rng, size));
        let (a, b, c, d) = (point(), point(), point(), point());
        let (first, second) = ([a, b, c], [b, a, d]);
        // Only pairs with c and d on opposite sides of ab form a surface; both then wind alike.
        let (s1, s2) = (doubled_area(&first), doubled_area(&second));
        if s1 == 0 || s2 == 0 || (s1 > 0) != (s2 > 0) {
            continue;
        }
        let pair = if s1 > 0 {
            [first, second]
        } else {
            [[a, c, b], [b, d, a]]
        };
        check_on(size, &pair, &format!("pair {checked} on {size}²: {pair:?}"));
        checked += 1;
    }
}

#[test]
fn triangle_pairs_sharing_an_edge_cover_each_sample_once() {
    check_pairs(SIZE, 2000, 0x9e37_79b9_7f4a_7c15);
}

#[test]
fn large_triangle_pairs_sharing_an_edge_cover_each_sample_once() {
    check_pairs(WIDE_SIZE, 300, 0x6a09_e667_f3bc_c908);
}

#[test]
fn triangle_fans_cover_each_sample_once() {
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    for case in 0..400 {
        let centre = (
            rng.range(16, 32) * SUBPIXEL_ONE + rng.range(0, SUBPIXEL_ONE),
            rng.range(16, 32) * SUBPIXEL_ONE + rng.range(0, SUBPIXEL_ONE),
        );
        // Spokes at increasing angles that go round exactly once, so the fan triangles never
        // overlap; any that would span more than π wind backwards and are left out.
        let spokes = rng.range(3, 12) as usize;
        let gaps: Vec<f64> = (0..spokes)
            .map(|_| 0.6 + 0.8 * (rng.next() % 1000) as f64 / 1000.0)
            .collect();
        let total: f64 = gaps.iter().sum();
        let mut angle = 0.0f64;
        let mut rim = Vec::new();
        for gap in &gaps {
            angle += std::f64::consts::TAU * gap / total;
            let r = rng.range(3, 30) as f64 * SUBPIXEL_ONE as f64;
            rim.push(vertex(
                centre.0 + (r * angle.cos()) as i32,
                centre.1 + (r * angle.sin()) as i32,
            ));
        }
        let c = vertex(centre.0, centre.1);
        let fan: Vec<[ScreenVertex; 3]> = (0..rim.len())
            .map(|i| [c, rim[i], rim[(i + 1) % rim.len()]])
            .filter(|t| doubled_area(t) > 0)
            .collect();
        check(&fan, &format!("fan {case}"));
    }
}
