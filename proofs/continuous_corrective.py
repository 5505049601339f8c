"""Claims behind the error-corrective test of a piece of path (pathval.motion.corrective, T = 0).

Along a piece, the nominal configuration c(t) moves with the command v and the actual
contact configuration c_A(t) with the compliant velocity v_A = v + B⁻¹ w_R (damping
control, docs/conventions.md), so the deviation Δ(t) = c_A(t) − c(t) — measured against
the nominal configuration of the *same* path parameter t — moves with dΔ/dt = B⁻¹ w_R.
The deviation does not grow along the piece when, at every t of it and for every contact
configuration c_A of the domain,

    d/dt |Δ|²_M <= 0,   M = diag(1, 1, L²),  L² = b_θ / b,

and this script shows, with the code's own formula pathval.contacts.reactions.margin_formula:

1. b · d/dt |Δ|²_M = margin_formula(Δ·w, wᵀB⁻¹w, T=0) = 2 Δ·w   (the continuous condition);
2. (b/T) (|Δ + T B⁻¹ w|²_M − |Δ|²_M) = margin_formula(Δ·w, wᵀB⁻¹w, T)  (the one-step test);
3. the one-step margin tends to the continuous one as T → 0;
4. margin(T) − margin(0) = T wᵀB⁻¹w >= 0 for T >= 0: the one-step test at a
   configuration (E <= 0) implies the continuous condition there, and a continuous
   FALSE (2Δ·w > 0) implies a one-step FALSE;
5. if the continuous condition holds at every t of [t0, t1], |Δ(t1)|_M <= |Δ(t0)|_M
   (checked on a family of deviations whose derivative is non-positive);
6. the code's Δt (pathval.contacts.enclosures._frame) equals trx − c: the pose c enters only through
   (R(−φ) − I)(c − o), so an interval c (a piece) does not widen Δ by its own width.
"""
import os
import sys

import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from _check import claim, finish, zero  # noqa: E402

from pathval.contacts.reactions import margin_formula  # noqa: E402  (the code's formula)

b, bt, T, t = sp.symbols("b b_theta T t", positive=True)
Dx, Dy, Dt, wx, wy, wt = sp.symbols("D_x D_y D_t w_x w_y w_t", real=True)
M = sp.diag(1, 1, bt / b)
Binv = sp.diag(1 / b, 1 / b, 1 / bt)
D = sp.Matrix([Dx, Dy, Dt])
w = sp.Matrix([wx, wy, wt])
pairing = D.dot(w)
quad = (w.T * Binv * w)[0]

# 1. the derivative along dΔ/dt = B⁻¹ w
Dfun = sp.Matrix([sp.Function(n)(t) for n in ("X", "Y", "Th")])
wfun = sp.Matrix([sp.Function(n)(t) for n in ("Wx", "Wy", "Wt")])
dist2 = (Dfun.T * M * Dfun)[0]
ddt = sp.diff(dist2, t)
flow = {sp.Derivative(Dfun[i], t): (Binv * wfun)[i] for i in range(3)}
claim("b · d/dt |Δ|²_M = margin_formula(Δ·w, wᵀB⁻¹w, 0) along dΔ/dt = B⁻¹w",
      zero(b * ddt.subs(flow) - margin_formula(Dfun.dot(wfun), (wfun.T * Binv * wfun)[0], 0)))

# 2. the one-step test
step = ((D + T * Binv * w).T * M * (D + T * Binv * w))[0] - (D.T * M * D)[0]
claim("(b/T)(|Δ + T B⁻¹w|² − |Δ|²) = margin_formula(Δ·w, wᵀB⁻¹w, T)",
      zero(b / T * step - margin_formula(pairing, quad, T)))
claim("margin_formula at T = 1 is the paper's one-step E = 2Δ·w + wᵀB⁻¹w",
      zero(margin_formula(pairing, quad, 1) - (2 * pairing + quad)))

# 3. the limit
claim("the one-step margin tends to the continuous one as T → 0",
      zero(sp.limit(b / T * step, T, 0) - margin_formula(pairing, quad, 0)))

# 4. the order of the two tests
diff = sp.expand(margin_formula(pairing, quad, T) - margin_formula(pairing, quad, 0))
claim("margin(T) − margin(0) = T wᵀB⁻¹w", zero(diff - T * quad))
claim("wᵀB⁻¹w = (w_x² + w_y²)/b + w_θ²/b_θ >= 0 (squares over positive dampings)",
      zero(quad - ((wx**2 + wy**2) / b + wt**2 / bt)))

# 5. a non-positive derivative gives a non-increasing distance (fundamental theorem);
#    family: |Δ(t)|² = d0 − ∫_0^t g(s)² ds with g a polynomial of degree 2
d0, s_, a0, a1, a2 = sp.symbols("d0 s a0 a1 a2", real=True)
gs = a0 + a1 * s_ + a2 * s_**2
fam = d0 - sp.integrate(gs**2, (s_, 0, t))
claim("d/dt of the family is −g(t)² <= 0", zero(sp.diff(fam, t) + gs.subs(s_, t)**2))
t0, t1 = sp.symbols("t0 t1", positive=True)
claim("so |Δ(t1)|² − |Δ(t0)|² = −∫_{t0}^{t1} g² (<= 0 for t0 <= t1)",
      zero(fam.subs(t, t1) - fam.subs(t, t0) + sp.integrate(gs**2, (s_, t0, t1))))

# 6. the code's Δt against the same t
cx, cy, ox, oy, dtx, dty, sx, sy, phi = sp.symbols("c_x c_y o_x o_y d_x d_y s_x s_y phi",
                                                   real=True)
co, so = sp.cos(phi), sp.sin(phi)
Rinv = sp.Matrix([[co, so], [-so, co]])  # R(−φ)
tr = Rinv * sp.Matrix([cx - ox + dtx - sx, cy - oy + dty - sy]) + sp.Matrix([ox, oy])
u = Rinv * sp.Matrix([dtx - sx, dty - sy])
code_dtx = u[0] + ((co - 1) * (cx - ox) + so * (cy - oy))
code_dty = u[1] + ((co - 1) * (cy - oy) - so * (cx - ox))
claim("contacts._frame: Δt = u + (R(−φ) − I)(c − o) equals trx − c",
      zero(code_dtx - (tr[0] - cx)) and zero(code_dty - (tr[1] - cy)))
finish()
