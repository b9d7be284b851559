//! CollocationSettings of a collocation solve: private fields with documented defaults, read by getters
//! and changed by validated builder methods (argmin's style), so every [`CollocationSettings`] value is
//! valid and a solve never starts from a bad one.
//!
//! ```
//! use shapeplan_collocation::{CollocationError, CollocationSettings, Transcription};
//!
//! let st = CollocationSettings::default()
//!     .with_points(51)?
//!     .with_transcription(Transcription::HermiteSimpson)
//!     .with_torque_limit(Some(2.0))?;
//! assert_eq!(st.points(), 51);
//! // A bad value is refused where it is set, naming the field.
//! let err = CollocationSettings::default().with_points(2).unwrap_err();
//! assert_eq!(err.to_string(), "setting `points`: 2 must be >= 3");
//! # Ok::<(), CollocationError>(())
//! ```

mod globalization;
mod transcription;

pub use globalization::Globalization;
pub use transcription::Transcription;

use crate::error::CollocationError;

/// Everything a collocation solve needs besides the system, the desired path and the initial
/// guess. Start from [`CollocationSettings::default`] and change fields with the `with_*` methods; those
/// whose value can be out of range return the [`CollocationError::Setting`] that names the
/// field. Each getter documents its field's default.
#[derive(Clone, Debug, PartialEq)]
pub struct CollocationSettings {
    points: usize,
    transcription: Transcription,
    epsilon: f64,
    lean_limit_deg: f64,
    arm_limit_deg: f64,
    torque_limit: Option<f64>,
    rest_at_end: bool,
    max_iters: usize,
    kkt_tol: f64,
    violation_tol: f64,
    regularization: f64,
    globalization: Globalization,
    armijo: f64,
    min_step: f64,
}

impl Default for CollocationSettings {
    fn default() -> Self {
        Self {
            points: 101,
            transcription: Transcription::Trapezoidal,
            epsilon: 1e-4,
            lean_limit_deg: 30.0,
            arm_limit_deg: 55.0,
            torque_limit: None,
            rest_at_end: false,
            max_iters: 100,
            kkt_tol: 1e-6,
            violation_tol: 1e-6,
            regularization: 1e-6,
            globalization: Globalization::Filter,
            armijo: 1e-4,
            min_step: 1e-8,
        }
    }
}

fn refuse(field: &'static str, reason: String) -> CollocationError {
    CollocationError::Setting { field, reason }
}

/// `v` if finite and `> 0`.
fn positive(field: &'static str, v: f64) -> Result<f64, CollocationError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(refuse(field, format!("{v} must be finite and > 0")))
    }
}

/// `v` if finite and `>= 0`.
fn nonneg(field: &'static str, v: f64) -> Result<f64, CollocationError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(refuse(field, format!("{v} must be finite and >= 0")))
    }
}

/// `v` if in the open interval `(0, hi)` (NaN is not).
fn below(field: &'static str, v: f64, hi: f64) -> Result<f64, CollocationError> {
    if v > 0.0 && v < hi {
        Ok(v)
    } else {
        Err(refuse(field, format!("{v} must be in (0, {hi})")))
    }
}

impl CollocationSettings {
    /// Number of collocation points `N` on `[0, T]`, both ends included. Default 101 (the
    /// paper's PROPT set-up, Sec. IV-F).
    pub fn points(&self) -> usize {
        self.points
    }

    /// Sets [`CollocationSettings::points`]; at least 3.
    pub fn with_points(mut self, points: usize) -> Result<Self, CollocationError> {
        if points < 3 {
            return Err(refuse("points", format!("{points} must be >= 3")));
        }
        self.points = points;
        Ok(self)
    }

    /// The transcription. Default [`Transcription::Trapezoidal`] (docs/collocation.md compares
    /// it with Hermite–Simpson).
    pub fn transcription(&self) -> Transcription {
        self.transcription
    }

    /// Sets [`CollocationSettings::transcription`].
    pub fn with_transcription(mut self, transcription: Transcription) -> Self {
        self.transcription = transcription;
        self
    }

    /// Input weight `ε` of the objective `Σ_k ‖p_k − p^d_k‖² + ε Σ_k ‖τ_k‖²` (m² per (N·m)² or
    /// m² per N² for the cart's force). Default 1e-4: large enough to remove the point-to-point
    /// chatter of the inputs that the dynamics alone leave free, small enough that the tracking
    /// term dominates (docs/collocation.md, "What ε does").
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Sets [`CollocationSettings::epsilon`]; finite and `>= 0`.
    pub fn with_epsilon(mut self, epsilon: f64) -> Result<Self, CollocationError> {
        self.epsilon = nonneg("epsilon", epsilon)?;
        Ok(self)
    }

    /// Bound on every unactuated shape (body lean), `|φ| <= lean_limit_deg`, degrees, at every
    /// point (a box per lean axis). Default 30 (the body touches the floor beyond, Sec. IV-E).
    pub fn lean_limit_deg(&self) -> f64 {
        self.lean_limit_deg
    }

    /// Sets [`CollocationSettings::lean_limit_deg`]; finite, `> 0` and `< 90`.
    pub fn with_lean_limit_deg(mut self, lean_limit_deg: f64) -> Result<Self, CollocationError> {
        positive("lean_limit_deg", lean_limit_deg)?;
        if lean_limit_deg >= 90.0 {
            return Err(refuse(
                "lean_limit_deg",
                format!("{lean_limit_deg} must be < 90"),
            ));
        }
        self.lean_limit_deg = lean_limit_deg;
        Ok(self)
    }

    /// Bound on every actuated shape (an arm, a torso on a hip), `|α| <= arm_limit_deg`,
    /// degrees, at every point: the linear region the planner checks its actuated shapes
    /// against (Sec. IV-E; `shapeplan_planner::LinearLimits::arm_deg`, whose default this
    /// is, and which the problem sets it from). Default 55.
    pub fn arm_limit_deg(&self) -> f64 {
        self.arm_limit_deg
    }

    /// Sets [`CollocationSettings::arm_limit_deg`]; finite, `> 0` and `< 180`.
    pub fn with_arm_limit_deg(mut self, arm_limit_deg: f64) -> Result<Self, CollocationError> {
        positive("arm_limit_deg", arm_limit_deg)?;
        if arm_limit_deg >= 180.0 {
            return Err(refuse(
                "arm_limit_deg",
                format!("{arm_limit_deg} must be < 180"),
            ));
        }
        self.arm_limit_deg = arm_limit_deg;
        Ok(self)
    }

    /// Each shape's bound, degrees, in shape order: [`Self::lean_limit_deg`] on the unactuated
    /// shapes, [`Self::arm_limit_deg`] on the actuated ones (what a solution's peaks are
    /// reported against).
    pub fn shape_bounds_deg<Sys, const NX: usize, const NS: usize, const N: usize>(
        &self,
        sys: &Sys,
    ) -> Vec<f64>
    where
        Sys: shapeplan_core::ShapeAcceleratedSystem<NX, NS, N>,
    {
        sys.coordinates()[NX..]
            .iter()
            .map(|c| {
                if c.role == shapeplan_core::Role::UnactuatedShape {
                    self.lean_limit_deg
                } else {
                    self.arm_limit_deg
                }
            })
            .collect()
    }

    /// Optional bound on every input, `|τ_i| <= torque_limit` (N·m, or N for the cart).
    /// Default `None` (unbounded).
    pub fn torque_limit(&self) -> Option<f64> {
        self.torque_limit
    }

    /// Sets [`CollocationSettings::torque_limit`]; a bound must be finite and `> 0`.
    pub fn with_torque_limit(
        mut self,
        torque_limit: Option<f64>,
    ) -> Result<Self, CollocationError> {
        self.torque_limit = torque_limit
            .map(|t| positive("torque_limit", t))
            .transpose()?;
        Ok(self)
    }

    /// Require rest at the end: `q̇(T) = 0`, shapes upright `q_s(T) = 0`, and the world
    /// position at the end of the desired path, `p(T) = p^d(T)`. Default false (Table II only
    /// asks to track the path).
    pub fn rest_at_end(&self) -> bool {
        self.rest_at_end
    }

    /// Sets [`CollocationSettings::rest_at_end`].
    pub fn with_rest_at_end(mut self, rest_at_end: bool) -> Self {
        self.rest_at_end = rest_at_end;
        self
    }

    /// SQP iteration limit (accepted steps). Default 100.
    pub fn max_iters(&self) -> usize {
        self.max_iters
    }

    /// Sets [`CollocationSettings::max_iters`]; at least 1.
    pub fn with_max_iters(mut self, max_iters: usize) -> Result<Self, CollocationError> {
        if max_iters == 0 {
            return Err(refuse("max_iters", "must be >= 1".into()));
        }
        self.max_iters = max_iters;
        Ok(self)
    }

    /// Stop when the KKT stationarity residual `‖∇f + Aᵀz‖∞ / max(1, ‖∇f‖∞)` is at most this
    /// (and the violation is within [`CollocationSettings::violation_tol`]). Default 1e-6.
    pub fn kkt_tol(&self) -> f64 {
        self.kkt_tol
    }

    /// Sets [`CollocationSettings::kkt_tol`]; finite and `> 0`.
    pub fn with_kkt_tol(mut self, kkt_tol: f64) -> Result<Self, CollocationError> {
        self.kkt_tol = positive("kkt_tol", kkt_tol)?;
        Ok(self)
    }

    /// Largest constraint violation `‖c‖∞` accepted as feasible. Default 1e-6.
    pub fn violation_tol(&self) -> f64 {
        self.violation_tol
    }

    /// Sets [`CollocationSettings::violation_tol`]; finite and `> 0`.
    pub fn with_violation_tol(mut self, violation_tol: f64) -> Result<Self, CollocationError> {
        self.violation_tol = positive("violation_tol", violation_tol)?;
        Ok(self)
    }

    /// Levenberg regularisation `δ` added to the diagonal of the QP Hessian (the objective's
    /// exact Hessian, constraint curvature left out: a constrained Gauss–Newton model, see
    /// docs/collocation.md). Default 1e-6.
    pub fn regularization(&self) -> f64 {
        self.regularization
    }

    /// Sets [`CollocationSettings::regularization`]; finite and `>= 0`.
    pub fn with_regularization(mut self, regularization: f64) -> Result<Self, CollocationError> {
        self.regularization = nonneg("regularization", regularization)?;
        Ok(self)
    }

    /// Step acceptance. Default [`Globalization::Filter`].
    pub fn globalization(&self) -> Globalization {
        self.globalization
    }

    /// Sets [`CollocationSettings::globalization`].
    pub fn with_globalization(mut self, globalization: Globalization) -> Self {
        self.globalization = globalization;
        self
    }

    /// Armijo constant of the line search (ℓ1 merit, or the filter's objective-type steps).
    /// Default 1e-4.
    pub fn armijo(&self) -> f64 {
        self.armijo
    }

    /// Sets [`CollocationSettings::armijo`]; in `(0, 0.5)`.
    pub fn with_armijo(mut self, armijo: f64) -> Result<Self, CollocationError> {
        self.armijo = below("armijo", armijo, 0.5)?;
        Ok(self)
    }

    /// Smallest step length the line search tries before it gives up. Default 1e-8.
    pub fn min_step(&self) -> f64 {
        self.min_step
    }

    /// Sets [`CollocationSettings::min_step`]; in `(0, 1)`.
    pub fn with_min_step(mut self, min_step: f64) -> Result<Self, CollocationError> {
        self.min_step = below("min_step", min_step, 1.0)?;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults pass every setter's check: no `CollocationSettings` value is out of range.
    #[test]
    fn defaults_are_valid() -> Result<(), CollocationError> {
        let d = CollocationSettings::default();
        let rebuilt = CollocationSettings::default()
            .with_points(d.points())?
            .with_transcription(d.transcription())
            .with_epsilon(d.epsilon())?
            .with_lean_limit_deg(d.lean_limit_deg())?
            .with_arm_limit_deg(d.arm_limit_deg())?
            .with_torque_limit(d.torque_limit())?
            .with_rest_at_end(d.rest_at_end())
            .with_max_iters(d.max_iters())?
            .with_kkt_tol(d.kkt_tol())?
            .with_violation_tol(d.violation_tol())?
            .with_regularization(d.regularization())?
            .with_globalization(d.globalization())
            .with_armijo(d.armijo())?
            .with_min_step(d.min_step())?;
        assert_eq!(rebuilt, d);
        Ok(())
    }

    /// The messages of the former `CollocationSettings::validate`, word for word (the CLI prints them).
    #[test]
    fn refusals_name_the_field_and_keep_their_wording() {
        let d = CollocationSettings::default;
        let cases = [
            (d().with_points(2), "setting `points`: 2 must be >= 3"),
            (
                d().with_epsilon(f64::NAN),
                "setting `epsilon`: NaN must be finite and >= 0",
            ),
            (
                d().with_lean_limit_deg(-1.0),
                "setting `lean_limit_deg`: -1 must be finite and > 0",
            ),
            (
                d().with_lean_limit_deg(95.0),
                "setting `lean_limit_deg`: 95 must be < 90",
            ),
            (
                d().with_torque_limit(Some(-1.0)),
                "setting `torque_limit`: -1 must be finite and > 0",
            ),
            (d().with_max_iters(0), "setting `max_iters`: must be >= 1"),
            (
                d().with_kkt_tol(0.0),
                "setting `kkt_tol`: 0 must be finite and > 0",
            ),
            (
                d().with_violation_tol(f64::INFINITY),
                "setting `violation_tol`: inf must be finite and > 0",
            ),
            (
                d().with_regularization(-1e-3),
                "setting `regularization`: -0.001 must be finite and >= 0",
            ),
            (
                d().with_armijo(0.7),
                "setting `armijo`: 0.7 must be in (0, 0.5)",
            ),
            (
                d().with_min_step(1.0),
                "setting `min_step`: 1 must be in (0, 1)",
            ),
        ];
        for (got, want) in cases {
            assert_eq!(got.map_err(|e| e.to_string()), Err(want.to_string()));
        }
        assert_eq!(d().with_torque_limit(None), Ok(d()));
    }

    /// Under the `serde` feature the plain enums round-trip under the names scenario files
    /// use (kebab-case, as [`Transcription::as_str`]).
    #[cfg(feature = "serde")]
    #[test]
    fn enum_names_round_trip() {
        fn round_trip<T>(v: T, name: &str)
        where
            T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
        {
            let text = serde_json::to_string(&v).unwrap();
            assert_eq!(text, format!("\"{name}\""));
            assert_eq!(serde_json::from_str::<T>(&text).unwrap(), v);
        }
        for t in [Transcription::Trapezoidal, Transcription::HermiteSimpson] {
            round_trip(t, t.as_str());
        }
        round_trip(Transcription::HermiteSimpson, "hermite-simpson");
        round_trip(Globalization::Filter, "filter");
        round_trip(Globalization::L1Merit, "l1-merit");
        assert!(serde_json::from_str::<Transcription>("\"Trapezoidal\"").is_err());
    }
}
