//! The QP solver: clarabel, set up at the first iterate and updated in place afterwards.
//!
//! Presolve and zero-dropping are off so that the pattern stays fixed and `update_A`,
//! `update_q`, `update_b` are allowed; clarabel then keeps its symbolic factorisation (and
//! the equilibration it computed from the first iterate's data) for the whole solve.

use super::assembly::QpAssembly;
use crate::Status;
use crate::error::CollocationError;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolution, DefaultSolver, IPSolver, SolverStatus,
};

fn solver_error(e: impl ToString) -> CollocationError {
    CollocationError::Solver(e.to_string())
}

/// clarabel, once it has seen the first QP.
#[derive(Default)]
pub(super) struct QpSolver {
    solver: Option<DefaultSolver<f64>>,
}

impl QpSolver {
    /// Solves the QP held by `asm`.
    pub(super) fn solve(
        &mut self,
        asm: &QpAssembly,
    ) -> Result<&DefaultSolution<f64>, CollocationError> {
        // Taken out of its slot and put back, so the borrow returned below is a plain one (a
        // solver that refuses an update is dropped with the error, which ends the solve).
        let solver = match self.solver.take() {
            None => {
                let settings = DefaultSettingsBuilder::default()
                    .verbose(false)
                    .presolve_enable(false)
                    .input_sparse_dropzeros(false)
                    .build()
                    .map_err(solver_error)?;
                DefaultSolver::new(asm.p(), asm.q(), &asm.a(), asm.b(), &asm.cones(), settings)
                    .map_err(solver_error)?
            }
            Some(mut s) => {
                s.update_A(asm.a_values())
                    .and_then(|_| s.update_q(asm.q()))
                    .and_then(|_| s.update_b(asm.b()))
                    .map_err(solver_error)?;
                s
            }
        };
        let solver = self.solver.insert(solver);
        solver.solve();
        Ok(&solver.solution)
    }
}

/// What a QP's status means for the SQP: `None` to go on with its step, else how the solve
/// ends (with the best iterate).
pub(super) fn stop_status(status: SolverStatus) -> Option<Status> {
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => None,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Some(Status::Infeasible)
        }
        other => Some(Status::Failed(format!("QP solver: {other:?}"))),
    }
}
