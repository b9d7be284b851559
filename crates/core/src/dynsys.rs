//! A type-erased, `f64`, input-checked view of any system, for front ends (CLI, config files)
//! that choose the system at run time. The hot paths use [`ShapeAcceleratedSystem`] directly.

use crate::contributions::Contributions;
use crate::coordinates::{Coordinate, ShapeSet};
use crate::error::{ModelError, check_vector};
use crate::params::ParameterSet;
use crate::system::ShapeAcceleratedSystem;
use nalgebra::{DMatrix, DVector, SVector};
use std::marker::PhantomData;

/// Dimensions of a system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dims {
    /// Number of coordinates `n`.
    pub n: usize,
    /// Position variables `n_x`.
    pub nx: usize,
    /// Shape variables `n_s = n_sa + n_su`.
    pub ns: usize,
    /// Actuated shape variables `n_sa` (`n_su = n_x`).
    pub nsa: usize,
}

/// Object-safe view of a [`ShapeAcceleratedSystem`] on `f64` with checked inputs.
pub trait DynSystem: Send + Sync {
    /// Machine name.
    fn name(&self) -> &'static str;
    /// Dimensions.
    fn dims(&self) -> Dims;
    /// Coordinates in the order of `q`.
    fn coordinates(&self) -> Vec<Coordinate>;
    /// Shape sets.
    fn shape_sets(&self) -> &'static [ShapeSet];
    /// `(name, value)` of every parameter.
    fn parameters(&self) -> Vec<(&'static str, f64)>;
    /// `M(q)`; `q` has `n` entries.
    fn mass_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>, ModelError>;
    /// `C(q, q̇) q̇`.
    fn coriolis(&self, q: &[f64], qd: &[f64]) -> Result<DVector<f64>, ModelError>;
    /// `G(q)`.
    fn gravity_forces(&self, q: &[f64]) -> Result<DVector<f64>, ModelError>;
    /// Γ (Eq. 9); each argument has `n_s` entries.
    fn gamma(&self, qs: &[f64], qsd: &[f64], qsdd: &[f64]) -> Result<DVector<f64>, ModelError>;
    /// Γ' (Eq. 15).
    fn gamma_static(&self, qs: &[f64]) -> Result<DVector<f64>, ModelError>;
    /// K⁰_qs (Eq. 16), n_x × n_s.
    fn k0_qs(&self) -> Result<DMatrix<f64>, ModelError>;
    /// K⁰_qx (Eqs. 19/24), n_s × n_x.
    fn k0_qx(&self, c: &Contributions) -> Result<DMatrix<f64>, ModelError>;
}

/// Wraps a statically-sized system as a [`DynSystem`].
pub struct Erased<T, const NX: usize, const NS: usize, const N: usize> {
    inner: T,
    _dims: PhantomData<([(); NX], [(); NS], [(); N])>,
}

impl<T, const NX: usize, const NS: usize, const N: usize> Erased<T, NX, NS, N>
where
    T: ShapeAcceleratedSystem<NX, NS, N> + Send + Sync + 'static,
{
    /// Wraps `inner`.
    pub fn new(inner: T) -> Self {
        Self {
            inner,
            _dims: PhantomData,
        }
    }

    /// Wraps `inner` into a box.
    pub fn boxed(inner: T) -> Box<dyn DynSystem> {
        Box::new(Self::new(inner))
    }

    /// The wrapped system.
    pub fn inner(&self) -> &T {
        &self.inner
    }
}

fn vec_n<const K: usize>(field: &str, v: &[f64]) -> Result<SVector<f64, K>, ModelError> {
    check_vector(field, v, K)?;
    Ok(SVector::from_column_slice(v))
}

impl<T, const NX: usize, const NS: usize, const N: usize> DynSystem for Erased<T, NX, NS, N>
where
    T: ShapeAcceleratedSystem<NX, NS, N> + Send + Sync + 'static,
{
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn dims(&self) -> Dims {
        Dims {
            n: N,
            nx: NX,
            ns: NS,
            nsa: NS - NX,
        }
    }
    fn coordinates(&self) -> Vec<Coordinate> {
        self.inner.coordinates().to_vec()
    }
    fn shape_sets(&self) -> &'static [ShapeSet] {
        self.inner.shape_sets()
    }
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.inner.params().values()
    }
    fn mass_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>, ModelError> {
        let q = vec_n::<N>("q", q)?;
        let m = self.inner.mass_matrix(&q);
        Ok(DMatrix::from_column_slice(N, N, m.as_slice()))
    }
    fn coriolis(&self, q: &[f64], qd: &[f64]) -> Result<DVector<f64>, ModelError> {
        let (q, qd) = (vec_n::<N>("q", q)?, vec_n::<N>("q_dot", qd)?);
        Ok(DVector::from_column_slice(
            self.inner.coriolis(&q, &qd).as_slice(),
        ))
    }
    fn gravity_forces(&self, q: &[f64]) -> Result<DVector<f64>, ModelError> {
        let q = vec_n::<N>("q", q)?;
        Ok(DVector::from_column_slice(
            self.inner.gravity_forces(&q).as_slice(),
        ))
    }
    fn gamma(&self, qs: &[f64], qsd: &[f64], qsdd: &[f64]) -> Result<DVector<f64>, ModelError> {
        let a = vec_n::<NS>("qs", qs)?;
        let b = vec_n::<NS>("qs_dot", qsd)?;
        let c = vec_n::<NS>("qs_ddot", qsdd)?;
        let g = self.inner.gamma(&a, &b, &c)?;
        Ok(DVector::from_column_slice(g.as_slice()))
    }
    fn gamma_static(&self, qs: &[f64]) -> Result<DVector<f64>, ModelError> {
        let a = vec_n::<NS>("qs", qs)?;
        let g = self.inner.gamma_static(&a)?;
        Ok(DVector::from_column_slice(g.as_slice()))
    }
    fn k0_qs(&self) -> Result<DMatrix<f64>, ModelError> {
        let k = self.inner.k0_qs()?;
        Ok(DMatrix::from_column_slice(NX, NS, k.as_slice()))
    }
    fn k0_qx(&self, c: &Contributions) -> Result<DMatrix<f64>, ModelError> {
        let k = self.inner.k0_qx(c)?;
        Ok(DMatrix::from_column_slice(NS, NX, k.as_slice()))
    }
}

/// Builds parameters from a preset (or the default one) and `name=value` overrides.
pub fn build_params<P: ParameterSet>(
    preset: Option<&str>,
    overrides: &[(String, f64)],
) -> Result<P, ModelError> {
    let mut p = match preset {
        Some(name) => P::preset(name)?,
        None => P::default_preset(),
    };
    for (name, value) in overrides {
        p.set(name, *value)?;
    }
    p.validate()?;
    Ok(p)
}
