//! The criterion benchmarks of shapeplan live in this package's `[[bench]]` targets
//! (`gamma.rs`, `planner.rs`, `replan.rs`, `limit.rs`, `collocation.rs`, `sim.rs`); this
//! library holds what two of them share. Run them from the workspace root:
//! `cargo bench --bench planner`.

use nalgebra::{Const, SVector};
use num_dual::DualVec;
use shapeplan_core::ShapeAcceleratedSystem;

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
