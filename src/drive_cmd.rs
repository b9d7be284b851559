//! `shapeplan navigate FILE --simulate`: the navigation simulated closed loop among the file's
//! moving obstacles, replanning when the predicted clearance falls below the margin
//! (docs/navigation.md, "Moving obstacles and the closed loop").

use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches};
use shapeplan_navigation::crossings::Crossings;
use shapeplan_navigation::drive_files::{
    CROSSINGS_CSV, CROSSINGS_JSON, crossings_files, crossings_summary, files, names, summary,
};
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
            .help("With --simulate or --crossings: track the plan made before the run, without replanning (avoidance.replan = false)"),
        Arg::new("crossings")
            .long("crossings")
            .value_name("N")
            .value_parser(clap::value_parser!(usize))
            .conflicts_with("simulate")
            .help("A Monte Carlo of N random crossings: a person crosses the route at a drawn point, speed, angle and time; each trial simulated closed loop; with --out writes crossings.csv and crossings.json"),
        Arg::new("appear")
            .long("appear")
            .action(ArgAction::SetTrue)
            .requires("crossings")
            .help("With --crossings: each person stands 1.5 to 3 m from the route until they set off (the robot sees them only then), instead of walking from t = 0"),
        Arg::new("seed")
            .long("seed")
            .value_name("S")
            .value_parser(clap::value_parser!(u64))
            .requires("crossings")
            .help("The seed of --crossings' draws (default 1)"),
    ]
}

/// Whether the closed loop was asked for.
pub fn wanted(m: &ArgMatches) -> bool {
    m.get_flag("simulate") || m.contains_id("crossings") || m.get_flag("no-replan")
}

/// Runs `shapeplan navigate FILE --simulate`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let path = Path::new(m.get_one::<String>("file").expect("required"));
    let out = m.get_one::<String>("out").map(PathBuf::from);
    if let Some(dir) = &out {
        let mut all = names();
        all.extend([CROSSINGS_CSV, CROSSINGS_JSON]);
        shapeplan_report::atomic::check_output(dir, &all)?;
    }
    let limits = crate::cli::limits(m)?;
    let (nav, map) = load(path, &limits)?;
    let name = path.display().to_string();
    let movers = movers(&nav.movers, &name)?;
    let mut avoid = nav.avoidance.clone();
    if m.get_flag("no-replan") {
        avoid.replan = false;
    }
    if let Some(&trials) = m.get_one::<usize>("crossings") {
        let seed = m.get_one::<u64>("seed").copied().unwrap_or(1);
        let mut c = Crossings::new(trials, seed);
        if m.get_flag("appear") {
            c.appear_m = Some(shapeplan_navigation::crossings::APPEAR_M);
        }
        return crossings(m, &nav, &map, &avoid, c, &name, out.as_deref());
    }
    if !m.get_flag("simulate") {
        anyhow::bail!("--no-replan needs --simulate or --crossings");
    }
    let d = drive(
        &problem(&nav, &name, &limits)?,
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

/// `--crossings N`: the Monte Carlo of random crossings, its summary printed and, with `--out`,
/// its files written. The file's own movers are not used (each trial has its person).
fn crossings(
    m: &ArgMatches,
    nav: &shapeplan_navigation::NavFile,
    map: &shapeplan_navigation::Map,
    avoid: &shapeplan_navigation::Avoidance,
    c: Crossings,
    name: &str,
    out: Option<&Path>,
) -> Result<()> {
    let seed = c.seed;
    let s = shapeplan_navigation::crossings::crossings(
        &problem(nav, name, &crate::cli::limits(m)?)?,
        map,
        &nav.navigation,
        avoid,
        &c,
        name,
    )?;
    if let Some(dir) = out {
        write_files(dir, &crossings_files(&s)?)?;
    }
    let sum = crossings_summary(&s);
    if crate::cli::json(m) {
        outln!("{}", serde_json::to_string_pretty(&sum)?)?;
        return Ok(());
    }
    let d = |k: &str, f: &str| {
        let v = &sum[k][f];
        v.as_f64().map_or("-".to_string(), |x| format!("{x:.3}"))
    };
    outln!(
        "{name}: {} random crossings (seed {seed}, {}): {} succeeded ({:.1} %), {} collided ({} shown unavoidable), {} not at the goal",
        s.trials.len(),
        if s.replan {
            "replanning"
        } else {
            "no replanning"
        },
        s.successes(),
        100.0 * s.successes() as f64 / s.trials.len() as f64,
        s.collisions(),
        s.unavoidable(),
        sum["not_reached"],
    )?;
    outln!(
        "least clearance (m): min {} p5 {} median {} max {}; time to goal (s): min {} median {} p95 {} max {} (planned {:.2}); replans per trial: median {} max {}; replan time (s): median {} max {}",
        d("min_clearance_m", "min"),
        d("min_clearance_m", "p5"),
        d("min_clearance_m", "median"),
        d("min_clearance_m", "max"),
        d("time_to_goal_s", "min"),
        d("time_to_goal_s", "median"),
        d("time_to_goal_s", "p95"),
        d("time_to_goal_s", "max"),
        s.navigated.planned.desired.duration(),
        d("replans", "median"),
        d("replans", "max"),
        d("replan_time_s", "median"),
        d("replan_time_s", "max"),
    )?;
    if let Some(dir) = out {
        outln!("wrote {}", dir.display())?;
    }
    Ok(())
}
