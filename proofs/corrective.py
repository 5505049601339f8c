"""Claims behind pathval.motion.corrective (the certified Error-Corrective test).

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
   pathval.contacts.mechanics).
6. The code's margin is that E. ``pathval.motion.corrective.margins`` itself (the vectorised
   formula every backend runs) is run on one batch of random exact point enclosures in
   exact rational interval arithmetic (the mode is the one the code's rule picks; every
   mode must occur; the obstacle's rotation error ψ enters as a rational point
   ((1−u²)/(1+u²), 2u/(1+u²)) of the unit circle; the remainder interval is [−K, K]).
   Its interval must enclose, and be no wider (up to the 2⁻⁸⁰ roundings) than, the
   values at ρ = ±K of E = 2 Δ·w + T wᵀAw computed here in the world frame from the
   damping law solved afresh (B v_o = B v + w, w = f_n N + f_t T, stick: N·v_o = T·v_o = 0; slide:
   N·v_o = 0, f_t = −σ μ f_n), with N·Δ = −φ + ρ (claims 2-3). A change of sign, a
   missing term or a wrong frame in the code makes this claim fail.
"""
import os
import sys
import types

import sympy as sp

from _check import claim, finish

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import pathval.motion.corrective as code  # noqa: E402  (the formula under proof)
from pathval.contacts import mechanics  # noqa: E402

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


# 6. the code's margin, run on exact numbers ----------------------------------------------
import random  # noqa: E402

import numpy as np  # noqa: E402
from flint import fmpq  # noqa: E402

from exactgeo import ExactIntervals  # noqa: E402

POINTS = 160  # one batch: every item a random exact point; the code picks the mode


def _r(rng, lo, hi):
    return fmpq(rng.randint(int(lo * 10**6), int(hi * 10**6)), 10**6)


def draw(rng):
    uq = _r(rng, -0.05, 0.05)
    K_ = _r(rng, 0, 0.01)
    return dict(
        b=_r(rng, 0.5, 3), bt=_r(rng, 10, 100), mu=_r(rng, 0, 1.5),
        cs=((1 - uq**2) / (1 + uq**2), 2 * uq / (1 + uq**2)),  # rotation by psi (rational)
        d_rel=(_r(rng, -8, 8), _r(rng, -8, 8)), nu_rel=(_r(rng, -2, 2), _r(rng, 0.1, 2)),
        dt_rel=(_r(rng, -1, 1), _r(rng, -1, 1)), dth=_r(rng, -0.02, 0.02),
        phi=_r(rng, -0.5, 0.5), K=K_,
        v=(_r(rng, -1, 1), _r(rng, -1, 1), _r(rng, -0.05, 0.05)))


def code_margins(pts, b, bt, T):
    """pathval.motion.corrective.margins on one batch of exact point enclosures: (mode, lo, hi)."""
    X = ExactIntervals
    col = lambda f: X.from_fmpq([f(p) for p in pts])  # noqa: E731
    td = types.SimpleNamespace(cls=X, b=X.from_fmpq(b), bt=X.from_fmpq(bt),
                               inv_L2=X.from_fmpq(b / bt))
    G = types.SimpleNamespace(
        drx=col(lambda p: p["d_rel"][0]), dry=col(lambda p: p["d_rel"][1]),
        nrx=col(lambda p: p["nu_rel"][0]), nry=col(lambda p: p["nu_rel"][1]),
        rot_obs=(col(lambda p: p["cs"][0]), col(lambda p: p["cs"][1])),
        mu=col(lambda p: p["mu"]), gap_c=col(lambda p: p["phi"]), curv=col(lambda p: p["K"]),
        dtx=col(lambda p: p["dt_rel"][0]), dty=col(lambda p: p["dt_rel"][1]),
        dth=col(lambda p: p["dth"]))
    v = tuple(col(lambda p, k=k: p["v"][k]) for k in range(3))
    margin, has, data = code.margins(td, G, v, T)
    _, mode, _, _, _ = mechanics.modes_and_labels(data[0], G.mu)
    return mode, margin.lo, margin.hi


def reference_margin(P, mode, b, bt, T, rho):
    """E at the point P from the damping law, solved here in the world frame (exact)."""
    c, s_ = (sp.Rational(int(x.p), int(x.q)) for x in P["cs"])
    Rq = lambda x: sp.Rational(int(x.p), int(x.q))  # noqa: E731

    def R(vec):
        return sp.Matrix([c * Rq(vec[0]) - s_ * Rq(vec[1]), s_ * Rq(vec[0]) + c * Rq(vec[1])])

    d_w, nu_w = R(P["d_rel"]), R(P["nu_rel"])  # the relative frame is the world turned by -psi
    t_w = sp.Matrix([nu_w[1], -nu_w[0]])
    Nw = sp.Matrix([nu_w[0], nu_w[1], d_w[0] * nu_w[1] - d_w[1] * nu_w[0]])
    Tw = sp.Matrix([t_w[0], t_w[1], d_w[0] * t_w[1] - d_w[1] * t_w[0]])
    Dxy = R(P["dt_rel"])
    Delta = sp.Matrix([Dxy[0], Dxy[1], Rq(P["dth"])])
    Bm = sp.diag(Rq(b), Rq(b), Rq(bt))
    vv = sp.Matrix([Rq(x) for x in P["v"]])
    mu_ = Rq(P["mu"])
    if mode == mechanics.BREAK:
        return sp.Integer(0), None
    fn_, ft_ = sp.symbols("f_n f_t", real=True)
    w_ = fn_ * Nw + ft_ * Tw
    v_o = Bm.inv() * (Bm * vv + w_)
    if mode == mechanics.STICK:
        sol = sp.solve([Nw.dot(v_o), Tw.dot(v_o)], [fn_, ft_], dict=True)[0]
    else:
        sg = 1 if mode == mechanics.SLIDE_POS else -1
        fsol = sp.solve(Nw.dot(v_o).subs(ft_, -sg * mu_ * fn_), fn_)[0]
        sol = {fn_: fsol, ft_: -sg * mu_ * fsol}
    w_sol = w_.subs(sol)
    # Δ·w = f_n N·Δ + f_t T·Δ, and N·Δ = −φ + ρ (c_A on the C-face, claims 2-3)
    pair = sol[fn_] * (-Rq(P["phi"]) + rho) + sol[ft_] * Tw.dot(Delta)
    return 2 * pair + T * (w_sol.T * Bm.inv() * w_sol)[0], (sol[fn_], sol[ft_], mu_)


# The code's margin is an interval: exact rational arithmetic with outward rounding to
# 2^-80 (relative) after each step. Over the remainder [-K, K] the exact E is affine in ρ,
# so the code's interval must contain E(ρ = -K) and E(ρ = K) and be no wider than their
# spread plus the rounding (tolerance 2^-60 relative). A change of sign, a missing term, a
# wrong factor or a wrong frame in the code moves the interval by far more than that.
rng = random.Random(20261215)
seen = {m: 0 for m in mechanics.MODES}
bad = []
for T in (1, 3):
    b, bt = _r(rng, 0.5, 3), _r(rng, 10, 100)
    pts = [draw(rng) for _ in range(POINTS // 2)]
    mode, lo, hi = code_margins(pts, b, bt, T)
    for k, P in enumerate(pts):
        if mode[k] < 0:
            continue
        m = mechanics.MODES[mode[k]]
        K_ = sp.Rational(int(P["K"].p), int(P["K"].q))
        e0, react = reference_margin(P, m, b, bt, T, -K_)
        e1, _ = reference_margin(P, m, b, bt, T, K_)
        elo, ehi = min(e0, e1), max(e0, e1)
        clo = sp.Rational(int(lo[k].p), int(lo[k].q))
        chi = sp.Rational(int(hi[k].p), int(hi[k].q))
        tol = sp.Rational(1, 2**60) * (1 + abs(elo) + abs(ehi))
        ok = clo <= elo and ehi <= chi and (chi - clo) - (ehi - elo) <= tol
        if react is not None:  # the chosen mode's reaction is admissible (pushes, in the cone)
            fn_v, ft_v, mu_v = react
            ok = ok and fn_v >= 0 and abs(ft_v) <= mu_v * fn_v
        seen[m] += 1
        if not ok:
            bad.append((T, m, k))
for m in mechanics.MODES:
    claim(f"mode {m} occurs in the batch ({seen[m]} items)", seen[m] >= 10)
claim("the code's margin (pathval.motion.corrective.margins) encloses, to 2^-60, E = 2Δ·w + T wᵀAw of "
      f"the damping reaction (world frame, rotated obstacle, remainder ρ in [-K, K], T in 1, 3; "
      f"break: E = 0) at {sum(seen.values())} random exact points; failures: {bad[:5]}",
      not bad)
finish()
