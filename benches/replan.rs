//! `replan/<system>`: one replan as the closed loop makes it (docs/replanning.md): Table II's
//! line (2 m along x in 5 s), from the rest-to-rest plan's own state 1 s in, perturbed (2 cm
//! behind, 0.05 m/s slow, shapes 0.5° and 2°/s off), over a 2 s horizon.
//!
//! Run: `cargo bench --bench replan`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{SVector, Vector2};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Request, Start, plan};
use shapeplan_trajectory::Trajectory;
use std::hint::black_box;
use std::time::Duration;

fn bench_one<Sys, const NX: usize, const NS: usize, const N: usize>(c: &mut Criterion, sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
    let base = plan(sys, &line, &Request::default()).unwrap();
    let (i, dt) = (100, base.t[1]);
    let r_w = sys.world_position(&SVector::from_element(1.0), &SVector::zeros())[0];
    let mut q = vec![0.0; N];
    let mut qd = vec![0.0; N];
    for c in 0..NX {
        let v: f64 = (1..=i)
            .map(|k| 0.5 * dt * (base.qx_ddot[(k - 1, c)] + base.qx_ddot[(k, c)]))
            .sum();
        q[c] = base.qx[(i, c)] - 0.02 / r_w;
        qd[c] = v - 0.05 / r_w;
    }
    for s in 0..NS {
        q[NX + s] = base.qs[0][(i, s)] + 0.5f64.to_radians();
        qd[NX + s] = base.qs[1][(i, s)] + 2f64.to_radians();
    }
    let start = Start::new(1.0, 2.0, q, qd).unwrap();
    let req = Request::default().with_start(Some(start));
    let mut g = c.benchmark_group("replan");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function(sys.name(), |b| {
        b.iter(|| plan(sys, black_box(&line), &req).unwrap())
    });
    g.finish();
}

fn replan(c: &mut Criterion) {
    bench_one(c, &CartPole::default());
    bench_one(c, &PlanarBallbot::default());
    bench_one(c, &Ballbot::default());
    bench_one(c, &BallbotArms::default());
}

criterion_group!(benches, replan);
criterion_main!(benches);
