# Derives (reducing modulo sin² + cos² = 1) the unactuated rows of the 3D ballbot (Lagrange, from the same body description as
# systems/ballbot) and prints Rust for M_sux, M_sus and h_su (velocity + gravity terms).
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
from sympy.printing.rust import RustCodePrinter
class P(RustCodePrinter):
    def _print_Integer(self, e): return f"k({float(e)!r})"
    def _print_Rational(self, e): return f"k({float(e)!r})"
    def _print_Float(self, e): return f"k({float(e)!r})"
    def _print_Pow(self, e):
        b, x = e.as_base_exp()
        if x.is_Integer and x > 0: return f"({self._print(b)}).powi({int(x)})"
        if x.is_Integer and x < 0: return f"({self._print(b)}).powi({int(x)}).recip()" if False else f"(k(1.0) / ({self._print(b)}).powi({-int(x)}))"
        return super()._print_Pow(e)
pr = P()
reps, red = sp.cse(exprs, symbols=sp.numbered_symbols('x'))
for s_, e in reps:
    print(f"let {s_} = {pr.doprint(e)};")
for n, e in zip(names, red):
    print(f"let {n} = {pr.doprint(e)};")
