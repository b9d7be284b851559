//! A finished plan ([`Plan`]) and how its optimisation ended ([`Status`]). A plan is built
//! complete, once, from the prepared data, the optimised gain and the solver's outcome.

use crate::limits::feasibility;
use crate::{Objective, PlanError, PlanProblem, Prepared, Request, integrate};
use nalgebra::{DMatrix, SMatrix, SVector};
use shapeplan_core::ShapeAcceleratedSystem;
use std::time::{Duration, Instant};

/// How the optimisation ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// A tolerance was met (the reason says which).
    Converged(String),
    /// The iteration limit was reached first.
    MaxIterations,
    /// The optimiser failed (the reason says why); the result holds the best iterate.
    Failed(String),
}

impl Status {
    /// `converged`, `max_iterations` or `failed`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Converged(_) => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Failed(_) => "failed",
        }
    }
}

/// A plan: the gain, the sampled trajectories and how well they track. Time series are
/// matrices with one row per sample.
#[derive(Clone, Debug)]
pub struct Plan {
    /// How the optimisation ended.
    pub status: Status,
    /// Iterations taken.
    pub iterations: u64,
    /// J per iteration, starting with J at the start gain (K⁰, or [`Request::warm_start`] when
    /// its J is lower; with [`Method::InitialGuess`](crate::Method::InitialGuess) always K⁰).
    pub j_history: Vec<f64>,
    /// Final J (objective units: m² for position, (m/s²)² for acceleration).
    pub j: f64,
    /// Wall time of the optimisation (preparation included).
    pub wall_time: Duration,
    /// How often the plan evaluated Γ over all samples (what its compute limit counts,
    /// docs/benchmarks.md "Compute limit").
    pub evaluations: Evaluations,
    /// The objective used.
    pub objective: Objective,
    /// The optimised gain (n_s × n_x).
    pub k: DMatrix<f64>,
    /// The initial gain K⁰_qx.
    pub k0: DMatrix<f64>,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Planned `q_s^p`, `q̇_s^p`, `q̈_s^p` (samples × n_s).
    pub qs: [DMatrix<f64>; 3],
    /// Resulting `q̈_x^p` (samples × n_x).
    pub qx_ddot: DMatrix<f64>,
    /// Planned `q_x^p` (samples × n_x).
    pub qx: DMatrix<f64>,
    /// Desired `q_x^d` (samples × n_x).
    pub qx_desired: DMatrix<f64>,
    /// Planned world position (samples × n_x), e.g. `x_w = r_w(θ + φ)`.
    pub world: DMatrix<f64>,
    /// Desired world position (samples × n_x).
    pub world_desired: DMatrix<f64>,
    /// RMS of the world-position error, m.
    pub rmse_world: f64,
    /// RMS of the `q_x` error in metres (`r_w θ` for ballbots; equal to `rmse_world` for a cart).
    pub rmse_theta: f64,
    /// Peak |q_s^p| per shape, rad.
    pub peak_shape: Vec<f64>,
    /// Peak |q̈_x^p| per position variable (world units, m/s²).
    pub peak_acceleration: Vec<f64>,
    /// False when the plan is not executable: the body leans beyond the floor-contact angle, or
    /// (unless `allow_nonlinear`) a planned shape leaves its linear region.
    pub feasible: bool,
    /// Human-readable notes (e.g. why infeasible).
    pub warnings: Vec<String>,
}

/// How many passes over the samples a plan made: each residual (or cost) evaluation evaluates
/// Γ (Eq. 9) once per sample, each Jacobian evaluation its derivatives once per sample. The
/// plan's compute limit is `samples × (residuals · t_Γ + jacobians · t_∂Γ)` with the times of
/// the `gamma` bench (docs/benchmarks.md "Compute limit").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Evaluations {
    /// Residual evaluations: Γ on every sample (the initial gain's and the final plan's
    /// included).
    pub residuals: u64,
    /// Jacobian evaluations: Γ's derivatives on every sample.
    pub jacobians: u64,
}

/// What the optimiser reports: everything of a [`Plan`] that is not sampled from the gain.
pub(crate) struct Outcome {
    /// How it ended.
    pub status: Status,
    /// Iterations taken.
    pub iterations: u64,
    /// J per accepted iterate, starting with J at the start gain, without repeats.
    pub j_history: Vec<f64>,
    /// J at the optimised gain.
    pub j: f64,
    /// Passes over the samples so far (the final plan's own pass is added when it is built).
    pub evaluations: Evaluations,
}

fn to_dmatrix<const K: usize>(rows: &[SVector<f64, K>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), K, |i, j| rows[i][j])
}

fn rms<const K: usize>(a: &[SVector<f64, K>], b: &[SVector<f64, K>]) -> f64 {
    let ss: f64 = a.iter().zip(b).map(|(x, y)| (x - y).norm_squared()).sum();
    (ss / a.len() as f64).sqrt()
}

impl Plan {
    /// The plan of gain `k` (Eqs. 31–32 sampled, then integrated), with the solver's `outcome`;
    /// `start` is when planning began, for [`Plan::wall_time`].
    pub(crate) fn assemble<Sys, const NX: usize, const NS: usize, const N: usize>(
        sys: &Sys,
        prep: &Prepared<NX, NS>,
        k: &SMatrix<f64, NS, NX>,
        k0: &SMatrix<f64, NS, NX>,
        req: &Request,
        outcome: Outcome,
        start: Instant,
    ) -> Result<Plan, PlanError>
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let m = prep.net.len();
        let acc = PlanProblem { sys, prep }
            .accelerations::<N>(k)
            .ok_or(PlanError::Singular)?;
        let qx = integrate(&acc, prep.pos_desired[0], prep.vel0, prep.dt);
        let shapes: Vec<[SVector<f64, NS>; 3]> = (0..m).map(|i| prep.shapes(k, i)).collect();
        let world: Vec<SVector<f64, NX>> = (0..m)
            .map(|i| sys.world_position(&qx[i], &shapes[i][0]))
            .collect();
        let world_d: Vec<SVector<f64, NX>> = prep
            .pos_desired
            .iter()
            .map(|q| sys.world_position(q, &SVector::zeros()))
            .collect();
        let scaled = |v: &[SVector<f64, NX>]| -> Vec<SVector<f64, NX>> {
            v.iter().map(|x| x.component_mul(&prep.scale)).collect()
        };
        let peak_shape: Vec<f64> = (0..NS)
            .map(|r| shapes.iter().map(|s| s[0][r].abs()).fold(0.0, f64::max))
            .collect();
        let peak_acceleration: Vec<f64> = (0..NX)
            .map(|r| {
                acc.iter()
                    .map(|a| (a[r] * prep.scale[r]).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let (feasible, warnings) = feasibility(
            sys,
            &req.limits(),
            req.allow_nonlinear(),
            &peak_shape,
            &prep.free,
        );
        let col = |o: usize| DMatrix::from_fn(m, NS, |i, r| shapes[i][o][r]);
        let Outcome {
            status,
            iterations,
            j_history,
            j,
            evaluations,
        } = outcome;
        Ok(Plan {
            status,
            iterations,
            j_history,
            j,
            objective: prep.objective,
            k: DMatrix::from_column_slice(NS, NX, k.as_slice()),
            k0: DMatrix::from_column_slice(NS, NX, k0.as_slice()),
            t: (0..m).map(|i| i as f64 * prep.dt).collect(),
            qs: [col(0), col(1), col(2)],
            qx_ddot: to_dmatrix(&acc),
            qx: to_dmatrix(&qx),
            qx_desired: to_dmatrix(&prep.pos_desired),
            world: to_dmatrix(&world),
            world_desired: to_dmatrix(&world_d),
            rmse_world: rms(&world, &world_d),
            rmse_theta: rms(&scaled(&qx), &scaled(&prep.pos_desired)),
            peak_shape,
            peak_acceleration,
            feasible,
            warnings,
            // The accelerations above are one more pass of Γ over the samples.
            evaluations: Evaluations {
                residuals: evaluations.residuals + 1,
                ..evaluations
            },
            // Last, so the wall time includes building this result (fields are evaluated in
            // the order written).
            wall_time: start.elapsed(),
        })
    }
}
