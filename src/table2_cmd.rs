//! `shapeplan table2`: Table II of the paper reproduced side by side, the shape planner against
//! our direct-collocation baseline on the four systems, in one process (`shapeplan-paper`).

use anyhow::{Context, Result, bail};
use shapeplan_collocation::{Settings, Transcription};
use shapeplan_paper::table2::Table2;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `shapeplan table2`.
#[derive(clap::Args)]
pub struct Table2Args {
    /// Timed runs per solver and system; the median is reported. Default 3.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Collocation points. Default 101 (the paper's).
    #[arg(long, default_value_t = 101)]
    points: usize,
    /// `trapezoidal` (default) or `hermite-simpson`.
    #[arg(long, default_value = "trapezoidal")]
    transcription: String,
    /// Where to write the Markdown table.
    #[arg(long, default_value = "docs/results/table2.md")]
    out: PathBuf,
    /// Also require rest at the end of the path in the collocation problem (`q̇(T) = 0`, shapes
    /// upright, `p(T) = p^d(T)`), as the planner's plans end. Default: free end, as Table II.
    #[arg(long)]
    rest_at_end: bool,
    /// Do not write the Markdown file.
    #[arg(long)]
    no_write: bool,
    /// Print JSON instead of the table (no progress on stderr).
    #[arg(long)]
    json: bool,
}

/// Runs `shapeplan table2`.
pub fn run(a: &Table2Args) -> Result<()> {
    let transcription = match a.transcription.as_str() {
        "trapezoidal" => Transcription::Trapezoidal,
        "hermite-simpson" => Transcription::HermiteSimpson,
        t => bail!("--transcription: unknown `{t}`; allowed: trapezoidal, hermite-simpson"),
    };
    let progress = !a.json && std::io::stderr().is_terminal();
    let table = Table2 {
        runs: a.runs,
        settings: Settings::default()
            .with_points(a.points)?
            .with_transcription(transcription)
            .with_rest_at_end(a.rest_at_end),
    };
    let rows = table.run(progress, &mut |what| {
        if progress {
            note!("{what}");
        }
    })?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&table.json(&rows))?)?;
    } else {
        out!("{}", table.text(&rows))?;
    }
    if !a.no_write {
        let md = table.markdown(&rows, &a.out, &command);
        // Through the one atomic writer: the folder is the file's parent (`.` when none).
        let dir = a
            .out
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        let name = a
            .out
            .file_name()
            .with_context(|| format!("--out {}: not a file name", a.out.display()))?;
        shapeplan_report::write_files(
            dir,
            &[shapeplan_report::File::new(name.to_string_lossy(), md)],
        )?;
        if !a.json {
            outln!("wrote {}", a.out.display())?;
        }
    }
    Ok(())
}
