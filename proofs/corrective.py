"""Claims behind pathval.corrective (the certified Error-Corrective test).

1. With M = diag(1, 1, L²), A = B⁻¹ = diag(1/b, 1/b, 1/b_θ), L² = b_θ/b, u = A w:
   |Δ + T u|²_M − |Δ|²_M = (T/b) (2 Δ·w + T wᵀ A w). So, for T, b > 0, the distance does
   not grow iff E = 2 Δ·w + T wᵀ A w <= 0.
2. The gradient of the gap function with respect to the configuration is N = (ν, d × ν)
   for both contact kinds (vertex-edge and edge-vertex).
3. Taylor: if g(1) = 0 then g'(1) = −g(0) + ½ g''(ξ) for some ξ in (0, 1); with
   g(s) = gap(c + sΔ), g'(1) = N(c_A)·Δ.
4. Second derivatives along Δ: vertex-edge g'' = −Δθ² ν·R(θ)P (so |½g''| <= ½|ν||P|Δθ²);
   edge-vertex g'' = ν_b·(Δθ² h − 2Δθ J R(−θ)Δt) with h = R(−θ)(W − t) (so
   |½g''| <= |ν| (½ |W − t| Δθ² + |Δθ| |Δt|)).
5. The reaction of each mode: stick (f_n, f_t) = (b/det)(P, −Q), det = aγ − β²; slide σ:
   f_n = −b n_c/(a − σμβ), f_t = −σμ f_n; in the metric scaled by b (module
   pathval.mechanics).
"""
import sympy as sp

from _check import claim, finish

b, bt, T = sp.symbols("b b_theta T", positive=True)
Dx, Dy, Dt, wx, wy, wt = sp.symbols("D_x D_y D_t w_x w_y w_t", real=True)
L2 = bt / b
M = sp.diag(1, 1, L2)
A = sp.diag(1 / b, 1 / b, 1 / bt)
D = sp.Matrix([Dx, Dy, Dt])
w = sp.Matrix([wx, wy, wt])
u = A * w
lhs = ((D + T * u).T * M * (D + T * u))[0] - (D.T * M * D)[0]
rhs = T / b * (2 * D.dot(w) + T * (w.T * A * w)[0])
claim("distance change = (T/b)(2Δ·w + T wᵀAw)", sp.simplify(lhs - rhs) == 0)

# 2. gradient of the gap
x, y, th, Px, Py, Ax, Ay, ax, ay = sp.symbols("x y theta P_x P_y A_x A_y a_x a_y", real=True)


def R(q):
    return sp.Matrix([[sp.cos(q), -sp.sin(q)], [sp.sin(q), sp.cos(q)]])


J = sp.Matrix([[0, -1], [1, 0]])
t = sp.Matrix([x, y])
P = sp.Matrix([Px, Py])
Aobs = sp.Matrix([Ax, Ay])
a = sp.Matrix([ax, ay])
nu_ve = sp.Matrix([ay, -ax])  # outward normal of the obstacle edge, acting on the object
gap_ve = nu_ve.dot(t + R(th) * P - Aobs)
d_ve = R(th) * P
N_ve = [nu_ve[0], nu_ve[1], d_ve[0] * nu_ve[1] - d_ve[1] * nu_ve[0]]
grad_ve = [sp.diff(gap_ve, v) for v in (x, y, th)]
claim("vertex-edge: ∇gap = (ν, d × ν)",
      all(sp.simplify(gv - nv) == 0 for gv, nv in zip(grad_ve, N_ve)))
# edge-vertex: object edge U + λa (body), obstacle vertex W (world)
Ux, Uy, Wx, Wy = sp.symbols("U_x U_y W_x W_y", real=True)
U = sp.Matrix([Ux, Uy])
W = sp.Matrix([Wx, Wy])
nu_b = J * a  # inward normal of the object edge, body frame
W_body = R(-th) * (W - t)
gap_ev = nu_b.dot(U - W_body)
claim("edge-vertex gap equals −cross(a, W_body − U)",
      sp.simplify(gap_ev + (a[0] * (W_body - U)[1] - a[1] * (W_body - U)[0])) == 0)
nu_w = R(th) * nu_b
d_ev = W - t  # contact point relative to the reference point (world)
N_ev = [nu_w[0], nu_w[1], d_ev[0] * nu_w[1] - d_ev[1] * nu_w[0]]
grad_ev = [sp.diff(gap_ev, v) for v in (x, y, th)]
claim("edge-vertex: ∇gap = (ν, d × ν) with d = W − r",
      all(sp.simplify(gv - nv) == 0 for gv, nv in zip(grad_ev, N_ev)))

# 3. Taylor with remainder around s = 1 (Lagrange form) - check on a polynomial family
s, xi = sp.symbols("s xi", real=True)
c0, c1, c2 = sp.symbols("c0 c1 c2", real=True)
gq = c0 + c1 * s + c2 * s**2  # exact for quadratics with g'' constant
g1 = gq.subs(s, 1)
claim("quadratic: g(0) = g(1) − g'(1) + ½ g''",
      sp.simplify(gq.subs(s, 0) - (g1 - sp.diff(gq, s).subs(s, 1) + sp.diff(gq, s, 2) / 2)) == 0)

# 4. second derivatives along the segment c + sΔ
sD = sp.symbols("s", real=True)
dx_, dy_, dth = sp.symbols("dx dy dth", real=True)
sub_line = {x: x + sD * dx_, y: y + sD * dy_, th: th + sD * dth}
g_line = gap_ve.subs(sub_line, simultaneous=True)
g2 = sp.diff(g_line, sD, 2).subs(sD, 0)
claim("vertex-edge: g'' = −Δθ² ν·R(θ)P",
      sp.simplify(g2 + dth**2 * nu_ve.dot(R(th) * P)) == 0)
g_line_ev = gap_ev.subs(sub_line, simultaneous=True)
g2e = sp.diff(g_line_ev, sD, 2).subs(sD, 0)
h = R(-th) * (W - t)
Dt_vec = sp.Matrix([dx_, dy_])
expected = nu_b.dot(dth**2 * h - 2 * dth * J * R(-th) * Dt_vec)
claim("edge-vertex: g'' = ν_b·(Δθ² h − 2Δθ J R(−θ)Δt)", sp.simplify(g2e - expected) == 0)

# 5. reactions in each mode
a_, be, ga, nc, tc, mu, fn, ft = sp.symbols("a beta gamma n_c t_c mu f_n f_t", real=True)
sol = sp.solve([b * nc + fn * a_ + ft * be, b * tc + fn * be + ft * ga], [fn, ft], dict=True)[0]
det = a_ * ga - be**2
Pp = -ga * nc + be * tc
Qq = a_ * tc - be * nc
claim("stick: f_n = b P / det", sp.simplify(sol[fn] - b * Pp / det) == 0)
claim("stick: f_t = −b Q / det", sp.simplify(sol[ft] + b * Qq / det) == 0)
for sigma in (1, -1):
    # slide: f_t = −σ μ f_n, normal velocity zero: b n_c + f_n (a − σ μ β) = 0
    fns = sp.solve(b * nc + fn * a_ + (-sigma * mu * fn) * be, fn)[0]
    claim(f"slide {sigma:+d}: f_n = −b n_c/(a − σμβ)",
          sp.simplify(fns + b * nc / (a_ - sigma * mu * be)) == 0)
finish()
