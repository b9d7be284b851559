//! The exact ℓ1 merit `φ = f + μ ‖c‖₁` with Armijo backtracking.

use super::{Base, LineSearch};
use crate::norms::inf_norm;

/// Armijo decrease of `f + μ ‖c‖₁`, `μ` kept above the largest equality multiplier (so the
/// QP step is a descent direction of the merit).
pub(in crate::sqp) struct L1Merit {
    armijo: f64,
    /// The penalty `μ`; only ever raised.
    mu: f64,
    /// `φ` at the iterate.
    phi0: f64,
    /// The merit's directional derivative along the step, `∇fᵀd − μ ‖c‖₁`.
    slope: f64,
}

impl L1Merit {
    /// A merit line search with Armijo constant `armijo`, `μ = 0` until the first step.
    pub(in crate::sqp) fn new(armijo: f64) -> Self {
        Self {
            armijo,
            mu: 0.0,
            phi0: f64::NAN,
            slope: f64::NAN,
        }
    }
}

impl LineSearch for L1Merit {
    fn start(&mut self, base: &Base<'_>) {
        let lam = inf_norm(base.eq_multipliers);
        if self.mu < 1.1 * lam {
            self.mu = 2.0 * lam + 1e-8;
        }
        self.phi0 = base.objective + self.mu * base.theta;
        self.slope = base.slope - self.mu * base.theta;
    }

    fn accepts(&mut self, alpha: f64, objective: f64, theta: f64) -> bool {
        objective + self.mu * theta <= self.phi0 + self.armijo * alpha * self.slope.min(0.0)
    }

    fn accepted(&mut self) {}

    fn failure(&self) -> &'static str {
        "line search: no decrease of the l1 merit"
    }
}
