//! The SQP loop: one convex QP per iteration (clarabel), a backtracking line search (filter or
//! ℓ1 merit),
//! termination on the KKT residual and the constraint violation.
//!
//! The QP in the step `d` at the iterate `x`:
//!
//! ```text
//! minimise   ½ dᵀ P d + ∇f(x)ᵀ d
//! subject to J(x) d = −c(x)                  (defects, initial state, rest; ZeroCone)
//!            lo − x ≤ d ≤ hi − x             (lean and torque bounds; NonnegativeCone)
//! ```
//!
//! with `P` the objective's exact (constant) Hessian plus `δ I` (constraint curvature left out).
//! The CSC pattern of `A = [J; ±I_bounded]` and `P` is built once; every iteration only
//! overwrites values (`update_A`, `update_q`, `update_b`), so clarabel keeps its symbolic
//! factorisation and nothing is reallocated per iteration.

use crate::error::CollocationError;
use crate::problem::{Transcribed, block_cols};
use crate::settings::{Globalization, Settings};
use crate::{Iteration, Status};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use shapeplan_core::ShapeAcceleratedSystem;

/// Where a nonzero of `A` gets its value.
enum Source {
    /// Fixed value.
    Const(f64),
    /// Entry `local` of interval `k`'s defect block.
    Block(usize, usize),
}

/// What the loop hands back.
pub(crate) struct Outcome {
    pub status: Status,
    pub x: Vec<f64>,
    pub iterations: usize,
    pub kkt: f64,
    pub history: Vec<Iteration>,
}

fn csc_from_triplets(
    n: usize,
    mut trip: Vec<(usize, usize, usize)>,
) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    // (row, col, source index) → CSC arrays and, per nonzero, its source index.
    trip.sort_unstable_by_key(|&(r, c, _)| (c, r));
    let mut colptr = vec![0usize; n + 1];
    for &(_, c, _) in &trip {
        colptr[c + 1] += 1;
    }
    for j in 0..n {
        colptr[j + 1] += colptr[j];
    }
    let rowval = trip.iter().map(|t| t.0).collect();
    let src = trip.iter().map(|t| t.2).collect();
    (colptr, rowval, src)
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `‖v‖∞` and the first index attaining it (0 for an empty or all-zero `v`).
fn inf_norm_at(v: &[f64]) -> (f64, usize) {
    v.iter().enumerate().fold(
        (0.0, 0),
        |(m, at), (i, x)| {
            if x.abs() > m { (x.abs(), i) } else { (m, at) }
        },
    )
}

fn l1_norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}

/// Runs SQP from `x` (already inside the bounds).
pub(crate) fn solve<Sys, const NX: usize, const NS: usize, const N: usize>(
    prob: &mut Transcribed<'_, Sys, NX, NS, N>,
    mut x: Vec<f64>,
    st: &Settings,
) -> Result<Outcome, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let nv = prob.n_var();
    let neq = prob.n_eq();
    let nb = prob.bounded.len();
    let w = prob.w();
    let bc = block_cols::<N, NS>();
    let bs = 2 * N * bc;
    let intervals = prob.points - 1;

    // A's pattern: defect blocks, linear rows, bound rows.
    let mut sources = Vec::new();
    let mut trip = Vec::new();
    let pattern = prob.block_pattern();
    for k in 0..intervals {
        let (r0, c0) = (2 * N + k * 2 * N, k * w);
        for &(r, c) in &pattern {
            trip.push((r0 + r, c0 + c, sources.len()));
            sources.push(Source::Block(k, r * bc + c));
        }
    }
    for (r, c, v) in prob.linear_triplets() {
        trip.push((r, c, sources.len()));
        sources.push(Source::Const(v));
    }
    let mut nrows = neq;
    let mut bound_rows = Vec::with_capacity(2 * nb);
    for bd in &prob.bounded {
        if bd.hi.is_finite() {
            trip.push((nrows, bd.var, sources.len()));
            sources.push(Source::Const(1.0));
            bound_rows.push((bd.var, 1.0, bd.hi));
            nrows += 1;
        }
        if bd.lo.is_finite() {
            trip.push((nrows, bd.var, sources.len()));
            sources.push(Source::Const(-1.0));
            bound_rows.push((bd.var, -1.0, bd.lo));
            nrows += 1;
        }
    }
    let (colptr, rowval, src) = csc_from_triplets(nv, trip);
    let sources: Vec<Source> = {
        let mut by_idx: Vec<Option<Source>> = sources.into_iter().map(Some).collect();
        src.iter()
            .map(|&i| by_idx[i].take().unwrap_or(Source::Const(0.0)))
            .collect()
    };
    let mut nz = vec![0.0; sources.len()];

    // P, constant.
    let ht = prob.hessian_triplets(st.regularization());
    let hv: Vec<f64> = ht.iter().map(|t| t.2).collect();
    let hp = ht
        .iter()
        .enumerate()
        .map(|(i, &(r, c, _))| (r, c, i))
        .collect();
    let (pcol, prow, psrc) = csc_from_triplets(nv, hp);
    let pmat = CscMatrix::new(nv, nv, pcol, prow, psrc.iter().map(|&i| hv[i]).collect());

    let mut c = vec![0.0; neq];
    let mut blocks = vec![0.0; intervals * bs];
    let mut g = vec![0.0; nv];
    let mut qb = vec![0.0; nrows];
    let mut trial = vec![0.0; nv];
    let mut ctrial = vec![0.0; neq];
    let mut stat = vec![0.0; nv];

    let fill_a = |nz: &mut [f64], blocks: &[f64]| {
        for (v, s) in nz.iter_mut().zip(&sources) {
            *v = match *s {
                Source::Const(a) => a,
                Source::Block(k, l) => blocks[k * bs + l],
            };
        }
    };
    let fill_b = |qb: &mut [f64], c: &[f64], x: &[f64]| {
        for i in 0..neq {
            qb[i] = -c[i];
        }
        for (j, &(var, sign, bound)) in bound_rows.iter().enumerate() {
            // sign d ≤ sign (bound − x)
            qb[neq + j] = sign * (bound - x[var]);
        }
    };

    let mut solver: Option<DefaultSolver<f64>> = None;
    let mut mu = 0.0_f64;
    let mut filter: Vec<(f64, f64)> = Vec::new();
    let (mut theta_max, mut theta_min) = (f64::NAN, f64::NAN);
    let mut history = Vec::new();
    let mut best: Option<(bool, f64, f64, Vec<f64>)> = None;
    let mut iterations = 0;
    let mut kkt = f64::INFINITY;
    let finish = |status, x, iterations, kkt, history| Outcome {
        status,
        x,
        iterations,
        kkt,
        history,
    };
    loop {
        if !prob.linearize(&x, &mut c, &mut blocks) {
            return Ok(finish(
                Status::Failed(
                    "dynamics undefined at the iterate (M not positive definite or non-finite)"
                        .into(),
                ),
                best.map_or(x, |b| b.3),
                iterations,
                kkt,
                history,
            ));
        }
        let (f, _) = prob.objective(&x);
        // The violation and where it sits (see `Iteration::worst_time`).
        let (viol, worst_row) = inf_norm_at(&c);
        let worst_time = prob.row_time(worst_row);
        let feasible = viol <= st.violation_tol();
        let better = match &best {
            None => true,
            Some((bf, bobj, bviol, _)) => match (feasible, *bf) {
                (true, false) => true,
                (false, true) => false,
                (true, true) => f < *bobj,
                (false, false) => viol < *bviol,
            },
        };
        if better {
            best = Some((feasible, f, viol, x.clone()));
        }
        prob.gradient(&x, &mut g);
        fill_a(&mut nz, &blocks);
        fill_b(&mut qb, &c, &x);
        let sol = match solver.as_mut() {
            None => {
                let a = CscMatrix::new(nrows, nv, colptr.clone(), rowval.clone(), nz.clone());
                let cones = [
                    SupportedConeT::ZeroConeT(neq),
                    SupportedConeT::NonnegativeConeT(nrows - neq),
                ];
                let cones: Vec<_> = if nrows > neq {
                    cones.to_vec()
                } else {
                    cones[..1].to_vec()
                };
                let settings = DefaultSettingsBuilder::default()
                    .verbose(false)
                    .presolve_enable(false)
                    .input_sparse_dropzeros(false)
                    .build()
                    .map_err(|e| CollocationError::Solver(e.to_string()))?;
                let s = DefaultSolver::new(&pmat, &g, &a, &qb, &cones, settings)
                    .map_err(|e| CollocationError::Solver(e.to_string()))?;
                solver.insert(s)
            }
            Some(s) => {
                s.update_A(&nz)
                    .and_then(|_| s.update_q(&g))
                    .and_then(|_| s.update_b(&qb))
                    .map_err(|e| CollocationError::Solver(e.to_string()))?;
                s
            }
        };
        sol.solve();
        let qp = &sol.solution;
        match qp.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Ok(finish(
                    Status::Infeasible,
                    best.map_or(x, |b| b.3),
                    iterations,
                    kkt,
                    history,
                ));
            }
            other => {
                return Ok(finish(
                    Status::Failed(format!("QP solver: {other:?}")),
                    best.map_or(x, |b| b.3),
                    iterations,
                    kkt,
                    history,
                ));
            }
        }
        let d = &qp.x;
        let z = &qp.z;
        // Stationarity of the Lagrangian at x with the QP's multipliers: ∇f + Aᵀz.
        for j in 0..nv {
            let mut s = g[j];
            for p in colptr[j]..colptr[j + 1] {
                s += nz[p] * z[rowval[p]];
            }
            stat[j] = s;
        }
        kkt = inf_norm(&stat) / inf_norm(&g).max(1.0);
        if kkt <= st.kkt_tol() && feasible {
            return Ok(finish(Status::Solved, x, iterations, kkt, history));
        }
        if iterations >= st.max_iters() {
            return Ok(finish(
                Status::MaxIterations,
                best.map_or(x, |b| b.3),
                iterations,
                kkt,
                history,
            ));
        }
        let c1 = l1_norm(&c);
        let slope_f: f64 = g.iter().zip(d).map(|(a, b)| a * b).sum();
        if theta_max.is_nan() {
            theta_max = 1e4 * c1.max(1.0);
            theta_min = 1e-4 * c1.max(1.0);
        }
        // ℓ1 merit φ = f + μ ‖c‖₁ with μ above the largest equality multiplier.
        let lam = inf_norm(&z[..neq]);
        if mu < 1.1 * lam {
            mu = 2.0 * lam + 1e-8;
        }
        let phi0 = f + mu * c1;
        let slope = slope_f - mu * c1;
        let mut alpha = 1.0;
        let mut f_type = false;
        let accepted = loop {
            for i in 0..nv {
                trial[i] = x[i] + alpha * d[i];
            }
            if prob.constraints(&trial, &mut ctrial) {
                let (ft, _) = prob.objective(&trial);
                let th = l1_norm(&ctrial);
                let ok = match st.globalization() {
                    Globalization::L1Merit => {
                        ft + mu * th <= phi0 + st.armijo() * alpha * slope.min(0.0)
                    }
                    Globalization::Filter => {
                        // Wächter & Biegler (2006), Sec. 2: γθ = γf = 1e-5, δ = 1, sθ = 1.1,
                        // sφ = 2.3.
                        let m = alpha * slope_f;
                        let switching =
                            m < 0.0 && (-m).powf(2.3) * alpha.powf(1.0 - 2.3) > c1.powf(1.1);
                        let in_filter = filter.iter().any(|&(tj, fj)| th >= tj && ft >= fj);
                        f_type = c1 <= theta_min && switching;
                        let decrease = if f_type {
                            ft <= f + st.armijo() * m
                        } else {
                            th <= (1.0 - 1e-5) * c1 || ft <= f - 1e-5 * c1
                        };
                        th <= theta_max && !in_filter && decrease
                    }
                };
                if ok {
                    break true;
                }
            }
            alpha *= 0.5;
            if alpha < st.min_step() {
                break false;
            }
        };
        if accepted && st.globalization() == Globalization::Filter && !f_type {
            filter.push(((1.0 - 1e-5) * c1, f - 1e-5 * c1));
        }
        if !accepted {
            return Ok(finish(
                Status::Failed(match st.globalization() {
                    Globalization::L1Merit => "line search: no decrease of the l1 merit".into(),
                    Globalization::Filter => "line search: no step acceptable to the filter".into(),
                }),
                best.map_or(x, |b| b.3),
                iterations,
                kkt,
                history,
            ));
        }
        std::mem::swap(&mut x, &mut trial);
        iterations += 1;
        let it = Iteration {
            iteration: iterations,
            objective: f,
            violation: viol,
            worst_time,
            kkt,
            step: alpha,
            qp_iterations: qp.iterations,
            qp_seconds: qp.solve_time,
        };
        if st.verbose() {
            eprintln!(
                "collocation {:>3}  objective {:.6e}  violation {:.3e} (at t = {:.3} s)  kkt {:.3e}  step {:.3e}",
                it.iteration, it.objective, it.violation, it.worst_time, it.kkt, it.step
            );
        }
        history.push(it);
    }
}
