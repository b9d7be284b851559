//! Forward dynamics of the full model, energy, and the body Jacobian used by external pushes.
//!
//! `q̈ = M(q)⁻¹ (τ_full − C(q, q̇) q̇ − G(q))` (Eq. 2 solved for `q̈`), where `τ_full` is the
//! generalised force on every coordinate (inputs through `B`, friction, pushes), is the
//! system's own [`ShapeAcceleratedSystem::forward_dynamics`]: the core's provided method over
//! the system's `mass_and_bias`, so the plant runs a system's generated closed-form equations
//! of motion where it has them (ballbot, ballbot-arms) and the AD engine's otherwise, the same
//! model the planner uses. Everything is fixed-size: no allocation per evaluation.

use crate::SimError;
use nalgebra::{Const, SMatrix, SVector, U1, Vector3};
use num_dual::DualVec;
use shapeplan_core::{Body, ModelError, ShapeAcceleratedSystem};

/// `q̈ = M⁻¹(τ_full − C q̇ − G)` by [`ShapeAcceleratedSystem::forward_dynamics`]. A mass matrix
/// that cannot be factored (or non-finite forces) means the state left the model's domain and
/// is reported ([`SimError::Singular`]), not hidden.
pub fn forward_dynamics<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau_full: &SVector<f64, N>,
) -> Result<SVector<f64, N>, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    sys.forward_dynamics(q, qd, tau_full).map_err(|e| match e {
        ModelError::SingularMass { at } => SimError::Singular { at },
        other => SimError::Model(other),
    })
}

/// Total mechanical energy `T + V`: `T = ½ q̇ᵀ M q̇`, `V = Σ m_b g z_b` over the bodies' centres
/// of mass (independent of the engine's equations of motion except for `M`).
pub fn energy<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> f64
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let m = sys.mass_matrix(q);
    let t = 0.5 * (qd.transpose() * m * qd)[(0, 0)];
    let g = sys.gravity();
    let mut v = 0.0;
    sys.for_each_body(q, |b| {
        let (mass, z) = match b {
            Body::Point { mass, position } => (mass, position.z),
            Body::Rigid { mass, position, .. } => (mass, position.z),
            Body::RollingBall { mass, center, .. } => (mass, center.z),
        };
        v += mass * g * z;
    });
    t + v
}

/// `∂p/∂q` (3 × N) of the centre of mass of the `index`-th body visited (0 = the ball of a
/// ballbot, 1 = its body), by forward-mode AD; `None` if there is no such body. A world force
/// `F` on that centre of mass is the generalised force `J_vᵀ F`.
pub fn body_jacobian<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    index: usize,
) -> Option<SMatrix<f64, 3, N>>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    type D<const K: usize> = DualVec<f64, f64, Const<K>>;
    let seeded: SVector<D<N>, N> = SVector::from_fn(|i, _| D::<N>::from_re(q[i]).derivative(i));
    let mut out = None;
    let mut k = 0;
    sys.for_each_body(&seeded, |b| {
        if k == index {
            let p: Vector3<D<N>> = match b {
                Body::Point { position, .. } => position,
                Body::Rigid { position, .. } => position,
                Body::RollingBall { center, .. } => center,
            };
            out = Some(SMatrix::<f64, 3, N>::from_fn(|r, c| {
                p[r].eps.unwrap_generic(Const::<N>, U1)[c]
            }));
        }
        k += 1;
    });
    out
}
