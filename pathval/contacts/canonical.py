"""One physical contact however the polygons are drawn: the canonical polygons of a task.

A polygon may be drawn with **flat vertices** (a vertex on the straight segment between its
two neighbours: interior angle exactly π), and one rigid part may be drawn as several
obstacles that **share an edge** (two plates side by side). Neither changes the part, so
neither may change a verdict. :func:`canonical_task` returns the task with

* every flat vertex of the object and of every obstacle removed (:func:`flat_vertices`,
  :func:`without_flat_vertices`): its two edges are one edge, and it is no corner (it
  cannot be touched as a vertex);
* obstacles that share an edge (the same two vertices, traversed in opposite senses) and
  carry the same tolerance, placement bound and origin fused into one obstacle, the
  union of both polygons, named after the first of them in task order
  (:func:`fused_obstacles`), then its flat vertices removed.

The uncertainty model this relies on (``docs/model.md``, "Contact identification: one
physical contact"): a flat vertex is a point of its edge, not a manufactured corner, so it
stays on the realized edge at its nominal ratio; obstacles fused into one part have one
placement error and one tolerance disc per shared vertex. Both are restrictions of the
model as drawn (``proofs/canonical_polygons.py``): a point at a fixed ratio of a segment
whose ends move within discs of radius t moves within the disc of radius t about its own
nominal position, and one common placement error is one element of the product of
independent ones. Over every realization of that model the canonical polygon is the same
point set as the drawn one, so each contact of a piece of a merged edge is a contact of
the merged edge and conversely (the merged edge is the union of its pieces).

Everything here is exact (fmpq orientation tests); the canonical task is computed once
per task (:func:`pathval.contacts.scene.scene_data`), and vertex and edge numbers in the
contacts refer to it (equal to the task file's numbers when nothing is removed or fused).

May use: :mod:`exactgeo`.
"""

from __future__ import annotations

import dataclasses

from exactgeo.polygons import simplicity_violation, simplicity_violation_under_tolerance

__all__ = ["flat_vertices", "without_flat_vertices", "glue", "fused_obstacles",
           "canonical_task"]


def flat_vertices(vertices) -> list[bool]:
    """Which vertices are flat: ``(v - prev) × (next - v) == 0`` and
    ``(v - prev) · (next - v) > 0`` (on the open segment between its neighbours).
    Exact."""
    n = len(vertices)
    out = []
    for i in range(n):
        (px, py), (vx, vy), (nx, ny) = vertices[i - 1], vertices[i], vertices[(i + 1) % n]
        ax, ay, bx, by = vx - px, vy - py, nx - vx, ny - vy
        out.append(ax * by - ay * bx == 0 and ax * bx + ay * by > 0)
    return out


def without_flat_vertices(vertices) -> tuple:
    """The polygon with its flat vertices removed (the same point set; the remaining
    vertices keep their order). Removing a flat vertex leaves the directions of the edges
    at its neighbours unchanged, so one pass removes every one."""
    flat = flat_vertices(vertices)
    return tuple(v for v, f in zip(vertices, flat) if not f)


def glue(a, b):
    """The polygon of two CCW polygons ``a`` and ``b`` glued along one shared edge (an edge
    p→q of ``a`` that is an edge q→p of ``b``), or None when they share none. The shared
    edge is dropped: ``a`` up to p, then ``b`` from p round to q, then the rest of ``a``
    (CCW; its area is the sum of both areas)."""
    n, m = len(a), len(b)
    edges_b = {(b[t], b[(t + 1) % m]): t for t in range(m)}
    for s in range(n):
        p, q = a[s], a[(s + 1) % n]
        t = edges_b.get((q, p))
        if t is None:
            continue
        chain = [b[(t + 2 + k) % m] for k in range(m - 2)]
        return tuple(a[:s + 1]) + tuple(chain) + tuple(a[s + 1:])
    return None


def _same_part(x, y) -> bool:
    return x.tolerance == y.tolerance and x.placement == y.placement and x.origin == y.origin


def fused_obstacles(obstacles) -> tuple:
    """Obstacles that share an edge and the same tolerance, placement bound and origin,
    fused into one (repeatedly, in task order; the name is the first one's). A fusion is
    kept only when the glued polygon is simple and stays simple under its tolerance (the
    loader's check, :func:`exactgeo.polygons.simplicity_violation_under_tolerance`);
    otherwise the obstacles stay apart (their contacts are then analysed separately, as
    before: sound, only less precise). Candidate pairs come from one map of directed
    edges, so tasks with many obstacles that share nothing cost one pass."""
    bodies = list(obstacles)
    refused: set = set()
    while True:
        owner = {}
        for k, ob in enumerate(bodies):
            vs = ob.vertices
            for t in range(len(vs)):
                owner.setdefault((vs[t], vs[(t + 1) % len(vs)]), k)
        pair = None
        for i, ob in enumerate(bodies):
            vs = ob.vertices
            for t in range(len(vs)):
                j = owner.get((vs[(t + 1) % len(vs)], vs[t]))
                if j is not None and j > i and (i, j) not in refused \
                        and _same_part(ob, bodies[j]):
                    pair = (i, j)
                    break
            if pair:
                break
        if pair is None:
            return tuple(bodies)
        i, j = pair
        x, y = bodies[i], bodies[j]
        g = without_flat_vertices(glue(x.vertices, y.vertices))
        if len(g) < 3 or len(set(g)) != len(g) or simplicity_violation(g) is not None or \
                (x.tolerance and simplicity_violation_under_tolerance(g, x.tolerance) is not None):
            refused.add(pair)
            continue
        bodies[i] = dataclasses.replace(x, vertices=g)
        del bodies[j]
        refused = set()  # indices moved


def canonical_task(task):
    """The task with flat vertices removed and abutting obstacles of one part fused
    (module docstring); the task itself when there is nothing to change."""
    obj = task.object
    ov = without_flat_vertices(obj.vertices)
    obs = fused_obstacles(task.obstacles)
    obs = tuple(ob if len(w := without_flat_vertices(ob.vertices)) == len(ob.vertices)
                else dataclasses.replace(ob, vertices=w) for ob in obs)
    if len(ov) == len(obj.vertices) and obs == tuple(task.obstacles):
        return task
    return dataclasses.replace(task, object=dataclasses.replace(obj, vertices=ov),
                               obstacles=obs)
