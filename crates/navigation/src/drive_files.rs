//! A simulated navigation's output files (`shapeplan navigate FILE --simulate --out DIR`):
//! the navigation's own ([`crate::files`]), the run's signals and charts
//! ([`shapeplan_report::simulation`]), the simulated footprint's clearance along the run
//! ([`SIM_CLEARANCE`]) and the run's summary ([`SIM_SUMMARY`], [`summary`], what `--json`
//! prints with `--simulate`).

use crate::drive::Driven;
use serde_json::{Value, json};
use shapeplan_report::csv::Writer;
use shapeplan_report::{File, ReportError, simulation};

/// The simulated footprint's clearance at every control tick.
pub const SIM_CLEARANCE: &str = "sim_clearance.csv";
/// The run's summary: clearance, collisions, time to goal, replans.
pub const SIM_SUMMARY: &str = "drive.json";
/// The simulation's files ([`simulation::files`]).
pub const SIM_NAMES: [&str; 5] = [
    "signals.csv",
    "position.svg",
    "shapes.svg",
    "compensation.svg",
    "tracking.svg",
];

/// Every name a simulated navigation may write.
pub fn names() -> Vec<&'static str> {
    let mut names = crate::files::names();
    names.extend(SIM_NAMES);
    names.extend([SIM_CLEARANCE, SIM_SUMMARY]);
    names
}

/// The run's summary: how it ended, the least clearance of the simulated footprint (to the
/// static map, to the movers, both), whether it collided, the time to the goal and every
/// replan; `navigation` is the plan's summary ([`crate::files::summary`]).
pub fn summary(d: &Driven) -> Value {
    let finite = |x: f64| if x.is_finite() { Some(x) } else { None };
    let replans: Vec<_> = d
        .replans
        .iter()
        .map(|r| {
            json!({
                "t_s": r.t,
                "predicted_clearance_m": r.predicted,
                "wait_s": r.wait,
                "dodge_m": r.dodge,
                "aside_m": r.aside,
                "reroute": r.reroute,
                "swerve": r.swerve,
                "clearance_m": r.clearance,
                "plans": r.plans,
                "time_s": r.time_s,
            })
        })
        .collect();
    let mut times: Vec<f64> = d.replans.iter().map(|r| r.time_s).collect();
    times.sort_by(f64::total_cmp);
    let q = |p: f64| shapeplan_core::numeric::quantile_of(&times, p);
    json!({
        "navigation": crate::files::summary(&d.navigated),
        "status": d.simulated.status.as_str(),
        "succeeded": d.succeeded(),
        "collided": d.collided(),
        "margin_m": d.margin,
        "min_clearance_m": finite(d.min_clearance()),
        "min_static_clearance_m": finite(d.min_static_clearance()),
        "min_mover_clearance_m": finite(d.min_mover_clearance()),
        "time_to_goal_s": d.time_to_goal,
        "planned_duration_s": d.navigated.planned.desired.duration(),
        "replans": d.replans.len(),
        "failed_replans": d.failed_replans(),
        "replan_time_median_s": q(0.5),
        "replan_time_max_s": q(1.0),
        "replan_log": replans,
    })
}

/// The files of a simulated navigation: the navigation's, the run's signals and charts, the
/// clearance along the run, the summary (last).
pub fn files(d: &Driven, name: &str) -> Result<Vec<File>, ReportError> {
    let mut out = crate::files::files(&d.navigated)?;
    out.extend(simulation::files(&d.simulated, name, 1)?);
    let g = &d.simulated.signals;
    let mut csv = Writer::new([
        "t_s",
        "x_m",
        "y_m",
        "static_clearance_m",
        "mover_clearance_m",
        "clearance_m",
    ])
    .reserve(g.t.len(), 60);
    for k in 0..g.t.len() {
        let (s, m) = (d.static_clearance[k], d.mover_clearance[k]);
        // Without movers their clearance is infinite: written as empty.
        let cell = |x: f64| {
            if x.is_finite() {
                format!("{x}")
            } else {
                String::new()
            }
        };
        csv.row([
            format!("{}", g.t[k]),
            format!("{}", g.world[(k, 0)]),
            format!("{}", g.world[(k, 1.min(g.world.ncols() - 1))]),
            cell(s),
            cell(m),
            cell(s.min(m)),
        ]);
    }
    out.push(File::new(SIM_CLEARANCE, csv.finish()));
    out.push(File::json(SIM_SUMMARY, &summary(d))?);
    Ok(out)
}

/// A crossings study's per-trial table.
pub const CROSSINGS_CSV: &str = "crossings.csv";
/// A crossings study's summary.
pub const CROSSINGS_JSON: &str = "crossings.json";

/// The summary of a crossings study ([`crate::crossings`]): its settings, success and
/// collision counts, and the distributions (min, p5, median, p95, max) of the least clearance,
/// the time to the goal and the replans' wall time.
pub fn crossings_summary(s: &crate::crossings::Study) -> Value {
    let dist = |mut v: Vec<f64>| {
        v.retain(|x| x.is_finite());
        let q = |p: f64| shapeplan_core::numeric::quantile_of(&v, p);
        json!({ "n": v.len(), "min": q(0.0), "p5": q(0.05), "median": q(0.5), "p95": q(0.95), "max": q(1.0) })
    };
    let c = &s.settings;
    let n = s.trials.len();
    json!({
        "trials": n,
        "seed": c.seed,
        "replan": s.replan,
        "radius_m": c.radius,
        "speed_m_s": c.speed,
        "angle_deg": c.angle_deg,
        "at": c.at,
        "offset_s": c.offset_s,
        "appear_m": c.appear_m,
        "planned_duration_s": s.navigated.planned.desired.duration(),
        "successes": s.successes(),
        "success_rate": s.successes() as f64 / n.max(1) as f64,
        "collisions": s.collisions(),
        "unavoidable_collisions": s.unavoidable(),
        "falls": s.trials.iter().filter(|t| t.status != "completed").count(),
        "not_reached": s.trials.iter().filter(|t| t.time_to_goal.is_none()).count(),
        "min_clearance_m": dist(s.trials.iter().map(|t| t.min_clearance).collect()),
        "min_person_clearance_m": dist(s.trials.iter().map(|t| t.min_mover_clearance).collect()),
        "time_to_goal_s": dist(s.trials.iter().filter_map(|t| t.time_to_goal).collect()),
        "replans": dist(s.trials.iter().map(|t| t.replans as f64).collect()),
        "failed_replans": s.trials.iter().map(|t| t.failed_replans).sum::<usize>(),
        "replan_time_s": dist(s.trials.iter().flat_map(|t| t.replan_times_s.iter().copied()).collect()),
    })
}

/// A crossings study's files: the per-trial table and the summary.
pub fn crossings_files(s: &crate::crossings::Study) -> Result<Vec<File>, ReportError> {
    let mut csv = Writer::new([
        "trial",
        "at",
        "speed_m_s",
        "angle_deg",
        "side",
        "offset_s",
        "appear_m",
        "succeeded",
        "collided",
        "min_clearance_m",
        "min_person_clearance_m",
        "time_to_goal_s",
        "replans",
        "failed_replans",
        "status",
        "unavoidable",
        "warning_s",
    ]);
    for t in &s.trials {
        let d = &t.draw;
        csv.row([
            t.index.to_string(),
            d.at.to_string(),
            d.speed.to_string(),
            d.angle_deg.to_string(),
            d.side.to_string(),
            d.offset_s.to_string(),
            d.appear_m.map_or(String::new(), |x| x.to_string()),
            t.succeeded.to_string(),
            t.collided.to_string(),
            t.min_clearance.to_string(),
            t.min_mover_clearance.to_string(),
            t.time_to_goal.map_or(String::new(), |x| x.to_string()),
            t.replans.to_string(),
            t.failed_replans.to_string(),
            t.status.clone(),
            t.unavoidable.map_or(String::new(), |x| x.to_string()),
            t.warning_s.map_or(String::new(), |x| x.to_string()),
        ]);
    }
    Ok(vec![
        File::new(CROSSINGS_CSV, csv.finish()),
        File::json(CROSSINGS_JSON, &crossings_summary(s))?,
    ])
}
