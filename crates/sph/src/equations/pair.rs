//! Pair quantities computed once per interacting pair, and the per-body-pair kernel radii of eq. (13).

use crate::kernel::Kernel;
use crate::math::{Real, Vector};

/// Kernel radii of eq. (13): the support of a pair is `2h` inside a body and `contact_cutoff` between bodies
/// (applied by the kernel-radius contact's filter, [`super::kernel_radius::KernelRadiusFilter`]).
///
/// Imin & Geni (2014) eq. (13) give the kernel radius k h_ij as 2 x 1.2 dx inside a body and 1.0 dx between
/// bodies, so that two bodies interact only once their surfaces (dx/2 outside the outermost particle centres)
/// touch. A kernel whose own smoothing length is dx/2 vanishes (as (2 - q)^2 in its gradient) exactly at the
/// touching distance, so at the sub-micrometre approach of an elastic impact it transmits almost nothing, and a
/// surface particle meets only the one particle facing it, while in the bulk every pair straddling a plane
/// carries force across it (docs/physics.md gives the measurements). gearsph therefore keeps the contact radius
/// as the *touching criterion* and lets touching bodies interact as one continuum: a pair (i, j) of different
/// bodies interacts, with the body's kernel W(r, h), when `r_ij < 2h` and its surface gap (see [`super::kernel_radius::surface_gap`])
/// is below the contact radius. Across a flat contact every pair that would straddle the plane inside one body
/// then interacts, and the contact opens and closes where eq. (13) says: when the outermost particle layers
/// are one contact radius apart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelRadii {
    /// Smoothing length h, m (support 2h within one body).
    pub h: Real,
    /// Surface gap below which particles of different bodies interact, m.
    pub contact_cutoff: Real,
}

impl KernelRadii {
    /// From the particle spacing dx, h / dx, and the contact cut-off in units of dx.
    pub fn from_spacing(spacing: Real, smoothing_ratio: Real, contact_radius: Real) -> Self {
        KernelRadii {
            h: smoothing_ratio * spacing,
            contact_cutoff: contact_radius * spacing,
        }
    }

    /// The largest support radius of any pair, m.
    pub fn max_support<K: Kernel>(&self) -> Real {
        K::SUPPORT * self.h
    }
}

/// Quantities of one interacting pair (i, j), computed once: `x_ij = x_i - x_j`, `r = |x_ij|`, the pair's
/// smoothing length, and `grad_w = nabla_i W(x_ij, h) = x_ij / r dW/dr`.
#[derive(Clone, Copy, Debug)]
pub struct Pair<const D: usize> {
    /// x_i - x_j.
    pub x_ij: Vector<D>,
    /// |x_ij|.
    pub r: Real,
    /// Smoothing length, m.
    pub h: Real,
    /// nabla_i W_ij.
    pub grad_w: Vector<D>,
    /// Both particles belong to one body.
    pub same_body: bool,
}

impl<const D: usize> Pair<D> {
    /// The pair if `j` lies inside `i`'s support and, for particles of different bodies, `admit_across(x_ij)`
    /// admits it (the kernel-radius contact's filter, [`super::kernel_radius`]); else `None`.
    #[inline]
    pub fn new<K: Kernel>(
        x_i: &Vector<D>,
        x_j: &Vector<D>,
        same_body: bool,
        radii: &KernelRadii,
        admit_across: impl FnOnce(&Vector<D>) -> bool,
    ) -> Option<Self> {
        let h = radii.h;
        let x_ij = x_i - x_j;
        let r2 = x_ij.norm_squared();
        let support = K::SUPPORT * h;
        if r2 >= support * support || r2 == 0.0 {
            return None;
        }
        let r = r2.sqrt();
        if !same_body && !admit_across(&x_ij) {
            return None;
        }
        let grad_w = x_ij * (K::dw_dr::<D>(r, h) / r);
        Some(Pair {
            x_ij,
            r,
            h,
            grad_w,
            same_body,
        })
    }

    /// Unit vector from j to i.
    #[inline]
    pub fn e_ij(&self) -> Vector<D> {
        self.x_ij / self.r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::kernel_radius::{surface_gap, KernelRadiusFilter};
    use crate::kernel::CubicSpline;

    #[test]
    fn gradient_is_antisymmetric_and_points_to_the_neighbour() {
        let radii = KernelRadii::from_spacing(1e-3, 1.2, 1.0);
        let a = Vector::<2>::new(0.1e-3, 0.2e-3);
        let b = Vector::<2>::new(1.0e-3, -0.3e-3);
        let p = Pair::new::<CubicSpline>(&a, &b, true, &radii, |_| true).unwrap();
        let q = Pair::new::<CubicSpline>(&b, &a, true, &radii, |_| true).unwrap();
        assert!((p.grad_w + q.grad_w).norm() < 1e-12 * p.grad_w.norm());
        // W decreases with r, so nabla_i W points from i towards j.
        assert!(p.grad_w.dot(&(b - a)) > 0.0);
    }

    #[test]
    fn contact_opens_at_one_spacing_of_surface_gap() {
        let dx = 1e-3;
        let radii = KernelRadii::from_spacing(dx, 1.2, 1.0);
        let a = Vector::<2>::zeros();
        let at = |x: f64, y: f64| Vector::<2>::new(x, y);
        // Body i below (outward normal +y), body j above (outward normal -y), both particles on the surface.
        let (ni, nj) = (at(0.0, 1.0), at(0.0, -1.0));
        let filter = KernelRadiusFilter::new(radii.contact_cutoff);
        let gap = |d_i: f64, d_j: f64| {
            move |x: &Vector<2>| filter.admits(surface_gap(x, &ni, &nj, d_i, d_j))
        };
        assert!(Pair::new::<CubicSpline>(&a, &at(0.0, dx), false, &radii, gap(0.0, 0.0)).is_none());
        assert!(
            Pair::new::<CubicSpline>(&a, &at(0.0, 0.999 * dx), false, &radii, gap(0.0, 0.0))
                .is_some()
        );
        // The diagonal neighbour across a closed contact interacts as it would inside one body.
        assert!(
            Pair::new::<CubicSpline>(&a, &at(dx, 0.999 * dx), false, &radii, gap(0.0, 0.0))
                .is_some()
        );
        // A particle one layer deep facing a surface particle.
        assert!(
            Pair::new::<CubicSpline>(&a, &at(0.0, 1.999 * dx), false, &radii, gap(0.0, dx))
                .is_some()
        );
        assert!(
            Pair::new::<CubicSpline>(&a, &at(0.0, 2.0 * dx), false, &radii, gap(0.0, dx)).is_none()
        );
        // Within a body the support is 2h = 2.4 dx.
        assert!(Pair::new::<CubicSpline>(&a, &at(2.3 * dx, 0.0), true, &radii, |_| true).is_some());
        assert!(Pair::new::<CubicSpline>(&a, &at(2.4 * dx, 0.0), true, &radii, |_| true).is_none());
    }
}
