"""One basic contact under damping control: frame, C-face normal, contact modes.

Run: python proofs/contact_modes.py   (exits non-zero if a claim fails; one line per claim)

Conventions (docs/conventions.md, "Mechanics"): B v_o = B v_c + w_R, B = diag(b, b, b_θ),
A = B⁻¹, g_A = B v_c; contact normal ν on the object (any length), t̂ = ν rotated −90°,
d = p − r, N = (ν, d × ν), T = (t̂, d × t̂), t_r = (d_y, −d_x, 1). The isotropic
coordinates are ŵ = M⁻¹ w for wrenches and v̂ = M v for twists, M = B^(1/2) (so the damping
law reads v̂_o = ĝ_A + ŵ_R and w · v = ŵ · v̂).

Claims checked here:
 1. N · t_r = T · t_r = 0; g_A · t_r is the applied torque about p, and equals
    b (v_x d_y − v_y d_x) + b_θ ω (pathval.contacts.mechanics' r).
 2. The C-face normal (gradient of the gap function in (x, y, θ)) is N for a vertex of the
    object on an obstacle edge and for an object edge on an obstacle vertex.
 3. The frame: e_r = B t_r, N, e_p = (b A N) × t_r are pairwise A-orthogonal; in isotropic
    coordinates t̂_p = n̂ × t̂_r (a positive multiple), det[t̂_r, t̂_p, n̂] > 0
    (right-handed), and T · t_p > 0 (t_p = A e_p): S⁺ means sliding along +t̂.
 4. The code: pathval.contacts.mechanics.contact_forms, run on sympy symbols, returns exactly the
    a, β, γ, n_c, t_c, P, Q, r, N, T derived here. Closed forms: the stick 2×2 solve, f_n = b P / (aγ − β²), f_t = −b Q / (aγ − β²)
    with pathval.contacts.mechanics' a, β, γ, n_c, t_c, P, Q; the Gram determinant aγ − β² > 0;
    the slide formulas f_n = −b n_c / (a − σμβ), σ T·v = (σQ − μP)/(a − σμβ).
    Hence the polynomial criteria of pathval/contacts/mechanics.py equal the closed forms; this is
    also checked on the code itself: pathval.contacts.mechanics.modes_and_labels (one batch over
    the exact forms of the whole rational grid; the scalar mode_validity / well_posed are
    checked equal to it at every 97th point) gives, for every mode, exactly the physical validity of the solved damping law
    (stick: f_n >= 0, |f_t| <= μ f_n; slide σ: f_n >= 0 and σ T·v_o > 0; break: N·v >= 0).
 5. Uniqueness under well-posedness μ|β| < a: for n_c < 0 exactly one of stick, slide+,
    slide− holds; for n_c > 0 only break. (Identity aP − βQ = −(aγ − β²) n_c plus a
    short argument, each step checked; and an exhaustive exact check on a rational grid.)
 6. Well-posedness μ|NᵀB⁻¹T| < NᵀB⁻¹N reads μ|d_t d_n| < L² + d_t² for unit ν.
 7. Propositions 1–2 give a valid mode: the factor of Proposition 2 is 1, the reaction of
    Proposition 1 lies on the cone edge with f_n > 0, and the sliding direction is the one
    the friction on that edge opposes (so, by 5, Props 1–2 are the damping solution).
"""

import itertools
import os
import sys
from fractions import Fraction as Fr

import sympy as sp

from _check import claim, finish, vzero, zero

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from flint import fmpq  # noqa: E402

from exactgeo import Truth  # noqa: E402
from pathval.contacts import mechanics  # noqa: E402  (the formulas under proof)



dx, dy, nx, ny = sp.symbols("d_x d_y nu_x nu_y", real=True)
vx, vy, w = sp.symbols("v_x v_y omega", real=True)
x, y, th, mu = sp.symbols("x y theta mu", real=True)
b, bt, L = sp.symbols("b b_theta L", positive=True)
sig = sp.symbols("sigma", real=True)

N = sp.Matrix([nx, ny, dx * ny - dy * nx])
tx, ty = ny, -nx
T = sp.Matrix([tx, ty, dx * ty - dy * tx])
t_r = sp.Matrix([dy, -dx, 1])
B = sp.diag(b, b, bt)
A = B.inv()
v = sp.Matrix([vx, vy, w])
gA = B * v

# 1 ------------------------------------------------------------------------------------
claim("N . t_r = 0 and T . t_r = 0 (normal and tangent wrenches have no torque about p)",
      zero(N.dot(t_r)) and zero(T.dot(t_r)))
fx_, fy_, tau_ = sp.symbols("f_x f_y tau", real=True)
wr = sp.Matrix([fx_, fy_, tau_])
claim("w . t_r = tau - d x f: the torque of w about the contact point p",
      zero(wr.dot(t_r) - (tau_ - (dx * fy_ - dy * fx_))))
claim("g_A . t_r = b (v_x d_y - v_y d_x) + b_theta omega (pathval.contacts.mechanics' r)",
      zero(gA.dot(t_r) - (b * (vx * dy - vy * dx) + bt * w)))
claim("t_r = (d_y, -d_x, 1) is the pure rotation about p: the velocity of p is "
      "(v_x, v_y) + omega J(d) = 0",
      vzero(sp.Matrix([t_r[0] - t_r[2] * dy, t_r[1] + t_r[2] * dx])))


# 2 ------------------------------------------------------------------------------------
def Rm(a):
    return sp.Matrix([[sp.cos(a), -sp.sin(a)], [sp.sin(a), sp.cos(a)]])


Pbx, Pby, Ax_, Ay_, mx, my, Wx, Wy, Ubx, Uby = sp.symbols("P_bx P_by A_x A_y m_x m_y W_x W_y U_bx U_by", real=True)
tq = sp.Matrix([x, y])
# vertex-edge: object vertex P_b (body) on an obstacle edge through A with normal ν (out of
# the obstacle, into the object): gap φ = ν · (t + R(θ) P_b − A)
Pw = tq + Rm(th) * sp.Matrix([Pbx, Pby])
phi_ve = sp.Matrix([nx, ny]).dot(Pw - sp.Matrix([Ax_, Ay_]))
grad_ve = sp.Matrix([sp.diff(phi_ve, s) for s in (x, y, th)])
d_ve = Rm(th) * sp.Matrix([Pbx, Pby])  # p − r
N_ve = sp.Matrix([nx, ny, d_ve[0] * ny - d_ve[1] * nx])
claim("vertex-edge: grad of the gap nu.(t + R(theta) P_b - A) is N = (nu, d x nu), "
      "d = R(theta) P_b", vzero(grad_ve - N_ve))
# edge-vertex: obstacle vertex W on the object edge through U_b with outward normal m_b
# (body); gap φ = (R m_b) · (W − t − R U_b); the normal on the object is ν = −R m_b
m_w = Rm(th) * sp.Matrix([mx, my])
phi_ev = m_w.dot(sp.Matrix([Wx, Wy]) - tq - Rm(th) * sp.Matrix([Ubx, Uby]))
grad_ev = sp.Matrix([sp.diff(phi_ev, s) for s in (x, y, th)])
nu_ev = -m_w
d_ev = sp.Matrix([Wx, Wy]) - tq  # contact point W minus r
N_ev = sp.Matrix([nu_ev[0], nu_ev[1], d_ev[0] * nu_ev[1] - d_ev[1] * nu_ev[0]])
claim("edge-vertex: grad of the gap (R m_b).(W - t - R U_b) is N = (nu, d x nu) with "
      "nu = -R m_b, d = W - r", vzero((grad_ev - N_ev).applyfunc(sp.trigsimp)))

# 3 ------------------------------------------------------------------------------------
e_r = B * t_r
bAN = b * A * N
e_p = bAN.cross(t_r)
t_p = A * e_p


def inner(u, z):
    return (u.T * A * z)[0]


claim("<e_r, N> = <e_p, N> = <e_p, e_r> = 0 (A-orthogonal frame)",
      zero(inner(e_r, N)) and zero(inner(e_p, N)) and zero(inner(e_p, e_r)))
M = sp.diag(sp.sqrt(b), sp.sqrt(b), sp.sqrt(bt))
hr, hn, hp = M * t_r, M.inv() * N, M.inv() * e_p
cr = hn.cross(hr)
ratios = [sp.simplify(cr[i] / hp[i]) for i in range(3)]
claim("isotropic coordinates: n^ x t^_r = sqrt(b_theta) * t^_p (t_p = n x t_r, positive factor)",
      all(zero(r - sp.sqrt(bt)) for r in ratios))
det = sp.factor(sp.simplify(sp.Matrix.hstack(hr, hp, hn).det()))
expected = (b * (dx**2 + dy**2) + bt) * (b * (dx * ny - dy * nx) ** 2 + bt * (nx**2 + ny**2)) / (b * bt ** sp.Rational(3, 2))
claim("det[t^_r, t^_p, n^] = (b|d|^2 + b_theta)(b (d x nu)^2 + b_theta |nu|^2)/(b b_theta^(3/2)) > 0 "
      "(right-handed)", zero(det - expected))
Ttp = sp.factor(sp.simplify(T.dot(t_p)))
claim("T . t_p = |nu|^2 (b |d|^2 + b_theta)/(b b_theta) > 0 (S+ = sliding along +t^)",
      zero(Ttp - (nx**2 + ny**2) * (b * (dx**2 + dy**2) + bt) / (b * bt)))
claim("the plain Euclidean frame is not orthogonal when b != b_theta: N . (B t_r) != 0 in general",
      not zero(N.dot(B * t_r)))

# 4 ------------------------------------------------------------------------------------
inv_L2 = b / bt
N3, T3 = N[2], T[2]
nn = nx**2 + ny**2
a_ = nn + N3**2 * inv_L2
be = N3 * T3 * inv_L2
ga = nn + T3**2 * inv_L2
n_c = N.dot(v)
t_c = T.dot(v)
P = -ga * n_c + be * t_c
Q = a_ * t_c - be * n_c
cf = mechanics.contact_forms((dx, dy), (nx, ny), (vx, vy, w), b, bt)
r_torque = b * (vx * dy - vy * dx) + bt * w
claim("the code's contact_forms (pathval.contacts.mechanics) returns these a, beta, gamma, n_c, t_c, P, Q, "
      "r, N, T exactly (run on symbols)",
      all(zero(got - want) for got, want in [
          (cf.a, a_), (cf.beta, be), (cf.gamma, ga), (cf.n_c, n_c), (cf.t_c, t_c), (cf.P, P),
          (cf.Q, Q), (cf.r, r_torque)])
      and vzero(sp.Matrix(cf.N) - N) and vzero(sp.Matrix(cf.T) - T))
claim("Gram entries: b <N,N> = a, b <N,T> = beta, b <T,T> = gamma",
      zero(b * inner(N, N) - a_) and zero(b * inner(N, T) - be) and zero(b * inner(T, T) - ga))
claim("N.A.g_A = n_c = N.v_c and T.A.g_A = t_c (so break iff n_c >= 0)",
      zero(inner(N, gA) - n_c) and zero(inner(T, gA) - t_c))
gram = sp.factor(sp.simplify(a_ * ga - be**2))
claim("a gamma - beta^2 = |nu|^2 (|nu|^2 + ((d x nu)^2 + (d x t^)^2) b/b_theta) > 0",
      zero(gram - nn * (nn + (N3**2 + T3**2) * inv_L2)))
fn, ft = sp.symbols("f_n f_t", real=True)
vo = A * (gA + fn * N + ft * T)
sol = sp.solve([N.dot(vo), T.dot(vo)], [fn, ft], dict=True)[0]
claim("stick: N.v_o = T.v_o = 0 gives f_n = b P/(a gamma - beta^2), f_t = -b Q/(a gamma - beta^2)",
      zero(sol[fn] - b * P / (a_ * ga - be**2)) and zero(sol[ft] + b * Q / (a_ * ga - be**2)))
claim("stick: then v_o is parallel to t_r (pure rotation about p)",
      vzero(vo.subs(sol).cross(t_r)))
D = N - sig * mu * T
fn_s = sp.solve(N.dot(A * (gA + fn * D)), fn)[0]
claim("slide: N.A.D = (a - sigma mu beta)/b and f_n = -b n_c/(a - sigma mu beta)",
      zero(inner(N, D) - (a_ - sig * mu * be) / b) and zero(fn_s + b * n_c / (a_ - sig * mu * be)))
v_sl = A * (gA + fn_s * D)
claim("slide: sigma T.v_o = (sigma Q - mu P)/(a - sigma mu beta) for sigma = +-1",
      all(zero((s * T.dot(v_sl) - (s * Q - mu * P) / (a_ - s * mu * be)).subs(sig, s)) for s in (1, -1)))
# The physical validity of each mode, from the solves above (not from the criteria), is
# compared with the code's mode_validity on an exact grid (claim below, after 5).
_args = (dx, dy, nx, ny, vx, vy, w, b, bt, mu)
_phys = {
    "stick_fn": sol[fn], "stick_ft": sol[ft], "nc": n_c,
    **{f"slide{s_}_fn": fn_s.subs(sig, s_) for s_ in (1, -1)},
    **{f"slide{s_}_Tv": T.dot(v_sl).subs(sig, s_) for s_ in (1, -1)},
}
for _k, _e in _phys.items():  # integer coefficients only: exact on Fractions
    assert all(r_.q == 1 for r_ in sp.together(_e).atoms(sp.Rational)), _k
PHYS = {k: sp.lambdify(_args, e, modules=[{}]) for k, e in _phys.items()}


def physical_modes(d, nu, mu_, b_, bt_, vv):
    """Which modes the damping law admits at an exact point (Fractions): the reaction of
    each mode from the solved equations, checked against its own physical conditions."""
    a = (d[0], d[1], nu[0], nu[1], vv[0], vv[1], vv[2], b_, bt_, mu_)
    out = {"break": PHYS["nc"](*a) >= 0}
    fn0, ft0 = PHYS["stick_fn"](*a), PHYS["stick_ft"](*a)
    out["stick"] = fn0 >= 0 and abs(ft0) <= mu_ * fn0
    for s_, name in ((1, "slide+"), (-1, "slide-")):
        try:
            fn1, tv = PHYS[f"slide{s_}_fn"](*a), PHYS[f"slide{s_}_Tv"](*a)
        except ZeroDivisionError:  # a - sigma mu beta = 0: no sliding solution
            out[name] = False
            continue
        out[name] = fn1 >= 0 and s_ * tv > 0
    return out


# 5 ------------------------------------------------------------------------------------
claim("identity a P - beta Q = -(a gamma - beta^2) n_c",
      zero(a_ * P - be * Q + (a_ * ga - be**2) * n_c))
# The argument, for n_c < 0 and mu |beta| < a (so a - sigma mu beta > 0, f_n > 0 for slides):
#  slide+  <=>  Q > mu P;   slide-  <=>  Q < -mu P;   stick  <=>  P >= 0 and |Q| <= mu P.
#  (i) slide+ and slide-: then mu P < Q < -mu P, so P < 0 and |Q| < mu |P|; hence
#      a P - beta Q <= a P + |beta| |Q| < |P| (mu |beta| - a) < 0, contradicting the identity
#      (a P - beta Q = -(gram) n_c > 0).
#  (ii) neither slide: |Q| <= mu P. If mu > 0 then P >= |Q|/mu >= 0: stick. If mu = 0 then
#      Q = 0 and a P = -(gram) n_c > 0: P > 0, stick.
#  (iii) stick excludes each slide (|Q| <= mu P contradicts Q > mu P and Q < -mu P).
#  n_c > 0: slides need f_n = -b n_c/(a - sigma mu beta) >= 0, impossible; stick needs
#      P >= 0, |Q| <= mu P, and then a P - beta Q >= a P - mu |beta| P >= 0 contradicts
#      a P - beta Q = -(gram) n_c < 0.
# Each inequality step is checked below on the symbolic quantities with sympy's assumptions.
Pn = sp.symbols("Pn", negative=True)
absQ, absb = sp.symbols("absQ absbeta", nonnegative=True)
m_pos = sp.symbols("m", positive=True)
gap_wp = sp.symbols("g_wp", positive=True)  # a - mu|beta| > 0
# (i): a P + |beta||Q| with P < 0 and |Q| < mu|P| and a = mu|beta| + g: bound is |P|(mu|beta| - a) = -g|P| < 0
slack = sp.symbols("s_slack", positive=True)  # |Q| = mu|P| - slack
expr_i = (m_pos * absb + gap_wp) * Pn + absb * (m_pos * (-Pn) - slack)
e_i = sp.expand(expr_i)
claim("(i) with P < 0, |Q| = mu|P| - s (s > 0), a = mu|beta| + g (g > 0): "
      "a P + |beta||Q| = g P - |beta| s < 0",
      e_i == sp.expand(gap_wp * Pn - absb * slack) and e_i.is_negative is True)
Pnn = sp.symbols("P_nonneg", nonnegative=True)
e_n = sp.expand((m_pos * absb + gap_wp) * Pnn - m_pos * absb * Pnn)
claim("(n_c > 0) with P >= 0, a = mu|beta| + g: a P - mu|beta| P = g P >= 0",
      e_n == sp.expand(gap_wp * Pnn) and e_n.is_nonnegative is True)


def code_modes(d, nu, mu_, L2, vv):
    """pathval.contacts.mechanics.mode_validity and well_posed on exact input (b = 1, b_θ = L²)."""
    q = lambda x: fmpq(x.numerator, x.denominator)  # noqa: E731
    f = mechanics.contact_forms((q(d[0]), q(d[1])), (q(nu[0]), q(nu[1])),
                                tuple(q(x) for x in vv), fmpq(1), q(L2))
    valid = mechanics.mode_validity(f, q(mu_))
    return ({m: t is Truth.TRUE for m, t in valid.items()},
            mechanics.well_posed(f, q(mu_)) is Truth.TRUE, f.n_c)


def code_modes_batch(grid):
    """pathval.contacts.mechanics.modes_and_labels (the vectorised rule every arithmetic runs) on
    the whole grid at once: the forms of each point exactly (contact_forms on rationals,
    b = 1, b_θ = L²), stacked into exact interval arrays. Per point (validity dict, well
    posed, n_c)."""
    from exactgeo import ExactIntervals as X
    q = lambda x: fmpq(x.numerator, x.denominator)  # noqa: E731
    forms = [mechanics.contact_forms((q(g[0][0]), q(g[0][1])), (q(g[1][0]), q(g[1][1])),
                                     tuple(q(x) for x in g[4]), fmpq(1), q(g[3]))
             for g in grid]
    keys = ("a", "beta", "gamma", "n_c", "t_c", "P", "Q", "r")
    fa = mechanics.ContactForms(*(X.from_fmpq([getattr(f, k) for f in forms]) for k in keys),
                                (), ())
    _, _, wp, V, _ = mechanics.modes_and_labels(fa, X.from_fmpq([q(g[2]) for g in grid]))
    return [({m: bool(V[i, k] == 1) for i, m in enumerate(mechanics.MODES)}, bool(wp[k] == 1),
             forms[k].n_c) for k in range(len(grid))]


vals = [Fr(-2), Fr(-1, 2), Fr(1, 3), Fr(2)]
nus = [(Fr(0), Fr(1)), (Fr(3), Fr(4)), (Fr(2), Fr(-1, 2))]
cmds = [Fr(-1), Fr(-1, 3), Fr(0), Fr(1)]
grid = [(dd, nu_, mu_, L2, vv) for dd in itertools.product(vals, vals) for nu_ in nus
        for mu_ in (Fr(0), Fr(1, 3), Fr(1)) for L2 in (Fr(1, 4), Fr(1), Fr(9))
        for vv in itertools.product(cmds, cmds, (Fr(-1), Fr(0), Fr(1, 2)))]
results = code_modes_batch(grid)
bad = checked = 0
mismatch = []
scalar_differs = []
every = 0
for (dd, nu_, mu_, L2, vv), (md, wp, nc) in zip(grid, results):
    every += 1
    if every % 11 == 0:  # an eleventh of the grid against the physics
        ph = physical_modes(dd, nu_, mu_, Fr(1), L2, vv)
        if ph != md:
            mismatch.append((dd, nu_, mu_, L2, vv, md, ph))
    if every % 97 == 0:  # the scalar wrappers (mode_validity, well_posed) agree with the batch
        if code_modes(dd, nu_, mu_, L2, vv) != (md, wp, nc):
            scalar_differs.append((dd, nu_, mu_, L2, vv))
    if not wp:
        continue
    checked += 1
    k = sum(md[m] for m in ("stick", "slide+", "slide-"))
    if nc < 0 and (k != 1 or md["break"]):
        bad += 1
    if nc > 0 and (k != 0 or not md["break"]):
        bad += 1
claim(f"the scalar mode_validity / well_posed equal the batch rule at {every // 97} grid points",
      not scalar_differs and every // 97 > 200)
if mismatch:
    print("first mismatch (d, nu, mu, L2, v, code, physics):", mismatch[0])
claim(f"the code's mode rule (modes_and_labels) equals the physical validity of every mode (solved damping "
      f"law) at {every // 11} exact grid points, well-posed or not", not mismatch and every > 20000)
claim(f"exhaustive exact grid ({checked} well-posed cases), the code's mode rule: n_c < 0 "
      "gives exactly one of stick/slide+/slide-, n_c > 0 only break", bad == 0 and checked > 5000)

# 6 ------------------------------------------------------------------------------------
u_, dt_, dn_ = sp.symbols("u d_t d_n", real=True)
# every unit ν except (−1, 0) is ((1 − u²)/(1 + u²), 2u/(1 + u²)); t̂ = (ν_y, −ν_x), d = d_t t̂ + d_n ν
cu, su = (1 - u_**2) / (1 + u_**2), 2 * u_ / (1 + u_**2)
subs_u = {nx: cu, ny: su, dx: dt_ * su + dn_ * cu, dy: -dt_ * cu + dn_ * su}
a_u = sp.simplify(a_.subs(subs_u).subs(bt, b * L**2))
b_u = sp.simplify(be.subs(subs_u).subs(bt, b * L**2))
subs_m = {nx: -1, ny: 0, dx: 0 * dt_ + dn_ * (-1), dy: dt_ * 1}  # ν = (−1, 0), t̂ = (0, 1)
a_m = sp.simplify(a_.subs(subs_m).subs(bt, b * L**2))
b_m = sp.simplify(be.subs(subs_m).subs(bt, b * L**2))
claim("unit nu: a = 1 + d_t^2/L^2 and beta = -d_t d_n/L^2 (d x nu = d_t, d x t^ = -d_n)",
      zero(a_u - (1 + dt_**2 / L**2)) and zero(b_u + dt_ * dn_ / L**2)
      and zero(a_m - (1 + dt_**2 / L**2)) and zero(b_m + dt_ * dn_ / L**2))
claim("so mu |beta| < a  <=>  mu |d_t d_n| < L^2 + d_t^2 (multiply by L^2 > 0)",
      zero(L**2 * (1 + dt_**2 / L**2) - (L**2 + dt_**2)) and zero(L**2 * dt_ * dn_ / L**2 - dt_ * dn_))

# 7 ------------------------------------------------------------------------------------
k_tr = gA.dot(t_r) / e_r.dot(t_r)
g_tr = k_tr * e_r
g_f = gA - g_tr
claim("decomposition: g_f . t_r = 0 (g_f in Pi_f) and <g_tr, N> = 0", zero(g_f.dot(t_r)) and zero(inner(g_tr, N)))
sp_, lam = sp.symbols("s_p lambda", real=True)
gR = -g_f + sp_ * e_p  # Proposition 1 moves -g_f along e_p (s_p = 0 inside the cone)
claim("Proposition 2 factor: <g_R, N> = -<g_A, N> for every g_R = -g_f + s e_p, so lambda = 1",
      zero(inner(gR, N) + inner(gA, N)))
gN = gA + gR
claim("then g_N = g_A + g_R = g_tr + s e_p is tangent (<g_N, N> = 0) and <g_N, e_p> = s <e_p, e_p>",
      zero(inner(gN, N)) and zero(inner(gN, e_p) - sp_ * inner(e_p, e_p)))
# beyond the edge N + mu T: with x = <-g_f, N>, y = <-g_f, e_p>, x_+ = <F+, N>, y_+ = <F+, e_p>,
# g_R = (x/x_+) F+ means s = (x y_+ - y x_+)/(x_+ <e_p, e_p>) < 0 when y x_+ > y_+ x (x_+ > 0)
X_, Y_, Xp, Yp, Ep = sp.symbols("x y x_p y_p E_p", real=True)
s_val = (X_ * Yp / Xp - Y_) / Ep
claim("beyond N + mu T the Prop. 1 shift is s = (x y_+ - y x_+)/(x_+ <e_p,e_p>) (sign of x y_+ - y x_+): "
      "slide- with reaction N + mu T = N - sigma mu T for sigma = -1 (friction opposes)",
      zero(s_val * Xp * Ep - (X_ * Yp - Y_ * Xp)))
Fp = N + mu * T
claim("<N + mu T, e_p> = mu <T, e_p> >= 0 >= <N - mu T, e_p>: N + mu T is the +e_p edge",
      zero(inner(Fp, e_p) - mu * inner(T, e_p)) and zero(sp.simplify(inner(T, e_p) - T.dot(t_p))))
claim("<N +- mu T, N> = (a +- mu beta)/b > 0 exactly when the contact is well posed",
      zero(inner(N + mu * T, N) - (a_ + mu * be) / b) and zero(inner(N - mu * T, N) - (a_ - mu * be) / b))

finish()
