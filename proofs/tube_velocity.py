"""The reachable tube's velocity bound, effective task and entering end (pathval/tube/).

Run: python proofs/tube_velocity.py   (exits non-zero if a claim fails; one line per claim)

Conventions (docs/conventions.md, "Mechanics"): B (v − v_c) = w, B = diag(b, b, b_θ),
L² = b_θ/b, |q|²_B = q_x² + q_y² + L² q_θ²; contact normal ν (any length), t̂ = ν rotated −90°,
d = p − r, N = (ν, d × ν), T = (t̂, d × t̂); the velocity of p is v_p = (v_x − ω d_y, v_y + ω d_x).

Claims:
 1. Passive bound (pathval.tube.velocity.passive_box). (a) For a force F at p, the wrench
    about r is (F, d × F) and w·v = F·v_p; so for w = f_n N + f_t T the power is
    f_n (ν·v_p) + f_t (t̂·v_p), which is <= 0 under complementarity and Coulomb friction
    (in a slide σ, f_t = −σμ f_n and σ t̂·v_p >= 0). (b) With u = v − v_c:
    (v − v_c)ᵀ B v = b (|u + v_c/2|²_B − |v_c|²_B/4), so w·v <= 0 iff |u + v_c/2|_B <= |v_c|_B/2;
    the ball's extent is |v_c|_B/2 in x, y and |v_c|_B/(2L) in θ. (c) The slide formula
    f_n = −b n_c/(a − σμβ). (d) An independent exact one-contact solver (break, slide ±,
    stick; every valid mode) on random rational contacts: every valid mode has w·v <= 0, u in
    the exact ball and in passive_box. (e) passive_box is centred at −v_c/2 with half-widths
    whose squares bound the ball's extent; sqrt_upper(x)² >= x, and within 1e-12 relative
    in the float normal range (below it, e.g. x = 1e-330, only the upper bound holds).
 2. Effective box (pathval.tube.effective). (a) q(s) + δ = c(s) ∘ ε with
    ε_xy = R(−c_θ(s))(δ_xy − m_xy), ε_θ = δ_θ − m_θ, m = c_a − q_a = c_b − q_b (symbolic in s);
    (b) |ε_x| <= |cos| |e_x| + |sin| |e_y| (and y); (c) on random exact pieces (rotating ones,
    angles near ±π/2, points) and boxes, at s on a grid plus the angles where |ε_x|, |ε_y|
    peak and the quarter turns, δ on a 3×3×3 grid with corners: ε (30 digits) is within the
    returned gripper bound, the grasp bound is zero; (d) world_box_of_body contains R(θ)ε
    for ε at the bound's corners.
 3. Entering realizations (pathval.tube.propagate's end_E). A realization untouched until
    t_0 + (h − τ) and then moving with δ̇ ∈ F ends at δ0 + τ·mean(δ̇) ∈ δ0 + τF, and
    τ[lo, hi] ⊆ [0, h][lo, hi] for 0 <= τ <= h (by the signs of lo and hi); on the code:
    box_add(D0, box_scale([0, h], F)) is exactly D0 + hull{0, h lo, h hi} and holds exact
    piecewise-constant entering realizations; D0 + h·F alone does not when 0 ∉ F.
"""
import itertools
import math
import os
import random
import sys

import sympy as sp
from flint import fmpq

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from _check import claim, finish, vzero, zero  # noqa: E402

from exactgeo import Interval  # noqa: E402
from pathval.motion.validated import box_add, box_scale  # noqa: E402  (the code's functions)
from pathval.task.loader import load_task  # noqa: E402
from pathval.tube.effective import effective, world_box_of_body  # noqa: E402
from pathval.tube.velocity import passive_box, sqrt_upper  # noqa: E402

R = sp.Rational
rng = random.Random(23)


def rat(q):
    return R(int(q.p), int(q.q))


def fq(x):
    return fmpq(int(x.p), int(x.q))


def inside(x, iv):
    return iv.lo <= x <= iv.hi


# ------------------------------------------------------------------ 1. passive bound
dx, dy, nx, ny, vx, vy, om = sp.symbols("d_x d_y nu_x nu_y v_x v_y omega", real=True)
Fx, Fy, fn, ft, sig, mu = sp.symbols("F_x F_y f_n f_t sigma mu", real=True)
b, bt, L2 = sp.symbols("b b_theta L2", positive=True)
N = sp.Matrix([nx, ny, dx * ny - dy * nx])
T = sp.Matrix([ny, -nx, dx * (-nx) - dy * ny])
v = sp.Matrix([vx, vy, om])
vp = sp.Matrix([vx - om * dy, vy + om * dx])
nu, that = sp.Matrix([nx, ny]), sp.Matrix([ny, -nx])
claim("1a a force F at p: w = (F, d × F) has w·v = F·v_p",
      zero(sp.Matrix([Fx, Fy, dx * Fy - dy * Fx]).dot(v) - sp.Matrix([Fx, Fy]).dot(vp)))
claim("1a N·v = ν·v_p, T·v = t̂·v_p; w = f_n N + f_t T: w·v = (f_n ν + f_t t̂)·v_p",
      zero(N.dot(v) - nu.dot(vp)) and zero(T.dot(v) - that.dot(vp))
      and zero((fn * N + ft * T).dot(v) - (fn * nu + ft * that).dot(vp)))
p_, q_ = sp.symbols("p q", nonnegative=True)  # f_n >= 0, σ t̂·v_p >= 0 (sliding along σ t̂)
pw = (fn * N + ft * T).dot(v).subs(ft, -sig * mu * fn)
claim("1a slide σ (friction f_t = −σμ f_n opposes the sliding velocity σ t̂·v_p >= 0, N·v = 0): "
      "w·v = −μ f_n (σ T·v) <= 0",
      zero(pw - (fn * N.dot(v) - mu * fn * sig * T.dot(v)))
      and (-sp.Symbol("m", nonnegative=True) * p_ * q_).is_nonpositive)
claim("1a stick and break: N·v = T·v = 0 or w = 0 give w·v = 0 (complementarity)",
      zero((fn * N + ft * T).dot(v) - fn * N.dot(v) - ft * T.dot(v)))
vc = sp.Matrix(sp.symbols("c_x c_y c_theta", real=True))
B = sp.diag(b, b, b * L2)
u = v - vc
nB = lambda q: q[0] ** 2 + q[1] ** 2 + L2 * q[2] ** 2  # noqa: E731
claim("1b (v − v_c)ᵀ B v = b (|u + v_c/2|²_B − |v_c|²_B/4), u = v − v_c, b_θ = b L²",
      zero((u.T * B * v)[0] - b * (nB(u + vc / 2) - nB(vc) / 4)))
z = sp.Matrix(sp.symbols("z_x z_y z_theta", real=True))  # z = u + v_c/2
claim("1b the ball's extent: |v_c|²/4 − z_x² >= |v_c|²/4 − |z|²_B >= 0 and "
      "|v_c|²/(4L²) − z_θ² = (|v_c|²/4 − |z|²_B + z_x² + z_y²)/L²",
      zero(nB(z) - z[0] ** 2 - z[1] ** 2 - L2 * z[2] ** 2)
      and zero(nB(vc) / (4 * L2) - z[2] ** 2 - (nB(vc) / 4 - nB(z) + z[0] ** 2 + z[1] ** 2) / L2))
A = sp.diag(1 / b, 1 / b, 1 / bt)
fs = sp.solve(sp.Eq(N.dot(v + A * fn * (N - sig * mu * T)), 0), fn)[0]
a_, beta_ = b * (N.T * A * N)[0], b * (N.T * A * T)[0]
claim("1c slide σ: N·(v_c + B⁻¹ f_n (N − σμT)) = 0 gives f_n = −b n_c/(a − σμβ)",
      zero(fs + b * N.dot(v) / (a_ - sig * mu * beta_)))


def fr(lo, hi, den):
    return fmpq(rng.randint(lo * den, hi * den), den)


def dot(a, c):
    return sum((x * y for x, y in zip(a, c)), fmpq(0))


def solve_contact(d, n, m, vcq, bq, btq):
    """Every valid mode of one contact: [(name, w, v)], exact (independent of pathval)."""
    Nq = (n[0], n[1], d[0] * n[1] - d[1] * n[0])
    t = (n[1], -n[0])
    Tq = (t[0], t[1], d[0] * t[1] - d[1] * t[0])
    Ainv = lambda w: (w[0] / bq, w[1] / bq, w[2] / btq)  # noqa: E731
    comb = lambda f1, f2: tuple(f1 * x + f2 * y for x, y in zip(Nq, Tq))  # noqa: E731
    n_c, t_c = dot(Nq, vcq), dot(Tq, vcq)
    out = []
    if n_c >= 0:
        out.append(("break", (fmpq(0),) * 3, vcq))
    for s_ in (1, -1):
        W = tuple(x - s_ * m * y for x, y in zip(Nq, Tq))
        den = dot(Nq, Ainv(W))
        if den == 0:
            continue
        f = -n_c / den
        w = tuple(f * x for x in W)
        vq = tuple(c + x for c, x in zip(vcq, Ainv(w)))
        assert dot(Nq, vq) == 0
        if f >= 0 and s_ * dot(Tq, vq) >= 0:
            out.append(("slide%+d" % s_, w, vq))
    g11, g12, g22 = dot(Nq, Ainv(Nq)), dot(Nq, Ainv(Tq)), dot(Tq, Ainv(Tq))
    det = g11 * g22 - g12 * g12
    f_n = (-n_c * g22 + t_c * g12) / det
    f_t = (-t_c * g11 + n_c * g12) / det
    w = comb(f_n, f_t)
    vq = tuple(c + x for c, x in zip(vcq, Ainv(w)))
    assert dot(Nq, vq) == 0 and dot(Tq, vq) == 0
    if f_n >= 0 and abs(f_t) <= m * f_n:
        out.append(("stick", w, vq))
    return out


ok_pow, ok_ball, ok_box, ok_pen, n_modes, n_none, kinds = True, True, True, True, 0, 0, set()
for _ in range(1500):
    bq = fr(1, 20, 4)
    btq = bq * rng.choice([fmpq(1, 100), fmpq(1, 3), fmpq(1), fmpq(7), fmpq(400)])
    d = (fr(-6, 6, 8), fr(-6, 6, 8))
    n = (fr(-2, 2, 5), fr(-2, 2, 5))
    if n == (0, 0):
        continue
    m = rng.choice([fmpq(0), fr(0, 1, 10), fr(0, 3, 4)])
    vcq = tuple(rng.choice([fmpq(0), fr(-3, 3, 16)]) for _ in range(3))
    modes = solve_contact(d, n, m, vcq, bq, btq)
    n_none += not modes
    box = passive_box(vcq, bq, btq)
    for name, w, vq in modes:
        kinds.add(name)
        n_modes += 1
        uq = tuple(x - c for x, c in zip(vq, vcq))
        ok_pow &= dot(w, vq) <= 0
        ok_pen &= dot((n[0], n[1], d[0] * n[1] - d[1] * n[0]), vq) >= 0
        zq = [x + c / 2 for x, c in zip(uq, vcq)]
        L2q = btq / bq
        ok_ball &= (zq[0] ** 2 + zq[1] ** 2 + L2q * zq[2] ** 2
                    <= (vcq[0] ** 2 + vcq[1] ** 2 + L2q * vcq[2] ** 2) / 4)
        ok_box &= all(inside(x, iv) for x, iv in zip(uq, box))
claim(f"1d the exact solver found {n_modes} valid modes of all kinds {sorted(kinds)} "
      f"({n_none} samples with no valid mode)", kinds == {"break", "slide+1", "slide-1", "stick"}
      and n_modes > 1000)
claim("1d every valid mode: w·v <= 0 and N·v >= 0 (exact)", ok_pow and ok_pen)
claim("1d every valid mode: u = v − v_c in the exact ball |u + v_c/2|_B <= |v_c|_B/2", ok_ball)
claim("1d every valid mode: u in passive_box(v_c, b, b_θ)", ok_box)

ok_ext, ok_tight, ok_sq = True, True, True
for k in range(600):
    bq = fr(1, 20, 4)
    L2q = rng.choice([fmpq(1, 10**6), fmpq(1, 100), fmpq(1), fmpq(400), fmpq(10**6)])
    scale = fmpq(10) ** rng.randint(-30, 30)
    vcq = tuple(rng.choice([fmpq(0), fr(-3, 3, 16) * scale]) for _ in range(3))
    box = passive_box(vcq, bq, bq * L2q)
    nv = vcq[0] ** 2 + vcq[1] ** 2 + L2q * vcq[2] ** 2
    hw = [(iv.hi - iv.lo) / 2 for iv in box]
    ok_ext &= all((iv.lo + iv.hi) / 2 == -c / 2 for iv, c in zip(box, vcq))
    ok_ext &= (min(hw) >= 0 and hw[0] == hw[1] and hw[0] ** 2 >= nv / 4
               and hw[2] ** 2 >= nv / (4 * L2q))
    ok_tight &= hw[0] ** 2 <= nv / 4 * (1 + fmpq(1, 10**11))
    x = fmpq(rng.randint(1, 10**6), rng.randint(1, 10**6)) * fmpq(10) ** rng.randint(-300, 300)
    r = sqrt_upper(x)
    ok_sq &= r * r >= x and r * r <= x * (1 + fmpq(1, 10**11))
claim("1e passive_box: centre −v_c/2, half-widths h_xy² >= |v_c|²_B/4, h_θ² >= |v_c|²_B/(4L²) "
      "(600 commands, |v_c| from 1e-30 to 1e30, L² from 1e-6 to 1e6)", ok_ext)
claim("1e passive_box is tight: h_xy² <= (1 + 1e-11)|v_c|²_B/4", ok_tight)
claim("1e sqrt_upper(x)² >= x, within 1e-11 relative (600 x from 1e-306 to 1e306)", ok_sq)
# Below the float range sqrt_upper stays an upper bound but not within 1e-12: the guess
# starts from the 1e-300 floor, or doubles up from it (x > ~1.8e308 overflows float(x)).
claim("1e sqrt_upper(x)² >= x for x = 1e-330, 1e-700 (an upper bound, loose there)",
      all(sqrt_upper(x) ** 2 >= x for x in (fmpq(1, 10**330), fmpq(1, 10**700))))

# ---------------------------------------------------------------- 2. effective box
s = sp.Symbol("s", real=True)
th, ex, ey = sp.symbols("theta e_x e_y", real=True)
qa_ = sp.Matrix(sp.symbols("a_x a_y a_theta", real=True))
qb_ = sp.Matrix(sp.symbols("b_x b_y b_theta", real=True))
m_ = sp.Matrix(sp.symbols("m_x m_y m_theta", real=True))
de = sp.Matrix(sp.symbols("delta_x delta_y delta_theta", real=True))
c_ = (1 - s) * (qa_ + m_) + s * (qb_ + m_)


def Rot(a):
    return sp.Matrix([[sp.cos(a), -sp.sin(a)], [sp.sin(a), sp.cos(a)]])


Cc, Ss = sp.symbols("cos_c sin_c", real=True)  # cos, sin of c_θ(s): Cc² + Ss² = 1
Rc, Rmc = sp.Matrix([[Cc, -Ss], [Ss, Cc]]), sp.Matrix([[Cc, Ss], [-Ss, Cc]])
eps_xy = Rmc * (de[:2, 0] - m_[:2, 0])
comp = sp.Matrix([*(c_[:2, 0] + Rc * eps_xy), c_[2] + de[2] - m_[2]])
claim("2a q(s) + δ = c(s) ∘ ε, ε_xy = R(−c_θ)(δ_xy − m_xy), ε_θ = δ_θ − m_θ (c = q + m; "
      "R(−φ) = R(φ)ᵀ, cos² + sin² = 1)",
      vzero(sp.expand(sp.expand(comp - ((1 - s) * qa_ + s * qb_ + de)).subs(Ss**2, 1 - Cc**2)))
      and Rot(-th).T == Rot(th) and zero(sp.trigsimp(sp.cos(th) ** 2 + sp.sin(th) ** 2 - 1)))
cs, sn, X, Y = sp.symbols("C S X Y", nonnegative=True)
exx = sp.cos(th) * ex + sp.sin(th) * ey
eyy = -sp.sin(th) * ex + sp.cos(th) * ey
e_sub = {ex: de[0] - m_[0], ey: de[1] - m_[1]}
claim("2b ε_x = cos θ e_x + sin θ e_y, ε_y = −sin θ e_x + cos θ e_y (e = δ − m)",
      vzero(eps_xy.subs({Cc: sp.cos(th), Ss: sp.sin(th)}) - sp.Matrix([exx, eyy]).subs(e_sub)))
claim("2b (|c| X + |s| Y)² − (c x + s y)² = 2(|cs xy| − cs xy) >= 0 for |x| = X, |y| = Y "
      "(all sign cases)", all(
          zero((cs * X + sn * Y) ** 2 - (i * cs * j * X + k * sn * l * Y) ** 2
               - 2 * (cs * sn * X * Y - i * j * k * l * cs * sn * X * Y))
          and (cs * sn * X * Y * (1 - i * j * k * l)).is_nonnegative
          for i, j, k, l in itertools.product((1, -1), repeat=4)))

task = load_task(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                              "examples", "peg_along_wall.toml"))
D30 = 30
PI = sp.pi.evalf(40)
TOL = sp.Float("1e-25", D30)


def approx(qv):
    return sp.Float(sp.Rational(qv), D30) if not isinstance(qv, fmpq) else sp.Float(rat(qv), D30)


def theta_pieces():
    near = [R(157079632679, 10**11), R(-15707963268, 10**10), R(3, 2), R(-8, 5), R(0), R(1, 1000)]
    a = rng.choice(near) + R(rng.randint(-50, 50), 10**4)
    kind = rng.choice(["point", "short", "cross", "wide"])
    if kind == "point":
        return a, None
    if kind == "short":
        return a, a + R(rng.randint(-20, 20), 10**4)
    if kind == "cross":
        return a, -a + R(rng.randint(-3, 3), 100)
    return a, a + rng.choice([-1, 1]) * R(rng.randint(20, 70), 10)


ok_eff, ok_grasp, ok_shift, ok_whole, n_pts = True, True, True, True, 0
worst = sp.Float(10, D30)
for k in range(80):
    ta, tb = theta_pieces()
    qa = (R(rng.randint(-50, 50), 7), R(rng.randint(-50, 50), 7), ta)
    qb = None if tb is None else (qa[0] + R(rng.randint(-90, 90), 9),
                                  qa[1] + R(rng.randint(-9, 9), 9), tb)
    box = []
    for _ in range(3):
        lo = fmpq(rng.randint(-400, 400), rng.choice([1000, 997, 10**5]))
        wid = rng.choice([fmpq(0), fmpq(rng.randint(0, 500), 1000), fmpq(1, 10**6)])
        box.append(Interval(lo, lo + wid))
    eff, ca, cb = effective(task, tuple(box), [fq(z) for z in qa],
                            None if qb is None else [fq(z) for z in qb])
    qbb = qa if qb is None else qb
    m = [rat(ca[i]) - qa[i] for i in range(3)]
    ok_shift &= all(rat(cb[i]) - qbb[i] == m[i] for i in range(3))
    gb = eff.uncertainty.gripper
    bx, by, bth = rat(gb.x), rat(gb.y), rat(gb.theta)
    ok_grasp &= eff.uncertainty.object_in_gripper.is_zero
    t0c, t1c = rat(ca[2]), rat(cb[2])
    # the whole piece: max |cos|, |sin| over [θa, θb] (ends and the quarter turns inside)
    wr = [max(abs(rat(iv.lo) - mi), abs(rat(iv.hi) - mi)) for iv, mi in zip(box, m)]
    lo_t, hi_t = sorted((t0c, t1c))
    ths = [lo_t, hi_t] + [j * sp.pi / 2 for j in range(-12, 13) if lo_t <= j * sp.pi / 2 <= hi_t]
    Cm = max(abs(sp.cos(t_).evalf(D30)) for t_ in ths)
    Sm = max(abs(sp.sin(t_).evalf(D30)) for t_ in ths)
    ok_whole &= (bx - (Cm * wr[0] + Sm * wr[1]) >= 0 and by - (Sm * wr[0] + Cm * wr[1]) >= 0
                 and bth >= wr[2])
    svals = {R(0), R(1, 4), R(1, 2), R(3, 4), R(1)}
    grid = [sorted({rat(iv.lo), (rat(iv.lo) + rat(iv.hi)) / 2, rat(iv.hi)}) for iv in box]
    if t1c != t0c:  # the angles where |cos|, |sin| or |ε_x|, |ε_y| of a corner peak
        targets = [k_ * PI / 2 for k_ in range(-8, 9)]
        for cx, cy in itertools.product(grid[0], grid[1]):
            e0, e1 = float(cx - m[0]), float(cy - m[1])
            targets += [sp.Float(math.atan2(e1, e0), D30), sp.Float(math.atan2(-e0, e1), D30)]
        for tg in targets:
            for kk in range(-3, 4):
                sv = (tg + kk * PI - approx(t0c)) / approx(t1c - t0c)
                if 0 <= sv <= 1:
                    svals.add(sp.nsimplify(sv, rational=True, tolerance=1e-20))
    for sv in svals:
        cth = (1 - sv) * t0c + sv * t1c
        co, si = sp.cos(cth).evalf(D30), sp.sin(cth).evalf(D30)
        for dxv, dyv, dtv in itertools.product(*grid):
            e0, e1 = dxv - m[0], dyv - m[1]
            epx = abs(co * e0 + si * e1)
            epy = abs(-si * e0 + co * e1)
            if e0 == 0 and e1 == 0:
                ok_eff &= bx >= 0 and by >= 0  # ε_xy = 0 exactly
            else:
                worst = min(worst, bx - epx, by - epy)
                ok_eff &= bx - epx > TOL and by - epy > TOL
            ok_eff &= abs(dtv - m[2]) <= bth
            n_pts += 1
claim("2c the shifted ends differ from q_a, q_b by one offset m (c(s) = q(s) + m)", ok_shift)
claim(f"2c ε within the effective task's gripper bound at {n_pts} (piece, s, δ) points "
      f"(80 random pieces; least margin {sp.N(worst, 3)})", ok_eff and n_pts > 10000)
claim("2c the bound covers the whole piece: x >= C w_x + S w_y, y >= S w_x + C w_y, θ >= w_θ "
      "(C, S = max |cos|, |sin| over [θ_a, θ_b]; w the half-widths about c)", ok_whole)
claim("2c the effective task's object_in_gripper bound is zero", ok_grasp)

ok_wb, n_wb = True, 0
for thv in [R(0), R(1, 2), R(157079632679, 10**11), R(-157079632679, 10**11), R(3, 2),
            R(314159265359, 10**11), R(-2), R(5), R(1, 10**9)] + [R(rng.randint(-700, 700), 100)
                                                                for _ in range(30)]:
    bound = [fmpq(rng.randint(0, 100), 1000) for _ in range(3)]
    wb = world_box_of_body(bound, fq(thv))
    co, si = sp.cos(thv).evalf(D30), sp.sin(thv).evalf(D30)
    for ix, iy, it in itertools.product((-1, 1), repeat=3):
        e0, e1, e2 = ix * rat(bound[0]), iy * rat(bound[1]), it * rat(bound[2])
        wx, wy = co * e0 - si * e1, si * e0 + co * e1
        ok_wb &= ((rat(wb[0].hi) - abs(wx) > TOL or e0 == e1 == 0)
                  and (rat(wb[1].hi) - abs(wy) > TOL or e0 == e1 == 0)
                  and wb[0].lo == -wb[0].hi and wb[1].lo == -wb[1].hi and inside(e2, wb[2])
                  and wb[2].lo == -wb[2].hi)
        n_wb += 1
claim(f"2d world_box_of_body contains R(θ)ε for ε at the bound's corners ({n_wb} cases, "
      "θ near 0, ±π/2, π)", ok_wb)

# ----------------------------------------------------------- 3. entering realizations
tau, h, lo, hi, pp, qq = sp.symbols("tau h lo hi p q", nonnegative=True)
# lo >= 0: τ·lo >= 0 = min(0, h lo) ; lo = −p < 0: τ·lo − h·lo = p (h − τ) = p q >= 0 (τ = h − q)
# hi >= 0: max(0, h hi) − τ hi = (h − τ) hi = q hi >= 0 ; hi = −p < 0: 0 − τ·hi = τ p >= 0
cases = [(tau * lo, "τ lo − 0"), (((h - qq) * (-pp)) - h * (-pp), "τ lo − h lo"),
         (h * hi - (h - qq) * hi, "h hi − τ hi"), (0 - tau * (-pp), "0 − τ hi")]
claim("3 τ[lo, hi] ⊆ hull{0, h lo, h hi} = [0, h][lo, hi] for 0 <= τ <= h (4 sign cases: "
      + ", ".join(nm + " >= 0" for _, nm in cases) + ")",
      all(sp.expand(e).is_nonnegative for e, _ in cases))
ok3a, ok3b, n3 = True, True, 0
for _ in range(300):
    D0 = tuple(Interval(*sorted((fr(-4, 4, 7), fr(-4, 4, 7)))) for _ in range(3))
    F = []
    for _ in range(3):
        kind = rng.choice(["pos", "neg", "mixed", "point"])
        a_lo = fr(1, 5, 9) if kind == "pos" else fr(-5, -1, 9) if kind == "neg" else fr(-5, 0, 9)
        a_hi = a_lo if kind == "point" else a_lo + fr(0, 3, 9) if kind != "mixed" else fr(0, 5, 9)
        F.append(Interval(*sorted((a_lo, a_hi))))
    F = tuple(F)
    hq = fr(1, 40, 16)
    end = box_add(D0, box_scale(Interval(0, hq), F))
    ok3a &= all(e.lo == d.lo + min(0, hq * f.lo, hq * f.hi)
                and e.hi == d.hi + max(0, hq * f.lo, hq * f.hi) for e, d, f in zip(end, D0, F))
    for _ in range(6):  # exact piecewise-constant entering realization
        d0 = tuple(rng.choice([x.lo, x.hi, (x.lo + x.hi) / 2]) for x in D0)
        enter = rng.choice([fmpq(0), hq, hq * fr(0, 1, 13)])  # time of the first contact
        cuts = sorted({enter, hq} | {enter + (hq - enter) * fr(0, 1, 11) for _ in range(3)})
        dlt = list(d0)
        for t_a, t_b in zip(cuts, cuts[1:]):
            vel = [rng.choice([f.lo, f.hi, f.lo + (f.hi - f.lo) * fr(0, 1, 5)]) for f in F]
            dlt = [x + (t_b - t_a) * vv for x, vv in zip(dlt, vel)]
        ok3b &= all(inside(x, e) for x, e in zip(dlt, end))
        n3 += 1
claim("3 box_add(D0, box_scale([0, h], F)) = D0 + hull{0, h lo, h hi} exactly (300 cases, "
      "F > 0, < 0, ∋ 0, points)", ok3a)
claim(f"3 every exact entering realization (untouched, then δ̇ ∈ F piecewise constant) ends "
      f"in it ({n3} realizations)", ok3b)
Fp, D0p = (Interval(1, 2),) * 3, (Interval(0),) * 3
late = box_add(D0p, box_scale(Interval(1), Fp))
enter_any = box_add(D0p, box_scale(Interval(0, 1), Fp))
claim("3 [0, h] is needed: with F = [1, 2], h = 1, a realization entering at the end stays at "
      "δ0 = 0, outside D0 + h·F = [1, 2]", not inside(fmpq(0), late[0])
      and inside(fmpq(0), enter_any[0]))

finish()
