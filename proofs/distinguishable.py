"""Claims behind d from the sensed configuration and force (pathval.contacts.forces).

1. The reaction formulas of the code (stick_forces, slide_forces, on the code's own
   contact_forms) solve the one-contact damping law B v = B v_c + w: stick gives
   N·v = T·v = 0; slide σ gives N·v = 0 with w = f_n (N − σμT), f_t = −σμ f_n.
2. The decomposition used by co_occurrence_excluded: the code's relative translation
   error Δt_o = R(−φ)(δt − s) + (R(−φ) − I)(c − o) equals R(−φ) δt + e_o with
   e_o = −R(−φ) s + (R(−φ) − I)(c − o), and ν·R(−φ)δt = (R(φ)ν)·δt. With
   Δθ_o = ψ − φ, N·Δ_o = ν_w·δt + m ψ + (ν·e_o − m φ), m the third component of N.
   The world normal of the code is R(φ)ν_rel for both contact kinds (vertex–edge:
   ν_w = R(φ) ν_obs; edge–vertex: ν_w = R(θ) ν_body, ν_rel = R(θ − φ) ν_body).
3. Any fixed weights λ_a, λ_b: a realization with both contacts has
   λ_a N_a·Δ_a + λ_b N_b·Δ_b = λ_a x_a + λ_b x_b with x_i in I_i; so disjoint enclosures
   of the two sides exclude it (linearity; the enclosures contain the true values).
4. Widened by e and disjoint: |w_a − w_b| > 2e in one component leaves no m with
   |m − w_a| <= e and |m − w_b| <= e (triangle inequality), and a smaller e keeps it.
"""
import pathlib
import sys

import sympy as sp

from _check import claim, finish, zero

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from pathval.contacts.reactions import slide_forces, stick_forces  # noqa: E402
from pathval.contacts.mechanics import contact_forms  # noqa: E402

dx, dy, nx, ny, vx, vy, w, mu = sp.symbols("d_x d_y nu_x nu_y v_x v_y omega mu", real=True)
b, bt = sp.symbols("b b_theta", positive=True)
f = contact_forms((dx, dy), (nx, ny), (vx, vy, w), b, bt, b / bt)
Ainv = (1 / b, 1 / b, 1 / bt)
vc = (vx, vy, w)


def vel(wr):
    return [vc[i] + Ainv[i] * wr[i] for i in range(3)]


def dot3(x, y):
    return sum(x[i] * y[i] for i in range(3))


fn, ft = stick_forces(f.P, f.Q, f.N[0], f.N[1], f.N[2], f.T[2], b, b / bt)
wst = [fn * f.N[i] + ft * f.T[i] for i in range(3)]
v = vel(wst)
claim("stick: N·v = 0", zero(sp.together(dot3(f.N, v))))
claim("stick: T·v = 0", zero(sp.together(dot3(f.T, v))))
for sigma in (1, -1):
    fn, ft = slide_forces(f.n_c, f.a, f.beta, mu, sigma, b)
    claim(f"slide {sigma:+d}: f_t = −σμ f_n", zero(ft + sigma * mu * fn))
    wsl = [fn * f.N[i] + ft * f.T[i] for i in range(3)]
    claim(f"slide {sigma:+d}: N·v = 0", zero(sp.together(dot3(f.N, vel(wsl)))))

# 2. decomposition
phi, th, psi = sp.symbols("phi theta psi", real=True)
c, s = sp.cos(phi), sp.sin(phi)


def R(cs, p):
    return (cs[0] * p[0] - cs[1] * p[1], cs[1] * p[0] + cs[0] * p[1])


inv = (c, -s)
tx, ty, sx, sy, cx, cy, ox, oy = sp.symbols("t_x t_y s_x s_y c_x c_y o_x o_y", real=True)
u = R(inv, (tx - sx, ty - sy))
code_dt = (u[0] + ((c - 1) * (cx - ox) + s * (cy - oy)), u[1] + ((c - 1) * (cy - oy) - s * (cx - ox)))
Rt = R(inv, (tx, ty))
Rs = R(inv, (sx, sy))
e_o = (-Rs[0] + ((c - 1) * (cx - ox) + s * (cy - oy)), -Rs[1] + ((c - 1) * (cy - oy) - s * (cx - ox)))
claim("Δt_o = R(−φ) δt + e_o", zero(code_dt[0] - Rt[0] - e_o[0]) and zero(code_dt[1] - Rt[1] - e_o[1]))
a1, a2 = sp.symbols("a_1 a_2", real=True)
nw = R((c, s), (a1, a2))
claim("ν·R(−φ)δt = (R(φ)ν)·δt", zero(a1 * Rt[0] + a2 * Rt[1] - (nw[0] * tx + nw[1] * ty)))
m = sp.symbols("m", real=True)
ndelta = a1 * code_dt[0] + a2 * code_dt[1] + m * (psi - phi)
claim("N·Δ_o = ν_w·δt + m ψ + (ν·e_o − m φ)",
      zero(ndelta - (nw[0] * tx + nw[1] * ty + m * psi + (a1 * e_o[0] + a2 * e_o[1] - m * phi))))
b1, b2 = sp.symbols("b_1 b_2", real=True)
rel = R((sp.cos(th - phi), sp.sin(th - phi)), (b1, b2))
world = R((sp.cos(th), sp.sin(th)), (b1, b2))
back = R((c, s), rel)
claim("edge–vertex: R(φ) ν_rel = ν_w",
      zero(sp.expand_trig(sp.expand(back[0] - world[0]))) and
      zero(sp.expand_trig(sp.expand(back[1] - world[1]))))

# 4. widened and disjoint: x = w_a − m, y = m − w_b, X >= ±x, Y >= ±y (X = |x|, Y = |y|)
x, y, X, Y = sp.symbols("x y X Y", real=True)
claim("X + Y − (x + y) = (X − x) + (Y − y) >= 0 and X + Y + (x + y) = (X + x) + (Y + y) >= 0,"
      " so |w_a − w_b| = |x + y| <= X + Y <= 2e",
      zero((X + Y - (x + y)) - ((X - x) + (Y - y))) and
      zero((X + Y + (x + y)) - ((X + x) + (Y + y))))
finish()
