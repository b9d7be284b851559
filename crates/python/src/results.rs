//! What plan, collocate and simulate return: the Rust results kept whole, with getters that
//! turn them into Python values and numpy arrays on access (so a call pays for no
//! conversion it does not use), and `to_dict()` = the CLI's `--json` document.

use crate::convert::{json_to_py, matrix, vector};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use shapeplan_problem::{Collocated, Planned, Simulated};
use shapeplan_report::simulation::Reference;

/// A plan (Algorithm 1): status, iterations, J, RMSEs, the gain K, feasibility, warnings and
/// the sampled trajectories as numpy arrays (one row per sample).
#[pyclass(module = "shapeplan", name = "Plan", frozen)]
pub struct PyPlan {
    /// The Rust result.
    pub planned: Planned,
}

#[pymethods]
impl PyPlan {
    /// `converged`, `max-iterations` or `failed` (not converging is a status, not an error).
    #[getter]
    fn status(&self) -> &'static str {
        self.planned.plan.status.as_str()
    }
    /// The status's reason, for people.
    #[getter]
    fn status_detail(&self) -> String {
        shapeplan_report::plan::status_detail(&self.planned.plan.status).to_string()
    }
    /// Iterations taken.
    #[getter]
    fn iterations(&self) -> u64 {
        self.planned.plan.iterations
    }
    /// Final objective J (m² for the position objective).
    #[getter]
    fn j(&self) -> f64 {
        self.planned.plan.j
    }
    /// J per iteration, from J(K⁰).
    #[getter]
    fn j_history<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.planned.plan.j_history)
    }
    /// RMS world-position error, m.
    #[getter]
    fn rmse_world(&self) -> f64 {
        self.planned.plan.rmse_world
    }
    /// RMS `q_x` error in metres (r_w·θ for ballbots).
    #[getter]
    fn rmse_theta(&self) -> f64 {
        self.planned.plan.rmse_theta
    }
    /// Wall time of the optimisation, s.
    #[getter]
    fn wall_time_s(&self) -> f64 {
        self.planned.plan.wall_time.as_secs_f64()
    }
    /// The optimised gain K, n_s × n_x.
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.k)
    }
    /// The initial gain K⁰_qx, n_s × n_x.
    #[getter]
    fn k0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.k0)
    }
    /// False when the plan is not executable (see `warnings`).
    #[getter]
    fn feasible(&self) -> bool {
        self.planned.plan.feasible
    }
    /// Notes, e.g. why the plan is infeasible.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.planned.plan.warnings.clone()
    }
    /// Peak |q_s| per shape, degrees.
    #[getter]
    fn peak_shape_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let deg: Vec<f64> = self
            .planned
            .plan
            .peak_shape
            .iter()
            .map(|x| x.to_degrees())
            .collect();
        vector(py, &deg)
    }
    /// The system's registry name.
    #[getter]
    fn system(&self) -> &'static str {
        self.planned.system.name
    }
    /// Position coordinate names (the columns of `qx`).
    #[getter]
    fn positions(&self) -> Vec<&'static str> {
        self.planned.system.positions()
    }
    /// Shape coordinate names (the columns of `qs`).
    #[getter]
    fn shapes(&self) -> Vec<&'static str> {
        self.planned.system.shapes()
    }
    /// Sample times, s, (samples,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.planned.plan.t)
    }
    /// Planned shapes q_s, rad, (samples, n_s).
    #[getter]
    fn qs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.qs[0])
    }
    /// Planned shape rates q̇_s, rad/s, (samples, n_s).
    #[getter]
    fn qs_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.qs[1])
    }
    /// Planned shape accelerations q̈_s, rad/s², (samples, n_s).
    #[getter]
    fn qs_ddot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.qs[2])
    }
    /// Planned positions q_x, (samples, n_x).
    #[getter]
    fn qx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.qx)
    }
    /// Desired positions q_x^d, (samples, n_x).
    #[getter]
    fn qx_desired<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.qx_desired)
    }
    /// Planned position accelerations q̈_x, (samples, n_x).
    #[getter]
    fn qx_ddot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.qx_ddot)
    }
    /// Planned world position, m, (samples, n_x).
    #[getter]
    fn world<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.world)
    }
    /// Desired world position, m, (samples, n_x).
    #[getter]
    fn world_desired<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.planned.plan.world_desired)
    }
    /// Everything, as `shapeplan plan --json` prints it (same keys, same numbers).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &shapeplan_report::plan::json(&self.planned))
    }
    fn __repr__(&self) -> String {
        let p = &self.planned.plan;
        format!(
            "Plan(system={:?}, status={:?}, iterations={}, j={:e}, rmse_world={}, feasible={})",
            self.planned.system.name,
            p.status.as_str(),
            p.iterations,
            p.j,
            p.rmse_world,
            if p.feasible { "True" } else { "False" }
        )
    }
}

/// A direct-collocation solve (the baseline): status, iterations, objective, RMSE and the
/// states and inputs at the collocation points as numpy arrays.
#[pyclass(module = "shapeplan", name = "Collocation", frozen)]
pub struct PyCollocation {
    /// The Rust result.
    pub collocated: Collocated,
}

#[pymethods]
impl PyCollocation {
    /// How the SQP ended (`converged`, `infeasible`, `max-iterations`, …): a status, not an
    /// error.
    #[getter]
    fn status(&self) -> &'static str {
        self.collocated.solution.status.as_str()
    }
    /// SQP iterations.
    #[getter]
    fn iterations(&self) -> usize {
        self.collocated.solution.iterations
    }
    /// Final objective.
    #[getter]
    fn objective(&self) -> f64 {
        self.collocated.solution.objective
    }
    /// RMS world-position error, m.
    #[getter]
    fn rmse_world(&self) -> f64 {
        self.collocated.solution.rmse_world
    }
    /// Largest constraint violation.
    #[getter]
    fn violation(&self) -> f64 {
        self.collocated.solution.violation
    }
    /// Collocation times, s, (points,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.collocated.solution.t)
    }
    /// Configurations q, (points, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.collocated.solution.q)
    }
    /// Velocities q̇, (points, n).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.collocated.solution.qd)
    }
    /// Inputs τ, (points, inputs).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.collocated.solution.tau)
    }
    /// World position, m, (points, n_x).
    #[getter]
    fn world<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.collocated.solution.world)
    }
    /// Everything, as `shapeplan collocate --json` prints it.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &shapeplan_report::collocation::json(&self.collocated))
    }
    fn __repr__(&self) -> String {
        let s = &self.collocated.solution;
        format!(
            "Collocation(system={:?}, status={:?}, iterations={}, rmse_world={})",
            self.collocated.system.name,
            s.status.as_str(),
            s.iterations,
            s.rmse_world
        )
    }
}

/// A closed-loop simulation (Fig. 4): outcome, metrics and the logged signals as numpy
/// arrays (one row per control tick).
#[pyclass(module = "shapeplan", name = "Simulation", frozen)]
pub struct PySimulation {
    /// The Rust result.
    pub simulated: Simulated,
}

#[pymethods]
impl PySimulation {
    /// `completed`, `fell` or `failed` (with `t` and the reason in `to_dict()["outcome"]`).
    #[getter]
    fn status(&self) -> String {
        let s = shapeplan_report::simulation::status_json(&self.simulated.status);
        s["status"].as_str().unwrap_or_default().to_string()
    }
    /// RMS of ‖world − planned world‖, m.
    #[getter]
    fn rmse_world(&self) -> f64 {
        self.simulated.metrics.rmse_world
    }
    /// Largest body lean, degrees.
    #[getter]
    fn max_lean_deg(&self) -> f64 {
        self.simulated.metrics.max_lean_deg
    }
    /// Control-tick times, s, (ticks,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.simulated.signals.t)
    }
    /// World position, m, (ticks, n_x).
    #[getter]
    fn world<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.simulated.signals.world)
    }
    /// Planned world position, m, (ticks, n_x).
    #[getter]
    fn world_planned<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.simulated.signals.world_planned)
    }
    /// Desired world position, m, (ticks, n_x).
    #[getter]
    fn world_desired<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.simulated.signals.world_desired)
    }
    /// Configuration q, (ticks, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.simulated.signals.q)
    }
    /// Velocities q̇, (ticks, n).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.simulated.signals.qd)
    }
    /// Inputs τ, (ticks, inputs).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.simulated.signals.tau)
    }
    /// The summary, as `shapeplan simulate --scenario FILE --json` prints it.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &shapeplan_report::simulation::summary(&self.simulated, "custom", &Reference::NONE),
        )
    }
    fn __repr__(&self) -> String {
        format!(
            "Simulation(system={:?}, status={:?}, rmse_world={})",
            self.simulated.system.name,
            self.status(),
            self.simulated.metrics.rmse_world
        )
    }
}
