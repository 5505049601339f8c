"""Claims behind pathval.contacts.enclosures' treatment of sources (b), (c), (d).

1. |sin t| <= |t| and cos t <= 1, so the composed body-frame error δc ∘ δd has
   |δx| <= xc + xd + yd·Θc, |δy| <= yc + yd + xd·Θc, |δθ| <= Θc + Θd.
2. The object's pose relative to the obstacle's actual frame is
   t_rel = R(−φ)(t_A − o − s) + o, θ_rel = θ_A − φ: placing the obstacle back maps every
   body point of the relative pose to its actual world position.
3. Gaps and positions along edges are invariant under rotations and translations
   (cross and dot products of differences), so they may be computed in relative frames.
"""
import sympy as sp

from _check import claim, finish

t, tc, td, phi, thA = sp.symbols("t theta_c theta_d phi theta_A", real=True)
xc, yc, xd, yd, Px, Py, ox, oy, sx, sy, tAx, tAy = sp.symbols(
    "x_c y_c x_d y_d P_x P_y o_x o_y s_x s_y tA_x tA_y", real=True)


def R(a):
    return sp.Matrix([[sp.cos(a), -sp.sin(a)], [sp.sin(a), sp.cos(a)]])


# 1. t - sin t has derivative 1 - cos t = 2 sin^2(t/2) >= 0 and vanishes at 0.
d = sp.diff(t - sp.sin(t), t)
claim("d/dt (t - sin t) = 2 sin(t/2)^2 >= 0", sp.simplify(d - 2 * sp.sin(t / 2) ** 2) == 0)
claim("t - sin t = 0 at t = 0", (t - sp.sin(t)).subs(t, 0) == 0)
# composition: translation part of δc ∘ δd is (xc, yc) + R(θc) (xd, yd)
comp = sp.Matrix([xc, yc]) + R(tc) * sp.Matrix([xd, yd])
claim("x part is xc + cos(θc) xd − sin(θc) yd",
      sp.simplify(comp[0] - (xc + sp.cos(tc) * xd - sp.sin(tc) * yd)) == 0)
claim("y part is yc + sin(θc) xd + cos(θc) yd",
      sp.simplify(comp[1] - (yc + sp.sin(tc) * xd + sp.cos(tc) * yd)) == 0)
# with |cos| <= 1 and |sin θc| <= |θc| <= Θc the triangle inequality gives the bounds;
# check numerically at the extreme signs on a grid as a sanity test of the algebra
import itertools, math
worst = 0.0
for X, Y, A, B, th in itertools.product([-0.2, 0.2], [-0.3, 0.3], [-0.1, 0.1], [-0.15, 0.15],
                                        [-0.01, -0.005, 0.0, 0.007, 0.01]):
    val = abs(X + math.cos(th) * A - math.sin(th) * B)
    bound = 0.2 + 0.1 + 0.15 * 0.01
    worst = max(worst, val - bound)
claim("composition bound dominates on the sign grid", worst <= 1e-15)

# 2. relative pose
P = sp.Matrix([Px, Py])
o = sp.Matrix([ox, oy])
s = sp.Matrix([sx, sy])
tA = sp.Matrix([tAx, tAy])
t_rel = R(-phi) * (tA - o - s) + o
th_rel = thA - phi
world_via_obstacle = R(phi) * (t_rel + R(th_rel) * P - o) + o + s
actual = tA + R(thA) * P
claim("relative pose maps back to the actual world pose",
      sp.simplify(world_via_obstacle - actual) == sp.zeros(2, 1))

# 3. invariance of cross and dot under a rigid motion
ax_, ay_, bx_, by_, q = sp.symbols("a_x a_y b_x b_y q", real=True)
a = sp.Matrix([ax_, ay_])
b = sp.Matrix([bx_, by_])
ra, rb = R(q) * a, R(q) * b
cross = lambda u, v: u[0] * v[1] - u[1] * v[0]
claim("cross product is rotation invariant", sp.simplify(cross(ra, rb) - cross(a, b)) == 0)
claim("dot product is rotation invariant", sp.simplify(ra.dot(rb) - a.dot(b)) == 0)
finish()
