//! `replan/<system>`: one replan as the closed loop makes it (docs/replanning.md): Table II's
//! line (2 m along x in 5 s), from the rest-to-rest plan's own state 1 s in, perturbed (2 cm
//! behind, 0.05 m/s slow, shapes 0.5° and 2°/s off), over a 2 s horizon.
//!
//! `replan-capped/<system>/<n>`: the same replan with LM capped at `n` iterations and warm
//! started from the rest-to-rest plan's gain, as `replan = { max_iters = n, warm_start = true }`
//! makes it (docs/replanning.md, "Warm start and an iteration cap").
//!
//! Run: `cargo bench --bench replan`.

use criterion::{Criterion, criterion_group, criterion_main};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::replan_problem;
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
    let (line, req) = replan_problem(sys);
    let mut g = c.benchmark_group("replan");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function(sys.name(), |b| {
        b.iter(|| plan(sys, black_box(&line), &req).unwrap())
    });
    g.finish();
    // The previous plan's gain, as the loop has it.
    let k = plan(sys, &line, &Request::default()).unwrap().k;
    let mut g = c.benchmark_group("replan-capped");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    for n in [1, 2] {
        let capped = req
            .clone()
            .with_max_iters(n)
            .and_then(|r| r.with_warm_start(Some(k.clone())))
            .unwrap();
        g.bench_function(format!("{}/{n}", sys.name()), |b| {
            b.iter(|| plan(sys, black_box(&line), &capped).unwrap())
        });
    }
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
