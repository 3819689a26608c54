//! O(N) neighbour search: a uniform cell grid with particles bucketed by cell (counting sort), producing a flat,
//! deterministic neighbour list (CSR: offsets + indices).
//!
//! For particle `i` the list holds every `j != i` with `|x_i - x_j| < radius`, in increasing cell order and, within
//! a cell, increasing particle index. The order depends only on the positions, never on the thread count, so sums
//! over neighbours are bit-for-bit reproducible.

use crate::math::{Real, Vector};
use rayon::prelude::*;

/// Most cells a grid may have per particle before the cell size is enlarged (keeps memory O(N) for sparse sets).
const MAX_CELLS_PER_PARTICLE: usize = 8;

/// Offsets of a flat (CSR) list from the lengths of its rows: `offsets[0] = 0`, `offsets[i + 1] = offsets[i] +
/// len_i`. In `usize`: 3D models of 5-8e7 particles (below the model-size cap) hold more than 2^32 pairs, where
/// `u32` offsets would wrap and silently corrupt the lists.
pub fn csr_offsets(lengths: impl ExactSizeIterator<Item = usize>) -> Vec<usize> {
    let mut offsets = Vec::with_capacity(lengths.len() + 1);
    offsets.push(0usize);
    let mut total = 0usize;
    for len in lengths {
        total += len;
        offsets.push(total);
    }
    offsets
}

/// A flat neighbour list.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    offsets: Vec<usize>,
    indices: Vec<u32>,
    owners: Vec<u32>,
    radius: Real,
}

impl NeighbourList {
    /// Builds the list of all pairs closer than `radius`.
    pub fn build<const D: usize>(positions: &[Vector<D>], radius: Real) -> Self {
        Self::build_where(positions, radius, |_, _| true)
    }

    /// Builds the list of the pairs closer than `radius` of particles of different `body`: what a contact
    /// between bodies reads, without the far more numerous pairs within one body.
    pub fn build_between_bodies<const D: usize>(
        positions: &[Vector<D>],
        body: &[u16],
        radius: Real,
    ) -> Self {
        Self::build_where(positions, radius, |i, j| body[i] != body[j])
    }

    /// Builds the list of the pairs closer than `radius` for which `keep(i, j)` holds.
    fn build_where<const D: usize>(
        positions: &[Vector<D>],
        radius: Real,
        keep: impl Fn(usize, usize) -> bool + Sync,
    ) -> Self {
        let n = positions.len();
        if n == 0 {
            return NeighbourList {
                offsets: vec![0],
                indices: Vec::new(),
                owners: Vec::new(),
                radius,
            };
        }
        let grid = CellGrid::new(positions, radius);
        let lists: Vec<Vec<u32>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let mut out = Vec::with_capacity(32);
                grid.for_each_candidate(positions[i], |j| {
                    if j != i
                        && keep(i, j)
                        && (positions[j] - positions[i]).norm_squared() < radius * radius
                    {
                        out.push(j as u32);
                    }
                });
                out
            })
            .collect();
        let offsets = csr_offsets(lists.iter().map(Vec::len));
        let total = offsets[n];
        let mut indices = Vec::with_capacity(total);
        let mut owners = Vec::with_capacity(total);
        for (i, l) in lists.into_iter().enumerate() {
            indices.extend_from_slice(&l);
            owners.extend(std::iter::repeat_n(i as u32, l.len()));
        }
        NeighbourList {
            offsets,
            indices,
            owners,
            radius,
        }
    }

    /// Neighbours of particle `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
    }

    /// Every directed pair `(i, j)` of the list, in list order.
    pub fn pairs(&self) -> impl IndexedParallelIterator<Item = (usize, usize)> + '_ {
        self.owners
            .par_iter()
            .zip(self.indices.par_iter())
            .map(|(&i, &j)| (i as usize, j as usize))
    }

    /// The positions of particle `i`'s neighbours in the flat index array.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i]..self.offsets[i + 1]
    }

    /// Number of particles the list was built for.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when built for no particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total number of (directed) pairs.
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }

    /// The search radius the list was built with.
    pub fn radius(&self) -> Real {
        self.radius
    }
}

/// Particles bucketed in a uniform grid of cubic cells.
pub struct CellGrid<const D: usize> {
    origin: Vector<D>,
    cell_size: Real,
    dims: [usize; D],
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    /// Buckets `positions` into cells of side at least `radius`.
    pub fn new(positions: &[Vector<D>], radius: Real) -> Self {
        let n = positions.len();
        let mut lo = Vector::<D>::from_element(Real::INFINITY);
        let mut hi = Vector::<D>::from_element(Real::NEG_INFINITY);
        for p in positions {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let extent = hi - lo;
        let mut cell_size = radius.max(Real::MIN_POSITIVE);
        let cells_for =
            |s: Real| -> f64 { (0..D).map(|k| (extent[k] / s).floor() + 1.0).product() };
        let max_cells = (MAX_CELLS_PER_PARTICLE * n).max(64) as f64;
        while cells_for(cell_size) > max_cells {
            cell_size *= 1.25;
        }
        let mut dims = [1usize; D];
        for k in 0..D {
            dims[k] = (extent[k] / cell_size).floor() as usize + 1;
        }
        let cell_count: usize = dims.iter().product();
        let mut grid = CellGrid {
            origin: lo,
            cell_size,
            dims,
            cell_start: vec![0; cell_count + 1],
            sorted: vec![0; n],
        };
        let cells: Vec<usize> = positions.iter().map(|p| grid.cell_of(p)).collect();
        for &c in &cells {
            grid.cell_start[c + 1] += 1;
        }
        for c in 0..cell_count {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        let mut fill = grid.cell_start.clone();
        for (i, &c) in cells.iter().enumerate() {
            grid.sorted[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    fn coords(&self, p: &Vector<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let v = ((p[k] - self.origin[k]) / self.cell_size).floor();
            c[k] = (v.max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }

    fn linear(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + c[k];
        }
        idx
    }

    /// The cell index of a point (clamped to the grid).
    pub fn cell_of(&self, p: &Vector<D>) -> usize {
        self.linear(&self.coords(p))
    }

    /// Calls `f(j)` for every particle in the 3^D cells around `p`, in a fixed order.
    pub fn for_each_candidate(&self, p: Vector<D>, mut f: impl FnMut(usize)) {
        let c = self.coords(&p);
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for k in 0..D {
            lo[k] = c[k].saturating_sub(1);
            hi[k] = (c[k] + 1).min(self.dims[k] - 1);
        }
        let mut cur = lo;
        loop {
            let cell = self.linear(&cur);
            for &j in
                &self.sorted[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize]
            {
                f(j as usize);
            }
            // Odometer increment with the first axis fastest, matching `linear`'s layout.
            let mut k = 0;
            loop {
                if k == D {
                    return;
                }
                if cur[k] < hi[k] {
                    cur[k] += 1;
                    break;
                }
                cur[k] = lo[k];
                k += 1;
            }
        }
    }

    /// Particle indices ordered by cell (cells in layout order, index order within a cell): a permutation that
    /// puts spatial neighbours close in memory.
    pub fn sorted_order(&self) -> Vec<u32> {
        self.sorted.clone()
    }

    /// Calls `f(j)` for every particle within `radius` (at most the grid's cell size) of an arbitrary point.
    pub fn for_each_within(
        &self,
        positions: &[Vector<D>],
        p: Vector<D>,
        radius: Real,
        mut f: impl FnMut(usize),
    ) {
        debug_assert!(radius <= self.cell_size * (1.0 + 1e-12));
        self.for_each_candidate(p, |j| {
            if (positions[j] - p).norm_squared() < radius * radius {
                f(j)
            }
        });
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn offsets_past_four_billion_pairs_do_not_wrap() {
        // Three rows of 2e9 pairs each (only the lengths exist): a u32 offset would wrap after the second.
        let offsets = csr_offsets([2_000_000_000usize; 3].into_iter());
        assert_eq!(
            offsets,
            vec![0, 2_000_000_000, 4_000_000_000, 6_000_000_000]
        );
    }

    /// `n` points uniform in the unit cube, the same for the same seed (an LCG: no test dependency needed).
    pub(crate) fn pseudo_random_points<const D: usize>(n: usize, seed: u64) -> Vec<Vector<D>> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        };
        (0..n)
            .map(|_| Vector::<D>::from_fn(|_, _| next()))
            .collect()
    }

    fn brute_force<const D: usize>(p: &[Vector<D>], i: usize, r: Real) -> Vec<u32> {
        let mut v: Vec<u32> = (0..p.len())
            .filter(|&j| j != i && (p[j] - p[i]).norm_squared() < r * r)
            .map(|j| j as u32)
            .collect();
        v.sort();
        v
    }

    fn check<const D: usize>(n: usize, r: Real) {
        let p = pseudo_random_points::<D>(n, 7 + D as u64);
        let list = NeighbourList::build(&p, r);
        for i in 0..n {
            let mut got = list.of(i).to_vec();
            got.sort();
            assert_eq!(got, brute_force(&p, i, r), "particle {i}");
        }
    }

    #[test]
    fn matches_brute_force_2d_3d() {
        check::<2>(600, 0.07);
        check::<3>(600, 0.15);
        check::<1>(200, 0.02);
    }

    #[test]
    fn exact_radius_is_excluded_and_nearby_included() {
        // Pairs at exactly r are outside (strict <); at r(1 - 1e-4) inside; at r(1 + 1e-4) outside.
        let r = 0.5;
        for (d, inside) in [
            (r, false),
            (r * (1.0 - 1e-4), true),
            (r * (1.0 + 1e-4), false),
        ] {
            let p = vec![Vector::<2>::new(0.1, 0.2), Vector::<2>::new(0.1 + d, 0.2)];
            let list = NeighbourList::build(&p, r);
            assert_eq!(list.of(0).len() == 1, inside, "distance {d}");
        }
    }

    #[test]
    fn sparse_sets_keep_grid_small() {
        let p = vec![
            Vector::<3>::new(0.0, 0.0, 0.0),
            Vector::<3>::new(1000.0, 1000.0, 1000.0),
        ];
        let list = NeighbourList::build(&p, 1e-3);
        assert_eq!(list.pair_count(), 0);
    }
}
