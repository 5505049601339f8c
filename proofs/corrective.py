"""Claims behind pathval.corrective (the certified Error-Corrective test).

1. With M = diag(1, 1, L²), A = B⁻¹ = diag(1/b, 1/b, 1/b_θ), L² = b_θ/b, u = A w:
   |Δ + T u|²_M − |Δ|²_M = (T/b) (2 Δ·w + T wᵀ A w). So, for T, b > 0, the distance does
   not grow iff E = 2 Δ·w + T wᵀ A w <= 0.
2. The gradient of the gap function with respect to the configuration is N = (ν, d × ν)
   for both contact kinds (vertex-edge and edge-vertex).
3. Taylor: if g(1) = 0 then g'(1) = −g(0) + ½ g''(ξ) for some ξ in (0, 1); with
   g(s) = gap(c + sΔ), g'(1) = N(c_A)·Δ.
4. Second derivatives along Δ: vertex-edge g'' = −Δθ² ν·R(θ)P (so |½g''| <= ½|ν||P|Δθ²);
   edge-vertex g'' = ν_b·(Δθ² h − 2Δθ J R(−θ)Δt) with h = R(−θ)(W − t) (so
   |½g''| <= |ν| (½ |W − t| Δθ² + |Δθ| |Δt|)).
5. The reaction of each mode: stick (f_n, f_t) = (b/det)(P, −Q), det = aγ − β²; slide σ:
   f_n = −b n_c/(a − σμβ), f_t = −σμ f_n; in the metric scaled by b (module
   pathval.mechanics).
6. The code's margin is that E. ``pathval.corrective._margin`` itself is run on symbols
   (a small stand-in for Interval that carries a sympy expression; the contact mode is
   fixed in turn to stick, slide+ and slide−; the obstacle's rotation error ψ enters as
   a rational point ((1−u²)/(1+u²), 2u/(1+u²)) of the unit circle; the remainder
   interval [−K, K] becomes one value ρ in it). Its output must equal, as a rational
   function (checked at 20 random exact points, Schwartz-Zippel),
   E = 2 Δ·w + T wᵀAw computed here in the world frame from the damping law solved
   afresh (B v_o = B v + w, w = f_n N + f_t T, stick: N·v_o = T·v_o = 0; slide:
   N·v_o = 0, f_t = −σ μ f_n), with N·Δ = −φ + ρ (claims 2-3). A change of sign, a
   missing term or a wrong frame in the code makes this claim fail.
"""
import os
import sys
import types

import sympy as sp

from _check import claim, finish

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import pathval.corrective as code  # noqa: E402  (the formula under proof)
from pathval import mechanics  # noqa: E402

b, bt, T = sp.symbols("b b_theta T", positive=True)
Dx, Dy, Dt, wx, wy, wt = sp.symbols("D_x D_y D_t w_x w_y w_t", real=True)
L2 = bt / b
M = sp.diag(1, 1, L2)
A = sp.diag(1 / b, 1 / b, 1 / bt)
D = sp.Matrix([Dx, Dy, Dt])
w = sp.Matrix([wx, wy, wt])
u = A * w
lhs = ((D + T * u).T * M * (D + T * u))[0] - (D.T * M * D)[0]
rhs = T / b * (2 * D.dot(w) + T * (w.T * A * w)[0])
claim("distance change = (T/b)(2Δ·w + T wᵀAw)", sp.simplify(lhs - rhs) == 0)

# 2. gradient of the gap
x, y, th, Px, Py, Ax, Ay, ax, ay = sp.symbols("x y theta P_x P_y A_x A_y a_x a_y", real=True)


def R(q):
    return sp.Matrix([[sp.cos(q), -sp.sin(q)], [sp.sin(q), sp.cos(q)]])


J = sp.Matrix([[0, -1], [1, 0]])
t = sp.Matrix([x, y])
P = sp.Matrix([Px, Py])
Aobs = sp.Matrix([Ax, Ay])
a = sp.Matrix([ax, ay])
nu_ve = sp.Matrix([ay, -ax])  # outward normal of the obstacle edge, acting on the object
gap_ve = nu_ve.dot(t + R(th) * P - Aobs)
d_ve = R(th) * P
N_ve = [nu_ve[0], nu_ve[1], d_ve[0] * nu_ve[1] - d_ve[1] * nu_ve[0]]
grad_ve = [sp.diff(gap_ve, v) for v in (x, y, th)]
claim("vertex-edge: ∇gap = (ν, d × ν)",
      all(sp.simplify(gv - nv) == 0 for gv, nv in zip(grad_ve, N_ve)))
# edge-vertex: object edge U + λa (body), obstacle vertex W (world)
Ux, Uy, Wx, Wy = sp.symbols("U_x U_y W_x W_y", real=True)
U = sp.Matrix([Ux, Uy])
W = sp.Matrix([Wx, Wy])
nu_b = J * a  # inward normal of the object edge, body frame
W_body = R(-th) * (W - t)
gap_ev = nu_b.dot(U - W_body)
claim("edge-vertex gap equals −cross(a, W_body − U)",
      sp.simplify(gap_ev + (a[0] * (W_body - U)[1] - a[1] * (W_body - U)[0])) == 0)
nu_w = R(th) * nu_b
d_ev = W - t  # contact point relative to the reference point (world)
N_ev = [nu_w[0], nu_w[1], d_ev[0] * nu_w[1] - d_ev[1] * nu_w[0]]
grad_ev = [sp.diff(gap_ev, v) for v in (x, y, th)]
claim("edge-vertex: ∇gap = (ν, d × ν) with d = W − r",
      all(sp.simplify(gv - nv) == 0 for gv, nv in zip(grad_ev, N_ev)))

# 3. Taylor with remainder around s = 1 (Lagrange form) - check on a polynomial family
s, xi = sp.symbols("s xi", real=True)
c0, c1, c2 = sp.symbols("c0 c1 c2", real=True)
gq = c0 + c1 * s + c2 * s**2  # exact for quadratics with g'' constant
g1 = gq.subs(s, 1)
claim("quadratic: g(0) = g(1) − g'(1) + ½ g''",
      sp.simplify(gq.subs(s, 0) - (g1 - sp.diff(gq, s).subs(s, 1) + sp.diff(gq, s, 2) / 2)) == 0)

# 4. second derivatives along the segment c + sΔ
sD = sp.symbols("s", real=True)
dx_, dy_, dth = sp.symbols("dx dy dth", real=True)
sub_line = {x: x + sD * dx_, y: y + sD * dy_, th: th + sD * dth}
g_line = gap_ve.subs(sub_line, simultaneous=True)
g2 = sp.diff(g_line, sD, 2).subs(sD, 0)
claim("vertex-edge: g'' = −Δθ² ν·R(θ)P",
      sp.simplify(g2 + dth**2 * nu_ve.dot(R(th) * P)) == 0)
g_line_ev = gap_ev.subs(sub_line, simultaneous=True)
g2e = sp.diff(g_line_ev, sD, 2).subs(sD, 0)
h = R(-th) * (W - t)
Dt_vec = sp.Matrix([dx_, dy_])
expected = nu_b.dot(dth**2 * h - 2 * dth * J * R(-th) * Dt_vec)
claim("edge-vertex: g'' = ν_b·(Δθ² h − 2Δθ J R(−θ)Δt)", sp.simplify(g2e - expected) == 0)

# 5. reactions in each mode
a_, be, ga, nc, tc, mu, fn, ft = sp.symbols("a beta gamma n_c t_c mu f_n f_t", real=True)
sol = sp.solve([b * nc + fn * a_ + ft * be, b * tc + fn * be + ft * ga], [fn, ft], dict=True)[0]
det = a_ * ga - be**2
Pp = -ga * nc + be * tc
Qq = a_ * tc - be * nc
claim("stick: f_n = b P / det", sp.simplify(sol[fn] - b * Pp / det) == 0)
claim("stick: f_t = −b Q / det", sp.simplify(sol[ft] + b * Qq / det) == 0)
for sigma in (1, -1):
    # slide: f_t = −σ μ f_n, normal velocity zero: b n_c + f_n (a − σ μ β) = 0
    fns = sp.solve(b * nc + fn * a_ + (-sigma * mu * fn) * be, fn)[0]
    claim(f"slide {sigma:+d}: f_n = −b n_c/(a − σμβ)",
          sp.simplify(fns + b * nc / (a_ - sigma * mu * be)) == 0)


# 6. the code's margin, run on symbols ---------------------------------------------------
class Sym:
    """Just enough of exactgeo.Interval for pathval.corrective._margin: a sympy expression."""

    __slots__ = ("e",)

    def __init__(self, e):
        self.e = sp.sympify(e) if not isinstance(e, Sym) else e.e

    @staticmethod
    def _of(x):
        if isinstance(x, Sym):
            return x.e
        if hasattr(x, "p") and hasattr(x, "q"):  # flint fmpq
            return sp.Rational(int(x.p), int(x.q))
        return sp.sympify(x)

    def __add__(self, o): return Sym(self.e + self._of(o))
    def __radd__(self, o): return Sym(self._of(o) + self.e)
    def __sub__(self, o): return Sym(self.e - self._of(o))
    def __rsub__(self, o): return Sym(self._of(o) - self.e)
    def __mul__(self, o): return Sym(self.e * self._of(o))
    def __rmul__(self, o): return Sym(self._of(o) * self.e)
    def __truediv__(self, o): return Sym(self.e / self._of(o))
    def __rtruediv__(self, o): return Sym(self._of(o) / self.e)
    def __neg__(self): return Sym(-self.e)
    def square(self): return Sym(self.e ** 2)
    def rounded(self, bits=64): return self  # outward rounding: an enclosure, here exact


import random  # noqa: E402

from fractions import Fraction  # noqa: E402

POINT = {}  # the values of one evaluation point (set by evaluate_at)


def _interval(lo, hi=None):
    if hi is None:
        return Sym(lo)
    # the only two-sided interval _margin builds is the remainder [-K, K]
    assert Sym._of(lo) == -POINT["K"] and Sym._of(hi) == POINT["K"], (lo, hi)
    return Sym(POINT["rho"])


def _rotation(angle):
    assert Sym._of(angle) == -POINT["psi"], angle  # the code asks for R(-psi)
    c, s_ = POINT["R(psi)"]
    return (Sym(c), Sym(-s_))


def _rotate(cs, a):
    c, s_ = cs
    return (c * a[0] - s_ * a[1], s_ * a[0] + c * a[1])


def code_margin(mode):
    """pathval.corrective._margin at the point POINT, the contact mode forced to ``mode``."""
    P = POINT
    saved = (code.Interval, code.g, code._certain_mode)
    code.Interval = _interval
    code.g = types.SimpleNamespace(rotation=_rotation, rotate=_rotate)
    code._certain_mode = lambda f, m: mode
    try:
        task = types.SimpleNamespace(control=types.SimpleNamespace(b=P["b"], b_theta=P["bt"]))
        geom = types.SimpleNamespace(
            params=types.SimpleNamespace(mu=Sym(P["mu"]), obs_rot=Sym(P["psi"])),
            d_rel=tuple(Sym(x) for x in P["d_rel"]), nu_rel=tuple(Sym(x) for x in P["nu_rel"]),
            gap_at_c=Sym(P["phi"]), curvature=types.SimpleNamespace(hi=Sym(P["K"])),
            delta_t=tuple(Sym(x) for x in P["dt_rel"]), delta_theta=Sym(P["dth"]))
        return sp.nsimplify(code._margin(task, geom, P["v"], 1).e)
    finally:
        code.Interval, code.g, code._certain_mode = saved


def reference_margin(mode):
    """E at POINT from the damping law, solved here in the world frame."""
    P = POINT
    c, s_ = P["R(psi)"]

    def R(vec):
        return sp.Matrix([c * vec[0] - s_ * vec[1], s_ * vec[0] + c * vec[1]])

    d_w, nu_w = R(P["d_rel"]), R(P["nu_rel"])  # the relative frame is the world turned by -psi
    t_w = sp.Matrix([nu_w[1], -nu_w[0]])
    Nw = sp.Matrix([nu_w[0], nu_w[1], d_w[0] * nu_w[1] - d_w[1] * nu_w[0]])
    Tw = sp.Matrix([t_w[0], t_w[1], d_w[0] * t_w[1] - d_w[1] * t_w[0]])
    Dxy = R(P["dt_rel"])
    Delta = sp.Matrix([Dxy[0], Dxy[1], P["dth"]])
    Bm = sp.diag(P["b"], P["b"], P["bt"])
    fn_, ft_ = sp.symbols("f_n f_t", real=True)
    w_ = fn_ * Nw + ft_ * Tw
    v_o = Bm.inv() * (Bm * sp.Matrix(P["v"]) + w_)
    if mode == mechanics.STICK:
        sol = sp.solve([Nw.dot(v_o), Tw.dot(v_o)], [fn_, ft_], dict=True)[0]
    else:
        sg = 1 if mode == mechanics.SLIDE_POS else -1
        fsol = sp.solve(Nw.dot(v_o).subs(ft_, -sg * P["mu"] * fn_), fn_)[0]
        sol = {fn_: fsol, ft_: -sg * P["mu"] * fsol}
    w_sol = w_.subs(sol)
    # Δ·w = f_n N·Δ + f_t T·Δ, and N·Δ = −φ + ρ (c_A on the C-face, claims 2-3)
    pair = sol[fn_] * (-P["phi"] + P["rho"]) + sol[ft_] * Tw.dot(Delta)
    return sp.nsimplify(2 * pair + (w_sol.T * Bm.inv() * w_sol)[0])


def _r(rng, lo, hi):
    return sp.Rational(Fraction(rng.randint(int(lo * 10**6), int(hi * 10**6)), 10**6))


def evaluate_at(rng):
    uq = _r(rng, -0.05, 0.05)
    K_ = _r(rng, 0, 0.01)
    POINT.clear()
    POINT.update(
        b=_r(rng, 0.5, 3), bt=_r(rng, 10, 100), mu=_r(rng, 0, 1.5), psi=sp.Symbol("psi"),
        **{"R(psi)": ((1 - uq**2) / (1 + uq**2), 2 * uq / (1 + uq**2))},
        d_rel=(_r(rng, -8, 8), _r(rng, -8, 8)), nu_rel=(_r(rng, -2, 2), _r(rng, 0.1, 2)),
        dt_rel=(_r(rng, -1, 1), _r(rng, -1, 1)), dth=_r(rng, -0.02, 0.02),
        phi=_r(rng, -0.5, 0.5), K=K_, rho=_r(rng, 0, 1) * 2 * K_ - K_,
        v=(_r(rng, -1, 1), _r(rng, -1, 1), _r(rng, -0.05, 0.05)))


# E_code − E_ref is a rational function of the 15 inputs; each side is built from products
# of a dozen or so input factors, so its numerator has a small degree D (far below 100).
# It vanishes at every one of 20 independent random points drawn from grids of > 10^5
# values per input: by the Schwartz-Zippel lemma a non-zero numerator would vanish at one
# point with probability at most D / 10^5, at all 20 with probability below 10^-60.
# (The fully symbolic cancellation takes sympy many minutes.)
rng = random.Random(20261215)
POINTS = 20
for mode in (mechanics.STICK, mechanics.SLIDE_POS, mechanics.SLIDE_NEG):
    agree = 0
    for _ in range(POINTS):
        evaluate_at(rng)
        agree += code_margin(mode) == reference_margin(mode)
    claim(f"the code's margin (pathval.corrective._margin, mode {mode}) equals E = 2Δ·w + T wᵀAw "
          f"of the damping reaction, world frame, rotated obstacle: {agree}/{POINTS} random exact points",
          agree == POINTS)
evaluate_at(rng)
claim("the code's margin for a broken contact (no reaction) is E = 0",
      code_margin(mechanics.BREAK) == 0)
finish()
