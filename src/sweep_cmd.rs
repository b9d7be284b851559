//! `shapeplan sweep`: plans over a grid of one or two settings, in parallel, into a CSV table
//! and a figure (the `shapeplan-sweep` crate, docs/sweeps.md).

use crate::cli;
use crate::progress::Progress;
use anyhow::Result;
use clap::ArgMatches;
use shapeplan_scenario::Cmd;
use std::path::PathBuf;

/// Runs `shapeplan sweep`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let json = cli::json(m);
    // Every check before anything is planned, so a wrong flag is one error rather than a
    // table of them.
    let s = cli::scenario(Cmd::Sweep, m)?;
    let sweep = s.sweep()?;
    let dir = s
        .spec
        .output
        .dir
        .clone()
        .unwrap_or_else(|| PathBuf::from("out"));
    // The output folder is checked before the first plan (issue 22), not after the grid.
    shapeplan_report::atomic::check_output(&dir, &["sweep.csv", "sweep.svg"])?;
    let progress = Progress::new("sweep", "plans", sweep.grid.len(), json).counting_failures();
    let rows = sweep.run(&|row| progress.tick(row.status == "error", None));
    progress.finish();
    let csv = dir.join("sweep.csv");
    let svg = dir.join("sweep.svg");
    // One set, replaced atomically (shapeplan_report::write_files); a sweep without a
    // figure removes no older sweep.svg, as before.
    let files = sweep.files(&rows)?;
    let figure = files.len() > 1;
    shapeplan_report::write_files(&dir, &files)?;
    let failed = rows.iter().filter(|r| r.status == "error").count();
    if json {
        outln!("{}", serde_json::to_string_pretty(&sweep.json(&rows))?)?;
        return all_planned(failed, rows.len(), &csv);
    }
    let axes = &sweep.axes;
    let names: Vec<&str> = axes.iter().map(|a| a.setting.name()).collect();
    outln!(
        "{:<28} {:<14} {:>10} {:>10} {:>9} {:>8}",
        names.join(" × "),
        "status",
        "RMSE (cm)",
        "lean (°)",
        "feasible",
        "time (ms)"
    )?;
    for r in &rows {
        outln!(
            "{:<28} {:<14} {:>10} {:>10} {:>9} {:>8}",
            r.settings.join(" × "),
            // "converged" is the optimiser's word; an infeasible result says so here too.
            if r.feasible == Some(false) {
                format!("{} (absurd)", r.status)
            } else {
                r.status.clone()
            },
            r.rmse_world
                .map_or_else(String::new, |e| format!("{:.2}", e * 100.0)),
            r.peak_lean_deg
                .map_or_else(String::new, |p| format!("{p:.2}")),
            r.feasible.map_or_else(String::new, |f| f.to_string()),
            r.wall_time_s
                .map_or_else(String::new, |t| format!("{:.1}", t * 1e3)),
        )?;
        if !r.error.is_empty() {
            outln!("    error: {}", r.error)?;
        }
    }
    outln!("wrote {}", csv.display())?;
    if figure {
        outln!("figure {}", svg.display())?;
    } else {
        outln!("no figure: no numeric setting varied, or no grid point planned")?;
    }
    all_planned(failed, rows.len(), &csv)
}

/// A sweep with failed grid points is a failed run (exit 1), its CSV written all the same.
fn all_planned(failed: usize, total: usize, csv: &std::path::Path) -> Result<()> {
    if failed > 0 {
        anyhow::bail!(
            "sweep: {failed} of {total} grid points failed (their errors are in {})",
            csv.display()
        );
    }
    Ok(())
}
