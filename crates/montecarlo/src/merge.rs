//! Merging shard folders into the whole study: every check first (same version, seed,
//! settings and trial count; each of the N shards present once and complete), then the whole
//! study's files, byte-identical to a single run's (except the measured `timing.csv`).

use crate::error::StudyError;
use crate::files::Manifest;
use crate::outcome::{Row, Timing, header};
use crate::run::Trials;
use crate::shard::Shard;
use crate::study::Architecture;
use std::path::Path;

fn read(dir: &Path, name: &str) -> Result<String, StudyError> {
    let path = dir.join(name);
    std::fs::read_to_string(&path).map_err(|e| {
        StudyError::field(
            path.display().to_string(),
            format!("cannot read ({e}): a missing or partial shard"),
        )
    })
}

/// One shard folder, read and checked against its own manifest.
fn read_shard(dir: &Path) -> Result<(Manifest, Trials), StudyError> {
    let at = dir.join("manifest.json").display().to_string();
    let doc: serde_json::Value = serde_json::from_str(&read(dir, "manifest.json")?)
        .map_err(|e| StudyError::field(&at, format!("not JSON: {e}")))?;
    let manifest = Manifest::parse(&doc, &at)?;
    if manifest.range != manifest.shard.range(manifest.trials) {
        return Err(StudyError::field(
            format!("{at}: range"),
            format!(
                "{:?} is not shard {}'s range {:?}",
                manifest.range,
                manifest.shard,
                manifest.shard.range(manifest.trials)
            ),
        ));
    }
    let csv_at = dir.join("trials.csv").display().to_string();
    let text = read(dir, "trials.csv")?;
    let mut lines = text.lines();
    if lines.next() != Some(header().as_str()) {
        return Err(StudyError::field(
            &csv_at,
            "not a trials table (header differs)",
        ));
    }
    let rows = lines
        .enumerate()
        .map(|(i, l)| Row::parse(l, &format!("{csv_at}:{}", i + 2)))
        .collect::<Result<Vec<_>, _>>()?;
    let a = Architecture::ALL.len();
    let expected = manifest.range.len() * a;
    let in_order = rows.iter().enumerate().all(|(j, r)| {
        r.draw.trial == manifest.range.start + j / a && r.architecture == Architecture::ALL[j % a]
    });
    if rows.len() != expected || !in_order {
        return Err(StudyError::field(
            &csv_at,
            format!(
                "expected {expected} rows for trials {:?} in order, got {} (a partial shard?)",
                manifest.range,
                rows.len()
            ),
        ));
    }
    // The measured times are informative only; a shard without them merges with zeros.
    let timing = read(dir, "timing.csv")
        .ok()
        .map(|t| {
            t.lines()
                .skip(1)
                .map(|l| {
                    let f: Vec<&str> = l.split(',').collect();
                    let num = |i: usize| f.get(i).and_then(|v| v.parse().ok()).unwrap_or(0.0);
                    Timing {
                        median_ms: num(2),
                        max_ms: num(3),
                        deadline_misses: f.get(4).and_then(|v| v.parse().ok()).unwrap_or(0),
                    }
                })
                .collect::<Vec<_>>()
        })
        .filter(|t| t.len() == rows.len())
        .unwrap_or_else(|| vec![Timing::default(); rows.len()]);
    Ok(with_trials(manifest, rows, timing))
}

/// Reads and checks the shard folders `dirs` and combines them into the whole study: its
/// manifest (as a single run's, shard `1/1`) and trials. Nothing is written here; an error
/// names the folder and field.
pub fn merge(dirs: &[impl AsRef<Path>]) -> Result<(Manifest, Trials), StudyError> {
    if dirs.is_empty() {
        return Err(StudyError::field("merge", "give at least one shard folder"));
    }
    let mut shards = dirs
        .iter()
        .map(|d| read_shard(d.as_ref()).map(|s| (d.as_ref().display().to_string(), s)))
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
        ] {
            if a != b {
                return Err(StudyError::field(
                    format!("manifest.{field}"),
                    format!("{dir} has `{b}`, {first_dir} has `{a}`: not shards of one study"),
                ));
            }
        }
    }
    let n = first.shard.n;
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
    let mut rows = Vec::new();
    let mut timing = Vec::new();
    for (_, (_, t)) in shards {
        rows.extend(t.rows);
        timing.extend(t.timing);
    }
    Ok(with_trials(manifest, rows, timing))
}

/// A folder's manifest with its rows (the trials of the manifest's range).
fn with_trials(manifest: Manifest, rows: Vec<Row>, timing: Vec<Timing>) -> (Manifest, Trials) {
    let range = manifest.range.clone();
    (
        manifest,
        Trials {
            range,
            rows,
            timing,
        },
    )
}
