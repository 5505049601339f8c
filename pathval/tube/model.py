"""The reachable tube's data: pieces of path with certified deviation boxes.

A :class:`Tube` is what :func:`pathval.tube.reachable_tube` proves about a task: for every
realization of the uncertainty, at every configuration of the piece of path
``[start, end]`` (path parameters as in the report's ``"segments"``: segment index plus
the fraction ``t`` in [0, 1] along it), the actual configuration of the object's reference
point minus the nominal one lies in ``deviation`` (world frame, ``(x, y, θ)``, exact
:class:`exactgeo.Interval` bounds). Pieces are in path order and cover the path without
gaps when ``complete``; an incomplete tube stops at the first piece it could not
certify (``failure`` says where and why). ``end`` encloses the deviation at the path's
last configuration, ``goal`` is the goal region as a deviation box about the nominal
end (already shifted to where the zero-error realization ends), and ``reaches_goal`` is
True only when ``end`` lies inside ``goal``.

Data only: no computation besides the derived facts below.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from flint import fmpq

from exactgeo import Interval

__all__ = ["PathPoint", "TubePiece", "TubeFailure", "Tube"]


@dataclass(frozen=True, order=True)
class PathPoint:
    """A point of the nominal path: ``segment`` (0-based) and the fraction ``t`` (exact,
    in [0, 1]) along it."""

    segment: int
    t: fmpq

    def as_str(self) -> str:
        return f"{self.segment}:{self.t}"


@dataclass(frozen=True)
class TubePiece:
    """One piece of the tube: every realization's deviation on ``[start, end]`` lies in
    ``deviation`` (3 Intervals: x, y, θ, world frame). ``contacts``: descriptions of the
    basic contacts some realization may make on the piece (empty: free space for every
    realization). ``in_contact``: every realization is certainly in contact here."""

    start: PathPoint
    end: PathPoint
    deviation: tuple[Interval, Interval, Interval]
    contacts: tuple[str, ...] = ()
    in_contact: bool = False
    possible_jam: bool = False

    def width(self) -> tuple[fmpq, fmpq, fmpq]:
        return tuple(d.hi - d.lo for d in self.deviation)

    def contains(self, deviation, *, slack=0.0) -> bool:
        """Is the float deviation ``(dx, dy, dθ)`` within this piece's box (widened by
        ``slack`` in each coordinate)? Floats: for checking simulated rollouts only."""
        return all(float(d.lo) - slack <= float(v) <= float(d.hi) + slack
                   for d, v in zip(self.deviation, deviation))


@dataclass(frozen=True)
class TubeFailure:
    """Where the tube stopped being certified: the first piece's path point, a short
    ``kind`` ("leaves goal", "possible jam", "motion undetermined", "not closed") and a
    sentence ``reason``."""

    at: PathPoint
    kind: str
    reason: str


@dataclass(frozen=True)
class Tube:
    """The certified reachable tube of a task (module docstring)."""

    pieces: tuple[TubePiece, ...]
    complete: bool
    end: tuple[Interval, Interval, Interval] | None
    goal: tuple[Interval, Interval, Interval] | None
    failure: TubeFailure | None = None
    seconds: float = 0.0
    notes: tuple[str, ...] = field(default_factory=tuple)
    #: every realization ends within the goal tolerance of the zero-error end (proven on
    #: the body-frame ends; :func:`pathval.tube.in_goal`), or None: judge by the boxes
    in_goal: bool | None = None

    @property
    def reaches_goal(self) -> bool:
        """Every realization ends inside the goal region (certified)."""
        if not self.complete or self.end is None or self.goal is None:
            return False
        if self.in_goal is not None:
            return self.in_goal
        return all(g.lo <= e.lo and e.hi <= g.hi for e, g in zip(self.end, self.goal))

    @property
    def touches(self) -> bool:
        """Some realization may be in contact somewhere along the tube."""
        return any(p.contacts for p in self.pieces)

    def widest(self) -> tuple[int, TubePiece] | None:
        """``(coordinate, piece)`` of the widest deviation, lengths and L·θ compared as
        they stand (θ in radians); None for an empty tube."""
        best = None
        for p in self.pieces:
            for k, w in enumerate(p.width()):
                if best is None or w > best[0]:
                    best = (w, k, p)
        return None if best is None else (best[1], best[2])

    def pieces_at(self, point: PathPoint) -> tuple[TubePiece, ...]:
        """The pieces whose closed interval contains ``point`` (two at a shared end)."""
        return tuple(p for p in self.pieces if p.start <= point <= p.end)

    def as_dict(self) -> list[dict]:
        """The JSON ``"tube"`` list: ``start``, ``end`` (``"segment:t"``), ``deviation``
        (``[[lo, hi]] * 3`` exact strings), ``contacts``."""
        return [{"start": p.start.as_str(), "end": p.end.as_str(),
                 "deviation": [[str(d.lo), str(d.hi)] for d in p.deviation],
                 "contacts": list(p.contacts), "in_contact": p.in_contact,
                 "possible_jam": p.possible_jam}
                for p in self.pieces]
