//! # shapeplan-collocation
//!
//! A direct-collocation baseline for the shape trajectory planner (Nagarajan & Hollis, IJRR
//! 2013, Sec. IV-F and Table II): the same tracking problem solved on the **full** dynamics
//! `M(q) q̈ + C(q, q̇) q̇ + G(q) = B τ` (Eq. 2) of any [`ShapeAcceleratedSystem`], with the states
//! `(q, q̇)` and the inputs `τ` at `N` collocation points as decision variables.
//!
//! - Transcriptions: trapezoidal or compressed Hermite–Simpson ([`Transcription`]).
//! - Objective: `Σ_k ‖p_k − p^d_k‖² + ε Σ_k ‖τ_k‖²`, `p` the world position
//!   ([`ShapeAcceleratedSystem::world_position`]), `ε` = [`Settings::epsilon`].
//! - Constraints: defects, start at rest on the path, optional rest at the end, `|φ| ≤ 30°` on
//!   every unactuated shape, optional torque bounds.
//! - Solver: SQP. Exact sparse constraint Jacobians by forward-mode AD (num-dual) assembled as
//!   clarabel CSC matrices; a convex QP per iteration (the objective's exact Hessian plus
//!   `δ I`, a constrained Gauss–Newton model) solved by clarabel; a backtracking filter (or
//!   ℓ1-merit) line search ([`Globalization`]); stops on the KKT residual and the violation
//!   (both ≤ 1e-6 by default).
//! - [`Settings`]: private fields with documented defaults, changed by validated `with_*`
//!   methods, so a bad value is refused where it is set. With the `serde` feature the plain
//!   enums ([`Transcription`], [`Globalization`]) (de)serialise under their kebab-case names.
//!
//! The crate does not know the planner: a planner-seeded start is an
//! [`InitialGuess::States`] built by the caller from the plan's sampled states.
//!
//! ```
//! use nalgebra::Vector2;
//! use shapeplan_cart_pole::CartPole;
//! use shapeplan_collocation::{collocate, CollocationError, InitialGuess, Settings, Status};
//! use shapeplan_trajectory::Trajectory;
//!
//! // Table II's problem (2 m in 5 s, nonic) on a coarse grid of 21 points.
//! let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0)?;
//! let settings = Settings::default().with_points(21)?;
//! let sol = collocate(&CartPole::default(), &line, &InitialGuess::Zero, &settings)?;
//! assert_eq!(sol.status, Status::Solved);
//! assert!(sol.violation <= 1e-6);
//! assert!(sol.rmse_world < 0.05);                       // tracks the line
//! assert!(sol.peak_lean_deg <= 30.0 + 1e-9);            // within the floor-contact bound
//! # Ok::<(), CollocationError>(())
//! ```

#![warn(missing_docs)]

mod dynamics;
pub mod error;
mod guess;
mod norms;
mod problem;
pub mod settings;
mod sqp;

pub use error::CollocationError;
pub use guess::InitialGuess;
pub use settings::{Globalization, Settings, Transcription};

use nalgebra::{DMatrix, SMatrix, SVector};
use problem::Transcribed;
use shapeplan_core::{Role, ShapeAcceleratedSystem, check_finite};
use shapeplan_trajectory::Trajectory;
use std::time::{Duration, Instant};

/// How the SQP ended. Non-convergence is a status, not an error.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// KKT residual and violation within tolerance.
    Solved,
    /// The iteration limit came first; the solution holds the best iterate.
    MaxIterations,
    /// A QP (the constraints linearised at an iterate, with the bounds) has no solution, e.g.
    /// bounds that cannot be met; the solution holds the best iterate.
    Infeasible,
    /// Something else stopped the solve (the reason says what); best iterate returned.
    Failed(String),
}

impl Status {
    /// `solved`, `max_iterations`, `infeasible` or `failed`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::MaxIterations => "max_iterations",
            Status::Infeasible => "infeasible",
            Status::Failed(_) => "failed",
        }
    }
}

/// One SQP iteration, as logged (values at the iterate the QP was built at).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iteration {
    /// 1-based iteration number.
    pub iteration: usize,
    /// Objective `f` at the iterate.
    pub objective: f64,
    /// `‖c‖∞` at the iterate.
    pub violation: f64,
    /// Where `‖c‖∞` is attained, s: 0 for the initial state, the midpoint of the interval for
    /// a dynamic defect, `T` for the end-rest rows. Shows which part of the horizon gates
    /// convergence (on Table II's problem: the free end, docs/collocation.md).
    pub worst_time: f64,
    /// Scaled KKT stationarity residual at the iterate.
    pub kkt: f64,
    /// Accepted step length.
    pub step: f64,
    /// Interior-point iterations clarabel took for the QP.
    pub qp_iterations: u32,
    /// Wall time of the QP solve (clarabel's own timer), s.
    pub qp_seconds: f64,
}

/// The result of a collocation solve. Trajectories have one row per collocation point.
#[derive(Clone, Debug)]
pub struct Solution {
    /// How the solve ended.
    pub status: Status,
    /// SQP iterations (accepted steps).
    pub iterations: usize,
    /// Objective `Σ ‖p − p^d‖² + ε Σ ‖τ‖²`.
    pub objective: f64,
    /// The tracking part `Σ ‖p − p^d‖²`, m².
    pub tracking: f64,
    /// Largest equality-constraint violation `‖c‖∞` of the returned iterate (bounds are
    /// always met); NaN if the dynamics are undefined there.
    pub violation: f64,
    /// Scaled KKT residual at the last QP solved (of the returned iterate when solved).
    pub kkt: f64,
    /// Wall time, set-up included.
    pub wall_time: Duration,
    /// Transcription used.
    pub transcription: Transcription,
    /// Collocation times, s.
    pub t: Vec<f64>,
    /// `q` (points × n).
    pub q: DMatrix<f64>,
    /// `q̇` (points × n).
    pub qd: DMatrix<f64>,
    /// Inputs `τ` (points × n_s).
    pub tau: DMatrix<f64>,
    /// World position (points × n_x).
    pub world: DMatrix<f64>,
    /// Desired world position (points × n_x).
    pub world_desired: DMatrix<f64>,
    /// RMS of the world-position error at the collocation points, m.
    pub rmse_world: f64,
    /// Largest |unactuated shape| (body lean), degrees.
    pub peak_lean_deg: f64,
    /// Per-iteration log.
    pub history: Vec<Iteration>,
}

/// Solves the tracking problem for `desired` on `sys` by direct collocation.
///
/// Errors are for bad input only (a non-finite path or guess, a malformed guess, a sideways
/// path for a planar system; settings are checked when they are set); how the solve went is
/// [`Solution::status`].
pub fn collocate<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    desired: &Trajectory,
    guess: &InitialGuess,
    settings: &Settings,
) -> Result<Solution, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let start = Instant::now();
    let duration = desired.duration();
    let pts = settings.points();
    let pd: Vec<SVector<f64, NX>> = (0..pts)
        .map(|k| {
            let p = desired.eval(duration * k as f64 / (pts - 1) as f64).d[0];
            SVector::from_fn(|i, _| p[i])
        })
        .collect();
    for (k, p) in pd.iter().enumerate() {
        check_finite(&format!("desired position at point {k}"), p.as_slice())?;
    }
    if NX == 1 {
        let max_y = (0..pts)
            .map(|k| {
                desired.eval(duration * k as f64 / (pts - 1) as f64).d[0]
                    .y
                    .abs()
            })
            .fold(0.0, f64::max);
        if max_y > 0.0 {
            return Err(CollocationError::NotPlanar {
                system: sys.name().into(),
                max_y,
            });
        }
    }
    let mut prob = Transcribed::<Sys, NX, NS, N>::new(sys, duration, pd, settings);
    let mut x0 = guess.variables::<Sys, NX, NS, N>(sys, &prob.b, &prob.t)?;
    // Start inside the bounds (as interior-point NLP solvers do): the QP keeps every later
    // iterate there, so the merit function only measures the equality constraints.
    for bd in &prob.bounded {
        x0[bd.var] = x0[bd.var].clamp(bd.lo, bd.hi);
    }
    let out = sqp::solve(&mut prob, x0, settings)?;
    let x = &out.x;
    // The violation of the iterate returned (the best one when the solve did not converge).
    let mut c = vec![0.0; prob.n_eq()];
    let violation = if prob.constraints(x, &mut c) {
        c.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    } else {
        f64::NAN
    };
    let (objective, tracking) = prob.objective(x);
    let rows = |f: &dyn Fn(usize, usize) -> f64, cols: usize| DMatrix::from_fn(pts, cols, f);
    let q = rows(&|k, j| x[k * prob.w() + j], N);
    let qd = rows(&|k, j| x[k * prob.w() + N + j], N);
    let tau = rows(&|k, j| x[k * prob.w() + 2 * N + j], NS);
    let s: SMatrix<f64, NX, N> = prob.s;
    let world = rows(&|k, r| (s * prob.q(x, k))[r], NX);
    let world_desired = rows(&|k, r| prob.pd[k][r], NX);
    let lean: Vec<usize> = sys
        .coordinates()
        .iter()
        .enumerate()
        .filter(|(_, c)| c.role == Role::UnactuatedShape)
        .map(|(i, _)| i)
        .collect();
    let peak_lean_deg = (0..pts)
        .flat_map(|k| lean.iter().map(move |&j| (k, j)))
        .map(|(k, j)| q[(k, j)].abs().to_degrees())
        .fold(0.0, f64::max);
    Ok(Solution {
        status: out.status,
        iterations: out.iterations,
        objective,
        tracking,
        violation,
        kkt: out.kkt,
        wall_time: start.elapsed(),
        transcription: settings.transcription(),
        t: prob.t.clone(),
        q,
        qd,
        tau,
        world,
        world_desired,
        rmse_world: (tracking / pts as f64).sqrt(),
        peak_lean_deg,
        history: out.history,
    })
}
