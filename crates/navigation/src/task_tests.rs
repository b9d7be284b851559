//! Tasks (crate::task): waypoints visited in order, a surveillance loop round and back, and
//! each bad stop or count refused naming its field.

use crate::*;
use shapeplan_problem::{Problem, SystemChoice, registry};
use std::path::Path;

fn file(text: &str) -> Result<(NavFile, Map), MapError> {
    let nav = file::parse(text, "task.toml")?;
    let map = nav.map.map(
        "task.toml",
        Path::new("."),
        &shapeplan_problem::Limits::DEFAULT,
    )?;
    Ok((nav, map))
}

/// A 6 m × 4 m room with a wall from the bottom to y = 3 at x ∈ [2.8, 3.2], and `nav` as
/// its `[navigation]` table.
fn room(nav: &str) -> String {
    format!(
        "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n\
         boxes = [{{ min = [2.8, 0.0], max = [3.2, 3.0] }}]\n[navigation]\n{nav}\n"
    )
}

/// The index of every stop among the route's vertices, in order (each found after the one
/// before).
fn visits(route: &[[f64; 2]], stops: &[[f64; 2]]) -> Vec<usize> {
    let mut from = 0;
    stops
        .iter()
        .map(|s| {
            let k = from
                + route[from..]
                    .iter()
                    .position(|p| p == s)
                    .unwrap_or_else(|| {
                        panic!("{s:?} not on the route after vertex {from}: {route:?}")
                    });
            from = k;
            k
        })
        .collect()
}

#[test]
fn waypoints_are_visited_in_order_at_rest() {
    let (nav, map) = file(&room(
        "start = [1.0, 1.0]\nwaypoints = [[1.0, 3.5], [5.0, 3.5]]\ngoal = [5.0, 1.0]",
    ))
    .unwrap();
    let nav = nav.navigation;
    let n = navigate(&Problem::default(), &map, &nav, "task.toml").unwrap();
    let points = &n.route.points;
    let at = visits(
        points,
        &[nav.start, nav.waypoints[0], nav.waypoints[1], nav.goal],
    );
    assert_eq!(at[0], 0);
    assert_eq!(at[3], points.len() - 1);
    assert!(n.planned.plan.feasible);
    assert!(n.min_clearance() >= nav.margin, "{}", n.min_clearance());
    // The desired motion is at rest at every vertex (rest-to-rest legs): it passes through
    // each waypoint, and the route keeps the clearance it was searched for.
    let traj = n
        .trajectory
        .build(&shapeplan_problem::Limits::DEFAULT)
        .unwrap();
    assert_eq!(traj.segments().len(), points.len() - 1);
    let mut t = 0.0;
    for (k, seg) in traj.segments().iter().enumerate() {
        t += seg.duration();
        let j = traj.eval(t);
        let p = points[k + 1];
        assert!(
            (j.d[0].x - p[0]).abs() + (j.d[0].y - p[1]).abs() < 1e-9,
            "{k}: {:?}",
            j.d[0]
        );
        assert!(j.d[1].norm() < 1e-9, "moving at a stop, t = {t}");
    }
    assert!(n.route.clearance(&map) >= n.route.inflation - 1e-9);
    // Visiting the waypoints makes the trip longer than going straight round the wall.
    let direct = navigate(
        &Problem::default(),
        &map,
        &Navigation::new(nav.start, nav.goal),
        "task.toml",
    )
    .unwrap();
    assert!(n.route.length() > direct.route.length() + 1.0);
}

#[test]
fn a_surveillance_loop_goes_round_and_back_loops_times() {
    let text = room(
        "start = [1.0, 1.0]\nwaypoints = [[5.0, 1.0], [5.0, 3.5]]\ntask = \"surveillance\"\nloops = 2",
    );
    let (nav, map) = file(&text).unwrap();
    let nav = nav.navigation;
    assert_eq!(
        nav.goal, nav.start,
        "a loop without a goal ends at its start"
    );
    let n = navigate(&Problem::default(), &map, &nav, "task.toml").unwrap();
    let p = &n.route.points;
    let round = [nav.start, nav.waypoints[0], nav.waypoints[1], nav.start];
    let at = visits(p, &[round, round].concat());
    assert_eq!((at[0], *at.last().unwrap()), (0, p.len() - 1));
    // Two rounds: the second's route is the first's.
    let half = (p.len() - 1) / 2;
    assert_eq!(p.len(), 2 * half + 1);
    assert_eq!(p[..=half], p[half..]);
    assert!(n.min_clearance() >= nav.margin);
    // One round takes half the time of two (the same legs at the same timing).
    let once = Navigation {
        loops: 1,
        ..nav.clone()
    };
    let one = navigate(&Problem::default(), &map, &once, "task.toml").unwrap();
    let (d1, d2) = (one.planned.desired.duration(), n.planned.desired.duration());
    assert_eq!(one.scale, n.scale);
    assert!((d2 - 2.0 * d1).abs() < 1e-6, "{d1} {d2}");
}

#[test]
fn bad_stops_and_counts_name_their_field() {
    let ballbot = Problem::default();
    let err = |nav: &str| -> MapError {
        match file(&room(nav)) {
            Err(e) => e,
            Ok((nav, map)) => match navigate(&ballbot, &map, &nav.navigation, "task.toml") {
                Err(NavError::Map(e)) => e,
                other => panic!("{nav:?}: {other:?}"),
            },
        }
    };
    let s = "start = [1.0, 1.0]\n";
    let cases = [
        (
            format!("{s}waypoints = [[3.0, 1.0]]\ngoal = [5.0, 1.0]"),
            ErrorKind::Blocked,
            "navigation.waypoints[0]",
        ),
        (
            format!("{s}waypoints = [[1.0, 2.0], [9.0, 1.0]]\ngoal = [5.0, 1.0]"),
            ErrorKind::OffMap,
            "navigation.waypoints[1]",
        ),
        (
            format!("{s}waypoints = [[1.0, 2.0], [3.0, 3.9]]\ngoal = [5.0, 1.0]"),
            ErrorKind::Blocked,
            "navigation.waypoints[1]",
        ),
        (
            format!("{s}waypoints = [[1.0, 2.0]]"),
            ErrorKind::Missing,
            "navigation.goal",
        ),
        (
            format!("{s}task = \"surveillance\""),
            ErrorKind::Missing,
            "navigation.waypoints",
        ),
        (
            format!("{s}waypoints = [[5.0, 1.0]]\ntask = \"surveillance\"\nloops = 0"),
            ErrorKind::Invalid,
            "navigation.loops",
        ),
        (
            format!("{s}waypoints = [[5.0, 1.0]]\ntask = \"surveillance\"\nloops = 101"),
            ErrorKind::Invalid,
            "navigation.loops",
        ),
        (
            format!("{s}goal = [5.0, 1.0]\nloops = 2"),
            ErrorKind::Inconsistent,
            "navigation.loops",
        ),
        (
            format!("{s}waypoints = [[5.0, 1.0]]\ntask = \"surveillance\"\ngoal = [5.0, 3.5]"),
            ErrorKind::Inconsistent,
            "navigation.goal",
        ),
        (
            format!("{s}waypoints = [5.0]\ngoal = [5.0, 1.0]"),
            ErrorKind::Invalid,
            "navigation.waypoints[0]",
        ),
        (
            format!("{s}goal = [1.0, 1.0]"),
            ErrorKind::Inconsistent,
            "navigation.goal",
        ),
    ];
    for (nav, kind, field) in cases {
        let e = err(&nav);
        assert_eq!((e.kind, e.field.as_str()), (kind, field), "{nav:?}: {e}");
    }
    // A waypoint walled in: unreachable, by its name.
    let text = "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n\
                boxes = [{ min = [2.8, 0.0], max = [3.2, 4.0] }]\n[navigation]\n\
                start = [1.0, 1.0]\nwaypoints = [[5.0, 1.0]]\ngoal = [1.0, 3.0]\n";
    let (nav, map) = file(text).unwrap();
    match navigate(&ballbot, &map, &nav.navigation, "task.toml") {
        Err(NavError::Map(e)) => {
            assert_eq!(
                (e.kind, e.field.as_str()),
                (ErrorKind::Unreachable, "navigation.waypoints[0]"),
                "{e}"
            )
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_planar_system_goes_back_and_forth_on_a_line() {
    let text = "[map]\nline = { bounds = [0.0, 10.0], walls = [[7.0, 7.3]] }\n[navigation]\n\
                start = 1.0\nwaypoints = [5.0, 2.0]\ntask = \"surveillance\"\nloops = 2\n";
    let (nav, map) = file(text).unwrap();
    let problem = Problem {
        system: SystemChoice::new(registry::PLANAR_BALLBOT),
        ..Problem::default()
    };
    let n = navigate(&problem, &map, &nav.navigation, "task.toml").unwrap();
    let xs: Vec<f64> = n.route.points.iter().map(|p| p[0]).collect();
    assert_eq!(xs, [1.0, 5.0, 2.0, 1.0, 5.0, 2.0, 1.0]);
    assert!(n.min_clearance() >= nav.navigation.margin);
    // A waypoint beyond the wall: no way round on a line.
    let (nav, map) = file(&text.replace("[5.0, 2.0]", "[5.0, 8.0]")).unwrap();
    match navigate(&problem, &map, &nav.navigation, "task.toml") {
        Err(NavError::Map(e)) => {
            assert_eq!(
                (e.kind, e.field.as_str()),
                (ErrorKind::Unreachable, "navigation.waypoints[1]"),
                "{e}"
            )
        }
        other => panic!("{other:?}"),
    }
}
