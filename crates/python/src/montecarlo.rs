//! The Monte Carlo study from Python (crates/montecarlo, docs/montecarlo.md):
//! `shapeplan.montecarlo(...)` with the settings of `shapeplan montecarlo` (its keywords are
//! the document's `[montecarlo]` keys, laid onto the problem's document and read by the one
//! converter, so the same defaults, checks and messages), a shard of it, and
//! `shapeplan.montecarlo_merge(dirs)`. The study runs with the GIL released and stops at
//! Ctrl-C ([`Study::run_until`]); its files are the CLI's ([`files`] through
//! [`shapeplan_report::write_files`], one atomic set), so a Python run and the CLI's with the
//! same settings write the same bytes.

use crate::convert::{json_to_py, to_toml};
use crate::error::Failure;
use crate::problem::PyProblem;
use crate::solve::off_gil;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use shapeplan_montecarlo::files::summary_doc;
use shapeplan_montecarlo::outcome::{COLUMNS, Column};
use shapeplan_montecarlo::{Architecture, Manifest, StudyError, Summary, TrialRow, Trials, files};
use shapeplan_scenario::grammar::inline;
use shapeplan_scenario::{Cmd, Document, Origin, ScenarioError, StudySettings, check_uses};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

impl From<&StudyError> for Failure {
    fn from(e: &StudyError) -> Self {
        match e {
            StudyError::Field { field, reason } => Failure::at(field.clone(), reason),
            StudyError::Problem(p) => Failure::from(p),
            StudyError::Limit(l) => {
                Failure::from(&shapeplan_problem::ProblemError::Limit(l.clone()))
            }
            StudyError::Report(_) | StudyError::Stopped => Failure {
                message: e.to_string(),
                field: None,
            },
        }
    }
}

fn study_failure(e: StudyError) -> PyErr {
    Failure::from(&e).into()
}

/// A study's result: the folder's manifest (what it is part of) and its trials' rows.
#[pyclass(module = "shapeplan", name = "MonteCarlo", frozen)]
pub struct PyMonteCarlo {
    manifest: Manifest,
    trials: Trials,
}

impl PyMonteCarlo {
    /// The indices of the rows of `architecture` (every row for None), checked.
    fn selected(&self, architecture: Option<&str>) -> Result<Vec<usize>, Failure> {
        let only = match architecture {
            None => None,
            Some(name) => Some(Architecture::parse(name).ok_or_else(|| {
                Failure::at(
                    "architecture",
                    format!(
                        "unknown `{name}`; allowed: {}",
                        Architecture::ALL.map(Architecture::as_str).join(", ")
                    ),
                )
            })?),
        };
        Ok((0..self.trials.rows.len())
            .filter(|&i| only.is_none_or(|a| self.trials.rows[i].architecture == a))
            .collect())
    }

    /// Writes the folder's files (the CLI's set, atomically) into `out`.
    fn write_to(manifest: &Manifest, trials: &Trials, out: &Path) -> Result<(), StudyError> {
        shapeplan_report::write_files(out, &files(manifest, trials)?)?;
        Ok(())
    }
}

#[pymethods]
impl PyMonteCarlo {
    /// The system's registry name.
    #[getter]
    fn system(&self) -> &str {
        &self.manifest.system
    }
    /// The study's seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.manifest.seed
    }
    /// The study's trial count (all shards together).
    #[getter]
    fn trials(&self) -> usize {
        self.manifest.trials
    }
    /// Which part of the study this is, `"K/N"` (`"1/1"`: the whole study).
    #[getter]
    fn shard(&self) -> String {
        self.manifest.shard.to_string()
    }
    /// The trial indices held, `(start, end)` (end excluded).
    #[getter]
    fn range(&self) -> (usize, usize) {
        (self.manifest.range.start, self.manifest.range.end)
    }
    /// Whether every trial of the study is here (a whole run, or the shards merged).
    #[getter]
    fn whole(&self) -> bool {
        self.manifest.range == (0..self.manifest.trials)
    }
    /// The settings' fingerprint (FNV-1a of `settings`), as in manifest.json.
    #[getter]
    fn settings_hash(&self) -> &str {
        &self.manifest.settings_hash
    }
    /// Everything that decides the trials' results, as text (the manifest's `settings`).
    #[getter]
    fn settings(&self) -> &str {
        &self.manifest.settings
    }
    /// manifest.json, as a dict.
    #[getter]
    fn manifest<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.manifest.json())
    }

    /// The per-trial results, one entry per row of trials.csv (trial then architecture
    /// order), as `{column: numpy array}` with trials.csv's column names: `trial`,
    /// `architecture`, the draw (`mass`, `com_height`, `inertia` relative errors, `push_n`,
    /// `push_dir_deg`, `push_start_s`, `offset_x_m`, `offset_y_m`, `noise_seed`), and the
    /// outcome (`status`: `completed`, `fell` or `failed`; `rmse_desired_m`, `rmse_plan_m`,
    /// `final_error_m`, `max_deviation_m`, `peak_lean_deg`, `shape_bound_share` (the largest
    /// shape peak over its bound), `peak_torque_nm`, `saturated`,
    /// `replans`, `replan_failures`). Numbers are float64, counts uint64, names str arrays.
    /// `architecture="fig4"` keeps that architecture's rows only (`open-loop`, `fig4`,
    /// `replan`, `replan-open-loop`).
    #[pyo3(signature = (architecture=None))]
    fn columns<'py>(
        &self,
        py: Python<'py>,
        architecture: Option<&str>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rows = self.selected(architecture)?;
        let rows: Vec<&TrialRow> = rows.iter().map(|&i| &self.trials.rows[i]).collect();
        let numpy = py.import("numpy")?;
        let out = PyDict::new(py);
        for (name, column) in &COLUMNS {
            let array = match column {
                Column::Whole(f) => {
                    let v: Vec<u64> = rows.iter().map(|r| f(r)).collect();
                    PyArray1::from_vec(py, v).into_any()
                }
                Column::Number(f) => {
                    let v: Vec<f64> = rows.iter().map(|r| f(r)).collect();
                    PyArray1::from_vec(py, v).into_any()
                }
                Column::Text(f) => {
                    let v: Vec<&str> = rows.iter().map(|r| f(r)).collect();
                    numpy.call_method1("array", (v, "U"))?
                }
            };
            out.set_item(*name, array)?;
        }
        Ok(out)
    }

    /// The measured replanning times per row (timing.csv: `trial`, `architecture`,
    /// `replan_median_ms`, `replan_max_ms`, `deadline_misses`). They depend on the machine
    /// and its load and are in no summary; `architecture` selects as in `columns`.
    #[pyo3(signature = (architecture=None))]
    fn timing<'py>(
        &self,
        py: Python<'py>,
        architecture: Option<&str>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rows = self.selected(architecture)?;
        let t = &self.trials;
        let out = PyDict::new(py);
        let trial: Vec<u64> = rows.iter().map(|&i| t.rows[i].draw.trial as u64).collect();
        out.set_item("trial", PyArray1::from_vec(py, trial))?;
        let names: Vec<&str> = rows
            .iter()
            .map(|&i| t.rows[i].architecture.as_str())
            .collect();
        out.set_item(
            "architecture",
            py.import("numpy")?.call_method1("array", (names, "U"))?,
        )?;
        let median: Vec<f64> = rows.iter().map(|&i| t.timing[i].median_ms).collect();
        out.set_item("replan_median_ms", PyArray1::from_vec(py, median))?;
        let max: Vec<f64> = rows.iter().map(|&i| t.timing[i].max_ms).collect();
        out.set_item("replan_max_ms", PyArray1::from_vec(py, max))?;
        let misses: Vec<u64> = rows
            .iter()
            .map(|&i| t.timing[i].deadline_misses as u64)
            .collect();
        out.set_item("deadline_misses", PyArray1::from_vec(py, misses))?;
        Ok(out)
    }

    /// Per architecture (open-loop, fig4, replan, replan-open-loop), over the rows held:
    /// `trials`, `survived`, `success_rate`, `falls`, `failures`, `replan_failures` and, per
    /// metric, `{median, p95, max}` (nearest rank) over the trials that survived (None if
    /// none did): the `architectures` list of summary.json.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let doc = summary_doc(&self.manifest, &Summary::of(&self.trials.rows));
        json_to_py(py, &doc.architectures)
    }

    /// What `shapeplan montecarlo --json` prints: summary.json for a whole study, the
    /// manifest for a shard.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if self.whole() {
            let summaries = Summary::of(&self.trials.rows);
            json_to_py(py, &summary_doc(&self.manifest, &summaries))
        } else {
            json_to_py(py, &self.manifest.json())
        }
    }

    /// Writes the study's files into folder `out`, as `shapeplan montecarlo --out` does
    /// (manifest.json, trials.csv, timing.csv and, for a whole study, summary.json,
    /// summary.md and the two SVG figures), as one atomic set.
    fn write(&self, py: Python<'_>, out: PathBuf) -> PyResult<()> {
        py.detach(|| Self::write_to(&self.manifest, &self.trials, &out))
            .map_err(study_failure)
    }

    fn __len__(&self) -> usize {
        self.trials.rows.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "MonteCarlo(system={:?}, trials={}, seed={}, shard={:?}, rows={})",
            self.manifest.system,
            self.manifest.trials,
            self.manifest.seed,
            self.manifest.shard.to_string(),
            self.trials.rows.len()
        )
    }
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map_or_else(
        |_| "?".to_string(),
        |r| shapeplan_problem::fmt::text(&r.to_string()),
    )
}

/// The document a Python front-end function's `problem` names: a `Problem` (its own
/// document), a dict of the schema, the path of a scenario file or a built-in scenario's name
/// (as `--scenario NAME|FILE`), or None (the defaults: Table II's line on the ballbot).
pub(crate) fn document_of(v: Option<&Bound<'_, PyAny>>) -> PyResult<Document> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(Document::new());
    };
    if v.is_instance_of::<PyString>() || v.hasattr("__fspath__").unwrap_or(false) {
        let path: PathBuf = v.extract()?;
        return Document::scenario_named(
            &path.to_string_lossy(),
            &shapeplan_problem::Limits::default(),
        )
        .map_err(|e| Failure::from_scenario(&e, true).into());
    }
    Ok(PyProblem::coerce(Some(v), None)?.doc)
}

/// Lays each keyword given (not None) onto `doc` at `table.keyword` (`out` at `output.dir`),
/// written as TOML values of the schema: the keywords are the document's keys.
pub(crate) fn lay_keywords(
    doc: &mut Document,
    table: &str,
    keywords: &[(&str, Option<&Bound<'_, PyAny>>)],
) -> Result<(), Failure> {
    for (name, v) in keywords {
        let Some(v) = v.filter(|v| !v.is_none()) else {
            continue;
        };
        let key = match *name {
            "out" => "output.dir".to_string(),
            n => format!("{table}.{n}"),
        };
        // A path-like `out` is its text.
        let value = match v.extract::<PathBuf>() {
            Ok(p) if *name == "out" => toml::Value::String(p.to_string_lossy().into_owned()),
            _ => to_toml(v, name, 0)?,
        };
        doc.set(&key, inline(&value), Origin::Keyword(name.to_string()))
            .map_err(|e| Failure::from_scenario(&e, true))?;
    }
    Ok(())
}

/// Runs a Monte Carlo robustness study (docs/montecarlo.md), as `shapeplan montecarlo` does,
/// and returns a `MonteCarlo` (per-trial columns as numpy arrays, the per-architecture
/// summary, `to_dict()`).
///
/// `problem` is the scenario: a `shapeplan.Problem`, a dict of the scenario schema, the path
/// of a scenario file or a built-in scenario's name (`"body-line"`), or None (Table II's 2 m
/// line on the ballbot). It is planned once on the nominal model; then each of `trials`
/// trials draws, from `(seed, trial index)` only, a plant mismatch, a push, sensor noise and
/// an initial offset, and runs under the four architectures `open-loop`, `fig4` (the paper's
/// Fig. 4), `replan` and `replan-open-loop` (replanning as the problem's
/// `simulation.replan` says, 50 Hz by default).
///
/// The keywords are the keys of the document's `[montecarlo]` table, with its values and
/// defaults (None keeps the default; docs/scenarios.md): `trials` (100), `seed` (1; an int up
/// to 2**64 - 1), `shard` (`"K/N"`: part K of N), `mismatch_max` (relative bound, 0.2 =
/// ±20 %; 0.2), `push_max` (N; 10 % of the robot's balancing weight), `push_duration` (s; 0.5), `noise`
/// (`{"angle_deg": A, "rate_deg_s": R}` standard deviations or `"off"`; 0.05° and 2.5 λ
/// × 0.05°/s, `λ` the rate at which the robot's lean grows unbalanced), `friction` (`"own"` or `"off"`; own),
/// `offset_max` (m per coordinate; 3 % of its pendulum length `g/λ²`; docs/montecarlo.md, "Defaults that scale with
/// the robot"). `out` is the output folder
/// (`output.dir`; the document's if it has one): the CLI's files (manifest.json, trials.csv,
/// timing.csv, and for a whole study summary.json, summary.md and the figures), written
/// atomically; the CLI run with the same document writes the same bytes (but timing.csv,
/// which holds measured times). Merge shards' folders with `montecarlo_merge`. The GIL is
/// released while the trials run (in parallel on the Rust side) and Ctrl-C stops the study.
/// Bad settings raise `shapeplan.Error` naming the keyword (`push_max: …`, `field` the
/// document's key) before any trial runs; a key of the problem's `simulation` table the study
/// does not use (its push, mismatch, noise, …: each trial draws its own) is refused.
#[pyfunction]
#[pyo3(signature = (
    problem=None, *, trials=None, seed=None, shard=None, mismatch_max=None, push_max=None,
    push_duration=None, noise=None, friction=None, offset_max=None, out=None
))]
#[allow(clippy::too_many_arguments)]
pub fn montecarlo(
    py: Python<'_>,
    problem: Option<&Bound<'_, PyAny>>,
    trials: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    shard: Option<&Bound<'_, PyAny>>,
    mismatch_max: Option<&Bound<'_, PyAny>>,
    push_max: Option<&Bound<'_, PyAny>>,
    push_duration: Option<&Bound<'_, PyAny>>,
    noise: Option<&Bound<'_, PyAny>>,
    friction: Option<&Bound<'_, PyAny>>,
    offset_max: Option<&Bound<'_, PyAny>>,
    out: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyMonteCarlo> {
    // Every check before any trial runs or any file is written, as the CLI's.
    let mut doc = document_of(problem)?;
    lay_keywords(
        &mut doc,
        "montecarlo",
        &[
            ("trials", trials),
            ("seed", seed),
            ("shard", shard),
            ("mismatch_max", mismatch_max),
            ("push_max", push_max),
            ("push_duration", push_duration),
            ("noise", noise),
            ("friction", friction),
            ("offset_max", offset_max),
            ("out", out),
        ],
    )?;
    let scenario = |e: ScenarioError| PyErr::from(Failure::from_scenario(&e, true));
    let s = doc.scenario().map_err(scenario)?;
    check_uses(&s, Cmd::Montecarlo).map_err(scenario)?;
    let StudySettings {
        mut study,
        shard,
        out,
    } = s.study().map_err(scenario)?;
    // A navigation document's study runs its route, as `shapeplan montecarlo --scenario`'s.
    crate::problem::navigated(&s, &mut study.problem, true)?;
    // `out` is checked before any trial runs (docs/python.md: every check runs first).
    if let Some(out) = &out {
        shapeplan_report::atomic::check_output(out, &shapeplan_montecarlo::files::NAMES)
            .map_err(|e| Failure::at("out", e))?;
    }
    let result = off_gil(py, move |cancel| {
        let range = shard.range(study.trials);
        let trials = study.run_until(range, &|| {}, &|| cancel.load(Ordering::Relaxed))?;
        let manifest =
            shapeplan_montecarlo::files::hashed(&Manifest::of(&study, shard, &trials), &trials)?;
        if let Some(out) = &out {
            PyMonteCarlo::write_to(&manifest, &trials, out)?;
        }
        Ok::<_, StudyError>(PyMonteCarlo { manifest, trials })
    })?;
    result.map_err(study_failure)
}

/// Merges the shard folders `dirs` of one study (written by `montecarlo(..., shard=...,
/// out=...)` or `shapeplan montecarlo --shard K/N --out DIR`) into the whole study, as
/// `shapeplan montecarlo merge` does: every shard 1/N … N/N exactly once, complete, with the
/// same version, seed, settings and trial count, or `shapeplan.Error` naming the folder and
/// field. Returns a `MonteCarlo`; `out` writes the whole study's files (byte-identical to a
/// single run's, but timing.csv).
#[pyfunction]
#[pyo3(signature = (dirs, out=None))]
pub fn montecarlo_merge(
    py: Python<'_>,
    dirs: &Bound<'_, PyAny>,
    out: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyMonteCarlo> {
    // A str is a sequence too: one folder given bare is a mistake, named as such.
    let paths = |v: &Bound<'_, PyAny>, field: &str| -> Result<Vec<PathBuf>, Failure> {
        if v.is_instance_of::<PyString>() {
            return Err(Failure::at(
                field,
                format!("expected a list of folders, got the string {}", repr(v)),
            ));
        }
        v.extract::<Vec<PathBuf>>().map_err(|_| {
            Failure::at(
                field,
                format!("expected a list of folders, got {}", repr(v)),
            )
        })
    };
    let dirs = paths(dirs, "dirs")?;
    let out: Option<PathBuf> = match out.filter(|v| !v.is_none()) {
        None => None,
        Some(v) => Some(
            v.extract()
                .map_err(|_| Failure::at("out", format!("expected a folder, got {}", repr(v))))?,
        ),
    };
    py.detach(move || {
        if let Some(out) = &out {
            shapeplan_montecarlo::merge::check_output(&dirs, out)?;
        }
        // Python has no `--limit`: its runs and reads are under the default caps.
        let limits = shapeplan_problem::Limits::default();
        let (manifest, trials) =
            shapeplan_montecarlo::merge(&dirs, &limits, shapeplan_problem::registry::SYSTEMS)?;
        let manifest = shapeplan_montecarlo::files::hashed(&manifest, &trials)?;
        if let Some(out) = &out {
            PyMonteCarlo::write_to(&manifest, &trials, out)?;
        }
        Ok(PyMonteCarlo { manifest, trials })
    })
    .map_err(study_failure)
}
