//! A navigation's output files, for every front end (`shapeplan navigate --out`,
//! `shapeplan.navigate(..., out=)`): the plan's files ([`shapeplan_report::plan`]), the route
//! ([`ROUTE`]), the planned footprint's clearance along time ([`CLEARANCE`]) and the summary
//! ([`SUMMARY`], [`summary`], which is also what `--json` prints and Python's `to_dict()`
//! gives). Written only through [`shapeplan_report::write_files`].

use crate::navigate::Navigated;
use serde_json::{Value, json};
use shapeplan_report::csv::Writer;
use shapeplan_report::{File, ReportError, plan as report};

/// The route's vertices.
pub const ROUTE: &str = "route.csv";
/// The planned footprint's clearance at every plan sample.
pub const CLEARANCE: &str = "clearance.csv";
/// The summary: route, timing, every timing tried.
pub const SUMMARY: &str = "navigation.json";

/// Every name a navigation may write, for [`shapeplan_report::atomic::check_output`] before
/// the work.
pub fn names() -> Vec<&'static str> {
    let mut names = report::NAMES.to_vec();
    names.extend([ROUTE, CLEARANCE, SUMMARY]);
    names.extend([crate::figure::FIGURE, crate::figure::MAP]);
    names
}

/// [`files`] and the map's: the figure ([`crate::figure::FIGURE`], `map.svg`) and the
/// obstacles for the animated view ([`crate::figure::MAP`], `map.json`), before the summary.
pub fn with_map(
    n: &Navigated,
    map: &crate::map::Map,
) -> Result<Vec<File>, crate::figure::FigureError> {
    let mut out = files(n)?;
    let summary = out.pop();
    out.extend(crate::figure::files(n, map)?);
    out.extend(summary);
    Ok(out)
}

/// The summary document (navigation.json): the system, the task (`task`: goto or surveillance,
/// start, goal, waypoints, loops), the route, the clearance kept and its
/// parts, the timing found, the least clearance, every timing tried with its verdict, and
/// the repair (`repair`: whether the timing was set by the planned footprint touching, where,
/// and every re-route tried with the regions it kept clearer and what came of it).
pub fn summary(n: &Navigated) -> Value {
    let tries: Vec<_> = n
        .tries
        .iter()
        .map(|t| {
            json!({
                "scale": t.scale,
                "duration_s": t.duration,
                "holds": t.verdict.holds(),
                "verdict": t.verdict.to_string(),
            })
        })
        .collect();
    let touch = |t: &crate::navigate::Touch| {
        json!({
            "t_s": t.t,
            "planned": t.planned,
            "desired": t.desired,
            "clearance_m": t.clearance,
            "ground_clearance_m": t.ground_clearance,
            "part": if t.by_body() { "body" } else { "ground" },
        })
    };
    let reroutes: Vec<_> = n
        .repair
        .reroutes
        .iter()
        .map(|r| {
            json!({
                "tighten": r.tighten.iter().map(|t| json!({
                    "at": t.at,
                    "radius_m": t.radius,
                    "extra_m": t.extra,
                })).collect::<Vec<_>>(),
                "outcome": r.outcome,
                "duration_s": r.duration,
                "used": r.used,
            })
        })
        .collect();
    let repair = json!({
        "retimed": n.repair.retimed.is_some(),
        "touch": n.repair.retimed.as_ref().map(touch),
        "first_duration_s": n.repair.first_duration,
        "rerouted": n.repair.rerouted(),
        "reroutes": reroutes,
    });
    let task = &n.navigation;
    let task = json!({
        "task": task.task.to_string(),
        "start": task.start,
        "goal": task.goal,
        "waypoints": task.waypoints,
        "loops": task.loops,
    });
    json!({
        "system": n.planned.system.name,
        "task": task,
        "route": n.route.points,
        "route_length_m": n.route.length(),
        "inflation_m": n.route.inflation,
        "footprint_radius_m": n.radius,
        "margin_m": n.margin,
        "acceleration_bound_m_s2": n.acceleration,
        "scale": n.scale,
        "duration_s": n.planned.desired.duration(),
        "min_clearance_m": n.min_clearance(),
        "tries": tries,
        "repair": repair,
    })
}

/// The files of a navigation: the plan's (no figures), the route, the clearance along time,
/// the summary (last).
pub fn files(n: &Navigated) -> Result<Vec<File>, ReportError> {
    let mut out = report::files(&n.planned, false)?;
    let mut route = Writer::new(["x_m", "y_m"]);
    for p in &n.route.points {
        route.row(p);
    }
    out.push(File::new(ROUTE, route.finish()));
    let plan = &n.planned.plan;
    let mut clear = Writer::new(["t_s", "x_m", "y_m", "clearance_m", "ground_clearance_m"])
        .reserve(plan.t.len(), 52);
    for (k, (c, g)) in n.clearance.iter().zip(&n.ground_clearance).enumerate() {
        // A system along a line (n_x = 1) is at y = 0.
        let y = if plan.world.ncols() > 1 {
            plan.world[(k, 1)]
        } else {
            0.0
        };
        clear.row([plan.t[k], plan.world[(k, 0)], y, *c, *g]);
    }
    out.push(File::new(CLEARANCE, clear.finish()));
    out.push(File::json(SUMMARY, &summary(n))?);
    Ok(out)
}
