//! Forward dynamics `q̈ = a(q, q̇, u) = M(q)⁻¹ (B u − C(q, q̇) q̇ − G(q))` (Eq. 2) at one point,
//! and its exact Jacobian: the system's own
//! [`ShapeAcceleratedSystem::forward_dynamics`] and
//! [`forward_dynamics_linearized`](ShapeAcceleratedSystem::forward_dynamics_linearized) (the
//! core's provided methods; a system's generated closed-form equations of motion where it has
//! them, the AD engine otherwise), with `τ = B u`.
//!
//! The Jacobian is the implicit-function identity of the core's linearisation:
//! `∂a/∂q = −M⁻¹ ∂r/∂q`, `∂a/∂q̇ = −M⁻¹ ∂r/∂q̇` (`r = M q̈ + C q̇ + G` at `q̈ = a` held fixed, by
//! two forward-mode passes on `DualVec` numbers of width `n`) and `∂a/∂u = M⁻¹ B`, with `M`
//! factored once (Cholesky) on `f64`. Everything is fixed-size and on the stack.

use nalgebra::{SMatrix, SVector};
use shapeplan_core::ShapeAcceleratedSystem;

/// The dynamics at one point and their derivatives.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lin<const N: usize, const NS: usize> {
    /// `a = q̈`.
    pub a: SVector<f64, N>,
    /// `∂a/∂q`.
    pub a_q: SMatrix<f64, N, N>,
    /// `∂a/∂q̇`.
    pub a_v: SMatrix<f64, N, N>,
    /// `∂a/∂u`.
    pub a_u: SMatrix<f64, N, NS>,
}

impl<const N: usize, const NS: usize> Default for Lin<N, NS> {
    fn default() -> Self {
        Self {
            a: SVector::zeros(),
            a_q: SMatrix::zeros(),
            a_v: SMatrix::zeros(),
            a_u: SMatrix::zeros(),
        }
    }
}

/// `q̈` alone (line-search trial points). `None` if `M` is not positive definite or the
/// result is not finite.
pub(crate) fn accel<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    b: &SMatrix<f64, N, NS>,
    q: &SVector<f64, N>,
    v: &SVector<f64, N>,
    u: &SVector<f64, NS>,
) -> Option<SVector<f64, N>>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    sys.forward_dynamics(q, v, &(b * u)).ok()
}

/// `q̈` and its exact Jacobian. `None` if `M` is not positive definite or a value or
/// derivative is not finite.
pub(crate) fn linearize<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    b: &SMatrix<f64, N, NS>,
    q: &SVector<f64, N>,
    v: &SVector<f64, N>,
    u: &SVector<f64, NS>,
) -> Option<Lin<N, NS>>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let lin = sys.forward_dynamics_linearized(q, v, &(b * u)).ok()?;
    Some(Lin {
        a: lin.qdd,
        a_q: lin.d_q,
        a_v: lin.d_qd,
        a_u: lin.mass.solve_matrix(b),
    })
}
