//! One description of a run (issue 21): what each command honours of a scenario document, a
//! file and the flags meaning the same, built-in scenarios in every command, seeds exact. The
//! refusals are rows of the hostile table (tests/bad_input.rs).

use crate::cli::{json, run, run_ok, scratch};
use serde_json::Value;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

/// A short study on the cart-pole (0.5 m in 2 s): two trials take well under a second.
const SHORT: &str =
    "system = \"cart-pole\"\n[trajectory]\nkind = \"line\"\nto = [0.5]\nduration = 2.0\n";

#[test]
fn montecarlo_honours_the_files_replanning_study_and_output_folder() {
    let dir = scratch("document", "montecarlo");
    let mine = dir.join("mine");
    let file = write(
        &dir,
        "s.toml",
        &format!(
            "{SHORT}[simulation]\nreplan = {{ hz = 10.0, timing = \"budget\" }}\n\
             [montecarlo]\ntrials = 2\npush_max = 5.0\nseed = \"18446744073709551615\"\n\
             [output]\ndir = \"{}\"\n",
            mine.display()
        ),
    );
    run_ok(&["montecarlo", "--scenario", &file]);
    let m = manifest(&mine);
    let settings = m["settings"].as_str().unwrap();
    assert!(settings.contains("replan_hz=10 "), "{settings}");
    assert!(settings.contains("push_max: 5.0"), "{settings}");
    assert_eq!(m["trials"], 2);
    assert_eq!(m["seed"], "18446744073709551615");
    // The output folder is no part of the study: shards of one study go anywhere.
    assert!(!settings.contains("mine"), "{settings}");
    // The flags are the same keys: the same study, the same settings.
    let flags = dir.join("flags");
    run_ok(&[
        "montecarlo",
        "--system",
        "cart-pole",
        "--to",
        "0.5",
        "--duration",
        "2",
        "--replan",
        "10",
        "--trials",
        "2",
        "--push-max",
        "5",
        "--seed",
        "18446744073709551615",
        "--out",
        flags.to_str().unwrap(),
    ]);
    assert_eq!(manifest(&flags)["settings_hash"], m["settings_hash"]);
    for name in ["trials.csv", "summary.json"] {
        assert_eq!(
            std::fs::read(mine.join(name)).unwrap(),
            std::fs::read(flags.join(name)).unwrap(),
            "{name}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn montecarlo_runs_a_builtin_scenario() {
    let dir = scratch("document", "builtin");
    let v = json(&[
        "montecarlo",
        "--scenario",
        "body-line",
        "--trials",
        "1",
        "--replan",
        "10",
        "--push-max",
        "5",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["system"], "ballbot");
    let settings = manifest(&dir)["settings"].as_str().unwrap().to_string();
    assert!(
        settings.contains("to: [1.0, 1.0], duration: 4.0"),
        "{settings}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_writes_the_files_its_document_asks_for() {
    let dir = scratch("document", "simulate");
    let mine = dir.join("mine");
    let file = write(
        &dir,
        "s.toml",
        &format!(
            "{SHORT}[output]\ndir = \"{}\"\nplot = true\n",
            mine.display()
        ),
    );
    run_ok(&["simulate", "--scenario", &file]);
    for f in ["signals.csv", "summary.json", "position.svg"] {
        assert!(mine.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_seed_is_exact() {
    // Two seeds one apart in the 19th digit: the same double, different runs.
    let final_error = |seed: &str| {
        json(&[
            "simulate",
            "--scenario",
            "body-line",
            "--noise",
            "0.05,0.5",
            "--seed",
            seed,
            "--json",
        ])["final_error_m"]
            .as_f64()
            .unwrap()
    };
    assert_eq!(2191970546429000260_f64, 2191970546429000192_f64);
    assert_ne!(
        final_error("2191970546429000260"),
        final_error("2191970546429000192")
    );
}

#[test]
fn a_file_and_the_flags_are_the_same_problem() {
    let dir = scratch("document", "same");
    let file = write(&dir, "s.toml", SHORT);
    let mut a = json(&["plan", "--scenario", &file, "--json"]);
    let mut b = json(&[
        "plan",
        "--system",
        "cart-pole",
        "--to",
        "0.5",
        "--duration",
        "2",
        "--json",
    ]);
    for v in [&mut a, &mut b] {
        v.as_object_mut().unwrap().remove("wall_time_s");
    }
    assert_eq!(a, b);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validate_refuses_what_the_documents_commands_refuse() {
    let dir = scratch("document", "validate");
    let file = write(
        &dir,
        "s.toml",
        &format!("{SHORT}[simulation]\npush = {{ force = [5.0], start = 1.0, duration = 0.2 }}\n"),
    );
    // For simulate, the push is the plant's.
    let ok = run(&["validate", &file]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    // With a study in the document, the study would refuse it: so does validate.
    let both = write(
        &dir,
        "both.toml",
        &format!(
            "{}\n[montecarlo]\ntrials = 2\n",
            std::fs::read_to_string(&file).unwrap()
        ),
    );
    let out = run(&["validate", &both]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("simulation.push: not used by `shapeplan montecarlo`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
