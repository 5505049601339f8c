"""The dual map (Appendix A) and the signed dual points of wrenches.

Run: python proofs/duality.py   (exits non-zero if a claim fails; one line per claim)

Conventions (docs/conventions.md): Property 1 maps the line (a, b, c) to the homogeneous
point with the same coefficient vector; a wrench is w = (f_x, f_y, tau); its line of action
is (f_y, -f_x, -tau); its signed dual point is H(w) = (-f_y, f_x, tau).
"""

import os
import sys

import sympy as sp

fx, fy, tau, a, b, c = sp.symbols("f_x f_y tau a b c", real=True)
X, Y, W, x, y = sp.symbols("X Y W x y", real=True)
nx, ny, nt, ux, uy, ut = sp.symbols("n_x n_y n_t u_x u_y u_t", real=True)
dx, dy, s = sp.symbols("d_x d_y s", real=True)
spos = sp.symbols("s_pos", positive=True)
vx, vy = sp.symbols("nu_x nu_y", real=True)

from _check import claim, finish, vzero, zero




Hm = sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])  # H(w) = Hm w


def H(v):
    return Hm * sp.Matrix(v)


w = sp.Matrix([fx, fy, tau])
l = sp.Matrix([a, b, c])
P = sp.Matrix([X, Y, W])

# Property 1 and the dual map
cc = sp.symbols("c_nz", nonzero=True)
claim(
    "Property 1 is the homogeneous identity: (a/c, b/c, 1) = (a, b, c)/c, so the dual point "
    "of (a, b, c) is HPoint(a, b, c) (same vector), '+' when c > 0",
    vzero(sp.Matrix([a / cc, b / cc, 1]) * cc - sp.Matrix([a, b, cc])),
)
claim(
    "dual_line of the '+' point p = (x, y, 1) is the line p . X + 1 = 0 (polarity)",
    zero(sp.Matrix([x, y, 1]).dot(sp.Matrix([X, Y, 1])) - (x * X + y * Y + 1)),
)
claim(
    "involution on affine points: p -> line p . X + 1 = 0 -> Property 1 point (p_x/1, p_y/1) = p",
    zero((x * 1) / 1 - x) and zero((y * 1) / 1 - y),
)
claim(
    "incidence and sides are preserved: dual_line(P) . dual_point(l) = l . P",
    zero(P.dot(l) - l.dot(P)),
)
claim(
    "the side of the antipode is the opposite side: l . (-P) = -(l . P)",
    zero(l.dot(-P) + l.dot(P)),
)
claim(
    "lines through the origin (c = 0) map to points at infinity (W = 0)",
    sp.Matrix([a, b, 0])[2] == 0,
)

# H is a rotation
claim("H is orthogonal: H^T H = I", Hm.T * Hm == sp.eye(3))
claim("H has determinant +1", Hm.det() == 1)
th = sp.symbols("theta", real=True)
Rz = sp.Matrix([[sp.cos(th), -sp.sin(th), 0], [sp.sin(th), sp.cos(th), 0], [0, 0, 1]])
claim("H is the rotation by +90 degrees about the tau axis", Rz.subs(th, sp.pi / 2) == Hm)
claim(
    "inverse: (X, Y, W) -> (f_x, f_y, tau) = (Y, -X, W) undoes H",
    vzero(sp.Matrix([H(w)[1], -H(w)[0], H(w)[2]]) - w),
)
u = sp.Matrix([ux, uy, ut])
n = sp.Matrix([nx, ny, nt])
claim(
    "H preserves dot and cross products: H(n) . H(w) = n . w and H(u x n) = H(u) x H(n)",
    zero(H(n).dot(H(w)) - n.dot(w)) and vzero(H(u.cross(n)) - H(u).cross(H(n))),
)

# the line of action and its dual point
loa = sp.Matrix([fy, -fx, -tau])
claim(
    "line of action {x : x cross f = tau} is the line (f_y, -f_x, -tau)",
    zero((x * fy - y * fx - tau) - loa.dot(sp.Matrix([x, y, 1]))),
)
claim(
    "the oriented line (f_y, -f_x, -tau) has direction (b, -a) = -f (not +f)",
    zero(loa[1] - (-fx)) and zero(-loa[0] - (-fy)),
)
claim(
    "Property 1 on the line of action gives the vector -H(w): the same projective point",
    vzero(loa + H(w)),
)
claim(
    "... with affine point (-f_y/tau, f_x/tau) = affine point of H(w) (sign label: sign of tau)",
    zero(loa[0] / loa[2] - H(w)[0] / H(w)[2]) and zero(loa[1] / loa[2] - H(w)[1] / H(w)[2]),
)
claim(
    "dual_point(-line_of_action(w)) = H(w) exactly (the line directed along f)",
    vzero(-loa - H(w)),
)
Fp = sp.Matrix([H(w)[0] / tau, H(w)[1] / tau])
fvec = sp.Matrix([fx, fy])
x0 = -tau * sp.Matrix([-fy, fx]) / (fx**2 + fy**2)  # foot of the perpendicular from O
claim(
    "x0 = -tau J(f)/|f|^2 is the foot of the perpendicular from O on the line of action",
    zero(sp.together(x0[0] * fy - x0[1] * fx - tau)) and zero(sp.together(x0.dot(fvec))),
)
claim(
    "F' = -x0/|x0|^2: on the normal through O, distance 1/d, on the far side of O (Fig. 4a)",
    vzero((Fp + x0 / x0.dot(x0)).applyfunc(sp.together)),
)
claim(
    "pure torque (f = 0): line of action is the line at infinity (0, 0, -tau), dual point "
    "(0, 0, tau) = the origin with the sign of tau",
    vzero(loa.subs({fx: 0, fy: 0}) - sp.Matrix([0, 0, -tau]))
    and vzero(H(w).subs({fx: 0, fy: 0}) - sp.Matrix([0, 0, tau])),
)

# the paper's §3.2 formula


def paper(wv, abs_tau):
    return sp.Matrix([wv[1] / abs_tau, -wv[0] / abs_tau])


Fprop1 = lambda t_: sp.Matrix([-fy / t_, fx / t_])  # noqa: E731
claim(
    "§3.2 formula (f_y/|tau|, -f_x/|tau|) equals Property 1 when tau < 0",
    vzero(paper(w, spos) - Fprop1(-spos)),
)
claim(
    "§3.2 formula is the mirror -F' of Property 1 when tau > 0",
    vzero(paper(w, spos) + Fprop1(spos)),
)
claim(
    "for tau > 0 the two differ unless f = 0 (difference 2 F')",
    vzero(paper(w, spos) - Fprop1(spos) - 2 * sp.Matrix([fy / spos, -fx / spos])),
)

# Proposition 3
claim(
    "Prop. 3: n . w = H(n) . H(w), so w is in {n . w = 0} iff H(w) is on the line with "
    "coefficients H(n), and {n . w > 0} maps to that line's positive side",
    zero(H(n).dot(H(w)) - n.dot(w)),
)
Hn = H(n)
claim(
    "Prop. 3: Property 1 applied to the line H(n) gives the affine point of H(n), the signed "
    "dual point of the normal n: N' is the dual point of pi'",
    zero(Hn[0] / Hn[2] - (-ny / nt)) and zero(Hn[1] / Hn[2] - nx / nt),
)

# step (1) of Dual-plane-partition: t_r = (d_y, -d_x, 1)
tr = sp.Matrix([dy, -dx, 1])
claim(
    "step (1): H(t_r) = (d_x, d_y, 1): the '+' point at the contact point d = p - r",
    vzero(H(tr) - sp.Matrix([dx, dy, 1])),
)
claim(
    "step (1) fails with the §3.2 formula: it maps t_r (tau = 1 > 0) to -d, not d",
    vzero(paper(tr, 1) - sp.Matrix([-dx, -dy])),
)
claim(
    "Pi_f = {w . t_r = 0} is the set of wrenches whose line of action passes through p: "
    "w . t_r = -(line_of_action(w) at d)",
    zero(w.dot(tr) + loa.dot(sp.Matrix([dx, dy, 1]))),
)
claim(
    "step (3): the dual line of Pi_f (coefficients H(t_r)) is the dual line of the point d",
    vzero(H(tr) - sp.Matrix([dx, dy, 1])),
)
# with the §3.2 formula the forces through p do not stay on one line: tau > 0 flips them
w_pos = sp.Matrix([1, 2, 0])
w_pos[2] = -(w_pos[0] * dy - w_pos[1] * dx)  # make w . t_r = 0
sub = {dx: 3, dy: 1}
wp = w_pos.subs(sub)  # tau = -(1*1 - 2*3) = 5 > 0
Fpaper = paper(wp, abs(wp[2]))
claim(
    "§3.2 formula: a force through p with tau > 0 maps off the dual line d . x + 1 = 0 "
    f"(sample w = {tuple(wp)}, d = (3, 1))",
    wp[2] > 0 and (3 * Fpaper[0] + 1 * Fpaper[1] + 1) != 0,
)
claim(
    "... while Property 1 puts it on that line",
    zero(3 * (-wp[1] / wp[2]) + 1 * (wp[0] / wp[2]) + 1),
)
# steps (2) and (5)
Nw = sp.Matrix([vx, vy, dx * vy - dy * vx])  # N = (nu, d x nu)
claim(
    "step (2): the line of action of N passes through the contact point d, along nu",
    zero(sp.Matrix([Nw[1], -Nw[0], -Nw[2]]).dot(sp.Matrix([dx, dy, 1]))),
)
claim("N . t_r = 0 (N lies in Pi_f)", zero(Nw.dot(tr)))
tp = Nw.cross(tr)
claim(
    "step (5): meet(Line H(n), Line H(t_r)) = H(n) x H(t_r) = H(n x t_r) = H(t_p) (t_p = n x t_r)",
    vzero(H(Nw).cross(H(tr)) - H(tp)),
)

# the implementation computes exactly these maps (sample rationals)
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from exactgeo import (  # noqa: E402
    HPoint,
    Line,
    dual,
    line_of_action,
    meet,
    paper_main_text_dual,
    plane_dual_line,
    wrench_dual,
    wrench_from_dual,
)
from exactgeo.numbers import Q  # noqa: E402

ok = True
for wv in [(1, 2, 3), ("-1/3", "5/7", "-2"), (0, 0, 4), (2, -1, 0)]:
    wq = tuple(Q(v) for v in wv)
    Hw = wrench_dual(wq)
    ok &= Hw.coordinates == (-wq[1], wq[0], wq[2])
    ok &= wrench_from_dual(Hw) == wq
    ok &= line_of_action(wq).coefficients == (wq[1], -wq[0], -wq[2])
    ok &= dual(-line_of_action(wq)) == Hw and dual(dual(Hw)) == Hw
    ok &= plane_dual_line(wq).coefficients == Hw.coordinates
    if wq[2] < 0:
        ok &= paper_main_text_dual(wq) == Hw.affine()
    elif wq[2] > 0:
        ax_, ay_ = Hw.affine()
        ok &= paper_main_text_dual(wq) == (-ax_, -ay_)
d_ = (Q(3), Q("-1/2"))
tr_q = (d_[1], -d_[0], Q(1))
ok &= wrench_dual(tr_q) == HPoint.from_affine(*d_)
nu_ = (Q(0), Q(1))
N_q = (nu_[0], nu_[1], d_[0] * nu_[1] - d_[1] * nu_[0])
tp_q = (
    N_q[1] * tr_q[2] - N_q[2] * tr_q[1],
    N_q[2] * tr_q[0] - N_q[0] * tr_q[2],
    N_q[0] * tr_q[1] - N_q[1] * tr_q[0],
)
ok &= meet(plane_dual_line(N_q), plane_dual_line(tr_q)) == wrench_dual(tp_q)
ok &= isinstance(plane_dual_line(N_q), Line)
claim("exactgeo's duality functions compute exactly these maps at sample rationals", ok)

finish()
