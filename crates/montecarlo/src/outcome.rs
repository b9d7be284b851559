//! One trial under one architecture: the reproducible figures (a CSV row) and the measured
//! planning times (machine-dependent, kept apart so that the study's tables are identical on
//! every machine and shard layout).

use crate::draw::Draw;
use crate::error::StudyError;
use crate::study::Architecture;
use shapeplan_results::{Simulated, fmt};
use shapeplan_sim::SimStatus;

/// The reproducible figures of one trial under one architecture. Distances in metres, angles
/// in degrees; over the run until it ended (a fall ends it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// `completed`, `fell` or `failed` ([`SimStatus::as_str`]).
    pub status: &'static str,
    /// RMS distance to the *desired* path (the user's intent) over every tick.
    pub rmse_desired: f64,
    /// RMS distance to the plan being tracked (the newest one when replanning).
    pub rmse_plan: f64,
    /// Distance to the desired goal (the desired position at the last tick).
    pub final_error: f64,
    /// Largest distance to the desired path.
    pub max_deviation: f64,
    /// Largest body lean.
    pub peak_lean_deg: f64,
    /// Every bounded shape's peak against its own bound (the plan's `shape_bound_deg`: the
    /// linear region of its set, Sec. IV-E), the largest share: above 1, some shape left its
    /// linear region (0 when no shape is bounded: every shape constrained).
    pub shape_bound_share: f64,
    /// Largest input magnitude over the actuated coordinates, N·m.
    pub peak_torque: f64,
    /// Share of control ticks with a clipped compensation.
    pub saturated: f64,
    /// Replans attempted (0 without replanning).
    pub replans: usize,
    /// Replans the planner refused or found not executable.
    pub replan_failures: usize,
}

/// The status of a trial that completed although more than
/// [`DEGRADED_SHARE`](shapeplan_report::simulation::DEGRADED_SHARE) of its replans failed.
pub const DEGRADED: &str = "degraded";

/// The statuses a row may have.
pub const STATUSES: [&str; 4] = ["completed", DEGRADED, "fell", "failed"];

/// Measured replanning times of one trial under one architecture (depend on the machine).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Timing {
    /// Median replan time, ms.
    pub median_ms: f64,
    /// Longest replan, ms.
    pub max_ms: f64,
    /// Replans longer than the replan period.
    pub deadline_misses: usize,
}

impl Outcome {
    /// The figures of `run` (a run of a plan of the desired motion its signals log).
    pub fn of(run: &Simulated) -> (Self, Timing) {
        let s = &run.signals;
        let mut square = 0.0;
        let mut max_dev = 0.0_f64;
        let mut last = 0.0;
        for k in 0..s.t.len() {
            let e = (0..s.world.ncols())
                .map(|i| (s.world[(k, i)] - s.world_desired[(k, i)]).powi(2))
                .sum::<f64>()
                .sqrt();
            square += e * e;
            max_dev = max_dev.max(e);
            last = e;
        }
        let m = &run.metrics;
        let replan = m.replan.as_ref();
        // A run whose replans mostly failed tracked stale plans: not "completed".
        let degraded = matches!(run.status, SimStatus::Completed)
            && shapeplan_report::simulation::degraded(run);
        let outcome = Outcome {
            status: if degraded {
                DEGRADED
            } else {
                run.status.as_str()
            },
            rmse_desired: (square / s.t.len().max(1) as f64).sqrt(),
            rmse_plan: m.rmse_world,
            final_error: last,
            max_deviation: max_dev,
            peak_lean_deg: m.max_lean_deg,
            shape_bound_share: shape_bound_share(&run.peak_shape_deg(), &run.plan.bound_deg),
            peak_torque: m.peak_torque.iter().fold(0.0, |a: f64, b| a.max(*b)),
            saturated: m.saturated_ticks as f64 / m.ticks.max(1) as f64,
            replans: replan.map_or(0, |r| r.replans),
            replan_failures: replan.map_or(0, |r| r.failures),
        };
        let timing = replan.map_or(Timing::default(), |r| Timing {
            median_ms: 1e3 * r.time_quantile(0.5),
            max_ms: 1e3 * r.time_quantile(1.0),
            deadline_misses: r.deadline_misses,
        });
        (outcome, timing)
    }

    /// Whether the run ended without a fall or a failure (a degraded run did not fall: it
    /// survived, but is no success).
    pub fn survived(&self) -> bool {
        self.status == SimStatus::Completed.as_str() || self.status == DEGRADED
    }
}

/// The largest `peak / bound` over the shapes with a bound (0 if none has one).
fn shape_bound_share(peak_deg: &[f64], bound_deg: &[Option<f64>]) -> f64 {
    peak_deg
        .iter()
        .zip(bound_deg)
        .filter_map(|(p, b)| b.filter(|b| *b > 0.0).map(|b| p / b))
        .fold(0.0, f64::max)
}

/// One row of `trials.csv`: a trial's draw, an architecture and its outcome.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialRow {
    /// The trial's disturbances.
    pub draw: Draw,
    /// The architecture.
    pub architecture: Architecture,
    /// What happened.
    pub outcome: Outcome,
}

/// How a column of `trials.csv` reads its value from a [`TrialRow`].
#[derive(Clone, Copy, Debug)]
pub enum Column {
    /// A count or an index.
    Whole(fn(&TrialRow) -> u64),
    /// A number (metres, degrees, newtons, relative errors, shares).
    Number(fn(&TrialRow) -> f64),
    /// A name (architecture, status).
    Text(fn(&TrialRow) -> &'static str),
}

/// The columns of `trials.csv`, in order: the one list the CSV writer, its header and the
/// Python package's per-column arrays are made from.
pub const COLUMNS: [(&str, Column); 22] = [
    ("trial", Column::Whole(|r| r.draw.trial as u64)),
    ("architecture", Column::Text(|r| r.architecture.as_str())),
    ("mass", Column::Number(|r| r.draw.mismatch.mass)),
    ("com_height", Column::Number(|r| r.draw.mismatch.com_height)),
    ("inertia", Column::Number(|r| r.draw.mismatch.inertia)),
    ("push_n", Column::Number(|r| r.draw.push_n)),
    ("push_dir_deg", Column::Number(|r| r.draw.push_dir_deg)),
    ("push_start_s", Column::Number(|r| r.draw.push_start)),
    ("offset_x_m", Column::Number(|r| r.draw.offset[0])),
    ("offset_y_m", Column::Number(|r| r.draw.offset[1])),
    ("noise_seed", Column::Whole(|r| r.draw.noise_seed)),
    ("status", Column::Text(|r| r.outcome.status)),
    ("rmse_desired_m", Column::Number(|r| r.outcome.rmse_desired)),
    ("rmse_plan_m", Column::Number(|r| r.outcome.rmse_plan)),
    ("final_error_m", Column::Number(|r| r.outcome.final_error)),
    (
        "max_deviation_m",
        Column::Number(|r| r.outcome.max_deviation),
    ),
    ("peak_lean_deg", Column::Number(|r| r.outcome.peak_lean_deg)),
    (
        "shape_bound_share",
        Column::Number(|r| r.outcome.shape_bound_share),
    ),
    ("peak_torque_nm", Column::Number(|r| r.outcome.peak_torque)),
    ("saturated", Column::Number(|r| r.outcome.saturated)),
    ("replans", Column::Whole(|r| r.outcome.replans as u64)),
    (
        "replan_failures",
        Column::Whole(|r| r.outcome.replan_failures as u64),
    ),
];

/// The header line of `trials.csv` (no newline).
pub fn header() -> String {
    COLUMNS.map(|(name, _)| name).join(",")
}

impl TrialRow {
    /// The row's fields as text, in [`COLUMNS`] order. Numbers in Rust's shortest round-trip
    /// form, so a row read back ([`TrialRow::parse`]) is the same row, bit for bit.
    pub fn fields(&self) -> [String; 22] {
        COLUMNS.map(|(_, column)| match column {
            Column::Whole(f) => f(self).to_string(),
            Column::Number(f) => f(self).to_string(),
            Column::Text(f) => f(self).to_string(),
        })
    }

    /// The row as CSV (no newline).
    pub fn csv(&self) -> String {
        self.fields().join(",")
    }

    /// A row written by [`TrialRow::csv`]; `at` names it in errors (`file:line`). Every number is
    /// checked finite and in its range (distances, angles, torques and shares not negative,
    /// a share at most 1, lean at most a half turn, no more failed replans than replans, no
    /// replans under an architecture that does not replan).
    pub fn parse(line: &str, at: &str) -> Result<Self, StudyError> {
        let f: Vec<&str> = line.split(',').collect();
        Self::from_fields(&f, at)
    }

    /// [`TrialRow::parse`] of fields already split.
    pub fn from_fields<S: AsRef<str>>(f: &[S], at: &str) -> Result<Self, StudyError> {
        let f: Vec<&str> = f.iter().map(AsRef::as_ref).collect();
        let columns = COLUMNS.len();
        if f.len() != columns {
            return Err(StudyError::field(
                at,
                format!("expected {columns} columns, got {}", f.len()),
            ));
        }
        let name = |i: usize| COLUMNS.get(i).map_or("?", |c| c.0);
        let num = |i: usize| -> Result<f64, StudyError> {
            f[i].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    StudyError::field(
                        format!("{at}: {}", name(i)),
                        format!("expected a finite number, got `{}`", fmt::text(f[i])),
                    )
                })
        };
        let ranged = |i: usize, lo: f64, hi: f64| -> Result<f64, StudyError> {
            let v = num(i)?;
            if (lo..=hi).contains(&v) {
                Ok(v)
            } else {
                Err(StudyError::field(
                    format!("{at}: {}", name(i)),
                    format!(
                        "{} is outside [{}, {}]",
                        fmt::number(v),
                        fmt::number(lo),
                        fmt::number(hi)
                    ),
                ))
            }
        };
        let whole = |i: usize| -> Result<u64, StudyError> {
            f[i].parse::<u64>().map_err(|_| {
                StudyError::field(
                    format!("{at}: {}", name(i)),
                    format!("expected a whole number, got `{}`", fmt::text(f[i])),
                )
            })
        };
        let architecture = Architecture::parse(f[1]).ok_or_else(|| {
            StudyError::field(
                format!("{at}: architecture"),
                format!("unknown `{}`", fmt::text(f[1])),
            )
        })?;
        let status = STATUSES.into_iter().find(|s| *s == f[11]).ok_or_else(|| {
            StudyError::field(
                format!("{at}: status"),
                format!("unknown `{}`", fmt::text(f[11])),
            )
        })?;
        let inf = f64::INFINITY;
        let replans = whole(20)? as usize;
        let replan_failures = whole(21)? as usize;
        if replan_failures > replans {
            return Err(StudyError::field(
                format!("{at}: replan_failures"),
                format!("{replan_failures} is more than the {replans} replans"),
            ));
        }
        if replans > 0 && !architecture.replans() {
            return Err(StudyError::field(
                format!("{at}: replans"),
                format!("{replans}, but {} does not replan", architecture.as_str()),
            ));
        }
        Ok(TrialRow {
            draw: Draw {
                trial: whole(0)? as usize,
                mismatch: shapeplan_sim::Mismatch {
                    mass: num(2)?,
                    com_height: num(3)?,
                    inertia: num(4)?,
                },
                push_n: num(5)?,
                push_dir_deg: num(6)?,
                push_start: num(7)?,
                offset: [num(8)?, num(9)?],
                noise_seed: whole(10)?,
            },
            architecture,
            outcome: Outcome {
                status,
                rmse_desired: ranged(12, 0.0, inf)?,
                rmse_plan: ranged(13, 0.0, inf)?,
                final_error: ranged(14, 0.0, inf)?,
                max_deviation: ranged(15, 0.0, inf)?,
                peak_lean_deg: ranged(16, 0.0, 180.0)?,
                shape_bound_share: ranged(17, 0.0, inf)?,
                peak_torque: ranged(18, 0.0, inf)?,
                saturated: ranged(19, 0.0, 1.0)?,
                replans,
                replan_failures,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::shape_bound_share;

    #[test]
    fn the_share_is_the_worst_bounded_shape_s() {
        // An arm at 40° of its 55° outweighs a body at 3° of 10°; a constrained shape (no
        // bound) is left out however far it goes.
        let s = shape_bound_share(&[3.0, 40.0, 500.0], &[Some(10.0), Some(55.0), None]);
        assert_eq!(s, 40.0 / 55.0);
        assert_eq!(shape_bound_share(&[3.0], &[None]), 0.0);
        assert_eq!(
            shape_bound_share(&[12.0, 1.0], &[Some(10.0), Some(55.0)]),
            1.2
        );
    }
}
