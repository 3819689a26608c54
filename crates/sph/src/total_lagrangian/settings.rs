//! The settings of the total-Lagrangian formulation ([`TlSettings`]) and their checks. Its contact between
//! bodies is the solver settings' ([`crate::SolverSettings::contact`]), as for every formulation.

use crate::error::SphError;
use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Default hourglass coefficient alpha (see [`super::hourglass`]). Measured (docs/total-lagrangian.md): on the
/// colliding rubber rings it lowers the particle-scale roughness of the stress from 0.37 (off) to 0.26 (alpha =
/// 10: 0.17); it shortens the bending period of the oscillating plate by less than 1% (8 layers: +8.2% off, +7.4%
/// on, against thin-plate theory) and lowers the gear's contact peak by 10% (alpha = 10: 37%); it has a
/// potential, so the energy stays conserved.
pub const DEFAULT_HOURGLASS: Real = 1.0;

/// Settings of the total-Lagrangian formulation besides [`crate::SolverSettings`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TlSettings {
    /// Hourglass coefficient alpha of [`super::hourglass`] (0: off). Default [`DEFAULT_HOURGLASS`].
    pub hourglass: Real,
}

impl Default for TlSettings {
    fn default() -> Self {
        TlSettings {
            hourglass: DEFAULT_HOURGLASS,
        }
    }
}

pub(crate) fn check_tl_settings(tl: &TlSettings) -> Result<(), SphError> {
    if !(tl.hourglass.is_finite() && tl.hourglass >= 0.0) {
        return Err(SphError::InvalidSetup(format!(
            "total-Lagrangian settings: hourglass {} must be finite and non-negative",
            tl.hourglass
        )));
    }
    Ok(())
}
