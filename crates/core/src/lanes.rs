//! [`Lanes`]: a dual number with several tangents, for the planner's Jacobian pass
//! ([`crate::gamma_directional_ad`]): one evaluation carries the value once and every direction's
//! derivative, where one `Dual64` pass per direction computes the value (its sines, cosines and
//! divisions) again for every direction.
//!
//! Each tangent is computed with exactly the arithmetic of a `Dual64` pass along that direction
//! (the same expressions of num-dual's macros and the same product and quotient rules, with the
//! tangent held in a plain vector: num-dual's own `DualVec` keeps it in an `Option`, which
//! skips zero tangents and so can differ from `Dual64` in the sign of a zero), so the
//! directional derivatives, and every plan built on them, are bit for bit those of the
//! `Dual64` passes (checked by `lanes_match_dual64_passes_bit_for_bit`).

#![allow(missing_docs)] // The trait impls come from num-dual's macros.

use nalgebra::allocator::Allocator;
use nalgebra::*;
use num_dual::{DualNum, DualNumFloat, DualStruct};
// num-dual's macros name their helpers unqualified, so each is imported.
use num_dual::{
    chain_rule, first, forward_binop, impl_add_sub_rem, impl_assign_ops, impl_comparisons,
    impl_derivatives, impl_dual, impl_dual_struct, impl_first_derivatives, impl_float_const,
    impl_from_f, impl_from_primitive, impl_inv, impl_iterator, impl_neg, impl_num, impl_scalar_op,
    impl_signed, impl_zero_one, second, third, zeroth,
};
use num_traits::{Float, FloatConst, FromPrimitive, Inv, Num, One, Signed, Zero};
use std::fmt;
use std::iter::{Product, Sum};
use std::marker::PhantomData;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// A first-order dual number `re + Σ eps[i] εᵢ` with `D` independent tangents, each propagated
/// exactly as a `Dual64`'s.
#[derive(Clone, Debug)]
pub struct Lanes<T: DualNum<F>, F, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Real part.
    pub re: T,
    /// The tangents.
    pub eps: OVector<T, D>,
    f: PhantomData<F>,
}

impl<T: DualNum<F> + Copy, F: Copy, const N: usize> Copy for Lanes<T, F, Const<N>> {}

/// `N` tangents of an `f64` function.
pub type Lanes64<const N: usize> = Lanes<f64, f64, Const<N>>;

impl<T: DualNum<F>, F, D: Dim> Lanes<T, F, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// A number from its fields.
    #[inline]
    pub fn new(re: T, eps: OVector<T, D>) -> Self {
        Self {
            re,
            eps,
            f: PhantomData,
        }
    }
}

impl<T: DualNum<F> + Zero, F, D: Dim> Lanes<T, F, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The constant `re` (every tangent zero). `D` is a static dimension (`Const<N>`).
    #[inline]
    pub fn from_re(re: T) -> Self {
        let d = D::from_usize(D::try_to_usize().expect("Lanes has a static number of tangents"));
        Self::new(re, OVector::<T, D>::from_element_generic(d, U1, T::zero()))
    }
}

/* chain rule */
impl<T: DualNum<F>, F: Float, D: Dim> Lanes<T, F, D>
where
    DefaultAllocator: Allocator<D>,
{
    #[inline]
    fn chain_rule(&self, f0: T, f1: T) -> Self {
        Self::new(f0, &self.eps * f1)
    }
}

/* product rule, as `Dual`'s: eps·b.re + b.eps·re */
impl<T: DualNum<F>, F: Float, D: Dim> Mul<&Lanes<T, F, D>> for &Lanes<T, F, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Lanes<T, F, D>;
    #[inline]
    fn mul(self, other: &Lanes<T, F, D>) -> Self::Output {
        Lanes::new(
            self.re.clone() * other.re.clone(),
            &self.eps * other.re.clone() + &other.eps * self.re.clone(),
        )
    }
}

/* quotient rule, as `Dual`'s */
impl<T: DualNum<F>, F: Float, D: Dim> Div<&Lanes<T, F, D>> for &Lanes<T, F, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Lanes<T, F, D>;
    #[inline]
    fn div(self, other: &Lanes<T, F, D>) -> Lanes<T, F, D> {
        let inv = other.re.recip();
        Lanes::new(
            self.re.clone() * inv.clone(),
            (&self.eps * other.re.clone() - &other.eps * self.re.clone()) * inv.clone() * inv,
        )
    }
}

impl<T: DualNum<F>, F, D: Dim> fmt::Display for Lanes<T, F, D>
where
    DefaultAllocator: Allocator<D>,
{
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} + {:?}ε", self.re, self.eps.as_slice())
    }
}

impl_first_derivatives!(Lanes, [eps], [D], [D]);
impl_dual!(Lanes, [eps], [D], [D]);
