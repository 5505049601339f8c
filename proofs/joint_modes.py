"""Several simultaneous contacts under damping control: the mode conditions of the joint solution.

Run: python proofs/joint_modes.py   (exits non-zero if a claim fails; one line per claim)

Conventions (docs/conventions.md): B v = B v_c + Σ w_i, B = diag(b, b, b_θ); contact i has
d_i = p_i − r, normal ν_i on the object (any length), t̂_i = ν_i rotated −90°,
N_i = (ν_i, d_i × ν_i), T_i = (t̂_i, d_i × t̂_i). Modes (tests/pathval/oracles/joint_exact.py, the exact oracle):
break w_i = 0, N_i·v >= 0; stick N_i·v = T_i·v = 0, w_i = f_n N_i + f_t T_i, |f_t| <= μ f_n;
slide σ N_i·v = 0, σ T_i·v > 0, w_i = f_n (N_i − σμT_i), f_n >= 0.

Claims checked here:
 1. With F = w/b and M = b B⁻¹ = diag(1, 1, b/b_θ) the law is v = v_c + M Σ F_i, and for a
    mode assignment the equalities are (R M W) x = −R v_c (the code's assignment_system,
    run on sympy symbols, builds exactly this G and h).
 2. k = 1: the assignment systems give the closed forms of pathval/contacts/mechanics.py:
    stick G = [[a, β], [β, γ]], h = (n_c, t_c), F_n = P/(aγ − β²), F_t = −Q/(aγ − β²);
    slide σ: F_n = −n_c/(a − σμβ), and σ T·v = (σQ − μP)/(a − σμβ). So the joint solution
    with one contact has mechanics' validity conditions.
 3. Two contacts: det[N_1; T_1; N_2] = −|ν_1|² ((p_2 − p_1) × ν_2) and
    det[N_1; T_1; T_2] = |ν_1|² ((p_2 − p_1)·ν_2). Both vanish only when p_1 = p_2: two
    sticking contacts at different points force v = 0 (R has rank 3), and a stick with a
    slide is inconsistent (v = 0 contradicts σ T·v > 0) unless p_1 lies on the normal line
    of contact 2.
 4. Frictionless (μ = 0): every mode's reaction is f_n N_i with f_n >= 0, and the mode
    conditions are the KKT conditions of min ½ (v − v_c)ᵀ B (v − v_c) s.t. N_i·v >= 0
    (stationarity B (v − v_c) = Σ λ_i N_i, λ_i = f_n >= 0, complementarity λ_i N_i·v = 0:
    break has λ = 0, stick and slide N_i·v = 0). The QP is strictly convex, so the
    frictionless joint motion is unique.
 5. Whitney's two-point contact of a peg in a hole (the peg's right corner on the right
    wall at d_A = (r, 0), its left side on the hole's left corner at d_B = (−r, l), both
    walls vertical; applied force g = (F_x, −F, M) at the tip, F > 0): both contacts stick
    with v = 0 iff some b >= 0 (the normal force at B) has a = b + F_x >= 0 and the
    friction forces α = (F + (bl − M)/r)/2 at A and β = ((bl − M)/r − F)/2 at B within
    their cones; with k = l/(2r) the four cone conditions are
    b(k − μ) <= μF_x − F/2 + M/(2r),  −b(k + μ) <= μF_x + F/2 − M/(2r),
    b(k − μ) <= F/2 + M/(2r),          −b(k + μ) <= −F/2 − M/(2r).
    For k < μ (l < 2μr, Whitney's wedging condition) a large enough b satisfies all of
    them, whatever g: the peg can be held by internal forces alone.
 6. The certified rule (pathval/motion/joint.py), on the code's own functions with sympy
    symbols: the Cramer forms of a non-singular assignment system (x_j = det_j / det) solve
    it (2 and 3 unknowns), det·v = det·v_c + M W (det_j), and the linear relation of two
    slides' T_1, T_2, N_1, N_2 used to prove two slides inconsistent (Gordan).
"""

import os
import sys

import sympy as sp

from _check import claim, finish


def zero(e) -> bool:
    """Identically zero as a polynomial (in the symbols and 1/b_theta); every claim below
    is put in polynomial form (denominators multiplied out) so that expansion decides it."""
    return sp.expand(e) == 0


def vzero(v) -> bool:
    return all(zero(e) for e in v)

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from pathval.contacts import mechanics  # noqa: E402  (the formulas under proof)
from tests.pathval.oracles import joint_exact as joint  # noqa: E402  (the exact oracle's)


def contact(dx, dy, nx, ny):
    N = sp.Matrix([nx, ny, dx * ny - dy * nx])
    T = sp.Matrix([ny, -nx, -dx * nx - dy * ny])
    return N, T


b, bt = sp.symbols("b b_theta", positive=True)
mu = sp.symbols("mu", nonnegative=True)
vx, vy, w = sp.symbols("v_x v_y omega", real=True)
vc = sp.Matrix([vx, vy, w])
B = sp.diag(b, b, bt)
Mm = sp.diag(1, 1, b / bt)
d1x, d1y, n1x, n1y, d2x, d2y, n2x, n2y = sp.symbols("d1x d1y n1x n1y d2x d2y n2x n2y", real=True)
N1, T1 = contact(d1x, d1y, n1x, n1y)
N2, T2 = contact(d2x, d2y, n2x, n2y)

# 1 ------------------------------------------------------------------------------------
wr = sp.Matrix(sp.symbols("w_x w_y w_t", real=True))
vsol = B.inv() * (B * vc + wr)
claim("B v = B v_c + w  <=>  v = v_c + M (w / b), M = diag(1, 1, b/b_theta)",
      vzero(vsol - (vc + Mm * wr / b)))
il2 = b / bt
cs = [(tuple(N1), tuple(T1)), (tuple(N2), tuple(T2))]
for assignment in [("stick", "slide+"), ("slide-", "slide+"), ("stick", "stick"), ("break", "stick")]:
    G, h, W, R, owners = joint.assignment_system(cs, tuple(vc), il2, [mu, mu], assignment)
    Wm = sp.Matrix([list(c) for c in W]).T if W else sp.zeros(3, 0)
    Rm = sp.Matrix([list(r) for r in R])
    claim(f"assignment {assignment}: the code's G = R M W and h = R v_c",
          vzero(sp.Matrix(G) - Rm * Mm * Wm) and vzero(sp.Matrix(h) - Rm * vc))
    gens_ok = True
    for (i, kind), col in zip(owners, W):
        N, T = (N1, T1) if i == 0 else (N2, T2)
        m = assignment[i]
        if m == "stick":
            exp = N if kind == "n" else T
        else:
            s = 1 if m == "slide+" else -1
            exp = N - s * mu * T
        gens_ok = gens_ok and vzero(sp.Matrix(col) - exp)
    claim(f"assignment {assignment}: the reaction generators are N, T (stick) and "
          "N - sigma mu T (slide sigma)", gens_ok)

# 2 ------------------------------------------------------------------------------------
f = mechanics.contact_forms((d1x, d1y), (n1x, n1y), (vx, vy, w), b, bt)
G, h, W, R, owners = joint.assignment_system([cs[0]], tuple(vc), il2, [mu], ("stick",))
claim("k = 1, stick: G = [[a, beta], [beta, gamma]] and h = (n_c, t_c) of mechanics",
      vzero(sp.Matrix(G) - sp.Matrix([[f.a, f.beta], [f.beta, f.gamma]]))
      and vzero(sp.Matrix(h) - sp.Matrix([f.n_c, f.t_c])))
Dlt = f.a * f.gamma - f.beta ** 2
xs = sp.Matrix([f.P, -f.Q])  # Δ · (F_n, F_t)
claim("k = 1, stick: F_n = P / (a gamma - beta^2), F_t = -Q / (a gamma - beta^2) solve "
      "G x = -h (multiplied by a gamma - beta^2)",
      vzero(sp.Matrix(G) * xs + Dlt * sp.Matrix(h)))
claim("k = 1, stick: a gamma - beta^2 = |nu|^2 (|nu|^2 + (b/b_theta) |d|^2 |nu|^2) > 0 "
      "(the system is never singular)",
      zero(Dlt - (n1x**2 + n1y**2) * ((n1x**2 + n1y**2)
                                         + il2 * (d1x**2 + d1y**2) * (n1x**2 + n1y**2))))
for sg, name in ((1, "slide+"), (-1, "slide-")):
    G, h, W, R, owners = joint.assignment_system([cs[0]], tuple(vc), il2, [mu], (name,))
    den = f.a - sg * mu * f.beta
    claim(f"k = 1, {name}: G = a - sigma mu beta and h = n_c, so F_n = -n_c / (a - sigma mu beta)",
          zero(G[0][0] - den) and zero(h[0] - f.n_c))
    v1d = den * vc + Mm * sp.Matrix(W[0]) * (-f.n_c)  # (a - σμβ) v
    claim(f"k = 1, {name}: sigma T.v = (sigma Q - mu P) / (a - sigma mu beta)",
          zero(sg * T1.dot(v1d) - (sg * f.Q - mu * f.P)))

# 3 ------------------------------------------------------------------------------------
p1 = sp.Matrix([d1x, d1y])
p2 = sp.Matrix([d2x, d2y])  # reference point r at the origin: d_i = p_i
nu1sq = n1x ** 2 + n1y ** 2
dp = p2 - p1
cross_ = dp[0] * n2y - dp[1] * n2x
dotp = dp[0] * n2x + dp[1] * n2y
claim("det[N1; T1; N2] = -|nu1|^2 ((p2 - p1) x nu2)",
      zero(sp.Matrix([list(N1), list(T1), list(N2)]).det() + nu1sq * cross_))
claim("det[N1; T1; T2] = |nu1|^2 ((p2 - p1) . nu2)",
      zero(sp.Matrix([list(N1), list(T1), list(T2)]).det() - nu1sq * dotp))
claim("both minors vanish only when p2 = p1 (nu2 != 0): cross^2 + dot^2 = |p2-p1|^2 |nu2|^2",
      zero(cross_ ** 2 + dotp ** 2 - (dp.dot(dp)) * (n2x ** 2 + n2y ** 2)))

# 4 ------------------------------------------------------------------------------------
lam1, lam2 = sp.symbols("lambda_1 lambda_2", nonnegative=True)
vv = sp.Matrix(sp.symbols("u_x u_y u_t", real=True))
Lag = (vv - vc).T * B * (vv - vc) / 2 - sp.Matrix([lam1 * N1.dot(vv) + lam2 * N2.dot(vv)])
grad = sp.Matrix([sp.diff(Lag[0], s) for s in vv])
claim("mu = 0: the QP's stationarity B (v - v_c) = lambda_1 N_1 + lambda_2 N_2 is the "
      "damping law with w_i = lambda_i N_i",
      vzero(grad - (B * (vv - vc) - lam1 * N1 - lam2 * N2)))
G0, h0, W0, R0, _ = joint.assignment_system(cs, tuple(vc), il2, [0, 0], ("slide+", "slide-"))
claim("mu = 0: the code's sliding reactions are f_n N (the generator N - sigma 0 T = N)",
      vzero(sp.Matrix(W0[0]) - N1) and vzero(sp.Matrix(W0[1]) - N2))
claim("the QP's Hessian B is positive definite (strictly convex: unique minimizer)",
      all(sp.ask(sp.Q.positive(e)) for e in (b, bt)))

# 5 ------------------------------------------------------------------------------------
r_, l_, F, Fx, Mo = sp.symbols("r l F F_x M", positive=True)
a_, al, be, bb = sp.symbols("a alpha beta b_B", real=True)
NA, TA = contact(r_, 0, -1, 0)
NB, TB = contact(-r_, l_, 1, 0)
g = sp.Matrix([Fx, -F, Mo])
eqs = list(a_ * NA + al * TA + bb * NB + be * TB + g)
sol = sp.solve(eqs, [a_, al, be], dict=True)[0]
claim("Whitney: equilibrium gives a = b + F_x", zero(sol[a_] - (bb + Fx)))
claim("Whitney: alpha = (F + (b l - M)/r)/2", zero(sol[al] - (F + (bb * l_ - Mo) / r_) / 2))
claim("Whitney: beta = ((b l - M)/r - F)/2", zero(sol[be] - ((bb * l_ - Mo) / r_ - F) / 2))
k = l_ / (2 * r_)
conds = [  # expression <= 0 form: cone condition minus the closed form, must be identical
    ((sol[al] - mu * sol[a_]), bb * (k - mu) - (mu * Fx - F / 2 + Mo / (2 * r_))),
    ((-sol[al] - mu * sol[a_]), -bb * (k + mu) - (mu * Fx + F / 2 - Mo / (2 * r_))),
    ((sol[be] - mu * bb), bb * (k - mu) - (F / 2 + Mo / (2 * r_))),
    ((-sol[be] - mu * bb), -bb * (k + mu) - (-F / 2 - Mo / (2 * r_))),
]
claim("Whitney: the four friction-cone conditions |alpha| <= mu a, |beta| <= mu b are the "
      "four linear conditions in b of the docstring", all(zero(e1 - e2) for e1, e2 in conds))
claim("Whitney: the contacts' N, T are those of the walls (A: normal -x; B: normal +x)",
      vzero(NA - sp.Matrix([-1, 0, 0])) and vzero(NB - sp.Matrix([1, 0, -l_])))
eps = sp.symbols("epsilon", positive=True)
coefs = [sp.Poly(sp.expand(e2), bb).coeff_monomial(bb) for _, e2 in conds]
claim("Whitney wedging: with mu = k + epsilon every condition's coefficient of b is negative "
      "(so a large b satisfies all four)",
      all(sp.ask(sp.Q.negative(sp.simplify(c.subs(mu, k + eps)))) for c in coefs))

# 6 ------------------------------------------------------------------------------------
from pathval.motion import joint_modes as cj  # noqa: E402  (the certified forms under proof)

c1 = cj._det3(tuple(T2), tuple(N1), tuple(N2))
c2 = -cj._det3(tuple(T1), tuple(N1), tuple(N2))
c3 = cj._det3(tuple(T1), tuple(T2), tuple(N2))
c4 = -cj._det3(tuple(T1), tuple(T2), tuple(N1))
claim("two slides: c1 T1 + c2 T2 + c3 N1 + c4 N2 = 0 with c1 = det[T2, N1, N2], "
      "c2 = -det[T1, N1, N2] (the code's _det3): on N1.v = N2.v = 0, c1 T1.v + c2 T2.v = 0",
      vzero(c1 * T1 + c2 * T2 + c3 * N1 + c4 * N2))
for m in (2, 3):
    Gs = sp.Matrix(m, m, sp.symbols(f"g0:{m * m}", real=True))
    hs = sp.Matrix(sp.symbols(f"h0:{m}", real=True))
    rows = [[Gs[r, c] for c in range(m)] for r in range(m)]
    det = cj._det(rows)
    D = [cj._det([[(-hs[r]) if c == j else rows[r][c] for c in range(m)] for r in range(m)])
         for j in range(m)]
    claim(f"Cramer ({m} unknowns, the code's _det): det = det G and G (det_j) = -det h",
          zero(det - Gs.det()) and vzero(Gs * sp.Matrix(D) + det * hs))
W2 = [tuple(N1 - mu * T1), tuple(N2 + mu * T2)]
MW2 = sp.Matrix([[w[0], w[1], w[2] * il2] for w in W2]).T
Dsym = sp.Matrix(sp.symbols("D0:2", real=True))
dsym = sp.symbols("det", real=True)
claim("det v = det v_c + M W (det_j): with x = det_j / det, v = v_c + M W x",
      vzero(dsym * vc + MW2 * Dsym - dsym * (vc + MW2 * (Dsym / dsym))))

finish()
