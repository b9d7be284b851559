//! The `[map]` table of a scenario file: a ROS map, shapes, or both (docs/navigation.md).
//!
//! ```toml
//! [map]
//! bounds = [[0.0, 0.0], [8.0, 5.0]]   # lower-left and upper-right corners, m
//! resolution = 0.05                    # m per cell
//! circles = [{ center = [2.0, 2.5], radius = 0.4 }]
//! boxes = [{ min = [4.0, 0.0], max = [4.2, 3.5], height = 0.75 }]
//! polygons = [{ points = [[6.0, 4.0], [7.0, 4.0], [6.5, 5.0]] }]
//! ```
//!
//! Or `file = "room.yaml"` (a ROS map, relative to the scenario file's folder), with shapes laid
//! on it (furniture on a scanned room); `bounds` and `resolution` are then the file's. A shape
//! without `height` reaches every part of the robot; with one, parts of the robot above it
//! pass over it (a table top under a leaning body does not, a low step does). A cell is an
//! obstacle when a shape touches it (so a wall thinner than a cell is not lost between cell
//! centres): every shape lies inside its cells, which [`crate::field`] measures from.

use crate::error::{ErrorKind, MapError};
use crate::grid::{FULL_HEIGHT, Grid};
use crate::line::LineSpec;
use crate::map::Map;
use serde::Deserialize;
use shapeplan_problem::Limits;
use std::path::Path;

/// A disc obstacle.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre, m.
    pub center: [f64; 2],
    /// Radius, m.
    pub radius: f64,
    /// Height, m (none: full height).
    pub height: Option<f64>,
}

/// An axis-aligned box obstacle.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    /// Lower-left corner, m.
    pub min: [f64; 2],
    /// Upper-right corner, m.
    pub max: [f64; 2],
    /// Height, m (none: full height).
    pub height: Option<f64>,
}

/// A polygon obstacle (simple, either orientation; filled by the even-odd rule).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Polygon {
    /// Vertices, m (at least 3).
    pub points: Vec<[f64; 2]>,
    /// Height, m (none: full height).
    pub height: Option<f64>,
}

/// The `[map]` table.
#[derive(Clone, Debug, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// A ROS map's YAML file, relative to the scenario file's folder.
    pub file: Option<String>,
    /// Lower-left and upper-right corners, m (without `file`).
    pub bounds: Option<[[f64; 2]; 2]>,
    /// Cell side, m (without `file`).
    pub resolution: Option<f64>,
    /// Disc obstacles.
    #[serde(default)]
    pub circles: Vec<Circle>,
    /// Box obstacles.
    #[serde(default)]
    pub boxes: Vec<Rect>,
    /// Polygon obstacles.
    #[serde(default)]
    pub polygons: Vec<Polygon>,
    /// A line map, for a system that moves along a line ([`crate::line`]): walls along x,
    /// with no other field but `resolution`.
    pub line: Option<LineSpec>,
}

/// Distance from `p` to the segment `a b`.
fn segment_distance(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((a[0] + t * dx - p[0]).powi(2) + (a[1] + t * dy - p[1]).powi(2)).sqrt()
}

/// Whether `p` is inside the polygon `v` (even-odd rule).
pub fn inside_polygon(v: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let mut j = v.len() - 1;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

impl MapSpec {
    /// The map of this table ([`MapSpec::build`] and [`Map::new`]; a line map knows its
    /// line, [`Map::line`]).
    pub fn map(&self, file: &str, base: &Path, limits: &Limits) -> Result<Map, MapError> {
        let map = Map::new(self.build(file, base, limits)?, file)?;
        Ok(map.on_line(self.line.clone()))
    }

    /// The grid of this table; `file` names the scenario file in errors and `base` is its
    /// folder (for `file = ...`, a ROS map read under `limits`' input caps).
    pub fn build(&self, file: &str, base: &Path, limits: &Limits) -> Result<Grid, MapError> {
        let bad = |kind, field: String, reason: String| MapError::new(kind, file, field, reason);
        let finite = |field: String, v: &[f64]| -> Result<(), MapError> {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(bad(ErrorKind::Invalid, field, "must be finite".into()))
            }
        };
        if let Some(line) = &self.line {
            let other = [
                (self.file.is_some(), "map.file"),
                (self.bounds.is_some(), "map.bounds"),
                (!self.circles.is_empty(), "map.circles"),
                (!self.boxes.is_empty(), "map.boxes"),
                (!self.polygons.is_empty(), "map.polygons"),
            ];
            if let Some((_, field)) = other.iter().find(|(given, _)| *given) {
                return Err(bad(
                    ErrorKind::Inconsistent,
                    (*field).into(),
                    "is a 2D map's; a line map (map.line) has only walls along x".into(),
                ));
            }
            return line.build(self.resolution, file);
        }
        let mut grid = match (&self.file, self.bounds, self.resolution) {
            (Some(yaml), None, None) => crate::ros::load(&base.join(yaml), limits)?,
            (Some(_), b, r) => {
                let field = if b.is_some() {
                    "map.bounds"
                } else {
                    "map.resolution"
                };
                let _ = r;
                return Err(bad(
                    ErrorKind::Inconsistent,
                    field.into(),
                    "is the map file's own; give either map.file or map.bounds and map.resolution"
                        .into(),
                ));
            }
            (None, None, _) => {
                return Err(bad(
                    ErrorKind::Missing,
                    "map.bounds".into(),
                    "is required without map.file".into(),
                ));
            }
            (None, Some(_), None) => {
                return Err(bad(
                    ErrorKind::Missing,
                    "map.resolution".into(),
                    "is required without map.file".into(),
                ));
            }
            (None, Some([lo, hi]), Some(r)) => {
                finite("map.bounds".into(), &[lo[0], lo[1], hi[0], hi[1]])?;
                if !(hi[0] > lo[0] && hi[1] > lo[1]) {
                    return Err(bad(
                        ErrorKind::Inconsistent,
                        "map.bounds".into(),
                        format!(
                            "the upper-right corner {hi:?} must be above and right of the lower-left {lo:?}"
                        ),
                    ));
                }
                if !(r.is_finite() && r > 0.0) {
                    return Err(bad(
                        ErrorKind::Invalid,
                        "map.resolution".into(),
                        format!("{r} must be a finite length > 0 (m)"),
                    ));
                }
                let cells = |d: f64| {
                    let n = (d / r).ceil();
                    if n < 1e12 { n as usize } else { usize::MAX }
                };
                Grid::free(
                    cells(hi[0] - lo[0]),
                    cells(hi[1] - lo[1]),
                    r,
                    lo,
                    file,
                    "map.bounds",
                )
                .map_err(|mut e| {
                    if e.field == "resolution" {
                        e.field = "map.resolution".into();
                    }
                    e
                })?
            }
        };
        let height = |field: String, h: Option<f64>| -> Result<f32, MapError> {
            match h {
                None => Ok(FULL_HEIGHT),
                Some(h) if h.is_finite() && h > 0.0 => Ok(h as f32),
                Some(h) => Err(bad(
                    ErrorKind::Invalid,
                    field,
                    format!("{h} must be a finite height > 0 (m)"),
                )),
            }
        };
        // Each shape's height, bounding box and test of whether it touches the cell of centre
        // `c` and half side `s`; only the cells of its box are tested (a shape costs its own
        // area, not the map's).
        type Touches<'a> = Box<dyn Fn([f64; 2], f64) -> bool + 'a>;
        let mut shapes: Vec<(f32, [[f64; 2]; 2], Touches<'_>)> = Vec::new();
        for (k, c) in self.circles.iter().enumerate() {
            let f = |n: &str| format!("map.circles[{k}].{n}");
            finite(f("center"), &c.center)?;
            if !(c.radius.is_finite() && c.radius > 0.0) {
                return Err(bad(
                    ErrorKind::Invalid,
                    f("radius"),
                    format!("{} must be a finite length > 0 (m)", c.radius),
                ));
            }
            let (o, r2) = (c.center, c.radius * c.radius);
            shapes.push((
                height(f("height"), c.height)?,
                [
                    [o[0] - c.radius, o[1] - c.radius],
                    [o[0] + c.radius, o[1] + c.radius],
                ],
                Box::new(move |c, s| {
                    let dx = ((c[0] - o[0]).abs() - s).max(0.0);
                    let dy = ((c[1] - o[1]).abs() - s).max(0.0);
                    dx * dx + dy * dy <= r2
                }),
            ));
        }
        for (k, b) in self.boxes.iter().enumerate() {
            let f = |n: &str| format!("map.boxes[{k}].{n}");
            finite(f("min"), &b.min)?;
            finite(f("max"), &b.max)?;
            if !(b.max[0] > b.min[0] && b.max[1] > b.min[1]) {
                return Err(bad(
                    ErrorKind::Inconsistent,
                    f("max"),
                    format!("{:?} must be above and right of min {:?}", b.max, b.min),
                ));
            }
            let (lo, hi) = (b.min, b.max);
            shapes.push((
                height(f("height"), b.height)?,
                [lo, hi],
                Box::new(move |c, s| {
                    c[0] + s >= lo[0] && c[0] - s <= hi[0] && c[1] + s >= lo[1] && c[1] - s <= hi[1]
                }),
            ));
        }
        for (k, poly) in self.polygons.iter().enumerate() {
            let f = |n: &str| format!("map.polygons[{k}].{n}");
            if poly.points.len() < 3 {
                return Err(bad(
                    ErrorKind::Invalid,
                    f("points"),
                    format!("{} points; a polygon needs at least 3", poly.points.len()),
                ));
            }
            finite(f("points"), &poly.points.concat())?;
            let v = poly.points.as_slice();
            let bbox = v.iter().fold(
                [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]],
                |[lo, hi], p| {
                    [
                        [lo[0].min(p[0]), lo[1].min(p[1])],
                        [hi[0].max(p[0]), hi[1].max(p[1])],
                    ]
                },
            );
            shapes.push((
                height(f("height"), poly.height)?,
                bbox,
                Box::new(move |c, s| {
                    // Inside, or an edge within the cell's circumscribed circle (conservative).
                    inside_polygon(v, c)
                        || (0..v.len()).any(|i| {
                            segment_distance(v[i], v[(i + 1) % v.len()], c)
                                <= s * std::f64::consts::SQRT_2
                        })
                }),
            ));
        }
        let s = grid.resolution() / 2.0;
        let (o, r) = (grid.origin(), grid.resolution());
        // The cells whose centres are within a cell of `[a, b]` along one axis of `n` cells.
        let span = |a: f64, b: f64, o: f64, n: usize| {
            let lo = ((a - o) / r - 1.0).floor().max(0.0);
            let hi = ((b - o) / r + 1.0).ceil().min(n as f64);
            if hi <= lo {
                0..0
            } else {
                lo as usize..hi as usize
            }
        };
        for (h, [lo, hi], touches) in &shapes {
            for j in span(lo[1], hi[1], o[1], grid.height()) {
                for i in span(lo[0], hi[0], o[0], grid.width()) {
                    if touches(grid.center(i, j), s) {
                        grid.raise(i, j, *h);
                    }
                }
            }
        }
        Ok(grid)
    }
}
