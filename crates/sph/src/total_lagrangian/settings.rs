//! The settings of the total-Lagrangian formulation ([`TlSettings`], [`TlContact`]) and their checks.

use crate::equations::penalty::PenaltySettings;
use crate::equations::surface_contact::{SurfaceChain, SurfaceContactSettings};
use crate::error::SphError;
use crate::math::Real;
use crate::particles::Particles;
use crate::setup::BodyInfo;
use serde::{Deserialize, Serialize};

/// Default hourglass coefficient alpha (see [`hourglass`]). Measured (docs/total-lagrangian.md): on the colliding
/// rubber rings it lowers the particle-scale roughness of the stress from 0.37 (off) to 0.26 (alpha = 10: 0.17);
/// it shortens the bending period of the oscillating plate by less than 1% (8 layers: +8.2% off, +7.4% on, against
/// thin-plate theory) and lowers the gear's contact peak by 10% (alpha = 10: 37%); it has a potential, so the
/// energy stays conserved.
pub const DEFAULT_HOURGLASS: Real = 1.0;

/// The contact between bodies of the total-Lagrangian solver.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TlContact {
    /// Penalty springs between particles of different bodies ([`crate::equations::penalty`]).
    Penalty(PenaltySettings),
    /// Surface-to-surface contact ([`crate::equations::surface_contact`]); every body of a multi-body model must
    /// have a contact surface ([`crate::BodySetup::contact_surface`]).
    Surface(SurfaceContactSettings),
}

/// Settings of the total-Lagrangian formulation besides [`SolverSettings`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TlSettings {
    /// Hourglass coefficient alpha of [`hourglass`] (0: off). Default [`DEFAULT_HOURGLASS`].
    pub hourglass: Real,
    /// Contact between bodies. Default: the particle-pair penalty contact with its defaults.
    pub contact: TlContact,
}

impl Default for TlSettings {
    fn default() -> Self {
        TlSettings {
            hourglass: DEFAULT_HOURGLASS,
            contact: TlContact::Penalty(PenaltySettings::default()),
        }
    }
}

/// The bodies' contact-surface chains with their particle indices mapped to the solver's order, checked.
pub(crate) fn mapped_chains<const D: usize>(
    chains: &[Vec<SurfaceChain<D>>],
    body_sizes: &[usize],
    particles: &Particles<D>,
    bodies: &[BodyInfo],
) -> Result<Vec<Vec<SurfaceChain<D>>>, SphError> {
    if D != 2 {
        return Err(SphError::InvalidSetup(
            "surface contact is implemented for 2D models; use the particle-pair penalty contact in 3D".into(),
        ));
    }
    let mut new_index = vec![0u32; particles.len()];
    for (i, &o) in particles.original_index.iter().enumerate() {
        new_index[o as usize] = i as u32;
    }
    let mut first = 0;
    let mut mapped = Vec::with_capacity(chains.len());
    for (b, body_chains) in chains.iter().enumerate() {
        if body_chains.is_empty() {
            return Err(SphError::InvalidSetup(format!(
                "body `{}` has no contact surface; the surface contact needs one on every body",
                bodies[b].name
            )));
        }
        let mut out = Vec::with_capacity(body_chains.len());
        for chain in body_chains {
            let n = chain.particles.len();
            if chain.offsets.len() != n || chain.normals.len() != n || n < 2 {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: a contact surface needs at least 2 vertices, each with an offset and a normal \
                     ({n} vertices, {} offsets, {} normals)",
                    bodies[b].name,
                    chain.offsets.len(),
                    chain.normals.len()
                )));
            }
            if let Some(k) = chain
                .normals
                .iter()
                .position(|n| !(n.norm() > 0.0 && n.iter().all(|x| x.is_finite())))
            {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface vertex {k} has no outward normal (a part one particle thin?)",
                    bodies[b].name
                )));
            }
            if let Some(&k) = chain.particles.iter().find(|&&k| k >= body_sizes[b]) {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface vertex on particle {k} of {}",
                    bodies[b].name, body_sizes[b]
                )));
            }
            let mut c = chain.clone();
            for k in c.particles.iter_mut() {
                *k = new_index[first + *k] as usize;
            }
            out.push(c);
        }
        mapped.push(out);
        first += body_sizes[b];
    }
    Ok(mapped)
}

pub(crate) fn check_tl_settings(tl: &TlSettings) -> Result<(), SphError> {
    let finite_non_negative = |v: Real| v.is_finite() && v >= 0.0;
    if !finite_non_negative(tl.hourglass) {
        return Err(SphError::InvalidSetup(format!(
            "total-Lagrangian settings: hourglass {} must be finite and non-negative",
            tl.hourglass
        )));
    }
    match &tl.contact {
        TlContact::Surface(s) if !s.is_valid() => Err(SphError::InvalidSetup(format!(
            "surface contact: stiffness scale {}, damping {}, friction {}, modulus {} Pa and density {} \
             kg/m^3 must be finite and non-negative",
            s.stiffness_scale, s.damping, s.friction, s.modulus, s.density
        ))),
        TlContact::Penalty(c)
            if !([c.stiffness_scale, c.damping, c.modulus]
                .into_iter()
                .all(finite_non_negative)
                && c.distance > 0.0
                && c.distance.is_finite()) =>
        {
            Err(SphError::InvalidSetup(format!(
                "penalty contact: stiffness scale {}, damping {}, distance {} dx and modulus {} Pa must be finite \
                 and non-negative (the distance positive)",
                c.stiffness_scale, c.damping, c.distance, c.modulus
            )))
        }
        _ => Ok(()),
    }
}
