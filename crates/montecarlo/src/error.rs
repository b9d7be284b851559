//! Why a study could not be run, written or merged: each error names the field it is about.

use thiserror::Error;

/// Why a Monte Carlo study could not be run, written or merged.
#[derive(Debug, Error)]
pub enum StudyError {
    /// A setting of the study (or a shard folder's content) is invalid.
    #[error("{field}: {reason}")]
    Field {
        /// The field, e.g. `ranges.push_max`, `shard`, `manifest.seed`.
        field: String,
        /// Why.
        reason: String,
    },
    /// The scenario could not be planned or simulated.
    #[error(transparent)]
    Problem(#[from] shapeplan_results::ProblemError),
    /// A requested size is beyond its cap.
    #[error(transparent)]
    Limit(#[from] shapeplan_results::LimitError),
    /// An output could not be made or written.
    #[error(transparent)]
    Report(#[from] shapeplan_report::ReportError),
    /// The caller asked the run to stop ([`Study::run_until`](crate::Study::run_until)).
    #[error("the study was stopped before it finished")]
    Stopped,
}

impl StudyError {
    /// A field error.
    pub fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Field {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

impl From<shapeplan_sim::SimError> for StudyError {
    fn from(e: shapeplan_sim::SimError) -> Self {
        Self::Problem(e.into())
    }
}
