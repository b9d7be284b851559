//! Line maps, for the systems that move along a line (n_x = 1: the cart-pole, the planar
//! ballbot, the two-wheeled robot; docs/navigation.md, "Line maps").
//!
//! ```toml
//! system = "cart-pole"
//! [map]
//! line = { bounds = [0.0, 10.0], walls = [[4.0, 4.3]] }   # m along x
//! [navigation]
//! start = 1.0        # x, m: a point of a line map is one number
//! goal = 3.5         # a door to stop before: a goal short of the wall
//! ```
//!
//! A line map is a corridor along x of `width` (default [`DEFAULT_WIDTH`]) whose walls cross
//! it, each an interval `[a, b]` of x; its ends are walls too. It is built as the 2D grid of
//! that corridor (resolution `map.resolution`, default [`DEFAULT_RESOLUTION`]), so the
//! footprint, its clearance and the timing are exactly those of a 2D map: the footprint's
//! extent along x comes from the appearance (a leaning pole or body reaches past the cart or
//! the wheel), and no planar system writes footprint code. The route is the straight segment
//! from the start to the goal: on a line there is no way round, so a wall between them makes
//! the goal unreachable ([`ErrorKind::Unreachable`]), checked here before any search.

use crate::error::{ErrorKind, MapError};
use crate::grid::{FULL_HEIGHT, Grid};
use crate::map::Map;
use serde::{Deserialize, Deserializer};
use shapeplan_core::error::number as num;

/// The corridor's width when the line map gives none, m: wider than every registered planar
/// system's footprint at rest with a margin, so only the walls across it matter.
pub const DEFAULT_WIDTH: f64 = 2.0;

/// The grid's resolution of a line map without `map.resolution`, m.
pub const DEFAULT_RESOLUTION: f64 = 0.01;

/// Walls of one line map at most.
pub const MAX_WALLS: usize = 10_000;

/// The `[map] line` table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineSpec {
    /// The line's ends along x, m (walls).
    pub bounds: [f64; 2],
    /// Walls across the line, each `[a, b]` along x, m (full height).
    #[serde(default)]
    pub walls: Vec<[f64; 2]>,
    /// The corridor's width, m (default [`DEFAULT_WIDTH`]), centred on y = 0.
    pub width: Option<f64>,
}

impl LineSpec {
    /// The corridor's width, m.
    pub fn width(&self) -> f64 {
        self.width.unwrap_or(DEFAULT_WIDTH)
    }

    /// The grid of this line map: the corridor `bounds × [−width/2, width/2]` at `resolution`
    /// (m; default [`DEFAULT_RESOLUTION`]), each wall a full-height box across it.
    pub fn build(&self, resolution: Option<f64>, file: &str) -> Result<Grid, MapError> {
        let bad = |kind, field: String, reason: String| MapError::new(kind, file, field, reason);
        let [lo, hi] = self.bounds;
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(bad(
                ErrorKind::Invalid,
                "map.line.bounds".into(),
                "must be finite".into(),
            ));
        }
        if hi <= lo {
            return Err(bad(
                ErrorKind::Inconsistent,
                "map.line.bounds".into(),
                format!(
                    "the upper end {} must be above the lower {}",
                    num(hi),
                    num(lo)
                ),
            ));
        }
        let w = self.width();
        if !(w.is_finite() && w > 0.0) {
            return Err(bad(
                ErrorKind::Invalid,
                "map.line.width".into(),
                format!("{} must be a finite length > 0 (m)", num(w)),
            ));
        }
        if self.walls.len() > MAX_WALLS {
            return Err(bad(
                ErrorKind::Invalid,
                "map.line.walls".into(),
                format!("{} walls exceeds the cap of {MAX_WALLS}", self.walls.len()),
            ));
        }
        let r = resolution.unwrap_or(DEFAULT_RESOLUTION);
        if !(r.is_finite() && r > 0.0) {
            return Err(bad(
                ErrorKind::Invalid,
                "map.resolution".into(),
                format!("{} must be a finite length > 0 (m)", num(r)),
            ));
        }
        let cells = |d: f64| {
            let n = (d / r).ceil();
            if n < 1e12 { n as usize } else { usize::MAX }
        };
        let mut grid = Grid::free(
            cells(hi - lo),
            cells(w),
            r,
            [lo, -w / 2.0],
            file,
            "map.line.bounds",
        )?;
        for (k, &[a, b]) in self.walls.iter().enumerate() {
            let field = format!("map.line.walls[{k}]");
            if !(a.is_finite() && b.is_finite()) {
                return Err(bad(ErrorKind::Invalid, field, "must be finite".into()));
            }
            if b <= a {
                return Err(bad(
                    ErrorKind::Inconsistent,
                    field,
                    format!("[{}, {}]: the end must be above the start", num(a), num(b)),
                ));
            }
            // Every cell the wall touches (conservative, as the 2D shapes are rasterised).
            let s = r / 2.0;
            for i in 0..grid.width() {
                let c = grid.center(i, 0)[0];
                if c + s >= a && c - s <= b {
                    for j in 0..grid.height() {
                        grid.raise(i, j, FULL_HEIGHT);
                    }
                }
            }
        }
        Ok(grid)
    }

    /// Checks that the line from `from` to `to` (x, m; the fields `from_field`, `to_field` of
    /// `file`) crosses no wall: on a line there is no way round one. Each end is on the line
    /// and outside the walls, and `inflation` (m: the footprint's radius at rest, the margin
    /// and the map's slack) from them and the line's ends, by the clearance of `map`.
    pub fn check_leg(
        &self,
        map: &Map,
        (from_field, from): (&str, f64),
        (to_field, to): (&str, f64),
        inflation: f64,
        file: &str,
    ) -> Result<(), MapError> {
        let [lo, hi] = self.bounds;
        for (field, x) in [(from_field, from), (to_field, to)] {
            if !(x >= lo && x < hi) {
                return Err(MapError::new(
                    ErrorKind::OffMap,
                    file,
                    field,
                    format!(
                        "x = {} is off the line, which spans [{}, {}] m",
                        num(x),
                        num(lo),
                        num(hi)
                    ),
                ));
            }
            if let Some(&[a, b]) = self.walls.iter().find(|w| w[0] <= x && x <= w[1]) {
                return Err(MapError::new(
                    ErrorKind::Blocked,
                    file,
                    field,
                    format!("x = {} is inside the wall [{}, {}]", num(x), num(a), num(b)),
                ));
            }
            let c = map.field().clearance([x, 0.0]);
            if c < inflation {
                return Err(MapError::new(
                    ErrorKind::Blocked,
                    file,
                    field,
                    format!(
                        "x = {} is {:.3} m from a wall or the line's end; the footprint needs \
                         {:.3} m (its radius at rest, the margin and the map's slack)",
                        num(x),
                        c,
                        inflation
                    ),
                ));
            }
        }
        let (a, b) = (from.min(to), from.max(to));
        if let Some(&[wa, wb]) = self.walls.iter().find(|w| w[1] >= a && w[0] <= b) {
            return Err(MapError::new(
                ErrorKind::Unreachable,
                file,
                to_field,
                format!(
                    "x = {} cannot be reached from x = {}: the wall [{}, {}] is between them, \
                     and on a line there is no way round",
                    num(to),
                    num(from),
                    num(wa),
                    num(wb)
                ),
            ));
        }
        Ok(())
    }
}

/// A point of the `[navigation]` table as written: one number (x, on a line map) or `[x, y]`.
#[derive(Deserialize)]
#[serde(untagged)]
enum Written {
    Line(f64),
    Plane([f64; 2]),
}

/// Reads a point of the `[navigation]` table: `[x, y]`, or one number `x` (a line map's
/// point, at `y = 0`). Which one the map takes is checked by [`check_points`].
pub fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    match Written::deserialize(d) {
        Ok(Written::Line(x)) => Ok([x, 0.0]),
        Ok(Written::Plane(p)) => Ok(p),
        Err(_) => Err(serde::de::Error::custom(
            "a point is [x, y] (m), or one number x on a line map",
        )),
    }
}

/// Reads a list of points of the `[navigation]` table, each as [`point`] reads one.
pub fn points<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    match Vec::<Written>::deserialize(d) {
        Ok(list) => Ok(list
            .into_iter()
            .map(|w| match w {
                Written::Line(x) => [x, 0.0],
                Written::Plane(p) => p,
            })
            .collect()),
        Err(_) => Err(serde::de::Error::custom(
            "a list of points, each [x, y] (m), or each one number x on a line map",
        )),
    }
}

/// Checks that the points of a navigation file's `[navigation]` table (`doc`, the whole
/// file) are written as its map takes them: one number on a line map (`line`), `[x, y]` on
/// a 2D map. Every point is checked, the field named as written (`navigation.start`,
/// `navigation.waypoints[1]`).
pub fn check_points(doc: &toml::Table, line: bool, file: &str) -> Result<(), MapError> {
    let Some(nav) = doc.get("navigation").and_then(toml::Value::as_table) else {
        return Ok(());
    };
    let mut points: Vec<(String, &toml::Value)> = Vec::new();
    for key in ["start", "goal"] {
        if let Some(v) = nav.get(key) {
            points.push((format!("navigation.{key}"), v));
        }
    }
    if let Some(list) = nav.get("waypoints").and_then(toml::Value::as_array) {
        for (k, v) in list.iter().enumerate() {
            points.push((format!("navigation.waypoints[{k}]"), v));
        }
    }
    for (field, v) in points {
        let scalar = v.is_float() || v.is_integer();
        if line && !scalar {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                field,
                "on a line map (map.line) a point is one number, x (m)",
            ));
        }
        if !line && scalar {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                field,
                "on a 2D map a point is [x, y] (m); one number is a line map's point (map.line)",
            ));
        }
    }
    Ok(())
}
