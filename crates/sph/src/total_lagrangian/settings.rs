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
    /// 3D: the period along z with which the reference neighbourhoods wrap
    /// ([`super::reference::ReferencePairs::build_periodic`]), so that the end planes of a slice are joined
    /// as in a body that goes on along z: a plane-strain slice without the end faces' truncated kernels.
    /// `None` (default): no wrapping. Uniform particles only; their z span must be shorter than the period.
    #[serde(default)]
    pub periodic_along_z: Option<Real>,
}

impl Default for TlSettings {
    fn default() -> Self {
        TlSettings {
            hourglass: DEFAULT_HOURGLASS,
            periodic_along_z: None,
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
    if let Some(period) = tl.periodic_along_z {
        if !(period.is_finite() && period > 0.0) {
            return Err(SphError::InvalidSetup(format!(
                "total-Lagrangian settings: periodic_along_z {period} must be finite and positive"
            )));
        }
    }
    Ok(())
}

/// The checks of [`TlSettings::periodic_along_z`] that need the model: 3D, uniform particles, a z span
/// shorter than the period, and a period of at least a hundredth of the support (the images are counted in
/// an `i8`).
pub(crate) fn check_periodic_along_z(
    period: Real,
    dimension: usize,
    graded: bool,
    z_span: Real,
    support: Real,
) -> Result<(), SphError> {
    let refuse = |why: String| {
        Err(SphError::InvalidSetup(format!(
            "total-Lagrangian settings: periodic_along_z {period}: {why}"
        )))
    };
    if dimension != 3 {
        return refuse(format!(
            "wrapping along z needs a 3D model, not {dimension}D"
        ));
    }
    if graded {
        return refuse("wrapping along z needs uniform particles, not graded ones".into());
    }
    if z_span >= period {
        return refuse(format!(
            "the particles span {z_span} m along z, which must be less than the period"
        ));
    }
    if period < support / 100.0 {
        return refuse(format!(
            "the period must be at least a hundredth of the kernel support {support} m"
        ));
    }
    Ok(())
}
