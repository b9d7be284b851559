//! Table II of the paper side by side: the shape planner against the direct-collocation
//! baseline (SQP with clarabel, full dynamics) on the four systems of the paper, with the
//! paper's own columns next to ours.

use crate::PaperError;
use crate::provenance::Provenance;
use serde_json::{Value, json};
use shapeplan_collocation::{CollocationSettings, Observer, Solution, Transcription};
use shapeplan_planner::Plan;
use shapeplan_problem::{Entry, Init, Problem, SystemChoice, registry};
use std::fmt::Write as _;

/// The paper's Table II, per system: PROPT s, planner s, speed factor, RMSE PROPT m, RMSE
/// planner m.
pub const PAPER: [(&Entry, [f64; 5]); 4] = [
    (registry::CART_POLE, [27.581, 0.482, 57.0, 0.1143, 0.0211]),
    (
        registry::PLANAR_BALLBOT,
        [20.729, 0.485, 43.0, 0.1154, 0.0391],
    ),
    (registry::BALLBOT, [27.362, 0.991, 28.0, 0.1159, 0.0478]),
    (
        registry::BALLBOT_ARMS,
        [955.653, 13.318, 72.0, 0.1148, 0.0462],
    ),
];

/// How to run the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Table2 {
    /// Timed runs per solver and system; the median is reported (≥ 1). Default 3.
    pub runs: usize,
    /// The collocation settings (points, transcription, end condition).
    pub settings: CollocationSettings,
}

impl Default for Table2 {
    fn default() -> Self {
        Self {
            runs: 3,
            settings: CollocationSettings::default(),
        }
    }
}

/// One system's row.
#[derive(Clone, Debug)]
pub struct Table2Row {
    /// The system.
    pub system: &'static Entry,
    /// Its preset (the default one).
    pub preset: &'static str,
    /// States `2n` (the paper's column).
    pub states: usize,
    /// The plan.
    pub plan: Plan,
    /// Median planner time, s.
    pub plan_s: f64,
    /// The collocation from zeros.
    pub zero: Solution,
    /// Its median time, s.
    pub zero_s: f64,
    /// The collocation from the plan.
    pub seeded: Solution,
    /// Its median time, s.
    pub seeded_s: f64,
    /// The paper's columns.
    pub paper: [f64; 5],
}

/// The median by nearest rank (the upper one of an even count); NaN without runs.
fn median(v: Vec<f64>) -> f64 {
    shapeplan_core::numeric::quantile_of(&v, 0.5).unwrap_or(f64::NAN)
}

impl Table2 {
    /// Runs every row: Table II's problem (2 m in 5 s, nonic) planned, then solved by
    /// collocation from zeros and from the plan, each timed `runs` times. `progress` hears of
    /// each collocation before it starts; `observer` hears of the SQP steps of the first
    /// (untimed) solve of each (`&mut ()`: of none).
    pub fn run(
        &self,
        observer: &mut dyn Observer,
        progress: &mut dyn FnMut(&str),
    ) -> Result<Vec<Table2Row>, PaperError> {
        if self.runs == 0 {
            return Err(PaperError::Setting {
                field: "runs",
                reason: "must be >= 1".into(),
            });
        }
        let mut rows = Vec::new();
        for (entry, paper) in PAPER {
            let name = entry.name;
            let problem = Problem {
                system: SystemChoice::new(entry),
                collocation: self.settings.clone(),
                ..Problem::default()
            };
            let time_runs =
                |f: &mut dyn FnMut() -> Result<f64, PaperError>| -> Result<f64, PaperError> {
                    let mut v = Vec::new();
                    for _ in 0..self.runs {
                        v.push(f()?);
                    }
                    Ok(median(v))
                };
            let plan = problem
                .plan()
                .map_err(|e| PaperError::Context(format!("{name}: plan: {e}")))?
                .plan;
            let plan_s = time_runs(&mut || Ok(problem.plan()?.plan.wall_time.as_secs_f64()))?;
            let solve = |init: Init, obs: &mut dyn Observer| -> Result<Solution, PaperError> {
                let p = Problem {
                    init,
                    collocation: self.settings.clone(),
                    ..problem.clone()
                };
                Ok(p.collocate_observed(obs)?.solution)
            };
            progress(&format!("{name}: collocation from zeros"));
            let zero = solve(Init::Zeros, &mut *observer)?;
            let zero_s =
                time_runs(&mut || Ok(solve(Init::Zeros, &mut ())?.wall_time.as_secs_f64()))?;
            progress(&format!("{name}: collocation from the plan"));
            let seeded = solve(Init::Plan, &mut *observer)?;
            let seeded_s =
                time_runs(&mut || Ok(solve(Init::Plan, &mut ())?.wall_time.as_secs_f64()))?;
            rows.push(Table2Row {
                system: entry,
                preset: entry.default_preset,
                states: 2 * entry.dims.n,
                plan,
                plan_s,
                zero,
                zero_s,
                seeded,
                seeded_s,
                paper,
            });
        }
        Ok(rows)
    }

    /// The rows as one JSON document (what `table2 --json` prints).
    pub fn json(&self, rows: &[Table2Row]) -> Value {
        let out: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({
                    "system": r.system.name, "preset": r.preset, "states": r.states,
                    "planner": {"time_s": r.plan_s, "rmse_world": r.plan.rmse_world,
                        "status": r.plan.status.as_str(), "iterations": r.plan.iterations},
                    "collocation_zero": sol_json(&r.zero, r.zero_s),
                    "collocation_seeded": sol_json(&r.seeded, r.seeded_s),
                    "speed_factor": r.zero_s / r.plan_s,
                    "paper": {"propt_s": r.paper[0], "planner_s": r.paper[1],
                        "speed_factor": r.paper[2], "rmse_propt": r.paper[3],
                        "rmse_planner": r.paper[4]},
                })
            })
            .collect();
        json!({
            "transcription": self.settings.transcription().as_str(), "points": self.settings.points(),
            "runs": self.runs, "rest_at_end": self.settings.rest_at_end(),
            "rows": out,
        })
    }

    /// The collocation problem's end condition, as the table and the Markdown name it.
    fn end_condition(&self) -> &'static str {
        if self.settings.rest_at_end() {
            "at rest at the end (`--rest-at-end`)"
        } else {
            "free end"
        }
    }

    /// The rows as a plain-text table (what `table2` prints).
    pub fn text(&self, rows: &[Table2Row]) -> String {
        let tr: Transcription = self.settings.transcription();
        let mut o = String::new();
        let _ = writeln!(
            o,
            "Table II: 2 m straight line in 5 s (nonic); collocation {} with {} points, {}; median of {} runs",
            tr.as_str(),
            self.settings.points(),
            self.end_condition(),
            self.runs
        );
        let _ = writeln!(
            o,
            "{:<16} {:>6} | {:>10} {:>10} {:>8} | {:>9} {:>9} | {:>12} {:>12} {:>9} | {:>9} {:>8} {:>6} {:>7} {:>7}",
            "system",
            "states",
            "colloc s",
            "planner s",
            "factor",
            "RMSE col",
            "RMSE pln",
            "zero",
            "seeded",
            "seeded s",
            "PROPT s",
            "paper s",
            "factor",
            "R PROPT",
            "R plan"
        );
        for r in rows {
            let _ = writeln!(
                o,
                "{:<16} {:>6} | {:>10.4} {:>10.5} {:>7.0}x | {:>9.4} {:>9.4} | {:>12} {:>12} {:>9.4} | {:>9.3} {:>8.3} {:>5.0}x {:>7.4} {:>7.4}",
                r.system.name,
                r.states,
                r.zero_s,
                r.plan_s,
                r.zero_s / r.plan_s,
                r.zero.rmse_world,
                r.plan.rmse_world,
                solved(&r.zero),
                solved(&r.seeded),
                r.seeded_s,
                r.paper[0],
                r.paper[1],
                r.paper[2],
                r.paper[3],
                r.paper[4]
            );
        }
        o
    }

    /// The rows as Markdown (docs/results/table2.md), with where they came from (`provenance`,
    /// gathered by the caller) and `command`.
    pub fn markdown(&self, rows: &[Table2Row], provenance: &Provenance, command: &str) -> String {
        let tr: Transcription = self.settings.transcription();
        let mut o = String::new();
        let _ = writeln!(o, "# Table II reproduced\n");
        let _ = writeln!(
            o,
            "Written by `shapeplan table2` (do not edit by hand; see docs/collocation.md for the \
             reading).\n"
        );
        let _ = writeln!(o, "- machine: {}", provenance.machine);
        let _ = writeln!(o, "- commit: {}", provenance.commit);
        let _ = writeln!(o, "- command: `{command}`");
        let _ = writeln!(o, "- date: {}", provenance.date);
        let _ = writeln!(
            o,
            "- problem: 2 m straight line along x in 5 s, nonic; planner dt = 0.01 s, position \
             objective, body only; collocation {} with {} points, ε = {}, |φ| ≤ 30°, {}; times are \
             the median of {} runs, one process, release build\n",
            tr.as_str(),
            self.settings.points(),
            CollocationSettings::default().epsilon(),
            self.end_condition(),
            self.runs
        );
        let _ = writeln!(
            o,
            "| system (preset, states) | collocation (s) | planner (s) | speed factor | RMSE collocation (m) | RMSE planner (m) | collocation from zeros | from the plan | from the plan (s) | RMSE from the plan (m) | paper: PROPT (s) | paper: planner (s) | paper: factor | paper: RMSE PROPT (m) | paper: RMSE planner (m) |"
        );
        let _ = writeln!(
            o,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for r in rows {
            let _ = writeln!(
                o,
                "| {} ({}, {}) | {:.4} | {:.5} | {:.0}× | {:.4} | {:.4} | {}, violation {:.1e} | {}, violation {:.1e} | {:.4} | {:.4} | {:.3} | {:.3} | {:.0}× | {:.4} | {:.4} |",
                r.system.name,
                r.preset,
                r.states,
                r.zero_s,
                r.plan_s,
                r.zero_s / r.plan_s,
                r.zero.rmse_world,
                r.plan.rmse_world,
                solved(&r.zero),
                r.zero.violation,
                solved(&r.seeded),
                r.seeded.violation,
                r.seeded_s,
                r.seeded.rmse_world,
                r.paper[0],
                r.paper[1],
                r.paper[2],
                r.paper[3],
                r.paper[4]
            );
        }
        let _ = writeln!(
            o,
            "\nSpeed factor = collocation time (from zeros) / planner time, as in the paper. RMSE is \
             of the world position: the planner's over its 501 samples, the collocation's over its \
             points. \"From the plan\" starts the collocation at the planner's states (the plan's \
             own time is not included)."
        );
        o
    }
}

fn solved(s: &Solution) -> String {
    format!("{} ({} it)", s.status.as_str(), s.iterations)
}

fn sol_json(s: &Solution, time_s: f64) -> Value {
    json!({
        "status": s.status.as_str(), "iterations": s.iterations, "time_s": time_s,
        "objective": s.objective, "tracking": s.tracking, "violation": s.violation,
        "kkt": s.kkt, "rmse_world": s.rmse_world, "peak_lean_deg": s.peak_lean_deg,
    })
}
