//! The equality constraints `c(x)`: the initial state and end-rest rows (linear) and the
//! defects of every interval, as values alone (line-search trials) or with every interval's
//! dense Jacobian block (the QP).

use super::{Transcribed, block_cols};
use crate::dynamics::{accel, linearize};
use crate::settings::Transcription;
use nalgebra::SVector;
use shapeplan_core::ShapeAcceleratedSystem;

impl<Sys, const NX: usize, const NS: usize, const N: usize> Transcribed<'_, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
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
}
