//! The desired trajectory as the user describes it ([`TrajectorySpec`]: a kind and its
//! numbers), built into a [`Trajectory`] by [`TrajectorySpec::build`]. Keeping the description
//! (not only the built curve) is what lets `sweep` change a duration or a distance as a typed
//! field.

use crate::error::SpecError;
use nalgebra::Vector2;
use shapeplan_trajectory::{Segment, Trajectory};

/// A desired trajectory, by `kind`. Positions are `[x]` or `[x, y]` in metres (checked by
/// [`TrajectorySpec::build`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum TrajectorySpec {
    /// Rest-to-rest nonic line from `from` (default origin) to `to` in `duration` s.
    Line {
        /// Start, default `[0, 0]`.
        from: Option<Vec<f64>>,
        /// End.
        to: Vec<f64>,
        /// Duration, s.
        duration: f64,
        /// Time offset, s (the trajectory starts with a hold this long).
        offset: Option<f64>,
    },
    /// Bézier curve (Eq. 37) of degree `points.len() − 1 ≥ 10`.
    Bezier {
        /// Control points.
        points: Vec<Vec<f64>>,
        /// Duration `t_f`, s.
        duration: f64,
        /// Time offset, s.
        offset: Option<f64>,
    },
    /// The paper's degree-43 curve, `t_f = 10 s`.
    Bezier43 {
        /// Time offset, s.
        offset: Option<f64>,
    },
    /// Standing still.
    Hold {
        /// Where, default `[0, 0]`.
        at: Option<Vec<f64>>,
        /// Duration, s.
        duration: f64,
        /// Time offset, s.
        offset: Option<f64>,
    },
    /// Segments joined with C⁴ continuity (checked).
    Sequence {
        /// The segments, in order.
        segments: Vec<SegmentSpec>,
        /// Time offset, s.
        offset: Option<f64>,
    },
}

/// One segment of a sequence. A segment's start defaults to the previous segment's end.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum SegmentSpec {
    /// Rest-to-rest nonic.
    Line {
        /// Start (default: where the previous segment ends, or the origin).
        from: Option<Vec<f64>>,
        /// End.
        to: Vec<f64>,
        /// Duration, s.
        duration: f64,
    },
    /// Bézier curve of degree ≥ 10.
    Bezier {
        /// Control points.
        points: Vec<Vec<f64>>,
        /// Duration, s.
        duration: f64,
    },
    /// Standing still.
    Hold {
        /// Where (default: where the previous segment ends).
        at: Option<Vec<f64>>,
        /// Duration, s.
        duration: f64,
    },
}

impl Default for TrajectorySpec {
    /// Table II's problem: 2 m along x in 5 s, nonic, rest to rest.
    fn default() -> Self {
        TrajectorySpec::Line {
            from: None,
            to: vec![2.0, 0.0],
            duration: 5.0,
            offset: None,
        }
    }
}

/// `[x]` or `[x, y]` metres, finite.
pub fn point_xy(field: &str, v: &[f64]) -> Result<Vector2<f64>, SpecError> {
    let bad = |reason: String| SpecError::new(field, reason);
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(bad(format!("{x} is not a finite number")));
    }
    match v {
        [x] => Ok(Vector2::new(*x, 0.0)),
        [x, y] => Ok(Vector2::new(*x, *y)),
        _ => Err(bad(format!(
            "expected [x] or [x, y] (metres), got {} values",
            v.len()
        ))),
    }
}

impl TrajectorySpec {
    /// The kind's name as scenario files write it (`line`, `bezier43`, …).
    pub fn kind(&self) -> &'static str {
        match self {
            TrajectorySpec::Line { .. } => "line",
            TrajectorySpec::Bezier { .. } => "bezier",
            TrajectorySpec::Bezier43 { .. } => "bezier43",
            TrajectorySpec::Hold { .. } => "hold",
            TrajectorySpec::Sequence { .. } => "sequence",
        }
    }

    /// The duration the kind takes as a setting (`line`, `bezier`, `hold`), else `None`.
    pub fn duration_setting(&self) -> Option<f64> {
        match self {
            TrajectorySpec::Line { duration, .. }
            | TrajectorySpec::Bezier { duration, .. }
            | TrajectorySpec::Hold { duration, .. } => Some(*duration),
            TrajectorySpec::Bezier43 { .. } | TrajectorySpec::Sequence { .. } => None,
        }
    }

    /// Sets the duration of a `line`, `bezier` or `hold`; other kinds have none to set.
    pub fn set_duration(&mut self, d: f64) -> Result<(), SpecError> {
        match self {
            TrajectorySpec::Line { duration, .. }
            | TrajectorySpec::Bezier { duration, .. }
            | TrajectorySpec::Hold { duration, .. } => {
                *duration = d;
                Ok(())
            }
            other => Err(SpecError::new(
                "duration",
                format!("a `{}` trajectory has no duration to set", other.kind()),
            )),
        }
    }

    /// Builds the trajectory, a Bézier curve's points within `limits`. Errors name the field
    /// (`trajectory.to`, `trajectory.segments[1]`, …) and say what is allowed.
    pub fn build(&self, limits: &crate::limits::Limits) -> Result<Trajectory, SpecError> {
        let at = |e: shapeplan_trajectory::TrajectoryError| SpecError::new("trajectory", e);
        let point = |field: &str, v: &[f64]| point_xy(&format!("trajectory.{field}"), v);
        let points = |v: &[Vec<f64>]| -> Result<Vec<Vector2<f64>>, SpecError> {
            // The cap first: a curve's cost grows with the square of its points.
            limits
                .check_bezier_points("trajectory.points", v.len())
                .map_err(|e| {
                    SpecError::new(
                        "trajectory.points",
                        e.to_string().replacen("trajectory.points: ", "", 1),
                    )
                })?;
            v.iter()
                .enumerate()
                .map(|(i, p)| point(&format!("points[{i}]"), p))
                .collect()
        };
        let (traj, offset) = match self {
            TrajectorySpec::Line {
                from,
                to,
                duration,
                offset,
            } => {
                let from = match from {
                    Some(f) => point("from", f)?,
                    None => Vector2::zeros(),
                };
                (
                    Trajectory::line(from, point("to", to)?, *duration).map_err(at)?,
                    offset,
                )
            }
            TrajectorySpec::Bezier {
                points: p,
                duration,
                offset,
            } => (
                Trajectory::bezier(points(p)?, *duration).map_err(at)?,
                offset,
            ),
            TrajectorySpec::Bezier43 { offset } => (Trajectory::bezier43(), offset),
            TrajectorySpec::Hold {
                at: a,
                duration,
                offset,
            } => {
                let a = match a {
                    Some(a) => point("at", a)?,
                    None => Vector2::zeros(),
                };
                (Trajectory::hold(a, *duration).map_err(at)?, offset)
            }
            TrajectorySpec::Sequence { segments, offset } => {
                if segments.is_empty() {
                    return Err(SpecError::new(
                        "trajectory.segments",
                        "a sequence needs at least one segment",
                    ));
                }
                let mut end = Vector2::zeros();
                let mut segs = Vec::with_capacity(segments.len());
                for (i, s) in segments.iter().enumerate() {
                    let field = |f: &str| format!("segments[{i}].{f}");
                    let seg = match s {
                        SegmentSpec::Line { from, to, duration } => {
                            let from = match from {
                                Some(f) => point(&field("from"), f)?,
                                None => end,
                            };
                            Segment::nonic(from, point(&field("to"), to)?, *duration)
                        }
                        SegmentSpec::Bezier {
                            points: p,
                            duration,
                        } => Segment::bezier(points(p)?, *duration),
                        SegmentSpec::Hold { at: a, duration } => {
                            let a = match a {
                                Some(a) => point(&field("at"), a)?,
                                None => end,
                            };
                            Segment::hold(a, *duration)
                        }
                    }
                    .map_err(|e| SpecError::new(format!("trajectory.segments[{i}]"), e))?;
                    end = seg.eval(seg.duration()).d[0];
                    segs.push(seg);
                }
                (Trajectory::sequence(segs).map_err(at)?, offset)
            }
        };
        match offset {
            Some(o) => traj.with_offset(*o).map_err(at),
            None => Ok(traj),
        }
    }
}
