"""The reachable tube (pathval/tube/): velocity bound, effective task, entering end, face lifting.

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
 2. Effective box (pathval.tube.effective), body-frame deviations: the actual configuration
    of a body deviation δ on the nominal q(s) = (p(s), θ(s)) is (p(s) + R(θ(s)) δ_xy,
    θ(s) + δ_θ); effective returns c_a = q_a + (M_a, m_θ), c_b = q_b + (M_b, m_θ), M_a, M_b
    rational approximations of R(θ_a) m_xy, R(θ_b) m_xy (m the rounded box centre).
    (a) (symbolic in s, modulo cos² + sin² = 1) with c(s) = (1 − s) c_a + s c_b, the actual
    configuration is c(s) ∘ ε for ε_xy = R(−c_θ(s))(actual_xy − c_xy(s)), ε_θ = δ_θ − m_θ,
    and ε_xy = R(−m_θ)(δ_xy − m_xy) + R(−c_θ(s))(R(θ(s)) m_xy − M(s)); (b) the pieces of the
    bound: |cos φ e_x + sin φ e_y| <= |e_x| + |sin φ||e_y|, a turned vector's component is at
    most its length, |sin m_θ| <= |m_θ|, the chord |R(θ(s)) m − L(s)| <= |m|Δ²/8 (Green's
    function of the linear interpolation, sympy), and hx, hy exceed the resulting bound;
    (c) on 100 random exact pieces (points, θ = 0, short ones across quarter turns, crossing
    0, wide turns) and body boxes (widths 0 to 0.5, points), at s on a 1/16 grid plus where
    θ(s) or c_θ(s) is a multiple of π/4, δ on the 3×3×3 grid of corners and midpoints: ε
    (30 digits, mpmath, tolerance 1e-25) is within the returned gripper bound and ε_θ
    exactly; one angular offset, one body xy offset at both ends; exact at θ_a = θ_b = 0
    (c − q = m, no rounding or chord term); the grasp bound is zero; (d) world_box_of_body
    contains R(θ)ε for ε at the bound's corners; (e) rotate_box(box, lo, hi) contains
    (R(θ)(x, y), t) for the box's corners, edge midpoints and centre at θ on a grid of
    [lo, hi], its quarter turns and the components' peaks; the identity at θ = 0; tight at
    one angle; (f) rotate_point: |M − R(θ)p| <= err, exact at θ = 0 and p = 0, err small.
 3. Entering realizations (pathval.tube.propagate's end_E). A realization untouched until
    t_0 + (h − τ) and then moving with δ̇ ∈ F ends at δ0 + τ·mean(δ̇) ∈ δ0 + τF, and
    τ[lo, hi] ⊆ [0, h][lo, hi] for 0 <= τ <= h (by the signs of lo and hi); on the code:
    box_add(D0, box_scale([0, h], F)) is exactly D0 + hull{0, h lo, h hi} and holds exact
    piecewise-constant entering realizations; D0 + h·F alone does not when 0 ∉ F.
 4. Face lifting (pathval.tube.propagate._lift_faces). For x with velocity <= m on {x >= c}
    (any bounded velocity below), c = hi0 − d, d >= 0, every trajectory from x0 <= hi0 has
    x(h) <= max(c, hi0 + m h) (sympy: the last time t* at c gives c + m(h − t*) <= hi0 + m h;
    for m <= 0 nothing rises above c); at rest until an entry time: max(c, hi0 + max(m, 0) h);
    the argument needs c <= hi0. Exact piecewise-constant trajectories (stepping exactly to
    c; random, always-up, always-down; m > 0, = 0, < 0) obey both. On the code: _lift_faces
    with velocity_enclosure replaced by an exact velocity field's hull over the slab, against
    the field's exact trajectories from C and entering (upper and lower faces, each
    coordinate): every trajectory ends in its lifted end box, when c_u <= hi0 and c_l >= lo0
    for each start box, and for every C and entering box (FAILS: c is taken from the hull
    of C and the entering box, hi0 from each one; a box whose face lies beyond c, e.g.
    C = [0, 1/2] with enter = [0, 1], gets the bound max(c, hi0 + m h), which a trajectory
    rising fast to c and then at m exceeds; max(c, max(hi0, c) + m h) holds).
"""
import itertools
import os
import random
import sys

import mpmath
import sympy as sp
from flint import fmpq

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from _check import claim, finish, vzero, zero  # noqa: E402

from exactgeo import Interval  # noqa: E402
from pathval.motion.validated import box_add, box_scale  # noqa: E402  (the code's functions)
from pathval.task.loader import load_task  # noqa: E402
from pathval.tube.effective import (effective, rotate_box, rotate_point, round_up,  # noqa: E402
                                    world_box_of_body)
from pathval.tube.velocity import box_hull, passive_box, sqrt_upper  # noqa: E402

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
Ct, St, Cm, Sm = sp.symbols("cos_t sin_t cos_m sin_m", real=True)  # of θ(s) and of m_θ
TRIG = [St**2 + Ct**2 - 1, Sm**2 + Cm**2 - 1]


def trig_zero(e):
    """Is e zero modulo cos² + sin² = 1 (of θ(s) and of m_θ)?"""
    return sp.reduced(sp.expand(e), TRIG, St, Sm, Ct, Cm)[1] == 0


def Rcs(c, sn):
    return sp.Matrix([[c, -sn], [sn, c]])


def Rot(a):
    return Rcs(sp.cos(a), sp.sin(a))


pa_ = sp.Matrix(sp.symbols("a_x a_y", real=True))
pb_ = sp.Matrix(sp.symbols("b_x b_y", real=True))
Ma_ = sp.Matrix(sp.symbols("M_ax M_ay", real=True))  # R(θ_a) m_xy, rounded
Mb_ = sp.Matrix(sp.symbols("M_bx M_by", real=True))
m_ = sp.Matrix(sp.symbols("m_x m_y", real=True))
de = sp.Matrix(sp.symbols("delta_x delta_y", real=True))
ta_, tb_, mt_, dt_ = sp.symbols("theta_a theta_b m_theta delta_theta", real=True)
Rt, Rmm = Rcs(Ct, St), Rcs(Cm, Sm)
Rc = Rt * Rmm  # R(c_θ(s)) = R(θ(s) + m_θ)
p_s, M_s = (1 - s) * pa_ + s * pb_, (1 - s) * Ma_ + s * Mb_
c_xy = p_s + M_s  # (1 − s) c_a + s c_b with c_a = q_a + M_a, c_b = q_b + M_b
c_th = (1 - s) * (ta_ + mt_) + s * (tb_ + mt_)
act = p_s + Rt * de  # the actual configuration of the body deviation δ
eps_xy = Rc.T * (act - c_xy)
claim("2a c(s) ∘ ε = (p(s) + R(θ(s)) δ_xy, θ(s) + δ_θ) for ε_xy = R(−c_θ(s))(actual_xy − c_xy(s)), "
      "ε_θ = δ_θ − m_θ (c = (1 − s) c_a + s c_b, c_a = q_a + (M_a, m_θ), c_b = q_b + (M_b, m_θ); "
      "R(c_θ) = R(θ) R(m_θ), cos² + sin² = 1)",
      all(trig_zero(e) for e in (c_xy + Rc * eps_xy - act))
      and zero(c_th + (dt_ - mt_) - ((1 - s) * ta_ + s * tb_ + dt_))
      and zero(sp.expand_trig(Rot(ta_ + mt_) - Rot(ta_) * Rot(mt_)).norm() ** 2))
claim("2a ε_xy = R(−m_θ)(δ_xy − m_xy) + R(−c_θ(s))(R(θ(s)) m_xy − M(s)), "
      "M(s) = (1 − s) M_a + s M_b (the body-frame deviation about m, plus the world offset's "
      "error turned)",
      all(trig_zero(e) for e in eps_xy - (Rmm.T * (de - m_) + Rc.T * (Rt * m_ - M_s))))
cs, sn, X, Y, u_ = sp.symbols("C S X Y u", nonnegative=True)
claim("2b |cos φ e_x + sin φ e_y| <= |e_x| + |sin φ| |e_y|: (|c| X + |s| Y)² − (c x + s y)² = "
      "2(|cs xy| − cs xy) >= 0 for |x| = X, |y| = Y (all sign cases), and (X + S Y) − (C X + S Y) "
      "= (1 − C) X >= 0", all(
          zero((cs * X + sn * Y) ** 2 - (i * cs * j * X + k * sn * l * Y) ** 2
               - 2 * (cs * sn * X * Y - i * j * k * l * cs * sn * X * Y))
          and (cs * sn * X * Y * (1 - i * j * k * l)).is_nonnegative
          for i, j, k, l in itertools.product((1, -1), repeat=4))
      and sp.expand((X + sn * Y) - ((1 - u_) * X + sn * Y)).is_nonnegative)
rx, ry = sp.symbols("r_x r_y", real=True)
claim("2b a turned vector's component is at most its length: |r|² − (cos r_x + sin r_y)² = "
      "(sin r_x − cos r_y)² (cos² + sin² = 1); |sin m_θ| <= |m_θ| (m − sin m is 0 at 0, its "
      "derivative 1 − cos m >= 0)",
      trig_zero(rx**2 + ry**2 - (Ct * rx + St * ry) ** 2 - (St * rx - Ct * ry) ** 2)
      and (mt_ - sp.sin(mt_)).subs(mt_, 0) == 0
      and zero(sp.diff(mt_ - sp.sin(mt_), mt_) - (1 - sp.cos(mt_))))
tt, aa = sp.symbols("t alpha", real=True)
Dl = sp.Symbol("Delta", real=True, nonzero=True)
mx_, my_ = m_
f_arc = lambda u: Rot(aa + u * Dl) * m_  # noqa: E731  the world offset along the turn
g_ch = f_arc(s) - ((1 - s) * f_arc(0) + s * f_arc(1))
fpp = sp.diff(f_arc(tt), tt, 2)
green = [sp.integrate(sp.expand(tt * (1 - s) * e), (tt, 0, s))
         + sp.integrate(sp.expand(s * (1 - tt) * e), (tt, s, 1)) for e in fpp]
G_int = sp.integrate(tt * (1 - s), (tt, 0, s)) + sp.integrate(s * (1 - tt), (tt, s, 1))
claim("2b the chord of the turning offset: f(s) = R(θ_a + sΔ) m has f'' = −Δ² f, |f| = |m|; "
      "f(s) − [(1 − s) f(0) + s f(1)] = −∫ G(s, t) f''(t) dt with G = min(s,t)(1 − max(s,t)) >= 0, "
      "∫ G dt = s(1 − s)/2 <= 1/8: |R(θ(s)) m − L(s)| <= |m| Δ²/8 <= (|m_x| + |m_y|) Δ²/8",
      vzero(fpp + Dl**2 * f_arc(tt))
      and zero(sp.expand_trig((f_arc(tt).T * f_arc(tt))[0] - mx_**2 - my_**2))
      and all(zero(sp.expand_trig(sp.expand(g + gr))) for g, gr in zip(g_ch, green))
      and zero(G_int - s * (1 - s) / 2) and zero(sp.Rational(1, 8) - s * (1 - s) / 2
                                                 - (s - sp.Rational(1, 2)) ** 2 / 2)
      and zero((sp.Abs(mx_) + sp.Abs(my_)) ** 2 - mx_**2 - my_**2 - 2 * sp.Abs(mx_ * my_)))
wx_, wy_, rho_, sm_ = sp.symbols("w_x w_y rho sm", nonnegative=True)
hx_, hy_ = wx_ + rho_ + sm_ * (wy_ + rho_), sm_ * (wx_ + rho_) + wy_ + rho_
claim("2b so |ε_x| <= w_x + |m_θ| w_y + ρ, |ε_y| <= |m_θ| w_x + w_y + ρ, |ε_θ| <= w_θ (w the "
      "half-widths about m, ρ = max(err_a, err_b) + |m|Δ²/8 as |L(s) − M(s)| <= (1 − s) err_a + "
      "s err_b); effective's hx = w_x + ρ + |m_θ|(w_y + ρ), hy = |m_θ|(w_x + ρ) + w_y + ρ exceed "
      "them by |m_θ| ρ >= 0",
      sp.expand(hx_ - (wx_ + sm_ * wy_ + rho_)).is_nonnegative
      and sp.expand(hy_ - (sm_ * wx_ + wy_ + rho_)).is_nonnegative)

task = load_task(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                              "examples", "peg_along_wall.toml"))
mpmath.mp.dps = 30  # the numeric checks: 30 significant digits (mpmath, sympy's engine)
TOL = mpmath.mpf("1e-25")
PI = mpmath.pi


def mq(x):
    """An exact rational (sympy or fmpq) as a 30-digit number."""
    x = rat(x) if isinstance(x, fmpq) else R(x)
    return mpmath.mpf(int(x.p)) / int(x.q)


def to_rat(x):  # a 30-digit number as a nearby exact rational (the s of a target angle)
    return R(mpmath.nstr(x, 25, min_fixed=-30, max_fixed=30))


def theta_pieces():
    near = [R(157079632679, 10**11), R(-15707963268, 10**10), R(3, 2), R(-8, 5), R(0), R(1, 1000),
            R(314159265359, 10**11)]
    a = rng.choice(near) + R(rng.randint(-50, 50), 10**4)
    kind = rng.choice(["point", "short", "cross", "wide", "zero"])
    if kind == "zero":
        return R(0), rng.choice([None, R(0)])
    if kind == "point":
        return a, None
    if kind == "short":  # near ±π/2, π: crosses the quarter turn
        return a, a + R(rng.randint(-20, 20), 10**4)
    if kind == "cross":
        return a, -a + R(rng.randint(-3, 3), 100)
    return a, a + rng.choice([-1, 1]) * R(rng.randint(20, 70), 10)


def rand_box():
    box = []
    for _ in range(3):
        lo = fmpq(rng.randint(-400, 400), rng.choice([1000, 997, 10**5]))
        wid = rng.choice([fmpq(0), fmpq(rng.randint(0, 500), 1000), fmpq(1, 10**6)])
        box.append(Interval(lo, lo + wid))
    if rng.random() < 0.1:
        box = [Interval(b.lo) for b in box]  # a point: zero width everywhere
    return tuple(box)


ok_eff, ok_th, ok_grasp, ok_off, ok_zero, n_pts, n_zero, kinds_seen = (True, True, True, True,
                                                                      True, 0, 0, set())
worst, ratio = mpmath.mpf(10), mpmath.mpf(0)
for k in range(100):
    ta, tb = theta_pieces()
    qa = (R(rng.randint(-50, 50), 7), R(rng.randint(-50, 50), 7), ta)
    qb = None if tb is None else (qa[0] + R(rng.randint(-90, 90), 9),
                                  qa[1] + R(rng.randint(-9, 9), 9), tb)
    box = rand_box()
    eff, ca, cb = effective(task, box, [fq(z) for z in qa],
                            None if qb is None else [fq(z) for z in qb])
    qbb = qa if qb is None else qb
    ca, cb = [rat(z) for z in ca], [rat(z) for z in cb]
    gb = eff.uncertainty.gripper
    bx, by, bth = rat(gb.x), rat(gb.y), rat(gb.theta)
    ok_grasp &= eff.uncertainty.object_in_gripper.is_zero
    blo, bhi = [rat(iv.lo) for iv in box], [rat(iv.hi) for iv in box]
    # one angular offset m_θ in the box; the xy offsets are one body offset turned to the world
    mth = ca[2] - qa[2]
    ok_off &= cb[2] - qbb[2] == mth and blo[2] <= mth <= bhi[2]
    # (up to rotate_point's grid, 2^-20 of the half-width rounded up: within width/2^19)
    g_off = mq(max(bhi[0] - blo[0], bhi[1] - blo[1])) / 2**19 + TOL
    for c_, q_ in ((ca, qa), (cb, qbb)):
        co, si = mpmath.cos(mq(q_[2])), mpmath.sin(mq(q_[2]))
        ox, oy = mq(c_[0] - q_[0]), mq(c_[1] - q_[1])
        bxy = (co * ox + si * oy, -si * ox + co * oy)
        ok_off &= all(mq(blo[j]) - g_off <= bxy[j] <= mq(bhi[j]) + g_off for j in range(2))
    if qa[2] == 0 and qbb[2] == 0:  # exact: the offset is m itself, no rounding/chord term
        n_zero += 1
        off = [ca[j] - qa[j] for j in range(3)]
        wr = [max(off[j] - blo[j], bhi[j] - off[j]) for j in range(3)]
        smq = fq(min(abs(off[2]), 1))
        ok_zero &= (all(cb[j] - qbb[j] == off[j] and blo[j] <= off[j] <= bhi[j] for j in range(3))
                    and gb.x == round_up(fq(wr[0]) + smq * fq(wr[1]))
                    and gb.y == round_up(smq * fq(wr[0]) + fq(wr[1]))
                    and gb.theta == round_up(fq(wr[2])))
    kinds_seen.add("point" if qb is None else "zero" if qa[2] == qb[2] == 0 else
                   "translating" if qa[2] == qb[2] else "turning")
    # s: a grid, and where θ(s) or c_θ(s) is a multiple of π/4 (the components' peaks)
    svals = {R(j, 16) for j in range(17)}
    dth = qbb[2] - qa[2]
    if dth != 0:
        for j in range(-16, 17):
            for t0 in (qa[2], ca[2]):
                sv = (j * PI / 4 - mq(t0)) / mq(dth)
                if 0 <= sv <= 1:
                    svals.add(min(R(1), max(R(0), to_rat(sv))))
    grid = [sorted({blo[j], (blo[j] + bhi[j]) / 2, bhi[j]}) for j in range(3)]
    for sv in sorted(svals):
        th_s = qa[2] + sv * dth
        p_sx, p_sy = qa[0] + sv * (qbb[0] - qa[0]), qa[1] + sv * (qbb[1] - qa[1])
        c_s = [(1 - sv) * ca[j] + sv * cb[j] for j in range(3)]
        ct, st = mpmath.cos(mq(th_s)), mpmath.sin(mq(th_s))
        cc, sc = mpmath.cos(mq(c_s[2])), mpmath.sin(mq(c_s[2]))
        bxm, bym = mq(bx), mq(by)
        for dxv, dyv, dtv in itertools.product(*grid):
            ddx, ddy = mq(dxv), mq(dyv)
            ax = mq(p_sx - c_s[0]) + ct * ddx - st * ddy  # actual_xy − c_xy(s)
            ay = mq(p_sy - c_s[1]) + st * ddx + ct * ddy
            epx, epy = abs(cc * ax + sc * ay), abs(-sc * ax + cc * ay)
            worst = min(worst, bxm - epx, bym - epy)
            for e_, b_ in ((epx, bxm), (epy, bym)):
                if b_ > 0:
                    ratio = max(ratio, e_ / b_)
            ok_eff &= bxm - epx >= -TOL and bym - epy >= -TOL
            ok_th &= abs(th_s + dtv - c_s[2]) <= bth  # ε_θ, exact
            n_pts += 1
claim(f"2c ε = R(−c_θ(s))(actual_xy − c_xy(s)) within the effective task's gripper bound "
      f"(x, y) at {n_pts} (piece, s, δ) points of 100 random pieces {sorted(kinds_seen)}, "
      f"boxes of widths 0 to 0.5 (30 digits, tolerance 1e-25; least margin "
      f"{mpmath.nstr(worst, 3)}, largest |ε|/bound {mpmath.nstr(ratio, 4)})",
      ok_eff and n_pts > 20000 and len(kinds_seen) == 4)
claim("2c ε_θ = actual_θ − c_θ(s) within the gripper bound θ (exact), at the same points", ok_th)
claim("2c the ends share one angular offset m_θ in the box (c_θ(s) = θ(s) + m_θ), and "
      "R(−θ_a)(c_a − q_a)_xy, R(−θ_b)(c_b − q_b)_xy lie in the box up to rotate_point's grid "
      "(width/2^19): one body offset turned to the world at each end", ok_off)
claim(f"2c at θ_a = θ_b = 0 effective is exact ({n_zero} pieces): c_a − q_a = c_b − q_b = m "
      f"in the box, and the bound is round_up(w_x + min(|m_θ|, 1) w_y), round_up(min(|m_θ|, 1) "
      f"w_x + w_y), round_up(w_θ) with w the half-widths about m (no rounding or chord term)",
      ok_zero and n_zero >= 5)
claim("2c the effective task's object_in_gripper bound is zero", ok_grasp)

ok_wb, n_wb = True, 0
for thv in [R(0), R(1, 2), R(157079632679, 10**11), R(-157079632679, 10**11), R(3, 2),
            R(314159265359, 10**11), R(-2), R(5), R(1, 10**9)] + [R(rng.randint(-700, 700), 100)
                                                                for _ in range(30)]:
    bound = [fmpq(rng.randint(0, 100), 1000) for _ in range(3)]
    wb = world_box_of_body(bound, fq(thv))
    co, si = mpmath.cos(mq(thv)), mpmath.sin(mq(thv))
    for ix, iy, it in itertools.product((-1, 1), repeat=3):
        e0, e1, e2 = ix * rat(bound[0]), iy * rat(bound[1]), it * rat(bound[2])
        wx, wy = co * mq(e0) - si * mq(e1), si * mq(e0) + co * mq(e1)
        ok_wb &= ((mq(wb[0].hi) - abs(wx) > TOL or e0 == e1 == 0)
                  and (mq(wb[1].hi) - abs(wy) > TOL or e0 == e1 == 0)
                  and wb[0].lo == -wb[0].hi and wb[1].lo == -wb[1].hi and inside(fq(e2), wb[2])
                  and wb[2].lo == -wb[2].hi)
        n_wb += 1
claim(f"2d world_box_of_body contains R(θ)ε for ε at the bound's corners ({n_wb} cases, "
      "θ near 0, ±π/2, π)", ok_wb)

# rotate_box: (R(θ)(x, y), t) for the box's corners, edge midpoints and centre, θ on a grid of
# [lo, hi] with its quarter turns and the angles where a point's components peak
ok_rb, ok_rb_id, ok_rb_tight, n_rb, worst_rb = True, True, True, 0, mpmath.mpf(10)
for k in range(150):
    kind = rng.choice(["point", "zero", "short", "quarter", "wide"])
    a = rng.choice([R(0), R(1, 3), R(157, 100), R(-157, 100), R(314, 100), R(-2)]) \
        + R(rng.randint(-100, 100), 10**4)
    lo_t, hi_t = {"point": (a, None), "zero": (R(0), rng.choice([None, R(0)])),
                  "short": (a, a + R(rng.randint(-50, 50), 10**4)),
                  "quarter": (a, a + rng.choice([-1, 1]) * R(rng.randint(160, 330), 100)),
                  "wide": (a, a + rng.choice([-1, 1]) * R(rng.randint(330, 900), 100))}[kind]
    box = tuple(Interval(*sorted((fr(-3, 3, 97), fr(-3, 3, 97) if rng.random() < 0.8
                                  else fmpq(0)))) for _ in range(3))
    if rng.random() < 0.15:
        box = tuple(Interval(b.lo) for b in box)
    rb = rotate_box(box, fq(lo_t), None if hi_t is None else fq(hi_t))
    if lo_t == 0 and (hi_t is None or hi_t == 0):
        ok_rb_id &= all(r.lo == b.lo and r.hi == b.hi for r, b in zip(rb, box))
    if hi_t is not None:  # the order of the angles does not matter
        rb2 = rotate_box(box, fq(hi_t), fq(lo_t))
        ok_rb &= all(r.lo == q.lo and r.hi == q.hi for r, q in zip(rb, rb2))
    t_lo, t_hi = sorted((lo_t, lo_t if hi_t is None else hi_t))
    pts = [(x, y) for x in (box[0].lo, (box[0].lo + box[0].hi) / 2, box[0].hi)
           for y in (box[1].lo, (box[1].lo + box[1].hi) / 2, box[1].hi)]
    ths = [mq(t_lo + (t_hi - t_lo) * R(j, 12)) for j in range(13)]
    ths += [j * PI / 2 for j in range(-8, 9) if mq(t_lo) <= j * PI / 2 <= mq(t_hi)]
    for x, y in pts:  # x cos − y sin peaks at atan2(−y, x) + jπ, x sin + y cos at atan2(x, y) + jπ
        for base in (mpmath.atan2(-mq(y), mq(x)), mpmath.atan2(mq(x), mq(y))):
            ths += [base + j * PI for j in range(-4, 5) if mq(t_lo) <= base + j * PI <= mq(t_hi)]
    for thm in ths:
        co, si = mpmath.cos(thm), mpmath.sin(thm)
        for x, y in pts:
            X_, Y_ = co * mq(x) - si * mq(y), si * mq(x) + co * mq(y)
            worst_rb = min(worst_rb, X_ - mq(rb[0].lo), mq(rb[0].hi) - X_,
                           Y_ - mq(rb[1].lo), mq(rb[1].hi) - Y_)
            ok_rb &= (mq(rb[0].lo) - TOL <= X_ <= mq(rb[0].hi) + TOL
                      and mq(rb[1].lo) - TOL <= Y_ <= mq(rb[1].hi) + TOL)
            n_rb += 1
    ok_rb &= rb[2].lo == box[2].lo and rb[2].hi == box[2].hi  # t unchanged
    if hi_t is None and lo_t != 0:  # one angle: as wide as the turned box's hull, within 1e-20
        co, si = abs(mpmath.cos(mq(lo_t))), abs(mpmath.sin(mq(lo_t)))
        wx, wy = mq(box[0].hi - box[0].lo) / 2, mq(box[1].hi - box[1].lo) / 2
        ok_rb_tight &= (mq(rb[0].hi - rb[0].lo) / 2 <= co * wx + si * wy + mpmath.mpf("1e-20")
                        and mq(rb[1].hi - rb[1].lo) / 2 <= si * wx + co * wy + mpmath.mpf("1e-20"))
claim(f"2e rotate_box(box, lo, hi) contains (R(θ)(x, y), t) at {n_rb} (box, θ, point) samples "
      f"(150 boxes incl. points; θ points, short, across quarter turns, wide; the grid, quarter "
      f"turns and the components' peaks in [lo, hi]; least margin {mpmath.nstr(worst_rb, 3)}), "
      f"t unchanged, the same for (hi, lo)", ok_rb)
claim("2e rotate_box is the identity (the same bounds) at θ = 0 and at [0, 0]", ok_rb_id)
claim("2e rotate_box at one angle is tight: half-widths <= |cos| w_x + |sin| w_y, |sin| w_x + "
      "|cos| w_y (+1e-20)", ok_rb_tight)

ok_rp, ok_rp0, ok_rp_small, n_rp, worst_rp = True, True, True, 0, mpmath.mpf(10)
for k in range(400):
    p = (fr(-40, 40, rng.choice([7, 1000, 10**6])), fr(-40, 40, rng.choice([3, 999])))
    if rng.random() < 0.1:
        p = (fmpq(0), fmpq(0))
    thv = rng.choice([fmpq(0), fr(-7, 7, 10**4), fq(R(157079632679, 10**11)), fr(-1, 1, 10**9)])
    unit = rng.choice([None, fmpq(0), fr(1, 1000, 10**4), fmpq(1, 10**6)])
    M, err = rotate_point(p, thv, unit_of=unit)
    co, si = mpmath.cos(mq(thv)), mpmath.sin(mq(thv))
    ex_ = mq(M[0]) - (co * mq(p[0]) - si * mq(p[1]))
    ey_ = mq(M[1]) - (si * mq(p[0]) + co * mq(p[1]))
    dist = mpmath.sqrt(ex_**2 + ey_**2)
    worst_rp = min(worst_rp, mq(err) - dist)
    ok_rp &= dist <= mq(err) + TOL and err >= 0
    if thv == 0 or p == (0, 0):
        ok_rp0 &= M[0] == p[0] and M[1] == p[1] and err == 0
    grid = round_up(unit) / 2**20 if unit else fmpq(0)
    ok_rp_small &= err <= grid + fmpq(1, 10**20) * (1 + abs(p[0]) + abs(p[1]))
    n_rp += 1
claim(f"2f rotate_point(p, θ): |M − R(θ)p| <= err ({n_rp} cases, θ = 0, near π/2, tiny; with "
      f"and without a grid; least margin {mpmath.nstr(worst_rp, 3)})", ok_rp)
claim("2f rotate_point is exact (M = p, err = 0) at θ = 0 and for p = 0", ok_rp0)
claim("2f rotate_point's err is small: <= round_up(unit_of)/2^20 + 1e-20 (1 + |p|₁)", ok_rp_small)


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

# ------------------------------------------------------------------- 4. face lifting
hi0, dd, mm, tst, hh, tau_e = sp.symbols("hi0 d m t_star h tau", nonnegative=True)
c_f = hi0 - dd
# m >= 0, x(h) > c: either x >= c throughout (x(h) <= x0 + m h <= hi0 + m h) or x(t*) = c at
# the last time t* it is <= c, and x(h) <= c + m (h − t*); when m <= 0 it cannot rise above c
# from c (x(h) <= c) and from x0 >= c falls (x(h) <= x0 + m h <= hi0 + m h)
claim("4 face lifting, m >= 0: hi0 + m h − (c + m (h − t*)) = d + m t* >= 0 (c = hi0 − d, "
      "d, t* >= 0); m = −p <= 0: c − (c − p (h − t*)) >= 0 and hi0 − p h − (x0 − p h) >= 0 "
      "(x0 <= hi0): so x(h) <= max(c, hi0 + m h)",
      zero(hi0 + mm * hh - (c_f + mm * (hh - tst)) - (dd + mm * tst))
      and (dd + mm * tst).is_nonnegative and (pp * (hh - tst)).subs(hh, tst + qq).is_nonnegative)
claim("4 entering (at rest until τ, then the rule for h − τ): max(c, hi0 + m (h − τ)) <= "
      "max(c, hi0 + max(m, 0) h): m >= 0: m h − m (h − τ) = m τ >= 0; m = −p: 0 + p (h − τ) >= 0",
      zero(mm * hh - mm * (hh - tau_e) - mm * tau_e)
      and (pp * (hh - tau_e)).subs(hh, tau_e + qq).is_nonnegative)
cg, Vv = sp.symbols("c_gap V", positive=True)
claim("4 the argument needs c <= hi0: for c = hi0 + g (g > 0) a rise at V > m > 0 to c by "
      "t* = g/V ends at c + m (h − t*) = hi0 + m h + g (1 − m/V) > hi0 + m h",
      zero((hi0 + cg + mm * (hh - cg / Vv)) - (hi0 + mm * hh) - cg * (1 - mm / Vv)))


def trajectory(x0, h_, ku, kl, V, Mu, Ml, start=fmpq(0), mode="random"):
    """x(h) of one exact piecewise-constant trajectory: at rest until ``start``, then any
    velocity in [lo(x), hi(x)], hi = Mu on {x >= ku} (else V), lo = Ml on {x <= kl} (else −V);
    a step stops where x reaches ku from below or kl from above if its velocity is not allowed
    beyond.
    mode "up"/"down": always the highest/lowest velocity allowed, for the longest step."""
    x, t, n = x0, start, 0
    while t < h_:
        hv = Mu if (ku is not None and x >= ku) else V
        lv = Ml if (kl is not None and x <= kl) else -V
        if mode == "up":
            vel, dt = hv, h_ - t
        elif mode == "down":
            vel, dt = lv, h_ - t
        else:
            vel = rng.choice([hv, lv, lv + (hv - lv) * fr(0, 1, 7)])
            dt = (h_ - t) * rng.choice([fmpq(1), fr(0, 1, 5), fr(0, 1, 50)])
            if n > 60 and lv <= 0 <= hv:
                vel, dt = fmpq(0), h_ - t
        if dt == 0:
            continue
        if ku is not None and vel > Mu and x < ku < x + vel * dt:  # would break the rule
            dt = (ku - x) / vel
        if kl is not None and vel < Ml and x > kl > x + vel * dt:
            dt = (kl - x) / vel
        x, t, n = x + vel * dt, t + dt, n + 1
    return x


ok4, ok4e, n4, ms = True, True, 0, set()
for _ in range(400):
    V = fr(1, 10, 4)
    m4 = fr(-1, 1, 20) * V
    ms.add((m4 > 0) - (m4 < 0))
    h4 = fr(1, 8, 8)
    hi4 = fr(-5, 5, 9)
    d4 = rng.choice([fmpq(0), fr(0, 3, 11)])
    c4 = hi4 - d4
    lo4 = hi4 - fr(0, 4, 13)
    for mode in ("up", "down", "random", "random"):
        x0 = rng.choice([hi4, lo4, (hi4 + lo4) / 2])
        ok4 &= trajectory(x0, h4, c4, None, V, m4, None, mode=mode) <= max(c4, hi4 + m4 * h4)
        st4 = rng.choice([fmpq(0), h4, h4 * fr(0, 1, 9)])
        ok4e &= (trajectory(x0, h4, c4, None, V, m4, None, start=st4, mode=mode)
                 <= max(c4, hi4 + max(m4, 0) * h4))
        n4 += 1
claim(f"4 every exact trajectory from x0 <= hi0 (velocity in [−V, V] below c = hi0 − d, <= m on "
      f"{{x >= c}}) ends at x(h) <= max(c, hi0 + m h) ({n4} trajectories, m > 0, = 0, < 0: "
      f"{sorted(ms) == [-1, 0, 1]})", ok4 and sorted(ms) == [-1, 0, 1])
claim(f"4 every exact entering trajectory (at rest until τ in [0, h]) ends at x(h) <= max(c, hi0 "
      f"+ max(m, 0) h) ({n4} trajectories)", ok4e)

# the code: _lift_faces with a velocity field known exactly (velocity_enclosure replaced by the
# field's hull over the slab), against exact trajectories of that field from C and entering
import pathval.tube.propagate as prop  # noqa: E402
from types import SimpleNamespace  # noqa: E402

_orig_ve = prop.velocity_enclosure
FIELD = {}


def field_enclosure(task_, S, qa_, qb_, v_, in_contact=False):
    i, ku, kl, V, Mu, Ml = (FIELD[k] for k in ("i", "ku", "kl", "V", "Mu", "Ml"))
    hi_v = Mu if S[i].lo >= ku else max(V, Mu)
    lo_v = Ml if S[i].hi <= kl else min(-V, Ml)
    return SimpleNamespace(box=tuple(Interval(lo_v, hi_v) if j == i else Interval(0)
                                     for j in range(3)))


def lift_case(i, C1, E1, h_, V, Mu, Ml, ku, kl):
    """(end_C, end_E) of _lift_faces for coordinate i (the others points)."""
    FIELD.update(i=i, ku=ku, kl=kl, V=V, Mu=Mu, Ml=Ml)
    box = lambda iv: tuple(iv if j == i else Interval(0) for j in range(3))  # noqa: E731
    Cb, Eb = (None if C1 is None else box(C1)), (None if E1 is None else box(E1))
    X0 = box_hull(Cb, Eb)
    FE = box(Interval(-V, V))
    T = box_add(X0, box_scale(Interval(0, h_), FE))
    end_C = box_add(Cb, box_scale(Interval(h_), FE)) if Cb is not None else None
    end_E = box_add(Eb, box_scale(Interval(0, h_), FE)) if Eb is not None else None
    piece = SimpleNamespace(t0=fmpq(0), t1=h_, start=(fmpq(0),) * 3, end=(fmpq(0),) * 3)
    prop.velocity_enclosure = field_enclosure
    try:
        eC, eE = prop._lift_faces(None, T, Cb, Eb, end_C, end_E, piece, None, False)
    finally:
        prop.velocity_enclosure = _orig_ve
    return (None if eC is None else eC[i]), (None if eE is None else eE[i])


def lift_check(i, C1, E1, h_, V, Mu, Ml, ku, kl, n_traj=6):
    """The first (start box, x0, τ, mode, x(h), end) of a trajectory outside its end, or None."""
    eC, eE = lift_case(i, C1, E1, h_, V, Mu, Ml, ku, kl)
    for name, B0, end, entering in (("C", C1, eC, False), ("enter", E1, eE, True)):
        if B0 is None:
            continue
        for j in range(n_traj):
            mode = ("up", "down", "random")[j % 3]
            x0 = rng.choice([B0.lo, B0.hi, (B0.lo + B0.hi) / 2])
            st = rng.choice([fmpq(0), h_ * fr(0, 1, 9), h_]) if entering else fmpq(0)
            xe = trajectory(x0, h_, ku, kl, V, Mu, Ml, start=st, mode=mode)
            if not inside(xe, end):
                return (name, x0, st, mode, xe, end)
    return None


ok_in, ok_all, n_in, n_all, first_bad = True, True, 0, 0, None
for _ in range(300):
    i = rng.randrange(3)
    V = fr(1, 10, 4)
    Mu, Ml = fr(-1, 1, 10) * V, fr(-1, 1, 10) * V
    h_ = fr(1, 4, 8)
    C1 = Interval(*sorted((fr(-3, 3, 7), fr(-3, 3, 7)))) if rng.random() < 0.85 else None
    E1 = Interval(*sorted((fr(-3, 3, 7), fr(-3, 3, 7)))) if rng.random() < 0.6 else None
    if C1 is None and E1 is None:
        continue
    X0 = C1 if E1 is None else E1 if C1 is None else Interval(min(C1.lo, E1.lo),
                                                             max(C1.hi, E1.hi))
    w = X0.hi - X0.lo
    if w == 0:
        continue
    cu, cl = X0.hi - w * prop.FACE_SLABS[0], X0.lo + w * prop.FACE_SLABS[0]
    ku = cu if rng.random() < 0.6 else cu + fr(-1, 1, 9) * w
    kl = cl if rng.random() < 0.6 else cl + fr(-1, 1, 9) * w
    if kl >= ku:
        continue
    bad = lift_check(i, C1, E1, h_, V, Mu, Ml, ku, kl)
    # c within each start box: its upper face at or above c_u, its lower face at or below c_l
    within = all(B is None or (B.hi >= cu and B.lo <= cl) for B in (C1, E1))
    n_all += 1
    ok_all &= bad is None
    if within:
        n_in += 1
        ok_in &= bad is None
    if bad is not None and first_bad is None:
        first_bad = (i, C1, E1, h_, V, Mu, Ml, ku, kl, bad)
claim(f"4 _lift_faces (velocity_enclosure replaced by an exact field's hull over the slab) holds "
      f"every exact trajectory of the field from C and entering, when c_u <= hi0 and c_l >= lo0 "
      f"for each start box ({n_in} cases)", ok_in and n_in > 100)


def show(iv):
    return "None" if iv is None else f"[{iv.lo}, {iv.hi}]"


cx = "none"
if first_bad is not None:
    i, C1, E1, h_, V, Mu, Ml, ku, kl, (nm, x0, st, mode, xe, end) = first_bad
    cx = (f"coordinate {i}, C = {show(C1)}, enter = {show(E1)}, h = {h_}, |v| <= {V}, "
          f"v <= {Mu} on x >= {ku}, v >= {Ml} on x <= {kl}: a trajectory of {nm} from {x0} "
          f"(moving from t = {st}, {mode}) ends at {xe} ({float(xe):.6g}), outside {show(end)}")
claim(f"4 _lift_faces holds every exact trajectory for every C and entering box ({n_all} cases; "
      f"first counterexample: {cx})", ok_all)
# the smallest one: C = [0, 1/2], enter = [0, 1] (c = 3/4 above C's upper face 1/2)
eC, _ = lift_case(0, Interval(0, fmpq(1, 2)), Interval(0, 1), fmpq(1), fmpq(10), fmpq(1, 10),
                  fmpq(-10), fmpq(3, 4), fmpq(1, 4))
xe = trajectory(fmpq(1, 2), fmpq(1), fmpq(3, 4), fmpq(1, 4), fmpq(10), fmpq(1, 10), fmpq(-10),
                mode="up")
claim(f"4 _lift_faces with C = [0, 1/2], enter = [0, 1] (c = 3/4), h = 1, |v| <= 10, v <= 1/10 on "
      f"x >= 3/4: the touched realization from 1/2 rising at 10 to 3/4, then at 1/10, ends at "
      f"{xe} = {float(xe)}; end_C = {show(eC)}", inside(xe, eC))

finish()
