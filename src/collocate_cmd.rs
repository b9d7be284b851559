//! `shapeplan collocate`: the direct-collocation baseline on one problem, from the same
//! document (scenario and flags) as `shapeplan plan`, with its `[collocation]` settings.

use crate::cli;
use anyhow::{Result, bail};
use clap::ArgMatches;
use shapeplan_collocation::{Iteration, Status};
use shapeplan_report::{collocation as report, write_files};
use shapeplan_scenario::Cmd;
use std::path::PathBuf;

/// Runs `shapeplan collocate`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let s = cli::scenario(Cmd::Collocate, m)?;
    let json = cli::json(m);
    let problem = s.problem()?;
    // Progress (iteration, objective, violation) on a terminal, never with --json.
    let verbose = !json && crate::output::stderr_is_terminal();
    let (plot, animate) = (problem.output.plot, problem.output.animate);
    let out_dir = problem
        .output
        .dir
        .clone()
        .or_else(|| (plot || animate).then(|| PathBuf::from("out")));
    // The folder is checked before the solve (docs/reliability.md, "Outputs").
    if let Some(dir) = &out_dir {
        shapeplan_report::atomic::check_output(dir, &report::NAMES)?;
    }
    let c = problem.collocate_observed(&mut |it: &Iteration| {
        if verbose {
            print_iteration(it)
        }
    })?;
    let (sol, sys) = (&c.solution, &c.system);
    if let Some(dir) = &out_dir {
        let mut files = report::files(&c, plot)?;
        if animate {
            let title = crate::plan_cmd::title(&s);
            files.push(crate::animate_cmd::page(
                shapeplan_view::Motion::from_collocated(
                    &c,
                    &title,
                    shapeplan_problem::registry::SYSTEMS,
                ),
            )?);
        }
        let written = write_files(dir, &files)?;
        if !json {
            // The figures and the page, by name (the table and document are printed below).
            for (f, path) in files.iter().zip(&written) {
                if f.name != report::CSV && f.name != report::JSON {
                    note!("wrote {}", path.display());
                }
            }
        }
    }
    if json {
        outln!("{}", serde_json::to_string_pretty(&report::json(&c))?)?;
    } else {
        outln!(
            "system {} (preset {}), {} points, {}, init {}",
            sys.name,
            sys.preset,
            sol.t.len(),
            sol.transcription.as_str(),
            c.init.as_str()
        )?;
        let detail = match &sol.status {
            Status::Failed(why) => format!(" ({why})"),
            _ => String::new(),
        };
        outln!("status      {}{detail}", sol.status.as_str())?;
        outln!("iterations  {}", sol.iterations)?;
        outln!(
            "objective   {:.6e} (tracking {:.6e} m²)",
            sol.objective,
            sol.tracking
        )?;
        outln!("violation   {:.3e}, KKT {:.3e}", sol.violation, sol.kkt)?;
        outln!("RMSE world  {:.4} m", sol.rmse_world)?;
        let peaks: Vec<String> = sys
            .shapes()
            .iter()
            .zip(&sol.peak_shape_deg)
            .zip(&sol.shape_bound_deg)
            .map(|((n, p), b)| crate::output::peak_of(n, *p, Some(*b)))
            .collect();
        outln!("peak shape  {} (each against its bound)", peaks.join(", "))?;
        outln!("time        {:.3} ms", sol.wall_time.as_secs_f64() * 1e3)?;
        if let Some(dir) = &out_dir {
            outln!(
                "wrote       {}/collocation.csv, {}/collocation.json",
                dir.display(),
                dir.display()
            )?;
        }
    }
    // A solve that did not succeed is reported, and is a non-zero exit for scripts.
    match sol.status {
        Status::Solved => Ok(()),
        _ => bail!("collocation ended with status {}", sol.status.as_str()),
    }
}

/// One line per accepted SQP step on stderr (`note!`: progress that cannot be shown never
/// stops the solve).
fn print_iteration(it: &Iteration) {
    note!(
        "collocation {:>3}  objective {:.6e}  violation {:.3e} (at t = {:.3} s)  kkt {:.3e}  step {:.3e}",
        it.iteration,
        it.objective,
        it.violation,
        it.worst_time,
        it.kkt,
        it.step
    );
}
