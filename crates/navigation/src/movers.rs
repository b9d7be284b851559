//! Moving obstacles (issue 25 item 5; docs/navigation.md, "Moving obstacles"): discs that move
//! on the floor, a person crossing a corridor. A navigation file lists them as `[[movers]]`:
//!
//! ```toml
//! [[movers]]
//! name = "person"                            # optional, for reports
//! radius = 0.3                               # m
//! path = [[0.0, 6.0, -0.5], [4.0, 6.0, 3.5]] # [t (s), x (m), y (m)], times increasing
//!
//! [[movers]]
//! radius = 0.25
//! start = [2.0, 3.0]                         # or a start (m) at t = 0 ...
//! velocity = [0.5, 0.0]                      # ... moving at a constant velocity (m/s)
//! ```
//!
//! A path is piecewise linear between its timed points and held at its ends (the mover stands
//! before its first time and after its last). A mover is as tall as any part of the robot
//! (a person), so every capsule of the footprint is measured against it.
//!
//! ```
//! use shapeplan_navigation::movers::{MoverSpec, movers};
//! let spec = MoverSpec {
//!     name: None,
//!     radius: 0.3,
//!     path: Some(vec![[1.0, 0.0, 0.0], [3.0, 2.0, 0.0]]),
//!     start: None,
//!     velocity: None,
//! };
//! let m = &movers(&[spec], "room.toml")?[0];
//! assert_eq!(m.position(0.0), [0.0, 0.0]); // held before its first time
//! assert_eq!(m.position(2.0), [1.0, 0.0]);
//! assert_eq!(m.velocity(2.0), [1.0, 0.0]);
//! assert_eq!(m.position(9.0), [2.0, 0.0]); // and after its last
//! # Ok::<(), shapeplan_navigation::MapError>(())
//! ```

use crate::error::{ErrorKind, MapError};
use crate::footprint::Capsule;
use serde::Deserialize;
use shapeplan_core::error::number as num;

/// Movers of one navigation file at most.
pub const MAX_MOVERS: usize = 64;
/// Timed points of one mover's path at most.
pub const MAX_PATH_POINTS: usize = 1024;
/// The largest radius of a mover, m (a disc larger than this is a static obstacle).
pub const MAX_RADIUS: f64 = 10.0;

/// One `[[movers]]` table as written: a radius and either a timed `path` or a `start` with a
/// `velocity`. Checked by [`movers`].
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoverSpec {
    /// A name for reports (default `movers[i]`).
    #[serde(default)]
    pub name: Option<String>,
    /// The disc's radius, m (finite, ≥ 0).
    pub radius: f64,
    /// Timed points `[t, x, y]` (s, m, m), times strictly increasing.
    #[serde(default)]
    pub path: Option<Vec<[f64; 3]>>,
    /// Where it is at `t = 0`, m (with `velocity`).
    #[serde(default)]
    pub start: Option<[f64; 2]>,
    /// Its constant velocity, m/s (with `start`).
    #[serde(default)]
    pub velocity: Option<[f64; 2]>,
}

/// How a mover moves, checked.
#[derive(Clone, Debug, PartialEq)]
enum Motion {
    /// Piecewise linear through timed points (at least one), held at the ends.
    Path(Vec<[f64; 3]>),
    /// `start + velocity · t` for every `t`.
    Constant([f64; 2], [f64; 2]),
}

/// A moving disc, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Mover {
    /// Its name in reports.
    pub name: String,
    /// Its radius, m.
    pub radius: f64,
    motion: Motion,
}

impl Mover {
    /// A mover at `start` (m) moving at `velocity` (m/s) forever, of `radius` m; for programs
    /// (the Monte Carlo of crossings). Not checked: give finite values.
    pub fn constant(
        name: impl Into<String>,
        radius: f64,
        start: [f64; 2],
        velocity: [f64; 2],
    ) -> Self {
        Self {
            name: name.into(),
            radius,
            motion: Motion::Constant(start, velocity),
        }
    }

    /// A mover along timed points `[t, x, y]` (at least one, times increasing), held at the
    /// ends, of `radius` m; for programs. Not checked: give finite values (`None` without points).
    pub fn path(name: impl Into<String>, radius: f64, points: Vec<[f64; 3]>) -> Option<Self> {
        let ok = !points.is_empty() && points.windows(2).all(|w| w[1][0] > w[0][0]);
        ok.then(|| Self {
            name: name.into(),
            radius,
            motion: Motion::Path(points),
        })
    }

    /// Where its centre is at time `t` (s), m.
    pub fn position(&self, t: f64) -> [f64; 2] {
        match &self.motion {
            Motion::Constant(p, v) => [p[0] + v[0] * t, p[1] + v[1] * t],
            Motion::Path(pts) => {
                let first = pts[0];
                let last = pts[pts.len() - 1];
                if t <= first[0] {
                    return [first[1], first[2]];
                }
                if t >= last[0] {
                    return [last[1], last[2]];
                }
                let k = pts.partition_point(|p| p[0] <= t).max(1) - 1;
                let (a, b) = (pts[k], pts[k + 1]);
                let f = (t - a[0]) / (b[0] - a[0]);
                [a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])]
            }
        }
    }

    /// Its velocity at time `t` (s), m/s (on a path: the segment's after `t`; zero where held).
    pub fn velocity(&self, t: f64) -> [f64; 2] {
        match &self.motion {
            Motion::Constant(_, v) => *v,
            Motion::Path(pts) => {
                if t < pts[0][0] || t >= pts[pts.len() - 1][0] {
                    return [0.0, 0.0];
                }
                let k = pts.partition_point(|p| p[0] <= t).max(1) - 1;
                let (a, b) = (pts[k], pts[k + 1]);
                let dt = b[0] - a[0];
                [(b[1] - a[1]) / dt, (b[2] - a[2]) / dt]
            }
        }
    }

    /// Where it will be at `t` as predicted at `now` from its position and velocity then
    /// (constant velocity; docs/navigation.md, "Prediction"), m.
    pub fn predicted(&self, now: f64, t: f64) -> [f64; 2] {
        let (p, v) = (self.position(now), self.velocity(now));
        let dt = t - now;
        [p[0] + v[0] * dt, p[1] + v[1] * dt]
    }
}

/// The clearance of `footprint` to a disc of `radius` m centred at `center`, m (negative: they
/// overlap): the least over its capsules of the centre's distance to the segment, less both
/// radii.
pub fn clearance_to(footprint: &[Capsule], center: [f64; 2], radius: f64) -> f64 {
    footprint
        .iter()
        .map(|c| segment_distance(c.a, c.b, center) - c.radius - radius)
        .fold(f64::INFINITY, f64::min)
}

/// The clearance of `footprint` to every mover at time `t` (where they are), m; infinite
/// without movers.
pub fn clearance_at(footprint: &[Capsule], movers: &[Mover], t: f64) -> f64 {
    movers
        .iter()
        .map(|m| clearance_to(footprint, m.position(t), m.radius))
        .fold(f64::INFINITY, f64::min)
}

/// The distance of `p` to the segment `a b`, m.
pub fn segment_distance(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - s * dx).hypot(p[1] - a[1] - s * dy)
}

/// The movers of a navigation file, checked: every number finite, a radius in
/// `[0, MAX_RADIUS]`, a path of 1 to [`MAX_PATH_POINTS`] points with strictly increasing
/// times, or a start with a velocity (not both, not neither); at most [`MAX_MOVERS`]. Errors
/// name the field (`movers[1].path[2]`) of `file`.
pub fn movers(specs: &[MoverSpec], file: &str) -> Result<Vec<Mover>, MapError> {
    if specs.len() > MAX_MOVERS {
        return Err(MapError::new(
            ErrorKind::Invalid,
            file,
            "movers",
            format!("{} movers; at most {MAX_MOVERS} are simulated", specs.len()),
        ));
    }
    specs
        .iter()
        .enumerate()
        .map(|(i, s)| mover(i, s, file))
        .collect()
}

fn mover(i: usize, s: &MoverSpec, file: &str) -> Result<Mover, MapError> {
    let field = |f: &str| format!("movers[{i}].{f}");
    let invalid = |f: String, reason: String| MapError::new(ErrorKind::Invalid, file, f, reason);
    if !(s.radius.is_finite() && (0.0..=MAX_RADIUS).contains(&s.radius)) {
        return Err(invalid(
            field("radius"),
            format!(
                "{} must be a finite length in [0, {MAX_RADIUS}] m",
                num(s.radius)
            ),
        ));
    }
    let finite2 = |f: &str, v: [f64; 2]| -> Result<(), MapError> {
        match v.iter().find(|x| !x.is_finite()) {
            Some(x) => Err(invalid(field(f), format!("{} is not finite", num(*x)))),
            None => Ok(()),
        }
    };
    let motion = match (&s.path, s.start, s.velocity) {
        (Some(pts), None, None) => {
            if pts.is_empty() {
                return Err(MapError::new(
                    ErrorKind::Missing,
                    file,
                    field("path"),
                    "give at least one point [t, x, y]",
                ));
            }
            if pts.len() > MAX_PATH_POINTS {
                return Err(invalid(
                    field("path"),
                    format!("{} points; at most {MAX_PATH_POINTS}", pts.len()),
                ));
            }
            for (j, p) in pts.iter().enumerate() {
                if let Some(x) = p.iter().find(|x| !x.is_finite()) {
                    return Err(invalid(
                        field(&format!("path[{j}]")),
                        format!("{} is not finite", num(*x)),
                    ));
                }
                if j > 0 && p[0] <= pts[j - 1][0] {
                    return Err(MapError::new(
                        ErrorKind::Inconsistent,
                        file,
                        field(&format!("path[{j}]")),
                        format!(
                            "time {} s is not after the previous point's {} s (times must increase)",
                            num(p[0]),
                            num(pts[j - 1][0])
                        ),
                    ));
                }
            }
            Motion::Path(pts.clone())
        }
        (None, Some(p), Some(v)) => {
            finite2("start", p)?;
            finite2("velocity", v)?;
            Motion::Constant(p, v)
        }
        (None, Some(_), None) => {
            return Err(MapError::new(
                ErrorKind::Missing,
                file,
                field("velocity"),
                "a start needs a velocity [vx, vy] (m/s)",
            ));
        }
        (None, None, Some(_)) => {
            return Err(MapError::new(
                ErrorKind::Missing,
                file,
                field("start"),
                "a velocity needs a start [x, y] (m)",
            ));
        }
        (None, None, None) => {
            return Err(MapError::new(
                ErrorKind::Missing,
                file,
                field("path"),
                "give a path [[t, x, y], ...] or a start and a velocity",
            ));
        }
        (Some(_), _, _) => {
            return Err(MapError::new(
                ErrorKind::Inconsistent,
                file,
                field("path"),
                "give a path or a start and a velocity, not both",
            ));
        }
    };
    Ok(Mover {
        name: s.name.clone().unwrap_or_else(|| format!("movers[{i}]")),
        radius: s.radius,
        motion,
    })
}
