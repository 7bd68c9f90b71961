//! Indexed triangle meshes and the subdivided-cube ellipsoid of the original report.
//!
//! A mesh is a list of positions and a list of counter-clockwise triangles (seen from outside),
//! so that `(p1 - p0) × (p2 - p0)` points outward. Every generator here shares vertices
//! between triangles, which keeps meshes closed and lets morphing and smooth shading find
//! neighbours by index.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

/// A position's bits as a hash key, with −0 and +0 one key.
pub fn position_key(p: Vec3) -> [u32; 3] {
    p.to_array().map(|c| (c + 0.0).to_bits())
}

/// The axis-aligned bounds (min, max) of `positions`; `None` for none.
pub fn bounds_of(positions: &[Vec3]) -> Option<(Vec3, Vec3)> {
    let &first = positions.first()?;
    Some(
        positions
            .iter()
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
    )
}

/// The longest edge of a triangle list (0 for none): what `detail` bounds level by level.
pub fn longest_edge(positions: &[Vec3], triangles: &[[u32; 3]]) -> f32 {
    triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(a, b)| positions[a as usize].distance(positions[b as usize]))
        .fold(0.0, f32::max)
}

/// Volume enclosed by a closed, outward-wound triangle list, by the divergence theorem in f64:
/// exact for any closed, consistently wound mesh, whatever its shape or position. Measuring from
/// the first vertex rather than the origin keeps the f64 products small.
pub fn enclosed_volume(positions: &[Vec3], triangles: &[[u32; 3]]) -> f64 {
    let reference = positions.first().map_or(DVec3::ZERO, |p| p.as_dvec3());
    triangles
        .iter()
        .map(|&[a, b, c]| {
            let p = positions[a as usize].as_dvec3() - reference;
            let q = positions[b as usize].as_dvec3() - reference;
            let r = positions[c as usize].as_dvec3() - reference;
            p.dot(q.cross(r))
        })
        .sum::<f64>()
        / 6.0
}

/// An indexed triangle mesh: positions, and triangles counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Each triangle's three indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

/// What is wrong with a mesh that should enclose a volume.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TopologyError {
    /// A triangle uses a vertex the mesh does not have.
    IndexOutOfRange {
        /// The triangle's index.
        triangle: usize,
        /// The vertex index it uses.
        index: u32,
        /// Vertices in the mesh.
        vertices: usize,
    },
    /// A triangle uses one vertex twice.
    DegenerateTriangle {
        /// The triangle's index.
        triangle: usize,
    },
    /// A directed edge used by two triangles: neighbours disagree about winding.
    InconsistentWinding {
        /// The vertex the directed edge leaves.
        from: u32,
        /// The vertex it reaches.
        to: u32,
    },
    /// An edge with no triangle on its other side.
    OpenEdge {
        /// The vertex the directed edge leaves.
        from: u32,
        /// The vertex it reaches.
        to: u32,
    },
}

impl std::fmt::Display for TopologyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::IndexOutOfRange { triangle, index, vertices } => write!(
                f,
                "triangle {triangle} uses vertex {index}, but the mesh has {vertices} vertices"
            ),
            Self::DegenerateTriangle { triangle } => {
                write!(f, "triangle {triangle} repeats a vertex")
            }
            Self::InconsistentWinding { from, to } => write!(
                f,
                "edge {from}→{to} is used twice in the same direction: neighbouring triangles are wound inconsistently"
            ),
            Self::OpenEdge { from, to } => {
                write!(f, "edge {from}→{to} has no triangle on its other side: the mesh is not closed")
            }
        }
    }
}

impl std::error::Error for TopologyError {}

impl Mesh {
    /// The unit cube's 12 triangles, each face split along one diagonal, wound outward.
    pub fn cube() -> Mesh {
        let positions = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { -1.0 } else { 1.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { -1.0 } else { 1.0 },
                )
            })
            .collect();
        // Corner i has x from bit 0, y from bit 1, z from bit 2.
        let quads: [[u32; 4]; 6] = [
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
            [0, 2, 3, 1], // -z
            [4, 5, 7, 6], // +z
        ];
        let triangles = quads
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        Mesh {
            positions,
            triangles,
        }
    }

    /// The report's sphere: the cube subdivided `depth` times (each triangle into four, sharing
    /// edge midpoints), every vertex pushed onto the unit sphere. Has 12·4^depth triangles and
    /// 6·4^depth + 2 vertices.
    pub fn unit_sphere(depth: u32) -> Mesh {
        Mesh::unit_sphere_levels(depth).0
    }

    /// [`Mesh::unit_sphere`] of `depth`, with the triangles of every shallower depth (0 first):
    /// subdividing keeps a mesh's vertices first and in order, so depth d's triangles index the
    /// same points of the deeper sphere, and draw the sphere of depth d from its vertices.
    pub fn unit_sphere_levels(depth: u32) -> (Mesh, Vec<Vec<[u32; 3]>>) {
        let mut mesh = Mesh::cube();
        let mut coarser = Vec::with_capacity(depth as usize);
        for _ in 0..depth {
            let finer = mesh.subdivided();
            coarser.push(std::mem::take(&mut mesh.triangles));
            mesh = finer;
        }
        for p in &mut mesh.positions {
            *p = p.normalize();
        }
        (mesh, coarser)
    }

    /// An ellipsoid with semi-axes `a` (x), `b` (y) and `c` (z, the muscle's long axis).
    pub fn ellipsoid(depth: u32, a: f32, b: f32, c: f32) -> Mesh {
        let mut mesh = Mesh::unit_sphere(depth);
        let scale = Vec3::new(a, b, c);
        for p in &mut mesh.positions {
            *p *= scale;
        }
        mesh
    }

    /// Splits every triangle into four; midpoints are shared between the two triangles of an
    /// edge so the result stays closed.
    pub fn subdivided(&self) -> Mesh {
        let mut positions = self.positions.clone();
        positions.reserve(self.triangles.len() * 3 / 2);
        let mut triangles = Vec::with_capacity(self.triangles.len() * 4);
        let mut midpoints: HashMap<(u32, u32), u32> =
            HashMap::with_capacity(self.triangles.len() * 2);
        let mut midpoint = |i: u32, j: u32, positions: &mut Vec<Vec3>| -> u32 {
            let key = (i.min(j), i.max(j));
            *midpoints.entry(key).or_insert_with(|| {
                positions.push((positions[i as usize] + positions[j as usize]) * 0.5);
                (positions.len() - 1) as u32
            })
        };
        for &[a, b, c] in &self.triangles {
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            triangles.extend_from_slice(&[[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        Mesh {
            positions,
            triangles,
        }
    }

    /// The corner positions of triangle `t`, in winding order.
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Enclosed volume by the divergence theorem (see [`enclosed_volume`]).
    pub fn volume(&self) -> f64 {
        enclosed_volume(&self.positions, &self.triangles)
    }

    /// Checks that the mesh is closed and consistently wound: every directed edge occurs exactly
    /// once and so does its reverse.
    pub fn check_closed(&self) -> Result<(), TopologyError> {
        let n = self.positions.len();
        let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(self.triangles.len() * 3);
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(TopologyError::IndexOutOfRange {
                    triangle: t,
                    index,
                    vertices: n,
                });
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] {
                return Err(TopologyError::DegenerateTriangle { triangle: t });
            }
            for k in 0..3 {
                let edge = (tri[k], tri[(k + 1) % 3]);
                let count = edges.entry(edge).or_insert(0);
                *count += 1;
                if *count > 1 {
                    return Err(TopologyError::InconsistentWinding {
                        from: edge.0,
                        to: edge.1,
                    });
                }
            }
        }
        match edges.keys().find(|&&(a, b)| !edges.contains_key(&(b, a))) {
            Some(&(from, to)) => Err(TopologyError::OpenEdge { from, to }),
            None => Ok(()),
        }
    }

    /// Axis-aligned bounds (min, max); both zero for an empty mesh.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        bounds_of(&self.positions).unwrap_or((Vec3::ZERO, Vec3::ZERO))
    }

    /// Merges vertices at exactly the same position, so parts that were stored separately (OBJ
    /// groups, glTF seams) share their edges again; triangles that collapse are dropped.
    pub fn welded(&self) -> Mesh {
        self.welded_by(|i| position_key(self.positions[i])).0
    }

    /// Merges vertices whose `key` is equal, keeping the first of each; returns the welded mesh
    /// and, for each of its vertices, the index of the vertex it was kept from. Triangles that
    /// collapse are dropped. Sorts indices rather than hashing keys: at the import limit (six
    /// million vertices) that is three index arrays instead of a hash table several times larger.
    pub fn welded_by<K: Ord>(&self, key: impl Fn(usize) -> K) -> (Mesh, Vec<usize>) {
        let n = self.positions.len();
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.sort_unstable_by_key(|&i| (key(i as usize), i));
        // Each vertex's representative: the first vertex with its key.
        let mut first = vec![0u32; n];
        let mut group = 0;
        while group < n {
            let representative = order[group];
            let k = key(representative as usize);
            let mut end = group + 1;
            while end < n && key(order[end] as usize) == k {
                end += 1;
            }
            for &i in &order[group..end] {
                first[i as usize] = representative;
            }
            group = end;
        }
        // Kept vertices in file order; `order` is reused for their new indices.
        let mut kept = Vec::new();
        for i in 0..n {
            if first[i] as usize == i {
                order[i] = kept.len() as u32;
                kept.push(i);
            }
        }
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|i| order[first[i as usize] as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
            .collect();
        let positions = kept.iter().map(|&i| self.positions[i]).collect();
        (
            Mesh {
                positions,
                triangles,
            },
            kept,
        )
    }

    /// Appends another mesh's triangles, re-indexed, so several parts can be drawn as one.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subdivided_cube_has_twelve_times_four_to_the_n_triangles() {
        for depth in 0..=crate::limits::MAX_DEPTH {
            let mesh = Mesh::unit_sphere(depth);
            let expected = 12 * 4usize.pow(depth);
            assert_eq!(mesh.triangles.len(), expected, "depth {depth}");
            assert_eq!(
                mesh.positions.len(),
                6 * 4usize.pow(depth) + 2,
                "depth {depth}: vertices"
            );
        }
    }

    #[test]
    fn shallower_spheres_are_drawn_from_the_deepest_ones_vertices() {
        let depth = crate::limits::MAX_DEPTH;
        let (mesh, coarser) = Mesh::unit_sphere_levels(depth);
        assert_eq!(mesh, Mesh::unit_sphere(depth));
        assert_eq!(coarser.len(), depth as usize);
        for (d, triangles) in coarser.iter().enumerate() {
            let shallow = Mesh::unit_sphere(d as u32);
            assert_eq!(triangles, &shallow.triangles, "depth {d}: triangles");
            assert_eq!(
                shallow.positions[..],
                mesh.positions[..shallow.positions.len()],
                "depth {d}: its vertices come first in the deepest sphere"
            );
        }
    }

    #[test]
    fn ellipsoid_vertices_lie_on_the_surface() {
        let (a, b, c) = (1.5f32, 1.0f32, 5.0f32);
        for depth in 0..=crate::limits::MAX_DEPTH {
            let mesh = Mesh::ellipsoid(depth, a, b, c);
            let worst = mesh
                .positions
                .iter()
                .map(|p| {
                    let q = p.as_dvec3();
                    ((q.x / a as f64).powi(2) + (q.y / b as f64).powi(2) + (q.z / c as f64).powi(2)
                        - 1.0)
                        .abs()
                })
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-6,
                "depth {depth}: a vertex is {worst:e} off the ellipsoid"
            );
        }
    }

    #[test]
    fn subdivided_meshes_are_closed_and_wound_outward() {
        for depth in 0..=crate::limits::MAX_DEPTH {
            let mesh = Mesh::ellipsoid(depth, 1.5, 1.0, 5.0);
            mesh.check_closed()
                .unwrap_or_else(|e| panic!("depth {depth}: {e}"));
            let outward = (0..mesh.triangles.len()).all(|t| {
                let [p, q, r] = mesh.triangle(t);
                (q - p).cross(r - p).dot(p + q + r) > 0.0
            });
            assert!(outward, "depth {depth}: some triangle faces inward");
            assert!(mesh.volume() > 0.0, "depth {depth}: negative volume");
        }
    }

    #[test]
    fn volume_converges_to_the_ellipsoid_formula() {
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 1.5 * 1.0 * 5.0;
        let v7 = Mesh::ellipsoid(7, 1.5, 1.0, 5.0).volume();
        assert!(
            (v7 - exact).abs() / exact < 1e-3,
            "depth 7 volume {v7} vs {exact}"
        );
        assert!((Mesh::cube().volume() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn welding_rejoins_faces_stored_apart() {
        let cube = Mesh::cube();
        let mut apart = Mesh::default();
        for t in &cube.triangles {
            apart.append(&Mesh {
                positions: t.map(|i| cube.positions[i as usize]).to_vec(),
                triangles: vec![[0, 1, 2]],
            });
        }
        assert!(apart.check_closed().is_err());
        let welded = apart.welded();
        assert_eq!((welded.positions.len(), welded.triangles.len()), (8, 12));
        welded.check_closed().unwrap();
        assert!((welded.volume() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn closedness_check_finds_open_and_flipped_meshes() {
        let mut open = Mesh::cube();
        open.triangles.pop();
        assert!(matches!(
            open.check_closed(),
            Err(TopologyError::OpenEdge { .. })
        ));
        let mut flipped = Mesh::cube();
        flipped.triangles[0].swap(1, 2);
        assert!(matches!(
            flipped.check_closed(),
            Err(TopologyError::InconsistentWinding { .. })
        ));
        let mut bad = Mesh::cube();
        bad.triangles[3][1] = 99;
        assert!(matches!(
            bad.check_closed(),
            Err(TopologyError::IndexOutOfRange { index: 99, .. })
        ));
    }
}
