//! Navigation from Python (crates/navigation, docs/navigation.md):
//! `shapeplan.navigate(path, out=None)` runs a navigation file as `shapeplan navigate FILE
//! [--out DIR]` does, with the GIL released, and returns a `Navigation` whose getters are
//! numpy arrays and whose `to_dict()` is the CLI's navigation.json (the same function builds
//! both, [`shapeplan_navigation::files::summary`]); `out` writes the CLI's files.

use crate::convert::{json_to_py, matrix, vector};
use crate::error::Failure;
use crate::results::PyPlan;
use crate::solve::off_gil;
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use shapeplan_navigation::files::{names, summary, with_map};
use shapeplan_navigation::{Map, MapError, NavError, Navigated, load, navigate as run, problem};
use shapeplan_report::ReportError;
use std::path::{Path, PathBuf};

/// A map error's field, where it is one (`navigation.goal`, `map.boxes[0].max`, `system`);
/// None for the placeholders of a whole file (`(file)`) or a TOML line (`line 3`).
fn map_field(e: &MapError) -> Option<String> {
    let f = &e.field;
    (!(f.is_empty() || f.starts_with('(') || f.starts_with("line "))).then(|| f.clone())
}

impl From<&NavError> for Failure {
    fn from(e: &NavError) -> Self {
        let field = match e {
            NavError::Map(m) => map_field(m),
            NavError::Problem(p) => Failure::from(p).field,
            NavError::Planar { .. } => Some("map".into()),
            NavError::LineMap { .. } => Some("map.line".into()),
            NavError::NoTiming { .. } => Some("navigation".into()),
        };
        Self {
            message: e.to_string(),
            field,
        }
    }
}

fn report_failure(e: ReportError) -> Failure {
    Failure::at("out", e)
}

/// Writes the navigation's files (the map's figure and obstacles too) into `out` as one
/// atomic set.
fn write(n: &Navigated, map: &Map, out: &Path) -> Result<(), Failure> {
    let files = with_map(n, map).map_err(|e| Failure::at("out", e))?;
    shapeplan_report::write_files(out, &files).map_err(report_failure)?;
    Ok(())
}

/// A navigation: the route, the timing found, its plan and the planned footprint's clearance
/// along it.
#[pyclass(module = "shapeplan", name = "Navigation", frozen)]
pub struct PyNavigation {
    nav: Navigated,
    /// The map navigated, for the files that draw it (map.svg, map.json).
    map: Map,
}

#[pymethods]
impl PyNavigation {
    /// The system's registry name.
    #[getter]
    fn system(&self) -> &str {
        self.nav.planned.system.name
    }
    /// The route's vertices, world x, y, m, (vertices, 2): the start first, the goal last.
    #[getter]
    fn route<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.nav.route.points;
        matrix(
            py,
            &DMatrix::from_row_iterator(p.len(), 2, p.iter().flatten().copied()),
        )
    }
    /// The route's length, m.
    #[getter]
    fn route_length(&self) -> f64 {
        self.nav.route.length()
    }
    /// The clearance the route was searched for: footprint radius at rest + margin + the
    /// map's slack, m.
    #[getter]
    fn inflation(&self) -> f64 {
        self.nav.route.inflation
    }
    /// The footprint's radius at rest about the ground reference, m.
    #[getter]
    fn footprint_radius(&self) -> f64 {
        self.nav.radius
    }
    /// The margin kept, m.
    #[getter]
    fn margin(&self) -> f64 {
        self.nav.margin
    }
    /// The linear region's acceleration bound the durations start from, m/s².
    #[getter]
    fn acceleration_bound(&self) -> f64 {
        self.nav.acceleration
    }
    /// The fastest timing that holds, as a factor on the durations at `acceleration_bound`.
    #[getter]
    fn scale(&self) -> f64 {
        self.nav.scale
    }
    /// The motion's duration (the desired trajectory's at `scale`), s.
    #[getter]
    fn duration(&self) -> f64 {
        self.nav.planned.desired.duration()
    }
    /// The plan's sample times, s (clearance.csv's `t_s`).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.nav.planned.plan.t)
    }
    /// The planned footprint's clearance at each sample of `t`, m (clearance.csv's
    /// `clearance_m`).
    #[getter]
    fn clearance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.nav.clearance)
    }
    /// The least of `clearance`, m.
    #[getter]
    fn min_clearance(&self) -> f64 {
        self.nav.min_clearance()
    }
    /// The plan at that timing, a `shapeplan.Plan` (its `world` is clearance.csv's x, y).
    #[getter]
    fn plan(&self) -> PyPlan {
        PyPlan {
            planned: self.nav.planned.clone(),
        }
    }
    /// Every timing tried, in order: dicts of `scale`, `duration_s`, `holds`, `verdict`.
    #[getter]
    fn tries<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &summary(&self.nav)["tries"])
    }
    /// navigation.json, as `shapeplan navigate --json` prints it (the same function builds
    /// both).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &summary(&self.nav))
    }
    /// Writes the CLI's files (plan.csv, plan.json, route.csv, clearance.csv, map.svg,
    /// map.json, navigation.json) into folder `out`, as one atomic set.
    fn write(&self, py: Python<'_>, out: PathBuf) -> PyResult<()> {
        py.detach(|| write(&self.nav, &self.map, &out))
            .map_err(PyErr::from)
    }

    fn __repr__(&self) -> String {
        format!(
            "Navigation(system={:?}, route_length={:.3}, duration={:.3}, scale={:.3}, min_clearance={:.3})",
            self.system(),
            self.route_length(),
            self.duration(),
            self.nav.scale,
            self.nav.min_clearance()
        )
    }
}

/// Navigates a navigation file (its `[map]`, `[navigation]` and optional `system`;
/// docs/navigation.md) as `shapeplan navigate FILE [--out DIR]` does, with the GIL released
/// (Ctrl-C raises `KeyboardInterrupt`), and returns a `Navigation`. `out` is a folder for the
/// CLI's files, checked before the work. A bad map, an unreachable goal, a planar system or no
/// timing that holds raise `shapeplan.Error` with the CLI's message and the field it names.
#[pyfunction]
#[pyo3(signature = (path, *, out=None))]
pub fn navigate(py: Python<'_>, path: PathBuf, out: Option<PathBuf>) -> PyResult<PyNavigation> {
    if let Some(dir) = &out {
        shapeplan_report::atomic::check_output(dir, &names())
            .map_err(|e| PyErr::from(report_failure(e)))?;
    }
    off_gil(py, move |_| {
        let name = path.display().to_string();
        let fail = |e: NavError| Failure::from(&e);
        // Python has no `--limit`: the default caps.
        let limits = shapeplan_problem::Limits::default();
        let (nav, map) = load(&path, &limits).map_err(|e| fail(e.into()))?;
        let problem = problem(&nav, &name, &limits).map_err(|e| fail(e.into()))?;
        let n = run(&problem, &map, &nav.navigation, &name).map_err(fail)?;
        if let Some(dir) = &out {
            write(&n, &map, dir)?;
        }
        Ok::<_, Failure>(PyNavigation { nav: n, map })
    })?
    .map_err(PyErr::from)
}
