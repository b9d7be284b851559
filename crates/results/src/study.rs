//! What a Monte Carlo study needs of its problem, below the systems: the study
//! (`shapeplan-montecarlo`) holds any [`StudyProblem`] and runs its trials through a
//! [`PlannedStudy`], so it depends on this crate and on no system, and editing a system does
//! not rebuild it.
//!
//! The registry's crate implements both for its typed problem (`shapeplan_problem::Problem`,
//! planned once into `shapeplan_problem::PlannedOnce`), where the planner and the simulator are
//! already compiled for every system; a study's trials run that code and instantiate none of
//! their own.

use crate::choice::{SystemChoice, SystemInfo};
use crate::error::ProblemError;
use crate::limits::Limits;
use crate::simulation::Simulated;
use shapeplan_planner::Request;
use shapeplan_sim::{LoopSettings, Setup};
use shapeplan_trajectory::Trajectory;

/// A problem a study runs: its system, its caps and simulation settings, and how it is
/// planned once on the nominal model. `Debug` is part of the contract: a study's description
/// (its manifest's `settings`, which decides whether folders are shards of one study) holds the
/// problem's `Debug` text, so it must be complete and stable within a version.
pub trait StudyProblem: Clone + std::fmt::Debug + Send + Sync {
    /// The problem planned once, simulated on each trial's plant.
    type Planned: PlannedStudy;

    /// The system chosen (what the study's default ranges scale with, and the manifest names).
    fn system(&self) -> &SystemChoice;

    /// The caps the study is checked against (the trial count among them).
    fn limits(&self) -> &Limits;

    /// The closed-loop settings each architecture starts from (the outer loop and replanning
    /// are then set per architecture).
    fn loop_settings(&self) -> &LoopSettings;

    /// Plans the problem once on its nominal model; a plan that is not executable is an error.
    fn plan_once(&self) -> Result<Self::Planned, ProblemError>;
}

/// A problem planned once, simulated on many plants (a study's trials), from any thread.
pub trait PlannedStudy: Send + Sync {
    /// The system planned on.
    fn system(&self) -> &SystemInfo;

    /// The desired trajectory.
    fn desired(&self) -> &Trajectory;

    /// The request planned with (constraints resolved).
    fn request(&self) -> &Request;

    /// The caps its simulations are checked against.
    fn limits(&self) -> &Limits;

    /// Simulates the plan closed loop on the plant `setup`'s mismatch makes of the nominal
    /// model, with `setup`'s plant options and settings.
    fn simulate(&self, setup: &Setup) -> Result<Simulated, ProblemError>;
}
