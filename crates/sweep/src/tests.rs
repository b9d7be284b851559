//! The sweep's grid, points and table, without planning more than a few points.

use crate::{COLUMNS, Sweep, SweepError, Value};
use shapeplan_problem::{Problem, TrajectorySpec};

fn sweep(vary: &[&str]) -> Result<Sweep, SweepError> {
    let vary: Vec<String> = vary.iter().map(|s| s.to_string()).collect();
    Sweep::new(Problem::default(), &vary)
}

#[test]
fn the_grid_is_the_product_first_setting_outermost() {
    let s = sweep(&["duration=4:6:3", "m_b=40,60"]).unwrap();
    assert_eq!(
        s.grid,
        [[0, 0], [0, 1], [1, 0], [1, 1], [2, 0], [2, 1]].map(|g| g.to_vec())
    );
    let values: Vec<String> = s.point(&[1, 1]).iter().map(|v| v.to_string()).collect();
    assert_eq!(values, ["5", "60"]);
    let p = s.problem(&[2, 0]).unwrap();
    assert_eq!(p.trajectory.duration_setting(), Some(6.0));
    assert_eq!(p.system.overrides, [("m_b".to_string(), 40.0)]);
}

#[test]
fn distance_runs_along_the_line_and_body_share_splits_the_rest() {
    let base = Problem {
        trajectory: TrajectorySpec::Line {
            from: Some(vec![1.0, 1.0]),
            to: vec![4.0, 5.0],
            duration: 5.0,
            offset: None,
        },
        ..Problem::default()
    };
    let s = Sweep::new(base, &["distance=10".to_string()]).unwrap();
    match s.problem(&[0]).unwrap().trajectory {
        TrajectorySpec::Line { to, .. } => assert_eq!(to, [7.0, 9.0]),
        other => panic!("{other:?}"),
    }
    let arms = Problem {
        system: shapeplan_problem::SystemChoice::new(shapeplan_problem::registry::BALLBOT_ARMS),
        ..Problem::default()
    };
    let s = Sweep::new(arms, &["body-share=0.5".to_string()]).unwrap();
    let p = s.problem(&[0]).unwrap();
    let pairs = p.planner.contributions().pairs().to_vec();
    assert_eq!(pairs[0], ("body".to_string(), 0.5));
    assert!(pairs[1..].iter().all(|(_, r)| *r == 0.25), "{pairs:?}");
}

#[test]
fn bad_specs_name_the_setting() {
    let axis = |vary: &[&str]| match sweep(vary).unwrap_err() {
        SweepError::Axis { index, reason, .. } => (index, reason),
        e => panic!("{e}"),
    };
    assert_eq!(
        axis(&["duration=2,2"]),
        (0, "`2` is given more than once".into())
    );
    assert_eq!(
        axis(&["duration=2", "duration=3"]),
        (1, "`duration` varied twice".into())
    );
    assert!(axis(&["speed=1"]).1.starts_with("unknown setting `speed`"));
    assert!(axis(&["duration=1:2"]).1.contains("a range is A:B:N"));
    assert!(
        axis(&["duration=1", "m_b=1", "l_b=1"])
            .1
            .contains("3 settings given")
    );
    assert!(matches!(sweep(&[]), Err(SweepError::Spec { .. })));
    let systems = sweep(&["system=cart-pole,ballbot"]).unwrap();
    assert!(matches!(systems.axes[0].values[1], Value::System(e) if e.name == "ballbot"));
}

#[test]
fn the_table_is_one_list_of_columns() {
    let s = sweep(&["duration=2,5"]).unwrap();
    let rows = s.run(&|_| {});
    // 2 s is beyond the body's linear region: a row with the reason, not an abort.
    assert_eq!(rows[0].status, "error");
    assert!(rows[0].error.contains("linear region"), "{}", rows[0].error);
    assert_eq!(rows[1].status, "converged");
    let csv = s.csv(&rows);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let mut want = vec!["vary_duration"];
    want.extend(COLUMNS.iter().map(|(n, _)| *n));
    assert_eq!(header, want);
    let json = s.json(&rows);
    let keys: Vec<&String> = json["rows"][1].as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), COLUMNS.len() + 1);
    assert!(json["rows"][0]["error"].is_string() && json["rows"][1]["error"].is_null());
    assert!(
        s.run_until(&|_| {}, &|| true).is_none(),
        "a stopped sweep has no rows"
    );
}
