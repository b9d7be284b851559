//! Merging shard folders into the whole study: every check first, then the whole study's
//! files, byte-identical to a single run's (except the measured `timing.csv`).
//!
//! A shard folder is trusted only as far as it checks out (docs/reliability.md, "Merge"):
//!
//! - a folder a killed run left mid-commit is finished first, or refused where it cannot be;
//! - every file is a regular file read under its cap (`shapeplan_results::input`);
//! - the manifest's fields are in range, its settings match their fingerprint, its system
//!   is the settings' system, its range is its shard's, its trial count within the cap
//!   (`--limit monte-carlo-trials`);
//! - `trials.csv` has the hash the manifest records, the writer's header, one row per trial
//!   and architecture in order, every number in range, and each row's draw is the one the
//!   study's seed and ranges give (redrawn and compared bit for bit);
//! - `timing.csv` (measured, so not hashed) has a row per row, finite times that are not
//!   negative, a maximum no less than the median, no more deadline misses than replans;
//! - the shards agree on version, seed, settings, trial count and shard count, and each of
//!   `1/N … N/N` is given once.
//!
//! Any failure is one error naming the shard's file and the field.

use crate::draw::Draw;
use crate::error::StudyError;
use crate::files::{Manifest, ManifestDoc, TIMING_COLUMNS, content_hash};
use crate::outcome::{COLUMNS, Timing, TrialRow};
use crate::run::Trials;
use crate::shard::Shard;
use crate::study::Architecture;
use shapeplan_report::csv::Table;
use shapeplan_results::input::{self, Kind};
use shapeplan_results::{Entry, Limits, fmt};
use std::path::Path;

/// Bytes a row of `trials.csv` or `timing.csv` can take when shapeplan writes it (21 fields of
/// at most 24 characters): with the manifest's row count, a bound on the file's size read
/// before it is parsed.
const MAX_ROW_BYTES: u64 = 600;

fn read(
    dir: &Path,
    name: &str,
    kind: Kind,
    cap: Option<u64>,
    limits: &Limits,
) -> Result<String, StudyError> {
    let path = dir.join(name);
    let (limit, limit_name) = kind.cap(limits);
    let cap = cap.map_or(limit, |c| c.min(limit));
    input::read_capped(&path, cap, limit_name).map_err(|e| {
        let reason = if e.reason == input::NOT_FOUND {
            format!("{}: a missing or partial shard", e.reason)
        } else {
            e.reason
        };
        StudyError::field(e.path, reason)
    })
}

fn csv_error(e: shapeplan_report::csv::CsvError) -> StudyError {
    StudyError::field(format!("{}: {}", e.file, e.at), e.reason)
}

/// A shard folder left mid-commit by a killed run: finished, or refused.
fn settle(dir: &Path) -> Result<(), StudyError> {
    if !dir.join(shapeplan_report::atomic::COMMIT).exists() {
        return Ok(());
    }
    shapeplan_report::atomic::recover(dir).map_err(|e| {
        StudyError::field(
            dir.display().to_string(),
            format!(
                "holds an unfinished commit of a killed run that cannot be finished ({e}); \
                 rerun that shard"
            ),
        )
    })
}

/// One shard folder, read and checked against its own manifest.
fn read_shard(
    dir: &Path,
    limits: &Limits,
    systems: &[&'static Entry],
) -> Result<(Manifest, Trials), StudyError> {
    settle(dir)?;
    let manifest_text = read(dir, "manifest.json", Kind::Manifest, None, limits)?;
    let rows = |m: &str| -> Option<u64> {
        let d: ManifestDoc = serde_json::from_str(m).ok()?;
        Some((d.range[1].saturating_sub(d.range[0]) as u64).saturating_mul(4))
    };
    // The tables are read under a cap that the manifest's row count gives.
    let name = |n: &str| dir.join(n).display().to_string();
    let names = [
        &name("manifest.json"),
        &name("trials.csv"),
        &name("timing.csv"),
    ];
    let Some(cap) = rows(&manifest_text).map(|r| (r + 1).saturating_mul(MAX_ROW_BYTES)) else {
        // Not a manifest: its own error, before any table is read.
        return check_shard(
            names.map(String::as_str),
            &manifest_text,
            "",
            None,
            limits,
            systems,
        );
    };
    let trials = read(dir, "trials.csv", Kind::Trials, Some(cap), limits)?;
    let timing = if dir.join("timing.csv").exists() {
        Some(read(dir, "timing.csv", Kind::Trials, Some(cap), limits)?)
    } else {
        None
    };
    check_shard(
        names.map(String::as_str),
        &manifest_text,
        &trials,
        timing.as_deref(),
        limits,
        systems,
    )
}

/// A shard from the texts of its files (named `names`: manifest, trials, timing), checked
/// as the module says (no I/O: the fuzz target's entry), the trial count under `limits`, the
/// manifest's system among `systems` (the registry's list, [`Manifest::from_doc`]).
pub fn check_shard(
    names: [&str; 3],
    manifest: &str,
    text: &str,
    timing: Option<&str>,
    limits: &Limits,
    systems: &[&'static Entry],
) -> Result<(Manifest, Trials), StudyError> {
    let at = names[0].to_string();
    let doc: ManifestDoc = serde_json::from_str(manifest)
        .map_err(|e| StudyError::field(&at, format!("not a shard's manifest: {e}")))?;
    let manifest = Manifest::from_doc(doc, &at, limits, systems)?;
    let a = Architecture::ALL.len();
    let expected = manifest.range.len() * a;
    let csv_at = names[1].to_string();
    let table = Table::parse(&csv_at, text).map_err(csv_error)?;
    let header = COLUMNS.map(|(n, _)| n);
    if table.header != header {
        return Err(StudyError::field(
            &csv_at,
            "not a trials table (header differs)",
        ));
    }
    if table.rows.len() != expected {
        return Err(StudyError::field(
            &csv_at,
            format!(
                "expected {expected} rows for trials {:?} in order, got {} (a partial shard?)",
                manifest.range,
                table.rows.len()
            ),
        ));
    }
    let mut rows = Vec::with_capacity(expected);
    for (j, fields) in table.rows.iter().enumerate() {
        let line = format!("{csv_at}:{}", j + 2);
        let r = TrialRow::from_fields(fields, &line)?;
        let (trial, arch) = (manifest.range.start + j / a, Architecture::ALL[j % a]);
        if r.draw.trial != trial || r.architecture != arch {
            return Err(StudyError::field(
                &line,
                format!(
                    "trial {} under {} where trial {trial} under {} belongs (rows out of order?)",
                    r.draw.trial,
                    r.architecture.as_str(),
                    arch.as_str()
                ),
            ));
        }
        let drawn = Draw::of(
            manifest.seed,
            &manifest.ranges,
            trial,
            manifest.positions,
            manifest.duration,
        );
        if r.draw != drawn {
            return Err(StudyError::field(
                &line,
                "the trial's draw is not the one the study's seed and ranges give (edited?)",
            ));
        }
        rows.push(r);
    }
    // Last, the hash: an edit that keeps every number in range and every draw is still an
    // edit (the checks above name the field of one that does not).
    match manifest.files.get("trials.csv") {
        None => {
            return Err(StudyError::field(
                format!("{at}: files"),
                "records no hash of trials.csv",
            ));
        }
        Some(h) if *h != content_hash(text.as_bytes()) => {
            return Err(StudyError::field(
                &csv_at,
                "its content differs from the hash manifest.json records (edited or damaged)",
            ));
        }
        Some(_) => {}
    }
    let timing = match timing {
        Some(t) => read_timing(names[2], t, &rows)?,
        None => vec![Timing::default(); rows.len()],
    };
    Ok(with_trials(manifest, rows, timing))
}

/// `timing.csv` beside the rows (named `at`): measured, informative only; a shard without it
/// merges with zeros, but one that is there must be whole and in range.
fn read_timing(at: &str, text: &str, rows: &[TrialRow]) -> Result<Vec<Timing>, StudyError> {
    let table = Table::parse(at, text).map_err(csv_error)?;
    if table.header != TIMING_COLUMNS {
        return Err(StudyError::field(at, "not a timing table (header differs)"));
    }
    if table.rows.len() != rows.len() {
        return Err(StudyError::field(
            at,
            format!("{} rows, trials.csv has {}", table.rows.len(), rows.len()),
        ));
    }
    let mut out = Vec::with_capacity(rows.len());
    for (j, (f, r)) in table.rows.iter().zip(rows).enumerate() {
        let line = format!("{at}:{}", j + 2);
        let bad = |k: &str, reason: String| StudyError::field(format!("{line}: {k}"), reason);
        if f[0] != r.draw.trial.to_string() || f[1] != r.architecture.as_str() {
            return Err(bad("trial", "not the row trials.csv has there".into()));
        }
        let ms = |i: usize| -> Result<f64, StudyError> {
            f[i].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| {
                    bad(
                        TIMING_COLUMNS[i],
                        format!("expected a finite time >= 0, got `{}`", fmt::text(&f[i])),
                    )
                })
        };
        let (median_ms, max_ms) = (ms(2)?, ms(3)?);
        if max_ms < median_ms {
            return Err(bad("replan_max_ms", "is less than the median".into()));
        }
        let deadline_misses: usize = f[4].parse().map_err(|_| {
            bad(
                "deadline_misses",
                format!("expected a whole number, got `{}`", fmt::text(&f[4])),
            )
        })?;
        if deadline_misses > r.outcome.replans {
            return Err(bad(
                "deadline_misses",
                format!(
                    "{deadline_misses} is more than the row's {} replans",
                    r.outcome.replans
                ),
            ));
        }
        out.push(Timing {
            median_ms,
            max_ms,
            deadline_misses,
        });
    }
    Ok(out)
}

/// Checks a merge's output folder before anything is read: a usable folder
/// ([`shapeplan_report::atomic::check_output`]) that is none of the shard folders (a merge
/// writes a whole study's files, which would overwrite a shard's).
pub fn check_output(dirs: &[impl AsRef<Path>], out: &Path) -> Result<(), StudyError> {
    shapeplan_report::atomic::check_output(out, &crate::files::NAMES)?;
    let canon = |p: &Path| std::fs::canonicalize(p).ok();
    if let Some(o) = canon(out) {
        for d in dirs {
            if canon(d.as_ref()).is_some_and(|c| c == o) {
                return Err(StudyError::field(
                    "--out",
                    format!(
                        "{} is one of the shard folders being merged; write the whole study \
                         elsewhere",
                        out.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Reads and checks the shard folders `dirs` and combines them into the whole study: its
/// manifest (as a single run's, shard `1/1`) and trials. Nothing is written here; an error
/// names the folder and field. Files are read, and the merged trials counted, under `limits`;
/// each manifest's system is found among `systems` (the registry's list,
/// `shapeplan_problem::registry::SYSTEMS`, which the caller passes: this crate is below the
/// systems).
pub fn merge(
    dirs: &[impl AsRef<Path>],
    limits: &Limits,
    systems: &[&'static Entry],
) -> Result<(Manifest, Trials), StudyError> {
    if dirs.is_empty() {
        return Err(StudyError::field("merge", "give at least one shard folder"));
    }
    let mut shards = dirs
        .iter()
        .map(|d| {
            read_shard(d.as_ref(), limits, systems).map(|s| (d.as_ref().display().to_string(), s))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (first_dir, (first, _)) = &shards[0];
    for (dir, (m, _)) in &shards[1..] {
        for (field, a, b) in [
            ("version", &first.version, &m.version),
            ("seed", &first.seed.to_string(), &m.seed.to_string()),
            ("settings_hash", &first.settings_hash, &m.settings_hash),
            ("settings", &first.settings, &m.settings),
            ("trials", &first.trials.to_string(), &m.trials.to_string()),
            ("shard", &first.shard.n.to_string(), &m.shard.n.to_string()),
            ("system", &first.system, &m.system),
        ] {
            if a != b {
                return Err(StudyError::field(
                    format!("manifest.{field}"),
                    format!(
                        "{dir} has `{}`, {first_dir} has `{}`: not shards of one study",
                        fmt::text(b),
                        fmt::text(a)
                    ),
                ));
            }
        }
    }
    let n = first.shard.n;
    limits.check_merged_trials(first.trials)?;
    shards.sort_by_key(|(_, (m, _))| m.shard.k);
    for k in 1..=n {
        let count = shards.iter().filter(|(_, (m, _))| m.shard.k == k).count();
        if count != 1 {
            return Err(StudyError::field(
                "shard",
                if count == 0 {
                    format!("shard {k}/{n} is missing")
                } else {
                    format!("shard {k}/{n} is given {count} times")
                },
            ));
        }
    }
    let mut manifest = shards[0].1.0.clone();
    manifest.shard = Shard::WHOLE;
    manifest.range = 0..manifest.trials;
    manifest.files.clear();
    let mut rows = Vec::new();
    let mut timing = Vec::new();
    for (_, (_, t)) in shards {
        rows.extend(t.rows);
        timing.extend(t.timing);
    }
    Ok(with_trials(manifest, rows, timing))
}

/// A folder's manifest with its rows (the trials of the manifest's range).
fn with_trials(manifest: Manifest, rows: Vec<TrialRow>, timing: Vec<Timing>) -> (Manifest, Trials) {
    let range = manifest.range.clone();
    let (positions, duration) = (manifest.positions, manifest.duration);
    (
        manifest,
        Trials {
            range,
            rows,
            timing,
            positions,
            duration,
        },
    )
}
