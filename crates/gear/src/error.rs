//! The one error type of the crate: every refusal names the parameter, its value and what is allowed.

/// A gear, gear pair, outline or particle model that cannot be made.
///
/// The message always has the form `name = value: what is allowed`, so that a command line or a case file can
/// pass it to the user unchanged (the name is the key a user types, e.g. `teeth`, `profile_shift`, `spacing`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearError {
    /// A parameter outside its allowed range.
    #[error("{name} = {value}: {allowed}")]
    Parameter {
        /// The parameter as a user names it (`module`, `teeth`, `pressure_angle_deg`, ...).
        name: &'static str,
        /// The value given, formatted with its unit.
        value: String,
        /// What is allowed, or why the value cannot be used.
        allowed: String,
    },
}

impl GearError {
    /// Builds a [`GearError::Parameter`].
    pub fn parameter(
        name: &'static str,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        GearError::Parameter {
            name,
            value: value.into(),
            allowed: allowed.into(),
        }
    }

    /// The parameter the error is about.
    pub fn name(&self) -> &'static str {
        match self {
            GearError::Parameter { name, .. } => name,
        }
    }
}

/// Formats a length in metres for a message, with its unit.
pub(crate) fn metres(v: f64) -> String {
    format!("{v} m")
}

/// Formats a length in millimetres, three decimals, for the `allowed` part of a message.
pub(crate) fn mm(v: f64) -> String {
    format!("{:.4} mm", v * 1e3)
}
