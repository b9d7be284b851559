//! Rerouting among movers (issue 25 item 5; docs/navigation.md, "Moving obstacles and the
//! closed loop"): a route on the static map with the movers' predicted swept region laid on
//! it as temporary obstacles, from where a replan's stop ends to the goal.
//!
//! A mover predicted at constant velocity from `now` sweeps, over a window of `window` s, the
//! discs of its radius along its predicted positions; those cells become obstacles of full
//! height on a copy of the grid, and the route search ([`crate::search::search`]) runs on it
//! with the navigation's inflation. Cells within `keep` m of the route's start are left free
//! (the robot may stand in a person's predicted path when it replans: the route must leave
//! it, and the replanner's prediction, not this map, says whether that is in time).
//!
//! ```
//! use shapeplan_navigation::{Grid, Map, Mover, reroute::swept_route};
//! // A 6 m × 3 m room; a person standing at (3, 1.5) blocks the straight line.
//! let grid = Grid::free(120, 60, 0.05, [0.0, 0.0], "r.toml", "map").unwrap();
//! let map = Map::new(grid, "r.toml").unwrap();
//! let person = Mover::constant("p", 0.3, [3.0, 1.5], [0.0, 0.0]);
//! let r = swept_route(&map, &[person], 0.0, 2.0, [0.5, 1.5], [5.5, 1.5], 0.2, 0.3, "r.toml")
//!     .unwrap();
//! assert!(r.points.len() > 2); // round the person
//! ```

use crate::error::MapError;
use crate::grid::FULL_HEIGHT;
use crate::map::Map;
use crate::movers::Mover;
use crate::search::{Route, search};

/// The step at which a mover's swept region is laid on the grid, s (at 1.5 m/s, 7.5 cm
/// between discs of a person's 0.3 m radius: the union is the swept band).
pub const SWEEP_STEP: f64 = 0.05;

/// The grid of `map` with every mover's disc laid on it at its positions predicted at `now`
/// over `[now, now + window]` (every [`SWEEP_STEP`]), except within `keep` m of `start`.
/// `file` names the map in errors.
pub fn swept_map(
    map: &Map,
    movers: &[Mover],
    now: f64,
    window: f64,
    start: [f64; 2],
    keep: f64,
    file: &str,
) -> Result<Map, MapError> {
    let mut grid = map.grid().clone();
    let r = grid.resolution();
    let o = grid.origin();
    let steps = (window.max(0.0) / SWEEP_STEP).ceil() as usize;
    for m in movers {
        for k in 0..=steps {
            let c = m.predicted(now, now + k as f64 * SWEEP_STEP);
            let reach = m.radius + r / 2.0;
            let lo = |v: f64, o: f64| ((v - reach - o) / r).floor().max(0.0) as usize;
            let hi =
                |v: f64, o: f64, n: usize| (((v + reach - o) / r).ceil().max(0.0) as usize).min(n);
            let (i0, i1) = (lo(c[0], o[0]), hi(c[0], o[0], grid.width()));
            let (j0, j1) = (lo(c[1], o[1]), hi(c[1], o[1], grid.height()));
            for j in j0..j1 {
                for i in i0..i1 {
                    let p = grid.center(i, j);
                    let near_mover = (p[0] - c[0]).hypot(p[1] - c[1]) <= m.radius + r / 2.0;
                    let near_start = (p[0] - start[0]).hypot(p[1] - start[1]) <= keep;
                    if near_mover && !near_start {
                        grid.raise(i, j, FULL_HEIGHT);
                    }
                }
            }
        }
    }
    Map::new(grid, file)
}

/// The route from `start` to `goal` for `inflation` m of clearance on `map` with the movers'
/// swept region over `window` s from `now` laid on it ([`swept_map`], the start's `keep` m
/// left free); `None` where the region cuts every route (or the goal is in it).
#[allow(clippy::too_many_arguments)]
pub fn swept_route(
    map: &Map,
    movers: &[Mover],
    now: f64,
    window: f64,
    start: [f64; 2],
    goal: [f64; 2],
    inflation: f64,
    keep: f64,
    file: &str,
) -> Option<Route> {
    let swept = swept_map(map, movers, now, window, start, keep, file).ok()?;
    search(&swept, start, goal, inflation, file).ok()
}
