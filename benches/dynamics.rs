//! `dynamics/<system>/…`: one forward-dynamics evaluation, `q̈ = M⁻¹(τ − C q̇ − G)` (Eq. 2), per
//! system, at a fixed leaning, moving state (`shapeplan_benches::dynamics_state`).
//!
//! - `ad`: by the AD engine alone (`engine::mass_and_residual`, then the core's Cholesky): what
//!   the simulator ran before the generated equations of motion, and what every system without
//!   them runs now.
//! - `own`: the system's `ShapeAcceleratedSystem::forward_dynamics`, the simulator's plant:
//!   the generated closed form (`src/eom.rs`; every system here has one).
//! - `lin-ad` / `lin-own`: the collocation's per-point linearisation (`q̈`, `∂q̈/∂q`,
//!   `∂q̈/∂q̇`): two `DualVec` passes of the engine's residual, or of the system's own
//!   (`forward_dynamics_linearized`, dual numbers through the generated code).
//!
//! Run: `cargo bench --bench dynamics`.

use criterion::{Criterion, criterion_group, criterion_main};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::{ad_forward_dynamics, ad_linearized, dynamics_state};
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_two_wheeled::TwoWheeled;
use std::hint::black_box;

fn one<Sys, const NX: usize, const NS: usize, const N: usize>(c: &mut Criterion, sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let (q, qd, tau) = dynamics_state::<NS, N>();
    let mut g = c.benchmark_group(format!("dynamics/{}", sys.name()));
    g.bench_function("ad", |b| {
        b.iter(|| ad_forward_dynamics(sys, black_box(&q), black_box(&qd), black_box(&tau)))
    });
    g.bench_function("own", |b| {
        b.iter(|| {
            sys.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap()
        })
    });
    g.bench_function("lin-ad", |b| {
        b.iter(|| ad_linearized(sys, black_box(&q), black_box(&qd), black_box(&tau)))
    });
    g.bench_function("lin-own", |b| {
        b.iter(|| {
            sys.forward_dynamics_linearized(black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap()
        })
    });
    g.finish();
}

fn dynamics(c: &mut Criterion) {
    one(c, &CartPole::default());
    one(c, &PlanarBallbot::default());
    one(c, &Ballbot::default());
    one(c, &BallbotArms::default());
    one(c, &TwoWheeled::default());
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
