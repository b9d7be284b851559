//! `shapeplan.systems()` and `shapeplan.System`: the registry, a system by name with a preset
//! and parameter overrides, and its Γ (Eq. 9), Γ' (Eq. 15), K⁰_qs (Eq. 16) and K⁰_qx
//! (Eqs. 19, 24) with the checks of `shapeplan inspect`.

use crate::convert::{json_to_py, matrix, named_numbers, numbers, vector};
use crate::error::Failure;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shapeplan_core::Contributions;
use shapeplan_problem::{Inspection, ShapeState, SystemChoice, SystemInfo, registry};
use shapeplan_report::inspect::{inspection_json, system_json};

/// Every registered system as `systems --json` lists it (name, about, dimensions,
/// coordinates with roles, shape sets, presets, parameter names).
#[pyfunction]
pub fn systems(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyAny>>> {
    registry::SYSTEMS
        .iter()
        .map(|e| {
            let info = SystemChoice::new(e).info().map_err(|e| Failure::from(&e))?;
            json_to_py(py, &system_json(e, &info))
        })
        .collect()
}

/// Contribution ratios from a dict `{shape set: ratio}` (None: the body alone).
pub fn contributions(value: Option<&Bound<'_, PyAny>>) -> Result<Contributions, Failure> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(Contributions::body_only());
    };
    let d = v
        .cast::<PyDict>()
        .map_err(|_| Failure::at("contributions", "expected a dict {shape set: ratio}"))?;
    let pairs = named_numbers(d, "contributions")?;
    for (name, ratio) in &pairs {
        shapeplan_core::check_finite(&format!("contributions.{name}"), &[*ratio])
            .map_err(|e| Failure::from(&e))?;
    }
    Ok(Contributions::new(pairs))
}

/// A system built from a registry name, a preset and parameter overrides.
///
/// `System("ballbot", preset="ijrr2014", set={"m_b": 60.0})`. Unknown names, presets and
/// parameters and values physics forbids raise `shapeplan.Error` naming the field (`system`,
/// `preset`, `set.m_b`).
#[pyclass(module = "shapeplan", name = "System", frozen)]
pub struct System {
    choice: SystemChoice,
    info: SystemInfo,
}

impl System {
    /// The choice (for problems built from a `System`).
    pub fn choice(&self) -> &SystemChoice {
        &self.choice
    }

    fn inspection(
        &self,
        contributions: &Contributions,
        state: Option<&ShapeState>,
    ) -> Result<Inspection, Failure> {
        self.choice
            .inspect(contributions, state)
            .map_err(|e| Failure::from(&e))
    }

    /// A state from optional numpy vectors, missing ones zero (as `inspect` fills them).
    fn state(
        &self,
        qs: &Bound<'_, PyAny>,
        qs_dot: Option<&Bound<'_, PyAny>>,
        qs_ddot: Option<&Bound<'_, PyAny>>,
    ) -> Result<ShapeState, Failure> {
        let ns = self.choice.entry.dims.ns;
        let get = |field: &str, v: Option<&Bound<'_, PyAny>>| match v.filter(|v| !v.is_none()) {
            Some(v) => numbers(field, v),
            None => Ok(vec![0.0; ns]),
        };
        Ok(ShapeState {
            qs: numbers("qs", qs)?,
            qs_dot: get("qs_dot", qs_dot)?,
            qs_ddot: get("qs_ddot", qs_ddot)?,
        })
    }
}

#[pymethods]
impl System {
    #[new]
    #[pyo3(signature = (name, preset=None, set=None))]
    fn new(name: &str, preset: Option<String>, set: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let entry = registry::find(name).map_err(|e| Failure::from(&e))?;
        let overrides = match set {
            Some(d) => named_numbers(d, "set")?,
            None => Vec::new(),
        };
        let choice = SystemChoice {
            entry,
            preset,
            overrides,
        };
        let info = choice.info().map_err(|e| Failure::from(&e))?;
        Ok(Self { choice, info })
    }

    /// Registry name, e.g. `ballbot`.
    #[getter]
    fn name(&self) -> &'static str {
        self.info.name
    }

    /// The preset the parameters come from.
    #[getter]
    fn preset(&self) -> &str {
        &self.info.preset
    }

    /// Position coordinates `q_x`, in order.
    #[getter]
    fn positions(&self) -> Vec<&'static str> {
        self.info.positions()
    }

    /// Shape coordinates `q_s = [q_sa, q_su]`, in order.
    #[getter]
    fn shapes(&self) -> Vec<&'static str> {
        self.info.shapes()
    }

    /// Actuated coordinates `[q_x, q_sa]` (the inputs act on them).
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        self.info.inputs()
    }

    /// Shape-set names (the keys of `contributions`).
    #[getter]
    fn shape_sets(&self) -> Vec<&'static str> {
        self.info.shape_sets.iter().map(|s| s.name).collect()
    }

    /// Every parameter's value after the preset and the overrides, `{name: value}`.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.info.parameters {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// K⁰_qs (Eq. 16), n_x × n_s: `q̈_x = K⁰_qs q_s` near the origin.
    fn k0_qs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = self.inspection(&Contributions::body_only(), None)?;
        Ok(matrix(py, &r.k0_qs))
    }

    /// K⁰_qx (Eqs. 19, 24), n_s × n_x, for `contributions` (`{shape set: ratio}`, default
    /// the body alone).
    #[pyo3(signature = (contributions=None))]
    fn k0_qx<'py>(
        &self,
        py: Python<'py>,
        contributions: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = self.inspection(&crate::system::contributions(contributions)?, None)?;
        Ok(matrix(py, &r.k0_qx))
    }

    /// Γ (Eq. 9) at `(q_s, q̇_s, q̈_s)`: the position accelerations the shape motion causes,
    /// n_x entries. Missing rates and accelerations are zero. Wrong lengths and non-finite
    /// numbers raise `shapeplan.Error` naming `qs`, `qs_dot` or `qs_ddot`.
    #[pyo3(signature = (qs, qs_dot=None, qs_ddot=None))]
    fn gamma<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qs_dot: Option<&Bound<'py, PyAny>>,
        qs_ddot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let state = self.state(qs, qs_dot, qs_ddot)?;
        let r = self.inspection(&Contributions::body_only(), Some(&state))?;
        Ok(vector(
            py,
            r.gamma.as_ref().map_or(&[][..], |g| g.as_slice()),
        ))
    }

    /// Γ' (Eq. 15) at `q_s`: the static part of Γ, n_x entries.
    fn gamma_static<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let state = self.state(qs, None, None)?;
        let r = self.inspection(&Contributions::body_only(), Some(&state))?;
        Ok(vector(
            py,
            r.gamma_static.as_ref().map_or(&[][..], |g| g.as_slice()),
        ))
    }

    /// Everything `shapeplan inspect --json` prints, as a dict (the same keys and numbers):
    /// parameters, K⁰_qs, K⁰_qx for `contributions` and, given `qs`, Γ and Γ'.
    #[pyo3(signature = (contributions=None, qs=None, qs_dot=None, qs_ddot=None))]
    fn inspect<'py>(
        &self,
        py: Python<'py>,
        contributions: Option<&Bound<'py, PyAny>>,
        qs: Option<&Bound<'py, PyAny>>,
        qs_dot: Option<&Bound<'py, PyAny>>,
        qs_ddot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let c = crate::system::contributions(contributions)?;
        let any = [qs, qs_dot, qs_ddot]
            .iter()
            .any(|v| v.is_some_and(|v| !v.is_none()));
        let state = if any {
            let zeros = vec![0.0; self.choice.entry.dims.ns];
            let qs = match qs.filter(|v| !v.is_none()) {
                Some(v) => numbers("qs", v)?,
                None => zeros,
            };
            let mut st = self.state(&pyo3::types::PyList::empty(py), qs_dot, qs_ddot)?;
            st.qs = qs;
            Some(st)
        } else {
            None
        };
        let r = self.inspection(&c, state.as_ref())?;
        json_to_py(py, &inspection_json(&r, &c, state.as_ref()))
    }

    fn __repr__(&self) -> String {
        format!(
            "System({:?}, preset={:?})",
            self.info.name, self.info.preset
        )
    }
}
