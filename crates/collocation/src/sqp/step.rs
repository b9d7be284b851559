//! One SQP iteration: linearise at the iterate, solve the QP, test for termination, search
//! along the QP's step and move.

use super::assembly::QpAssembly;
use super::best::Best;
use super::kkt::EqualityKkt;
use super::line_search::{self, Base, LineSearch, Trial};
use super::qp::{QpSolver, stop_status};
use super::termination::{Termination, kkt_residual};
use crate::error::CollocationError;
use crate::nlp::{Transcribed, block_cols};
use crate::norms::{inf_norm_at, l1_norm};
use crate::settings::CollocationSettings;
use crate::{Iteration, Status};
use shapeplan_core::ShapeAcceleratedSystem;

/// What the iterations carry from one to the next (argmin's `IterState`).
pub(super) struct SqpState {
    /// The current iterate (inside the bounds).
    pub x: Vec<f64>,
    /// Accepted steps so far.
    pub iterations: usize,
    /// KKT residual at the last QP solved (infinite before the first).
    pub kkt: f64,
    /// The best iterate evaluated so far.
    pub best: Best,
}

impl SqpState {
    /// The state at the start `x`.
    pub(super) fn new(x: Vec<f64>) -> Self {
        Self {
            x,
            iterations: 0,
            kkt: f64::INFINITY,
            best: Best::default(),
        }
    }
}

/// How an iteration ended.
pub(super) enum Next {
    /// A step was taken: the log entry of the iterate it was taken from.
    Accepted(Iteration),
    /// The solve ends, with this status.
    Stop(Status),
}

/// The SQP's per-solve machinery: the problem, the QP's data and solver, the line search,
/// the stopping tests and every buffer an iteration needs (allocated once).
pub(super) struct SqpStep<'p, 's, Sys, L, const NX: usize, const NS: usize, const N: usize> {
    prob: &'p mut Transcribed<'s, Sys, NX, NS, N>,
    asm: QpAssembly,
    /// The equality-only fast path, tried first.
    kkt: EqualityKkt,
    /// clarabel, for the QPs the fast path cannot solve (a bound active).
    qp: QpSolver,
    search: L,
    termination: Termination,
    violation_tol: f64,
    min_step: f64,
    /// `c(x)`.
    c: Vec<f64>,
    /// The intervals' dense defect blocks at `x`.
    blocks: Vec<f64>,
    /// `∇f + Aᵀz`.
    stat: Vec<f64>,
    trial: Trial,
}

impl<'p, 's, Sys, L, const NX: usize, const NS: usize, const N: usize>
    SqpStep<'p, 's, Sys, L, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
    L: LineSearch,
{
    /// Lays the QP out for `prob` and allocates the buffers.
    pub(super) fn new(
        prob: &'p mut Transcribed<'s, Sys, NX, NS, N>,
        st: &CollocationSettings,
        search: L,
    ) -> Self {
        let (nv, neq) = (prob.n_var(), prob.n_eq());
        let block_size = 2 * N * block_cols::<N, NS>();
        let asm = QpAssembly::new(prob, st.regularization());
        Self {
            kkt: EqualityKkt::new(&asm, prob.kkt_order()),
            asm,
            qp: QpSolver::default(),
            search,
            termination: Termination::new(st),
            violation_tol: st.violation_tol(),
            min_step: st.min_step(),
            c: vec![0.0; neq],
            blocks: vec![0.0; (prob.points - 1) * block_size],
            stat: vec![0.0; nv],
            trial: Trial::new(nv, neq),
            prob,
        }
    }

    /// One iteration from `state.x`. The iterate is offered to `state.best` once evaluated,
    /// and `state.kkt` is that of the QP solved there; on an accepted step `state.x` moves.
    /// Errors only if clarabel refuses the problem data.
    pub(super) fn next_iter(&mut self, state: &mut SqpState) -> Result<Next, CollocationError> {
        let x = &state.x;
        if !self.prob.linearize(x, &mut self.c, &mut self.blocks) {
            return Ok(Next::Stop(Status::Failed(
                "dynamics undefined at the iterate (M not positive definite or non-finite)".into(),
            )));
        }
        let (f, _) = self.prob.objective(x);
        // The violation and where it sits (see `Iteration::worst_time`).
        let (viol, worst_row) = inf_norm_at(&self.c);
        let worst_time = self.prob.row_time(worst_row);
        let feasible = viol <= self.violation_tol;
        state.best.offer(feasible, f, viol, x);
        self.prob.gradient(x, self.asm.q_mut());
        self.asm.fill(&self.blocks, &self.c, x);
        // The equality-only QP first: when its step keeps every bound it is the QP's
        // solution (super::kkt); else clarabel.
        let clock = std::time::Instant::now();
        let (d, z, qp_iterations, qp_seconds) = if self.kkt.solve(&self.asm) {
            let seconds = clock.elapsed().as_secs_f64();
            (&self.kkt.d[..], &self.kkt.z[..], 0, seconds)
        } else {
            let qp = self.qp.solve(&self.asm)?;
            if let Some(status) = stop_status(qp.status) {
                return Ok(Next::Stop(status));
            }
            (&qp.x[..], &qp.z[..], qp.iterations, qp.solve_time)
        };
        self.asm.stationarity(z, &mut self.stat);
        state.kkt = kkt_residual(&self.stat, self.asm.q());
        if let Some(status) = self
            .termination
            .check(state.kkt, feasible, state.iterations)
        {
            return Ok(Next::Stop(status));
        }
        self.search.start(&Base {
            objective: f,
            theta: l1_norm(&self.c),
            slope: self.asm.q().iter().zip(d).map(|(a, b)| a * b).sum(),
            eq_multipliers: self.asm.equality_part(z),
        });
        let Some(alpha) = line_search::backtrack(
            &mut self.search,
            &mut *self.prob,
            x,
            d,
            &mut self.trial,
            self.min_step,
        ) else {
            return Ok(Next::Stop(Status::Failed(self.search.failure().into())));
        };
        std::mem::swap(&mut state.x, &mut self.trial.x);
        state.iterations += 1;
        Ok(Next::Accepted(Iteration {
            iteration: state.iterations,
            objective: f,
            violation: viol,
            worst_time,
            kkt: state.kkt,
            step: alpha,
            qp_iterations,
            qp_seconds,
        }))
    }
}
