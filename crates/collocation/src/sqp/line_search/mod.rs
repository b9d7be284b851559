//! Step acceptance: one backtracking loop (halve the step from 1 until a trial point is
//! acceptable, give up below [`CollocationSettings::min_step`](crate::CollocationSettings::min_step)), and what
//! "acceptable" means behind the [`LineSearch`] trait: the [`Filter`] (default) or the
//! [`L1Merit`].

mod filter;
mod merit;

pub(super) use filter::Filter;
pub(super) use merit::L1Merit;

use crate::nlp::Transcribed;
use crate::norms::l1_norm;
use shapeplan_core::ShapeAcceleratedSystem;

/// What a line search knows about the current iterate `x` and the QP's step `d`.
pub(super) struct Base<'a> {
    /// `f(x)`.
    pub objective: f64,
    /// `θ(x) = ‖c(x)‖₁`.
    pub theta: f64,
    /// Directional derivative of the objective along the step, `∇f(x)ᵀ d`.
    pub slope: f64,
    /// The QP's multipliers of the equality rows.
    pub eq_multipliers: &'a [f64],
}

/// One acceptance rule for trial points `x + α d`.
pub(super) trait LineSearch {
    /// Called once per iteration, before the first trial.
    fn start(&mut self, base: &Base<'_>);
    /// Whether the trial point at step length `alpha`, with objective `objective` and
    /// violation `theta = ‖c‖₁`, is accepted.
    fn accepts(&mut self, alpha: f64, objective: f64, theta: f64) -> bool;
    /// The last trial point tried was accepted (the filter may grow).
    fn accepted(&mut self);
    /// Why no step length was accepted (the solve's `Failed` reason).
    fn failure(&self) -> &'static str;
}

/// Trial-point scratch, allocated once per solve.
pub(super) struct Trial {
    /// `x + α d`; the next iterate once a step is accepted.
    pub x: Vec<f64>,
    c: Vec<f64>,
}

impl Trial {
    /// Scratch for `n_var` variables and `n_eq` equality rows.
    pub(super) fn new(n_var: usize, n_eq: usize) -> Self {
        Self {
            x: vec![0.0; n_var],
            c: vec![0.0; n_eq],
        }
    }
}

/// Backtracks from `α = 1` along `d` from `x`: the accepted step length, with the point in
/// `trial.x`, or `None` once `α` drops below `min_step`. Trial points where the dynamics are
/// undefined are rejected.
pub(super) fn backtrack<Sys, L, const NX: usize, const NS: usize, const N: usize>(
    search: &mut L,
    prob: &mut Transcribed<'_, Sys, NX, NS, N>,
    x: &[f64],
    d: &[f64],
    trial: &mut Trial,
    min_step: f64,
) -> Option<f64>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
    L: LineSearch,
{
    let mut alpha = 1.0;
    loop {
        for i in 0..x.len() {
            trial.x[i] = x[i] + alpha * d[i];
        }
        if prob.constraints(&trial.x, &mut trial.c) {
            let (ft, _) = prob.objective(&trial.x);
            if search.accepts(alpha, ft, l1_norm(&trial.c)) {
                search.accepted();
                return Some(alpha);
            }
        }
        alpha *= 0.5;
        if alpha < min_step {
            return None;
        }
    }
}
