//! No contact between bodies: they pass through each other, each free of the others. For free-vibration and
//! wave tests, where a contact would only add its time-step limit and its search.

use super::{BuildContact, ContactContext, ContactInput, ContactModel};
use crate::error::SphError;
use crate::math::{Real, Vector};

/// The settings of no contact (`solver.contact = "none"`); there are none.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoContactSettings;

impl BuildContact for NoContactSettings {
    fn build<const D: usize>(
        &self,
        _ctx: &ContactContext<'_, D>,
    ) -> Result<Box<dyn ContactModel<D>>, SphError> {
        Ok(Box::new(NoContact))
    }
}

/// No contact: no forces, no time-step limit, no search.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoContact;

impl<const D: usize> ContactModel<D> for NoContact {
    fn stable_time_step(&self, _mass: &[Real], _cfl: Real) -> Real {
        Real::INFINITY
    }
    fn separates_bodies(&self) -> bool {
        false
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
    fn max_pressure(&self, _mass: &[Real], _contact: &[Vector<D>]) -> Real {
        0.0
    }
}
