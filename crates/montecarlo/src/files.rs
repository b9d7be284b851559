//! A study's output files, as [`File`]s for [`shapeplan_report::write_files`]: the manifest,
//! the per-trial table, the measured planning times and, for a whole study (one run, or
//! shards merged), the summary JSON and Markdown and the figures.

use crate::error::StudyError;
use crate::outcome::{Row, Timing, header};
use crate::run::Trials;
use crate::shard::Shard;
use crate::study::{Architecture, Study};
use crate::summary::{METRICS, Quantiles, Summary};
use serde_json::{Value, json};
use shapeplan_plot::{Chart, Series};
use shapeplan_report::File;
use std::ops::Range;

/// The version written into manifests: shards of different versions do not merge.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// What a folder of results is part of (`manifest.json`).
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
    /// Largest push, N (the survival figure's axis).
    pub push_max: f64,
    /// [`Study::settings_hash`].
    pub settings_hash: String,
    /// [`Study::description`].
    pub settings: String,
}

impl Manifest {
    /// The manifest of `shard` of `study`.
    pub fn of(study: &Study, shard: Shard) -> Self {
        Self {
            version: VERSION.to_string(),
            system: study.problem.system.entry.name.to_string(),
            seed: study.seed,
            trials: study.trials,
            shard,
            range: shard.range(study.trials),
            push_max: study.ranges.push_max,
            settings_hash: study.settings_hash(),
            settings: study.description(),
        }
    }

    /// As JSON.
    pub fn json(&self) -> Value {
        json!({
            "version": self.version,
            "system": self.system,
            // As a string: JSON numbers are not exact beyond 2^53.
            "seed": self.seed.to_string(),
            "trials": self.trials,
            "shard": self.shard.to_string(),
            "range": [self.range.start, self.range.end],
            "push_max_n": self.push_max,
            "settings_hash": self.settings_hash,
            "settings": self.settings,
        })
    }

    /// From [`Manifest::json`]'s document; `at` names the file in errors.
    pub fn parse(doc: &Value, at: &str) -> Result<Self, StudyError> {
        let field = |k: &str| {
            doc.get(k)
                .ok_or_else(|| StudyError::field(format!("{at}: {k}"), "missing"))
        };
        let text = |k: &str| -> Result<String, StudyError> {
            field(k)?
                .as_str()
                .map(str::to_string)
                .ok_or_else(|| StudyError::field(format!("{at}: {k}"), "expected a string"))
        };
        let count = |v: &Value, k: &str| -> Result<usize, StudyError> {
            v.as_u64()
                .map(|n| n as usize)
                .ok_or_else(|| StudyError::field(format!("{at}: {k}"), "expected a whole number"))
        };
        let seed = text("seed")?
            .parse()
            .map_err(|_| StudyError::field(format!("{at}: seed"), "expected a whole number"))?;
        let shard = Shard::parse(&text("shard")?)
            .map_err(|e| StudyError::field(format!("{at}: shard"), e.to_string()))?;
        let range = match field("range")?.as_array().map(Vec::as_slice) {
            Some([a, b]) => count(a, "range")?..count(b, "range")?,
            _ => {
                return Err(StudyError::field(
                    format!("{at}: range"),
                    "expected [start, end]",
                ));
            }
        };
        Ok(Self {
            version: text("version")?,
            system: text("system")?,
            seed,
            trials: count(field("trials")?, "trials")?,
            shard,
            range,
            push_max: field("push_max_n")?
                .as_f64()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    StudyError::field(format!("{at}: push_max_n"), "expected a number")
                })?,
            settings_hash: text("settings_hash")?,
            settings: text("settings")?,
        })
    }
}

/// `trials.csv`.
pub fn trials_csv(rows: &[Row]) -> String {
    let mut s = String::with_capacity(200 * (rows.len() + 1));
    s.push_str(&header());
    s.push('\n');
    for r in rows {
        s.push_str(&r.csv());
        s.push('\n');
    }
    s
}

/// `timing.csv`: the measured replan times per row (machine-dependent; not part of the
/// byte-identical set).
pub fn timing_csv(rows: &[Row], timing: &[Timing]) -> String {
    let mut s = String::from("trial,architecture,replan_median_ms,replan_max_ms,deadline_misses\n");
    for (r, t) in rows.iter().zip(timing) {
        s.push_str(&format!(
            "{},{},{},{},{}\n",
            r.draw.trial,
            r.architecture.as_str(),
            t.median_ms,
            t.max_ms,
            t.deadline_misses
        ));
    }
    s
}

/// The files of a folder: the manifest, `trials.csv`, `timing.csv`, and for a whole study
/// (`manifest.range` covers every trial) `summary.json`, `summary.md`, `final_error_cdf.svg`
/// and `survival.svg`.
pub fn files(manifest: &Manifest, trials: &Trials) -> Result<Vec<File>, StudyError> {
    let mut out = vec![
        File::json("manifest.json", &manifest.json())?,
        File::new("trials.csv", trials_csv(&trials.rows)),
        File::new("timing.csv", timing_csv(&trials.rows, &trials.timing)),
    ];
    if manifest.range == (0..manifest.trials) {
        let summaries = Summary::of(&trials.rows);
        out.push(File::json(
            "summary.json",
            &summary_json(manifest, &summaries),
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
    Ok(out)
}

fn quantiles_json(q: &Option<Quantiles>) -> Value {
    match q {
        Some(q) => json!({"median": q.median, "p95": q.p95, "max": q.max}),
        None => Value::Null,
    }
}

/// `summary.json`: per architecture, survival and the metrics' quantiles.
pub fn summary_json(manifest: &Manifest, summaries: &[Summary]) -> Value {
    json!({
        "system": manifest.system,
        "version": manifest.version,
        "seed": manifest.seed.to_string(),
        "trials": manifest.trials,
        "settings_hash": manifest.settings_hash,
        "architectures": summaries.iter().map(|s| {
            let mut m = serde_json::Map::new();
            for ((name, _), q) in METRICS.iter().zip(&s.metrics) {
                m.insert((*name).to_string(), quantiles_json(q));
            }
            json!({
                "architecture": s.architecture.as_str(),
                "trials": s.trials,
                "survived": s.survived,
                "success_rate": s.success_rate(),
                "falls": s.falls,
                "failures": s.failures,
                "replan_failures": s.replan_failures,
                "metrics": m,
            })
        }).collect::<Vec<_>>(),
    })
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
         | architecture | success | falls | final error (cm) | RMSE to desired (cm) | RMSE to plan (cm) | max deviation (cm) | peak lean (°) | peak torque (N·m) | saturated ticks (%) |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
        manifest.system, manifest.trials, manifest.seed, manifest.settings_hash
    );
    for x in summaries {
        s.push_str(&format!(
            "| {} | {:.1} % | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            x.architecture.as_str(),
            100.0 * x.success_rate(),
            x.falls,
            fmt(x.metric("final_error_m"), 100.0),
            fmt(x.metric("rmse_desired_m"), 100.0),
            fmt(x.metric("rmse_plan_m"), 100.0),
            fmt(x.metric("max_deviation_m"), 100.0),
            fmt(x.metric("peak_lean_deg"), 1.0),
            fmt(x.metric("peak_torque_nm"), 1.0),
            fmt(x.metric("saturated"), 100.0),
        ));
    }
    s
}

/// The CDF of the final error per architecture, over every trial (a fallen trial never
/// arrives, so each curve tops out at its success rate).
pub fn cdf_chart(rows: &[Row]) -> Chart {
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
            (!e.is_empty()).then(|| Series::new(a.as_str(), &e, &y))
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
pub fn survival_chart(rows: &[Row], push_max: f64) -> Chart {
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
