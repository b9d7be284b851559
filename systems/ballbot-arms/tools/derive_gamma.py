# Derives (reducing modulo sin² + cos² = 1) the unactuated rows of the ballbot with arms
# (Lagrange, same body description as systems/ballbot-arms) and prints Rust.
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
from sympy.printing.rust import RustCodePrinter
class P(RustCodePrinter):
    def _print_Integer(self, e): return f"k({float(e)!r})"
    def _print_Rational(self, e): return f"k({float(e)!r})"
    def _print_Float(self, e): return f"k({float(e)!r})"
    def _print_Pow(self, e):
        b, x = e.as_base_exp()
        if x.is_Integer and x > 0: return f"({self._print(b)}).powi({int(x)})"
        if x.is_Integer and x < 0: return f"(k(1.0) / ({self._print(b)}).powi({-int(x)}))"
        return super()._print_Pow(e)
pr = P()
reps, redx = sp.cse(exprs, symbols=sp.numbered_symbols('x'))
for s_, e in reps:
    print(f"let {s_} = {pr.doprint(e)};")
for n, e in zip(labels, redx):
    print(f"let {n} = {pr.doprint(e)};")
