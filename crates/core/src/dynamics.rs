//! Forward dynamics: Eq. 2 solved for `q̈`, `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q))`, and its exact
//! linearisation. The provided methods
//! [`ShapeAcceleratedSystem::forward_dynamics`]
//! and [`forward_dynamics_linearized`](crate::ShapeAcceleratedSystem::forward_dynamics_linearized)
//! are written here once, for the simulator's plant, the collocation baseline and the
//! conformance kit; they take `M` and the bias from
//! [`mass_and_bias`](crate::ShapeAcceleratedSystem::mass_and_bias) (the AD engine by default,
//! a system's generated closed form where it has one).
//!
//! `M` is symmetric positive definite (checked by the conformance kit), so a Cholesky
//! factorisation solves it. [`Cholesky`] is generic over the [`Scalar`] (the same solve on
//! `f64` and on dual numbers) and on `f64` performs the arithmetic of nalgebra's
//! `Matrix::cholesky` and `Cholesky::solve` operation for operation, which the simulator and
//! the collocation used before, so their results are bit for bit those of before on every
//! system whose `M` and bias did not change.

use crate::error::ModelError;
use crate::scalar::{Scalar, re};
use crate::system::ShapeAcceleratedSystem;
use nalgebra::{Const, SMatrix, SVector, U1};
use num_dual::DualVec;

/// The Cholesky factor `L` of a symmetric positive definite `K × K` matrix, `A = L Lᵀ` (only
/// the lower triangle of `A` is read).
#[derive(Clone, Copy, Debug)]
pub struct Cholesky<S, const K: usize> {
    /// `L` in the lower triangle (the strict upper triangle holds what `A` had there).
    l: SMatrix<S, K, K>,
}

impl<S: Scalar, const K: usize> Cholesky<S, K> {
    /// Factors `a`; `None` when a pivot is not positive (on its real part) or not finite: `a` is
    /// not positive definite, or not a number.
    pub fn new(a: &SMatrix<S, K, K>) -> Option<Self> {
        // Column-major arrays (`l[column][row]`): fixed-size loops the compiler unrolls, with
        // no bounds checks left (the factor runs once per forward-dynamics evaluation).
        let mut l = a.data.0;
        for j in 0..K {
            let (done, rest) = l.split_at_mut(j);
            let col = &mut rest[0];
            for ck in done.iter() {
                // nalgebra's column axpy: l[i, j] = (−l[j, k]) l[i, k] + l[i, j].
                let f = -ck[j];
                for i in j..K {
                    col[i] = f * ck[i] + col[i];
                }
            }
            let d = col[j];
            // nalgebra's `try_sqrt` refuses zero, negative and NaN pivots; an infinite one is
            // refused too.
            let dr = re(d);
            if dr.is_nan() || dr <= 0.0 || dr.is_infinite() {
                return None;
            }
            let root = d.sqrt();
            col[j] = root;
            for x in col[j + 1..].iter_mut() {
                *x /= root;
            }
        }
        Some(Self {
            l: SMatrix::from_data(nalgebra::ArrayStorage(l)),
        })
    }

    /// Solves `A x = b`: `L y = b` forward, then `Lᵀ x = y` backward.
    pub fn solve(&self, b: &SVector<S, K>) -> SVector<S, K> {
        let l = &self.l.data.0;
        let mut x = b.data.0[0];
        for i in 0..K {
            let c = x[i] / l[i][i];
            x[i] = c;
            for r in i + 1..K {
                x[r] = -c * l[i][r] + x[r];
            }
        }
        for i in (0..K).rev() {
            // nalgebra's dot product of the column below the diagonal with x, summed in order.
            let mut dot = S::zero();
            for r in i + 1..K {
                dot += l[i][r] * x[r];
            }
            x[i] = (x[i] - dot) / l[i][i];
        }
        SVector::from_data(nalgebra::ArrayStorage([x]))
    }

    /// Solves `A X = B` column by column.
    pub fn solve_matrix<const C: usize>(&self, b: &SMatrix<S, K, C>) -> SMatrix<S, K, C> {
        let mut x = *b;
        for c in 0..C {
            let col = self.solve(&b.fixed_columns::<1>(c).into_owned());
            x.set_column(c, &col);
        }
        x
    }
}

/// The error for a mass matrix that cannot be factored (or forces that are not finite) at `q`.
pub fn singular_mass<S: Scalar, const N: usize>(q: &SVector<S, N>) -> ModelError {
    ModelError::SingularMass {
        at: q.iter().map(|x| re(*x)).collect(),
    }
}

/// `q̈ = M⁻¹ (τ − b)` from `M` and the bias `b = C q̇ + G` at `q`: the provided
/// [`ShapeAcceleratedSystem::forward_dynamics`]. An error when `M` is not positive definite or
/// `τ − b` or `q̈` is not finite (the state left the model's domain).
pub fn solve_forward<S: Scalar, const N: usize>(
    q: &SVector<S, N>,
    mass: &SMatrix<S, N, N>,
    bias: &SVector<S, N>,
    tau: &SVector<S, N>,
) -> Result<SVector<S, N>, ModelError> {
    let rhs = tau - bias;
    if !rhs.iter().all(|x| re(*x).is_finite()) {
        return Err(singular_mass(q));
    }
    let qdd = Cholesky::new(mass)
        .ok_or_else(|| singular_mass(q))?
        .solve(&rhs);
    if qdd.iter().all(|x| re(*x).is_finite()) {
        Ok(qdd)
    } else {
        Err(singular_mass(q))
    }
}

/// Forward dynamics at one state with its exact derivatives, on `f64`.
#[derive(Clone, Copy, Debug)]
pub struct Linearized<const N: usize> {
    /// `q̈`.
    pub qdd: SVector<f64, N>,
    /// `∂q̈/∂q`.
    pub d_q: SMatrix<f64, N, N>,
    /// `∂q̈/∂q̇`.
    pub d_qd: SMatrix<f64, N, N>,
    /// The factored `M(q)`: `∂q̈/∂τ = M⁻¹`, so `∂q̈/∂u = M⁻¹ B` is `mass.solve_matrix(&B)`.
    pub mass: Cholesky<f64, N>,
}

type Partial<const N: usize> = DualVec<f64, f64, Const<N>>;

fn grad_rows<const N: usize>(r: &SVector<Partial<N>, N>) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|i, j| r[i].eps.unwrap_generic(Const::<N>, U1)[j])
}

/// The provided [`ShapeAcceleratedSystem::forward_dynamics_linearized`]: `q̈` as
/// [`solve_forward`] gives it, and its Jacobians by the implicit-function identity instead of
/// differentiating through `M⁻¹`. `r(q, q̇, q̈(q, q̇, τ)) = τ` with `r = M q̈ + C q̇ + G` (the
/// system's [`residual`](ShapeAcceleratedSystem::residual)) gives `∂q̈/∂q = −M⁻¹ ∂r/∂q` and
/// `∂q̈/∂q̇ = −M⁻¹ ∂r/∂q̇` at `q̈` held fixed, and `∂q̈/∂τ = M⁻¹`. `∂r/∂q` and `∂r/∂q̇` come
/// from two forward-mode passes of the residual on `DualVec` numbers of width `n` (through a
/// system's generated equations where it has them); `M` is factored once, on `f64`.
pub fn linearized<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Result<Linearized<N>, ModelError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    let (m, h) = sys.mass_and_bias(q, qd);
    let mass = Cholesky::new(&m).ok_or_else(|| singular_mass(q))?;
    let qdd = mass.solve(&(tau - h));
    let seeded = |x: &SVector<f64, N>| {
        SVector::<Partial<N>, N>::from_fn(|i, _| Partial::from_re(x[i]).derivative(i))
    };
    let lift = |x: &SVector<f64, N>| x.map(Partial::<N>::from_re);
    let r_q = grad_rows(&sys.residual(&seeded(q), &lift(qd), &lift(&qdd)));
    let r_v = grad_rows(&sys.residual(&lift(q), &seeded(qd), &lift(&qdd)));
    let lin = Linearized {
        qdd,
        d_q: -mass.solve_matrix(&r_q),
        d_qd: -mass.solve_matrix(&r_v),
        mass,
    };
    let finite = lin
        .qdd
        .iter()
        .chain(lin.d_q.iter())
        .chain(lin.d_qd.iter())
        .all(|x| x.is_finite());
    if finite {
        Ok(lin)
    } else {
        Err(singular_mass(q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector4};
    use num_dual::Dual64;

    fn spd() -> Matrix4<f64> {
        let a = Matrix4::new(
            2.0, 0.3, -0.1, 0.5, 0.1, 1.5, 0.2, -0.3, 0.4, -0.2, 3.0, 0.1, 0.0, 0.6, -0.5, 1.2,
        );
        a * a.transpose() + Matrix4::identity() * 0.1
    }

    #[test]
    fn cholesky_is_nalgebra_s_bit_for_bit() {
        let a = spd();
        let b = Vector4::new(1.0, -2.0, 0.5, 3.25);
        let ours = Cholesky::new(&a).unwrap().solve(&b);
        let theirs = a.cholesky().unwrap().solve(&b);
        assert_eq!(ours, theirs);
        assert!((a * ours - b).amax() < 1e-12);
        let bm = SMatrix::<f64, 4, 2>::from_fn(|i, j| (i as f64 - j as f64) * 0.7 + 0.1);
        assert_eq!(
            Cholesky::new(&a).unwrap().solve_matrix(&bm),
            a.cholesky().unwrap().solve(&bm)
        );
    }

    /// Bit for bit at every size the systems use (2, 4, 8) on many SPD matrices.
    fn same_as_nalgebra<const K: usize>(seed: u64) {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..200 {
            let g = SMatrix::<f64, K, K>::from_fn(|_, _| next());
            let a = g * g.transpose() + SMatrix::<f64, K, K>::identity() * 0.05;
            let b = SVector::<f64, K>::from_fn(|_, _| next() * 10.0);
            let ours = Cholesky::new(&a).unwrap();
            let theirs = a.cholesky().unwrap();
            assert_eq!(ours.solve(&b), theirs.solve(&b));
            assert_eq!(ours.solve_matrix(&a), theirs.solve(&a));
        }
    }

    #[test]
    fn cholesky_is_nalgebra_s_bit_for_bit_at_every_size() {
        same_as_nalgebra::<2>(1);
        same_as_nalgebra::<4>(2);
        same_as_nalgebra::<8>(3);
    }

    #[test]
    fn cholesky_refuses_what_is_not_positive_definite() {
        let mut a = spd();
        a[(2, 2)] = -1.0;
        assert!(Cholesky::new(&a).is_none());
        a[(2, 2)] = f64::NAN;
        assert!(Cholesky::new(&a).is_none());
        assert!(Cholesky::new(&Matrix4::<f64>::zeros()).is_none());
    }

    #[test]
    fn cholesky_carries_derivatives() {
        // d/dt of x(t) = A(t)⁻¹ b for A(t) = A + t I: −A⁻¹ x.
        let a = spd();
        let b = Vector4::new(1.0, -2.0, 0.5, 3.25);
        let x = a.cholesky().unwrap().solve(&b);
        let ad = a.map(Dual64::from) + Matrix4::from_diagonal_element(Dual64::new(0.0, 1.0));
        let xd = Cholesky::new(&ad).unwrap().solve(&b.map(Dual64::from));
        let want = -a.cholesky().unwrap().solve(&x);
        assert!((xd.map(|v| v.eps) - want).amax() < 1e-12);
        assert!((xd.map(|v| v.re) - x).amax() < 1e-14);
    }
}
