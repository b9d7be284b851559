//! Fuzz target: the readers of `animate` (plan.json, plan.csv, signals.csv, through
//! `shapeplan_view::read`'s text entries) and the page's checks must never panic, and every
//! error must name the file. The first byte picks the reader; the rest is the file's text.
//!
//! Run: `cargo fuzz run view_files -s none` (docs/reliability.md, "Fuzzing").
#![no_main]

use libfuzzer_sys::fuzz_target;
use shapeplan_problem::{SystemChoice, registry};
use shapeplan_view::read;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    // Each reader on each system (the CSV readers are told theirs, as `--system` does).
    let entry = registry::SYSTEMS[(pick as usize / 3) % registry::SYSTEMS.len()];
    let choice = SystemChoice::new(entry);
    let (file, got) = match pick % 3 {
        0 => ("plan.json", read::plan_json_text("plan.json", text, None, registry::SYSTEMS, "fuzz".into())),
        1 => ("plan.csv", read::plan_csv_text("plan.csv", text, choice, "fuzz".into())),
        _ => ("signals.csv", read::signals_csv_text("signals.csv", text, choice, "fuzz".into())),
    };
    match got {
        // What was read must also pass or fail the page's checks cleanly.
        Ok(motion) => {
            let _ = shapeplan_view::scene(&motion);
        }
        Err(e) => assert!(e.to_string().contains(file), "{e}"),
    }
});
