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
}

impl<const D: usize> ReferencePairs<D> {
    /// The pairs of the same body closer than the support `2h` of kernel `K` at the reference positions, with
    /// the reference volumes `volume`.
    pub fn build<K: Kernel>(
        reference: &[Vector<D>],
        body: &[u16],
        volume: &[Real],
        h: Real,
    ) -> Self {
        let list = NeighbourList::build(reference, K::SUPPORT * h);
        let per_particle: Vec<Vec<ReferencePair<D>>> = (0..reference.len())
            .into_par_iter()
            .map(|i| {
                list.of(i)
                    .iter()
                    .filter(|&&j| body[j as usize] == body[i])
                    .map(|&j| {
                        let x_ij = reference[i] - reference[j as usize];
                        let r = x_ij.norm();
                        ReferencePair {
                            j,
                            grad_w: x_ij * (K::dw_dr::<D>(r, h) / r),
                            hourglass_weight: volume[i] * volume[j as usize] * K::w::<D>(r, h)
                                / (r * r),
                        }
                    })
                    .collect()
            })
            .collect();
        let offsets = crate::neighbours::csr_offsets(per_particle.iter().map(Vec::len));
        let mut pairs = Vec::with_capacity(offsets[per_particle.len()]);
        for p in per_particle {
            pairs.extend_from_slice(&p);
        }
        ReferencePairs { offsets, pairs }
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
            let m = pairs.of(i).iter().fold(Matrix::<D>::zeros(), |m, p| {
                let j = p.j as usize;
                m + ((reference[j] - reference[i]) * volume[j]) * p.grad_w.transpose()
            });
            try_inverse(&m, MIN_CORRECTION_DETERMINANT).unwrap_or_else(Matrix::<D>::identity)
        })
        .collect()
}
