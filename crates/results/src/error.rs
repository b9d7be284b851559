//! Why a problem could not be built or run.

use shapeplan_collocation::CollocationError;
use shapeplan_core::ModelError;
use shapeplan_planner::PlanError;
use shapeplan_sim::SimError;
use thiserror::Error;

/// A field of a problem's description that is wrong, and why: `trajectory.to`,
/// `constrain[0].shape`, `duration`, …
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct SpecError {
    /// The field (dotted path where it is nested).
    pub field: String,
    /// What is wrong and what is allowed.
    pub reason: String,
}

impl SpecError {
    /// An error about `field`.
    pub fn new(field: impl Into<String>, reason: impl ToString) -> Self {
        Self {
            field: field.into(),
            reason: reason.to_string(),
        }
    }
}

/// Why a problem could not be built or run. Each variant keeps the library's own typed error.
#[derive(Debug, Error)]
pub enum ProblemError {
    /// A field of the description is invalid.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The system could not be built or refused an input.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The planner refused the problem.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The collocation baseline refused the problem.
    #[error(transparent)]
    Collocation(#[from] CollocationError),
    /// The simulator refused the problem (settings, controller design).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A requested size is beyond its cap ([`crate::limits`]).
    #[error(transparent)]
    Limit(#[from] crate::limits::LimitError),
    /// The plan cannot be executed (simulation needs a feasible plan).
    #[error("the plan is infeasible: {warnings}")]
    Infeasible {
        /// The planner's warnings, joined.
        warnings: String,
    },
}
