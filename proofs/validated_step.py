"""The validated step of a differential inclusion (pathval/motion/validated.py).

Run: python proofs/validated_step.py   (exits non-zero if a claim fails; one line per claim)

Setting: ``δ̇(t) ∈ G(t, δ(t))`` almost everywhere, ``δ`` absolutely continuous, ``δ(0) ∈ D0``;
``F(E, T)`` is a box containing ``G(t, δ)`` for every ``t ∈ T`` and every ``δ`` in the
interior of ``E`` (the enclosure property). For a Filippov solution of a switched field
``f`` (contact modes), ``G = K[f]`` and, for δ in int E, ``K[f](δ) ⊆ cl conv f(E)``: the
property holds when ``F(E)`` contains the velocity of every mode possible in ``E`` — a box
is convex, so it then contains the sliding velocities (convex combinations) too.

Claims:
 1. The a priori theorem. If ``D0 + [0, h]·F(E) ⊆ int E`` then ``δ(t) ∈ δ(0) + t·F(E) ⊆ E`` on
    [0, h]. Proof, checked in parts: (a) the mean of a velocity valued in a box lies in the
    box (δ(t) − δ(0) = ∫ δ̇ = t · mean; symbolic: a time-weighted mean of box points is a
    convex combination, coordinate by coordinate); (b) hence, while δ is in int E,
    δ(t) ∈ D0 + t·F(E) ⊆ D0 + [0, h]·F(E); (c) first exit: at the supremum τ of the times
    before which δ stays in int E, δ(τ) ∈ D0 + [0, h]·F(E) ⊆ int E (strict), so τ < h
    contradicts continuity; (d) strictness is needed (a Carathéodory solution leaves a box
    that satisfies the non-strict inclusion); (e) the sliding velocity of a two-mode
    switch is in the box hull of the modes but in neither mode; (f) on the code:
    ``a_priori_enclosure`` run on exact switched examples returns boxes that satisfy the
    strict inclusion, recomputed here with sympy rationals, and the exact (piecewise
    linear) Filippov solutions stay in the tube (at the breakpoints, hence everywhere by
    convexity); a blow-up that leaves every box is reported not closed.
 2. ``D1 = D0 + h·F(E)`` encloses δ(h) (the mean-value inclusion of 1a at t = h); checked on
    the code's ``step_end`` / ``step`` against exact solutions: a nilpotent linear system
    (polynomial flow, exact) and δ̇ = −kδ (exp, compared exactly by sympy).
 2'. The mean-value end enclosure (``mean_value_end``, one smooth mode with Jacobian J):
    φ(x) − φ(c) = ∫₀¹ Dφ(c + s(x − c)) ds·(x − c), Dφ solving the variational equation
    d/dt Dφ = J(φ) Dφ, Dφ(0) = 1 (symbolic on δ̇ = δ², φ = x/(1 − tx)); on the code, the
    exact rational flow lies in every end, and for δ̇ = −(3/2)δ the end is narrower.
 3. The linear contraction is exact for one linear constraint: the range of a·δ over a box
    is Σ a_i D_i = [min, max] of a·v over the 2ⁿ vertices, and the code's ``contract`` gives,
    per coordinate, the exact min/max over the polytope D ∩ {lo <= a·δ <= hi} (its vertices
    enumerated exactly: the box vertices inside the slab and the crossings of the box
    edges with the two planes), EMPTY exactly when the polytope is empty.
 4. The jam predicate: ``certainly_moving`` TRUE ⟹ u·q̇ >= V.lo > 0 throughout, so the
    progress along u over a piece of length h is at least V.lo·h.
"""
import itertools
import os
import random
import sys

import sympy as sp
from flint import fmpq

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from _check import claim, finish, zero  # noqa: E402

from exactgeo import Interval  # noqa: E402
from exactgeo.signs import Truth  # noqa: E402
from pathval.motion.validated import (  # noqa: E402  (the code's functions)
    EMPTY, LinearConstraint, a_priori_enclosure, as_box, autonomous, certainly_moving,
    contract, dot, mean_value_end, step, step_end,
)

R = sp.Rational


def rat(q):
    """fmpq -> sympy Rational (exact)."""
    return R(int(q.p), int(q.q))


def fq(x):
    """sympy Rational -> fmpq (exact)."""
    return fmpq(int(x.p), int(x.q))


def srange(iv):
    return rat(iv.lo), rat(iv.hi)


def sym_tube(D0, h, v):
    """D0 + [0, h]·v recomputed with sympy rationals (independent of Interval)."""
    out = []
    for d, w in zip(D0, v):
        (dl, dh), (wl, wh) = srange(d), srange(w)
        prods = [R(0), h * wl, h * wh]
        out.append((dl + min(prods), dh + max(prods)))
    return out


def strictly_inside(a, E):
    return all(El < al and ah < Eh for (al, ah), (El, Eh) in zip(a, [srange(x) for x in E]))


def in_box(point, box):
    return all(rat(x.lo) <= p <= rat(x.hi) for p, x in zip(point, box))


# ---------------------------------------------------------------------- 1. a priori
# (a) the mean of box-valued velocities is in the box: v_i = l + s_i (u − l), s_i ∈ [0, 1]
m = 4
l, u = sp.symbols("l u", real=True)
s = sp.symbols(f"s0:{m}", nonnegative=True)
tau = sp.symbols(f"tau0:{m}", positive=True)
mean = sum(ti * (l + si * (u - l)) for ti, si in zip(tau, s)) / sum(tau)
sbar = sum(ti * si for ti, si in zip(tau, s)) / sum(tau)
claim("1a the time-weighted mean of l + s_i(u − l) is l + s̄(u − l), s̄ = Σ τ_i s_i / Σ τ_i",
      zero(mean - (l + sbar * (u - l))))
claim("1a s̄ ∈ [0, 1]: 1 − s̄ = Σ τ_i (1 − s_i) / Σ τ_i (non-negative terms)",
      zero((1 - sbar) - sum(ti * (1 - si) for ti, si in zip(tau, s)) / sum(tau)))
# (b) D0 + t·V ⊆ D0 + [0, h]·V for 0 <= t <= h, coordinate by coordinate: with V = [a, b],
#     t·a >= min(0, h·a) and t·b <= max(0, h·b). Write t = h − q (q >= 0); for a = −p <= 0:
#     t·a − h·a = p·q >= 0; for a >= 0: t·a >= 0. Symmetrically for b.
p_, q_, h_ = sp.symbols("p q h", nonnegative=True)
claim("1b a <= 0: t·a − h·a = p·q >= 0 (a = −p, t = h − q); b >= 0: h·b − t·b = b·q >= 0",
      zero((h_ - q_) * (-p_) - h_ * (-p_) - p_ * q_)
      and zero(h_ * p_ - (h_ - q_) * p_ - p_ * q_))
# (c) first exit: δ(τ) is at distance >= μ (the margin of the strict inclusion) from ∂E,
#     so by continuity δ stays in int E on [τ, τ + η): checked below that μ > 0 for every
#     box the code returns (claim 1c after the examples).
# (d) strictness is needed: f = 0 on x >= 0, −1 on x < 0; E = D0 = {0} has D0 + [0, h]F(E) = E
t = sp.symbols("t", positive=True)
delta = -t
claim("1d δ(t) = −t solves δ̇ = f(δ) for t > 0 (δ < 0 there, f = −1) and leaves E = {0}",
      sp.diff(delta, t) == -1 and sp.ask(sp.Q.negative(delta)))
fd = autonomous(lambda E: tuple(Interval(0) if x.lo >= 0 else Interval(-1, 0) if x.hi >= 0
                               else Interval(-1) for x in E))
A = a_priori_enclosure([0], 1, fd)
claim("1d the code does not return E = {0}: its box has 0 inside and its tube holds −t",
      A.closed and rat(A.box[0].lo) < 0 < rat(A.box[0].hi)
      and all(in_box([-tv], A.tube) for tv in (0, R(1, 2), 1)))
Ftouch = autonomous(lambda E: (Interval(0, E[0].hi),))
claim("1d the code refuses the non-strict inclusion: F(E) = [0, E.hi] from {0}, h = 1, whose "
      "tube always reaches E.hi, is not closed", not a_priori_enclosure([0], 1, Ftouch).closed)
# (e) a two-mode switch: y > 0: v = (1, −1); y < 0: v = (3, 1); sliding on y = 0
al = sp.symbols("alpha")
va, vb = sp.Matrix([1, -1]), sp.Matrix([3, 1])
alpha = sp.solve(sp.Eq((al * va + (1 - al) * vb)[1], 0), al)[0]
vs = alpha * va + (1 - alpha) * vb
claim("1e the Filippov sliding velocity is (2, 0) = ½(1, −1) + ½(3, 1), α ∈ [0, 1]",
      list(vs) == [2, 0] and 0 <= alpha <= 1)
claim("1e (2, 0) is neither mode's velocity but lies in their box hull [1, 3] × [−1, 1]",
      vs != va and vs != vb and 1 <= vs[0] <= 3 and -1 <= vs[1] <= 1)


def two_mode(E):
    modes = []
    if E[1].hi > 0:
        modes.append((1, -1))
    if E[1].lo < 0:
        modes.append((3, 1))
    # no sliding velocity listed: the box hull of the modes holds it (claim 1e)
    return tuple(Interval.hull_of(*[mv[i] for mv in modes]) for i in range(2))


def two_mode_solution(x0, y0, tv):
    """Exact Filippov solution from y0 >= 0: down at (1, −1) until y = 0, then slide at (2, 0)."""
    if tv <= y0:
        return (x0 + tv, y0 - tv)
    return (x0 + y0 + 2 * (tv - y0), R(0))


F2 = autonomous(two_mode)
ok_inc, ok_sol, checked, margins = True, True, 0, []
for h in (R(1, 8), R(1, 4), R(1, 2), R(1), R(4), R(16)):
    D0 = as_box([(0, "1/10"), ("1/16", "1/4")])
    S = step(D0, fq(h), F2)
    ok_inc &= S.complete
    for p in S.pieces:
        hv = rat(p.times.hi) - rat(p.times.lo)
        tube = sym_tube(p.start, hv, p.velocity)
        ok_inc &= strictly_inside(tube, p.box) and [srange(x) for x in p.tube] == tube
        margins.append(min(min(tl - rat(x.lo), rat(x.hi) - th)
                           for (tl, th), x in zip(tube, p.box)))
    for x0, y0 in itertools.product([R(0), R(1, 20), R(1, 10)], [R(1, 16), R(1, 8), R(1, 4)]):
        for p in S.pieces:
            t0, t1 = rat(p.times.lo), rat(p.times.hi)
            breaks = [t0, t1] + ([y0] if t0 < y0 < t1 else [])
            for tv in breaks:  # the solution is linear between these: convexity does the rest
                ok_sol &= in_box(two_mode_solution(x0, y0, tv), p.tube)
                checked += 1
            ok_sol &= in_box(two_mode_solution(x0, y0, t1), p.end)
claim("1f the code's a priori boxes satisfy D0 + [0, h]·F(E) ⊆ int E (sympy recomputation)",
      ok_inc)
claim(f"1c (on 1f's boxes) the strict inclusion's margin is positive for all {len(margins)} "
      f"boxes (min {min(margins)})", margins and min(margins) > 0)
claim(f"1f the exact sliding solutions stay in every tube and end ({checked} breakpoints)",
      ok_sol and checked > 50)
Fsq = autonomous(lambda E: (E[0].square(),))
claim("1f δ̇ = δ² from [1, 11/10] (blow-up before t = 10/11): h = 1 is reported not closed",
      not a_priori_enclosure([(1, "11/10")], 1, Fsq).closed)

# ---------------------------------------------------------------- 2. the end enclosure
# nilpotent A = [[0, c], [0, 0]]: x(t) = x0 + c t y0, y(t) = y0 (exact)
c = R(3, 2)
Fn = autonomous(lambda E: (fq(c) * E[1], Interval(0)))
D0 = as_box([(-1, 1), ("1/2", "3/4")])
ok2, n2 = True, 0
for h in (R(1, 10), R(1, 2), R(2)):
    S = step(D0, fq(h), Fn)
    ok2 &= S.complete
    for x0, y0 in itertools.product([R(-1), R(0), R(1)], [R(1, 2), R(5, 8), R(3, 4)]):
        for p in S.pieces:
            t1 = rat(p.times.hi)
            ok2 &= in_box((x0 + c * t1 * y0, y0), p.end)
            n2 += 1
    A = a_priori_enclosure(D0, fq(h), Fn)
    ok2 &= A.closed and [srange(x) for x in step_end(D0, fq(h), A.velocity)] == [
        (rat(d.lo) + h * rat(v.lo), rat(d.hi) + h * rat(v.hi)) for d, v in zip(D0, A.velocity)]
claim(f"2 D1 = D0 + h·F(E) holds the exact nilpotent flow at every piece end ({n2} samples)", ok2)
k = R(3, 2)
Fk = autonomous(lambda E: tuple(-fq(k) * x for x in E))
D0 = as_box([(1, "11/10")])
ok3 = True
S = step(D0, 1, Fk, end_bits=64)
for x0 in (R(1), R(21, 20), R(11, 10)):
    for p in S.pieces:
        val = x0 * sp.exp(-k * rat(p.times.hi))
        lo, hi = srange(p.end[0])
        ok3 &= bool(sp.Le(lo, val)) and bool(sp.Le(val, hi))
claim("2 δ̇ = −(3/2)δ: x0·exp(−(3/2)t) lies in D1 at every piece end (sympy, exact)", S.complete and ok3)
claim("2 the mean-value inclusion at t = h is the integral identity δ(h) − δ(0) = h·mean(δ̇)",
      zero(sp.integrate(sp.diff(sp.Function("d")(t), t), (t, 0, h_)).doit()
           - (sp.Function("d")(h_) - sp.Function("d")(0))))


# ------------------------------------------------------ 2'. the mean-value end enclosure
x, cc, sv, tt = sp.symbols("x c s t", real=True)
phi = lambda z: z / (1 - tt * z)  # noqa: E731  (flow of δ̇ = δ² at time t)
Dphi = lambda z: sp.diff(phi(sp.Symbol("z")), sp.Symbol("z")).subs(sp.Symbol("z"), z)  # noqa
claim("2' φ = x/(1 − tx) solves δ̇ = δ², φ(0) = x", zero(sp.diff(phi(x), tt) - phi(x)**2)
      and zero(phi(x).subs(tt, 0) - x))
claim("2' Dφ solves the variational equation d/dt Dφ = 2φ·Dφ (J = 2δ), Dφ = 1 at t = 0",
      zero(sp.diff(Dphi(x), tt) - 2 * phi(x) * Dphi(x)) and zero(Dphi(x).subs(tt, 0) - 1))
claim("2' φ(x) − φ(c) = ∫₀¹ Dφ(c + s(x − c)) ds · (x − c)",
      zero(sp.integrate(Dphi(cc + sv * (x - cc)), (sv, 0, 1)) * (x - cc) - (phi(x) - phi(cc))))
ok_mv, D = True, as_box([(1, "11/10")])
for i in range(8):
    A = a_priori_enclosure(D, fmpq(1, 16), Fsq, t0=fmpq(i, 16))
    D = mean_value_end(D, fmpq(1, 16), Fsq, lambda E, T: [[2 * E[0]]], A)
    ok_mv &= D is not None and all(in_box([x0 / (1 - R(i + 1, 16) * x0)], D)
                                   for x0 in (R(1), R(21, 20), R(11, 10)))
claim("2' mean_value_end holds the exact flow of δ̇ = δ² at 8 piece ends (x0 ∈ {1, 21/20, 11/10})",
      ok_mv)
Dk = as_box([(1, "11/10")])
Ak = a_priori_enclosure(Dk, fmpq(1, 32), Fk)
mk = mean_value_end(Dk, fmpq(1, 32), Fk, lambda E, T: [[-fq(k)]], Ak)
first = step_end(Dk, fmpq(1, 32), Ak.velocity)
claim("2' δ̇ = −(3/2)δ, h = 1/32: the mean-value end is narrower than D0, the first-order end "
      "wider", mk[0].width < Dk[0].width < first[0].width
      and all(bool(sp.Le(srange(mk[0])[0], x0 * sp.exp(-k / 32)))
              and bool(sp.Le(x0 * sp.exp(-k / 32), srange(mk[0])[1])) for x0 in (1, R(11, 10))))

# ------------------------------------------------------------- 3. the linear contraction
def vertices_of_slab(D, a, lo, hi):
    """Exact vertices of D ∩ {lo <= a·δ <= hi} (n-D box): the box vertices inside, and every
    box edge's crossing with a·δ = lo and a·δ = hi."""
    n = len(D)
    bounds = [srange(x) for x in D]
    corners = list(itertools.product(*bounds))
    pts = [p for p in corners if lo <= sum(ai * pi for ai, pi in zip(a, p)) <= hi]
    for i in range(n):  # edges along coordinate i
        if a[i] == 0:
            continue
        others = [bounds[j] for j in range(n) if j != i]
        for rest in itertools.product(*others):
            for cst in (lo, hi):
                full = list(rest[:i]) + [None] + list(rest[i:])
                s_ = sum(a[j] * full[j] for j in range(n) if j != i)
                xi = (cst - s_) / a[i]
                if bounds[i][0] <= xi <= bounds[i][1]:
                    full[i] = xi
                    pts.append(tuple(full))
    return pts


rng = random.Random(9)
r = lambda: R(rng.randint(-6, 6), rng.randint(1, 4))  # noqa: E731
ok_fwd, ok_bwd, ok_empty, n_nonempty, n_empty = True, True, True, 0, 0
for _ in range(400):
    n = rng.choice([1, 2, 3])
    D = tuple(Interval(fq(min(p, q)), fq(max(p, q))) for p, q in ((r(), r()) for _ in range(n)))
    Ds = [(rat(x.lo), rat(x.hi)) for x in D]
    a = tuple(r() for _ in range(n))
    vals = [sum(ai * pi for ai, pi in zip(a, p)) for p in itertools.product(*Ds)]
    rng_a = dot([fq(ai) for ai in a], D)
    ok_fwd &= srange(rng_a) == (min(vals), max(vals))
    lo, hi = sorted((r(), r()))
    got = contract(D, LinearConstraint([fq(ai) for ai in a], fq(lo), fq(hi)))
    pts = vertices_of_slab(D, a, lo, hi)
    if not pts:
        ok_empty &= got is EMPTY
        n_empty += 1
        continue
    n_nonempty += 1
    want = [(min(p[i] for p in pts), max(p[i] for p in pts)) for i in range(n)]
    ok_bwd &= got is not EMPTY and [srange(x) for x in got] == want
claim("3 dot(a, D) = [min, max] of a·v over the 2ⁿ box vertices (400 exact cases)", ok_fwd)
claim(f"3 contract(D, a·δ ∈ [lo, hi]) is the exact bounding box of the polytope "
      f"({n_nonempty} non-empty cases)", ok_bwd and n_nonempty > 100)
claim(f"3 contract returns EMPTY exactly when the polytope is empty ({n_empty} cases)",
      ok_empty and n_empty > 10)

# --------------------------------------------------------------------------- 4. jam
vlo, hh = sp.symbols("v_lo h", positive=True)
g = sp.symbols("g", nonnegative=True)  # u·q̇ = v_lo + g(t) with g >= 0
progress = sp.integrate(vlo + g, (t, 0, hh))
claim("4 u·q̇ >= V.lo on [0, h] gives progress ∫ u·q̇ >= V.lo·h",
      sp.simplify(progress - vlo * hh - g * hh) == 0)
claim("4 certainly_moving: TRUE iff V.lo > 0, FALSE iff V.hi <= 0, else UNDETERMINED",
      certainly_moving(Interval(fmpq(1, 10**6), 1)) is Truth.TRUE
      and certainly_moving(Interval(0, 1)) is Truth.UNDETERMINED
      and certainly_moving(Interval(-1, 0)) is Truth.FALSE
      and certainly_moving(Interval(-1, 1)) is Truth.UNDETERMINED)
finish()
