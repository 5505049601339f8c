"""Contacts that cannot act alone: a face flush on an edge touches with both its corners.

Configuration-Evaluation asks every compatible basic contact for an error-corrective
motion, because each may be the only one acting. Two object vertices on one obstacle edge,
with the object's edge between them parallel to it, touch together: when one is on the
edge, the other is on its line, and if it is certainly within the edge's extent it is on
the edge too. Then the contact "vertex i alone" does not occur; what occurs is the set,
whose joint motion :mod:`pathval.evaluation.joint_sets` analyses. Its lone motion would
turn the object (a single corner pushed along a wall), so asking it to be error-corrective
would refuse every flush slide (:mod:`pathval.motion.constrained`).

:func:`lone_impossible` decides this exactly (rational arithmetic) under a structural rule,
which is sufficient, not necessary:

* no shape tolerance (object and obstacle) and no orientation error (object, and the
  obstacle's placement): every realization has the nominal shapes and orientation;
* the configuration's orientation is exactly 0 (at both ends of a piece), so that the
  object's vertices are its body coordinates translated; with a rational orientation
  other than 0 an object edge is never exactly parallel to a rational edge (tan of a
  non-zero rational is transcendental);
* both contacts are vertex-edge on the same edge of the same obstacle, the object's
  vertices i and j with ``(v_i − v_j) × (b − a) = 0`` (equal gaps at every translation);
* the partner j's position along the edge, ``s_j = (b − a)·(p_j − a)``, is in
  ``[0, |b − a|²]`` for every translation of the domain (the nominal value ± the bound of
  the object's pose error and the obstacle's placement translation), at the sample (at
  both ends of a piece: s_j is affine along it).

May use: :mod:`pathval.contacts`, :mod:`exactgeo`.
"""

from __future__ import annotations

from exactgeo import Q

from ..contacts.features import VERTEX_EDGE, body_pose_error_bound, realized_as_nominal

__all__ = ["lone_impossible", "paired_contacts"]


def _partner_on_edge(task, obstacle, edge, vj, ends) -> bool:
    a, b = obstacle.edge(edge)
    ux, uy = b[0] - a[0], b[1] - a[1]
    X, Y, _ = body_pose_error_bound(task)
    p = obstacle.placement
    slack = abs(ux) * (X + p.x) + abs(uy) * (Y + p.y)
    top = ux * ux + uy * uy
    for c in ends:
        s = ux * (c[0] + vj[0] - a[0]) + uy * (c[1] + vj[1] - a[1])
        if s - slack < 0 or s + slack > top:
            return False
    return True


def lone_impossible(task, contacts, c, c_end=None) -> frozenset:
    """The contacts of ``contacts`` (:class:`pathval.contacts.features.BasicContact`, at
    the configuration ``c`` or on the piece from ``c`` to ``c_end``) that cannot act
    alone: for every realization of the task's uncertainty, whenever one of them touches,
    a partner of the list touches too (the rule of the module docstring). ``task``: the
    canonical task the contacts' feature indices refer to. Exact."""
    ends = [tuple(Q(x) for x in c)] + ([] if c_end is None else [tuple(Q(x) for x in c_end)])
    if any(e[2] != 0 for e in ends):
        return frozenset()
    verts = task.object.vertices
    out = set()
    for ci in contacts:
        if ci.kind != VERTEX_EDGE:
            continue
        ob = task.obstacle(ci.obstacle)
        if not realized_as_nominal(task, ob):
            continue
        a, b = ob.edge(ci.obstacle_feature)
        ux, uy = b[0] - a[0], b[1] - a[1]
        vi = verts[ci.object_feature]
        for cj in contacts:
            if cj is ci or cj.kind != VERTEX_EDGE or cj.obstacle != ci.obstacle or \
                    cj.obstacle_feature != ci.obstacle_feature or \
                    cj.object_feature == ci.object_feature:
                continue
            vj = verts[cj.object_feature]
            if (vi[0] - vj[0]) * uy - (vi[1] - vj[1]) * ux != 0:
                continue
            if _partner_on_edge(task, ob, ci.obstacle_feature, vj, ends):
                out.add(ci)
                break
    return frozenset(out)


def paired_contacts(task, results, joint, c, c_end=None) -> frozenset:
    """The contacts of ``results`` (per-contact results of one sample or piece) that need
    no lone motion: :func:`lone_impossible`, kept only where a set containing the contact
    was analysed (``joint``: its :class:`pathval.motion.joint.JointResult` list), so that
    what does occur, the set, is decided by its joint motion."""
    lone = lone_impossible(task, [r.contact for r in results], c, c_end)
    return frozenset(x for x in lone if any(x in j.contacts for j in joint))
