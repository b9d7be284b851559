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
) {
    let gz = Vector3::new(S::zero(), S::zero(), lit::<S>(mech.gravity()));
    let jet: SVector<Dual2<S, f64>, N> = SVector::from_fn(|i, _| Dual2::new(q[i], qd[i], qdd[i]));
    let mut count = 0;
    mech.for_each_body(&jet, |body| {
        assert!(
            count < MAX_BODIES,
            "a mechanism may have at most {MAX_BODIES} bodies"
        );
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
}

/// One body's Jacobians over `K` contiguous coordinate directions, with its inertia.
struct BodyJacobian<S, const K: usize> {
    /// `∂p/∂q` over the directions (3 × K).
    j_v: SMatrix<S, 3, K>,
    /// Body-frame `∂ω/∂q̇` over the directions (3 × K); `None` for points and the ball.
    j_w: Option<SMatrix<S, 3, K>>,
    /// Translational inertia (`m I`, or `m I + (I_w/r²) diag(1, 1, 0)` for the rolling ball).
    lin: Matrix3<S>,
    /// Rotational inertia in the body frame, with `j_w`.
    rot: Matrix3<S>,
}

/// First-derivative pass: calls `visit(body index, Jacobians)` for every body, over the
/// directions `offset .. offset + K` of `q`, from one forward-mode evaluation of the kinematics.
fn for_each_jacobian<M, S, const N: usize, const K: usize>(
    mech: &M,
    q: &SVector<S, N>,
    offset: usize,
    mut visit: impl FnMut(usize, BodyJacobian<S, K>),
) where
    M: Mechanism<N> + ?Sized,
    S: Scalar,
{
    let seeded: SVector<Partial<S, K>, N> = SVector::from_fn(|i, _| {
        if (offset..offset + K).contains(&i) {
            Partial::new(
                q[i],
                Derivative::derivative_generic(Const::<K>, U1, i - offset),
            )
        } else {
            Partial::from_re(q[i])
        }
    });
    let jv = |p: &Vector3<Partial<S, K>>| -> SMatrix<S, 3, K> {
        SMatrix::from_rows(&[
            grad(&p.x).transpose(),
            grad(&p.y).transpose(),
            grad(&p.z).transpose(),
        ])
    };
    let mut k = 0;
    mech.for_each_body(&seeded, |body| {
        let jac = match body {
            Body::Point { mass, position } => BodyJacobian {
                j_v: jv(&position),
                j_w: None,
                lin: Matrix3::from_diagonal_element(lit::<S>(mass)),
                rot: Matrix3::zeros(),
            },
            Body::Rigid {
                mass,
                inertia,
                position,
                rotation,
            } => {
                let rt = rotation.map(|x| x.re).transpose();
                let dr: [[SVector<S, K>; 3]; 3] =
                    std::array::from_fn(|a| std::array::from_fn(|b| grad(&rotation[(a, b)])));
                // Column i: vee(Rᵀ ∂R/∂q_i), the body-frame angular velocity per unit q̇_i.
                let cols: [Vector3<S>; K] =
                    std::array::from_fn(|i| vee(&(rt * Matrix3::from_fn(|a, b| dr[a][b][i]))));
                BodyJacobian {
                    j_v: jv(&position),
                    j_w: Some(SMatrix::from_columns(&cols)),
                    lin: Matrix3::from_diagonal_element(lit::<S>(mass)),
                    rot: inertia.map(lit::<S>),
                }
            }
            Body::RollingBall {
                mass,
                inertia,
                radius,
                center,
            } => {
                let spin = inertia / (radius * radius);
                BodyJacobian {
                    j_v: jv(&center),
                    j_w: None,
                    lin: Matrix3::from_diagonal(&Vector3::new(
                        lit::<S>(mass + spin),
                        lit::<S>(mass + spin),
                        lit::<S>(mass),
                    )),
                    rot: Matrix3::zeros(),
                }
            }
        };
        visit(k, jac);
        k += 1;
    });
}

/// All-directions pass: accumulates `M` (if asked) and `Σ Jᵀ load` (if loads are given).
fn assemble<M: Mechanism<N> + ?Sized, S: Scalar, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    body_loads: Option<&[Load<S>; MAX_BODIES]>,
    mut mass: Option<&mut SMatrix<S, N, N>>,
) -> SVector<S, N> {
    let mut force = SVector::<S, N>::zeros();
    for_each_jacobian::<M, S, N, N>(mech, q, 0, |k, b| {
        if let Some(loads) = body_loads {
            force += b.j_v.tr_mul(&loads[k].force);
            if let Some(j_w) = &b.j_w {
                force += j_w.tr_mul(&loads[k].torque);
            }
        }
        if let Some(m) = mass.as_deref_mut() {
            *m += b.j_v.tr_mul(&(b.lin * b.j_v));
            if let Some(j_w) = &b.j_w {
                *m += j_w.tr_mul(&(b.rot * j_w));
            }
        }
    });
    force
}

/// What Γ (Eq. 9) needs and nothing more: `M_sux` and the unactuated rows of
/// `M q̈ + C q̇ + G`, from one time-jet pass and Jacobian passes over only the `q_x` and `q_su`
/// directions (two passes of width `n_x`, or one of width `n` when `n = 2 n_x`) instead of a
/// full `n × n` mass matrix.
pub fn unactuated_block<M, S, const NX: usize, const N: usize>(
    mech: &M,
    q: &SVector<S, N>,
    qd: &SVector<S, N>,
    qdd: &SVector<S, N>,
) -> (SMatrix<S, NX, NX>, SVector<S, NX>)
where
    M: Mechanism<N> + ?Sized,
    S: Scalar,
{
    let mut l = [Load {
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
    }; MAX_BODIES];
    loads(mech, q, qd, qdd, &mut l);
    let mut m_sux = SMatrix::<S, NX, NX>::zeros();
    let mut r_su = SVector::<S, NX>::zeros();
    let su = N - NX;
    if 2 * NX >= N {
        // Square shape space (n_s = n_x): one pass over all n = 2 n_x directions is cheaper
        // than two passes of width n_x (measured by `cargo bench --bench gamma`).
        for_each_jacobian::<M, S, N, N>(mech, q, 0, |k, b| {
            let (jx, jsu) = (b.j_v.fixed_columns::<NX>(0), b.j_v.fixed_columns::<NX>(su));
            m_sux += jsu.tr_mul(&(b.lin * jx));
            r_su += jsu.tr_mul(&l[k].force);
            if let Some(j_w) = &b.j_w {
                let (wx, wsu) = (j_w.fixed_columns::<NX>(0), j_w.fixed_columns::<NX>(su));
                m_sux += wsu.tr_mul(&(b.rot * wx));
                r_su += wsu.tr_mul(&l[k].torque);
            }
        });
        return (m_sux, r_su);
    }
    let mut jx = [(SMatrix::<S, 3, NX>::zeros(), SMatrix::<S, 3, NX>::zeros()); MAX_BODIES];
    for_each_jacobian::<M, S, N, NX>(mech, q, 0, |k, b| {
        jx[k] = (
            b.lin * b.j_v,
            b.j_w.map_or_else(SMatrix::zeros, |j| b.rot * j),
        );
    });
    for_each_jacobian::<M, S, N, NX>(mech, q, su, |k, b| {
        m_sux += b.j_v.tr_mul(&jx[k].0);
        r_su += b.j_v.tr_mul(&l[k].force);
        if let Some(j_w) = &b.j_w {
            m_sux += j_w.tr_mul(&jx[k].1);
            r_su += j_w.tr_mul(&l[k].torque);
        }
    });
    (m_sux, r_su)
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
    loads(mech, q, qd, qdd, &mut l);
    assemble(mech, q, Some(&l), None)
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
    loads(mech, q, qd, qdd, &mut l);
    let mut m = SMatrix::zeros();
    let r = assemble(mech, q, Some(&l), Some(&mut m));
    (m, r)
}

/// Solves the 2×2 system `[[a00, a01], [a10, a11]] x = b` by Cramer's rule (the fast paths'
/// `M_sux` solve). `None` when the determinant is negligible relative to the entries.
#[inline]
pub fn solve2<S: Scalar>(a: [[S; 2]; 2], b: [S; 2]) -> Option<[S; 2]> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let scale = a.iter().flatten().fold(0.0_f64, |m, x| m.max(x.re().abs()));
    let d = det.re().abs();
    if d.is_nan() || d <= 1e-13 * scale * scale {
        return None;
    }
    let inv = det.recip();
    Some([
        (b[0] * a[1][1] - a[0][1] * b[1]) * inv,
        (a[0][0] * b[1] - a[1][0] * b[0]) * inv,
    ])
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};
    use num_dual::Dual64;

    #[test]
    fn solve_matches_lu_and_carries_derivatives() {
        let a = Matrix3::new(0.1, 2.0, -1.0, 3.0, 0.5, 0.2, -1.0, 1.0, 4.0);
        let b = Vector3::new(1.0, -2.0, 0.5);
        let x = solve(&a, &b).unwrap();
        assert!((a * x - b).amax() < 1e-14);
        // d/dt of x(t) for a(t) = a + t I: −a⁻¹ x.
        let ad = a.map(Dual64::from) + Matrix3::from_diagonal_element(Dual64::new(0.0, 1.0));
        let xd = solve(&ad, &b.map(Dual64::from)).unwrap();
        let want = -a.try_inverse().unwrap() * x;
        assert!((xd.map(|v| v.eps) - want).amax() < 1e-13);
        assert!(solve(&Matrix3::<f64>::zeros(), &b).is_none());
        let x2 = solve2([[2.0, 1.0], [-1.0, 3.0]], [1.0, 2.0]).unwrap();
        assert!(
            (2.0 * x2[0] + x2[1] - 1.0).abs() < 1e-15 && (-x2[0] + 3.0 * x2[1] - 2.0).abs() < 1e-15
        );
        assert!(solve2([[1.0, 2.0], [2.0, 4.0]], [1.0, 2.0]).is_none());
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(solve(&singular, &b).is_none());
    }
}
