//! # shapeplan-python
//!
//! The Python package `shapeplan` over the typed Rust API: the system registry
//! ([`shapeplan_problem::registry`]), the typed [`shapeplan_problem::Problem`] (built from
//! scenario files, TOML text or plain dicts of the same schema, through
//! [`shapeplan_scenario::Scenario`], so every error is the one a scenario file gives), and
//! plan / collocate / simulate run with the GIL released (Ctrl-C interrupts them). Results
//! carry numpy arrays and `to_dict()` gives what the CLI's `--json` prints.
//!
//! This crate is the extension module `shapeplan._core`; the Python side (`python/shapeplan`:
//! re-exports, trajectory and profile helpers, type stubs) wraps it. Build and test it with
//! `pip install ./crates/python` and `pytest crates/python/tests` (docs/python.md). In
//! Python:
//!
//! ```python
//! import shapeplan
//!
//! plan = shapeplan.plan({"system": "cart-pole"})           # Table II's line on the cart-pole
//! assert plan.status == "converged" and plan.feasible
//! print(plan.rmse_world, plan.k.shape, plan.qs.shape)      # numpy arrays, samples × shapes
//!
//! bb = shapeplan.System("ballbot", preset="ijrr2014", set={"m_b": 60.0})
//! print(bb.gamma([0.05, 0.1]), bb.k0_qx())                 # Γ (Eq. 9), K⁰_qx (Eq. 19)
//! ```
//!
//! The crate is a workspace member (clippy, docs and `cargo build` cover it). pyo3 0.30 needs
//! no `extension-module` feature: maturin sets `PYO3_BUILD_EXTENSION_MODULE` when it builds
//! the wheel, and a plain `cargo build` links libpython, so the workspace's commands work.

mod convert;
mod error;
mod montecarlo;
mod navigate;
mod problem;
mod results;
mod solve;
mod sweep;
mod system;

use pyo3::prelude::*;

/// The extension module `shapeplan._core` (re-exported by the `shapeplan` package).
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<error::Error>())?;
    m.add_class::<system::System>()?;
    m.add_class::<problem::PyProblem>()?;
    m.add_class::<results::PyPlan>()?;
    m.add_class::<results::PyCollocation>()?;
    m.add_class::<results::PySimulation>()?;
    m.add_class::<montecarlo::PyMonteCarlo>()?;
    m.add_class::<sweep::PySweep>()?;
    m.add_class::<navigate::PyNavigation>()?;
    m.add_function(wrap_pyfunction!(system::systems, m)?)?;
    m.add_function(wrap_pyfunction!(solve::plan, m)?)?;
    m.add_function(wrap_pyfunction!(solve::collocate, m)?)?;
    m.add_function(wrap_pyfunction!(solve::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(solve::plan_many, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo::montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo::montecarlo_merge, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(navigate::navigate, m)?)?;
    m.add_function(wrap_pyfunction!(solve::time_rust_plan, m)?)?;
    Ok(())
}
