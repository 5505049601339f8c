"""Signed hulls: Property 3 with signs (paper Appendix A, Fig. 4b).

Run: python proofs/signed_hulls.py   (exits non-zero if a claim fails; one line per claim)

A signed point is a homogeneous vector up to positive scale: "+" point at p = (p, 1),
"-" point at p = (-p, -1). The non-negative combinations of signed points form a cone C in
R^3; its "+" affine piece is {x : (x, 1) in C} and its "-" piece {x : -(x, 1) in C}
(exactgeo.hulls). This script derives what those pieces are.
"""

import os
import sys

import sympy as sp

Ax, Ay, Bx, By, Cx, Cy = sp.symbols("A_x A_y B_x B_y C_x C_y", real=True)
l1, l2, l3 = sp.symbols("lambda1:4", nonnegative=True)
al, be, ga, t, s_ = sp.symbols("alpha beta gamma t s", real=True)
px, py, qx, qy, rx, ry = sp.symbols("p_x p_y q_x q_y r_x r_y", real=True)
W1, W2, W3 = sp.symbols("W1:4", real=True)
s1, s2, s3 = sp.symbols("sigma1:4", real=True)

A = sp.Matrix([Ax, Ay])
B = sp.Matrix([Bx, By])
C = sp.Matrix([Cx, Cy])

from _check import claim, finish, zero



def vzero(v):
    return all(zero(sp.together(e)) for e in v)


def plus(p):
    return sp.Matrix([p[0], p[1], 1])


def minus(p):
    return -plus(p)


def cross2(u, v):
    return u[0] * v[1] - u[1] * v[0]


def affine(v):
    return sp.Matrix([v[0] / v[2], v[1] / v[2]])


# ---- Property 3, same signs --------------------------------------------------------------
S = l1 * plus(A) + l2 * plus(B) + l3 * plus(C)
mu = [l1 / (l1 + l2 + l3), l2 / (l1 + l2 + l3), l3 / (l1 + l2 + l3)]
claim(
    "same sign '+': sum lambda_i (p_i, 1) has W = sum lambda_i > 0 (lambda >= 0, not all 0)",
    zero(S[2] - (l1 + l2 + l3)),
)
claim(
    "... and affine point sum mu_i p_i with mu_i = lambda_i / sum lambda >= 0, sum mu_i = 1: "
    "the convex hull (Property 3); conversely lambda = mu reaches every convex combination",
    vzero(affine(S) - (mu[0] * A + mu[1] * B + mu[2] * C)) and zero(sum(mu) - 1),
)
Sm = l1 * minus(A) + l2 * minus(B) + l3 * minus(C)
claim(
    "same sign '-': the combination is the antipode of the '+' one: W < 0, same affine point "
    "(the '-' copy of the convex hull)",
    vzero(Sm + S) and vzero(affine(Sm) - affine(S)),
)
claim(
    "facets: (p, 1) x (q, 1) . (r, 1) = orient2d(p, q, r), so the cross-product facet normal of "
    "two '+' generators is the hull edge line with the interior on its positive side (CCW)",
    zero(
        plus((px, py)).cross(plus((qx, qy))).dot(plus((rx, ry)))
        - cross2((qx - px, qy - py), (rx - px, ry - py))
    ),
)

# ---- A+ with B- --------------------------------------------------------------------------
lam, mu_ = sp.symbols("lambda mu", nonnegative=True)
V = lam * plus(A) + mu_ * minus(B)
claim("A+ and B-: lambda (A, 1) + mu (-B, -1) has W = lambda - mu", zero(V[2] - (lam - mu_)))
tt = mu_ / (lam - mu_)
claim(
    "W > 0: affine point A + t (A - B) with t = mu/(lambda - mu) >= 0: the '+' ray beyond A "
    "away from B",
    vzero(affine(V) - (A + tt * (A - B))),
)
tp = sp.symbols("t_p", nonnegative=True)
claim(
    "... every t >= 0 is reached (lambda = 1 + t, mu = t gives exactly (A + t (A - B), 1))",
    vzero(V.subs({lam: 1 + tp, mu_: tp}) - plus(A + tp * (A - B))),
)
ss = lam / (mu_ - lam)
claim(
    "W < 0: affine point B + s (B - A) with s = lambda/(mu - lambda) >= 0: the '-' ray beyond B "
    "away from A",
    vzero(affine(V) - (B + ss * (B - A))),
)
claim(
    "... every s >= 0 is reached (lambda = s, mu = 1 + s gives -(B + s (B - A), 1))",
    vzero(V.subs({lam: tp, mu_: 1 + tp}) - minus(B + tp * (B - A))),
)
claim(
    "W = 0 (lambda = mu): the point at infinity in direction A - B",
    vzero(V.subs(mu_, lam) - lam * sp.Matrix([Ax - Bx, Ay - By, 0])),
)
# a point strictly between A and B is in neither piece
a_, m_ = sp.symbols("a m", real=True)
tin = sp.Rational(1, 3)
target = plus(A + tin * (B - A))
sol_p = sp.solve(list(a_ * plus(A) + m_ * minus(B) - target), [a_, m_], dict=True)
target_m = minus(A + tin * (B - A))
sol_m = sp.solve(list(a_ * plus(A) + m_ * minus(B) - target_m), [a_, m_], dict=True)
claim(
    "the segment between A+ and B- is not in the hull: (A + (B - A)/3) as '+' needs mu = -1/3 "
    "< 0, as '-' needs lambda = -2/3 < 0 (A != B generic)",
    sol_p == [{a_: sp.Rational(2, 3), m_: -sp.Rational(1, 3)}]
    and sol_m == [{a_: -sp.Rational(2, 3), m_: sp.Rational(1, 3)}],
)

# ---- Fig. 4b: A+, B+, C- -----------------------------------------------------------------
G = al * plus(A) + be * plus(B) + ga * minus(C)
claim("A+, B+, C-: W = alpha + beta - gamma", zero(G[2] - (al + be - ga)))
Xp = G.subs(ga, al + be - 1)
claim(
    "W = 1 (gamma = alpha + beta - 1 >= 0): x = C + alpha (A - C) + beta (B - C) with "
    "alpha, beta >= 0 and alpha + beta >= 1",
    vzero(Xp - plus(C + al * (A - C) + be * (B - C))),
)
xw = C + al * (A - C) + be * (B - C)
claim(
    "... and orient2d(A, B, x) = (1 - alpha - beta) orient2d(A, B, C): alpha + beta >= 1 is the "
    "side of AB away from C: the '+' piece is the wedge at C beyond AB (vertices A, B; rays "
    "A - C from A and B - C from B)",
    zero(cross2(B - A, xw - A) - (1 - al - be) * cross2(B - A, C - A)),
)
Xm = G.subs(ga, al + be + 1)
claim(
    "W = -1 (gamma = alpha + beta + 1): -(x, 1) with x = C + alpha (C - A) + beta (C - B), "
    "alpha, beta >= 0: the '-' piece is the vertical angle at C (vertex C; rays C - A, C - B)",
    vzero(Xm - minus(C + al * (C - A) + be * (C - B))),
)
X0 = G.subs(ga, al + be)
claim(
    "W = 0 (gamma = alpha + beta): the hull's points at infinity are the directions "
    "alpha (A - C) + beta (B - C)",
    vzero(X0 - sp.Matrix([al * (Ax - Cx) + be * (Bx - Cx), al * (Ay - Cy) + be * (By - Cy), 0])),
)
T = sp.symbols("T", positive=True)
far_m = minus(C + T * (C - A)) / T
far_p = plus(A + T * (A - C)) / T
claim(
    "the '+' piece runs off along A - C and the '-' piece along C - A, yet both reach the same "
    "signed point at infinity (A - C, 0): lim (1/T)(A + T(A - C), 1) = lim -(1/T)(C + T(C - A), 1)",
    vzero(sp.Matrix([sp.limit(e, T, sp.oo) for e in far_p]) - sp.Matrix([Ax - Cx, Ay - Cy, 0]))
    and vzero(sp.Matrix([sp.limit(e, T, sp.oo) for e in far_m]) - sp.Matrix([Ax - Cx, Ay - Cy, 0])),
)

# ---- orientation of signed points --------------------------------------------------------
D = sp.Matrix(
    [
        [W1 * px, W1 * py, W1],
        [W2 * qx, W2 * qy, W2],
        [W3 * rx, W3 * ry, W3],
    ]
).det()
claim(
    "det[P; Q; R] for P = W_P (p, 1) etc. = W_P W_Q W_R orient(p, q, r): the signed orientation "
    "is orient2d times the product of the signs",
    zero(D - W1 * W2 * W3 * cross2((qx - px, qy - py), (rx - px, ry - py))),
)

# ---- the implementation agrees (sample rationals) ---------------------------------------
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from exactgeo import HPoint, Membership, convex_hull, signed_hull_in_dual_plane  # noqa: E402
from exactgeo import signed_orientation, orient2d  # noqa: E402
from exactgeo.numbers import Q  # noqa: E402


def qpt(x, y):
    return (Q(x), Q(y))


def same_dir(u, v):
    return u[0] * v[1] - u[1] * v[0] == 0 and u[0] * v[0] + u[1] * v[1] > 0


ok = True
a_p, b_p, c_p = qpt(0, 0), qpt(4, 1), qpt("3/2", 3)
h = signed_hull_in_dual_plane(
    [HPoint.from_affine(*a_p), HPoint.from_affine(*b_p), HPoint.from_affine(*c_p, sign=-1)]
)
ok &= set(h.plus.vertices) == {a_p, b_p} and h.minus.vertices == (c_p,)
sub = lambda u, v: (u[0] - v[0], u[1] - v[1])  # noqa: E731
rays_p = dict(zip((h.plus.vertices[0], h.plus.vertices[-1]), h.plus.rays))
ok &= same_dir(rays_p[a_p], sub(a_p, c_p)) and same_dir(rays_p[b_p], sub(b_p, c_p))
ok &= all(any(same_dir(r, d) for r in h.minus.rays) for d in (sub(c_p, a_p), sub(c_p, b_p)))
h2 = signed_hull_in_dual_plane([HPoint.from_affine(*a_p), HPoint.from_affine(*b_p, sign=-1)])
ok &= h2.plus.vertices == (a_p,) and same_dir(h2.plus.rays[0], sub(a_p, b_p))
ok &= h2.minus.vertices == (b_p,) and same_dir(h2.minus.rays[0], sub(b_p, a_p))
mid = (Q(2), Q("1/2"))
ok &= h2.plus.contains(mid) is Membership.OUTSIDE and h2.minus.contains(mid) is Membership.OUTSIDE
pts = [qpt(0, 0), qpt(3, 0), qpt(1, 1), qpt(0, 2), qpt(2, 2)]
h3 = signed_hull_in_dual_plane([HPoint.from_affine(*p) for p in pts])
ok &= list(h3.plus.vertices) == convex_hull(pts) and h3.minus.is_empty
P_, Q_, R_ = HPoint(2, 0, -2), HPoint(0, 3, 3), HPoint(-1, -1, 1)
ok &= int(signed_orientation(P_, Q_, R_)) == int(
    orient2d(P_.affine(), Q_.affine(), R_.affine())
) * int(P_.sign) * int(Q_.sign) * int(R_.sign)
claim("exactgeo's signed hull pieces and signed_orientation agree at sample rationals", ok)

finish()
