//! Why a sweep cannot be made: each error names the varied setting it is about.

use thiserror::Error;

/// Why a sweep's spec is refused (before anything is planned).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SweepError {
    /// The `index`-th varied setting (`SETTING=GRID`) is wrong.
    #[error("vary[{index}] `{text}`: {reason}")]
    Axis {
        /// Its position among the varied settings.
        index: usize,
        /// As given.
        text: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// The varied settings together are wrong (how many, the grid's size).
    #[error("vary: {reason}")]
    Spec {
        /// What is wrong.
        reason: String,
    },
}
