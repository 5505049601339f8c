"""The sign of the damping law (docs/conventions.md, "Mechanics").

Run: python proofs/damping.py   (exits non-zero if a claim fails; one line per claim)

pathval reads the damping controller as ``B v_o = B v_c + w_R``: the object moves with the
commanded velocity plus the compliance ``A w_R`` (``A = B⁻¹``) to the reaction wrench
``w_R`` that the obstacle applies to the object. The paper writes ``f = B(v_c − v_o)``;
read literally with f the reaction on the object, that is ``B v_o = B v_c − w_R``.

Claims, for one frictionless contact with C-face normal ``N = (ν, d × ν)`` (ν the contact
normal on the object, pointing from the obstacle into the object) and a command that
presses into the obstacle (``n_c = N · v_c < 0``), with the contact maintained
(``N · v_o = 0``) and ``w_R = f_n N``:

 1. with ``B v_o = B v_c + w_R``: ``f_n = −n_c / (Nᵀ A N)``, which is > 0: the obstacle
    pushes the object away, as a unilateral contact must;
 2. with the literal ``B v_o = B v_c − w_R``: ``f_n = n_c / (Nᵀ A N)``, which is < 0: the
    "reaction" would pull the object into the obstacle, which a contact cannot do. So the
    literal reading is not the paper's intent; pathval uses the sign of claim 1;
 3. with claim 1's law and the command breaking the contact (``n_c > 0``), ``w_R = 0``
   and ``N · v_o = n_c > 0``: the object leaves the obstacle (the break mode of
   pathval.contacts.mechanics).
"""

import sympy as sp

from _check import claim, finish, zero

nx, ny, dx, dy, vx, vy, w = sp.symbols("nu_x nu_y d_x d_y v_x v_y omega", real=True)
b, bt = sp.symbols("b b_theta", positive=True)

N = sp.Matrix([nx, ny, dx * ny - dy * nx])
A = sp.diag(1 / b, 1 / b, 1 / bt)
vc = sp.Matrix([vx, vy, w])
n_c = (N.T * vc)[0]
NAN = (N.T * A * N)[0]
f = sp.symbols("f_n", real=True)

# 1. B v_o = B v_c + w_R  ->  v_o = v_c + A f N
vo1 = vc + A * N * f
f1 = sp.solve(sp.Eq((N.T * vo1)[0], 0), f)[0]
claim("1. law B v_o = B v_c + w_R: f_n = -n_c / (N^T A N)", zero(f1 + n_c / NAN))
claim("1. N^T A N > 0 for nu != 0 (a sum of squares with positive weights)",
      zero(NAN - (nx**2 / b + ny**2 / b + (dx * ny - dy * nx) ** 2 / bt)))
sample = {nx: 0, ny: 1, dx: sp.Rational(3), dy: -2, vx: sp.Rational(1, 2), vy: -1, w: 0, b: 1,
          bt: 400}
claim("1. pressing (n_c < 0) gives f_n > 0 (e.g. nu = (0, 1), v = (1/2, -1, 0))",
      n_c.subs(sample) < 0 and f1.subs(sample) > 0)

# 2. literal: B v_o = B v_c - w_R  ->  v_o = v_c - A f N
vo2 = vc - A * N * f
f2 = sp.solve(sp.Eq((N.T * vo2)[0], 0), f)[0]
claim("2. literal law B v_o = B v_c - w_R: f_n = n_c / (N^T A N)", zero(f2 - n_c / NAN))
claim("2. pressing gives f_n < 0 under the literal law (the contact would pull)",
      f2.subs(sample) < 0)

# 3. breaking command: w_R = 0, v_o = v_c, N . v_o = n_c
brk = {**sample, vy: 1}
claim("3. n_c > 0 with w_R = 0: N . v_o = n_c > 0 (the object leaves the obstacle)",
      n_c.subs(brk) > 0 and zero((N.T * vc)[0] - n_c))

finish()
