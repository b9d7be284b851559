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
    let hold = write("hold.toml", "hold_blend = 3.0");
    assert_eq!(rmse(&hold), flagged("--replan-hold-blend", "3"));
    // A setting refused only once the run starts is named as the file gives it, at its line;
    // the study names the flag.
    let slow = write("slow.toml", "estimate = 5.0");
    let out = run(&["simulate", "--scenario", &slow]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{slow}:"))
            && err.contains(": simulation.replan.estimate: 5 s is too slow for this system"),
        "{err}"
    );
    let study = dir.join("study");
    let out = run(&[
        "montecarlo",
        "--trials",
        "2",
        "--replan",
        "50",
        "--replan-estimate",
        "5",
        "--out",
        &study.to_string_lossy(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error: --replan-estimate: 5 s is too slow for this system"),
        "{err}"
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
        (vec!["--replan-arm-outer-loop"], "--replan-arm-outer-loop"),
        (vec!["--replan-estimate", "0.02"], "--replan-estimate"),
        (
            vec!["--replan", "50", "--replan-estimate", "-0.1"],
            "--replan-estimate:",
        ),
        (
            vec!["--replan", "50", "--replan-estimate", "5"],
            "error: --replan-estimate: 5 s is too slow for this system",
        ),
        (vec!["--replan-correction", "body"], "--replan-correction"),
        (vec!["--replan-hold-blend", "3"], "--replan-hold-blend"),
        (
            vec!["--replan", "50", "--replan-hold-blend", "0"],
            "--replan-hold-blend:",
        ),
        (
            vec!["--replan", "50", "--replan-correction", "arms"],
            "--replan-correction",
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

/// One row of [`replanning_at_its_defaults_meets_item_2_on_every_system_and_experiment`]: a
/// scenario, its plant's friction, whether the run is disturbed (pushed, mismatched or noisy:
/// up to 1 % failed replans allowed, else none), the largest peak torque allowed as a multiple
/// of Fig. 4's on the same run, and the largest final error allowed as a multiple of Fig. 4's.
/// Item 2 asks for 3× and 1×; a row with more is a documented miss, and its `miss` band holds
/// the measured figure from below as well, so a miss that is met or gets worse shows.
struct Row {
    scenario: &'static str,
    friction: &'static str,
    disturbed: bool,
    torque_factor: f64,
    final_factor: f64,
    miss: Option<Miss>,
}

/// A documented miss of item 2: which figure, as a multiple of Fig. 4's on the same run, and
/// the band its measured value is held in.
#[derive(Clone, Copy)]
enum Miss {
    /// Peak torque / Fig. 4's peak torque, in `[low, high]`.
    Torque(f64, f64),
    /// Final error / Fig. 4's final error, in `[low, high]`.
    Final(f64, f64),
}

/// Issue 23, item 2 (docs/replanning.md, "Replanning's defaults"): replanning at its defaults
/// (50 Hz on budget timing, nothing else given: gentle replanning, the arms without their share
/// of the outer loop, the hand-over predicted on the designed loop's fast modes) against Fig. 4
/// on the same run, on each system's pushed scenario and every Sec. V experiment but
/// arms-raised (body-line, body-bezier, arms-forward, arms-lateral, arms-waving, body-arms,
/// carry): it completes, its peak lean stays inside the lean shape's linear region (the run's
/// `shape_bound_deg`), its peak torque is at most 3× Fig. 4's, it fails no replan undisturbed
/// and at most 1 % disturbed, and it ends no further from the goal than Fig. 4, on all
/// thirteen rows. (two-wheeled-pushed, 8.4× Fig. 4's torque with the error held, meets all four
/// since the fast modes' prediction: 1.01×; body-arms, 1.08× Fig. 4's final error with the
/// motion's blend after its end, since the hold's own blend: 0.71×,
/// `the_hold_s_blend_brings_body_arms_to_its_goal_where_the_motion_s_blend_does_not`.)
#[test]
fn replanning_at_its_defaults_meets_item_2_on_every_system_and_experiment() {
    let row = |scenario, friction, disturbed| Row {
        scenario,
        friction,
        disturbed,
        torque_factor: 3.0,
        final_factor: 1.0,
        miss: None,
    };
    let rows = [
        row("examples/scenarios/ballbot-line-pushed.toml", "off", true),
        row("examples/scenarios/body-line-pushed.toml", "own", true),
        row("examples/scenarios/cart-pole-pushed.toml", "off", true),
        row("examples/scenarios/planar-ballbot-pushed.toml", "off", true),
        row("examples/scenarios/ballbot-arms-pushed.toml", "off", true),
        row("examples/scenarios/two-wheeled-pushed.toml", "off", true),
        row("body-line", "off", false),
        row("body-bezier", "off", false),
        row("arms-waving", "off", false),
        row("carry", "off", false),
        row("arms-forward", "off", false),
        row("arms-lateral", "off", false),
        row("body-arms", "off", false),
    ];
    std::thread::scope(|scope| {
        for r in &rows {
            scope.spawn(move || meets_item_2(r, DEFAULTS));
        }
    });
}

/// Replanning at its defaults, 50 Hz on budget timing (reproducible).
const DEFAULTS: &[&str] = &["--replan", "50", "--replan-timing", "budget"];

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
/// 2's four criteria against Fig. 4 on the same run (the torque and final error within the
/// row's factors, a documented miss within its band); returns the replanned run's summary.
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
    assert!(
        f <= r.final_factor * f4,
        "{name}: final error {f} m, Fig. 4 {f4} m"
    );
    let band = |what: &str, ratio: f64, low: f64, high: f64| {
        assert!(
            (low..=high).contains(&ratio),
            "{name}: the documented miss's {what} is {ratio}× Fig. 4's, outside [{low}, {high}] \
             (docs/replanning.md, \"Replanning's defaults\": update the table and this band)"
        );
    };
    match r.miss {
        Some(Miss::Torque(low, high)) => band("peak torque", t / t4, low, high),
        Some(Miss::Final(low, high)) => band("final error", f / f4, low, high),
        None => {}
    }
    s
}

/// Issue 23, item 2 (docs/replanning.md, "The blend once the motion has ended"): the replans
/// made once the desired motion has ended blend over `hold_blend` (default 2.5 s), not the
/// motion's 2 s. With the motion's blend kept after the end (`--replan-hold-blend 2`, the
/// default before) body-arms is still converging when the run ends and ends further from the
/// goal than Fig. 4 (measured 1.08×, held in a band: the other three criteria met); at the
/// default it meets all four (the table above, measured 0.71×). Before the motion's end the
/// two runs are the same, bit for bit (the summary's peak lean and torque, set during the
/// motion, are equal).
#[test]
fn the_hold_s_blend_brings_body_arms_to_its_goal_where_the_motion_s_blend_does_not() {
    let motion_s = [DEFAULTS, &["--replan-hold-blend", "2"]].concat();
    let miss = Row {
        scenario: "body-arms",
        friction: "off",
        disturbed: false,
        torque_factor: 3.0,
        final_factor: 1.25,
        miss: Some(Miss::Final(1.0, 1.25)),
    };
    let go = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--scenario",
            "body-arms",
            "--friction",
            "off",
            "--json",
        ];
        args.extend(extra);
        json(&args)
    };
    std::thread::scope(|scope| {
        let motion_s = &motion_s;
        let before = scope.spawn(move || meets_item_2(&miss, motion_s));
        let now = go(DEFAULTS);
        let before = before.join().unwrap();
        for key in ["max_lean_deg", "peak_torque_nm"] {
            assert_eq!(before[key], now[key], "{key}");
        }
        let (b, n) = (
            before["vs_desired"]["final_m"].as_f64().unwrap(),
            now["vs_desired"]["final_m"].as_f64().unwrap(),
        );
        assert!(
            n < 0.9 * b,
            "final error {n} m at the default, {b} m with 2 s"
        );
    });
}

/// Issue 23, item 2 (docs/replanning.md, "Predicting the modes that settle"): the default
/// prediction holds the measured deviation from the current plan over the period but for the
/// part on the designed loop's modes that settle within it (`|μ| < e⁻³` over the period),
/// which it carries through the loop. With the error held whole (`--replan-prediction
/// error-held`, the default before) two-wheeled-pushed's period-two cycle at the hand-overs
/// returns (measured 8.44× Fig. 4's torque, held in a band: the other three criteria met); on
/// the ballbot, whose designed loop has no such mode at 50 Hz, the default is the held error
/// bit for bit (every figure of the summary but the measured planning times).
#[test]
fn the_fast_modes_prediction_removes_the_two_wheeled_cycle_and_is_the_held_error_elsewhere() {
    let held = [DEFAULTS, &["--replan-prediction", "error-held"]].concat();
    let cycle = Row {
        scenario: "examples/scenarios/two-wheeled-pushed.toml",
        friction: "off",
        disturbed: true,
        torque_factor: 10.0,
        final_factor: 1.0,
        miss: Some(Miss::Torque(3.0, 10.0)),
    };
    let go = |extra: &[&str]| {
        let mut args = vec!["simulate", "--scenario", "body-line", "--json"];
        args.extend(extra);
        let mut s = json(&args);
        // What the machine's load decides: the planning times and the deadlines they miss.
        let r = s["replan"].as_object_mut().unwrap();
        r.retain(|k, _| !k.starts_with("time") && k != "deadline_misses");
        s
    };
    std::thread::scope(|scope| {
        let held = &held;
        scope.spawn(move || meets_item_2(&cycle, held));
        let default = scope.spawn(move || go(DEFAULTS));
        let error_held = go(held);
        assert_eq!(default.join().unwrap(), error_held);
    });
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
    let closed = [DEFAULTS, &["--replan-prediction", "closed-loop"]].concat();
    let rows = [
        Row {
            scenario: "examples/scenarios/two-wheeled-pushed.toml",
            friction: "off",
            disturbed: true,
            torque_factor: 3.0,
            final_factor: 1.0,
            miss: None,
        },
        Row {
            scenario: "examples/scenarios/ballbot-line-pushed.toml",
            friction: "off",
            disturbed: true,
            torque_factor: 10.0,
            final_factor: 1.0,
            miss: None,
        },
    ];
    std::thread::scope(|scope| {
        for r in &rows {
            let closed = &closed;
            scope.spawn(move || meets_item_2(r, closed));
        }
    });
}

/// Issue 23, items 2 and 6 (docs/replanning.md, "The arms' outer loop under replanning"): the
/// arms' runaway under replanning is the outer loop's arm compensation (which no plan contains)
/// and the replans that restart from its result feeding each other; the defaults leave the
/// arms' share out (the table test above: arms-forward fails none of its replans). With the
/// share turned back on (`--replan-arm-outer-loop`) arms-forward fails most of its replans out
/// of range (measured 641 of 900, 33× Fig. 4's torque).
#[test]
fn with_the_arms_outer_loop_share_the_arms_run_away_under_replanning() {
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
        "--replan-arm-outer-loop",
    ]);
    let failed = s["replan"]["out_of_range"].as_u64().unwrap() as f64;
    let replans = s["replan"]["replans"].as_u64().unwrap() as f64;
    assert!(
        failed >= 0.3 * replans,
        "{failed} of {replans} out of range"
    );
}
