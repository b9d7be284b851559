//! Navigation from Python (crates/navigation, docs/navigation.md):
//! `shapeplan.navigate(path, out=None, simulate=False)` runs a navigation file as `shapeplan
//! navigate FILE [--out DIR] [--simulate]` does, with the GIL released, and returns a
//! `Navigation` whose getters are numpy arrays and whose `to_dict()` is the CLI's
//! navigation.json (the same function builds both, [`shapeplan_navigation::files::summary`]),
//! or with `simulate` the closed loop's drive.json ([`shapeplan_navigation::drive_files::summary`]);
//! `out` writes the CLI's files.

use crate::convert::{json_to_py, matrix, vector};
use crate::error::Failure;
use crate::results::{PyPlan, PySimulation};
use crate::solve::off_gil;
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use shapeplan_navigation::files::{names, summary, with_map};
use shapeplan_navigation::{
    Driven, Map, MapError, NavError, Navigated, drive, drive_files, load, movers, navigate as run,
    problem,
};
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

/// Writes the navigation's files (the map's figure and obstacles too; with the closed loop
/// `driven`, the run's files as `navigate --simulate --out` writes them) into `out` as one
/// atomic set.
/// `name` is the navigation file's, as the CLI names the run in its files.
fn write(
    n: &Navigated,
    map: &Map,
    driven: Option<&Driven>,
    name: &str,
    out: &Path,
) -> Result<(), Failure> {
    let files = match driven {
        Some(d) => drive_files::files(d, name).map_err(|e| Failure::at("out", e))?,
        None => with_map(n, map).map_err(|e| Failure::at("out", e))?,
    };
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
    /// The closed-loop run (`simulate=True`).
    driven: Option<Box<Driven>>,
    /// The navigation file, as given (the run's name in its files).
    name: String,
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
    /// The ball's (the ground body's) own clearance at each sample of `t`, m: the clearance
    /// if the leaning body and the arms were ignored (clearance.csv's `ground_clearance_m`).
    #[getter]
    fn ground_clearance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.nav.ground_clearance)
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
    /// both); with `simulate=True`, drive.json, as `shapeplan navigate --simulate --json`
    /// prints it.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match &self.driven {
            Some(d) => json_to_py(py, &drive_files::summary(d)),
            None => json_to_py(py, &summary(&self.nav)),
        }
    }
    /// The closed-loop run (`simulate=True`), a `shapeplan.Simulation`; None otherwise.
    #[getter]
    fn simulation(&self) -> Option<PySimulation> {
        self.driven.as_ref().map(|d| PySimulation {
            simulated: d.simulated.clone(),
        })
    }
    /// The simulated footprint's clearance to the map at every control tick, m
    /// (`simulate=True`; sim_clearance.csv's); None otherwise.
    #[getter]
    fn simulated_clearance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.driven
            .as_ref()
            .map(|d| vector(py, &d.static_clearance))
    }
    /// Writes the CLI's files (plan.csv, plan.json, route.csv, clearance.csv, map.svg,
    /// map.json, navigation.json; with `simulate=True` also the run's, as `navigate --simulate
    /// --out`) into folder `out`, as one atomic set.
    fn write(&self, py: Python<'_>, out: PathBuf) -> PyResult<()> {
        py.detach(|| {
            write(
                &self.nav,
                &self.map,
                self.driven.as_deref(),
                &self.name,
                &out,
            )
        })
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
/// docs/navigation.md) as `shapeplan navigate FILE [--out DIR] [--simulate]` does, with the
/// GIL released (Ctrl-C raises `KeyboardInterrupt`), and returns a `Navigation`. `out` is a
/// folder for the CLI's files, checked before the work; `simulate` runs the navigation closed
/// loop among the file's movers, replanning as its `[avoidance]` says (the CLI's `--simulate`).
/// A bad map, an unreachable goal, a planar system or no timing that holds raise
/// `shapeplan.Error` with the CLI's message and the field it names.
#[pyfunction]
#[pyo3(signature = (path, *, out=None, simulate=false))]
pub fn navigate(
    py: Python<'_>,
    path: PathBuf,
    out: Option<PathBuf>,
    simulate: bool,
) -> PyResult<PyNavigation> {
    if let Some(dir) = &out {
        let all = if simulate {
            drive_files::names()
        } else {
            names()
        };
        shapeplan_report::atomic::check_output(dir, &all)
            .map_err(|e| PyErr::from(report_failure(e)))?;
    }
    off_gil(py, move |_| {
        let name = path.display().to_string();
        let fail = |e: NavError| Failure::from(&e);
        // Python has no `--limit`: the default caps.
        let limits = shapeplan_problem::Limits::default();
        let (nav, map) = load(&path, &limits).map_err(|e| fail(e.into()))?;
        let movers = movers(&nav.movers, &name).map_err(|e| fail(e.into()))?;
        let problem = problem(&nav, &name, &limits).map_err(|e| fail(e.into()))?;
        let (n, driven) = if simulate {
            let d = drive(
                &problem,
                &map,
                &nav.navigation,
                &movers,
                &nav.avoidance,
                &name,
            )
            .map_err(fail)?;
            (d.navigated.clone(), Some(Box::new(d)))
        } else {
            (
                run(&problem, &map, &nav.navigation, &name).map_err(fail)?,
                None,
            )
        };
        if let Some(dir) = &out {
            write(&n, &map, driven.as_deref(), &name, dir)?;
        }
        Ok::<_, Failure>(PyNavigation {
            nav: n,
            map,
            driven,
            name,
        })
    })?
    .map_err(PyErr::from)
}
