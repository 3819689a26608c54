//! Errors of the solver: invalid set-up, and failures during a run that say what, where and when.

use crate::math::Real;

/// Where and when a run failed.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureSite {
    /// Step number (the failing step).
    pub step: u64,
    /// Simulated time at the start of the failing step, s.
    pub time: Real,
    /// Particle index (in the caller's original order).
    pub particle: usize,
    /// Body index.
    pub body: usize,
    /// Position of the particle, m (padded to 3 components).
    pub position: [Real; 3],
}

impl std::fmt::Display for FailureSite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "particle {} of body {} at ({:.6e}, {:.6e}, {:.6e}) m, step {}, t = {:.6e} s",
            self.particle,
            self.body,
            self.position[0],
            self.position[1],
            self.position[2],
            self.step,
            self.time
        )
    }
}

/// An error of the solver.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SphError {
    /// The set-up cannot be simulated.
    #[error("invalid solver set-up: {0}")]
    InvalidSetup(String),
    /// A field became NaN or infinite.
    #[error("{field} is not finite at {site}")]
    NonFinite {
        /// Which field.
        field: &'static str,
        /// Where and when.
        site: FailureSite,
    },
    /// A particle moved more than a smoothing length in one step (the time step is too large or the run blew up).
    #[error("a particle moved {displacement:.3e} m (more than h = {h:.3e} m) in one step: {site}")]
    MovedTooFar {
        /// Displacement in the step, m.
        displacement: Real,
        /// Smoothing length, m.
        h: Real,
        /// Where and when.
        site: FailureSite,
    },
    /// A surface point of one body passed through another body's surface (deeper than the contact's reach).
    #[error("a surface point passed {depth:.3e} m through another body's surface: {site}")]
    SurfacePassedThrough {
        /// Depth below the other body's surface, m.
        depth: Real,
        /// The particle carrying the surface point; where and when.
        site: FailureSite,
    },
    /// The time step fell below its floor.
    #[error("the time step collapsed to {dt:.3e} s (floor {floor:.3e} s) at step {step}, t = {time:.6e} s")]
    TimeStepCollapsed {
        /// The time step, s.
        dt: Real,
        /// The smallest time step allowed, s.
        floor: Real,
        /// Step number.
        step: u64,
        /// Simulated time, s.
        time: Real,
    },
}
