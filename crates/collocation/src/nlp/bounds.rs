//! Simple variable bounds: `|φ| ≤ lean limit` on every unactuated shape, `|α| ≤ arm limit` on
//! every actuated shape (the linear region the planner checks, Sec. IV-E) and, optionally,
//! `|τ_i| ≤ torque limit` on every input, at every point.

use crate::settings::CollocationSettings;
use shapeplan_core::{Role, ShapeAcceleratedSystem};

/// A bounded variable: index, lower and upper bound.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounded {
    pub var: usize,
    pub lo: f64,
    pub hi: f64,
}

/// The bounds `st` asks for on `sys` at `points` points (point-major, as the variables).
pub(super) fn bounds<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    points: usize,
    st: &CollocationSettings,
) -> Vec<Bounded>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let w = 2 * N + NS;
    let mut bounded = Vec::new();
    let lean = st.lean_limit_deg().to_radians();
    let arm = st.arm_limit_deg().to_radians();
    let coords = sys.coordinates();
    for k in 0..points {
        for (j, c) in coords.iter().enumerate() {
            let bound = match c.role {
                Role::UnactuatedShape => lean,
                Role::ActuatedShape => arm,
                Role::Position => continue,
            };
            bounded.push(Bounded {
                var: k * w + j,
                lo: -bound,
                hi: bound,
            });
        }
        if let Some(tau) = st.torque_limit() {
            for j in 0..NS {
                bounded.push(Bounded {
                    var: k * w + 2 * N + j,
                    lo: -tau,
                    hi: tau,
                });
            }
        }
    }
    bounded
}

/// Projects `x` onto the bounds. The start is projected (as interior-point NLP solvers do)
/// because the QP then keeps every later iterate inside, so the line searches only measure
/// the equality constraints.
pub(crate) fn project(bounded: &[Bounded], x: &mut [f64]) {
    for bd in bounded {
        x[bd.var] = x[bd.var].clamp(bd.lo, bd.hi);
    }
}
