"""The reachable tube of the compliant motion (issue 23): does every realization succeed?

:func:`reachable_tube` propagates, along the nominal path, a certified enclosure of the
deviation ``δ = q_A − q_nom`` of the actual configuration from the nominal one, for every
realization of the static uncertainty (shapes, placements, friction, gripper and grasp),
under the quasi-static damping law with contact (:mod:`pathval.tube.propagate`). It starts
from the initial domain (the composed gripper/grasp error box, world frame at the first
nominal angle) and ends with an enclosure of the final deviation, which is compared with
the goal region: the task's ``[goal] tolerance`` (default: the initial domain at the final
angle, its orientation bound at least the angle ``max(X, Y) / R`` that turns the farthest
vertex, at distance R, by the translational bound) about where the zero-error realization ends, itself enclosed by the same
propagation of the zero-error task (:func:`pathval.tube.effective.zero_error_task`). The
goal box is every deviation within the tolerance of *every* point of that enclosure.

Guarantee: for every realization, at every configuration of every piece of a complete
tube, the deviation lies in that piece's box, and at the end in ``Tube.end``; when
``Tube.reaches_goal`` every realization ends inside the goal region.

May use: :mod:`exactgeo`, :mod:`pathval.contacts`, :mod:`pathval.motion`,
:mod:`pathval.evaluation`, :mod:`pathval.task`.
"""

from __future__ import annotations

import time
from typing import Callable

from exactgeo import Interval, Q

from ..contacts.features import body_pose_error_bound
from ..evaluation.evaluate import Piece, path_pieces
from .effective import rotate_box, zero_error_task
from .model import PathPoint, Tube, TubeFailure, TubePiece
from .propagate import TubeState, advance, error_scale
from .velocity import box_meet, sqrt_upper

__all__ = ["reachable_tube", "goal_box", "Tube", "TubePiece", "TubeFailure", "PathPoint"]


#: Consecutive pieces of :func:`pathval.evaluation.evaluate.path_pieces` merged into one
#: tube piece (a piece that does not close is halved again).
PIECE_MERGE = 4


def _pieces(task, merge=PIECE_MERGE):
    base = path_pieces(task)
    out, k = [], 0
    while k < len(base):
        run = [base[k]]
        while (len(run) < merge and k + len(run) < len(base)
               and base[k + len(run)].segment == run[0].segment):
            run.append(base[k + len(run)])
        a, b = run[0], run[-1]
        out.append(Piece(a.segment, a.t0, b.t1, a.start, b.end, a.velocity))
        k += len(run)
    return out


def _propagate(task, progress=None, max_depth=8, scale=None, deadline=None):
    """``(pieces, end box or None, failure)`` of the propagation of ``task``; the end
    box in the body frame of the nominal end."""
    cs = [tuple(p) for p in task.path.configurations]
    X, Y, T = body_pose_error_bound(task)
    D0 = (Interval(-X, X), Interval(-Y, Y), Interval(-T, T))  # body frame
    st = TubeState(D0, None)
    out: list[TubePiece] = []
    pieces = _pieces(task)
    for k, piece in enumerate(pieces):
        if len(cs) == 1:
            break
        a, b = cs[piece.segment], cs[piece.segment + 1]
        v = tuple(Q(b[i]) - Q(a[i]) for i in range(3))
        st2, tps, failure = advance(task, st, piece, v, max_depth=max_depth, scale=scale,
                                    deadline=deadline)
        out.extend(tps)
        if failure is not None:
            return out, None, failure
        st = st2
        if progress is not None:
            progress(k + 1, len(pieces))
        if deadline is not None and time.perf_counter() > deadline and k + 1 < len(pieces):
            nxt = pieces[k + 1]
            return out, None, TubeFailure(PathPoint(nxt.segment, nxt.t0), "time limit",
                                          "the time limit for the tube was reached here")
    return out, st.box(), None


def _object_reach(task):
    """The largest distance of an object vertex from the reference point, rounded up to
    a rational (> 0)."""
    return max(sqrt_upper(x * x + y * y) for x, y in task.object.vertices) or Q(1)


def _tolerance(task):
    """``(box, world)``: the goal tolerance as a box of deviations about 0, and whether it
    bounds world-frame deviations (the task's ``[goal] tolerance``) or body-frame ones
    (the default: the initial domain, its orientation bound at least ``max(X, Y) / R``)."""
    tol = getattr(task, "goal", None)
    if tol is None:
        X, Y, T = body_pose_error_bound(task)
        T = max(T, max(X, Y) / _object_reach(task))
        return (Interval(-X, X), Interval(-Y, Y), Interval(-T, T)), False
    return (Interval(-tol.x, tol.x), Interval(-tol.y, tol.y),
            Interval(-tol.theta, tol.theta)), True


def goal_box(task, zero_end) -> tuple | None:
    """The goal region as a world deviation box about the nominal end (module
    docstring), for the body-frame enclosure ``zero_end`` of the zero-error end; None when
    that is known too loosely for any deviation to be within the tolerance of all of it."""
    g, world = _tolerance(task)
    theta_end = task.path.configurations[-1][2]
    if not world:
        g = rotate_box(g, theta_end)
    z = rotate_box(zero_end, theta_end)
    out = []
    for zi, gi in zip(z, g):
        lo, hi = zi.hi + gi.lo, zi.lo + gi.hi
        if lo > hi:
            return None
        out.append(Interval(lo, hi))
    return tuple(out)


def in_goal(task, end, zero_end) -> bool:
    """Is every deviation of the body-frame box ``end`` within the goal tolerance of every
    point of ``zero_end`` (both about the nominal end)? The difference ``end − zero_end``
    is taken in the body frame and turned to the world frame for a world tolerance."""
    g, world = _tolerance(task)
    D = tuple(e - z for e, z in zip(end, zero_end))
    if world:
        D = rotate_box(D, task.path.configurations[-1][2])
    return all(t.lo <= d.lo and d.hi <= t.hi for d, t in zip(D, g))


def reachable_tube(task, *, progress: Callable[[int, int], None] | None = None,
                   max_depth: int = 8, max_seconds: float | None = None) -> Tube:
    """The certified reachable tube of ``task`` (module docstring). ``max_seconds``: stop
    after the first piece that ends past this wall-clock budget (failure "time limit",
    nothing certified); checked before each piece and each half of a halved piece, so a
    run may exceed it by one step."""
    t0 = time.perf_counter()
    deadline = None if max_seconds is None else t0 + max_seconds
    pieces, end, failure = _propagate(task, progress, max_depth, deadline=deadline)
    goal, notes = None, []
    if failure is None:
        scale = error_scale(task)
        zpieces, zend, zfail = _propagate(zero_error_task(task), None, max_depth, scale,
                                          deadline=deadline)
        # the zero-error realization is one of the task's: its end is in ``end`` too
        if zfail is not None or zend is None:
            notes.append("the zero-error realization's end could not be enclosed on its "
                         f"own ({zfail.reason if zfail else 'no end'}): the tube's end "
                         "encloses it")
            zend = end
        elif end is not None:
            zend = box_meet(zend, end) or zend
        if zend is not None:
            goal = goal_box(task, zend)
            if goal is None:
                notes.append("the zero-error realization's end is enclosed too loosely "
                             "for the goal tolerance")
        if end is not None and (zend is None or not in_goal(task, end, zend)):
            last = pieces[-1].end if pieces else PathPoint(0, Q(0))
            failure = TubeFailure(last, "leaves goal",
                                  "the tube's end is not inside the goal region")
    world_end = None if end is None else rotate_box(end, task.path.configurations[-1][2])
    return Tube(tuple(pieces), failure is None or failure.kind == "leaves goal", world_end,
                goal, failure, time.perf_counter() - t0, tuple(notes),
                in_goal=failure is None and end is not None and goal is not None)
