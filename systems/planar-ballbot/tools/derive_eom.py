# Derives the equations of motion of the planar ballbot in closed form, M(q) and the bias C(q, q̇) q̇ + G(q)
# of Eq. 2, from the same body description as `PlanarBallbot::for_each_body` (Kane's form, as the core's
# engine; tools/kane.py), and writes the whole of src/eom.rs.
#
#     python3 tools/derive_eom.py [OUT]      (default OUT: src/eom.rs; needs rustfmt)
#
# tools/check-generated.sh (repository root, run by CI) regenerates into a temporary folder with
# the sympy the file names and fails on any difference.
import pathlib
import sys
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[3] / "tools"))
import kane
import rustgen
import sympy as sp

r, mw, Iw, mb, l, Iyy, g = sp.symbols('r_w m_w i_w m_b l_b iyy g', positive=True)
sys_ = kane.Model(2, g)
theta, phi = sys_.q
center = sp.Matrix([r * (theta + phi), 0, 0])
sys_.ball(mw, Iw, r, center)
rb = [('y', phi)]
sys_.rigid(mb, sp.diag(0, Iyy, 0), center + sys_.matrix(rb) * sp.Matrix([0, 0, l]), rb)
m, bias = sys_.equations()

TEMPLATE = """//! The equations of motion of the planar ballbot in closed form: `M(q)` and `C(q, q̇) q̇ + G(q)` (Eq. 2).
//!
//! Derived with sympy from the same body description as `PlanarBallbot::for_each_body` (Kane's form of
//! Lagrange's equations, as the core's engine evaluates it by automatic differentiation;
//! reduced modulo sin² + cos² = 1); the whole file is written by `tools/derive_eom.py`
//! (`python3 tools/derive_eom.py`) and not edited by hand. Generic over the scalar, so dual
//! numbers through it give exact derivatives. The conformance kit (`forward_dynamics_*`) checks
//! it against the AD engine and the independent Lagrangian derivation.

// Generated code: lints about its shape do not apply.
#![allow(clippy::all, unused_variables)]

use nalgebra::{SMatrix, SVector};
use shapeplan_core::{Scalar, lit};

/// `(M(q), C(q, q̇) q̇ + G(q))` for `q = [θ, φ]`.
pub(crate) fn mass_and_bias<S: Scalar>(
    p: &crate::Params,
    q: &SVector<S, 2>,
    qd: &SVector<S, 2>,
) -> (SMatrix<S, 2, 2>, SVector<S, 2>) {
    let k = |x: f64| lit::<S>(x);
    let z = S::zero();
    // Named as the generator's sympy symbols.
    let (r_w, m_w, i_w, m_b, l_b) = (k(p.r_w), k(p.m_w), k(p.I_w), k(p.m_b), k(p.l_b));
    let (iyy, g) = (k(p.Iyy_b), k(p.g));
    // s_i, c_i, d_i: sine, cosine and rate of q[i]; m{i}_{j} = M[i][j], b{i} = (C q̇ + G)[i].
@BODY@
}
"""

rustgen.write_file(__file__, TEMPLATE, rustgen.eom_statements(sys_, m, bias), name="eom.rs")
