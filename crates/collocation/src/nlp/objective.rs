//! The objective `f(x) = Σ ‖S q_k − p^d_k‖² + ε Σ ‖u_k‖²`, its gradient, and the QP's constant
//! Hessian (exact for this quadratic objective, plus `δ I`).

use super::Transcribed;
use shapeplan_core::ShapeAcceleratedSystem;

impl<Sys, const NX: usize, const NS: usize, const N: usize> Transcribed<'_, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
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
}
