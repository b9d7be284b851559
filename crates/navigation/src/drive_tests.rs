//! Moving obstacles and the closed loop among them: every bad mover field's typed error, the
//! movers' motion, and closed-loop runs that collide without replanning and do not with it.

use super::*;
use crate::crossings::{Crossings, crossings, draw};
use crate::drive::Avoidance;
use std::path::Path;

const L: shapeplan_problem::Limits = shapeplan_problem::Limits::DEFAULT;

const MAP: &str = r#"
[map]
bounds = [[0.0, 0.0], [12.0, 3.0]]
resolution = 0.05
[navigation]
start = [1.0, 1.5]
goal = [11.0, 1.5]
"#;

/// The navigation file of `MAP` with `more` after it, parsed and its movers checked.
fn movers_of(more: &str) -> Result<Vec<Mover>, MapError> {
    let nav = file::parse(&format!("{MAP}\n{more}"), "m.toml")?;
    movers(&nav.movers, "m.toml")
}

#[test]
fn bad_mover_fields_give_typed_errors_naming_the_field() {
    let many: Vec<String> = (0..=movers::MAX_PATH_POINTS)
        .map(|i| format!("[{i}.0, 0.0, 0.0]"))
        .collect();
    let long = format!("[[movers]]\nradius = 0.3\npath = [{}]", many.join(", "));
    let crowd: String = (0..=movers::MAX_MOVERS)
        .map(|_| "[[movers]]\nradius = 0.3\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]\n")
        .collect();
    let cases: Vec<(String, ErrorKind, &str)> = vec![
        (
            "[[movers]]\nradius = -0.1\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]".into(),
            ErrorKind::Invalid,
            "movers[0].radius",
        ),
        (
            "[[movers]]\nradius = nan\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]".into(),
            ErrorKind::Invalid,
            "movers[0].radius",
        ),
        (
            "[[movers]]\nradius = 0.3\npath = [[0.0, 1.0, 1.0], [2.0, inf, 1.0]]".into(),
            ErrorKind::Invalid,
            "movers[0].path[1]",
        ),
        (
            "[[movers]]\nradius = 0.3\npath = [[0.0, 1.0, 1.0], [2.0, 2.0, 1.0], [2.0, 3.0, 1.0]]"
                .into(),
            ErrorKind::Inconsistent,
            "movers[0].path[2]",
        ),
        (
            "[[movers]]\nradius = 0.3\npath = [[3.0, 1.0, 1.0], [2.0, 2.0, 1.0]]".into(),
            ErrorKind::Inconsistent,
            "movers[0].path[1]",
        ),
        (
            "[[movers]]\nradius = 0.3\npath = []".into(),
            ErrorKind::Missing,
            "movers[0].path",
        ),
        (long, ErrorKind::Invalid, "movers[0].path"),
        (
            "[[movers]]\nradius = 0.3\nstart = [0.0, 0.0]\nvelocity = [1.0, -inf]".into(),
            ErrorKind::Invalid,
            "movers[0].velocity",
        ),
        (
            "[[movers]]\nradius = 0.3\nstart = [0.0, 0.0]".into(),
            ErrorKind::Missing,
            "movers[0].velocity",
        ),
        (
            "[[movers]]\nradius = 0.3\nvelocity = [0.0, 0.0]".into(),
            ErrorKind::Missing,
            "movers[0].start",
        ),
        (
            "[[movers]]\nradius = 0.3".into(),
            ErrorKind::Missing,
            "movers[0].path",
        ),
        (
            "[[movers]]\nradius = 0.3\npath = [[0.0, 1.0, 1.0]]\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]"
                .into(),
            ErrorKind::Inconsistent,
            "movers[0].path",
        ),
        (
            "[[movers]]\nradius = 0.3\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]\n[[movers]]\nradius = 1e9\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]".into(),
            ErrorKind::Invalid,
            "movers[1].radius",
        ),
        (crowd, ErrorKind::Invalid, "movers"),
    ];
    for (text, kind, field) in cases {
        let e = movers_of(&text).expect_err(&text[..text.len().min(120)]);
        assert_eq!((e.kind, e.field.as_str()), (kind, field), "{e}");
        assert!(e.to_string().starts_with("m.toml: "), "{e}");
    }
    // A missing radius is the TOML reader's typed error, naming it.
    let e = movers_of("[[movers]]\nstart = [0.0, 0.0]\nvelocity = [1.0, 0.0]").unwrap_err();
    assert_eq!((e.kind, e.field.as_str()), (ErrorKind::Missing, "radius"));
    // A good one reads.
    let ok = movers_of("[[movers]]\nradius = 0.3\npath = [[0.0, 1.0, 1.0], [2.0, 2.0, 1.0]]");
    assert_eq!(ok.unwrap().len(), 1);
}

#[test]
fn bad_avoidance_settings_give_typed_errors() {
    for (text, field) in [
        ("[avoidance]\ncheck_hz = 0", "avoidance.check_hz"),
        ("[avoidance]\nhorizon = -1", "avoidance.horizon"),
        ("[avoidance]\nmax_delay = inf", "avoidance.max_delay"),
        (
            "[avoidance]\ngoal_tolerance = 0",
            "avoidance.goal_tolerance",
        ),
    ] {
        let nav = file::parse(&format!("{MAP}\n{text}"), "m.toml").unwrap();
        match nav.avoidance.validate("m.toml") {
            Err(NavError::Map(e)) => assert_eq!(e.field, field, "{e}"),
            other => panic!("{text}: {other:?}"),
        }
    }
    // A check rate the control rate (500 Hz) is not a whole multiple of, refused at the run.
    let nav = file::parse(&format!("{MAP}\n[avoidance]\ncheck_hz = 7"), "m.toml").unwrap();
    let map = Map::new(
        nav.map.build("m.toml", Path::new("."), &L).unwrap(),
        "m.toml",
    )
    .unwrap();
    let p = problem(&nav, "m.toml", &L).unwrap();
    match drive(&p, &map, &nav.navigation, &[], &nav.avoidance, "m.toml") {
        Err(NavError::Map(e)) => assert_eq!(e.field, "avoidance.check_hz", "{e}"),
        other => panic!("{:?}", other.map(|d| d.replans.len())),
    }
}

#[test]
fn movers_move_along_their_paths_and_are_predicted_at_constant_velocity() {
    let m = &movers_of(
        "[[movers]]\nradius = 0.3\npath = [[1.0, 0.0, 0.0], [3.0, 2.0, 0.0], [4.0, 2.0, 2.0]]",
    )
    .unwrap()[0];
    assert_eq!(m.position(-5.0), [0.0, 0.0]);
    assert_eq!(m.position(2.0), [1.0, 0.0]);
    assert_eq!(m.position(3.5), [2.0, 1.0]);
    assert_eq!(m.position(10.0), [2.0, 2.0]);
    assert_eq!(m.velocity(0.0), [0.0, 0.0]);
    assert_eq!(m.velocity(3.5), [0.0, 2.0]);
    assert_eq!(m.velocity(4.0), [0.0, 0.0]);
    // Predicted at 2 s: on along x at 1 m/s, not round the corner it turns at 3 s.
    assert_eq!(m.predicted(2.0, 3.5), [2.5, 0.0]);
    let c = Mover::constant("c", 0.2, [1.0, 1.0], [0.5, -1.0]);
    assert_eq!(c.position(2.0), [2.0, -1.0]);
    assert_eq!(c.predicted(1.0, 2.0), c.position(2.0));
    // A capsule from (0, 0) to (2, 0) of radius 0.1 and a disc of 0.2 at (1, 1): 1 − 0.3.
    let cap = Capsule {
        a: [0.0, 0.0],
        b: [2.0, 0.0],
        radius: 0.1,
        lowest: 0.0,
    };
    assert!((movers::clearance_to(&[cap], [1.0, 1.0], 0.2) - 0.7).abs() < 1e-12);
    // Beyond the segment's end: the distance to the end.
    assert!((movers::clearance_to(&[cap], [5.0, 4.0], 0.2) - 4.7).abs() < 1e-12);
}

fn crossing() -> (NavFile, Map, Vec<Mover>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/crossing.toml");
    let (nav, map) = load(&path, &L).unwrap();
    let m = movers(&nav.movers, "crossing.toml").unwrap();
    (nav, map, m)
}

#[test]
fn the_crossing_collides_without_replanning_and_not_with_it() {
    let (nav, map, m) = crossing();
    let p = problem(&nav, "crossing.toml", &L).unwrap();
    let fixed = Avoidance {
        replan: false,
        ..nav.avoidance.clone()
    };
    let blind = drive(&p, &map, &nav.navigation, &m, &fixed, "crossing.toml").unwrap();
    assert!(blind.collided(), "{}", blind.min_mover_clearance());
    assert!(blind.replans.is_empty());
    let run = drive(
        &p,
        &map,
        &nav.navigation,
        &m,
        &nav.avoidance,
        "crossing.toml",
    )
    .unwrap();
    assert!(!run.collided(), "{}", run.min_clearance());
    assert!(
        run.min_mover_clearance() >= run.margin,
        "{}",
        run.min_mover_clearance()
    );
    assert!(run.succeeded(), "{:?}", run.time_to_goal);
    assert!(!run.replans.is_empty());
    // It let the person pass: later at the goal than without replanning.
    assert!(run.time_to_goal.unwrap() > blind.time_to_goal.unwrap());
    // One clearance per logged tick.
    assert_eq!(run.static_clearance.len(), run.simulated.signals.t.len());
}

#[test]
fn random_crossings_never_collide_where_the_robot_replans() {
    let (nav, map, _) = crossing();
    let p = problem(&nav, "crossing.toml", &L).unwrap();
    let c = Crossings::new(12, 7);
    // Draws are a function of (seed, trial) only.
    assert_eq!(draw(&c, 5), draw(&c, 5));
    assert_ne!(draw(&c, 5), draw(&Crossings::new(12, 8), 5));
    let s = crossings(
        &p,
        &map,
        &nav.navigation,
        &nav.avoidance,
        &c,
        "crossing.toml",
    )
    .unwrap();
    for t in &s.trials {
        assert!(
            !t.collided,
            "trial {}: {:?} {}",
            t.index, t.draw, t.min_clearance
        );
        assert!(t.succeeded, "trial {}: {:?}", t.index, t.draw);
    }
    // The control: the same people, no replanning; most of them hit the robot.
    let fixed = Avoidance {
        replan: false,
        ..nav.avoidance.clone()
    };
    let blind = crossings(&p, &map, &nav.navigation, &fixed, &c, "crossing.toml").unwrap();
    assert!(blind.collisions() >= 6, "{} of 12", blind.collisions());
    // The same draws in both.
    assert_eq!(blind.trials[3].mover, s.trials[3].mover);
}

/// Trial `i` of the room's random crossings of seed 1, replanning as `avoid` says.
fn room_trial(i: usize, replan: bool) -> crate::drive::Driven {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/room.toml");
    let (nav, map) = load(&path, &L).unwrap();
    let p = problem(&nav, "room.toml", &L).unwrap();
    let n = navigate(&p, &map, &nav.navigation, "room.toml").unwrap();
    let c = Crossings::new(100, 1);
    let m = crate::crossings::person(&n, &draw(&c, i), c.radius);
    let avoid = Avoidance {
        replan,
        ..nav.avoidance.clone()
    };
    crate::drive::drive_navigated(&p, &map, &n, std::slice::from_ref(&m), &avoid, "room.toml")
        .unwrap()
}

#[test]
fn room_crossings_that_no_wait_or_sidestep_avoids_back_off_or_reroute() {
    // Trial 8: the person walks along the route's short legs round the partition towards
    // the robot; waiting and stepping across the leg all came within the margin (a collision
    // before the escapes, results/navigation.md). It backs off along the route.
    let run = room_trial(8, true);
    assert!(
        run.succeeded(),
        "{} {:?}",
        run.min_clearance(),
        run.time_to_goal
    );
    assert!(!run.collided());
    let back = run.replans.iter().filter_map(|r| r.aside).any(|a| {
        // Back along the first leg, (1, 1) to (2.625, 3.375): against its direction.
        a[0] * 1.625 + a[1] * 2.375 < 0.0
    });
    assert!(back, "{:?}", run.replans);
    // Trial 11: a new route round the person's swept region.
    let run = room_trial(11, true);
    assert!(
        run.succeeded(),
        "{} {:?}",
        run.min_clearance(),
        run.time_to_goal
    );
    let r = run
        .replans
        .iter()
        .find_map(|r| r.reroute.clone())
        .expect("a reroute");
    assert!(r.len() >= 2);
    // The control: the same people, no replanning, hit the robot.
    for i in [8, 11] {
        let blind = room_trial(i, false);
        assert!(
            blind.collided(),
            "trial {i}: {}",
            blind.min_mover_clearance()
        );
    }
}

#[test]
fn a_person_who_appears_too_late_is_shown_unavoidable_and_an_early_one_is_not() {
    let (nav, map, _) = crossing();
    let p = problem(&nav, "crossing.toml", &L).unwrap();
    let n = navigate(&p, &map, &nav.navigation, "crossing.toml").unwrap();
    let plan = &n.planned.plan;
    // Where the plan made before the run is at t = 4 s (on the route, y = 1.5).
    let k = plan.t.iter().position(|&t| t >= 4.0).unwrap();
    let (x, y) = (plan.world[(k, 0)], plan.world[(k, 1)]);
    let blind = Avoidance {
        replan: false,
        ..nav.avoidance.clone()
    };
    let run_with = |m: &Mover| {
        crate::drive::drive_navigated(&p, &map, &n, std::slice::from_ref(m), &blind, "c.toml")
            .unwrap()
    };
    // Late: far off the map until 3.7 s, then there at 4 s (0.3 s of warning), standing.
    let late = Mover::path("late", 0.3, vec![[3.7, x, y + 30.0], [4.0, x, y]]).unwrap();
    let run = run_with(&late);
    assert!(run.min_mover_clearance() < 0.0);
    assert!(run.inner_radius > 0.05, "{}", run.inner_radius);
    let at = crate::avoidable::unavoidable_at(&run, &late, n.acceleration);
    assert!(at.is_some_and(|t| t <= 4.1), "{at:?}");
    assert_eq!(
        crate::avoidable::warning(&run, &late).map(|t| t >= 3.7),
        Some(true)
    );
    // Early: the same point, walked to from 3 m away over 3 s: the robot could have gone
    // round or stopped (the run without replanning still hits them).
    let early = Mover::path("early", 0.3, vec![[1.0, x, y + 3.0], [4.0, x, y]]).unwrap();
    let run = run_with(&early);
    assert!(run.min_mover_clearance() < 0.0);
    assert_eq!(
        crate::avoidable::unavoidable_at(&run, &early, n.acceleration),
        None
    );
}

#[test]
fn a_late_person_whom_stopping_cannot_avoid_is_avoided_by_a_swerve() {
    // Trial 32 of `--appear`, seed 1: the person sets off 2.1 s before the robot reaches
    // them, too late to stop on the route (a collision before the swerves).
    let (nav, map, _) = crossing();
    let p = problem(&nav, "crossing.toml", &L).unwrap();
    let n = navigate(&p, &map, &nav.navigation, "crossing.toml").unwrap();
    let mut c = Crossings::new(100, 1);
    c.appear_m = Some(crate::crossings::APPEAR_M);
    let m = crate::crossings::person(&n, &draw(&c, 32), c.radius);
    let go = |replan: bool| {
        let avoid = Avoidance {
            replan,
            ..nav.avoidance.clone()
        };
        crate::drive::drive_navigated(&p, &map, &n, std::slice::from_ref(&m), &avoid, "c.toml")
            .unwrap()
    };
    let run = go(true);
    assert!(run.succeeded(), "{}", run.min_clearance());
    assert!(run.replans.iter().any(|r| r.swerve), "{:?}", run.replans);
    // The control: without replanning, the person hits the robot.
    assert!(go(false).collided());
}

#[test]
fn the_reachable_set_shows_a_blocked_corridor_unavoidable_and_a_slow_approach_not() {
    use crate::avoidable::{disc_unavoidable, reachable_empty};
    // A corridor 1 m wide (the map's edge is its walls) and a person (0.3 m) standing in it
    // at x = 4 m: grown by the ball (0.106 m), they span it (0.406 > 0.5 − 0.106).
    let grid = Grid::free(160, 20, 0.05, [0.0, 0.0], "c.toml", "map").unwrap();
    let map = Map::new(grid, "c.toml").unwrap();
    let person = Mover::path("p", 0.3, vec![[0.0, 4.0, 0.5], [1.0, 4.0, 0.5]]).unwrap();
    let (a, ball) = (crate::smooth::acceleration_bound(10.0), 0.106);
    // At 3 m/s from 2.2 m away: stopping takes 2.6 m at the bound, so the robot cannot stop
    // short of them, and the walls leave no way round.
    let fast = ([1.8, 0.5], [3.0, 0.0]);
    // The disc alone does not show it: the disc is wider than the person when it reaches them.
    assert_eq!(
        disc_unavoidable(fast.0, fast.1, 0.0, &person, a, ball),
        None
    );
    // Without the walls, the robot could go round: not shown either.
    assert_eq!(
        reachable_empty(fast.0, fast.1, 0.0, &person, a, ball, None),
        None
    );
    // With them, and no passing through the person: every motion meets them.
    let at = reachable_empty(fast.0, fast.1, 0.0, &person, a, ball, Some(&map));
    assert!(at.is_some_and(|t| t > 0.5 && t < 1.5), "{at:?}");
    // At 1 m/s it stops in 0.29 m, well short of them: not shown unavoidable.
    let slow = ([1.8, 0.5], [1.0, 0.0]);
    assert_eq!(
        reachable_empty(slow.0, slow.1, 0.0, &person, a, ball, Some(&map)),
        None
    );
    // A corridor 2 m wide: at 3 m/s the robot swerves past them (0.59 m of room each side).
    let wide = Map::new(
        Grid::free(160, 40, 0.05, [0.0, 0.0], "w.toml", "map").unwrap(),
        "w.toml",
    )
    .unwrap();
    let middle = Mover::path("p", 0.3, vec![[0.0, 4.0, 1.0], [1.0, 4.0, 1.0]]).unwrap();
    assert_eq!(
        reachable_empty([1.8, 1.0], fast.1, 0.0, &middle, a, ball, Some(&wide)),
        None
    );
}
