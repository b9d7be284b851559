//! Γ's derivatives with respect to its arguments (Eq. 9 differentiated), the quantity the
//! planner's Levenberg–Marquardt needs once per sample and iteration, and the shared helpers of
//! [`ShapeAcceleratedSystem::gamma_directional`] and its overrides.

use crate::error::ModelError;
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

/// [`ShapeAcceleratedSystem::gamma_directional`]'s default: one `Dual64` pass of
/// [`ShapeAcceleratedSystem::gamma`] per direction (exact forward-mode AD; `out[i]` the
/// derivative along `directions[i]`), or one `f64` pass when there is no direction; returns Γ.
/// Public so that an override can fall back on it.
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
    let seed = |v: &SVector<f64, NS>, t: &SVector<f64, NS>| -> SVector<Dual64, NS> {
        SVector::from_fn(|r, _| Dual64::new(v[r], t[r]))
    };
    let mut value = None;
    for (d, o) in directions.iter().zip(out.iter_mut()) {
        let g = sys.gamma(
            &seed(&x[0], &d[0]),
            &seed(&x[1], &d[1]),
            &seed(&x[2], &d[2]),
        )?;
        *o = g.map(|v| v.eps);
        value.get_or_insert(g.map(|v| v.re));
    }
    match value {
        Some(v) => Ok(v),
        None => sys.gamma(&x[0], &x[1], &x[2]),
    }
}
