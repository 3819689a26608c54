//! The particle-pair penalty contact: springs with a dashpot between particles of different bodies
//! ([`crate::equations::penalty`]), both formulations. It reads the candidate pairs the formulation keeps (the
//! updated-Lagrangian neighbour list, or the total-Lagrangian contact list of [`ContactModel::search_radius`]).

use super::{particle_contact_pressure, BuildContact, ContactContext, ContactInput, ContactModel};
use crate::equations::penalty::{penalty_accelerations, penalty_contact_energy, PenaltySettings};
use crate::error::SphError;
use crate::math::{Real, Vector};

impl BuildContact for PenaltySettings {
    fn build<const D: usize>(
        &self,
        ctx: &ContactContext<'_, D>,
    ) -> Result<Box<dyn ContactModel<D>>, SphError> {
        let finite_non_negative = |v: Real| v.is_finite() && v >= 0.0;
        let c = self;
        if !([c.stiffness_scale, c.damping, c.modulus]
            .into_iter()
            .all(finite_non_negative)
            && c.distance > 0.0
            && c.distance.is_finite())
        {
            return Err(SphError::InvalidSetup(format!(
                "penalty contact: stiffness scale {}, damping {}, distance {} dx and modulus {} Pa must be finite \
                 and non-negative (the distance positive)",
                c.stiffness_scale, c.damping, c.distance, c.modulus
            )));
        }
        if ctx.graded {
            return Err(SphError::InvalidSetup(
                "graded particles need the surface contact between bodies (the particle-pair penalty contact \
                 has one spacing)"
                    .into(),
            ));
        }
        let settings = self.with_modulus_of(ctx.bodies.iter().map(|b| b.modulus));
        Ok(Box::new(PenaltyContact::new(settings, ctx.spacing)))
    }
}

/// Penalty springs between particles of different bodies.
#[derive(Clone, Copy, Debug)]
pub struct PenaltyContact {
    settings: PenaltySettings,
    spacing: Real,
}

impl PenaltyContact {
    /// The contact of `settings` (modulus filled in) on particles of spacing `spacing`.
    pub fn new(settings: PenaltySettings, spacing: Real) -> Self {
        PenaltyContact { settings, spacing }
    }
}

impl<const D: usize> ContactModel<D> for PenaltyContact {
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real {
        let min_mass = mass.iter().cloned().fold(Real::INFINITY, Real::min);
        self.settings
            .stable_time_step::<D>(self.spacing, min_mass, cfl)
    }
    fn search_radius(&self) -> Option<Real> {
        Some(self.settings.contact_distance(self.spacing))
    }
    fn accelerations(&mut self, input: &ContactInput<'_, D>, _dt: Real, out: &mut [Vector<D>]) {
        self.trial_accelerations(input, out);
    }
    fn trial_accelerations(&self, input: &ContactInput<'_, D>, out: &mut [Vector<D>]) {
        penalty_accelerations(
            &input.fields,
            input.candidates,
            &self.settings,
            self.spacing,
            out,
        );
    }
    fn energy(&self, input: &ContactInput<'_, D>) -> Real {
        penalty_contact_energy(
            &input.fields,
            input.candidates,
            &self.settings,
            self.spacing,
        )
    }
    fn max_pressure(&self, mass: &[Real], contact: &[Vector<D>]) -> Real {
        particle_contact_pressure(self.spacing, contact.iter(), mass)
    }
}
