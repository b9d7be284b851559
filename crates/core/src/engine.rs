//! The derivation engine: equations of motion from body descriptions by automatic
//! differentiation (Kane's form of Lagrange's equations).
//!
//! For a body with centre of mass `p(q)` and rotation `R(q)`, Lagrange's equations
//! `d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q = τ` are equivalent to (Kane's equations)
//!
//! ```text
//! Σ_b  J_v,bᵀ m_b (p̈_b + g ẑ)  +  J_ω,bᵀ (I_b ω̇_b + ω_b × I_b ω_b)  =  τ
//! ```
//!
//! with `J_v = ∂p/∂q`, `J_ω = ∂ω/∂q̇` (body-frame angular velocity, `[ω]× = RᵀṘ`). Both
//! Jacobians come from one forward pass of the kinematics on [`DualVec`] numbers seeded with
//! the unit directions; `p̈`, `ω`, `ω̇` come from one pass on second-order [`Dual2`] numbers along
//! the path `q + t q̇ + ½ t² q̈`. So `M q̈ + C q̇ + G` costs two kinematics evaluations, with no
//! symbolic or hand algebra, and everything stays generic over the scalar type: the same code
//! yields Γ on `f64` and Γ's exact derivatives on dual numbers.
//!
//! An independent energy-based derivation (hyper-dual second derivatives of `T − V`) lives in
//! the conformance kit and is compared against this one for every system.

use crate::body::Body;
use crate::scalar::{Scalar, lit, vee};
use nalgebra::{Const, Matrix3, SMatrix, SVector, U1, Vector3};
use num_dual::{Derivative, Dual2, DualVec};

/// The most bodies one mechanism may have (storage between the two passes is on the stack).
pub const MAX_BODIES: usize = 16;

/// A mechanism: bodies described as functions of the configuration, plus gravity.
///
/// This is the part of a system the engine needs; [`crate::ShapeAcceleratedSystem`] builds on it.
pub trait Mechanism<const N: usize> {
    /// Gravitational acceleration in m/s² (acting along −z).
    fn gravity(&self) -> f64;

    /// Calls `visit` once per body, in a fixed order, at configuration `q`.
    ///
    /// Must be written generically over `S` and must not branch on the value of `q`, so
    /// that derivatives through it are exact. At most [`MAX_BODIES`] bodies.
    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, N>, visit: F);
}

/// Forces a body exerts back on the generalised coordinates: `m (p̈ + g ẑ)` (world frame) and
/// `I ω̇ + ω × I ω` (body frame).
#[derive(Clone, Copy)]
struct Load<S> {
    force: Vector3<S>,
    torque: Vector3<S>,
}

type Partial<S, const N: usize> = DualVec<S, f64, Const<N>>;

#[inline]
fn grad<S: Scalar, const N: usize>(x: &Partial<S, N>) -> SVector<S, N> {
    x.eps.unwrap_generic(Const::<N>, U1)
}

/// Second time-derivative pass: per-body loads along `q + t q̇ + ½ t² q̈`.
fn loads<M: Mechanism<N> + ?Sized, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    qd: &SVector<S, N>,
    qdd: &SVector<S, N>,
    out: &mut [Load<S>; MAX_BODIES],
) -> usize {
    let gz = Vector3::new(S::zero(), S::zero(), lit::<S>(mech.gravity()));
    let jet: SVector<Dual2<S, f64>, N> = SVector::from_fn(|i, _| Dual2::new(q[i], qd[i], qdd[i]));
    let mut count = 0;
    mech.for_each_body(&jet, |body| {
        assert!(count < MAX_BODIES, "a mechanism may have at most {MAX_BODIES} bodies");
        let acc = |p: &Vector3<Dual2<S, f64>>| p.map(|x| x.v2);
        out[count] = match body {
            Body::Point { mass, position } => Load {
                force: (acc(&position) + gz) * lit::<S>(mass),
                torque: Vector3::zeros(),
            },
            Body::Rigid {
                mass,
                inertia,
                position,
                rotation,
            } => {
                let r = rotation.map(|x| x.re);
                let rd = rotation.map(|x| x.v1);
                let rdd = rotation.map(|x| x.v2);
                let w = vee(&(r.transpose() * rd));
                let wd = vee(&(rd.transpose() * rd + r.transpose() * rdd));
                let i: Matrix3<S> = inertia.map(lit::<S>);
                Load {
                    force: (acc(&position) + gz) * lit::<S>(mass),
                    torque: i * wd + w.cross(&(i * w)),
                }
            }
            Body::RollingBall {
                mass,
                inertia,
                radius,
                center,
            } => {
                let a = acc(&center);
                let k = lit::<S>(inertia / (radius * radius));
                Load {
                    force: (a + gz) * lit::<S>(mass) + Vector3::new(a.x * k, a.y * k, S::zero()),
                    torque: Vector3::zeros(),
                }
            }
        };
        count += 1;
    });
    count
}

/// First-derivative pass: Jacobians of every body, accumulated into `M` (if asked) and into
/// the generalised force of `loads` (if given).
fn assemble<M: Mechanism<N> + ?Sized, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    body_loads: Option<(&[Load<S>; MAX_BODIES], usize)>,
    mass: Option<&mut SMatrix<S, N, N>>,
) -> SVector<S, N> {
    let seeded: SVector<Partial<S, N>, N> = SVector::from_fn(|i, _| {
        Partial::new(q[i], Derivative::derivative_generic(Const::<N>, U1, i))
    });
    let mut force = SVector::<S, N>::zeros();
    let mut mass = mass;
    let mut k = 0;
    mech.for_each_body(&seeded, |body| {
        let jv = |p: &Vector3<Partial<S, N>>| -> SMatrix<S, 3, N> {
            SMatrix::from_rows(&[
                grad(&p.x).transpose(),
                grad(&p.y).transpose(),
                grad(&p.z).transpose(),
            ])
        };
        let (j_v, j_w, m_lin, inertia) = match body {
            Body::Point { mass, position } => (
                jv(&position),
                None,
                Matrix3::from_diagonal_element(lit::<S>(mass)),
                None,
            ),
            Body::Rigid {
                mass,
                inertia,
                position,
                rotation,
            } => {
                let r = rotation.map(|x| x.re);
                let dr: [[SVector<S, N>; 3]; 3] =
                    std::array::from_fn(|a| std::array::from_fn(|b| grad(&rotation[(a, b)])));
                let rt = r.transpose();
                let cols: [Vector3<S>; N] = std::array::from_fn(|i| {
                    let dri = Matrix3::from_fn(|a, b| dr[a][b][i]);
                    vee(&(rt * dri))
                });
                (
                    jv(&position),
                    Some(SMatrix::<S, 3, N>::from_columns(&cols)),
                    Matrix3::from_diagonal_element(lit::<S>(mass)),
                    Some(inertia.map(lit::<S>)),
                )
            }
            Body::RollingBall {
                mass,
                inertia,
                radius,
                center,
            } => {
                let k = inertia / (radius * radius);
                (
                    jv(&center),
                    None,
                    Matrix3::from_diagonal(&Vector3::new(
                        lit::<S>(mass + k),
                        lit::<S>(mass + k),
                        lit::<S>(mass),
                    )),
                    None,
                )
            }
        };
        if let Some((loads, n)) = body_loads {
            debug_assert!(k < n, "kinematics visited a different number of bodies");
            let l = &loads[k];
            force += j_v.tr_mul(&l.force);
            if let Some(j_w) = &j_w {
                force += j_w.tr_mul(&l.torque);
            }
        }
        if let Some(m) = mass.as_deref_mut() {
            *m += j_v.tr_mul(&(m_lin * j_v));
            if let (Some(j_w), Some(i)) = (&j_w, &inertia) {
                *m += j_w.tr_mul(&(i * j_w));
            }
        }
        k += 1;
    });
    force
}

/// Mass matrix `M(q)` (Eq. 2).
pub fn mass_matrix<M: Mechanism<N> + ?Sized, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
) -> SMatrix<S, N, N> {
    let mut m = SMatrix::zeros();
    assemble(mech, q, None, Some(&mut m));
    m
}

/// The left-hand side of Eq. 2, `M(q) q̈ + C(q, q̇) q̇ + G(q)`.
pub fn residual<M: Mechanism<N> + ?Sized, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    qd: &SVector<S, N>,
    qdd: &SVector<S, N>,
) -> SVector<S, N> {
    let mut l = [Load {
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
    }; MAX_BODIES];
    let n = loads(mech, q, qd, qdd, &mut l);
    assemble(mech, q, Some((&l, n)), None)
}

/// `M(q)` and `M(q) q̈ + C(q, q̇) q̇ + G(q)` from one Jacobian pass.
pub fn mass_and_residual<M: Mechanism<N> + ?Sized, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    qd: &SVector<S, N>,
    qdd: &SVector<S, N>,
) -> (SMatrix<S, N, N>, SVector<S, N>) {
    let mut l = [Load {
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
    }; MAX_BODIES];
    let n = loads(mech, q, qd, qdd, &mut l);
    let mut m = SMatrix::zeros();
    let r = assemble(mech, q, Some((&l, n)), Some(&mut m));
    (m, r)
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting (pivots chosen on the real
/// parts, so derivatives flow through unchanged). `None` when `a` is numerically singular.
pub fn solve<S: Scalar, const K: usize>(
    a: &SMatrix<S, K, K>,
    b: &SVector<S, K>,
) -> Option<SVector<S, K>> {
    let mut a = *a;
    let mut b = *b;
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.re().abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for col in 0..K {
        let piv = (col..K)
            .max_by(|&i, &j| a[(i, col)].re().abs().total_cmp(&a[(j, col)].re().abs()))
            .unwrap_or(col);
        if a[(piv, col)].re().abs() <= 1e-13 * scale {
            return None;
        }
        if piv != col {
            a.swap_rows(piv, col);
            b.swap_rows(piv, col);
        }
        let inv = a[(col, col)].recip();
        for row in col + 1..K {
            let f = a[(row, col)] * inv;
            for c in col..K {
                let v = a[(col, c)];
                a[(row, c)] -= f * v;
            }
            let v = b[col];
            b[row] -= f * v;
        }
    }
    let mut x = SVector::<S, K>::zeros();
    for row in (0..K).rev() {
        let mut s = b[row];
        for c in row + 1..K {
            s -= a[(row, c)] * x[c];
        }
        x[row] = s / a[(row, row)];
    }
    Some(x)
}
