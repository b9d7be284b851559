//! The file's schema: the tables and keys a scenario file may hold (docs/scenarios.md). The
//! trajectory, constraints and initial guess are the typed problem's own types; the settings
//! tables hold only the keys the file gives (every key optional), applied over the
//! libraries' defaults through their validating setters.

use serde::Deserialize;
use shapeplan_collocation::Transcription;
use shapeplan_planner::{Method, Objective};
use shapeplan_problem::{ConstraintSpec, Init, TrajectorySpec};
use std::collections::BTreeMap;
use std::path::PathBuf;
use toml::Spanned;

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
    pub planner: PlannerTable,
    /// Direct-collocation settings (`shapeplan collocate --scenario FILE`).
    #[serde(default)]
    pub collocation: CollocationTable,
    /// Closed-loop simulation settings (`shapeplan simulate --scenario FILE`).
    #[serde(default)]
    pub simulation: SimulationTable,
    /// Outputs.
    #[serde(default)]
    pub output: OutputTable,
}

/// Shape-planner settings (`[planner]`); missing ones take `Request::default()`'s values.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerTable {
    /// Sampling step, s (must divide the duration). Default 0.01.
    pub dt: Option<f64>,
    /// `position` (default) or `acceleration`.
    pub objective: Option<Objective>,
    /// `lm` (default), `nelder-mead` or `k0`.
    pub method: Option<Method>,
    /// Iteration limit. Default 100.
    pub max_iters: Option<u64>,
    /// Relative J decrease at which LM stops. Default 1e-10.
    pub j_tolerance: Option<f64>,
    /// Relative step at which LM stops. Default 1e-10.
    pub step_tolerance: Option<f64>,
    /// Plan even if the initial plan leaves the linear region. Default false.
    pub allow_nonlinear: Option<bool>,
}

/// Direct-collocation settings (`[collocation]`); missing ones take the baseline's defaults
/// (`shapeplan_collocation::Settings::default()`: 101 points, trapezoidal, ε = 1e-4, |φ| ≤ 30°).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollocationTable {
    /// Collocation points on `[0, T]`.
    pub points: Option<usize>,
    /// `trapezoidal` or `hermite-simpson`.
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
    pub init: Option<Init>,
}

/// Closed-loop simulation settings (`[simulation]`); missing ones take the simulator's
/// defaults (ideal plant, 500 Hz control, 2 kHz integration, outer loop on).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationTable {
    /// Plant/model mismatch, relative (e.g. `{ mass = 0.1, com = -0.1 }`).
    pub mismatch: Option<MismatchTable>,
    /// A push on the body.
    pub push: Option<PushTable>,
    /// Ball friction (CMU values) on. Default false.
    pub friction: Option<bool>,
    /// Seeded sensor noise.
    pub noise: Option<NoiseTable>,
    /// Initial world-position offset `[x]` or `[x, y]`, m.
    pub offset: Option<Vec<f64>>,
    /// Replay the plan without the outer position loop. Default false.
    pub open_loop: Option<bool>,
    /// Control rate, Hz. Default 500.
    pub control_hz: Option<f64>,
    /// Integration rate, Hz (a multiple of the control rate). Default 2000.
    pub integration_hz: Option<f64>,
    /// Replan in the loop from the measured state (docs/replanning.md). Default off.
    pub replan: Option<ReplanTable>,
}

/// Replanning in the loop (`replan = { hz = 50.0 }`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplanTable {
    /// Replan rate, Hz (the control rate a whole multiple of it).
    pub hz: f64,
    /// Fixed planning window, s. Default: to the end of the reference.
    pub horizon: Option<f64>,
    /// Blend time from the measured state, s. Default 2.
    pub blend: Option<f64>,
    /// `responsive` (default: the plan curves back against the measured errors at once) or
    /// `smooth` (flat start; no feedback, docs/replanning.md).
    pub kind: Option<ReplanKind>,
    /// Shape blend time of the responsive blend, s. Default 0.5.
    pub shape_blend: Option<f64>,
    /// With `timing = "budget"`: plan for the instant the plan takes over, from the predicted
    /// state. Default true.
    pub predict: Option<bool>,
    /// Start each replan from the newest plan's gain as well as from K⁰. Default false.
    pub warm_start: Option<bool>,
    /// The optimiser's iteration limit for replans (≥ 1). Default: the planner's.
    pub max_iters: Option<u64>,
    /// `measured` (real time on this machine, default) or `budget` (each plan charged the
    /// whole period: reproducible).
    pub timing: Option<ReplanTiming>,
}

/// How a replan blends from the measured state (`kind = "responsive"` or `"smooth"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanKind {
    /// Responsive blend (feedback from the errors).
    Responsive,
    /// Smooth blend (flat start).
    Smooth,
}

/// How planning time is charged (`timing = "measured"` or `"budget"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanTiming {
    /// Real time on this machine.
    Measured,
    /// The whole period, deterministic.
    Budget,
}

/// Relative plant/model mismatch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MismatchTable {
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
pub struct PushTable {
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
pub struct NoiseTable {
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
pub struct OutputTable {
    /// Folder for CSV, JSON (and SVG with `plot`).
    pub dir: Option<PathBuf>,
    /// Write SVG figures. Default false.
    pub plot: Option<bool>,
    /// Write `animation.html` (the animated view). Default false.
    pub animate: Option<bool>,
}
