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

/// `signals.csv` of a run in `dir`, as columns by header name.
fn signals(dir: &std::path::Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.push(v.parse().unwrap());
        }
    }
    names.into_iter().zip(cols).collect()
}

/// Issue 23, item 1 (docs/replanning.md, "Constraints under replanning"): every replan keeps
/// the constrained shapes on their profiles (`c + Δ` with the profile evaluated from the
/// replan's time on). Before the fix the profiles restarted at every replan, so with
/// `--replan 50` the arms of arms-raised stayed at 0° instead of rising to −90° (90° off).
/// The profile is the plan made without replanning (`_planned`, exact on a constrained row;
/// zero on the rows of a set that does not contribute, which the plan holds upright).
/// Tolerance: the shape's own deviation from its profile without replanning, or
/// [`PROFILE_TOL_DEG`] where that is smaller. Every case replans with a 4 s blend and a 1 s
/// shape blend: at the earlier defaults (2 s, 0.5 s) the replans swing the body (carry to 28°,
/// with failed replans), and the arms' computed torque, pulled by the swinging body, leaves
/// its profile by up to 1.9° (measured, docs/replanning.md): issue 23's item 2, not this one.
#[test]
fn replans_keep_the_constrained_shapes_on_their_profiles() {
    const BLEND: &[&str] = &["--replan-blend", "4", "--replan-shape-blend", "1"];
    let cases: &[(&str, &[&str])] = &[
        ("examples/scenarios/arms-raised.toml", &["alpha_ly", "alpha_ry"]),
        ("arms-waving", &["alpha_lx", "alpha_ly", "alpha_rx", "alpha_ry"]),
        ("carry", &["alpha_ly", "alpha_ry"]),
        // Arms only: the body's set does not contribute, its plan holds it upright.
        ("arms-forward", &["phi_x", "phi_y"]),
        ("arms-lateral", &["phi_x", "phi_y"]),
    ];
    std::thread::scope(|scope| {
        for (i, (scenario, shapes)) in cases.iter().enumerate() {
            scope.spawn(move || {
                let dir = scratch("replan", &format!("profiles-{i}"));
                let (fig4, replanned) = (dir.join("fig4"), dir.join("replanned"));
                let go = |out: &std::path::Path, extra: &[&str]| {
                    let out = out.to_string_lossy().into_owned();
                    let mut args = vec!["simulate", "--scenario", scenario, "--out", &out];
                    args.extend(extra);
                    let o = run(&args);
                    assert!(
                        o.status.success(),
                        "{args:?}: {}",
                        String::from_utf8_lossy(&o.stderr)
                    );
                };
                go(&fig4, &[]);
                let mut extra = vec!["--replan", "50"];
                extra.extend(BLEND);
                go(&replanned, &extra);
                let (a, b) = (signals(&fig4), signals(&replanned));
                assert_eq!(a["t"], b["t"], "{scenario}: the replanned run did not complete");
                for shape in *shapes {
                    let profile = &a[&format!("{shape}_planned")];
                    let off = |x: &[f64]| {
                        x.iter()
                            .zip(profile)
                            .map(|(x, p)| (x - p).abs().to_degrees())
                            .fold(0.0, f64::max)
                    };
                    let tol = off(&a[*shape]).max(PROFILE_TOL_DEG);
                    let (sim, planned) = (off(&b[*shape]), off(&b[&format!("{shape}_planned")]));
                    assert!(
                        sim <= tol && planned <= tol,
                        "{scenario} {shape}: replanned {sim}° (plans {planned}°) off its profile, tolerance {tol}°"
                    );
                }
                let _ = std::fs::remove_dir_all(&dir);
            });
        }
    });
}

/// The tolerance of [`replans_keep_the_constrained_shapes_on_their_profiles`], degrees: Fig. 4
/// follows the profiles within 0.002°–0.04°, below what a replan that starts at the measured
/// shape holds while it blends the measurement's difference out (measured: up to 0.29°,
/// docs/replanning.md).
const PROFILE_TOL_DEG: f64 = 0.5;
