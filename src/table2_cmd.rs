//! `shapeplan table2`: Table II of the paper reproduced side by side, the shape planner against
//! our direct-collocation baseline on the four systems, in one process (`shapeplan-paper`).

use crate::cli;
use crate::progress::Progress;
use anyhow::{Context, Result};
use clap::ArgMatches;
use shapeplan_paper::table2::Table2;
use shapeplan_scenario::Cmd;

/// Runs `shapeplan table2`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let json = cli::json(m);
    let settings = cli::scenario(Cmd::Table2, m)?.table2()?;
    // The output is checked before the eight solves (issue 22: outputs are checked before any
    // work), with the same folder and name the write below uses.
    let target = match &settings.out {
        Some(out) => {
            let dir = out
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(std::path::Path::new("."))
                .to_path_buf();
            let name = out
                .file_name()
                .with_context(|| format!("--out {}: not a file name", out.display()))?
                .to_string_lossy()
                .into_owned();
            shapeplan_report::atomic::check_output(&dir, &[&name])?;
            Some((out, dir, name))
        }
        None => None,
    };
    let table = Table2 {
        runs: settings.runs,
        settings: settings.collocation,
    };
    // Two collocation solves per system (from zeros, from the plan).
    let progress = Progress::new("table2", "solves", 8, json);
    let rows = table.run(&mut (), &mut |what| progress.tick(false, Some(what)))?;
    progress.finish();
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    if json {
        outln!("{}", serde_json::to_string_pretty(&table.json(&rows))?)?;
    } else {
        out!("{}", table.text(&rows))?;
    }
    if let Some((out, dir, name)) = target {
        let md = table.markdown(&rows, &crate::provenance::gather(out), &command);
        // Through the one atomic writer: the folder is the file's parent (`.` when none).
        shapeplan_report::write_files(&dir, &[shapeplan_report::File::new(name, md)])?;
        if !json {
            outln!("wrote {}", out.display())?;
        }
    }
    Ok(())
}
