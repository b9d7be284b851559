//! Line maps (crate::line): every planar system navigates one, a wall between the start and
//! the goal is an unreachable goal, and the maps and systems that do not fit are refused.

use crate::*;
use shapeplan_problem::{Problem, SystemChoice, registry};
use std::path::Path;

fn file(text: &str) -> (NavFile, Map) {
    let nav = file::parse(text, "line.toml").unwrap();
    let map = nav
        .map
        .map(
            "line.toml",
            Path::new("."),
            &shapeplan_problem::Limits::DEFAULT,
        )
        .unwrap();
    (nav, map)
}

fn on(entry: &'static registry::Entry) -> Problem {
    Problem {
        system: SystemChoice::new(entry),
        ..Problem::default()
    }
}

/// A 10 m line with a wall at [7, 7.3]; the goal `goal` m along it.
fn door(goal: f64) -> String {
    format!(
        "[map]\nline = {{ bounds = [0.0, 10.0], walls = [[7.0, 7.3]] }}\n\
         [navigation]\nstart = 1.0\ngoal = {goal}\n"
    )
}

#[test]
fn a_line_map_is_its_corridor_with_walls_across_it() {
    let (nav, map) = file(&door(5.0));
    assert_eq!(nav.navigation.start, [1.0, 0.0]);
    assert_eq!(nav.navigation.goal, [5.0, 0.0]);
    let line = map.line().expect("a line map");
    assert_eq!(line.walls, vec![[7.0, 7.3]]);
    let g = map.grid();
    assert_eq!(g.resolution(), line::DEFAULT_RESOLUTION);
    assert_eq!((g.width(), g.height()), (1000, 200));
    // The wall's cells span the corridor; the field measures the distance along x.
    let c = map.field().clearance([6.0, 0.0]);
    assert!((0.97..=1.0).contains(&c), "{c}");
    assert!(map.field().clearance([7.1, 0.0]) <= 0.0);
    assert!(map.field().clearance([7.1, 0.9]) <= 0.0);
}

#[test]
fn every_registered_system_navigates_its_kind_of_map() {
    let (line_nav, line_map) = file(&door(5.0));
    let (plane_nav, plane_map) = file(
        "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n\
         boxes = [{ min = [2.8, 0.0], max = [3.2, 3.0] }]\n\
         [navigation]\nstart = [1.0, 1.0]\ngoal = [5.0, 1.0]\n",
    );
    let (mut planar, mut spatial) = (0, 0);
    for &entry in registry::SYSTEMS {
        let problem = on(entry);
        let (nav, map, other) = if entry.dims.nx == 1 {
            planar += 1;
            (&line_nav, &line_map, &plane_map)
        } else {
            spatial += 1;
            (&plane_nav, &plane_map, &line_map)
        };
        let n = navigate(&problem, map, &nav.navigation, "line.toml")
            .unwrap_or_else(|e| panic!("{}: {e}", entry.name));
        assert!(n.planned.plan.feasible, "{}", entry.name);
        assert!(n.min_clearance() >= nav.navigation.margin, "{}", entry.name);
        assert_eq!(n.clearance.len(), n.planned.plan.t.len());
        assert_eq!(n.planned.plan.world.ncols(), entry.dims.nx);
        let end = n.planned.plan.world_desired.row(n.planned.plan.t.len() - 1)[0];
        assert!(
            (end - nav.navigation.goal[0]).abs() < 1e-9,
            "{}",
            entry.name
        );
        // The other kind of map is refused, by its kind.
        match navigate(&problem, other, &nav.navigation, "line.toml") {
            Err(NavError::Planar { system, .. }) => {
                assert_eq!((entry.dims.nx, system.as_str()), (1, entry.name))
            }
            Err(NavError::LineMap { system, .. }) => {
                assert_eq!((entry.dims.nx, system.as_str()), (2, entry.name))
            }
            other => panic!("{}: {other:?}", entry.name),
        }
        // The files of a line navigation are written (y = 0 in clearance.csv).
        let files = files::files(&n).unwrap();
        assert!(files.iter().any(|f| f.name == files::CLEARANCE));
    }
    // Both kinds of map were exercised; the counts come from the registry, so a sixth system
    // needs no edit here (issue 21's sixth-system trial found a hard-coded (3, 2)).
    assert!(
        planar >= 1 && spatial >= 1,
        "planar {planar}, spatial {spatial}"
    );
    assert_eq!(planar + spatial, registry::SYSTEMS.len());
}

#[test]
fn the_footprint_along_x_comes_from_the_appearance() {
    // The cart-pole's pole leans as the cart accelerates: the planned footprint reaches
    // farther along x than the cart at rest, so the goal by a wall is kept farther from it than
    // the footprint at rest needs, not nearer.
    let problem = on(registry::CART_POLE);
    let (nav, map) = file(&door(6.0));
    let n = navigate(&problem, &map, &nav.navigation, "line.toml").unwrap();
    assert!(n.radius > 0.0);
    // The route keeps the footprint at rest, the margin and the slack from the wall.
    let wall = 7.0 - n.route.points.last().unwrap()[0];
    assert!(wall >= n.route.inflation - map.slack(), "{wall}");
    assert!(n.min_clearance() >= nav.navigation.margin);
    // A goal nearer to the wall than the footprint at rest and the margin is refused by name.
    let near = 7.0 - n.radius - nav.navigation.margin / 2.0;
    let (nav, map) = file(&door(near));
    let e = navigate(&problem, &map, &nav.navigation, "line.toml").unwrap_err();
    let NavError::Map(e) = e else { panic!("{e}") };
    assert_eq!(
        (e.kind, e.field.as_str()),
        (ErrorKind::Blocked, "navigation.goal")
    );
    assert!(e.reason.contains("from a wall or the line's end"), "{e}");
}

#[test]
fn a_wall_between_the_start_and_the_goal_is_an_unreachable_goal() {
    let problem = on(registry::PLANAR_BALLBOT);
    let (nav, map) = file(&door(9.0));
    let e = navigate(&problem, &map, &nav.navigation, "line.toml").unwrap_err();
    let NavError::Map(e) = e else { panic!("{e}") };
    assert_eq!(e.kind, ErrorKind::Unreachable);
    assert_eq!(
        e.to_string(),
        "line.toml: navigation.goal: x = 9 cannot be reached from x = 1: the wall [7, 7.3] is \
         between them, and on a line there is no way round"
    );
}

#[test]
fn bad_line_maps_and_points_name_their_field() {
    let bad = |text: &str| -> MapError {
        match file::parse(text, "line.toml") {
            Err(e) => e,
            Ok(nav) => nav
                .map
                .map(
                    "line.toml",
                    Path::new("."),
                    &shapeplan_problem::Limits::DEFAULT,
                )
                .unwrap_err(),
        }
    };
    let cases = [
        (
            door(5.0).replace("walls = [[7.0, 7.3]]", "walls = [[7.3, 7.0]]"),
            "map.line.walls[0]",
            ErrorKind::Inconsistent,
        ),
        (
            door(5.0).replace("[0.0, 10.0]", "[10.0, 0.0]"),
            "map.line.bounds",
            ErrorKind::Inconsistent,
        ),
        (
            door(5.0).replace("walls", "width = -1.0, walls"),
            "map.line.width",
            ErrorKind::Invalid,
        ),
        (
            door(5.0).replace("[map]\n", "[map]\nresolution = 0.0\n"),
            "map.resolution",
            ErrorKind::Invalid,
        ),
        (
            door(5.0).replace("[map]\n", "[map]\nbounds = [[0.0, 0.0], [1.0, 1.0]]\n"),
            "map.bounds",
            ErrorKind::Inconsistent,
        ),
        (
            door(5.0).replace("start = 1.0", "start = [1.0, 0.0]"),
            "navigation.start",
            ErrorKind::Invalid,
        ),
        (
            door(5.0).replace(
                "[map]\nline = { bounds = [0.0, 10.0], walls = [[7.0, 7.3]] }",
                "[map]\nbounds = [[0.0, 0.0], [10.0, 4.0]]\nresolution = 0.05",
            ),
            "navigation.start",
            ErrorKind::Invalid,
        ),
    ];
    for (text, field, kind) in cases {
        let e = bad(&text);
        assert_eq!((e.field.as_str(), e.kind), (field, kind), "{e}");
    }
    // Points off the line and inside a wall, by the leg's check.
    let problem = on(registry::CART_POLE);
    for (goal, kind) in [(12.0, ErrorKind::OffMap), (7.1, ErrorKind::Blocked)] {
        let (nav, map) = file(&door(goal));
        match navigate(&problem, &map, &nav.navigation, "line.toml") {
            Err(NavError::Map(e)) => {
                assert_eq!((e.kind, e.field.as_str()), (kind, "navigation.goal"), "{e}")
            }
            other => panic!("{goal}: {other:?}"),
        }
    }
}
