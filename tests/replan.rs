//! `simulate --replan` and the scenario key `replan` (docs/replanning.md).

use crate::cli::{json, run, scratch};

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
    // The blend's kind and shape time, from the flags and from the file, reach the planner.
    let with = |extra: &[&str]| {
        let mut all = vec!["simulate", "--scenario", file, "--json"];
        all.extend(extra);
        json(&all)["rmse_world_m"].as_f64().unwrap()
    };
    let responsive = with(&["--replan-shape-blend", "0.5", "--replan-blend", "2"]);
    assert_eq!(
        responsive,
        a["rmse_world_m"].as_f64().unwrap(),
        "the defaults"
    );
    assert_ne!(with(&["--replan-shape-blend", "0.3"]), responsive);
    assert_ne!(with(&["--replan-kind", "smooth"]), responsive);
    // A capped replan is another plan; the warm start changes it only under the cap.
    let capped = with(&["--replan-max-iters", "1"]);
    assert_ne!(capped, responsive);
    assert_ne!(
        with(&["--replan-max-iters", "1", "--replan-warm-start"]),
        capped
    );
}

#[test]
fn the_scenario_file_sets_the_blend_kind() {
    let dir = scratch("replan", "kind");
    std::fs::create_dir_all(&dir).unwrap();
    let example = "examples/scenarios/body-line-replanned.toml";
    let base = std::fs::read_to_string(example).unwrap();
    let write = |name: &str, table: &str| {
        let path = dir.join(name);
        let text = base.replace(
            r#"replan = { hz = 2.0, timing = "budget" }"#,
            &format!(r#"replan = {{ hz = 2.0, timing = "budget", {table} }}"#),
        );
        assert_ne!(text, base);
        std::fs::write(&path, text).unwrap();
        path.to_string_lossy().into_owned()
    };
    let rmse =
        |path: &str| json(&["simulate", "--scenario", path, "--json"])["rmse_world_m"].clone();
    // The example with a flag: the same run as the file with the key.
    let flagged = |flag: &str, value: &str| {
        json(&["simulate", "--scenario", example, flag, value, "--json"])["rmse_world_m"].clone()
    };
    let smooth = write("smooth.toml", r#"kind = "smooth""#);
    assert_eq!(rmse(&smooth), flagged("--replan-kind", "smooth"));
    let short = write("short.toml", "shape_blend = 0.3");
    assert_eq!(rmse(&short), flagged("--replan-shape-blend", "0.3"));
    let capped = write("capped.toml", "max_iters = 1, warm_start = true");
    assert_eq!(
        rmse(&capped),
        json(&[
            "simulate",
            "--scenario",
            example,
            "--replan-max-iters",
            "1",
            "--replan-warm-start",
            "--json"
        ])["rmse_world_m"]
    );
    let zero = write("zero.toml", "max_iters = 0");
    let out = run(&["simulate", "--scenario", &zero]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("simulation.replan.max_iters"), "{err}");
    // A shape blend on the smooth kind is a one-line error naming the key.
    let bad = write("bad.toml", r#"kind = "smooth", shape_blend = 0.3"#);
    let out = run(&["simulate", "--scenario", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("simulation.replan.shape_blend"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_replan_input_is_a_one_line_error() {
    for (args, needle) in [
        (
            vec!["--replan", "300"],
            "--replan: the control rate (500 Hz) must be a whole multiple of it, got 300",
        ),
        (vec!["--replan", "-5"], "--replan:"),
        (vec!["--replan-horizon", "2"], "--replan-horizon"),
        (
            vec!["--replan", "50", "--replan-blend", "nan"],
            "--replan-blend:",
        ),
        (
            vec!["--replan", "50", "--replan-shape-blend", "0"],
            "--replan-shape-blend:",
        ),
        (
            vec!["--replan", "50", "--replan-shape-blend", "inf"],
            "--replan-shape-blend:",
        ),
        (
            vec![
                "--replan",
                "50",
                "--replan-kind",
                "smooth",
                "--replan-shape-blend",
                "0.3",
            ],
            "--replan-shape-blend",
        ),
        (vec!["--replan-kind", "smooth"], "--replan-kind"),
        (vec!["--replan-warm-start"], "--replan-warm-start"),
        (vec!["--replan-max-iters", "2"], "--replan-max-iters"),
        (
            vec!["--replan", "50", "--replan-max-iters", "0"],
            "--replan-max-iters:",
        ),
    ] {
        let mut all = vec!["simulate", "--scenario", "body-line"];
        all.extend(args.iter().copied());
        let out = run(&all);
        assert_eq!(out.status.code(), Some(1), "{all:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
    }
    // A count that is no whole number is an error naming the flag.
    let out = run(&[
        "simulate",
        "--scenario",
        "body-line",
        "--replan",
        "50",
        "--replan-max-iters",
        "-1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("--replan-max-iters: `-1` is not a whole number >= 0")
    );
}
