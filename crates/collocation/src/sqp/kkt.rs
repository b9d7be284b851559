//! The QP's fast path: the equality-constrained QP solved directly, through its KKT system,
//! with the bounds checked afterwards.
//!
//! At an iterate where no lean or torque bound is active at the QP's solution, the QP
//!
//! ```text
//! minimise ½ dᵀ P d + qᵀ d   subject to   J d = −c,   lo − x ≤ d ≤ hi − x
//! ```
//!
//! has the same solution as its equality-only part, whose KKT conditions are one linear system
//!
//! ```text
//! [ P  Jᵀ ] [ d ]   [ −q ]
//! [ J  0  ] [ λ ] = [ −c ]
//! ```
//!
//! (`P` is positive definite: the objective's Hessian plus `δ I`). So the fast path solves this
//! system (a sparse LDLᵀ, clarabel's QDLDL, the same factorisation clarabel's interior-point
//! method runs about ten times per QP), and if `d` keeps every bound the pair `(d, [λ; 0])`
//! satisfies the QP's KKT conditions with zero bound multipliers: it *is* the QP's solution,
//! which is unique, so the SQP takes exactly the step it would have taken with clarabel (to
//! the linear algebra's rounding). If a bound would be crossed, or the solve is not accurate,
//! the step falls back to clarabel (`super::qp`). Table II's problems keep their leans within
//! 8° of the 30° bound, so every QP takes the fast path (docs/collocation.md, "Speed").
//!
//! The factorisation's pattern is built once per solve, in the problem's banded point-by-point
//! order (`Transcribed::kkt_order`, no fill outside the band, no ordering heuristic to run);
//! each iteration overwrites `J`'s values and refactors. The dual block gets a static regularisation
//! `−DUAL_REGULARIZATION I` for a stable factorisation of any ordering (the matrix is then
//! quasi-definite), removed again by iterative refinement against the exact system.

use super::assembly::QpAssembly;
use crate::norms::inf_norm;
use clarabel::algebra::CscMatrix;
use clarabel::qdldl::{QDLDLFactorisation, QDLDLSettingsBuilder};

/// The static regularisation of the factorised dual block (refined away).
const DUAL_REGULARIZATION: f64 = 1e-9;
/// Iterative-refinement steps at most; the solve is accepted when the residual of the exact
/// system is below [`RESIDUAL_TOL`] relative to the right-hand side.
const MAX_REFINEMENT: usize = 5;
const RESIDUAL_TOL: f64 = 1e-12;

/// The KKT system's pattern, factorisation and buffers (allocated once per solve).
pub(super) struct EqualityKkt {
    /// The elimination order (`Transcribed::kkt_order`).
    order: Vec<usize>,
    n_var: usize,
    n_eq: usize,
    /// The upper triangle of the regularised KKT matrix (CSC, `n_var + n_eq` square).
    k: CscMatrix<f64>,
    /// Per nonzero of `A` in an equality row: its index in `k`'s values (the Jᵀ block), in
    /// the order of `a_of`.
    k_index: Vec<usize>,
    /// The nonzero of `A` each entry of `k_index` takes its value from.
    a_of: Vec<usize>,
    /// The new values, in the order of `k_index` (for QDLDL's `update_values`).
    values: Vec<f64>,
    factor: Option<QDLDLFactorisation<f64>>,
    rhs: Vec<f64>,
    sol: Vec<f64>,
    res: Vec<f64>,
    /// The step `d` and the multipliers `z = [λ; 0]` (every row of `A`) of the last solve.
    pub d: Vec<f64>,
    pub z: Vec<f64>,
}

impl EqualityKkt {
    /// Lays the KKT matrix out from `asm`'s patterns (`P`, and the equality rows of `A`),
    /// to be factorised in the elimination order `order` (a permutation of its unknowns).
    pub(super) fn new(asm: &QpAssembly, order: Vec<usize>) -> Self {
        let (n_var, n_eq) = (asm.n_var(), asm.n_eq());
        let nk = n_var + n_eq;
        let (colptr, rowval) = asm.a_pattern();
        // The equality rows of A as rows (compressed: row i's (column, nonzero index) pairs
        // at `row_of[row_start[i]..row_start[i + 1]]`), columns ascending.
        let mut row_start = vec![0usize; n_eq + 1];
        for &r in rowval {
            if r < n_eq {
                row_start[r + 1] += 1;
            }
        }
        for i in 0..n_eq {
            row_start[i + 1] += row_start[i];
        }
        let mut next = row_start[..n_eq].to_vec();
        let mut row_of = vec![(0usize, 0usize); row_start[n_eq]];
        for j in 0..n_var {
            for p in colptr[j]..colptr[j + 1] {
                let r = rowval[p];
                if r < n_eq {
                    row_of[next[r]] = (j, p);
                    next[r] += 1;
                }
            }
        }
        let p = asm.p();
        let mut kcol = Vec::with_capacity(nk + 1);
        let nnz = p.nzval.len() + row_of.len() + n_eq;
        let mut krow = Vec::with_capacity(nnz);
        let mut kval = Vec::with_capacity(nnz);
        kcol.push(0);
        // Columns of the primal block: P's upper triangle.
        for j in 0..n_var {
            for q in p.colptr[j]..p.colptr[j + 1] {
                krow.push(p.rowval[q]);
                kval.push(p.nzval[q]);
            }
            kcol.push(krow.len());
        }
        // Column n_var + i: row i of J (above the diagonal), then the regularised diagonal.
        let (mut k_index, mut a_of) = (
            Vec::with_capacity(row_of.len()),
            Vec::with_capacity(row_of.len()),
        );
        for i in 0..n_eq {
            for &(j, ap) in &row_of[row_start[i]..row_start[i + 1]] {
                k_index.push(krow.len());
                a_of.push(ap);
                krow.push(j);
                kval.push(0.0);
            }
            krow.push(n_var + i);
            kval.push(-DUAL_REGULARIZATION);
            kcol.push(krow.len());
        }
        let values = vec![0.0; k_index.len()];
        debug_assert_eq!(order.len(), nk);
        Self {
            order,
            n_var,
            n_eq,
            k: CscMatrix::new(nk, nk, kcol, krow, kval),
            k_index,
            a_of,
            values,
            factor: None,
            rhs: vec![0.0; nk],
            sol: vec![0.0; nk],
            res: vec![0.0; nk],
            d: vec![0.0; n_var],
            z: vec![0.0; asm.n_rows()],
        }
    }

    /// `y = K x` for the exact (unregularised) KKT matrix, from the stored upper triangle.
    fn exact_product(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        let k = &self.k;
        for j in 0..k.n {
            for p in k.colptr[j]..k.colptr[j + 1] {
                let (i, v) = (k.rowval[p], k.nzval[p]);
                y[i] += v * x[j];
                if i != j {
                    y[j] += v * x[i];
                }
            }
        }
        for i in 0..self.n_eq {
            let r = self.n_var + i;
            y[r] += DUAL_REGULARIZATION * x[r];
        }
    }

    /// Solves the equality-only QP held by `asm`; `true` when its step keeps every bound and
    /// the solve is accurate, so that `(d, z)` is the QP's solution. `false`: use clarabel.
    pub(super) fn solve(&mut self, asm: &QpAssembly) -> bool {
        let a = asm.a_values();
        for ((v, &ap), &ki) in self.values.iter_mut().zip(&self.a_of).zip(&self.k_index) {
            *v = a[ap];
            self.k.nzval[ki] = *v;
        }
        let ok = match &mut self.factor {
            None => {
                let mut signs = vec![1_i8; self.n_var + self.n_eq];
                signs[self.n_var..].fill(-1);
                let settings = QDLDLSettingsBuilder::default()
                    .Dsigns(signs)
                    .perm(self.order.clone())
                    .build()
                    .expect("QDLDL settings are complete");
                match QDLDLFactorisation::new(&self.k, Some(settings)) {
                    Ok(f) => {
                        self.factor = Some(f);
                        true
                    }
                    Err(_) => false,
                }
            }
            Some(f) => {
                f.update_values(&self.k_index, &self.values);
                f.refactor().is_ok()
            }
        };
        if !ok {
            // Drop a factorisation that failed: the next try starts afresh.
            self.factor = None;
            return false;
        }
        let factor = self.factor.as_mut().expect("factorised above");
        // rhs = [−q; b_eq] with b_eq = −c.
        let (q, b) = (asm.q(), asm.b());
        for j in 0..self.n_var {
            self.rhs[j] = -q[j];
        }
        self.rhs[self.n_var..].copy_from_slice(&b[..self.n_eq]);
        self.sol.copy_from_slice(&self.rhs);
        factor.solve(&mut self.sol);
        let scale = inf_norm(&self.rhs).max(1.0);
        let mut accurate = false;
        for _ in 0..MAX_REFINEMENT {
            let mut res = std::mem::take(&mut self.res);
            self.exact_product(&self.sol, &mut res);
            for (r, b) in res.iter_mut().zip(&self.rhs) {
                *r = b - *r;
            }
            let err = inf_norm(&res);
            if !err.is_finite() {
                self.res = res;
                return false;
            }
            if err <= RESIDUAL_TOL * scale {
                self.res = res;
                accurate = true;
                break;
            }
            let factor = self.factor.as_mut().expect("factorised above");
            factor.solve(&mut res);
            for (s, r) in self.sol.iter_mut().zip(&res) {
                *s += r;
            }
            self.res = res;
        }
        if !accurate {
            return false;
        }
        self.d.copy_from_slice(&self.sol[..self.n_var]);
        if !asm.keeps_bounds(&self.d) {
            return false;
        }
        self.z[..self.n_eq].copy_from_slice(&self.sol[self.n_var..]);
        self.z[self.n_eq..].fill(0.0);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::qp::QpSolver;
    use super::*;
    use crate::nlp::{Transcribed, block_cols};
    use crate::settings::CollocationSettings;
    use nalgebra::SVector;
    use shapeplan_ballbot::Ballbot;
    use shapeplan_cart_pole::CartPole;
    use shapeplan_core::ShapeAcceleratedSystem;

    /// A QP's step and multipliers.
    type StepAndMultipliers = (Vec<f64>, Vec<f64>);

    /// The QP at `x` on `sys` (21 points, the path 0.05 m per point): the fast path's answer
    /// (or `None` if it declines) and clarabel's step and multipliers.
    fn both<Sys, const NX: usize, const NS: usize, const N: usize>(
        sys: &Sys,
        st: &CollocationSettings,
        x: impl Fn(usize) -> f64,
    ) -> (Option<StepAndMultipliers>, StepAndMultipliers)
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let pd = (0..21)
            .map(|k| SVector::from_element(0.05 * k as f64))
            .collect();
        let mut p = Transcribed::<Sys, NX, NS, N>::new(sys, 2.0, pd, st);
        let mut x: Vec<f64> = (0..p.n_var()).map(x).collect();
        crate::nlp::project(&p.bounded, &mut x);
        let mut c = vec![0.0; p.n_eq()];
        let mut blocks = vec![0.0; 20 * 2 * N * block_cols::<N, NS>()];
        assert!(p.linearize(&x, &mut c, &mut blocks));
        let mut asm = QpAssembly::new(&p, st.regularization());
        p.gradient(&x, asm.q_mut());
        asm.fill(&blocks, &c, &x);
        let mut kkt = EqualityKkt::new(&asm, p.kkt_order());
        let fast = kkt.solve(&asm).then(|| (kkt.d.clone(), kkt.z.clone()));
        let mut qp = QpSolver::default();
        let sol = qp.solve(&asm).unwrap();
        (fast, (sol.x.clone(), sol.z.clone()))
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// Where no bound is active the fast path's step and multipliers are clarabel's (to
    /// clarabel's own accuracy), on a planar and a 3D system, from rest and from a
    /// perturbed iterate, with and without rest at the end.
    #[test]
    fn the_fast_path_is_the_qp_solution() {
        let perturbed = |i: usize| 0.02 * ((i as f64) * 0.37).sin();
        for rest in [false, true] {
            let st = CollocationSettings::default()
                .with_points(21)
                .unwrap()
                .with_rest_at_end(rest);
            for (fast, (d, z)) in [
                both(&CartPole::default(), &st, |_| 0.0),
                both(&CartPole::default(), &st, perturbed),
                both(&Ballbot::default(), &st, |_| 0.0),
                both(&Ballbot::default(), &st, perturbed),
            ] {
                let (fd, fz) = fast.expect("no bound is active: the fast path solves it");
                let scale = d.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                assert!(
                    max_diff(&fd, &d) < 1e-6 * scale,
                    "step {}",
                    max_diff(&fd, &d)
                );
                let zscale = z.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                assert!(
                    max_diff(&fz, &z) < 1e-5 * zscale,
                    "multipliers {}",
                    max_diff(&fz, &z)
                );
            }
        }
    }

    /// A step that would cross a bound is left to clarabel, whose step keeps it.
    #[test]
    fn an_active_bound_falls_back_to_clarabel() {
        let st = CollocationSettings::default()
            .with_points(21)
            .unwrap()
            .with_lean_limit_deg(0.5)
            .unwrap();
        let (fast, (d, _)) = both(&CartPole::default(), &st, |_| 0.0);
        assert!(fast.is_none());
        // The lean (q[1] of each point, w = 5 numbers per point) stays within 0.5°.
        let lean = (0..21).map(|k| d[k * 5 + 1].abs()).fold(0.0, f64::max);
        assert!(lean <= 0.5_f64.to_radians() * (1.0 + 1e-6), "{lean}");
    }
}
