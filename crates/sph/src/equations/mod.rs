//! The governing equations, one small unit per equation (Imin & Geni 2014, eqs. 8-10 and 13, corrected).
//!
//! Each stage is a gather loop over particles (each particle writes only its own outputs), reading the fields
//! through a [`FieldsView`]. Stages write rates; only the core's integrator ([`crate::core`]) changes the state.

pub mod artificial_stress;
pub mod constitutive;
pub mod eq9;
pub mod kernel_radius;
pub mod kinematics;
pub mod momentum;
pub mod pair;
pub mod pair_cache;
pub mod penalty;
pub mod surface_contact;
pub mod viscosity;

use crate::math::{Matrix, Real, Vector};
use crate::particles::Particles;

impl<'a, const D: usize> FieldsView<'a, D> {
    /// The fields of `p`.
    pub fn of(p: &'a Particles<D>) -> Self {
        FieldsView {
            position: &p.position,
            velocity: &p.velocity,
            mass: &p.mass,
            density: &p.density,
            stress: &p.stress,
            body: &p.body,
            depth: &p.depth,
            normal: &p.normal,
        }
    }

    /// Surface gap of particles `i` and `j` of different bodies at separation `x_ij`.
    #[inline]
    pub fn gap(&self, i: usize, j: usize, x_ij: &Vector<D>) -> Real {
        kernel_radius::surface_gap(
            x_ij,
            &self.normal[i],
            &self.normal[j],
            self.depth[i],
            self.depth[j],
        )
    }
}

/// Read-only view of the particle fields the equations use.
#[derive(Clone, Copy)]
pub struct FieldsView<'a, const D: usize> {
    /// Positions, m.
    pub position: &'a [Vector<D>],
    /// Velocities, m/s.
    pub velocity: &'a [Vector<D>],
    /// Masses, kg.
    pub mass: &'a [Real],
    /// Densities, kg/m^3.
    pub density: &'a [Real],
    /// Cauchy stresses (in-plane in 2D), Pa.
    pub stress: &'a [Matrix<D>],
    /// Body index of each particle.
    pub body: &'a [u16],
    /// Depth of each particle below its body's surface, m (see [`kernel_radius::surface_gap`]).
    pub depth: &'a [Real],
    /// Outward surface normal of each particle (zero deep inside), see [`kernel_radius::surface_gap`].
    pub normal: &'a [Vector<D>],
}
