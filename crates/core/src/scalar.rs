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

/// `(sin a, cos a)`, bit for bit `(a.sin(), a.cos())` (what `a.sin_cos()` computes). On `f64`
/// under glibc (Linux, GNU) one call of its `sincos`, which reduces the argument and saves and
/// restores the rounding mode once for both, where `sin` and `cos` each do; glibc's `sincos`
/// gives its `sin` and `cos` bit for bit (test `sin_cos_is_sin_and_cos_bit_for_bit`). LLVM
/// merges a `sin` and a `cos` of one argument into that call by itself when both stay in one
/// basic block (the generated `fast.rs` and `eom.rs`); where a branch separates their uses
/// (a singularity check between them, as in the planar systems' Γ) it does not, and this
/// function makes the one call (docs/benchmarks.md, "sin and cos in one call"). Other
/// scalars (dual numbers) take their own `sin_cos`.
#[inline(always)]
pub fn sin_cos<S: Scalar>(a: S) -> (S, S) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    if let Some(&x) = (&a as &dyn std::any::Any).downcast_ref::<f64>() {
        let (s, c) = glibc::sincos(x);
        return (S::from(s), S::from(c));
    }
    a.sin_cos()
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
mod glibc {
    unsafe extern "C" {
        // glibc's libm (which std links on linux-gnu): `void sincos(double, double *, double *)`.
        #[link_name = "sincos"]
        fn libm_sincos(x: f64, sin: *mut f64, cos: *mut f64);
    }

    /// glibc's `sincos(x)`.
    #[inline(always)]
    pub(super) fn sincos(x: f64) -> (f64, f64) {
        let (mut s, mut c) = (0.0, 0.0);
        // SAFETY: `sincos` reads `x` and writes one f64 through each pointer, both to live
        // locals of this frame; it has no other effect (errno is not set for finite `x`, and an
        // infinite one sets EDOM as `sin` does).
        unsafe { libm_sincos(x, &mut s, &mut c) };
        (s, c)
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// `sin_cos` on `f64` gives `sin` and `cos` bit for bit (the golden plans depend on it),
    /// at random arguments of every magnitude (both sides of glibc's branch points 2⁻²⁶, 0.126,
    /// 0.855469 and 2.426265) and at special values; dual numbers keep their own `sin_cos`.
    #[test]
    fn sin_cos_is_sin_and_cos_bit_for_bit() {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let scales = [
            1e-9, 1.5e-8, 1e-6, 1e-3, 0.126, 0.3, 0.855_469, 1.0, 2.426_265, 3.2, 10.0, 1e3, 1e6,
            1e300,
        ];
        let mut args: Vec<f64> = scales
            .iter()
            .flat_map(|&scale| {
                (0..20_000)
                    .map(|_| ((next() >> 11) as f64 / (1_u64 << 53) as f64 * 2.0 - 1.0) * scale)
                    .collect::<Vec<_>>()
            })
            .collect();
        args.extend([
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
        ]);
        for x in args {
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (x.sin().to_bits(), x.cos().to_bits()),
                "x = {x:e}"
            );
        }
        for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "x = {x}");
        }
        let d = Dual64::new(0.3, 1.5);
        let ((s, c), (s2, c2)) = (sin_cos(d), d.sin_cos());
        assert_eq!(
            [s.re, s.eps, c.re, c.eps].map(f64::to_bits),
            [s2.re, s2.eps, c2.re, c2.eps].map(f64::to_bits)
        );
    }
}
