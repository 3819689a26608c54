//! Dimension-dependent types and the few linear-algebra helpers the solver needs, defined once.
//!
//! The solver is generic over the spatial dimension `D` (2 or 3; 1 for kernel tests). Small dense helpers are
//! written out per dimension so that generic code needs no nalgebra trait bounds.

use nalgebra::{SMatrix, SVector};

/// The scalar type of the solver.
pub type Real = f64;
/// A point or vector in `D` dimensions.
pub type Vector<const D: usize> = SVector<Real, D>;
/// A `D x D` tensor (stress, velocity gradient, correction matrix).
pub type Matrix<const D: usize> = SMatrix<Real, D, D>;

/// Inverse of a small matrix by cofactors, or `None` when `|det| <= min_abs_det`.
pub fn try_inverse<const D: usize>(m: &Matrix<D>, min_abs_det: Real) -> Option<Matrix<D>> {
    let det = determinant(m);
    // NaN determinants fall through to `None` as well.
    if det.abs().partial_cmp(&min_abs_det) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let mut inv = Matrix::<D>::zeros();
    match D {
        1 => inv[(0, 0)] = 1.0 / det,
        2 => {
            inv[(0, 0)] = m[(1, 1)] / det;
            inv[(0, 1)] = -m[(0, 1)] / det;
            inv[(1, 0)] = -m[(1, 0)] / det;
            inv[(1, 1)] = m[(0, 0)] / det;
        }
        3 => {
            for r in 0..3 {
                for c in 0..3 {
                    // inv[r][c] = cofactor(c, r) / det
                    let (r1, r2) = ((c + 1) % 3, (c + 2) % 3);
                    let (c1, c2) = ((r + 1) % 3, (r + 2) % 3);
                    inv[(r, c)] = (m[(r1, c1)] * m[(r2, c2)] - m[(r1, c2)] * m[(r2, c1)]) / det;
                }
            }
        }
        _ => unreachable!("the solver supports dimensions 1 to 3"),
    }
    Some(inv)
}

/// Determinant of a small matrix.
pub fn determinant<const D: usize>(m: &Matrix<D>) -> Real {
    match D {
        1 => m[(0, 0)],
        2 => m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)],
        3 => {
            m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
                - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
                + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
        }
        _ => unreachable!("the solver supports dimensions 1 to 3"),
    }
}

/// Eigen-decomposition of a symmetric matrix: `m = Q diag(l) Q^T`, columns of `Q` are the eigenvectors.
///
/// Closed form in 1D and 2D, cyclic Jacobi rotations in 3D (converges to machine precision in a few sweeps).
pub fn symmetric_eigen<const D: usize>(m: &Matrix<D>) -> (Vector<D>, Matrix<D>) {
    match D {
        1 => (
            Vector::<D>::from_element(m[(0, 0)]),
            Matrix::<D>::identity(),
        ),
        2 => {
            let (a, b, c) = (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
            let theta = 0.5 * (2.0 * b).atan2(a - c);
            let (s, co) = theta.sin_cos();
            let mut q = Matrix::<D>::zeros();
            q[(0, 0)] = co;
            q[(1, 0)] = s;
            q[(0, 1)] = -s;
            q[(1, 1)] = co;
            let mut l = Vector::<D>::zeros();
            l[0] = a * co * co + 2.0 * b * s * co + c * s * s;
            l[1] = a * s * s - 2.0 * b * s * co + c * co * co;
            (l, q)
        }
        3 => jacobi_eigen(m),
        _ => unreachable!("the solver supports dimensions 1 to 3"),
    }
}

fn jacobi_eigen<const D: usize>(m: &Matrix<D>) -> (Vector<D>, Matrix<D>) {
    let mut a = *m;
    let mut q = Matrix::<D>::identity();
    let scale = a.norm().max(Real::MIN_POSITIVE);
    for _sweep in 0..32 {
        let off: Real = (0..D)
            .flat_map(|p| ((p + 1)..D).map(move |r| (p, r)))
            .map(|(p, r)| a[(p, r)] * a[(p, r)])
            .sum();
        if off.sqrt() <= 1e-15 * scale {
            break;
        }
        for p in 0..D {
            for r in (p + 1)..D {
                if a[(p, r)].abs() <= 1e-300 {
                    continue;
                }
                let theta = 0.5 * (2.0 * a[(p, r)]).atan2(a[(r, r)] - a[(p, p)]);
                let (s, c) = theta.sin_cos();
                let mut g = Matrix::<D>::identity();
                g[(p, p)] = c;
                g[(r, r)] = c;
                g[(p, r)] = s;
                g[(r, p)] = -s;
                a = g.transpose() * a * g;
                q *= g;
            }
        }
    }
    (Vector::<D>::from_fn(|i, _| a[(i, i)]), q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_matches_identity_2d_3d() {
        let m2 = Matrix::<2>::new(2.0, 0.3, -0.7, 1.5);
        let i2 = try_inverse(&m2, 1e-12).unwrap() * m2;
        assert!((i2 - Matrix::<2>::identity()).norm() < 1e-14);
        let m3 = Matrix::<3>::new(2.0, 0.3, 0.1, -0.7, 1.5, 0.2, 0.4, -0.1, 3.0);
        let i3 = try_inverse(&m3, 1e-12).unwrap() * m3;
        assert!((i3 - Matrix::<3>::identity()).norm() < 1e-14);
        assert!(try_inverse(&Matrix::<2>::zeros(), 1e-12).is_none());
    }

    #[test]
    fn symmetric_eigen_reconstructs() {
        let m2 = Matrix::<2>::new(3.0, -1.2, -1.2, 0.5);
        let (l, q) = symmetric_eigen(&m2);
        let r = q * Matrix::<2>::from_diagonal(&l) * q.transpose();
        assert!((r - m2).norm() < 1e-13);
        let m3 = Matrix::<3>::new(3.0, -1.2, 0.4, -1.2, 0.5, 0.9, 0.4, 0.9, -2.0);
        let (l, q) = symmetric_eigen(&m3);
        let r = q * Matrix::<3>::from_diagonal(&l) * q.transpose();
        assert!((r - m3).norm() < 1e-12);
        assert!((q.transpose() * q - Matrix::<3>::identity()).norm() < 1e-12);
    }
}
