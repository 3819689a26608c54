//! What the last evaluation of the surface contact found: its energy, the pressures, the deepest penetration,
//! a pass-through, the particles in contact.

use super::{SurfaceContact, SurfaceContactSettings};
use crate::math::{Real, Vector};

impl<const D: usize> SurfaceContact<D> {
    /// Potential energy of the contact springs, `sum_v 1/2 (1/2 eps A_v g_v^2)` over the slave passes of the last
    /// evaluation, J (J/m in 2D); with damping and friction off, kinetic + strain + this is conserved.
    pub fn energy(&self, settings: &SurfaceContactSettings) -> Real {
        self.penetration
            .iter()
            .zip(&self.area)
            .zip(&self.spacing)
            .map(|((g, a), &dx)| 0.25 * settings.penalty(dx) * a * g * g)
            .sum()
    }

    /// Normal contact pressure at each vertex from the last evaluation: the compressive normal part of its total
    /// contact force over its tributary length, Pa.
    pub fn pressures(&self) -> Vec<Real> {
        (0..self.len())
            .map(|v| {
                let a = self.area[v];
                if a > 0.0 {
                    (-self.force[v].dot(&self.normal[v])).max(0.0) / a
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The deepest penetration of a vertex into another body's surface in the last evaluation (m) and the particle
    /// carrying that vertex; `(0, 0)` without contact.
    pub fn deepest_penetration(&self) -> (Real, u32) {
        self.penetration
            .iter()
            .enumerate()
            .fold((0.0, 0), |best, (v, &g)| {
                if g > best.0 {
                    (g, self.particle[v])
                } else {
                    best
                }
            })
    }

    /// The deepest vertex that passed through another body's surface in the last evaluation (depth beyond the
    /// contact's reach of half a segment, m, and its particle), if any: the surfaces can no longer be separated.
    pub fn passed_through(&self) -> Option<(Real, u32)> {
        self.passed_through
            .iter()
            .enumerate()
            .filter(|(_, &d)| d > 0.0)
            .fold(None, |best: Option<(Real, u32)>, (v, &d)| match best {
                Some((b, _)) if b >= d => best,
                _ => Some((d, self.particle[v])),
            })
    }

    /// Which particles carry a surface point that had a contact force in the last evaluation.
    pub fn particles_in_contact(&self, particles: usize) -> Vec<bool> {
        let mut flags = vec![false; particles];
        for (v, f) in self.force.iter().enumerate() {
            if *f != Vector::<D>::zeros() {
                flags[self.particle[v] as usize] = true;
            }
        }
        flags
    }

    /// Largest normal contact pressure of the last evaluation, Pa.
    pub fn max_pressure(&self) -> Real {
        self.pressures().into_iter().fold(0.0, Real::max)
    }

    /// Tributary length (2D, m) or area (3D, m^2) of each vertex, reference configuration.
    pub fn areas(&self) -> &[Real] {
        &self.area
    }

    /// Penetration of each vertex as slave in the last evaluation (0 out of contact), m.
    pub fn penetrations(&self) -> &[Real] {
        &self.penetration
    }
}
