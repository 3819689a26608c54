//! Internal forces of the total-Lagrangian formulation: stress divergence and artificial viscosity. A gather loop over the reference pairs; each particle writes only its own acceleration.
//!
//! Stress (the form of SPHinXsys and LAMMPS MACHDYN, Ganzenmueller 2015; it is `-dU/dx_i` of the discrete
//! strain energy `U = sum_k V0_k w(F_k)`, so the scheme conserves energy and linear momentum):
//! `m_i a_i = sum_j V0_i V0_j (P_i B0_i^T + P_j B0_j^T) g_ij`, `g_ij = grad_X W(X_i - X_j)`. With tension
//! positive, `g_ij` pointing from i towards j and `sum_j g_ij` pointing into the body at a surface, a stretched
//! body pulls its surface particles inwards.
//!
//! Hourglass control ([`super::hourglass`]): its moments come from a pass of their own; the forces are added
//! here, in the same loop over the pairs.
//!
//! Artificial viscosity (Monaghan 1992, [`crate::equations::viscosity`]), on the current positions of the
//! reference pairs: `m_i a_i -= sum_j m_i m_j Pi_ij grad_x W(x_ij, h)`.

use super::hourglass::HourglassMoments;
use super::reference::ReferencePairs;
use crate::equations::viscosity::{monaghan_pi, ArtificialViscosity};
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use rayon::prelude::*;

/// What the internal-force stage reads, per particle unless said otherwise.
pub struct TlForceInputs<'a, const D: usize> {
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
    /// `P_i B0_i^T`, Pa.
    pub pk1_corrected: &'a [Matrix<D>],
    /// Body index.
    pub body: &'a [u16],
    /// P-wave speed of each body, m/s.
    pub sound_speed: &'a [Real],
    /// Smoothing length h of each particle where they differ (graded particles), m; a pair's is the mean
    /// `h_ij = (h_i + h_j) / 2`. `None`: [`TlForceSettings::h`] for all.
    pub smoothing: Option<&'a [Real]>,
    /// The zeroth-order consistency vectors of a graded model ([`super::consistency`]), if any.
    pub consistency: Option<&'a [Vector<D>]>,
    /// The hourglass moments of this configuration, if the control is on.
    pub hourglass: Option<&'a HourglassMoments<D>>,
}

/// Settings of the internal-force stage.
#[derive(Clone, Copy, Debug)]
pub struct TlForceSettings {
    /// The smoothing length of a uniform model, m.
    pub h: Real,
    /// Artificial viscosity, if on.
    pub viscosity: Option<ArtificialViscosity>,
}

/// Internal acceleration of particle `i` (stress, hourglass control, viscosity), m/s^2.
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
    let c = inp.sound_speed[b_i];
    let h_i = inp.smoothing.map_or(s.h, |h| h[i]);
    let mut force = inp
        .hourglass
        .map_or(Vector::<D>::zeros(), |hg| hg.own_force(i));
    if let Some(c) = inp.consistency {
        force -= pb_i * c[i];
    }
    for p in pairs.of(i) {
        let j = p.j as usize;
        let v0_j = inp.volume0[j];
        force += (pb_i + inp.pk1_corrected[j]) * p.grad_w * (v0_i * v0_j);
        if let Some(hg) = inp.hourglass {
            force += hg.pair_force(j, &p.grad_w, v0_i);
        }
        if let Some(av) = &s.viscosity {
            let x_ji = inp.position[j] - x_i;
            let r = x_ji.norm();
            let h_ij = inp.smoothing.map_or(s.h, |h| 0.5 * (h_i + h[j]));
            if r > 0.0 && r < K::SUPPORT * h_ij {
                let x_ij = -x_ji;
                let v_ij = v_i - inp.velocity[j];
                let rho = 0.5 * (inp.density[i] + inp.density[j]);
                let pi = monaghan_pi(&x_ij, &v_ij, h_ij, c, rho, av);
                let grad = x_ij * (K::dw_dr::<D>(r, h_ij) / r);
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
