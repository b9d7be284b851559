//! `shapeplan simulate` and `shapeplan experiments`: a problem planned and simulated closed
//! loop (Fig. 4) from its document (a Section V scenario by name, a file, the flags), and the
//! Section V experiments.

use crate::cli;
use anyhow::{Result, bail};
use clap::ArgMatches;
use shapeplan_paper::experiments::Experiment;
use shapeplan_problem::{Output, Simulated};
use shapeplan_report::simulation::{self as report, Reference};
use shapeplan_report::{File, write_files};
use shapeplan_scenario::{Cmd, Document, Scenario, check_uses, named};
use shapeplan_sim::SimStatus;
use std::path::PathBuf;

/// The document's keys that describe the problem (what is planned).
const PROBLEM_KEYS: [&str; 7] = [
    "system",
    "preset",
    "set",
    "trajectory",
    "contributions",
    "constrain",
    "planner",
];

/// The first value given on top of the scenario that changes its problem, as `(key, origin)`.
fn problem_changed(s: &Scenario) -> Option<(String, String)> {
    s.document()
        .given()
        .find(|(k, _)| PROBLEM_KEYS.contains(&k.split('.').next().unwrap_or(k)))
        .map(|(k, o)| (k, o.to_string()))
}

/// The folder a run's files go to: the document's, else `out/` when figures or the page are
/// asked for.
fn folder(output: &Output) -> Option<PathBuf> {
    output
        .dir
        .clone()
        .or_else(|| (output.plot || output.animate).then(|| PathBuf::from("out")))
}

/// The phased experiment (`arms-lateral`, planned in two phases, one per arm): the paper's
/// problem, with the plant, settings and outputs the flags give (`checked` before it runs).
fn phased(
    m: &ArgMatches,
    checked: &dyn Fn(&Output) -> Result<()>,
) -> Result<(Simulated, String, Reference, Output)> {
    let mut doc = Document::new().with_limits(cli::limits(m)?);
    cli::lay_flags(Cmd::Simulate, m, &mut doc)?;
    let s = doc.scenario()?;
    check_uses(&s, Cmd::Simulate)?;
    if let Some((_, origin)) = problem_changed(&s) {
        bail!(
            "{origin}: {} is the paper's problem, planned in two phases (Sec. V-B); only its plant, settings and outputs can be given",
            named::PHASED
        );
    }
    let problem = s.problem()?;
    checked(&problem.output)?;
    let e = Experiment::parse(named::PHASED)?;
    Ok((
        e.run(&problem.simulation, &problem.limits)?,
        e.name().to_string(),
        e.paper(),
        problem.output,
    ))
}

/// Runs `shapeplan simulate`.
pub fn simulate(m: &ArgMatches) -> Result<()> {
    let json = cli::json(m);
    let given = cli::scenario_flag(m).cloned();
    // The output folder is checked before the run (docs/reliability.md, "Outputs").
    let checked = |output: &Output| -> Result<()> {
        if let Some(dir) = folder(output) {
            shapeplan_report::atomic::check_output(
                &dir,
                &[
                    "signals.csv",
                    "summary.json",
                    "navigation.json",
                    "map.svg",
                    "map.json",
                ],
            )?;
        }
        Ok(())
    };
    let mut nav = None;
    let (out, name, paper, output) = if given.as_deref() == Some(named::PHASED) {
        phased(m, &checked)?
    } else {
        let s = cli::scenario(Cmd::Simulate, m)?;
        let mut problem = s.problem()?;
        checked(&problem.output)?;
        // A navigation scenario: its route's desired trajectory is the problem's.
        nav = crate::nav_scenario::apply(&s, &mut problem)?.map(|n| (n, problem.clone()));
        // A built-in scenario keeps its name and the paper's figures while its problem is
        // the paper's.
        let (name, paper) = match given.as_deref() {
            Some(n) if !named::is_file(n) && problem_changed(&s).is_none() => {
                (n.to_string(), Experiment::parse(n)?.paper())
            }
            _ => ("custom".to_string(), Reference::NONE),
        };
        (problem.simulate()?, name, paper, problem.output)
    };
    let mut doc = report::summary(&out, &name, &paper);
    if let (Some((n, problem)), Some(o)) = (&nav, doc.as_object_mut()) {
        o.insert(
            "navigation".into(),
            crate::nav_scenario::summary(n, problem, &out)?,
        );
    }
    if let Some(dir) = &folder(&output) {
        let mut files = report::files(&out, &name, 1)?;
        if let Some((n, _)) = &nav {
            files.extend(crate::nav_scenario::files(n)?);
        }
        files.push(File::json("summary.json", &doc)?);
        if output.animate {
            files.push(crate::animate_cmd::page(
                shapeplan_view::Motion::from_simulated(
                    &out,
                    &name,
                    shapeplan_problem::registry::SYSTEMS,
                ),
            )?);
        }
        write_files(dir, &files)?;
    }
    if json {
        outln!("{}", serde_json::to_string_pretty(&doc)?)?;
    } else {
        print_summary(&out, &name, &paper)?;
    }
    // A simulation that could not run to its end is a failed run (its partial log written).
    if let SimStatus::Failed { t, reason } = &out.status {
        bail!("simulation failed at t = {t:.3} s: {reason}");
    }
    Ok(())
}

/// Runs `shapeplan experiments`.
pub fn experiments(m: &ArgMatches) -> Result<()> {
    let s = cli::scenario(Cmd::Experiments, m)?;
    let out = s
        .spec
        .output
        .dir
        .clone()
        .unwrap_or_else(|| PathBuf::from("docs/results"));
    shapeplan_report::atomic::check_output(&out, &["experiments.md"])?;
    let mut progress: Option<crate::progress::Progress> = None;
    let limits = *s.document().limits();
    let files = shapeplan_paper::report::all(
        &out.display().to_string(),
        &limits,
        &mut |_, total, what| {
            progress
                .get_or_insert_with(|| {
                    crate::progress::Progress::new("experiments", "runs", total, false)
                })
                .tick(false, Some(what));
        },
    )?;
    if let Some(p) = &progress {
        p.finish();
    }
    write_files(&out, &files)?;
    note!("wrote {}", out.join("experiments.md").display());
    Ok(())
}

fn print_summary(o: &Simulated, name: &str, paper: &Reference) -> Result<()> {
    let m = &o.metrics;
    outln!(
        "scenario {name} on {}: {}",
        o.system.name,
        if shapeplan_report::simulation::degraded(o) && o.status == SimStatus::Completed {
            "degraded (completed, but more than half of its replans failed)"
        } else {
            o.status.as_str()
        }
    )?;
    if let Some(r) = &o.rate {
        let hz = shapeplan_sim::rate_text;
        outln!(
            "  control rate {} Hz, chosen from the model: the default {} Hz is unstable (closed-loop spectral radius {:.4}; {:.6} at {} Hz)",
            hz(r.control_hz),
            hz(r.default_hz),
            r.default_radius,
            r.radius,
            hz(r.control_hz)
        )?;
    }
    if let SimStatus::Fell { t, lean_deg } = &o.status {
        outln!("  fell at t = {t:.3} s (lean {lean_deg:.1}°)")?;
    }
    if let SimStatus::Failed { t, reason } = &o.status {
        outln!("  failed at t = {t:.3} s: {reason}")?;
    }
    let paper_rmse = paper.rmse_m.map_or("—".into(), |v| format!("{v} m"));
    let line = |what: &str, t: &shapeplan_problem::simulation::Tracking| {
        format!(
            "  RMSE sim vs {what} {:.4} m, max {:.4} m, final {:.4} m",
            t.rmse, t.max, t.last
        )
    };
    outln!("{}", line("desired path", &o.vs_desired))?;
    match &o.vs_first_plan {
        // Under replanning the newest plan starts at the measured state, so the distance to
        // it stays small whatever the run does: reported for what it is, after the two that
        // tell how the run went.
        Some(first) => {
            outln!("{} (paper {paper_rmse})", line("first plan", first))?;
            outln!(
                "  RMSE sim vs newest plan (what the controllers tracked; each replan starts at the measured state) {:.4} m, max {:.4} m, final {:.4} m",
                m.rmse_world,
                m.max_error,
                m.final_error
            )?;
        }
        None => outln!(
            "  RMSE sim vs plan {:.4} m (paper {paper_rmse}), max {:.4} m, final {:.4} m",
            m.rmse_world,
            m.max_error,
            m.final_error
        )?,
    }
    outln!(
        "  peak compensation: body {:.3}°, arms {:.3}°; max lean {:.2}°; saturated {}/{} ticks",
        o.peak_body_compensation_deg(),
        o.peak_arm_compensation_deg(),
        m.max_lean_deg,
        m.saturated_ticks,
        m.ticks
    )?;
    let peaks: Vec<String> = o
        .system
        .shapes()
        .iter()
        .zip(o.peak_shape_deg())
        .zip(&o.plan.bound_deg)
        .map(|((n, p), b)| crate::output::peak_of(n, p, *b))
        .collect();
    outln!(
        "  peak shapes (simulated, each against its linear-region bound): {}",
        peaks.join(", ")
    )?;
    let torques: Vec<String> = o
        .system
        .inputs()
        .iter()
        .zip(&m.peak_torque)
        .map(|(n, t)| format!("{n} {t:.2}"))
        .collect();
    outln!("  peak torques (N·m): {}", torques.join(", "))?;
    if let Some(r) = &m.replan {
        outln!(
            "  replans {}: deadline misses {}, failures {}; plan time median {:.3} ms, p95 {:.3} ms, max {:.3} ms",
            r.replans,
            r.deadline_misses,
            r.failures,
            r.time_quantile(0.5) * 1e3,
            r.time_quantile(0.95) * 1e3,
            r.time_quantile(1.0) * 1e3
        )?;
        if r.out_of_range > 0 {
            outln!(
                "  of the failures, {} plans sent an arm beyond its bound (not executed)",
                r.out_of_range
            )?;
        }
    }
    outln!("  paper: {}", paper.note)?;
    Ok(())
}
