//! A navigation scenario under `simulate` and `montecarlo` (docs/navigation.md, "Navigation
//! scenarios"): a document with `[map]` and `[navigation]` is navigated first, and the
//! navigation's desired trajectory becomes the run's problem's.

use anyhow::Result;
use serde_json::{Value, json};
use shapeplan_navigation::scenario::{navigate_into, simulated_clearance};
use shapeplan_navigation::{Map, Navigated};
use shapeplan_problem::{Problem, Simulated};
use shapeplan_report::File;
use shapeplan_scenario::Scenario;
use std::path::Path;

/// A navigation scenario's map and navigation.
pub type Nav = (Map, Navigated);

/// Navigates `s`'s `[map]` and `[navigation]`, if it has them, with `problem`'s system and
/// settings, and makes the navigation's desired trajectory `problem`'s. A ROS map the `[map]`
/// names is read relative to the document's folder.
pub fn apply(s: &Scenario, problem: &mut Problem) -> Result<Option<Nav>> {
    let Some(text) = s.navigation_text() else {
        return Ok(None);
    };
    let file = s.file();
    let base = Path::new(file).parent().unwrap_or(Path::new("."));
    navigate_into(problem, &text, file, base)
        .map(Some)
        .map_err(|e| match s.placed(&e.to_string()) {
            Some(placed) => placed.into(),
            None => e.into(),
        })
}

/// What a simulation of a navigation reports of it, for summary.json's `navigation`: the
/// route, the margin, the planned and the simulated footprint's least clearance to the map.
pub fn summary(nav: &Nav, problem: &Problem, sim: &Simulated) -> Result<Value> {
    let (map, n) = nav;
    let simulated = simulated_clearance(problem, map, &sim.signals.q)?;
    let least = simulated.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(json!({
        "route": n.route.points,
        "margin_m": n.margin,
        "scale": n.scale,
        "planned_min_clearance_m": n.min_clearance(),
        "simulated_min_clearance_m": least,
        "repair": shapeplan_navigation::files::summary(n)["repair"],
    }))
}

/// The navigation's files beside a simulation's: `navigation.json`, the figure and the map
/// for the animated view (`map.svg`, `map.json`).
pub fn files(nav: &Nav) -> Result<Vec<File>> {
    let (map, n) = nav;
    let mut out = shapeplan_navigation::figure::files(n, map)?;
    out.push(File::json(
        shapeplan_navigation::files::SUMMARY,
        &shapeplan_navigation::files::summary(n),
    )?);
    Ok(out)
}
