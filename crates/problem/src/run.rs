//! Running a problem: plan, collocate, simulate. Each is a [`SystemVisitor`], so it is written
//! once, generic over the system, and works on every registered system.

use crate::choice::{SystemChoice, SystemInfo, info_of};
use crate::error::ProblemError;
use crate::limits::Limits;
use crate::problem::{Init, Problem};
use crate::simulation::{PlanSummary, Simulated};
use crate::visitor::SystemVisitor;
use crate::warm_start;
use shapeplan_collocation::{InitialGuess, Observer, Solution};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{Plan, Request};
use shapeplan_sim::PlanReference;
use shapeplan_trajectory::{Segment, Trajectory};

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

impl Problem {
    /// Plans the problem (Algorithm 1) on its system.
    pub fn plan(&self) -> Result<Planned, ProblemError> {
        let desired = self.desired()?;
        self.system.visit(PlanOn {
            problem: self,
            desired,
        })?
    }

    /// Solves the problem with the direct-collocation baseline, from zeros or from the plan
    /// ([`Problem::init`]).
    pub fn collocate(&self) -> Result<Collocated, ProblemError> {
        self.collocate_observed(&mut ())
    }

    /// [`Problem::collocate`], telling `observer` of each accepted SQP step (the CLI prints
    /// them on a terminal; the library writes nothing).
    pub fn collocate_observed(
        &self,
        observer: &mut dyn Observer,
    ) -> Result<Collocated, ProblemError> {
        let desired = self.desired()?;
        self.system.visit(CollocateOn {
            problem: self,
            desired,
            observer,
        })?
    }

    /// Plans the problem on the nominal model and simulates the closed loop (Fig. 4) on a
    /// plant with [`Problem::simulation`]'s mismatch, disturbances and settings.
    pub fn simulate(&self) -> Result<Simulated, ProblemError> {
        let desired = self.desired()?;
        self.system.visit(SimulateOn {
            problem: self,
            desired,
        })?
    }
}

/// The system's info and the problem's request for it.
fn prepare<S, const NX: usize, const NS: usize, const N: usize>(
    problem: &Problem,
    sys: &S,
    desired: &Trajectory,
) -> Result<(SystemInfo, Request), ProblemError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    let info = info_of(sys, problem.system.preset_name().to_string());
    let request = problem.request_for(&info.shapes(), desired.duration())?;
    Ok((info, request))
}

/// [`shapeplan_planner::plan`] after the sample cap and memory estimate ([`limits`]): every
/// plan a problem makes goes through here, so no request allocates beyond the caps.
fn plan_checked<S, const NX: usize, const NS: usize, const N: usize>(
    sys: &S,
    desired: &Trajectory,
    request: &Request,
    limits: &Limits,
) -> Result<Plan, ProblemError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    limits.check_samples(desired.duration(), request.dt())?;
    Ok(shapeplan_planner::plan(sys, desired, request)?)
}

struct PlanOn<'a> {
    problem: &'a Problem,
    desired: Trajectory,
}

impl SystemVisitor for PlanOn<'_> {
    type Output = Result<Planned, ProblemError>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (system, request) = prepare(self.problem, sys, &self.desired)?;
        let plan = plan_checked(sys, &self.desired, &request, &self.problem.limits)?;
        Ok(Planned {
            system,
            request,
            desired: self.desired,
            plan,
        })
    }
}

struct CollocateOn<'a> {
    problem: &'a Problem,
    desired: Trajectory,
    observer: &'a mut dyn Observer,
}

impl SystemVisitor for CollocateOn<'_> {
    type Output = Result<Collocated, ProblemError>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (system, request) = prepare(self.problem, sys, &self.desired)?;
        self.problem
            .limits
            .check_collocation_points(self.problem.collocation.points())?;
        let init = self.problem.init;
        let guess = match init {
            Init::Zeros => InitialGuess::Zero,
            Init::Plan => warm_start::from_plan(&plan_checked(
                sys,
                &self.desired,
                &request,
                &self.problem.limits,
            )?),
        };
        // The actuated shapes are bounded by the linear region the planner checks them
        // against (the request's limits), so a collocation cannot swing an arm or a torso
        // where the plan may not (issue 23, item 3).
        let settings = self
            .problem
            .collocation
            .clone()
            .with_arm_limit_deg(request.limits().arm_deg)?;
        let solution = shapeplan_collocation::collocate_observed(
            sys,
            &self.desired,
            &guess,
            &settings,
            self.observer,
        )?;
        Ok(Collocated {
            system,
            init,
            settings,
            desired: self.desired,
            solution,
        })
    }
}

struct SimulateOn<'a> {
    problem: &'a Problem,
    desired: Trajectory,
}

impl SystemVisitor for SimulateOn<'_> {
    type Output = Result<Simulated, ProblemError>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (system, request) = prepare(self.problem, sys, &self.desired)?;
        plan_and_simulate(
            system,
            sys,
            &self.desired,
            &request,
            &self.problem.simulation,
            &self.problem.limits,
        )
    }
}

/// Plans `desired` with `request` on `model`, checks the plan is executable and simulates it
/// ([`simulate_reference`]).
pub fn plan_and_simulate<S, const NX: usize, const NS: usize, const N: usize>(
    system: SystemInfo,
    model: &S,
    desired: &Trajectory,
    request: &Request,
    setup: &shapeplan_sim::Setup,
    limits: &Limits,
) -> Result<Simulated, ProblemError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    setup.mismatch.validate()?;
    let plan = feasible(plan_checked(model, desired, request, limits)?)?;
    let reference = PlanReference::<NX, NS, N>::from_plan(&plan)?;
    let summary = PlanSummary::of(&plan, desired.duration());
    simulate_reference(
        system, model, desired, &reference, summary, request, setup, limits,
    )
}

/// [`plan_and_simulate`] on the system of `choice`, for callers that build the desired
/// trajectory and the request themselves (the Section V experiments).
pub fn simulate_plan(
    choice: &SystemChoice,
    desired: &Trajectory,
    request: &Request,
    setup: &shapeplan_sim::Setup,
    limits: &Limits,
) -> Result<Simulated, ProblemError> {
    struct On<'a> {
        preset: String,
        desired: &'a Trajectory,
        request: &'a Request,
        setup: &'a shapeplan_sim::Setup,
        limits: &'a Limits,
    }
    impl SystemVisitor for On<'_> {
        type Output = Result<Simulated, ProblemError>;
        fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
        where
            S: ShapeAcceleratedSystem<NX, NS, N>,
        {
            let info = info_of(sys, self.preset);
            plan_and_simulate(
                info,
                sys,
                self.desired,
                self.request,
                self.setup,
                self.limits,
            )
        }
    }
    choice.visit(On {
        preset: choice.preset_name().to_string(),
        desired,
        request,
        setup,
        limits,
    })?
}

/// `plan` if it is executable, else why not.
pub fn feasible(plan: Plan) -> Result<Plan, ProblemError> {
    if plan.feasible {
        Ok(plan)
    } else {
        Err(ProblemError::Infeasible {
            warnings: plan.warnings.join("; "),
        })
    }
}

/// Simulates `reference` (planned on `model` with `request`) closed loop on the plant that
/// `setup`'s mismatch makes of `model`, and logs it for front ends. The controllers share the
/// compensation by the request's contribution ratios.
// The run's parts as the callers hold them (the phased run builds its reference and summary
// itself); a struct of them would be built once at each of three call sites and read here.
#[allow(clippy::too_many_arguments)]
pub fn simulate_reference<S, const NX: usize, const NS: usize, const N: usize>(
    system: SystemInfo,
    model: &S,
    desired: &Trajectory,
    reference: &PlanReference<NX, NS, N>,
    plan: PlanSummary,
    request: &Request,
    setup: &shapeplan_sim::Setup,
    limits: &Limits,
) -> Result<Simulated, ProblemError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    let plant = setup.mismatch.plant(model)?;
    let mut settings = setup.settings.clone();
    settings.control.contributions = request.contributions().clone();
    // The settings' own errors first (a negative rate is that, not a cap), then the cap on
    // integration steps, before the simulator allocates its log.
    settings.validate()?;
    limits.check_simulation(&settings, reference.duration(), request.dt())?;
    // The designed loops checked at the rate (the default one replaced by a stable rate the
    // model needs; docs/simulation.md, "Checked before they run").
    let resolved = shapeplan_sim::stability::resolve_rate(model, &settings);
    let (settings, rate) = match resolved {
        Ok(r) => r,
        Err(e) => return Err(control_rate_error(e, &settings)),
    };
    limits.check_simulation(&settings, reference.duration(), request.dt())?;
    // With replanning, the planner runs in the loop on `model` from the measured state.
    let run = shapeplan_sim::simulate_replanning(
        &plant,
        model,
        reference,
        desired,
        request,
        &setup.plant,
        &settings,
    )
    .map_err(|e| control_rate_error(e, &settings))?;
    // Under replanning the first plan (made from rest before the run) is the reference the
    // run is also reported against: the newest plan follows the run wherever it goes.
    let first = |t: f64| {
        let q = reference.at(t).q;
        let (px, ps) = (
            nalgebra::SVector::<f64, NX>::from_fn(|i, _| q[i]),
            nalgebra::SVector::<f64, NS>::from_fn(|i, _| q[NX + i]),
        );
        model.world_position(&px, &ps)
    };
    let first: Option<&dyn Fn(f64) -> nalgebra::SVector<f64, NX>> =
        run.metrics.replan.as_ref().map(|_| &first as _);
    let mut out = Simulated::from_run(system, desired, plan, &run, first);
    out.rate = rate;
    Ok(out)
}

/// A simulator error as the problem's: the design and the stability check are functions of
/// the model and the control rate, and the rate is the setting a user changes
/// (`simulation.control_hz`).
pub fn control_rate_error(
    e: shapeplan_sim::SimError,
    settings: &shapeplan_sim::LoopSettings,
) -> ProblemError {
    match e {
        // The design is a function of the model and the control rate; the rate is the
        // setting a user changes (a 0.001 Hz loop cannot be designed).
        shapeplan_sim::SimError::Design { reason } => ProblemError::Spec(crate::SpecError::new(
            "simulation.control_hz",
            format!(
                "the balancing controller cannot be designed at {} Hz ({reason}); the default is 500 Hz",
                crate::fmt::number(settings.control.control_hz)
            ),
        )),
        e @ shapeplan_sim::SimError::Unstable { .. } => ProblemError::Spec(crate::SpecError::new(
            "simulation.control_hz",
            e.to_string().replacen("setting `control_hz`: ", "", 1),
        )),
        e => e.into(),
    }
}

/// A motion planned in phases, each segment with its own request (e.g. one arm per phase,
/// Sec. V-B), simulated as one reference: each phase's plan starts where the previous ended,
/// moving (`q̇_x` from the segment's start velocity). `desired` is the whole motion (for the
/// log); the controllers share the compensation by `request`'s contribution ratios. The
/// summary's RMSE weighs each phase by its samples; its status joins the phases' with ` + `.
pub fn simulate_phases(
    choice: &SystemChoice,
    desired: &Trajectory,
    phases: &[(Segment, Request)],
    request: &Request,
    setup: &shapeplan_sim::Setup,
    limits: &Limits,
) -> Result<Simulated, ProblemError> {
    struct On<'a> {
        preset: String,
        desired: &'a Trajectory,
        phases: &'a [(Segment, Request)],
        request: &'a Request,
        setup: &'a shapeplan_sim::Setup,
        limits: &'a Limits,
    }
    impl SystemVisitor for On<'_> {
        type Output = Result<Simulated, ProblemError>;
        fn visit<S, const NX: usize, const NS: usize, const N: usize>(
            self,
            model: &S,
        ) -> Self::Output
        where
            S: ShapeAcceleratedSystem<NX, NS, N>,
        {
            self.setup.mismatch.validate()?;
            let mut reference: Option<PlanReference<NX, NS, N>> = None;
            let mut plans = Vec::with_capacity(self.phases.len());
            for (seg, r) in self.phases {
                let v = seg.eval(0.0).d[1];
                let plan = feasible(plan_checked(
                    model,
                    &Trajectory::sequence(vec![seg.clone()])
                        .map_err(|e| crate::SpecError::new("phases", e))?,
                    r,
                    self.limits,
                )?)?;
                reference = Some(match reference {
                    None => PlanReference::from_plan(&plan)?,
                    Some(prev) => {
                        let v0 = model.position_at_rest(&nalgebra::SVector::from_fn(|i, _| v[i]));
                        prev.then(PlanReference::from_plan_moving(&plan, &v0)?)?
                    }
                });
                plans.push(plan);
            }
            let Some(reference) = reference else {
                return Err(crate::SpecError::new("phases", "give at least one phase").into());
            };
            let samples = plans.iter().map(|p| p.t.len() as f64);
            let total: f64 = samples.clone().sum();
            let square: f64 = plans
                .iter()
                .zip(samples)
                .map(|(p, n)| p.rmse_world.powi(2) * n)
                .sum();
            let mut peak = plans[0].peak_shape.clone();
            for p in &plans[1..] {
                for (a, b) in peak.iter_mut().zip(&p.peak_shape) {
                    *a = a.max(*b);
                }
            }
            let summary = PlanSummary {
                duration: self.desired.duration(),
                rmse: (square / total).sqrt(),
                status: plans
                    .iter()
                    .map(|p| p.status.as_str())
                    .collect::<Vec<_>>()
                    .join(" + "),
                peak_deg: peak.iter().map(|x| x.to_degrees()).collect(),
                bound_deg: plans[0].shape_bound_deg.clone(),
            };
            let info = info_of(model, self.preset);
            simulate_reference(
                info,
                model,
                self.desired,
                &reference,
                summary,
                self.request,
                self.setup,
                self.limits,
            )
        }
    }
    choice.visit(On {
        preset: choice.preset_name().to_string(),
        desired,
        phases,
        request,
        setup,
        limits,
    })?
}
