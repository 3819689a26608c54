//! The kernel-radius contact of Imin & Geni (2014) eq. (13) as a filter of the pairs across bodies: which pairs
//! of particles of different bodies enter the updated-Lagrangian pair sums, and what they carry there. It is a
//! pair filter, not a force: touching bodies interact as one continuum through the formulation's own sums
//! (docs/physics.md). The contact model that switches it on is [`crate::contact::kernel_radius`].
//!
//! Three rules, all here:
//! - admission ([`KernelRadiusFilter::admits`]): a pair across bodies interacts once its surface gap
//!   ([`surface_gap`]) is below the contact radius (see [`super::pair::KernelRadii`]);
//! - stage 1 ([`KernelRadiusFilter::pair_active`]): such a pair enters the kinematics only while it closes or
//!   the stress across it is compressive;
//! - stage 3 ([`KernelRadiusFilter::transmits`]): its stress force is kept only while it pushes the particles
//!   apart.

use crate::math::{Matrix, Real, Vector};

/// The filter of eq. (13): pairs across bodies whose surface gap is below `cutoff` interact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelRadiusFilter {
    /// Surface gap below which particles of different bodies interact, m.
    pub cutoff: Real,
}

impl KernelRadiusFilter {
    /// The filter of contact radius `cutoff`, m.
    pub fn new(cutoff: Real) -> Self {
        KernelRadiusFilter { cutoff }
    }

    /// Whether a pair across bodies with surface gap `gap` (m) interacts. A gap that is not a number admits
    /// the pair, so that the fields' finiteness check after the step reports it.
    #[inline]
    pub fn admits(&self, gap: Real) -> bool {
        gap < self.cutoff || gap.is_nan()
    }

    /// Whether an admitted pair of particles of different bodies enters this step's kinematics (stage 1).
    ///
    /// The kernel-radius contact lets the bodies act as one continuum across the contact; left alone it would
    /// also carry tension and glue them. A pair across bodies is therefore active only while it is closing
    /// (`v_ij . x_ij < 0`) or while the normal stress across it, `e . (sigma_i + sigma_j)/2 . e`, is
    /// compressive. Once the stress across the contact turns tensile and the particles no longer approach, they
    /// see each other no more: the surfaces are free again and the bodies can separate.
    #[inline]
    pub fn pair_active<const D: usize>(
        x_ij: &Vector<D>,
        v_ij: &Vector<D>,
        sigma_i: &Matrix<D>,
        sigma_j: &Matrix<D>,
    ) -> bool {
        if v_ij.dot(x_ij) < 0.0 {
            return true;
        }
        let normal_stress = x_ij.dot(&((sigma_i + sigma_j) * x_ij));
        normal_stress < 0.0
    }

    /// Whether the stress force `a` of an admitted pair across bodies at separation `x_ij` is kept (stage 3):
    /// only while it pushes the particles apart; contact transmits compression and shear, never tension.
    #[inline]
    pub fn transmits<const D: usize>(a: &Vector<D>, x_ij: &Vector<D>) -> bool {
        let push = a.dot(x_ij);
        push > 0.0 || push.is_nan()
    }
}

/// Surface gap of a pair of particles of different bodies: `|x_ij . n_ij| - d_i - d_j`, the distance of the two
/// bodies' outermost particle layers measured along the contact normal `n_ij = (n_i - n_j)/|n_i - n_j|`, from
/// the particles' outward surface normals `n` and depths below the surface `d`. The projection is used only for
/// surfaces that face each other (`n_i . n_j < -0.9`); elsewhere (particles deep inside without a normal, edges
/// and corners whose normals mix two faces, two particles of one end face in 3D) the distance `r_ij - d_i - d_j`
/// is used, which never lets particles interact before their centres are within reach.
#[inline]
pub fn surface_gap<const D: usize>(
    x_ij: &Vector<D>,
    normal_i: &Vector<D>,
    normal_j: &Vector<D>,
    depth_i: Real,
    depth_j: Real,
) -> Real {
    let along = if normal_i.dot(normal_j) < FACING {
        let n = normal_i - normal_j;
        x_ij.dot(&n).abs() / n.norm()
    } else {
        x_ij.norm()
    };
    along - depth_i - depth_j
}

/// Largest `n_i . n_j` of two surfaces that face each other across a contact.
const FACING: Real = -0.9;
