//! Fuzz target: the scenario parser and the conversion of a parsed file into the typed problem
//! (system, trajectory, constraints, every setting) must never panic on any input.
//!
//! Run: `cargo fuzz run scenario -s none` (see docs/scenarios.md).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shapeplan_scenario::Scenario;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scenario::parse("fuzz.toml", text) {
        Ok(s) => {
            if let Ok(p) = s.problem() {
                let t = p.desired().expect("problem() built the trajectory once already");
                let total = t.duration();
                let _ = t.eval(total * 0.5);
                let shapes = p.system.info().expect("problem() built the system").shapes();
                let _ = p.request_for(&shapes, total);
            }
        }
        Err(e) => {
            // Every error names the file.
            assert!(e.to_string().starts_with("fuzz.toml"), "{e}");
        }
    }
});
