//! When the SQP stops: converged (KKT residual and violation within tolerance) or out of
//! iterations. Both tests are made at an iterate once its QP is solved, since the KKT
//! residual needs the QP's multipliers there; that QP is not counted as an iteration.

use crate::Status;
use crate::norms::inf_norm;
use crate::settings::CollocationSettings;

/// The scaled stationarity residual `‖∇f + Aᵀz‖∞ / max(1, ‖∇f‖∞)` from the stationarity
/// vector and the gradient.
pub(super) fn kkt_residual(stationarity: &[f64], gradient: &[f64]) -> f64 {
    inf_norm(stationarity) / inf_norm(gradient).max(1.0)
}

/// The stopping tests of [`CollocationSettings::kkt_tol`] and [`CollocationSettings::max_iters`].
pub(super) struct Termination {
    kkt_tol: f64,
    max_iters: usize,
}

impl Termination {
    /// The tests `st` asks for.
    pub(super) fn new(st: &CollocationSettings) -> Self {
        Self {
            kkt_tol: st.kkt_tol(),
            max_iters: st.max_iters(),
        }
    }

    /// At an iterate with KKT residual `kkt` and feasibility `feasible` (violation within
    /// [`CollocationSettings::violation_tol`]), after `iterations` accepted steps: `Solved`,
    /// `MaxIterations`, or `None` to take another step.
    pub(super) fn check(&self, kkt: f64, feasible: bool, iterations: usize) -> Option<Status> {
        if kkt <= self.kkt_tol && feasible {
            Some(Status::Solved)
        } else if iterations >= self.max_iters {
            Some(Status::MaxIterations)
        } else {
            None
        }
    }
}
