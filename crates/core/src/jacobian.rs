//! Γ's derivatives with respect to its arguments (Eq. 9 differentiated), the quantity the
//! planner's Levenberg–Marquardt needs once per sample and iteration, and the shared helpers of
//! [`ShapeAcceleratedSystem::gamma_directional`] and its overrides.

use crate::error::ModelError;
use crate::lanes::Lanes64;
use crate::system::ShapeAcceleratedSystem;
use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;

/// Γ (Eq. 9) at `(q_s, q̇_s, q̈_s)` with its partial derivatives: `∂Γ/∂q_s`, `∂Γ/∂q̇_s` and
/// `∂Γ/∂q̈_s` (each n_x × n_s, column `j` the derivative with respect to shape `j`).
///
/// A system's closed-form fast path may fill only the columns its caller needs (see
/// [`ShapeAcceleratedSystem::gamma_directional`]); the others are then zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GammaJacobian<const NX: usize, const NS: usize> {
    /// Γ itself.
    pub value: SVector<f64, NX>,
    /// `∂Γ/∂q_s`.
    pub d_qs: SMatrix<f64, NX, NS>,
    /// `∂Γ/∂q̇_s`.
    pub d_qsd: SMatrix<f64, NX, NS>,
    /// `∂Γ/∂q̈_s`: `−M_sux⁻¹ M_sus`, since Γ is linear in `q̈_s` (Eq. 9).
    pub d_qsdd: SMatrix<f64, NX, NS>,
}

impl<const NX: usize, const NS: usize> GammaJacobian<NX, NS> {
    /// The directional derivative `∂Γ/∂q_s δq + ∂Γ/∂q̇_s δq̇ + ∂Γ/∂q̈_s δq̈` along
    /// `direction = [δq, δq̇, δq̈]`. Written out, without branches: nalgebra's generic product
    /// costs more at these sizes, and skipping the zero entries cost more than it saved.
    #[inline]
    pub fn along(&self, direction: &[SVector<f64, NS>; 3]) -> SVector<f64, NX> {
        let [a, b, c] = direction;
        let mut out = SVector::<f64, NX>::zeros();
        for j in 0..NS {
            for r in 0..NX {
                out[r] += self.d_qs[(r, j)] * a[j]
                    + self.d_qsd[(r, j)] * b[j]
                    + self.d_qsdd[(r, j)] * c[j];
            }
        }
        out
    }

    /// [`Self::along`] for each of `directions`, into `out` (as long as `directions`); returns
    /// Γ: what an override of [`ShapeAcceleratedSystem::gamma_directional`] returns once it has
    /// the Jacobian.
    pub fn along_each(
        &self,
        directions: &[[SVector<f64, NS>; 3]],
        out: &mut [SVector<f64, NX>],
    ) -> SVector<f64, NX> {
        debug_assert_eq!(directions.len(), out.len());
        for (d, o) in directions.iter().zip(out.iter_mut()) {
            *o = self.along(d);
        }
        self.value
    }
}

impl<const NS: usize> GammaJacobian<2, NS> {
    /// Γ and the columns `cols` of its Jacobian from a generated closed form of the two
    /// unactuated rows (the ballbots' `fast::gamma_jacobian`): `m[r]` the coefficients of row
    /// `r` (`[k]` that of `q̈[k]`, the two positions first and then the `NS` shapes, and
    /// `[W − 1]` the rest `h`, so `W = NS + 3`), `dm[c][r]` their partials with respect to
    /// `q_s[cols[c]]` and `dh[c][r]` that of `h` with respect to `q̇_s[cols[c]]`; the other
    /// columns are zero. Differentiating `M_sux Γ + M_sus q̈_s + h = 0` (Eq. 6 with `q̈_x = Γ`):
    /// `M_sux ∂Γ = −(∂M_sux Γ + ∂M_sus q̈_s + ∂h)`, and `∂Γ/∂q̈_s = −M_sux⁻¹ M_sus` (Γ is
    /// linear in `q̈_s`); one inverse of `M_sux` serves Γ and every column.
    #[inline(always)]
    pub fn from_rows<const W: usize, const K: usize>(
        qs: &SVector<f64, NS>,
        qsdd: &SVector<f64, NS>,
        m: [[f64; W]; 2],
        cols: [usize; K],
        dm: [[[f64; W]; 2]; K],
        dh: [[f64; 2]; K],
    ) -> Result<Self, ModelError> {
        debug_assert_eq!(W, NS + 3, "two positions, the shapes, then h");
        let a = [[m[0][0], m[0][1]], [m[1][0], m[1][1]]];
        let mut b = [-m[0][W - 1], -m[1][W - 1]];
        for (br, mr) in b.iter_mut().zip(&m) {
            for i in 0..NS {
                *br -= mr[i + 2] * qsdd[i];
            }
        }
        let [g0, g1] = crate::engine::solve2(a, b).ok_or_else(|| crate::singular(qs))?;
        // solve2's arithmetic, its determinant computed once (it was non-singular just now).
        let inv = (a[0][0] * a[1][1] - a[0][1] * a[1][0]).recip();
        let solve = |b: [f64; 2]| {
            [
                (b[0] * a[1][1] - a[0][1] * b[1]) * inv,
                (a[0][0] * b[1] - a[1][0] * b[0]) * inv,
            ]
        };
        let mut jac = GammaJacobian {
            value: SVector::<f64, 2>::new(g0, g1),
            d_qs: SMatrix::zeros(),
            d_qsd: SMatrix::zeros(),
            d_qsdd: SMatrix::zeros(),
        };
        for ((&j, d), h) in cols.iter().zip(&dm).zip(&dh) {
            let r = d.map(|dr| {
                let mut acc = dr[0] * g0 + dr[1] * g1 + dr[W - 1];
                for i in 0..NS {
                    acc += dr[i + 2] * qsdd[i];
                }
                -acc
            });
            let cq = solve(r);
            let cqd = solve([-h[0], -h[1]]);
            let cqdd = solve([-m[0][j + 2], -m[1][j + 2]]);
            for r in 0..2 {
                jac.d_qs[(r, j)] = cq[r];
                jac.d_qsd[(r, j)] = cqd[r];
                jac.d_qsdd[(r, j)] = cqdd[r];
            }
        }
        Ok(jac)
    }
}

/// The shape indices some direction moves (`q_s`, `q̇_s` or `q̈_s` non-zero in that row): the
/// columns of a [`GammaJacobian`] that a set of directional derivatives needs.
pub fn moved_shapes<const NS: usize>(directions: &[[SVector<f64, NS>; 3]]) -> [bool; NS] {
    let mut moved = [false; NS];
    for d in directions {
        for v in d {
            for (j, m) in moved.iter_mut().enumerate() {
                *m |= v[j] != 0.0;
            }
        }
    }
    moved
}

/// [`ShapeAcceleratedSystem::gamma_directional`]'s default: exact forward-mode AD of
/// [`ShapeAcceleratedSystem::gamma`] (`out[i]` the derivative along `directions[i]`), or one
/// `f64` pass when there is no direction; returns Γ. Public so that an override can fall back
/// on it.
///
/// One direction is one `Dual64` pass; several are carried together, up to four per pass, on
/// [`Lanes`](crate::Lanes) (the value, its sines, cosines and divisions computed once for all of
/// them), whose every tangent is the `Dual64` pass's bit for bit.
pub fn gamma_directional_ad<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    x: &[SVector<f64, NS>; 3],
    directions: &[[SVector<f64, NS>; 3]],
    out: &mut [SVector<f64, NX>],
) -> Result<SVector<f64, NX>, ModelError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    debug_assert_eq!(directions.len(), out.len());
    match directions.len() {
        0 => sys.gamma(&x[0], &x[1], &x[2]),
        1 => {
            let seed = |v: &SVector<f64, NS>, t: &SVector<f64, NS>| -> SVector<Dual64, NS> {
                SVector::from_fn(|r, _| Dual64::new(v[r], t[r]))
            };
            let d = &directions[0];
            let g = sys.gamma(
                &seed(&x[0], &d[0]),
                &seed(&x[1], &d[1]),
                &seed(&x[2], &d[2]),
            )?;
            out[0] = g.map(|v| v.eps);
            Ok(g.map(|v| v.re))
        }
        _ => several(sys, x, directions, out),
    }
}

/// Two directions in one pass of two lanes, more in passes of four.
#[inline(never)]
fn several<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    x: &[SVector<f64, NS>; 3],
    directions: &[[SVector<f64, NS>; 3]],
    out: &mut [SVector<f64, NX>],
) -> Result<SVector<f64, NX>, ModelError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    if directions.len() == 2 {
        return lanes::<Sys, NX, NS, N, 2>(sys, x, directions, out);
    }
    let mut value = None;
    for (d, o) in directions.chunks(4).zip(out.chunks_mut(4)) {
        let v = lanes::<Sys, NX, NS, N, 4>(sys, x, d, o)?;
        value.get_or_insert(v);
    }
    Ok(value.expect("at least one direction"))
}

/// One [`Lanes`](crate::Lanes) pass of Γ for up to `L` directions (the lanes past
/// `directions.len()` carry zero tangents); returns Γ.
fn lanes<Sys, const NX: usize, const NS: usize, const N: usize, const L: usize>(
    sys: &Sys,
    x: &[SVector<f64, NS>; 3],
    directions: &[[SVector<f64, NS>; 3]],
    out: &mut [SVector<f64, NX>],
) -> Result<SVector<f64, NX>, ModelError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    debug_assert!(directions.len() <= L && directions.len() == out.len());
    let seed = |o: usize| -> SVector<Lanes64<L>, NS> {
        SVector::from_fn(|r, _| {
            let eps = SVector::<f64, L>::from_fn(|l, _| directions.get(l).map_or(0.0, |d| d[o][r]));
            Lanes64::<L>::new(x[o][r], eps)
        })
    };
    let g = sys.gamma(&seed(0), &seed(1), &seed(2))?;
    for (l, o) in out.iter_mut().enumerate() {
        *o = g.map(|v| v.eps[l]);
    }
    Ok(g.map(|v| v.re))
}
