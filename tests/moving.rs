//! `shapeplan navigate FILE --simulate` and `--crossings` as a user runs them
//! (docs/navigation.md, "Moving obstacles and the closed loop"): the crossing example's run
//! writes its files and clears the person, its control case collides, and bad mover fields are
//! one line naming the field.

use crate::cli::{run, scratch};

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_crossing_example_clears_the_person_and_its_control_case_does_not() {
    let dir = scratch("moving", "crossing");
    let map = "examples/maps/crossing.toml";
    let d = dir.to_str().unwrap();
    let out = run(&["navigate", map, "--simulate", "--out", d, "--json"]);
    let s = json(&out);
    assert_eq!(s["collided"], false, "{s}");
    assert_eq!(s["succeeded"], true, "{s}");
    assert!(s["replans"].as_u64().unwrap() >= 1, "{s}");
    let margin = s["margin_m"].as_f64().unwrap();
    assert!(
        s["min_mover_clearance_m"].as_f64().unwrap() >= margin,
        "{s}"
    );
    let planned = s["planned_duration_s"].as_f64().unwrap();
    // The files: the navigation's, the run's signals, the clearance along the simulated motion.
    for f in [
        "plan.csv",
        "navigation.json",
        "signals.csv",
        "sim_clearance.csv",
        "drive.json",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let text = std::fs::read_to_string(dir.join("sim_clearance.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = head.iter().position(|h| *h == "mover_clearance_m").unwrap();
    let least = lines
        .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(least, s["min_mover_clearance_m"].as_f64().unwrap());
    let signals = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    assert_eq!(signals.lines().count(), text.lines().count());
    std::fs::remove_dir_all(&dir).unwrap();
    // Without replanning the same person is hit.
    let blind = json(&run(&[
        "navigate",
        map,
        "--simulate",
        "--no-replan",
        "--json",
    ]));
    assert_eq!(blind["collided"], true, "{blind}");
    assert!(blind["min_mover_clearance_m"].as_f64().unwrap() < 0.0);
    assert!(
        s["time_to_goal_s"].as_f64().unwrap() > blind["time_to_goal_s"].as_f64().unwrap(),
        "it waits for the person"
    );
    assert!(planned > 0.0);
    // A small study, deterministic per seed.
    let mut a = json(&run(&[
        "navigate",
        map,
        "--crossings",
        "3",
        "--seed",
        "4",
        "--json",
    ]));
    let mut b = json(&run(&[
        "navigate",
        map,
        "--crossings",
        "3",
        "--seed",
        "4",
        "--json",
    ]));
    // Everything but the replans' wall times.
    for s in [&mut a, &mut b] {
        s.as_object_mut().unwrap().remove("replan_time_s");
    }
    assert_eq!(a, b);
    assert_eq!(a["collisions"], 0, "{a}");
    assert_eq!(a["unavoidable_collisions"], 0, "{a}");
    assert_eq!(a["trials"], 3);
}

#[test]
fn people_who_step_out_late_are_avoided() {
    // `--appear`, seed 1, trials 0-6: trials 0 and 6 hit the person at 35e4cbc (every
    // candidate refused by the screen, no plan made); now a replan plans the best of them,
    // swerves and hard stops (docs/navigation.md, "Strategy"; results/navigation.md).
    let map = "examples/maps/crossing.toml";
    let s = json(&run(&[
        "navigate",
        map,
        "--crossings",
        "7",
        "--seed",
        "1",
        "--appear",
        "--json",
    ]));
    assert_eq!(s["trials"], 7, "{s}");
    assert_eq!(s["collisions"], 0, "{s}");
    assert_eq!(s["successes"], 7, "{s}");
    assert_eq!(s["unavoidable_collisions"], 0, "{s}");
    // The same people without replanning: most of them hit the robot.
    let blind = json(&run(&[
        "navigate",
        map,
        "--crossings",
        "7",
        "--seed",
        "1",
        "--appear",
        "--no-replan",
        "--json",
    ]));
    assert!(blind["collisions"].as_u64().unwrap() >= 4, "{blind}");
}

#[test]
fn bad_movers_are_one_line_naming_the_field() {
    let dir = scratch("moving", "bad");
    std::fs::create_dir_all(&dir).unwrap();
    let base = "[map]\nbounds = [[0.0, 0.0], [6.0, 3.0]]\nresolution = 0.05\n\
                [navigation]\nstart = [1.0, 1.5]\ngoal = [5.0, 1.5]\n";
    for (i, (movers, field)) in [
        (
            "[[movers]]\nradius = -1\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]",
            "movers[0].radius",
        ),
        (
            "[[movers]]\nradius = 0.3\npath = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]",
            "movers[0].path[1]",
        ),
        (
            "[[movers]]\nradius = 0.3\nstart = [0.0, 0.0]",
            "movers[0].velocity",
        ),
        ("[avoidance]\ncheck_hz = -20", "avoidance.check_hz"),
    ]
    .into_iter()
    .enumerate()
    {
        let f = dir.join(format!("m{i}.toml"));
        std::fs::write(&f, format!("{base}{movers}\n")).unwrap();
        let args: &[&str] = if field.starts_with("movers") {
            &["navigate", f.to_str().unwrap()]
        } else {
            &["navigate", f.to_str().unwrap(), "--simulate"]
        };
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{field}: {err}");
        assert!(err.contains(&format!(": {field}: ")), "{field}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{field}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // --seed without --crossings, --no-replan alone: refused.
    let f = dir.join("m0.toml");
    std::fs::write(&f, base).unwrap();
    for extra in [&["--seed", "1"][..], &["--no-replan"][..]] {
        let mut args = vec!["navigate", f.to_str().unwrap()];
        args.extend(extra);
        let out = run(&args);
        assert!(!out.status.success(), "{extra:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
