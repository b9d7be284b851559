//! A problem planned once on its nominal model and then simulated on many plants (a Monte
//! Carlo study's trials), through a system-independent value.
//!
//! Why here and not in the caller: the simulator is generic over the system, and Rust compiles
//! a generic function once per crate that instantiates it. [`PlannedOnce::simulate`] runs the
//! simulation this crate already instantiates for `simulate` on every registered system, so a
//! caller of it (crates/montecarlo) compiles no simulator of its own.

use crate::choice::{SystemChoice, SystemInfo};
use crate::error::ProblemError;
use crate::limits::Limits;
use crate::problem::Problem;
use crate::run::{feasible, simulate_reference};
use crate::simulation::{PlanSummary, Simulated};
use crate::visitor::{SystemVisitor, Visit};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{Plan, Request};
use shapeplan_sim::{PlanReference, Setup};
use shapeplan_trajectory::Trajectory;

/// A problem's plan on its nominal model (checked executable), with what simulating it needs.
#[derive(Clone, Debug)]
pub struct PlannedOnce {
    choice: SystemChoice,
    system: SystemInfo,
    desired: Trajectory,
    request: Request,
    plan: Plan,
    limits: Limits,
}

impl Problem {
    /// Plans the problem once on its nominal model (the sample cap and memory estimate
    /// checked) for [`PlannedOnce::simulate`]; a plan that is not executable is an error, as for
    /// [`Problem::simulate`].
    pub fn plan_once(&self) -> Result<PlannedOnce, ProblemError> {
        let planned = self.plan()?;
        Ok(PlannedOnce {
            choice: self.system.clone(),
            system: planned.system,
            desired: planned.desired,
            request: planned.request,
            plan: feasible(planned.plan)?,
            limits: self.limits,
        })
    }
}

impl PlannedOnce {
    /// The system planned on.
    pub fn system(&self) -> &SystemInfo {
        &self.system
    }

    /// The desired trajectory.
    pub fn desired(&self) -> &Trajectory {
        &self.desired
    }

    /// The request planned with (constraints resolved).
    pub fn request(&self) -> &Request {
        &self.request
    }

    /// The plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The caps its simulations are checked against (the problem's).
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Simulates the plan closed loop on the plant `setup`'s mismatch makes of the nominal
    /// model, with `setup`'s plant options and settings (their contributions replaced by the
    /// request's, as for [`Problem::simulate`]); with replanning, the planner runs in the loop
    /// on the nominal model.
    pub fn simulate(&self, setup: &Setup) -> Result<Simulated, ProblemError> {
        self.choice.visit(SimulateOn {
            prepared: self,
            setup,
        })?
    }
}

struct SimulateOn<'a> {
    prepared: &'a PlannedOnce,
    setup: &'a Setup,
}

impl SystemVisitor for SimulateOn<'_> {
    type Output = Result<Simulated, ProblemError>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let p = self.prepared;
        let reference = PlanReference::<NX, NS, N>::from_plan(&p.plan)?;
        let summary = PlanSummary::of(&p.plan, p.desired.duration());
        simulate_reference(
            p.system.clone(),
            sys,
            &p.desired,
            &reference,
            summary,
            &p.request,
            self.setup,
            &p.limits,
        )
    }
}

/// The designed loops of `settings` checked on `choice`'s nominal model at its control rate
/// (`shapeplan_sim::stability::require_stable`, with the default contributions): what a front
/// end asks before any work when the user gave the rate, so the refusal names the setting as
/// the user wrote it. The run checks again with the plan's contributions. The closed loop's
/// spectral radius when stable (< 1).
pub fn check_control_rate(
    choice: &SystemChoice,
    settings: &shapeplan_sim::LoopSettings,
) -> Result<f64, ProblemError> {
    struct Check<'a>(&'a shapeplan_sim::LoopSettings);
    impl SystemVisitor for Check<'_> {
        type Output = Result<f64, shapeplan_sim::SimError>;
        fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
        where
            S: ShapeAcceleratedSystem<NX, NS, N>,
        {
            shapeplan_sim::stability::require_stable(sys, self.0)
        }
    }
    choice.visit(Check(settings))?.map_err(ProblemError::Sim)
}

/// The replan-start state estimate of `settings` (its `replan.estimate` time constant, where
/// it is positive) checked on `choice`'s nominal model at the rate the run will use
/// (`shapeplan_sim::stability::resolve_rate`), as [`check_control_rate`] checks the rate: what
/// a front end asks before any work, so that a time constant too slow for the plant is refused
/// naming the setting as the user wrote it. The estimate's error depends on the plant and the
/// control rate only, so the run, which checks again, refuses the same. Where the rate itself
/// cannot be resolved or the loop designed, `Ok`: the run reports that.
pub fn check_estimate(
    choice: &SystemChoice,
    settings: &shapeplan_sim::LoopSettings,
) -> Result<(), ProblemError> {
    struct Check<'a>(&'a shapeplan_sim::LoopSettings);
    impl SystemVisitor for Check<'_> {
        type Output = Result<(), shapeplan_sim::SimError>;
        fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
        where
            S: ShapeAcceleratedSystem<NX, NS, N>,
        {
            let tau = self.0.replan.as_ref().map_or(0.0, |r| r.estimate);
            if tau <= 0.0 {
                return Ok(());
            }
            let Ok((s, _)) = shapeplan_sim::stability::resolve_rate(sys, self.0) else {
                return Ok(());
            };
            let Ok(one) =
                shapeplan_sim::stability::closed_loop_transition::<S, NX, NS, N>(sys, &s.control)
            else {
                return Ok(());
            };
            shapeplan_sim::estimate::Estimate::<N, NS>::new(&one, &s.control, tau).map(|_| ())
        }
    }
    choice.visit(Check(settings))?.map_err(ProblemError::Sim)
}

/// The typed problem as a Monte Carlo study's (`shapeplan-montecarlo`, which depends on
/// `shapeplan-results` and not on this crate): planned once by [`Problem::plan_once`].
impl shapeplan_results::StudyProblem for Problem {
    type Planned = PlannedOnce;

    fn system(&self) -> &SystemChoice {
        &self.system
    }

    fn limits(&self) -> &Limits {
        &self.limits
    }

    fn loop_settings(&self) -> &shapeplan_sim::LoopSettings {
        &self.simulation.settings
    }

    fn plan_once(&self) -> Result<PlannedOnce, ProblemError> {
        Problem::plan_once(self)
    }
}

/// [`PlannedOnce`]'s methods, for a study's trials.
impl shapeplan_results::PlannedStudy for PlannedOnce {
    fn system(&self) -> &SystemInfo {
        PlannedOnce::system(self)
    }

    fn desired(&self) -> &Trajectory {
        PlannedOnce::desired(self)
    }

    fn request(&self) -> &Request {
        PlannedOnce::request(self)
    }

    fn limits(&self) -> &Limits {
        PlannedOnce::limits(self)
    }

    fn simulate(&self, setup: &Setup) -> Result<Simulated, ProblemError> {
        PlannedOnce::simulate(self, setup)
    }
}
