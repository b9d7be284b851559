"""Closed-form equations of motion from a body description: M(q) and the bias C(q, q̇) q̇ + G(q).

Shared by the systems' EOM generators (systems/*/tools/derive_eom.py). A generator describes its
bodies as the system's `for_each_body` does (masses, inertias, positions, rotations as chains of
elementary rotations), then calls `Model.equations()`, and prints the result with
`rustgen.eom_body`.

The derivation is Kane's form of Lagrange's equations, the form the core's engine evaluates by
automatic differentiation (crates/core/src/engine.rs):

    Σ_b J_v,bᵀ m_b (p̈_b + g ẑ) + J_ω,bᵀ (I_b ω̇_b + ω_b × I_b ω_b) = τ,

with `J_v = ∂p/∂q`, `J_ω = ∂ω/∂q̇` (body frame). So `M = Σ_b J_vᵀ m J_v + J_ωᵀ I J_ω` and the bias
is the same sum with `q̈ = 0`. Everything is a polynomial in the sines `s_i` and cosines `c_i` of
the coordinates that turn a body (and, linearly, in the coordinates themselves, which drop out
of the equations of a shape-accelerated system: checked). Derivatives use the chain rule
`∂/∂q_i = ∂/∂q_i|direct + c_i ∂/∂s_i − s_i ∂/∂c_i`; every result is reduced modulo
`s_i² + c_i² = 1` (each `s_i²` replaced by `1 − c_i²`), as the Γ generators do. No trigonometric
simplification is needed: the body-frame angular velocity of a chain `R = R_1(a_1) ⋯ R_k(a_k)`
is written directly, `ω = Σ_j (R_{j+1} ⋯ R_k)ᵀ e_j ȧ_j`.
"""
import sympy as sp


def _rot(axis, s, c):
    o, z = sp.Integer(1), sp.Integer(0)
    if axis == 'x':
        return sp.Matrix([[o, z, z], [z, c, -s], [z, s, c]])
    if axis == 'y':
        return sp.Matrix([[c, z, s], [z, o, z], [-s, z, c]])
    if axis == 'z':
        return sp.Matrix([[c, -s, z], [s, c, z], [z, z, o]])
    raise ValueError(axis)


_AXES = {'x': sp.Matrix([1, 0, 0]), 'y': sp.Matrix([0, 1, 0]), 'z': sp.Matrix([0, 0, 1])}


class Model:
    """A mechanism of `n` coordinates `q0 .. q{n-1}` (sympy symbols `q[i]`), their rates `d[i]`,
    and sines and cosines `s[i]`, `c[i]`."""

    def __init__(self, n, gravity):
        self.n = n
        self.q = list(sp.symbols(f'q0:{n}'))
        self.d = list(sp.symbols(f'd0:{n}'))
        self.s = list(sp.symbols(f's0:{n}'))
        self.c = list(sp.symbols(f'c0:{n}'))
        self.g = gravity
        self.bodies = []

    # -- the body description -------------------------------------------------------------

    def rotation(self, *chain):
        """A rotation `R_1(a_1) ⋯ R_k(a_k)`: `chain` is `(axis, angle)` pairs, the angle a linear
        combination of coordinates (its sine and cosine exist only when it is one coordinate)."""
        return list(chain)

    def matrix(self, chain):
        """The rotation matrix of a chain (each angle a single coordinate)."""
        r = sp.eye(3)
        for axis, a in chain:
            i = self._index(a)
            r = r * _rot(axis, self.s[i], self.c[i])
        return r

    def _index(self, a):
        if a not in self.q:
            raise ValueError(f"the sine of {a} is needed: only single coordinates turn positions")
        return self.q.index(a)

    def rigid(self, mass, inertia, position, chain):
        """`Body::Rigid`: mass, body-frame inertia (3×3), centre of mass, rotation chain."""
        self.bodies.append(('rigid', mass, sp.Matrix(inertia), sp.Matrix(position), chain))

    def point(self, mass, position):
        """`Body::Point`."""
        self.bodies.append(('point', mass, None, sp.Matrix(position), None))

    def ball(self, mass, inertia, radius, center):
        """`Body::RollingBall`: a ball rolling without slip or spin about z, its centre given."""
        self.bodies.append(('ball', mass, (inertia, radius), sp.Matrix(center), None))

    # -- the derivation ---------------------------------------------------------------------

    def D(self, e, i):
        """`∂e/∂q_i` by the chain rule through `s_i`, `c_i`."""
        return e.diff(self.q[i]) + self.c[i] * e.diff(self.s[i]) - self.s[i] * e.diff(self.c[i])

    def along(self, e):
        """The time derivative of `e(q, q̇)` with `q̈ = 0`: `Σ_k ∂e/∂q_k q̇_k`."""
        return sum((self.D(e, k) * self.d[k] for k in range(self.n)), sp.Integer(0))

    def omega_jacobian(self, chain):
        """`J_ω` (3 × n, body frame) of a rotation chain: `Σ_j (R_{j+1} ⋯ R_k)ᵀ e_j ∂a_j/∂q`."""
        jw = sp.zeros(3, self.n)
        tail = sp.eye(3)  # R_{j+1} ⋯ R_k, built from the end
        for j in reversed(range(len(chain))):
            axis, a = chain[j]
            col = tail.T * _AXES[axis]
            for i in range(self.n):
                da = sp.diff(a, self.q[i])
                if da != 0:
                    jw[:, i] += col * da
            if j > 0:
                k = self._index(a)
                tail = _rot(axis, self.s[k], self.c[k]) * tail
        return jw

    def reduce(self, e):
        """`e` expanded and reduced modulo `s_i² + c_i² = 1` (`s_i²` → `1 − c_i²`)."""
        e = sp.expand(e)
        gens = [x for x in self.s if e.has(x)]
        if not gens:
            return e
        rep = {}
        for x in gens:
            cx = self.c[self.s.index(x)]
            rep[x] = cx
        poly = sp.Poly(e, *gens)
        out = sp.Integer(0)
        for monom, coeff in poly.terms():
            term = coeff
            for x, k in zip(gens, monom):
                cx = rep[x]
                term *= x ** (k % 2) * (1 - cx ** 2) ** (k // 2)
            out += term
        return sp.expand(out)

    def by_rates(self, e):
        """`e` as a sum over the monomials of the rates (`Σ_jk Γ_jk(q) q̇_j q̇_k + G(q)`), each
        coefficient with its common factors pulled out: fewer operations after common
        subexpression elimination than the expanded sum (ballbot-arms: 1834 against 2383)."""
        gens = [x for x in self.d if e.has(x)]
        if not gens:
            return sp.factor_terms(e)
        terms = []
        for monom, coeff in sp.Poly(e, *gens).terms():
            rate = sp.Mul(*[x ** k for x, k in zip(gens, monom)])
            terms.append(rate * sp.factor_terms(coeff))
        return sp.Add(*terms)

    def equations(self):
        """`(M, bias)`: the mass matrix (n × n, symmetric) and `C q̇ + G` (n), reduced."""
        n = self.n
        qd = sp.Matrix(self.d)
        m = sp.zeros(n, n)
        bias = sp.zeros(n, 1)
        gz = sp.Matrix([0, 0, self.g])
        for kind, mass, inertia, p, chain in self.bodies:
            jv = sp.Matrix.hstack(*[self.D(p, i) for i in range(n)])
            a0 = sp.Matrix([self.along(x) for x in (jv * qd)])
            if kind == 'ball':
                ib, r = inertia
                spin = ib / r ** 2
                lin = sp.diag(mass + spin, mass + spin, mass)
                force = mass * (a0 + gz) + spin * sp.Matrix([a0[0], a0[1], 0])
            else:
                lin = sp.eye(3) * mass
                force = mass * (a0 + gz)
            m += jv.T * lin * jv
            bias += jv.T * force
            if kind == 'rigid':
                jw = self.omega_jacobian(chain)
                w = jw * qd
                wd0 = sp.Matrix([self.along(x) for x in w])
                m += jw.T * inertia * jw
                bias += jw.T * (inertia * wd0 + w.cross(inertia * w))
        m = m.applyfunc(self.reduce)
        bias = bias.applyfunc(lambda e: self.by_rates(self.reduce(e)))
        for e in list(m) + list(bias):
            for x in self.q:
                assert not e.has(x), f"the equations depend on {x}: not shape-accelerated"
        assert m == m.T, "M is not symmetric"
        return m, bias
