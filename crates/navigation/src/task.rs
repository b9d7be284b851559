//! The task's route (docs/navigation.md, "Tasks"): from the start through the waypoints, in
//! order, to the goal ([`Task::Goto`]), or from the start through the waypoints and back to
//! the start, `loops` times ([`Task::Surveillance`]). Each leg between two stops is searched
//! on a 2D map ([`mod@crate::search`]) or is a line map's straight segment, checked to cross
//! no wall ([`crate::line`]); the robot is at rest at every stop (the legs are rest-to-rest,
//! crate::smooth), so the task is one desired trajectory and one plan.
//!
//! ```toml
//! [navigation]
//! start = [1.0, 1.0]
//! waypoints = [[7.0, 1.0], [7.0, 5.0], [1.0, 5.0]]
//! task = "surveillance"     # start → waypoints → start
//! loops = 2
//! ```

use crate::error::{ErrorKind, MapError};
use crate::map::Map;
use crate::navigate::Navigation;
use crate::search::{Route, Tighten, search_tightened};
use serde::Deserialize;
use shapeplan_core::error::number as num;

/// Waypoints of one task at most.
pub const MAX_WAYPOINTS: usize = 1000;

/// Rounds of one surveillance loop at most (the plan's samples are capped too,
/// `shapeplan_problem::limits::check_samples`).
pub const MAX_LOOPS: usize = 100;

/// What the robot does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Task {
    /// From the start through the waypoints to the goal.
    #[default]
    Goto,
    /// From the start through the waypoints and back to the start, `loops` times.
    Surveillance,
}

impl std::fmt::Display for Task {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Task::Goto => "goto",
            Task::Surveillance => "surveillance",
        })
    }
}

/// A goal not given (serde's default): resolved by [`resolve`].
pub fn unset() -> [f64; 2] {
    [f64::NAN; 2]
}

/// One round (serde's default of `loops`).
pub fn one_loop() -> usize {
    1
}

/// Completes a navigation table as read from `file`: a surveillance loop without a goal ends
/// at its start; a goal is required otherwise, and a surveillance loop's goal, if given, is its
/// start.
pub fn resolve(nav: &mut Navigation, file: &str) -> Result<(), MapError> {
    let given = !(nav.goal[0].is_nan() && nav.goal[1].is_nan());
    match (nav.task, given) {
        (Task::Goto, false) => Err(MapError::new(
            ErrorKind::Missing,
            file,
            "navigation.goal",
            "is required (a surveillance loop, task = \"surveillance\", returns to its start \
             instead)",
        )),
        (Task::Surveillance, false) => {
            nav.goal = nav.start;
            Ok(())
        }
        (Task::Surveillance, true) if nav.goal != nav.start => Err(MapError::new(
            ErrorKind::Inconsistent,
            file,
            "navigation.goal",
            "a surveillance loop ends at its start: give no goal (or the start)",
        )),
        _ => Ok(()),
    }
}

/// The stops of the task, each with its field: the start, the waypoints, and the goal (a
/// surveillance loop's: the start), `loops` times round for a surveillance loop.
fn stops(nav: &Navigation, file: &str) -> Result<Vec<(String, [f64; 2])>, MapError> {
    let bad = |field: &str, reason: String| MapError::new(ErrorKind::Invalid, file, field, reason);
    if nav.waypoints.len() > MAX_WAYPOINTS {
        return Err(bad(
            "navigation.waypoints",
            format!(
                "{} waypoints exceeds the cap of {MAX_WAYPOINTS}",
                nav.waypoints.len()
            ),
        ));
    }
    let mut round: Vec<(String, [f64; 2])> = vec![("navigation.start".into(), nav.start)];
    for (k, w) in nav.waypoints.iter().enumerate() {
        round.push((format!("navigation.waypoints[{k}]"), *w));
    }
    match nav.task {
        Task::Goto => {
            if nav.loops != 1 {
                return Err(MapError::new(
                    ErrorKind::Inconsistent,
                    file,
                    "navigation.loops",
                    format!(
                        "{} rounds: loops are a surveillance loop's (task = \"surveillance\")",
                        nav.loops
                    ),
                ));
            }
            round.push(("navigation.goal".into(), nav.goal));
            Ok(round)
        }
        Task::Surveillance => {
            if nav.waypoints.is_empty() {
                return Err(MapError::new(
                    ErrorKind::Missing,
                    file,
                    "navigation.waypoints",
                    "a surveillance loop needs at least one waypoint to go round",
                ));
            }
            if !(1..=MAX_LOOPS).contains(&nav.loops) {
                return Err(bad(
                    "navigation.loops",
                    format!("{} rounds: from 1 to {MAX_LOOPS}", nav.loops),
                ));
            }
            round.push(("navigation.start".into(), nav.start));
            let mut all = round.clone();
            for _ in 1..nav.loops {
                all.extend(round[1..].iter().cloned());
            }
            Ok(all)
        }
    }
}

/// Checks that the stop `p` (the value of `field`) is on the 2D map, outside the obstacles
/// and `inflation` from them, as [`search`] checks its ends.
fn check_stop(
    map: &Map,
    field: &str,
    p: [f64; 2],
    inflation: f64,
    file: &str,
) -> Result<(), MapError> {
    map.grid().check_point(file, field, p)?;
    let c = map.field().clearance(p);
    if c < inflation {
        return Err(MapError::new(
            ErrorKind::Blocked,
            file,
            field,
            format!(
                "({}, {}) is {:.3} m from an obstacle or the map's edge; the footprint needs \
                 {:.3} m (its radius at rest, the margin and the map's slack)",
                num(p[0]),
                num(p[1]),
                c,
                inflation
            ),
        ));
    }
    Ok(())
}

/// The route of `nav`'s task on `map` for a footprint that needs `inflation` (m) of clearance
/// all along it: every leg's route joined, the stops among its vertices. `file` names the
/// navigation file in errors, each stop by its field (`navigation.waypoints[2]`).
pub fn route(map: &Map, nav: &Navigation, inflation: f64, file: &str) -> Result<Route, MapError> {
    route_tightened(map, nav, inflation, &[], file)
}

/// [`route`] keeping more clearance in the regions `tight` (the repair's re-route,
/// crate::navigate; [`search_tightened`]). The stops are checked for `inflation` alone.
pub fn route_tightened(
    map: &Map,
    nav: &Navigation,
    inflation: f64,
    tight: &[Tighten],
    file: &str,
) -> Result<Route, MapError> {
    let stops = stops(nav, file)?;
    if map.line().is_none() {
        for (field, p) in &stops {
            check_stop(map, field, *p, inflation, file)?;
        }
    }
    let mut out: Option<Route> = None;
    for w in stops.windows(2) {
        let ((from_field, from), (to_field, to)) = (&w[0], &w[1]);
        if from == to {
            continue;
        }
        if let Some(line) = map.line() {
            line.check_leg(
                map,
                (from_field, from[0]),
                (to_field, to[0]),
                inflation,
                file,
            )?;
        }
        let leg = search_tightened(map, *from, *to, inflation, tight, file).map_err(|mut e| {
            // The search names its ends as a start and a goal: name the stops.
            e.field = match e.field.as_str() {
                "navigation.start" => from_field.clone(),
                "navigation.goal" => to_field.clone(),
                _ => e.field,
            };
            e
        })?;
        match &mut out {
            None => out = Some(leg),
            Some(r) => {
                r.points.extend_from_slice(&leg.points[1..]);
                r.expanded += leg.expanded;
            }
        }
    }
    out.ok_or_else(|| {
        MapError::new(
            ErrorKind::Inconsistent,
            file,
            "navigation.goal",
            "the task goes nowhere: every stop is the start",
        )
    })
}
