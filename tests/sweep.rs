//! `shapeplan sweep`: grids of plans into CSV and a figure; failed points are rows; bad specs
//! are errors.

use crate::cli::{run, run_ok};
use crate::plot::{has_all, longest_polyline, svg};
use serde_json::Value;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    crate::cli::scratch("sweep", name)
}

fn sweep_json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "--json is quiet: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn duration_sweep_rows_and_rmse_falls_with_duration_on_the_ballbot() {
    let dir = scratch("dur");
    let d = dir.to_str().unwrap();
    let v = sweep_json(&[
        "sweep",
        "--system",
        "ballbot",
        "--vary",
        "duration=4:8:3",
        "--out",
        d,
        "--json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let durations: Vec<f64> = rows
        .iter()
        .map(|r| r["duration_s"].as_f64().unwrap())
        .collect();
    assert_eq!(durations, [4.0, 6.0, 8.0]);
    let rmse: Vec<f64> = rows
        .iter()
        .map(|r| r["rmse_world_m"].as_f64().unwrap())
        .collect();
    let lean: Vec<f64> = rows
        .iter()
        .map(|r| r["peak_lean_deg"].as_f64().unwrap())
        .collect();
    assert!(rmse.windows(2).all(|w| w[1] < w[0]), "RMSE falls: {rmse:?}");
    assert!(lean.windows(2).all(|w| w[1] < w[0]), "lean falls: {lean:?}");
    for r in rows {
        assert_eq!(r["status"], "converged");
        assert_eq!(r["distance_m"].as_f64(), Some(2.0));
        assert_eq!(r["feasible"], true);
    }
    // The 5 s point of the same grid family is Table II's plan (RMSE 0.0479 m in plan_cmd's
    // summary); here, 6 s sits between the 4 s and 8 s values and below 5 cm.
    assert!(rmse[1] < 0.05);
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "header + 3 rows:\n{csv}");
    assert!(lines[0].starts_with("vary_duration,system,duration_s,distance_m,status,error,"));
    for col in [
        "iterations",
        "j",
        "rmse_world_m",
        "rmse_theta_m",
        "peak_lean_deg",
        "peak_arm_deg",
        "peak_acceleration_mps2",
        "feasible",
        "wall_time_s",
    ] {
        assert!(lines[0].split(',').any(|c| c == col), "{col}");
    }
    assert!(
        lines[1].starts_with("4,ballbot,4,2,converged,,"),
        "{}",
        lines[1]
    );
    // The CSV's RMSE is the JSON's.
    let ncol = lines[0]
        .split(',')
        .position(|c| c == "rmse_world_m")
        .unwrap();
    let csv_rmse: f64 = lines[3].split(',').nth(ncol).unwrap().parse().unwrap();
    assert_eq!(csv_rmse, rmse[2]);
    let f = svg(&dir, "sweep.svg");
    has_all(
        "sweep.svg",
        &f,
        &[
            "Position tracking error vs duration",
            "Peak body lean vs duration",
            "duration of the move (s)",
            "world position RMSE (cm)",
            "peak body lean (deg)",
            "ballbot",
            "linear region 10° (body)",
        ],
    );
    assert!(longest_polyline(&f) >= 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failing_grid_point_is_a_row_with_its_error_and_the_sweep_exits_1() {
    let dir = scratch("fail");
    let out = run(&[
        "sweep",
        "--system",
        "cart-pole",
        "--vary",
        "duration=2,5",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    // A sweep with a failed point is a failed run, its CSV and JSON delivered all the same.
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error: sweep: 1 of 2 grid points failed"),
        "{err}"
    );
    assert!(dir.join("sweep.csv").is_file());
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["status"], "error");
    let e = rows[0]["error"].as_str().unwrap();
    assert!(e.contains("linear region"), "{e}");
    assert!(rows[0]["rmse_world_m"].is_null());
    assert_eq!(rows[1]["status"], "converged");
    assert!(
        (rows[1]["rmse_world_m"].as_f64().unwrap() - 0.0211).abs() < 0.0211 * 0.02,
        "Table II"
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let row = csv.lines().nth(1).unwrap();
    // The error has commas and is quoted as one cell.
    assert!(
        row.starts_with("2,cart-pole,2,2,error,\"the desired motion needs phi"),
        "{row}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_settings_give_one_line_per_system_and_no_progress_off_a_terminal() {
    let dir = scratch("two");
    let out = run_ok(&[
        "sweep",
        "--vary",
        "duration=5,8",
        "--vary",
        "system=cart-pole,ballbot",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    // Progress is for a terminal only (docs/reliability.md); the test's stderr is a pipe.
    assert!(!err.contains("plans done"), "{err:?}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(lines[0].starts_with("vary_duration,vary_system,system,"));
    assert!(
        lines[1].starts_with("5,cart-pole,cart-pole,5,"),
        "{}",
        lines[1]
    );
    assert!(lines[4].starts_with("8,ballbot,ballbot,8,"), "{}", lines[4]);
    let f = svg(&dir, "sweep.svg");
    has_all(
        "sweep.svg",
        &f,
        &["cart-pole", "ballbot", "Peak body lean vs duration"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sweep_specs_are_errors_not_panics() {
    let cases: &[(&[&str], &str)] = &[
        (&["--vary", "speed=1,2"], "unknown setting `speed`"),
        (&["--vary", "duration=nan,2"], "--vary duration=nan,2"),
        (
            &["--vary", "duration=1:inf:3"],
            "`inf` is not a finite number",
        ),
        (&["--vary", "duration="], "empty grid"),
        (&["--vary", "duration=2:5:0"], "empty grid"),
        (&["--vary", "duration=2:5"], "a range is A:B:N"),
        (
            &["--vary", "system=cart-pole,nope"],
            "--vary system=cart-pole,nope: unknown system `nope`",
        ),
        (
            &[
                "--vary",
                "duration=2,3",
                "--vary",
                "distance=1,2",
                "--vary",
                "m_b=40,50",
            ],
            "3 settings given; a sweep varies one or two",
        ),
        (
            &["--vary", "duration=2,3", "--vary", "duration=4"],
            "`duration` varied twice",
        ),
        (&["--vary", "m_b=40"], ""),
        (
            &["--trajectory", "bezier43", "--vary", "duration=5,10"],
            "`duration` cannot be varied on a `bezier43` trajectory",
        ),
        (
            &["--trajectory", "hold", "--vary", "distance=1,2"],
            "`distance` cannot be varied on a `hold` trajectory",
        ),
        (
            &["--system", "cart-pole", "--vary", "m_b=1"],
            "unknown setting `m_b`",
        ),
        (&["--vary", "duration=3", "--dt", "-1"], "dt"),
    ];
    let dir = scratch("bad");
    for (extra, want) in cases {
        let mut args = vec!["sweep", "--out", dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        if want.is_empty() {
            // A ballbot parameter is a valid setting: the sweep runs.
            assert!(out.status.success(), "{args:?}: {err}");
            continue;
        }
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
