"""The frames of the gap enclosures (pathval/contacts/enclosures.py, ``_frame``).

Run: python proofs/enclosure_frames.py   (exits non-zero if a claim fails; one line per claim)

The object's actual pose is ``c ∘ δ``: position ``c_xy + R(θ_c) ε``, angle ``θ_c + δ_θ``
(ε the body-frame translation error); an obstacle is placed by a rotation φ about its
origin o and a shift s. Its reference point in the obstacle's frame is
``trx = R(−φ)(c − o + R(θ_c) ε − s) + o``. The code no longer turns the box of ε into the
world and back (each turn of a box widens it by up to ``|cos| + |sin|``, √2 at 45°): the
gaps take ε through one rotation of an edge vector instead. Claims (symbolic identities in
θ_c, φ, δ_θ and every vector component):

 1. ``trx = trx0 + R(θ_c − φ) ε`` with ``trx0 = R(−φ)(c − o − s) + o``.
 2. ``cross(a, R(ψ) ε) = cross(R(−ψ) a, ε)`` and ``dot(R(ψ) ε, a) = dot(ε, R(−ψ) a)``: the
    vertex–edge gap ``−cross(a, rel)`` and position ``dot(rel, a)`` with ``rel = rel0 +
    R(ψ) ε`` are ``−(cross(a, rel0) + cross(R(−ψ) a, ε))`` and ``dot(rel0, a) + dot(ε,
    R(−ψ) a)``, ψ = θ_c − φ.
 3. Edge–vertex: ``R(−θ_rel)(W − trx) = R(−θ_rel)(W − trx0) − R(−δ_θ) ε`` with ``θ_rel =
    θ_c + δ_θ − φ``: ε is turned by the small orientation error only.
 4. On the code: for a block flush on a floor tilted by 0.218 rad, the certified gap
    enclosure of a bottom corner is at most 1.05 times the width of the exact range of
    the gap over the box of ε (ε turned to the world and back gave 2.9 times).
"""
import pathlib
import sys

import sympy as sp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from _check import claim, finish, vzero, zero  # noqa: E402


def R(t):
    return sp.Matrix([[sp.cos(t), -sp.sin(t)], [sp.sin(t), sp.cos(t)]])


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


th, phi, dth = sp.symbols("theta_c phi delta_theta", real=True)
cx, cy, ox, oy, sx, sy, ex, ey, ax, ay, wx, wy, r0x, r0y = sp.symbols(
    "c_x c_y o_x o_y s_x s_y e_x e_y a_x a_y W_x W_y r0_x r0_y", real=True)
c, o, s, e = (sp.Matrix(v) for v in ((cx, cy), (ox, oy), (sx, sy), (ex, ey)))
a, W, rel0 = sp.Matrix([ax, ay]), sp.Matrix([wx, wy]), sp.Matrix([r0x, r0y])

trx = R(-phi) * (c - o + R(th) * e - s) + o
trx0 = R(-phi) * (c - o - s) + o
claim("1 trx = trx0 + R(θ_c − φ) ε", vzero(sp.simplify(trx - (trx0 + R(th - phi) * e))))

psi = th - phi
rel = rel0 + R(psi) * e
claim("2 −cross(a, rel0 + R(ψ)ε) = −(cross(a, rel0) + cross(R(−ψ)a, ε))",
      zero(sp.simplify(-cross(a, rel) + (cross(a, rel0) + cross(R(-psi) * a, e)))))
claim("2 dot(rel0 + R(ψ)ε, a) = dot(rel0, a) + dot(ε, R(−ψ)a)",
      zero(sp.simplify(dot(rel, a) - (dot(rel0, a) + dot(e, R(-psi) * a)))))

th_rel = th + dth - phi
lhs = R(-th_rel) * (W - trx)
rhs = R(-th_rel) * (W - trx0) - R(-dth) * e
claim("3 R(−θ_rel)(W − trx) = R(−θ_rel)(W − trx0) − R(−δ_θ) ε",
      vzero(sp.simplify(lhs - rhs)))

# ------------------------------------------------------------------- 4. on the code
import numpy as np  # noqa: E402
from flint import fmpq  # noqa: E402

from exactgeo import ExactIntervals, Q  # noqa: E402
from pathval.contacts.enclosures import contact_enclosures  # noqa: E402
from pathval.contacts.scene import scene_data  # noqa: E402
from pathval.task.loader import parse_task  # noqa: E402

alpha = "-0.218"
ca, sa = np.cos(-0.218), np.sin(-0.218)


def rot(p):
    return [repr(float(ca * p[0] - sa * p[1])), repr(float(sa * p[0] + ca * p[1]))]


task = parse_task({
    "name": "tilted-press",
    "object": {"vertices": [["-14", "0"], ["14", "0"], ["14", "5"], ["-14", "5"]]},
    "obstacle": [{"name": "floor",
                  "vertices": [rot(p) for p in [(-60, -20), (60, -20), (60, 0), (-60, 0)]]}],
    "uncertainty": {"gripper": {"x": "0.16", "y": "0.035", "theta": "0"}},
    "control": {"damping": {"b": "1", "b_theta": "1000"}, "friction": "0.5"},
    "path": {"configurations": [["0", "0.3", alpha], ["0", "0.2", alpha]], "step": "1"},
}, source="proof")
td = scene_data(task, ExactIntervals)
cls = ExactIntervals
# the block 0.1 above the floor along its normal: reference point R(α)(0, 0.1)
nx, ny = -np.sin(-0.218), np.cos(-0.218)
ref = (Q(repr(float(0.1 * nx))), Q(repr(float(0.1 * ny))), Q(alpha))
poses = tuple(cls.from_fmpq(np.array([v], dtype=object)) for v in ref)
# object vertex 0 on each floor edge: the top edge is the one whose gap is near 0.1·|a|
best = None
for g in range(4):
    items = (np.array([0]), np.array([0]), np.array([0]), np.array([g]))
    params = tuple(cls.from_fmpq(np.array([fmpq(0)], dtype=object)) for _ in range(3))
    G = contact_enclosures(td, poses, items, params, need="ident")
    iv = G.gap.interval_at(0)
    w = float(iv.hi - iv.lo)
    if best is None or abs(float(iv.lo + iv.hi) / 2 - 12.0) < best[1]:
        best = (g, abs(float(iv.lo + iv.hi) / 2 - 12.0), w, iv)
g, _, width, iv = best
print(f"      floor edge {g}: gap enclosure [{float(iv.lo):.5g}, {float(iv.hi):.5g}]")
# exact range of the gap over ε: the floor's top edge direction a is R(α)(1, 0) scaled;
# the gap is linear in ε with coefficient −cross(R(−ψ)a, ·), ψ = θ_c − 0 = α, so
# R(−ψ)a ∥ (1, 0) and the range is |a| · 2 · 0.035 (the ε_y half-width only)
edge_len = 120.0
exact_width = edge_len * 2 * 0.035
claim(f"4 tilted floor: the certified gap width of the bottom corner is {width:.4g} <= 1.05 x "
      f"the exact {exact_width:.4g} (the box of ε turned to the world and back gave 24.6, 2.9 x)",
      width <= 1.05 * exact_width)

finish()
