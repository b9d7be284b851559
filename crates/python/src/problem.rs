//! `shapeplan.Problem`: the typed problem, from a dict, keyword arguments, TOML text or a
//! scenario file. Every form goes down the scenario file's path (a dict becomes TOML first),
//! so the checks and the errors are the file's (docs/scenarios.md).

use crate::convert::{json_to_py, to_toml, vector};
use crate::error::Failure;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shapeplan_problem::Problem;
use shapeplan_scenario::Document;

/// A problem: system (preset, `set` overrides), desired trajectory, contributions,
/// constrained shapes, planner, collocation and simulation settings: the scenario file's
/// schema (docs/scenarios.md) as a dict or keyword arguments.
///
/// `Problem({"system": "cart-pole", "trajectory": {"kind": "line", "to": [1.0], "duration": 4.0}})`
/// or `Problem(system="cart-pole", planner={"dt": 0.02})`; `Problem()` is Table II's (2 m
/// in 5 s on the ballbot). Errors raise `shapeplan.Error` with the file's message (without
/// a line: a dict has none) and `field`.
#[pyclass(module = "shapeplan", name = "Problem", frozen)]
#[derive(Clone)]
pub struct PyProblem {
    /// The typed problem.
    pub problem: Problem,
    /// Its document: the functions that take more of it than the problem (`montecarlo`,
    /// `sweep`) lay their keywords onto it.
    pub doc: Document,
}

/// `doc` read into a problem; `located`: errors keep `file:line:column`. A navigation
/// document (`[map]` and `[navigation]`) is navigated, and its route's desired trajectory is
/// the problem's, as `shapeplan simulate --scenario FILE` does ([`navigated`]).
fn from_document(doc: Document, located: bool) -> Result<PyProblem, Failure> {
    let s = doc
        .clone()
        .scenario()
        .map_err(|e| Failure::from_scenario(&e, located))?;
    let mut problem = s
        .problem()
        .map_err(|e| Failure::from_scenario(&e, located))?;
    navigated(&s, &mut problem, located)?;
    Ok(PyProblem { problem, doc })
}

/// Navigates `s`'s `[map]` and `[navigation]`, if it has them, with `problem`'s system and
/// settings, and makes the route's desired trajectory `problem`'s: the CLI's navigation
/// scenario (docs/navigation.md, "Navigation scenarios"), through the same library call, so a
/// problem from a navigation file is never the default trajectory with the map dropped. A
/// ROS map the `[map]` names is read relative to the file's folder. One of the two tables
/// without the other, a `[trajectory]` beside them, and `[[movers]]` / `[avoidance]` (which
/// only `shapeplan.navigate(path, simulate=True)` runs) are refused at their key.
pub(crate) fn navigated(
    s: &shapeplan_scenario::Scenario,
    problem: &mut Problem,
    located: bool,
) -> Result<(), Failure> {
    shapeplan_scenario::check_navigation_tables(s, "a shapeplan.Problem")
        .map_err(|e| Failure::from_scenario(&e, located))?;
    let Some(text) = s.navigation_text() else {
        return Ok(());
    };
    let file = s.file();
    let base = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new("."));
    // An error about the document's own `[map]` or `[navigation]` at its line and column, as
    // under the CLI; one about a ROS map's files names those.
    shapeplan_navigation::scenario::navigate_into(problem, &text, file, base)
        .map(|_| ())
        .map_err(|e| match s.placed(&e.to_string()) {
            Some(placed) => Failure::from_scenario(&placed, located),
            None => Failure::from(&e),
        })
}

/// `text` (named `file`) read as a scenario; `located`: errors keep `file:line:column`.
fn from_text(file: &str, text: &str, located: bool) -> Result<PyProblem, Failure> {
    let doc = Document::parse(file, text).map_err(|e| Failure::from_scenario(&e, located))?;
    from_document(doc, located)
}

impl PyProblem {
    /// The desired trajectory and its samples every `dt` s (default: the planner's step).
    fn sampled(
        &self,
        dt: Option<f64>,
    ) -> PyResult<(
        shapeplan_trajectory::Trajectory,
        shapeplan_trajectory::Samples,
    )> {
        let desired = self.problem.desired().map_err(spec)?;
        let dt = dt.unwrap_or_else(|| self.problem.planner.dt());
        let samples = desired
            .sample(dt)
            .map_err(|e| Failure::at("dt", e.to_string()))?;
        Ok((desired, samples))
    }

    /// A problem from a Python dict of the scenario schema.
    pub fn from_dict(spec: &Bound<'_, PyAny>) -> Result<Self, Failure> {
        let value = to_toml(spec, "", 0)?;
        let toml::Value::Table(table) = value else {
            return Err(Failure::at(
                "(dict)",
                "a problem is a dict of the scenario schema",
            ));
        };
        let text = toml::to_string(&table)
            .map_err(|e| Failure::at("(dict)", format!("cannot be written as TOML: {e}")))?;
        from_text("<dict>", &text, false)
    }

    /// A problem from what a front-end function was given: a `Problem`, a dict, or None
    /// (Table II's), with keyword arguments laid over a dict.
    pub fn coerce(
        value: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let value = value.filter(|v| !v.is_none());
        let kwargs = kwargs.filter(|k| !k.is_empty());
        if let Some(v) = value
            && let Ok(p) = v.cast::<PyProblem>()
        {
            if kwargs.is_some() {
                return Err(Failure::at(
                    "(arguments)",
                    "give a Problem or a dict with keyword arguments, not both",
                )
                .into());
            }
            return Ok(p.get().clone());
        }
        // A scenario file's path or a built-in scenario's name, as `--scenario NAME|FILE`, the
        // keywords laid over it as flags are.
        if let Some(v) = value
            && (v.is_instance_of::<pyo3::types::PyString>() || v.hasattr("__fspath__")?)
        {
            let path: std::path::PathBuf = v.extract()?;
            let mut doc = Document::scenario_named(
                &path.to_string_lossy(),
                &shapeplan_problem::Limits::default(),
            )
            .map_err(|e| Failure::from_scenario(&e, true))?;
            for (k, x) in kwargs.into_iter().flat_map(|k| k.iter()) {
                let key: String = k.extract()?;
                let value = crate::convert::to_toml(&x, &key, 0)?;
                doc.set(
                    &key,
                    shapeplan_scenario::grammar::inline(&value),
                    shapeplan_scenario::Origin::Keyword(key.clone()),
                )
                .map_err(|e| Failure::from_scenario(&e, true))?;
            }
            return Ok(from_document(doc, true)?);
        }
        let py = match (value, kwargs) {
            (Some(v), _) => v.py(),
            (None, Some(k)) => k.py(),
            (None, None) => return Ok(from_document(Document::new(), true)?),
        };
        let merged = PyDict::new(py);
        if let Some(v) = value {
            let d = v.cast::<PyDict>().map_err(|_| {
                Failure::at(
                    "(problem)",
                    "expected a shapeplan.Problem, a dict, a scenario file's path or name, or None",
                )
            })?;
            merged.update(d.as_mapping())?;
        }
        if let Some(k) = kwargs {
            merged.update(k.as_mapping())?;
        }
        // A `System` stands for its name, preset and overrides (the file's three keys).
        if let Some(v) = merged.get_item("system")?
            && let Ok(sys) = v.cast::<crate::system::System>()
        {
            let choice = sys.get().choice();
            merged.set_item("system", choice.entry.name)?;
            merged.set_item("preset", choice.preset_name())?;
            let set = PyDict::new(py);
            for (k, x) in &choice.overrides {
                set.set_item(k, x)?;
            }
            merged.set_item("set", set)?;
        }
        Ok(Self::from_dict(merged.as_any())?)
    }
}

#[pymethods]
impl PyProblem {
    #[new]
    #[pyo3(signature = (spec=None, **kwargs))]
    fn new(spec: Option<&Bound<'_, PyAny>>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::coerce(spec, kwargs)
    }

    /// A problem from TOML text (`name` is the file name its errors give, with line and
    /// column).
    #[staticmethod]
    #[pyo3(signature = (text, name="<toml>"))]
    fn from_toml(text: &str, name: &str) -> PyResult<Self> {
        Ok(from_text(name, text, true)?)
    }

    /// A problem from a scenario file (examples/scenarios/*.toml) or a built-in scenario's
    /// name (`"body-line"`), as `--scenario NAME|FILE`; errors name the file, line, column
    /// and field. A navigation file (`[map]` and `[navigation]`, examples/maps/room.toml) is
    /// navigated, and its route's desired trajectory is the problem's.
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        let doc = Document::scenario_named(
            &path.to_string_lossy(),
            &shapeplan_problem::Limits::default(),
        )
        .map_err(|e| Failure::from_scenario(&e, true))?;
        Ok(from_document(doc, true)?)
    }

    /// The system's registry name.
    #[getter]
    fn system(&self) -> &'static str {
        self.problem.system.entry.name
    }

    /// Duration of the desired motion, s.
    #[getter]
    fn duration(&self) -> PyResult<f64> {
        Ok(self.problem.desired().map_err(spec)?.duration())
    }

    /// The desired trajectory sampled every `dt` s (default: the planner's step): a dict of
    /// `t` (samples,) and `position`, `velocity`, `acceleration`, `jerk`, `snap`
    /// (samples × 2, world x and y) as numpy arrays.
    #[pyo3(signature = (dt=None))]
    fn desired<'py>(&self, py: Python<'py>, dt: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
        let (_, samples) = self.sampled(dt)?;
        let out = PyDict::new(py);
        out.set_item("t", vector(py, &samples.t))?;
        for (k, name) in ["position", "velocity", "acceleration", "jerk", "snap"]
            .iter()
            .enumerate()
        {
            let rows: Vec<Vec<f64>> = samples
                .jets
                .iter()
                .map(|j| vec![j.d[k].x, j.d[k].y])
                .collect();
            out.set_item(*name, PyArray2::from_vec2(py, &rows)?)?;
        }
        Ok(out)
    }

    /// The constrained shapes' profiles at the desired trajectory's sample times (every `dt`
    /// s, default the planner's step), `{shape: (samples,) array of radians}`.
    #[pyo3(signature = (dt=None))]
    fn profiles<'py>(&self, py: Python<'py>, dt: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
        let (desired, samples) = self.sampled(dt)?;
        let t = samples.t;
        let out = PyDict::new(py);
        for (i, c) in self.problem.constraints.iter().enumerate() {
            let traj = c
                .profile
                .trajectory(desired.duration())
                .map_err(|e| Failure::at(format!("constrain[{i}]"), e))?;
            let rad: Vec<f64> = t.iter().map(|&tk| traj.eval(tk).d[0].x).collect();
            out.set_item(&c.shape, vector(py, &rad))?;
        }
        Ok(out)
    }

    /// Plans the problem (Algorithm 1); `shapeplan.plan(self)`.
    fn plan(slf: &Bound<'_, Self>) -> PyResult<crate::results::PyPlan> {
        crate::solve::run_plan(slf.py(), slf.get().problem.clone())
    }

    /// Solves it with the direct-collocation baseline; `shapeplan.collocate(self)`.
    fn collocate(slf: &Bound<'_, Self>) -> PyResult<crate::results::PyCollocation> {
        crate::solve::run_collocate(slf.py(), slf.get().problem.clone())
    }

    /// Plans and simulates it closed loop; `shapeplan.simulate(self)`.
    fn simulate(slf: &Bound<'_, Self>) -> PyResult<crate::results::PySimulation> {
        crate::solve::run_simulate(slf.py(), slf.get().problem.clone())
    }

    /// The planner's settings as the run uses them (`dt`, `max_iters`, …), a dict.
    #[getter]
    fn planner<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = &self.problem.planner;
        json_to_py(
            py,
            &serde_json::json!({
                "dt": r.dt(),
                "max_iters": r.max_iters(),
                "j_tolerance": r.j_tolerance(),
                "step_tolerance": r.step_tolerance(),
                "allow_nonlinear": r.allow_nonlinear(),
                "contributions": r.contributions().pairs().iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
            }),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Problem(system={:?}, preset={:?}, duration={})",
            self.problem.system.entry.name,
            self.problem.system.preset_name(),
            self.problem.desired().map_or(f64::NAN, |d| d.duration())
        )
    }
}

fn spec(e: shapeplan_problem::SpecError) -> PyErr {
    Failure::at(e.field, e.reason).into()
}
