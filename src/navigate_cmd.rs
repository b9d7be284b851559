//! `shapeplan navigate FILE`: a route on a map, the desired trajectory along it and the
//! fastest timing whose planned footprint clears the map (docs/navigation.md).

use anyhow::Result;
use clap::ArgMatches;
use shapeplan_navigation::files::{names, with_map};
use shapeplan_navigation::{load, navigate, problem};
use shapeplan_report::write_files;
use std::path::{Path, PathBuf};

/// Runs `shapeplan navigate`.
pub fn run(m: &ArgMatches) -> Result<()> {
    if crate::drive_cmd::wanted(m) {
        return crate::drive_cmd::run(m);
    }
    let path = Path::new(m.get_one::<String>("file").expect("required"));
    let out = m.get_one::<String>("out").map(PathBuf::from);
    if let Some(dir) = &out {
        shapeplan_report::atomic::check_output(dir, &names())?;
    }
    let limits = crate::cli::limits(m)?;
    let (nav, map) = load(path, &limits)?;
    let name = path.display().to_string();
    // The file's movers are checked though a plan on the static map does not use them.
    shapeplan_navigation::movers(&nav.movers, &name)?;
    let n = navigate(
        &problem(&nav, &name, &limits)?,
        &map,
        &nav.navigation,
        &name,
    )?;
    if let Some(dir) = &out {
        write_files(dir, &with_map(&n, &map)?)?;
    }
    if crate::cli::json(m) {
        outln!(
            "{}",
            serde_json::to_string_pretty(&shapeplan_navigation::files::summary(&n))?
        )?;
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
