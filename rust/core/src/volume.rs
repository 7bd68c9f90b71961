//! The volume several closed meshes enclose together (their union), measured by casting rays.
//!
//! Overlapping bellies each keep their own volume, but what a muscle of several bellies holds is
//! their union: adding their volumes counts the overlaps twice. Rays are cast along one
//! coordinate axis through a square grid of points covering the meshes; each triangle a ray
//! meets is an entry (facing the ray) or an exit (facing away), and sweeping a ray's hits in
//! depth order counts how many meshes it is inside: where the count is above zero the ray is in
//! the union. The union's volume is the sum of those lengths times each ray's cell area.
//!
//! Triangles are rasterised onto the grid, not intersected with every ray: a point on an edge
//! shared by two triangles belongs to exactly one of them (the edge rule below), so no crossing
//! is counted twice or lost. Hits are bucketed by ray with a counting sort and each ray's few
//! hits sorted in place, into buffers the measurer keeps: after the first frames, measuring
//! allocates nothing.

use glam::Vec3;

/// Grid points along the longer side of the meshes' bounds, seen along the rays: 0.7 mm apart
/// on the arm's long head of biceps. With 128 the short head's measured union wandered by
/// 0.47% over the elbow's flexion, with 192 by 0.28%, the rest of it the union's own change.
pub(crate) const RESOLUTION: f64 = 192.0;

/// One ray's crossing of a triangle.
#[derive(Clone, Copy, Debug, Default)]
struct Hit {
    ray: u32,
    depth: f32,
    /// +1 entering a mesh, −1 leaving it.
    step: i8,
}

/// Measures unions of closed meshes; keeps its buffers between measurements.
#[derive(Clone, Debug, Default)]
pub(crate) struct UnionVolume {
    hits: Vec<Hit>,
    sorted: Vec<Hit>,
    starts: Vec<u32>,
    /// One mesh's vertices in grid coordinates: each is shared by several triangles.
    projected: Vec<[f64; 3]>,
}

/// The grid of rays: along axis `along`, through points (i + ½, j + ½)·cell from `origin` in the
/// two other axes (`u`, `v`, in that cyclic order, so that (u, v, along) is right-handed).
struct Grid {
    along: usize,
    origin: [f64; 2],
    cell: f64,
    size: [usize; 2],
}

impl Grid {
    fn axes(&self) -> [usize; 3] {
        [(self.along + 1) % 3, (self.along + 2) % 3, self.along]
    }

    fn project(&self, p: Vec3) -> [f64; 3] {
        let [u, v, w] = self.axes();
        [
            (f64::from(p[u]) - self.origin[0]) / self.cell - 0.5,
            (f64::from(p[v]) - self.origin[1]) / self.cell - 0.5,
            f64::from(p[w]),
        ]
    }
}

/// Whether a point exactly on an edge from `a` to `b` of a counter-clockwise triangle belongs
/// to it: of the two triangles sharing an edge, which run it in opposite directions, exactly
/// one says yes.
fn owns_edge(a: [f64; 3], b: [f64; 3]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    dy > 0.0 || (dy == 0.0 && dx > 0.0)
}

impl UnionVolume {
    /// The volume the closed meshes `meshes` (positions and outward-wound triangles) enclose
    /// together, casting rays along coordinate axis `along` (0, 1 or 2) through points `cell`
    /// apart. A muscle keeps one cell size for all its frames, so that its frames measure
    /// alike and need about as many rays each.
    pub fn measure<'a>(
        &mut self,
        meshes: impl Iterator<Item = (&'a [Vec3], &'a [[u32; 3]])> + Clone,
        along: usize,
        cell: f64,
    ) -> f64 {
        let Some(grid) = grid_over(meshes.clone(), along, cell) else {
            return 0.0;
        };
        let rays = grid.size[0] * grid.size[1];
        let vertices = meshes.clone().map(|(p, _)| p.len()).max().unwrap_or(0);
        self.leave_room(meshes.clone().count(), rays, vertices);
        self.hits.clear();
        for (positions, triangles) in meshes {
            self.projected.clear();
            self.projected
                .extend(positions.iter().map(|&p| grid.project(p)));
            for t in triangles {
                let corners = t.map(|i| self.projected[i as usize]);
                rasterise(&grid, corners, &mut self.hits);
            }
        }
        self.bucket(rays);
        let mut total = 0.0;
        for ray in 0..rays {
            let (from, to) = (self.starts[ray] as usize, self.starts[ray + 1] as usize);
            let hits = &mut self.sorted[from..to];
            hits.sort_unstable_by(|a, b| a.depth.total_cmp(&b.depth));
            total += inside_length(hits);
        }
        total * grid.cell * grid.cell
    }

    /// Makes room for twice the rays, and as many hits as they can have: a ray crosses each of
    /// the convex bellies at most twice. The next frames, whose bounds change little, then need
    /// no more.
    fn leave_room(&mut self, meshes: usize, rays: usize, vertices: usize) {
        if self.projected.capacity() < vertices {
            self.projected.reserve(vertices);
        }
        let hits = 2 * meshes * 2 * rays;
        for buffer in [&mut self.hits, &mut self.sorted] {
            if buffer.capacity() < hits / 2 {
                buffer.reserve(hits - buffer.len());
            }
        }
        if self.starts.capacity() < rays + 1 {
            self.starts.reserve(2 * rays + 1 - self.starts.len());
        }
    }

    /// Groups the hits by ray into `sorted`, ray r's between `starts[r]` and `starts[r + 1]`.
    fn bucket(&mut self, rays: usize) {
        self.starts.clear();
        self.starts.resize(rays + 1, 0);
        for hit in &self.hits {
            self.starts[hit.ray as usize + 1] += 1;
        }
        for r in 0..rays {
            self.starts[r + 1] += self.starts[r];
        }
        self.sorted.clear();
        self.sorted.resize(self.hits.len(), Hit::default());
        // `starts[r]` serves as ray r's write cursor, then is moved back below.
        for hit in &self.hits {
            let cursor = &mut self.starts[hit.ray as usize];
            self.sorted[*cursor as usize] = *hit;
            *cursor += 1;
        }
        for r in (1..=rays).rev() {
            self.starts[r] = self.starts[r - 1];
        }
        self.starts[0] = 0;
    }
}

/// The grid of cells `cell` wide covering the meshes' bounds, seen along axis `along`; `None`
/// for no vertices or no cell size.
fn grid_over<'a>(
    meshes: impl Iterator<Item = (&'a [Vec3], &'a [[u32; 3]])>,
    along: usize,
    cell: f64,
) -> Option<Grid> {
    let (lo, hi) =
        meshes
            .flat_map(|(p, _)| p.iter())
            .fold(None, |bounds: Option<(Vec3, Vec3)>, &p| match bounds {
                None => Some((p, p)),
                Some((lo, hi)) => Some((lo.min(p), hi.max(p))),
            })?;
    let (u, v) = ((along + 1) % 3, (along + 2) % 3);
    let extent = [f64::from(hi[u] - lo[u]), f64::from(hi[v] - lo[v])];
    if cell.is_nan() || cell <= 0.0 {
        return None;
    }
    let size = extent.map(|e| (e / cell).ceil() as usize + 1);
    Some(Grid {
        along,
        origin: [f64::from(lo[u]), f64::from(lo[v])],
        cell,
        size,
    })
}

/// The cell size for meshes whose bounds are `extent` wide: [`RESOLUTION`] cells along the
/// longer side seen along axis `along`.
pub(crate) fn cell_for(extent: Vec3, along: usize) -> f64 {
    let (u, v) = ((along + 1) % 3, (along + 2) % 3);
    f64::from(extent[u].max(extent[v])) / RESOLUTION
}

/// Records the ray crossings of one triangle, its corners in grid coordinates (grid points at
/// whole numbers) and depth.
fn rasterise(grid: &Grid, corners: [[f64; 3]; 3], hits: &mut Vec<Hit>) {
    let [a, mut b, mut c] = corners;
    // Most triangles of a fine mesh cover no grid point at all: they are passed over first.
    // Grid coordinates are at least −½, so truncating them rounds towards the grid points.
    let (x_lo, x_hi) = (a[0].min(b[0]).min(c[0]), a[0].max(b[0]).max(c[0]));
    let (y_lo, y_hi) = (a[1].min(b[1]).min(c[1]), a[1].max(b[1]).max(c[1]));
    if x_hi < 0.0 || y_hi < 0.0 {
        return;
    }
    let up = |x: f64| {
        let t = x.max(0.0) as usize;
        t + usize::from((t as f64) < x)
    };
    let (i0, j0) = (up(x_lo), up(y_lo));
    let i1 = (x_hi as usize).min(grid.size[0] - 1);
    let j1 = (y_hi as usize).min(grid.size[1] - 1);
    if i0 > i1 || j0 > j1 {
        return;
    }
    let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if area == 0.0 {
        return;
    }
    // Wound counter-clockwise seen from behind the rays, an outward triangle faces along them:
    // the ray leaves its mesh there.
    let step = if area > 0.0 { -1 } else { 1 };
    if area < 0.0 {
        std::mem::swap(&mut b, &mut c);
    }
    let area = area.abs();
    // Each edge function, opposite corner `k`, at the first grid point of a row, and how it
    // changes from one grid point to the next along the row and down the rows.
    let edges = [(b, c), (c, a), (a, b)].map(|(p, q)| {
        let at = |x: f64, y: f64| (q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]);
        let origin = at(i0 as f64, j0 as f64);
        (origin, -(q[1] - p[1]), q[0] - p[0], owns_edge(p, q))
    });
    let inside = |e: f64, owned: bool| e > 0.0 || (e == 0.0 && owned);
    let depths = [a[2], b[2], c[2]];
    for (row, j) in (j0..=j1).enumerate() {
        let mut e = edges.map(|(origin, _, dy, _)| origin + row as f64 * dy);
        for i in i0..=i1 {
            if (0..3).all(|k| inside(e[k], edges[k].3)) {
                let depth = (e[0] * depths[0] + e[1] * depths[1] + e[2] * depths[2]) / area;
                hits.push(Hit {
                    ray: (j * grid.size[0] + i) as u32,
                    depth: depth as f32,
                    step,
                });
            }
            for (value, edge) in e.iter_mut().zip(&edges) {
                *value += edge.1;
            }
        }
    }
}

/// How far along a ray, its hits in depth order, it is inside at least one mesh.
fn inside_length(hits: &[Hit]) -> f64 {
    let (mut depth, mut total, mut entered) = (0i32, 0.0, 0.0);
    for hit in hits {
        let before = depth;
        depth += i32::from(hit.step);
        if before <= 0 && depth > 0 {
            entered = f64::from(hit.depth);
        } else if before > 0 && depth <= 0 {
            total += f64::from(hit.depth) - entered;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Mesh;

    fn sphere(centre: Vec3, radius: f32) -> Mesh {
        let mut m = Mesh::unit_sphere(4);
        for p in &mut m.positions {
            *p = centre + *p * radius;
        }
        m
    }

    #[test]
    fn one_mesh_measures_what_the_divergence_theorem_gives() {
        let m = Mesh::ellipsoid(4, 0.015, 0.01, 0.05);
        let mut union = UnionVolume::default();
        for along in 0..3 {
            let (lo, hi) = m.bounds();
            let cell = cell_for(hi - lo, along);
            let v = union.measure(
                std::iter::once((&m.positions[..], &m.triangles[..])),
                along,
                cell,
            );
            let want = m.volume();
            assert!(
                (v / want - 1.0).abs() < 1e-3,
                "rays along axis {along}: {v:e} m³, the mesh encloses {want:e} m³"
            );
        }
    }

    #[test]
    fn two_overlapping_spheres_count_their_lens_once() {
        // Unit spheres 1 apart: the lens they share is 5π/12 of the unit-sphere volume 4π/3.
        let (a, b) = (sphere(Vec3::ZERO, 1.0), sphere(Vec3::X, 1.0));
        let meshes = [&a, &b].map(|m| (&m.positions[..], &m.triangles[..]));
        let got = UnionVolume::default().measure(meshes.into_iter(), 2, 2.0 / RESOLUTION);
        let (one, lens) = (a.volume(), a.volume() * (5.0 / 16.0));
        let want = 2.0 * one - lens;
        assert!(
            (got / want - 1.0).abs() < 2e-3,
            "union {got:.5}, want 2·{one:.5} − {lens:.5} = {want:.5} (the sum is {:.5})",
            2.0 * one
        );
    }

    #[test]
    fn nested_meshes_measure_the_outer_one() {
        let (outer, inner) = (
            sphere(Vec3::ZERO, 1.0),
            sphere(Vec3::new(0.1, 0.0, 0.0), 0.5),
        );
        let meshes = [&outer, &inner].map(|m| (&m.positions[..], &m.triangles[..]));
        let got = UnionVolume::default().measure(meshes.into_iter(), 1, 2.0 / RESOLUTION);
        assert!(
            (got / outer.volume() - 1.0).abs() < 1e-3,
            "{got} against {}",
            outer.volume()
        );
    }
}
