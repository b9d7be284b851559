//! Reading what the CLI writes back into a [`Motion`]: a plan folder (`plan.json`, or
//! `plan.csv`) or a simulation folder (`signals.csv`, its system named by `summary.json`).
//! Every problem is one error naming the file and the field: a missing file, a truncated or
//! malformed one, a non-finite number, or a file of another system than the one asked for.

use crate::error::ViewError;
use crate::motion::{Kind, Motion, choice_of};
use nalgebra::DMatrix;
use serde_json::Value;
use shapeplan_planner::LinearLimits;
use shapeplan_problem::{SystemChoice, SystemInfo, registry};
use std::path::{Path, PathBuf};

const AXES: [&str; 2] = ["x", "y"];

fn read(path: &Path) -> Result<String, ViewError> {
    std::fs::read_to_string(path).map_err(|e| {
        ViewError::input(
            &path.display().to_string(),
            "file",
            format!("cannot read: {e}"),
        )
    })
}

/// The system a file names, checked against the one asked for (if any): same name, and the
/// asked-for choice (its preset and overrides) wins.
fn resolve(
    file: &str,
    named: Option<&str>,
    preset: Option<&str>,
    asked: Option<&SystemChoice>,
) -> Result<SystemChoice, ViewError> {
    match (named, asked) {
        (Some(n), Some(a)) if n != a.entry.name => Err(ViewError::input(
            file,
            "system",
            format!("the file is of system `{n}`, not `{}`", a.entry.name),
        )),
        (_, Some(a)) => Ok(a.clone()),
        (Some(n), None) => {
            let entry =
                registry::find(n).map_err(|e| ViewError::input(file, "system", e.to_string()))?;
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

/// A `samples.*` field of `plan.json`: rows × `width` finite numbers.
fn matrix(
    file: &str,
    doc: &Value,
    key: &str,
    rows: usize,
    width: usize,
) -> Result<DMatrix<f64>, ViewError> {
    let field = format!("samples.{key}");
    let bad = |reason: String| ViewError::input(file, field.clone(), reason);
    let list = doc["samples"][key]
        .as_array()
        .ok_or_else(|| bad("missing (an array of rows)".into()))?;
    if list.len() != rows {
        return Err(bad(format!(
            "{} rows, but samples.t has {rows}",
            list.len()
        )));
    }
    let mut m = DMatrix::zeros(rows, width);
    for (k, row) in list.iter().enumerate() {
        let row = row
            .as_array()
            .ok_or_else(|| bad(format!("row {k} is not an array")))?;
        if row.len() != width {
            return Err(bad(format!(
                "row {k} has {} values, but the system needs {width} (a file of another system?)",
                row.len()
            )));
        }
        for (i, v) in row.iter().enumerate() {
            m[(k, i)] = v
                .as_f64()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(format!("row {k}, value {i}: `{v}` is not a finite number")))?;
        }
    }
    Ok(m)
}

/// A plan from `plan.json`.
pub fn plan_json(path: &Path, asked: Option<&SystemChoice>) -> Result<Motion, ViewError> {
    let file = path.display().to_string();
    let text = read(path)?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| ViewError::input(&file, "JSON", format!("{e} (truncated or not JSON)")))?;
    let choice = resolve(&file, doc["system"].as_str(), doc["preset"].as_str(), asked)?;
    let sys = info(&file, &choice)?;
    let (nx, ns) = (sys.positions().len(), sys.shapes().len());
    let t_list = doc["samples"]["t"]
        .as_array()
        .ok_or_else(|| ViewError::input(&file, "samples.t", "missing (an array of times)"))?;
    let t = t_list
        .iter()
        .enumerate()
        .map(|(k, v)| {
            v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                ViewError::input(
                    &file,
                    "samples.t",
                    format!("value {k}: `{v}` is not a finite number"),
                )
            })
        })
        .collect::<Result<Vec<f64>, _>>()?;
    let m = t.len();
    let qx = matrix(&file, &doc, "qx", m, nx)?;
    let qs = matrix(&file, &doc, "qs", m, ns)?;
    let q = DMatrix::from_fn(m, nx + ns, |k, i| {
        if i < nx { qx[(k, i)] } else { qs[(k, i - nx)] }
    });
    Ok(Motion {
        title: title_of(path),
        system: choice_of(&sys).unwrap_or(choice),
        kind: Kind::Plan,
        t,
        q,
        world_desired: matrix(&file, &doc, "world_desired", m, nx)?,
        world_planned: matrix(&file, &doc, "world", m, nx)?,
        world_actual: None,
        compensation: None,
        torque: None,
        limits: LinearLimits::default(),
    })
}

/// A CSV table with a header, every field a finite number.
struct Table {
    file: String,
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &Path) -> Result<Self, ViewError> {
        let file = path.display().to_string();
        let text = read(path)?;
        if !text.ends_with('\n') {
            return Err(ViewError::input(
                &file,
                "end",
                "the last line is cut off (truncated file)",
            ));
        }
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .filter(|h| !h.is_empty())
            .ok_or_else(|| ViewError::input(&file, "header", "empty file"))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != header.len() {
                return Err(ViewError::input(
                    &file,
                    format!("line {}", k + 2),
                    format!(
                        "{} fields, the header has {} (truncated?)",
                        fields.len(),
                        header.len()
                    ),
                ));
            }
            let row = fields
                .iter()
                .zip(&header)
                .map(|(f, h)| {
                    f.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            ViewError::input(
                                &file,
                                format!("line {}, column {h}", k + 2),
                                format!("`{f}` is not a finite number"),
                            )
                        })
                })
                .collect::<Result<Vec<f64>, _>>()?;
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(ViewError::input(
                &file,
                "rows",
                "no samples after the header",
            ));
        }
        Ok(Self { file, header, rows })
    }

    fn col(&self, name: &str) -> Result<Vec<f64>, ViewError> {
        let i = self.header.iter().position(|h| h == name).ok_or_else(|| {
            ViewError::input(
                &self.file,
                format!("column {name}"),
                "missing (a file of another system?)",
            )
        })?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }

    fn cols(&self, names: &[String]) -> Result<DMatrix<f64>, ViewError> {
        let cols = names
            .iter()
            .map(|n| self.col(n))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(DMatrix::from_fn(self.rows.len(), names.len(), |k, i| {
            cols[i][k]
        }))
    }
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
fn sibling_system(path: &Path, name: &str) -> Result<Option<(String, Option<String>)>, ViewError> {
    let side = path.with_file_name(name);
    if !side.exists() {
        return Ok(None);
    }
    let file = side.display().to_string();
    let doc: Value = serde_json::from_str(&read(&side)?)
        .map_err(|e| ViewError::input(&file, "JSON", format!("{e} (truncated or not JSON)")))?;
    let sys = doc["system"]
        .as_str()
        .ok_or_else(|| ViewError::input(&file, "system", "missing"))?;
    Ok(Some((
        sys.to_string(),
        doc["preset"].as_str().map(str::to_string),
    )))
}

fn with_sibling(
    path: &Path,
    sibling: &str,
    asked: Option<&SystemChoice>,
) -> Result<SystemChoice, ViewError> {
    let file = path.display().to_string();
    match sibling_system(path, sibling)? {
        Some((name, preset)) => resolve(
            &path.with_file_name(sibling).display().to_string(),
            Some(&name),
            preset.as_deref(),
            asked,
        ),
        None => resolve(&file, None, None, asked),
    }
}

/// A plan from `plan.csv` (the system from `plan.json` beside it, or `asked`).
pub fn plan_csv(path: &Path, asked: Option<&SystemChoice>) -> Result<Motion, ViewError> {
    let file = path.display().to_string();
    let choice = with_sibling(path, "plan.json", asked)?;
    let sys = info(&file, &choice)?;
    let table = Table::read(path)?;
    let pos = sys.positions();
    let axes = &AXES[..pos.len()];
    let names =
        |f: &dyn Fn(&str) -> String, list: &[&str]| list.iter().map(|n| f(n)).collect::<Vec<_>>();
    let mut qnames = names(&|n| n.to_string(), &pos);
    qnames.extend(names(&|n| n.to_string(), &sys.shapes()));
    Ok(Motion {
        title: title_of(path),
        kind: Kind::Plan,
        t: table.col("t")?,
        q: table.cols(&qnames)?,
        world_desired: table.cols(&names(&|a| format!("world_{a}_desired"), axes))?,
        world_planned: table.cols(&names(&|a| format!("world_{a}"), axes))?,
        world_actual: None,
        compensation: None,
        torque: None,
        limits: LinearLimits::default(),
        system: choice,
    })
}

/// A simulation from `signals.csv` (the system from `summary.json` beside it, or `asked`).
pub fn signals_csv(path: &Path, asked: Option<&SystemChoice>) -> Result<Motion, ViewError> {
    let file = path.display().to_string();
    let choice = with_sibling(path, "summary.json", asked)?;
    let sys = info(&file, &choice)?;
    let table = Table::read(path)?;
    let axes = &AXES[..sys.positions().len()];
    let names: Vec<&str> = sys.coordinates.iter().map(|c| c.name).collect();
    let each =
        |f: &dyn Fn(&str) -> String, list: &[&str]| list.iter().map(|n| f(n)).collect::<Vec<_>>();
    Ok(Motion {
        title: title_of(path),
        kind: Kind::Simulation,
        t: table.col("t")?,
        q: table.cols(&each(&|n| n.to_string(), &names))?,
        world_desired: table.cols(&each(&|a| format!("{a}_desired"), axes))?,
        world_planned: table.cols(&each(&|a| format!("{a}_planned"), axes))?,
        world_actual: Some(table.cols(&each(&|a| format!("{a}_sim"), axes))?),
        compensation: Some(table.cols(&each(&|n| format!("{n}_comp"), &sys.shapes()))?),
        torque: Some(table.cols(&each(&|n| format!("tau_{n}"), &sys.inputs()))?),
        limits: LinearLimits::default(),
        system: choice,
    })
}

/// A motion from `path`: a folder holding `plan.json`, `plan.csv` or `signals.csv` (in that
/// order of preference), or one of those files. `asked` is the system the user named, if any.
pub fn motion(path: &Path, asked: Option<&SystemChoice>) -> Result<Motion, ViewError> {
    if !path.exists() {
        return Err(ViewError::input(
            &path.display().to_string(),
            "file",
            "does not exist (give an output folder of plan --out or simulate --out, or a file in one)",
        ));
    }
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
    if name.ends_with(".json") {
        plan_json(&file, asked)
    } else if name == "signals.csv" {
        signals_csv(&file, asked)
    } else if name.ends_with(".csv") {
        plan_csv(&file, asked)
    } else {
        Err(ViewError::input(
            &file.display().to_string(),
            "file",
            "not a plan.json, plan.csv or signals.csv",
        ))
    }
}
