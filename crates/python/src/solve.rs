//! Running solves from Python: on a worker thread with the GIL released, the calling thread
//! waking every few milliseconds to let Python handle signals, so Ctrl-C raises
//! `KeyboardInterrupt` at once (the worker's result, when it comes, is dropped: the solves
//! are bounded by their iteration limits and share no state with the caller). A panic in
//! the worker is caught there and raised as `RuntimeError`, never as a Rust panic.

use crate::error::Failure;
use crate::problem::PyProblem;
use crate::results::{PyCollocation, PyPlan, PySimulation};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use shapeplan_problem::{Problem, ProblemError};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::Duration;

/// How often the waiting thread checks for signals: short against a Ctrl-C, long against the
/// cost of re-taking the GIL (microseconds).
const POLL: Duration = Duration::from_millis(20);

/// Runs `work` on a worker thread with the GIL released, checking for signals while it
/// runs. When a signal handler raises (Ctrl-C), the flag given to `work` is set so that work
/// made of many solves (`plan_many`) starts no new one.
pub(crate) fn off_gil<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = mpsc::sync_channel(1);
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    // On rayon's pool: its threads are kept, so a call costs no thread start (a spawned
    // thread per call costs about 80 µs, a third of a Table II plan; docs/python.md).
    rayon::spawn(move || {
        let out = catch_unwind(AssertUnwindSafe(|| work(&flag)));
        // The caller may have gone (Ctrl-C): nobody to tell.
        let _ = tx.send(out);
    });
    let mut rx = rx;
    loop {
        // The receiver is moved into the GIL-free closure and back (it is `Send`, not `Sync`).
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(Ok(v)) => return Ok(v),
            Ok(Err(panic)) => {
                let what = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                return Err(PyRuntimeError::new_err(format!(
                    "internal error in shapeplan (a bug, please report it): {what}"
                )));
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the solver thread ended without a result",
                ));
            }
        }
    }
}

fn failure(e: ProblemError) -> PyErr {
    Failure::from(&e).into()
}

/// Plans `problem` with the GIL released.
pub fn run_plan(py: Python<'_>, problem: Problem) -> PyResult<PyPlan> {
    let planned = off_gil(py, move |_| problem.plan())?.map_err(failure)?;
    Ok(PyPlan { planned })
}

/// Collocates `problem` with the GIL released.
pub fn run_collocate(py: Python<'_>, problem: Problem) -> PyResult<PyCollocation> {
    let collocated = off_gil(py, move |_| problem.collocate())?.map_err(failure)?;
    Ok(PyCollocation { collocated })
}

/// Simulates `problem` with the GIL released.
pub fn run_simulate(py: Python<'_>, problem: Problem) -> PyResult<PySimulation> {
    let simulated = off_gil(py, move |_| problem.simulate())?.map_err(failure)?;
    Ok(PySimulation { simulated })
}

/// Plans a problem (Algorithm 1) and returns a `Plan`.
///
/// `problem` is a `shapeplan.Problem`, a dict of the scenario schema (docs/scenarios.md), a
/// scenario file's path or a built-in scenario's name (`"body-line"`, as `--scenario`), or
/// None (Table II's: 2 m in 5 s on the ballbot); keyword arguments are laid over it,
/// e.g. `plan(system="cart-pole", trajectory=shapeplan.line([1.0], 4.0))`. The GIL is
/// released while it runs and Ctrl-C interrupts it. Bad input raises `shapeplan.Error` (its
/// `field` names the field); not converging is `Plan.status`, not an error.
#[pyfunction]
#[pyo3(signature = (problem=None, **kwargs))]
pub fn plan(
    py: Python<'_>,
    problem: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyPlan> {
    run_plan(py, PyProblem::coerce(problem, kwargs)?.problem)
}

/// Solves a problem with the direct-collocation baseline (full dynamics, SQP with clarabel)
/// and returns a `Collocation`; its settings are the `collocation` table
/// (`points`, `transcription`, `epsilon`, `lean_limit_deg`, `torque_limit`, `rest_at_end`,
/// `max_iters`, `init`). Arguments as for `plan`. An infeasible or unconverged solve is
/// `Collocation.status`, not an error.
#[pyfunction]
#[pyo3(signature = (problem=None, **kwargs))]
pub fn collocate(
    py: Python<'_>,
    problem: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyCollocation> {
    run_collocate(py, PyProblem::coerce(problem, kwargs)?.problem)
}

/// Plans a problem on the nominal model and simulates the closed loop (Fig. 4) on the plant
/// of its `simulation` table (`mismatch`, `push`, `friction`, `noise`, `offset`,
/// `open_loop`, `control_hz`, `integration_hz`); returns a `Simulation`. Arguments as for
/// `plan`. An infeasible plan raises `shapeplan.Error`.
#[pyfunction]
#[pyo3(signature = (problem=None, **kwargs))]
pub fn simulate(
    py: Python<'_>,
    problem: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<PySimulation> {
    run_simulate(py, PyProblem::coerce(problem, kwargs)?.problem)
}

/// Plans every problem of `problems` (Problems or dicts) in parallel on the Rust side (one
/// rayon task per problem, the GIL released) and returns the plans in order. Every problem
/// is checked before any is planned; the first that fails raises `shapeplan.Error` with an
/// `index` attribute (its position in the list) besides `field`.
#[pyfunction]
pub fn plan_many(py: Python<'_>, problems: &Bound<'_, PyAny>) -> PyResult<Vec<PyPlan>> {
    let mut typed = Vec::new();
    for (i, p) in problems.try_iter()?.enumerate() {
        let p = p?;
        match PyProblem::coerce(Some(&p), None) {
            Ok(p) => typed.push(p.problem),
            Err(e) => {
                e.value(py).setattr("index", i)?;
                return Err(e);
            }
        }
    }
    let results = off_gil(py, move |cancel| {
        typed
            .par_iter()
            .map(|p| (!cancel.load(Ordering::Relaxed)).then(|| p.plan()))
            .collect::<Vec<_>>()
    })?;
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| match r {
            Some(Ok(planned)) => Ok(PyPlan { planned }),
            // Only after a Ctrl-C, whose exception was raised instead.
            None => Err(PyRuntimeError::new_err("cancelled")),
            Some(Err(e)) => {
                let err = Failure::from(&e).into_py(py);
                err.value(py).setattr("index", i)?;
                Err(err)
            }
        })
        .collect()
}

/// Times `runs` Rust library calls `Problem::plan` of `problem` (no Python in the loop) and
/// returns each call's seconds: the baseline of docs/python.md's overhead figure, measured in
/// the same process and build as the Python calls it is compared with.
#[pyfunction]
#[pyo3(name = "_time_rust_plan")]
pub fn time_rust_plan(
    py: Python<'_>,
    problem: &Bound<'_, PyProblem>,
    runs: usize,
) -> PyResult<Vec<f64>> {
    let problem = problem.get().problem.clone();
    py.detach(move || {
        (0..runs)
            .map(|_| {
                let t = std::time::Instant::now();
                let planned = problem.plan();
                let s = t.elapsed().as_secs_f64();
                planned.map(|p| {
                    std::hint::black_box(p);
                    s
                })
            })
            .collect::<Result<Vec<_>, _>>()
    })
    .map_err(failure)
}
