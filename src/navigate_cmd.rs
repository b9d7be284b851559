//! `shapeplan navigate FILE`: a route on a map, the desired trajectory along it and the
//! fastest timing whose planned footprint clears the map (docs/navigation.md).

use anyhow::{Context, Result};
use clap::ArgMatches;
use shapeplan_navigation::{Navigated, load, navigate};
use shapeplan_problem::{Problem, SystemChoice, registry};
use shapeplan_report::csv::Writer;
use shapeplan_report::{File, plan as report, write_files};
use std::path::{Path, PathBuf};

/// The route's vertices.
pub const ROUTE: &str = "route.csv";
/// The planned footprint's clearance at every plan sample.
pub const CLEARANCE: &str = "clearance.csv";
/// The summary: route, timing, every timing tried.
pub const SUMMARY: &str = "navigation.json";

/// The files of a navigation: the plan's, the route, the clearance along time, the summary.
pub fn files(n: &Navigated) -> Result<Vec<File>> {
    let mut out = report::files(&n.planned, false)?;
    let mut route = Writer::new(["x_m", "y_m"]);
    for p in &n.route.points {
        route.row(p);
    }
    out.push(File::new(ROUTE, route.finish()));
    let plan = &n.planned.plan;
    let mut clear = Writer::new(["t_s", "x_m", "y_m", "clearance_m"]).reserve(plan.t.len(), 40);
    for (k, c) in n.clearance.iter().enumerate() {
        clear.row([plan.t[k], plan.world[(k, 0)], plan.world[(k, 1)], *c]);
    }
    out.push(File::new(CLEARANCE, clear.finish()));
    let tries: Vec<_> = n
        .tries
        .iter()
        .map(|t| {
            serde_json::json!({
                "scale": t.scale,
                "duration_s": t.duration,
                "holds": t.verdict.holds(),
                "verdict": t.verdict.to_string(),
            })
        })
        .collect();
    let summary = serde_json::json!({
        "system": n.planned.system.name,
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
    });
    out.push(File::json(SUMMARY, &summary)?);
    Ok(out)
}

/// Runs `shapeplan navigate`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let path = Path::new(m.get_one::<String>("file").expect("required"));
    let out = m.get_one::<String>("out").map(PathBuf::from);
    if let Some(dir) = &out {
        let mut names = report::NAMES.to_vec();
        names.extend([ROUTE, CLEARANCE, SUMMARY]);
        shapeplan_report::atomic::check_output(dir, &names)?;
    }
    let (nav, map) = load(path)?;
    let name = path.display().to_string();
    let system = match nav.system.as_deref() {
        Some(s) => registry::find(s).with_context(|| format!("{name}: system"))?,
        None => registry::DEFAULT,
    };
    let problem = Problem {
        system: SystemChoice::new(system),
        ..Problem::default()
    };
    let n = navigate(&problem, &map, &nav.navigation, &name)?;
    if let Some(dir) = &out {
        write_files(dir, &files(&n)?)?;
    }
    if crate::cli::json(m) {
        let summary = files(&n)?.pop().expect("the summary is last");
        outln!("{}", summary.contents)?;
        return Ok(());
    }
    outln!(
        "{}: route of {} legs, {:.3} m (clearance {:.3} m kept: footprint {:.3} m + margin {:.3} m + the map's slack {:.3} m; {} cells searched)",
        n.planned.system.name,
        n.route.points.len() - 1,
        n.route.length(),
        n.route.inflation,
        n.radius,
        n.margin,
        n.route.inflation - n.radius - n.margin,
        n.route.expanded
    )?;
    outln!(
        "timing: {:.3} s ({:.3} × the linear region's {:.3} m/s²), {} timings tried; planned footprint clears by {:.3} m; RMSE {:.4} m",
        n.planned.desired.duration(),
        n.scale,
        n.acceleration,
        n.tries.len(),
        n.min_clearance(),
        n.planned.plan.rmse_world
    )?;
    if let Some(dir) = &out {
        outln!("wrote {}", dir.display())?;
    }
    Ok(())
}
