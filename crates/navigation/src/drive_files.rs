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
