//! `shapeplan montecarlo`: a Monte Carlo robustness study of the control architectures
//! (crates/montecarlo, docs/montecarlo.md) from its document (`[montecarlo]` and the problem),
//! whole or one shard of it, and `shapeplan montecarlo merge`, which combines shard folders
//! into the whole study's files.

use crate::cli;
use crate::progress::Progress;
use anyhow::Result;
use clap::ArgMatches;
use shapeplan_montecarlo::{Architecture, Manifest, Summary, Trials, files, merge};
use shapeplan_scenario::Cmd;
use std::path::PathBuf;

/// Runs `shapeplan montecarlo [merge]`.
pub fn run(m: &ArgMatches) -> Result<()> {
    if let Some(("merge", sub)) = m.subcommand() {
        let dirs: Vec<PathBuf> = sub
            .get_many::<String>("dirs")
            .into_iter()
            .flatten()
            .map(PathBuf::from)
            .collect();
        let out = PathBuf::from(sub.get_one::<String>("out").expect("required"));
        // The output checked first: a folder, writable, none of the inputs.
        shapeplan_montecarlo::merge::check_output(&dirs, &out)?;
        let limits = cli::limits(sub)?;
        let (manifest, trials) = merge(&dirs, &limits, shapeplan_problem::registry::SYSTEMS)?;
        let manifest = shapeplan_montecarlo::files::hashed(&manifest, &trials)?;
        return finish(&manifest, &trials, &out, cli::json(sub));
    }
    let json = cli::json(m);
    // Every check before any trial runs or any file is written.
    let s = cli::scenario(Cmd::Montecarlo, m)?;
    let mut settings = s.study()?;
    // A navigation scenario: the study runs over its route's desired trajectory.
    crate::nav_scenario::apply(&s, &mut settings.study.problem)?;
    let (study, shard) = (&settings.study, settings.shard);
    let out = settings
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/montecarlo"));
    // The folder is checked before any trial runs (docs/reliability.md, "Outputs").
    shapeplan_report::atomic::check_output(&out, &shapeplan_montecarlo::files::NAMES)?;
    let range = shard.range(study.trials);
    let progress = Progress::new(format!("montecarlo {shard}"), "trials", range.len(), json);
    let trials = study.run(range, &|| progress.tick(false, None))?;
    progress.finish();
    let manifest =
        shapeplan_montecarlo::files::hashed(&Manifest::of(study, shard, &trials), &trials)?;
    finish(&manifest, &trials, &out, json)
}

/// Writes the folder's files (one atomic set) and prints the summary (whole studies) or the
/// shard's range.
fn finish(
    manifest: &Manifest,
    trials: &Trials,
    out: &std::path::Path,
    as_json: bool,
) -> Result<()> {
    shapeplan_report::write_files(out, &files(manifest, trials)?)?;
    let whole = manifest.range == (0..manifest.trials);
    let summaries = Summary::of(&trials.rows);
    if as_json {
        let text = if whole {
            serde_json::to_string_pretty(&shapeplan_montecarlo::files::summary_doc(
                manifest, &summaries,
            ))?
        } else {
            serde_json::to_string_pretty(&manifest.json())?
        };
        outln!("{text}")?;
        return Ok(());
    }
    if !whole {
        outln!(
            "shard {} of {} trials ({}..{}) written to {}; merge the shards with `shapeplan montecarlo merge`",
            manifest.shard,
            manifest.trials,
            manifest.range.start,
            manifest.range.end,
            out.display()
        )?;
        return Ok(());
    }
    outln!(
        "{} trials on {} (seed {}): {}",
        manifest.trials,
        manifest.system,
        manifest.seed,
        out.join("summary.md").display()
    )?;
    outln!(
        "{:<18} {:>8} {:>6} {:>14} {:>14} {:>16}",
        "architecture",
        "success",
        "falls",
        "final p50 (cm)",
        "final p95 (cm)",
        "replan p95 (ms)"
    )?;
    for s in &summaries {
        let q = s.metric("final_error_m");
        let cm = |f: fn(&shapeplan_montecarlo::Quantiles) -> f64| {
            q.as_ref()
                .map_or("–".to_string(), |q| format!("{:.2}", 100.0 * f(q)))
        };
        // Measured replan times (this machine, this run): informative, not in summary.json.
        let mut times: Vec<f64> = trials
            .rows
            .iter()
            .zip(&trials.timing)
            .filter(|(r, _)| r.architecture == s.architecture)
            .map(|(_, t)| t.max_ms)
            .collect();
        times.sort_by(f64::total_cmp);
        let p95 = shapeplan_montecarlo::summary::quantile(&times, 0.95).unwrap_or(0.0);
        outln!(
            "{:<18} {:>7.1}% {:>6} {:>14} {:>14} {:>16}",
            s.architecture.as_str(),
            100.0 * s.success_rate(),
            s.falls,
            cm(|q| q.median),
            cm(|q| q.p95),
            if s.architecture == Architecture::Fig4 || s.architecture == Architecture::OpenLoop {
                "–".to_string()
            } else {
                format!("{p95:.3}")
            }
        )?;
    }
    Ok(())
}
