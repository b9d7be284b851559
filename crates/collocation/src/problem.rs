//! The transcribed nonlinear program: variable layout, objective, constraints and the exact
//! sparse constraint Jacobian, per collocation point on fixed-size blocks.
//!
//! Variables: point `k` holds `z_k = [q_k (n), q̇_k (n), u_k (n_s)]`, `w = 2n + n_s` numbers,
//! at offset `k w`. Equality rows: the initial state (`2n`), the defects of every interval
//! (`2n` each), and with rest at the end `q̇ = 0` (`n`), `q_s = 0` (`n_s`), `p = p^d(T)` (`n_x`).
//! Bounds (lean, torque) are simple variable bounds.

use crate::dynamics::{Lin, accel, linearize};
use crate::settings::{Settings, Transcription};
use nalgebra::{SMatrix, SVector};
use shapeplan_core::{Role, ShapeAcceleratedSystem};

/// A bounded variable: index, lower and upper bound.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounded {
    pub var: usize,
    pub lo: f64,
    pub hi: f64,
}

/// The transcribed problem with its per-point scratch (allocated once).
pub(crate) struct Transcribed<'s, Sys, const NX: usize, const NS: usize, const N: usize> {
    pub sys: &'s Sys,
    /// Actuation map `B` (n × n_s).
    pub b: SMatrix<f64, N, NS>,
    /// World position map `p = S q` (n_x × n).
    pub s: SMatrix<f64, NX, N>,
    pub points: usize,
    pub h: f64,
    pub t: Vec<f64>,
    /// Desired world positions at the points.
    pub pd: Vec<SVector<f64, NX>>,
    /// Initial state `[q(0), q̇(0)]`.
    pub q0: SVector<f64, N>,
    pub transcription: Transcription,
    pub epsilon: f64,
    pub rest: bool,
    pub bounded: Vec<Bounded>,
    lin: Vec<Lin<N, NS>>,
    mid: Vec<Lin<N, NS>>,
    acc: Vec<SVector<f64, N>>,
}

/// Local columns of an interval's block: `[z_k, z_{k+1}]`.
pub(crate) const fn block_cols<const N: usize, const NS: usize>() -> usize {
    2 * (2 * N + NS)
}

impl<'s, Sys, const NX: usize, const NS: usize, const N: usize> Transcribed<'s, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    /// Sets the problem up; `pd` holds the desired world positions at the `points` points.
    pub fn new(sys: &'s Sys, duration: f64, pd: Vec<SVector<f64, NX>>, st: &Settings) -> Self {
        let points = st.points();
        let h = duration / (points - 1) as f64;
        let bd = sys.actuation_map();
        let b = SMatrix::<f64, N, NS>::from_fn(|r, c| bd[(r, c)]);
        let s = SMatrix::<f64, NX, N>::from_fn(|r, c| {
            let (mut qx, mut qs) = (SVector::<f64, NX>::zeros(), SVector::<f64, NS>::zeros());
            if c < NX {
                qx[c] = 1.0;
            } else {
                qs[c - NX] = 1.0;
            }
            sys.world_position(&qx, &qs)[r]
        });
        let mut q0 = SVector::<f64, N>::zeros();
        let x0 = sys.position_at_rest(&pd[0]);
        for i in 0..NX {
            q0[i] = x0[i];
        }
        let w = 2 * N + NS;
        let mut bounded = Vec::new();
        let lean = st.lean_limit_deg().to_radians();
        let coords = sys.coordinates();
        for k in 0..points {
            for (j, c) in coords.iter().enumerate() {
                if c.role == Role::UnactuatedShape {
                    bounded.push(Bounded {
                        var: k * w + j,
                        lo: -lean,
                        hi: lean,
                    });
                }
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
        Self {
            sys,
            b,
            s,
            points,
            h,
            t: (0..points).map(|k| k as f64 * h).collect(),
            pd,
            q0,
            transcription: st.transcription(),
            epsilon: st.epsilon(),
            rest: st.rest_at_end(),
            bounded,
            lin: vec![Lin::default(); points],
            mid: vec![Lin::default(); points - 1],
            acc: vec![SVector::zeros(); 2 * points - 1],
        }
    }

    /// Numbers per point, `2n + n_s`.
    pub const fn w(&self) -> usize {
        2 * N + NS
    }

    /// Number of variables.
    pub fn n_var(&self) -> usize {
        self.points * self.w()
    }

    /// Row where the defects start.
    const fn defect_row0(&self) -> usize {
        2 * N
    }

    /// Row where the end-rest rows start.
    fn rest_row0(&self) -> usize {
        2 * N + (self.points - 1) * 2 * N
    }

    /// The time an equality row belongs to: 0 for the initial-state rows, the interval's
    /// midpoint `(t_k + t_{k+1})/2` for interval `k`'s defects, `T` for the end-rest rows.
    /// Reported with every iteration so a user can see *where* a solve is still infeasible.
    pub fn row_time(&self, row: usize) -> f64 {
        if row < self.defect_row0() {
            0.0
        } else if row < self.rest_row0() {
            let k = (row - self.defect_row0()) / (2 * N);
            (self.t[k] + self.t[k + 1]) / 2.0
        } else {
            self.t[self.points - 1]
        }
    }

    /// Number of equality rows.
    pub fn n_eq(&self) -> usize {
        self.rest_row0() + if self.rest { N + NS + NX } else { 0 }
    }

    pub fn q(&self, x: &[f64], k: usize) -> SVector<f64, N> {
        SVector::from_column_slice(&x[k * self.w()..k * self.w() + N])
    }
    pub fn v(&self, x: &[f64], k: usize) -> SVector<f64, N> {
        SVector::from_column_slice(&x[k * self.w() + N..k * self.w() + 2 * N])
    }
    pub fn u(&self, x: &[f64], k: usize) -> SVector<f64, NS> {
        SVector::from_column_slice(&x[k * self.w() + 2 * N..(k + 1) * self.w()])
    }

    /// `f(x) = Σ ‖S q_k − p^d_k‖² + ε Σ ‖u_k‖²`; also returns the tracking part alone.
    pub fn objective(&self, x: &[f64]) -> (f64, f64) {
        let mut track = 0.0;
        let mut effort = 0.0;
        for k in 0..self.points {
            track += (self.s * self.q(x, k) - self.pd[k]).norm_squared();
            effort += self.u(x, k).norm_squared();
        }
        (track + self.epsilon * effort, track)
    }

    /// `∇f(x)` into `g`.
    pub fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g.fill(0.0);
        let w = self.w();
        for k in 0..self.points {
            let e = self.s.tr_mul(&(self.s * self.q(x, k) - self.pd[k])) * 2.0;
            g[k * w..k * w + N].copy_from_slice(e.as_slice());
            let u = self.u(x, k) * (2.0 * self.epsilon);
            g[k * w + 2 * N..(k + 1) * w].copy_from_slice(u.as_slice());
        }
    }

    /// Upper-triangle triplets `(row, col, value)` of the constant QP Hessian: the objective's
    /// exact Hessian plus `δ I`.
    pub fn hessian_triplets(&self, delta: f64) -> Vec<(usize, usize, f64)> {
        let sts = self.s.tr_mul(&self.s) * 2.0;
        let w = self.w();
        let mut out = Vec::new();
        for k in 0..self.points {
            let o = k * w;
            for j in 0..N {
                for i in 0..=j {
                    let v = sts[(i, j)] + if i == j { delta } else { 0.0 };
                    if i == j || sts[(i, j)] != 0.0 {
                        out.push((o + i, o + j, v));
                    }
                }
            }
            for j in N..2 * N {
                out.push((o + j, o + j, delta));
            }
            for j in 2 * N..w {
                out.push((o + j, o + j, 2.0 * self.epsilon + delta));
            }
        }
        out
    }

    /// The local (row, column) pattern of an interval's `2n × 2w` defect block.
    pub fn block_pattern(&self) -> Vec<(usize, usize)> {
        let w = self.w();
        let mut p = Vec::new();
        for r in 0..2 * N {
            for c in 0..2 * w {
                let keep = match self.transcription {
                    // q-defect rows of the trapezoidal rule only touch q_i and q̇_i.
                    Transcription::Trapezoidal if r < N => {
                        c == r || c == N + r || c == w + r || c == w + N + r
                    }
                    _ => true,
                };
                if keep {
                    p.push((r, c));
                }
            }
        }
        p
    }

    /// Constant (linear) equality-row triplets `(row, col, value)`: initial state and rest.
    pub fn linear_triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut out: Vec<_> = (0..2 * N).map(|r| (r, r, 1.0)).collect();
        if self.rest {
            let (r0, o) = (self.rest_row0(), (self.points - 1) * self.w());
            for i in 0..N {
                out.push((r0 + i, o + N + i, 1.0));
            }
            for j in 0..NS {
                out.push((r0 + N + j, o + NX + j, 1.0));
            }
            for r in 0..NX {
                for c in 0..N {
                    if self.s[(r, c)] != 0.0 {
                        out.push((r0 + N + NS + r, o + c, self.s[(r, c)]));
                    }
                }
            }
        }
        out
    }

    /// Hermite midpoint state of interval `k` from the point accelerations `a0`, `a1`.
    fn midpoint(
        &self,
        x: &[f64],
        k: usize,
        a0: &SVector<f64, N>,
        a1: &SVector<f64, N>,
    ) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, NS>) {
        let h = self.h;
        let (q0, v0, u0) = (self.q(x, k), self.v(x, k), self.u(x, k));
        let (q1, v1, u1) = (self.q(x, k + 1), self.v(x, k + 1), self.u(x, k + 1));
        (
            (q0 + q1) * 0.5 + (v0 - v1) * (h / 8.0),
            (v0 + v1) * 0.5 + (a0 - a1) * (h / 8.0),
            (u0 + u1) * 0.5,
        )
    }

    /// The fixed (linear) rows' residuals into `c`.
    fn linear_rows(&self, x: &[f64], c: &mut [f64]) {
        let (q, v) = (self.q(x, 0), self.v(x, 0));
        for i in 0..N {
            c[i] = q[i] - self.q0[i];
            c[N + i] = v[i];
        }
        if self.rest {
            let k = self.points - 1;
            let r0 = self.rest_row0();
            let (q, v) = (self.q(x, k), self.v(x, k));
            for i in 0..N {
                c[r0 + i] = v[i];
            }
            for j in 0..NS {
                c[r0 + N + j] = q[NX + j];
            }
            let p = self.s * q - self.pd[k];
            for r in 0..NX {
                c[r0 + N + NS + r] = p[r];
            }
        }
    }

    /// Defect residuals of interval `k` from the accelerations at its ends and midpoint.
    fn defect(
        &self,
        x: &[f64],
        k: usize,
        a0: &SVector<f64, N>,
        a1: &SVector<f64, N>,
        mid: Option<(&SVector<f64, N>, &SVector<f64, N>)>,
        c: &mut [f64],
    ) {
        let h = self.h;
        let (q0, v0, q1, v1) = (
            self.q(x, k),
            self.v(x, k),
            self.q(x, k + 1),
            self.v(x, k + 1),
        );
        let (dq, dv) = match mid {
            None => (
                q1 - q0 - (v0 + v1) * (h / 2.0),
                v1 - v0 - (a0 + a1) * (h / 2.0),
            ),
            Some((vc, ac)) => (
                q1 - q0 - (v0 + vc * 4.0 + v1) * (h / 6.0),
                v1 - v0 - (a0 + ac * 4.0 + a1) * (h / 6.0),
            ),
        };
        let r0 = self.defect_row0() + k * 2 * N;
        c[r0..r0 + N].copy_from_slice(dq.as_slice());
        c[r0 + N..r0 + 2 * N].copy_from_slice(dv.as_slice());
    }

    /// Equality-constraint values `c(x)` (no derivatives; line-search trials). `false` where
    /// the dynamics are undefined (`M` not positive definite, non-finite).
    pub fn constraints(&mut self, x: &[f64], c: &mut [f64]) -> bool {
        let p = self.points;
        for k in 0..p {
            match accel::<Sys, NX, NS, N>(
                self.sys,
                &self.b,
                &self.q(x, k),
                &self.v(x, k),
                &self.u(x, k),
            ) {
                Some(a) => self.acc[k] = a,
                None => return false,
            }
        }
        self.linear_rows(x, c);
        for k in 0..p - 1 {
            let (a0, a1) = (self.acc[k], self.acc[k + 1]);
            let mid = match self.transcription {
                Transcription::Trapezoidal => None,
                Transcription::HermiteSimpson => {
                    let (qc, vc, uc) = self.midpoint(x, k, &a0, &a1);
                    match accel::<Sys, NX, NS, N>(self.sys, &self.b, &qc, &vc, &uc) {
                        Some(ac) => Some((vc, ac)),
                        None => return false,
                    }
                }
            };
            self.defect(x, k, &a0, &a1, mid.as_ref().map(|(v, a)| (v, a)), c);
        }
        true
    }

    /// `c(x)` and every interval's dense `2n × 2w` defect block (row-major, `blocks` holds
    /// `points − 1` of them). `false` where the dynamics are undefined.
    pub fn linearize(&mut self, x: &[f64], c: &mut [f64], blocks: &mut [f64]) -> bool {
        let p = self.points;
        for k in 0..p {
            match linearize::<Sys, NX, NS, N>(
                self.sys,
                &self.b,
                &self.q(x, k),
                &self.v(x, k),
                &self.u(x, k),
            ) {
                Some(l) => self.lin[k] = l,
                None => return false,
            }
        }
        if self.transcription == Transcription::HermiteSimpson {
            for k in 0..p - 1 {
                let (qc, vc, uc) = self.midpoint(x, k, &self.lin[k].a, &self.lin[k + 1].a);
                match linearize::<Sys, NX, NS, N>(self.sys, &self.b, &qc, &vc, &uc) {
                    Some(l) => self.mid[k] = l,
                    None => return false,
                }
            }
        }
        self.linear_rows(x, c);
        let bs = 2 * N * block_cols::<N, NS>();
        for k in 0..p - 1 {
            let (l0, l1) = (self.lin[k], self.lin[k + 1]);
            let blk = &mut blocks[k * bs..(k + 1) * bs];
            blk.fill(0.0);
            match self.transcription {
                Transcription::Trapezoidal => {
                    self.defect(x, k, &l0.a, &l1.a, None, c);
                    self.trapezoid_block(&l0, &l1, blk);
                }
                Transcription::HermiteSimpson => {
                    let lc = self.mid[k];
                    let (_, vc, _) = self.midpoint(x, k, &l0.a, &l1.a);
                    self.defect(x, k, &l0.a, &l1.a, Some((&vc, &lc.a)), c);
                    self.hermite_simpson_block(&l0, &l1, &lc, blk);
                }
            }
        }
        true
    }

    fn trapezoid_block(&self, l0: &Lin<N, NS>, l1: &Lin<N, NS>, blk: &mut [f64]) {
        let (w, h) = (self.w(), self.h);
        let mut b = Block::<N> { blk, cols: 2 * w };
        for i in 0..N {
            // d_q = q1 − q0 − h/2 (v0 + v1)
            b.add(i, i, -1.0);
            b.add(i, N + i, -h / 2.0);
            b.add(i, w + i, 1.0);
            b.add(i, w + N + i, -h / 2.0);
            // d_v = v1 − v0 − h/2 (a0 + a1)
            b.add(N + i, N + i, -1.0);
            b.add(N + i, w + N + i, 1.0);
        }
        let hh = -h / 2.0;
        b.put(N, 0, &(l0.a_q * hh));
        b.put(N, N, &(l0.a_v * hh));
        b.put(N, 2 * N, &(l0.a_u * hh));
        b.put(N, w, &(l1.a_q * hh));
        b.put(N, w + N, &(l1.a_v * hh));
        b.put(N, w + 2 * N, &(l1.a_u * hh));
    }

    fn hermite_simpson_block(
        &self,
        l0: &Lin<N, NS>,
        l1: &Lin<N, NS>,
        lc: &Lin<N, NS>,
        blk: &mut [f64],
    ) {
        let (w, h) = (self.w(), self.h);
        let id = SMatrix::<f64, N, N>::identity();
        let h8 = h / 8.0;
        // Derivatives of the midpoint velocity v_c and acceleration a_c with respect to the
        // six groups [q0, v0, u0, q1, v1, u1] (u_c = (u0 + u1)/2, q_c as in `midpoint`).
        let dv = (
            l0.a_q * h8,
            id * 0.5 + l0.a_v * h8,
            l0.a_u * h8,
            l1.a_q * (-h8),
            id * 0.5 - l1.a_v * h8,
            l1.a_u * (-h8),
        );
        let da = (
            lc.a_q * 0.5 + lc.a_v * dv.0,
            lc.a_q * h8 + lc.a_v * dv.1,
            lc.a_v * dv.2 + lc.a_u * 0.5,
            lc.a_q * 0.5 + lc.a_v * dv.3,
            lc.a_q * (-h8) + lc.a_v * dv.4,
            lc.a_v * dv.5 + lc.a_u * 0.5,
        );
        let (h6, h46) = (h / 6.0, 4.0 * h / 6.0);
        let mut b = Block::<N> { blk, cols: 2 * w };
        // d_q = q1 − q0 − h/6 (v0 + 4 v_c + v1)
        b.put(0, 0, &(-id - dv.0 * h46));
        b.put(0, N, &(-id * h6 - dv.1 * h46));
        b.put(0, 2 * N, &(dv.2 * (-h46)));
        b.put(0, w, &(id - dv.3 * h46));
        b.put(0, w + N, &(-id * h6 - dv.4 * h46));
        b.put(0, w + 2 * N, &(dv.5 * (-h46)));
        // d_v = v1 − v0 − h/6 (a0 + 4 a_c + a1)
        b.put(N, 0, &(-l0.a_q * h6 - da.0 * h46));
        b.put(N, N, &(-id - l0.a_v * h6 - da.1 * h46));
        b.put(N, 2 * N, &(-l0.a_u * h6 - da.2 * h46));
        b.put(N, w, &(-l1.a_q * h6 - da.3 * h46));
        b.put(N, w + N, &(id - l1.a_v * h6 - da.4 * h46));
        b.put(N, w + 2 * N, &(-l1.a_u * h6 - da.5 * h46));
    }
}

/// A row-major dense block being filled.
struct Block<'a, const N: usize> {
    blk: &'a mut [f64],
    cols: usize,
}

impl<const N: usize> Block<'_, N> {
    fn add(&mut self, r: usize, c: usize, v: f64) {
        self.blk[r * self.cols + c] += v;
    }
    fn put<const R: usize, const C: usize>(
        &mut self,
        r0: usize,
        c0: usize,
        m: &SMatrix<f64, R, C>,
    ) {
        for i in 0..R {
            for j in 0..C {
                self.blk[(r0 + i) * self.cols + c0 + j] += m[(i, j)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapeplan_ballbot::Ballbot;
    use shapeplan_cart_pole::CartPole;

    /// The AD block Jacobian equals central differences of `constraints` (both transcriptions,
    /// a 3D system with every coupling, at a non-trivial state).
    fn check<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys)
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        for tr in [Transcription::Trapezoidal, Transcription::HermiteSimpson] {
            let st = Settings::default()
                .with_points(5)
                .unwrap()
                .with_transcription(tr)
                .with_rest_at_end(true);
            let pd = (0..5)
                .map(|k| SVector::from_element(0.1 * k as f64))
                .collect();
            let mut p = Transcribed::<Sys, NX, NS, N>::new(sys, 1.0, pd, &st);
            let nv = p.n_var();
            let x: Vec<f64> = (0..nv).map(|i| 0.3 * ((i as f64) * 0.77).sin()).collect();
            let bc = block_cols::<N, NS>();
            let bs = 2 * N * bc;
            let mut c = vec![0.0; p.n_eq()];
            let mut blocks = vec![0.0; 4 * bs];
            assert!(p.linearize(&x, &mut c, &mut blocks));
            let mut c2 = vec![0.0; p.n_eq()];
            assert!(p.constraints(&x, &mut c2));
            for (a, b) in c.iter().zip(&c2) {
                assert!((a - b).abs() < 1e-14, "values of both paths agree");
            }
            let w = p.w();
            let pattern = p.block_pattern();
            let eps = 1e-6;
            let (mut cp, mut cm) = (vec![0.0; p.n_eq()], vec![0.0; p.n_eq()]);
            let mut worst = 0.0_f64;
            for k in 0..4 {
                for lc in 0..bc {
                    let var = k * w + lc;
                    let (mut xp, mut xm) = (x.clone(), x.clone());
                    xp[var] += eps;
                    xm[var] -= eps;
                    assert!(p.constraints(&xp, &mut cp) && p.constraints(&xm, &mut cm));
                    for r in 0..2 * N {
                        let row = 2 * N + k * 2 * N + r;
                        let fd = (cp[row] - cm[row]) / (2.0 * eps);
                        let ad = blocks[k * bs + r * bc + lc];
                        worst = worst.max((fd - ad).abs());
                        if !pattern.contains(&(r, lc)) {
                            assert_eq!(fd, 0.0, "entry outside the pattern must be zero");
                        }
                    }
                }
            }
            assert!(
                worst < 1e-7,
                "{tr:?}: AD vs central differences differ by {worst}"
            );
        }
    }

    #[test]
    fn defect_jacobian_matches_finite_differences() {
        check(&CartPole::default());
        check(&Ballbot::default());
    }
}
