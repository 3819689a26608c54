//! Errors that reach the user, and the exit code each one maps to (docs/architecture.md, "Command line").

use std::fmt;

/// Exit code for bad input: case files, flags, files, gear parameters that cannot be made.
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code for a simulation that failed (NaN, blow-up, particles lost); the last good state is written.
pub const EXIT_SIMULATION_FAILED: i32 = 3;
/// Exit code for a run stopped by the user (Ctrl-C), after everything was written.
pub const EXIT_INTERRUPTED: i32 = 130;

/// An error of the application, classified by what the user has to do about it.
#[derive(Debug)]
pub enum AppError {
    /// The input is wrong: the message names the key or flag, the value and what is allowed.
    BadInput(String),
    /// The case file is wrong: every problem found, each with its key, value and what is allowed.
    Case(crate::case::CaseError),
    /// A gear or gear pair cannot be made from the parameters; `context` names the case key or flag.
    Gear {
        /// The case key or flag of the gear (empty: none to name).
        context: String,
        /// What the geometry refused.
        source: gear::GearError,
    },
    /// The solver refused the model it was given (settings or bodies it cannot run).
    Setup(sph::SphError),
    /// The simulation failed while running; the message says what, where and when.
    SimulationFailed(String),
    /// Reading or writing a file failed.
    Io {
        /// The file or directory.
        path: std::path::PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The user interrupted the run.
    Interrupted,
}

impl AppError {
    /// Shorthand for [`AppError::BadInput`].
    pub fn bad_input(msg: impl Into<String>) -> Self {
        AppError::BadInput(msg.into())
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<std::path::PathBuf>, source: std::io::Error) -> Self {
        AppError::Io {
            path: path.into(),
            source,
        }
    }

    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            AppError::BadInput(_)
            | AppError::Case(_)
            | AppError::Gear { .. }
            | AppError::Setup(_) => EXIT_BAD_INPUT,
            // A file that cannot be read or written is the user's input or environment.
            AppError::Io { .. } => EXIT_BAD_INPUT,
            AppError::SimulationFailed(_) => EXIT_SIMULATION_FAILED,
            AppError::Interrupted => EXIT_INTERRUPTED,
        }
    }
}

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AppError::BadInput(m) => write!(f, "{m}"),
            AppError::Case(e) => write!(f, "{e}"),
            AppError::Gear { context, source } if context.is_empty() => write!(f, "{source}"),
            AppError::Gear { context, source } => write!(f, "{context}: {source}"),
            AppError::Setup(e) => write!(f, "{e}"),
            AppError::SimulationFailed(m) => write!(f, "simulation failed: {m}"),
            AppError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            AppError::Interrupted => write!(f, "interrupted by the user"),
        }
    }
}

impl std::error::Error for AppError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            AppError::Io { source, .. } => Some(source),
            AppError::Case(e) => Some(e),
            AppError::Gear { source, .. } => Some(source),
            AppError::Setup(e) => Some(e),
            _ => None,
        }
    }
}

impl From<gear::GearError> for AppError {
    fn from(e: gear::GearError) -> Self {
        AppError::gear("", e)
    }
}

impl AppError {
    /// A gear the parameters of `context` (a case key or flag) cannot make.
    pub fn gear(context: impl Into<String>, source: gear::GearError) -> Self {
        AppError::Gear {
            context: context.into(),
            source,
        }
    }
}

/// Result type of the application.
pub type AppResult<T> = Result<T, AppError>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    /// The causes stay typed down to the message: a refused gear keeps its `GearError` (with the parameter it
    /// names) behind the key, and a solver's refusal its `SphError`; both exit with 2.
    #[test]
    fn causes_are_kept_as_types() {
        let refused = gear::Gear::new(gear::GearSpec::new(4e-3, 3)).unwrap_err();
        let e = AppError::gear("gear_pair.driver", refused);
        assert_eq!(e.exit_code(), EXIT_BAD_INPUT);
        assert!(e.to_string().starts_with("gear_pair.driver: "), "{e}");
        let source = e.source().expect("a source");
        assert!(source.downcast_ref::<gear::GearError>().is_some());
        let setup = AppError::Setup(sph::SphError::InvalidSetup("no bodies".into()));
        assert_eq!(setup.exit_code(), EXIT_BAD_INPUT);
        assert!(setup
            .source()
            .and_then(|s| s.downcast_ref::<sph::SphError>())
            .is_some());
    }
}
