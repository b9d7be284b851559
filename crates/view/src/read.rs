//! Reading what the CLI writes back into a [`Motion`]: a plan folder (`plan.json`, or
//! `plan.csv`) or a simulation folder (`signals.csv`, its system named by `summary.json`).
//! Every problem is one error naming the file and the field: a missing file, a truncated or
//! malformed one, a non-finite number, or a file of another system than the one asked for.

use crate::error::ViewError;
use crate::motion::{Kind, Motion, choice_of};
use nalgebra::DMatrix;
use shapeplan_planner::LinearLimits;
use shapeplan_report::csv::{CsvError, Table};
use shapeplan_report::doc::{MapDoc, ObstacleDoc, PlanDoc, SimulationSummary};
use shapeplan_results::input::{self, Kind as Input};
use shapeplan_results::{Entry, Limits, SystemChoice, SystemInfo, entry};
use std::path::{Path, PathBuf};

const AXES: [&str; 2] = ["x", "y"];

/// A file's text: a regular file only, under its kind's cap ([`shapeplan_results::input`]).
fn read(path: &Path, kind: Input, limits: &Limits) -> Result<String, ViewError> {
    input::read(path, kind, limits).map_err(|e| ViewError::input(&e.path, "file", e.reason))
}

fn csv_error(e: CsvError) -> ViewError {
    ViewError::input(&e.file, e.at, e.reason)
}

/// A JSON document of type `T`, errors naming the file (serde's message has line and column).
fn json<T: serde::de::DeserializeOwned>(
    path: &Path,
    kind: Input,
    limits: &Limits,
) -> Result<T, ViewError> {
    let file = path.display().to_string();
    serde_json::from_str(&read(path, kind, limits)?).map_err(|e| {
        ViewError::input(
            &file,
            "JSON",
            format!("{e} (truncated, not JSON, or not shapeplan's)"),
        )
    })
}

/// An output folder left mid-commit by a killed run (docs/reliability.md, "Outputs"): its
/// set is finished first, or, where the folder cannot be written, refused, so a reader never
/// sees a mixture of two runs.
pub fn settle(dir: &Path) -> Result<(), ViewError> {
    if !dir.join(shapeplan_report::atomic::COMMIT).exists() {
        return Ok(());
    }
    shapeplan_report::atomic::recover(dir).map_err(|e| {
        ViewError::input(
            &dir.display().to_string(),
            "folder",
            format!(
                "holds an unfinished commit of a killed run that cannot be finished ({e}); \
                 rerun the command that wrote it"
            ),
        )
    })
}

/// The system a file names, checked against the one asked for (if any): same name, and the
/// asked-for choice (its preset and overrides) wins; a named system is found among `systems`
/// (the registry's, `shapeplan_problem::registry::SYSTEMS`).
fn resolve(
    file: &str,
    named: Option<&str>,
    preset: Option<&str>,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
) -> Result<SystemChoice, ViewError> {
    match (named, asked) {
        (Some(n), Some(a)) if n != a.entry.name => Err(ViewError::input(
            file,
            "system",
            format!("the file is of system `{n}`, not `{}`", a.entry.name),
        )),
        (_, Some(a)) => Ok(a.clone()),
        (Some(n), None) => {
            let entry = entry::find(systems, n)
                .map_err(|e| ViewError::input(file, "system", e.to_string()))?;
            let mut c = SystemChoice::new(entry);
            c.preset = preset.map(str::to_string);
            Ok(c)
        }
        (None, None) => Err(ViewError::input(
            file,
            "system",
            "the file does not name its system; give --system",
        )),
    }
}

fn info(file: &str, choice: &SystemChoice) -> Result<SystemInfo, ViewError> {
    choice
        .info()
        .map_err(|e| ViewError::input(file, "system", e.to_string()))
}

/// A `samples.*` field of `plan.json`: `rows` rows of `width` numbers.
fn matrix(
    file: &str,
    key: &str,
    list: &[Vec<f64>],
    rows: usize,
    width: usize,
) -> Result<DMatrix<f64>, ViewError> {
    let field = format!("samples.{key}");
    let bad = |reason: String| ViewError::input(file, field.clone(), reason);
    if list.len() != rows {
        return Err(bad(format!(
            "{} rows, but samples.t has {rows}",
            list.len()
        )));
    }
    let mut m = DMatrix::zeros(rows, width);
    for (k, row) in list.iter().enumerate() {
        if row.len() != width {
            return Err(bad(format!(
                "row {k} has {} values, but the system needs {width} (a file of another system?)",
                row.len()
            )));
        }
        for (i, v) in row.iter().enumerate() {
            m[(k, i)] = *v;
        }
    }
    Ok(m)
}

/// A plan from `plan.json`.
pub fn plan_json(
    path: &Path,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
    limits: &Limits,
) -> Result<Motion, ViewError> {
    let text = read(path, Input::Plan, limits)?;
    plan_json_text(
        &path.display().to_string(),
        &text,
        asked,
        systems,
        title_of(path),
    )
}

/// A plan from the text of a `plan.json` named `file` (no I/O: the fuzz target's entry); the
/// system it names is found among `systems` (the registry's).
pub fn plan_json_text(
    file: &str,
    text: &str,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
    title: String,
) -> Result<Motion, ViewError> {
    let doc: PlanDoc = serde_json::from_str(text).map_err(|e| {
        ViewError::input(
            file,
            "JSON",
            format!("{e} (truncated, not JSON, or not shapeplan's)"),
        )
    })?;
    let file = file.to_string();
    let choice = resolve(
        &file,
        Some(&doc.system),
        doc.preset.as_deref(),
        asked,
        systems,
    )?;
    let sys = info(&file, &choice)?;
    let (nx, ns) = (sys.positions().len(), sys.shapes().len());
    let s = &doc.samples;
    let t = times(&file, "samples.t", s.t.clone())?;
    let m = t.len();
    let qx = matrix(&file, "qx", &s.qx, m, nx)?;
    let qs = matrix(&file, "qs", &s.qs, m, ns)?;
    let q = DMatrix::from_fn(m, nx + ns, |k, i| {
        if i < nx { qx[(k, i)] } else { qs[(k, i - nx)] }
    });
    Ok(Motion {
        title,
        system: choice_of(&sys, &[choice.entry]).unwrap_or(choice),
        kind: Kind::Plan,
        t,
        q,
        world_desired: matrix(&file, "world_desired", &s.world_desired, m, nx)?,
        world_planned: matrix(&file, "world", &s.world, m, nx)?,
        world_actual: None,
        compensation: None,
        torque: None,
        limits: LinearLimits::default(),
        obstacles: Vec::new(),
    })
}

/// Sample times: at least one, finite, increasing (each error names the file and sample).
fn times(file: &str, field: &str, t: Vec<f64>) -> Result<Vec<f64>, ViewError> {
    if t.is_empty() {
        return Err(ViewError::input(file, field, "no samples"));
    }
    for (k, w) in t.windows(2).enumerate() {
        if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
            return Err(ViewError::input(
                file,
                format!("{field}[{}]", k + 1),
                format!(
                    "{} does not follow {} (times must increase)",
                    shapeplan_results::fmt::number(w[1]),
                    shapeplan_results::fmt::number(w[0])
                ),
            ));
        }
    }
    Ok(t)
}

/// Columns `names` of `table`, as a matrix.
fn cols(table: &Table, names: &[String]) -> Result<DMatrix<f64>, ViewError> {
    let cols = names
        .iter()
        .map(|n| table.numbers(n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(csv_error)?;
    Ok(DMatrix::from_fn(table.rows.len(), names.len(), |k, i| {
        cols[i][k]
    }))
}

/// The folder's name as a title.
fn title_of(path: &Path) -> String {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::canonicalize(dir)
        .ok()
        .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "shapeplan".into())
}

/// The system named by a JSON file beside `path` (`plan.json` beside `plan.csv`,
/// `summary.json` beside `signals.csv`), if there is one.
fn sibling_system(
    path: &Path,
    name: &str,
    limits: &Limits,
) -> Result<Option<(String, Option<String>)>, ViewError> {
    let side = path.with_file_name(name);
    if !side.exists() {
        return Ok(None);
    }
    Ok(Some(if name == "plan.json" {
        let doc: PlanDoc = json(&side, Input::Plan, limits)?;
        (doc.system, doc.preset)
    } else {
        let doc: SimulationSummary = json(&side, Input::Manifest, limits)?;
        (doc.system, doc.preset)
    }))
}

fn with_sibling(
    path: &Path,
    sibling: &str,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
    limits: &Limits,
) -> Result<SystemChoice, ViewError> {
    let file = path.display().to_string();
    match sibling_system(path, sibling, limits)? {
        Some((name, preset)) => resolve(
            &path.with_file_name(sibling).display().to_string(),
            Some(&name),
            preset.as_deref(),
            asked,
            systems,
        ),
        None => resolve(&file, None, None, asked, systems),
    }
}

/// A plan from `plan.csv` (the system from `plan.json` beside it, or `asked`).
pub fn plan_csv(
    path: &Path,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
    limits: &Limits,
) -> Result<Motion, ViewError> {
    let choice = with_sibling(path, "plan.json", asked, systems, limits)?;
    let text = read(path, Input::Plan, limits)?;
    plan_csv_text(&path.display().to_string(), &text, choice, title_of(path))
}

/// A plan of `choice`'s system from the text of a `plan.csv` named `file` (no I/O).
pub fn plan_csv_text(
    file: &str,
    text: &str,
    choice: SystemChoice,
    title: String,
) -> Result<Motion, ViewError> {
    let sys = info(file, &choice)?;
    let table = Table::parse(file, text).map_err(csv_error)?;
    let (pos, shapes) = (sys.positions(), sys.shapes());
    // The writer's header (shapeplan_report::plan::csv_columns), by position: t, per axis
    // (desired, planned), per position (desired, value, acceleration), per shape (value,
    // rate, acceleration).
    let names = shapeplan_report::plan::csv_columns(&pos, &shapes);
    let na = pos.len().min(AXES.len());
    let pick = |idx: &mut dyn Iterator<Item = usize>| -> Vec<String> {
        idx.map(|i| names[i].clone()).collect()
    };
    let base = 1 + 2 * na;
    let sbase = base + 3 * pos.len();
    let mut qnames = pick(&mut (0..pos.len()).map(|i| base + 3 * i + 1));
    qnames.extend(pick(&mut (0..shapes.len()).map(|i| sbase + 3 * i)));
    Ok(Motion {
        title,
        kind: Kind::Plan,
        t: times(file, "column t", table.numbers("t").map_err(csv_error)?)?,
        q: cols(&table, &qnames)?,
        world_desired: cols(&table, &pick(&mut (0..na).map(|a| 1 + 2 * a)))?,
        world_planned: cols(&table, &pick(&mut (0..na).map(|a| 2 + 2 * a)))?,
        world_actual: None,
        compensation: None,
        torque: None,
        limits: LinearLimits::default(),
        obstacles: Vec::new(),
        system: choice,
    })
}

/// A simulation from `signals.csv` (the system from `summary.json` beside it, or `asked`).
pub fn signals_csv(
    path: &Path,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
    limits: &Limits,
) -> Result<Motion, ViewError> {
    let choice = with_sibling(path, "summary.json", asked, systems, limits)?;
    let text = read(path, Input::Signals, limits)?;
    signals_csv_text(&path.display().to_string(), &text, choice, title_of(path))
}

/// A simulation of `choice`'s system from the text of a `signals.csv` named `file` (no I/O).
pub fn signals_csv_text(
    file: &str,
    text: &str,
    choice: SystemChoice,
    title: String,
) -> Result<Motion, ViewError> {
    let sys = info(file, &choice)?;
    let table = Table::parse(file, text).map_err(csv_error)?;
    let na = sys.positions().len().min(AXES.len());
    // The writer's header (shapeplan_report::simulation::signal_columns), by position.
    let names = shapeplan_report::simulation::signal_columns(&sys, na);
    let (n, ns, nu) = (
        sys.coordinates.len(),
        sys.shapes().len(),
        sys.inputs().len(),
    );
    let pick = |idx: &mut dyn Iterator<Item = usize>| -> Vec<String> {
        idx.map(|i| names[i].clone()).collect()
    };
    let q0 = 1 + 3 * na;
    let c0 = q0 + 3 * n;
    let u0 = c0 + 3 * ns;
    Ok(Motion {
        title,
        kind: Kind::Simulation,
        t: times(file, "column t", table.numbers("t").map_err(csv_error)?)?,
        q: cols(&table, &pick(&mut (0..n).map(|i| q0 + 3 * i)))?,
        world_desired: cols(&table, &pick(&mut (0..na).map(|a| 1 + 3 * a)))?,
        world_planned: cols(&table, &pick(&mut (0..na).map(|a| 2 + 3 * a)))?,
        world_actual: Some(cols(&table, &pick(&mut (0..na).map(|a| 3 + 3 * a)))?),
        compensation: Some(cols(&table, &pick(&mut (0..ns).map(|i| c0 + 3 * i + 1)))?),
        torque: Some(cols(&table, &pick(&mut (0..nu).map(|i| u0 + i)))?),
        limits: LinearLimits::default(),
        obstacles: Vec::new(),
        system: choice,
    })
}

/// A motion from `path`: a folder holding `plan.json`, `plan.csv` or `signals.csv` (in that
/// order of preference), or one of those files. `asked` is the system the user named, if any;
/// the system a file names is found among `systems` (the registry's,
/// `shapeplan_problem::registry::SYSTEMS`).
pub fn motion(
    path: &Path,
    asked: Option<&SystemChoice>,
    systems: &[&'static Entry],
    limits: &Limits,
) -> Result<Motion, ViewError> {
    if !path.exists() {
        return Err(ViewError::input(
            &path.display().to_string(),
            "file",
            "does not exist (give an output folder of plan --out or simulate --out, or a file in one)",
        ));
    }
    let folder = if path.is_dir() {
        path.to_path_buf()
    } else {
        path.parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    };
    settle(&folder)?;
    let file: PathBuf = if path.is_dir() {
        ["plan.json", "plan.csv", "signals.csv"]
            .iter()
            .map(|n| path.join(n))
            .find(|p| p.exists())
            .ok_or_else(|| {
                ViewError::input(
                    &path.display().to_string(),
                    "folder",
                    "holds no plan.json, plan.csv or signals.csv (write one with plan --out or simulate --out)",
                )
            })?
    } else {
        path.to_path_buf()
    };
    let name = file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut m = if name.ends_with(".json") {
        plan_json(&file, asked, systems, limits)
    } else if name == "signals.csv" {
        signals_csv(&file, asked, systems, limits)
    } else if name.ends_with(".csv") {
        plan_csv(&file, asked, systems, limits)
    } else {
        Err(ViewError::input(
            &file.display().to_string(),
            "file",
            "not a plan.json, plan.csv or signals.csv",
        ))
    }?;
    let map = file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
        .join(MAP_FILE);
    if map.exists() {
        m.obstacles = obstacles(&map, limits)?;
    }
    Ok(m)
}

/// The map file a navigation writes beside its plan (`navigate --out`), whose obstacles a
/// motion read from that folder is drawn among.
pub const MAP_FILE: &str = "map.json";

/// Obstacles of one page at most.
pub const MAX_OBSTACLES: usize = 100_000;

/// The obstacles of a navigation's `map.json` ([`MapDoc`]), each checked: corners finite and
/// in order, a height finite and > 0 where given, at most [`MAX_OBSTACLES`]; errors name the
/// file and the field (`obstacles[2].max`).
pub fn obstacles(path: &Path, limits: &Limits) -> Result<Vec<ObstacleDoc>, ViewError> {
    let doc: MapDoc = json(path, Input::Map, limits)?;
    obstacles_of(&path.display().to_string(), doc)
}

/// The obstacles of a [`MapDoc`] read from `file`, checked as [`obstacles`] does.
pub fn obstacles_of(file: &str, doc: MapDoc) -> Result<Vec<ObstacleDoc>, ViewError> {
    if doc.obstacles.len() > MAX_OBSTACLES {
        return Err(ViewError::input(
            file,
            "obstacles",
            format!(
                "{} obstacles exceeds the page's cap of {MAX_OBSTACLES}",
                doc.obstacles.len()
            ),
        ));
    }
    for (k, o) in doc.obstacles.iter().enumerate() {
        let at = |f: &str| format!("obstacles[{k}].{f}");
        for (f, p) in [("min", o.min), ("max", o.max)] {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(ViewError::input(file, at(f), "must be finite"));
            }
        }
        if !(o.max[0] > o.min[0] && o.max[1] > o.min[1]) {
            return Err(ViewError::input(
                file,
                at("max"),
                format!("{:?} must be above and right of min {:?}", o.max, o.min),
            ));
        }
        if let Some(h) = o.height
            && !(h.is_finite() && h > 0.0)
        {
            return Err(ViewError::input(
                file,
                at("height"),
                format!("{h} must be a finite height > 0 (m), or null"),
            ));
        }
    }
    Ok(doc.obstacles)
}
