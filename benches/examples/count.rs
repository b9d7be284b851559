//! A driver for instruction counts (`valgrind --tool=callgrind`), which do not depend on what
//! else the machine runs: `N` repetitions of one problem of the benches.
//!
//! `cargo build --profile bench -p shapeplan-benches --example count`, then e.g.
//! `valgrind --tool=callgrind target/release/examples/count replan ballbot-arms 20` and the same
//! with `0`; the difference divided by 20 is one call's instructions (docs/benchmarks.md).
//!
//! Problems: `plan` (Table II), `replan` (the `replan` bench's), `replan-capped` (the same,
//! warm started from the rest-to-rest plan's gain and capped at one iteration). With
//! `PART=gamma` or `PART=directional` each repetition is instead one bare pass of the `limit`
//! bench (`gamma`, or `gamma_directional` with the plan's directions, on the plan's own inputs),
//! the instruction counterpart of that bench's limit.

use nalgebra::{SMatrix, SVector};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::{replan_problem, table2};
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{PlanResiduals, Request, plan, prepare};
use shapeplan_two_wheeled::TwoWheeled;
use std::hint::black_box;

fn run<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys, what: &str, n: usize)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let (line, req) = match what {
        "plan" => (table2(), Request::default()),
        "replan" => replan_problem(sys),
        "replan-capped" => {
            let (line, req) = replan_problem(sys);
            let k = plan(sys, &line, &Request::default()).unwrap().k;
            let req = req
                .with_max_iters(1)
                .and_then(|r| r.with_warm_start(Some(k)))
                .unwrap();
            (line, req)
        }
        other => panic!("unknown problem {other}: plan, replan or replan-capped"),
    };
    let p = plan(sys, &line, &req).unwrap();
    println!(
        "{} {what}: J = {:e}, {} iterations, {:?}, {} samples",
        sys.name(),
        p.j,
        p.iterations,
        p.evaluations,
        p.t.len()
    );
    let part = std::env::var("PART").unwrap_or_default();
    if part.is_empty() {
        for _ in 0..n {
            black_box(plan(sys, black_box(&line), &req).unwrap());
        }
        return;
    }
    let (prep, _) = prepare::<Sys, NX, NS, N>(sys, &line, &req).unwrap();
    let problem = PlanResiduals { sys, prep: &prep };
    let k = SMatrix::<f64, NS, NX>::from_column_slice(p.k.as_slice());
    let m = prep.net.len();
    let inputs: Vec<[SVector<f64, NS>; 3]> = (0..m).map(|i| prep.shapes(&k, i)).collect();
    let active = problem.active_params();
    let directions: Vec<Vec<[SVector<f64, NS>; 3]>> = (0..m)
        .map(|i| {
            let mut d = Vec::new();
            problem.directions(i, &active, &mut d);
            d
        })
        .collect();
    let mut out = vec![SVector::<f64, NX>::zeros(); active.len()];
    for _ in 0..n {
        match part.as_str() {
            "gamma" => {
                for [q, qd, qdd] in black_box(&inputs) {
                    black_box(sys.gamma(q, qd, qdd).unwrap());
                }
            }
            "directional" => {
                for (x, d) in black_box(&inputs).iter().zip(&directions) {
                    black_box(sys.gamma_directional(x, d, &mut out).unwrap());
                    black_box(&out);
                }
            }
            other => panic!("PART={other}: gamma or directional"),
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [what, system, n] = args.as_slice() else {
        panic!("usage: count PROBLEM SYSTEM N");
    };
    let n: usize = n.parse().expect("N is a count");
    match system.as_str() {
        "cart-pole" => run(&CartPole::default(), what, n),
        "planar-ballbot" => run(&PlanarBallbot::default(), what, n),
        "ballbot" => run(&Ballbot::default(), what, n),
        "ballbot-arms" => run(&BallbotArms::default(), what, n),
        "two-wheeled" => run(&TwoWheeled::default(), what, n),
        other => panic!("unknown system {other}"),
    }
}
