//! `shapeplan navigate FILE --simulate`: the navigation simulated closed loop among the file's
//! moving obstacles, replanning when the predicted clearance falls below the margin
//! (docs/navigation.md, "Moving obstacles and the closed loop").

use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches};
use shapeplan_navigation::drive_files::{files, names, summary};
use shapeplan_navigation::{drive, load, movers, problem};
use shapeplan_report::write_files;
use std::path::{Path, PathBuf};

/// The flags `navigate` takes for the closed loop.
pub fn args() -> Vec<Arg> {
    vec![
        Arg::new("simulate")
            .long("simulate")
            .action(ArgAction::SetTrue)
            .help("Simulate the navigation closed loop (Fig. 4) among the file's [[movers]], replanning when the predicted clearance falls below the margin ([avoidance]); with --out also writes signals.csv, the charts, sim_clearance.csv and drive.json"),
        Arg::new("no-replan")
            .long("no-replan")
            .action(ArgAction::SetTrue)
            .requires("simulate")
            .help("With --simulate: track the plan made before the run, without replanning (avoidance.replan = false)"),
    ]
}

/// Whether the closed loop was asked for.
pub fn wanted(m: &ArgMatches) -> bool {
    m.get_flag("simulate")
}

/// Runs `shapeplan navigate FILE --simulate`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let path = Path::new(m.get_one::<String>("file").expect("required"));
    let out = m.get_one::<String>("out").map(PathBuf::from);
    if let Some(dir) = &out {
        shapeplan_report::atomic::check_output(dir, &names())?;
    }
    let (nav, map) = load(path)?;
    let name = path.display().to_string();
    let movers = movers(&nav.movers, &name)?;
    let mut avoid = nav.avoidance.clone();
    if m.get_flag("no-replan") {
        avoid.replan = false;
    }
    let d = drive(
        &problem(&nav, &name)?,
        &map,
        &nav.navigation,
        &movers,
        &avoid,
        &name,
    )?;
    if let Some(dir) = &out {
        write_files(dir, &files(&d, &name)?)?;
    }
    if crate::cli::json(m) {
        outln!("{}", serde_json::to_string_pretty(&summary(&d))?)?;
        return Ok(());
    }
    let n = &d.navigated;
    outln!(
        "{}: route of {} legs, {:.3} m; planned {:.3} s, planned footprint clears the map by {:.3} m",
        n.planned.system.name,
        n.route.points.len() - 1,
        n.route.length(),
        n.planned.desired.duration(),
        n.min_clearance()
    )?;
    let goal = match d.time_to_goal {
        Some(t) => format!("goal reached at {t:.2} s"),
        None => "goal not reached".into(),
    };
    let mut times: Vec<f64> = d.replans.iter().map(|r| r.time_s * 1e3).collect();
    times.sort_by(f64::total_cmp);
    let median = shapeplan_core::numeric::quantile_of(&times, 0.5).unwrap_or(0.0);
    outln!(
        "simulated ({} movers, {}): {}, {goal}; least clearance {:.3} m (map {:.3} m, movers {}), {}; {} replans ({} found no motion, median {median:.1} ms)",
        movers.len(),
        if avoid.replan {
            "replanning"
        } else {
            "no replanning"
        },
        d.simulated.status.as_str(),
        d.min_clearance(),
        d.min_static_clearance(),
        if d.min_mover_clearance().is_finite() {
            format!("{:.3} m", d.min_mover_clearance())
        } else {
            "-".into()
        },
        if d.collided() {
            "COLLIDED"
        } else {
            "no collision"
        },
        d.replans.len(),
        d.failed_replans(),
    )?;
    if let Some(dir) = &out {
        outln!("wrote {}", dir.display())?;
    }
    Ok(())
}
