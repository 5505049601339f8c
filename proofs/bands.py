"""Derivations behind exactgeo/bands.py (paper Section 4.3, Figure 3; Appendix A, Property 2).

Notation: the dual point X = (X1, X2) is the dual of the line {x : X.x + 1 = 0}; the point p
is the dual of the line {X : X.p + 1 = 0}. For the vertices p_i of a convex polygon P,
f_i(X) = X.p_i + 1; for the extreme directions u0, u1 of a cone (CCW angle in [0, pi)),
g_k(X) = X.u_k. J(a) = (-a_y, a_x).

Claims checked (one line each):
  1. X.p + 1 is affine in p: its value at a convex combination of the vertices is the same
     combination of the vertex values, so its range over P is [min_i f_i, max_i f_i].
  2. PointBand witness: if f_i <= 0 <= f_j (not both 0) then p* = (f_j p_i - f_i p_j)/(f_j - f_i)
     is a convex combination of p_i, p_j with X.p* + 1 = 0.
  3. A line through p with direction u, not through the origin, has the dual point X with
     X.p + 1 = 0 and X.u = 0; conversely such an X has a dual line through p with direction
     J(X), parallel to u.
  4. Direction condition: X.((1-t) u0 + t u1) = 0 for some t in [0, 1] iff g0 g1 <= 0; the
     witness direction b u0 - a u1 (a = g0, b = g1) is orthogonal to X.
  5. Interior of PointBand: f_i(t X) = t f_i(X) + (1 - t) (segments from the origin, where all
     f_i = 1); f_i is affine along segments; if 0 is in P, then not all f_i <= 0.
  6. Sign-pattern enumeration (n = 1..4 vertices, proper and fixed cones): the piece
     representations used by bands.py (closed cover, open complement, closed non-interior,
     disjoint drawing pieces) agree with the definitions, and a point where no f_i, g_k
     vanishes is interior or exterior (the boundary lies on the lines f_i = 0, g_k = 0).
  7. The boundary lines: f_i = 0 is the dual line (p_i, 1) of the vertex p_i; g_k = 0 is the
     dual line of the point at infinity (u_k, 0) and holds the dual point of every line of
     direction u_k; the corner f_i = g_k = 0 is the dual point of the line through p_i with
     direction u_k. For a segment, the apex f_0 = f_1 = 0 of the double wedge is the dual
     point of the segment's supporting line.
  8. Property 2: the dual points of the pencil of lines through p with directions in the cone
     lie on the dual line of p and fill exactly the segment [A', B'] when J(u0).p and J(u1).p
     have the same strict sign; with opposite signs a line of the pencil passes through the
     origin (the dual set is unbounded).
  9. Centroid lemma: an affine function at the centroid of points equals the mean of its
     values there (so it is > 0 at the centroid unless it is 0 at every point, when it is
     >= 0 at all of them).
"""

import itertools
import sys

import sympy as sp

FAILURES = []


def claim(name, ok):
    ok = bool(ok)
    print(f"{'PASS' if ok else 'FAIL'}: {name}")
    if not ok:
        FAILURES.append(name)


def zero(expr):
    return sp.simplify(sp.expand(expr)) == 0


X1, X2 = sp.symbols("X1 X2", real=True)
X = sp.Matrix([X1, X2])


def J(a):
    return sp.Matrix([-a[1], a[0]])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


# ---- 1. affinity ------------------------------------------------------------------------
ps = [sp.Matrix(sp.symbols(f"p{i}x p{i}y", real=True)) for i in range(3)]
l0, l1 = sp.symbols("l0 l1", real=True)
lam = [l0, l1, 1 - l0 - l1]
pc = sum((lam[i] * ps[i] for i in range(3)), sp.zeros(2, 1))
f = [dot(X, ps[i]) + 1 for i in range(3)]
claim(
    "1. X.p+1 at a convex combination = the combination of the vertex values (range = [min f_i, max f_i])",
    zero(dot(X, pc) + 1 - sum(lam[i] * f[i] for i in range(3))),
)

# ---- 2. PointBand witness ------------------------------------------------------------------
fi, fj = sp.symbols("f_i f_j", real=True)
pi_, pj_ = ps[0], ps[1]
# f as a function of p is affine, so f(p*) = w_i f_i + w_j f_j with the same weights
wi, wj = fj / (fj - fi), -fi / (fj - fi)
s, t = sp.symbols("s t", nonnegative=True)
ok2 = zero(wi + wj - 1) and zero(wi * fi + wj * fj)
# with f_i = -s <= 0 <= f_j = t, s + t > 0: both weights are in [0, 1]
wi_st, wj_st = wi.subs({fi: -s, fj: t}), wj.subs({fi: -s, fj: t})
ok2 = ok2 and sp.simplify(wi_st - t / (s + t)) == 0 and sp.simplify(wj_st - s / (s + t)) == 0
pstar = (fj * pi_ - fi * pj_) / (fj - fi)
# with f_i, f_j the values at p_i, p_j, X.p* + 1 vanishes identically
subs_f = {fi: dot(X, pi_) + 1, fj: dot(X, pj_) + 1}
ok2 = ok2 and zero(sp.together((dot(X, pstar) + 1).subs(subs_f)) * 1)
claim("2. p* = (f_j p_i - f_i p_j)/(f_j - f_i) has weights t/(s+t), s/(s+t) in [0,1] and X.p*+1 = 0", ok2)

# ---- 3. line <-> dual point ---------------------------------------------------------------
px, py, ux, uy = sp.symbols("px py ux uy", real=True)
p = sp.Matrix([px, py])
u = sp.Matrix([ux, uy])
n = J(u)  # normal of the line through p with direction u
c = -dot(n, p)  # line n.x + c = 0; c != 0 iff the line misses the origin
Xd = n / c
ok3 = zero(sp.together(dot(Xd, p) + 1)) and zero(sp.together(dot(Xd, u)))
ok3 = ok3 and zero(c + cross(u, p))  # c = -cross(u, p): zero iff the line passes through 0
# converse: X.p+1 = 0 means p is on the dual line of X; its direction J(X) is orthogonal to X
ok3 = ok3 and zero(dot(X, J(X)))
claim("3. line through p with direction u (c = -cross(u,p) != 0) <-> X with X.p+1 = 0, X.u = 0", ok3)

# ---- 4. direction condition ---------------------------------------------------------------
u0 = sp.Matrix(sp.symbols("u0x u0y", real=True))
u1 = sp.Matrix(sp.symbols("u1x u1y", real=True))
tt = sp.symbols("t", real=True)
a, b = dot(X, u0), dot(X, u1)
ut = (1 - tt) * u0 + tt * u1
A_, B_ = sp.symbols("a b", real=True)
lin = (1 - tt) * A_ + tt * B_
ok4 = zero(dot(X, ut) - lin.subs({A_: a, B_: b}))
troot = sp.solve(sp.Eq(lin, 0), tt)[0]  # a / (a - b)
ok4 = ok4 and zero(troot - A_ / (A_ - B_))
# t* in [0, 1] iff a, b have opposite signs or one is 0: a = -s, b = t (s, t >= 0)
ok4 = ok4 and sp.simplify(troot.subs({A_: -s, B_: t}) - s / (s + t)) == 0
ok4 = ok4 and zero(dot(X, b * u0 - a * u1))
claim("4. X.u(t) = (1-t) g0 + t g1 vanishes on [0,1] iff g0 g1 <= 0; b u0 - a u1 is orthogonal to X", ok4)

# ---- 5. interior of PointBand ---------------------------------------------------------------
tt2 = sp.symbols("tau", real=True)
ok5 = zero((dot(tt2 * X, pi_) + 1) - (tt2 * (dot(X, pi_) + 1) + (1 - tt2)))
Y = sp.Matrix(sp.symbols("Y1 Y2", real=True))
ok5 = ok5 and zero(
    dot((1 - tt2) * X + tt2 * Y, pi_) + 1 - ((1 - tt2) * (dot(X, pi_) + 1) + tt2 * (dot(Y, pi_) + 1))
)
# 0 = sum lam_i p_i  =>  sum lam_i f_i(X) = 1 > 0
p2 = -(lam[0] * ps[0] + lam[1] * ps[1]) / lam[2]  # forces the combination to be 0
comb = sum(lam[i] * (dot(X, [ps[0], ps[1], p2][i]) + 1) for i in range(3))
ok5 = ok5 and zero(sp.together(comb) - 1)
claim(
    "5. f_i(tX) = t f_i(X) + 1 - t, f_i affine on segments, 0 in P => sum lam_i f_i = 1 "
    "(so interior = {min f < 0 < max f})",
    ok5,
)

# ---- 6. sign-pattern enumeration ---------------------------------------------------------------
# A point's membership depends only on the signs of f_1..f_n, g0, g1. Enumerate every sign
# vector (a superset of the realisable ones) and compare the piece representations used by
# exactgeo/bands.py with the definitions. Pieces are lists of (index, sense, strict):
# value[index] * sense >= 0, or > 0 when strict.


def holds(sv, piece):
    for idx, sense, strict in piece:
        v = sv[idx] * sense
        if v < 0 or (strict and v == 0):
            return False
    return True


def pieces_for(n, with_g, fixed):
    F = list(range(n))
    G0, G1 = n, n + 1
    factors = []
    if with_g:
        factors.append([[(G0, 1, False), (G0, -1, False)]] if fixed else
                       [[(G0, -1, False), (G1, 1, False)], [(G0, 1, False), (G1, -1, False)]])
    factors.append([[(i, -1, False)] for i in F])
    factors.append([[(j, 1, False)] for j in F])
    out = [[(i, 1, True) for i in F], [(i, -1, True) for i in F]]
    nonint = [[(i, 1, False) for i in F], [(i, -1, False) for i in F]]
    if with_g:
        out += [[(G0, 1, True), (G1, 1, True)], [(G0, -1, True), (G1, -1, True)]]
        nonint += [[(G0, 1, False), (G1, 1, False)], [(G0, -1, False), (G1, -1, False)]]
    return factors, out, nonint


ok6 = True
count = 0
for n in range(1, 5):
    for with_g, fixed in [(False, False), (True, False), (True, True)]:
        factors, out, nonint = pieces_for(n, with_g, fixed)
        ng = 2 if with_g else 0
        for sv in itertools.product((-1, 0, 1), repeat=n + ng):
            if fixed and sv[n] != sv[n + 1]:
                continue  # g1 is a positive multiple of g0
            fv = sv[:n]
            closed = min(fv) <= 0 <= max(fv)
            interior = min(fv) < 0 < max(fv)
            if with_g:
                closed = closed and sv[n] * sv[n + 1] <= 0
                interior = interior and sv[n] * sv[n + 1] < 0
            cover = any(
                all(holds(sv, pc) for pc in choice) for choice in itertools.product(*factors)
            )
            ok6 = ok6 and cover == closed
            ok6 = ok6 and any(holds(sv, pc) for pc in out) == (not closed)
            ok6 = ok6 and any(holds(sv, pc) for pc in nonint) == (not interior)
            if 0 not in sv:
                ok6 = ok6 and (interior or not closed)
            # drawing pieces: (i, j) with f_i the max, f_j the min, f_i >= 0 >= f_j
            if n == 1:
                draw = fv[0] == 0
            else:
                draw = any(
                    fv[i] == max(fv) and fv[j] == min(fv) and fv[i] >= 0 >= fv[j]
                    for i in range(n) for j in range(n) if i != j
                )
            if with_g:
                draw = draw and sv[n] * sv[n + 1] <= 0
            ok6 = ok6 and draw == closed
            count += 1
claim(f"6. piece representations = definitions on all {count} sign vectors; no-zero => interior or exterior", ok6)

# ---- 7. boundary lines ---------------------------------------------------------------------
# f_i = 0 is the line with coefficient vector (p_i, 1): the dual line of p_i (Property 1)
ok7 = zero(dot(X, pi_) + 1 - (pi_[0] * X1 + pi_[1] * X2 + 1))
# every line with direction u has its dual point on u.X = 0 (claim 3), the dual line of (u, 0)
ok7 = ok7 and zero(sp.together(dot(Xd, u)))
# corner f_i = 0 = g_k: the dual point of the line through p_i with direction u_k
sol = sp.solve([dot(X, p) + 1, dot(X, u)], [X1, X2], dict=True)[0]
ok7 = ok7 and zero(sp.together(sol[X1] - Xd[0])) and zero(sp.together(sol[X2] - Xd[1]))
# apex of the double wedge of a segment [p0, p1]: dual point of the line through p0, p1
q0 = sp.Matrix(sp.symbols("q0x q0y", real=True))
q1 = sp.Matrix(sp.symbols("q1x q1y", real=True))
apex = sp.solve([dot(X, q0) + 1, dot(X, q1) + 1], [X1, X2], dict=True)[0]
line = (q0[1] - q1[1], q1[0] - q0[0], q0[0] * q1[1] - q0[1] * q1[0])  # l(q0, q1)
ok7 = ok7 and zero(sp.together(apex[X1] - line[0] / line[2]))
ok7 = ok7 and zero(sp.together(apex[X2] - line[1] / line[2]))
claim("7. boundary lines: f_i=0 is dual of p_i, g_k=0 holds duals of direction-u_k lines; corners and apex are duals", ok7)

# ---- 8. Property 2 -----------------------------------------------------------------------------
c0, c1 = cross(u0, p), cross(u1, p)  # = J(u_k).p; the line through p, dir u_k, misses 0 iff != 0


def dual_of_line_through(pp, uu):
    nn = J(uu)
    return nn / (-dot(nn, pp))


Xt = dual_of_line_through(p, ut)
Ad, Bd = dual_of_line_through(p, u0), dual_of_line_through(p, u1)
ok8 = zero(sp.together(dot(Xt, p) + 1))
ss = tt * c1 / ((1 - tt) * c0 + tt * c1)
ok8 = ok8 and all(zero(sp.together(Xt[k] - ((1 - ss) * Ad[k] + ss * Bd[k]))) for k in range(2))
# s(t) in [0,1] for t in [0,1] when c0, c1 > 0 (or both < 0): s = t c1 / ((1-t) c0 + t c1)
C0, C1 = sp.symbols("C0 C1", positive=True)
tp = sp.symbols("tp", nonnegative=True)
s_pos = (tp * C1 / ((1 - tp) * C0 + tp * C1))
ok8 = ok8 and sp.simplify((1 - s_pos) - (1 - tp) * C0 / ((1 - tp) * C0 + tp * C1)) == 0
# converse: every s in [0,1] comes from t = s c0 / ((1-s) c1 + s c0), also in [0,1]
sv_ = sp.symbols("sv", real=True)
t_of_s = sv_ * c0 / ((1 - sv_) * c1 + sv_ * c0)
ok8 = ok8 and zero(sp.together(ss.subs(tt, t_of_s) - sv_))
# opposite signs: the denominator (1-t) c0 + t c1 = J(u(t)).p vanishes at t = c0/(c0 - c1) in (0,1)
ok8 = ok8 and zero(((1 - tt) * c0 + tt * c1) - cross(ut, p))
ok8 = ok8 and zero(sp.together(((1 - tt) * c0 + tt * c1).subs(tt, c0 / (c0 - c1))))
claim("8. Property 2: pencil duals lie on p's dual line and fill [A', B'] iff J(u0).p, J(u1).p have one strict sign", ok8)

# ---- 9. centroid lemma ---------------------------------------------------------------------
ha, hb, hc = sp.symbols("ha hb hc", real=True)
pts = [sp.Matrix(sp.symbols(f"v{i}x v{i}y", real=True)) for i in range(4)]
h = lambda q: ha * q[0] + hb * q[1] + hc  # noqa: E731
cen = sum(pts, sp.zeros(2, 1)) / 4
claim("9. centroid lemma: h(centroid) = mean of h at the points", zero(h(cen) - sum(h(q) for q in pts) / 4))

if FAILURES:
    print(f"{len(FAILURES)} claim(s) failed")
    sys.exit(1)
print("all claims hold")
