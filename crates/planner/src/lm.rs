//! Levenberg–Marquardt as an argmin [`Solver`]: the solver knows one iteration; argmin's
//! `Executor` owns the loop, the observers and the iteration limit.
//!
//! Why our own and not the `levenberg-marquardt` crate: argmin has no LM, and as an argmin
//! `Solver` ours shares argmin's executor, termination reasons and observers with the
//! Nelder–Mead alternative the paper names; the problem sizes are tiny (≤ 12 parameters), so the
//! normal equations with Cholesky are exact enough and cheap. The `levenberg-marquardt` crate
//! (a MINPACK port) is the independent implementation the tests cross-check against.
//!
//! Cost: `J = ‖r‖²` (Eq. 33's sum of squares). Step: `(JᵀJ + λ D) δ = −Jᵀ r` with
//! `D = diag(JᵀJ)` (Marquardt's scaling); λ updated by the gain ratio (Nielsen's rule). A
//! rejected step that is itself within the step tolerance, or whose predicted and actual
//! changes of J are within the J tolerance, ends the run (MINPACK's tests on every trial step):
//! at a converged point round-off can make J rise along the last step, and damping further
//! only shortens it.
//!
//! Residuals set on the initial state together with the parameters
//! (`state.param(p0).residuals(r0)`) must be those at `p0`; they are then not evaluated again.

use argmin::core::{
    Error, IterState, Jacobian, KV, Operator, Problem, Solver, State, TerminationReason,
    TerminationStatus,
};
use nalgebra::{DMatrix, DVector};

/// The argmin state LM runs on.
pub type LmState = IterState<DVector<f64>, (), DMatrix<f64>, (), DVector<f64>, f64>;

/// Levenberg–Marquardt settings and internal state.
#[derive(Clone, Debug)]
pub struct LevenbergMarquardt {
    /// Stop when the relative decrease of J in an accepted step falls below this. Default 1e-10.
    pub j_tolerance: f64,
    /// Stop when `‖δ‖ ≤ step_tolerance (‖p‖ + step_tolerance)`. Default 1e-10.
    pub step_tolerance: f64,
    /// Stop when `‖Jᵀ r‖∞ ≤ gradient_tolerance · max(J, 1)`. Default 1e-14.
    pub gradient_tolerance: f64,
    /// Initial damping relative to `max diag(JᵀJ)`. Default 1e-9: close to a Gauss–Newton first
    /// step, which on Table II reaches the same optimum in fewer iterations than larger values
    /// (figures: docs/planner.md, "Solver").
    pub tau: f64,
    lambda: Option<f64>,
    nu: f64,
    last_step: f64,
    last_decrease: f64,
    last_param_norm: f64,
    exit: Option<&'static str>,
    history: Vec<f64>,
}

impl Default for LevenbergMarquardt {
    fn default() -> Self {
        Self {
            j_tolerance: 1e-10,
            step_tolerance: 1e-10,
            gradient_tolerance: 1e-14,
            tau: 1e-9,
            lambda: None,
            nu: 2.0,
            last_step: f64::INFINITY,
            last_decrease: f64::INFINITY,
            last_param_norm: 0.0,
            exit: None,
            history: Vec::new(),
        }
    }
}

impl LevenbergMarquardt {
    /// Default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// J at the start and after every accepted step.
    pub fn history(&self) -> &[f64] {
        &self.history
    }

    /// Sets the initial damping τ (must be finite and > 0).
    pub fn with_tau(mut self, tau: f64) -> Result<Self, Error> {
        if !tau.is_finite() || tau <= 0.0 {
            return Err(argmin::core::ArgminError::InvalidParameter {
                text: format!("Levenberg-Marquardt: tau must be finite and > 0, got {tau}"),
            }
            .into());
        }
        self.tau = tau;
        Ok(self)
    }

    /// Sets the J tolerance (must be ≥ 0 and finite).
    pub fn with_j_tolerance(mut self, tol: f64) -> Result<Self, Error> {
        check_tol("j_tolerance", tol)?;
        self.j_tolerance = tol;
        Ok(self)
    }

    /// Sets the step tolerance (must be ≥ 0 and finite).
    pub fn with_step_tolerance(mut self, tol: f64) -> Result<Self, Error> {
        check_tol("step_tolerance", tol)?;
        self.step_tolerance = tol;
        Ok(self)
    }

    /// Sets the gradient tolerance (must be ≥ 0 and finite).
    pub fn with_gradient_tolerance(mut self, tol: f64) -> Result<Self, Error> {
        check_tol("gradient_tolerance", tol)?;
        self.gradient_tolerance = tol;
        Ok(self)
    }
}

impl LevenbergMarquardt {
    /// Why a rejected trial step `delta` from `p` ends the run, if it does (MINPACK's `lmder`
    /// makes the same two tests on every trial step): the step is below the step tolerance, or
    /// both the predicted and the actual change of J are below the J tolerance relative to J.
    fn converged_on_rejection(
        &self,
        delta: &DVector<f64>,
        p: &DVector<f64>,
        predicted: f64,
        cost: f64,
        cost_new: f64,
    ) -> Option<&'static str> {
        let scale = cost.max(f64::MIN_POSITIVE);
        let short = delta.norm() <= self.step_tolerance * (p.norm() + self.step_tolerance);
        let flat = predicted.abs() <= self.j_tolerance * scale
            && (cost_new - cost).abs() <= self.j_tolerance * scale;
        if short {
            Some("step tolerance")
        } else if flat {
            Some("J tolerance")
        } else {
            None
        }
    }
}

fn check_tol(name: &str, tol: f64) -> Result<(), Error> {
    if !tol.is_finite() || tol < 0.0 {
        return Err(argmin::core::ArgminError::InvalidParameter {
            text: format!("Levenberg-Marquardt: {name} must be finite and >= 0, got {tol}"),
        }
        .into());
    }
    Ok(())
}

impl<O> Solver<O, LmState> for LevenbergMarquardt
where
    O: Operator<Param = DVector<f64>, Output = DVector<f64>>
        + Jacobian<Param = DVector<f64>, Jacobian = DMatrix<f64>>,
{
    fn name(&self) -> &str {
        "Levenberg-Marquardt"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LmState,
    ) -> Result<(LmState, Option<KV>), Error> {
        let p = state
            .take_param()
            .ok_or_else(|| argmin::core::ArgminError::NotInitialized {
                text: "Levenberg-Marquardt needs an initial parameter vector".into(),
            })?;
        // Residuals handed in with the initial parameters (the caller often has them already)
        // are used as they are rather than evaluated again.
        let r = match state.take_residuals() {
            Some(r) if !r.is_empty() => r,
            _ => problem.apply(&p)?,
        };
        let cost = r.norm_squared();
        self.history = vec![cost];
        Ok((state.param(p).residuals(r).cost(cost), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: LmState,
    ) -> Result<(LmState, Option<KV>), Error> {
        let p = state.get_param().cloned().expect("set in init");
        let r = state.get_residuals().cloned().expect("set in init");
        let cost = state.get_cost();
        let jac = problem.jacobian(&p)?;
        let a = jac.tr_mul(&jac);
        let g = jac.tr_mul(&r);
        if g.amax() <= self.gradient_tolerance * cost.max(1.0) {
            self.exit = Some("gradient tolerance");
            return Ok((state.jacobian(jac), None));
        }
        let dmax = a.diagonal().max().max(f64::MIN_POSITIVE);
        let mut lambda = *self.lambda.get_or_insert(self.tau * dmax);
        for _ in 0..40 {
            let mut damped = a.clone();
            for i in 0..damped.nrows() {
                damped[(i, i)] += lambda * a[(i, i)].max(1e-12 * dmax);
            }
            let Some(chol) = damped.cholesky() else {
                lambda *= self.nu;
                self.nu *= 2.0;
                continue;
            };
            let delta = chol.solve(&(-&g));
            let trial = &p + &delta;
            let r_new = problem.apply(&trial)?;
            let cost_new = r_new.norm_squared();
            let predicted = -(2.0 * g.dot(&delta) + delta.dot(&(&a * &delta)));
            let rho = (cost - cost_new) / predicted;
            if cost_new.is_finite() && predicted > 0.0 && rho > 0.0 {
                lambda *= f64::max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0).powi(3));
                self.nu = 2.0;
                self.lambda = Some(lambda);
                self.last_step = delta.norm();
                self.last_param_norm = trial.norm();
                self.last_decrease = (cost - cost_new) / cost.max(f64::MIN_POSITIVE);
                self.history.push(cost_new);
                let kv = argmin::kv!("lambda" => lambda; "step" => self.last_step;);
                return Ok((
                    state
                        .param(trial)
                        .residuals(r_new)
                        .cost(cost_new)
                        .jacobian(jac),
                    Some(kv),
                ));
            }
            // Rejected. Where even this step is within the tolerances, the point is converged
            // to them: more damping only shortens the step and lowers the predicted decrease,
            // so a later step, if accepted, would end the run at once on the same tolerance,
            // a step-tolerance length away. Without this test a converged point whose last
            // step round-off makes J rise tries all 40 ever more damped steps, each a pass
            // over the samples (docs/benchmarks.md, "Rejected steps").
            if let Some(why) = self.converged_on_rejection(&delta, &p, predicted, cost, cost_new) {
                self.lambda = Some(lambda);
                self.exit = Some(why);
                return Ok((state.jacobian(jac), None));
            }
            lambda *= self.nu;
            self.nu *= 2.0;
        }
        self.lambda = Some(lambda);
        self.exit = Some("no decrease along any damped step");
        Ok((state.jacobian(jac), None))
    }

    fn terminate(&mut self, _state: &LmState) -> TerminationStatus {
        if let Some(why) = self.exit {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(why.into()));
        }
        if self.last_decrease < self.j_tolerance {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(
                "J tolerance".into(),
            ));
        }
        if self.last_step <= self.step_tolerance * (self.last_param_norm + self.step_tolerance) {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(
                "step tolerance".into(),
            ));
        }
        TerminationStatus::NotTerminated
    }
}
