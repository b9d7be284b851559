# Derives (reducing modulo sin² + cos² = 1) the unactuated rows of the ballbot with arms
# (Lagrange, same body description as systems/ballbot-arms) and writes the whole of src/fast.rs:
# Rust for the rows' coefficients inside the wrapper below.
#
#     python3 tools/derive_gamma.py [OUT]      (default OUT: src/fast.rs; needs rustfmt; ~1 min)
#
# tools/check-generated.sh (repository root, run by CI) regenerates into a temporary folder with
# the sympy the file names and fails on any difference. The derivation's output is the arithmetic
# the planner runs: keep it operation for operation unless a change is meant.
import pathlib
import sys
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[3] / "tools"))
import rustgen
import sympy as sp
t = sp.symbols('t')
r, mw, Iw, mb, l, Ixx, Iyy, Izz, g = sp.symbols('r_w m_w i_w m_b l_b ixx iyy izz g', positive=True)
ma, la, day, daz, Ixa, Iya, Iza = sp.symbols('m_a l_a d_ay d_az ixx_a iyy_a izz_a', positive=True)
names = ('tx', 'ty', 'alx', 'aly', 'arx', 'ary', 'px', 'py')
q = [sp.Function(n)(t) for n in names]
tx, ty, alx, aly, arx, ary, px, py = q
def Rx(a): return sp.Matrix([[1,0,0],[0,sp.cos(a),-sp.sin(a)],[0,sp.sin(a),sp.cos(a)]])
def Ry(a): return sp.Matrix([[sp.cos(a),0,sp.sin(a)],[0,1,0],[-sp.sin(a),0,sp.cos(a)]])
def vee(W): return sp.Matrix([W[2,1], W[0,2], W[1,0]])
c = sp.Matrix([r*(tx+py), r*(ty-px), 0])
vc = c.diff(t)
T = sp.Rational(1,2)*mw*(vc.dot(vc)) + sp.Rational(1,2)*(Iw/r**2)*(vc[0]**2+vc[1]**2)
Rb = Ry(py)*Rx(px)
p = c + Rb*sp.Matrix([0,0,l])
vp = p.diff(t)
w = vee(Rb.T*Rb.diff(t))
T += sp.Rational(1,2)*mb*vp.dot(vp) + sp.Rational(1,2)*(w.T*sp.diag(Ixx,Iyy,Izz)*w)[0]
V = mb*g*p[2]
for side, ax, ay in ((1, alx, aly), (-1, arx, ary)):
    joint = c + Rb*sp.Matrix([0, side*day, daz])
    Ra = Rb*Ry(ay)*Rx(ax)
    pa = joint + Ra*sp.Matrix([0,0,-la])
    va = pa.diff(t)
    wa = vee(Ra.T*Ra.diff(t))
    T += sp.Rational(1,2)*ma*va.dot(va) + sp.Rational(1,2)*(wa.T*sp.diag(Ixa,Iya,Iza)*wa)[0]
    V += ma*g*pa[2]
L = T - V
qd = [qi.diff(t) for qi in q]
qdd = [qi.diff(t, 2) for qi in q]
dd = sp.symbols('dd0:8'); d1 = sp.symbols('d0:8')
S = sp.symbols('s0:8'); C = sp.symbols('c0:8')
trig = {}
for i in range(2, 8):
    trig[sp.sin(q[i])] = S[i]; trig[sp.cos(q[i])] = C[i]
ideal = [S[i]**2 + C[i]**2 - 1 for i in range(2, 8)]
gens = [S[i] for i in range(2, 8)] + [C[i] for i in range(2, 8)]
out = []
for i in (6, 7):
    e = sp.diff(L.diff(qd[i]), t) - L.diff(q[i])
    e = e.subs({qdd[k]: dd[k] for k in range(8)}).subs({qd[k]: d1[k] for k in range(8)}).subs(trig)
    e = sp.expand(e)
    assert not e.has(sp.Function), e.atoms(sp.Function)
    red = lambda x: sp.factor_terms(sp.reduced(sp.expand(x), ideal, *gens)[1])
    coeffs = [e.coeff(dd[k]) for k in range(8)]
    h = sp.expand(e - sum(coeffs[k]*dd[k] for k in range(8)))
    assert h.diff(d1[0]) == 0 and h.diff(d1[1]) == 0
    out.append([red(x) for x in coeffs] + [red(h)])
exprs = [x for row in out for x in row]
labels = [f"m{r}_{k}" for r in (0, 1) for k in list(range(8)) + ['h']]
# Γ's Jacobian (gamma_jacobian below): the partial derivatives of the rows' coefficients with
# respect to shape q[i] (d/dq = cos·d/dsin − sin·d/dcos on the reduced form) and of the rest h
# with respect to rate i, not expanded (expanding doubles the operations), printed together
# with the coefficients in one common-subexpression pass, so that the partials reuse the
# coefficients' subexpressions (about 2.1× Γ's operations for the body's two columns, against
# 2.5× with the partials on their own). Two variants: the body's shapes alone (what the planner
# moves with its default body-only contributions) and all six.
kh = list(range(8)) + ['h']
def partials(i):
    dq = [x.diff(S[i])*C[i] - x.diff(C[i])*S[i] for x in exprs]
    dd = [row[-1].diff(d1[i]) for row in out]
    names = [f"q{i}_{l}" for l in labels] + [f"d{i}_h{r}" for r in (0, 1)]
    return dq + dd, names
def jacobian(cols):
    ex, nm = list(exprs), list(labels)
    for i in cols:
        e, n = partials(i)
        ex += e; nm += n
    m = "[" + ", ".join("[" + ", ".join(f"m{r}_{k}" for k in kh) + "]" for r in (0, 1)) + "]"
    dm = "[" + ", ".join(
        "[" + ", ".join("[" + ", ".join(f"q{i}_m{r}_{k}" for k in kh) + "]" for r in (0, 1)) + "]"
        for i in cols) + "]"
    dh = "[" + ", ".join(f"[d{i}_h0, d{i}_h1]" for i in cols) + "]"
    idx = "[" + ", ".join(str(i - 2) for i in cols) + "]"
    return f"{rustgen.statements(ex, nm)}\nGammaJacobian::from_rows(qs, qsdd, {m}, {idx}, {dm}, {dh})"

TEMPLATE = """//! Closed-form Γ for the ballbot with arms: a fast path for the planner's hot loop.
//!
//! The unactuated rows below were derived with sympy from the same body description as
//! `BallbotArms::for_each_body` (Lagrange's equations of ball, body and both arms, reduced
//! modulo sin² + cos² = 1), and the whole file is written by `tools/derive_gamma.py`
//! (`python3 tools/derive_gamma.py`). It is not edited by hand. The conformance kit
//! (`gamma_equals_the_derived_one`) checks this Γ against the one the core derives by AD, in
//! value and in its derivatives, and (`gamma_jacobian_equals_ad`) `gamma_jacobian`, Γ's
//! closed-form Jacobian for the planner's Jacobian pass, against AD of the derived Γ.

// Generated code: lints about its shape do not apply.
#![allow(clippy::all, unused_variables)]

use nalgebra::{SVector, Vector2};
use shapeplan_core::{GammaJacobian, ModelError, Scalar, engine, lit, singular};

/// Γ(q_s, q̇_s, q̈_s) (Eq. 9) for `q_s = [α_lx, α_ly, α_rx, α_ry, φx, φy]`.
pub(crate) fn gamma<S: Scalar>(
    p: &crate::Params,
    qs: &SVector<S, 6>,
    qsd: &SVector<S, 6>,
    qsdd: &SVector<S, 6>,
) -> Result<SVector<S, 2>, ModelError> {
    let k = |x: f64| lit::<S>(x);
    // Named as the generator's sympy symbols.
    let (r_w, m_w, i_w, m_b, l_b) = (k(p.r_w), k(p.m_w), k(p.I_w), k(p.m_b), k(p.l_b));
    let (ixx, iyy, izz, g) = (k(p.Ixx_b), k(p.Iyy_b), k(p.Izz_b), k(p.g));
    let (m_a, l_a, d_ay, d_az) = (k(p.m_a), k(p.l_a), k(p.d_ay), k(p.d_az));
    let (ixx_a, iyy_a, izz_a) = (k(p.Ixx_a), k(p.Iyy_a), k(p.Izz_a));
    // s_i, c_i, d_i: sine, cosine and rate of q[i] (q = [θx, θy, α_lx, α_ly, α_rx, α_ry, φx, φy]).
    let (s2, c2) = qs[0].sin_cos();
    let (s3, c3) = qs[1].sin_cos();
    let (s4, c4) = qs[2].sin_cos();
    let (s5, c5) = qs[3].sin_cos();
    let (s6, c6) = qs[4].sin_cos();
    let (s7, c7) = qs[5].sin_cos();
    let (d2, d3, d4, d5, d6, d7) = (qsd[0], qsd[1], qsd[2], qsd[3], qsd[4], qsd[5]);
    // Generated: row r (φx, φy) coefficient of q̈[k] is m{r}_{k}; m{r}_h the rest.
@BODY@
    // Γ = −M_sux⁻¹ (M_sus q̈_s + h), written out (cheaper than nalgebra's generic small products
    // on dual numbers).
    let row0 = [m0_2, m0_3, m0_4, m0_5, m0_6, m0_7];
    let row1 = [m1_2, m1_3, m1_4, m1_5, m1_6, m1_7];
    let (mut b0, mut b1) = (-m0_h, -m1_h);
    for i in 0..6 {
        b0 -= row0[i] * qsdd[i];
        b1 -= row1[i] * qsdd[i];
    }
    let [x0, x1] =
        engine::solve2([[m0_0, m0_1], [m1_0, m1_1]], [b0, b1]).ok_or_else(|| singular(qs))?;
    Ok(Vector2::new(x0, x1))
}

/// Γ and its Jacobian (Eq. 9 differentiated) on `f64`, in closed form: with `body_only`, the
/// columns of the body's shapes (`φx`, `φy`, what the planner moves with body-only
/// contributions) alone, the others zero; otherwise all six columns. The rows' coefficients
/// and their partial derivatives are generated together (shared subexpressions).
pub(crate) fn gamma_jacobian(
    p: &crate::Params,
    qs: &SVector<f64, 6>,
    qsd: &SVector<f64, 6>,
    qsdd: &SVector<f64, 6>,
    body_only: bool,
) -> Result<GammaJacobian<2, 6>, ModelError> {
    let k = |x: f64| lit::<f64>(x);
    let (r_w, m_w, i_w, m_b, l_b) = (k(p.r_w), k(p.m_w), k(p.I_w), k(p.m_b), k(p.l_b));
    let (ixx, iyy, izz, g) = (k(p.Ixx_b), k(p.Iyy_b), k(p.Izz_b), k(p.g));
    let (m_a, l_a, d_ay, d_az) = (k(p.m_a), k(p.l_a), k(p.d_ay), k(p.d_az));
    let (ixx_a, iyy_a, izz_a) = (k(p.Ixx_a), k(p.Iyy_a), k(p.Izz_a));
    let (s2, c2) = qs[0].sin_cos();
    let (s3, c3) = qs[1].sin_cos();
    let (s4, c4) = qs[2].sin_cos();
    let (s5, c5) = qs[3].sin_cos();
    let (s6, c6) = qs[4].sin_cos();
    let (s7, c7) = qs[5].sin_cos();
    let (d2, d3, d4, d5, d6, d7) = (qsd[0], qsd[1], qsd[2], qsd[3], qsd[4], qsd[5]);
    // Generated: the coefficients m{r}_{k} as in `gamma`; q{i}_m{r}_{k} = ∂m{r}_{k}/∂q[i],
    // d{i}_h{r} = ∂m{r}_h/∂q̇[i].
    if body_only {
@JAC_BODY@
    } else {
@JAC_ALL@
    }
}
"""

template = TEMPLATE.replace("@JAC_BODY@", jacobian((6, 7))).replace("@JAC_ALL@", jacobian(range(2, 8)))
rustgen.write_file(__file__, template, rustgen.statements(exprs, labels))
