"""Claim behind pathval.contacts.enclosures.vertex_vertex_code (a corner resting on a corner).

Two convex corners (interior angle < π) with a common apex have disjoint interiors iff
no edge ray of one lies strictly inside the other and the sum of each corner's two edge
vectors lies strictly inside neither the other (the code's test).

Argument. Necessity: an edge ray strictly inside the other corner has interior points of
its own corner next to it, inside the other; the sum of a corner's edge vectors is a
positive combination, so it is inside its own corner. Sufficiency: on the circle of
directions, the corners are open arcs shorter than π. Two overlapping open arcs either
have an endpoint of one strictly inside the other, or have the same endpoints (the same
arc; two complementary arcs cannot both be shorter than π); the same arc is caught by the
sums.

Checked exhaustively against an independent oracle on every pair of corners built from
a grid of integer directions (exact rationals through the code's own function, in exact
rational intervals): the interiors meet iff some direction is strictly inside both, and
such a direction exists iff the sum of two of the four edge vectors (not opposite) is
strictly inside both (the intersection of two open convex cones is an open convex cone
bounded by two of the four rays).
"""
import itertools
import math
import pathlib
import sys

import numpy as np

from _check import claim, finish

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from exactgeo import ExactIntervals  # noqa: E402
from pathval.contacts.enclosures import vertex_vertex_code  # noqa: E402


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def strictly_inside(ray, out, inn):
    """Strictly inside the convex corner whose edges leave along ``out`` (next) and
    ``inn`` (previous; CCW corner: cross(out, inn) > 0)."""
    return cross(out, ray) > 0 and cross(ray, inn) > 0


def oracle(q_next, q_prev, r_next, r_prev):
    rays = [q_next, q_prev, r_next, r_prev]
    for u, v in itertools.combinations(rays, 2):
        s = (u[0] + v[0], u[1] + v[1])
        if s == (0, 0):
            continue
        if strictly_inside(s, q_next, q_prev) and strictly_inside(s, r_next, r_prev):
            return True
    return False


dirs = [(x, y) for x in range(-2, 3) for y in range(-2, 3)
        if (x, y) != (0, 0) and math.gcd(x, y) == 1]  # 16 distinct directions
corners = [(a, b) for a in dirs for b in dirs if cross(a, b) > 0]  # convex, angle < π
E = ExactIntervals
mismatch = checked = 0
rows = []
for (qn, qp), (rn, rp) in itertools.product(corners, repeat=2):
    rows.append((qn, qp, rn, rp))
cols = list(zip(*[(a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]) for a, b, c, d in rows]))
code = vertex_vertex_code(*(E.from_fmpq(list(col)) for col in cols))
for k, (qn, qp, rn, rp) in enumerate(rows):
    want = not oracle(qn, qp, rn, rp)
    got = int(code[k])
    checked += 1
    if got != (1 if want else -1):
        mismatch += 1
claim(f"vertex_vertex_code equals the oracle on {checked} pairs of integer corners "
      f"(mismatches: {mismatch})", mismatch == 0 and checked > 1000)
finish()
