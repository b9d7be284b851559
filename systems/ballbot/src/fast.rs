//! Closed-form Γ for the 3D ballbot: a fast path for the planner's hot loop.
//!
//! The unactuated rows below were derived with sympy from the same body description as
//! `Ballbot::for_each_body` (Lagrange's equations of the ball + body), and printed as Rust by
//! `tools/derive_gamma.py` (`python3 tools/derive_gamma.py`; sympy 1.14). They are not edited by
//! hand. The conformance kit (`gamma_equals_the_derived_one`) checks this Γ against the one the
//! core derives by AD, in value and in its derivatives.

use nalgebra::{SVector, Vector2};
use shapeplan_core::{ModelError, Scalar, engine, lit, singular};

/// Γ(q_s, q̇_s, q̈_s) (Eq. 9) for `q_s = [φx, φy]`.
#[allow(clippy::too_many_arguments, unused_variables)]
pub(crate) fn gamma<S: Scalar>(
    p: &crate::Params,
    qs: &SVector<S, 2>,
    qsd: &SVector<S, 2>,
    qsdd: &SVector<S, 2>,
) -> Result<SVector<S, 2>, ModelError> {
    let k = |x: f64| lit::<S>(x);
    let b = &p.body;
    let (r_w, m_w, i_w, m_b, l_b) = (k(b.r_w), k(b.m_w), k(b.i_w), k(b.m_b), k(b.l_b));
    let (ixx, iyy, izz, g) = (k(b.ixx_b), k(b.iyy_b), k(b.izz_b), k(p.g));
    let (sx, cx) = qs[0].sin_cos();
    let (sy, cy) = qs[1].sin_cos();
    let (dpx, dpy) = (qsd[0], qsd[1]);
    // Generated (rows φx, φy of M q̈ + C q̇ + G; columns θx, θy, φx, φy), reduced modulo
    // sin² + cos² = 1.
    let x0 = l_b * m_b;
    let x1 = r_w * x0;
    let x2 = sx * x1;
    let x3 = -sy * x2;
    let x4 = cx * x1;
    let x5 = (r_w).powi(2);
    let x6 = i_w + m_b * x5 + m_w * x5;
    let x7 = (l_b).powi(2) * m_b;
    let x8 = k(2.0) * x4;
    let x9 = r_w * (dpx).powi(2);
    let x10 = (dpy).powi(2);
    let x11 = iyy - izz + x7;
    let m_sux00 = x3;
    let m_sux01 = -x4 - x6;
    let m_sus00 = ixx + x6 + x7 + x8;
    let m_sus01 = x3;
    let h0 = sx * (cx * x10 * x11 - cy * g * x0 - x0 * x9);
    let m_sux10 = cy * x4 + x6;
    let m_sux11 = k(0.0);
    let m_sus10 = x3;
    let m_sus11 = izz + x6 + (cx).powi(2) * x11 + cy * x8;
    let h1 = -k(2.0) * cx * dpx * dpy * sx * x11
        - cx * sy * x0 * (g + x9 + r_w * x10)
        - k(2.0) * cy * dpx * dpy * x2;
    // Γ = −M_sux⁻¹ (M_sus q̈_s + h), written out (nalgebra's generic small products on dual
    // numbers cost more than the formula; measured with `cargo bench --bench planner`).
    let b0 = -(m_sus00 * qsdd[0] + m_sus01 * qsdd[1] + h0);
    let b1 = -(m_sus10 * qsdd[0] + m_sus11 * qsdd[1] + h1);
    let [x0, x1] = engine::solve2([[m_sux00, m_sux01], [m_sux10, m_sux11]], [b0, b1])
        .ok_or_else(|| singular(qs))?;
    Ok(Vector2::new(x0, x1))
}
