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
//! Both are linear in the neighbour's matrices, so the loop reads one matrix per neighbour:
//! `sum_j [V0_i V0_j (P_i B0_i^T + P_j B0_j^T) + V0_i G_j B0_j^T] g_ij = V0_i [P_i B0_i^T sum_j V0_j g_ij +
//! sum_j Q_j g_ij]` with `Q_j = V0_j P_j B0_j^T + G_j B0_j^T`, formed once per particle ([`ForceMatrices`]):
//! one matrix-vector product per pair instead of three. The sums are grouped otherwise than pair by pair, so
//! the result differs from the pairwise form in the last bits only.
//!
//! Artificial viscosity (Monaghan 1992, [`crate::equations::viscosity`]), on the current positions of the
//! reference pairs: `m_i a_i -= sum_j m_i m_j Pi_ij grad_x W(x_ij, h)`.

use super::hourglass::HourglassMoments;
use super::reference::ReferencePairs;
use crate::equations::viscosity::{monaghan_pi, ArtificialViscosity};
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use rayon::prelude::*;
use std::marker::PhantomData;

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

/// The per-particle matrices the internal-force loop reads from each neighbour `j`:
/// `Q_j = V0_j P_j B0_j^T + G_j B0_j^T` (the hourglass part only with the control on), Pa m^D; the buffer is
/// kept from step to step.
#[derive(Clone, Debug, Default)]
pub struct ForceMatrices<const D: usize> {
    q: Vec<Matrix<D>>,
}

impl<const D: usize> ForceMatrices<D> {
    /// Forms `Q_j` of every particle from this configuration's stresses and hourglass moments.
    pub fn update(&mut self, inp: &TlForceInputs<'_, D>) {
        self.q.resize(inp.pk1_corrected.len(), Matrix::<D>::zeros());
        self.q.par_iter_mut().enumerate().for_each(|(j, q)| {
            let stress = inp.pk1_corrected[j] * inp.volume0[j];
            *q = match inp.hourglass {
                Some(hg) => stress + hg.corrected[j],
                None => stress,
            };
        });
    }
}

/// Internal acceleration of particle `i` (stress, hourglass control, viscosity), m/s^2, with `q` formed from
/// `inp` ([`ForceMatrices::update`]).
#[inline]
pub fn internal_acceleration_of<K: Kernel, const D: usize>(
    i: usize,
    inp: &TlForceInputs<'_, D>,
    q: &ForceMatrices<D>,
    pairs: &ReferencePairs<D>,
    s: &TlForceSettings,
) -> Vector<D> {
    let c = inp.sound_speed[inp.body[i] as usize];
    match (s.viscosity, inp.smoothing) {
        (None, _) => acceleration_of(i, inp, &q.q, pairs, NoViscosity),
        (Some(av), None) => {
            let viscosity = UniformViscosity::<K>::new::<D>(&av, s.h, c);
            acceleration_of(i, inp, &q.q, pairs, viscosity)
        }
        (Some(av), Some(h)) => {
            let viscosity = GradedViscosity::<K> {
                av,
                c,
                h,
                h_i: h[i],
                kernel: PhantomData,
            };
            acceleration_of(i, inp, &q.q, pairs, viscosity)
        }
    }
}

/// The artificial viscosity's acceleration of particle i from its pair with j, `m_j Pi_ij grad_x W(x_ij)`, m/s^2
/// (subtracted); chosen once per particle, so that the loop over the pairs tests no option of the stage.
trait PairViscosity<const D: usize> {
    fn term(
        &self,
        x_ij: &Vector<D>,
        v_ij: &Vector<D>,
        rho_ij: Real,
        j: usize,
        m_j: Real,
    ) -> Vector<D>;
}

/// Viscosity off.
struct NoViscosity;

impl<const D: usize> PairViscosity<D> for NoViscosity {
    #[inline(always)]
    fn term(&self, _: &Vector<D>, _: &Vector<D>, _: Real, _: usize, _: Real) -> Vector<D> {
        Vector::<D>::zeros()
    }
}

/// Viscosity with one smoothing length: [`monaghan_pi`] and the kernel gradient written over one common
/// denominator, `m_j Pi_ij dW/dr / r = m_j f'(q) (alpha_D / h) hv (beta hv - alpha c A) / (A^2 rho r)` with
/// `hv = h v_ij . x_ij`, `A = r^2 + epsilon h^2`: one square root and one division per approaching pair
/// instead of six (the viscosity was three quarters of the force stage). The same formula, rounded otherwise.
struct UniformViscosity<K> {
    h: Real,
    epsilon_h2: Real,
    support2: Real,
    inv_h: Real,
    normalisation_over_h: Real,
    alpha_c: Real,
    beta: Real,
    kernel: PhantomData<K>,
}

impl<K: Kernel> UniformViscosity<K> {
    fn new<const D: usize>(av: &ArtificialViscosity, h: Real, c: Real) -> Self {
        UniformViscosity {
            h,
            epsilon_h2: av.epsilon * h * h,
            support2: (K::SUPPORT * h).powi(2),
            inv_h: 1.0 / h,
            normalisation_over_h: K::normalisation::<D>(h) / h,
            alpha_c: av.alpha * c,
            beta: av.beta,
            kernel: PhantomData,
        }
    }
}

impl<K: Kernel, const D: usize> PairViscosity<D> for UniformViscosity<K> {
    #[inline(always)]
    fn term(
        &self,
        x_ij: &Vector<D>,
        v_ij: &Vector<D>,
        rho_ij: Real,
        _: usize,
        m_j: Real,
    ) -> Vector<D> {
        let vx = v_ij.dot(x_ij);
        let r2 = x_ij.norm_squared();
        // Pi_ij is zero for separating pairs, and the kernel outside its support. Without branches: which pairs
        // approach is close to random, and the mispredicted branches cost more than the arithmetic they skip.
        let on = (vx < 0.0 && r2 > 0.0 && r2 < self.support2) as u8 as Real;
        let r = r2.max(Real::MIN_POSITIVE).sqrt();
        let a = r2 + self.epsilon_h2;
        let hv = self.h * vx;
        let numerator = hv
            * (self.beta * hv - self.alpha_c * a)
            * K::shape_derivative::<D>(r * self.inv_h)
            * self.normalisation_over_h
            * m_j;
        x_ij * (on * numerator / (a * a * rho_ij * r))
    }
}

/// Viscosity of graded particles, each pair with its mean smoothing length.
struct GradedViscosity<'a, K> {
    av: ArtificialViscosity,
    c: Real,
    h: &'a [Real],
    h_i: Real,
    kernel: PhantomData<K>,
}

impl<K: Kernel, const D: usize> PairViscosity<D> for GradedViscosity<'_, K> {
    #[inline(always)]
    fn term(
        &self,
        x_ij: &Vector<D>,
        v_ij: &Vector<D>,
        rho_ij: Real,
        j: usize,
        m_j: Real,
    ) -> Vector<D> {
        // Pi_ij is zero for separating pairs: skip the square root and the kernel for them.
        if v_ij.dot(x_ij) >= 0.0 {
            return Vector::<D>::zeros();
        }
        let r = x_ij.norm();
        let h_ij = 0.5 * (self.h_i + self.h[j]);
        if !(r > 0.0 && r < K::SUPPORT * h_ij) {
            return Vector::<D>::zeros();
        }
        let pi = monaghan_pi(x_ij, v_ij, h_ij, self.c, rho_ij, &self.av);
        x_ij * (K::dw_dr::<D>(r, h_ij) / r) * (pi * m_j)
    }
}

/// [`internal_acceleration_of`] with the viscosity chosen: stress and hourglass control through `q`, the
/// viscosity pair by pair.
#[inline(always)]
fn acceleration_of<const D: usize>(
    i: usize,
    inp: &TlForceInputs<'_, D>,
    q: &[Matrix<D>],
    pairs: &ReferencePairs<D>,
    viscosity: impl PairViscosity<D>,
) -> Vector<D> {
    let (x_i, v_i, rho_i) = (inp.position[i], inp.velocity[i], inp.density[i]);
    let pb_i = inp.pk1_corrected[i];
    let mut volume_gradient = Vector::<D>::zeros();
    let mut matrix_gradient = Vector::<D>::zeros();
    let mut viscous = Vector::<D>::zeros();
    for p in pairs.of(i) {
        let j = p.j as usize;
        volume_gradient += p.grad_w * inp.volume0[j];
        matrix_gradient += q[j] * p.grad_w;
        let rho_ij = 0.5 * (rho_i + inp.density[j]);
        viscous += viscosity.term(
            &pairs.current_offset(&x_i, inp.position, p),
            &(v_i - inp.velocity[j]),
            rho_ij,
            j,
            inp.mass[j],
        );
    }
    let mut force = (pb_i * volume_gradient + matrix_gradient) * inp.volume0[i];
    if let Some(hg) = inp.hourglass {
        force += hg.own_force(i);
    }
    if let Some(c) = inp.consistency {
        force -= pb_i * c[i];
    }
    force / inp.mass[i] - viscous
}

/// Internal accelerations of every particle, in parallel; writes `out[i]`. `q` is the workspace of the
/// per-particle matrices, formed here.
pub fn internal_accelerations<K: Kernel, const D: usize>(
    inp: &TlForceInputs<'_, D>,
    pairs: &ReferencePairs<D>,
    s: &TlForceSettings,
    q: &mut ForceMatrices<D>,
    out: &mut [Vector<D>],
) {
    q.update(inp);
    let q = &*q;
    out.par_iter_mut()
        .enumerate()
        .for_each(|(i, o)| *o = internal_acceleration_of::<K, D>(i, inp, q, pairs, s));
}
