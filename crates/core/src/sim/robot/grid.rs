//! The broad phase: each edge prepared once for the hot loop, and a uniform grid over the
//! arena whose cells list the edges near them.

use crate::sim::geom::{Segment, Vec2};

/// An edge prepared for the hot loop: what the squared distance to a point and the ray tests
/// need, computed once.
#[derive(Debug, Clone, Copy)]
pub(super) struct Prepared {
    /// `b − a`.
    pub(super) d: Vec2,
    /// 1 / |b − a|², or 0 for an edge of no length (so its distance is that to `a`).
    inv_len2: f64,
    /// The bounding box: min x, max x, min y, max y.
    pub(super) bbox: [f64; 4],
}

impl Prepared {
    pub(super) fn new(e: &Segment) -> Self {
        let d = e.b - e.a;
        let len2 = d.dot(d);
        Self {
            d,
            inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 },
            bbox: bounding_box(e),
        }
    }

    /// The squared distance from `p` to edge `e` (of which this is the preparation): a
    /// multiplication by the inverse squared length where [`Segment::dist_to_point`] divides,
    /// and no square root.
    pub(super) fn dist2(&self, e: &Segment, p: Vec2) -> f64 {
        let q = p - e.a;
        let t = (q.dot(self.d) * self.inv_len2).clamp(0.0, 1.0);
        let off = q - self.d * t;
        off.dot(off)
    }
}

/// The broad phase: a uniform grid over the arena whose every cell lists the edges that can
/// lie within `near` of a point in the cell. Built once per scene.
#[derive(Debug, Clone)]
pub(super) struct EdgeGrid {
    /// 1 / the cell's side.
    inv_cell: f64,
    nx: usize,
    ny: usize,
    /// For each cell, the range of `indices` holding its edges.
    spans: Vec<(u32, u32)>,
    indices: Vec<u32>,
    /// Every edge index, for points off the grid.
    all: Vec<u32>,
}

impl EdgeGrid {
    pub(super) fn new(edges: &[Segment], near: f64) -> Self {
        let (mut max_x, mut max_y) = (0.0f64, 0.0f64);
        for e in edges {
            max_x = max_x.max(e.a.x).max(e.b.x);
            max_y = max_y.max(e.a.y).max(e.b.y);
        }
        let cell = (near / 8.0)
            .max((max_x * max_y / 65_536.0).sqrt())
            .max(1e-3);
        let nx = (max_x / cell).ceil().max(1.0) as usize;
        let ny = (max_y / cell).ceil().max(1.0) as usize;
        let reach = near + cell * std::f64::consts::FRAC_1_SQRT_2;
        let centre =
            |i: usize, j: usize| Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
        // each edge visits only the cells of its bounding box widened by `reach` (a cell more
        // each way against rounding), so that building costs the edges' area, not cells × edges;
        // the test is the same, so every cell lists the same edges in the same order
        let range = |lo: f64, hi: f64, n: usize| {
            let first = ((lo - reach) / cell - 1.5).floor().max(0.0) as usize;
            let last = (((hi + reach) / cell + 0.5).ceil().max(0.0) as usize).min(n - 1);
            first..=last
        };
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (k, e) in edges.iter().enumerate() {
            let [min_x, max_x, min_y, max_y] = bounding_box(e);
            let prepared = Prepared::new(e);
            for j in range(min_y, max_y, ny) {
                for i in range(min_x, max_x, nx) {
                    if prepared.dist2(e, centre(i, j)) <= reach * reach {
                        pairs.push(((j * nx + i) as u32, k as u32));
                    }
                }
            }
        }
        // by cell, and within a cell by edge (the order edges were pushed in)
        let mut counts = vec![0u32; nx * ny];
        for &(c, _) in &pairs {
            counts[c as usize] += 1;
        }
        let mut spans = Vec::with_capacity(nx * ny);
        let mut next = Vec::with_capacity(nx * ny);
        let mut start = 0u32;
        for &count in &counts {
            spans.push((start, count));
            next.push(start);
            start += count;
        }
        let mut indices = vec![0u32; pairs.len()];
        for &(c, k) in &pairs {
            let at = &mut next[c as usize];
            indices[*at as usize] = k;
            *at += 1;
        }
        Self {
            inv_cell: 1.0 / cell,
            nx,
            ny,
            spans,
            indices,
            all: (0..edges.len() as u32).collect(),
        }
    }

    /// The indices of the edges that can be within `near` of `p`.
    pub(super) fn candidates(&self, p: Vec2) -> &[u32] {
        let (fx, fy) = (p.x * self.inv_cell, p.y * self.inv_cell);
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.nx as f64 && fy < self.ny as f64) {
            return &self.all;
        }
        let (start, len) = self.spans[fy as usize * self.nx + fx as usize];
        &self.indices[start as usize..(start + len) as usize]
    }
}

/// Min x, max x, min y, max y of a segment. Plain comparisons instead of `f64::min`: the same
/// for the finite coordinates of a scene, and cheaper.
pub(super) fn bounding_box(s: &Segment) -> [f64; 4] {
    let (min_x, max_x) = ordered(s.a.x, s.b.x);
    let (min_y, max_y) = ordered(s.a.y, s.b.y);
    [min_x, max_x, min_y, max_y]
}

/// The smaller and the larger of `u` and `v`.
pub(super) fn ordered(u: f64, v: f64) -> (f64, f64) {
    if u < v { (u, v) } else { (v, u) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid built cell by cell against every edge: what [`EdgeGrid::new`] builds edge by
    /// edge.
    fn brute_force_grid(edges: &[Segment], near: f64, like: &EdgeGrid) -> Vec<Vec<u32>> {
        let cell = 1.0 / like.inv_cell;
        let reach = near + cell * std::f64::consts::FRAC_1_SQRT_2;
        (0..like.ny)
            .flat_map(|j| (0..like.nx).map(move |i| (i, j)))
            .map(|(i, j)| {
                let q = Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
                (0..edges.len() as u32)
                    .filter(|&k| {
                        let e = &edges[k as usize];
                        Prepared::new(e).dist2(e, q) <= reach * reach
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn edge_grid_lists_what_the_brute_force_grid_lists() {
        use crate::rng::Prng;
        use rand::{RngExt, SeedableRng};
        let mut rng = Prng::seed_from_u64(16);
        for (side, n, near) in [(5.0, 40, 0.425), (60.0, 300, 0.425), (3.0, 20, 2.0)] {
            let mut edges = vec![
                Segment::new(Vec2::new(0.0, 0.0), Vec2::new(side, 0.0)),
                Segment::new(Vec2::new(side, 0.0), Vec2::new(side, side)),
            ];
            for _ in 0..n {
                let a = Vec2::new(rng.random_range(0.0..side), rng.random_range(0.0..side));
                let b = Vec2::new(
                    (a.x + rng.random_range(-1.0..1.0)).clamp(0.0, side),
                    (a.y + rng.random_range(-1.0..1.0)).clamp(0.0, side),
                );
                edges.push(Segment::new(a, b));
            }
            // a point edge too
            edges.push(Segment::new(Vec2::new(1.0, 1.0), Vec2::new(1.0, 1.0)));
            let grid = EdgeGrid::new(&edges, near);
            let cells: Vec<Vec<u32>> = grid
                .spans
                .iter()
                .map(|&(start, len)| grid.indices[start as usize..(start + len) as usize].to_vec())
                .collect();
            assert_eq!(
                cells,
                brute_force_grid(&edges, near, &grid),
                "{side} m, {n} edges"
            );
        }
    }
}
