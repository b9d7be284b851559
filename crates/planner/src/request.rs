//! What a plan is asked for besides the system and the desired trajectory: [`Request`], with
//! private fields behind getters and validated `with_*` setters (argmin's style), so a request
//! that exists is valid.

use crate::{LinearLimits, Objective, PlanError, Start};
use nalgebra::DMatrix;
use shapeplan_core::Contributions;
use shapeplan_trajectory::Trajectory;

/// The optimiser.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Method {
    /// Levenberg–Marquardt with exact Jacobians (the paper used MATLAB's `lsqnonlin`, an LM).
    /// Named `lm`.
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "lm"))]
    LevenbergMarquardt,
    /// argmin's Nelder–Mead simplex (the alternative the paper names); derivative-free. Named
    /// `nelder-mead`.
    NelderMead,
    /// No optimisation: `K = K⁰_qx` (the constant-shape special case of Sec. IV-A). Named `k0`.
    #[cfg_attr(feature = "serde", serde(rename = "k0"))]
    K0Only,
}

/// The sign of Algorithm 1, step 4.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum NetSign {
    /// `q̈_net = q̈_d − q̈_ac` (Eq. 35). The default and the correct one. Named `eq35`.
    #[default]
    Eq35,
    /// `q̈_net = q̈_d + q̈_ac`, as Algorithm 1 step 4 prints it (kept to demonstrate the typo).
    /// Named `as-printed-in-algorithm1`.
    AsPrintedInAlgorithm1,
}

/// A shape coordinate held to a given trajectory (Sec. IV-C). The profile's x component is the
/// angle in rad (its derivatives up to the 4th order are used).
#[derive(Clone, Debug)]
pub struct ShapeConstraint {
    /// Index into `q_s`.
    pub shape: usize,
    /// The angle profile.
    pub profile: Trajectory,
}

/// Everything a plan needs besides the system and the desired trajectory. Start from
/// [`Request::default`] (the defaults are documented on each getter) and change settings with
/// the `with_*` setters; those taking a value that can be out of range return
/// [`PlanError::Setting`] naming the field.
///
/// ```
/// use shapeplan_planner::{Method, PlanError, Request};
///
/// let req = Request::default().with_dt(0.02)?.with_method(Method::NelderMead);
/// assert_eq!((req.dt(), req.method()), (0.02, Method::NelderMead));
/// let e = Request::default().with_max_iters(0).unwrap_err();
/// assert!(matches!(e, PlanError::Setting { field: "max_iters", .. }));
/// # Ok::<(), PlanError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Request {
    dt: f64,
    objective: Objective,
    method: Method,
    contributions: Contributions,
    constraints: Vec<ShapeConstraint>,
    max_iters: u64,
    j_tolerance: f64,
    step_tolerance: f64,
    target_j: f64,
    lm_damping: f64,
    limits: LinearLimits,
    allow_nonlinear: bool,
    net_sign: NetSign,
    start: Option<Start>,
    warm_start: Option<DMatrix<f64>>,
}

impl Default for Request {
    fn default() -> Self {
        Self {
            dt: shapeplan_trajectory::DEFAULT_DT,
            objective: Objective::Position,
            method: Method::LevenbergMarquardt,
            contributions: Contributions::body_only(),
            constraints: Vec::new(),
            max_iters: 100,
            j_tolerance: 1e-10,
            step_tolerance: 1e-10,
            target_j: 0.0,
            lm_damping: 1e-9,
            limits: LinearLimits::default(),
            allow_nonlinear: false,
            net_sign: NetSign::Eq35,
            start: None,
            warm_start: None,
        }
    }
}

/// `v` if finite and > 0, else a [`PlanError::Setting`] naming `field`.
pub(crate) fn positive(field: &'static str, v: f64) -> Result<f64, PlanError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(PlanError::setting(
            field,
            format!("{v} must be finite and > 0"),
        ))
    }
}

/// `v` if finite and ≥ 0, else a [`PlanError::Setting`] naming `field`.
fn nonnegative(field: &'static str, v: f64) -> Result<f64, PlanError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(PlanError::setting(
            field,
            format!("{v} must be finite and >= 0"),
        ))
    }
}

impl Request {
    /// Sampling step of the desired trajectory, s. Default 0.01.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The objective J minimised. Default [`Objective::Position`].
    pub fn objective(&self) -> Objective {
        self.objective
    }

    /// The optimiser. Default [`Method::LevenbergMarquardt`].
    pub fn method(&self) -> Method {
        self.method
    }

    /// Contribution ratios of the shape sets (Eqs. 28–30). Default body = 1
    /// ([`Contributions::body_only`]). Checked against the system when planning.
    pub fn contributions(&self) -> &Contributions {
        &self.contributions
    }

    /// Shape constraints (Sec. IV-C). Default none. Checked against the system when planning.
    pub fn constraints(&self) -> &[ShapeConstraint] {
        &self.constraints
    }

    /// Iteration limit. Default 100 (LM); Nelder–Mead gets 20 times as many.
    pub fn max_iters(&self) -> u64 {
        self.max_iters
    }

    /// Relative decrease of J at which LM stops. Default 1e-10.
    pub fn j_tolerance(&self) -> f64 {
        self.j_tolerance
    }

    /// Relative step at which LM stops. Default 1e-10.
    pub fn step_tolerance(&self) -> f64 {
        self.step_tolerance
    }

    /// Stop once J ≤ this (the paper's `J_thres`), in the objective's units. Default 0 (off).
    pub fn target_j(&self) -> f64 {
        self.target_j
    }

    /// LM's initial damping relative to `max diag(JᵀJ)`. Default 1e-9 (why: docs/planner.md,
    /// "Solver").
    pub fn lm_damping(&self) -> f64 {
        self.lm_damping
    }

    /// Linear-region and floor-contact limits (Sec. IV-E). Default [`LinearLimits::default`].
    pub fn limits(&self) -> LinearLimits {
        self.limits
    }

    /// Plan even when the initial plan leaves the linear region (the plan is then not flagged
    /// for it either). Default false.
    pub fn allow_nonlinear(&self) -> bool {
        self.allow_nonlinear
    }

    /// The sign of Algorithm 1, step 4. Default [`NetSign::Eq35`].
    pub fn net_sign(&self) -> NetSign {
        self.net_sign
    }

    /// Where the plan starts: `None` (the default) plans the whole desired motion from rest at
    /// its start, as the paper does; `Some` plans from a measured, possibly moving state
    /// ([`Start`], docs/replanning.md).
    pub fn start(&self) -> Option<&Start> {
        self.start.as_ref()
    }

    /// A gain to start the optimisation from instead of `K⁰_qx` (n_s × n_x, like
    /// [`Plan::k`](crate::Plan::k)), used when its J is lower than K⁰'s. Default `None`. A
    /// replanning loop passes the previous plan's gain: the problem changes little between
    /// replans, so the optimisation starts near its optimum (docs/replanning.md, "Warm start").
    /// Only the free rows are used (a constrained shape's row is fixed by its constraint);
    /// [`Method::K0Only`] ignores it.
    pub fn warm_start(&self) -> Option<&DMatrix<f64>> {
        self.warm_start.as_ref()
    }

    /// Sets the gain to start from ([`Request::warm_start`]; every entry finite, its size is
    /// checked against the system when planning).
    pub fn with_warm_start(mut self, k: Option<DMatrix<f64>>) -> Result<Self, PlanError> {
        if let Some(k) = &k
            && let Some(bad) = k.iter().find(|v| !v.is_finite())
        {
            return Err(PlanError::setting(
                "warm_start",
                format!("{bad} is not finite: every entry of the gain must be"),
            ));
        }
        self.warm_start = k;
        Ok(self)
    }

    /// Sets where the plan starts ([`Request::start`]; the start checked itself when built).
    pub fn with_start(mut self, start: Option<Start>) -> Self {
        self.start = start;
        self
    }

    /// Sets the sampling step, s (finite and > 0).
    pub fn with_dt(mut self, dt: f64) -> Result<Self, PlanError> {
        self.dt = positive("dt", dt)?;
        Ok(self)
    }

    /// Sets the objective.
    pub fn with_objective(mut self, objective: Objective) -> Self {
        self.objective = objective;
        self
    }

    /// Sets the optimiser.
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// Sets the contribution ratios.
    pub fn with_contributions(mut self, contributions: Contributions) -> Self {
        self.contributions = contributions;
        self
    }

    /// Sets the shape constraints (replacing any given before).
    pub fn with_constraints(mut self, constraints: Vec<ShapeConstraint>) -> Self {
        self.constraints = constraints;
        self
    }

    /// Sets the iteration limit (≥ 1).
    pub fn with_max_iters(mut self, max_iters: u64) -> Result<Self, PlanError> {
        if max_iters == 0 {
            return Err(PlanError::setting("max_iters", "must be >= 1"));
        }
        self.max_iters = max_iters;
        Ok(self)
    }

    /// Sets the relative J decrease at which LM stops (finite and ≥ 0).
    pub fn with_j_tolerance(mut self, j_tolerance: f64) -> Result<Self, PlanError> {
        self.j_tolerance = nonnegative("j_tolerance", j_tolerance)?;
        Ok(self)
    }

    /// Sets the relative step at which LM stops (finite and ≥ 0).
    pub fn with_step_tolerance(mut self, step_tolerance: f64) -> Result<Self, PlanError> {
        self.step_tolerance = nonnegative("step_tolerance", step_tolerance)?;
        Ok(self)
    }

    /// Sets the target J (finite and ≥ 0; 0 turns it off).
    pub fn with_target_j(mut self, target_j: f64) -> Result<Self, PlanError> {
        self.target_j = nonnegative("target_j", target_j)?;
        Ok(self)
    }

    /// Sets LM's relative initial damping (finite and > 0).
    pub fn with_lm_damping(mut self, lm_damping: f64) -> Result<Self, PlanError> {
        self.lm_damping = positive("lm_damping", lm_damping)?;
        Ok(self)
    }

    /// Sets the limits (each finite and > 0; the error names it as `limits.<field>`).
    pub fn with_limits(mut self, limits: LinearLimits) -> Result<Self, PlanError> {
        limits.check()?;
        self.limits = limits;
        Ok(self)
    }

    /// Sets whether to plan outside the linear region.
    pub fn with_allow_nonlinear(mut self, allow_nonlinear: bool) -> Self {
        self.allow_nonlinear = allow_nonlinear;
        self
    }

    /// Sets the sign of Algorithm 1, step 4.
    pub fn with_net_sign(mut self, net_sign: NetSign) -> Self {
        self.net_sign = net_sign;
        self
    }
}
