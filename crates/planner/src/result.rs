//! A finished plan ([`Plan`]) and how its optimisation ended ([`Status`]). A plan is built
//! complete, once, from the prepared data, the optimised gain and the solver's outcome.

use crate::limits::feasibility;
use crate::problem::step;
use crate::{Objective, PlanError, PlanResiduals, Prepared, Request};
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
    /// its J is lower; with [`Method::K0Only`](crate::Method::K0Only) always K⁰).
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
    /// Each shape's linear-region bound (Sec. IV-E, the request's limits), degrees, what
    /// [`Self::peak_shape`] is reported against; `None` on a constrained shape (Sec. IV-C: it
    /// follows its profile, which no linear region bounds).
    pub shape_bound_deg: Vec<Option<f64>>,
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
    /// Passes over the samples so far (a pass for the final plan is added when it needs one).
    pub evaluations: Evaluations,
}

impl Plan {
    /// The plan of gain `k` (Eqs. 31–32 sampled, then integrated), with the solver's `outcome`;
    /// `acc` are `q̈_x^p` at `k` when the optimiser has them (else one more pass of Γ over the
    /// samples computes them); `start` is when planning began, for [`Plan::wall_time`]. Every
    /// matrix is written once, in one loop over the samples.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble<Sys, const NX: usize, const NS: usize, const N: usize>(
        sys: &Sys,
        prep: &Prepared<NX, NS>,
        k: &SMatrix<f64, NS, NX>,
        k0: &SMatrix<f64, NS, NX>,
        req: &Request,
        outcome: Outcome,
        acc: Option<Vec<SVector<f64, NX>>>,
        start: Instant,
    ) -> Result<Plan, PlanError>
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let m = prep.net.len();
        let (acc, passes) = match acc {
            Some(acc) => (acc, 0),
            None => {
                let acc = PlanResiduals { sys, prep }
                    .accelerations::<N>(k)
                    .ok_or(PlanError::Singular)?;
                (acc, 1)
            }
        };
        let mut qs = [(); 3].map(|_| DMatrix::zeros(m, NS));
        let [
            mut qx_ddot,
            mut qx,
            mut qx_desired,
            mut world,
            mut world_desired,
        ] = [(); 5].map(|_| DMatrix::zeros(m, NX));
        let mut peak_shape = vec![0.0_f64; NS];
        let mut peak_acceleration = vec![0.0_f64; NX];
        // Sums of squared errors, in sample order.
        let (mut ss_world, mut ss_theta) = (0.0_f64, 0.0_f64);
        // `integrate`'s recurrence from the desired initial conditions.
        let dt = prep.dt;
        let (mut x, mut v) = (prep.pos0, prep.vel0);
        for i in 0..m {
            if i > 0 {
                step(&mut x, &mut v, acc[i - 1], acc[i], dt);
            }
            let shapes = prep.shapes(k, i);
            let d = &prep.pos_desired[i];
            let w = sys.world_position(&x, &shapes[0]);
            let wd = sys.world_position(d, &SVector::zeros());
            ss_world += (w - wd).norm_squared();
            ss_theta +=
                (x.component_mul(&prep.scale) - d.component_mul(&prep.scale)).norm_squared();
            for (o, s) in shapes.iter().enumerate() {
                for r in 0..NS {
                    qs[o][(i, r)] = s[r];
                }
            }
            for r in 0..NS {
                peak_shape[r] = peak_shape[r].max(shapes[0][r].abs());
            }
            for c in 0..NX {
                qx_ddot[(i, c)] = acc[i][c];
                qx[(i, c)] = x[c];
                qx_desired[(i, c)] = d[c];
                world[(i, c)] = w[c];
                world_desired[(i, c)] = wd[c];
                peak_acceleration[c] = peak_acceleration[c].max((acc[i][c] * prep.scale[c]).abs());
            }
        }
        let rms = |ss: f64| (ss / m as f64).sqrt();
        let (feasible, warnings) = feasibility(
            sys,
            &req.limits(),
            req.allow_nonlinear(),
            &peak_shape,
            &prep.free,
        );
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
            qs,
            qx_ddot,
            qx,
            qx_desired,
            world,
            world_desired,
            rmse_world: rms(ss_world),
            rmse_theta: rms(ss_theta),
            peak_shape,
            shape_bound_deg: req
                .limits()
                .shape_bounds_deg(sys)
                .into_iter()
                .enumerate()
                .map(|(i, b)| (!req.constraints().iter().any(|c| c.shape == i)).then_some(b))
                .collect(),
            peak_acceleration,
            feasible,
            warnings,
            // Without the optimiser's accelerations, one more pass of Γ over the samples.
            evaluations: Evaluations {
                residuals: evaluations.residuals + passes,
                ..evaluations
            },
            // Last, so the wall time includes building this result (fields are evaluated in
            // the order written).
            wall_time: start.elapsed(),
        })
    }
}
