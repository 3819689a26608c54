//! Particle storage: a structure of arrays, one vector per field, permuted or filtered together.

use crate::math::{Matrix, Real, Vector};
use serde::{Deserialize, Serialize};

/// The particles of all bodies, as a structure of arrays.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Particles<const D: usize> {
    /// Position x, m.
    pub position: Vec<Vector<D>>,
    /// Velocity v, m/s.
    pub velocity: Vec<Vector<D>>,
    /// Mass m, kg (per metre of thickness in 2D).
    pub mass: Vec<Real>,
    /// Density rho, kg/m^3.
    pub density: Vec<Real>,
    /// Cauchy stress sigma (in-plane part in 2D), Pa, tension positive.
    pub stress: Vec<Matrix<D>>,
    /// Out-of-plane stress sigma_zz of plane-strain models, Pa (zero otherwise).
    pub stress_zz: Vec<Real>,
    /// Index of the body the particle belongs to.
    pub body: Vec<u16>,
    /// Velocity held at zero (boundary condition, Imin & Geni 2014 eq. 12).
    pub fixed: Vec<bool>,
    /// Depth below the body's surface in the initial configuration, m (0 on the surface).
    pub depth: Vec<Real>,
    /// Outward unit normal of the body's surface near the particle (zero deep inside).
    pub normal: Vec<Vector<D>>,
    /// Index of the particle in the order it was given to the solver.
    pub original_index: Vec<u32>,
}

impl<const D: usize> Particles<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// The length of every field, named: each must be [`Particles::len`] (a checkpoint's particles are checked
    /// against it).
    pub fn field_lengths(&self) -> [(&'static str, usize); 11] {
        [
            ("positions", self.position.len()),
            ("velocities", self.velocity.len()),
            ("masses", self.mass.len()),
            ("densities", self.density.len()),
            ("stresses", self.stress.len()),
            ("sigma_zz values", self.stress_zz.len()),
            ("body ids", self.body.len()),
            ("fixed flags", self.fixed.len()),
            ("depths", self.depth.len()),
            ("normals", self.normal.len()),
            ("original indices", self.original_index.len()),
        ]
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Volume m / rho of particle `i`.
    #[inline]
    pub fn volume(&self, i: usize) -> Real {
        self.mass[i] / self.density[i]
    }

    /// Reorders every field: the new particle `k` is the old particle `order[k]`.
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<T: Clone>(v: &mut Vec<T>, order: &[u32]) {
            *v = order.iter().map(|&k| v[k as usize].clone()).collect();
        }
        assert_eq!(
            order.len(),
            self.len(),
            "a permutation must cover every particle"
        );
        apply(&mut self.position, order);
        apply(&mut self.velocity, order);
        apply(&mut self.mass, order);
        apply(&mut self.density, order);
        apply(&mut self.stress, order);
        apply(&mut self.stress_zz, order);
        apply(&mut self.body, order);
        apply(&mut self.fixed, order);
        apply(&mut self.depth, order);
        apply(&mut self.normal, order);
        apply(&mut self.original_index, order);
    }

    /// Appends one particle at rest with zero stress.
    pub fn push(
        &mut self,
        position: Vector<D>,
        velocity: Vector<D>,
        mass: Real,
        density: Real,
        body: u16,
        fixed: bool,
    ) {
        self.original_index.push(self.len() as u32);
        self.position.push(position);
        self.velocity.push(velocity);
        self.mass.push(mass);
        self.density.push(density);
        self.stress.push(Matrix::<D>::zeros());
        self.stress_zz.push(0.0);
        self.body.push(body);
        self.fixed.push(fixed);
        self.depth.push(0.0);
        self.normal.push(Vector::<D>::zeros());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_moves_every_field_together() {
        let mut p = Particles::<2>::default();
        for k in 0..4 {
            p.push(
                Vector::<2>::new(k as f64, 0.0),
                Vector::<2>::new(0.0, k as f64),
                k as f64 + 1.0,
                10.0,
                k,
                k == 2,
            );
        }
        p.stress[3][(0, 1)] = 7.0;
        p.permute(&[3, 2, 1, 0]);
        assert_eq!(p.position[0][0], 3.0);
        assert_eq!(p.velocity[0][1], 3.0);
        assert_eq!(p.mass[0], 4.0);
        assert_eq!(p.stress[0][(0, 1)], 7.0);
        assert_eq!(p.body[0], 3);
        assert!(p.fixed[1]);
        assert_eq!(p.original_index, vec![3, 2, 1, 0]);
    }
}
