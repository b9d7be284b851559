//! The driver of Algorithm 1: prepare, optimise the free entries of `K` from `K⁰_qx` under
//! argmin's executor (LM, Nelder–Mead, or none), then build the [`Plan`].

use crate::problem::{Best, Tracked};
use crate::result::{Evaluations, Outcome};
use crate::{
    ArgminProblem, LevenbergMarquardt, Method, Plan, PlanError, PlanResiduals, Request, Status,
    prepare,
};
use argmin::core::{Executor, State, TerminationReason};
use argmin::solver::neldermead::NelderMead;
use nalgebra::{DMatrix, DVector, SMatrix};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_trajectory::Trajectory;
use std::cell::RefCell;
use std::time::Instant;

/// Plans shape trajectories for `desired` (Algorithm 1).
pub fn plan<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    desired: &Trajectory,
    req: &Request,
) -> Result<Plan, PlanError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let start = Instant::now();
    let (prep, k0) = prepare::<Sys, NX, NS, N>(sys, desired, req)?;
    // Every residual pass offers its accelerations to `best`: the final plan is built from
    // those at the best point rather than from one more pass over the samples.
    let best = RefCell::new(None);
    let problem = Tracked {
        bound: ArgminProblem::<Sys, NX, NS, N>(PlanResiduals { sys, prep: &prep }),
        best: &best,
    };
    let p0 = prep.params_from(&k0);
    let r0 = problem.residuals(&p0);
    let j0 = r0.norm_squared();
    if !j0.is_finite() {
        return Err(PlanError::Singular);
    }
    // Where the optimisation starts: K⁰, or the warm start when its J is lower (one more pass
    // over the samples; a warm start that is worse, or undefined, costs only that pass).
    // Without optimisation (`Method::K0Only`) the plan is K⁰'s, whatever the request.
    let (p0, r0, j0, tried) = match req.warm_start() {
        Some(_) if req.method() == Method::K0Only => (p0, r0, j0, 0),
        None => (p0, r0, j0, 0),
        Some(k) => {
            let pw = prep.params_from(&gain::<NS, NX>(k)?);
            let rw = problem.residuals(&pw);
            let jw = rw.norm_squared();
            if jw.is_finite() && jw < j0 {
                (pw, rw, jw, 1)
            } else {
                (p0, r0, j0, 1)
            }
        }
    };
    // The start's J: what no optimisation, or a failed one, reports.
    let at_start = |status: Status| {
        let outcome = Outcome {
            status,
            iterations: 0,
            j_history: vec![j0],
            j: j0,
            // r0, the residuals at the start (and at K⁰ when a warm start was tried).
            evaluations: Evaluations {
                residuals: 1 + tried,
                jacobians: 0,
            },
        };
        (p0.clone(), outcome)
    };
    let (p_best, mut outcome) = match req.method() {
        Method::K0Only => at_start(Status::Converged(
            "initial guess K0 (no optimisation)".into(),
        )),
        Method::LevenbergMarquardt => {
            let solver = LevenbergMarquardt::new()
                .with_tau(req.lm_damping())
                .and_then(|s| s.with_j_tolerance(req.j_tolerance()))
                .and_then(|s| s.with_step_tolerance(req.step_tolerance()))
                .map_err(|e| PlanError::setting("tolerance", e.to_string()))?;
            let res = Executor::new(problem, solver)
                .configure(|s| {
                    s.param(p0.clone())
                        .residuals(r0)
                        .max_iters(req.max_iters())
                        .target_cost(req.target_j())
                        // Evaluation counts for `Plan::evaluations` (a few map updates per
                        // iteration, nothing per sample).
                        .counting(true)
                })
                .run();
            match res {
                Ok(r) => finished(r.state(), &p0, j0, tried, |_| r.solver().history().to_vec()),
                Err(e) => at_start(Status::Failed(e.to_string())),
            }
        }
        Method::NelderMead => {
            let n = p0.len();
            let mut simplex = vec![p0.clone()];
            for i in 0..n {
                let mut v = p0.clone();
                v[i] *= 1.05;
                if v[i] == 0.0 {
                    v[i] = 1e-4;
                }
                simplex.push(v);
            }
            let solver = NelderMead::new(simplex)
                .with_sd_tolerance(1e-14)
                .map_err(|e| PlanError::setting("tolerance", e.to_string()))?;
            let res = Executor::new(problem, solver)
                .configure(|s| {
                    s.max_iters(req.max_iters().saturating_mul(20))
                        .target_cost(req.target_j())
                        .counting(true)
                })
                .run();
            match res {
                Ok(r) => finished(r.state(), &p0, j0, tried, |j| vec![j0, j]),
                Err(e) => at_start(Status::Failed(e.to_string())),
            }
        }
    };
    outcome.j_history.dedup();
    let k = prep.k_from(&p_best);
    let acc = Best::accelerations_at(&best, &p_best);
    Plan::assemble(sys, &prep, &k, &k0, req, outcome, acc, start)
}

/// The best parameters of a finished run and its [`Outcome`]; `history` makes J's history from
/// the best J. Without a best iterate the run reports `(p0, j0)`. The best cost is the
/// residuals' squared norm at the best parameters as the solver computed it: no need to
/// evaluate them again. `tried` counts the warm start's residual pass (0 or 1).
fn finished<S>(
    st: &S,
    p0: &DVector<f64>,
    j0: f64,
    tried: u64,
    history: impl FnOnce(f64) -> Vec<f64>,
) -> (DVector<f64>, Outcome)
where
    S: State<Param = DVector<f64>, Float = f64>,
{
    let (p, j) = match st.get_best_param() {
        Some(p) => (p.clone(), st.get_best_cost()),
        None => (p0.clone(), j0),
    };
    // argmin counts the calls its executor makes; r0 (the residuals at K⁰) is one more, and a
    // tried warm start's another.
    let count = |name: &str| st.get_func_counts().get(name).copied().unwrap_or(0);
    let outcome = Outcome {
        status: status_of(st.get_termination_reason()),
        iterations: st.get_iter(),
        j_history: history(j),
        j,
        evaluations: Evaluations {
            residuals: 1 + tried + count("operator_count") + count("cost_count"),
            jacobians: count("jacobian_count"),
        },
    };
    (p, outcome)
}

/// A warm-start gain as the system's `n_s × n_x` matrix, or a [`PlanError::Setting`] naming
/// `warm_start` when its size is not the system's.
fn gain<const NS: usize, const NX: usize>(
    k: &DMatrix<f64>,
) -> Result<SMatrix<f64, NS, NX>, PlanError> {
    if k.shape() != (NS, NX) {
        return Err(PlanError::setting(
            "warm_start",
            format!(
                "the gain is {}×{}, the system's is {NS}×{NX} (n_s × n_x)",
                k.nrows(),
                k.ncols()
            ),
        ));
    }
    Ok(SMatrix::from_fn(|r, c| k[(r, c)]))
}

/// argmin's termination reason as a [`Status`].
fn status_of(reason: Option<&TerminationReason>) -> Status {
    match reason {
        Some(TerminationReason::MaxItersReached) => Status::MaxIterations,
        Some(TerminationReason::SolverExit(why)) => Status::Converged(why.clone()),
        Some(TerminationReason::SolverConverged) => Status::Converged("converged".into()),
        Some(TerminationReason::TargetCostReached) => Status::Converged("target J reached".into()),
        Some(other) => Status::Failed(other.text().to_string()),
        None => Status::Failed("no termination reason".into()),
    }
}
