//! The backtracking filter line search of Wächter & Biegler (2006), Sec. 2, with IPOPT's
//! constants and no restoration phase (a failed search ends the solve, docs/collocation.md).

use super::{Base, LineSearch};

/// γθ: the violation decrease a step must make (and the filter's margin).
const GAMMA_THETA: f64 = 1e-5;
/// γf: the objective decrease a step must make instead (and the filter's margin).
const GAMMA_F: f64 = 1e-5;
/// sθ of the switching condition (δ = 1 there, so it does not appear).
const S_THETA: f64 = 1.1;
/// sφ of the switching condition.
const S_PHI: f64 = 2.3;

/// One filter entry: a (violation, objective) pair no later trial point may be worse than
/// in both.
#[derive(Clone, Copy)]
struct Entry {
    theta: f64,
    objective: f64,
}

/// The filter, its violation bounds and the current iteration's base point.
pub(in crate::sqp) struct Filter {
    armijo: f64,
    entries: Vec<Entry>,
    /// `(θmax, θmin) = (1e4, 1e-4) · max(1, θ0)`, fixed at the first line search.
    theta_bounds: Option<(f64, f64)>,
    /// `f`, `θ` and `∇fᵀd` at the iterate.
    objective: f64,
    theta: f64,
    slope: f64,
    /// Whether the last trial was judged as an objective-type ("f-type") step, which does
    /// not augment the filter.
    f_type: bool,
}

impl Filter {
    /// An empty filter with Armijo constant `armijo` for the objective-type steps.
    pub(in crate::sqp) fn new(armijo: f64) -> Self {
        Self {
            armijo,
            entries: Vec::new(),
            theta_bounds: None,
            objective: f64::NAN,
            theta: f64::NAN,
            slope: f64::NAN,
            f_type: false,
        }
    }
}

impl LineSearch for Filter {
    fn start(&mut self, base: &Base<'_>) {
        let c1 = base.theta;
        self.theta_bounds
            .get_or_insert_with(|| (1e4 * c1.max(1.0), 1e-4 * c1.max(1.0)));
        self.objective = base.objective;
        self.theta = c1;
        self.slope = base.slope;
        self.f_type = false;
    }

    fn accepts(&mut self, alpha: f64, ft: f64, th: f64) -> bool {
        let (f, c1) = (self.objective, self.theta);
        let (theta_max, theta_min) = self.theta_bounds.unwrap_or((f64::NAN, f64::NAN));
        let m = alpha * self.slope;
        let switching = m < 0.0 && (-m).powf(S_PHI) * alpha.powf(1.0 - S_PHI) > c1.powf(S_THETA);
        let in_filter = self
            .entries
            .iter()
            .any(|e| th >= e.theta && ft >= e.objective);
        self.f_type = c1 <= theta_min && switching;
        let decrease = if self.f_type {
            ft <= f + self.armijo * m
        } else {
            th <= (1.0 - GAMMA_THETA) * c1 || ft <= f - GAMMA_F * c1
        };
        th <= theta_max && !in_filter && decrease
    }

    fn accepted(&mut self) {
        if !self.f_type {
            self.entries.push(Entry {
                theta: (1.0 - GAMMA_THETA) * self.theta,
                objective: self.objective - GAMMA_F * self.theta,
            });
        }
    }

    fn failure(&self) -> &'static str {
        "line search: no step acceptable to the filter"
    }
}
