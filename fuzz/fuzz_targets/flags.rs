//! Fuzz target: the CLI's problem flags (`src/args.rs`, included as it is) laid over the
//! default problem must never panic: every line of the input is one flag's value (system,
//! preset, `--set`, trajectory, from, to, duration, dt, objective, method, contributions,
//! `--constrain`, `--limit`), and `ProblemArgs::problem` either builds the problem or returns
//! an error.
//!
//! Run: `cargo fuzz run flags` (from the repository root; .ci/run runs it for 60 s).
#![no_main]

#[allow(dead_code)]
#[path = "../../src/args.rs"]
mod args;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut lines = text.lines().map(str::to_string);
    let mut next = || lines.next().filter(|l| !l.is_empty());
    let number = |s: Option<String>| s.and_then(|s| s.parse::<f64>().ok());
    let a = args::ProblemArgs {
        scenario: None,
        system: next(),
        preset: next(),
        sets: next().into_iter().collect(),
        trajectory: next(),
        from: next(),
        to: next(),
        duration: number(next()),
        dt: number(next()),
        objective: next(),
        method: next(),
        contributions: next(),
        constrain: next().into_iter().collect(),
        allow_nonlinear: false,
        max_iters: next().and_then(|s| s.parse().ok()),
    };
    if let Some(limit) = next() {
        let _ = args::set_limits(&[limit]);
    }
    if let Ok(p) = a.problem() {
        // What the flags built is a problem the run accepts the sizes of.
        let t = p.desired().expect("problem() built the trajectory once already");
        let _ = shapeplan_problem::limits::check_samples(t.duration(), p.planner.dt());
    }
});
