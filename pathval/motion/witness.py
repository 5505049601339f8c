"""Proofs that a basic contact really occurs somewhere in a part of the uncertainty.

A −1 of :func:`pathval.motion_region` may carry a *witness*: two parameter boxes (object
rotation error, obstacle rotation error, friction) in each of which one label is certain
for every realization. That alone does not show the ambiguity is real: the contact might
not occur for any realization in one of the boxes. :func:`prove_occurrence` closes the
gap: it looks for a segment of realizations inside a box along which the contact
certainly occurs at some point, and returns it as a :class:`ContactRealization`.

Guarantee (proven, exact interval arithmetic): when a :class:`ContactRealization` is
returned, there is a realization of the uncertainty on the segment from ``a`` to ``b``
(both ends have the same rotation errors and the same friction; the translations of
sources (b), (c), (d) and the manufacturing displacements (a) of the contact's vertex and
of its edge's two ends are interpolated linearly; every other vertex is nominal) at which
the basic contact occurs: the gap is zero, the contact point lies within the edge, the
two adjacent edges stay outside, and the rest of the object is clear of every obstacle
(interiors disjoint; the other obstacles at their nominal placement and shape). The proof: the gap is certainly negative at one end and
certainly positive at the other and continuous along the segment, so it vanishes
somewhere on it (intermediate values), while the other conditions are certified for
every realization in a box around the segment (:meth:`_Problem.clear` for the last). Both ends are checked *realizable* in exact
arithmetic: the object's rotation error is split as ``θ_c + θ_d`` and its translation as
``t_c + R(θ_c) t_d`` within the gripper (c) and object-in-gripper (d) bounds, the
placement (b) within its box, each displaced vertex within its tolerance disc (a)
(``docs/model.md``, "Uncertainty model"); the bounds are convex, so the whole segment is
realizable. ``None`` means that no proof was found (not that the contact cannot occur).

The search itself runs in floats (it only proposes candidates; every claim is checked in
exact interval arithmetic): the gap and the position along the edge are affine in the
translations, so their values at the base point and at unit steps give the point of the
zero set of the gap nearest the edge's midpoint.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from flint import fmpq

from exactgeo import Interval, Truth

from exactgeo import Q, point_strictly_inside

from ..contacts import geometry as g
from ..contacts.enclosures import VERTEX_EDGE, BasicContact, ParameterBox, contact_geometry
from ..contacts.features import in_edge

__all__ = ["PoseError", "Realization", "ContactRealization", "prove_occurrence"]

_ZERO = fmpq(0)


@dataclass(frozen=True)
class PoseError:
    """One pose error ``(x, y, θ)`` (exact rationals; lengths in the task unit, radians)."""

    x: fmpq
    y: fmpq
    theta: fmpq

    def as_list(self) -> list[str]:
        return [str(self.x), str(self.y), str(self.theta)]

    def __str__(self) -> str:
        return f"({float(self.x):.6g}, {float(self.y):.6g}, {float(self.theta):.6g})"


@dataclass(frozen=True)
class Realization:
    """One realization of sources (a)-(d): the gripper error (c), the object-in-gripper
    error (d) (both body frame), the obstacle's placement error (b), and the manufacturing
    errors (a) of the vertices that take part in the contact (every other vertex nominal):
    ``object_vertices`` / ``obstacle_vertices`` map a vertex index to its displacement."""

    gripper: PoseError
    object_in_gripper: PoseError
    placement: PoseError
    object_vertices: dict
    obstacle_vertices: dict

    def as_dict(self) -> dict:
        def vs(d):
            return {str(i): [str(x), str(y)] for i, (x, y) in sorted(d.items())}

        return {"gripper": self.gripper.as_list(),
                "object_in_gripper": self.object_in_gripper.as_list(),
                "placement": self.placement.as_list(),
                "object_vertex_errors": vs(self.object_vertices),
                "obstacle_vertex_errors": vs(self.obstacle_vertices)}

    def __str__(self) -> str:
        return (f"gripper {self.gripper}, object in gripper {self.object_in_gripper}, "
                f"placement {self.placement}")


@dataclass(frozen=True)
class ContactRealization:
    """A segment of realizations from ``a`` to ``b`` (same rotations, friction ``mu``) on
    which the contact certainly occurs at some point (module docstring)."""

    contact: BasicContact
    a: Realization
    b: Realization
    mu: fmpq

    def as_dict(self) -> dict:
        return {"segment": [self.a.as_dict(), self.b.as_dict()], "mu": str(self.mu)}

    def __str__(self) -> str:
        return (f"the contact occurs between [{self.a}] and [{self.b}] (mu "
                f"{float(self.mu):.6g})")


def _q(x: float) -> fmpq:
    """A short rational near x (9 decimals); exactness comes from the checks, not from x."""
    return fmpq(int(round(x * 10**9)), 10**9)


#: Half-width of the square inscribed (with margin) in a tolerance disc, per unit radius.
_IN_DISC = fmpq(7, 10)


def _split_rotation(task, rho: fmpq):
    """(θ_c, θ_d, translation half-widths of δt, whether δt is split over t_c and t_d) for
    object rotation error ρ, realizable within the bounds of (c) and (d)."""
    gc, gd = task.uncertainty.gripper, task.uncertainty.object_in_gripper
    if abs(rho) <= gd.theta:
        # θ_c = 0: δt = t_c + t_d ranges over the whole sum of the two boxes
        return _ZERO, rho, (gc.x + gd.x, gc.y + gd.y), True
    sgn = 1 if rho > 0 else -1
    th_d = sgn * gd.theta
    return rho - th_d, th_d, (gc.x, gc.y), False


class _Problem:
    """The contact at c with rotations and friction fixed at the point ``pt``; variables
    z = (δt_x, δt_y, s_x, s_y, e_v, e_e) with |z_i| <= half_i: the composed translation
    error, the placement translation, the displacement e_v of the contact's vertex and the
    common displacement e_e of the two ends of the contact's edge."""

    def __init__(self, task, c, contact, pt):
        self.task, self.c, self.contact, self.pt = task, c, contact, pt
        self.obstacle = task.obstacle(contact.obstacle)
        self.th_c, self.th_d, (hx, hy), self.use_d = _split_rotation(task, pt.obj_rot.lo)
        pl = self.obstacle.placement
        t_obj, t_obs = task.object.tolerance, self.obstacle.tolerance
        self.t_v, self.t_e = (t_obj, t_obs) if contact.kind == VERTEX_EDGE else (t_obs, t_obj)
        rv, re = self.t_v * _IN_DISC, self.t_e * _IN_DISC
        self.half = [hx, hy, pl.x, pl.y, rv, rv, re, re]

    def _moved(self, ev, ee, r_v, r_e):
        """The task with the contact's vertex moved by ev and its edge by ee, tolerances
        (r_v for the vertex's polygon, r_e for the edge's) covering the rest of a range."""
        task, ct = self.task, self.contact
        obj, obs = task.object, self.obstacle
        ov, bv = list(obj.vertices), list(obs.vertices)
        n, m = len(ov), len(bv)

        def mv(vs, i, e):
            vs[i] = (vs[i][0] + e[0], vs[i][1] + e[1])

        if ct.kind == VERTEX_EDGE:
            mv(ov, ct.object_feature, ev)
            mv(bv, ct.obstacle_feature, ee)
            mv(bv, (ct.obstacle_feature + 1) % m, ee)
            t_obj, t_obs = r_v, r_e
        else:
            mv(bv, ct.obstacle_feature, ev)
            mv(ov, ct.object_feature, ee)
            mv(ov, (ct.object_feature + 1) % n, ee)
            t_obj, t_obs = r_e, r_v
        o2 = replace(obs, vertices=tuple(bv), tolerance=t_obs)
        return replace(task, object=replace(obj, vertices=tuple(ov), tolerance=t_obj),
                       obstacles=tuple(o2 if o.name == obs.name else o for o in task.obstacles))

    def _realized(self, lo, hi):
        """(task with the displaced vertices, its contact obstacle, pose frame, shift box)
        covering every z in [lo, hi]."""
        mid = [(a + b) / 2 for a, b in zip(lo, hi)]
        rad = [(b - a) / 2 for a, b in zip(lo, hi)]
        task = self._moved(mid[4:6], mid[6:8], max(rad[4], rad[5]), max(rad[6], rad[7]))
        ob = task.obstacle(self.contact.obstacle)
        iv = [Interval(lo[i], hi[i]) for i in range(4)]
        shift = (iv[2], iv[3])
        fr = _WorldPose(self.c, self.pt, (iv[0], iv[1]))
        return task, ob, fr, shift

    def geometry(self, lo, hi=None):
        """Enclosures of the contact over the box lo <= z <= hi (a point when hi is None)."""
        task, _, fr, shift = self._realized(lo, lo if hi is None else hi)
        return contact_geometry(task, self.c, self.contact, self.pt, dt_body=fr.dt_body,
                                shift=shift)

    def clear(self, lo, hi) -> bool:
        """Is the realized object certainly clear of every obstacle for every z in
        [lo, hi], apart from the contact itself? Certified: every pair (object edge,
        obstacle edge) is proven disjoint (bounding boxes apart, or one segment strictly on
        one side of the other's line), except the two pairs that meet at the contact
        point, and for the other obstacles neither polygon holds a vertex of the other.
        Boundaries that do not cross leave the interiors disjoint or nested; nesting is
        excluded at the contact by its validity (near the contact the object is outside
        the obstacle) and elsewhere by the vertex test. Other obstacles are taken at their
        nominal placement and shape (a realization like any other)."""
        task, ob, fr, shift = self._realized(lo, hi)
        obj = task.object
        body = [_tol_box(v, obj.tolerance) for v in obj.vertices]
        world_obj = [g.add(fr.t_world, g.rotate(fr.rot_obj, b)) for b in body]
        o = g.box(ob.origin)
        world_ob = [g.add(g.add(o, g.rotate(fr.rot_obs, g.sub(_tol_box(v, ob.tolerance), o))),
                          shift) for v in ob.vertices]
        ct = self.contact
        n, m = len(world_obj), len(world_ob)
        if ct.kind == VERTEX_EDGE:
            i = ct.object_feature
            skip = {((i - 1) % n, ct.obstacle_feature), (i, ct.obstacle_feature)}
        else:
            j = ct.obstacle_feature
            skip = {(ct.object_feature, (j - 1) % m), (ct.object_feature, j)}
        for other in task.obstacles:
            if other.name == ob.name:
                pts, excluded = world_ob, skip
            else:  # any realization of the other obstacles will do: the nominal one
                pts, excluded = [g.box(v) for v in other.vertices], set()
            if not _polygons_clear(world_obj, pts, excluded):
                return False
            # boundaries apart: the interiors are disjoint unless one polygon holds the
            # other (impossible at the contact, whose neighbourhood is outside)
            if other.name != ob.name and not (
                    point_strictly_inside(pts[0], world_obj) is Truth.FALSE
                    and point_strictly_inside(world_obj[0], pts) is Truth.FALSE):
                return False
        return True

    def realization(self, z) -> Realization:
        gc = self.task.uncertainty.gripper
        dt = z[0:2]
        if self.use_d:  # θ_c = 0: δt = t_c + t_d, t_c as much of δt as the gripper bound takes
            tc = (max(-gc.x, min(gc.x, dt[0])), max(-gc.y, min(gc.y, dt[1])))
            td = (dt[0] - tc[0], dt[1] - tc[1])
        else:
            tc, td = tuple(dt), (_ZERO, _ZERO)
        ct = self.contact
        ev, ee = tuple(z[4:6]), tuple(z[6:8])
        if ct.kind == VERTEX_EDGE:
            m = len(self.obstacle.vertices)
            ov = {ct.object_feature: ev}
            bv = {ct.obstacle_feature: ee, (ct.obstacle_feature + 1) % m: ee}
        else:
            n = len(self.task.object.vertices)
            ov = {ct.object_feature: ee, (ct.object_feature + 1) % n: ee}
            bv = {ct.obstacle_feature: ev}
        return Realization(PoseError(tc[0], tc[1], self.th_c), PoseError(td[0], td[1], self.th_d),
                           PoseError(z[2], z[3], self.pt.obs_rot.lo), ov, bv)

    def realizable(self, z) -> bool:
        """Exact check of every bound at z (boxes of (b)-(d), discs of (a))."""
        if any(abs(x) > h for x, h in zip(z, self.half)):
            return False
        return (z[4] ** 2 + z[5] ** 2 <= self.t_v ** 2 and z[6] ** 2 + z[7] ** 2 <= self.t_e ** 2)


class _WorldPose:
    """The object's world pose for one parameter point and a box ``dt_body`` of the
    composed body-frame translation error: reference point ``t_world`` and rotation
    ``rot_obj``; ``rot_obs``: the obstacle's rotation."""

    __slots__ = ("dt_body", "t_world", "rot_obj", "rot_obs")

    def __init__(self, c, params: ParameterBox, dt_body):
        self.dt_body = dt_body
        thc = Q(c[2])
        self.t_world = g.add(g.box((c[0], c[1])), g.rotate(g.rotation(thc), dt_body))
        self.rot_obj = g.rotation(params.obj_rot + thc)
        self.rot_obs = g.rotation(params.obs_rot)


def _tol_box(p, tol) -> g.Box:
    return g.box_around(p, tol) if tol else g.box(p)


def _orient(a, b, c) -> Interval:
    return g.cross(g.sub(b, a), g.sub(c, a))


def _strictly_one_side(a, b, c, d) -> bool:
    """Are c and d certainly strictly on the same side of the line ab?"""
    o1, o2 = _orient(a, b, c), _orient(a, b, d)
    return (o1.lo > 0 and o2.lo > 0) or (o1.hi < 0 and o2.hi < 0)


def _polygons_clear(P, Q_, excluded) -> bool:
    """Certified: every edge pair (i of P, j of Q_) not in ``excluded`` is disjoint."""
    n, m = len(P), len(Q_)
    ep = [(P[i], P[(i + 1) % n]) for i in range(n)]
    eq = [(Q_[j], Q_[(j + 1) % m]) for j in range(m)]
    bp = [g.box_hull(e) for e in ep]
    bq = [g.box_hull(e) for e in eq]
    for i, (a, b) in enumerate(ep):
        for j, (c, d) in enumerate(eq):
            if (i, j) in excluded or not g.boxes_may_overlap(bp[i], bq[j]):
                continue
            if not (_strictly_one_side(a, b, c, d) or _strictly_one_side(c, d, a, b)):
                return False
    return True


def _points(box: ParameterBox):
    """Rotation/friction points of the box to try: the midpoint, then the corners."""
    yield box.midpoint()
    if not (box.obj_rot.is_point and box.obs_rot.is_point and box.mu.is_point):
        yield from box.corners()


def prove_occurrence(task, c, contact: BasicContact, box: ParameterBox,
                     attempts: int = 3) -> ContactRealization | None:
    """A proof that ``contact`` occurs at measured configuration ``c`` for some
    realization whose rotation errors and friction lie in ``box`` (module docstring), or
    None when none was found within ``attempts`` rotation points of the box."""
    for n, pt in enumerate(_points(box)):
        if n >= attempts:
            break
        pr = _Problem(task, c, contact, pt)
        r = _attempt(pr)
        if r is _HOPELESS:
            return None
        if r is not None:
            return r
    return None


#: _attempt's answer when the translations cannot come near the contact (other rotation
#: points of the box would not change that: they move the contact point much less).
_HOPELESS = object()


def _attempt(pr: _Problem):
    live = [i for i in range(8) if pr.half[i] > 0]
    if not live:
        return _HOPELESS  # nothing to close the gap with

    def z_of(u):
        z = [_ZERO] * 8
        for i, ui in zip(live, u):
            z[i] = ui * pr.half[i]
        return z

    g0 = pr.geometry([_ZERO] * 8)
    amax = float(g0.along_max.mid)
    if not amax > 0:
        return None
    gap0, al0 = float(g0.gap.mid), float(g0.along.mid) / amax
    G, A = [], []
    for i in range(len(live)):
        e = [_ZERO] * len(live)
        e[i] = fmpq(1)
        gi = pr.geometry(z_of(e))
        G.append(float(gi.gap.mid) - gap0)
        A.append(float(gi.along.mid) / float(gi.along_max.mid) - al0)
    G, A = np.array(G), np.array(A)
    gn = float(G @ G)
    if not gn > 0:
        return _HOPELESS
    # linear reach over the box: far short of the edge or of a zero gap -> give up
    if abs(al0) - 0.5 > 2 * float(np.abs(A).sum()) or abs(gap0) > 2 * float(np.abs(G).sum()):
        return _HOPELESS
    cands = []
    M = np.vstack([G, A])
    MM = M @ M.T
    if len(live) > 1 and abs(np.linalg.det(MM)) > 1e-12 * MM[0, 0] * MM[1, 1]:
        # the contact point where it is (when inside the edge) or just inside an end
        for lim in (0.45, 0.499):
            target = min(max(al0, -lim), lim)
            cands.append(M.T @ np.linalg.solve(MM, np.array([-gap0, target - al0])))
    cands.append(-gap0 * G / gn)
    e = G / np.sqrt(gn)
    for u in cands:
        if not np.all(np.isfinite(u)) or np.max(np.abs(u)) > 0.95:
            continue
        for eps in (1e-6, 1e-3):
            zm = z_of([_q(x) for x in u - eps * e])
            zp = z_of([_q(x) for x in u + eps * e])
            if not (pr.realizable(zm) and pr.realizable(zp)):
                continue
            gm, gp = pr.geometry(zm).gap, pr.geometry(zp).gap
            if not ((gm.hi < 0 < gp.lo) or (gp.hi < 0 < gm.lo)):
                continue
            lo = [min(x, y) for x, y in zip(zm, zp)]
            hi = [max(x, y) for x, y in zip(zm, zp)]
            gb = pr.geometry(lo, hi)
            if (in_edge(gb.along, gb.along_max) is Truth.TRUE
                    and gb.applicable is Truth.TRUE and pr.clear(lo, hi)):
                return ContactRealization(pr.contact, pr.realization(zm), pr.realization(zp),
                                          pr.pt.mu.lo)
    return None
