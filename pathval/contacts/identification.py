"""The Contact Identification Tool (paper §3.2.1), certified.

:func:`identify_contacts` returns, for a measured configuration ``c``, the set S of basic
contacts that ``c`` is compatible with and the flag d (distinguishable), with the
certified collision status of ``c``.

Guarantees (``docs/model.md``, "Contact identification"):

* **Sound compatibility.** A basic contact that occurs for some realization of the
  uncertainty (gap zero, contact point within the edge, adjacent edges outside) is always
  in S. S may contain contacts that cannot occur (over-approximation is the safe side).
* **Collision status** (:mod:`pathval.contacts.collision`). ``"free"`` only when no realization
  makes the object overlap an obstacle; ``"colliding"`` only when every realization does;
  ``"possible"`` otherwise.
* **Distinguishability** (:func:`distinguishable_samples`). d is TRUE when S holds at
  most one basic contact, or when no two contacts of S can occur in one realization and
  the sensed force domains of every two, widened by the sensor bound (e), are certainly
  disjoint (:mod:`pathval.contacts.forces`): the sensed configuration and force then
  identify the contact. Anything not proven gives FALSE (sets of contacts that may act
  together always do).
* Far-away obstacles and features are pruned with certified bounding boxes first.

The identification is written once, over a block of samples in any arithmetic of
:mod:`exactgeo.arithmetics` (:func:`identify_block`); :func:`identify_contacts` is its
scalar form in exact rational intervals, with the force test of :mod:`pathval.contacts.forces`.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.features`, :mod:`pathval.contacts.enclosures`,
:mod:`pathval.contacts.collision`, :mod:`pathval.contacts.forces`, :mod:`pathval.contacts.scene`,
:mod:`pathval.contacts.planar`, :mod:`pathval.errors`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from exactgeo import ExactIntervals, Interval, Q, Truth
from flint import fmpq
from exactgeo.floatintervals import TRUTH_FALSE, TRUTH_TRUE, as_truth

from .collision import (
    COLLIDING,
    FREE_OF_COLLISION,
    POSSIBLY_COLLIDING,
    CollisionStatus,
    collision_status,
    nominal_overlaps,
    overlap_explained,
    overlap_explained_on_piece,
)
from .enclosures import BasicContact, contact_enclosures, contact_geometry, edge_end_code
from ..errors import CertificationError
from .forces import (
    co_occurrence_excluded,
    force_compatible,
    force_domain_generators,
    forces_separated,
    reaction_enclosures,
)
from .planar import rotate, rotation, with_tolerance
from .features import in_edge_code
from .scene import Samples, params_of, rerun_exact, scene_data

__all__ = [
    "ContactIdentification",
    "identify_contacts",
    "identify_block",
    "force_domain_generators",
    "CollisionStatus",
    "FREE_OF_COLLISION",
    "COLLIDING",
    "POSSIBLY_COLLIDING",
]


@dataclass(frozen=True)
class ContactIdentification:
    """Result of :func:`identify_contacts`.

    ``contacts``: S, sorted; ``distinguishable``: d; ``collision``: "free", "colliding"
    or "possible" (a :class:`~pathval.contacts.collision.CollisionStatus`); ``touching``: feature
    pairs that may touch (S plus inapplicable ones); ``geometry``: the enclosures of each
    contact in S (filled by :func:`identify_contacts` only); ``notes``: human-readable
    reasons.
    """

    configuration: tuple
    contacts: tuple[BasicContact, ...]
    distinguishable: bool
    collision: str
    touching: tuple[BasicContact, ...]
    geometry: dict = field(repr=False, compare=False, default_factory=dict)
    notes: tuple[str, ...] = ()
    pairs_examined: int = 0

    @property
    def compatible(self) -> bool:
        return bool(self.contacts)


def _overlap(ax0, ax1, ay0, ay1, bx0, bx1, by0, by1):
    """May the boxes overlap (False only when certainly apart on an axis)?"""
    return ~((ax1 < bx0) | (bx1 < ax0) | (ay1 < by0) | (by1 < ay0))


def _object_boxes(td, ch):
    """Certified world boxes (S, n) of the object's vertices over sources (a), (c), (d)."""
    cls, S, n = td.cls, ch.S, td.n
    c_all, s_all = rotation(cls.concatenate([ch.cth, ch.cth + td.THB]))
    rot_c = (c_all[:S], s_all[:S])
    rot = (c_all[S:].reshape(S, 1), s_all[S:].reshape(S, 1))
    dtx, dty = rotate(rot_c, td.XB, td.YB)
    vbx = with_tolerance(cls, td.ovx, td.eo_box, td.eo == 0).reshape(1, n)
    vby = with_tolerance(cls, td.ovy, td.eo_box, td.eo == 0).reshape(1, n)
    rx, ry = rotate(rot, vbx, vby)
    return rx + (ch.cx + dtx).reshape(S, 1), ry + (ch.cy + dty).reshape(S, 1)


def _screen(smp, kind_code, o, feats, fx, fy, bx, by, margin):
    """The (sample, object feature, obstacle feature) triples whose boxes may overlap,
    with a flag for pairs that overlap by more than ``margin`` (None: all flagged)."""
    mask = _overlap(fx.lo[:, :, None], fx.hi[:, :, None], fy.lo[:, :, None], fy.hi[:, :, None],
                    bx.lo[feats][None, None, :], bx.hi[feats][None, None, :],
                    by.lo[feats][None, None, :], by.hi[feats][None, None, :])
    a, i, j = np.nonzero(mask)
    if not a.size:
        return []
    if margin is None:
        rob = np.ones(a.size, dtype=bool)
    else:
        d = margin
        rob = _overlap(fx.lo[a, i] + d, fx.hi[a, i] - d, fy.lo[a, i] + d, fy.hi[a, i] - d,
                       bx.lo[feats[j]] + d, bx.hi[feats[j]] - d,
                       by.lo[feats[j]] + d, by.hi[feats[j]] - d)
    return [(smp[a], np.full(a.size, kind_code, np.int64), i, np.full(a.size, o), feats[j], rob)]


def candidate_pairs(td, ch, margin=None):
    """Per sample: the obstacles whose boxes may meet the object's (bool (S, obstacles))
    and the candidate feature pairs surviving the boxes, as arrays (smp, kind, f_obj, obs,
    g) with the robust-overlap flags (see :func:`_screen`)."""
    S, n = ch.S, td.n
    OX, OY = _object_boxes(td, ch)
    nobs = len(td.obstacles)
    if nobs == 0 or S == 0:
        near = np.zeros((S, nobs), dtype=bool)
    else:
        bb = td.obstacle_boxes
        near = _overlap(OX.lo.min(axis=1)[:, None], OX.hi.max(axis=1)[:, None],
                        OY.lo.min(axis=1)[:, None], OY.hi.max(axis=1)[:, None],
                        bb[0][None, :], bb[1][None, :], bb[2][None, :], bb[3][None, :])
    nxt = (np.arange(n) + 1) % n
    EX, EY = OX.hull(OX[:, nxt]), OY.hull(OY[:, nxt])  # object edge boxes (S, n)
    (vbx, vby), (ebx, eby) = (td.vertex_boxes, td.edge_boxes) if nobs else ((None, None),) * 2
    pairs = []
    for o in np.flatnonzero(near.any(axis=0)):
        smp = np.flatnonzero(near[:, o])
        off, m = int(td.off[o]), int(td.m[o])
        gidx = np.arange(off, off + m)
        # pre-prune the obstacle's features against the hull of these samples' boxes
        hx0, hx1 = OX.lo[smp].min(), OX.hi[smp].max()
        hy0, hy1 = OY.lo[smp].min(), OY.hi[smp].max()
        je = gidx[_overlap(hx0, hx1, hy0, hy1, ebx.lo[gidx], ebx.hi[gidx], eby.lo[gidx], eby.hi[gidx])]
        jv = gidx[_overlap(hx0, hx1, hy0, hy1, vbx.lo[gidx], vbx.hi[gidx], vby.lo[gidx], vby.hi[gidx])]
        for kind_code, feats, (fx, fy), (bx, by) in (
                (0, je, (OX, OY), (ebx, eby)),   # object vertex on obstacle edge
                (1, jv, (EX, EY), (vbx, vby))):  # object edge on obstacle vertex
            if feats.size:
                pairs.extend(_screen(smp, kind_code, o, feats, fx[smp], fy[smp], bx, by, margin))
    if pairs:
        cols = [np.concatenate(p) for p in zip(*pairs)]
    else:
        cols = [np.zeros(0, dtype=np.int64)] * 5 + [np.zeros(0, dtype=bool)]
    return near, tuple(cols[:5]), cols[5]


class Identified:
    """The identification of one sample, with the batch indices of its S pairs."""

    __slots__ = ("ident", "pairs")

    def __init__(self, ident, pairs):
        self.ident, self.pairs = ident, pairs


def identify_block(td, ch, *, certified=True, robust=None, stats=None, keep=None,
                   distinguish=True):
    """The Contact Identification of every sample of ``ch`` in ``td``'s arithmetic: a list
    of :class:`Identified` (``pairs``: (BasicContact, item tuple) of S).

    ``certified``: in a float arithmetic, hand what the floats cannot settle to the exact
    arithmetic through the same code (a nominal overlap the floats leave undecided; a
    collision status that hangs on a pair touching only within rounding). ``robust``:
    ``(margin, touch_robust(G))`` of that test (pathval.evaluation.escalation). ``keep(s,
    contact)``: None to keep a contact in S, or the note that removes it.
    ``distinguish=False``: d is not computed (reported False for two or more contacts;
    the reachable tube needs S and the collision status only)."""
    margin, touch_robust = robust if robust is not None else (None, None)
    near, items, rob_box = candidate_pairs(td, ch, margin)
    smp, kind, f_obj, obs, g = items
    if stats is not None:
        stats.pairs += smp.size
    td.check_edges(kind, f_obj, g)
    touch = inS = rob = np.zeros(smp.size, dtype=bool)
    if smp.size:
        roots = [td.tree_of[o].bounds(1) for o in obs]
        G = contact_enclosures(td, ch.poses(smp), items[1:], params_of(td.cls, roots),
                               need="ident")
        touch = G.touch()
        inS = touch & (G.app != TRUTH_FALSE)
        rob = touch & rob_box & (touch_robust(G) if touch_robust is not None else True)
    corner = set()
    if smp.size and certified and not td.cls.exact:
        # a touch at what may be exactly an end of the edge: a corner on a corner, whose
        # applicability (vertex_vertex_code) the exact arithmetic decides
        at_end = (edge_end_code(td.cls, G.along, G.along_max, 1) != TRUTH_FALSE) | \
            (edge_end_code(td.cls, G.along, G.along_max, -1) != TRUTH_FALSE)
        corner = {int(x) for x in smp[touch & at_end]}
    per = [([], set(), []) for _ in range(ch.S)]  # touching (contact, k), robust obstacles, S
    for k in np.flatnonzero(touch):
        s = int(smp[k])
        c = td.contact(int(kind[k]), int(f_obj[k]), int(obs[k]), int(td.g_local[g[k]]))
        per[s][0].append((c, k))
        if rob[k] or touch_robust is None:
            per[s][1].add(int(obs[k]))
        if inS[k]:
            per[s][2].append((c, k))
    counts = np.bincount(smp, minlength=ch.S) if smp.size else np.zeros(ch.S, dtype=np.int64)
    overlap = _nominal_overlap_table(td, ch, near, per, certified, stats)
    told = (distinguishable_samples(td, ch, [[k for _, k in p[2]] for p in per], items,
                                    certified=certified) if distinguish else
            {s: False for s in range(ch.S)})
    out = []
    anything_near = near.any(axis=1) if near.size else np.zeros(ch.S, dtype=bool)
    for s in range(ch.S):
        if not anything_near[s]:  # no obstacle box meets the object's: free, nothing else
            out.append(Identified(ContactIdentification(ch.c_exact[s], (), True,
                                                        FREE_OF_COLLISION, (), {}, (), 0), []))
            continue
        out.append(_identify_one(td, ch, s, near, per[s], overlap, items, int(counts[s]),
                                 certified, stats, keep, told.get(s, True), s in corner))
    return out


def distinguishable_samples(td, ch, S_items, items, *, certified=True) -> dict:
    """d of every sample whose S (``S_items[s]``: indices into the batch ``items``) holds
    two or more contacts: TRUE when every pair is *distinguishable from the sensed
    configuration and force*: the two contacts certainly do not occur in one realization
    (:func:`~pathval.contacts.forces.co_occurrence_excluded`) and their sensed force
    domains under the sample's command, widened by the sensor bound (e), are certainly
    disjoint (:func:`~pathval.contacts.forces.forces_separated`). Over the root parameter
    boxes, in ``td``'s arithmetic; in certified float mode a sample the floats do not
    prove is decided again in exact arithmetic (same code). {sample: bool}."""
    todo = [s for s, ks in enumerate(S_items) if len(ks) >= 2]
    if not todo:
        return {}
    out, hopeless = _distinguishable(td, ch, todo, S_items, items)
    if certified and not td.cls.exact:
        # the samples the floats do not prove, unless some pair fails by a margin that
        # exact arithmetic (the same formulas, narrower only by rounding) cannot bridge
        redo = [s for s in todo if not out[s] and not hopeless[s]]

        def again(tdx, chx, pos):
            smp_x = items[0].copy()
            for s in redo:
                smp_x[S_items[s]] = pos[s]
            ex, _ = _distinguishable(tdx, chx, [pos[s] for s in redo],
                                     {pos[s]: S_items[s] for s in redo},
                                     (smp_x,) + tuple(items[1:]))
            for s in redo:
                out[s] = ex[pos[s]]

        rerun_exact(td, ch, redo, again)
    return out


def _distinguishable(td, ch, todo, S_items, items):
    """{sample: d} and {sample: some pair fails by a margin} (see distinguishable_samples)."""
    ks = np.array([k for s in todo for k in S_items[s]], dtype=np.int64)
    smp = items[0][ks]
    its = tuple(a[ks] for a in items[1:])
    roots = [td.tree_of[o].bounds(1) for o in its[2]]
    params = params_of(td.cls, roots)
    poses = ch.poses(smp)
    G = contact_enclosures(td, poses, its, params, need="all")
    w, known = reaction_enclosures(td, G, ch.velocities(smp))
    pa, pb, owner = [], [], []
    at = 0
    for s in todo:
        n = len(S_items[s])
        for i in range(n):
            for j in range(i + 1, n):
                pa.append(at + i)
                pb.append(at + j)
                owner.append(s)
        at += n
    pa, pb = np.array(pa, dtype=np.int64), np.array(pb, dtype=np.int64)
    fs = td.task.uncertainty.force_sensor
    sep, far_f = forces_separated(w, known, pa, pb, fs.force, fs.torque, td.cls, far=True)
    apart = np.zeros(pa.size, dtype=bool)
    far_c = np.zeros(pa.size, dtype=bool)
    if sep.any():
        k = np.flatnonzero(sep)
        ap, fc = co_occurrence_excluded(td, G, poses, params, its[2], pa[k], pb[k], far=True)
        apart[k], far_c[k] = ap, fc
    ok = sep & apart
    out = {s: True for s in todo}
    hopeless = {s: False for s in todo}
    for s, v, h in zip(owner, ok, far_f | far_c):
        out[s] = out[s] and bool(v)
        hopeless[s] = hopeless[s] or bool(h)
    return out, hopeless


def _nominal_overlap_table(td, ch, near, per, certified, stats):
    """Nominal overlaps {(s, o): Kleene code} where the status may need them (nothing
    inapplicable touches), in ``td``'s arithmetic; in certified float mode the undecided
    ones again in exact arithmetic (same code). For a piece of path: at its start (key ``(s, o)``)
    and over the whole piece (key ``("piece", s, o)``), as
    :func:`~pathval.contacts.collision.collision_status` needs them."""
    need: dict = {}
    for s in range(ch.S):
        sset = {c for c, _ in per[s][2]}
        if any(c not in sset for c, _ in per[s][0]):
            continue
        for o in np.flatnonzero(near[s]):
            need.setdefault(int(o), []).append(s)
    table = {}
    refine = None
    if certified and not td.cls.exact:
        def refine(s):  # a point: the sample, or the start of a piece
            if stats is not None:
                stats.exact_overlap += 1
            return td.exact(), Samples(ExactIntervals, [(ch.c_exact[s], ch.v_exact[s])]), 0
    pts = ch.starts()
    for o, ss in need.items():
        ss = np.array(ss, dtype=np.int64)
        for s, r in zip(ss, nominal_overlaps(td, pts, ss, o, refine)):
            table[(int(s), o)] = int(r)
    for o, ss in need.items():  # pieces of path: the nominal overlap over the whole piece,
        # where a pair with the obstacle may touch (collision_status asks only there)
        name = td.names[o]
        pcs = np.array([s for s in ss if ch.is_piece(int(s))
                        and any(c.obstacle == name for c, _ in per[int(s)][0])], dtype=np.int64)
        if pcs.size:
            for s, r in zip(pcs, nominal_overlaps(td, ch, pcs, o)):
                table[("piece", int(s), o)] = int(r)
    return table


def _identify_one(td, ch, s, near, per_s, overlap, items, examined, certified, stats, keep,
                  told=True, corner=False):
    touching_k, robust_obs, S_k = per_s
    c = ch.c_exact[s]
    notes: list[str] = []
    if keep is not None:
        kept = []
        for ct, k in S_k:
            why = keep(s, ct)
            if why is None:
                kept.append((ct, k))
            else:
                notes.append(why)
        S_k = kept
    touching = sorted(ct for ct, _ in touching_k)
    S_k = sorted(S_k, key=lambda t: t[0])
    S = [ct for ct, _ in S_k]
    near_s = [(int(o), td.names[o]) for o in np.flatnonzero(near[s])]
    float_mode = certified and not td.cls.exact
    exact = {}

    def explained_of(o, here):
        if o not in exact:
            tdx = td.exact()
            exact[o] = overlap_explained(tdx, Samples(ExactIntervals, [(c, (0, 0, 0))]), 0, o, here)
        return exact[o]

    defer = None
    if float_mode:
        def defer(o, touching_here, v):
            return touching_here and v is not Truth.FALSE and o not in robust_obs

    piece_overlap_of = piece_explained_of = None
    if ch.is_piece(s):
        def piece_overlap_of(o):
            return as_truth(overlap.get(("piece", s, o), 0))

        def piece_explained_of(o, here):
            mine = [(ct, _item(items, k)) for ct, k in touching_k if ct.obstacle == td.names[o]]
            ok = touchable_on_piece(td, ch, s, mine)
            return overlap_explained_on_piece(td, ch, s, o, here, [ct for ct in here if ct in ok])

    status = collision_status(near_s, touching, S, notes,
                              lambda o: as_truth(overlap.get((s, o), 0)), explained_of, defer,
                              piece_overlap_of, piece_explained_of)
    if corner:
        status = None  # a corner on a corner: decided in exact arithmetic (same code)
    if status is None:
        # the status hangs on a pair that only the float enclosures may consider touching:
        # the exact arithmetic decides this configuration (same code)
        if stats is not None:
            stats.exact_identify += 1
        (ex,) = rerun_exact(td, ch, [s], lambda tdx, chx, _: identify_block(tdx, chx, keep=None))
        k_of = {ct: k for ct, k in S_k}
        missing = [ct for ct in ex.ident.contacts if ct not in k_of]
        if missing:  # the float S contains the exact S: this is a bug, never an answer
            raise CertificationError(f"float identification missed {missing[0].describe()} at {c}")
        return Identified(ex.ident, [(ct, _item(items, k_of[ct])) for ct in ex.ident.contacts])
    if len(S) > 1 and not told:
        notes.append(
            f"{len(S)} basic contacts are compatible; they may occur together, or their "
            "sensed forces (within the sensor bound) may coincide, so the contact situation "
            "cannot be identified from the sensed configuration and force"
        )
    elif len(S) > 1:
        notes.append(
            f"{len(S)} basic contacts are compatible, but no two of them can occur together "
            "and their sensed forces differ by more than the sensor bound: the contact "
            "situation is identified from the sensed configuration and force"
        )
    ident = ContactIdentification(c, tuple(S), len(S) <= 1 or told, status, tuple(touching),
                                  {}, tuple(notes), examined)
    return Identified(ident, [(ct, _item(items, k)) for ct, k in S_k])


def _push_reach(task, obstacle) -> fmpq:
    """How far translations alone can certainly push a basic contact with ``obstacle``
    along its normal (either sense), with every rotation error zero: the (c)+(d)
    translation boxes give at least ``min(xc + xd, yc + yd)`` along any unit direction,
    the placement (b) ``min(x, y)``, and the manufacturing discs of the features'
    vertices their tolerances (each vertex moved by its tolerance along the normal).
    Exact; every such push is a realization."""
    gc, gd = task.uncertainty.gripper, task.uncertainty.object_in_gripper
    pl = obstacle.placement
    return (min(gc.x + gd.x, gc.y + gd.y) + min(pl.x, pl.y) + task.object.tolerance
            + obstacle.tolerance)


def touchable_on_piece(td, ch, s, pairs) -> set:
    """The basic contacts of ``pairs`` ((contact, item) with one obstacle) that some
    realization makes touch at *every* configuration of piece ``s`` (certified): over the
    whole piece, the nominal contact point lies within its edge and the nominal gap is at
    least −reach·|edge| (:func:`_push_reach`), so pushing along the normal by the
    nominal penetration, at most the reach, closes the gap with the point still on the
    edge (intermediate values). Used to explain nominal overlaps along a piece
    (:func:`pathval.contacts.collision.overlap_explained_on_piece`)."""
    if not pairs:
        return set()
    cls = td.cls
    K = len(pairs)
    arr = tuple(np.array([it[i] for _, it in pairs], dtype=np.int64) for i in range(4))
    smp = np.full(K, s, dtype=np.int64)
    mu = cls.bounds_of(Interval(td.task.control.mu_lo, td.task.control.mu_lo))
    zero = cls.zeros(K)
    params = params_of(cls, [(0, 0, 0, 0) + tuple(mu)] * K)
    G = contact_enclosures(td, ch.poses(smp), arr, params, tolerances=False, need="ident",
                           dt_body=(zero, zero), shift=(zero, zero))
    within = in_edge_code(G.along, G.along_max) == TRUTH_TRUE
    out = set()
    for k, (ct, _) in enumerate(pairs):
        if not within[k]:
            continue
        g = G.gap.interval_at(k)
        am = G.along_max.interval_at(k)
        if g is None or am is None:
            continue
        if g.lo >= 0:
            out.add(ct)
            continue
        reach = _push_reach(td.task, td.obstacles[int(arr[2][k])])
        if g.lo * g.lo <= reach * reach * am.lo:  # exact comparison of the bounds
            out.add(ct)
    return out


def _item(items, k):
    return tuple(int(a[k]) for a in items[1:])


def identify_contacts(task, c, measured_wrench=None) -> ContactIdentification:
    """S, d and the collision status at measured configuration ``c = (x, y, θ)``
    (:func:`identify_block` for one sample, exact rational intervals).

    With ``measured_wrench = (f_x, f_y, τ)`` (sensed reaction on the object, τ about the
    reference point, world axes), contacts whose force domain F(c, CS) cannot produce a
    wrench within the sensor error (e) of it are removed from S (certainly incompatible).
    Certified as stated in the module docstring.
    """
    c = (Q(c[0]), Q(c[1]), Q(c[2]))
    td = scene_data(task, ExactIntervals)
    geoms: dict = {}

    def geometry(ct):
        if ct not in geoms:
            geoms[ct] = contact_geometry(task, c, ct)
        return geoms[ct]

    keep = None
    if measured_wrench is not None:
        def keep(_s, ct):
            if force_compatible(task, geometry(ct), measured_wrench):
                return None
            return f"{ct.describe()} excluded by the sensed force"

    (res,) = identify_block(td, Samples(ExactIntervals, [(c, (0, 0, 0))]), keep=keep)
    ident = res.ident
    return ContactIdentification(ident.configuration, ident.contacts, ident.distinguishable,
                                 ident.collision, ident.touching,
                                 {ct: geometry(ct) for ct in ident.contacts}, ident.notes,
                                 ident.pairs_examined)
