//! The reference configuration: pairs within one body, reference volumes and the corrected reference kernel
//! gradient, computed once.
//!
//! For the pairs (i, j) of one body with `|X_i - X_j| < 2h`: `g_ij = grad_X W(X_i - X_j, h)` (uncorrected),
//! `M0_i = sum_j V0_j (X_j - X_i) (x) g_ij` and `B0_i = M0_i^-1`, the same matrix form as the CSPM correction of
//! the updated-Lagrangian solver ([`crate::equations::kinematics`]): the corrected gradient `B0_i^T g_ij`
//! reproduces the gradient of any linear field of the reference coordinates exactly, surfaces included.

use crate::equations::kinematics::MIN_CORRECTION_DETERMINANT;
use crate::kernel::Kernel;
use crate::math::{try_inverse, Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use rayon::prelude::*;

/// One pair (i, j) of the reference configuration, seen from i.
#[derive(Clone, Copy, Debug)]
pub struct ReferencePair<const D: usize> {
    /// The neighbour j.
    pub j: u32,
    /// The periodic image of j that the pair reaches: `X_j + image * period e_z`
    /// ([`ReferencePairs::build_periodic`]); 0 without periodicity.
    pub image: i8,
    /// `g_ij = grad_X W(X_i - X_j, h)`, uncorrected, 1/m^(D+1).
    pub grad_w: Vector<D>,
    /// `V0_i V0_j W(|X_i - X_j|, h) / |X_i - X_j|^2`, m^(D-2): the pair's hourglass-control weight
    /// ([`super::hourglass`]) without the body's `alpha E`; constant, as everything here.
    pub hourglass_weight: Real,
}

/// The pairs of every particle within its own body in the reference configuration (a flat list, offsets +
/// pairs), in the deterministic order of [`NeighbourList`]. Never rebuilt: the TL neighbourhood is fixed.
#[derive(Clone, Debug, Default)]
pub struct ReferencePairs<const D: usize> {
    offsets: Vec<usize>,
    pairs: Vec<ReferencePair<D>>,
    /// The period along z of [`Self::build_periodic`]; 0 when the neighbourhoods do not wrap.
    period: Real,
}

impl<const D: usize> ReferencePairs<D> {
    /// The pairs of the same body closer than the support of kernel `K` at the reference positions, with the
    /// reference volumes `volume` and each particle's smoothing length `h`: a pair (i, j) has the mean
    /// `h_ij = (h_i + h_j) / 2` (symmetric, so `g_ji = -g_ij`), and is kept while `|X_ij| < support h_ij`.
    pub fn build<K: Kernel>(
        reference: &[Vector<D>],
        body: &[u16],
        volume: &[Real],
        h: &[Real],
    ) -> Self {
        let uniform = h.iter().all(|&x| x == h[0]);
        let (list, graded) = match h.first() {
            Some(&h0) if uniform => (NeighbourList::build(reference, K::SUPPORT * h0), Vec::new()),
            _ => (
                NeighbourList::default(),
                graded_rows(reference, h, K::SUPPORT),
            ),
        };
        let row = |i: usize| -> &[u32] {
            if uniform {
                list.of(i)
            } else {
                &graded[i]
            }
        };
        let per_particle: Vec<Vec<ReferencePair<D>>> = (0..reference.len())
            .into_par_iter()
            .map(|i| {
                row(i)
                    .iter()
                    .copied()
                    .filter(|&j| body[j as usize] == body[i])
                    .map(|j| {
                        let h_ij = 0.5 * (h[i] + h[j as usize]);
                        pair::<K, D>(i, j, 0, reference[i] - reference[j as usize], volume, h_ij)
                    })
                    .collect()
            })
            .collect();
        Self::from_rows(per_particle, 0.0)
    }

    /// [`Self::build`] for uniform particles whose neighbourhoods wrap along z with `period`: particle j is
    /// also found at `X_j + k period e_z` for every whole k, so that the planes z0 and z0 + period are one
    /// (a slice of a body that is the same all along z, as plane strain takes it). Every image within the
    /// support is a pair of its own, the particle's own images included when the period is shorter than the
    /// support. Rows are in rising (j, image).
    pub fn build_periodic<K: Kernel>(
        reference: &[Vector<D>],
        body: &[u16],
        volume: &[Real],
        h: Real,
        period: Real,
    ) -> Self {
        let rows = super::periodic::periodic_rows(reference, K::SUPPORT * h, period);
        let per_particle: Vec<Vec<ReferencePair<D>>> = rows
            .into_par_iter()
            .enumerate()
            .map(|(i, row)| {
                row.into_iter()
                    .filter(|&(j, _)| body[j as usize] == body[i])
                    .map(|(j, image)| {
                        let mut x_ij = reference[i] - reference[j as usize];
                        x_ij[D - 1] -= Real::from(image) * period;
                        pair::<K, D>(i, j, image, x_ij, volume, h)
                    })
                    .collect()
            })
            .collect();
        Self::from_rows(per_particle, period)
    }

    fn from_rows(per_particle: Vec<Vec<ReferencePair<D>>>, period: Real) -> Self {
        let offsets = crate::neighbours::csr_offsets(per_particle.iter().map(Vec::len));
        let mut pairs = Vec::with_capacity(offsets[per_particle.len()]);
        for p in per_particle {
            pairs.extend_from_slice(&p);
        }
        ReferencePairs {
            offsets,
            pairs,
            period,
        }
    }

    /// The z shift of pair `p`'s image of j, `image * period`.
    #[inline]
    fn image_shift(&self, p: &ReferencePair<D>) -> Real {
        Real::from(p.image) * self.period
    }

    /// `X_j - X_i` of a pair `p` of the particle at `x_i` (reference positions), to the image of j the pair
    /// reaches. The caller reads `x_i` once for all its pairs.
    #[inline]
    pub fn reference_offset(
        &self,
        x_i: &Vector<D>,
        reference: &[Vector<D>],
        p: &ReferencePair<D>,
    ) -> Vector<D> {
        let mut x_ji = reference[p.j as usize] - x_i;
        if p.image != 0 {
            x_ji[D - 1] += self.image_shift(p);
        }
        x_ji
    }

    /// `x_i - x_j` of a pair `p` of the particle at `x_i` (current positions), to the image of j that the pair
    /// reaches.
    #[inline]
    pub fn current_offset(
        &self,
        x_i: &Vector<D>,
        position: &[Vector<D>],
        p: &ReferencePair<D>,
    ) -> Vector<D> {
        // Without a branch in the force loop: the shift is +0.0 for a pair without an image (and without
        // periodicity), which leaves x_i - x_j bit for bit.
        let mut x_ij = x_i - position[p.j as usize];
        x_ij[D - 1] -= self.image_shift(p);
        x_ij
    }

    /// The pairs of particle `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[ReferencePair<D>] {
        &self.pairs[self.offsets[i]..self.offsets[i + 1]]
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when built for no particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total number of (directed) pairs.
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }
}

/// The pair (i, j) to j's image `image` at the reference offset `x_ij = X_i - X_j(image)`, smoothing length
/// `h_ij`.
fn pair<K: Kernel, const D: usize>(
    i: usize,
    j: u32,
    image: i8,
    x_ij: Vector<D>,
    volume: &[Real],
    h_ij: Real,
) -> ReferencePair<D> {
    let r = x_ij.norm();
    ReferencePair {
        j,
        image,
        grad_w: x_ij * (K::dw_dr::<D>(r, h_ij) / r),
        hourglass_weight: volume[i] * volume[j as usize] * K::w::<D>(r, h_ij) / (r * r),
    }
}

/// The neighbours of graded particles, each row rising: every j with `|X_i - X_j| < support (h_i + h_j) / 2`.
/// Such a pair lies within `support max(h_i, h_j)`, so it is found by the search around the particle of the
/// larger h, and entered in both rows. One search per particle with its own radius, over a grid with cells of
/// at least an eighth of the largest radius (so that the searches of the coarse particles visit few cells):
/// [`NeighbourList`] has one radius for all.
fn graded_rows<const D: usize>(
    reference: &[Vector<D>],
    h: &[Real],
    support: Real,
) -> Vec<Vec<u32>> {
    let n = reference.len();
    let h_max = h.iter().cloned().fold(0.0, Real::max);
    let h_min = h.iter().cloned().fold(Real::INFINITY, Real::min);
    let cell = (support * h_min).max(support * h_max / 8.0);
    let key = |x: &Vector<D>| -> [i64; D] { std::array::from_fn(|d| (x[d] / cell).floor() as i64) };
    let mut grid: std::collections::HashMap<[i64; D], Vec<u32>> = std::collections::HashMap::new();
    for (i, x) in reference.iter().enumerate() {
        grid.entry(key(x)).or_default().push(i as u32);
    }
    let found: Vec<Vec<u32>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let radius = support * h[i];
            let reach = (radius / cell).ceil() as i64;
            let centre = key(&reference[i]);
            let mut out = Vec::new();
            let cells = (2 * reach + 1).pow(D as u32);
            for c in 0..cells {
                let mut k = centre;
                let mut rest = c;
                for item in k.iter_mut() {
                    *item += rest % (2 * reach + 1) - reach;
                    rest /= 2 * reach + 1;
                }
                if let Some(members) = grid.get(&k) {
                    for &j in members {
                        let ju = j as usize;
                        let r = (reference[ju] - reference[i]).norm();
                        if ju != i && h[ju] <= h[i] && r < support * 0.5 * (h[i] + h[ju]) {
                            out.push(j);
                        }
                    }
                }
            }
            out
        })
        .collect();
    let mut rows: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (i, row) in found.iter().enumerate() {
        for &j in row {
            rows[i].push(j);
            rows[j as usize].push(i as u32);
        }
    }
    rows.par_iter_mut().for_each(|row| {
        row.sort_unstable();
        row.dedup();
    });
    rows
}

/// `B0_i = (sum_j V0_j (X_j - X_i) (x) g_ij)^-1` for every particle; the identity where the matrix is nearly
/// singular (`det < MIN_CORRECTION_DETERMINANT`: too few neighbours).
pub fn reference_corrections<const D: usize>(
    reference: &[Vector<D>],
    volume: &[Real],
    pairs: &ReferencePairs<D>,
) -> Vec<Matrix<D>> {
    (0..reference.len())
        .into_par_iter()
        .map(|i| {
            let x_i = reference[i];
            let m = pairs.of(i).iter().fold(Matrix::<D>::zeros(), |m, p| {
                let x_ji = pairs.reference_offset(&x_i, reference, p);
                m + (x_ji * volume[p.j as usize]) * p.grad_w.transpose()
            });
            try_inverse(&m, MIN_CORRECTION_DETERMINANT).unwrap_or_else(Matrix::<D>::identity)
        })
        .collect()
}
