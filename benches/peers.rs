//! `peers`: the Rust side of the side-by-side timing against scipy and CasADi + IPOPT
//! (tools/peers/run.sh, docs/benchmarks.md "Peers side by side"). Not a criterion bench: the
//! script alternates this process with the Python peers' processes in one run, so each
//! process times its own solves (the median of `RUNS` after one warm-up) and prints one JSON
//! line with the times and the optimum it reached, for the script to compare.
//!
//! Run (from the workspace root; the bench profile, as every bench):
//!
//! ```text
//! cargo bench --bench peers -- planner ballbot 50
//! cargo bench --bench peers -- collocation planar-ballbot 20
//! ```
//!
//! The problems are the other benches': Table II's plan (`planner/<system>`, default
//! request) and the collocation from zeros (`collocation/<system>`, default settings:
//! trapezoidal, N = 101), on each system's default preset.

use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::table2;
use shapeplan_cart_pole::CartPole;
use shapeplan_collocation::{CollocationSettings, InitialGuess, collocate};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Request, plan};
use shapeplan_two_wheeled::TwoWheeled;
use std::hint::black_box;
use std::time::Instant;

/// Median and minimum of `runs` timed calls of `f` after one untimed call, and its last value.
fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, f64, T) {
    let mut last = f();
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        last = black_box(f());
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], times[0], last)
}

fn json_list(v: impl Iterator<Item = f64>) -> String {
    let items: Vec<String> = v.map(|x| format!("{x:e}")).collect();
    format!("[{}]", items.join(", "))
}

fn run<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys, mode: &str, runs: usize)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = table2();
    match mode {
        "planner" => {
            let req = Request::default();
            let (median, min, p) = time(runs, || plan(sys, &line, &req).unwrap());
            // K row by row (n_s × n_x).
            let k: Vec<String> = (0..NS)
                .map(|r| json_list((0..NX).map(|c| p.k[(r, c)])))
                .collect();
            println!(
                "{{\"mode\": \"planner\", \"system\": \"{}\", \"runs\": {runs}, \"median_s\": {median:e}, \"min_s\": {min:e}, \"j\": {:e}, \"rmse_world\": {:e}, \"iterations\": {}, \"status\": {:?}, \"k\": [{}]}}",
                sys.name(),
                p.j,
                p.rmse_world,
                p.iterations,
                format!("{:?}", p.status).replace('"', "'"),
                k.join(", ")
            );
        }
        "collocation" => {
            let st = CollocationSettings::default();
            let (median, min, s) = time(runs, || {
                collocate(sys, &line, &InitialGuess::Zero, &st).unwrap()
            });
            println!(
                "{{\"mode\": \"collocation\", \"system\": \"{}\", \"runs\": {runs}, \"median_s\": {median:e}, \"min_s\": {min:e}, \"objective\": {:e}, \"rmse_world\": {:e}, \"iterations\": {}, \"status\": {:?}, \"violation\": {:e}, \"kkt\": {:e}, \"peak_lean_deg\": {:e}}}",
                sys.name(),
                s.objective,
                s.rmse_world,
                s.iterations,
                format!("{:?}", s.status).replace('"', "'"),
                s.violation,
                s.kkt,
                s.peak_lean_deg
            );
        }
        other => {
            eprintln!("peers: unknown mode `{other}` (planner or collocation)");
            std::process::exit(2);
        }
    }
}

fn main() {
    // cargo passes `--bench`; the rest are ours: MODE SYSTEM [RUNS].
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let (Some(mode), Some(system)) = (args.first(), args.get(1)) else {
        eprintln!("usage: peers planner|collocation SYSTEM [RUNS]");
        std::process::exit(2);
    };
    let runs: usize = match args.get(2).map(|r| r.parse()) {
        None => 20,
        Some(Ok(r)) if r > 0 => r,
        Some(_) => {
            eprintln!("peers: RUNS must be a positive integer");
            std::process::exit(2);
        }
    };
    // The system by its own name (no name written here: the registry's rule, docs/ARCHITECTURE.md).
    let m = mode.as_str();
    let (cp, pb, bb, ba, tw) = (
        CartPole::default(),
        PlanarBallbot::default(),
        Ballbot::default(),
        BallbotArms::default(),
        TwoWheeled::default(),
    );
    if system == cp.name() {
        run(&cp, m, runs)
    } else if system == pb.name() {
        run(&pb, m, runs)
    } else if system == bb.name() {
        run(&bb, m, runs)
    } else if system == ba.name() {
        run(&ba, m, runs)
    } else if system == tw.name() {
        run(&tw, m, runs)
    } else {
        eprintln!("peers: unknown system `{system}`");
        std::process::exit(2);
    }
}
