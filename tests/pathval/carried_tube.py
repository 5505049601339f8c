"""A reachable tube built by hand for a path that never touches: the initial domain
carried unchanged (the tests of the tube check and of the tube figure).

Without contact the damping law moves the gripper frame exactly by the command, so the
measured configuration *is* the nominal one and the actual object ``c ∘ δ`` deviates
from it by ``(R(θ) (δx, δy), δθ)``: the grasp error box of
:func:`pathval.contacts.features.body_pose_error_bound` rotated by the nominal angle θ.
Over a piece on which θ sweeps ``[θ0, θ1]``, ``|dx| <= X max|cos θ| + Y max|sin θ|`` and
``|dy| <= X max|sin θ| + Y max|cos θ|``; a piece at constant θ = 0 gets exactly
``[-X, X] x [-Y, Y] x [-Θ, Θ]`` and one at θ = π/2 exactly ``[-Y, Y] x [-X, X] x [-Θ, Θ]``
(the path's π/2 is a float: its error is left to the check's slack).
"""

from __future__ import annotations

import math

from flint import fmpq

from exactgeo import Interval
from pathval.contacts.features import body_pose_error_bound
from pathval.tube.model import PathPoint, Tube, TubePiece

__all__ = ["carried_tube", "rotated_bounds"]


def _up(x: float) -> fmpq:
    """A rational at least ``x`` (>= 0), a little above it (outward rounding of cos/sin)."""
    return fmpq(*x.as_integer_ratio()) * fmpq(10 ** 12 + 1, 10 ** 12)


def _contains_multiple(a: float, b: float, z: float) -> bool:
    """Does [a, b] contain z + kπ for some integer k?"""
    k = math.ceil((a - z) / math.pi)
    return z + k * math.pi <= b


def rotated_bounds(X, Y, th0: float, th1: float) -> tuple[fmpq, fmpq]:
    """Exact rational bounds on ``|dx|``, ``|dy|`` of ``R(θ) (δx, δy)`` over θ in
    [th0, th1], for ``|δx| <= X``, ``|δy| <= Y`` (X, Y exact)."""
    if th0 == th1 == 0.0:
        return X, Y
    if th0 == th1 and abs(th0 - math.pi / 2) < 1e-12:
        return Y, X
    a, b = min(th0, th1), max(th0, th1)
    mc = fmpq(1) if _contains_multiple(a, b, 0.0) else _up(max(abs(math.cos(a)), abs(math.cos(b))))
    ms = fmpq(1) if _contains_multiple(a, b, math.pi / 2) else _up(max(abs(math.sin(a)),
                                                                       abs(math.sin(b))))
    return min(X * mc + Y * ms, X + Y), min(X * ms + Y * mc, X + Y)


def carried_tube(task, *, per_segment: int = 4, scale=1, certifies: bool = False,
                 segments: int | None = None, **piece_flags) -> Tube:
    """The carried tube of ``task`` (module docstring), ``per_segment`` pieces per path
    segment, every box multiplied by ``scale`` (exact). ``certifies``: give it an end box
    and a goal twice as wide, so that ``reaches_goal`` is True. ``segments``: only the
    pieces of the first ``segments`` segments (an incomplete tube). ``piece_flags``: set
    on every piece (``possible_jam=True``)."""
    X, Y, TH = body_pose_error_bound(task)
    scale = fmpq(scale) if not isinstance(scale, float) else fmpq(*scale.as_integer_ratio())
    cs = [tuple(float(v) for v in c) for c in task.path.configurations]
    pieces = []
    n_segments = len(cs) - 1 if segments is None else segments
    for k in range(n_segments):
        a, b = cs[k], cs[k + 1]
        for j in range(per_segment):
            t0, t1 = fmpq(j, per_segment), fmpq(j + 1, per_segment)
            th0 = a[2] + (b[2] - a[2]) * float(t0)
            th1 = a[2] + (b[2] - a[2]) * float(t1)
            bx, by = rotated_bounds(X, Y, th0, th1)
            dev = tuple(Interval(-w * scale, w * scale) for w in (bx, by, TH))
            pieces.append(TubePiece(PathPoint(k, t0), PathPoint(k, t1), dev, **piece_flags))
    complete = n_segments == len(cs) - 1
    end = pieces[-1].deviation if certifies else None
    goal = tuple(Interval(2 * d.lo, 2 * d.hi) for d in end) if certifies else None
    return Tube(tuple(pieces), complete, end, goal)
