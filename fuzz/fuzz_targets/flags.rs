//! Fuzz target: command-line flags laid onto a scenario document through the one table of
//! settings (`shapeplan_scenario::settings`), exactly as the CLI lays them: every line of the
//! input is `FLAG VALUE` (a flag of `plan`, `simulate`, `montecarlo` or `sweep`, without `--`),
//! or `limit NAME=N`. The document is then read and converted as each command converts it;
//! nothing may panic, every refusal is an error.
//!
//! Run: `cargo fuzz run flags` (from the repository root; .ci/run runs it for 60 s).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shapeplan_scenario::settings::{self, Cmd};
use shapeplan_scenario::{Document, check_uses};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut doc = Document::new();
    let mut limits = shapeplan_problem::Limits::default();
    for line in text.lines() {
        let (flag, value) = line.split_once(' ').unwrap_or((line, ""));
        if flag == "limit" {
            if let Some((name, n)) = value.split_once('=')
                && let Ok(n) = n.trim().parse::<u64>()
            {
                let _ = limits.set(name.trim(), n);
                doc = doc.with_limits(limits);
            }
            continue;
        }
        let Some(s) = settings::SETTINGS
            .iter()
            .find(|s| s.key.is_some() && s.flag == Some(flag))
        else {
            continue;
        };
        if doc.flag(s, value).is_err() {
            return;
        }
    }
    let Ok(s) = doc.scenario() else {
        return;
    };
    for cmd in [Cmd::Plan, Cmd::Simulate, Cmd::Montecarlo, Cmd::Sweep] {
        let _ = check_uses(&s, cmd);
    }
    if let Ok(p) = s.problem() {
        // What the flags built is a problem the run accepts the sizes of.
        let t = p.desired().expect("problem() built the trajectory once already");
        let _ = p.limits.check_samples(t.duration(), p.planner.dt());
    }
    let _ = s.study();
    let _ = s.sweep();
    let _ = s.table2();
});
