//! `collocation/<system>`: one whole direct-collocation solve of Table II's problem (2 m
//! straight line along x in 5 s, nonic; trapezoidal, N = 101, default settings) from zeros,
//! set-up included; `collocation-seeded/<system>` the same from the shape planner's plan (the
//! plan itself not timed). Beside `planner/<system>` in benches/planner.rs.
//!
//! Run: `cargo bench --bench collocation -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_collocation::{CollocationSettings, InitialGuess, Status, collocate};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Request, plan};
use shapeplan_problem::warm_start;
use shapeplan_trajectory::Trajectory;
use std::hint::black_box;

fn bench_one<Sys, const NX: usize, const NS: usize, const N: usize>(c: &mut Criterion, sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
    let st = CollocationSettings::default();
    let seeded = warm_start::from_plan(&plan(sys, &line, &Request::default()).unwrap());
    for (group, guess) in [
        ("collocation", InitialGuess::Zero),
        ("collocation-seeded", seeded),
    ] {
        let mut g = c.benchmark_group(group);
        g.sample_size(10);
        g.bench_function(sys.name(), |b| {
            b.iter(|| {
                let s = collocate(sys, black_box(&line), &guess, &st).unwrap();
                assert_eq!(s.status, Status::Solved);
                s
            })
        });
        g.finish();
    }
}

fn collocation(c: &mut Criterion) {
    bench_one(c, &CartPole::default());
    bench_one(c, &PlanarBallbot::default());
    bench_one(c, &Ballbot::default());
    bench_one(c, &BallbotArms::default());
}

criterion_group!(benches, collocation);
criterion_main!(benches);
