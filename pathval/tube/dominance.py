"""Contacts that cannot act: a corner that touches only while another corner penetrates.

The identification of :mod:`pathval.contacts` decides each basic contact on its own, so
over a box of deviations both bottom corners of a block on a floor are "possible", even
where the block is tilted so that one is certainly lower: the box holds configurations
where each one's gap is zero, but not with the other corner outside the floor. The hull
of both corners' motions then turns the part both ways. :func:`dominated` finds the pairs
that no actual configuration of the box can make.

**The rule.** Object vertex i touches edge g of a convex obstacle O only with its gap
``−cross(a, r_i) = 0`` (a the edge's direction, r_i the vertex relative to the edge, both
in one frame). If another object vertex j has, for every realization and every
configuration of the box, ``cross(a, P_j − P_i) > 0`` (P the realized vertices in the
world: j is deeper across the line of g), and j is strictly inside the half-plane of
every other edge of O, then whenever i touches g, j lies in the interior of O (a convex
polygon is the intersection of its edges' inner half-planes): the object would overlap
O, which no actual configuration does. So pair (i, g) never holds in the box.

Convexity is proven for every realization of O's vertex tolerance (consecutive edges turn
left, certainly), else O is skipped. Everything is exact rational interval arithmetic
(:mod:`exactgeo`), the angles through certified ``sin``/``cos`` enclosures.

The pairs' vertex and edge numbers are those of the canonical polygons
(:func:`pathval.contacts.canonical.canonical_task`), as in the identification.

Guarantee: every pair returned is made by no actual configuration ``(p(s) + R(θ(s))
δ_xy, θ(s) + δ_θ)``, δ in the box, s on the piece, for any realization of the task's
uncertainty (shapes, placements).

May use: :mod:`exactgeo`, :mod:`pathval.contacts`, :mod:`pathval.tube.effective`.
"""

from __future__ import annotations

from exactgeo import Interval, Q
from exactgeo.intervals import cos_interval, sin_interval

from ..contacts.canonical import canonical_task
from ..contacts.features import VERTEX_EDGE
from .effective import rotate_box

__all__ = ["dominated", "contact_relations", "certainly_overlapping"]


def _sin(theta):
    """``sin`` over ``theta``, with the sign it certainly has kept exact (the enclosure is
    padded outward: on [0, x] its lower end is slightly below 0)."""
    s = sin_interval(theta)
    if theta.lo >= 0 and theta.hi <= Q(3):  # within [0, π]
        s = Interval(max(s.lo, Q(0)), max(s.hi, Q(0)))
    elif theta.hi <= 0 and theta.lo >= -Q(3):
        s = Interval(min(s.lo, Q(0)), min(s.hi, Q(0)))
    return s


def _tol(x, t):
    return Interval(Q(x) - t, Q(x) + t)


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def _rot(c, s, x, y):
    return c * x - s * y, s * x + c * y


def _realized_edges(obs):
    """The obstacle's vertices in the world (in order), each an interval point
    enclosing every realization (tolerance, placement rotation about the origin, shift);
    None when the obstacle is not certainly convex."""
    t, pl = obs.tolerance, obs.placement
    vs = [(_tol(x, t), _tol(y, t)) for x, y in obs.vertices]
    n = len(vs)
    for k in range(n):  # convex for every realization: each corner turns left
        (x0, y0), (x1, y1), (x2, y2) = vs[k - 1], vs[k], vs[(k + 1) % n]
        if not _cross(x1 - x0, y1 - y0, x2 - x1, y2 - y1).lo > 0:
            return None
    phi = Interval(-pl.theta, pl.theta)
    c, s = cos_interval(phi), sin_interval(phi)
    ox, oy = (Q(v) for v in obs.origin)
    world = []
    for x, y in vs:
        rx, ry = _rot(c, s, x - ox, y - oy)
        world.append((rx + ox + Interval(-pl.x, pl.x), ry + oy + Interval(-pl.y, pl.y)))
    return world


def _inside_other_edges(point, world, g) -> bool:
    """Is the interval point strictly inside the half-plane of every edge but ``g`` of
    the realized convex polygon ``world`` (for every realization)?"""
    jx, jy = point
    m = len(world)
    for e in range(m):
        if e == g:
            continue
        (wx0, wy0), (wx1, wy1) = world[e], world[(e + 1) % m]
        if not _cross(wx1 - wx0, wy1 - wy0, jx - wx0, jy - wy0).lo > 0:
            return False
    return True


def _placement(box, qa, qb):
    """``(cos, sin, px, py)``: the object's angle and reference point ``p(s) + R(θ(s))
    δ_xy`` as intervals over every actual configuration of the body-frame ``box`` on the
    piece ``qa → qb`` (None: a point)."""
    qb = qa if qb is None else qb
    ta, tb = sorted((Q(qa[2]), Q(qb[2])))
    theta = Interval(ta, tb) + box[2]
    dw = rotate_box(box, ta, tb)
    px = Interval(min(Q(qa[0]), Q(qb[0])), max(Q(qa[0]), Q(qb[0]))) + dw[0]
    py = Interval(min(Q(qa[1]), Q(qb[1])), max(Q(qa[1]), Q(qb[1]))) + dw[1]
    return cos_interval(theta), _sin(theta), px, py


def _realized_vertices(task):
    """The object's vertices in its body frame, each widened by its tolerance."""
    te = task.object.tolerance
    return [(_tol(x, te), _tol(y, te)) for x, y in task.object.vertices]


def _world_vertex(placement, p):
    c, s, px, py = placement
    vx, vy = _rot(c, s, *p)
    return px + vx, py + vy


def _object_vertices(task, box, qa, qb):
    """Interval world positions of every object vertex of the canonical task, over every
    actual configuration of the body-frame ``box`` on the piece and every realization of
    the object's tolerance."""
    placement = _placement(box, qa, qb)
    return [_world_vertex(placement, p) for p in _realized_vertices(task)]


def certainly_overlapping(task, box, qa, qb=None) -> bool:
    """Does every actual configuration of the body-frame ``box`` over the piece overlap
    some obstacle, for every realization? True when some object vertex lies strictly
    inside every edge of a convex obstacle (certainly convex, every realization): no
    actual configuration is there (the contacts are rigid). A direct test, beside the
    identification's collision status (which answers "possible" as soon as some feature
    pair may touch in a way that is not a valid contact, anywhere in the box)."""
    task = canonical_task(task)
    verts = None
    for o in task.obstacles:
        world = _realized_edges(o)
        if world is None:
            continue
        if verts is None:
            verts = _object_vertices(task, box, qa, qb)
        for point in verts:
            if _inside_other_edges(point, world, -1):
                return True
    return False


def dominated(task, box, qa, qb, pairs) -> set:
    """The indices k of ``pairs`` (``[(BasicContact, item)]`` of an identification of
    ``box`` over the piece ``qa → qb``) whose vertex–edge contact no actual configuration
    makes (module docstring)."""
    return contact_relations(task, box, qa, qb, pairs)[0]


def contact_relations(task, box, qa, qb, pairs):
    """``(dropped, requires)``: ``dropped`` as :func:`dominated`; ``requires[k]``: pair
    indices that touch whenever pair k does (another vertex j of the object that is never
    above vertex i across the edge, ``cross(a, P_j − P_i) >= 0``, and strictly inside the
    obstacle's other edges: when i touches, j is on the edge, since inside is impossible).
    A pair whose required partner is not among ``pairs`` is dropped too."""
    cand = [(k, ct) for k, (ct, _) in enumerate(pairs) if ct.kind == VERTEX_EDGE]
    if len(pairs) < 2 or not cand:  # one contact alone: nothing to compare it with
        return set(), {}
    # the pairs number the vertices and edges of the canonical polygons (flat vertices
    # removed, abutting obstacles of one part fused), as the identification does
    task = canonical_task(task)
    index = {(ct.kind, ct.object_feature, ct.obstacle, ct.obstacle_feature): k
             for k, (ct, _) in enumerate(pairs)}
    P = _realized_vertices(task)
    placement = _placement(box, qa, qb)
    c, s = placement[0], placement[1]
    world_vertex = {}

    def vertex(j):  # the world position of object vertex j, every realization
        if j not in world_vertex:
            world_vertex[j] = _world_vertex(placement, P[j])
        return world_vertex[j]

    obstacles = {o.name: o for o in task.obstacles}
    edges_of: dict = {}
    drop, requires = set(), {}
    n = len(P)
    for k, ct in cand:
        o = obstacles.get(ct.obstacle)
        if o is None:
            continue
        if ct.obstacle not in edges_of:
            edges_of[ct.obstacle] = _realized_edges(o)
        world = edges_of[ct.obstacle]
        if world is None:
            continue
        m = len(world)
        g, i = ct.obstacle_feature, ct.object_feature
        # the edge direction: the difference of realized vertices (their shift cancels)
        t2, pl = 2 * o.tolerance, o.placement
        phi = Interval(-pl.theta, pl.theta)
        cp, sp = cos_interval(phi), _sin(phi)
        (gx0, gy0), (gx1, gy1) = o.vertices[g], o.vertices[(g + 1) % m]
        ex, ey = _rot(cp, sp, _tol(Q(gx1) - Q(gx0), t2), _tol(Q(gy1) - Q(gy0), t2))
        for j in range(n):
            if j == i:
                continue
            dx, dy = _rot(c, s, P[j][0] - P[i][0], P[j][1] - P[i][1])
            depth = _cross(ex, ey, dx, dy)
            if depth.lo < 0:
                continue
            if not _inside_other_edges(vertex(j), world, g):
                continue
            partner = index.get((VERTEX_EDGE, j, ct.obstacle, g))
            if depth.lo > 0 or partner is None:
                drop.add(k)
                break
            requires.setdefault(k, set()).add(partner)
    return _closed(drop, requires)


def _closed(drop, requires):
    """A pair that needs a dropped partner is dropped too (to a fixed point)."""
    changed = True
    while changed:
        changed = False
        for k, need in requires.items():
            if k not in drop and need & drop:
                drop.add(k)
                changed = True
    return drop, {k: v for k, v in requires.items() if k not in drop}
