//! Sweeps from Python (crates/sweep, docs/sweeps.md): `shapeplan.sweep(problem, vary=[...])`
//! plans the grid as `shapeplan sweep` does (its keywords are the document's `[sweep]` keys,
//! read by the one converter) and returns a `Sweep` whose columns are numpy arrays of
//! sweep.csv's columns; `out` writes the CLI's files.

use crate::convert::json_to_py;
use crate::error::Failure;
use crate::montecarlo::{document_of, lay_keywords};
use crate::solve::off_gil;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use shapeplan_scenario::{Cmd, ScenarioError, check_uses};
use shapeplan_sweep::{COLUMNS, Column, PointRow, Sweep, Value};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// A sweep's result: its grid and one row per grid point.
#[pyclass(module = "shapeplan", name = "Sweep", frozen)]
pub struct PySweep {
    sweep: Sweep,
    rows: Vec<PointRow>,
}

fn write(sweep: &Sweep, rows: &[PointRow], out: &Path) -> Result<(), Failure> {
    let files = sweep
        .files(rows)
        .map_err(|e| Failure::at("out", e.to_string()))?;
    shapeplan_report::write_files(out, &files).map_err(|e| Failure::at("out", e.to_string()))?;
    Ok(())
}

#[pymethods]
impl PySweep {
    /// The varied settings' names, first outermost.
    #[getter]
    fn vary(&self) -> Vec<String> {
        self.sweep
            .axes
            .iter()
            .map(|a| a.setting.name().to_string())
            .collect()
    }

    /// sweep.csv's columns, one entry per grid point (grid order): `vary_<setting>` (float64
    /// for numbers, str for systems), then `system`, `duration_s`, `distance_m`, `status`,
    /// `error`, `iterations`, `j`, `rmse_world_m`, `rmse_theta_m`, `peak_lean_deg`,
    /// `peak_arm_deg`, `peak_acceleration_mps2`, `feasible`, `wall_time_s`. Numbers and counts
    /// are float64 with NaN where a point has none (no plan, or no arms), names str arrays
    /// ('' for none), `feasible` bool (False where no plan was made: `status == "error"`).
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let numpy = py.import("numpy")?;
        let out = PyDict::new(py);
        for (a, axis) in self.sweep.axes.iter().enumerate() {
            let name = format!("vary_{}", axis.setting.name());
            let values: Vec<&Value> = self.sweep.grid.iter().map(|g| &axis.values[g[a]]).collect();
            let array = match values.first() {
                Some(Value::System(_)) => {
                    let v: Vec<String> = values.iter().map(|v| v.to_string()).collect();
                    numpy.call_method1("array", (v, "U"))?
                }
                _ => {
                    let v: Vec<f64> = values
                        .iter()
                        .map(|v| match v {
                            Value::Number(x) => *x,
                            Value::System(_) => f64::NAN,
                        })
                        .collect();
                    PyArray1::from_vec(py, v).into_any()
                }
            };
            out.set_item(name, array)?;
        }
        let rows = &self.rows;
        for (name, column) in &COLUMNS {
            let array = match column {
                Column::Text(f) => {
                    let v: Vec<&str> = rows.iter().map(|r| f(r).unwrap_or("")).collect();
                    numpy.call_method1("array", (v, "U"))?
                }
                Column::Number(f) => {
                    let v: Vec<f64> = rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect();
                    PyArray1::from_vec(py, v).into_any()
                }
                Column::Whole(f) => {
                    let v: Vec<f64> = rows
                        .iter()
                        .map(|r| f(r).map_or(f64::NAN, |n| n as f64))
                        .collect();
                    PyArray1::from_vec(py, v).into_any()
                }
                Column::Flag(f) => {
                    let v: Vec<bool> = rows.iter().map(|r| f(r).unwrap_or(false)).collect();
                    PyArray1::from_vec(py, v).into_any()
                }
            };
            out.set_item(*name, array)?;
        }
        Ok(out)
    }

    /// sweep.csv, as text.
    fn csv(&self) -> String {
        self.sweep.csv(&self.rows)
    }

    /// What `shapeplan sweep --json` prints.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.sweep.json(&self.rows))
    }

    /// Writes sweep.csv and (when there is a figure) sweep.svg into folder `out`, as `shapeplan
    /// sweep --out` does, as one atomic set.
    fn write(&self, py: Python<'_>, out: PathBuf) -> PyResult<()> {
        py.detach(|| write(&self.sweep, &self.rows, &out))
            .map_err(PyErr::from)
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Sweep(vary={:?}, points={}, failed={})",
            self.vary(),
            self.rows.len(),
            self.rows.iter().filter(|r| r.status == "error").count()
        )
    }
}

/// Plans a problem over a grid of one or two settings, in parallel on the Rust side (the GIL
/// released, Ctrl-C raises `KeyboardInterrupt`), as `shapeplan sweep` does (docs/sweeps.md),
/// and returns a `Sweep` (`columns()`: numpy arrays of sweep.csv's columns; `to_dict()`: what
/// `--json` prints; `write(out)`).
///
/// `problem` is the base problem: a `shapeplan.Problem`, a dict of the scenario schema, the
/// path of a scenario file or a built-in scenario's name, or None (Table II's). `vary` is the
/// document's `sweep.vary`: a list of one or two `"SETTING=A:B:N"` or `"SETTING=v1,v2,.."`
/// strings (a single string is one setting); settings `duration`, `distance`, `body-share`,
/// `system`, or a parameter of the system. `out` is the output folder (`output.dir`; the
/// document's if it has one): sweep.csv and sweep.svg, the CLI's bytes (but the measured
/// `wall_time_s`). A grid point that cannot be planned is a row with status `error`; a bad
/// spec raises `shapeplan.Error` naming the setting before anything is planned.
#[pyfunction]
#[pyo3(signature = (problem=None, *, vary=None, out=None))]
pub fn sweep(
    py: Python<'_>,
    problem: Option<&Bound<'_, PyAny>>,
    vary: Option<&Bound<'_, PyAny>>,
    out: Option<&Bound<'_, PyAny>>,
) -> PyResult<PySweep> {
    let mut doc = document_of(problem)?;
    if let Some(v) = vary.filter(|v| !v.is_none()) {
        let list = match v.cast::<PyString>() {
            Ok(s) => PyList::new(py, [s])?.into_any(),
            Err(_) => v.clone(),
        };
        lay_keywords(&mut doc, "sweep", &[("vary", Some(&list))])?;
    }
    lay_keywords(&mut doc, "sweep", &[("out", out)])?;
    let scenario = |e: ScenarioError| PyErr::from(Failure::from_scenario(&e, true));
    let s = doc.scenario().map_err(scenario)?;
    check_uses(&s, Cmd::Sweep).map_err(scenario)?;
    let sweep = s.sweep().map_err(scenario)?;
    let dir = s.spec.output.dir.clone();
    // `out` is checked before the first plan, as the CLI's sweep does (issue 22).
    if let Some(dir) = &dir {
        shapeplan_report::atomic::check_output(dir, &["sweep.csv", "sweep.svg"])
            .map_err(|e| PyErr::from(Failure::at("out", e.to_string())))?;
    }
    off_gil(py, move |cancel| {
        // Only after a Ctrl-C, whose exception was raised instead.
        let Some(rows) = sweep.run_until(&|_| {}, &|| cancel.load(Ordering::Relaxed)) else {
            return Err(Failure::at("(sweep)", "stopped"));
        };
        if let Some(dir) = &dir {
            write(&sweep, &rows, dir)?;
        }
        Ok::<_, Failure>(PySweep { sweep, rows })
    })?
    .map_err(PyErr::from)
}
