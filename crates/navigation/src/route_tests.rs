//! The route search, the smoothing and the timing against hand-made maps.

use crate::*;
use shapeplan_problem::{Limits, Problem};
use std::path::Path;

/// A `[map]` table's text built into a map (the route and repair tests' maps).
pub(crate) fn map_of(toml_text: &str) -> Map {
    #[derive(serde::Deserialize)]
    struct Doc {
        map: MapSpec,
    }
    let d: Doc = toml::from_str(toml_text).unwrap();
    Map::new(
        d.map
            .build("s.toml", Path::new("."), &Limits::DEFAULT)
            .unwrap(),
        "s.toml",
    )
    .unwrap()
}

/// A 6 m × 4 m room with a wall across it from the floor's lower edge to y = `top`, at
/// x ∈ [2.8, 3.2].
fn walled(top: f64) -> Map {
    map_of(&format!(
        "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n\
         boxes = [{{ min = [2.8, 0.0], max = [3.2, {top}] }}]\n"
    ))
}

/// The true distance from `p` to the wall of [`walled`] (`top`) and the room's edges.
fn truth(top: f64, p: [f64; 2]) -> f64 {
    let dx = (2.8 - p[0]).max(p[0] - 3.2).max(0.0);
    let dy = (0.0 - p[1]).max(p[1] - top).max(0.0);
    let inside = dx == 0.0 && dy == 0.0;
    let wall = if inside { -1.0 } else { dx.hypot(dy) };
    wall.min(p[0]).min(6.0 - p[0]).min(p[1]).min(4.0 - p[1])
}

/// The least true clearance along `a b`, sampled every millimetre.
fn segment_min(top: f64, a: [f64; 2], b: [f64; 2]) -> f64 {
    let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / 1e-3).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 / n as f64;
            truth(top, [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])])
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_straight_line_that_collides_gets_a_route_that_does_not() {
    let map = walled(3.0);
    let (start, goal, inflation) = ([1.0, 1.0], [5.0, 1.0], 0.3);
    assert!(
        segment_min(3.0, start, goal) < 0.0,
        "the line crosses the wall"
    );
    let route = search(&map, start, goal, inflation, "s.toml").unwrap();
    assert_eq!(route.points.first(), Some(&start));
    assert_eq!(route.points.last(), Some(&goal));
    assert!(route.expanded > 0);
    // Every leg holds the inflation (sampled far finer than the search did).
    for w in route.points.windows(2) {
        let c = segment_min(3.0, w[0], w[1]);
        assert!(c >= inflation - 1e-9, "{w:?}: {c}");
    }
    assert!(route.clearance(&map) >= inflation - 1e-9);
    // Over the wall's end (y = 3) by the inflation, and not far beyond the shortest way.
    let top = route.points.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
    assert!(top >= 3.0 + inflation - 1e-9, "{top}");
    let shortest = 2.0 * (2.0f64.powi(2) + (2.0 + inflation).powi(2)).sqrt();
    assert!(
        route.length() < shortest * 1.15,
        "{} vs {shortest}",
        route.length()
    );
    // String pulling leaves few vertices (of the A* route's ~80 cells).
    assert!(route.points.len() <= 8, "{:?}", route.points);
    // An open line is one leg, with nothing searched.
    let open = search(&map, [1.0, 3.6], [5.0, 3.6], 0.2, "s.toml").unwrap();
    assert_eq!((open.points.len(), open.expanded), (2, 0));
}

#[test]
fn start_and_goal_faults_and_an_unreachable_goal_are_typed() {
    let map = walled(3.0);
    let kind = |s: [f64; 2], g: [f64; 2], infl: f64| {
        let e = search(&map, s, g, infl, "s.toml").unwrap_err();
        (e.kind, e.field)
    };
    let start = "navigation.start".to_string();
    let goal = "navigation.goal".to_string();
    assert_eq!(
        kind([3.0, 1.0], [5.0, 1.0], 0.3),
        (ErrorKind::Blocked, start.clone())
    );
    assert_eq!(
        kind([1.0, 1.0], [7.0, 1.0], 0.3),
        (ErrorKind::OffMap, goal.clone())
    );
    assert_eq!(
        kind([-1.0, 1.0], [5.0, 1.0], 0.3),
        (ErrorKind::OffMap, start.clone())
    );
    // Free, but too near the wall for the footprint.
    assert_eq!(
        kind([1.0, 1.0], [3.35, 1.0], 0.3),
        (ErrorKind::Blocked, goal.clone())
    );
    assert_eq!(kind([1.0, 1.0], [5.0, 1.0], f64::NAN).0, ErrorKind::Invalid);
    // The wall reaches the far edge: no way round.
    let closed = walled(4.0);
    let e = search(&closed, [1.0, 1.0], [5.0, 1.0], 0.3, "s.toml").unwrap_err();
    assert_eq!(
        (e.kind, e.field.as_str()),
        (ErrorKind::Unreachable, "navigation.goal")
    );
    assert!(
        e.to_string()
            .starts_with("s.toml: navigation.goal: (5, 1) cannot be reached"),
        "{e}"
    );
    // A gap narrower than the footprint is no way either: 0.5 m above the wall, 0.3 m needed
    // on both sides.
    let narrow = walled(3.5);
    assert_eq!(
        search(&narrow, [1.0, 1.0], [5.0, 1.0], 0.3, "s.toml")
            .unwrap_err()
            .kind,
        ErrorKind::Unreachable
    );
    assert!(search(&narrow, [1.0, 1.0], [5.0, 1.0], 0.2, "s.toml").is_ok());
}

#[test]
fn the_desired_trajectory_follows_the_route_within_the_acceleration_bound() {
    let map = walled(3.0);
    let route = search(&map, [1.0, 1.0], [5.0, 1.0], 0.3, "s.toml").unwrap();
    let accel = smooth::acceleration_bound(10.0);
    assert!((accel - 9.81 * 10f64.to_radians().tan()).abs() < 1e-12);
    for scale in [1.0, 1.7] {
        let spec = smooth::desired(&route, accel, scale, 0.01);
        // A checked C⁴ sequence.
        let traj = spec.build(&Limits::DEFAULT).unwrap();
        let s = traj.sample(0.001).unwrap();
        let peak = s.jets.iter().map(|j| j.d[2].norm()).fold(0.0, f64::max);
        let bound = accel / (scale * scale);
        assert!(peak <= bound * (1.0 + 1e-6), "{peak} > {bound}");
        // The nonic's peak is reached (the bound is not loose; durations are rounded up to
        // whole samples): NONIC_PEAK is the curve's.
        assert!(peak > bound * 0.99, "{peak} vs {bound}");
        // On the route at every sample: within 1e-9 of one of its legs.
        for j in &s.jets {
            let p = [j.d[0].x, j.d[0].y];
            let off = route
                .points
                .windows(2)
                .map(|w| {
                    let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
                    let t = (((p[0] - w[0][0]) * dx + (p[1] - w[0][1]) * dy) / (dx * dx + dy * dy))
                        .clamp(0.0, 1.0);
                    (w[0][0] + t * dx - p[0]).hypot(w[0][1] + t * dy - p[1])
                })
                .fold(f64::INFINITY, f64::min);
            assert!(off < 1e-9, "{p:?} is {off} m off the route");
        }
        let end = s.jets.last().unwrap();
        assert!((end.d[0].x - 5.0).abs() < 1e-12 && (end.d[0].y - 1.0).abs() < 1e-12);
        assert!(end.d[1].norm() < 1e-12);
    }
}

mod timing {
    use super::*;

    fn ballbot() -> Problem {
        Problem::default()
    }

    #[test]
    fn the_fastest_timing_clears_the_map_and_five_percent_faster_does_not_hold() {
        let map = walled(3.0);
        let nav = Navigation::new([1.0, 1.0], [5.0, 1.0]);
        let problem = ballbot();
        let n = navigate(&problem, &map, &nav, "s.toml").unwrap();
        assert!(n.planned.plan.feasible, "{:?}", n.planned.plan.warnings);
        assert!(
            n.min_clearance() >= nav.margin,
            "the planned footprint comes to {} m",
            n.min_clearance()
        );
        assert_eq!(n.clearance.len(), n.planned.plan.t.len());
        // The route was searched for the footprint at rest and the margin.
        assert!((n.route.inflation - (n.radius + nav.margin + map.slack())).abs() < 1e-12);
        assert!(n.radius >= problem_radius_floor());
        // 5 % faster does not hold (outside the linear region, or too near).
        let faster = try_timing(&problem, &map, &nav, "s.toml", n.scale / 1.05).unwrap();
        assert!(!faster.verdict.holds(), "{faster:?}");
        // And the timing found holds when tried again, with the same clearance.
        let again = try_timing(&problem, &map, &nav, "s.toml", n.scale).unwrap();
        assert_eq!(again.verdict, Verdict::Holds(n.min_clearance()));
    }

    /// A 1 m leg from (1, 2) to (2, 2) in a room at 1 cm, with a wall `behind` m behind the
    /// start (none: no wall).
    fn behind(behind: Option<f64>) -> Map {
        let wall = behind.map_or(String::new(), |d| {
            format!(
                "boxes = [{{ min = [0.5, 0.0], max = [{}, 4.0] }}]\n",
                1.0 - d
            )
        });
        map_of(&format!(
            "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.01\n{wall}"
        ))
    }

    #[test]
    fn the_planned_motion_not_the_desired_path_sets_the_timing() {
        // A balancing robot sets off by rolling back (the ball moves against the motion so
        // the body can lean into it): the faster the start, the farther back. A wall behind
        // the start that the desired path (and the footprint at rest) clears by the margin
        // is touched by the fastest plan of the open room, so the navigation goes slower.
        let nav = Navigation::new([1.0, 2.0], [2.0, 2.0]);
        let problem = ballbot();
        let open = navigate(&problem, &behind(None), &nav, "s.toml").unwrap();
        let walled = behind(Some(0.23));
        let at_open = try_timing(&problem, &walled, &nav, "s.toml", open.scale).unwrap();
        assert!(
            matches!(at_open.verdict, Verdict::Collides(..)),
            "{at_open:?}"
        );
        let n = navigate(&problem, &walled, &nav, "s.toml").unwrap();
        // The route is the straight leg in both rooms: only the timing differs.
        assert_eq!(n.route.points, open.route.points);
        assert!(n.scale > open.scale * 1.05, "{} vs {}", n.scale, open.scale);
        assert!(n.min_clearance() >= nav.margin, "{}", n.min_clearance());
        let faster = try_timing(&problem, &walled, &nav, "s.toml", n.scale / 1.05).unwrap();
        assert!(
            matches!(faster.verdict, Verdict::Collides(..)),
            "{faster:?}"
        );
    }

    // Every registered system navigating its kind of map: crate::line_tests.

    /// The ballbot's ball radius: the footprint at rest is at least the ball.
    fn problem_radius_floor() -> f64 {
        use shapeplan_core::ShapeAcceleratedSystem;
        shapeplan_ballbot::Ballbot::default().params().r_w
    }

    #[test]
    fn a_planar_system_is_refused_on_a_2d_map() {
        let map = walled(3.0);
        let nav = Navigation::new([1.0, 1.0], [5.0, 1.0]);
        let mut problem = ballbot();
        problem.system =
            shapeplan_problem::SystemChoice::new(shapeplan_problem::registry::PLANAR_BALLBOT);
        let e = navigate(&problem, &map, &nav, "s.toml").unwrap_err();
        assert!(matches!(e, NavError::Planar { .. }), "{e}");
        assert!(
            e.to_string()
                .contains("a 2D map needs a system with x and y"),
            "{e}"
        );
    }
}

#[test]
fn the_distance_fields_are_capped_before_they_are_built() {
    // 4000 × 4000 cells (under the grid's cap) with four distinct heights: five fields.
    let m = map_of_spec(
        "[map]\nbounds = [[0.0, 0.0], [40.0, 40.0]]\nresolution = 0.01\n\
         boxes = [{ min = [1.0, 1.0], max = [1.1, 1.1], height = 0.2 }, \
                  { min = [2.0, 1.0], max = [2.1, 1.1], height = 0.3 }, \
                  { min = [3.0, 1.0], max = [3.1, 1.1], height = 0.4 }, \
                  { min = [4.0, 1.0], max = [4.1, 1.1], height = 0.5 }]\n",
    );
    assert_eq!((m.width(), m.height()), (4000, 4000));
    let e = Map::new(m, "s.toml").unwrap_err();
    assert_eq!((e.kind, e.field.as_str()), (ErrorKind::Invalid, "height"));
    assert!(e.reason.contains("5 distance fields"), "{e}");
}

fn map_of_spec(toml_text: &str) -> Grid {
    #[derive(serde::Deserialize)]
    struct Doc {
        map: MapSpec,
    }
    let d: Doc = toml::from_str(toml_text).unwrap();
    d.map
        .build("s.toml", Path::new("."), &Limits::DEFAULT)
        .unwrap()
}
