//! A study's output files, as [`File`]s for [`shapeplan_report::write_files`]: the manifest,
//! the per-trial table, the measured planning times and, for a whole study (one run, or
//! shards merged), the summary JSON and Markdown and the figures.

use crate::error::StudyError;
use crate::outcome::{COLUMNS, Timing, TrialRow};
use crate::run::Trials;
use crate::shard::Shard;
use crate::study::{Architecture, Ranges, Study};
use crate::summary::{METRICS, Quantiles, Summary};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use shapeplan_plot::{Chart, Series};
use shapeplan_report::File;
use shapeplan_report::csv::Writer;
use shapeplan_results::{Entry, Limits, StudyProblem, fmt};
use std::collections::BTreeMap;
use std::ops::Range;

/// The version written into manifests: shards of different versions do not merge.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The files a study's folder may hold: the manifest, the tables and, for a whole study,
/// the summary and its figures.
pub const NAMES: [&str; 7] = [
    "manifest.json",
    "trials.csv",
    "timing.csv",
    "summary.json",
    "summary.md",
    "final_error_cdf.svg",
    "survival.svg",
];

/// The files whose content hash a manifest records: every file of the set but the manifest
/// and `timing.csv` (measured times, different on every run; `merge` checks their ranges).
pub const HASHED: [&str; 5] = [
    "trials.csv",
    "summary.json",
    "summary.md",
    "final_error_cdf.svg",
    "survival.svg",
];

/// What a folder of results is part of (`manifest.json`): the study's version, system,
/// seed, trial count and shard, every setting that decides the trials (as text and
/// fingerprint), what each trial's draw depends on (the ranges, the system's position
/// count, the desired motion's duration), and a content hash of each file written.
#[derive(Clone, Debug, PartialEq)]
pub struct Manifest {
    /// shapeplan's version.
    pub version: String,
    /// The system's name.
    pub system: String,
    /// The study's seed.
    pub seed: u64,
    /// The study's trial count.
    pub trials: usize,
    /// Which part of the study the folder holds.
    pub shard: Shard,
    /// Its trial indices.
    pub range: Range<usize>,
    /// Largest push, N (the survival figure's axis; `ranges.push_max`).
    pub push_max: f64,
    /// The disturbance ranges the draws come from.
    pub ranges: Ranges,
    /// The system's position coordinates (1 or 2).
    pub positions: usize,
    /// The desired motion's duration, s.
    pub duration: f64,
    /// [`Study::settings_hash`].
    pub settings_hash: String,
    /// [`Study::description`].
    pub settings: String,
    /// Content hash of each file of [`HASHED`] the folder holds ([`content_hash`]).
    pub files: BTreeMap<String, String>,
}

/// A file's content hash as manifests record it: `fnv1a64:` and 16 hex digits. Not a
/// cryptographic hash: it detects a damaged or hand-edited file, and nothing short of a
/// signature could stop someone who edits the manifest too (docs/reliability.md, "Merge").
pub fn content_hash(bytes: &[u8]) -> String {
    format!("fnv1a64:{:016x}", fnv1a(bytes))
}

/// FNV-1a, 64 bit.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// `manifest.json` as written and read (the serde type writer and reader share).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestDoc {
    /// [`Manifest::duration`].
    pub duration_s: f64,
    /// [`Manifest::files`].
    pub files: BTreeMap<String, String>,
    /// [`Manifest::positions`].
    pub positions: usize,
    /// `[start, end)` of the trial indices.
    pub range: [usize; 2],
    /// [`Manifest::ranges`].
    pub ranges: RangesDoc,
    /// The seed, as a string (JSON numbers are not exact beyond 2^53).
    pub seed: String,
    /// [`Manifest::settings`].
    pub settings: String,
    /// [`Manifest::settings_hash`].
    pub settings_hash: String,
    /// `K/N`.
    pub shard: String,
    /// [`Manifest::system`].
    pub system: String,
    /// [`Manifest::trials`].
    pub trials: usize,
    /// [`Manifest::version`].
    pub version: String,
}

/// The ranges in a manifest, with their units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangesDoc {
    /// [`Ranges::friction`].
    pub friction: bool,
    /// [`Ranges::mismatch`] (a fraction).
    pub mismatch: f64,
    /// [`Ranges::noise_angle_deg`].
    pub noise_angle_deg: f64,
    /// [`Ranges::noise_rate_deg_s`].
    pub noise_rate_deg_s: f64,
    /// [`Ranges::offset`], m.
    pub offset_m: f64,
    /// [`Ranges::push_duration`], s.
    pub push_duration_s: f64,
    /// [`Ranges::push_max`], N.
    pub push_max_n: f64,
}

impl Manifest {
    /// The manifest of `shard` of `study`, whose trials are `trials` (no file hashes yet:
    /// [`files`] adds them).
    pub fn of<P: StudyProblem>(study: &Study<P>, shard: Shard, trials: &Trials) -> Self {
        Self {
            version: VERSION.to_string(),
            system: study.problem.system().entry.name.to_string(),
            seed: study.seed,
            trials: study.trials,
            shard,
            range: shard.range(study.trials),
            push_max: study.ranges.push_max,
            ranges: study.ranges.clone(),
            positions: trials.positions,
            duration: trials.duration,
            settings_hash: study.settings_hash(),
            settings: study.description(),
            files: BTreeMap::new(),
        }
    }

    /// As the typed document.
    pub fn doc(&self) -> ManifestDoc {
        let r = &self.ranges;
        ManifestDoc {
            duration_s: self.duration,
            files: self.files.clone(),
            positions: self.positions,
            range: [self.range.start, self.range.end],
            ranges: RangesDoc {
                friction: r.friction,
                mismatch: r.mismatch,
                noise_angle_deg: r.noise_angle_deg,
                noise_rate_deg_s: r.noise_rate_deg_s,
                offset_m: r.offset,
                push_duration_s: r.push_duration,
                push_max_n: r.push_max,
            },
            seed: self.seed.to_string(),
            settings: self.settings.clone(),
            settings_hash: self.settings_hash.clone(),
            shard: self.shard.to_string(),
            system: self.system.clone(),
            trials: self.trials,
            version: self.version.clone(),
        }
    }

    /// As JSON.
    pub fn json(&self) -> Value {
        serde_json::to_value(self.doc()).unwrap_or(Value::Null)
    }

    /// From the typed document, every field checked (ranges as a study's, the settings
    /// against their hash, the range against the shard's, the system among `systems`: the
    /// registry's list, `shapeplan_problem::registry::SYSTEMS`, which the caller passes, as
    /// the view's readers are given it); `at` names the file in errors.
    pub fn from_doc(
        d: ManifestDoc,
        at: &str,
        limits: &Limits,
        systems: &[&'static Entry],
    ) -> Result<Self, StudyError> {
        let bad = |k: &str, reason: String| StudyError::field(format!("{at}: {k}"), reason);
        let seed = d.seed.parse().map_err(|_| {
            bad(
                "seed",
                format!("expected a whole number, got `{}`", fmt::text(&d.seed)),
            )
        })?;
        let shard = Shard::parse(&d.shard).map_err(|e| bad("shard", e.to_string()))?;
        let r = &d.ranges;
        let ranges = Ranges {
            mismatch: r.mismatch,
            push_max: r.push_max_n,
            push_duration: r.push_duration_s,
            noise_angle_deg: r.noise_angle_deg,
            noise_rate_deg_s: r.noise_rate_deg_s,
            friction: r.friction,
            offset: r.offset_m,
        };
        ranges
            .validate()
            .map_err(|e| bad("ranges", e.to_string()))?;
        if d.trials == 0 {
            return Err(bad("trials", "must be at least 1, got 0".into()));
        }
        limits
            .check_merged_trials(d.trials)
            .map_err(|e| bad("trials", e.to_string()))?;
        if !(1..=2).contains(&d.positions) {
            return Err(bad(
                "positions",
                format!("must be 1 or 2, got {}", d.positions),
            ));
        }
        if !(d.duration_s.is_finite() && d.duration_s > 0.0) {
            return Err(bad(
                "duration_s",
                format!(
                    "must be positive and finite, got {}",
                    fmt::number(d.duration_s)
                ),
            ));
        }
        let entry = shapeplan_results::entry::find(systems, &d.system).map_err(|_| {
            bad(
                "system",
                format!("unknown system `{}`", fmt::text(&d.system)),
            )
        })?;
        if entry.dims.nx != d.positions || !d.settings.contains(&format!("name: {:?}", d.system)) {
            return Err(bad(
                "system",
                format!(
                    "`{}` is not the system of the study's settings",
                    fmt::text(&d.system)
                ),
            ));
        }
        let hash = format!("{:016x}", fnv1a(d.settings.as_bytes()));
        if hash != d.settings_hash {
            return Err(bad(
                "settings",
                format!(
                    "do not match settings_hash `{}` (edited?)",
                    fmt::text(&d.settings_hash)
                ),
            ));
        }
        let range = d.range[0]..d.range[1];
        if range != shard.range(d.trials) {
            return Err(bad(
                "range",
                format!(
                    "{range:?} is not shard {shard}'s range {:?}",
                    shard.range(d.trials)
                ),
            ));
        }
        Ok(Self {
            version: d.version,
            system: d.system,
            seed,
            trials: d.trials,
            shard,
            range,
            push_max: ranges.push_max,
            ranges,
            positions: d.positions,
            duration: d.duration_s,
            settings_hash: d.settings_hash,
            settings: d.settings,
            files: d.files,
        })
    }
}

/// `trials.csv`.
pub fn trials_csv(rows: &[TrialRow]) -> String {
    let mut w = Writer::new(COLUMNS.map(|(name, _)| name)).reserve(rows.len(), 200);
    for r in rows {
        w.row(r.fields());
    }
    w.finish()
}

/// The columns of `timing.csv`.
pub const TIMING_COLUMNS: [&str; 5] = [
    "trial",
    "architecture",
    "replan_median_ms",
    "replan_max_ms",
    "deadline_misses",
];

/// `timing.csv`: the measured replan times per row (machine-dependent; not part of the
/// byte-identical set).
pub fn timing_csv(rows: &[TrialRow], timing: &[Timing]) -> String {
    let mut w = Writer::new(TIMING_COLUMNS).reserve(rows.len(), 40);
    for (r, t) in rows.iter().zip(timing) {
        w.row([
            r.draw.trial.to_string(),
            r.architecture.as_str().to_string(),
            t.median_ms.to_string(),
            t.max_ms.to_string(),
            t.deadline_misses.to_string(),
        ]);
    }
    w.finish()
}

/// `manifest` with the content hash of each file the folder of `trials` holds
/// ([`HASHED`]): the manifest as `manifest.json` records it, for front ends that show it
/// (`montecarlo --json` of a shard, Python's `MonteCarlo.manifest`), its hashes read back from
/// the written manifest (the manifest is this run's own, so it is not checked again).
pub fn hashed(manifest: &Manifest, trials: &Trials) -> Result<Manifest, StudyError> {
    let files = files(manifest, trials)?;
    let doc: ManifestDoc = serde_json::from_str(&files[0].contents)
        .map_err(|e| StudyError::field("manifest.json", format!("cannot be read back: {e}")))?;
    Ok(Manifest {
        files: doc.files,
        ..manifest.clone()
    })
}

/// The files of a folder: the manifest, `trials.csv`, `timing.csv`, and for a whole study
/// (`manifest.range` covers every trial) `summary.json`, `summary.md`, `final_error_cdf.svg`
/// and `survival.svg`.
pub fn files(manifest: &Manifest, trials: &Trials) -> Result<Vec<File>, StudyError> {
    let mut out = vec![
        File::new("trials.csv", trials_csv(&trials.rows)),
        File::new("timing.csv", timing_csv(&trials.rows, &trials.timing)),
    ];
    if manifest.range == (0..manifest.trials) {
        let summaries = Summary::of(&trials.rows);
        out.push(File::json(
            "summary.json",
            &summary_doc(manifest, &summaries),
        )?);
        out.push(File::new("summary.md", summary_md(manifest, &summaries)));
        out.push(File::new(
            "final_error_cdf.svg",
            cdf_chart(&trials.rows)
                .to_svg()
                .map_err(shapeplan_report::ReportError::from)?,
        ));
        out.push(File::new(
            "survival.svg",
            survival_chart(&trials.rows, manifest.push_max)
                .to_svg()
                .map_err(shapeplan_report::ReportError::from)?,
        ));
    }
    // The manifest last made, first written: it records every other file's hash.
    let mut manifest = manifest.clone();
    manifest.files = out
        .iter()
        .filter(|f| HASHED.contains(&f.name.as_str()))
        .map(|f| (f.name.clone(), content_hash(f.contents.as_bytes())))
        .collect();
    out.insert(0, File::json("manifest.json", &manifest.json())?);
    Ok(out)
}

/// `summary.json` as written and read (the serde type writer and reader share; fields in the
/// file's order, which is alphabetical): per architecture, survival and the metrics'
/// quantiles. Built by [`summary_doc`]; read back by [`SummaryDoc::read`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SummaryDoc {
    /// One entry per architecture, in [`Architecture::ALL`] order.
    pub architectures: Vec<ArchitectureDoc>,
    /// The study's seed, as a string (JSON numbers are not exact beyond 2^53).
    pub seed: String,
    /// [`Manifest::settings_hash`].
    pub settings_hash: String,
    /// [`Manifest::system`].
    pub system: String,
    /// [`Manifest::trials`].
    pub trials: usize,
    /// [`Manifest::version`].
    pub version: String,
}

/// One architecture's entry of [`SummaryDoc`] (a [`Summary`] as the file holds it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArchitectureDoc {
    /// [`Architecture::as_str`].
    pub architecture: String,
    /// [`Summary::degraded`].
    pub degraded: usize,
    /// [`Summary::failures`].
    pub failures: usize,
    /// [`Summary::falls`].
    pub falls: usize,
    /// Per metric of [`METRICS`] by name, its quantiles over the surviving trials (`null`
    /// if none survived).
    pub metrics: BTreeMap<String, Option<QuantilesDoc>>,
    /// [`Summary::replan_failures`].
    pub replan_failures: usize,
    /// [`Summary::success_rate`].
    pub success_rate: f64,
    /// [`Summary::survived`].
    pub survived: usize,
    /// [`Summary::trials`].
    pub trials: usize,
}

/// A metric's [`Quantiles`] as [`SummaryDoc`] holds them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuantilesDoc {
    /// [`Quantiles::max`].
    pub max: f64,
    /// [`Quantiles::median`].
    pub median: f64,
    /// [`Quantiles::p95`].
    pub p95: f64,
}

impl SummaryDoc {
    /// Reads `summary.json`'s text (`file` names it in errors): every field of the type, no
    /// other, each architecture and metric the study has.
    pub fn read(file: &str, text: &str) -> Result<Self, StudyError> {
        let doc: SummaryDoc = serde_json::from_str(text)
            .map_err(|e| StudyError::field(file, format!("cannot be read: {e}")))?;
        let names: Vec<&str> = doc
            .architectures
            .iter()
            .map(|a| a.architecture.as_str())
            .collect();
        let want: Vec<&str> = Architecture::ALL.iter().map(|a| a.as_str()).collect();
        if names != want {
            return Err(StudyError::field(
                format!("{file}: architectures"),
                format!("expected {want:?}, got {names:?}"),
            ));
        }
        for a in &doc.architectures {
            let metrics: Vec<&str> = a.metrics.keys().map(String::as_str).collect();
            let mut want: Vec<&str> = METRICS.iter().map(|(n, _)| *n).collect();
            want.sort_unstable();
            if metrics != want {
                return Err(StudyError::field(
                    format!("{file}: {}.metrics", a.architecture),
                    format!("expected {want:?}, got {metrics:?}"),
                ));
            }
        }
        Ok(doc)
    }
}

/// `summary.json`: per architecture, survival and the metrics' quantiles.
pub fn summary_doc(manifest: &Manifest, summaries: &[Summary]) -> SummaryDoc {
    SummaryDoc {
        architectures: summaries
            .iter()
            .map(|s| ArchitectureDoc {
                architecture: s.architecture.as_str().to_string(),
                degraded: s.degraded,
                failures: s.failures,
                falls: s.falls,
                metrics: METRICS
                    .iter()
                    .zip(&s.metrics)
                    .map(|((name, _), q)| {
                        let q = q.map(|q| QuantilesDoc {
                            max: q.max,
                            median: q.median,
                            p95: q.p95,
                        });
                        ((*name).to_string(), q)
                    })
                    .collect(),
                replan_failures: s.replan_failures,
                success_rate: s.success_rate(),
                survived: s.survived,
                trials: s.trials,
            })
            .collect(),
        seed: manifest.seed.to_string(),
        settings_hash: manifest.settings_hash.clone(),
        system: manifest.system.clone(),
        trials: manifest.trials,
        version: manifest.version.clone(),
    }
}

fn fmt(q: Option<Quantiles>, scale: f64) -> String {
    q.map_or("–".to_string(), |q| {
        format!(
            "{:.3} / {:.3} / {:.3}",
            q.median * scale,
            q.p95 * scale,
            q.max * scale
        )
    })
}

/// `summary.md`: the summary as a Markdown table.
pub fn summary_md(manifest: &Manifest, summaries: &[Summary]) -> String {
    let mut s = format!(
        "# Monte Carlo study: {} ({} trials, seed {}, settings {})\n\n\
         Quantiles (median / p95 / max) over the trials that did not fall; a fall is a body \
         lean beyond 30°.\n\n\
         | architecture | success | falls | final error (cm) | RMSE to desired (cm) | RMSE to plan (cm) | max deviation (cm) | peak lean (°) | largest shape / its bound (%) | peak torque (N·m) | saturated ticks (%) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
        manifest.system, manifest.trials, manifest.seed, manifest.settings_hash
    );
    for x in summaries {
        s.push_str(&format!(
            "| {} | {:.1} % | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            x.architecture.as_str(),
            100.0 * x.success_rate(),
            x.falls,
            fmt(x.metric("final_error_m"), 100.0),
            fmt(x.metric("rmse_desired_m"), 100.0),
            fmt(x.metric("rmse_plan_m"), 100.0),
            fmt(x.metric("max_deviation_m"), 100.0),
            fmt(x.metric("peak_lean_deg"), 1.0),
            fmt(x.metric("shape_bound_share"), 100.0),
            fmt(x.metric("peak_torque_nm"), 1.0),
            fmt(x.metric("saturated"), 100.0),
        ));
    }
    s
}

/// The CDF of the final error per architecture, over every trial (a fallen trial never
/// arrives, so each curve tops out at its success rate).
pub fn cdf_chart(rows: &[TrialRow]) -> Chart {
    let series = Architecture::ALL
        .iter()
        .filter_map(|&a| {
            let total = rows.iter().filter(|r| r.architecture == a).count();
            let mut e: Vec<f64> = rows
                .iter()
                .filter(|r| r.architecture == a && r.outcome.survived())
                .map(|r| 100.0 * r.outcome.final_error)
                .collect();
            e.sort_by(f64::total_cmp);
            let y: Vec<f64> = (1..=e.len()).map(|k| k as f64 / total as f64).collect();
            // No trial arrived: the CDF is 0 everywhere (a study where every trial falls is
            // an outcome, drawn as such, not a missing figure).
            if e.is_empty() {
                return (total > 0).then(|| {
                    Series::new(
                        &format!("{} (none survived)", a.as_str()),
                        &[0.0, 1.0],
                        &[0.0, 0.0],
                    )
                });
            }
            Some(Series::new(a.as_str(), &e, &y))
        })
        .collect();
    Chart {
        title: "Final position error, CDF over trials".into(),
        x_label: "final error to the desired goal (cm)".into(),
        y_label: "fraction of trials".into(),
        series,
    }
}

/// Bins of the survival figure.
pub const SURVIVAL_BINS: usize = 10;

/// The survival rate per push-magnitude bin (10 equal bins up to the largest push), per
/// architecture; empty bins are skipped.
pub fn survival_chart(rows: &[TrialRow], push_max: f64) -> Chart {
    let width = push_max.max(f64::MIN_POSITIVE) / SURVIVAL_BINS as f64;
    let series = Architecture::ALL
        .iter()
        .map(|&a| {
            let mut n = [0usize; SURVIVAL_BINS];
            let mut ok = [0usize; SURVIVAL_BINS];
            for r in rows.iter().filter(|r| r.architecture == a) {
                let b = ((r.draw.push_n / width) as usize).min(SURVIVAL_BINS - 1);
                n[b] += 1;
                ok[b] += usize::from(r.outcome.survived());
            }
            let (x, y): (Vec<f64>, Vec<f64>) = (0..SURVIVAL_BINS)
                .filter(|&b| n[b] > 0)
                .map(|b| ((b as f64 + 0.5) * width, ok[b] as f64 / n[b] as f64))
                .unzip();
            Series::new(a.as_str(), &x, &y)
        })
        .collect();
    Chart {
        title: "Survival against push magnitude".into(),
        x_label: "push magnitude (N), bin centre".into(),
        y_label: "fraction of trials not fallen".into(),
        series,
    }
}
