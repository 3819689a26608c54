//! The paper's kernel-radius contact (eq. 13), updated-Lagrangian only: no forces of its own. It hands the
//! formulation the filter of the pairs across bodies that enter its pair sums
//! ([`crate::equations::kernel_radius`]), and reports what those pairs carried.

use super::{particle_contact_pressure, BuildContact, ContactContext, ContactInput, ContactModel};
use crate::equations::kernel_radius::KernelRadiusFilter;
use crate::error::SphError;
use crate::math::{Real, Vector};

/// The settings of the kernel-radius contact (`solver.contact = "kernel_radius"`): the contact radius is the
/// settings' `contact_radius` ([`crate::SolverSettings`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KernelRadiusSettings;

impl BuildContact for KernelRadiusSettings {
    fn build<const D: usize>(
        &self,
        ctx: &ContactContext<'_, D>,
    ) -> Result<Box<dyn ContactModel<D>>, SphError> {
        if ctx.reference.is_some() {
            return Err(SphError::InvalidSetup(
                "the kernel-radius contact acts through the updated-Lagrangian pair sums; the \
                 total-Lagrangian formulation takes the penalty, surface or no contact"
                    .into(),
            ));
        }
        Ok(Box::new(KernelRadiusContact {
            filter: KernelRadiusFilter::new(ctx.radii.contact_cutoff),
            spacing: ctx.spacing,
        }))
    }
}

/// The kernel-radius contact of a solver.
#[derive(Clone, Copy, Debug)]
pub struct KernelRadiusContact {
    filter: KernelRadiusFilter,
    spacing: Real,
}

impl<const D: usize> ContactModel<D> for KernelRadiusContact {
    fn stable_time_step(&self, _mass: &[Real], _cfl: Real) -> Real {
        // The pairs across bodies are continuum pairs, limited by the formulation's own step.
        Real::INFINITY
    }
    fn pair_filter(&self) -> Option<&KernelRadiusFilter> {
        Some(&self.filter)
    }
    fn exerts_forces(&self) -> bool {
        false
    }
    fn accelerations(&mut self, _input: &ContactInput<'_, D>, _dt: Real, out: &mut [Vector<D>]) {
        out.fill(Vector::<D>::zeros());
    }
    fn trial_accelerations(&self, _input: &ContactInput<'_, D>, out: &mut [Vector<D>]) {
        out.fill(Vector::<D>::zeros());
    }
    fn energy(&self, _input: &ContactInput<'_, D>) -> Real {
        0.0
    }
    fn max_pressure(&self, mass: &[Real], contact: &[Vector<D>]) -> Real {
        particle_contact_pressure(self.spacing, contact.iter(), mass)
    }
}
