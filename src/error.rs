//! The one error type of the crate.
//!
//! Every message names the offending field of the problem format (dotted path,
//! e.g. `end.rotation`) and says what is wrong, so that the CLI can print it as
//! one line and the JS bindings can throw it as an `Error` unchanged.

/// Everything that can go wrong, from parsing a problem to solving it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A field is missing, malformed, out of range or not physical.
    #[error("{field}: {reason}")]
    InvalidInput {
        /// Dotted path of the field in the problem format, e.g. `start.quaternion`.
        field: String,
        /// What is wrong, e.g. `expected 3 finite numbers, got an array of 2`.
        reason: String,
    },
    /// The requested method does not apply to this problem.
    #[error("{field}: {reason}")]
    Unsupported {
        /// Usually `method`.
        field: String,
        /// Why, and what to use instead.
        reason: String,
    },
    /// Newton iteration of the relaxation did not reach the tolerance.
    #[error(
        "{field}: relaxation did not converge ({iterations} Newton iteration{} \
         in all its solves, residual {}); {hint}",
        if *.iterations == 1 { "" } else { "s" },
        crate::value::format_significant(*.residual, 3)
    )]
    NotConverged {
        /// The field to change, usually `maxIterations` or the boundary velocities.
        field: String,
        /// Newton iterations performed, over every Newton solve (meshes,
        /// branches, continuation steps); `maxIterations` bounds each solve.
        iterations: usize,
        /// Final max-norm of the collocation residual.
        residual: f64,
        /// What the user can try.
        hint: String,
    },
}

impl Error {
    /// Builds [`Error::InvalidInput`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidInput {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// Builds [`Error::Unsupported`].
    pub fn unsupported(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Unsupported {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The dotted path of the field the error is about.
    pub fn field(&self) -> &str {
        match self {
            Error::InvalidInput { field, .. }
            | Error::Unsupported { field, .. }
            | Error::NotConverged { field, .. } => field,
        }
    }

    /// A stable machine-readable code: `invalid-input`, `unsupported` or `not-converged`.
    pub fn code(&self) -> &'static str {
        match self {
            Error::InvalidInput { .. } => "invalid-input",
            Error::Unsupported { .. } => "unsupported",
            Error::NotConverged { .. } => "not-converged",
        }
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = core::result::Result<T, E>;
