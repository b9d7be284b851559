//! Scenario files: one TOML schema for `shapeplan plan`, `collocate` and `simulate`.
//!
//! A scenario names the system (and preset and parameter overrides), the desired trajectory
//! (any kind the trajectory crate has, sequences included), contribution ratios, constrained
//! shapes with their profiles, solver settings and outputs. The schema is documented in
//! `docs/scenarios.md`; the files under `examples/scenarios/` are loaded by the tests.
//!
//! Every error names the file, the line and column, the field and what is allowed; unknown
//! fields are errors, never ignored. Parsing never panics (a `cargo fuzz` target under `fuzz/`
//! and a property test feed it arbitrary text).
//!
//! ```
//! use shapeplan_scenario::Scenario;
//!
//! let text = r#"
//! system = "ballbot"
//! preset = "ijrr2014"
//!
//! [trajectory]
//! kind = "line"
//! to = [2.0, 0.0]
//! duration = 5.0
//!
//! [planner]
//! dt = 0.01
//! "#;
//! let s = Scenario::parse("table2.toml", text).unwrap();
//! assert_eq!(s.system(), Some("ballbot"));
//! let desired = s.desired().unwrap();
//! assert_eq!(desired.duration(), 5.0);
//! let request = s.request(&["phi_x", "phi_y"], desired.duration()).unwrap();
//! assert_eq!(request.dt(), 0.01);
//!
//! // A typo is an error naming file, line and field, with what is allowed.
//! let bad = Scenario::parse("bad.toml", "sytem = \"ballbot\"\n").unwrap_err();
//! let msg = bad.to_string();
//! assert!(msg.starts_with("bad.toml:1:1:"), "{msg}");
//! assert!(msg.contains("sytem") && msg.contains("system"), "{msg}");
//! ```

use nalgebra::Vector2;
use serde::Deserialize;
use shapeplan_collocation::Transcription;
use shapeplan_core::Contributions;
use shapeplan_planner::{Method, Objective, Request, ShapeConstraint};
use shapeplan_trajectory::{Segment, Trajectory, TrajectoryError};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use thiserror::Error;
use toml::Spanned;

/// What is wrong with a scenario file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// An error at a place in the file.
    #[error("{file}:{line}:{column}: {field}: {reason}")]
    At {
        /// File name as given.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The field (dotted path where known).
        field: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// An error about the file as a whole (unreadable, or no place known).
    #[error("{file}: {reason}")]
    File {
        /// File name as given.
        file: String,
        /// What is wrong.
        reason: String,
    },
}

/// A parsed scenario file, keeping its text so later (semantic) errors can point into it.
#[derive(Debug, Clone)]
pub struct Scenario {
    file: String,
    text: String,
    /// The parsed contents.
    pub spec: Spec,
}

/// The file's contents. Every field is optional; what is missing takes the command's default.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// System name (`shapeplan systems`). Default `ballbot`.
    pub system: Option<Spanned<String>>,
    /// Parameter preset. Default: the system's own.
    pub preset: Option<Spanned<String>>,
    /// Parameter overrides, `[set]` / `m_b = 60.0`.
    #[serde(default)]
    pub set: BTreeMap<String, Spanned<f64>>,
    /// The desired position trajectory. Default: Table II's 2 m line along x in 5 s.
    pub trajectory: Option<Spanned<TrajectorySpec>>,
    /// Contribution ratios by shape set, `[contributions]` / `body = 1.0`. Default body only.
    pub contributions: Option<Spanned<BTreeMap<String, f64>>>,
    /// Constrained shapes (Sec. IV-C), `[[constrain]]` tables.
    #[serde(default)]
    pub constrain: Vec<Spanned<ConstraintSpec>>,
    /// Shape-planner settings.
    #[serde(default)]
    pub planner: PlannerSpec,
    /// Direct-collocation settings (`shapeplan collocate --scenario FILE`).
    #[serde(default)]
    pub collocation: CollocationSpec,
    /// Closed-loop simulation settings (`shapeplan simulate --scenario FILE`).
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// Outputs.
    #[serde(default)]
    pub output: OutputSpec,
}

/// A desired trajectory, by `kind`. Positions are `[x]` or `[x, y]` in metres.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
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
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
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

/// A constrained shape: `shape` (a shape coordinate's name) follows `profile`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Shape coordinate name, e.g. `alpha_ly`.
    pub shape: String,
    /// The profile, in degrees, e.g. `{ kind = "pulse", deg = -90, start = 1, rise = 2,
    /// hold = 2, fall = 2 }`.
    pub profile: ShapeProfile,
}

/// A shape profile in degrees: smooth (nonic) steps, C⁴ everywhere.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ShapeProfile {
    /// Held at `deg` throughout.
    Hold {
        /// Angle, degrees.
        deg: f64,
    },
    /// From 0 to `deg`, starting at `start` s over `rise` s, then held.
    Ramp {
        /// Final angle, degrees.
        deg: f64,
        /// Start time, s.
        start: f64,
        /// Rise time, s.
        rise: f64,
    },
    /// From 0 to `deg` and back: start, rise, hold and fall times in s.
    Pulse {
        /// Peak angle, degrees.
        deg: f64,
        /// Start time, s.
        start: f64,
        /// Rise time, s.
        rise: f64,
        /// Time held at `deg`, s.
        hold: f64,
        /// Fall time, s.
        fall: f64,
    },
    /// Through a list of `[time_s, deg]` goals, rest at each, by nonic steps (e.g. arm waving).
    Goals {
        /// `[t, deg]` pairs, times increasing from ≥ 0.
        goals: Vec<[f64; 2]>,
    },
}

/// Shape-planner settings (`[planner]`); missing ones take `Request::default()`'s values.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    /// Sampling step, s (must divide the duration). Default 0.01.
    pub dt: Option<f64>,
    /// `position` (default) or `acceleration`.
    pub objective: Option<ObjectiveSpec>,
    /// `lm` (default), `nelder-mead` or `k0`.
    pub method: Option<MethodSpec>,
    /// Iteration limit. Default 100.
    pub max_iters: Option<u64>,
    /// Relative J decrease at which LM stops. Default 1e-10.
    pub j_tolerance: Option<f64>,
    /// Relative step at which LM stops. Default 1e-10.
    pub step_tolerance: Option<f64>,
    /// Plan even if the initial plan leaves the linear region. Default false.
    pub allow_nonlinear: Option<bool>,
}

/// The planner objective by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveSpec {
    /// Σ‖q_x^p − q_x^d‖².
    Position,
    /// Eq. 33.
    Acceleration,
}

/// The planner method by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodSpec {
    /// Levenberg–Marquardt.
    Lm,
    /// Nelder–Mead.
    NelderMead,
    /// K⁰, no optimisation.
    K0,
}

/// Direct-collocation settings (`[collocation]`); missing ones take the baseline's defaults
/// (`shapeplan_collocation::Settings::default()`: 101 points, trapezoidal, ε = 1e-4, |φ| ≤ 30°).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollocationSpec {
    /// Collocation points on `[0, T]`.
    pub points: Option<usize>,
    /// `trapezoidal` or `hermite-simpson` (the collocation crate's own names, its `serde`
    /// feature).
    pub transcription: Option<Transcription>,
    /// Input weight ε of the objective.
    pub epsilon: Option<f64>,
    /// Bound on the body lean, degrees.
    pub lean_limit_deg: Option<f64>,
    /// Bound on every input (N·m, or N for the cart).
    pub torque_limit: Option<f64>,
    /// Require rest at the end of the path.
    pub rest_at_end: Option<bool>,
    /// SQP iteration limit.
    pub max_iters: Option<usize>,
    /// Initial guess: `zeros` (as in the paper) or `plan` (the shape planner's plan).
    pub init: Option<InitSpec>,
}

/// The collocation's initial guess by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitSpec {
    /// All states and inputs zero.
    Zeros,
    /// The shape planner's plan.
    Plan,
}

/// Closed-loop simulation settings (`[simulation]`); missing ones take the simulator's
/// defaults (ideal plant, 500 Hz control, 2 kHz integration, outer loop on).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Plant/model mismatch, relative (e.g. `{ mass = 0.1, com = -0.1 }`).
    pub mismatch: Option<MismatchSpec>,
    /// A push on the body.
    pub push: Option<PushSpec>,
    /// Ball friction (CMU values) on. Default false.
    pub friction: Option<bool>,
    /// Seeded sensor noise.
    pub noise: Option<NoiseSpec>,
    /// Initial world-position offset `[x]` or `[x, y]`, m.
    pub offset: Option<Vec<f64>>,
    /// Replay the plan without the outer position loop. Default false.
    pub open_loop: Option<bool>,
    /// Control rate, Hz. Default 500.
    pub control_hz: Option<f64>,
    /// Integration rate, Hz (a multiple of the control rate). Default 2000.
    pub integration_hz: Option<f64>,
}

/// Relative plant/model mismatch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MismatchSpec {
    /// Relative body-mass error. Default 0.
    #[serde(default)]
    pub mass: f64,
    /// Relative centre-of-mass-height error. Default 0.
    #[serde(default)]
    pub com: f64,
}

/// An external push on the body.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushSpec {
    /// Force `[fx, fy]`, N.
    pub force: [f64; 2],
    /// Start, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
}

/// Seeded sensor noise.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Random seed.
    pub seed: u64,
    /// Standard deviation of the angle measurements, degrees. Default 0.05.
    #[serde(default = "default_angle_noise")]
    pub angle_deg: f64,
    /// Standard deviation of the rate measurements, degrees/s. Default 0.5.
    #[serde(default = "default_rate_noise")]
    pub rate_deg_s: f64,
}

fn default_angle_noise() -> f64 {
    0.05
}

fn default_rate_noise() -> f64 {
    0.5
}

/// Outputs (`[output]`).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Folder for CSV, JSON (and SVG with `plot`).
    pub dir: Option<PathBuf>,
    /// Write SVG figures. Default false.
    pub plot: Option<bool>,
}

/// 1-based line and column of byte `offset` in `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    // Spans from toml are on char boundaries; stay safe if one is not.
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The key written at the start of the line containing `offset` (`a` in `a = 1`), if any.
fn key_on_line(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let start = text.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let line = text.get(start..)?.lines().next()?;
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    (!key.is_empty() && !key.starts_with('[') && !key.starts_with('#')).then(|| key.to_string())
}

impl Scenario {
    /// Reads and parses a file.
    pub fn read(path: &Path) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::File {
            file: file.clone(),
            reason: format!("cannot read: {e}"),
        })?;
        Self::parse(&file, &text)
    }

    /// Parses `text` (named `file` in errors). Syntax, unknown fields, wrong types and numbers
    /// that are not finite are errors here; what needs a system (names, parameters, ratios)
    /// is checked where the system is known.
    pub fn parse(file: &str, text: &str) -> Result<Self, ScenarioError> {
        let spec: Spec = toml::from_str(text).map_err(|e| {
            let mut span = e.span().unwrap_or(0..0);
            let message = e.message().trim().to_string();
            // Inside tagged tables (trajectory kinds, profiles) toml reports the table, not the
            // key: find the unknown key's own line after the table's start.
            if let Some(name) = message
                .strip_prefix("unknown field `")
                .and_then(|m| m.split('`').next())
            {
                let mut offset = 0;
                for l in text.split_inclusive('\n') {
                    let key = l.split_once('=').map(|(k, _)| k.trim());
                    if offset >= span.start && key == Some(name) {
                        span = offset..offset;
                        break;
                    }
                    offset += l.len();
                }
            }
            let (line, column) = line_column(text, span.start);
            let field = key_on_line(text, span.start)
                .or_else(|| {
                    // `unknown field `x`` / `missing field `x``: the field is in the message.
                    message.split('`').nth(1).map(str::to_string)
                })
                .unwrap_or_else(|| "(file)".into());
            ScenarioError::At {
                file: file.to_string(),
                line,
                column,
                field,
                reason: message,
            }
        })?;
        let s = Scenario {
            file: file.to_string(),
            text: text.to_string(),
            spec,
        };
        s.check_numbers()?;
        Ok(s)
    }

    /// The file name as given.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// An error at `span` of this file.
    pub fn error_at(
        &self,
        span: Range<usize>,
        field: &str,
        reason: impl Into<String>,
    ) -> ScenarioError {
        let (line, column) = line_column(&self.text, span.start);
        let reason = reason.into();
        // Errors from the libraries often start with the field's name already.
        let reason = match reason.strip_prefix(&format!("{field}: ")) {
            Some(rest) => rest.to_string(),
            None => reason,
        };
        ScenarioError::At {
            file: self.file.clone(),
            line,
            column,
            field: field.to_string(),
            reason,
        }
    }

    /// An error at the line where `key = …` is written inside the `[table]` section (found
    /// in the text: plain settings tables carry no spans), or about the file if it is not
    /// written there.
    pub fn error_at_key(&self, table: &str, key: &str, reason: impl Into<String>) -> ScenarioError {
        let header = format!("[{table}]");
        let mut offset = 0;
        let mut inside = false;
        for l in self.text.split_inclusive('\n') {
            let t = l.trim();
            if t.starts_with('[') {
                inside = t == header;
            } else if inside && l.split_once('=').map(|(k, _)| k.trim()) == Some(key) {
                return self.error_at(offset..offset, &format!("{table}.{key}"), reason);
            }
            offset += l.len();
        }
        ScenarioError::File {
            file: self.file.clone(),
            reason: format!("{table}.{key}: {}", reason.into()),
        }
    }

    /// System name, if given.
    pub fn system(&self) -> Option<&str> {
        self.spec.system.as_ref().map(|s| s.get_ref().as_str())
    }

    /// Preset name, if given.
    pub fn preset(&self) -> Option<&str> {
        self.spec.preset.as_ref().map(|s| s.get_ref().as_str())
    }

    /// Parameter overrides as `(name, value)`.
    pub fn overrides(&self) -> Vec<(String, f64)> {
        self.spec
            .set
            .iter()
            .map(|(k, v)| (k.clone(), *v.get_ref()))
            .collect()
    }

    /// Wraps an error found while building the system (unknown name, bad parameter) so that it
    /// points at the `system`, `preset` or `[set]` entry it is about.
    pub fn system_error(&self, err: impl std::fmt::Display) -> ScenarioError {
        let msg = err.to_string();
        let place = self
            .spec
            .set
            .iter()
            .find(|(k, _)| msg.contains(k.as_str()))
            .map(|(k, v)| (v.span(), format!("set.{k}")))
            .or_else(|| {
                self.spec
                    .preset
                    .as_ref()
                    .filter(|p| msg.contains(p.get_ref().as_str()))
                    .map(|p| (p.span(), "preset".to_string()))
            })
            .or_else(|| {
                self.spec
                    .system
                    .as_ref()
                    .map(|s| (s.span(), "system".into()))
            });
        match place {
            Some((span, field)) => self.error_at(span, &field, msg),
            None => ScenarioError::File {
                file: self.file.clone(),
                reason: msg,
            },
        }
    }

    /// Non-finite numbers anywhere in the settings are errors (TOML allows `nan` and `inf`).
    fn check_numbers(&self) -> Result<(), ScenarioError> {
        for (k, v) in &self.spec.set {
            if !v.get_ref().is_finite() {
                return Err(self.error_at(
                    v.span(),
                    &format!("set.{k}"),
                    "must be a finite number",
                ));
            }
        }
        if let Some(c) = &self.spec.contributions {
            for (k, v) in c.get_ref() {
                if !v.is_finite() {
                    return Err(self.error_at(
                        c.span(),
                        &format!("contributions.{k}"),
                        format!("{v} must be a finite number"),
                    ));
                }
            }
        }
        let p = &self.spec.planner;
        for (name, v) in [
            ("dt", p.dt),
            ("j_tolerance", p.j_tolerance),
            ("step_tolerance", p.step_tolerance),
        ] {
            if let Some(v) = v.filter(|v| !v.is_finite()) {
                return Err(self.error_at_key(
                    "planner",
                    name,
                    format!("{v} must be a finite number"),
                ));
            }
        }
        Ok(())
    }

    /// The desired trajectory (Table II's 2 m line in 5 s when none is given).
    pub fn desired(&self) -> Result<Trajectory, ScenarioError> {
        let Some(spec) = &self.spec.trajectory else {
            return Ok(
                Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0)
                    .expect("constant, valid"),
            );
        };
        let at = |e: TrajectoryError| self.error_at(spec.span(), "trajectory", e.to_string());
        let point = |field: &str, v: &[f64]| -> Result<Vector2<f64>, ScenarioError> {
            xy(v).map_err(|r| self.error_at(spec.span(), &format!("trajectory.{field}"), r))
        };
        let points = |v: &[Vec<f64>]| -> Result<Vec<Vector2<f64>>, ScenarioError> {
            v.iter()
                .enumerate()
                .map(|(i, p)| point(&format!("points[{i}]"), p))
                .collect()
        };
        let (traj, offset) = match spec.get_ref() {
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
                    return Err(self.error_at(
                        spec.span(),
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
                    .map_err(|e| {
                        self.error_at(
                            spec.span(),
                            &format!("trajectory.segments[{i}]"),
                            e.to_string(),
                        )
                    })?;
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

    /// Contribution ratios (body only when none are given). Their sum and names are checked
    /// against the system's shape sets by the planner.
    pub fn contributions(&self) -> Option<Contributions> {
        self.spec
            .contributions
            .as_ref()
            .map(|c| Contributions::new(c.get_ref().iter().map(|(k, v)| (k.clone(), *v))))
    }

    /// The constraints, with shape names resolved against `shapes` (the system's shape
    /// coordinates in order) and profiles covering at least `total` s.
    pub fn constraints(
        &self,
        shapes: &[&str],
        total: f64,
    ) -> Result<Vec<ShapeConstraint>, ScenarioError> {
        self.spec
            .constrain
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let field = format!("constrain[{i}]");
                let shape = shapes
                    .iter()
                    .position(|s| *s == c.get_ref().shape)
                    .ok_or_else(|| {
                        self.error_at(
                            c.span(),
                            &format!("{field}.shape"),
                            format!(
                                "unknown shape `{}`; allowed: {}",
                                c.get_ref().shape,
                                shapes.join(", ")
                            ),
                        )
                    })?;
                let profile = c
                    .get_ref()
                    .profile
                    .trajectory(total)
                    .map_err(|r| self.error_at(c.span(), &field, r))?;
                Ok(ShapeConstraint { shape, profile })
            })
            .collect()
    }

    /// The planner request: `[planner]` settings over `Request::default()`, the contributions
    /// and the constraints (see [`Scenario::constraints`]).
    pub fn request(&self, shapes: &[&str], total: f64) -> Result<Request, ScenarioError> {
        let p = &self.spec.planner;
        let constraints = self.constraints(shapes, total)?;
        let mut req = Request::default().with_constraints(constraints);
        if let Some(a) = p.allow_nonlinear {
            req = req.with_allow_nonlinear(a);
        }
        if let Some(o) = p.objective {
            req = req.with_objective(match o {
                ObjectiveSpec::Acceleration => Objective::Acceleration,
                ObjectiveSpec::Position => Objective::Position,
            });
        }
        if let Some(m) = p.method {
            req = req.with_method(match m {
                MethodSpec::Lm => Method::LevenbergMarquardt,
                MethodSpec::NelderMead => Method::NelderMead,
                MethodSpec::K0 => Method::InitialGuess,
            });
        }
        if let Some(c) = self.contributions() {
            req = req.with_contributions(c);
        }
        // The checked settings, each error pointing at its key.
        let at = |e: shapeplan_planner::PlanError| match &e {
            shapeplan_planner::PlanError::Setting { field, reason } => {
                self.error_at_key("planner", field, reason.clone())
            }
            _ => ScenarioError::File {
                file: self.file.clone(),
                reason: format!("[planner] {e}"),
            },
        };
        if let Some(dt) = p.dt {
            req = req.with_dt(dt).map_err(at)?;
        }
        if let Some(t) = p.j_tolerance {
            req = req.with_j_tolerance(t).map_err(at)?;
        }
        if let Some(t) = p.step_tolerance {
            req = req.with_step_tolerance(t).map_err(at)?;
        }
        if let Some(n) = p.max_iters {
            req = req.with_max_iters(n).map_err(at)?;
        }
        Ok(req)
    }
}

fn xy(v: &[f64]) -> Result<Vector2<f64>, String> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!("{x} is not a finite number"));
    }
    match v {
        [x] => Ok(Vector2::new(*x, 0.0)),
        [x, y] => Ok(Vector2::new(*x, *y)),
        _ => Err(format!(
            "expected [x] or [x, y] (metres), got {} values",
            v.len()
        )),
    }
}

impl ShapeProfile {
    /// Parses the command line's short form: `hold:DEG`, `ramp:DEG:START:RISE`,
    /// `pulse:DEG:START:RISE:HOLD:FALL` or `goals:T1@DEG1:T2@DEG2:…`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut parts = text.split(':');
        let kind = parts.next().unwrap_or_default().trim();
        let rest: Vec<&str> = parts.collect();
        let num = |t: &str, what: &str| -> Result<f64, String> {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("profile `{text}`: {what} `{t}` is not a finite number"))
        };
        let nums =
            || -> Result<Vec<f64>, String> { rest.iter().map(|t| num(t, "value")).collect() };
        let usage = || {
            format!(
                "profile `{text}` not understood; use hold:DEG, ramp:DEG:START:RISE, \
                 pulse:DEG:START:RISE:HOLD:FALL or goals:T@DEG:T@DEG:…"
            )
        };
        Ok(match kind {
            "hold" => match nums()?.as_slice() {
                [deg] => ShapeProfile::Hold { deg: *deg },
                _ => return Err(usage()),
            },
            "ramp" => match nums()?.as_slice() {
                [deg, start, rise] => ShapeProfile::Ramp {
                    deg: *deg,
                    start: *start,
                    rise: *rise,
                },
                _ => return Err(usage()),
            },
            "pulse" => match nums()?.as_slice() {
                [deg, start, rise, hold, fall] => ShapeProfile::Pulse {
                    deg: *deg,
                    start: *start,
                    rise: *rise,
                    hold: *hold,
                    fall: *fall,
                },
                _ => return Err(usage()),
            },
            "goals" => ShapeProfile::Goals {
                goals: rest
                    .iter()
                    .map(|g| {
                        let (t, d) = g.split_once('@').ok_or_else(usage)?;
                        Ok([num(t, "time")?, num(d, "angle")?])
                    })
                    .collect::<Result<_, String>>()?,
            },
            _ => return Err(usage()),
        })
    }

    /// The profile as a trajectory in radians (x component) covering at least `total` s.
    pub fn trajectory(&self, total: f64) -> Result<Trajectory, String> {
        let at = |deg: f64| Vector2::new(deg.to_radians(), 0.0);
        let mut segs = Vec::new();
        let mut t = 0.0;
        let mut push = |s: Result<Segment, TrajectoryError>, t: &mut f64| -> Result<(), String> {
            let s = s.map_err(|e| e.to_string())?;
            *t += s.duration();
            segs.push(s);
            Ok(())
        };
        let nonneg = |name: &str, v: f64| {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} = {v} s must be finite and >= 0"))
            }
        };
        // A last hold long enough to cover the motion (at least a millisecond, so a profile
        // that ends after the motion still has its final rest).
        let tail = |t: f64| (total - t).max(1e-3);
        match *self {
            ShapeProfile::Hold { deg } => push(Segment::hold(at(deg), total.max(1e-3)), &mut t)?,
            ShapeProfile::Ramp { deg, start, rise } => {
                nonneg("start", start)?;
                if start > 0.0 {
                    push(Segment::hold(at(0.0), start), &mut t)?;
                }
                push(Segment::nonic(at(0.0), at(deg), rise), &mut t)?;
                push(Segment::hold(at(deg), tail(t)), &mut t)?;
            }
            ShapeProfile::Pulse {
                deg,
                start,
                rise,
                hold,
                fall,
            } => {
                nonneg("start", start)?;
                if start > 0.0 {
                    push(Segment::hold(at(0.0), start), &mut t)?;
                }
                push(Segment::nonic(at(0.0), at(deg), rise), &mut t)?;
                if hold > 0.0 {
                    push(Segment::hold(at(deg), hold), &mut t)?;
                } else {
                    nonneg("hold", hold)?;
                }
                push(Segment::nonic(at(deg), at(0.0), fall), &mut t)?;
                push(Segment::hold(at(0.0), tail(t)), &mut t)?;
            }
            ShapeProfile::Goals { ref goals } => {
                if goals.is_empty() {
                    return Err("goals: give at least one [time, deg] pair".into());
                }
                // From rest at 0° at t = 0 to each goal by a nonic step that arrives at the
                // goal's time; the step starts where the previous one ended.
                let (mut t_prev, mut deg_prev) = (0.0, 0.0);
                for (i, &[tg, dg]) in goals.iter().enumerate() {
                    if !(tg.is_finite() && dg.is_finite()) || tg <= t_prev {
                        return Err(format!(
                            "goals[{i}] = [{tg}, {dg}]: times must be finite and increase from > 0"
                        ));
                    }
                    push(Segment::nonic(at(deg_prev), at(dg), tg - t_prev), &mut t)?;
                    (t_prev, deg_prev) = (tg, dg);
                }
                push(Segment::hold(at(deg_prev), tail(t)), &mut t)?;
            }
        }
        Trajectory::sequence(segs).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn err(text: &str) -> String {
        Scenario::parse("f.toml", text).unwrap_err().to_string()
    }

    #[test]
    fn unknown_fields_are_errors_with_line_and_allowed_names() {
        let e = err("system = \"ballbot\"\n\n[planner]\ndt = 0.01\nsteps = 3\n");
        assert!(e.starts_with("f.toml:5:1: steps:"), "{e}");
        assert!(
            e.contains("unknown field") && e.contains("max_iters"),
            "{e}"
        );
        let e = err("[trajectory]\nkind = \"circle\"\n");
        assert!(
            e.contains("f.toml:2:") && e.contains("circle") && e.contains("bezier43"),
            "{e}"
        );
        let e = err("[trajectory]\nkind = \"line\"\nto = [2.0]\nduration = 5\nspeed = 1\n");
        assert!(
            e.starts_with("f.toml:5:1: speed:") && e.contains("offset"),
            "{e}"
        );
    }

    #[test]
    fn wrong_types_and_non_finite_numbers_name_the_field() {
        let e = err("[planner]\ndt = \"fast\"\n");
        assert!(e.starts_with("f.toml:2:") && e.contains("dt"), "{e}");
        let e = err("[set]\nm_b = nan\n");
        assert!(
            e.starts_with("f.toml:2:") && e.contains("set.m_b") && e.contains("finite"),
            "{e}"
        );
        let s = Scenario::parse(
            "f.toml",
            "[trajectory]\nkind = \"line\"\nto = [2.0, 1.0, 3.0]\nduration = 5\n",
        )
        .unwrap();
        let e2 = s.desired().unwrap_err().to_string();
        assert!(
            e2.contains("trajectory.to") && e2.contains("3 values"),
            "{e2}"
        );
        // inf parses as TOML; the trajectory refuses it with the field's name.
        let s = Scenario::parse(
            "f.toml",
            "[trajectory]\nkind = \"line\"\nto = [2.0, inf]\nduration = 5\n",
        )
        .unwrap();
        let e3 = s.desired().unwrap_err().to_string();
        assert!(
            e3.starts_with("f.toml:1:") && e3.contains("trajectory.to") && e3.contains("finite"),
            "{e3}"
        );
    }

    /// `[collocation] transcription` takes the collocation crate's own (serde) names.
    #[test]
    fn transcription_uses_the_collocation_crates_names() {
        for t in [Transcription::Trapezoidal, Transcription::HermiteSimpson] {
            let text = format!("[collocation]\ntranscription = \"{}\"\n", t.as_str());
            let s = Scenario::parse("f.toml", &text).unwrap();
            assert_eq!(s.spec.collocation.transcription, Some(t));
        }
        let e = err("[collocation]\ntranscription = \"euler\"\n");
        assert!(
            e.starts_with("f.toml:2:") && e.contains("hermite-simpson"),
            "{e}"
        );
    }

    #[test]
    fn malformed_toml_is_an_error_with_a_line() {
        let e = err("system = \"ballbot\"\n[planner\n");
        assert!(e.starts_with("f.toml:2:"), "{e}");
    }

    #[test]
    fn sequences_join_and_report_the_join_that_is_not_c4() {
        let ok = "[trajectory]\nkind = \"sequence\"\n\
                  [[trajectory.segments]]\nkind = \"line\"\nto = [1.0, 0.0]\nduration = 3\n\
                  [[trajectory.segments]]\nkind = \"hold\"\nduration = 1\n\
                  [[trajectory.segments]]\nkind = \"line\"\nto = [1.0, 1.0]\nduration = 3\n";
        let t = Scenario::parse("f.toml", ok).unwrap().desired().unwrap();
        assert_eq!(t.duration(), 7.0);
        assert!((t.eval(7.0).d[0] - Vector2::new(1.0, 1.0)).norm() < 1e-12);
        // A hold somewhere else than where the line ended jumps: not C⁴ (not even C⁰).
        let bad = ok.replace(
            "kind = \"hold\"\nduration = 1",
            "kind = \"hold\"\nat = [0.5, 0.0]\nduration = 1",
        );
        let e = Scenario::parse("f.toml", &bad)
            .unwrap()
            .desired()
            .unwrap_err()
            .to_string();
        assert!(e.contains("join 0") && e.contains("not C4"), "{e}");
    }

    #[test]
    fn constraints_resolve_names_and_profiles() {
        let text = "[[constrain]]\nshape = \"alpha_ly\"\n\
                    profile = { kind = \"pulse\", deg = -90, start = 1, rise = 2, hold = 2, fall = 2 }\n\
                    [[constrain]]\nshape = \"alpha_zz\"\nprofile = { kind = \"hold\", deg = 10 }\n";
        let s = Scenario::parse("f.toml", text).unwrap();
        let e = s
            .constraints(&["alpha_ly", "phi_x"], 8.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("f.toml:4:")
                && e.contains("alpha_zz")
                && e.contains("allowed: alpha_ly, phi_x"),
            "{e}"
        );
        let c = s.constraints(&["alpha_ly", "alpha_zz"], 8.0).unwrap();
        assert_eq!(c.len(), 2);
        assert!((c[0].profile.eval(4.0).d[0].x - (-90f64).to_radians()).abs() < 1e-12);
        assert!(c[0].profile.eval(8.0).d[0].x.abs() < 1e-12);
        // The short form parses to the same profile.
        assert_eq!(
            ShapeProfile::parse("pulse:-90:1:2:2:2").unwrap(),
            s.spec.constrain[0].get_ref().profile
        );
    }

    #[test]
    fn goals_profile_reaches_each_goal_at_rest() {
        let p = ShapeProfile::parse("goals:2@45:4@-30:6@0").unwrap();
        let t = p.trajectory(8.0).unwrap();
        for (tg, dg) in [(2.0, 45.0), (4.0, -30.0), (6.0, 0.0)] {
            let j = t.eval(tg);
            assert!((j.d[0].x - f64::to_radians(dg)).abs() < 1e-12);
            assert!(j.d[1].x.abs() < 1e-12);
        }
        assert!(
            ShapeProfile::parse("goals:2@45:1@0")
                .unwrap()
                .trajectory(8.0)
                .is_err()
        );
        assert!(ShapeProfile::parse("wave:1").is_err());
        assert!(ShapeProfile::parse("hold:nan").is_err());
    }

    #[test]
    fn request_takes_the_planner_table_and_validates_it() {
        let s = Scenario::parse(
            "f.toml",
            "[planner]\nobjective = \"acceleration\"\nmethod = \"k0\"\nmax_iters = 7\n",
        )
        .unwrap();
        let r = s.request(&[], 5.0).unwrap();
        assert_eq!(
            (r.objective(), r.method(), r.max_iters()),
            (Objective::Acceleration, Method::InitialGuess, 7)
        );
        let s =
            Scenario::parse("f.toml", "system = \"ballbot\"\n[planner]\nmax_iters = 0\n").unwrap();
        let e = s.request(&[], 5.0).unwrap_err().to_string();
        assert!(
            e.starts_with("f.toml:3:1: planner.max_iters: must be >= 1"),
            "{e}"
        );
        let e = Scenario::parse("f.toml", "[planner]\ndt = -0.5\n")
            .unwrap()
            .request(&[], 5.0)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("f.toml:2:1: planner.dt:"), "{e}");
        let e = err("[planner]\ndt = nan\n");
        assert!(
            e.starts_with("f.toml:2:1: planner.dt:") && e.contains("finite"),
            "{e}"
        );
        let e = err("[planner]\nmethod = \"newton\"\n");
        assert!(e.contains("newton") && e.contains("nelder-mead"), "{e}");
    }

    proptest! {
        // Arbitrary text never panics the parser (the fuzz target does the same at length).
        #[test]
        fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
            let _ = Scenario::parse("f.toml", &text).map(|s| s.desired());
        }

        // Valid files with one byte replaced never panic either, and every error has a place.
        #[test]
        fn mutated_files_never_panic(pos in 0usize..400, byte in 0u8..128) {
            let base = include_str!("../../../examples/scenarios/arms-raised.toml");
            let mut b = base.as_bytes().to_vec();
            let p = pos % b.len();
            b[p] = byte;
            if let Ok(text) = String::from_utf8(b) {
                match Scenario::parse("f.toml", &text) {
                    Ok(s) => { let _ = s.desired(); let _ = s.constraints(&["alpha_lx", "alpha_ly"], 8.0); }
                    Err(e) => prop_assert!(e.to_string().starts_with("f.toml:")),
                }
            }
        }
    }
}
