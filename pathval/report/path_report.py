"""Path-Evaluation (paper §3.3) with a full report.

:func:`evaluate_path` samples the nominal path (:func:`~pathval.evaluation.evaluate.discretize_path`),
classifies every sample with :func:`~pathval.evaluation.evaluate.evaluate_configuration` and the path
with the table of §3.1 (:func:`~pathval.evaluation.evaluate.path_class_of`). Unlike the paper's
pseudo-code it does not return at the first ambiguous configuration (unless asked to with
``stop_at_first_ambiguous=True``): a report lists every configuration that blocks the path.
The path class is the same either way, because "ambiguous" dominates the table.

Guarantee (certified, inherited from the configuration evaluation): a path reported
``free`` or ``compliant`` is so for every realization of the uncertainty at every sample;
``guarded`` means some sample needs a recovery motion and the contact there is identified
with certainty; ``ambiguous`` means the method could not certify the path (some sample is
ambiguous, possibly colliding, or colliding). The path is *feasible* when its class is
free, compliant or guarded and no sample is colliding.
"""

from __future__ import annotations

import os
import shlex
import time
from dataclasses import dataclass
from typing import Callable

from exactgeo import Q
from exactgeo.numbers import format_number as _format_exact
from exactgeo.numbers import to_float_or_none
from flint import fmpq

from .. import limits
from ..evaluation.evaluate import (
    AMBIGUOUS,
    COLLIDING,
    COMPLIANT,
    CONFIGURATION_CLASSES,
    FREE,
    GUARDED,
    ConfigurationResult,
    discretize_path,
    evaluate_configuration,
    evaluate_pieces,
    evaluate_samples,
    path_class_of,
)

__all__ = [
    "PathReport",
    "evaluate_path",
    "configuration_as_dict",
    "joint_motion_as_dict",
    "segment_as_dict",
    "format_number",
    "format_tuple",
    "FEASIBLE_PATH_CLASSES",
    "FEASIBLE_CONFIGURATION_CLASSES",
    "fits_float_path",
]

#: Path classes that the paper calls feasible (§3.1).
FEASIBLE_PATH_CLASSES = (FREE, COMPLIANT, GUARDED)
#: Configuration classes for which ``pathval explain`` exits 0 (the same as a path's).
FEASIBLE_CONFIGURATION_CLASSES = (FREE, COMPLIANT, GUARDED)

_BLOCKING = (GUARDED, AMBIGUOUS, COLLIDING)


#: Largest magnitude of a task number for which the float fast path is used (products of
#: two such numbers stay finite in float64); beyond it the evaluation is exact throughout.
FLOAT_PATH_MAGNITUDE = 10**150


def _task_numbers(task):
    yield from (x for p in task.object.vertices for x in p)
    yield task.object.tolerance
    for ob in task.obstacles:
        yield from (x for p in ob.vertices for x in p)
        yield from ob.origin
        yield ob.tolerance
        yield from (ob.placement.x, ob.placement.y, ob.placement.theta)
    u = task.uncertainty
    for pb in (u.gripper, u.object_in_gripper):
        yield from (pb.x, pb.y, pb.theta)
    yield from (u.force_sensor.force, u.force_sensor.torque)
    c = task.control
    yield from (c.b, c.b_theta, c.mu_lo, c.mu_hi, 1 / c.b, 1 / c.b_theta)
    yield from (x for p in task.path.configurations for x in p)
    yield task.path.step


def fits_float_path(task) -> bool:
    """Are all of ``task``'s numbers within :data:`FLOAT_PATH_MAGNITUDE` in magnitude
    (then :func:`evaluate_path` may use the float fast path; else it evaluates exactly)?"""
    return all(abs(x) <= FLOAT_PATH_MAGNITUDE for x in _task_numbers(task))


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
class PathReport:
    """The result of :func:`evaluate_path`.

    ``path_class``: "free", "compliant", "guarded" or "ambiguous" (§3.1 table);
    ``feasible``: class free/compliant/guarded and no colliding sample;
    ``configurations``: one :class:`~pathval.evaluation.evaluate.ConfigurationResult` per evaluated
    sample, in path order (all samples unless ``stopped_early``);
    ``total_samples``: the number of samples of the discretized path;
    ``seconds``: wall time of the evaluation.
    """

    task_name: str
    source: str | None
    path_class: str
    configurations: tuple[ConfigurationResult, ...]
    total_samples: int
    seconds: float
    stopped_early: bool = False
    step: fmpq | None = None
    segments: tuple = ()
    continuous: bool = False

    # ---------------------------------------------------------------- derived facts
    @property
    def feasible(self) -> bool:
        """Free, compliant or guarded, and no sample or piece where every realization
        collides."""
        return (self.path_class in FEASIBLE_PATH_CLASSES and not self.colliding
                and not any(p.result.collision == "colliding" for p in self.segments))

    @property
    def segment_counts(self) -> dict[str, int]:
        """Number of pieces of path per class (every class present)."""
        out = {k: 0 for k in CONFIGURATION_CLASSES}
        for p in self.segments:
            out[p.cls] = out.get(p.cls, 0) + 1
        return out

    @property
    def counts(self) -> dict[str, int]:
        """Number of evaluated samples per configuration class (every class present)."""
        out = {k: 0 for k in CONFIGURATION_CLASSES}
        for r in self.configurations:
            out[r.cls] = out.get(r.cls, 0) + 1
        return out

    def _indices(self, *classes) -> tuple[int, ...]:
        return tuple(r.index for r in self.configurations if r.cls in classes)

    @property
    def guarded(self) -> tuple[int, ...]:
        """Indices of the guarded samples: a recovery motion is needed there."""
        return self._indices(GUARDED)

    @property
    def ambiguous(self) -> tuple[int, ...]:
        """Indices of the ambiguous samples (the method cannot certify them)."""
        return self._indices(AMBIGUOUS)

    @property
    def colliding(self) -> tuple[int, ...]:
        """Indices of samples whose collision status is "colliding": every realization
        penetrates an obstacle, the nominal path is not feasible there."""
        return tuple(r.index for r in self.configurations if r.collision == "colliding")

    @property
    def blocking(self) -> tuple[ConfigurationResult, ...]:
        """The samples that make the path guarded or ambiguous: the guarded, ambiguous
        and colliding ones when the path is ambiguous, the guarded ones when it is
        guarded, none otherwise."""
        if self.path_class == AMBIGUOUS:
            return tuple(r for r in self.configurations if r.cls in (AMBIGUOUS, COLLIDING))
        if self.path_class == GUARDED:
            return tuple(r for r in self.configurations if r.cls == GUARDED)
        return ()

    @property
    def configurations_per_second(self) -> float:
        n = len(self.configurations)
        return n / self.seconds if self.seconds > 0 else float("inf")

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
            lines.append(f"blocking pieces: {len(block)}"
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
        if self.colliding:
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
            what = ("recovery motion needed at" if self.path_class == GUARDED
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
        lines.append(f"time: {self.seconds:.2f} s ({_rate(self.configurations_per_second)} "
                     "configurations/s)")
        return "\n".join(lines)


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


#: Samples per block when stopping at the first ambiguous sample.
_STOP_CHUNK = 64


def evaluate_path(task, *, progress: Callable[[int, int], None] | None = None,
                  stop_at_first_ambiguous: bool = False, mode: str = "certified",
                  continuous: bool = True,
                  max_samples: int = limits.MAX_SAMPLES) -> PathReport:
    """Path-Evaluation of ``task``'s nominal path (paper §3.3), reporting every sample.

    Certified: the path class follows the §3.1 table from certified configuration
    classes (see :mod:`pathval.evaluation.evaluate`); a free or compliant verdict holds for every
    realization of the uncertainty. ``progress(done, total)`` is called after each sample.
    With ``stop_at_first_ambiguous`` the report stops at the first ambiguous or colliding
    sample, as the paper's pseudo-code does (the class is the same).

    ``mode="certified"`` (default) evaluates blocks of samples at once in float interval
    arithmetic and re-runs, through the same code, in exact rational intervals what the
    floats cannot settle (:func:`pathval.evaluation.evaluate.evaluate_samples`); a task with a
    number beyond :data:`FLOAT_PATH_MAGNITUDE`, outside what floats can hold, is
    evaluated in exact rational intervals only. ``mode="exact"`` runs the same code in
    exact rational interval arithmetic only (slower, same guarantees). ``mode="float"`` is
    the uncertified float arithmetic, for benchmarks only.

    ``continuous`` (default True): also classify the whole path piece by piece
    (:func:`pathval.evaluation.evaluate.evaluate_pieces`), so that the path class holds for every
    configuration of the continuous motion, not only at the samples; the path class is
    the table of §3.1 over the samples and the pieces. ``continuous=False`` gives the
    sampled verdict of the paper (it certifies the samples only). A report stopped early
    has no pieces.
    """
    t0 = time.perf_counter()
    if mode == "certified" and not fits_float_path(task):
        mode = "exact"  # the float fast path cannot hold these numbers: exact throughout
    samples = discretize_path(task, max_samples=max_samples)
    total = len(samples)
    results: list[ConfigurationResult] = []
    stopped = False
    if mode == "exact":  # one sample at a time, so that a stop skips the rest
        for i, (c, v) in enumerate(samples):
            r = evaluate_configuration(task, c, v, index=i)
            results.append(r)
            if progress is not None:
                progress(i + 1, total)
            if stop_at_first_ambiguous and r.cls in (AMBIGUOUS, COLLIDING) and i + 1 < total:
                stopped = True
                break
    elif stop_at_first_ambiguous:
        # blocks of 64 samples: the evaluation ends with the block of the first stop
        results = list(evaluate_samples(
            task, samples, mode=mode, progress=progress, chunk=_STOP_CHUNK,
            stop_when=lambda r: r.cls in (AMBIGUOUS, COLLIDING)))
        stopped = len(results) < total
    else:
        results = list(evaluate_samples(task, samples, mode=mode, progress=progress))
    segments: tuple = ()
    if continuous and not stopped:
        segments = tuple(evaluate_pieces(task, mode=mode, samples=samples,
                                         sample_results=results))
    seconds = time.perf_counter() - t0
    return PathReport(
        task_name=task.name,
        source=task.source,
        path_class=path_class_of([r.cls for r in results] + [p.cls for p in segments]),
        configurations=tuple(results),
        total_samples=total,
        seconds=seconds,
        stopped_early=stopped,
        step=task.path.step,
        segments=segments,
        continuous=continuous and not stopped,
    )
