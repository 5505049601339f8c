"""Propagation of the reachable tube along the path, piece by piece.

The realizations are kept as two boxes of deviations in the body frame of the nominal
configuration, ``δ = (R(−θ_nom)(p_A − p_nom), θ_A − θ_nom)`` (the world-frame boxes of the
report are turned from them, :func:`_world`):

* ``U`` — the realizations that have touched nothing yet. The gripper and grasp errors
  are fixed in the part's body frame, so in free space δ is carried unchanged under any
  command (``δ̇ = 0``); ``U`` is that, cut down by non-penetration at the current
  configuration (:func:`pathval.tube.shave.shave`).
* ``C`` — the realizations that have touched something. Over a piece of length ``h`` they
  move with a velocity in ``F(E)`` (:mod:`pathval.tube.velocity`) for an a priori box E
  of the piece (:func:`pathval.motion.validated.a_priori_enclosure`: ``X0 + [0, h]·F(E)
  ⊆ int E``, Picard–Lindelöf), where ``X0`` holds ``C`` and the part of ``U`` that may
  touch on the piece (entering at any time of it, hence ``[0, h]``). ``F(E)``: 0 where no
  contact is possible, the hull of the contact's modes for one possible contact, the
  passive bound otherwise, always within the passive bound; computed in the world frame
  and turned to the body frame (``δ̇ = R(−θ_nom) u`` under a translating command). The
  end box is then tightened face by face (:func:`_lift_faces`).

A contact under a rotating command is not supported yet: the tube stops there and says
so. When the a priori box does not close, the piece is halved (up to ``max_depth`` times);
then the tube stops there and says so.

Guarantee: for every realization and every configuration of a piece, the deviation lies
in the piece's box (:class:`pathval.tube.model.TubePiece`), and at the end of the last
piece in the returned end box.

May use: :mod:`exactgeo`, :mod:`pathval.contacts`, :mod:`pathval.motion`,
:mod:`pathval.tube`.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass

import numpy as np
from flint import fmpq

from exactgeo import CertifiedFloats, Interval, Q, Truth

from ..contacts.collision import COLLIDING
from ..motion.validated import (APriori, a_priori_enclosure, autonomous, box_add, box_scale,
                                certainly_moving)
from ..contacts.features import body_pose_error_bound
from .effective import rotate_box
from .model import PathPoint, TubeFailure, TubePiece
from .dominance import contact_relations
from .shave import identify_box, shave
from .velocity import (ZERO_BOX as _ZERO, box_hull, box_meet, contact_velocities,
                       joint_velocities, passive_box)

__all__ = ["TubeState", "advance", "velocity_enclosure"]

#: Relative and absolute inflation of the a priori candidates.
_INFLATE = (fmpq(1, 8), fmpq(1, 2**40))


@dataclass
class TubeState:
    """The two sets of realizations (module docstring) at one point of the path."""

    U: tuple | None
    C: tuple | None
    #: every realization of C is in contact (with a contact possible there)
    in_contact: bool = False
    #: U is the whole initial domain (no contact was possible so far): its body-frame box
    #: is the task's own gripper/grasp bound, so it is rebuilt at each angle exactly
    U_initial: bool = True

    def box(self):
        return box_hull(self.U, self.C)


@dataclass
class _Velocity:
    box: tuple
    contacts: tuple
    exact: bool  # decided from the contact modes (not only the passive bound)
    in_contact: bool = False  # every touched realization stays in contact (0 left out)


def velocity_enclosure(task, E, qa, qb, v, in_contact=False) -> _Velocity:
    """``F(E)``: an enclosure of the deviation velocity of every realization whose
    deviation is in ``E`` somewhere on the piece ``q_a → q_b`` (command ``v``), of every
    touched realization. ``in_contact``: every such realization is in contact with one of
    the contacts possible in E at the start of the piece (or touches one during it); then
    0 (no contact) is left out when no contact can break, slide off its edge or be
    joined by another (:attr:`_Velocity.in_contact` of the result)."""
    ctl = task.control
    theta = Q(qa[2])
    pas = rotate_box(passive_box(v, ctl.b, ctl.b_theta), -theta)
    E2 = shave(task, E, qa, qb, v) if SHAVE_IN_F else E
    if E2 is None:
        return _Velocity(_ZERO, (), True)
    (idf, td, ch), = identify_box(task, [E2], [(qa, qb)], v)
    # an actual realization never overlaps an obstacle: its contacts are touching basic
    # contacts applicable there, all in S, whatever the collision status of the box;
    # a corner that touches only while another penetrates acts nowhere (dominance)
    drop, needs = contact_relations(task, E2, qa, qb, idf.pairs)
    keep = [k for k in range(len(idf.pairs)) if k not in drop]
    pairs = [idf.pairs[k] for k in keep]
    where = {k: n for n, k in enumerate(keep)}
    requires = {where[k]: {where[j] for j in js} for k, js in needs.items() if k in where}
    names = tuple(ct.describe() for ct, _ in pairs)
    if not pairs or idf.ident.collision == COLLIDING:
        return _Velocity(_ZERO, (), True)
    if len(pairs) > _MAX_JOINT:
        return _Velocity(pas, names, False)
    box, breaks, within = _subsets_velocity(td, ch, [item for _, item in pairs], requires)
    if box is None and not breaks:
        return _Velocity(_ZERO, names, True)
    if box is None:
        return _Velocity(pas, names, False)
    keeps = in_contact and not breaks and within
    box = rotate_box(box, -theta)  # world deviation velocities to the body frame
    if not keeps:
        box = box_hull(box, _ZERO)
    met = box_meet(box, pas)
    return _Velocity(met if met is not None else box, names, True, keeps)


#: Cut the a priori candidates by non-penetration before their velocity is enclosed.
SHAVE_IN_F = False

#: Most contacts whose joint motion is enclosed (beyond: the passive bound).
_MAX_JOINT = 3


def _subsets_velocity(td, ch, items, requires=None):
    """``(box, breaks, within)`` over every non-empty subset of the possible contacts
    ``items`` acting together (one realization closes some subset): ``box`` the hull of
    their velocities other than every contact breaking (None: unbounded, or no such
    motion), ``breaks``: some subset may break entirely (u = 0 then), ``within``: every
    contact point is certainly inside its edge. ``requires[k]``: positions of the contacts
    that are closed whenever contact k is (:func:`pathval.tube.dominance.contact_relations`):
    a subset with k and without one of them is closed by no realization and skipped."""
    requires = requires or {}

    def closed_by_some(sub):
        return all(requires.get(k, set()) <= sub for k in sub)

    arrays = tuple(np.array([it[i] for it in items], dtype=np.int64) for i in range(4))
    box, breaks, within = None, False, True
    for k, cm in enumerate(contact_velocities(td, ch, [0] * len(items), arrays)):
        if not cm.bounded:
            return None, True, False
        if closed_by_some({k}):
            box = box_hull(box, cm.box)
        breaks = breaks or 0 in cm.modes
        within = within and cm.within
    for r in range(2, len(items) + 1):
        for idx in itertools.combinations(range(len(items)), r):
            if not closed_by_some(set(idx)):
                continue
            sub = [items[k] for k in idx]
            res = joint_velocities(td, ch, 0, list(sub))
            if res is None:
                return None, True, False
            box = box_hull(box, res[0])
            breaks = breaks or res[1]
    return box, breaks, within


def _jam_possible(v, u, L2, theta=0) -> bool:
    """Can the actual velocity ``v + u`` have a non-positive component along the command
    (in the damping metric)? ``u`` in the body frame of the nominal angle ``theta``, ``v``
    in the world frame. False when the command is zero (nothing to jam)."""
    if all(Q(c) == 0 for c in v):
        return False
    vx, vy, w = rotate_box(tuple(Interval(Q(c)) for c in v), -Q(theta))
    V = vx * (u[0] + vx) + vy * (u[1] + vy) + Interval(L2) * w * (u[2] + w)
    return certainly_moving(V) != Truth.TRUE


def _halved(task, st, piece, v, max_depth, depth, scale=None, deadline=None):
    first, second = piece.halves()
    s1, p1, f1 = advance(task, st, first, v, max_depth=max_depth, depth=depth + 1, scale=scale,
                         deadline=deadline)
    if f1 is not None:
        return None, p1, f1
    s2, p2, f2 = advance(task, s1, second, v, max_depth=max_depth, depth=depth + 1, scale=scale,
                         deadline=deadline)
    return s2, p1 + p2, f2


def error_scale(task):
    """The length the tube's growth is measured against: the larger translational error
    bound, at least the vertex tolerance and a thousandth of the object's size."""
    X, Y, _ = body_pose_error_bound(task)
    size = max(abs(Q(c)) for p in task.object.vertices for c in p)
    return max(X, Y, task.object.tolerance, size / 1000, Q(1) / 10**9)


def _grows(X0, ends, piece, task, scale=None) -> bool:
    """Does one step widen the set by more than a quarter of ``scale`` (default: the
    larger translational error bound) in x or y (or its angle equivalent in θ)? Then the piece is halved: the a
    priori box of a long piece holds configurations far apart, and their contact motions
    together. A piece shorter than a thousandth of its segment is not halved."""
    if piece.t1 - piece.t0 < fmpq(1, 1000):
        return False
    if scale is None:
        scale = error_scale(task)
    lim = scale / 4
    end = None
    for e in ends:
        end = box_hull(end, e)
    grow = [(e.hi - e.lo) - (x.hi - x.lo) for e, x in zip(end, X0)]
    R = max(abs(Q(c)) for p in task.object.vertices for c in p) or Q(1)
    return grow[0] > lim or grow[1] > lim or grow[2] * R > lim


def _turning(task, st, piece, v, depth=0, max_depth=4):
    """A piece whose command rotates the part: supported while no realization has touched
    anything and none can touch here (the identification of U over the piece, halved up
    to ``max_depth`` times to prove it); in the body frame the deviation of an untouched
    realization is then constant."""
    if st.C is not None or st.U is None:
        return None, [], _rotating(piece)
    (idf, _, _), = identify_box(task, [st.U], [(piece.start, piece.end)], v)
    if idf.pairs:
        if depth < max_depth:
            out = []
            for half in piece.halves():
                st, tps, fail = _turning(task, st, half, v, depth + 1, max_depth)
                out += tps
                if fail is not None:
                    return None, out, fail
            return st, out, None
        return None, [], _rotating(piece)
    tp = TubePiece(_point(piece, piece.t0), _point(piece, piece.t1), _world(st.U, piece))
    return TubeState(st.U, None, False, st.U_initial), [tp], None


def _world(box, piece) -> tuple:
    """The world-frame deviation box of the body-frame ``box`` over the piece's nominal
    angles."""
    return rotate_box(box, piece.start[2], piece.end[2])


def _rotating(piece) -> TubeFailure:
    return TubeFailure(_point(piece, piece.t0), "motion undetermined",
                       "a contact is possible while the command rotates the part: the tube "
                       "supports contact motions under translating commands only")


def _point(piece, t) -> PathPoint:
    return PathPoint(piece.segment, t)


def advance(task, st: TubeState, piece, v, *, max_depth=4, depth=0, scale=None,
            deadline=None):
    """Advance ``st`` over ``piece`` (a :class:`pathval.evaluation.evaluate.Piece`; ``v``
    its segment's displacement, time = parameter). Returns ``(state, [TubePiece],
    failure)``; with a failure the state is None. ``deadline`` (``time.perf_counter()``
    value): past it, fail with "time limit" (checked before each piece and half)."""
    if deadline is not None and time.perf_counter() > deadline:
        return None, [], TubeFailure(_point(piece, piece.t0), "time limit",
                                     "the time limit for the tube was reached here")
    qa, qb = piece.start, piece.end
    h = piece.t1 - piece.t0
    omega = Q(v[2])
    if omega != 0:
        return _turning(task, st, piece, v, depth, max_depth)
    U = st.U
    newU, enter, initial = U, None, st.U_initial
    if U is not None:
        (idf, _, _), = identify_box(task, [U], [(qa, qb)], v)
        if idf.pairs:  # someone may touch: S holds every contact an actual one makes
            enter = U
            newU = shave(task, U, qb, None, v)
            initial = False
    st = TubeState(U, st.C, st.in_contact, initial)
    X0 = box_hull(st.C, enter)
    if X0 is None:
        tp = TubePiece(_point(piece, piece.t0), _point(piece, piece.t1), _world(U, piece))
        return TubeState(newU, None, False, initial), [tp], None
    seen: dict = {}

    assume = st.C is None or st.in_contact
    parts = []
    for C_j, E_j in _theta_slices(st.C, enter, THETA_SLICES):
        res = _contact_step(task, C_j, E_j, piece, v, assume)
        if res is None:
            if depth < max_depth:
                return _halved(task, st, piece, v, max_depth, depth, scale, deadline)
            return None, [], TubeFailure(_point(piece, piece.t0), "not closed",
                                         "no a priori enclosure of the contact motion "
                                         "closes on this piece")
        parts.append(res)
    tube = D1 = None
    contacts, in_contact, jam = [], True, False
    if depth < GROWTH_DEPTH and _grows(X0, [end for _, end, _, _ in parts], piece, task, scale):
        return _halved(task, st, piece, v, max_depth, depth, scale, deadline)
    for A_tube, end, vel, FE in parts:
        tube, D1 = box_hull(tube, A_tube), box_hull(D1, end)
        contacts += [c for c in vel.contacts if c not in contacts]
        in_contact = in_contact and vel.in_contact
        jam = jam or _jam_possible(v, FE, task.control.b_theta / task.control.b, qa[2])
    # None: no touched realization exists at the end (the part of U that might have
    # entered did not touch after all; those are in newU)
    D1 = shave(task, D1, qb, None, v, touching=in_contact)
    dev = box_hull(st.U, tube)
    tp = TubePiece(_point(piece, piece.t0), _point(piece, piece.t1), _world(dev, piece),
                   tuple(contacts),
                   possible_jam=jam)
    return TubeState(newU, D1, in_contact and D1 is not None, initial), [tp], None


#: Most halvings of a piece whose one step widens the set too much (:func:`_grows`).
GROWTH_DEPTH = 4

#: Slices of the touched set along θ, each stepped with its own velocity enclosure (1:
#: none). Face lifting and the dominance of corners keep what slicing kept (a part turned
#: one way touches with one corner and turns back) at half the time: the wall slide and
#: press examples end as narrow with 1 slice as with 3.
THETA_SLICES = 1


def _theta_slices(C, enter, k):
    """``[(C_j, enter_j)]``: the touched and entering boxes cut by k equal slices of θ of
    their hull (one slice when θ is a point); empty parts are None."""
    X0 = box_hull(C, enter)
    th = X0[2]
    if k <= 1 or th.hi == th.lo:
        return [(C, enter)]
    w = (th.hi - th.lo) / k
    out = []
    for j in range(k):
        lo = th.lo + w * j
        hi = th.hi if j == k - 1 else lo + w
        cut = (X0[0], X0[1], Interval(lo, hi))
        Cj = box_meet(C, cut) if C is not None else None
        Ej = box_meet(enter, cut) if enter is not None else None
        if Cj is not None or Ej is not None:
            out.append((Cj, Ej))
    return out


def _contact_step(task, C, enter, piece, v, assume):
    """One validated step of the touched set ``C`` and the entering part ``enter`` of U
    over ``piece``: ``(tube, end, velocity, F(E))``, or None when no a priori box closes."""
    qa, qb = piece.start, piece.end
    h = piece.t1 - piece.t0
    seen: dict = {}

    def F(E):
        vel = velocity_enclosure(task, E, qa, qb, v, in_contact=assume)
        seen["last"] = vel
        return vel.box

    A = a_priori_enclosure(box_hull(C, enter), h, autonomous(F), inflate=_INFLATE, bits=48)
    if not isinstance(A, APriori):
        return None
    FE, vel = A.velocity, seen["last"]
    end_C = box_add(C, box_scale(Interval(h), FE)) if C is not None else None
    end_E = box_add(enter, box_scale(Interval(0, h), FE)) if enter is not None else None
    if FACE_LIFTING:
        end_C, end_E = _lift_faces(task, A.tube, C, enter, end_C, end_E, piece, v, assume)
    return A.tube, box_hull(end_C, end_E), vel, FE


#: Tighten each face of the end box by the velocity over a slab of the tube next to it
#: (:func:`_lift_faces`).
FACE_LIFTING = True

#: Coordinates whose faces are lifted even where the end does not reach beyond the start
#: (θ: a part that lands on a corner turns flush); the others only where it does.
LIFT_ALWAYS = (2,)

#: Slab thicknesses tried at each face, as fractions of the start box's width.
FACE_SLABS = (fmpq(1, 4),)


def _grew(C_end, E_end, X0, i, upper) -> bool:
    """Does coordinate i of either end box reach beyond the start box ``X0`` on that side?"""
    for end in (C_end, E_end):
        if end is not None and (end[i].hi > X0[i].hi if upper else end[i].lo < X0[i].lo):
            return True
    return False


def _lift_faces(task, T, C, enter, end_C, end_E, piece, v, assume):
    """Face lifting: tighter ends of ``C`` and ``enter`` from the velocity over the slabs
    of the tube ``T`` next to each face of the start box (``proofs/tube_velocity.py``).

    For the upper face of coordinate i: with ``hi0`` the start's upper bound, ``c = hi0 −
    d`` and ``m`` the upper bound of the velocity's i-th component over ``S = T ∩ {x_i >=
    c}``, every trajectory that stays in ``T`` over the piece has ``x_i(h) <= max(c, hi0 +
    m h)`` when ``m <= 0`` (a trajectory below c never comes back above it; one above
    it falls at least as fast as m while it stays there), and ``x_i(h) <= max(c, hi0) +
    m h`` when ``m > 0`` (x_i can rise above c only inside S, by at most m per unit time).
    The start's own bound is ``hi0`` (each of C and ``enter``); c is measured from their
    hull. A realization of ``enter`` moves with velocity 0 until it touches, so ``max(m,
    0)`` bounds it. The lower faces are the mirror image. Slabs: the fractions
    :data:`FACE_SLABS` of the start's width, then ``d = 0`` (the slab beyond the start
    box) where the end still reaches beyond the start."""
    X0 = box_hull(C, enter)
    h = piece.t1 - piece.t0
    qa, qb = piece.start, piece.end
    C_end = list(end_C) if end_C is not None else None
    E_end = list(end_E) if end_E is not None else None
    for i in range(3):
        w = X0[i].hi - X0[i].lo
        for upper in (True, False):
            for frac in (FACE_SLABS if w > 0 else ()) + (0,):
                if (frac == 0 or i not in LIFT_ALWAYS) and not _grew(C_end, E_end, X0, i, upper):
                    continue  # only stop a growth (the thinnest slab, the other axes)
                d = w * frac
                if upper:
                    c = X0[i].hi - d
                    if c >= T[i].hi:
                        continue
                    cut = Interval(max(c, T[i].lo), T[i].hi)
                else:
                    c = X0[i].lo + d
                    if c <= T[i].lo:
                        continue
                    cut = Interval(T[i].lo, min(c, T[i].hi))
                S = tuple(cut if j == i else T[j] for j in range(3))
                F = velocity_enclosure(task, S, qa, qb, v, in_contact=assume).box[i]
                for end, start, zero in ((C_end, C, False), (E_end, enter, True)):
                    if end is None:
                        continue
                    if upper:
                        m = max(F.hi, Q(0)) if zero else F.hi
                        b = max(c, start[i].hi + m * h) if m <= 0 else max(c, start[i].hi) + m * h
                        end[i] = Interval(min(end[i].lo, b), min(end[i].hi, b))
                    else:
                        m = min(F.lo, Q(0)) if zero else F.lo
                        b = min(c, start[i].lo + m * h) if m >= 0 else min(c, start[i].lo) + m * h
                        end[i] = Interval(max(end[i].lo, b), max(end[i].hi, b))
    return (tuple(C_end) if C_end is not None else None,
            tuple(E_end) if E_end is not None else None)
