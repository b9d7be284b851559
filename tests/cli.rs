//! The CLI, run as a process.

use serde_json::Value;
use std::process::{Command, Output};

pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shapeplan"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// [`run`], asserting that the command succeeded (its stderr in the failure message).
#[track_caller]
pub fn run_ok(args: &[&str]) -> Output {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A fresh scratch folder for one test (`prefix` names the test file, `name` the test), removed
/// first if an earlier run left it.
pub fn scratch(prefix: &str, name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("shapeplan-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

pub fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn inspect_ballbot_json_is_eq22_and_eq23() {
    let v = json(&["inspect", "--system", "ballbot", "--json"]);
    assert_eq!(v["system"], "ballbot");
    assert_eq!(v["position"], serde_json::json!(["theta_x", "theta_y"]));
    assert_eq!(v["shape"], serde_json::json!(["phi_x", "phi_y"]));
    // ijrr2014: η1 = I_w + (m_b + m_w) r_w², η2 = m_b ℓ_b r_w, η3 = m_b g ℓ_b.
    let (r, mw, iw, mb, lb, g) = (0.1058, 2.44, 0.0174, 51.66, 0.69, 9.81);
    let k = mb * g * lb / (iw + (mb + mw) * r * r + mb * lb * r);
    let k0 = matrix(&v["k0_qs"]);
    assert!(k0[0][0] == 0.0 && k0[1][1] == 0.0);
    assert!(
        rel(k0[0][1], k) < 1e-9 && rel(k0[1][0], -k) < 1e-9,
        "{k0:?}"
    );
    let kx = matrix(&v["k0_qx"]);
    assert!(
        rel(kx[0][1], -1.0 / k) < 1e-9 && rel(kx[1][0], 1.0 / k) < 1e-9,
        "{kx:?}"
    );
    assert!(v.get("gamma").is_none(), "no state given, no gamma");
}

#[test]
fn inspect_arms_json_shapes_and_gamma() {
    let v = json(&[
        "inspect",
        "--system",
        "ballbot-arms",
        "--contributions",
        "body=0.5,left-arm=0.25,right-arm=0.25",
        "--qs",
        "0,-0.2,0,-0.2,0.01,0.02",
        "--qs-dot",
        "0,0.1,0,0.1,0,0",
        "--json",
    ]);
    let k0 = matrix(&v["k0_qs"]);
    let kx = matrix(&v["k0_qx"]);
    assert_eq!((k0.len(), k0[0].len()), (2, 6));
    assert_eq!(
        (kx.len(), kx[0].len()),
        (6, 2),
        "one row per shape variable"
    );
    for i in 0..2 {
        for j in 0..2 {
            let p: f64 = (0..6).map(|k| k0[i][k] * kx[k][j]).sum();
            assert!((p - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
        }
    }
    assert_eq!(v["gamma"].as_array().unwrap().len(), 2);
    assert_eq!(v["gamma_static"].as_array().unwrap().len(), 2);
    assert_ne!(v["gamma"], v["gamma_static"], "velocity terms matter");
}

#[test]
fn inspect_set_overrides_parameters() {
    let v = json(&["inspect", "--system", "cart-pole", "--set", "g=3", "--json"]);
    assert!((matrix(&v["k0_qs"])[0][0] - 3.0).abs() < 1e-12);
    let v = json(&[
        "inspect",
        "--system",
        "planar-ballbot",
        "--preset",
        "ijrr2013",
        "--set",
        "m_b=60",
        "--json",
    ]);
    assert_eq!(v["parameters"]["m_b"], 60.0);
    assert_eq!(v["parameters"]["l_b"], 0.87);
}

/// `systems` lists the registry, in its order: the list comes from
/// `shapeplan_problem::registry`, so a sixth system needs no edit here.
#[test]
fn systems_lists_every_registered_system() {
    use shapeplan_problem::registry;
    let v = json(&["systems", "--json"]);
    let listed = v["systems"].as_array().unwrap();
    let names: Vec<&str> = listed.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, registry::names());
    for (s, e) in listed.iter().zip(registry::SYSTEMS) {
        let dims = (s["n"].as_u64(), s["n_x"].as_u64(), s["n_s"].as_u64());
        let want = (e.dims.n as u64, e.dims.nx as u64, e.dims.ns as u64);
        assert_eq!(
            dims,
            (Some(want.0), Some(want.1), Some(want.2)),
            "{}",
            e.name
        );
    }
    let arms = listed
        .iter()
        .find(|s| s["name"] == registry::BALLBOT_ARMS.name)
        .unwrap();
    assert_eq!(
        (
            arms["n"].as_u64(),
            arms["n_x"].as_u64(),
            arms["n_s"].as_u64()
        ),
        (Some(8), Some(2), Some(6))
    );
    let text = run(&["systems"]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("alpha_ly"));
}

#[test]
fn human_readable_inspect() {
    let out = run(&[
        "inspect",
        "--system",
        "ballbot-arms",
        "--qs",
        "0,0,0,0,0,0.1",
    ]);
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.contains("K0_qs") && s.contains("K0_qx") && s.contains("Γ[theta_x]"),
        "{s}"
    );
}

/// Bad input: a clear message naming the field, a non-zero exit, never a panic.
#[test]
fn bad_input_is_a_clear_error() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["inspect", "--system", "segway"],
            "unknown system `segway`",
        ),
        (
            &["inspect", "--system", "ballbot", "--preset", "ijrr2099"],
            "unknown preset `ijrr2099`",
        ),
        (
            &["inspect", "--system", "ballbot", "--set", "m_a=1"],
            "unknown parameter `m_a`",
        ),
        (
            &["inspect", "--system", "ballbot", "--set", "m_b=-3"],
            "`m_b` = -3: must be > 0",
        ),
        (
            &["inspect", "--system", "ballbot", "--set", "m_b=inf"],
            "--set m_b: must be a finite number",
        ),
        (
            &["inspect", "--system", "ballbot", "--set", "m_b"],
            "--set: `m_b` is not of the form NAME=VALUE",
        ),
        (
            &["inspect", "--system", "ballbot", "--set", "m_b=heavy"],
            "`heavy` is not a number",
        ),
        (
            &["inspect", "--system", "ballbot", "--qs", "0.1"],
            "qs: expected 2 values, got 1",
        ),
        (
            &["inspect", "--system", "ballbot", "--qs", "0.1,NaN"],
            "qs[1]: value NaN is not finite",
        ),
        (
            &["inspect", "--system", "ballbot", "--qs", "0.1,x"],
            "qs[1]: `x` is not a number",
        ),
        (
            &["inspect", "--system", "ballbot", "--qs-dot", "1,2,3"],
            "qs_dot: expected 2 values, got 3",
        ),
        (
            &[
                "inspect",
                "--system",
                "ballbot-arms",
                "--contributions",
                "body=0.5,left-arm=0.4",
            ],
            "sum to 0.9",
        ),
        (
            &[
                "inspect",
                "--system",
                "ballbot-arms",
                "--contributions",
                "body=1.5,left-arm=-0.5",
            ],
            "`left-arm` is -0.5; ratios must be >= 0",
        ),
        (
            &[
                "inspect",
                "--system",
                "ballbot-arms",
                "--contributions",
                "legs=1",
            ],
            "unknown shape set `legs`",
        ),
        (
            &[
                "inspect",
                "--system",
                "ballbot",
                "--contributions",
                "left-arm=1",
            ],
            "unknown shape set `left-arm`",
        ),
        (
            &[
                "inspect",
                "--system",
                "cart-pole",
                "--contributions",
                "body",
            ],
            "--contributions: `body` is not of the form NAME=VALUE",
        ),
    ];
    for (args, want) in cases {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: expected `{want}` in `{err}`");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
    // A usage error (missing --system) is clap's, with exit code 2.
    assert_eq!(run(&["inspect"]).status.code(), Some(2));
}

#[test]
fn plan_defaults_to_table2_on_the_ballbot() {
    let v = json(&["plan", "--json"]);
    for key in [
        "status",
        "iterations",
        "objective",
        "j",
        "rmse_world",
        "rmse_theta",
        "wall_time_s",
        "k",
        "peak_shape_deg",
    ] {
        assert!(v.get(key).is_some(), "missing `{key}`");
    }
    assert_eq!(v["system"], "ballbot");
    assert_eq!(v["status"], "converged");
    assert_eq!(v["objective"], "position");
    let rmse = v["rmse_world"].as_f64().unwrap();
    assert!((rmse - 0.0478).abs() < 0.0478 * 0.02, "{rmse}");
    let k = matrix(&v["k"]);
    assert_eq!((k.len(), k[0].len()), (2, 2), "rows = shape variables");
    assert_eq!(v["samples"]["t"].as_array().unwrap().len(), 501);
}

#[test]
fn plan_cart_pole_rmse_theta_equals_world_and_writes_files() {
    let dir = std::env::temp_dir().join(format!("shapeplan-cli-{}", std::process::id()));
    let v = json(&[
        "plan",
        "--system",
        "cart-pole",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["rmse_world"], v["rmse_theta"]);
    let csv = std::fs::read_to_string(dir.join("plan.csv")).unwrap();
    assert_eq!(csv.lines().count(), 502, "header + one row per sample");
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .starts_with("t,world_x_desired,world_x,x_desired,x,x_ddot,phi")
    );
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    assert_eq!(j["j"], v["j"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn plan_with_constrained_arms() {
    let v = json(&[
        "plan",
        "--system",
        "ballbot-arms",
        "--trajectory",
        "hold",
        "--duration",
        "8",
        "--constrain",
        "alpha_ly=pulse:-90:1:2:2:2",
        "--constrain",
        "alpha_ry=pulse:-90:1:2:2:2",
        "--json",
    ]);
    let world = matrix(&v["samples"]["world"]);
    let drift = world.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    assert!(drift < 0.05, "{drift}");
}

#[test]
fn plan_bad_input_is_a_clear_error() {
    let cases: &[(&[&str], &str)] = &[
        (&["plan", "--dt", "0.03"], "does not divide the duration"),
        (&["plan", "--duration", "0"], "duration: 0 s, must be > 0"),
        (&["plan", "--duration", "-2"], "must be > 0"),
        (&["plan", "--to", "nan"], "--to: NaN is not a finite number"),
        (
            &["plan", "--system", "cart-pole", "--to", "1,1"],
            "moves along y",
        ),
        (
            &["plan", "--trajectory", "spiral"],
            "--trajectory: unknown variant `spiral`",
        ),
        (
            &["plan", "--objective", "speed"],
            "--objective: unknown variant `speed`",
        ),
        (
            &[
                "plan",
                "--system",
                "ballbot-arms",
                "--contributions",
                "body=0.5",
            ],
            "sum to 0.5",
        ),
        (
            &[
                "plan",
                "--system",
                "ballbot-arms",
                "--contributions",
                "body=0.3333333333333333,left-arm=0.3333333333333333,right-arm=0.3333333333333334",
            ],
            "beyond its linear region",
        ),
        (
            &[
                "plan",
                "--system",
                "ballbot-arms",
                "--constrain",
                "alpha_ly=wave:3",
            ],
            "not understood",
        ),
        (
            &[
                "plan",
                "--system",
                "ballbot-arms",
                "--constrain",
                "elbow=hold:3",
            ],
            "unknown shape `elbow`",
        ),
        (
            &[
                "plan",
                "--system",
                "ballbot",
                "--constrain",
                "phi_x=hold:0",
                "--constrain",
                "phi_y=hold:0",
            ],
            "at least one whole shape set must stay free",
        ),
    ];
    for (args, want) in cases {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: expected `{want}` in `{err}`");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
}

#[test]
fn plan_from_scenario_files() {
    let v = json(&[
        "plan",
        "--scenario",
        "examples/scenarios/table2-ballbot.toml",
        "--json",
    ]);
    assert!((v["rmse_world"].as_f64().unwrap() - 0.0478).abs() < 0.0478 * 0.02);
    // The command line overrides the file.
    let v = json(&[
        "plan",
        "--scenario",
        "examples/scenarios/table2-ballbot.toml",
        "--system",
        "planar-ballbot",
        "--json",
    ]);
    assert_eq!(v["system"], "planar-ballbot");
    assert_eq!(v["preset"], "ijrr2014");
    let v = json(&[
        "plan",
        "--scenario",
        "examples/scenarios/arms-raised.toml",
        "--json",
    ]);
    let world = matrix(&v["samples"]["world"]);
    assert!(world.iter().all(|r| r[0].abs() < 0.05));
}

#[test]
fn every_example_scenario_validates() {
    for entry in std::fs::read_dir("examples/scenarios").unwrap() {
        let path = entry.unwrap().path();
        let out = run(&["validate", path.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains(": ok"));
    }
}

#[test]
fn malformed_scenarios_name_file_line_and_field() {
    let dir = std::env::temp_dir().join(format!("shapeplan-scn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "unknown.toml",
            "system = \"ballbot\"\nspeed = 3\n",
            "unknown.toml:2:1: speed: unknown field `speed`",
        ),
        (
            "type.toml",
            "system = \"ballbot\"\n[planner]\ndt = \"five\"\n",
            "type.toml:3:6: dt:",
        ),
        ("syntax.toml", "system = \n", "syntax.toml:1:"),
        (
            "ratio.toml",
            "system = \"ballbot-arms\"\n[contributions]\nbody = 0.4\n",
            "ratio.toml:2:1: contributions:",
        ),
        (
            "system.toml",
            "system = \"ballbat\"\n",
            "system.toml:1:10: system:",
        ),
        (
            "param.toml",
            "system = \"ballbot\"\n[set]\nm_b = -3.0\n",
            "param.toml:3:7: set.m_b:",
        ),
        (
            "shape.toml",
            "system = \"ballbot\"\n[[constrain]]\nshape = \"alpha_ly\"\nprofile = { kind = \"hold\", deg = 5 }\n",
            "allowed: phi_x, phi_y",
        ),
    ];
    for (name, text, want) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        for cmd in ["plan", "validate"] {
            let out = if cmd == "plan" {
                run(&["plan", "--scenario", path.to_str().unwrap()])
            } else {
                run(&["validate", path.to_str().unwrap()])
            };
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{cmd} {name}: {err}");
            assert!(
                err.contains(want),
                "{cmd} {name}: expected `{want}` in `{err}`"
            );
            assert!(!err.contains("panicked"), "{cmd} {name} panicked: {err}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_body_line_json_and_outputs() {
    let dir = std::env::temp_dir().join(format!("shapeplan-sim-cli-{}", std::process::id()));
    let v = json(&[
        "simulate",
        "--scenario",
        "body-line",
        "--mismatch",
        "mass=0.1,com=0.1",
        "--push",
        "0,20,1,0.5",
        "--friction",
        "own",
        "--offset",
        "0.05",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["scenario"], "body-line");
    assert_eq!(v["outcome"]["status"], "completed");
    let final_error = v["final_error_m"].as_f64().unwrap();
    assert!(final_error < 0.03, "{final_error}");
    for f in [
        "signals.csv",
        "summary.json",
        "position.svg",
        "shapes.svg",
        "compensation.svg",
        "tracking.svg",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,x_desired,x_planned,x_sim"),
        "{header}"
    );
    // 500 Hz over 4 s + 2 s tail: 3001 ticks.
    assert_eq!(csv.lines().count(), 1 + 3001);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn simulate_refuses_bad_input_with_exit_code_1() {
    for (args, needle) in [
        (
            vec!["simulate", "--scenario", "moonwalk"],
            "no built-in scenario of that name",
        ),
        (
            vec!["simulate", "--scenario", "body-line", "--push", "1,2,3"],
            "--push",
        ),
        (
            vec![
                "simulate",
                "--scenario",
                "body-line",
                "--mismatch",
                "mass=x",
            ],
            "--mismatch",
        ),
        (
            vec![
                "simulate",
                "--scenario",
                "body-line",
                "--integration-hz",
                "1234",
            ],
            "--integration-hz: must be a whole multiple of control_hz (500), got 1234",
        ),
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn simulate_a_scenario_file_closed_and_open_loop() {
    let file = "examples/scenarios/body-line-pushed.toml";
    let closed = json(&["simulate", "--scenario", file, "--json"]);
    assert_eq!(closed["scenario"], "custom");
    assert_eq!(closed["outcome"]["status"], "completed");
    // The file's push, mismatch and friction are on: feedback keeps the ball near the plan.
    let final_closed = closed["final_error_m"].as_f64().unwrap();
    assert!(final_closed < 0.03, "{final_closed}");
    // The flag overrides the file: open loop, the same plant drifts far off.
    let open = json(&["simulate", "--scenario", file, "--open-loop", "--json"]);
    let final_open = open["final_error_m"].as_f64().unwrap();
    assert!(final_open > 0.2, "{final_open}");
}

/// Every system gets every command: the cart-pole and the two-wheeled robot simulate from
/// their scenario files (controllers designed from their models), and the feedback of Fig. 4
/// is what brings them back onto the plan after the mismatch and the push.
#[test]
fn simulate_cart_pole_and_two_wheeled_scenario_files() {
    for (file, system) in [
        ("examples/scenarios/cart-pole-pushed.toml", "cart-pole"),
        ("examples/scenarios/two-wheeled-pushed.toml", "two-wheeled"),
    ] {
        let closed = json(&["simulate", "--scenario", file, "--json"]);
        assert_eq!(closed["system"], system);
        assert_eq!(closed["outcome"]["status"], "completed", "{file}");
        assert_eq!(closed["inputs"].as_array().unwrap().len(), 1, "{file}");
        let final_closed = closed["final_error_m"].as_f64().unwrap();
        assert!(final_closed < 0.01, "{file}: {final_closed}");
        let open = json(&["simulate", "--scenario", file, "--open-loop", "--json"]);
        let final_open = open["final_error_m"].as_f64().unwrap();
        assert!(
            final_open > 50.0 * final_closed.max(1e-3),
            "{file}: {final_open}"
        );
    }
}

#[test]
fn table2_runs_planner_and_collocation_and_writes_markdown() {
    let md = std::env::temp_dir().join(format!("shapeplan-table2-{}.md", std::process::id()));
    let md_s = md.to_str().unwrap();
    let out = run_ok(&[
        "table2", "--runs", "1", "--points", "26", "--json", "--out", md_s,
    ]);
    assert!(out.stderr.is_empty(), "--json keeps stderr quiet");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["system"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["cart-pole", "planar-ballbot", "ballbot", "ballbot-arms"]
    );
    for r in rows {
        for k in ["collocation_zero", "collocation_seeded"] {
            assert_eq!(r[k]["status"], "solved", "{} {k}", r["system"]);
            assert!(r[k]["violation"].as_f64().unwrap() <= 1e-6);
        }
        assert_eq!(r["planner"]["status"], "converged");
        let f = r["speed_factor"].as_f64().unwrap();
        let t = r["collocation_zero"]["time_s"].as_f64().unwrap();
        let p = r["planner"]["time_s"].as_f64().unwrap();
        assert!((f - t / p).abs() <= 1e-9 * f);
    }
    assert_eq!(rows[3]["paper"]["propt_s"], 955.653);
    let text = std::fs::read_to_string(&md).unwrap();
    for needle in [
        "machine:",
        "commit:",
        "command: `",
        "table2",
        "| ballbot-arms (ijrr2013, 16) |",
        "free end",
    ] {
        assert!(text.contains(needle), "missing `{needle}` in\n{text}");
    }
    let _ = std::fs::remove_file(&md);
    // --rest-at-end: the same table for the rest-to-rest problem (the planner's plans end at
    // rest), recorded in the output.
    let v = json(&[
        "table2",
        "--runs",
        "1",
        "--points",
        "26",
        "--rest-at-end",
        "--json",
        "--no-write",
    ]);
    assert_eq!(v["rest_at_end"], true);
    for r in v["rows"].as_array().unwrap() {
        for k in ["collocation_zero", "collocation_seeded"] {
            assert_eq!(r[k]["status"], "solved", "{} {k}", r["system"]);
        }
    }
    // Bad input: exit code 1 with a message naming the option.
    for (args, what) in [
        (&["table2", "--runs", "0", "--no-write"][..], "--runs"),
        (
            &["table2", "--transcription", "euler", "--no-write"][..],
            "--transcription",
        ),
        (&["table2", "--points", "2", "--no-write"][..], "points"),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(what),
            "{args:?}"
        );
    }
}

#[test]
fn collocate_from_flags_and_from_a_scenario_file() {
    let v = json(&[
        "collocate",
        "--system",
        "cart-pole",
        "--points",
        "41",
        "--json",
    ]);
    assert_eq!(v["status"], "solved");
    assert_eq!(v["init"], "zeros");
    assert!(v["violation"].as_f64().unwrap() <= 1e-6);
    assert!(v["rmse_world"].as_f64().unwrap() < 0.02);
    assert_eq!(matrix(&v["samples"]["world"]).len(), 41);
    // Each iteration says where its largest violation is: zeros violate nothing (t = 0); after
    // the first step it is a dynamic defect, reported at its interval's midpoint (h = 0.125 s).
    let h = v["history"].as_array().unwrap();
    assert_eq!(h[0]["worst_time"], 0.0);
    let k = h[1]["worst_time"].as_f64().unwrap() / 0.125 - 0.5;
    assert!(
        (k - k.round()).abs() < 1e-9 && (0.0..40.0).contains(&k),
        "{}",
        h[1]
    );
    // --plot: the four figures, titled and labelled, beside the CSV and JSON.
    let dir = std::env::temp_dir().join(format!("shapeplan-colplot-{}", std::process::id()));
    run_ok(&[
        "collocate",
        "--system",
        "cart-pole",
        "--points",
        "41",
        "--plot",
        "--out",
        dir.to_str().unwrap(),
    ]);
    for (file, text) in [
        (
            "collocation_position.svg",
            "Desired vs collocation position",
        ),
        ("collocation_lean.svg", "lean bound ±30°"),
        (
            "collocation_inputs.svg",
            "Inputs of the collocation solution",
        ),
        (
            "collocation_history.svg",
            "Constraint violation per SQP iteration",
        ),
    ] {
        let svg = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains(text), "{file}");
        assert!(
            svg.contains("time t (s)") || svg.contains("SQP iteration"),
            "{file}"
        );
    }
    assert!(dir.join("collocation.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
    // The scenario file's [collocation] table, a flag overriding its point count, and the
    // planner's plan as the warm start.
    let v = json(&[
        "collocate",
        "--scenario",
        "examples/scenarios/table2-ballbot.toml",
        "--points",
        "31",
        "--init",
        "plan",
        "--json",
    ]);
    assert_eq!(v["system"], "ballbot");
    assert_eq!(v["status"], "solved");
    assert_eq!(v["init"], "plan");
    assert_eq!(matrix(&v["samples"]["q"]).len(), 31);
}

/// Issue 23, item 3: plan and collocate report each shape's peak against its own bound: the
/// arms against the actuated shapes' linear region (55°), the body against its own (the
/// plan's 10°, the collocation's lean limit), and a constrained shape against none (it follows
/// its profile: `null`).
#[test]
fn plan_and_collocate_report_each_shape_against_its_own_bound() {
    let p = json(&["plan", "--scenario", "carry", "--json"]);
    let names: Vec<&str> = p["shape"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let bound =
        |name: &str| p["shape_bound_deg"][names.iter().position(|n| *n == name).unwrap()].clone();
    assert_eq!(bound("alpha_lx"), 55.0, "{p}");
    assert!(
        bound("alpha_ly").is_null(),
        "constrained: {}",
        bound("alpha_ly")
    );
    assert_eq!(bound("phi_y"), 10.0);
    assert_eq!(p["peak_shape_deg"].as_array().unwrap().len(), names.len());
    let c = json(&[
        "collocate",
        "--system",
        "ballbot-arms",
        "--points",
        "21",
        "--json",
    ]);
    let bounds: Vec<f64> = c["shape_bound_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(bounds, [55.0, 55.0, 55.0, 55.0, 30.0, 30.0], "{c}");
    let peaks = c["peak_shape_deg"].as_array().unwrap();
    assert!(
        peaks
            .iter()
            .zip(&bounds)
            .all(|(p, b)| p.as_f64().unwrap() <= *b + 1e-6),
        "{peaks:?}"
    );
}
