"""The certified collision status of a configuration (part of paper §3.2.1).

``"free"`` only when no realization of the uncertainty makes the object overlap an
obstacle; ``"colliding"`` only when every realization does; ``"possible"`` otherwise. The
proof is by connectivity: when no feature pair can touch for any realization, the overlap
status is the same for all realizations, and it is decided at one of them (the nominal
configuration, :func:`nominal_overlaps`). A nominal overlap is treated as contact only
when every piece of evidence of it (a vertex inside the other polygon, a proper edge
crossing) involves a feature pair that may touch; evidence that involves none persists in
every realization: colliding (:func:`overlap_explained`).

:func:`collision_status` holds the rule; the polygon tests are
:func:`exactgeo.polygons.points_strictly_inside` and
:func:`~exactgeo.polygons.segments_cross_properly`, run in the arithmetic of the scene
data they are given.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.features`, :mod:`pathval.contacts.scene`,
:mod:`pathval.contacts.planar`.
"""

from __future__ import annotations

import enum

import numpy as np

from exactgeo import ExactIntervals, Truth

from exactgeo.polygons import points_strictly_inside, segments_cross_properly

from .features import EDGE_VERTEX, VERTEX_EDGE
from .planar import rotate, rotation

__all__ = ["CollisionStatus", "FREE_OF_COLLISION", "COLLIDING", "POSSIBLY_COLLIDING",
           "nominal_polygons", "nominal_overlaps", "overlap_explained", "overlap_explained_on_piece",
           "collision_status"]


class CollisionStatus(enum.StrEnum):
    """The certified collision status (equal to its string value)."""

    FREE = "free"
    COLLIDING = "colliding"
    POSSIBLE = "possible"


FREE_OF_COLLISION = CollisionStatus.FREE
COLLIDING = CollisionStatus.COLLIDING
POSSIBLY_COLLIDING = CollisionStatus.POSSIBLE


def nominal_polygons(td, ch, smp, o):
    """The object at the nominal configurations of samples ``smp`` (S, n) and obstacle
    ``o`` at its nominal placement (m,), as coordinate arrays (no uncertainty)."""
    S, n = smp.size, td.n
    c, s = rotation(ch.cth[smp])
    # unrounded: at an exact rotation (θ = 0) the polygons stay exact points
    rx, ry = rotate((c.reshape(S, 1), s.reshape(S, 1)), td.ovx.reshape(1, n),
                    td.ovy.reshape(1, n), bits=None)
    Px = ch.cx[smp].reshape(S, 1) + rx
    Py = ch.cy[smp].reshape(S, 1) + ry
    Ox, Oy = td.obstacle_coords(o)
    return Px, Py, Ox, Oy


def _evidence(Px, Py, Ox, Oy):
    """Kleene int8 arrays: object vertices strictly inside the obstacle (S, n), obstacle
    vertices strictly inside the object (S, m), proper edge crossings (S, n, m)."""
    S, n = Px.shape
    m = Ox.shape[0]
    nx, mx = (np.arange(n) + 1) % n, (np.arange(m) + 1) % m
    r1 = points_strictly_inside(Px.reshape(S, n, 1), Py.reshape(S, n, 1),
                                Ox.reshape(1, 1, m), Oy.reshape(1, 1, m),
                                Ox[mx].reshape(1, 1, m), Oy[mx].reshape(1, 1, m))
    r2 = points_strictly_inside(Ox.reshape(1, m, 1), Oy.reshape(1, m, 1),
                                Px.reshape(S, 1, n), Py.reshape(S, 1, n),
                                Px[:, nx].reshape(S, 1, n), Py[:, nx].reshape(S, 1, n))
    r3 = segments_cross_properly(Px.reshape(S, n, 1), Py.reshape(S, n, 1),
                                 Px[:, nx].reshape(S, n, 1), Py[:, nx].reshape(S, n, 1),
                                 Ox.reshape(1, 1, m), Oy.reshape(1, 1, m),
                                 Ox[mx].reshape(1, 1, m), Oy[mx].reshape(1, 1, m))
    return r1.reshape(S, n), np.broadcast_to(r2, (S, m)), r3.reshape(S, n, m)


def nominal_overlaps(td, ch, smp, o, refine=None) -> np.ndarray:
    """Do the interiors of the object at the nominal configuration (no uncertainty) and
    the nominal obstacle ``o`` overlap (a vertex strictly inside the other polygon, or a
    proper edge crossing)? Kleene int8 per sample, certified in ``td``'s arithmetic.

    ``refine(s) -> (exact scene data, exact samples, index)``: where the answer is
    undetermined, the undetermined pieces of evidence alone are evaluated again in exact
    arithmetic (the same tests, per point and per edge pair; the certain ones agree with
    exact)."""
    r1, r2, r3 = _evidence(*nominal_polygons(td, ch, smp, o))
    S = smp.size
    parts = [r1.reshape(S, -1), r2.reshape(S, -1), r3.reshape(S, -1)]
    out = np.concatenate(parts, axis=1).max(axis=1, initial=-1).astype(np.int8)
    if refine is not None:
        for k in np.flatnonzero(out == 0):
            out[k] = _exact_pieces(*refine(int(smp[k])), o, r1[k], r2[k], r3[k])
    return out


def _exact_pieces(tdx, chx, s, o, r1, r2, r3) -> int:
    """The overlap of sample ``s`` from its float evidence (none TRUE) with the
    undetermined pieces evaluated in exact arithmetic."""
    Px, Py, Ox, Oy = nominal_polygons(tdx, chx, np.array([s]), o)
    Px, Py = Px.reshape(-1), Py.reshape(-1)
    n, m = Px.shape[0], Ox.shape[0]
    nx, mx = (np.arange(n) + 1) % n, (np.arange(m) + 1) % m
    best = -1
    u = np.flatnonzero(r1 == 0)
    if u.size:
        r = points_strictly_inside(Px[u].reshape(-1, 1), Py[u].reshape(-1, 1), Ox.reshape(1, m),
                                   Oy.reshape(1, m), Ox[mx].reshape(1, m), Oy[mx].reshape(1, m))
        best = max(best, int(r.max()))
    u = np.flatnonzero(r2 == 0)
    if u.size:
        r = points_strictly_inside(Ox[u].reshape(-1, 1), Oy[u].reshape(-1, 1), Px.reshape(1, n),
                                   Py.reshape(1, n), Px[nx].reshape(1, n), Py[nx].reshape(1, n))
        best = max(best, int(r.max()))
    i, j = np.nonzero(r3 == 0)
    if i.size:
        r = segments_cross_properly(Px[i], Py[i], Px[nx[i]], Py[nx[i]], Ox[j], Oy[j],
                                    Ox[mx[j]], Oy[mx[j]])
        best = max(best, int(r.max()))
    return best


def overlap_explained(td, ch, s, o, touching) -> tuple[Truth, str | None]:
    """For an object that overlaps obstacle ``o`` at the nominal configuration of sample
    ``s``: can every piece of evidence of the overlap vanish through a feature pair that
    may touch (``touching``: BasicContacts with that obstacle)?

    A vertex stays inside, and a crossing stays a crossing, in every realization unless
    one of the feature pairs involved can touch (the realization set is connected). FALSE
    (with the reason) when some evidence involves no pair that can touch: then every
    realization overlaps. TRUE when all of it does. UNDETERMINED when the nominal tests
    cannot be decided. Evidence is examined in order (object vertices, obstacle vertices,
    edge pairs)."""
    n, m = td.n, int(td.m[o])
    ve = {(t.object_feature, t.obstacle_feature) for t in touching if t.kind == VERTEX_EDGE}
    ev = {(t.object_feature, t.obstacle_feature) for t in touching if t.kind == EDGE_VERTEX}
    r1, r2, r3 = _evidence(*nominal_polygons(td, ch, np.array([s]), o))
    unsure = False
    obj_v = {i for i, _ in ve}
    for i in range(n):
        r = int(r1[0, i])
        unsure |= r == 0
        if r > 0 and i not in obj_v:
            return Truth.FALSE, f"object vertex {i} is inside it and cannot reach its boundary"
    obs_v = {j for _, j in ev}
    for j in range(m):
        r = int(r2[0, j])
        unsure |= r == 0
        if r > 0 and j not in obs_v:
            return Truth.FALSE, f"its vertex {j} is inside the object and cannot reach its boundary"
    for k in range(n):
        for j in range(m):
            r = int(r3[0, k, j])
            unsure |= r == 0
            if r > 0 and not ((k, j) in ev or (k, (j + 1) % m) in ev or (k, j) in ve
                              or ((k + 1) % n, j) in ve):
                return Truth.FALSE, f"object edge {k} crosses its edge {j} and cannot stop crossing"
    return (Truth.UNDETERMINED, None) if unsure else (Truth.TRUE, None)


def overlap_explained_on_piece(td, ch, s, o, touching, touchable) -> tuple[Truth, str | None]:
    """:func:`overlap_explained` for piece ``s`` of ``ch`` (a piece of path): is every
    nominal overlap with obstacle ``o``, at every configuration of the piece, explained
    by a pair that may touch *at that configuration*?

    ``touching``: the pairs with ``o`` that may touch somewhere on the piece;
    ``touchable``: those of them proven to be touchable at every configuration of the
    piece (:func:`pathval.contacts.identification.touchable_on_piece`). A piece of evidence (a
    vertex inside the other polygon, a proper crossing) is explained when one of its pairs
    is touchable; when none of its pairs may touch, it cannot change along the piece and
    its value at the start holds throughout (FALSE, with the reason, when it is present
    there: every realization overlaps at every configuration); when some may touch but
    none is touchable, it must be certainly absent on the whole piece. Otherwise
    UNDETERMINED."""
    n, m = td.n, int(td.m[o])

    def sets(pairs):
        return ({(t.object_feature, t.obstacle_feature) for t in pairs if t.kind == VERTEX_EDGE},
                {(t.object_feature, t.obstacle_feature) for t in pairs if t.kind == EDGE_VERTEX})

    ve, ev = sets(touching)
    tve, tev = sets(touchable)
    smp = np.array([s])
    r_box = _evidence(*nominal_polygons(td, ch, smp, o))
    # the start in exact arithmetic (a point: ties that floats leave open are decided)
    r_start = _evidence(*nominal_polygons(td.exact(), ch.starts().subset(ExactIntervals, [s]),
                                          np.array([0]), o))

    def judge(code_start, code_box, pairs_ve, pairs_ev, what):
        if any(p in tve for p in pairs_ve) or any(p in tev for p in pairs_ev):
            return None
        if any(p in ve for p in pairs_ve) or any(p in ev for p in pairs_ev):
            return None if code_box < 0 else (Truth.UNDETERMINED, None)
        if code_start > 0:
            return Truth.FALSE, what
        return None if code_start < 0 else (Truth.UNDETERMINED, None)

    out = []
    for i in range(n):
        out.append(judge(int(r_start[0][0, i]), int(r_box[0][0, i]),
                         [(i, j) for j in range(m)], [],
                         f"object vertex {i} is inside it and cannot reach its boundary"))
    for j in range(m):
        out.append(judge(int(r_start[1][0, j]), int(r_box[1][0, j]), [],
                         [(k, j) for k in range(n)],
                         f"its vertex {j} is inside the object and cannot reach its boundary"))
    for k in range(n):
        for j in range(m):
            out.append(judge(int(r_start[2][0, k, j]), int(r_box[2][0, k, j]),
                             [(k, j), ((k + 1) % n, j)], [(k, j), (k, (j + 1) % m)],
                             f"object edge {k} crosses its edge {j} and cannot stop crossing"))
    bad = [x for x in out if x is not None]
    for x in bad:
        if x[0] is Truth.FALSE:
            return x
    return bad[0] if bad else (Truth.TRUE, None)


def collision_status(near, touching, S, notes, overlap_of, explained_of, defer=None,
                     piece_overlap_of=None, piece_explained_of=None):
    """Certified overlap status (module docstring) of one configuration.

    ``near``: (index, name) of the obstacles whose boxes may meet the object's;
    ``touching``: feature pairs that may touch; ``S``: the compatible ones;
    ``overlap_of(o)``: the nominal overlap (Truth); ``explained_of(o, touching_here)``:
    :func:`overlap_explained`; ``defer(o, touching_here, overlap)``: lets a filter ask
    for None when its own enclosures cannot settle an obstacle. Appends reasons to
    ``notes``.

    **Pieces of path.** With ``piece_overlap_of`` the configuration is a piece of path:
    ``touching`` holds the pairs that may touch *anywhere* on it, ``overlap_of(o)`` is
    the nominal overlap at its start and ``piece_overlap_of(o)`` the nominal overlap over
    the whole piece. Where no pair with obstacle ``o`` may touch, the overlap cannot change
    along the piece (it changes only through a touch; the set of (configuration,
    realization) pairs is connected), so the rule above applies with the start's value.
    Where one may, the piece is free of collision with ``o`` when the nominal motion
    certainly does not overlap ``o`` anywhere on the piece, or when
    ``piece_explained_of(o, here)`` (:func:`overlap_explained_on_piece`) explains the
    overlap at every configuration by pairs that touch *there*: the union of the touching
    pairs over the piece does not show that (a part entering a thin wall touches it on
    entry and is deep inside a moment later). Otherwise the status is "possible"."""
    inapplicable = [t for t in touching if t not in S]
    if inapplicable:
        notes.append(
            "features may touch in a way that is not a valid contact (the object would "
            f"penetrate): {inapplicable[0].describe()}"
        )
        return POSSIBLY_COLLIDING
    if not near:
        return FREE_OF_COLLISION
    verdicts = []
    for o, name in near:
        v = overlap_of(o)
        here = [t for t in touching if t.obstacle == name]
        if defer is not None and defer(o, bool(here), v):
            return None
        if piece_overlap_of is not None and here:
            if piece_overlap_of(o) is Truth.FALSE:
                continue
            e, why = piece_explained_of(o, here)
            if e is Truth.FALSE:
                notes.append(f"every realization of the uncertainty overlaps obstacle "
                             f"'{name}': {why}")
                return COLLIDING
            if e is Truth.UNDETERMINED:
                verdicts.append(POSSIBLY_COLLIDING)
                notes.append(f"the nominal motion may overlap obstacle '{name}' on this piece "
                             "where no touch explains it")
            else:
                notes.append(f"the nominal motion overlaps obstacle '{name}' on this piece by "
                             "less than the uncertainty: treated as contact")
            continue
        if v is Truth.TRUE and not here:
            notes.append(f"every realization of the uncertainty overlaps obstacle '{name}'")
            return COLLIDING
        if v is Truth.TRUE:
            e, why = explained_of(o, here)
            if e is Truth.FALSE:
                notes.append(f"every realization of the uncertainty overlaps obstacle "
                             f"'{name}': {why}")
                return COLLIDING
            if e is Truth.UNDETERMINED:
                verdicts.append(POSSIBLY_COLLIDING)
                notes.append(f"overlap with obstacle '{name}' could not be decided")
                continue
            notes.append(
                f"the nominal configuration overlaps obstacle '{name}' by less than the "
                "uncertainty: treated as contact"
            )
        elif v is Truth.UNDETERMINED and not here:
            verdicts.append(POSSIBLY_COLLIDING)
            notes.append(f"overlap with obstacle '{name}' could not be decided")
    if POSSIBLY_COLLIDING in verdicts:
        return POSSIBLY_COLLIDING
    # No realization touches except through valid contacts (S), and every nominal overlap
    # can vanish through them: the overlap is the contact the compliant controller keeps.
    return FREE_OF_COLLISION



