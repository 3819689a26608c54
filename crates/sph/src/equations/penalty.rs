//! Penalty contact between particles of different bodies, for either formulation.
//!
//! Law: a linear spring with an optional dashpot, acting along the line of centres and only while the pair is
//! closer than the contact distance `d` (one particle spacing by default: the surfaces, dx/2 outside the
//! outermost particle centres, touch):
//! `f_i = max(0, k (d - r_ij) - c v_ij . e_ij) e_ij` for `r_ij < d`, else 0, with `e_ij = x_ij / r_ij`,
//! `k = s M dx^(D-2)` (M = lambda + 2 mu, the P-wave modulus; `s` the stiffness scale) and
//! `c = 2 zeta sqrt(k m_i m_j / (m_i + m_j))` (`zeta` the fraction of critical damping). `f_j = -f_i`, so linear
//! and angular momentum are conserved; the `max(0, .)` means the contact never pulls.
//!
//! Why this law. A pair of facing surface particles, each standing for a cell of side dx, compressed by
//! `d - r` carries the force `k (d - r)`, a normal stress `k (d - r) / dx^(D-1)` at a strain `(d - r)/dx`: with
//! `k = M dx^(D-2)` the contact layer is exactly as stiff in compression as a layer of the bulk (a 1D chain of
//! particles joined by such springs is the lattice of the body itself), so it neither softens the impact nor
//! adds a stiffer, faster mode than the body already has. A Hertz-like law `k (d - r)^(3/2)` was not taken:
//! its stiffness vanishes at first touch, and at the strains of an elastic impact (v / c ~ 1e-4) it would be
//! about a hundred times softer than the bulk, delaying and smearing the contact stress. Penalty (Belytschko
//! et al., "Nonlinear Finite Elements for Continua and Structures", 2000, sec. 10.3) rather than a kernel sum
//! between bodies: it depends on the pair distance alone, so it acts the same on any formulation and lattice,
//! and is a conservative force (the potential `k (d - r)^2 / 2`) when the damping is off.
//!
//! Stable time step (see [`PenaltySettings::stable_time_step`]): a surface particle touching `n` particles of
//! the other body oscillates at most with `omega_c = sqrt(2 n k / m_min)`; leapfrog is stable for
//! `dt omega_c < 2`. With `n = 2^(D-1)` (a particle between two facing ones in 2D, four in 3D, when the lattices
//! are offset) and `s = 1`: `omega_c = 2 c_p / dx` in 2D, as the shortest wave of the bulk lattice.

use super::FieldsView;
use crate::math::{Real, Vector};
use crate::neighbours::NeighbourList;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Default fraction of critical damping of a contact pair: 1. An undamped contact pair is an oscillator that the
/// impact excites and nothing damps (measured on the equal-block impact: the contact force swings between 20% and
/// 150% of its mean); critically damped, the dashpot's impedance per unit area, `sqrt(2) rho c_p`, is close to the
/// material's own `rho c_p`, so the contact layer does not ring (docs/total-lagrangian.md).
pub const DEFAULT_DAMPING: Real = 1.0;

/// Settings of the penalty contact (see the module documentation for the law).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PenaltySettings {
    /// Stiffness scale `s`: the pair stiffness is `s M dx^(D-2)`. Default 1 (as stiff as the bulk).
    pub stiffness_scale: Real,
    /// Fraction of critical damping `zeta` of a contact pair. Default [`DEFAULT_DAMPING`].
    pub damping: Real,
    /// Contact distance `d` in units of the particle spacing dx. Default 1 (the surfaces touch).
    pub distance: Real,
    /// P-wave modulus `M = lambda + 2 mu` scaling the stiffness, Pa. 0 (the default) stands for the largest of
    /// the bodies' moduli, filled in by [`PenaltySettings::with_modulus_of`], which the solvers call at set-up.
    pub modulus: Real,
}

impl Default for PenaltySettings {
    fn default() -> Self {
        PenaltySettings {
            stiffness_scale: 1.0,
            damping: DEFAULT_DAMPING,
            distance: 1.0,
            modulus: 0.0,
        }
    }
}

impl PenaltySettings {
    /// These settings with `modulus` set to the largest of `moduli` if it was 0 (Pa).
    pub fn with_modulus_of(&self, moduli: impl IntoIterator<Item = Real>) -> Self {
        let mut s = *self;
        if s.modulus == 0.0 {
            s.modulus = moduli.into_iter().fold(0.0, Real::max);
        }
        s
    }

    /// Pair stiffness `k = s M dx^(D-2)`, N/m (N/m per metre of thickness in 2D).
    pub fn pair_stiffness<const D: usize>(&self, spacing: Real) -> Real {
        self.stiffness_scale * self.modulus * spacing.powi(D as i32 - 2)
    }

    /// Contact distance `d = distance dx`, m.
    pub fn contact_distance(&self, spacing: Real) -> Real {
        self.distance * spacing
    }

    /// Largest number of particles of another body a particle can touch at once on lattices of spacing dx:
    /// `2^(D-1)`.
    pub fn max_contacts<const D: usize>() -> Real {
        (1u32 << (D - 1)) as Real
    }

    /// Highest contact frequency `omega_c = sqrt(2 n k / m_min)` with `n` = [`PenaltySettings::max_contacts`],
    /// rad/s (`m_min` the smallest particle mass, kg).
    pub fn contact_frequency<const D: usize>(&self, spacing: Real, min_mass: Real) -> Real {
        (2.0 * Self::max_contacts::<D>() * self.pair_stiffness::<D>(spacing) / min_mass).sqrt()
    }

    /// Time step of the contact: `dt_c = 2 cfl / omega_c`, the fraction `cfl` of the leapfrog stability limit
    /// of the stiffest contact oscillator, s (infinite without stiffness).
    pub fn stable_time_step<const D: usize>(
        &self,
        spacing: Real,
        min_mass: Real,
        cfl: Real,
    ) -> Real {
        let omega = self.contact_frequency::<D>(spacing, min_mass);
        if omega > 0.0 {
            2.0 * cfl / omega
        } else {
            Real::INFINITY
        }
    }
}

/// Penalty force on particle `i` from particle `j` of another body:
/// `f_i = max(0, k (d - r) - c v_ij . e_ij) e_ij` for `0 < r < d`, else 0, with `c = 2 zeta sqrt(k m_ij)`,
/// `m_ij = m_i m_j / (m_i + m_j)`, `x_ij = x_i - x_j`, `v_ij = v_i - v_j`. Never attractive.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn penalty_force<const D: usize>(
    x_ij: &Vector<D>,
    v_ij: &Vector<D>,
    m_i: Real,
    m_j: Real,
    stiffness: Real,
    distance: Real,
    damping: Real,
) -> Vector<D> {
    let r2 = x_ij.norm_squared();
    if r2 >= distance * distance || r2 == 0.0 {
        return Vector::<D>::zeros();
    }
    let r = r2.sqrt();
    let e = x_ij / r;
    let mut magnitude = stiffness * (distance - r);
    if damping > 0.0 {
        let c = 2.0 * damping * (stiffness * m_i * m_j / (m_i + m_j)).sqrt();
        magnitude -= c * v_ij.dot(&e);
    }
    e * magnitude.max(0.0)
}

/// Potential energy of the spring of a pair at distance `r`: `k (d - r)^2 / 2` for `r < d`, else 0, J (J/m in 2D).
#[inline]
pub fn penalty_energy(r: Real, stiffness: Real, distance: Real) -> Real {
    if r < distance {
        0.5 * stiffness * (distance - r).powi(2)
    } else {
        0.0
    }
}

/// Potential energy stored in the contact springs, `sum over pairs i < j of different bodies k (d - r_ij)^2 / 2`,
/// J (J/m in 2D): with the damping off, kinetic + strain + this energy is what the contact conserves.
pub fn penalty_contact_energy<const D: usize>(
    f: &FieldsView<'_, D>,
    neighbours: &NeighbourList,
    settings: &PenaltySettings,
    spacing: Real,
) -> Real {
    let k = settings.pair_stiffness::<D>(spacing);
    let d = settings.contact_distance(spacing);
    (0..f.position.len())
        .map(|i| {
            neighbours
                .of(i)
                .iter()
                .map(|&j| j as usize)
                .filter(|&j| j > i && f.body[j] != f.body[i])
                .map(|j| penalty_energy((f.position[i] - f.position[j]).norm(), k, d))
                .sum::<Real>()
        })
        .sum()
}

/// Contact acceleration of particle `i`: `a_i = sum_j f_ij / m_i` over the particles `j` of other bodies in its
/// neighbour list (see [`penalty_force`]), for pair stiffness `k`, contact distance `d` and damping `zeta`.
#[inline]
pub fn penalty_acceleration_of<const D: usize>(
    i: usize,
    f: &FieldsView<'_, D>,
    neighbours: &NeighbourList,
    stiffness: Real,
    distance: Real,
    damping: Real,
) -> Vector<D> {
    let (x_i, v_i, m_i, b_i) = (f.position[i], f.velocity[i], f.mass[i], f.body[i]);
    let mut force = Vector::<D>::zeros();
    for &j in neighbours.of(i) {
        let j = j as usize;
        if f.body[j] == b_i {
            continue;
        }
        force += penalty_force(
            &(x_i - f.position[j]),
            &(v_i - f.velocity[j]),
            m_i,
            f.mass[j],
            stiffness,
            distance,
            damping,
        );
    }
    force / m_i
}

/// Stage: penalty contact accelerations of every particle, in parallel; writes `out[i]`. The neighbour list
/// must hold every pair of different bodies closer than the contact distance (a list of radius 2h + skin does).
pub fn penalty_accelerations<const D: usize>(
    f: &FieldsView<'_, D>,
    neighbours: &NeighbourList,
    settings: &PenaltySettings,
    spacing: Real,
    out: &mut [Vector<D>],
) {
    debug_assert!(
        settings.modulus > 0.0,
        "penalty contact without a modulus: call PenaltySettings::with_modulus_of first"
    );
    let k = settings.pair_stiffness::<D>(spacing);
    let d = settings.contact_distance(spacing);
    out.par_iter_mut().enumerate().for_each(|(i, o)| {
        *o = penalty_acceleration_of(i, f, neighbours, k, d, settings.damping);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_repulsion_inside_the_contact_distance_only() {
        let (k, d) = (2.0e11, 1e-3);
        let v0 = Vector::<2>::zeros();
        let x = Vector::<2>::new(0.0, 0.9e-3);
        let f = penalty_force(&x, &v0, 1.0, 1.0, k, d, 0.0);
        assert!((f[1] - k * 0.1e-3).abs() < 1e-6 * k * 0.1e-3 && f[0] == 0.0);
        assert_eq!(
            penalty_force(&Vector::<2>::new(0.0, d), &v0, 1.0, 1.0, k, d, 0.0),
            v0
        );
        assert_eq!(
            penalty_force(&Vector::<2>::new(0.0, 1.1e-3), &v0, 1.0, 1.0, k, d, 0.0),
            v0
        );
        // Antisymmetric.
        let g = penalty_force(&(-x), &v0, 1.0, 1.0, k, d, 0.0);
        assert!((f + g).norm() < 1e-12 * f.norm());
        // The force is -dU/dr of the spring energy.
        let e = |r: f64| penalty_energy(r, k, d);
        let fd = -(e(0.9e-3 + 1e-9) - e(0.9e-3 - 1e-9)) / 2e-9;
        assert!((fd - f[1]).abs() < 1e-6 * f[1]);
    }

    #[test]
    fn damping_resists_approach_and_never_pulls() {
        let (k, d, zeta): (f64, f64, f64) = (1.0e6, 1.0, 0.5);
        let x = Vector::<2>::new(0.99, 0.0);
        let approaching = Vector::<2>::new(-1.0, 0.0);
        let separating = Vector::<2>::new(1.0e3, 0.0);
        let spring = k * 0.01;
        let c = 2.0 * zeta * (k * 0.5).sqrt();
        let fa = penalty_force(&x, &approaching, 1.0, 1.0, k, d, zeta);
        assert!((fa[0] - (spring + c)).abs() < 1e-9 * fa[0]);
        let fs = penalty_force(&x, &separating, 1.0, 1.0, k, d, zeta);
        assert_eq!(fs, Vector::<2>::zeros());
    }

    #[test]
    fn stiffness_matches_the_bulk_and_time_step() {
        let s = PenaltySettings::default().with_modulus_of([1.0e9, 3.0e9]);
        assert_eq!(s.modulus, 3.0e9);
        let dx = 1e-3;
        // k = M dx^(D-2): per metre of thickness in 2D, M dx in 3D.
        assert_eq!(s.pair_stiffness::<2>(dx), 3.0e9);
        assert!((s.pair_stiffness::<3>(dx) - 3.0e6).abs() < 1e-6);
        // 2D, m = rho dx^2: omega_c = sqrt(4 M / (rho dx^2)) = 2 c / dx.
        let rho: f64 = 3000.0;
        let c = (3.0e9 / rho).sqrt();
        let omega = s.contact_frequency::<2>(dx, rho * dx * dx);
        assert!((omega - 2.0 * c / dx).abs() < 1e-9 * omega);
        let dt = s.stable_time_step::<2>(dx, rho * dx * dx, 0.3);
        assert!((dt - 0.3 * dx / c).abs() < 1e-12 * dt);
    }
}
