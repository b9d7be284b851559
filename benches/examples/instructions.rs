//! A driver for instruction counts, which do not depend on the machine's load: runs one kind
//! of evaluation `REPS` times on one system, so that `valgrind --tool=callgrind` of two runs
//! (`REPS` and 0) gives the instructions per evaluation by difference (docs/benchmarks.md,
//! "Generated equations of motion").
//!
//! ```text
//! cargo build --profile bench -p shapeplan-benches --example instructions
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/instructions own ballbot-arms 1000
//! ```
//!
//! `WHAT` is `ad`, `own`, `lin-ad`, `lin-own` (as the `dynamics` bench), `sim` (one simulated
//! second of the `sim` bench: 2000 RK4 steps, 500 control ticks, the system's own friction on)
//! or `sim-off` (the same without friction).

use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::{ad_forward_dynamics, ad_linearized, dynamics_state};
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Request, plan};
use shapeplan_sim::{LoopSettings, PlanReference, PlantFriction, PlantOptions, simulate};
use shapeplan_trajectory::Trajectory;
use shapeplan_two_wheeled::TwoWheeled;
use std::hint::black_box;

fn run<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys, what: &str, reps: usize)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let (q, qd, tau) = dynamics_state::<NS, N>();
    match what {
        "sim" | "sim-off" => {
            let line = Trajectory::line(Vector2::zeros(), Vector2::new(0.5, 0.0), 1.0).unwrap();
            let req = Request::default().with_allow_nonlinear(true);
            let p = plan(sys, &line, &req).unwrap();
            let reference = PlanReference::<NX, NS, N>::from_plan(&p).unwrap();
            let plant = PlantOptions {
                friction: if what == "sim" {
                    PlantFriction::Own
                } else {
                    PlantFriction::Off
                },
                ..Default::default()
            };
            let settings = LoopSettings {
                tail: 0.0,
                ..Default::default()
            };
            for _ in 0..reps {
                let run = simulate(sys, sys, black_box(&reference), &plant, &settings).unwrap();
                // How far it got (the two-wheeled robot falls 0.23 s into this line).
                eprintln!(
                    "{}: {:?} after {} ticks",
                    sys.name(),
                    run.status,
                    run.samples.len()
                );
            }
        }
        "ad" => (0..reps).for_each(|_| {
            black_box(ad_forward_dynamics(sys, black_box(&q), &qd, &tau));
        }),
        "own" => (0..reps).for_each(|_| {
            black_box(sys.forward_dynamics(black_box(&q), &qd, &tau).unwrap());
        }),
        "lin-ad" => (0..reps).for_each(|_| {
            black_box(ad_linearized(sys, black_box(&q), &qd, &tau));
        }),
        "lin-own" => (0..reps).for_each(|_| {
            black_box(
                sys.forward_dynamics_linearized(black_box(&q), &qd, &tau)
                    .unwrap(),
            );
        }),
        other => panic!("unknown WHAT `{other}`: ad, own, lin-ad, lin-own, sim or sim-off"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, what, system, reps] = args.as_slice() else {
        panic!("usage: instructions WHAT SYSTEM REPS");
    };
    let reps: usize = reps.parse().expect("REPS: a count");
    match system.as_str() {
        "cart-pole" => run(&CartPole::default(), what, reps),
        "planar-ballbot" => run(&PlanarBallbot::default(), what, reps),
        "ballbot" => run(&Ballbot::default(), what, reps),
        "ballbot-arms" => run(&BallbotArms::default(), what, reps),
        "two-wheeled" => run(&TwoWheeled::default(), what, reps),
        other => panic!("unknown system `{other}`"),
    }
}
