//! `shapeplan navigate` as a user runs it (docs/navigation.md): every example map navigated
//! with the planned footprint clear by the margin, and every bad map or request refused in one
//! line naming the file and the field.

use crate::cli::{run, run_ok, scratch};
use std::path::Path;

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn the_planned_footprint_clears_every_example_map_by_the_margin() {
    let mut maps: Vec<_> = std::fs::read_dir("examples/maps")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    maps.sort();
    assert!(maps.len() >= 2, "{maps:?}");
    for map in &maps {
        let name = map.file_stem().unwrap().to_string_lossy().into_owned();
        let dir = scratch("navigation", &name);
        let out = run(&[
            "navigate",
            map.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}: {}",
            map.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
        let summary: serde_json::Value = serde_json::from_str(&read("navigation.json")).unwrap();
        let margin = summary["margin_m"].as_f64().unwrap();
        assert!(margin > 0.0);
        let clearance = column(&read("clearance.csv"), "clearance_m");
        let t = column(&read("clearance.csv"), "t_s");
        let plan_t = column(&read("plan.csv"), "t");
        assert_eq!(t, plan_t, "{name}: a clearance at every plan sample");
        let least = clearance.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(least >= margin, "{name}: the footprint comes to {least} m");
        assert_eq!(summary["min_clearance_m"].as_f64().unwrap(), least);
        // The last timing tried faster than the one found does not hold.
        let scale = summary["scale"].as_f64().unwrap();
        let tries = summary["tries"].as_array().unwrap();
        assert!(
            tries.iter().any(|t| t["scale"].as_f64().unwrap() < scale
                && t["scale"].as_f64().unwrap() >= scale / 1.02
                && !t["holds"].as_bool().unwrap()),
            "{name}: {tries:?}"
        );
        // The figure and the obstacles the animated view draws.
        let svg = read("map.svg");
        assert!(
            svg.starts_with("<svg") && svg.contains("<polyline"),
            "{name}"
        );
        let drawn: serde_json::Value = serde_json::from_str(&read("map.json")).unwrap();
        // A map of bounds alone (the crossing corridor, whose walls are the map's edges) draws
        // no obstacle; every other example has some.
        let text = std::fs::read_to_string(map).unwrap();
        let keys: Vec<&str> = text
            .lines()
            .map(str::trim_start)
            .filter(|l| !l.starts_with('#'))
            .collect();
        let shapes = ["boxes", "circles", "polygons", "file =", "line ="]
            .iter()
            .any(|k| keys.iter().any(|l| l.starts_with(k)));
        assert_eq!(
            !drawn["obstacles"].as_array().unwrap().is_empty(),
            shapes,
            "{name}"
        );
        let plan: serde_json::Value = serde_json::from_str(&read("plan.json")).unwrap();
        assert_eq!(plan["feasible"], true, "{name}");
        let x = column(&read("route.csv"), "x_m");
        let y = column(&read("route.csv"), "y_m");
        let start = &summary["route"][0];
        assert_eq!(
            (x[0], y[0]),
            (start[0].as_f64().unwrap(), start[1].as_f64().unwrap())
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// Writes `files` (name, contents) into a scratch folder and runs `navigate` on the first.
fn navigate_files(test: &str, files: &[(&str, &str)]) -> (bool, String) {
    let dir = scratch("navigation", test);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let out = run(&["navigate", dir.join(files[0].0).to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const ROOM: &str = "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n\
                    boxes = [{ min = [2.8, 0.0], max = [3.2, 3.0] }]\n";

/// A bad case: its name, its files (name, contents) and what its error line holds.
type Case = (&'static str, Vec<(&'static str, String)>, &'static str);

#[test]
fn bad_maps_and_requests_name_the_file_and_the_field() {
    let nav =
        |start: &str, goal: &str| format!("{ROOM}[navigation]\nstart = {start}\ngoal = {goal}\n");
    let yaml = "image: room.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n\
                occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n";
    let ros =
        "[map]\nfile = \"room.yaml\"\n[navigation]\nstart = [0.75, 0.75]\ngoal = [1.25, 0.75]\n";
    let cases: Vec<Case> = vec![
        (
            "missing-image",
            vec![("n.toml", ros.into()), ("room.yaml", yaml.into())],
            "room.yaml: image: ",
        ),
        (
            "thresholds",
            vec![
                ("n.toml", ros.into()),
                (
                    "room.yaml",
                    yaml.replace("free_thresh: 0.196", "free_thresh: 0.7"),
                ),
                (
                    "room.pgm",
                    "P2 4 3 255\n254 254 254 254\n254 254 254 254\n254 254 254 254\n".into(),
                ),
            ],
            "room.yaml: free_thresh: ",
        ),
        (
            "image-size",
            vec![
                ("n.toml", ros.into()),
                ("room.yaml", yaml.into()),
                ("room.pgm", "P2 4 3 255\n254 254 254 254\n".into()),
            ],
            "room.pgm",
        ),
        (
            "start-blocked",
            vec![("n.toml", nav("[3.0, 1.0]", "[5.0, 1.0]"))],
            "n.toml: navigation.start: (3, 1) is inside an obstacle",
        ),
        (
            "goal-off-map",
            vec![("n.toml", nav("[1.0, 1.0]", "[7.0, 1.0]"))],
            "n.toml: navigation.goal: (7, 1) is off the map",
        ),
        (
            "unreachable",
            vec![(
                "n.toml",
                nav("[1.0, 1.0]", "[5.0, 1.0]").replace("3.0] }", "4.0] }"),
            )],
            "n.toml: navigation.goal: (5, 1) cannot be reached",
        ),
        (
            "bad-shape",
            vec![(
                "n.toml",
                nav("[1.0, 1.0]", "[5.0, 1.0]").replace("max = [3.2, 3.0]", "max = [2.0, 3.0]"),
            )],
            "n.toml: map.boxes[0].max: ",
        ),
        (
            "no-navigation",
            vec![("n.toml", ROOM.into())],
            "n.toml: navigation: ",
        ),
        (
            "planar",
            vec![(
                "n.toml",
                format!(
                    "system = \"planar-ballbot\"\n{}",
                    nav("[1.0, 1.0]", "[5.0, 1.0]")
                ),
            )],
            "a 2D map needs a system with x and y",
        ),
        (
            "line-map-on-ballbot",
            vec![(
                "n.toml",
                "[map]\nline = { bounds = [0.0, 6.0] }\n[navigation]\nstart = 1.0\ngoal = 5.0\n"
                    .into(),
            )],
            "n.toml: map.line: ballbot moves in x and y (n_x = 2); a line map is for a system",
        ),
        (
            "line-wall-between",
            vec![(
                "n.toml",
                "system = \"cart-pole\"\n[map]\nline = { bounds = [0.0, 6.0], walls = [[3.0, 3.2]] }\n\
                 [navigation]\nstart = 1.0\ngoal = 5.0\n"
                    .into(),
            )],
            "n.toml: navigation.goal: x = 5 cannot be reached from x = 1: the wall [3, 3.2] is between them",
        ),
    ];
    for (test, files, expected) in cases {
        let files: Vec<(&str, &str)> = files.iter().map(|(n, t)| (*n, t.as_str())).collect();
        let (ok, err) = navigate_files(test, &files);
        assert!(!ok, "{test}: accepted");
        assert!(err.contains(expected), "{test}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{test}: {err}");
    }
    assert!(Path::new("examples/maps/corridor.pgm").is_file());
}

/// `simulate` runs a navigation scenario like any other (docs/navigation.md, "Navigation
/// scenarios"): the room's navigation is simulated closed loop, its files written beside the
/// simulation's, and the simulated footprint (every body at the true `q`) clears the map.
#[test]
fn simulate_runs_a_navigation_scenario_and_its_footprint_clears_the_map() {
    let dir = scratch("navigation", "simulate");
    run_ok(&[
        "simulate",
        "--scenario",
        "examples/maps/room.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    let signals = read("signals.csv");
    let t = column(&signals, "t");
    // The run lasts the navigation's motion (and the simulator's tail).
    let nav: serde_json::Value = serde_json::from_str(&read("navigation.json")).unwrap();
    let duration = nav["duration_s"].as_f64().unwrap();
    assert!(
        *t.last().unwrap() >= duration - 1e-9,
        "{} < {duration}",
        t.last().unwrap()
    );
    let summary: serde_json::Value = serde_json::from_str(&read("summary.json")).unwrap();
    let n = &summary["navigation"];
    assert_eq!(n["route"], nav["route"]);
    let simulated = n["simulated_min_clearance_m"].as_f64().unwrap();
    assert!(
        simulated > 0.0,
        "the simulated footprint touches: {simulated}"
    );
    assert!(n["planned_min_clearance_m"].as_f64().unwrap() >= nav["margin_m"].as_f64().unwrap());
    // The simulation followed the route: it ends near the goal.
    let (x, y) = (column(&signals, "x_sim"), column(&signals, "y_sim"));
    let goal = nav["route"].as_array().unwrap().last().unwrap().clone();
    let end = (x.last().unwrap() - goal[0].as_f64().unwrap())
        .hypot(y.last().unwrap() - goal[1].as_f64().unwrap());
    assert!(end < 0.1, "{end} m from the goal");
    for f in ["map.svg", "map.json"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `montecarlo --scenario` runs its study over a navigation's motion; what a navigation
/// scenario cannot hold under these commands is refused at its key.
#[test]
fn montecarlo_runs_a_navigation_scenario_and_misplaced_tables_are_refused() {
    let dir = scratch("navigation", "montecarlo");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("short.toml");
    std::fs::write(
        &file,
        "[map]\nbounds = [[0.0, 0.0], [3.0, 2.0]]\nresolution = 0.05\n\
         [navigation]\nstart = [0.5, 1.0]\ngoal = [1.5, 1.0]\n",
    )
    .unwrap();
    let out_dir = dir.join("mc");
    run_ok(&[
        "montecarlo",
        "--scenario",
        file.to_str().unwrap(),
        "--trials",
        "2",
        "--out",
        out_dir.to_str().unwrap(),
        "--json",
    ]);
    let trials = std::fs::read_to_string(out_dir.join("trials.csv")).unwrap();
    // Two trials of each architecture, a header.
    assert!(trials.lines().count() > 2, "{trials}");
    let bad = |extra: &str, cmd: &str| {
        let text = format!(
            "[map]\nbounds = [[0.0, 0.0], [3.0, 2.0]]\nresolution = 0.05\n\
             [navigation]\nstart = [0.5, 1.0]\ngoal = [1.5, 1.0]\n{extra}"
        );
        std::fs::write(&file, text).unwrap();
        let out = run(&[cmd, "--scenario", file.to_str().unwrap()]);
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let e = bad(
        "[trajectory]\nkind = \"line\"\nto = [1.0, 0.0]\nduration = 2.0\n",
        "simulate",
    );
    assert!(
        e.contains("trajectory: a navigation's desired trajectory is its route's"),
        "{e}"
    );
    let e = bad("", "plan");
    assert!(e.contains("map: not used by `shapeplan plan`"), "{e}");
    let e = bad("[avoidance]\ncheck_hz = 10.0\n", "simulate");
    assert!(
        e.contains("avoidance: not used by `shapeplan simulate`"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `validate` checks a navigation file as the commands that run it do: navigated (its
/// problem is its route's), movers and avoidance checked for `navigate --simulate`.
#[test]
fn validate_checks_every_example_map() {
    for name in ["room", "corridor", "door", "surveillance", "crossing"] {
        let path = format!("examples/maps/{name}.toml");
        let out = run(&["validate", &path]);
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && said.starts_with(&format!("{path}: ok")),
            "{path}: {said} {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// A navigation scenario's `[map]` and `[navigation]` errors under `simulate --scenario` (and
/// `validate`) are placed at their key, `FILE:LINE:COLUMN: FIELD: REASON`, as every other key
/// of a document is; an error about a ROS map's own file still names that file.
#[test]
fn a_navigation_scenario_s_errors_give_the_key_s_line_and_column() {
    let dir = scratch("navigation", "placed");
    let place = |text: &str, key: &str| {
        let at = text.find(key).unwrap();
        let line = text[..at].matches('\n').count() + 1;
        let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
        format!("{line}:{column}")
    };
    let nav = format!("{ROOM}[navigation]\nstart = [1.0, 1.0]\ngoal = [7.0, 1.0]\n");
    let shape = format!("{ROOM}[navigation]\nstart = [1.0, 1.0]\ngoal = [5.0, 1.0]\n")
        .replace("max = [3.2, 3.0]", "max = [2.0, 3.0]");
    let ros =
        "[map]\nfile = \"none.yaml\"\n[navigation]\nstart = [0.75, 0.75]\ngoal = [1.25, 0.75]\n";
    let cases = [
        (
            "goal",
            nav.as_str(),
            format!(
                "n.toml:{}: navigation.goal: (7, 1) is off the map",
                place(&nav, "goal")
            ),
        ),
        (
            "shape",
            shape.as_str(),
            format!("n.toml:{}: map.boxes[0].max: ", place(&shape, "max = [2.0")),
        ),
        ("ros", ros, "none.yaml: (file): ".to_string()),
    ];
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text, expected) in cases {
        let file = dir.join("n.toml");
        std::fs::write(&file, text).unwrap();
        for cmd in ["simulate", "validate"] {
            let args: Vec<&str> = match cmd {
                "simulate" => vec![cmd, "--scenario", "n.toml"],
                _ => vec![cmd, "n.toml"],
            };
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_shapeplan"))
                .args(&args)
                .current_dir(&dir)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{name} {cmd}: accepted");
            assert!(
                err.contains(&expected),
                "{name} {cmd}: {err} (expected {expected})"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
