//! `shapeplan table2`: Table II of the paper reproduced side by side, the shape planner against
//! our direct-collocation baseline on the four systems, in one process.

use crate::{registry, seed};
use anyhow::{Context, Result, bail};
use nalgebra::Vector2;
use serde_json::json;
use shapeplan_collocation::{InitialGuess, Settings, Solution, Transcription};
use shapeplan_planner::{Plan, Request};
use shapeplan_trajectory::Trajectory;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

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

/// The paper's Table II, per row: PROPT s, planner s, speed factor, RMSE PROPT m, RMSE planner m.
const PAPER: [(&str, usize, [f64; 5]); 4] = [
    ("cart-pole", 4, [27.581, 0.482, 57.0, 0.1143, 0.0211]),
    ("planar-ballbot", 4, [20.729, 0.485, 43.0, 0.1154, 0.0391]),
    ("ballbot", 8, [27.362, 0.991, 28.0, 0.1159, 0.0478]),
    ("ballbot-arms", 16, [955.653, 13.318, 72.0, 0.1148, 0.0462]),
];

struct Row {
    system: &'static str,
    preset: &'static str,
    states: usize,
    plan: Plan,
    plan_s: f64,
    zero: Solution,
    zero_s: f64,
    seeded: Solution,
    seeded_s: f64,
    paper: [f64; 5],
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn sh(cmd: &str, args: &[&str]) -> Option<String> {
    let out = std::process::Command::new(cmd).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpu
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map(str::trim)
        .unwrap_or("unknown CPU")
        .to_string();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{model}, {cores} cores available, {}", std::env::consts::OS)
}

/// The commit, marked when tracked files other than the table itself have changed.
fn commit(out: &std::path::Path) -> String {
    let hash = sh("git", &["rev-parse", "--short", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let exclude = format!(":(exclude){}", out.display());
    let dirty = sh(
        "git",
        &[
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            ".",
            &exclude,
        ],
    )
    .is_some_and(|s| !s.is_empty());
    if dirty {
        format!("{hash} (with uncommitted changes)")
    } else {
        hash
    }
}

fn solved(s: &Solution) -> String {
    format!("{} ({} it)", s.status.as_str(), s.iterations)
}

/// Runs `shapeplan table2`.
pub fn run(a: &Table2Args) -> Result<()> {
    if a.runs == 0 {
        bail!("--runs: must be >= 1");
    }
    let transcription = match a.transcription.as_str() {
        "trapezoidal" => Transcription::Trapezoidal,
        "hermite-simpson" => Transcription::HermiteSimpson,
        t => bail!("--transcription: unknown `{t}`; allowed: trapezoidal, hermite-simpson"),
    };
    let progress = !a.json && std::io::stderr().is_terminal();
    let settings = Settings::default()
        .with_points(a.points)?
        .with_transcription(transcription)
        .with_rest_at_end(a.rest_at_end);
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0)?;
    let request = Request::default();
    let mut rows = Vec::new();
    for (name, states, paper) in PAPER {
        let e = registry::find(name)?;
        let time_runs = |f: &mut dyn FnMut() -> Result<Duration>| -> Result<f64> {
            let mut v = Vec::new();
            for _ in 0..a.runs {
                v.push(f()?.as_secs_f64());
            }
            Ok(median(v))
        };
        let plan = (e.plan)(None, &[], &line, &request).with_context(|| format!("{name}: plan"))?;
        let plan_s = time_runs(&mut || Ok((e.plan)(None, &[], &line, &request)?.wall_time))?;
        let verbose = settings.clone().with_verbose(progress);
        if progress {
            eprintln!("{name}: collocation from zeros");
        }
        let zero = (e.collocate)(None, &[], &line, &InitialGuess::Zero, &verbose)?;
        let zero_s = time_runs(&mut || {
            Ok((e.collocate)(None, &[], &line, &InitialGuess::Zero, &settings)?.wall_time)
        })?;
        let guess = seed::from_plan(&plan);
        if progress {
            eprintln!("{name}: collocation from the plan");
        }
        let seeded = (e.collocate)(None, &[], &line, &guess, &verbose)?;
        let seeded_s =
            time_runs(&mut || Ok((e.collocate)(None, &[], &line, &guess, &settings)?.wall_time))?;
        rows.push(Row {
            system: name,
            preset: e.default_preset,
            states,
            plan,
            plan_s,
            zero,
            zero_s,
            seeded,
            seeded_s,
            paper,
        });
    }
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    if a.json {
        let out: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({
                    "system": r.system, "preset": r.preset, "states": r.states,
                    "planner": {"time_s": r.plan_s, "rmse_world": r.plan.rmse_world,
                        "status": r.plan.status.as_str(), "iterations": r.plan.iterations},
                    "collocation_zero": sol_json(&r.zero, r.zero_s),
                    "collocation_seeded": sol_json(&r.seeded, r.seeded_s),
                    "speed_factor": r.zero_s / r.plan_s,
                    "paper": {"propt_s": r.paper[0], "planner_s": r.paper[1],
                        "speed_factor": r.paper[2], "rmse_propt": r.paper[3],
                        "rmse_planner": r.paper[4]},
                })
            })
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "transcription": transcription.as_str(), "points": a.points, "runs": a.runs,
                "rest_at_end": a.rest_at_end,
                "rows": out,
            }))?
        );
    } else {
        print!("{}", table(&rows, transcription, a));
    }
    if !a.no_write {
        let md = markdown(&rows, transcription, a, &command);
        if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        std::fs::write(&a.out, md).with_context(|| format!("writing {}", a.out.display()))?;
        if !a.json {
            println!("wrote {}", a.out.display());
        }
    }
    Ok(())
}

fn sol_json(s: &Solution, time_s: f64) -> serde_json::Value {
    json!({
        "status": s.status.as_str(), "iterations": s.iterations, "time_s": time_s,
        "objective": s.objective, "tracking": s.tracking, "violation": s.violation,
        "kkt": s.kkt, "rmse_world": s.rmse_world, "peak_lean_deg": s.peak_lean_deg,
    })
}

/// The collocation problem's end condition, as the table and the Markdown name it.
fn end_condition(a: &Table2Args) -> &'static str {
    if a.rest_at_end {
        "at rest at the end (`--rest-at-end`)"
    } else {
        "free end"
    }
}

fn table(rows: &[Row], tr: Transcription, a: &Table2Args) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Table II: 2 m straight line in 5 s (nonic); collocation {} with {} points, {}; median of {} runs",
        tr.as_str(),
        a.points,
        end_condition(a),
        a.runs
    );
    let _ = writeln!(
        o,
        "{:<16} {:>6} | {:>10} {:>10} {:>8} | {:>9} {:>9} | {:>12} {:>12} {:>9} | {:>9} {:>8} {:>6} {:>7} {:>7}",
        "system",
        "states",
        "colloc s",
        "planner s",
        "factor",
        "RMSE col",
        "RMSE pln",
        "zero",
        "seeded",
        "seeded s",
        "PROPT s",
        "paper s",
        "factor",
        "R PROPT",
        "R plan"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:<16} {:>6} | {:>10.4} {:>10.5} {:>7.0}x | {:>9.4} {:>9.4} | {:>12} {:>12} {:>9.4} | {:>9.3} {:>8.3} {:>5.0}x {:>7.4} {:>7.4}",
            r.system,
            r.states,
            r.zero_s,
            r.plan_s,
            r.zero_s / r.plan_s,
            r.zero.rmse_world,
            r.plan.rmse_world,
            solved(&r.zero),
            solved(&r.seeded),
            r.seeded_s,
            r.paper[0],
            r.paper[1],
            r.paper[2],
            r.paper[3],
            r.paper[4]
        );
    }
    o
}

fn markdown(rows: &[Row], tr: Transcription, a: &Table2Args, command: &str) -> String {
    let mut o = String::new();
    let date = sh("date", &["-u", "+%Y-%m-%d %H:%M UTC"]).unwrap_or_else(|| "unknown".into());
    let _ = writeln!(o, "# Table II reproduced\n");
    let _ = writeln!(
        o,
        "Written by `shapeplan table2` (do not edit by hand; see docs/collocation.md for the \
         reading).\n"
    );
    let _ = writeln!(o, "- machine: {}", machine());
    let _ = writeln!(o, "- commit: {}", commit(&a.out));
    let _ = writeln!(o, "- command: `{command}`");
    let _ = writeln!(o, "- date: {date}");
    let _ = writeln!(
        o,
        "- problem: 2 m straight line along x in 5 s, nonic; planner dt = 0.01 s, position \
         objective, body only; collocation {} with {} points, ε = {}, |φ| ≤ 30°, {}; times are \
         the median of {} runs, one process, release build\n",
        tr.as_str(),
        a.points,
        Settings::default().epsilon(),
        end_condition(a),
        a.runs
    );
    let _ = writeln!(
        o,
        "| system (preset, states) | collocation (s) | planner (s) | speed factor | RMSE collocation (m) | RMSE planner (m) | collocation from zeros | from the plan | from the plan (s) | RMSE from the plan (m) | paper: PROPT (s) | paper: planner (s) | paper: factor | paper: RMSE PROPT (m) | paper: RMSE planner (m) |"
    );
    let _ = writeln!(
        o,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "| {} ({}, {}) | {:.4} | {:.5} | {:.0}× | {:.4} | {:.4} | {}, violation {:.1e} | {}, violation {:.1e} | {:.4} | {:.4} | {:.3} | {:.3} | {:.0}× | {:.4} | {:.4} |",
            r.system,
            r.preset,
            r.states,
            r.zero_s,
            r.plan_s,
            r.zero_s / r.plan_s,
            r.zero.rmse_world,
            r.plan.rmse_world,
            solved(&r.zero),
            r.zero.violation,
            solved(&r.seeded),
            r.seeded.violation,
            r.seeded_s,
            r.seeded.rmse_world,
            r.paper[0],
            r.paper[1],
            r.paper[2],
            r.paper[3],
            r.paper[4]
        );
    }
    let _ = writeln!(
        o,
        "\nSpeed factor = collocation time (from zeros) / planner time, as in the paper. RMSE is \
         of the world position: the planner's over its 501 samples, the collocation's over its \
         points. \"From the plan\" starts the collocation at the planner's states (the plan's \
         own time is not included)."
    );
    o
}
