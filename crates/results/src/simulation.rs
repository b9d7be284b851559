//! A finished closed-loop simulation as front ends see it: the run's statically sized log
//! turned into run-time sized signals once, at the end, with the system's names.

use crate::choice::SystemInfo;
use nalgebra::DMatrix;
use shapeplan_planner::Plan;
use shapeplan_sim::{Metrics, SimResult, SimStatus};
use shapeplan_trajectory::Trajectory;

/// What a simulation reports about the plan(s) it tracked.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSummary {
    /// Duration of the desired motion, s.
    pub duration: f64,
    /// RMSE of the plan against the desired trajectory, m.
    pub rmse: f64,
    /// Planner status (`converged`, or one per phase joined by ` + `).
    pub status: String,
    /// Peak planned angle per shape, degrees.
    pub peak_deg: Vec<f64>,
    /// Each shape's linear-region bound (Sec. IV-E), degrees, what its peaks are reported
    /// against; `None` on a constrained shape (it follows its profile).
    pub bound_deg: Vec<Option<f64>>,
}

impl PlanSummary {
    /// The summary of one plan of a `duration` s motion.
    pub fn of(plan: &Plan, duration: f64) -> Self {
        Self {
            duration,
            rmse: plan.rmse_world,
            status: plan.status.as_str().to_string(),
            peak_deg: plan.peak_shape.iter().map(|x| x.to_degrees()).collect(),
            bound_deg: plan.shape_bound_deg.clone(),
        }
    }
}

/// How far the simulated world position was from one reference over a run, m.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Tracking {
    /// RMS of the distance over every tick, m.
    pub rmse: f64,
    /// Largest distance, m.
    pub max: f64,
    /// Distance at the last tick, m.
    pub last: f64,
}

impl Tracking {
    /// The distances between `a` and `b`, row by row (ticks × n_x); zero for no rows.
    pub fn between(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Self {
        let d: Vec<f64> = a
            .row_iter()
            .zip(b.row_iter())
            .map(|(x, y)| (x - y).norm())
            .collect();
        let n = d.len().max(1) as f64;
        Self {
            rmse: (d.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
            max: d.iter().copied().fold(0.0, f64::max),
            last: d.last().copied().unwrap_or(0.0),
        }
    }
}

/// Every control tick's signals, one row per tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Signals {
    /// Time, s.
    pub t: Vec<f64>,
    /// Desired world position (ticks × n_x), m.
    pub world_desired: DMatrix<f64>,
    /// Planned world position (ticks × n_x), m: the plan the controllers tracked at the tick
    /// (under replanning, the newest).
    pub world_planned: DMatrix<f64>,
    /// The first plan's world position (ticks × n_x), m, where the run replanned (the plan
    /// made from rest before the run; empty otherwise).
    pub world_first_plan: DMatrix<f64>,
    /// Simulated world position (ticks × n_x), m.
    pub world: DMatrix<f64>,
    /// True configuration `q` (ticks × n).
    pub q: DMatrix<f64>,
    /// True velocity `q̇` (ticks × n).
    pub qd: DMatrix<f64>,
    /// Planned configuration (ticks × n).
    pub q_planned: DMatrix<f64>,
    /// Compensation shapes before saturation (ticks × n_s), rad.
    pub qs_c_raw: DMatrix<f64>,
    /// Compensation shapes applied, `q_s^c` (ticks × n_s), rad.
    pub qs_c: DMatrix<f64>,
    /// Desired shapes `q_s^d = q_s^p + q_s^c` (Eq. 36) (ticks × n_s), rad.
    pub qs_d: DMatrix<f64>,
    /// Inputs on the actuated coordinates `[q_x, q_sa]` (ticks × (n − n_x)), N·m or N.
    pub tau: DMatrix<f64>,
    /// Whether a compensation shape was clipped at the tick.
    pub saturated: Vec<bool>,
}

/// A finished simulation.
#[derive(Clone, Debug)]
pub struct Simulated {
    /// The system simulated (the model's parameters; the plant's differ by the mismatch).
    pub system: SystemInfo,
    /// How the run ended.
    pub status: SimStatus,
    /// The run's metrics.
    pub metrics: Metrics,
    /// The plan(s) tracked.
    pub plan: PlanSummary,
    /// Every tick.
    pub signals: Signals,
    /// Mean lean over the middle of the motion (30 % to 70 % of its duration), degrees, one
    /// per unactuated shape (a ballbot's `φx, φy`: negative `φy` leans back).
    pub mean_lean_deg: Vec<f64>,
    /// The simulated world position against the desired path.
    pub vs_desired: Tracking,
    /// The simulated world position against the first plan, where the run replanned (the
    /// metrics' RMSE is against the newest plan at each tick, which the controllers tracked).
    pub vs_first_plan: Option<Tracking>,
    /// The control rate chosen from the model when the default one is unstable
    /// (`shapeplan_sim::stability::resolve_rate`); `None`: the settings' rate ran.
    pub rate: Option<shapeplan_sim::stability::RateChoice>,
}

impl Simulated {
    /// From a run of `desired`'s plan on a system described by `system`; `first_plan` the
    /// world position of the plan made before the run at a time (given where the run
    /// replanned).
    pub fn from_run<const NX: usize, const NS: usize, const N: usize>(
        system: SystemInfo,
        desired: &Trajectory,
        plan: PlanSummary,
        run: &SimResult<NX, NS, N>,
        first_plan: Option<&dyn Fn(f64) -> nalgebra::SVector<f64, NX>>,
    ) -> Self {
        let s = &run.samples;
        let m = s.len();
        let table = |cols: usize, f: &dyn Fn(usize, usize) -> f64| DMatrix::from_fn(m, cols, f);
        let signals = Signals {
            t: s.iter().map(|x| x.t).collect(),
            world_desired: table(NX, &|k, i| desired.eval(s[k].t).d[0][i]),
            world_planned: table(NX, &|k, i| s[k].world_planned[i]),
            world_first_plan: match first_plan {
                Some(f) => {
                    let w: Vec<_> = s.iter().map(|x| f(x.t)).collect();
                    table(NX, &|k, i| w[k][i])
                }
                None => DMatrix::zeros(0, NX),
            },
            world: table(NX, &|k, i| s[k].world[i]),
            q: table(N, &|k, i| s[k].q[i]),
            qd: table(N, &|k, i| s[k].qd[i]),
            q_planned: table(N, &|k, i| s[k].q_planned[i]),
            qs_c_raw: table(NS, &|k, i| s[k].command.qs_c_raw[i]),
            qs_c: table(NS, &|k, i| s[k].command.qs_c[i]),
            qs_d: table(NS, &|k, i| s[k].command.qs_d[i]),
            tau: table(N - NX, &|k, i| s[k].command.tau[i]),
            saturated: s.iter().map(|x| x.command.saturated).collect(),
        };
        let mid: Vec<_> = s
            .iter()
            .filter(|x| x.t > 0.3 * plan.duration && x.t < 0.7 * plan.duration)
            .collect();
        let mean = |i: usize| {
            mid.iter().map(|x| x.q[i].to_degrees()).sum::<f64>() / mid.len().max(1) as f64
        };
        let vs_desired = Tracking::between(&signals.world, &signals.world_desired);
        let vs_first_plan = first_plan
            .is_some()
            .then(|| Tracking::between(&signals.world, &signals.world_first_plan));
        Self {
            system,
            status: run.status.clone(),
            metrics: run.metrics.clone(),
            plan,
            signals,
            mean_lean_deg: (N - NX..N).map(mean).collect(),
            vs_desired,
            vs_first_plan,
            rate: None,
        }
    }

    /// Peak compensation over the unactuated (body) shapes, degrees.
    pub fn peak_body_compensation_deg(&self) -> f64 {
        let n = self.system.shapes().len();
        let nx = self.system.positions().len();
        peak(&self.metrics.peak_compensation_deg[n - nx..])
    }

    /// Peak compensation over the actuated (arm) shapes (0 if none), degrees.
    pub fn peak_arm_compensation_deg(&self) -> f64 {
        let n = self.system.shapes().len();
        let nx = self.system.positions().len();
        peak(&self.metrics.peak_compensation_deg[..n - nx])
    }

    /// Peak simulated `|q_s|` per shape, degrees (the body's is the metrics' max lean).
    pub fn peak_shape_deg(&self) -> Vec<f64> {
        let q = &self.signals.q;
        let nx = self.system.positions().len();
        (nx..q.ncols())
            .map(|c| {
                q.column(c)
                    .iter()
                    .fold(0.0, |m: f64, x| m.max(x.abs().to_degrees()))
            })
            .collect()
    }

    /// Largest distance of the simulated world position from where it started, m.
    pub fn max_excursion(&self) -> f64 {
        let w = &self.signals.world;
        if w.nrows() == 0 {
            return 0.0;
        }
        let start = w.row(0).into_owned();
        w.row_iter()
            .map(|r| (r - &start).norm())
            .fold(0.0, f64::max)
    }
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(*x))
}
