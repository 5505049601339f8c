"""Claims behind pathval.contacts.canonical (one physical contact however a polygon is drawn).

1. The flat-vertex test of the code: with a = v − u, b = w − v, ``a × b = 0`` and
   ``a · b > 0`` put v on the open segment (u, w): b = k a with k = (a·b)/|a|² > 0, and
   v = u + s (w − u) with s = 1/(1 + k) in (0, 1). Conversely every point of the open
   segment passes the test.
2. A flat vertex kept at its nominal ratio λ of the realized edge (the canonical model)
   moves within the disc of radius t when the edge's ends do: its displacement is
   (1 − λ) e_u + λ e_w, and |(1 − λ) e_u + λ e_w|² <= ((1 − λ)|e_u| + λ|e_w|)²
   (Lagrange's identity: the difference is 2λ(1 − λ)(|e_u||e_w| − e_u·e_w) >= 0). So
   every realization of the canonical model is a realization of the model as drawn (a
   restriction, never an enlargement), and it lies on the realized merged edge, so the
   drawn polygon and the canonical one are the same point set in it.
3. A vertex–edge contact on the merged edge u→w at the ratio μ in [0, 1] is a contact on
   the piece u→v (μ <= s) or v→w (μ >= s), and conversely, at the same point with the
   same normal (the pieces' normals are positive multiples of the merged edge's).
4. The code's glue of two CCW polygons along a shared edge (p→q in one, q→p in the other)
   has the sum of their signed areas (shoelace), so it is CCW; the shared edge's terms
   cancel. Checked on the code's own :func:`pathval.contacts.canonical.glue` with symbolic
   vertices.
"""
import pathlib
import sys

import sympy as sp

from _check import claim, finish, zero

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from pathval.contacts.canonical import glue  # noqa: E402

ux, uy, ax, ay, k, lam, mu = sp.symbols("u_x u_y a_x a_y k lambda mu", real=True)
e1x, e1y, e2x, e2y = sp.symbols("e1_x e1_y e2_x e2_y", real=True)


def cross(p, q):
    return p[0] * q[1] - p[1] * q[0]


def dot(p, q):
    return p[0] * q[0] + p[1] * q[1]


# 1. flat test -> open segment
a = (ax, ay)
b = (k * ax, k * ay)  # cross(a, b) = 0 with a != 0 means b = k a
claim("cross(a, k a) = 0", zero(cross(a, b)))
claim("dot(a, k a) = k |a|^2 (so dot > 0 <=> k > 0)", zero(dot(a, b) - k * dot(a, a)))
v = (ux + ax, uy + ay)
w = (v[0] + b[0], v[1] + b[1])
s = 1 / (1 + k)
claim("v = u + s (w - u) with s = 1/(1+k)",
      zero(v[0] - (ux + s * (w[0] - ux))) and zero(v[1] - (uy + s * (w[1] - uy))))
kp = sp.symbols("kp", positive=True)
claim("k > 0 gives 0 < s < 1", bool(sp.simplify(1 / (1 + kp)) .is_positive)
      and bool(sp.simplify(1 - 1 / (1 + kp)).is_positive))
sp_ = sp.symbols("s", positive=True)
# conversely a point of the open segment: v - u = s d, w - v = (1 - s) d, d = w - u
dx, dy = sp.symbols("d_x d_y", real=True)
A2, B2 = (sp_ * dx, sp_ * dy), ((1 - sp_) * dx, (1 - sp_) * dy)
claim("a point of the open segment has cross 0", zero(cross(A2, B2)))
claim("... and dot s(1-s)|d|^2 (> 0 for 0 < s < 1, d != 0)",
      zero(dot(A2, B2) - sp_ * (1 - sp_) * (dx ** 2 + dy ** 2)))

# 2. a fixed-ratio point moves within the disc
d = ((1 - lam) * e1x + lam * e2x, (1 - lam) * e1y + lam * e2y)
n1, n2 = sp.symbols("n1 n2", nonnegative=True)  # |e_u|, |e_w|
lhs = dot(d, d)
rhs = ((1 - lam) * n1 + lam * n2) ** 2
diff = rhs - lhs
claim("((1-λ)|e_u| + λ|e_w|)² − |(1-λ)e_u + λe_w|² = 2λ(1−λ)(|e_u||e_w| − e_u·e_w)"
      " when n_i² = |e_i|²",
      zero(diff.subs({n1 ** 2: e1x ** 2 + e1y ** 2, n2 ** 2: e2x ** 2 + e2y ** 2})
           - (2 * lam * (1 - lam) * (n1 * n2 - (e1x * e2x + e1y * e2y))
              + (1 - lam) ** 2 * (n1 ** 2 - e1x ** 2 - e1y ** 2)
              + lam ** 2 * (n2 ** 2 - e2x ** 2 - e2y ** 2)).subs(
               {n1 ** 2: e1x ** 2 + e1y ** 2, n2 ** 2: e2x ** 2 + e2y ** 2})))
claim("Lagrange: |e_u|²|e_w|² − (e_u·e_w)² = (e_u × e_w)² >= 0",
      zero((e1x ** 2 + e1y ** 2) * (e2x ** 2 + e2y ** 2) - (e1x * e2x + e1y * e2y) ** 2
           - (e1x * e2y - e1y * e2x) ** 2))
# the realized flat point lies on the realized edge
Ux, Uy, Wx, Wy = sp.symbols("U_x U_y W_x W_y", real=True)
P = (Ux + lam * (Wx - Ux), Uy + lam * (Wy - Uy))
claim("the point at ratio λ of the realized edge is on its line",
      zero(cross((P[0] - Ux, P[1] - Uy), (Wx - Ux, Wy - Uy))))

# 3. contact on the merged edge <=> on a piece: the point at ratio mu of u->w is the point
#    at ratio mu/s of u->v (mu <= s) or (mu - s)/(1 - s) of v->w (mu >= s)
Vx, Vy = Ux + sp_ * (Wx - Ux), Uy + sp_ * (Wy - Uy)
Mx, My = Ux + mu * (Wx - Ux), Uy + mu * (Wy - Uy)
r1 = mu / sp_
claim("ratio mu of u->w is ratio mu/s of u->v",
      zero(Mx - (Ux + r1 * (Vx - Ux))) and zero(My - (Uy + r1 * (Vy - Uy))))
r2 = (mu - sp_) / (1 - sp_)
claim("ratio mu of u->w is ratio (mu-s)/(1-s) of v->w",
      zero(Mx - (Vx + r2 * (Wx - Vx))) and zero(My - (Vy + r2 * (Wy - Vy))))
claim("the pieces' directions are s and (1-s) times the merged edge's (same normal)",
      zero((Vx - Ux) - sp_ * (Wx - Ux)) and zero((Wx - Vx) - (1 - sp_) * (Wx - Ux)))


# 4. the code's glue: areas add
def area2(poly):
    n = len(poly)
    return sp.expand(sum(cross(poly[i], poly[(i + 1) % n]) for i in range(n)))


pts = sp.symbols("x0:7 y0:7", real=True)
X, Y = pts[:7], pts[7:]
V = [(X[i], Y[i]) for i in range(7)]
A = [V[0], V[1], V[2], V[3]]          # edge V1 -> V2 shared
B = [V[2], V[1], V[4], V[5], V[6]]    # edge V2 -> V1
g = glue(A, B)
claim("glue finds the shared edge and drops it", g is not None and len(g) == len(A) + len(B) - 2)
claim("glued polygon is A up to p, then B from p round to q, then the rest of A",
      list(g) == [V[0], V[1], V[4], V[5], V[6], V[2], V[3]])
claim("shoelace: area(glue(A, B)) = area(A) + area(B)", zero(area2(g) - area2(A) - area2(B)))
claim("no shared edge: glue returns None", glue(A, [V[4], V[5], V[6]]) is None)

finish()
