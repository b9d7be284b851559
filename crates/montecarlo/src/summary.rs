//! The summary per architecture: survival, and the median, p95 and max of each metric over
//! the trials that survived.

use crate::outcome::{Outcome, TrialRow};
use crate::study::Architecture;

/// A metric's value in an outcome.
pub type Metric = fn(&Outcome) -> f64;

/// The metrics summarised, with their names in files.
pub const METRICS: [(&str, Metric); 8] = [
    ("rmse_desired_m", |o| o.rmse_desired),
    ("rmse_plan_m", |o| o.rmse_plan),
    ("final_error_m", |o| o.final_error),
    ("max_deviation_m", |o| o.max_deviation),
    ("peak_lean_deg", |o| o.peak_lean_deg),
    ("shape_bound_share", |o| o.shape_bound_share),
    ("peak_torque_nm", |o| o.peak_torque),
    ("saturated", |o| o.saturated),
];

/// Median, 95th percentile and maximum (nearest rank).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantiles {
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

/// The `p`-quantile (nearest rank) of sorted values; `None` if there are none (the
/// workspace's one quantile, [`shapeplan_core::numeric::quantile`]).
pub use shapeplan_core::numeric::quantile;

impl Quantiles {
    /// Of `values` (any order); `None` if empty.
    pub fn of(mut values: Vec<f64>) -> Option<Self> {
        values.sort_by(f64::total_cmp);
        Some(Self {
            median: quantile(&values, 0.5)?,
            p95: quantile(&values, 0.95)?,
            max: *values.last()?,
        })
    }
}

/// One architecture's summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The architecture.
    pub architecture: Architecture,
    /// Trials run.
    pub trials: usize,
    /// Trials that ended without a fall or failure.
    pub survived: usize,
    /// Trials that fell (body lean beyond the fall angle, 30° by default).
    pub falls: usize,
    /// Trials whose dynamics failed.
    pub failures: usize,
    /// Trials that completed although most of their replans failed (counted in `survived`,
    /// not in the success rate).
    pub degraded: usize,
    /// Replans the planner refused, over every trial.
    pub replan_failures: usize,
    /// Per metric of [`METRICS`], over the surviving trials (`None` if none survived).
    pub metrics: Vec<Option<Quantiles>>,
}

impl Summary {
    /// The summaries of `rows`, one per architecture in [`Architecture::ALL`] order.
    pub fn of(rows: &[TrialRow]) -> Vec<Summary> {
        Architecture::ALL
            .iter()
            .map(|&a| {
                let mine: Vec<&Outcome> = rows
                    .iter()
                    .filter(|r| r.architecture == a)
                    .map(|r| &r.outcome)
                    .collect();
                let ok: Vec<&&Outcome> = mine.iter().filter(|o| o.survived()).collect();
                Summary {
                    architecture: a,
                    trials: mine.len(),
                    survived: ok.len(),
                    falls: mine.iter().filter(|o| o.status == "fell").count(),
                    failures: mine.iter().filter(|o| o.status == "failed").count(),
                    degraded: mine
                        .iter()
                        .filter(|o| o.status == crate::outcome::DEGRADED)
                        .count(),
                    replan_failures: mine.iter().map(|o| o.replan_failures).sum(),
                    metrics: METRICS
                        .iter()
                        .map(|(_, f)| Quantiles::of(ok.iter().map(|o| f(o)).collect()))
                        .collect(),
                }
            })
            .collect()
    }

    /// Completed (survived, not degraded) / trials (0 without trials).
    pub fn success_rate(&self) -> f64 {
        (self.survived - self.degraded) as f64 / self.trials.max(1) as f64
    }

    /// The quantiles of metric `name` (a [`METRICS`] name).
    pub fn metric(&self, name: &str) -> Option<Quantiles> {
        let i = METRICS.iter().position(|(n, _)| *n == name)?;
        self.metrics[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degraded_trials_survive_but_are_no_success() {
        use crate::draw::Draw;
        use crate::outcome::{DEGRADED, TrialRow};
        let study = crate::Study::new(shapeplan_problem::Problem::default(), 2, 1).unwrap();
        let row = |i, status| TrialRow {
            draw: Draw::new(&study, i, 2, 5.0),
            architecture: Architecture::Replan,
            outcome: Outcome {
                status,
                rmse_desired: 0.1,
                rmse_plan: 0.1,
                final_error: 0.1,
                max_deviation: 0.1,
                peak_lean_deg: 3.0,
                shape_bound_share: 0.3,
                peak_torque: 10.0,
                saturated: 0.0,
                replans: 100,
                replan_failures: if status == DEGRADED { 100 } else { 0 },
            },
        };
        let rows = [row(0, "completed"), row(1, DEGRADED)];
        let s = &Summary::of(&rows)[2];
        assert_eq!((s.trials, s.survived, s.degraded), (2, 2, 1));
        assert_eq!(s.success_rate(), 0.5);
        // A degraded row reads back as written.
        let back = TrialRow::parse(&rows[1].csv(), "t").unwrap();
        assert_eq!(back, rows[1]);
    }

    #[test]
    fn nearest_rank_quantiles() {
        let q = Quantiles::of((1..=101).rev().map(f64::from).collect()).unwrap();
        assert_eq!((q.median, q.p95, q.max), (51.0, 96.0, 101.0));
        assert_eq!(Quantiles::of(vec![]), None);
    }
}
