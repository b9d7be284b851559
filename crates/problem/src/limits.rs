//! The caps of every user-requestable size ([`Limits`], in `shapeplan-results`, re-exported at
//! its former path), and [`check_problem`], the caps of a whole problem for `validate`.

pub use shapeplan_results::limits::*;

/// Every cap a run of `problem` is checked against (its [`Problem::limits`](crate::Problem::limits)), without running it (`validate`): the
/// plan's samples, the collocation's points, the simulation's steps and replans
/// ([`Limits::check_simulation`]).
pub fn check_problem(problem: &crate::Problem) -> Result<(), crate::ProblemError> {
    let limits = &problem.limits;
    let duration = problem.desired()?.duration();
    let dt = problem.planner.dt();
    limits.check_samples(duration, dt)?;
    limits.check_collocation_points(problem.collocation.points())?;
    limits.check_simulation(&problem.simulation.settings, duration, dt)
}
