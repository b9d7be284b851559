# Derives (reducing modulo sin² + cos² = 1) the unactuated rows of the 3D ballbot (Lagrange, from
# the same body description as systems/ballbot) and writes the whole of src/fast.rs: Rust for
# M_sux, M_sus and h_su (velocity + gravity terms) inside the wrapper below, and for Γ's
# closed-form Jacobian (`gamma_jacobian`, the planner's Jacobian pass) from their partials.
#
#     python3 tools/derive_gamma.py [OUT]      (default OUT: src/fast.rs; needs rustfmt)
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
tx, ty, px, py = [sp.Function(n)(t) for n in ('tx', 'ty', 'px', 'py')]
q = [tx, ty, px, py]
def Rx(a): return sp.Matrix([[1,0,0],[0,sp.cos(a),-sp.sin(a)],[0,sp.sin(a),sp.cos(a)]])
def Ry(a): return sp.Matrix([[sp.cos(a),0,sp.sin(a)],[0,1,0],[-sp.sin(a),0,sp.cos(a)]])
c = sp.Matrix([r*(tx+py), r*(ty-px), 0])
vc = c.diff(t)
T_ball = sp.Rational(1,2)*mw*(vc.dot(vc)) + sp.Rational(1,2)*(Iw/r**2)*(vc[0]**2+vc[1]**2)
R = Ry(py)*Rx(px)
p = c + R*sp.Matrix([0,0,l])
vp = p.diff(t)
W = R.T*R.diff(t)
w = sp.Matrix([W[2,1], W[0,2], W[1,0]])
I = sp.diag(Ixx, Iyy, Izz)
T_body = sp.Rational(1,2)*mb*vp.dot(vp) + sp.Rational(1,2)*(w.T*I*w)[0]
V = mb*g*p[2]
L = T_ball + T_body - V
qd = [qi.diff(t) for qi in q]
qdd = [qi.diff(t, 2) for qi in q]
rows = []
for i in (2, 3):
    e = sp.diff(L.diff(qd[i]), t) - L.diff(q[i])
    rows.append(sp.expand(e))
# Replace functions by symbols.
sx, cx, sy, cy, dpx, dpy, ddtx, ddty, ddpx, ddpy, dtx, dty = sp.symbols('sx cx sy cy dpx dpy ddtx ddty ddpx ddpy dtx dty')
sub = {qdd[0]: ddtx, qdd[1]: ddty, qdd[2]: ddpx, qdd[3]: ddpy}
sub2 = {qd[0]: dtx, qd[1]: dty, qd[2]: dpx, qd[3]: dpy}
out = []
for e in rows:
    e = e.subs(sub).subs(sub2)
    e = e.subs({sp.sin(px): sx, sp.cos(px): cx, sp.sin(py): sy, sp.cos(py): cy})
    e = sp.expand(e)
    assert not e.has(sp.Function), e.atoms(sp.Function)
    ideal = [sx**2 + cx**2 - 1, sy**2 + cy**2 - 1]
    red_ = lambda x: sp.factor_terms(sp.reduced(sp.expand(x), ideal, sx, sy, cx, cy)[1])
    m_tx = red_(e.coeff(ddtx)); m_ty = red_(e.coeff(ddty))
    m_px = red_(e.coeff(ddpx)); m_py = red_(e.coeff(ddpy))
    h = red_(sp.expand(e - e.coeff(ddtx)*ddtx - e.coeff(ddty)*ddty - e.coeff(ddpx)*ddpx - e.coeff(ddpy)*ddpy))
    assert sp.simplify(h.diff(dtx)) == 0 and sp.simplify(h.diff(dty)) == 0, "h depends on q_x rates"
    out.append((m_tx, m_ty, m_px, m_py, h))
names = ['m_sux00','m_sux01','m_sus00','m_sus01','h0','m_sux10','m_sux11','m_sus10','m_sus11','h1']
exprs = [x for row in out for x in row]
# Γ's Jacobian (gamma_jacobian below), as for the ballbot with arms: the partials of the rows'
# coefficients with respect to φx and φy (d/dφ = cos·d/dsin − sin·d/dcos on the reduced form)
# and of h with respect to the rates, not expanded, printed with the coefficients in one
# common-subexpression pass so that the partials reuse the coefficients' subexpressions.
def partials(s_, c_, rate, tag):
    dq = [x.diff(s_)*c_ - x.diff(c_)*s_ for x in exprs]
    dh = [row[-1].diff(rate) for row in out]
    return dq + dh, [f"{tag}_{n}" for n in names] + [f"{tag}_hd0", f"{tag}_hd1"]
jac_exprs, jac_names = list(exprs), list(names)
for args in ((sx, cx, dpx, 'dx'), (sy, cy, dpy, 'dy')):
    e, n = partials(*args)
    jac_exprs += e; jac_names += n
def rows(tag):
    pre = f"{tag}_" if tag else ""
    return "[" + ", ".join("[" + ", ".join(pre + n for n in names[5*r:5*r+5]) + "]" for r in (0, 1)) + "]"
jac_body = rustgen.statements(jac_exprs, jac_names) + (
    f"\nGammaJacobian::from_rows(qs, qsdd, {rows('')}, [0, 1], [{rows('dx')}, {rows('dy')}], "
    "[[dx_hd0, dx_hd1], [dy_hd0, dy_hd1]])")

TEMPLATE = """//! Closed-form Γ for the 3D ballbot: a fast path for the planner's hot loop.
//!
//! The unactuated rows below were derived with sympy from the same body description as
//! `Ballbot::for_each_body` (Lagrange's equations of the ball + body), and the whole file is
//! written by `tools/derive_gamma.py` (`python3 tools/derive_gamma.py`). It is not edited by
//! hand. The conformance kit (`gamma_equals_the_derived_one`) checks this Γ against the one the
//! core derives by AD, in value and in its derivatives, and (`gamma_jacobian_equals_ad`)
//! `gamma_jacobian`, Γ's closed-form Jacobian for the planner's Jacobian pass, against AD of
//! the derived Γ.

use nalgebra::{SVector, Vector2};
use shapeplan_core::{GammaJacobian, ModelError, Scalar, engine, lit, singular};

/// Γ(q_s, q̇_s, q̈_s) (Eq. 9) for `q_s = [φx, φy]`.
#[allow(clippy::too_many_arguments, unused_variables)]
pub(crate) fn gamma<S: Scalar>(
    p: &crate::Params,
    qs: &SVector<S, 2>,
    qsd: &SVector<S, 2>,
    qsdd: &SVector<S, 2>,
) -> Result<SVector<S, 2>, ModelError> {
    let k = |x: f64| lit::<S>(x);
    // Named as the generator's sympy symbols.
    let (r_w, m_w, i_w, m_b, l_b) = (k(p.r_w), k(p.m_w), k(p.I_w), k(p.m_b), k(p.l_b));
    let (ixx, iyy, izz, g) = (k(p.Ixx_b), k(p.Iyy_b), k(p.Izz_b), k(p.g));
    let (sx, cx) = qs[0].sin_cos();
    let (sy, cy) = qs[1].sin_cos();
    let (dpx, dpy) = (qsd[0], qsd[1]);
    // Generated (rows φx, φy of M q̈ + C q̇ + G; columns θx, θy, φx, φy), reduced modulo
    // sin² + cos² = 1.
@BODY@
    // Γ = −M_sux⁻¹ (M_sus q̈_s + h), written out (nalgebra's generic small products on dual
    // numbers cost more than the formula; measured with `cargo bench --bench planner`).
    let b0 = -(m_sus00 * qsdd[0] + m_sus01 * qsdd[1] + h0);
    let b1 = -(m_sus10 * qsdd[0] + m_sus11 * qsdd[1] + h1);
    let [x0, x1] = engine::solve2([[m_sux00, m_sux01], [m_sux10, m_sux11]], [b0, b1])
        .ok_or_else(|| singular(qs))?;
    Ok(Vector2::new(x0, x1))
}

/// Γ and its Jacobian (Eq. 9 differentiated) on `f64`, in closed form: the rows' coefficients
/// and their partial derivatives generated together (shared subexpressions).
#[allow(clippy::all, unused_variables)]
pub(crate) fn gamma_jacobian(
    p: &crate::Params,
    qs: &SVector<f64, 2>,
    qsd: &SVector<f64, 2>,
    qsdd: &SVector<f64, 2>,
) -> Result<GammaJacobian<2, 2>, ModelError> {
    let k = |x: f64| lit::<f64>(x);
    let (r_w, m_w, i_w, m_b, l_b) = (k(p.r_w), k(p.m_w), k(p.I_w), k(p.m_b), k(p.l_b));
    let (ixx, iyy, izz, g) = (k(p.Ixx_b), k(p.Iyy_b), k(p.Izz_b), k(p.g));
    let (sx, cx) = qs[0].sin_cos();
    let (sy, cy) = qs[1].sin_cos();
    let (dpx, dpy) = (qsd[0], qsd[1]);
    // Generated: the coefficients as in `gamma`; dx_*, dy_* their partials with respect to φx,
    // φy; d?_hd{r} = ∂h{r}/∂φ̇.
@JAC@
}
"""

rustgen.write_file(__file__, TEMPLATE.replace("@JAC@", jac_body), rustgen.statements(exprs, names))
