//! The lean-aware gap case and the repair (docs/navigation.md, "Lean-aware" and "Repair"):
//! a gap the ball passes but the robot's wider body does not is routed around, one too narrow
//! even at rest is refused; a planned motion whose deviation from the desired path touches is
//! retimed or re-routed, and navigation.json says which.

use crate::route_tests::map_of;
use crate::*;
use shapeplan_problem::{Problem, SystemChoice, registry};

fn system(entry: &'static registry::Entry) -> Problem {
    Problem {
        system: SystemChoice::new(entry),
        ..Problem::default()
    }
}

/// A 6 m × 4 m room at 2 cm cut by a wall at x ∈ [2.9, 3.1] with a door `narrow` m wide
/// from y = 1.75 and, when `wide`, a second door y ∈ [2.9, 3.7].
fn doors(narrow: f64, wide: bool) -> Map {
    let above = 1.75 + narrow;
    let rest = if wide {
        format!(
            "{{ min = [2.9, {above}], max = [3.1, 2.9] }}, {{ min = [2.9, 3.7], max = [3.1, 4.0] }}"
        )
    } else {
        format!("{{ min = [2.9, {above}], max = [3.1, 4.0] }}")
    };
    map_of(&format!(
        "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.02\n\
         boxes = [{{ min = [2.9, 0.0], max = [3.1, 1.75] }}, {rest}]\n"
    ))
}

#[test]
fn a_door_the_ball_passes_but_the_body_does_not_is_routed_around_or_refused() {
    let nav = Navigation::new([1.0, 2.0], [5.0, 2.0]);
    let map = doors(0.5, true);
    // The ballbot (its upright body inside its ball's disc) goes straight through the 0.5 m
    // door: the ball and the margin need 2 × (0.106 + 0.05 + the map's slack) = 0.41 m.
    let ball = navigate(&system(registry::BALLBOT), &map, &nav, "s.toml").unwrap();
    assert_eq!(ball.route.points, vec![nav.start, nav.goal]);
    assert!(
        ball.min_clearance() >= nav.margin,
        "{}",
        ball.min_clearance()
    );
    // The ballbot with arms (its body 0.23 m wide about the ball's centre) does not fit: it
    // goes round, through the wide door, and its planned footprint (arms swinging, body
    // leaning) clears the map by the margin.
    let arms = navigate(&system(registry::BALLBOT_ARMS), &map, &nav, "s.toml").unwrap();
    assert!(
        arms.radius > 2.0 * ball.radius,
        "{} vs {}",
        arms.radius,
        ball.radius
    );
    let highest = arms
        .route
        .points
        .iter()
        .map(|p| p[1])
        .fold(f64::MIN, f64::max);
    assert!(
        highest > 2.9 + arms.route.inflation - 1e-9,
        "through the wide door: {:?}",
        arms.route.points
    );
    assert!(arms.route.length() > ball.route.length() + 0.5);
    assert!(arms.planned.plan.feasible);
    assert!(
        arms.min_clearance() >= nav.margin,
        "{}",
        arms.min_clearance()
    );
    // The narrow door alone: the ballbot still passes, the body with arms cannot even at
    // rest, a typed error naming the goal.
    let closed = doors(0.5, false);
    assert!(navigate(&system(registry::BALLBOT), &closed, &nav, "s.toml").is_ok());
    match navigate(&system(registry::BALLBOT_ARMS), &closed, &nav, "s.toml") {
        Err(NavError::Map(e)) => {
            assert_eq!(
                (e.kind, e.field.as_str()),
                (ErrorKind::Unreachable, "navigation.goal"),
                "{e}"
            );
        }
        other => panic!("{other:?}"),
    }
}

/// A 6 m × 6 m room at 1 cm with a box x, y ∈ [2, 4].
fn corner() -> Map {
    map_of(
        "[map]\nbounds = [[0.0, 0.0], [6.0, 6.0]]\nresolution = 0.01\n\
         boxes = [{ min = [2.0, 2.0], max = [4.0, 4.0] }]\n",
    )
}

#[test]
fn a_planned_motion_that_touches_is_retimed_then_rerouted() {
    // Round the box's corner: the route's corner keeps the footprint at rest and the margin
    // (by the map's slack), but the plan at the linear region's timing leaves the desired
    // path there and comes nearer than the margin, so the first route's timing is slowed. The
    // repair keeps the route clearer round that point and times it again: faster, and clear.
    let nav = Navigation::new([1.0, 1.5], [4.5, 5.0]);
    let problem = Problem::default();
    let map = corner();
    let n = navigate(&problem, &map, &nav, "s.toml").unwrap();
    let touch = n
        .repair
        .retimed
        .expect("the first route's timing was set by a touch");
    assert!(touch.clearance < nav.margin, "{touch:?}");
    let off = (touch.planned[0] - touch.desired[0]).hypot(touch.planned[1] - touch.desired[1]);
    assert!(off > 0.005, "the plan left the desired path: {off}");
    // The re-route was used: a different route, keeping more clearance where it touched.
    assert!(n.repair.rerouted(), "{:?}", n.repair);
    let used = n.repair.reroutes.iter().find(|r| r.used).unwrap();
    let first = task::route(&map, &nav, n.route.inflation, "s.toml").unwrap();
    assert_ne!(first.points, n.route.points);
    let t = used.tighten[0];
    assert!(t.extra > nav.margin - touch.clearance && t.at == touch.planned);
    let f = map.field();
    for p in &n.route.points[1..n.route.points.len() - 1] {
        let d = (p[0] - t.at[0]).hypot(p[1] - t.at[1]);
        if d <= t.radius {
            assert!(
                f.clearance(*p) >= n.route.inflation + t.extra - 1e-9,
                "{p:?}"
            );
        }
    }
    // Faster than the first route's retimed motion, feasible, and clear by the margin.
    let duration = n.planned.desired.duration();
    assert_eq!(used.duration, Some(duration));
    assert!(
        duration < n.repair.first_duration,
        "{duration} vs {}",
        n.repair.first_duration
    );
    assert!(n.planned.plan.feasible);
    assert!(n.min_clearance() >= nav.margin, "{}", n.min_clearance());
    // navigation.json says what was done.
    let j = files::summary(&n);
    assert_eq!(j["repair"]["retimed"], true);
    assert_eq!(j["repair"]["rerouted"], true);
    assert_eq!(j["repair"]["reroutes"][0]["outcome"], "used");
    assert!(
        j["repair"]["reroutes"][0]["tighten"][0]["extra_m"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

#[test]
fn a_timing_set_by_the_linear_region_is_not_repaired() {
    // The open straight leg: nothing touches, nothing is repaired.
    let map = map_of("[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n");
    let nav = Navigation::new([1.0, 2.0], [5.0, 2.0]);
    let n = navigate(&Problem::default(), &map, &nav, "s.toml").unwrap();
    assert_eq!(n.repair.retimed, None);
    assert!(n.repair.reroutes.is_empty());
    assert_eq!(files::summary(&n)["repair"]["retimed"], false);
}

#[test]
fn navigation_json_records_the_task() {
    let map = map_of("[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n");
    let mut nav = Navigation::new([1.0, 1.0], [1.0, 1.0]);
    nav.task = Task::Surveillance;
    nav.waypoints = vec![[5.0, 1.0], [5.0, 3.0]];
    nav.loops = 2;
    let n = navigate(&Problem::default(), &map, &nav, "s.toml").unwrap();
    let j = files::summary(&n);
    assert_eq!(j["task"]["task"], "surveillance");
    assert_eq!(j["task"]["loops"], 2);
    assert_eq!(
        j["task"]["waypoints"],
        serde_json::json!([[5.0, 1.0], [5.0, 3.0]])
    );
    assert_eq!(j["task"]["start"], serde_json::json!([1.0, 1.0]));
    // Two rounds of start → two waypoints → start: six legs.
    assert_eq!(n.route.points.len(), 7, "{:?}", n.route.points);
}
