//! What a run of a problem returns: a plan ([`Planned`]) or a collocation solve
//! ([`Collocated`]) with what front ends print next to it. The runs themselves are the
//! problem's (`shapeplan_problem::Problem::plan`, `collocate`).

use crate::choice::SystemInfo;
use shapeplan_collocation::Solution;
use shapeplan_planner::{Plan, Request};
use shapeplan_trajectory::Trajectory;

/// The collocation baseline's initial guess.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Init {
    /// All states and inputs zero (as in the paper's Table II).
    #[default]
    Zeros,
    /// The shape planner's plan (its sampled states; the inputs by inverse dynamics).
    Plan,
}

impl Init {
    /// `zeros` or `plan`.
    pub fn as_str(self) -> &'static str {
        match self {
            Init::Zeros => "zeros",
            Init::Plan => "plan",
        }
    }
}

/// A plan of a problem, with what front ends print next to it.
#[derive(Clone, Debug)]
pub struct Planned {
    /// The system planned on.
    pub system: SystemInfo,
    /// The request as run (constraints resolved).
    pub request: Request,
    /// The desired trajectory.
    pub desired: Trajectory,
    /// The plan.
    pub plan: Plan,
}

/// A collocation solve of a problem.
#[derive(Clone, Debug)]
pub struct Collocated {
    /// The system solved on.
    pub system: SystemInfo,
    /// The initial guess used.
    pub init: Init,
    /// The settings solved with.
    pub settings: shapeplan_collocation::CollocationSettings,
    /// The desired trajectory.
    pub desired: Trajectory,
    /// The solution (its status says how the solve went).
    pub solution: Solution,
}
