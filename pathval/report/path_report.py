"""The path report: the JSON and text forms of a path evaluation.

:class:`PathReport` is a :class:`~pathval.evaluation.run.PathEvaluation` (the samples, the
pieces, the class; :func:`pathval.evaluation.run.evaluate_path` computes it and chooses the
arithmetic) with :meth:`~PathReport.as_dict` and :meth:`~PathReport.summary`;
:func:`evaluate_path` is that evaluation with its report. :func:`configuration_as_dict` is
the JSON of one configuration (``pathval explain --format json``); :func:`format_number`,
:func:`format_tuple` and :func:`exact_text` render exact numbers.
"""

from __future__ import annotations

import dataclasses

import os
import shlex
from dataclasses import dataclass, fields

from exactgeo import Q
from exactgeo.numbers import format_number as _format_exact
from exactgeo.numbers import to_float_or_none

from ..evaluation import run
from ..tube import reachable_tube
from ..evaluation.evaluate import (
    AMBIGUOUS,
    COLLIDING,
    COMPLIANT,
    CONFIGURATION_CLASSES,
    FREE,
    GUARDED,
    ConfigurationResult,
)
from ..evaluation.run import FEASIBLE_PATH_CLASSES, PathEvaluation

__all__ = [
    "PathReport",
    "evaluate_path",
    "configuration_as_dict",
    "joint_motion_as_dict",
    "segment_as_dict",
    "format_number",
    "format_tuple",
    "exact_text",
    "FEASIBLE_PATH_CLASSES",
    "FEASIBLE_CONFIGURATION_CLASSES",
]

#: Configuration classes for which ``pathval explain`` exits 0 (the same as a path's).
FEASIBLE_CONFIGURATION_CLASSES = (FREE, COMPLIANT, GUARDED)

_BLOCKING = (GUARDED, AMBIGUOUS, COLLIDING)


def _num(q) -> float | None:
    """The nearest float, or None (JSON null) for a value outside the float range; the
    ``*_exact`` fields always hold the exact value."""
    return to_float_or_none(q)


def _exact(q) -> str:
    return str(q)


def format_number(q, digits: int = 6) -> str:
    """A short human rendering of an exact rational: the exact form when short, otherwise
    a decimal with ``digits`` significant digits prefixed by ``~``."""
    return _format_exact(q, digits=digits, exact_up_to=10)


def format_tuple(t) -> str:
    """``(x, y, θ)`` rendered with :func:`format_number`."""
    return "(" + ", ".join(format_number(x) for x in t) + ")"


def segment_as_dict(p) -> dict:
    """A JSON-ready dict of one piece of path (:class:`pathval.evaluation.evaluate.PieceResult`):
    ``segment`` (index of the path segment it lies on), ``start`` and ``end`` (exact
    strings, as ``configuration_exact``), ``t`` (its parameter interval on the segment,
    exact strings), ``velocity_exact`` (its command), ``class``, ``collision``,
    ``distinguishable``, ``state_identified``, ``contacts`` (as in ``configurations``: every basic contact that
    may occur somewhere on the piece; witness proofs are not attempted), ``joint_motion``
    (as in ``configurations``), ``reasons`` and ``resolution`` (how far any point of the object moves over the piece)."""
    r = p.result
    return {
        "segment": p.piece.segment,
        "start": [_exact(x) for x in p.start],
        "end": [_exact(x) for x in p.end],
        "t": [_exact(p.piece.t0), _exact(p.piece.t1)],
        "velocity_exact": [_exact(x) for x in p.piece.velocity],
        "class": r.cls,
        "collision": r.collision,
        "distinguishable": bool(r.distinguishable),
        "state_identified": r.identified,
        "contacts": [cr.as_dict(False) for cr in r.contacts],
        "joint_motion": joint_motion_as_dict(r, False),
        "reasons": list(r.reasons),
        "resolution": p.resolution,
    }


def configuration_as_dict(r: ConfigurationResult, prove: bool = True) -> dict:
    """A JSON-ready dict of one configuration result: ``index``, ``configuration`` (floats)
    and ``configuration_exact`` (exact strings), the same for ``velocity``, ``class``,
    ``collision`` ("free"/"colliding"/"possible"), ``distinguishable`` (d),
    ``state_identified`` (the contact state identified by the sensed force,
    :mod:`pathval.evaluation.contact_states`: true/false when asked, with several
    contacts and d false; null otherwise), ``contacts`` (one
    object per compatible basic contact: kind, features, obstacle, region, region_name,
    reason and witness of a −1, error_corrective true/false/null and its reason) and
    ``reasons`` (why the configuration is not free/compliant, in words). ``prove``:
    attempt the proofs of the witnesses (``witness_proven`` null otherwise)."""
    return {
        "index": r.index,
        "configuration": [_num(x) for x in r.configuration],
        "configuration_exact": [_exact(x) for x in r.configuration],
        "velocity": [_num(x) for x in r.velocity],
        "velocity_exact": [_exact(x) for x in r.velocity],
        "class": r.cls,
        "collision": r.collision,
        "distinguishable": bool(r.distinguishable),
        "state_identified": r.identified,
        "contacts": [cr.as_dict(prove) for cr in r.contacts],
        "joint_motion": joint_motion_as_dict(r, prove),
        "joint_motions": [_joint_dict(r, j, prove) for j in r.joint if j.occurs],
        "reasons": list(r.reasons),
    }


#: The mode names of the JSON ("slide" for either direction; ``mode_details`` has the sign).
_JSON_MODE = {"break": "break", "stick": "stick", "slide+": "slide", "slide-": "slide"}


def _joint_dict(r: ConfigurationResult, j, prove: bool) -> dict:
    by_contact = {cr.contact: cr for cr in r.contacts}
    n = len(j.contacts)
    return {
        "contacts": [by_contact[c].as_dict(prove) if c in by_contact else c.as_dict()
                     for c in j.contacts],
        "modes": [_JSON_MODE[m] for m in j.modes] if j.modes else [None] * n,
        "mode_details": list(j.modes) if j.modes else [None] * n,
        "velocity": [_exact(x) for x in j.velocity] if j.velocity is not None else None,
        "velocity_bounds": ([[_exact(Q(lo)), _exact(Q(hi))] for lo, hi in j.velocity_bounds]
                            if j.velocity_bounds is not None else None),
        "jammed": j.jammed,
        "reason": j.reason,
    }


def joint_motion_as_dict(r: ConfigurationResult, prove: bool = True) -> dict | None:
    """The ``"joint_motion"`` of the JSON: None when fewer than two contacts can act
    together, else the largest set of contacts that may act together (the first of the
    largest): ``contacts`` (entries as in ``"contacts"``), ``modes`` ("break", "stick",
    "slide" or None when undetermined), ``mode_details`` (with the sliding direction,
    "slide+" / "slide-"), ``velocity`` (the twist [vx, vy, omega] as exact strings when it
    is the same for every realization, else None), ``velocity_bounds`` (an enclosure of
    the twist when the modes are certain), ``jammed`` (true / false / null) and ``reason``
    (why the joint motion is undetermined). Every set is listed in ``"joint_motions"``."""
    sets = [j for j in r.joint if j.occurs]
    if not sets:
        return None
    best = max(sets, key=lambda j: len(j.contacts))
    return _joint_dict(r, best, prove)


@dataclass(frozen=True)
class PathReport(PathEvaluation):
    """A :class:`~pathval.evaluation.run.PathEvaluation` with its JSON (:meth:`as_dict`)
    and text (:meth:`summary`) forms: the result of :func:`evaluate_path`."""

    @classmethod
    def of(cls, evaluation: PathEvaluation) -> "PathReport":
        """The report of ``evaluation`` (the same fields)."""
        return cls(**{f.name: getattr(evaluation, f.name) for f in fields(PathEvaluation)})

    # ---------------------------------------------------------------- output
    def as_dict(self, prove_witnesses: int = 20) -> dict:
        """JSON-ready dict (``json.dumps`` works on it as is): ``task``, ``source``,
        ``path_class``, ``feasible``, ``counts``, ``guarded``/``ambiguous``/``colliding``
        (indices), ``blocking`` (indices), ``samples``, ``evaluated``, ``stopped_early``,
        ``timing`` ({seconds, configurations_per_second}) and ``configurations`` (see
        :func:`configuration_as_dict`). Witness proofs (a few milliseconds each) are
        attempted at the first ``prove_witnesses`` blocking configurations only;
        elsewhere ``witness_proven`` is null (not attempted)."""
        cps = self.configurations_per_second
        prove = {r.index for r in self.blocking[:max(0, prove_witnesses)]}
        return {
            "task": self.task_name,
            "source": self.source,
            "path_class": self.path_class,
            "feasible": self.feasible,
            "counts": self.counts,
            "guarded": list(self.guarded),
            "ambiguous": list(self.ambiguous),
            "colliding": list(self.colliding),
            "blocking": [r.index for r in self.blocking],
            "samples": self.total_samples,
            "evaluated": len(self.configurations),
            "stopped_early": self.stopped_early,
            "step": None if self.step is None else _num(self.step),
            "step_exact": None if self.step is None else str(self.step),
            "timing": {
                "seconds": self.seconds,
                "configurations_per_second": cps if cps != float("inf") else None,
            },
            "configurations": [configuration_as_dict(r, r.index in prove)
                               for r in self.configurations],
            "continuous": self.continuous,
            "segment_counts": self.segment_counts,
            "segments": [segment_as_dict(p) for p in self.segments],
            "sampled_class": self.sampled_class,
            "tube": None if self.tube is None else self.tube.as_dict(),
            "tube_summary": None if self.tube is None else tube_summary_dict(self.tube),
        }

    def _pieces_text(self, max_blocking: int) -> list[str]:
        """The lines of the pieces of path: counts, then the blocking pieces (those not
        free or compliant), the first ``max_blocking`` with their reasons."""
        if not self.continuous:
            return ["pieces of path: not evaluated (the verdict certifies the samples only)"]
        counts = self.segment_counts
        parts = [f"{k} {counts[k]}" for k in CONFIGURATION_CLASSES if counts[k] or k != COLLIDING]
        lines = [f"pieces of path (the continuous motion between samples): {len(self.segments)}: "
                 + ", ".join(parts)]
        block = [p for p in self.segments if p.cls in _BLOCKING]
        if block:
            shown = block[:max_blocking]
            head = ("pieces the per-configuration test does not prove (the reachable tube "
                    "certifies the motion)" if self.tube_certified else "blocking pieces")
            lines.append(f"{head}: {len(block)}"
                         + (f", first {len(shown)} shown:" if len(shown) < len(block) else ":"))
            lines.extend(_piece_line(p) for p in shown)
        return lines

    def summary(self, *, max_blocking: int = 3, max_contacts: int = 6) -> str:
        """A short human-readable summary: the path class and what it means, counts per
        class, the first ``max_blocking`` blocking configurations with their reasons (and
        the contacts of the first one, at most ``max_contacts``), and the timing."""
        lines = []
        name = self.task_name + (f" ({self.source})" if self.source else "")
        lines.append(f"task: {name}")
        meaning = {
            FREE: "feasible: no contact is possible, follow it as a gross-motion path",
            COMPLIANT: "feasible: follow it complying at the contacts that may occur",
            GUARDED: "feasible: a contact may block it, is identified with certainty, and a "
                     "recovery motion must be planned there",
            AMBIGUOUS: "NOT feasible: success cannot be guaranteed and no sure recovery "
                       "can be planned",
        }[self.path_class]
        if self.tube_certified:
            meaning = ("feasible: the reachable tube proves every realization ends in the "
                       "goal region" + (", complying at the contacts"
                                        if self.path_class == COMPLIANT else ""))
        elif self.colliding:
            meaning = "NOT feasible: the nominal path penetrates an obstacle"
        lines.append(f"path class: {self.path_class.upper()} ({meaning})")
        counts = self.counts
        parts = [f"{k} {counts[k]}" for k in CONFIGURATION_CLASSES if counts[k] or k != COLLIDING]
        evaluated = len(self.configurations)
        head = f"configurations: {evaluated} of {self.total_samples} samples evaluated"
        if self.stopped_early:
            head += " (stopped at the first ambiguous one)"
        lines.append(head + ": " + ", ".join(parts))
        block = self.blocking
        if block:
            what = ("not proven by the per-configuration test (the reachable tube "
                    "certifies the motion) at" if self.tube_certified
                    else "recovery motion needed at" if self.path_class == GUARDED
                    else "blocked at")
            shown = block[:max_blocking]
            plural = "configuration" if len(block) == 1 else "configurations"
            lines.append(f"{what} {len(block)} {plural}" + (f", first {len(shown)} shown:"
                                                             if len(shown) < len(block) else ":"))
            for k, r in enumerate(shown):
                lines.append(f"  #{r.index} at {format_tuple(r.configuration)}: {r.cls}: "
                             f"{_main_reason(r)}")
                if k == 0:
                    # the contacts of the first one, with their regions and reasons
                    for cr in r.contacts[:max_contacts]:
                        lines.append(f"      {cr.contact.describe()}: {_contact_text(cr)}")
                    if len(r.contacts) > max_contacts:
                        lines.append(f"      ... and {len(r.contacts) - max_contacts} more "
                                     "contacts")
            if self.source and os.path.isfile(self.source):
                r = block[0]
                lines.append("  details: pathval explain "
                             f"{_shell_word(self.source)} --at {_csv(r.configuration)} "
                             f"--velocity {_csv(r.velocity)}")
        lines.extend(self._pieces_text(max_blocking))
        if self.tube is not None:
            lines.extend(tube_text(self.tube, self.sampled_class))
        lines.append(f"time: {self.seconds:.2f} s ({_rate(self.configurations_per_second)} "
                     "configurations/s)")
        return "\n".join(lines)


_COORD = ("x", "y", "theta")


def _box_dict(b):
    return None if b is None else [[str(d.lo), str(d.hi)] for d in b]


def tube_summary_dict(tube) -> dict:
    """The JSON ``"tube_summary"``: ``reaches_goal``, ``complete``, ``end`` and ``goal``
    (deviation boxes, exact strings), ``failure`` ({at, kind, reason} or null),
    ``widest`` ({coordinate, width, start, end}), ``possible_jam`` (path points of the
    pieces where a jam is not excluded), ``notes`` and ``seconds``."""
    w = tube.widest()
    return {
        "reaches_goal": tube.reaches_goal,
        "complete": tube.complete,
        "end": _box_dict(tube.end),
        "goal": _box_dict(tube.goal),
        "failure": None if tube.failure is None else {
            "at": tube.failure.at.as_str(), "kind": tube.failure.kind,
            "reason": tube.failure.reason},
        "widest": None if w is None else {
            "coordinate": _COORD[w[0]], "width": str(w[1].width()[w[0]]),
            "start": w[1].start.as_str(), "end": w[1].end.as_str()},
        "possible_jam": [p.start.as_str() for p in tube.pieces if p.possible_jam],
        "notes": list(tube.notes),
        "seconds": tube.seconds,
    }


def tube_text(tube, sampled_class) -> list[str]:
    """The text lines of the reachable tube."""
    lines = [f"reachable tube: {len(tube.pieces)} pieces"
             + ("" if tube.complete else " (incomplete)")]
    w = tube.widest()
    if w is not None:
        k, p = w
        lines.append(f"  widest deviation: {_COORD[k]} {float(p.width()[k]):.4g} on the piece "
                     f"{p.start.as_str()} to {p.end.as_str()}")
    if tube.end is not None:
        lines.append("  final deviation: " + ", ".join(
            f"{c} [{float(d.lo):.4g}, {float(d.hi):.4g}]" for c, d in zip(_COORD, tube.end)))
    if tube.reaches_goal:
        lines.append("  every realization ends in the goal region: certified "
                     f"(the samples alone: {sampled_class})")
    else:
        why = tube.failure.reason if tube.failure else "; ".join(tube.notes) or "not certified"
        at = f" at {tube.failure.at.as_str()}" if tube.failure else ""
        lines.append(f"  goal not certified{at}: {why}")
    jams = [p for p in tube.pieces if p.possible_jam]
    if jams:
        lines.append(f"  a jam is not excluded on {len(jams)} pieces, from "
                     f"{jams[0].start.as_str()}"
                     + (": a guarded move (it may stop against contacts, within the goal)"
                        if tube.reaches_goal else ""))
    return lines


def _piece_line(p) -> str:
    return (f"  segment {p.piece.segment}, {format_tuple(p.start)} -> {format_tuple(p.end)}: "
            f"{p.cls}: {_main_reason(p.result)}")


def _csv(t) -> str:
    return ",".join(str(x) for x in t)


def _shell_word(s: str) -> str:
    return shlex.quote(s)


def _rate(x: float) -> str:
    return "inf" if x == float("inf") else f"{x:.1f}"


def _main_reason(r: ConfigurationResult) -> str:
    if r.reasons:
        return "; ".join(r.reasons)
    if r.cls == COLLIDING:
        return "every realization of the uncertainty overlaps an obstacle"
    return "no reason recorded"


def _contact_text(cr) -> str:
    """One line for a contact: region, error-corrective answer and reasons."""
    m = cr.region
    s = f"region {m.label} ({m.name})"
    if m.label == -1 and m.reason:
        s += f" because {m.reason}"
    if cr.corrective is not None:
        ec = cr.corrective.as_json()
        s += "; error-corrective " + {True: "yes", False: "NO", None: "undetermined"}[ec]
        if ec is not True and cr.corrective.reason:
            s += f" ({cr.corrective.reason})"
    return s


def evaluate_path(task, *, tube: bool = False, tube_progress=None, tube_seconds=None,
                  **options) -> PathReport:
    """:func:`pathval.evaluation.run.evaluate_path` (the same options: ``progress``,
    ``stop_at_first_ambiguous``, ``mode``, ``continuous``, ``max_samples``) with its
    report.

    ``tube`` (default False): also propagate the reachable tube
    (:func:`pathval.tube.reachable_tube`; not with the paper's corrective test,
    ``task.corrective == "paper"``, nor for a report stopped early). When it proves that
    every realization ends in the goal region, a path the samples do not prove free or
    compliant is ``compliant`` (``free`` when no realization can touch anything), or
    ``guarded`` when a jam is not excluded on some piece (the part may stop against a
    contact: a guarded move, ending within the goal); ``sampled_class`` keeps the class
    of the samples and pieces. ``tube_seconds``: the tube's wall-clock budget."""
    ev = run.evaluate_path(task, **options)
    if not tube or ev.stopped_early or task.corrective == "paper":
        return PathReport.of(ev)
    tb = reachable_tube(task, progress=tube_progress, max_seconds=tube_seconds)
    cls = ev.path_class
    if tb.reaches_goal and cls not in (FREE, COMPLIANT):
        if any(p.possible_jam for p in tb.pieces):
            # every realization ends in the goal, but it may stop against contacts on
            # the way (a guarded move: where it stops is known, within the goal)
            cls = GUARDED
        else:
            cls = COMPLIANT if tb.touches else FREE
    return PathReport.of(dataclasses.replace(ev, tube=tb, path_class=cls,
                                             seconds=ev.seconds + tb.seconds))


def exact_text(q) -> str:
    """An exact rational as text that :func:`exactgeo.Q` reads back exactly: a decimal
    (``"2.31"``) when it has a finite decimal expansion, ``"p/q"`` otherwise."""
    q = Q(q)
    num, den = int(q.p), int(q.q)
    twos = fives = 0
    d = den
    while d % 2 == 0:
        d //= 2
        twos += 1
    while d % 5 == 0:
        d //= 5
        fives += 1
    if d != 1:
        return str(q)
    digits = max(twos, fives)
    if digits == 0:
        return str(num)
    scaled = abs(num) * 10 ** digits // den
    whole, frac = divmod(scaled, 10 ** digits)
    return f"{'-' if num < 0 else ''}{whole}.{frac:0{digits}d}"
