//! Why a view could not be made.

use thiserror::Error;

/// Why an animation could not be made: bad input, named by file and field, or a system that
/// could not be built.
#[derive(Debug, Error)]
pub enum ViewError {
    /// An input file is missing, truncated, non-finite or of another system.
    #[error("{file}: {field}: {reason}")]
    Input {
        /// The file (as given).
        file: String,
        /// The field, column or key.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The motion does not fit the system it names (lengths of `q`, positions).
    #[error("{field}: {reason}")]
    Motion {
        /// The field of the motion.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The system could not be built (unknown name, preset or parameter).
    #[error(transparent)]
    Model(#[from] shapeplan_core::ModelError),
}

impl ViewError {
    /// A bad input file.
    pub fn input(file: &str, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Input {
            file: file.to_string(),
            field: field.into(),
            reason: reason.into(),
        }
    }
}
