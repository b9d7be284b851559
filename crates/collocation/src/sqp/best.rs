//! The best iterate seen, returned when the solve stops before convergence: the feasible
//! iterate with the lowest objective, else the one with the lowest violation.

/// An evaluated iterate: what it is ranked by, and its variables.
struct BestIterate {
    /// Violation within [`CollocationSettings::violation_tol`](crate::CollocationSettings::violation_tol).
    feasible: bool,
    /// `f` at the iterate.
    objective: f64,
    /// `‖c‖∞` at the iterate.
    violation: f64,
    /// The variables.
    x: Vec<f64>,
}

impl BestIterate {
    /// Whether an iterate with these values ranks above `self`: feasible beats infeasible;
    /// among feasible ones the lower objective wins, among infeasible ones the lower violation.
    fn is_beaten_by(&self, feasible: bool, objective: f64, violation: f64) -> bool {
        match (feasible, self.feasible) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => objective < self.objective,
            (false, false) => violation < self.violation,
        }
    }
}

/// The best of the iterates offered so far (none before the first).
#[derive(Default)]
pub(super) struct Best {
    kept: Option<BestIterate>,
}

impl Best {
    /// Keeps `x` if it is the first iterate offered or ranks above the one kept (reusing the
    /// kept vector's allocation).
    pub(super) fn offer(&mut self, feasible: bool, objective: f64, violation: f64, x: &[f64]) {
        match &mut self.kept {
            Some(b) if !b.is_beaten_by(feasible, objective, violation) => {}
            Some(b) => {
                b.feasible = feasible;
                b.objective = objective;
                b.violation = violation;
                b.x.clear();
                b.x.extend_from_slice(x);
            }
            None => {
                self.kept = Some(BestIterate {
                    feasible,
                    objective,
                    violation,
                    x: x.to_vec(),
                });
            }
        }
    }

    /// The best iterate's variables, or `current` if none was offered (the solve stopped
    /// before evaluating its first iterate).
    pub(super) fn into_x_or(self, current: Vec<f64>) -> Vec<f64> {
        self.kept.map_or(current, |b| b.x)
    }
}
