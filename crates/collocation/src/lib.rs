//! # shapeplan-collocation
//!
//! A direct-collocation baseline for the shape trajectory planner (Nagarajan & Hollis, IJRR
//! 2013, Sec. IV-F and Table II): the same tracking problem solved on the **full** dynamics
//! `M(q) q̈ + C(q, q̇) q̇ + G(q) = B τ` (Eq. 2) of any [`ShapeAcceleratedSystem`], with the states
//! `(q, q̇)` and the inputs `τ` at `N` collocation points as decision variables.
//!
//! - Transcriptions: trapezoidal or compressed Hermite–Simpson ([`Transcription`]).
//! - Objective: `Σ_k ‖p_k − p^d_k‖² + ε Σ_k ‖τ_k‖²`, `p` the world position
//!   ([`ShapeAcceleratedSystem::world_position`]), `ε` = [`CollocationSettings::epsilon`].
//! - Constraints: defects, start at rest on the path, optional rest at the end, `|φ| ≤ 30°` on
//!   every unactuated shape, optional torque bounds.
//! - Solver: SQP. Exact sparse constraint Jacobians (the core's forward-mode linearisation of
//!   the dynamics, `forward_dynamics_linearized`) assembled as
//!   clarabel CSC matrices; a convex QP per iteration (the objective's exact Hessian plus
//!   `δ I`, a constrained Gauss–Newton model), solved through its KKT system by one sparse
//!   LDLᵀ when no bound is active at its solution, else by clarabel; a backtracking filter (or
//!   ℓ1-merit) line search ([`Globalization`]); stops on the KKT residual and the violation
//!   (both ≤ 1e-6 by default).
//! - [`CollocationSettings`]: private fields with documented defaults, changed by validated `with_*`
//!   methods, so a bad value is refused where it is set. With the `serde` feature the plain
//!   enums ([`Transcription`], [`Globalization`]) (de)serialise under their kebab-case names.
//!
//! The crate does not know the planner: a planner-seeded start is an
//! [`InitialGuess::States`] built by the caller from the plan's sampled states.
//!
//! ```
//! use nalgebra::Vector2;
//! use shapeplan_cart_pole::CartPole;
//! use shapeplan_collocation::{collocate, CollocationError, InitialGuess, CollocationSettings, Status};
//! use shapeplan_trajectory::Trajectory;
//!
//! // Table II's problem (2 m in 5 s, nonic) on a coarse grid of 21 points.
//! let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0)?;
//! let settings = CollocationSettings::default().with_points(21)?;
//! let sol = collocate(&CartPole::default(), &line, &InitialGuess::Zero, &settings)?;
//! assert_eq!(sol.status, Status::Solved);
//! assert!(sol.violation <= 1e-6);
//! assert!(sol.rmse_world < 0.05);                       // tracks the line
//! assert!(sol.peak_lean_deg <= 30.0 + 1e-9);            // within the floor-contact bound
//! # Ok::<(), CollocationError>(())
//! ```
//!
//! Code map, one concept per module: `settings` (what a solve is asked to do), `desired` (the
//! path at the points), `guess` (where it starts), `dynamics` (forward dynamics and their
//! exact Jacobian at one point), `problem` (the transcribed NLP: layout, objective,
//! constraints, Jacobian structure, bounds), `sqp` (driver, one iteration, QP assembly and
//! solver, line searches, termination, best iterate), `observer` (progress, to the caller),
//! `solution` (what comes back).

#![warn(missing_docs)]

mod desired;
mod dynamics;
pub mod error;
mod guess;
mod nlp;
mod norms;
pub mod observer;
pub mod settings;
mod solution;
mod sqp;

pub use error::CollocationError;
pub use guess::InitialGuess;
pub use observer::Observer;
pub use settings::{CollocationSettings, Globalization, Transcription};
pub use solution::{Iteration, Solution, Status};

use nlp::Transcribed;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_trajectory::Trajectory;
use std::time::Instant;

/// Solves the tracking problem for `desired` on `sys` by direct collocation.
///
/// Errors are for bad input only (a non-finite path or guess, a malformed guess, a sideways
/// path for a planar system; settings are checked when they are set); how the solve went is
/// [`Solution::status`]. Progress goes nowhere; [`collocate_observed`] reports it.
pub fn collocate<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    desired: &Trajectory,
    guess: &InitialGuess,
    settings: &CollocationSettings,
) -> Result<Solution, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    collocate_observed(sys, desired, guess, settings, &mut ())
}

/// [`collocate`], telling `observer` of each accepted SQP step as the solve goes.
pub fn collocate_observed<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    desired: &Trajectory,
    guess: &InitialGuess,
    settings: &CollocationSettings,
    observer: &mut dyn Observer,
) -> Result<Solution, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let start = Instant::now();
    let pd = desired::sample(sys, desired, settings.points())?;
    let mut prob = Transcribed::<Sys, NX, NS, N>::new(sys, desired.duration(), pd, settings);
    let mut x0 = guess.variables::<Sys, NX, NS, N>(sys, &prob.b, &prob.t)?;
    nlp::project(&prob.bounded, &mut x0);
    let out = sqp::solve(&mut prob, x0, settings, observer)?;
    Ok(Solution::new(sys, &mut prob, out, start, settings))
}
