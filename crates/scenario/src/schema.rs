//! The document's schema: the tables and keys a scenario document may hold
//! (docs/scenarios.md). The trajectory, constraints and initial guess are the typed problem's
//! own types; the settings tables hold only the keys the document gives (every key optional),
//! applied over the libraries' defaults through their validating setters. Every key with a
//! flag or a Python keyword is a row of [`crate::settings::SETTINGS`].

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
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
    /// The Monte Carlo study (`shapeplan montecarlo`).
    #[serde(default)]
    pub montecarlo: MonteCarloTable,
    /// The sweep (`shapeplan sweep`).
    #[serde(default)]
    pub sweep: SweepTable,
    /// Table II (`shapeplan table2`).
    #[serde(default)]
    pub table2: Table2Table,
    /// A navigation's map (`[map]`, docs/navigation.md): with `[navigation]`, the run's desired
    /// trajectory is the navigation's (`simulate`, `montecarlo`; `shapeplan navigate` reads
    /// the same file). Kept as written here; the navigation crate reads and checks it.
    pub map: Option<Spanned<toml::Value>>,
    /// A navigation's task (`[navigation]`: start, goal, waypoints, margin, task, loops).
    pub navigation: Option<Spanned<toml::Value>>,
    /// A navigation's moving obstacles (`[[movers]]`: `shapeplan navigate --simulate` only).
    pub movers: Option<Spanned<toml::Value>>,
    /// A navigation's closed-loop checks (`[avoidance]`: `shapeplan navigate --simulate` only).
    pub avoidance: Option<Spanned<toml::Value>>,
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
/// (`shapeplan_collocation::CollocationSettings::default()`: 101 points, trapezoidal, ε = 1e-4, |φ| ≤ 30°).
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
    /// Friction: the system's own, off, or values on the position coordinates. Default off.
    pub friction: Option<FrictionSetting>,
    /// Sensor noise. Default off.
    pub noise: Option<NoiseSetting>,
    /// Seed of the sensor noise. Default 1.
    pub seed: Option<Seed>,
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
    /// Blend time from the measured state, s, while the desired motion runs. Default 2.
    pub blend: Option<f64>,
    /// Blend time of the replans made once the desired motion has ended, s. Default 2.5.
    pub hold_blend: Option<f64>,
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
    /// `plan` (default: each new plan blends out the deviation from the current plan, with a
    /// hand-over continuous in the shape accelerations: gentle replanning, docs/replanning.md)
    /// or `desired` (the measured deviation from the desired motion).
    pub anchor: Option<ReplanAnchor>,
    /// With `timing = "budget"` and `predict`: `error-held` (the deviation from the current
    /// plan stays over the period), `closed-loop` (the shapes and rates carried over the period
    /// by the designed closed loop) or `fast-modes` (default: the error held but for the modes
    /// the designed loop removes within the period, docs/replanning.md).
    pub prediction: Option<ReplanPrediction>,
    /// Weight, m/rad, of a penalty in each replan's objective on its shapes departing from a
    /// reference plan's (docs/replanning.md). Default: no penalty.
    pub shape_penalty: Option<f64>,
    /// With `shape_penalty`: the reference, `plan` (the current plan, default) or
    /// `first-plan` (the plan made from rest).
    pub shape_penalty_to: Option<ReplanPenaltyTo>,
    /// With `shape_penalty`: the shapes penalised, `actuated` (default) or `all`.
    pub shape_penalty_on: Option<ReplanPenaltyOn>,
    /// Keep the arms' share of the outer position loop while replanning. Default false.
    pub arm_outer_loop: Option<bool>,
    /// Time constant, s, of the state estimate each replan starts from (0: the measurement
    /// itself). Default 0.
    pub estimate: Option<f64>,
    /// Which shapes carry each replan's correction: `shared` (default: by the contribution
    /// ratios) or `body` (the lean body alone).
    pub correction: Option<ReplanCorrection>,
}

/// Which shapes carry a replan's correction (`correction = "shared"` or `"body"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanCorrection {
    /// By the contribution ratios ([`shapeplan_planner::Correction::Shared`]).
    Shared,
    /// The lean body alone ([`shapeplan_planner::Correction::Body`]).
    Body,
}

/// The reference plan of a replan's shape penalty (`shape_penalty_to = "plan"` or
/// `"first-plan"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanPenaltyTo {
    /// The current plan ([`shapeplan_sim::AnchorPlan::CurrentPlan`]).
    Plan,
    /// The plan made from rest ([`shapeplan_sim::AnchorPlan::FirstPlan`]).
    FirstPlan,
}

/// The shapes a replan's shape penalty covers (`shape_penalty_on = "actuated"` or `"all"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanPenaltyOn {
    /// The actuated shapes ([`shapeplan_sim::AnchoredShapes::Actuated`]).
    Actuated,
    /// Every shape ([`shapeplan_sim::AnchoredShapes::All`]).
    All,
}

/// How a budget-timed replan predicts the hand-over state (`prediction = "error-held"`,
/// `"closed-loop"` or `"fast-modes"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanPrediction {
    /// The deviation from the current plan stays ([`shapeplan_sim::Prediction::ErrorHeld`]).
    ErrorHeld,
    /// The designed closed loop ([`shapeplan_sim::Prediction::ClosedLoop`]).
    ClosedLoop,
    /// The held error but for the modes the designed loop settles within the period
    /// ([`shapeplan_sim::Prediction::FastModes`]).
    FastModes,
}

/// Which errors a replan blends out (`anchor = "desired"` or `"plan"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanAnchor {
    /// The measured deviation from the desired motion.
    Desired,
    /// The deviation from the current plan, C² hand-over ([`shapeplan_sim::Replan::gentle`]).
    Plan,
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
    /// Relative body-inertia error. Default 0.
    #[serde(default)]
    pub inertia: f64,
}

/// An external push on the body.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushTable {
    /// Force `[fx]` or `[fx, fy]`, N.
    pub force: Vec<f64>,
    /// Start, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
}

/// Sensor noise: `"off"` or its standard deviations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseSetting {
    /// No noise.
    Off,
    /// Gaussian noise with these standard deviations.
    On(NoiseTable),
}

/// Standard deviations of the sensor noise.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseTable {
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

/// Friction: `"own"` (the system's own declaration), `"off"`, or explicit values on the
/// position coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionSetting {
    /// The system's own friction.
    Own,
    /// None.
    Off,
    /// These values.
    Values(FrictionTable),
}

/// Explicit friction values.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionTable {
    /// Coulomb torque, N·m (N on a cart).
    pub coulomb: f64,
    /// Viscous coefficient, N·m·s/rad (N·s/m on a cart).
    pub viscous: f64,
}

/// A setting that is a word or a table: the words it takes, and the table's reader.
fn word_or_table<'de, D, T, W>(
    d: D,
    expecting: &'static str,
    words: &'static [(&'static str, W)],
    table: fn(T) -> W,
) -> Result<W, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
    W: Copy + 'static,
{
    struct V<T, W: 'static> {
        expecting: &'static str,
        words: &'static [(&'static str, W)],
        table: fn(T) -> W,
    }
    impl<'de, T: Deserialize<'de>, W: Copy + 'static> Visitor<'de> for V<T, W> {
        type Value = W;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(self.expecting)
        }
        fn visit_str<E: de::Error>(self, s: &str) -> Result<W, E> {
            self.words
                .iter()
                .find(|(w, _)| *w == s)
                .map(|(_, v)| *v)
                .ok_or_else(|| E::invalid_value(de::Unexpected::Str(s), &self))
        }
        fn visit_map<M: MapAccess<'de>>(self, m: M) -> Result<W, M::Error> {
            T::deserialize(de::value::MapAccessDeserializer::new(m)).map(self.table)
        }
    }
    d.deserialize_any(V {
        expecting,
        words,
        table,
    })
}

impl<'de> Deserialize<'de> for NoiseSetting {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        word_or_table(
            d,
            "\"off\" or { angle_deg, rate_deg_s } (degrees, degrees/s)",
            &[("off", NoiseSetting::Off)],
            NoiseSetting::On,
        )
    }
}

impl<'de> Deserialize<'de> for FrictionSetting {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        word_or_table(
            d,
            "\"own\", \"off\" or { coulomb, viscous }",
            &[("own", FrictionSetting::Own), ("off", FrictionSetting::Off)],
            FrictionSetting::Values,
        )
    }
}

/// A seed: a whole number from 0 to 2^64 − 1, written as a TOML integer or, above TOML's
/// largest integer (2^63 − 1), as a string of digits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seed(pub u64);

impl<'de> Deserialize<'de> for Seed {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Seed;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a seed: a whole number from 0 to 18446744073709551615 (above 9223372036854775807 as a string)")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Seed, E> {
                u64::try_from(v)
                    .map(Seed)
                    .map_err(|_| E::invalid_value(de::Unexpected::Signed(v), &self))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Seed, E> {
                Ok(Seed(v))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Seed, E> {
                s.parse()
                    .map(Seed)
                    .map_err(|_| E::invalid_value(de::Unexpected::Str(s), &self))
            }
        }
        d.deserialize_any(V)
    }
}

/// The Monte Carlo study (`[montecarlo]`): how many trials, the seed, and the ranges each
/// trial's plant is drawn from; missing ones take the study's defaults.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloTable {
    /// Number of trials. Default 100.
    pub trials: Option<u64>,
    /// The study's seed. Default 1.
    pub seed: Option<Seed>,
    /// Part K of N, `"K/N"`. Default the whole study.
    pub shard: Option<String>,
    /// Relative mismatch bound. Default 0.2.
    pub mismatch_max: Option<f64>,
    /// Largest push, N. Default 50.
    pub push_max: Option<f64>,
    /// Push duration, s. Default 0.5.
    pub push_duration: Option<f64>,
    /// Sensor noise. Default 0.05°, 0.5°/s.
    pub noise: Option<NoiseSetting>,
    /// Friction. Default the system's own.
    pub friction: Option<FrictionSetting>,
    /// Largest initial offset per coordinate, m. Default 0.02.
    pub offset_max: Option<f64>,
}

/// The sweep (`[sweep]`): the settings varied and their grids.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepTable {
    /// `SETTING=A:B:N` or `SETTING=v1,v2,..`, once or twice.
    pub vary: Option<Vec<toml::Spanned<String>>>,
}

/// Table II (`[table2]`).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table2Table {
    /// Timed runs per solver and system. Default 3.
    pub runs: Option<u64>,
    /// The Markdown file. Default docs/results/table2.md.
    pub out: Option<PathBuf>,
    /// Write the Markdown file. Default true.
    pub write: Option<bool>,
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
