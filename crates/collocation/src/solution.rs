//! The result of a solve: how it ended ([`Status`]), the per-iteration log ([`Iteration`]),
//! and the [`Solution`], built complete once from the iterate the SQP returns.

use crate::nlp::Transcribed;
use crate::norms::inf_norm;
use crate::settings::{CollocationSettings, Transcription};
use crate::sqp::Outcome;
use nalgebra::{DMatrix, SMatrix};
use shapeplan_core::{Role, ShapeAcceleratedSystem};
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
    /// Interior-point iterations clarabel took for the QP; 0 when the QP was solved by the
    /// equality-only fast path (no bound active at its solution: one KKT factorisation).
    pub qp_iterations: u32,
    /// Wall time of the QP solve (clarabel's own timer, or the fast path's), s.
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
    /// Peak |q_s| per shape, degrees.
    pub peak_shape_deg: Vec<f64>,
    /// Each shape's bound in the solve, degrees ([`CollocationSettings::shape_bounds_deg`]), what
    /// [`Self::peak_shape_deg`] is reported against.
    pub shape_bound_deg: Vec<f64>,
    /// Per-iteration log.
    pub history: Vec<Iteration>,
}

impl Solution {
    /// The solution at the iterate of `out` on `prob`; `start` is when the solve began (the
    /// wall time includes the set-up); `settings` gave the bounds.
    pub(crate) fn new<Sys, const NX: usize, const NS: usize, const N: usize>(
        sys: &Sys,
        prob: &mut Transcribed<'_, Sys, NX, NS, N>,
        out: Outcome,
        start: Instant,
        settings: &CollocationSettings,
    ) -> Self
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let pts = prob.points;
        let x = &out.x;
        // The violation of the iterate returned (the best one when the solve did not converge).
        let mut c = vec![0.0; prob.n_eq()];
        let violation = if prob.constraints(x, &mut c) {
            inf_norm(&c)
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
        let peak_shape_deg = (NX..N)
            .map(|j| {
                (0..pts)
                    .map(|k| q[(k, j)].abs().to_degrees())
                    .fold(0.0, f64::max)
            })
            .collect();
        Solution {
            status: out.status,
            iterations: out.iterations,
            objective,
            tracking,
            violation,
            kkt: out.kkt,
            wall_time: start.elapsed(),
            transcription: prob.transcription,
            t: prob.t.clone(),
            q,
            qd,
            tau,
            world,
            world_desired,
            rmse_world: (tracking / pts as f64).sqrt(),
            peak_lean_deg,
            peak_shape_deg,
            shape_bound_deg: settings.shape_bounds_deg(sys),
            history: out.history,
        }
    }
}
