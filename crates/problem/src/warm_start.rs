//! The planner-seeded warm start for the collocation baseline, built from a plan's sampled
//! states (the collocation crate does not know the planner). Used by `Problem::collocate`,
//! Table II and the collocation bench.

use nalgebra::DMatrix;
use shapeplan_collocation::InitialGuess;
use shapeplan_core::numeric::cumulative_trapezoid;
use shapeplan_planner::Plan;

/// `q = [q_x^p, q_s^p]`, `q̇ = [q̇_x^p, q̇_s^p]` at the plan's samples, with `q̇_x^p` the
/// trapezoidal integral of `q̈_x^p` from rest (the planner's own integration rule for
/// velocities; Table II starts at rest). The inputs follow by inverse dynamics inside
/// the collocation crate.
pub fn from_plan(p: &Plan) -> InitialGuess {
    let (m, nx, ns) = (p.t.len(), p.qx.ncols(), p.qs[0].ncols());
    let mut vx = DMatrix::zeros(m, nx);
    for j in 0..nx {
        let v = cumulative_trapezoid(m, 0.0, |i| p.t[i] - p.t[i - 1], |i| p.qx_ddot[(i, j)]);
        vx.set_column(j, &nalgebra::DVector::from_vec(v));
    }
    let pick = |x: &DMatrix<f64>, s: &DMatrix<f64>| {
        DMatrix::from_fn(
            m,
            nx + ns,
            |i, j| {
                if j < nx { x[(i, j)] } else { s[(i, j - nx)] }
            },
        )
    };
    InitialGuess::States {
        t: p.t.clone(),
        q: pick(&p.qx, &p.qs[0]),
        qd: pick(&vx, &p.qs[1]),
    }
}
