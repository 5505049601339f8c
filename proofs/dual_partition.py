"""The dual-plane partition of §4.2, steps (1)-(8), in our conventions, and its
equivalence with the exact damping solution.

Run: python proofs/dual_partition.py   (exits non-zero if a claim fails; one line per claim)

Conventions (docs/conventions.md): H(w) = (−f_y, f_x, τ); the wrench-space plane
{w : n·w = 0} is the dual-plane line H(n), positive side {n·w > 0} (Proposition 3);
Property 1 maps the line (a, b, c) to the point with the same coefficient vector.
Mechanics as in proofs/contact_modes.py: B = diag(b, b, b_θ), A = B⁻¹, L² = b_θ/b,
N = (ν, d×ν), T = (t̂, d×t̂), t_r = (d_y, −d_x, 1), e_r = B t_r, e_p = (bAN) × t_r.

The metric matters. The paper's frame is orthogonal in the damping metric, so the planes
are Π_f = {w : w·t_r = 0}, Π_t = {w : N·A·w = 0}, Π_r = {w : w·A e_p = 0}, and the frame
directions are the wrenches e_r, N, e_p. Steps (1)-(8) then hold literally when b_θ = b
(L = 1); in general each "dual" of steps (2)-(5) is the polarity in the circle of radius 1/L
(point (X, Y, W) <-> line (X, Y, W/L²)), for which T'_r, T'_p, N' form a self-polar
triangle, and T'_r is the point p/L² (claims below).
"""

import itertools
from fractions import Fraction as Fr

import sympy as sp

from _check import claim, finish, vzero, zero




def proportional(u, w, positive=True):
    """u = k w with k > 0 (positive) or k != 0; checked by the cross product and a ratio."""
    if not vzero(sp.Matrix(u).cross(sp.Matrix(w))):
        return False
    for i in range(3):
        if not zero(w[i]):
            k = sp.simplify(u[i] / w[i])
            return (k.is_positive is True) if positive else not zero(k)
    return False


dx, dy, nx, ny, mu = sp.symbols("d_x d_y nu_x nu_y mu", real=True)
b, bt, L = sp.symbols("b b_theta L", positive=True)
Hm = sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])


def H(w):
    return Hm * sp.Matrix(w)


N = sp.Matrix([nx, ny, dx * ny - dy * nx])
T = sp.Matrix([ny, -nx, dx * (-nx) - dy * ny])
t_r = sp.Matrix([dy, -dx, 1])
B = sp.diag(b, b, bt)
A = B.inv()
e_r = B * t_r
bAN = b * A * N
e_p = bAN.cross(t_r)
t_p = A * e_p
Fp, Fm = N + mu * T, N - mu * T

u = sp.Matrix(sp.symbols("u0:3", real=True))
z = sp.Matrix(sp.symbols("z0:3", real=True))
claim("H is a rotation: H(u) x H(z) = H(u x z) and H(u) . H(z) = u . z",
      vzero(H(u).cross(H(z)) - H(u.cross(z))) and zero(H(u).dot(H(z)) - u.dot(z)))


def polar_rho(P):
    """Polarity in the circle of radius 1/L: point (X, Y, W) -> line (X, Y, W b/b_theta)."""
    return sp.Matrix([P[0], P[1], P[2] * b / bt])


# (1) ----------------------------------------------------------------------------------
Tr = H(e_r)
claim("(1) T'_r = H(B t_r) = (b d_x, b d_y, b_theta): the '+' point p/L^2 (relative to r)",
      vzero(Tr - sp.Matrix([b * dx, b * dy, bt])))
claim("(1) T'_r coincides with the contact point p iff L = 1: T'_r - p = p (1/L^2 - 1)",
      vzero(sp.Matrix([Tr[0] / Tr[2] - dx, Tr[1] / Tr[2] - dy]) - sp.Matrix([dx, dy]) * (b / bt - 1)))
claim("(1) the Property 1 pole of pi'_f, H(t_r) = (d_x, d_y, 1), is the contact point p itself",
      vzero(H(t_r) - sp.Matrix([dx, dy, 1])))

# (2) ----------------------------------------------------------------------------------
Np = H(N)
qx, qy = dx + nx, dy + ny  # the line through p, then p + ν (normal to the edge)
line_normal = sp.Matrix([dy - qy, qx - dx, dx * qy - dy * qx])
claim("(2) N' = H(N) is exactly the Property 1 dual point of the line through p with direction nu "
      "(same coefficient vector, so the same signed point)", vzero(Np - line_normal))
claim("(2) N' is also the rho-polar of the line through T'_r = p/L^2 with direction nu",
      proportional(Np, (lambda l: sp.Matrix([l[0], l[1], l[2] * bt / b]))(
          sp.Matrix([-ny, nx, (dx * ny - dy * nx) * b / bt])), positive=True))

# (3) ----------------------------------------------------------------------------------
pi_f = H(t_r)
claim("(3) pi'_f = H(t_r) = (d_x, d_y, 1) is the Property 1 dual line of p: X . p + 1 = 0",
      vzero(pi_f - sp.Matrix([dx, dy, 1])))
claim("(3) pi'_f is the rho-polar of T'_r (and the Property 1 dual line of T'_r only when L = 1)",
      proportional(polar_rho(Tr), pi_f) and not proportional(Tr, pi_f, positive=False))
claim("(3) its positive side is R+: pi'_f . H(g) = g . t_r (torque about p)",
      zero(pi_f.dot(H(u)) - u.dot(t_r)))
claim("(3) N', FC's ends and T'_p lie on pi'_f",
      all(zero(pi_f.dot(H(x))) for x in (N, Fp, Fm, e_p)))

# (4) ----------------------------------------------------------------------------------
pi_t = H(bAN)
claim("(4) pi'_t = H(b A N) = (-nu_y, nu_x, (d x nu) b/b_theta); positive side = break "
      "(pi'_t . H(g) = b N.A.g)", zero(pi_t.dot(H(u)) - b * (A * N).dot(u)))
claim("(4) pi'_t is the rho-polar of N'", proportional(polar_rho(Np), pi_t))
claim("(4) ... and the Property 1 dual line of N' only when L = 1: H(N) - H(bAN) = (0, 0, (d x nu)(1 - 1/L^2))",
      vzero(Np - pi_t - sp.Matrix([0, 0, (dx * ny - dy * nx) * (1 - b / bt)])))
claim("(4) T'_r and T'_p lie on pi'_t", zero(pi_t.dot(Tr)) and zero(pi_t.dot(H(e_p))))

# (5) ----------------------------------------------------------------------------------
Tp = pi_t.cross(pi_f)  # exactgeo.meet(pi_t, pi_f)
claim("(5) T'_p = meet(pi'_t, pi'_f) = H(e_p): the dual point of the wrench along t_p",
      vzero(Tp - H(e_p)))
pi_r = H(t_p)
claim("(5) pi'_r = H(A e_p) is the rho-polar of T'_p and the line through T'_r and N'",
      proportional(polar_rho(H(e_p)), pi_r) and zero(pi_r.dot(Tr)) and zero(pi_r.dot(Np)))
claim("(1-5) self-polar triangle: each of T'_r, T'_p, N' is the rho-pole of the opposite side",
      proportional(polar_rho(Tr), Np.cross(H(e_p)), positive=False)
      and proportional(polar_rho(Np), Tr.cross(H(e_p)), positive=False)
      and proportional(polar_rho(H(e_p)), Tr.cross(Np), positive=False))

# (6) ----------------------------------------------------------------------------------
claim("(6) FC = [H(N + mu T), H(N - mu T)]: both ends on pi'_f (Property 2: the lines of action "
      "pass through p)", zero(pi_f.dot(H(Fp))) and zero(pi_f.dot(H(Fm))))
lam1, lam2 = sp.symbols("l1 l2", nonnegative=True)
claim("(6) every reaction f_n N + f_t T with |f_t| <= mu f_n is l1 (N + mu T) + l2 (N - mu T), l1, l2 >= 0",
      vzero((lam1 * Fp + lam2 * Fm) - ((lam1 + lam2) * N + mu * (lam1 - lam2) * T)))

# (7) ----------------------------------------------------------------------------------
s_, fn_, ft_ = sp.symbols("s f_n f_t", real=True)
g_stick = s_ * e_r - (fn_ * N + ft_ * T)
claim("(7) stick: A(g + f_n N + f_t T) = s t_r iff g = s e_r - (f_n N + f_t T): the sticking commands "
      "are the combinations of +-T'_r with the antipodes of FC", vzero(A * (g_stick + fn_ * N + ft_ * T) - s_ * t_r))
claim("(7) T'_r is on the R+ side (e_r . t_r = b|d|^2 + b_theta > 0): region 6 = hull{T'_r, -FC}, "
      "region 5 = hull{-T'_r, -FC}", zero(e_r.dot(t_r) - (b * (dx**2 + dy**2) + bt)))
a_7 = b * (N.T * A * N)[0]
be_7 = b * (N.T * A * T)[0]
claim("(7) the stick wedge lies on the contact side: pi'_t . H(-(N +- mu T)) = -(a +- mu beta) < 0 "
      "when well posed, and T'_r is on pi'_t",
      zero(pi_t.dot(H(-Fp)) + (a_7 + mu * be_7)) and zero(pi_t.dot(H(-Fm)) + (a_7 - mu * be_7))
      and zero(pi_t.dot(Tr)))

# (8) ----------------------------------------------------------------------------------
a_ = b * (N.T * A * N)[0]
be = b * (N.T * A * T)[0]
ga = b * (T.T * A * T)[0]
ok8 = True
for sgm in (1, -1):
    D = N - sgm * mu * T
    # slide speed functional: σ T·A(g + λD) with λ = −(N·A·g)/(N·A·D), times b (N·A·D)
    c_sig = sgm * ((a_ - sgm * mu * be) * (A * T) - (be - sgm * mu * ga) * (A * N))
    ok8 &= zero(c_sig.dot(e_r)) and zero(c_sig.dot(D))
    ok8 &= zero(c_sig.dot(sgm * T) - (a_ * ga - be**2) / b)
    gg = u
    lam = -(N.T * A * gg)[0] / (N.T * A * D)[0]
    ok8 &= zero(sgm * (T.T * A * (gg + lam * D))[0] - c_sig.dot(gg) / (a_ - sgm * mu * be))
claim("(8) the slide-sigma speed sigma T.A(g + lambda D) equals c_sigma . g / (a - sigma mu beta), c_sigma "
      "vanishes on e_r and D (its line is join(T'_r, H(D))) and is positive at sigma T", ok8)
claim("(8) so, well posed (a - sigma mu beta > 0): slide+ = {pi'_t < 0, beyond join(T'_r, H(N - mu T))}, "
      "slide- = {pi'_t < 0, beyond join(T'_r, H(N + mu T))}; R+- split by pi'_f", ok8)


# dense exact check of the partition against the closed forms --------------------------
def _dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def _cross(p, q):
    return (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])


def _H(w):
    return (-w[1], w[0], w[2])


def partition_label(d, nu, mu_, bb, bbt, v):
    """Classify H(g_A) with the lines of steps (1)-(8), exactly (Fractions)."""
    (dx_, dy_), (nx_, ny_) = d, nu
    N_ = (nx_, ny_, dx_ * ny_ - dy_ * nx_)
    T_ = (ny_, -nx_, -dx_ * nx_ - dy_ * ny_)
    tr_ = (dy_, -dx_, Fr(1))
    er_ = (bb * dy_, -bb * dx_, bbt)
    Fp_ = tuple(p + mu_ * q for p, q in zip(N_, T_))
    Fm_ = tuple(p - mu_ * q for p, q in zip(N_, T_))
    g = (bb * v[0], bb * v[1], bbt * v[2])
    X = _H(g)
    piF = _H(tr_)
    piT = _H((N_[0], N_[1], N_[2] * bb / bbt))
    Tr_ = _H(er_)
    lp = _cross(Tr_, _H(Fm_))
    lp = lp if _dot(lp, _H(T_)) > 0 else tuple(-x for x in lp)
    lm = _cross(Tr_, _H(Fp_))
    lm = lm if _dot(lm, _H(T_)) < 0 else tuple(-x for x in lm)
    R = _dot(piF, X) >= 0
    if _dot(piT, X) >= 0:
        return 0
    if _dot(lp, X) > 0:
        return 2 if R else 1
    if _dot(lm, X) > 0:
        return 3 if R else 4
    return 6 if R else 5


def damping_label(d, nu, mu_, bb, bbt, v):
    """The closed-form damping solution (mechanics notes), or None on a tie."""
    (dx_, dy_), (nx_, ny_) = d, nu
    N_ = (nx_, ny_, dx_ * ny_ - dy_ * nx_)
    T_ = (ny_, -nx_, -dx_ * nx_ - dy_ * ny_)
    Ad = (1 / bb, 1 / bb, 1 / bbt)

    def Ain(p, q):
        return sum(x * y * a for x, y, a in zip(p, q, Ad))

    g = (bb * v[0], bb * v[1], bbt * v[2])
    nAg, tAg = Ain(N_, g), Ain(T_, g)
    if nAg >= 0:
        return 0
    nAn, nAt, tAt = Ain(N_, N_), Ain(N_, T_), Ain(T_, T_)
    det = nAn * tAt - nAt * nAt
    fn = (-nAg * tAt + nAt * tAg) / det
    ft = (-nAn * tAg + nAt * nAg) / det
    R = _dot(g, (dy_, -dx_, 1)) >= 0
    modes = []
    if fn >= 0 and abs(ft) <= mu_ * fn:
        modes.append(6 if R else 5)
    for sgm, lab in ((1, (2 if R else 1)), (-1, (3 if R else 4))):
        D = tuple(p - sgm * mu_ * q for p, q in zip(N_, T_))
        f = -nAg / Ain(N_, D)
        gN = tuple(p + f * q for p, q in zip(g, D))
        if f >= 0 and sgm * Ain(T_, gN) > 0:
            modes.append(lab)
    return modes[0] if len(modes) == 1 else None


vals = [Fr(-3), Fr(0), Fr(2, 3), Fr(2)]
nus = [(Fr(0), Fr(1)), (Fr(3), Fr(4)), (Fr(1), Fr(-1, 3))]
cmd = [Fr(-1), Fr(0), Fr(1, 2), Fr(2)]
bad = []
checked = 0
for d in itertools.product(vals, vals):
    for nu in nus:
        for mu_ in (Fr(0), Fr(1, 4), Fr(1)):
            for bb, bbt in ((Fr(1), Fr(1)), (Fr(2), Fr(1, 2)), (Fr(1, 3), Fr(30))):
                nn = nu[0] ** 2 + nu[1] ** 2
                N3 = d[0] * nu[1] - d[1] * nu[0]
                T3 = -d[0] * nu[0] - d[1] * nu[1]
                if not mu_ * abs(N3 * T3) * bb / bbt < nn + N3 * N3 * bb / bbt:
                    continue  # ill-posed: the partition is not a partition
                for v in itertools.product(cmd, cmd, (Fr(-1), Fr(0), Fr(1, 3))):
                    k = damping_label(d, nu, mu_, bb, bbt, v)
                    checked += 1
                    if k is None or k != partition_label(d, nu, mu_, bb, bbt, v):
                        bad.append((d, nu, mu_, bb, bbt, v, k))
claim(f"dense exact grid ({checked} well-posed cases, ties included): the dual-plane partition "
      "gives the damping solution's label, with one valid mode in every case", not bad and checked > 5000)
if bad:
    print("   first disagreement:", bad[0])

finish()
