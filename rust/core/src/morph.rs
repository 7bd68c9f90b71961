//! Morphing: frames as linear blends V(t) = (1 − t)·V0 + t·V1 of a relaxed and a final mesh,
//! the original method, kept beside exact frames for comparison (blending does not keep volume;
//! a test in `scene` reports how far it drifts).
//!
//! A blend needs a vertex correspondence. Two meshes with the same topology (the same vertex
//! count and triangle list: two poses of one rig, or a glTF morph target) correspond by index.
//! Otherwise triangles are matched: every candidate pair of a triangle from each mesh is weighed
//! by its travel — the summed distance its three vertices move — under the best of the three
//! rotations of the second triangle's vertices that keep its winding; pairs are taken greedily,
//! cheapest first, each triangle at most once. The morph's vertices are then the distinct (from,
//! to) vertex pairs the matched triangles use, so a perfect match rebuilds the shared topology.

use std::collections::HashMap;

use glam::Vec3;

use crate::mesh::Mesh;

/// Writes (1 − t)·from + t·to into `out`, vertex by vertex.
pub fn blend(from: &[Vec3], to: &[Vec3], t: f32, out: &mut [Vec3]) {
    for ((o, &a), &b) in out.iter_mut().zip(from).zip(to) {
        *o = a + (b - a) * t;
    }
}

/// How a morph's two meshes were put in correspondence.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Correspondence {
    ByIndex,
    MatchedTriangles,
}

/// A triangle of the first mesh paired with one of the second, whose vertices are taken from
/// `rotation` on: vertex k of `from` goes to vertex (k + rotation) % 3 of `to`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleMatch {
    pub from: u32,
    pub to: u32,
    pub rotation: u8,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MorphError {
    EmptyMesh { which: &'static str },
    /// A triangle names a vertex the mesh does not have.
    BadIndex { which: &'static str, triangle: usize },
}

impl std::fmt::Display for MorphError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MorphError::EmptyMesh { which } => write!(f, "the {which} mesh has no triangles"),
            MorphError::BadIndex { which, triangle } => {
                write!(f, "triangle {triangle} of the {which} mesh names a vertex it does not have")
            }
        }
    }
}

impl std::error::Error for MorphError {}

/// Two meshes in vertex correspondence, ready to blend.
#[derive(Clone, Debug, PartialEq)]
pub struct Morph {
    pub from: Vec<Vec3>,
    pub to: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub correspondence: Correspondence,
}

impl Morph {
    /// Corresponds by index when the meshes share topology, by matched triangles otherwise.
    pub fn between(from: &Mesh, to: &Mesh) -> Result<Morph, MorphError> {
        check(from, "first")?;
        check(to, "second")?;
        if from.positions.len() == to.positions.len() && from.triangles == to.triangles {
            return Ok(Morph {
                from: from.positions.clone(),
                to: to.positions.clone(),
                triangles: from.triangles.clone(),
                correspondence: Correspondence::ByIndex,
            });
        }
        Ok(Morph::from_matches(from, to, &match_triangles(from, to)))
    }

    /// Builds the morph's vertices from the distinct (from, to) vertex pairs that `matches` use.
    fn from_matches(from: &Mesh, to: &Mesh, matches: &[TriangleMatch]) -> Morph {
        let mut index: HashMap<(u32, u32), u32> = HashMap::with_capacity(matches.len() * 2);
        let mut morph = Morph {
            from: Vec::new(),
            to: Vec::new(),
            triangles: Vec::with_capacity(matches.len()),
            correspondence: Correspondence::MatchedTriangles,
        };
        for m in matches {
            let a = from.triangles[m.from as usize];
            let b = to.triangles[m.to as usize];
            let mut triangle = [0u32; 3];
            for (k, slot) in triangle.iter_mut().enumerate() {
                let pair = (a[k], b[(k + m.rotation as usize) % 3]);
                *slot = *index.entry(pair).or_insert_with(|| {
                    morph.from.push(from.positions[pair.0 as usize]);
                    morph.to.push(to.positions[pair.1 as usize]);
                    (morph.from.len() - 1) as u32
                });
            }
            morph.triangles.push(triangle);
        }
        morph
    }

    /// Writes the blend at `t` (0: `from`, 1: `to`) into `out`, which must have `from.len()`
    /// positions.
    pub fn at(&self, t: f32, out: &mut [Vec3]) {
        blend(&self.from, &self.to, t, out);
    }

    /// The blend at `t` as a new mesh.
    pub fn mesh_at(&self, t: f32) -> Mesh {
        let mut positions = vec![Vec3::ZERO; self.from.len()];
        self.at(t, &mut positions);
        Mesh { positions, triangles: self.triangles.clone() }
    }
}

fn check(mesh: &Mesh, which: &'static str) -> Result<(), MorphError> {
    if mesh.triangles.is_empty() {
        return Err(MorphError::EmptyMesh { which });
    }
    match mesh.triangles.iter().position(|t| t.iter().any(|&i| i as usize >= mesh.positions.len())) {
        Some(triangle) => Err(MorphError::BadIndex { which, triangle }),
        None => Ok(()),
    }
}

/// Candidates weighed per triangle: enough that a triangle's true partner is nearly always
/// among them, few enough that sorting every candidate pair stays cheap.
const CANDIDATES: usize = 8;

/// Greedy edge-sorting bipartite matching of `from`'s triangles to `to`'s. Every triangle of
/// the smaller mesh is matched once; each leftover triangle of the larger one is paired with the
/// cheapest triangle of the other, so that both surfaces stay covered.
pub fn match_triangles(from: &Mesh, to: &Mesh) -> Vec<TriangleMatch> {
    let a: Vec<[Vec3; 3]> = (0..from.triangles.len()).map(|t| from.triangle(t)).collect();
    let b: Vec<[Vec3; 3]> = (0..to.triangles.len()).map(|t| to.triangle(t)).collect();
    let mut a_free: Vec<u32> = (0..a.len() as u32).collect();
    let mut b_free: Vec<u32> = (0..b.len() as u32).collect();
    let mut matches = Vec::with_capacity(a.len().max(b.len()));
    let mut a_taken = vec![false; a.len()];
    let mut b_taken = vec![false; b.len()];
    // Each round matches at least the cheapest candidate pair, so the rounds end.
    while !a_free.is_empty() && !b_free.is_empty() {
        let grid = Grid::new(&b, &b_free);
        let mut edges: Vec<(f32, u32, u32, u8)> = Vec::with_capacity(a_free.len() * CANDIDATES);
        for &i in &a_free {
            for j in grid.nearest(centroid(&a[i as usize]), CANDIDATES) {
                let (travel, rotation) = least_travel(&a[i as usize], &b[j as usize]);
                edges.push((travel, i, j, rotation));
            }
        }
        edges.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (_, i, j, rotation) in edges {
            if !a_taken[i as usize] && !b_taken[j as usize] {
                a_taken[i as usize] = true;
                b_taken[j as usize] = true;
                matches.push(TriangleMatch { from: i, to: j, rotation });
            }
        }
        a_free.retain(|&i| !a_taken[i as usize]);
        b_free.retain(|&j| !b_taken[j as usize]);
    }
    let all_a: Vec<u32> = (0..a.len() as u32).collect();
    let all_b: Vec<u32> = (0..b.len() as u32).collect();
    if !a_free.is_empty() {
        let grid = Grid::new(&b, &all_b);
        for &i in &a_free {
            let (travel_rot, j) = cheapest(&a[i as usize], &b, grid.nearest(centroid(&a[i as usize]), CANDIDATES), false);
            matches.push(TriangleMatch { from: i, to: j, rotation: travel_rot });
        }
    }
    if !b_free.is_empty() {
        let grid = Grid::new(&a, &all_a);
        for &j in &b_free {
            let (rotation, i) = cheapest(&b[j as usize], &a, grid.nearest(centroid(&b[j as usize]), CANDIDATES), true);
            matches.push(TriangleMatch { from: i, to: j, rotation });
        }
    }
    matches
}

/// The candidate of least travel for a leftover triangle `t`, and the rotation to use. When
/// `reversed`, `t` belongs to the second mesh, and the rotation is expressed from the first.
fn cheapest(t: &[Vec3; 3], others: &[[Vec3; 3]], candidates: Vec<u32>, reversed: bool) -> (u8, u32) {
    candidates
        .into_iter()
        .map(|c| {
            let o = &others[c as usize];
            let (travel, rotation) = if reversed { least_travel(o, t) } else { least_travel(t, o) };
            (travel, rotation, c)
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map_or((0, 0), |(_, rotation, c)| (rotation, c))
}

fn centroid(t: &[Vec3; 3]) -> Vec3 {
    (t[0] + t[1] + t[2]) / 3.0
}

/// The least summed vertex distance from `a` to `b` over b's three winding-preserving rotations.
fn least_travel(a: &[Vec3; 3], b: &[Vec3; 3]) -> (f32, u8) {
    (0..3u8)
        .map(|r| {
            let travel = (0..3).map(|k| a[k].distance(b[(k + r as usize) % 3])).sum::<f32>();
            (travel, r)
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .unwrap_or((0.0, 0))
}

/// A uniform grid over triangle centroids, for finding a triangle's near neighbours.
struct Grid {
    origin: Vec3,
    cell: f32,
    dims: [i32; 3],
    cells: HashMap<[i32; 3], Vec<(u32, Vec3)>>,
}

impl Grid {
    fn new(triangles: &[[Vec3; 3]], members: &[u32]) -> Grid {
        let centres: Vec<(u32, Vec3)> = members.iter().map(|&i| (i, centroid(&triangles[i as usize]))).collect();
        let (lo, hi) = centres
            .iter()
            .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), &(_, c)| (lo.min(c), hi.max(c)));
        let extent = (hi - lo).max(Vec3::splat(1e-9));
        // About two centroids per cell.
        let cell = (extent.x * extent.y * extent.z * 2.0 / centres.len().max(1) as f32).cbrt().max(extent.max_element() / 1024.0);
        let dims = ((extent / cell).ceil().as_ivec3() + 1).to_array();
        let mut cells: HashMap<[i32; 3], Vec<(u32, Vec3)>> = HashMap::new();
        let mut grid = Grid { origin: lo, cell, dims, cells: HashMap::new() };
        for (i, c) in centres {
            cells.entry(grid.key(c)).or_default().push((i, c));
        }
        grid.cells = cells;
        grid
    }

    fn key(&self, p: Vec3) -> [i32; 3] {
        let k = ((p - self.origin) / self.cell).floor().as_ivec3();
        [k.x.clamp(0, self.dims[0] - 1), k.y.clamp(0, self.dims[1] - 1), k.z.clamp(0, self.dims[2] - 1)]
    }

    /// The `k` members nearest `p`, searched in growing shells of cells until the k-th nearest is
    /// closer than any unsearched cell can be.
    fn nearest(&self, p: Vec3, k: usize) -> Vec<u32> {
        let centre = self.key(p);
        let mut found: Vec<(f32, u32)> = Vec::new();
        let max_shell = self.dims.iter().copied().max().unwrap_or(1);
        for shell in 0..=max_shell {
            for x in centre[0] - shell..=centre[0] + shell {
                for y in centre[1] - shell..=centre[1] + shell {
                    for z in centre[2] - shell..=centre[2] + shell {
                        let on_shell = [x - centre[0], y - centre[1], z - centre[2]].iter().any(|d| d.abs() == shell);
                        if !on_shell {
                            continue;
                        }
                        if let Some(members) = self.cells.get(&[x, y, z]) {
                            found.extend(members.iter().map(|&(i, c)| (c.distance_squared(p), i)));
                        }
                    }
                }
            }
            if found.len() >= k {
                found.sort_by(|x, y| x.0.total_cmp(&y.0));
                let reach = shell as f32 * self.cell;
                if found[k - 1].0 <= reach * reach {
                    break;
                }
            }
        }
        found.sort_by(|x, y| x.0.total_cmp(&y.0));
        found.truncate(k);
        found.into_iter().map(|(_, i)| i).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible shuffle (a linear congruential generator), so the test needs no crate.
    fn shuffled(mesh: &Mesh, seed: u64) -> Mesh {
        let mut state = seed;
        let mut next = |n: usize| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        // Renumber vertices, reorder triangles, and start each triangle at another vertex.
        let n = mesh.positions.len();
        let mut order: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            order.swap(i, next(i + 1));
        }
        let mut new_index = vec![0u32; n];
        for (new, &old) in order.iter().enumerate() {
            new_index[old] = new as u32;
        }
        let positions = order.iter().map(|&old| mesh.positions[old]).collect();
        let mut triangles: Vec<[u32; 3]> = mesh.triangles.iter().map(|t| t.map(|i| new_index[i as usize])).collect();
        for i in (1..triangles.len()).rev() {
            let j = next(i + 1);
            triangles.swap(i, j);
        }
        for t in &mut triangles {
            t.rotate_left(next(3));
        }
        Mesh { positions, triangles }
    }

    /// Each morph vertex's (from, to) pair, sorted, to compare correspondences independently of
    /// numbering.
    fn pairs(m: &Morph) -> Vec<([u32; 3], [u32; 3])> {
        let mut p: Vec<_> = m.from.iter().zip(&m.to).map(|(a, b)| (a.to_array().map(f32::to_bits), b.to_array().map(f32::to_bits))).collect();
        p.sort();
        p
    }

    #[test]
    fn meshes_with_shared_topology_correspond_by_index() {
        let a = Mesh::ellipsoid(3, 1.5, 1.0, 5.0);
        let b = Mesh::ellipsoid(3, 1.8, 1.2, 4.0);
        let morph = Morph::between(&a, &b).unwrap();
        assert_eq!(morph.correspondence, Correspondence::ByIndex);
        let half = morph.mesh_at(0.5);
        let expected = (a.positions[17] + b.positions[17]) * 0.5;
        assert!(half.positions[17].distance(expected) < 1e-6, "{} vs {expected}", half.positions[17]);
    }

    fn assert_matched_back(relaxed: &Mesh, contracted: &Mesh, seed: u64) {
        let truth = Morph::between(relaxed, contracted).unwrap();
        let morph = Morph::between(relaxed, &shuffled(contracted, seed)).unwrap();
        assert_eq!(morph.correspondence, Correspondence::MatchedTriangles);
        assert_eq!(morph.triangles.len(), relaxed.triangles.len());
        assert_eq!(morph.from.len(), relaxed.positions.len(), "seed {seed}: welding should rebuild the shared vertices");
        let (got, want) = (pairs(&morph), pairs(&truth));
        let wrong = got.iter().zip(&want).filter(|(a, b)| a != b).count();
        assert!(wrong == 0, "seed {seed}: {wrong} of {} vertex pairs differ from the true correspondence", want.len());
        morph.mesh_at(0.5).check_closed().unwrap();
    }

    #[test]
    fn shuffled_triangles_are_matched_back_exactly() {
        let relaxed = Mesh::ellipsoid(4, 1.5, 1.0, 5.0);
        for seed in [1, 7, 42] {
            assert_matched_back(&relaxed, &relaxed, seed);
        }
    }

    #[test]
    fn shuffled_triangles_of_a_slightly_contracted_mesh_are_matched_back_exactly() {
        // A contracted frame close to the relaxed one: 2% shorter, wider to keep volume.
        let relaxed = Mesh::ellipsoid(4, 1.5, 1.0, 5.0);
        let w = (1.0f32 / 0.98).sqrt();
        let contracted = Mesh::ellipsoid(4, 1.5 * w, w, 4.9);
        assert_matched_back(&relaxed, &contracted, 3);
    }

    #[test]
    fn the_rotation_chosen_is_the_one_of_least_travel() {
        let a = [Vec3::X, Vec3::Y, Vec3::Z];
        assert_eq!(least_travel(&a, &[Vec3::Y, Vec3::Z, Vec3::X]), (0.0, 2));
        assert_eq!(least_travel(&a, &[Vec3::Z, Vec3::X, Vec3::Y]), (0.0, 1));
        assert_eq!(least_travel(&a, &a), (0.0, 0));
    }

    #[test]
    fn meshes_of_different_sizes_morph_covering_both() {
        let a = Mesh::ellipsoid(2, 1.0, 1.0, 2.0);
        let b = Mesh::ellipsoid(3, 1.1, 1.1, 1.8);
        let morph = Morph::between(&a, &b).unwrap();
        assert_eq!(morph.correspondence, Correspondence::MatchedTriangles);
        let matched = match_triangles(&a, &b);
        let mut used_b: Vec<u32> = matched.iter().map(|m| m.to).collect();
        used_b.sort();
        used_b.dedup();
        assert_eq!(used_b.len(), b.triangles.len(), "every triangle of the larger mesh is used");
        assert_eq!(matched.len(), b.triangles.len());
    }

    #[test]
    fn empty_and_broken_meshes_are_errors() {
        let cube = Mesh::cube();
        assert_eq!(Morph::between(&Mesh::default(), &cube), Err(MorphError::EmptyMesh { which: "first" }));
        let mut bad = Mesh::cube();
        bad.triangles[5][2] = 40;
        assert_eq!(Morph::between(&cube, &bad), Err(MorphError::BadIndex { which: "second", triangle: 5 }));
    }
}
