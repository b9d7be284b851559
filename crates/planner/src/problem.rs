//! The least-squares problem of Algorithm 1: residuals and their exact Jacobian with respect to
//! the free entries of `K`.

use argmin::core::{CostFunction, Error, Jacobian, Operator};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use shapeplan_core::ShapeAcceleratedSystem;
use std::cell::RefCell;

/// Work (samples × forward passes per sample × n_s²: Γ's cost grows about with the square of
/// the number of shape variables) from which the samples are split across rayon's threads.
/// Below it, waking the workers costs more than the work saves: on Table II the 3D ballbot
/// (2 004 for a residual, 4 008 for a Jacobian) stays serial and the ballbot with arms
/// (18 036 / 36 072) is split. The measurements behind it: docs/planner.md, "Speed".
pub const PARALLEL_MIN_WORK: usize = 10_000;

/// Runs `f(range, out_chunk)` over the samples `0..m`, where `out` holds `width` values per
/// sample, split across the threads of the rayon pool it runs in (the global one, sized by
/// `RAYON_NUM_THREADS` or the cores; a Monte Carlo study's, whose trials already keep the
/// threads busy) when `work` reaches [`PARALLEL_MIN_WORK`]. The samples are independent, so
/// the split changes nothing but the time.
fn for_samples<T: Send>(
    m: usize,
    width: usize,
    work: usize,
    out: &mut [T],
    f: impl Fn(std::ops::Range<usize>, &mut [T]) + Sync,
) {
    // Asked only for work worth splitting: the first question starts rayon's global pool.
    let threads = if work >= PARALLEL_MIN_WORK && m >= 2 {
        rayon::current_num_threads().min(8)
    } else {
        1
    };
    if threads <= 1 {
        return f(0..m, out);
    }
    // rayon's pool keeps its threads, so a dispatch is far cheaper than spawning scoped
    // threads (docs/planner.md, "Speed").
    use rayon::prelude::*;
    let chunk = m.div_ceil(threads);
    out.par_chunks_mut(chunk * width)
        .enumerate()
        .for_each(|(ci, part)| {
            let start = ci * chunk;
            f(start..(start + chunk).min(m), part)
        });
}

/// Which sum of squares is minimised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Objective {
    /// Eq. 33 as printed: `Σ_t ‖q̈_x^p − q̈_x^d‖²` (scaled to m/s² for ballbots). Named
    /// `acceleration`.
    Acceleration,
    /// `Σ_t ‖q_x^p − q_x^d‖²`, `q_x^p` the double integral of `q̈_x^p` from the desired initial
    /// conditions (scaled to m). The default: Table II states its cost in m². Named `position`.
    #[default]
    Position,
}

/// Per-sample data of a prepared plan, in `q_x` units.
#[derive(Clone, Debug)]
pub struct Prepared<const NX: usize, const NS: usize> {
    /// Step, s.
    pub dt: f64,
    /// `q̈_x^net`, `q⃛_x^net`, `q⁗_x^net` per sample (Eq. 35 and its time derivatives).
    pub net: Vec<[SVector<f64, NX>; 3]>,
    /// Constrained shapes' `(q, q̇, q̈)` per sample, zero in the other rows (Eq. 34).
    pub constrained: Vec<[SVector<f64, NS>; 3]>,
    /// Desired `q̈_x^d` per sample.
    pub acc_desired: Vec<SVector<f64, NX>>,
    /// Desired `q_x^d` per sample.
    pub pos_desired: Vec<SVector<f64, NX>>,
    /// The plan's initial position `q_x(0)`: the desired one (from rest, or from a moving
    /// start that blends its measured deviation out, where the two agree), the measured one
    /// on a start with given errors ([`Start::with_errors`](crate::Start::with_errors)).
    pub pos0: SVector<f64, NX>,
    /// The plan's initial velocity `q̇_x(0)` (as [`Self::pos0`]).
    pub vel0: SVector<f64, NX>,
    /// Metres per unit of each `q_x` (r_w for ballbots, 1 for a cart).
    pub scale: SVector<f64, NX>,
    /// Shape indices whose rows of `K` are parameters.
    pub free: Vec<usize>,
    /// The objective.
    pub objective: Objective,
    /// A prior on the parameters (moving starts only, docs/replanning.md): residual rows
    /// `weight_i · (θ_i − θ⁰_i)` appended to the objective's. `None` from rest.
    pub prior: Option<(DVector<f64>, DVector<f64>)>,
    /// A penalty on departing from reference shapes (moving starts with
    /// [`Start::with_shape_reference`](crate::Start::with_shape_reference) only): residual rows
    /// after the prior's. `None` otherwise.
    pub shape_penalty: Option<ShapePenalty<NS>>,
    /// The correction carried by the lean body alone ([`Correction::Body`](crate::Correction::Body)):
    /// its net signal `n_c` per sample (then [`Self::net`] is the desired motion's part `n_d`)
    /// and the factor of each shape row (`1/r` on the lean set's rows, `r` its contribution
    /// ratio; 0 on the others): row `f` of the plan is `K_f (n_d + s_f n_c) + fixed`. `None`
    /// otherwise.
    pub correction: Option<(Vec<Jet<NX>>, SVector<f64, NS>)>,
}

/// A signal's value and first two time derivatives at one sample.
pub type Jet<const NX: usize> = [SVector<f64, NX>; 3];

/// Residual rows `weight_j (q_s^p[shape_j](t_i) − reference_i[shape_j])` for every sample `i`
/// of `reference` and penalised shape `j`, sample-major (docs/replanning.md, "A penalty on
/// departing from reference shapes").
#[derive(Clone, Debug)]
pub struct ShapePenalty<const NS: usize> {
    /// The penalised shapes: free rows of `K` with a positive weight.
    pub shapes: Vec<usize>,
    /// Their weights, m/rad.
    pub weights: Vec<f64>,
    /// Reference `q_s` per sample from the plan's start (at most the plan's samples).
    pub reference: Vec<SVector<f64, NS>>,
}

impl<const NS: usize> ShapePenalty<NS> {
    /// Rows it adds.
    pub fn rows(&self) -> usize {
        self.shapes.len() * self.reference.len()
    }
}

impl<const NX: usize, const NS: usize> Prepared<NX, NS> {
    /// Number of parameters (free shapes × n_x).
    pub fn n_params(&self) -> usize {
        self.free.len() * NX
    }

    /// `K` from the parameter vector (row-major over the free rows; other rows zero).
    pub fn k_from(&self, p: &DVector<f64>) -> SMatrix<f64, NS, NX> {
        let mut k = SMatrix::zeros();
        for (fi, &f) in self.free.iter().enumerate() {
            for c in 0..NX {
                k[(f, c)] = p[fi * NX + c];
            }
        }
        k
    }

    /// The parameter vector of `K` (its free rows).
    pub fn params_from(&self, k: &SMatrix<f64, NS, NX>) -> DVector<f64> {
        DVector::from_fn(self.n_params(), |i, _| k[(self.free[i / NX], i % NX)])
    }

    /// The net signal row `f` of `K` multiplies at sample `i` (value and two derivatives):
    /// `q̈_net` and its derivatives, plus the row's share of the correction where the lean
    /// body carries it ([`Self::correction`]).
    #[inline]
    pub fn net_of(&self, i: usize, f: usize) -> [SVector<f64, NX>; 3] {
        match &self.correction {
            None => self.net[i],
            Some((corr, s)) => {
                let (n, c) = (&self.net[i], &corr[i]);
                std::array::from_fn(|o| n[o] + c[o] * s[f])
            }
        }
    }

    /// Planned shape trajectory at sample `i`: `q_s = K q̈_net + q_ac` and its two derivatives.
    pub fn shapes(&self, k: &SMatrix<f64, NS, NX>, i: usize) -> [SVector<f64, NS>; 3] {
        if self.correction.is_some() {
            let [c0, c1, c2] = &self.constrained[i];
            let mut out = [*c0, *c1, *c2];
            for r in 0..NS {
                let n = self.net_of(i, r);
                for (o, v) in out.iter_mut().enumerate() {
                    v[r] += (0..NX).fold(0.0, |acc, q| acc + k[(r, q)] * n[o][q]);
                }
            }
            return out;
        }
        let [a, j, s] = &self.net[i];
        let [c0, c1, c2] = &self.constrained[i];
        // Written out: nalgebra's generic product costs more than this at these sizes.
        let mul = |v: &SVector<f64, NX>, c: &SVector<f64, NS>| {
            SVector::<f64, NS>::from_fn(|r, _| (0..NX).fold(c[r], |acc, q| acc + k[(r, q)] * v[q]))
        };
        [mul(a, c0), mul(j, c1), mul(s, c2)]
    }
}

/// Double integration of accelerations (exact for accelerations linear between samples):
/// `v ← v + dt/2 (a_prev + a)`, `x ← x + dt v_prev + dt²/6 (2 a_prev + a)`.
pub fn integrate<const NX: usize>(
    acc: &[SVector<f64, NX>],
    x0: SVector<f64, NX>,
    v0: SVector<f64, NX>,
    dt: f64,
) -> Vec<SVector<f64, NX>> {
    let mut out = Vec::with_capacity(acc.len());
    let (mut x, mut v) = (x0, v0);
    out.push(x);
    for w in acc.windows(2) {
        step(&mut x, &mut v, w[0], w[1], dt);
        out.push(x);
    }
    out
}

/// One step of [`integrate`]'s recurrence from `a_prev` to `a`, on vectors or on one
/// component (the same arithmetic, so the residuals, the Jacobian's columns and the plan agree
/// bit for bit).
#[inline]
pub(crate) fn step<T>(x: &mut T, v: &mut T, a_prev: T, a: T, dt: f64)
where
    T: Copy + std::ops::AddAssign + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    *x += *v * dt + (a_prev * 2.0 + a) * (dt * dt / 6.0);
    *v += (a_prev + a) * (dt / 2.0);
}

/// The planner's least-squares problem for a system.
pub struct PlanResiduals<'a, Sys, const NX: usize, const NS: usize> {
    /// The system.
    pub sys: &'a Sys,
    /// Its prepared data.
    pub prep: &'a Prepared<NX, NS>,
}

impl<Sys, const NX: usize, const NS: usize> PlanResiduals<'_, Sys, NX, NS> {
    /// `q̈_x^p` per sample for `K` (Γ on the combined trajectory). `None` where Γ is undefined.
    pub fn accelerations<const N: usize>(
        &self,
        k: &SMatrix<f64, NS, NX>,
    ) -> Option<Vec<SVector<f64, NX>>>
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let m = self.prep.net.len();
        let mut acc = vec![SVector::<f64, NX>::from_element(f64::NAN); m];
        for_samples(m, 1, m * NS * NS, &mut acc, |range, out| {
            for (slot, i) in out.iter_mut().zip(range) {
                let [q, qd, qdd] = self.prep.shapes(k, i);
                if let Ok(g) = self.sys.gamma(&q, &qd, &qdd) {
                    *slot = g;
                }
            }
        });
        // Γ is finite wherever it is defined (M_sux invertible), so NaN marks the failures.
        acc.iter()
            .all(|a| a.iter().all(|x| !x.is_nan()))
            .then_some(acc)
    }

    /// The residuals at `p` and the accelerations they were made from (`None`, and every
    /// residual infinite, where Γ is undefined at some sample). One pass of Γ over the samples;
    /// the objective's error (integrated for [`Objective::Position`]), its scaling and the
    /// prior's rows are written straight into the residual vector in one sequential loop.
    pub(crate) fn evaluate<const N: usize>(
        &self,
        p: &DVector<f64>,
    ) -> (DVector<f64>, Option<Vec<SVector<f64, NX>>>)
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let prep = self.prep;
        let m = prep.net.len();
        let rows = m * NX + self.prior_rows();
        let Some(acc) = self.accelerations(&prep.k_from(p)) else {
            // Γ undefined somewhere: an infinitely bad point, which LM rejects.
            return (DVector::from_element(rows, f64::INFINITY), None);
        };
        let mut r = DVector::zeros(rows);
        let out = r.as_mut_slice();
        let scale = &prep.scale;
        match prep.objective {
            Objective::Acceleration => {
                for (i, (a, d)) in acc.iter().zip(&prep.acc_desired).enumerate() {
                    let e = a - d;
                    for c in 0..NX {
                        out[i * NX + c] = e[c] * scale[c];
                    }
                }
            }
            Objective::Position => {
                // `integrate`'s recurrence, sample by sample, without storing the positions.
                let dt = prep.dt;
                let (mut x, mut v) = (prep.pos0, prep.vel0);
                for i in 0..m {
                    if i > 0 {
                        step(&mut x, &mut v, acc[i - 1], acc[i], dt);
                    }
                    let e = x - prep.pos_desired[i];
                    for c in 0..NX {
                        out[i * NX + c] = e[c] * scale[c];
                    }
                }
            }
        }
        if let Some((p0, weight)) = &prep.prior {
            for i in 0..p0.len() {
                out[m * NX + i] = weight[i] * (p[i] - p0[i]);
            }
        }
        if let Some(pen) = &prep.shape_penalty {
            let k = prep.k_from(p);
            let base = m * NX + self.prior_only_rows();
            let ns = pen.shapes.len();
            for (i, reference) in pen.reference.iter().enumerate() {
                let q = prep.shapes(&k, i)[0];
                for (j, (&s, &w)) in pen.shapes.iter().zip(&pen.weights).enumerate() {
                    out[base + i * ns + j] = w * (q[s] - reference[s]);
                }
            }
        }
        (r, Some(acc))
    }

    /// Rows the parameter prior adds.
    fn prior_only_rows(&self) -> usize {
        self.prep.prior.as_ref().map_or(0, |(p0, _)| p0.len())
    }

    /// Rows the parameter prior and the shape penalty add after the objective's.
    fn prior_rows(&self) -> usize {
        self.prior_only_rows()
            + self
                .prep
                .shape_penalty
                .as_ref()
                .map_or(0, ShapePenalty::rows)
    }

    /// The parameters whose tangent is non-zero at some sample: `K[f, c]` moves `q_s` only
    /// where `q̈_net[c]` or its two derivatives are non-zero (a straight line along x never
    /// moves the y column), and a parameter that never moves `q_s` has a zero Jacobian column.
    pub fn active_params(&self) -> Vec<usize> {
        let prep = self.prep;
        let moving: [bool; NX] = std::array::from_fn(|c| {
            prep.net.iter().any(|n| n.iter().any(|v| v[c] != 0.0))
                || prep
                    .correction
                    .as_ref()
                    .is_some_and(|(corr, _)| corr.iter().any(|n| n.iter().any(|v| v[c] != 0.0)))
        });
        (0..prep.n_params()).filter(|p| moving[p % NX]).collect()
    }

    /// The tangent directions of the parameters `active` at sample `i`, into `out` (cleared
    /// first): `θ_p = K[f, c]` (p = fi·n_x + c) moves `q_s[f]` by `q̈_net[c]`, `q̇_s[f]` by
    /// `q⃛_net[c]` and `q̈_s[f]` by `q⁗_net[c]` (the chain rule through `q_s = K a(t)`). What
    /// the Jacobian pass hands [`ShapeAcceleratedSystem::gamma_directional`] per sample (public
    /// so that the `limit` bench times exactly that call).
    #[inline]
    pub fn directions(&self, i: usize, active: &[usize], out: &mut Vec<[SVector<f64, NS>; 3]>) {
        let prep = self.prep;
        // Overwritten in place: the buffer keeps its length from sample to sample.
        out.resize(active.len(), [SVector::zeros(); 3]);
        for (d, &p) in out.iter_mut().zip(active) {
            let (f, c) = (prep.free[p / NX], p % NX);
            let net = prep.net_of(i, f);
            for (o, v) in d.iter_mut().enumerate() {
                *v = SVector::zeros();
                v[f] = net[o][c];
            }
        }
    }

    /// `∂q̈_x^p/∂θ` (unscaled) along the parameters `active` for the samples in `range`, into
    /// `out` (`active.len()` tangents per sample, sample-major): one
    /// [`ShapeAcceleratedSystem::gamma_directional`] call per sample for all of them. The
    /// system's default is one `Dual64` pass per direction (docs/planner.md, "Speed", step 1);
    /// a closed-form fast path computes Γ's Jacobian once and applies it to each direction.
    /// The directions' buffer is allocated once per range, not per sample.
    fn tangents<const N: usize>(
        &self,
        k: &SMatrix<f64, NS, NX>,
        active: &[usize],
        range: std::ops::Range<usize>,
        out: &mut [SVector<f64, NX>],
    ) where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let prep = self.prep;
        let na = active.len();
        // `directions`, built once per range: each direction moves one shape row `f`, so per
        // sample only that row's three entries change (the rest stay zero).
        let rows: Vec<(usize, usize)> = active
            .iter()
            .map(|&p| (prep.free[p / NX], p % NX))
            .collect();
        let mut dirs = vec![[SVector::<f64, NS>::zeros(); 3]; na];
        for (slot, i) in out.chunks_exact_mut(na).zip(range) {
            let x = prep.shapes(k, i);
            for (d, &(f, c)) in dirs.iter_mut().zip(&rows) {
                let net = prep.net_of(i, f);
                for (o, v) in d.iter_mut().enumerate() {
                    v[f] = net[o][c];
                }
            }
            if self.sys.gamma_directional(&x, &dirs, slot).is_err() {
                // Γ undefined here: the residuals are infinite, and LM rejects the point.
                slot.fill(SVector::zeros());
            }
        }
    }

    fn jacobian_for<const N: usize>(&self, p: &DVector<f64>) -> DMatrix<f64>
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let prep = self.prep;
        let m = prep.net.len();
        let k = prep.k_from(p);
        let active = self.active_params();
        let na = active.len();
        let rows = m * NX + self.prior_rows();
        let mut jac = DMatrix::zeros(rows, prep.n_params());
        if na > 0 {
            let mut tangents = vec![SVector::<f64, NX>::zeros(); m * na];
            for_samples(m, na, m * na * NS * NS, &mut tangents, |range, out| {
                self.tangents::<N>(&k, &active, range, out)
            });
            // Each active column, scaled, and for the position objective integrated (the
            // integration is linear: zero initial conditions), written in place.
            let dt = prep.dt;
            let data = jac.as_mut_slice();
            for (ai, &col) in active.iter().enumerate() {
                let column = &mut data[col * rows..(col + 1) * rows];
                for r in 0..NX {
                    let scale = prep.scale[r];
                    let a_at = |i: usize| tangents[i * na + ai][r] * scale;
                    match prep.objective {
                        Objective::Acceleration => {
                            for i in 0..m {
                                column[i * NX + r] = a_at(i);
                            }
                        }
                        Objective::Position => {
                            let (mut x, mut v) = (0.0, 0.0);
                            let mut a_prev = a_at(0);
                            for i in 1..m {
                                let a = a_at(i);
                                step(&mut x, &mut v, a_prev, a, dt);
                                a_prev = a;
                                column[i * NX + r] = x;
                            }
                        }
                    }
                }
            }
        }
        if let Some((_, weight)) = &prep.prior {
            for i in 0..weight.len() {
                jac[(m * NX + i, i)] = weight[i];
            }
        }
        if let Some(pen) = &prep.shape_penalty {
            // q_s^p[f](t_i) = Σ_c K[f, c] q̈_net[c](t_i) + fixed: linear in the parameters.
            let base = m * NX + self.prior_only_rows();
            let ns = pen.shapes.len();
            for p in 0..prep.n_params() {
                let (f, c) = (prep.free[p / NX], p % NX);
                if let Some(j) = pen.shapes.iter().position(|&s| s == f) {
                    for i in 0..pen.reference.len() {
                        jac[(base + i * ns + j, p)] = pen.weights[j] * prep.net_of(i, f)[0][c];
                    }
                }
            }
        }
        jac
    }
}

/// Binds the problem to a system's full dimension `N` for argmin.
pub struct ArgminProblem<'a, Sys, const NX: usize, const NS: usize, const N: usize>(
    pub PlanResiduals<'a, Sys, NX, NS>,
);

impl<Sys, const NX: usize, const NS: usize, const N: usize> ArgminProblem<'_, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    /// Residuals at `p`.
    pub fn residuals(&self, p: &DVector<f64>) -> DVector<f64> {
        self.0.evaluate::<N>(p).0
    }
    /// Jacobian at `p`.
    pub fn jacobian_at(&self, p: &DVector<f64>) -> DMatrix<f64> {
        self.0.jacobian_for::<N>(p)
    }
}

/// argmin's `Operator` (the residuals), `Jacobian` and `CostFunction` (`J = ‖r‖²`, Eq. 30;
/// `f64::MAX` where it is not finite, so a line search backs off) for a type with `residuals`
/// and `jacobian_at`: [`ArgminProblem`] and `Tracked` differ only in what `residuals` records.
macro_rules! argmin_problem {
    ($ty:ident) => {
        impl<Sys, const NX: usize, const NS: usize, const N: usize> Operator
            for $ty<'_, Sys, NX, NS, N>
        where
            Sys: ShapeAcceleratedSystem<NX, NS, N>,
        {
            type Param = DVector<f64>;
            type Output = DVector<f64>;
            fn apply(&self, p: &Self::Param) -> Result<Self::Output, Error> {
                Ok(self.residuals(p))
            }
        }

        impl<Sys, const NX: usize, const NS: usize, const N: usize> Jacobian
            for $ty<'_, Sys, NX, NS, N>
        where
            Sys: ShapeAcceleratedSystem<NX, NS, N>,
        {
            type Param = DVector<f64>;
            type Jacobian = DMatrix<f64>;
            fn jacobian(&self, p: &Self::Param) -> Result<Self::Jacobian, Error> {
                Ok(self.jacobian_at(p))
            }
        }

        impl<Sys, const NX: usize, const NS: usize, const N: usize> CostFunction
            for $ty<'_, Sys, NX, NS, N>
        where
            Sys: ShapeAcceleratedSystem<NX, NS, N>,
        {
            type Param = DVector<f64>;
            type Output = f64;
            fn cost(&self, p: &Self::Param) -> Result<f64, Error> {
                let c = self.residuals(p).norm_squared();
                Ok(if c.is_finite() { c } else { f64::MAX })
            }
        }
    };
}

argmin_problem!(ArgminProblem);
argmin_problem!(Tracked);

/// The accelerations of the lowest-cost point evaluated so far, kept so that the final plan
/// need not evaluate Γ over the samples again at the optimiser's best point.
pub(crate) struct Best<const NX: usize> {
    /// The parameters evaluated.
    pub params: DVector<f64>,
    /// Their J (`‖r‖²`, as the optimiser computes it).
    pub cost: f64,
    /// `q̈_x^p` per sample at `params`.
    pub acc: Vec<SVector<f64, NX>>,
}

impl<const NX: usize> Best<NX> {
    /// The accelerations at `p` if `best` holds them.
    pub fn accelerations_at(
        best: &RefCell<Option<Self>>,
        p: &DVector<f64>,
    ) -> Option<Vec<SVector<f64, NX>>> {
        let best = best.borrow_mut().take()?;
        (best.params == *p).then_some(best.acc)
    }
}

/// [`ArgminProblem`] for the optimiser's run: every residual evaluation is also offered to a
/// [`Best`] record, which outlives the run (argmin's executor owns the problem).
pub(crate) struct Tracked<'a, Sys, const NX: usize, const NS: usize, const N: usize> {
    /// The problem.
    pub bound: ArgminProblem<'a, Sys, NX, NS, N>,
    /// The lowest-cost evaluation so far.
    pub best: &'a RefCell<Option<Best<NX>>>,
}

impl<Sys, const NX: usize, const NS: usize, const N: usize> Tracked<'_, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    /// Residuals at `p`, recorded when their J is the lowest so far.
    pub fn residuals(&self, p: &DVector<f64>) -> DVector<f64> {
        let (r, acc) = self.bound.0.evaluate::<N>(p);
        if let Some(acc) = acc {
            let cost = r.norm_squared();
            let mut best = self.best.borrow_mut();
            if cost.is_finite() && best.as_ref().is_none_or(|b| cost < b.cost) {
                *best = Some(Best {
                    params: p.clone(),
                    cost,
                    acc,
                });
            }
        }
        r
    }

    /// Jacobian at `p` (nothing to record: the residuals at `p` were offered already).
    pub fn jacobian_at(&self, p: &DVector<f64>) -> DMatrix<f64> {
        self.bound.jacobian_at(p)
    }
}

/// `J` and its gradient `2 Jᵀ r` at `k` (for optimality checks).
pub fn cost_and_gradient<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    prep: &Prepared<NX, NS>,
    k: &DMatrix<f64>,
) -> (f64, DVector<f64>)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let problem = ArgminProblem::<Sys, NX, NS, N>(PlanResiduals { sys, prep });
    let ks = SMatrix::<f64, NS, NX>::from_column_slice(k.as_slice());
    let p = prep.params_from(&ks);
    let r = problem.residuals(&p);
    let jac = problem.jacobian_at(&p);
    (r.norm_squared(), jac.tr_mul(&r) * 2.0)
}
