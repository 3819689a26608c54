//! The per-pair terms of Imin & Geni (2014) eq. (9), as the updated-Lagrangian stages sum them: pure functions of
//! one pair (i, j), with `x_ij = x_i - x_j`, `v_ij = v_i - v_j` and `grad_w = grad_i W_ij`. The stages
//! ([`super::kinematics`], [`super::momentum`]) add them up over the neighbours and apply the correction.

use crate::math::{Matrix, Real, Vector};

/// Eq. (9), first line (continuity): the pair's part of `drho_i/dt = sum_j m_j v_ij . grad_i W_ij`, kg/(m^3 s).
#[inline]
pub fn continuity_term<const D: usize>(mass_j: Real, v_ij: &Vector<D>, grad_w: &Vector<D>) -> Real {
    mass_j * v_ij.dot(grad_w)
}

/// Eq. (9), third line (velocity gradient, read as the rate it is): the pair's part of
/// `L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij`, i.e. `-(v_ij V_j) (x) grad_w`, 1/s.
#[inline]
pub fn velocity_gradient_term<const D: usize>(
    volume_j: Real,
    v_ij: &Vector<D>,
    grad_w: &Vector<D>,
) -> Matrix<D> {
    -((v_ij * volume_j) * grad_w.transpose())
}

/// The pair's part of the correction moment `M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij` (Chen, Beraun & Carney
/// 1999), i.e. `-(x_ij V_j) (x) grad_w`: the same sum as [`velocity_gradient_term`] with the positions, so that
/// `L_i M_i^-1` is exact for linear velocity fields.
#[inline]
pub fn correction_moment_term<const D: usize>(
    volume_j: Real,
    x_ij: &Vector<D>,
    grad_w: &Vector<D>,
) -> Matrix<D> {
    -((x_ij * volume_j) * grad_w.transpose())
}

/// Eq. (9), second line (momentum) in the symmetric corrected form of Bonet & Lok (1999), before the mass
/// `m_j`: `(sigma_i/rho_i^2 B_i^T + sigma_j/rho_j^2 B_j^T) grad_i W_ij`, with `scaled_i = sigma_i/rho_i^2 B_i^T`
/// ([`super::momentum::scaled_stresses`]); times `m_j` it is the pair's acceleration of i, m/s^2. Antisymmetric
/// in (i, j), so the pair's forces on i and j cancel.
#[inline]
pub fn stress_term<const D: usize>(
    scaled_i: &Matrix<D>,
    scaled_j: &Matrix<D>,
    grad_w: &Vector<D>,
) -> Vector<D> {
    (scaled_i + scaled_j) * grad_w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{CubicSpline, Kernel};

    fn grad(x_ij: &Vector<2>, h: Real) -> Vector<2> {
        let r = x_ij.norm();
        x_ij * (CubicSpline::dw_dr::<2>(r, h) / r)
    }

    #[test]
    fn continuity_is_positive_for_approaching_particles() {
        // j to the right of i, i moving right: the pair approaches and the density grows.
        let x_ij = Vector::<2>::new(-1e-3, 0.0);
        let g = grad(&x_ij, 1.2e-3);
        let v_ij = Vector::<2>::new(1.0, 0.0);
        assert!(continuity_term(2.0, &v_ij, &g) > 0.0);
        assert_eq!(
            continuity_term(2.0, &(-v_ij), &g),
            -continuity_term(2.0, &v_ij, &g)
        );
    }

    /// On a full lattice neighbourhood the uncorrected sums of the two third-line terms reproduce a linear field:
    /// `L = G M^-1` recovers the velocity gradient exactly.
    #[test]
    fn velocity_gradient_of_a_linear_field_is_exact_after_correction() {
        let (dx, h) = (1e-3, 1.2e-3);
        let a = Matrix::<2>::new(0.3, -1.1, 0.7, 0.2);
        let x_i = Vector::<2>::new(0.1e-3, -0.2e-3);
        let (mut g, mut m) = (Matrix::<2>::zeros(), Matrix::<2>::zeros());
        for ix in -3..=3 {
            for iy in -3..=3 {
                let x_j = x_i + Vector::<2>::new(ix as Real * dx, iy as Real * dx * 1.1);
                if x_j == x_i {
                    continue;
                }
                let x_ij = x_i - x_j;
                let gw = grad(&x_ij, h);
                let v_ij = a * x_ij;
                g += velocity_gradient_term(dx * dx, &v_ij, &gw);
                m += correction_moment_term(dx * dx, &x_ij, &gw);
            }
        }
        let l = g * m.try_inverse().unwrap();
        assert!((l - a).norm() < 1e-12 * a.norm(), "{l} vs {a}");
    }

    #[test]
    fn stress_term_is_antisymmetric() {
        let x_ij = Vector::<2>::new(0.6e-3, -0.4e-3);
        let g = grad(&x_ij, 1.2e-3);
        let s_i = Matrix::<2>::new(1.0, 0.2, 0.2, -0.5);
        let s_j = Matrix::<2>::new(0.3, -0.1, -0.1, 0.8);
        let on_i = stress_term(&s_i, &s_j, &g);
        let on_j = stress_term(&s_j, &s_i, &grad(&(-x_ij), 1.2e-3));
        assert!((on_i + on_j).norm() < 1e-15 * on_i.norm());
        // A uniform stress on a symmetric pair of neighbours gives no net force.
        let other = stress_term(&s_i, &s_i, &grad(&(-x_ij), 1.2e-3));
        assert!((stress_term(&s_i, &s_i, &g) + other).norm() < 1e-15 * on_i.norm());
    }
}
