//! # shapeplan-sim
//!
//! Closed-loop simulation of the control architecture of Nagarajan & Hollis (IJRR 2013,
//! Fig. 4, Secs. III-C2 and IV-D) on the full nonlinear model, for any
//! [`ShapeAcceleratedSystem`](shapeplan_core::ShapeAcceleratedSystem). (The Section V
//! experiments, which run it on the ballbots, are in `shapeplan-paper`.)
//!
//! - [`dynamics`]: forward dynamics `q̈ = M⁻¹(τ_full − C q̇ − G)` of any
//!   [`ShapeAcceleratedSystem`](shapeplan_core::ShapeAcceleratedSystem), energy, body Jacobians.
//! - [`integrator`]: fixed-step RK4 (chosen by an accuracy test) and semi-implicit Euler.
//! - [`plant`]: friction, pushes, seeded sensor noise, initial offsets.
//! - [`control`]: balancing LQR derived from the model, split exactly into Fig. 4's outer-loop
//!   PD (compensation shapes, Eq. 36, saturated) and balancing controller; computed-torque +
//!   PID arm controllers.
//! - [`closed_loop`]: the loop itself ([`simulate`]), with logs and metrics.
//! - [`driven`]: a loop whose reference the caller gives at every tick ([`simulate_driven`]),
//!   for loops whose desired trajectory changes (closed-loop navigation).
//! - [`replan`]: the planner in the loop, from the measured state ([`simulate_replanning`],
//!   docs/replanning.md).
//! - [`estimate`]: the state estimate a replan may start from (`Replan::estimate`).
//! - [`stability`]: the designed loops checked for discrete-time stability at the control
//!   rate before a run, a stable rate chosen for the default one where it is not.
//! - [`setup`]: one run's plant/model [`Mismatch`] (generic, by the kind of each parameter),
//!   plant options and settings ([`Setup`]).
//!
//! ## Example: the planar ballbot follows a planned 0.5 m line, closed loop
//!
//! ```
//! use nalgebra::Vector2;
//! use shapeplan_planar_ballbot::PlanarBallbot;
//! use shapeplan_planner::{plan, Request};
//! use shapeplan_sim::{simulate, PlanReference, PlantOptions, LoopSettings};
//! use shapeplan_trajectory::Trajectory;
//!
//! let sys = PlanarBallbot::default();
//! let line = Trajectory::line(Vector2::zeros(), Vector2::new(0.5, 0.0), 2.5).unwrap();
//! let p = plan(&sys, &line, &Request::default()).unwrap();
//! let reference = PlanReference::<1, 1, 2>::from_plan(&p).unwrap();
//! // Start 3 cm behind the plan: the outer loop pulls the robot back onto it.
//! let plant = PlantOptions { initial_offset: [-0.03, 0.0], ..Default::default() };
//! // 1 s of standing still after the plan ends (the default is 2 s).
//! let settings = LoopSettings { tail: 1.0, ..LoopSettings::default() };
//! let run = simulate(&sys, &sys, &reference, &plant, &settings).unwrap();
//! assert_eq!(run.status.as_str(), "completed");
//! assert!(run.metrics.final_error < 0.005, "{:?}", run.metrics);
//! ```

#![warn(missing_docs)]

pub mod closed_loop;
pub mod control;
pub mod driven;
pub mod dynamics;
pub mod estimate;
pub mod integrator;
pub mod plant;
pub mod replan;
pub mod setup;
pub mod stability;

pub use closed_loop::{
    LoopSettings, Metrics, PlanReference, Sample, SimResult, SimStatus, simulate,
};
pub use control::{
    BalanceGains, Command, CompensationLimits, ControlSettings, Controller, LqrWeights, RefState,
};
pub use driven::simulate_driven;
pub use integrator::Integrator;
pub use plant::{Friction, Noise, PlantFriction, PlantOptions, Push, Rng};
pub use replan::{
    AnchorPlan, AnchoredShapes, BLEND, DRIFT, HOLD_BLEND, Prediction, Replan, ReplanErrors,
    ReplanStats, SHAPE_BLEND, ShapeAnchor, ShapeStart, Timing, simulate_replanning,
};
pub use setup::{Mismatch, Setup};
pub use shapeplan_planner::BlendKind;

use shapeplan_core::ModelError;
use shapeplan_planner::PlanError;
use shapeplan_trajectory::TrajectoryError;
use thiserror::Error;

/// Why a simulation or scenario could not be run.
#[derive(Debug, Error)]
pub enum SimError {
    /// A setting or option is out of range.
    #[error("setting `{field}`: {reason}")]
    Setting {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The mass matrix could not be factorised (the state left the model's domain).
    #[error("mass matrix not positive definite (or non-finite forces) at q = {at:?}")]
    Singular {
        /// The configuration.
        at: Vec<f64>,
    },
    /// The designed loops are unstable at the control rate on the nominal linear model.
    #[error("setting `control_hz`: the controllers designed at {} Hz are unstable on the nominal linearised model (discrete closed-loop spectral radius {radius:.4} >= 1); {}", rate_text(*control_hz), needed_text(*needed, *integration_hz))]
    Unstable {
        /// The rate, Hz.
        control_hz: f64,
        /// The integration rate, Hz.
        integration_hz: f64,
        /// The closed loop's spectral radius.
        radius: f64,
        /// The lowest stable rate found ([`stability::needed_rate`]), Hz.
        needed: Option<f64>,
    },
    /// The controller design failed.
    #[error("controller design: {reason}")]
    Design {
        /// Why.
        reason: String,
    },
    /// The model refused an input.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The planner refused the scenario.
    #[error("planning: {0}")]
    Plan(#[from] PlanError),
    /// A scenario trajectory is invalid.
    #[error("trajectory: {0}")]
    Trajectory(#[from] TrajectoryError),
}

/// A rate as messages write it: at most 3 decimals, no trailing zeros (`666.667`, `500`).
pub fn rate_text(hz: f64) -> String {
    let s = format!("{hz:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn needed_text(needed: Option<f64>, fast: f64) -> String {
    let integration_hz = rate_text(fast);
    match needed {
        Some(hz) if hz <= fast => format!(
            "{} Hz is stable (the lowest rate above it that integration_hz, {integration_hz} Hz, is a whole multiple of)",
            rate_text(hz)
        ),
        Some(hz) => format!(
            "no rate up to integration_hz ({integration_hz} Hz) is stable: it needs {0} Hz, with integration_hz raised to {0} Hz",
            rate_text(hz)
        ),
        None => format!(
            "no rate up to {} Hz is stable",
            rate_text(fast * stability::MAX_RATE_FACTOR as f64)
        ),
    }
}
