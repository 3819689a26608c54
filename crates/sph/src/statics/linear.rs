//! The factorisations of a static problem's tangent (faer): sparse Cholesky of the lower half of its symmetric
//! part, or sparse LU of the whole of it where it is not symmetric, with the symbolic part kept while the
//! pattern stays; and the solve of a Newton step with the factored tangent.

use super::tangent::singular;
use super::{StaticError, StaticProblem, TangentMode};
use crate::kernel::Kernel;
use crate::math::Real;
use faer::prelude::*;
use faer::sparse::linalg::solvers::{Llt, Lu, SymbolicLlt, SymbolicLu};
use faer::sparse::SparseColMat;
use std::time::Instant;

/// A factored tangent.
pub(super) enum Factor {
    /// Cholesky of the symmetric part.
    Llt(Llt<usize, Real>),
    /// LU of the whole tangent.
    Lu(Box<Lu<usize, Real>>),
}

/// The symbolic part of a [`Factor`].
#[derive(Clone)]
pub(super) enum Symbolic {
    Llt(SymbolicLlt<usize>),
    Lu(SymbolicLu<usize>),
}

impl<K: Kernel, const D: usize> StaticProblem<'_, K, D> {
    /// Factors `matrix` (the lower half of the symmetric part of the tangent, or the whole where unsymmetric) and
    /// keeps the factor; with [`TangentMode::Split`] the symbolic factorisation of the last tangent is reused
    /// where it is kept.
    pub(super) fn factor(&mut self, matrix: &SparseColMat<usize, Real>) -> Result<(), StaticError> {
        let t0 = Instant::now();
        let symbolic = match (&self.symbolic, self.mode) {
            (Some(s), TangentMode::Split) => s.clone(),
            _ if self.unsymmetric => {
                Symbolic::Lu(SymbolicLu::try_new(matrix.symbolic()).map_err(|e| singular(&e))?)
            }
            _ => Symbolic::Llt(
                SymbolicLlt::try_new(matrix.symbolic(), faer::Side::Lower)
                    .map_err(|e| singular(&e))?,
            ),
        };
        self.symbolic = Some(symbolic.clone());
        let factor = match symbolic {
            Symbolic::Llt(s) => Factor::Llt(
                Llt::try_new_with_symbolic(s, matrix.as_ref(), faer::Side::Lower)
                    .map_err(|e| singular(&e))?,
            ),
            Symbolic::Lu(s) => Factor::Lu(Box::new(
                Lu::try_new_with_symbolic(s, matrix.as_ref()).map_err(|e| singular(&e))?,
            )),
        };
        self.tangent = Some(factor);
        self.cost.factorisations += 1;
        self.cost.factor_time += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Overwrites `rhs` with `K^-1 rhs`, `K` the factored tangent.
    pub(super) fn solve_in_place(&self, rhs: &mut [Real]) {
        let mut column = Mat::<Real>::from_fn(rhs.len(), 1, |r, _| rhs[r]);
        match self.tangent.as_ref().expect("factored") {
            Factor::Llt(f) => f.solve_in_place(column.as_mut()),
            Factor::Lu(f) => f.solve_in_place(column.as_mut()),
        }
        for (r, v) in rhs.iter_mut().enumerate() {
            *v = column[(r, 0)];
        }
    }
}
