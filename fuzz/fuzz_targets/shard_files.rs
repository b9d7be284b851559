//! Fuzz target: the readers of `montecarlo merge` (a shard's manifest.json, trials.csv and
//! timing.csv, through `shapeplan_montecarlo::merge::check_shard`) must never panic, and every
//! error must name one of the shard's files or a manifest field. The input is the three texts
//! separated by NUL bytes; the first is seeded from a valid manifest by the fuzzer's own
//! mutations.
//!
//! Run: `cargo fuzz run shard_files -s none` (docs/reliability.md, "Fuzzing").
#![no_main]

use libfuzzer_sys::fuzz_target;
use shapeplan_montecarlo::merge::check_shard;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut parts = text.splitn(3, '\0');
    let manifest = parts.next().unwrap_or_default();
    let trials = parts.next().unwrap_or_default();
    let timing = parts.next();
    let names = ["s/manifest.json", "s/trials.csv", "s/timing.csv"];
    if let Err(e) = check_shard(
        names,
        manifest,
        trials,
        timing,
        &shapeplan_problem::Limits::default(),
        shapeplan_problem::registry::SYSTEMS,
    ) {
        let e = e.to_string();
        assert!(e.starts_with("s/"), "{e}");
    }
});
