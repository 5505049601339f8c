"""The pymunk scene of one rollout (:class:`World`) and its float geometry: the
triangulation of a polygon into convex pieces (pymunk shapes are convex) and the distance
between the object and the obstacles (for the free-flight advance of
:func:`pathval.simulation.engine.rollout`).
"""

from __future__ import annotations

import math

import numpy as np

from .realization import Realization

__all__ = ["World", "triangulate", "base_dt"]

def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _is_convex(pts) -> bool:
    n = len(pts)
    return all(_cross(pts[i - 1], pts[i], pts[(i + 1) % n]) > 0 for i in range(n))


def triangulate(pts) -> list[list[tuple[float, float]]]:
    """Convex pieces covering the simple CCW polygon ``pts``: the polygon itself when it is
    strictly convex, else an ear-clipping triangulation (floats)."""
    pts = [tuple(map(float, p)) for p in pts]
    if _is_convex(pts):
        return [pts]
    idx = list(range(len(pts)))
    out = []
    guard = 0
    while len(idx) > 3 and guard < 10 * len(pts) ** 2:
        guard += 1
        n = len(idx)
        for k in range(n):
            i0, i1, i2 = idx[k - 1], idx[k], idx[(k + 1) % n]
            a, b, c = pts[i0], pts[i1], pts[i2]
            if _cross(a, b, c) <= 0:
                continue
            if any(_cross(a, b, pts[j]) >= 0 and _cross(b, c, pts[j]) >= 0
                   and _cross(c, a, pts[j]) >= 0 for j in idx if j not in (i0, i1, i2)):
                continue
            out.append([a, b, c])
            del idx[k]
            break
        else:  # no ear (degenerate, collinear run): drop a flat vertex
            flat = [k for k in range(n) if abs(_cross(pts[idx[k - 1]], pts[idx[k]],
                                                      pts[idx[(k + 1) % n]])) < 1e-15]
            if not flat:
                break
            del idx[flat[0]]
    if len(idx) == 3:
        out.append([pts[i] for i in idx])
    return out


def _edges(polys):
    A, D = [], []
    for pts in polys:
        for i in range(len(pts)):
            a, b = pts[i], pts[(i + 1) % len(pts)]
            A.append(a)
            D.append((b[0] - a[0], b[1] - a[1]))
    A, D = np.array(A, float), np.array(D, float)
    return A, D, np.maximum((D * D).sum(1), 1e-300)


def _point_segment_min(P, A, D, DD) -> float:
    t = np.clip((((P[:, None, :] - A[None]) * D[None]).sum(-1)) / DD[None], 0.0, 1.0)
    Q = A[None] + t[..., None] * D[None]
    return float(np.sqrt(((P[:, None, :] - Q) ** 2).sum(-1).min()))


def base_dt(tol) -> float:
    """The step the contact-correction rate is tied to (``tol``: the
    :class:`~pathval.simulation.engine.Tolerances` of the rollout)."""
    return tol.base_dt if tol.base_dt else tol.dt


class World:
    """The pymunk scene of one realization: the static obstacles (triangulated), the
    gripper body with the realized object's shapes, the commanded twist it is given each
    step, and the float geometry for the clearance to the obstacles (``tol``: the
    :class:`~pathval.simulation.engine.Tolerances` of the rollout)."""

    def __init__(self, pymunk, realization: Realization, c0, L2: float, tol,
                 iterations: int):
        h = tol.dt
        space = pymunk.Space()
        space.iterations = iterations
        space.collision_slop = h / 10
        # a fixed fraction (30%) of an overlap beyond the slop is corrected per step of the
        # base dt; per unit time, so a halved step corrects at the same rate
        space.collision_bias = 0.7 ** (1.0 / base_dt(tol))
        self.space = space
        self.names = {}
        self.obstacle_polys = []
        for name, verts in realization.obstacles:
            self.obstacle_polys.append(list(verts))
            for piece in triangulate(list(verts)):
                s = pymunk.Poly(space.static_body, piece)
                s.friction = realization.friction
                s.elasticity = 0.0
                space.add(s)
                self.names[s] = name
        body = pymunk.Body(1.0, L2)
        body.position = (c0[0], c0[1])
        body.angle = c0[2]
        space.add(body)
        self.body = body
        body_pts = realization.body_vertices()
        self.own = []
        for piece in triangulate(body_pts):
            s = pymunk.Poly(body, piece)
            s.friction = 1.0
            s.elasticity = 0.0
            space.add(s)
            self.own.append(s)
        self.Pb = np.array(body_pts, float)
        self.rho = float(np.sqrt((self.Pb ** 2).sum(1)).max())
        if self.obstacle_polys:
            self.A, self.D, self.DD = _edges(self.obstacle_polys)
            self.OV = np.array([v for p in self.obstacle_polys for v in p], float)
        self.cmd = [0.0, 0.0, 0.0]
        body.velocity_func = self._velocity_func
        self.where = {}  # obstacle name -> the last contact point found with it

    def _velocity_func(self, b, gravity, damping, step):
        b.velocity = (self.cmd[0], self.cmd[1])
        b.angular_velocity = self.cmd[2]

    def command(self, v) -> None:
        """Command the twist ``v`` from now on."""
        self.cmd[:] = v
        self.body.velocity = (v[0], v[1])
        self.body.angular_velocity = v[2]

    def pose(self):
        body = self.body
        return (float(body.position.x), float(body.position.y), float(body.angle))

    def move_to(self, p) -> None:
        """Place the body at pose ``p`` (a kinematic advance)."""
        self.body.position = (p[0], p[1])
        self.body.angle = p[2]
        self.space.reindex_shapes_for_body(self.body)

    def clearance(self) -> float:
        """The distance between the object and the obstacles (inf without obstacles)."""
        if not self.obstacle_polys:
            return math.inf
        p = self.pose()
        Pb = self.Pb
        co, si = math.cos(p[2]), math.sin(p[2])
        W = np.column_stack((p[0] + co * Pb[:, 0] - si * Pb[:, 1], p[1] + si * Pb[:, 0] + co * Pb[:, 1]))
        Wd = np.roll(W, -1, axis=0) - W
        d1 = _point_segment_min(W, self.A, self.D, self.DD)
        d2 = _point_segment_min(self.OV, W, Wd, np.maximum((Wd * Wd).sum(1), 1e-300))
        return min(d1, d2)

    def contacts(self) -> dict:
        """Obstacle name -> the deepest penetration of its contacts with the body now."""
        found = {}
        body = self.body

        def visit(arb):
            other = arb.shapes[1] if arb.shapes[0].body is body else arb.shapes[0]
            name = self.names.get(other)
            pts = arb.contact_point_set.points
            depth = max((-p.distance for p in pts), default=0.0)
            found[name] = max(found.get(name, 0.0), depth)
            if pts:
                self.where[name] = (float(pts[0].point_a.x), float(pts[0].point_a.y))
        body.each_arbiter(visit)
        return found

    def overlaps(self) -> dict:
        """Obstacle name -> the depth of the body's overlap with it (before any step)."""
        start = {}
        for s in self.own:
            for q in self.space.shape_query(s):
                if q.shape is not None and q.shape in self.names:
                    depth = max((-p.distance for p in q.contact_point_set.points), default=0.0)
                    start[self.names[q.shape]] = max(start.get(self.names[q.shape], 0.0), depth)
        return start
