//! The scalar type the physics is written over.

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign, Matrix3, Vector3};
use num_dual::DualNum;

/// A real scalar on which the physics runs: `f64` or any (nested) dual number of num-dual.
///
/// Why not `nalgebra::RealField`: num-dual implements `RealField` only for first-level dual
/// numbers over `f64`, but the core nests them (a time jet inside a Jacobian pass inside a
/// caller's Jacobian of Γ). `DualNum<f64>` is closed under nesting, and together with the
/// nalgebra operator bounds it gives matrix algebra on every level.
pub trait Scalar:
    DualNum<f64> + Copy + nalgebra::Scalar + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign
{
}

impl<T> Scalar for T where
    T: DualNum<f64> + Copy + nalgebra::Scalar + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign
{
}

/// Converts a parameter (kept as `f64`) to the scalar type where it is used.
#[inline]
pub fn lit<S: Scalar>(x: f64) -> S {
    S::from(x)
}

/// Right-handed rotation about the x axis by `a` radians.
#[inline]
pub fn rot_x<S: Scalar>(a: S) -> Matrix3<S> {
    let (s, c) = a.sin_cos();
    let (o, z) = (S::one(), S::zero());
    Matrix3::new(o, z, z, z, c, -s, z, s, c)
}

/// Right-handed rotation about the y axis by `a` radians.
#[inline]
pub fn rot_y<S: Scalar>(a: S) -> Matrix3<S> {
    let (s, c) = a.sin_cos();
    let (o, z) = (S::one(), S::zero());
    Matrix3::new(c, z, s, z, o, z, -s, z, c)
}

/// `vee` of the skew-symmetric part of `a`: the vector `w` with `[w]× = (a − aᵀ)/2`.
#[inline]
pub fn vee<S: Scalar>(a: &Matrix3<S>) -> Vector3<S> {
    let half = lit::<S>(0.5);
    Vector3::new(
        (a[(2, 1)] - a[(1, 2)]) * half,
        (a[(0, 2)] - a[(2, 0)]) * half,
        (a[(1, 0)] - a[(0, 1)]) * half,
    )
}

/// The real (`f64`) part of any scalar.
#[inline]
pub fn re<S: Scalar>(x: S) -> f64 {
    x.re()
}
