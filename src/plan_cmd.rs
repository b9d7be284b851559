//! `shapeplan plan` and `shapeplan validate`: the shape trajectory planner from the command
//! line, and the checks of a scenario document.

use crate::animate_cmd;
use crate::cli;
use anyhow::{Context, Result};
use clap::ArgMatches;
use shapeplan_planner::Method;
use shapeplan_report::{plan as report, write_files};
use shapeplan_scenario::{Cmd, Document, Scenario, check_uses};
use shapeplan_view::Motion;
use std::path::PathBuf;

/// A page title for a run: its scenario's name (a file's stem), else `plan`.
pub fn title(s: &Scenario) -> String {
    let file = s.file();
    if file.is_empty() {
        return "plan".into();
    }
    std::path::Path::new(file)
        .file_stem()
        .map_or("plan".into(), |s| s.to_string_lossy().into_owned())
}

/// Runs `shapeplan validate NAME|FILE`: everything the commands the document is for would
/// check of it, short of running them. Every document is checked as `plan` checks it (the
/// system, preset and parameters, the trajectory, contributions, constraints, every setting,
/// and the planner's preparation, linear region and constrained sets, by planning with K⁰
/// only); a document with a command's own table (`[collocation]`, `[simulation]`,
/// `[montecarlo]`, `[sweep]`, `[table2]`) is also checked as that command checks it, what it
/// does not use of the document included.
pub fn validate(text: &str, limits: &shapeplan_problem::Limits) -> Result<()> {
    let s = Document::scenario_named(text, limits)?.scenario()?;
    check_uses(&s, Cmd::Plan)?;
    let has = |table: &str| s.document().has(table);
    for (table, cmd) in [
        ("collocation", Cmd::Collocate),
        ("simulation", Cmd::Simulate),
        ("montecarlo", Cmd::Montecarlo),
        ("sweep", Cmd::Sweep),
        ("table2", Cmd::Table2),
    ] {
        if has(table) {
            check_uses(&s, cmd)?;
        }
    }
    let mut problem = s.problem()?;
    // Every cap the runs check (collocation points, simulation steps, replans), short of
    // running them.
    shapeplan_problem::limits::check_problem(&problem)?;
    if has("montecarlo") {
        s.study()?;
    }
    if has("sweep") {
        s.sweep()?;
    }
    if has("table2") {
        s.table2()?;
    }
    problem.planner = std::mem::take(&mut problem.planner).with_method(Method::K0Only);
    let planned = problem
        .plan()
        .with_context(|| format!("{text}: the planner refuses the scenario"))?;
    let plan = &planned.plan;
    outln!(
        "{text}: ok (system {}, {:.3} s trajectory, {} constrained shape(s), K0 plan RMSE {:.4} m{})",
        planned.system.name,
        planned.desired.duration(),
        planned.request.constraints().len(),
        plan.rmse_world,
        if plan.feasible {
            String::new()
        } else {
            format!("; K0 plan physically absurd: {}", plan.warnings.join("; "))
        }
    )?;
    for w in &plan.warnings {
        outln!("warning: {w}")?;
    }
    Ok(())
}

/// Runs `shapeplan plan`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let s = cli::scenario(Cmd::Plan, m)?;
    let problem = s.problem()?;
    let (plot, animate) = (problem.output.plot, problem.output.animate);
    // Figures need a folder: the document's (`--out` or `[output] dir`), else `out/`.
    let out = problem
        .output
        .dir
        .clone()
        .or_else(|| (plot || animate).then(|| PathBuf::from("out")));
    // The folder is checked before the plan is made (docs/reliability.md, "Outputs").
    if let Some(dir) = &out {
        shapeplan_report::atomic::check_output(dir, &report::NAMES)?;
    }
    let planned = problem.plan()?;
    let (plan, sys) = (&planned.plan, &planned.system);
    let mut figures = Vec::new();
    let mut page = None;
    if let Some(dir) = &out {
        let mut files = report::files(&planned, plot)?;
        if animate {
            let title = title(&s);
            files.push(animate_cmd::page(Motion::from_planned(&planned, &title))?);
        }
        // Files by their names, not their places in the list.
        for (f, path) in files.iter().zip(write_files(dir, &files)?) {
            match f.name.as_str() {
                report::CSV | report::JSON => {}
                shapeplan_view::FILE_NAME => page = Some(path),
                _ => figures.push(path),
            }
        }
    }
    if cli::json(m) {
        outln!("{}", serde_json::to_string_pretty(&report::json(&planned))?)?;
        return Ok(());
    }
    outln!(
        "system {} (preset {}), {} samples, dt = {} s",
        sys.name,
        sys.preset,
        plan.t.len(),
        planned.request.dt()
    )?;
    outln!("status      {}", report::status_line(plan))?;
    outln!("iterations  {}", plan.iterations)?;
    outln!(
        "J           {:.6e} (from {:.6e} at K0; {:?} objective)",
        plan.j,
        plan.j_history[0],
        plan.objective
    )?;
    outln!("RMSE world  {:.4} m", plan.rmse_world)?;
    outln!("RMSE r_w·θ  {:.4} m", plan.rmse_theta)?;
    outln!("time        {:.3} ms", plan.wall_time.as_secs_f64() * 1e3)?;
    let peaks: Vec<String> = sys
        .shapes()
        .iter()
        .zip(&plan.peak_shape)
        .zip(&plan.shape_bound_deg)
        .map(|((n, p), b)| crate::output::peak_of(n, p.to_degrees(), *b))
        .collect();
    outln!(
        "peak shape  {} (each against its linear-region bound)",
        peaks.join(", ")
    )?;
    for w in &plan.warnings {
        outln!("warning     {w}")?;
    }
    if let Some(dir) = &out {
        outln!(
            "wrote       {}/plan.csv, {}/plan.json",
            dir.display(),
            dir.display()
        )?;
    }
    for f in &figures {
        outln!("figure      {}", f.display())?;
    }
    if let Some(f) = &page {
        outln!("animation   {}", f.display())?;
    }
    Ok(())
}
