//! `sim/<system>`: one simulated second of the closed loop (500 control ticks, 2000 RK4 steps,
//! the system's own friction on) following a planned 0.5 m line in 1 s, so a figure divided by
//! 2000 is the cost of one RK4 step (four forward-dynamics evaluations) with its share of the
//! control. The plan is made once, outside the timing; the controller design (LQR) runs
//! inside, once per simulation. Not on the two-wheeled robot: that 4 cm-wheeled robot falls
//! 0.23 s into this line.
//!
//! Run: `cargo bench --bench sim -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Request, plan};
use shapeplan_sim::{LoopSettings, PlanReference, PlantFriction, PlantOptions, simulate};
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
    let settings = LoopSettings {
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
    bench_one(c, &CartPole::default());
    bench_one(c, &PlanarBallbot::default());
}

criterion_group!(benches, sim);
criterion_main!(benches);
