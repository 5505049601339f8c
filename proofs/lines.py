"""Lines, sides, meets and joins: the formulas used by exactgeo.primitives/constructions.

Run: python proofs/lines.py   (exits non-zero if a claim fails; one line per claim)

Conventions (docs/conventions.md): the line (a, b, c) is a x + b y + c = 0, positive side
a x + b y + c > 0; orient2d(p, q, r) = sign((q - p) x (r - p)); J(a) = (-a_y, a_x).
"""

import sys

import sympy as sp

px, py, qx, qy, rx, ry, t = sp.symbols("p_x p_y q_x q_y r_x r_y t", real=True)
a, b, c, a1, b1, c1, a2, b2, c2 = sp.symbols("a b c a1 b1 c1 a2 b2 c2", real=True)
X, Y, W, X2, Y2, W2, X3, Y3, W3 = sp.symbols("X Y W X2 Y2 W2 X3 Y3 W3", real=True)

from _check import claim, finish, zero



def cross2(u, v):
    return u[0] * v[1] - u[1] * v[0]


def cross3(u, v):
    return sp.Matrix(u).cross(sp.Matrix(v))


# the formula of line_through(p, q)
L = (py - qy, qx - px, px * qy - py * qx)


def ev(l, x, y):
    return l[0] * x + l[1] * y + l[2]


orient = cross2((qx - px, qy - py), (rx - px, ry - py))

claim("line_through(p, q) contains p", zero(ev(L, px, py)))
claim("line_through(p, q) contains q", zero(ev(L, qx, qy)))
claim(
    "side(line_through(p, q), r) = orient2d(p, q, r): l(r) == (q - p) x (r - p) identically",
    zero(ev(L, rx, ry) - orient),
)
claim(
    "direction (b, -a) of line_through(p, q) equals q - p",
    zero(L[1] - (qx - px)) and zero(-L[0] - (qy - py)),
)
dx, dy = b, -a  # Line.direction
claim(
    "for every line, J(direction) = J((b, -a)) = (a, b): the normal is the left of the direction",
    zero(-dy - a) and zero(dx - b),
)
claim(
    "the normal points to the positive side: l(x + t (a, b)) = l(x) + t (a^2 + b^2)",
    zero(ev((a, b, c), rx + t * a, ry + t * b) - ev((a, b, c), rx, ry) - t * (a**2 + b**2)),
)
claim(
    "line_through(p, q) = (p, 1) x (q, 1): join of two '+' points is the same oriented line",
    zero((cross3((px, py, 1), (qx, qy, 1)) - sp.Matrix(L)).norm() ** 2),
)
claim(
    "line_through(p, q) has (a, b) = (0, 0) only when p = q (so p != q gives a finite line)",
    sp.solve([L[0], L[1]], [qx, qy], dict=True) == [{qx: px, qy: py}],
)

# meet and join
l1, l2 = (a1, b1, c1), (a2, b2, c2)
M = cross3(l1, l2)
claim("meet(l1, l2) = l1 x l2 lies on l1", zero(sp.Matrix(l1).dot(M)))
claim("meet(l1, l2) = l1 x l2 lies on l2", zero(sp.Matrix(l2).dot(M)))
claim(
    "meet sign: det[l1; l2; R] = meet(l1, l2) . R for every R",
    zero(sp.Matrix([l1, l2, (X, Y, W)]).det() - M.dot(sp.Matrix([X, Y, W]))),
)
claim(
    "meet's W = a1 b2 - a2 b1 = normal1 x normal2 = direction1 x direction2",
    zero(M[2] - cross2((a1, b1), (a2, b2))) and zero(M[2] - cross2((b1, -a1), (b2, -a2))),
)
k = sp.symbols("k", positive=True)
Mpar = cross3(l1, (k * a1, k * b1, c2))
claim(
    "parallel lines meet at infinity: W = 0 and (X, Y) = (c2 - k c1) (b1, -a1)",
    zero(Mpar[2]) and zero(Mpar[0] - (c2 - k * c1) * b1) and zero(Mpar[1] + (c2 - k * c1) * a1),
)
claim(
    "meet of a line with itself (any scale) is the zero vector (DegenerateError)",
    zero(cross3(l1, (t * a1, t * b1, t * c1)).norm() ** 2),
)
P, Qp = (X, Y, W), (X2, Y2, W2)
Jn = cross3(P, Qp)
claim("join(P, Q) = P x Q contains P", zero(Jn.dot(sp.Matrix(P))))
claim("join(P, Q) = P x Q contains Q", zero(Jn.dot(sp.Matrix(Qp))))
claim(
    "join sign: (P x Q) . R = det[P; Q; R]",
    zero(Jn.dot(sp.Matrix([X3, Y3, W3])) - sp.Matrix([P, Qp, (X3, Y3, W3)]).det()),
)
claim(
    "join of P with its antipode is zero (same projective point: DegenerateError)",
    zero(cross3(P, (-X, -Y, -W)).norm() ** 2),
)
# intersection_point: affine (X/W, Y/W) of meet lies on both lines
xi, yi = M[0] / M[2], M[1] / M[2]
claim(
    "intersection_point = (X/W, Y/W) of the meet lies on both lines",
    zero(sp.together(ev(l1, xi, yi))) and zero(sp.together(ev(l2, xi, yi))),
)

# parallel, perpendicular, projection
par = (a, b, -(a * rx + b * ry))
claim("parallel_line_through(l, r) contains r and has normal (a, b)", zero(ev(par, rx, ry)))
perp = (-b, a, b * rx - a * ry)
claim("perpendicular_line_through(l, r) contains r", zero(ev(perp, rx, ry)))
claim(
    "perpendicular line: normal (-b, a) is orthogonal to (a, b) and its direction is (a, b)",
    zero(-b * a + a * b) and perp[1] == a and -perp[0] == b,
)
tt = ev((a, b, c), rx, ry) / (a**2 + b**2)
proj = (rx - tt * a, ry - tt * b)
claim("project_point_on_line(r, l) lies on l", zero(sp.together(ev((a, b, c), *proj))))
claim(
    "r - projection is parallel to the normal (a, b) (orthogonal projection)",
    zero(sp.together(cross2((rx - proj[0], ry - proj[1]), (a, b)))),
)

# the implementation computes exactly these formulas (sample rationals)
sys.path.insert(0, __import__("os").path.dirname(__import__("os").path.dirname(__file__)))
from exactgeo import line_through, meet, orient2d  # noqa: E402
from exactgeo.numbers import Q  # noqa: E402

samples = [((1, 2), (-3, 5), (7, -1)), (("1/3", "2/7"), ("-5/2", "1/9"), ("4", "-11/3"))]
ok = True
for p_, q_, r_ in samples:
    p_, q_, r_ = [tuple(Q(v) for v in pt) for pt in (p_, q_, r_)]
    subs = {px: p_[0], py: p_[1], qx: q_[0], qy: q_[1], rx: r_[0], ry: r_[1]}
    subs = {k_: sp.Rational(str(v)) for k_, v in subs.items()}
    ln = line_through(p_, q_)
    ok &= all(sp.Rational(str(ci)) == Li.subs(subs) for ci, Li in zip(ln.coefficients, L))
    ok &= int(ln.side(r_)) == int(orient2d(p_, q_, r_)) == int(sp.sign(orient.subs(subs)))
    l2_ = line_through(r_, p_)
    m_ = meet(ln, l2_)
    ok &= ln.evaluate(m_) == 0 and l2_.evaluate(m_) == 0
claim("exactgeo's line_through, side and meet agree with these formulas at sample rationals", ok)

finish()
