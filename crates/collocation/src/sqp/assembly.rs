//! The QP's data `(P, q, A, b)` on fixed CSC patterns: `A = [J; ±I_bounded]` and `P` are laid
//! out once per solve, each iteration overwrites `q = ∇f`, `A`'s values and `b` in place, and
//! clarabel is updated with them (see [`super::qp`]), so nothing is reallocated per iteration.

use crate::nlp::{Transcribed, block_cols};
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use shapeplan_core::ShapeAcceleratedSystem;

/// Where a nonzero of `A` gets its value.
#[derive(Clone, Copy)]
enum Source {
    /// Fixed value.
    Const(f64),
    /// Entry `local` of interval `k`'s defect block.
    Block(usize, usize),
}

/// A bound row of `A`: `sign · d ≤ sign · (bound − x[var])`.
struct BoundRow {
    var: usize,
    sign: f64,
    bound: f64,
}

/// The constant `P`, the linear term `q = ∇f`, `A` (pattern, per-nonzero source, current
/// values) and `b`. The vectors are `Vec`s because clarabel's update traits take those.
pub(super) struct QpAssembly {
    n_var: usize,
    n_eq: usize,
    n_rows: usize,
    /// Numbers in one interval's dense defect block.
    block_size: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    sources: Vec<Source>,
    a_values: Vec<f64>,
    bound_rows: Vec<BoundRow>,
    b: Vec<f64>,
    q: Vec<f64>,
    p: CscMatrix<f64>,
}

/// `(row, col, source index)` triplets → CSC arrays and, per nonzero, its source index.
/// The triplets' `(row, col)` pairs are distinct, so the order (by column, rows ascending
/// within each) is unique: a counting pass buckets the triplets by column and each column's
/// few entries are then sorted by row (a comparison sort of all ~4 k triplets was a tenth of
/// a solve's instructions).
fn csc_from_triplets(
    n: usize,
    trip: Vec<(usize, usize, usize)>,
) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let mut colptr = vec![0usize; n + 1];
    for &(_, c, _) in &trip {
        colptr[c + 1] += 1;
    }
    for j in 0..n {
        colptr[j + 1] += colptr[j];
    }
    let mut next = colptr[..n].to_vec();
    // (row, source) per nonzero, bucketed by column.
    let mut by_col = vec![(0usize, 0usize); trip.len()];
    for &(r, c, s) in &trip {
        by_col[next[c]] = (r, s);
        next[c] += 1;
    }
    for j in 0..n {
        by_col[colptr[j]..colptr[j + 1]].sort_unstable_by_key(|&(r, _)| r);
    }
    let rowval = by_col.iter().map(|t| t.0).collect();
    let src = by_col.iter().map(|t| t.1).collect();
    (colptr, rowval, src)
}

impl QpAssembly {
    /// Lays out `A` (defect blocks, linear rows, bound rows) and builds `P` (the objective's
    /// Hessian plus `regularization · I`) for `prob`.
    pub(super) fn new<Sys, const NX: usize, const NS: usize, const N: usize>(
        prob: &Transcribed<'_, Sys, NX, NS, N>,
        regularization: f64,
    ) -> Self
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let n_var = prob.n_var();
        let n_eq = prob.n_eq();
        let w = prob.w();
        let bc = block_cols::<N, NS>();

        let pattern = prob.block_pattern();
        let linear = prob.linear_triplets();
        // Sized once: growing them push by push was a sixth of the layout's instructions.
        let nnz = (prob.points - 1) * pattern.len() + linear.len() + 2 * prob.bounded.len();
        let mut sources = Vec::with_capacity(nnz);
        let mut trip = Vec::with_capacity(nnz);
        for k in 0..prob.points - 1 {
            let (r0, c0) = (2 * N + k * 2 * N, k * w);
            for &(r, c) in &pattern {
                trip.push((r0 + r, c0 + c, sources.len()));
                sources.push(Source::Block(k, r * bc + c));
            }
        }
        for (r, c, v) in linear {
            trip.push((r, c, sources.len()));
            sources.push(Source::Const(v));
        }
        let mut n_rows = n_eq;
        let mut bound_rows = Vec::with_capacity(2 * prob.bounded.len());
        for bd in &prob.bounded {
            for (sign, bound) in [(1.0, bd.hi), (-1.0, bd.lo)] {
                if bound.is_finite() {
                    trip.push((n_rows, bd.var, sources.len()));
                    sources.push(Source::Const(sign));
                    bound_rows.push(BoundRow {
                        var: bd.var,
                        sign,
                        bound,
                    });
                    n_rows += 1;
                }
            }
        }
        let (colptr, rowval, src) = csc_from_triplets(n_var, trip);
        let sources: Vec<Source> = src.iter().map(|&i| sources[i]).collect();

        let ht = prob.hessian_triplets(regularization);
        let hv: Vec<f64> = ht.iter().map(|t| t.2).collect();
        let hp = ht
            .iter()
            .enumerate()
            .map(|(i, &(r, c, _))| (r, c, i))
            .collect();
        let (pcol, prow, psrc) = csc_from_triplets(n_var, hp);
        let p = CscMatrix::new(
            n_var,
            n_var,
            pcol,
            prow,
            psrc.iter().map(|&i| hv[i]).collect(),
        );

        Self {
            n_var,
            n_eq,
            n_rows,
            block_size: 2 * N * bc,
            a_values: vec![0.0; sources.len()],
            colptr,
            rowval,
            sources,
            bound_rows,
            b: vec![0.0; n_rows],
            q: vec![0.0; n_var],
            p,
        }
    }

    /// Overwrites `A`'s values from the defect `blocks` and `b = [−c; sign (bound − x)]`
    /// (the step's bounds at the iterate `x`).
    pub(super) fn fill(&mut self, blocks: &[f64], c: &[f64], x: &[f64]) {
        let bs = self.block_size;
        for (v, s) in self.a_values.iter_mut().zip(&self.sources) {
            *v = match *s {
                Source::Const(a) => a,
                Source::Block(k, l) => blocks[k * bs + l],
            };
        }
        for i in 0..self.n_eq {
            self.b[i] = -c[i];
        }
        for (j, r) in self.bound_rows.iter().enumerate() {
            self.b[self.n_eq + j] = r.sign * (r.bound - x[r.var]);
        }
    }

    /// `A` with its current values, for setting clarabel up (once per solve).
    pub(super) fn a(&self) -> CscMatrix<f64> {
        CscMatrix::new(
            self.n_rows,
            self.n_var,
            self.colptr.clone(),
            self.rowval.clone(),
            self.a_values.clone(),
        )
    }

    /// `A`'s current values, in CSC order.
    pub(super) fn a_values(&self) -> &Vec<f64> {
        &self.a_values
    }

    /// The current right-hand side `b`.
    pub(super) fn b(&self) -> &Vec<f64> {
        &self.b
    }

    /// The linear term `q = ∇f(x)`.
    pub(super) fn q(&self) -> &Vec<f64> {
        &self.q
    }

    /// The linear term, to be overwritten with the gradient at the iterate.
    pub(super) fn q_mut(&mut self) -> &mut [f64] {
        &mut self.q
    }

    /// The constant Hessian `P` (upper triangle).
    pub(super) fn p(&self) -> &CscMatrix<f64> {
        &self.p
    }

    /// The equality rows (zero cone), then the bound rows if any (nonnegative cone).
    pub(super) fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = vec![SupportedConeT::ZeroConeT(self.n_eq)];
        if self.n_rows > self.n_eq {
            cones.push(SupportedConeT::NonnegativeConeT(self.n_rows - self.n_eq));
        }
        cones
    }

    /// The Lagrangian's stationarity `∇f + Aᵀz` with the multipliers `z`, into `out`, from
    /// `q` and `A`'s CSC data (not from the QP's own residual: it is the NLP's).
    pub(super) fn stationarity(&self, z: &[f64], out: &mut [f64]) {
        for j in 0..self.n_var {
            let mut s = self.q[j];
            for p in self.colptr[j]..self.colptr[j + 1] {
                s += self.a_values[p] * z[self.rowval[p]];
            }
            out[j] = s;
        }
    }

    /// Number of variables.
    pub(super) fn n_var(&self) -> usize {
        self.n_var
    }

    /// Number of equality rows (the first rows of `A`).
    pub(super) fn n_eq(&self) -> usize {
        self.n_eq
    }

    /// Number of rows of `A` (equality rows, then bound rows).
    pub(super) fn n_rows(&self) -> usize {
        self.n_rows
    }

    /// `A`'s CSC pattern: column pointers and row indices.
    pub(super) fn a_pattern(&self) -> (&[usize], &[usize]) {
        (&self.colptr, &self.rowval)
    }

    /// Whether the step `d` keeps every bound row, `sign · d[var] ≤ b` (`b` as last filled).
    pub(super) fn keeps_bounds(&self, d: &[f64]) -> bool {
        self.bound_rows
            .iter()
            .zip(&self.b[self.n_eq..])
            .all(|(r, &b)| r.sign * d[r.var] <= b)
    }

    /// The multipliers of the equality rows within `z`.
    pub(super) fn equality_part<'z>(&self, z: &'z [f64]) -> &'z [f64] {
        &z[..self.n_eq]
    }
}
