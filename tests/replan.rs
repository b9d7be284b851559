//! `simulate --replan` and the scenario key `replan` (docs/replanning.md).

use crate::cli::{json, run};

#[test]
fn simulate_replans_from_the_flag_and_from_the_file() {
    let flag = json(&[
        "simulate",
        "--scenario",
        "body-line",
        "--replan",
        "1",
        "--json",
    ]);
    // body-line: 4 s of motion and the 2 s tail, a replan at every whole second after 0.
    assert_eq!(flag["replan"]["replans"], 6, "{flag}");
    assert!(flag["replan"]["time_max_s"].as_f64().unwrap() > 0.0);
    let plain = json(&["simulate", "--scenario", "body-line", "--json"]);
    assert!(
        plain.get("replan").is_none(),
        "only replanning runs report it"
    );
    let file = "examples/scenarios/body-line-replanned.toml";
    let a = json(&["simulate", "--scenario", file, "--json"]);
    assert_eq!(a["replan"]["replans"], 12, "{a}");
    assert_eq!(a["outcome"]["status"], "completed");
    // Budget timing: the same run twice gives the same figures.
    let b = json(&["simulate", "--scenario", file, "--json"]);
    assert_eq!(a["final_error_m"], b["final_error_m"]);
    assert_eq!(a["rmse_world_m"], b["rmse_world_m"]);
}

#[test]
fn bad_replan_input_is_a_one_line_error() {
    for (args, needle) in [
        (vec!["--replan", "300"], "replan.hz"),
        (vec!["--replan", "-5"], "replan.hz"),
        (vec!["--replan-horizon", "2"], "--replan-horizon"),
        (
            vec!["--replan", "50", "--replan-blend", "nan"],
            "replan.blend",
        ),
    ] {
        let mut all = vec!["simulate", "--scenario", "body-line"];
        all.extend(args.iter().copied());
        let out = run(&all);
        assert_eq!(out.status.code(), Some(1), "{all:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
    }
}
