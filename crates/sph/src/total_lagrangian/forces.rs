//! Internal forces of the total-Lagrangian formulation: stress divergence, hourglass control, artificial
//! viscosity. A gather loop over the reference pairs; each particle writes only its own acceleration.
//!
//! Stress (the form of SPHinXsys and LAMMPS MACHDYN, Ganzenmueller 2015; it is `-dU/dx_i` of the discrete
//! strain energy `U = sum_k V0_k w(F_k)`, so the scheme conserves energy and linear momentum):
//! `m_i a_i = sum_j V0_i V0_j (P_i B0_i^T + P_j B0_j^T) g_ij`, `g_ij = grad_X W(X_i - X_j)`. With tension
//! positive, `g_ij` pointing from i towards j and `sum_j g_ij` pointing into the body at a surface, a stretched
//! body pulls its surface particles inwards.
//!
//! Hourglass control (Ganzenmueller 2015, "An hourglass control algorithm for Lagrangian Smooth Particle
//! Hydrodynamics", Comput. Methods Appl. Mech. Engrg. 286, 87-106): F_i maps the reference separation
//! `X_ji = X_j - X_i` to the predicted `F_i X_ji`; the deviation of the actual `x_ji` from it is a zero-energy
//! mode the stress cannot see. With `gamma_ij = (F_i + F_j)/2 X_ji - x_ji` and `e_ij = x_ji / |x_ji|`,
//! `f_i^hg = -alpha E V0_i V0_j W0_ij (gamma_ij . e_ij) / |X_ij|^2 e_ij`, `f_j^hg = -f_i^hg`:
//! a central spring on the part of the pair distance that F does not explain. It vanishes for any affine motion
//! (rigid rotation included) and pair by pair conserves linear and angular momentum.
//!
//! Artificial viscosity (Monaghan 1992, [`crate::equations::viscosity`]), on the current positions of the
//! reference pairs: `m_i a_i -= sum_j m_i m_j Pi_ij grad_x W(x_ij, h)`.

use super::reference::ReferencePairs;
use crate::equations::viscosity::{monaghan_pi, ArtificialViscosity};
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use rayon::prelude::*;

/// Hourglass force on particle i of the pair (i, j):
/// `f_i = -scale (gamma_ij . e_ij) / |X_ji|^2 e_ij`, `gamma_ij = (F_i + F_j)/2 X_ji - x_ji`,
/// `e_ij = x_ji / |x_ji|`, with `scale = alpha E V0_i V0_j W0_ij`, `X_ji = X_j - X_i`, `x_ji = x_j - x_i`.
#[inline]
pub fn hourglass_force<const D: usize>(
    reference_ji: &Vector<D>,
    current_ji: &Vector<D>,
    f_i: &Matrix<D>,
    f_j: &Matrix<D>,
    scale: Real,
) -> Vector<D> {
    let r = current_ji.norm();
    if r == 0.0 {
        return Vector::<D>::zeros();
    }
    let e = current_ji / r;
    let gamma = (f_i + f_j) * reference_ji * 0.5 - current_ji;
    e * (-scale * gamma.dot(&e) / reference_ji.norm_squared())
}

/// What the internal-force stage reads, per particle unless said otherwise.
pub struct TlForceInputs<'a, const D: usize> {
    /// Reference positions X, m.
    pub reference: &'a [Vector<D>],
    /// Current positions x, m.
    pub position: &'a [Vector<D>],
    /// Velocities, m/s.
    pub velocity: &'a [Vector<D>],
    /// Masses, kg.
    pub mass: &'a [Real],
    /// Current densities rho0 / J, kg/m^3.
    pub density: &'a [Real],
    /// Reference volumes V0, m^D.
    pub volume0: &'a [Real],
    /// Deformation gradients F.
    pub deformation: &'a [Matrix<D>],
    /// `P_i B0_i^T`, Pa.
    pub pk1_corrected: &'a [Matrix<D>],
    /// Body index.
    pub body: &'a [u16],
    /// Young's modulus of each body, Pa.
    pub youngs_modulus: &'a [Real],
    /// P-wave speed of each body, m/s.
    pub sound_speed: &'a [Real],
}

/// Settings of the internal-force stage.
#[derive(Clone, Copy, Debug)]
pub struct TlForceSettings {
    /// Smoothing length h, m.
    pub h: Real,
    /// Hourglass coefficient alpha (0: off).
    pub hourglass: Real,
    /// Artificial viscosity, if on.
    pub viscosity: Option<ArtificialViscosity>,
}

/// Internal acceleration of particle `i` (stress, hourglass, viscosity), m/s^2.
#[inline]
pub fn internal_acceleration_of<K: Kernel, const D: usize>(
    i: usize,
    inp: &TlForceInputs<'_, D>,
    pairs: &ReferencePairs<D>,
    s: &TlForceSettings,
) -> Vector<D> {
    let (x_i, v_i, b_i) = (inp.position[i], inp.velocity[i], inp.body[i] as usize);
    let pb_i = inp.pk1_corrected[i];
    let v0_i = inp.volume0[i];
    let hg = s.hourglass * inp.youngs_modulus[b_i] * v0_i;
    let c = inp.sound_speed[b_i];
    let support = K::SUPPORT * s.h;
    let mut force = Vector::<D>::zeros();
    for p in pairs.of(i) {
        let j = p.j as usize;
        let v0_j = inp.volume0[j];
        force += (pb_i + inp.pk1_corrected[j]) * p.grad_w * (v0_i * v0_j);
        let x_ji = inp.position[j] - x_i;
        if hg > 0.0 {
            force += hourglass_force(
                &(inp.reference[j] - inp.reference[i]),
                &x_ji,
                &inp.deformation[i],
                &inp.deformation[j],
                hg * v0_j * p.w,
            );
        }
        if let Some(av) = &s.viscosity {
            let r = x_ji.norm();
            if r > 0.0 && r < support {
                let x_ij = -x_ji;
                let v_ij = v_i - inp.velocity[j];
                let rho = 0.5 * (inp.density[i] + inp.density[j]);
                let pi = monaghan_pi(&x_ij, &v_ij, s.h, c, rho, av);
                let grad = x_ij * (K::dw_dr::<D>(r, s.h) / r);
                force -= grad * (pi * inp.mass[i] * inp.mass[j]);
            }
        }
    }
    force / inp.mass[i]
}

/// Internal accelerations of every particle, in parallel; writes `out[i]`.
pub fn internal_accelerations<K: Kernel, const D: usize>(
    inp: &TlForceInputs<'_, D>,
    pairs: &ReferencePairs<D>,
    s: &TlForceSettings,
    out: &mut [Vector<D>],
) {
    out.par_iter_mut()
        .enumerate()
        .for_each(|(i, o)| *o = internal_acceleration_of::<K, D>(i, inp, pairs, s));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hourglass_force_vanishes_for_affine_motion_and_resists_deviation() {
        let f = Matrix::<2>::new(1.01, 0.2, -0.1, 0.98);
        let big_x = Vector::<2>::new(1e-3, 0.5e-3);
        let x = f * big_x;
        assert!(hourglass_force(&big_x, &x, &f, &f, 1.0).norm() < 1e-12);
        // j is closer to i than F predicts: i is pushed away from j.
        let closer = x * 0.99;
        let push = hourglass_force(&big_x, &closer, &f, &f, 1.0);
        assert!(push.dot(&closer) < 0.0);
        // Antisymmetric pair force.
        let back = hourglass_force(&(-big_x), &(-closer), &f, &f, 1.0);
        assert!((push + back).norm() < 1e-12 * push.norm());
    }
}
