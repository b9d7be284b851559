//! # shapeplan-paper
//!
//! The paper's own material, reproduced: Table II ([`table2`]: the shape planner against the
//! direct-collocation baseline on the four systems) and the Section V experiments
//! ([`experiments`]: the ballbot and the ballbot with arms, planned and simulated closed loop),
//! with the values the paper reports and the writers of `docs/results/` ([`report`]).
//!
//! ```
//! use shapeplan_paper::experiments::Experiment;
//! use shapeplan_sim::Setup;
//!
//! // Sec. V-A, Fig. 6: the ballbot's 1.414 m diagonal, on the ideal plant.
//! let e = Experiment::parse("body-line").unwrap();
//! let run = e.run(&Setup::default(), &shapeplan_problem::Limits::default()).unwrap();
//! assert_eq!(run.status.as_str(), "completed");
//! assert!(run.metrics.rmse_world < 1e-3);            // the paper: 0.018 m on hardware
//! assert_eq!(e.paper().rmse_m, Some(0.018));
//! ```

#![warn(missing_docs)]

pub mod experiments;
pub mod provenance;
pub mod report;
pub mod table2;

use thiserror::Error;

/// Why the paper's material could not be run.
#[derive(Debug, Error)]
pub enum PaperError {
    /// Running a problem failed.
    #[error(transparent)]
    Problem(#[from] shapeplan_problem::ProblemError),
    /// A report could not be made.
    #[error(transparent)]
    Report(#[from] shapeplan_report::ReportError),
    /// An animation could not be made.
    #[error(transparent)]
    View(#[from] shapeplan_view::ViewError),
    /// An experiment's trajectory is invalid.
    #[error("trajectory: {0}")]
    Trajectory(#[from] shapeplan_trajectory::TrajectoryError),
    /// No experiment by that name.
    #[error("unknown scenario `{name}`; allowed: {allowed}")]
    UnknownExperiment {
        /// Name given.
        name: String,
        /// The known names.
        allowed: String,
    },
    /// A setting is out of range.
    #[error("--{field}: {reason}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// An error with what was being done.
    #[error("{0}")]
    Context(String),
}

// The libraries' errors reach the paper's code through the problem's error, which keeps them
// typed.
macro_rules! via_problem {
    ($($t:ty),*) => {$(
        impl From<$t> for PaperError {
            fn from(e: $t) -> Self {
                PaperError::Problem(e.into())
            }
        }
    )*};
}
via_problem!(
    shapeplan_core::ModelError,
    shapeplan_planner::PlanError,
    shapeplan_sim::SimError
);
