//! An independent derivation of the equations of motion from energy: `L = T − V`, with
//! Lagrange's equations evaluated by hyper-dual numbers (exact second derivatives).
//!
//! It shares only the body descriptions with the core engine (which uses Kane's form), so
//! agreement between the two checks the engine's treatment of rotations, Euler terms and the
//! rolling ball.

use nalgebra::{SVector, Vector3};
use num_dual::{Dual, Dual64, HyperDual64};
use shapeplan_core::{Body, Mechanism, Scalar, lit, vee};

/// Kinetic energy `T(q, q̇)`: velocities by one forward-mode pass along `q̇`.
pub fn kinetic_energy<M: Mechanism<N>, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    qd: &SVector<S, N>,
) -> S {
    let path: SVector<Dual<S, f64>, N> = SVector::from_fn(|i, _| Dual::new(q[i], qd[i]));
    let half = lit::<S>(0.5);
    let mut t = S::zero();
    let vel = |p: &Vector3<Dual<S, f64>>| p.map(|x| x.eps);
    mech.for_each_body(&path, |body| match body {
        Body::Point { mass, position } => {
            let v = vel(&position);
            t += v.dot(&v) * half * lit::<S>(mass);
        }
        Body::Rigid {
            mass,
            inertia,
            position,
            rotation,
        } => {
            let v = vel(&position);
            let r = rotation.map(|x| x.re);
            let rd = rotation.map(|x| x.eps);
            let w = vee(&(r.transpose() * rd));
            let iw = inertia.map(lit::<S>) * w;
            t += (v.dot(&v) * lit::<S>(mass) + w.dot(&iw)) * half;
        }
        Body::RollingBall {
            mass,
            inertia,
            radius,
            center,
        } => {
            // Angular velocity ẑ × v / r: |ω|² = (v_x² + v_y²) / r².
            let v = vel(&center);
            let spin = (v.x * v.x + v.y * v.y) * lit::<S>(inertia / (radius * radius));
            t += (v.dot(&v) * lit::<S>(mass) + spin) * half;
        }
    });
    t
}

/// Potential energy `V(q) = Σ m g z`.
pub fn potential_energy<M: Mechanism<N>, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
) -> S {
    let g = mech.gravity();
    let mut v = S::zero();
    mech.for_each_body(q, |body| {
        v += body.position().z * lit::<S>(body.mass() * g);
    });
    v
}

/// Total energy `T + V`.
pub fn energy<M: Mechanism<N>, const N: usize>(
    mech: &M,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> f64 {
    kinetic_energy(mech, q, qd) + potential_energy(mech, q)
}

/// `d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q` at `(q, q̇, q̈)`: the left-hand side of Eq. 2.
pub fn residual<M: Mechanism<N>, const N: usize>(
    mech: &M,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> SVector<f64, N> {
    SVector::from_fn(|i, _| {
        // ε1 seeds ∂/∂q̇_i; ε2 moves along the trajectory (q, q̇) → (q + ε2 q̇, q̇ + ε2 q̈),
        // so the ε1ε2 part is d/dt ∂T/∂q̇_i.
        let qh: SVector<HyperDual64, N> =
            SVector::from_fn(|j, _| HyperDual64::new(q[j], 0.0, qd[j], 0.0));
        let qdh: SVector<HyperDual64, N> = SVector::from_fn(|j, _| {
            HyperDual64::new(qd[j], if i == j { 1.0 } else { 0.0 }, qdd[j], 0.0)
        });
        let ddt_dt_dqd = kinetic_energy(mech, &qh, &qdh).eps1eps2;
        let qe: SVector<Dual64, N> =
            SVector::from_fn(|j, _| Dual64::new(q[j], if i == j { 1.0 } else { 0.0 }));
        let qde: SVector<Dual64, N> = qd.map(Dual64::from);
        let dt_dq = kinetic_energy(mech, &qe, &qde).eps;
        let dv_dq = potential_energy(mech, &qe).eps;
        ddt_dt_dqd - dt_dq + dv_dq
    })
}
