//! Pair quantities computed once per interacting pair, and the per-body-pair kernel radii of eq. (13).

use crate::kernel::Kernel;
use crate::math::{Real, Vector};

/// Smoothing lengths of eq. (13): `h_body` between particles of one body, `h_contact` between bodies.
///
/// Imin & Geni (2014) eq. (13): the kernel radius k h_ij is 2 x 1.2 dx inside a body and 1.0 dx between
/// bodies, so two bodies interact only once their surfaces (dx/2 outside the outermost particle centres) touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelRadii {
    /// Smoothing length within one body, m.
    pub h_body: Real,
    /// Smoothing length between particles of different bodies, m.
    pub h_contact: Real,
}

impl KernelRadii {
    /// From the particle spacing, h / dx, and the contact support in units of dx (the support is 2h).
    pub fn from_spacing(spacing: Real, smoothing_ratio: Real, contact_support: Real) -> Self {
        KernelRadii { h_body: smoothing_ratio * spacing, h_contact: 0.5 * contact_support * spacing }
    }

    /// Smoothing length of a pair.
    #[inline]
    pub fn h(&self, same_body: bool) -> Real {
        if same_body {
            self.h_body
        } else {
            self.h_contact
        }
    }

    /// The smaller of the two smoothing lengths (it limits the time step).
    pub fn h_min(&self) -> Real {
        self.h_body.min(self.h_contact)
    }

    /// The largest support radius of any pair, m.
    pub fn max_support<K: Kernel>(&self) -> Real {
        K::SUPPORT * self.h_body.max(self.h_contact)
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
    /// Smoothing length of the pair.
    pub h: Real,
    /// nabla_i W_ij.
    pub grad_w: Vector<D>,
    /// Both particles belong to one body.
    pub same_body: bool,
}

impl<const D: usize> Pair<D> {
    /// The pair if `j` lies inside `i`'s support for this pair kind, else `None`.
    #[inline]
    pub fn new<K: Kernel>(x_i: &Vector<D>, x_j: &Vector<D>, same_body: bool, radii: &KernelRadii) -> Option<Self> {
        let h = radii.h(same_body);
        let x_ij = x_i - x_j;
        let r2 = x_ij.norm_squared();
        let support = K::SUPPORT * h;
        if r2 >= support * support || r2 == 0.0 {
            return None;
        }
        let r = r2.sqrt();
        let grad_w = x_ij * (K::dw_dr::<D>(r, h) / r);
        Some(Pair { x_ij, r, h, grad_w, same_body })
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
    use crate::kernel::CubicSpline;

    #[test]
    fn gradient_is_antisymmetric_and_points_to_the_neighbour() {
        let radii = KernelRadii::from_spacing(1e-3, 1.2, 1.0);
        let a = Vector::<2>::new(0.1e-3, 0.2e-3);
        let b = Vector::<2>::new(1.0e-3, -0.3e-3);
        let p = Pair::new::<CubicSpline>(&a, &b, true, &radii).unwrap();
        let q = Pair::new::<CubicSpline>(&b, &a, true, &radii).unwrap();
        assert!((p.grad_w + q.grad_w).norm() < 1e-12 * p.grad_w.norm());
        // W decreases with r, so nabla_i W points from i towards j.
        assert!(p.grad_w.dot(&(b - a)) > 0.0);
    }

    #[test]
    fn contact_support_is_one_spacing() {
        let dx = 1e-3;
        let radii = KernelRadii::from_spacing(dx, 1.2, 1.0);
        let a = Vector::<2>::zeros();
        assert!(Pair::new::<CubicSpline>(&a, &Vector::<2>::new(dx, 0.0), false, &radii).is_none());
        assert!(Pair::new::<CubicSpline>(&a, &Vector::<2>::new(0.999 * dx, 0.0), false, &radii).is_some());
        assert!(Pair::new::<CubicSpline>(&a, &Vector::<2>::new(2.3 * dx, 0.0), true, &radii).is_some());
        assert!(Pair::new::<CubicSpline>(&a, &Vector::<2>::new(2.4 * dx, 0.0), true, &radii).is_none());
    }
}
