//! The SQP driver: owns the loop, the log and the result; each iteration is
//! [`SqpStep::next_iter`].

use super::line_search::{Filter, L1Merit, LineSearch};
use super::step::{Next, SqpState, SqpStep};
use crate::Observer;
use crate::error::CollocationError;
use crate::nlp::Transcribed;
use crate::settings::{CollocationSettings, Globalization};
use crate::{Iteration, Status};
use shapeplan_core::ShapeAcceleratedSystem;

/// What the loop hands back.
pub(crate) struct Outcome {
    /// How the solve ended.
    pub status: Status,
    /// The converged iterate if `Solved`, else the best one seen.
    pub x: Vec<f64>,
    /// Accepted steps.
    pub iterations: usize,
    /// KKT residual at the last QP solved.
    pub kkt: f64,
    /// One entry per accepted step.
    pub history: Vec<Iteration>,
}

/// Runs SQP from `x` (already inside the bounds) with the line search `st` asks for, telling
/// `observer` of each accepted step.
pub(crate) fn solve<Sys, const NX: usize, const NS: usize, const N: usize>(
    prob: &mut Transcribed<'_, Sys, NX, NS, N>,
    x: Vec<f64>,
    st: &CollocationSettings,
    observer: &mut dyn Observer,
) -> Result<Outcome, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    match st.globalization() {
        Globalization::Filter => drive(
            SqpStep::new(prob, st, Filter::new(st.armijo())),
            x,
            observer,
        ),
        Globalization::L1Merit => drive(
            SqpStep::new(prob, st, L1Merit::new(st.armijo())),
            x,
            observer,
        ),
    }
}

fn drive<Sys, L, const NX: usize, const NS: usize, const N: usize>(
    mut step: SqpStep<'_, '_, Sys, L, NX, NS, N>,
    x: Vec<f64>,
    observer: &mut dyn Observer,
) -> Result<Outcome, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
    L: LineSearch,
{
    let mut state = SqpState::new(x);
    let mut history = Vec::new();
    let status = loop {
        match step.next_iter(&mut state)? {
            Next::Accepted(it) => {
                observer.iteration(&it);
                history.push(it);
            }
            Next::Stop(status) => break status,
        }
    };
    let x = match status {
        Status::Solved => state.x,
        _ => state.best.into_x_or(state.x),
    };
    Ok(Outcome {
        status,
        x,
        iterations: state.iterations,
        kkt: state.kkt,
        history,
    })
}
