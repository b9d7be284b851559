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
        (
            vec!["--replan", "50", "--replan-prediction", "closed-loop"],
            "--replan-prediction: applies to timing = \"budget\" only",
        ),
        (vec!["--replan-max-iters", "2"], "--replan-max-iters"),
        (
            vec!["--replan", "50", "--replan-max-iters", "0"],
            "--replan-max-iters:",
        ),
        (
            vec!["--replan", "50", "--replan-shape-penalty", "0"],
            "--replan-shape-penalty:",
        ),
        (
            vec!["--replan", "50", "--replan-shape-penalty", "-1"],
            "--replan-shape-penalty:",
        ),
        (
            vec!["--replan", "50", "--replan-shape-penalty-to", "first-plan"],
            "--replan-shape-penalty-to: applies with shape_penalty only",
        ),
        (
            vec!["--replan", "50", "--replan-shape-penalty-on", "all"],
            "--replan-shape-penalty-on: applies with shape_penalty only",
        ),
        (
            vec!["--replan-no-arm-outer-loop"],
            "--replan-no-arm-outer-loop",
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
/// [`PROFILE_TOL_DEG`] where that is smaller. Replanning at its defaults on budget timing:
/// reproducible whatever else the machine runs (on measured timing a loaded machine misses
/// deadlines, and a late plan is a disturbance of its own).
#[test]
fn replans_keep_the_constrained_shapes_on_their_profiles() {
    const REPLAN: &[&str] = &["--replan", "50", "--replan-timing", "budget"];
    let cases: &[(&str, &[&str])] = &[
        (
            "examples/scenarios/arms-raised.toml",
            &["alpha_ly", "alpha_ry"],
        ),
        (
            "arms-waving",
            &["alpha_lx", "alpha_ly", "alpha_rx", "alpha_ry"],
        ),
        ("carry", &["alpha_ly", "alpha_ry"]),
        // arms-forward, arms-lateral and body-arms constrain no shape (no `[[constrain]]`: their
        // sets only share the compensation), so they have no profile to keep.
    ];
    std::thread::scope(|scope| {
        for (i, (scenario, shapes)) in cases.iter().enumerate() {
            scope.spawn(move || {
                let dir = scratch("replan", &format!("profiles-{i}"));
                let (fig4, replanned) = (dir.join("fig4"), dir.join("replanned"));
                let go = |out: &std::path::Path, extra: &[&str]| {
                    let out = out.to_string_lossy().into_owned();
                    // The ideal plant: with the ballbot's ball friction (simulate's default)
                    // the arms lag 1–2.8° behind (docs/replanning.md), a tracking matter.
                    let mut args = vec![
                        "simulate",
                        "--scenario",
                        scenario,
                        "--friction",
                        "off",
                        "--out",
                        &out,
                    ];
                    args.extend(extra);
                    let o = run(&args);
                    assert!(
                        o.status.success(),
                        "{args:?}: {}",
                        String::from_utf8_lossy(&o.stderr)
                    );
                };
                go(&fig4, &[]);
                go(&replanned, REPLAN);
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
/// follows the profiles within 0.001°–0.004°, below what a replan that starts at the measured
/// shape holds while it blends the measurement's difference out (measured: up to 0.27°,
/// docs/replanning.md).
const PROFILE_TOL_DEG: f64 = 0.5;

/// Issue 23, item 3: a replanning run is reported against the desired path and against the
/// first plan, and the RMSE against the newest plan is labelled for what it is. The pushed
/// ballbot of the issue (examples/scenarios/ballbot-line-pushed.toml) on budget timing: the
/// push moves the robot off the first plan, which every newest plan follows, so the distance
/// to the newest plan is smaller than to the first; without replanning there is no first-plan
/// figure, and the desired-path figure is there too. Every shape's simulated peak is reported
/// with its own bound.
#[test]
fn replanning_is_reported_against_the_desired_path_and_the_first_plan() {
    let file = "examples/scenarios/ballbot-line-pushed.toml";
    let args = ["simulate", "--scenario", file, "--replan", "50"];
    let budget = [&args[..], &["--replan-timing", "budget", "--json"]].concat();
    let s = json(&budget);
    let first = s["vs_first_plan"]["rmse_m"].as_f64().unwrap();
    let desired = s["vs_desired"]["rmse_m"].as_f64().unwrap();
    let newest = s["rmse_world_m"].as_f64().unwrap();
    assert!(first.is_finite() && desired.is_finite(), "{s}");
    assert!(
        newest < first,
        "newest plan {newest} m, first plan {first} m"
    );
    let shapes = s["shapes"].as_array().unwrap().len();
    assert_eq!(s["peak_shape_deg"].as_array().unwrap().len(), shapes);
    assert_eq!(s["shape_bound_deg"].as_array().unwrap().len(), shapes);
    assert_eq!(
        s["shape_bound_deg"][0], 10.0,
        "the ballbot's body lean bound"
    );
    let plain = json(&["simulate", "--scenario", file, "--json"]);
    assert!(plain.get("vs_first_plan").is_none(), "{plain}");
    assert!(plain["vs_desired"]["final_m"].as_f64().is_some());
    // The text summary says which plan each RMSE is against.
    let o = run(&[&args[..], &["--replan-timing", "budget"]].concat());
    let text = String::from_utf8_lossy(&o.stdout);
    for line in [
        "RMSE sim vs desired path",
        "RMSE sim vs first plan",
        "RMSE sim vs newest plan (what the controllers tracked",
        "peak shapes (simulated, each against its linear-region bound): phi_x",
    ] {
        assert!(text.contains(line), "no `{line}` in:\n{text}");
    }
}

/// One row of [`gentle_replanning_meets_item_2_on_every_pushed_system_and_experiment`]: a
/// scenario, its plant's friction, whether the run is disturbed (pushed, mismatched or noisy:
/// up to 1 % failed replans allowed, else none), and the largest peak torque allowed as a
/// multiple of Fig. 4's on the same run.
struct Row {
    scenario: &'static str,
    friction: &'static str,
    disturbed: bool,
    torque_factor: f64,
}

/// Issue 23, item 2 (docs/replanning.md, "Gentle replanning"): replanning at 50 Hz on budget
/// timing with `--replan-anchor plan` (errors against the current plan, hand-over continuous in
/// the shape accelerations) against Fig. 4 on the same run, on each system's pushed scenario
/// and the Sec. V experiments the CI can afford (body-line, body-bezier, arms-waving, carry;
/// arms-forward, arms-lateral and body-arms take minutes per run, and their arms run away
/// under gentle replanning (arms-forward under the defaults too); with the arms' range check
/// they complete, but most replans fail out of range: measured and documented,
/// docs/replanning.md, "The arms under replanning"): it completes, its peak lean
/// stays inside the lean shape's linear region (the run's `shape_bound_deg`), its peak torque
/// is at most 3× Fig. 4's, it fails no replan undisturbed and at most 1 % disturbed, and it ends
/// no further from the goal than Fig. 4. The one exception, measured and documented:
/// two-wheeled-pushed peaks at 8.4× Fig. 4's torque (a hand-over cycle of its fast balancing
/// loop, docs/replanning.md), held here under 10× so a regression still shows.
#[test]
fn gentle_replanning_meets_item_2_on_every_pushed_system_and_experiment() {
    let row = |scenario, friction, disturbed| Row {
        scenario,
        friction,
        disturbed,
        torque_factor: 3.0,
    };
    let rows = [
        row("examples/scenarios/ballbot-line-pushed.toml", "off", true),
        row("examples/scenarios/body-line-pushed.toml", "own", true),
        row("examples/scenarios/cart-pole-pushed.toml", "off", true),
        Row {
            torque_factor: 10.0,
            ..row("examples/scenarios/two-wheeled-pushed.toml", "off", true)
        },
        row("body-line", "off", false),
        row("body-bezier", "off", false),
        row("arms-waving", "off", false),
        row("carry", "off", false),
    ];
    std::thread::scope(|scope| {
        for r in &rows {
            scope.spawn(move || meets_item_2(r, GENTLE));
        }
    });
}

/// Gentle replanning at 50 Hz on budget timing (`--replan-anchor plan`).
const GENTLE: &[&str] = &[
    "--replan",
    "50",
    "--replan-timing",
    "budget",
    "--replan-anchor",
    "plan",
];

/// The largest peak torque of a run's summary, N·m.
fn peak_torque(s: &serde_json::Value) -> f64 {
    s["peak_torque_nm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap().abs())
        .fold(0.0, f64::max)
}

/// Runs `r` without replanning (Fig. 4) and with the flags `replan`, and checks issue 23 item
/// 2's four criteria against Fig. 4 on the same run; returns the replanned run's summary.
fn meets_item_2(r: &Row, replan: &[&str]) -> serde_json::Value {
    let go = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--scenario",
            r.scenario,
            "--friction",
            r.friction,
            "--json",
        ];
        args.extend(extra);
        json(&args)
    };
    let (fig4, s) = (go(&[]), go(replan));
    let name = r.scenario;
    assert_eq!(s["outcome"]["status"], "completed", "{name}: {s}");
    let bound = s["shape_bound_deg"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(serde_json::Value::as_f64)
        .fold(f64::INFINITY, f64::min);
    let lean = s["max_lean_deg"].as_f64().unwrap();
    assert!(lean <= bound, "{name}: peak lean {lean}° beyond {bound}°");
    let (t, t4) = (peak_torque(&s), peak_torque(&fig4));
    assert!(
        t <= r.torque_factor * t4,
        "{name}: peak torque {t} N·m, Fig. 4 {t4} N·m"
    );
    let failures = s["replan"]["failures"].as_u64().unwrap() as f64;
    let replans = s["replan"]["replans"].as_u64().unwrap() as f64;
    let allowed = if r.disturbed { 0.01 * replans } else { 0.0 };
    assert!(
        failures <= allowed,
        "{name}: {failures} of {replans} replans failed"
    );
    let (f, f4) = (
        s["vs_desired"]["final_m"].as_f64().unwrap(),
        fig4["vs_desired"]["final_m"].as_f64().unwrap(),
    );
    assert!(f <= f4, "{name}: final error {f} m, Fig. 4 {f4} m");
    s
}

/// Issue 23, item 2 (docs/replanning.md, "Prediction from the designed closed loop"): with
/// `--replan-prediction closed-loop` the hand-over state's shapes and rates come from the
/// designed loop's transition over the period, which removes two-wheeled-pushed's period-two
/// cycle at the hand-overs (measured 8.44× Fig. 4's torque with the error held, 1.01× with
/// the closed loop): the run meets all four criteria, the torque within 3× Fig. 4's. Its
/// documented price, ballbot-line-pushed at 7.4× Fig. 4's torque, is why it is not the
/// gentle default; the row here keeps it from growing.
#[test]
fn the_closed_loop_prediction_removes_the_two_wheeled_hand_over_cycle() {
    let closed = [GENTLE, &["--replan-prediction", "closed-loop"]].concat();
    let rows = [
        Row {
            scenario: "examples/scenarios/two-wheeled-pushed.toml",
            friction: "off",
            disturbed: true,
            torque_factor: 3.0,
        },
        Row {
            scenario: "examples/scenarios/ballbot-line-pushed.toml",
            friction: "off",
            disturbed: true,
            torque_factor: 10.0,
        },
    ];
    std::thread::scope(|scope| {
        for r in &rows {
            let closed = &closed;
            scope.spawn(move || meets_item_2(r, closed));
        }
    });
}

/// Gentle replanning without the arms' share of the outer loop (`--replan-no-arm-outer-loop`).
const GENTLE_ARMS_ON_PLAN: &[&str] = &[
    "--replan",
    "50",
    "--replan-timing",
    "budget",
    "--replan-anchor",
    "plan",
    "--replan-no-arm-outer-loop",
];

/// Issue 23, items 2 and 6 (docs/replanning.md, "The arms' outer loop under replanning"): the
/// arms' runaway under replanning is the outer loop's arm compensation (which no plan contains)
/// and the replans that restart from its result feeding each other. With the arms' share of the
/// outer loop (gentle replanning as it is) arms-forward fails most of its replans out of range
/// (measured 641 of 900, 33× Fig. 4's torque); with `--replan-no-arm-outer-loop` it and
/// arms-lateral meet item 2's four criteria (measured 0 of 900 and 0 of 1100 failed, 1.02× and
/// 0.49× Fig. 4's torque, 0.05 and 0.01 cm from the goal against 0.22 and 0.06 cm). body-arms
/// meets three (0 of 800 failed, 0.43×, lean 0.30°) and ends 0.70 mm from the goal against
/// Fig. 4's 0.65 mm, still converging when the run ends (1.03 mm a second before): the final
/// error is held here within 1.25× Fig. 4's, the documented exception.
#[test]
fn without_the_arms_outer_loop_share_replanning_holds_the_arms_experiments() {
    let row = |scenario, torque_factor| Row {
        scenario,
        friction: "off",
        disturbed: false,
        torque_factor,
    };
    std::thread::scope(|scope| {
        scope.spawn(|| meets_item_2(&row("arms-forward", 3.0), GENTLE_ARMS_ON_PLAN));
        scope.spawn(|| meets_item_2(&row("arms-lateral", 3.0), GENTLE_ARMS_ON_PLAN));
        scope.spawn(|| {
            let run = |extra: &[&str]| {
                let mut args = vec!["simulate", "--scenario", "body-arms", "--friction", "off"];
                args.extend(extra);
                args.push("--json");
                json(&args)
            };
            let (fig4, s) = (run(&[]), run(GENTLE_ARMS_ON_PLAN));
            assert_eq!(s["outcome"]["status"], "completed", "{s}");
            assert_eq!(s["replan"]["failures"], 0, "{s}");
            assert!(s["max_lean_deg"].as_f64().unwrap() <= 10.0);
            assert!(peak_torque(&s) <= 3.0 * peak_torque(&fig4));
            let (f, f4) = (
                s["vs_desired"]["final_m"].as_f64().unwrap(),
                fig4["vs_desired"]["final_m"].as_f64().unwrap(),
            );
            assert!(f <= 1.25 * f4, "final error {f} m, Fig. 4 {f4} m");
        });
        // The mechanism: the same experiment with the arms' share of the outer loop.
        scope.spawn(|| {
            let s = json(&[
                "simulate",
                "--scenario",
                "arms-forward",
                "--friction",
                "off",
                "--json",
                "--replan",
                "50",
                "--replan-timing",
                "budget",
                "--replan-anchor",
                "plan",
            ]);
            let failed = s["replan"]["out_of_range"].as_u64().unwrap() as f64;
            let replans = s["replan"]["replans"].as_u64().unwrap() as f64;
            assert!(
                failed >= 0.3 * replans,
                "{failed} of {replans} out of range"
            );
        });
    });
}
