//! `sim/<system>`: one simulated second of the closed loop (500 control ticks, 2000 RK4 steps,
//! CMU friction on) following a planned 0.5 m line in 1 s. The plan is made once, outside the
//! timing; the controller design (LQR) runs inside, once per simulation.
//!
//! Run: `cargo bench --bench sim -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{Request, plan};
use shapeplan_sim::{PlanReference, PlantFriction, PlantOptions, Settings, simulate};
use shapeplan_trajectory::Trajectory;
use std::hint::black_box;

fn bench_one<Sys, const NX: usize, const NS: usize, const N: usize>(c: &mut Criterion, sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(0.5, 0.0), 1.0).unwrap();
    let req = Request::default().with_allow_nonlinear(true);
    let p = plan(sys, &line, &req).unwrap();
    let reference = PlanReference::<NX, NS, N>::from_plan(&p).unwrap();
    let plant = PlantOptions {
        friction: PlantFriction::Own,
        ..Default::default()
    };
    let settings = Settings {
        tail: 0.0,
        ..Default::default()
    };
    let mut g = c.benchmark_group("sim");
    g.sample_size(10);
    g.bench_function(sys.name(), |b| {
        b.iter(|| simulate(sys, sys, black_box(&reference), &plant, &settings).unwrap())
    });
    g.finish();
}

fn sim(c: &mut Criterion) {
    bench_one(c, &Ballbot::default());
    bench_one(c, &BallbotArms::default());
}

criterion_group!(benches, sim);
criterion_main!(benches);
