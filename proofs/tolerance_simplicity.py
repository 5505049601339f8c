"""Claims behind exactgeo.polygons.simplicity_violation_under_tolerance (tolerances that keep polygons
simple). Every vertex moves by a vector of length <= t (source (a)).

1. A moved edge stays within t of its nominal edge: the point at parameter λ moves by
   λ e_p + (1 − λ) e_q, whose length is <= λ|e_p| + (1 − λ)|e_q| <= t. So two
   non-adjacent edges at distance > 2t stay disjoint.
2. For adjacent edges s→u, s→w with A = u − s, B = w − s, the moved vectors are A + α,
   B + β with |α|, |β| <= 2t, and
     cross(A + α, B + β) − cross(A, B) = cross(A, β) + cross(α, B) + cross(α, β),
   likewise for dot; |cross(x, y)|, |dot(x, y)| <= |x||y| (Lagrange's identity), so both
   move by at most 2t|A| + 2t|B| + 4t².
3. (|A| + |B|)² <= 2(|A|² + |B|²), so 2t(|A| + |B|) + 4t² <= 2t·sqrt(2(|A|² + |B|²)) + 4t²,
   and x > 2t·sqrt(2S) + 4t² follows from m = x − 4t² > 0 and m² > 8t²·S.
4. The moved adjacent edges meet away from s' only when cross = 0 and dot > 0; a cross
   that keeps its sign, or a dot that stays negative, excludes it.
"""
import itertools
import random

import sympy as sp

from _check import claim, finish, zero

ax, ay, bx, by, px, py, qx, qy, lam, t, x, S = sp.symbols(
    "a_x a_y b_x b_y alpha_x alpha_y beta_x beta_y lambda t x S", real=True)


def cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def dot(u, v):
    return u[0] * v[0] + u[1] * v[1]


A, B, al, be = (ax, ay), (bx, by), (px, py), (qx, qy)
Aa = (ax + px, ay + py)
Bb = (bx + qx, by + qy)

# 1. convex combination of the endpoint displacements (triangle inequality + weights)
ep = sp.Matrix(sp.symbols("e_px e_py", real=True))
eq = sp.Matrix(sp.symbols("e_qx e_qy", real=True))
mid = lam * ep + (1 - lam) * eq
claim("the point at λ moves by λ e_p + (1 − λ) e_q (affine parametrisation)",
      zero((lam * (sp.Matrix([1, 2]) + ep) + (1 - lam) * (sp.Matrix([3, 4]) + eq)
            - (lam * sp.Matrix([1, 2]) + (1 - lam) * sp.Matrix([3, 4])) - mid)[0]))
rng = random.Random(1)
worst = 0.0
for _ in range(2000):
    T = rng.uniform(0.001, 1)
    a = rng.uniform(0, 2 * 3.141592653589793)
    b = rng.uniform(0, 2 * 3.141592653589793)
    ra, rb, lm = rng.uniform(0, T), rng.uniform(0, T), rng.uniform(0, 1)
    import math
    vx = lm * ra * math.cos(a) + (1 - lm) * rb * math.cos(b)
    vy = lm * ra * math.sin(a) + (1 - lm) * rb * math.sin(b)
    worst = max(worst, math.hypot(vx, vy) - T)
claim("|λ e_p + (1 − λ) e_q| <= t on 2000 random samples", worst <= 1e-12)

# 2. expansion of the perturbed cross and dot, Lagrange's identity
claim("cross(A+α, B+β) − cross(A,B) = cross(A,β) + cross(α,B) + cross(α,β)",
      zero(cross(Aa, Bb) - cross(A, B) - (cross(A, be) + cross(al, B) + cross(al, be))))
claim("dot(A+α, B+β) − dot(A,B) = dot(A,β) + dot(α,B) + dot(α,β)",
      zero(dot(Aa, Bb) - dot(A, B) - (dot(A, be) + dot(al, B) + dot(al, be))))
claim("Lagrange: cross(u,v)² + dot(u,v)² = |u|²|v|² (so each is <= |u||v|)",
      zero(cross(A, B) ** 2 + dot(A, B) ** 2 - dot(A, A) * dot(B, B)))

# 3. (|A| + |B|)^2 <= 2(|A|^2 + |B|^2): the difference is (|A| − |B|)^2
na, nb = sp.symbols("n_A n_B", nonnegative=True)
claim("2(|A|² + |B|²) − (|A| + |B|)² = (|A| − |B|)²",
      zero(2 * (na ** 2 + nb ** 2) - (na + nb) ** 2 - (na - nb) ** 2))
# m > 0 and m^2 > 8 t^2 S  =>  m > 2t sqrt(2S)  (both sides non-negative)
m = sp.Symbol("m", positive=True)
tt = sp.Symbol("t", positive=True)
SS = sp.Symbol("S", nonnegative=True)
claim("for m > 0: m² − 8t²S = (m − 2t√(2S))(m + 2t√(2S)), second factor > 0",
      zero(m ** 2 - 8 * tt ** 2 * SS - (m - 2 * tt * sp.sqrt(2 * SS)) * (m + 2 * tt * sp.sqrt(2 * SS))))

# 4. adjacent segments s'u', s'w' meet away from s' only if collinear and same direction:
# checked on a grid of exact small cases against a parametric intersection
def meet_elsewhere(u, w):
    # segments from the origin to u and to w
    c = cross(u, w)
    if c != 0:
        return False
    return dot(u, w) > 0


ok = True
for u in itertools.product(range(-2, 3), repeat=2):
    for w in itertools.product(range(-2, 3), repeat=2):
        if u == (0, 0) or w == (0, 0):
            continue
        # parametric: exists a, b in (0, 1] with a u = b w
        found = False
        for a in (sp.Rational(k, 4) for k in range(1, 5)):
            for b in (sp.Rational(k, 4) for k in range(1, 5)):
                if a * u[0] == b * w[0] and a * u[1] == b * w[1]:
                    found = True
        if found != meet_elsewhere(u, w):
            ok = False
claim("segments from a common point meet elsewhere iff collinear with positive dot "
      "(5x5 grid)", ok)

finish()
