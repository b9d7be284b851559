//! A system's linearisation and Γ at a given shape state, with checked inputs: what
//! `shapeplan inspect` prints and what other front ends (Python) ask for.

use crate::choice::{SystemChoice, SystemInfo, info_of};
use crate::entry::build;
use crate::error::ProblemError;
use nalgebra::{DMatrix, DVector, SVector};
use shapeplan_core::{Contributions, ModelError, ShapeAcceleratedSystem, check_vector};

/// A shape state `(q_s, q̇_s, q̈_s)`, each with `n_s` entries (checked when used).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShapeState {
    /// `q_s`, rad.
    pub qs: Vec<f64>,
    /// `q̇_s`, rad/s.
    pub qs_dot: Vec<f64>,
    /// `q̈_s`, rad/s².
    pub qs_ddot: Vec<f64>,
}

/// What [`SystemChoice::inspect`] computes.
#[derive(Clone, Debug, PartialEq)]
pub struct Inspection {
    /// The system.
    pub system: SystemInfo,
    /// K⁰_qs (Eq. 16), n_x × n_s.
    pub k0_qs: DMatrix<f64>,
    /// K⁰_qx (Eqs. 19/24) for the contributions, n_s × n_x.
    pub k0_qx: DMatrix<f64>,
    /// Γ (Eq. 9) at the state, if one was given.
    pub gamma: Option<DVector<f64>>,
    /// Γ' (Eq. 15) at the state's `q_s`, if one was given.
    pub gamma_static: Option<DVector<f64>>,
}

fn vector<const K: usize>(field: &str, v: &[f64]) -> Result<SVector<f64, K>, ModelError> {
    check_vector(field, v, K)?;
    Ok(SVector::from_column_slice(v))
}

fn finite_result<const K: usize>(
    field: &str,
    v: SVector<f64, K>,
) -> Result<DVector<f64>, ModelError> {
    shapeplan_core::check_finite(field, v.as_slice())?;
    Ok(DVector::from_column_slice(v.as_slice()))
}

/// [`SystemChoice::inspect`] on system type `S` (what the registry's entry runs).
pub(crate) fn inspect_on<S, const NX: usize, const NS: usize, const N: usize>(
    choice: &SystemChoice,
    contributions: &Contributions,
    state: Option<&ShapeState>,
) -> Result<Inspection, ProblemError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    let sys: S = build(choice.preset.as_deref(), &choice.overrides)?;
    let sys = &sys;
    let k0_qs = sys.k0_qs()?;
    let k0_qx = sys.k0_qx(contributions)?;
    let (gamma, gamma_static) = match state {
        Some(st) => {
            let qs = vector::<NS>("qs", &st.qs)?;
            let qsd = vector::<NS>("qs_dot", &st.qs_dot)?;
            let qsdd = vector::<NS>("qs_ddot", &st.qs_ddot)?;
            (
                Some(finite_result("gamma", sys.gamma(&qs, &qsd, &qsdd)?)?),
                Some(finite_result("gamma_static", sys.gamma_static(&qs)?)?),
            )
        }
        None => (None, None),
    };
    Ok(Inspection {
        system: info_of(sys, choice.preset_name().to_string()),
        k0_qs: DMatrix::from_column_slice(NX, NS, k0_qs.as_slice()),
        k0_qx: DMatrix::from_column_slice(NS, NX, k0_qx.as_slice()),
        gamma,
        gamma_static,
    })
}
