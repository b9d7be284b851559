//! `planner/<system>`: one whole plan of Table II's problem (2 m straight line along x in 5 s,
//! nonic, dt = 0.01 s, position objective, body only), preparation included.
//!
//! Run: `cargo bench --bench planner`.

use criterion::{Criterion, criterion_group, criterion_main};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::table2;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Request, plan};
use std::hint::black_box;
use std::time::Duration;

fn bench_one<Sys, const NX: usize, const NS: usize, const N: usize>(c: &mut Criterion, sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = table2();
    let req = Request::default();
    let mut g = c.benchmark_group("planner");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function(sys.name(), |b| {
        b.iter(|| plan(sys, black_box(&line), &req).unwrap())
    });
    g.finish();
}

fn planner(c: &mut Criterion) {
    bench_one(c, &CartPole::default());
    bench_one(c, &PlanarBallbot::default());
    bench_one(c, &Ballbot::default());
    bench_one(c, &BallbotArms::default());
}

criterion_group!(benches, planner);
criterion_main!(benches);
