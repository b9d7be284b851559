//! The criterion benchmarks of shapeplan live in this package's `[[bench]]` targets
//! (`gamma.rs`, `planner.rs`, `replan.rs`, `limit.rs`, `collocation.rs`, `sim.rs`); this
//! library holds what two of them share. Run them from the workspace root:
//! `cargo bench --bench planner`.

use nalgebra::{Const, SMatrix, SVector, U1, Vector2};
use num_dual::DualVec;
use shapeplan_core::numeric::cumulative_trapezoid;
use shapeplan_core::{Cholesky, ShapeAcceleratedSystem, dynamics, engine};
use shapeplan_planner::{Request, Start, plan};
use shapeplan_trajectory::Trajectory;

/// Table II's problem: a 2 m straight line along x in 5 s.
pub fn table2() -> Trajectory {
    Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap()
}

/// One replan as the closed loop makes it (docs/replanning.md): Table II's line, from the
/// rest-to-rest plan's own state 1 s in, perturbed (2 cm behind, 0.05 m/s slow, shapes 0.5°
/// and 2°/s off), over a 2 s horizon.
pub fn replan_problem<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> (Trajectory, Request)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = table2();
    let base = plan(sys, &line, &Request::default()).unwrap();
    let (i, dt) = (100, base.t[1]);
    let r_w = sys.world_position(&SVector::from_element(1.0), &SVector::zeros())[0];
    let mut q = vec![0.0; N];
    let mut qd = vec![0.0; N];
    for c in 0..NX {
        let v = cumulative_trapezoid(i + 1, 0.0, |_| dt, |k| base.qx_ddot[(k, c)])[i];
        q[c] = base.qx[(i, c)] - 0.02 / r_w;
        qd[c] = v - 0.05 / r_w;
    }
    for s in 0..NS {
        q[NX + s] = base.qs[0][(i, s)] + 0.5f64.to_radians();
        qd[NX + s] = base.qs[1][(i, s)] + 2f64.to_radians();
    }
    let start = Start::new(1.0, 2.0, q, qd).unwrap();
    (line, Request::default().with_start(Some(start)))
}

/// A representative state near the origin: small leans, rates and accelerations.
pub fn state<const NS: usize>() -> [SVector<f64, NS>; 3] {
    [
        SVector::from_fn(|i, _| 0.05 + 0.01 * i as f64),
        SVector::from_fn(|i, _| 0.2 - 0.03 * i as f64),
        SVector::from_fn(|i, _| -0.5 + 0.1 * i as f64),
    ]
}

/// Γ (Eq. 9) with its exact Jacobian with respect to `(q_s, q̇_s, q̈_s)`: one forward-mode
/// pass with `D = 3 n_s` directions.
pub fn gamma_jacobian<Sys, const NX: usize, const NS: usize, const N: usize, const D: usize>(
    sys: &Sys,
    [qs, qsd, qsdd]: &[SVector<f64, NS>; 3],
) -> SVector<DualVec<f64, f64, Const<D>>, NX>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    const { assert!(D == 3 * NS) };
    let seed = |v: &SVector<f64, NS>, off: usize| -> SVector<DualVec<f64, f64, Const<D>>, NS> {
        SVector::from_fn(|i, _| DualVec::<f64, f64, Const<D>>::from_re(v[i]).derivative(off + i))
    };
    let (a, b, c) = (seed(qs, 0), seed(qsd, NS), seed(qsdd, 2 * NS));
    sys.gamma(&a, &b, &c)
        .expect("Γ is defined at the benches' state")
}

/// A fixed, generic state for timing the dynamics: `q` leaning by a few degrees in every
/// coordinate, non-zero rates, and inputs on the actuated coordinates.
pub fn dynamics_state<const NS: usize, const N: usize>()
-> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
    let q = SVector::<f64, N>::from_fn(|i, _| 0.1 + 0.01 * i as f64);
    let qd = SVector::<f64, N>::from_fn(|i, _| 0.2 - 0.03 * i as f64);
    let tau = SVector::<f64, N>::from_fn(|i, _| if i < NS { 1.0 } else { 0.0 });
    (q, qd, tau)
}

/// Forward dynamics by the AD engine alone (what the simulator ran before the generated
/// equations of motion): `M` and `C q̇ + G` from `engine::mass_and_residual`, the core's
/// Cholesky.
pub fn ad_forward_dynamics<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> SVector<f64, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let (m, h) = engine::mass_and_residual(sys, q, qd, &SVector::zeros());
    dynamics::solve_forward(q, &m, &h, tau).unwrap()
}

/// The collocation's linearisation by the AD engine alone (what it ran before):
/// `forward_dynamics_linearized`'s arithmetic with `engine::residual` in place of the system's
/// residual.
pub fn ad_linearized<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    type D<const K: usize> = DualVec<f64, f64, Const<K>>;
    let (m, h) = engine::mass_and_residual(sys, q, qd, &SVector::zeros());
    let chol = Cholesky::new(&m).unwrap();
    let a = chol.solve(&(tau - h));
    let seeded =
        |x: &SVector<f64, N>| SVector::<D<N>, N>::from_fn(|i, _| D::from_re(x[i]).derivative(i));
    let lift = |x: &SVector<f64, N>| x.map(D::<N>::from_re);
    let rows = |r: SVector<D<N>, N>| {
        SMatrix::<f64, N, N>::from_fn(|i, j| r[i].eps.unwrap_generic(Const::<N>, U1)[j])
    };
    let r_q = rows(engine::residual(sys, &seeded(q), &lift(qd), &lift(&a)));
    let r_v = rows(engine::residual(sys, &lift(q), &seeded(qd), &lift(&a)));
    (a, -chol.solve_matrix(&r_q), -chol.solve_matrix(&r_v))
}
