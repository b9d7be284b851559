//! The constraint Jacobian's structure and values: the sparsity of an interval's defect
//! block, the constant rows, and the dense blocks of both transcriptions (the Hermite–Simpson
//! midpoint chained by hand on fixed-size blocks).

use super::Transcribed;
use crate::dynamics::Lin;
use crate::settings::Transcription;
use nalgebra::SMatrix;
use shapeplan_core::ShapeAcceleratedSystem;

impl<Sys, const NX: usize, const NS: usize, const N: usize> Transcribed<'_, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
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

    pub(super) fn trapezoid_block(&self, l0: &Lin<N, NS>, l1: &Lin<N, NS>, blk: &mut [f64]) {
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

    pub(super) fn hermite_simpson_block(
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
    use crate::nlp::block_cols;
    use crate::settings::CollocationSettings;
    use nalgebra::SVector;
    use shapeplan_ballbot::Ballbot;
    use shapeplan_cart_pole::CartPole;

    /// The AD block Jacobian equals central differences of `constraints` (both transcriptions,
    /// a 3D system with every coupling, at a non-trivial state).
    fn check<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys)
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        for tr in [Transcription::Trapezoidal, Transcription::HermiteSimpson] {
            let st = CollocationSettings::default()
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
