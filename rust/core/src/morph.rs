//! Morphing: frames as linear blends V(t) = (1 − t)·V0 + t·V1 of a relaxed and a final mesh,
//! the original method, kept beside exact frames for comparison (blending does not keep volume;
//! a test in `scene` reports how far it drifts).
//!
//! A blend needs a vertex correspondence. Two meshes with the same topology (the same vertex
//! count and triangle list: two poses of one rig, or a glTF morph target) correspond by index.
//! Otherwise triangles are matched, with both meshes' bounding boxes scaled to the unit cube
//! (so that shortening and widening do not count as travel): every candidate pair of a triangle
//! from each mesh (a triangle and its nearest in the other) is weighed by its travel — the summed
//! distance its three vertices move — under the best of the three rotations of the second
//! triangle's vertices that keep its winding; pairs are taken greedily, cheapest first, each
//! triangle at most once. The morph's vertices are then the distinct (from,
//! to) vertex pairs the matched triangles use, so a perfect match rebuilds the shared topology;
//! meshes that do not correspond that well blend with cracks where neighbours were matched
//! apart, which is the method's known weakness and why exact frames are the default.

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
    /// The meshes share topology: vertex i of one is vertex i of the other.
    ByIndex,
    /// Triangles of one mesh were matched to triangles of the other.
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

/// Why two meshes cannot be morphed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MorphError {
    /// A mesh has no triangles.
    EmptyMesh {
        /// Which mesh: `"first"` or `"second"`.
        which: &'static str,
    },
    /// A triangle names a vertex the mesh does not have.
    BadIndex {
        /// Which mesh: `"first"` or `"second"`.
        which: &'static str,
        /// The triangle's index in that mesh.
        triangle: usize,
    },
}

impl std::fmt::Display for MorphError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MorphError::EmptyMesh { which } => write!(f, "the {which} mesh has no triangles"),
            MorphError::BadIndex { which, triangle } => {
                write!(
                    f,
                    "triangle {triangle} of the {which} mesh names a vertex it does not have"
                )
            }
        }
    }
}

impl std::error::Error for MorphError {}

/// Two meshes in vertex correspondence, ready to blend.
#[derive(Clone, Debug, PartialEq)]
pub struct Morph {
    /// Vertex positions at t = 0.
    pub from: Vec<Vec3>,
    /// Vertex positions at t = 1, one for each of `from`.
    pub to: Vec<Vec3>,
    /// Triangles over the morph's vertices, the same at every t.
    pub triangles: Vec<[u32; 3]>,
    /// How the two meshes were put in correspondence.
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
        Mesh {
            positions,
            triangles: self.triangles.clone(),
        }
    }
}

fn check(mesh: &Mesh, which: &'static str) -> Result<(), MorphError> {
    if mesh.triangles.is_empty() {
        return Err(MorphError::EmptyMesh { which });
    }
    match mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&i| i as usize >= mesh.positions.len()))
    {
        Some(triangle) => Err(MorphError::BadIndex { which, triangle }),
        None => Ok(()),
    }
}

/// Candidates weighed per triangle: enough that a triangle's true partner is nearly always
/// among them, few enough that sorting every candidate pair stays cheap.
const CANDIDATES: usize = 8;
const MAX_CANDIDATES: usize = 64;

/// Greedy edge-sorting bipartite matching of `from`'s triangles to `to`'s. Every triangle of
/// the smaller mesh is matched once; each leftover triangle of the larger one is paired with the
/// cheapest triangle of the other, so that both surfaces stay covered.
pub fn match_triangles(from: &Mesh, to: &Mesh) -> Vec<TriangleMatch> {
    let (a, b) = (normalised_triangles(from), normalised_triangles(to));
    let a_keys: Vec<Vec3> = a.iter().map(centroid).collect();
    let b_keys: Vec<Vec3> = b.iter().map(centroid).collect();
    let mut a_free: Vec<u32> = (0..a.len() as u32).collect();
    let mut b_free: Vec<u32> = (0..b.len() as u32).collect();
    let mut matches = Vec::with_capacity(a.len().max(b.len()));
    let mut a_taken = vec![false; a.len()];
    let mut b_taken = vec![false; b.len()];
    // Each round matches at least the cheapest candidate pair, so the rounds end. Triangles left
    // over are those whose near partners others took; later rounds look further for them.
    let mut candidates = CANDIDATES;
    while !a_free.is_empty() && !b_free.is_empty() {
        let tree = NearTree::new(&b_keys, &b_free);
        let mut edges: Vec<(f32, u32, u32, u8)> = Vec::with_capacity(a_free.len() * candidates);
        for &i in &a_free {
            for j in tree.nearest(a_keys[i as usize], candidates) {
                let (travel, rotation) = least_travel(&a[i as usize], &b[j as usize]);
                edges.push((travel, i, j, rotation));
            }
        }
        edges.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (_, i, j, rotation) in edges {
            if !a_taken[i as usize] && !b_taken[j as usize] {
                a_taken[i as usize] = true;
                b_taken[j as usize] = true;
                matches.push(TriangleMatch {
                    from: i,
                    to: j,
                    rotation,
                });
            }
        }
        a_free.retain(|&i| !a_taken[i as usize]);
        b_free.retain(|&j| !b_taken[j as usize]);
        candidates = (candidates * 2).min(MAX_CANDIDATES);
    }
    let all_a: Vec<u32> = (0..a.len() as u32).collect();
    let all_b: Vec<u32> = (0..b.len() as u32).collect();
    if !a_free.is_empty() {
        let tree = NearTree::new(&b_keys, &all_b);
        for &i in &a_free {
            let (travel_rot, j) = cheapest(
                &a[i as usize],
                &b,
                tree.nearest(a_keys[i as usize], CANDIDATES),
                false,
            );
            matches.push(TriangleMatch {
                from: i,
                to: j,
                rotation: travel_rot,
            });
        }
    }
    if !b_free.is_empty() {
        let tree = NearTree::new(&a_keys, &all_a);
        for &j in &b_free {
            let (rotation, i) = cheapest(
                &b[j as usize],
                &a,
                tree.nearest(b_keys[j as usize], CANDIDATES),
                true,
            );
            matches.push(TriangleMatch {
                from: i,
                to: j,
                rotation,
            });
        }
    }
    matches
}

/// The candidate of least travel for a leftover triangle `t`, and the rotation to use. When
/// `reversed`, `t` belongs to the second mesh, and the rotation is expressed from the first.
fn cheapest(
    t: &[Vec3; 3],
    others: &[[Vec3; 3]],
    candidates: Vec<u32>,
    reversed: bool,
) -> (u8, u32) {
    candidates
        .into_iter()
        .map(|c| {
            let o = &others[c as usize];
            let (travel, rotation) = if reversed {
                least_travel(o, t)
            } else {
                least_travel(t, o)
            };
            (travel, rotation, c)
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map_or((0, 0), |(_, rotation, c)| (rotation, c))
}

fn centroid(t: &[Vec3; 3]) -> Vec3 {
    (t[0] + t[1] + t[2]) / 3.0
}

/// The mesh's triangles with its bounding box scaled to the unit cube. A muscle that shortens
/// and widens keeps each triangle's place in its box, so matching there pairs true partners
/// even when contraction has moved them further than their neighbours are apart.
fn normalised_triangles(mesh: &Mesh) -> Vec<[Vec3; 3]> {
    let (lo, hi) = mesh.bounds();
    let size = (hi - lo).max(Vec3::splat(f32::MIN_POSITIVE));
    (0..mesh.triangles.len())
        .map(|t| mesh.triangle(t).map(|p| (p - lo) / size))
        .collect()
}

/// The least summed vertex distance from `a` to `b` over b's three winding-preserving rotations.
fn least_travel(a: &[Vec3; 3], b: &[Vec3; 3]) -> (f32, u8) {
    (0..3u8)
        .map(|r| {
            let travel = (0..3)
                .map(|k| a[k].distance(b[(k + r as usize) % 3]))
                .sum::<f32>();
            (travel, r)
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .unwrap_or((0.0, 0))
}

/// A k-d tree over triangles' search keys, for finding a triangle's near neighbours. Implicit: the
/// slice itself is the tree, each median splitting its range on the axis its depth picks.
struct NearTree {
    nodes: Vec<(Vec3, u32)>,
}

impl NearTree {
    fn new(keys: &[Vec3], members: &[u32]) -> NearTree {
        let mut nodes: Vec<(Vec3, u32)> = members.iter().map(|&i| (keys[i as usize], i)).collect();
        split(&mut nodes, 0);
        NearTree { nodes }
    }

    /// The `k` members nearest `p`.
    fn nearest(&self, p: Vec3, k: usize) -> Vec<u32> {
        let mut best: Vec<(f32, u32)> = Vec::with_capacity(k + 1);
        search(&self.nodes, 0, p, k, &mut best);
        best.into_iter().map(|(_, i)| i).collect()
    }
}

fn split(nodes: &mut [(Vec3, u32)], depth: usize) {
    if nodes.len() <= 1 {
        return;
    }
    let axis = depth % 3;
    let mid = nodes.len() / 2;
    nodes.select_nth_unstable_by(mid, |a, b| a.0[axis].total_cmp(&b.0[axis]));
    let (below, above) = nodes.split_at_mut(mid);
    split(below, depth + 1);
    split(&mut above[1..], depth + 1);
}

/// Keeps `best` the k nearest seen so far, sorted by squared distance.
fn search(nodes: &[(Vec3, u32)], depth: usize, p: Vec3, k: usize, best: &mut Vec<(f32, u32)>) {
    if nodes.is_empty() {
        return;
    }
    let mid = nodes.len() / 2;
    let (q, id) = nodes[mid];
    let d2 = q.distance_squared(p);
    if best.len() < k || d2 < best[best.len() - 1].0 {
        let at = best.partition_point(|&(d, _)| d <= d2);
        best.insert(at, (d2, id));
        best.truncate(k);
    }
    let axis = depth % 3;
    let offset = p[axis] - q[axis];
    let (near, far) = if offset < 0.0 {
        (&nodes[..mid], &nodes[mid + 1..])
    } else {
        (&nodes[mid + 1..], &nodes[..mid])
    };
    search(near, depth + 1, p, k, best);
    if best.len() < k || offset * offset < best[best.len() - 1].0 {
        search(far, depth + 1, p, k, best);
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A reproducible shuffle (a linear congruential generator), so the test needs no crate.
    fn shuffled(mesh: &Mesh, seed: u64) -> Mesh {
        let mut state = seed;
        let mut next = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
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
        let mut triangles: Vec<[u32; 3]> = mesh
            .triangles
            .iter()
            .map(|t| t.map(|i| new_index[i as usize]))
            .collect();
        for i in (1..triangles.len()).rev() {
            let j = next(i + 1);
            triangles.swap(i, j);
        }
        for t in &mut triangles {
            t.rotate_left(next(3));
        }
        Mesh {
            positions,
            triangles,
        }
    }

    /// Each morph vertex's (from, to) pair, sorted, to compare correspondences independently of
    /// numbering.
    fn pairs(m: &Morph) -> Vec<([u32; 3], [u32; 3])> {
        let mut p: Vec<_> = m
            .from
            .iter()
            .zip(&m.to)
            .map(|(a, b)| {
                (
                    a.to_array().map(f32::to_bits),
                    b.to_array().map(f32::to_bits),
                )
            })
            .collect();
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
        assert!(
            half.positions[17].distance(expected) < 1e-6,
            "{} vs {expected}",
            half.positions[17]
        );
    }

    pub(crate) fn assert_matched_back(relaxed: &Mesh, contracted: &Mesh, seed: u64) {
        let truth = Morph::between(relaxed, contracted).unwrap();
        let morph = Morph::between(relaxed, &shuffled(contracted, seed)).unwrap();
        assert_eq!(morph.correspondence, Correspondence::MatchedTriangles);
        assert_eq!(morph.triangles.len(), relaxed.triangles.len());
        assert_eq!(
            morph.from.len(),
            relaxed.positions.len(),
            "seed {seed}: welding should rebuild the shared vertices"
        );
        let (got, want) = (pairs(&morph), pairs(&truth));
        let wrong = got.iter().zip(&want).filter(|(a, b)| a != b).count();
        assert!(
            wrong == 0,
            "seed {seed}: {wrong} of {} vertex pairs differ from the true correspondence",
            want.len()
        );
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
    fn shuffled_triangles_of_a_contracted_ellipsoid_are_matched_back_exactly() {
        // The full isotonic contraction: 30% shorter, wider to keep volume.
        let relaxed = Mesh::ellipsoid(4, 1.5, 1.0, 5.0);
        let w = (1.0f32 / 0.7).sqrt();
        let contracted = Mesh::ellipsoid(4, 1.5 * w, w, 3.5);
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
        assert_eq!(
            used_b.len(),
            b.triangles.len(),
            "every triangle of the larger mesh is used"
        );
        assert_eq!(matched.len(), b.triangles.len());
    }

    #[test]
    fn empty_and_broken_meshes_are_errors() {
        let cube = Mesh::cube();
        assert_eq!(
            Morph::between(&Mesh::default(), &cube),
            Err(MorphError::EmptyMesh { which: "first" })
        );
        let mut bad = Mesh::cube();
        bad.triangles[5][2] = 40;
        assert_eq!(
            Morph::between(&cube, &bad),
            Err(MorphError::BadIndex {
                which: "second",
                triangle: 5
            })
        );
    }
}
