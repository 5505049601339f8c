"""A rollout checked against the certified reachable tube: :func:`check_rollout`.

The tube (:class:`pathval.tube.model.Tube`) says: for every realization of the
uncertainty, at every point of the nominal path, the actual configuration of the
object's reference point minus the nominal one (world frame, ``(dx, dy, dθ)``) lies in
the deviation box of every piece of the tube at that point. A rollout is a realization
run in the engine, so each of its recorded samples can be held against that promise:

* the sample at time ``t`` is a row ``(t, c_m)`` of :attr:`Rollout.trajectory`; the
  actual configuration is ``c_m ∘ δ`` (δ: the realization's grasp error), as the engine's
  own deviation measures it;
* the nominal configuration at ``t`` and its path point (segment ``k``, fraction ``s / T``
  of the segment's duration ``T``) come from the same timing as the rollout
  (:func:`pathval.simulation.engine.timed_segments`): the command is constant along a
  segment, so the fraction of time is the fraction of the segment;
* the deviation is ``actual - nominal`` with ``dθ`` wrapped to (-π, π]; the sample is
  inside when some piece of ``tube.pieces_at(point)`` contains it, widened by the slack.

Only what the tube certifies is checked: a sample whose path point no piece covers
(beyond the last piece of an incomplete tube) is counted as *uncovered*, not checked; a
sample at or after the rollout's first penetration event is *skipped* (the rigid contact
failed there: the engine no longer realizes the model the tube is about).

**The slack** (:func:`tube_slack`) is the engine's error, not a margin of the tube:

* float error, at every sample: ``1e-9`` times the scale of the coordinates (the largest
  magnitude of the path's ``x``, ``y`` and the object's reach; of the path's ``θ`` for
  ``dθ``; at least 1). Before the first contact the engine moves the object exactly by
  the command (kinematic advances or unconstrained steps), so this is all;
* from the rollout's first contact event on, also the penetration tolerance ``p``
  (:class:`~pathval.simulation.engine.Tolerances`): the engine lets a contact sink up to
  ``p`` before it counts a failure, which displaces the object by up to ``p`` and turns it
  by up to ``p / (2L)`` for one contact (the correction is along ``B⁻¹ Jᵀ``, ``L² = b_θ /
  b``); ``p / L`` is used for ``dθ``, room for two contacts at once.

A heuristic bound of the engine's error (chosen once, the same for every task), so an
outside sample is evidence to look at, not a proof: it is reported with its time, path
point, deviation and the piece's box.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import NamedTuple

from flint import fmpq

from ..evaluation.evaluate import object_reach
from ..tube.model import PathPoint, Tube
from .engine import Rollout, Tolerances, timed_segments
from .realization import compose_pose

__all__ = ["OutsideSample", "TubeCheck", "TubeChecker", "PathClock", "tube_slack",
           "check_rollout", "outside_text", "wrap_angle", "FLOAT_RELATIVE"]

#: The float error allowed, relative to the scale of the coordinates.
FLOAT_RELATIVE = 1e-9


class OutsideSample(NamedTuple):
    """The first sample of a rollout outside the tube: its ``time``, its path ``point``,
    the ``deviation`` ``(dx, dy, dθ)`` (floats) and the ``box`` ``((lo, hi),) * 3`` of the
    (first) piece at that point, floats."""

    time: float
    point: PathPoint
    deviation: tuple
    box: tuple

    def excess(self) -> float:
        """How far the deviation lies outside the box (the largest coordinate's distance,
        slack not subtracted)."""
        return max(max(lo - v, v - hi, 0.0) for v, (lo, hi) in zip(self.deviation, self.box))

    def as_dict(self) -> dict:
        return {"time": self.time, "point": self.point.as_str(),
                "deviation": list(self.deviation), "box": [list(b) for b in self.box],
                "excess": self.excess()}


@dataclass(frozen=True)
class TubeCheck:
    """The result of :func:`check_rollout`: ``inside`` (no checked sample outside),
    ``samples`` checked, ``outside`` (how many of them lie outside), ``first_outside``
    (:class:`OutsideSample` or None), ``uncovered`` (samples at path points no piece
    covers, not checked) and ``skipped`` (samples from the first penetration on)."""

    inside: bool
    samples: int
    first_outside: OutsideSample | None = None
    outside: int = 0
    uncovered: int = 0
    skipped: int = 0

    def as_dict(self) -> dict:
        return {"inside": self.inside, "samples": self.samples, "outside": self.outside,
                "uncovered": self.uncovered, "skipped": self.skipped,
                "first_outside": self.first_outside.as_dict() if self.first_outside else None}


def outside_text(first: dict) -> str:
    """One phrase for an outside sample (:meth:`OutsideSample.as_dict`)."""
    dev = ", ".join(f"{v:.4g}" for v in first["deviation"])
    box = " x ".join(f"[{lo:.4g}, {hi:.4g}]" for lo, hi in first["box"])
    return (f"at t = {first['time']:.4g}, path point {first['point']}: deviation "
            f"({dev}) outside the box {box} by {first['excess']:.3g}")


def wrap_angle(a: float) -> float:
    """``a`` wrapped to (-π, π]."""
    w = math.remainder(a, 2 * math.pi)
    return math.pi if w <= -math.pi else w


def _fraction(x: float) -> fmpq:
    x = min(1.0, max(0.0, x))
    return fmpq(*x.as_integer_ratio())


class PathClock:
    """The nominal configuration and the path point at rollout time ``t`` (the timing of
    :func:`~pathval.simulation.engine.timed_segments`)."""

    def __init__(self, task):
        self.configurations, self.segments = timed_segments(task)
        ends, total = [], 0.0
        for _, _, _, T in self.segments:
            total += T
            ends.append(total)
        self.ends = ends

    def at(self, t: float) -> tuple[tuple, PathPoint]:
        """``(nominal configuration, path point)`` at time ``t``; after the last segment,
        the path's end. A time at the end of a segment is that segment's end ``(k, 1)``
        (the next one's start is the same configuration)."""
        if not self.segments:
            return self.configurations[0], PathPoint(0, fmpq(0))
        j = min(bisect_left(self.ends, t), len(self.segments) - 1)
        k, a, v, T = self.segments[j]
        s = min(max(t - (self.ends[j] - T), 0.0), T)
        if j == len(self.segments) - 1 and t >= self.ends[j]:
            return self.configurations[k + 1], PathPoint(k, fmpq(1))
        return (tuple(ai + vi * s for ai, vi in zip(a, v)), PathPoint(k, _fraction(s / T)))


class _PieceIndex:
    """``tube.pieces_at(point)`` in logarithmic time (the pieces sorted by start, with the
    running maximum of their ends)."""

    def __init__(self, tube: Tube):
        order = sorted(range(len(tube.pieces)), key=lambda i: tube.pieces[i].start)
        self.pieces = [tube.pieces[i] for i in order]
        self.order = order
        self.starts = [p.start for p in self.pieces]
        self.reach = []
        for p in self.pieces:
            self.reach.append(p.end if not self.reach or p.end > self.reach[-1] else self.reach[-1])

    def at(self, point: PathPoint) -> tuple:
        j = bisect_right(self.starts, point) - 1
        found = []
        while j >= 0 and self.reach[j] >= point:
            if self.pieces[j].end >= point:
                found.append(j)
            j -= 1
        return tuple(self.pieces[j] for j in sorted(found, key=lambda j: self.order[j]))


def tube_slack(task, tolerances: Tolerances, *, touched: bool) -> tuple[float, float, float]:
    """The slack ``(sx, sy, sθ)`` of a sample (module docstring): float error, plus the
    penetration tolerance's displacement once the rollout has ``touched`` an obstacle."""
    cs = task.path.configurations
    xy = max([1.0, object_reach(task)] + [abs(float(v)) for c in cs for v in c[:2]])
    th = max([1.0] + [abs(float(c[2])) for c in cs])
    s_xy, s_th = FLOAT_RELATIVE * xy, FLOAT_RELATIVE * th
    if touched:
        L = math.sqrt(float(task.control.b_theta / task.control.b))
        s_xy += tolerances.penetration
        s_th += tolerances.penetration / L
    return (s_xy, s_xy, s_th)


def _first_event(r: Rollout, kind: str) -> float | None:
    return next((e.time for e in r.events if e.kind == kind), None)


def _within(piece, dev, slack) -> bool:
    return all(float(d.lo) - s <= v <= float(d.hi) + s
               for d, v, s in zip(piece.deviation, dev, slack))


def _box(piece) -> tuple:
    return tuple((float(d.lo), float(d.hi)) for d in piece.deviation)


class TubeChecker:
    """The checks of many rollouts of ``task`` against one ``tube``: the task's
    :class:`PathClock` and the tube's piece index are built once."""

    def __init__(self, task, tube: Tube):
        self.task, self.tube = task, tube
        self.clock = PathClock(task)
        self.index = _PieceIndex(tube)

    def _slacks(self, rollout: Rollout, slack) -> tuple:
        """The slack before and after the first contact."""
        if slack is None:
            return tuple(tube_slack(self.task, rollout.tolerances, touched=b)
                         for b in (False, True))
        fixed = tuple(float(x) for x in slack) if isinstance(slack, (tuple, list)) \
            else (float(slack),) * 3
        if len(fixed) != 3:
            raise ValueError(f"slack: expected a float or 3 floats, got {slack!r}")
        return fixed, fixed

    def check(self, rollout: Rollout, *, slack=None) -> TubeCheck:
        """:func:`check_rollout` of ``rollout``."""
        free, touched = self._slacks(rollout, slack)
        touch, pen = _first_event(rollout, "contact"), _first_event(rollout, "penetration")
        grasp = rollout.realization.grasp
        n = outside = uncovered = skipped = 0
        first = None
        for row in rollout.trajectory:
            t = float(row[0])
            if pen is not None and t >= pen:
                skipped += 1
                continue
            nominal, point = self.clock.at(t)
            pieces = self.index.at(point)
            if not pieces:
                uncovered += 1
                continue
            act = compose_pose(tuple(float(v) for v in row[1:]), grasp)
            dev = (act[0] - nominal[0], act[1] - nominal[1], wrap_angle(act[2] - nominal[2]))
            s = touched if touch is not None and t >= touch else free
            n += 1
            if not any(_within(p, dev, s) for p in pieces):
                outside += 1
                if first is None:
                    first = OutsideSample(t, point, dev, _box(pieces[0]))
        return TubeCheck(first is None, n, first, outside, uncovered, skipped)


def check_rollout(task, tube: Tube, rollout: Rollout, *, slack=None) -> TubeCheck:
    """Hold every recorded sample of ``rollout`` (a rollout of ``task``) against ``tube``
    (module docstring). ``slack``: None (default: :func:`tube_slack`, from the rollout's
    tolerances and its first contact), a float (every coordinate, every sample) or
    ``(sx, sy, sθ)``. Many rollouts: :class:`TubeChecker`."""
    return TubeChecker(task, tube).check(rollout, slack=slack)
