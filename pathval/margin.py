"""Tolerance margins: by how much can the uncertainty bounds grow before the path fails?

:func:`margin` searches for a factor ``s`` such that the task with the bounds of the
uncertainty sources (a)-(e) of ``docs/model.md`` multiplied by ``s`` (and, when asked, the
width of the friction interval, about its midpoint) is feasible, while a slightly larger
factor is not. Every probe is a full certified path evaluation
(:func:`pathval.report.path_report.evaluate_path`) of the scaled task, re-validated by the loader
first (:func:`scale_task`). Scales are exact rationals (``fmpq``), probes are chosen as
short decimals so that the scaled bounds stay readable.

The search (:func:`_search`):

1. probe s = 1 (the task as given) and s = 0 (no uncertainty);
2. if s = 1 is feasible, probe 2, 4, 8, ... up to ``max_scale``; if it is not but s = 0
   is, probe 1/2, 1/4, ... down to ``min_scale``; that gives a bracket;
3. shrink the bracket by k-section: each round probes ``probes_per_round`` scales inside it
   at once (they run in parallel on the runner's workers), until
   ``s_above - s <= precision * s``.

The probes depend only on the task and the options, never on the number of workers, so a
run on a cluster gives exactly the serial result. ``probes_per_round`` (default 2, the
cores of the reference machine) is the k of the k-section; set it to the number of workers
for the shortest wall time.

At every step the bracket is (the last feasible probe, the first probe that is not
feasible) in increasing scale, above the anchor (1 when feasible, else 0).

**What the result guarantees** (certified, like every verdict of pathval): the task scaled
by ``scale`` was verified feasible (class ``class_at``), and the task scaled by
``scale_above`` was verified not feasible (class ``class_above``), or is not a valid task
(``limit = "invalid"``: a scaled tolerance may make a polygon non-simple, or the friction
interval would go below 0), with ``scale_above - scale <= precision * scale``. When the
search reached ``max_scale`` with every probe feasible, ``class_above`` is None (``limit =
"max_scale"``). **What it does not guarantee:** feasibility is not monotone in the scale in
general (the class may change back and forth: certified enclosures and the §3.1 rules do
not shrink in lockstep), so scales between the probes, and scales above ``scale_above``,
were not checked; ``monotone_in_probes`` says whether the probes that were made are
consistent with monotonicity, and :func:`scan` checks a grid. The bracket is the *first*
failure above the anchor among the probes, the conservative choice.

``per_source=True`` also searches each source alone, the others held at their bounds
(factor 1). Probes of all the searches of one round go to the runner together.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

import tomli_w
from exactgeo import Q
from exactgeo.errors import InvalidNumberError
from flint import fmpq

from .batch import BAD_INPUT_ERRORS, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_NOT_FEASIBLE, EXIT_OK
from .errors import CertificationError, InputError, PathvalError, TaskError
from .parallel import SerialRunner
from .report.path_report import evaluate_path
from .task.loader import load_task, parse_task, task_to_dict

__all__ = [
    "SOURCES",
    "FRICTION",
    "SOURCE_NAMES",
    "DEFAULT_PRECISION",
    "DEFAULT_MAX_SCALE",
    "DEFAULT_PROBES_PER_ROUND",
    "MIN_SCALE",
    "MarginError",
    "Probe",
    "MarginResult",
    "MarginReport",
    "scale_task",
    "has_source",
    "shortest_decimal_between",
    "margin",
    "scan",
    "write_scaled_task",
    "check_write_target",
    "check_output_target",
    "decimal_strings",
    "check_margin_options",
    "exact_text",
]

#: The uncertainty sources of docs/model.md, scaled by ``margin``.
SOURCES = ("a", "b", "c", "d", "e")
#: The friction interval's width (scaled about the interval's midpoint), only when asked.
FRICTION = "friction"
SOURCE_NAMES = {
    "a": "(a) manufacturing tolerances",
    "b": "(b) obstacle placements",
    "c": "(c) gripper",
    "d": "(d) object in gripper",
    "e": "(e) force sensor",
    FRICTION: "friction interval width",
}

DEFAULT_PRECISION = fmpq(1, 100)
DEFAULT_MAX_SCALE = fmpq(100)
DEFAULT_PROBES_PER_ROUND = 2
#: The downward search (task infeasible as given) stops at this scale.
MIN_SCALE = fmpq(1, 1024)
_MAX_ROUNDS = 200

FEASIBLE, INFEASIBLE, INVALID, ERROR = "feasible", "infeasible", "invalid", "error"


class MarginError(InputError):
    """A margin option is malformed (one line; exit code 2 from the command line)."""


# ------------------------------------------------------------------ scaling


def has_source(task, key: str) -> bool:
    """True when scaling source ``key`` (``"a"``..``"e"`` or ``"friction"``) changes the
    task, i.e. some bound of that source is non-zero (exact)."""
    if key == "a":
        return task.object.tolerance != 0 or any(ob.tolerance != 0 for ob in task.obstacles)
    if key == "b":
        return any(not ob.placement.is_zero for ob in task.obstacles)
    if key == "c":
        return not task.uncertainty.gripper.is_zero
    if key == "d":
        return not task.uncertainty.object_in_gripper.is_zero
    if key == "e":
        return not task.uncertainty.force_sensor.is_zero
    if key == FRICTION:
        return task.control.mu_hi != task.control.mu_lo
    raise MarginError(f"unknown uncertainty source {key!r}; expected one of "
                      f"{', '.join(SOURCES + (FRICTION,))}")


def _factor(value, task, key) -> fmpq:
    try:
        f = Q(value)
    except InvalidNumberError as e:
        raise TaskError(task.source or "<task>", f"scale of {key}", str(e)) from None
    if f < 0:
        raise TaskError(task.source or "<task>", f"scale of {key}",
                        f"expected a non-negative factor, got {f}")
    return f


def scale_task(task, factors: Mapping[str, object]):
    """The task with the bounds of each source ``k`` in ``factors`` multiplied by
    ``factors[k]`` (exact; sources not named keep their bounds). ``"friction"`` scales the
    width of the friction interval about its midpoint. Sources (a)-(e) all scaled by one
    factor use :meth:`~pathval.task.model.Task.with_uncertainty_scaled`.

    The result is re-validated by the loader (``parse_task(task_to_dict(...))``): raises
    :class:`~pathval.errors.TaskError` (one line) when the scaled task is not a valid task,
    e.g. a scaled tolerance under which a polygon may stop being simple, or a friction
    interval that would go below 0. The input task is not changed."""
    f = {k: _factor(v, task, k) for k, v in factors.items()}
    for k in f:
        has_source(task, k)  # refuses unknown keys
    scaled = [k for k in SOURCES if k in f]
    t = task
    if len(scaled) == len(SOURCES) and len({f[k] for k in SOURCES}) == 1:
        t = task.with_uncertainty_scaled(f["a"])
    elif scaled:
        one = fmpq(1)
        fa, fb = f.get("a", one), f.get("b", one)
        u = task.uncertainty
        t = dataclasses.replace(
            task,
            object=dataclasses.replace(task.object, tolerance=task.object.tolerance * fa),
            obstacles=tuple(dataclasses.replace(ob, tolerance=ob.tolerance * fa,
                                                placement=ob.placement.scaled(fb))
                            for ob in task.obstacles),
            uncertainty=dataclasses.replace(
                u, gripper=u.gripper.scaled(f.get("c", one)),
                object_in_gripper=u.object_in_gripper.scaled(f.get("d", one)),
                force_sensor=u.force_sensor.scaled(f.get("e", one))),
        )
    if FRICTION in f:
        c = t.control
        mid, half = (c.mu_lo + c.mu_hi) / 2, (c.mu_hi - c.mu_lo) / 2 * f[FRICTION]
        if mid - half < 0:
            raise TaskError(task.source or "<task>", "control.friction",
                            f"scaling the friction interval's width by {f[FRICTION]} gives "
                            f"[{mid - half}, {mid + half}], which goes below 0")
        t = dataclasses.replace(t, control=dataclasses.replace(c, mu_lo=mid - half,
                                                               mu_hi=mid + half))
    label = f"{task.source or task.name} scaled by " + ", ".join(
        f"{k}: {v}" for k, v in f.items())
    return parse_task(task_to_dict(t), label).replace(source=task.source)


# ------------------------------------------------------------------ probes


@dataclass(frozen=True)
class Probe:
    """One verification of the task scaled by ``scale``. ``status``: "feasible",
    "infeasible" (verified not feasible), "invalid" (the scaled task is not a valid task;
    ``reason`` says why) or "error" (the evaluation failed; ``reason``). ``first_blocking``:
    the first sample that makes the path guarded or not feasible, as a dict (index,
    class, configuration, reasons), or None."""

    scale: fmpq
    status: str
    path_class: str | None = None
    exit_code: int | None = None
    first_blocking: dict | None = None
    reason: str | None = None
    seconds: float = 0.0

    @property
    def feasible(self) -> bool:
        return self.status == FEASIBLE

    def as_dict(self) -> dict:
        return {"scale": exact_text(self.scale), "scale_float": float(self.scale),
                "status": self.status, "class": self.path_class, "exit_code": self.exit_code,
                "first_blocking": self.first_blocking, "reason": self.reason,
                "seconds": self.seconds}


def _blocking_dict(r) -> dict:
    return {"index": r.index, "class": r.cls,
            "configuration": [float(x) for x in r.configuration],
            "configuration_exact": [str(x) for x in r.configuration],
            "reasons": list(r.reasons)}


def _probe(item) -> Probe:
    """Worker function: verify ``task`` with the sources ``keys`` scaled by ``scale``.
    Never raises for the task's reasons (the status says what happened)."""
    task, keys, scale = item
    t0 = time.perf_counter()
    try:
        scaled = scale_task(task, {k: scale for k in keys})
    except TaskError as e:
        return Probe(scale, INVALID, reason=str(e), seconds=time.perf_counter() - t0)
    try:
        # the class and the first failing sample are the same as without stopping early
        report = evaluate_path(scaled, stop_at_first_ambiguous=True)
    except BAD_INPUT_ERRORS as e:
        return Probe(scale, ERROR, exit_code=EXIT_BAD_INPUT, reason=str(e) or type(e).__name__,
                     seconds=time.perf_counter() - t0)
    except Exception as e:  # a defect of pathval
        return Probe(scale, ERROR, exit_code=EXIT_INTERNAL,
                     reason=f"internal error: {type(e).__name__}: {e}",
                     seconds=time.perf_counter() - t0)
    block = report.blocking
    return Probe(scale, FEASIBLE if report.feasible else INFEASIBLE, report.path_class,
                 EXIT_OK if report.feasible else EXIT_NOT_FEASIBLE,
                 _blocking_dict(block[0]) if block else None,
                 seconds=time.perf_counter() - t0)


# ------------------------------------------------------------------ choosing probe scales


def shortest_decimal_between(lo: fmpq, hi: fmpq) -> fmpq:
    """The decimal with the fewest digits after the point in the closed interval
    ``[lo, hi]`` (0 <= lo <= hi), the one nearest the middle among those (exact); ``lo``
    itself when ``lo == hi`` (the only candidate, decimal or not)."""
    lo, hi = Q(lo), Q(hi)
    if lo >= hi:
        return lo
    mid = (lo + hi) / 2
    d = 0
    while True:
        unit = fmpq(1, 10 ** d)
        k = (mid / unit).floor()
        for cand in sorted((fmpq(k) * unit, fmpq(k + 1) * unit), key=lambda c: abs(c - mid)):
            if lo <= cand <= hi:
                return cand
        d += 1


def _inner_points(lo: fmpq, hi: fmpq, width: int) -> list[fmpq]:
    """``width`` distinct short decimals strictly inside (lo, hi), near the points that cut
    it into ``width + 1`` equal parts (each within 1/8 of a part)."""
    part = (hi - lo) / (width + 1)
    out = []
    for i in range(1, width + 1):
        target = lo + part * i
        p = shortest_decimal_between(target - part / 8, target + part / 8)
        if lo < p < hi and p not in out:
            out.append(p)
    return out


# ------------------------------------------------------------------ the search


@dataclass
class _Outcome:
    lo: Probe | None
    hi: Probe | None
    limit: str | None
    rounds: int


def _bracket(probes: dict, anchor: fmpq):
    """(last feasible, first not feasible) in increasing scale among the probes >= anchor
    (the anchor is feasible)."""
    lo, hi = None, None
    for s in sorted(p for p in probes if p >= anchor):
        if probes[s].feasible:
            lo = probes[s]
        else:
            hi = probes[s]
            break
    return lo, hi


def _search(precision: fmpq, max_scale: fmpq, width: int, min_scale: fmpq = MIN_SCALE):
    """The search of the module docstring as a generator: it yields a list of scales to
    probe and is sent the list of :class:`Probe` for them; it returns an ``_Outcome``."""
    P: dict = {}
    rounds = 0

    def ask(scales):
        nonlocal rounds
        scales = [s for s in scales if s not in P]
        if scales:
            rounds += 1
            got = yield scales
            P.update(zip(scales, got))

    one, zero = fmpq(1), fmpq(0)
    yield from ask([one, zero])
    if P[one].feasible:
        anchor = one
        steps, s = [], fmpq(2)
        while s < max_scale:
            steps.append(s)
            s *= 2
        steps.append(max_scale)
        steps = [x for x in steps if x > one]
        while True:
            lo, hi = _bracket(P, anchor)
            if hi is not None or not steps:
                break
            yield from ask(steps[:width])
            steps = steps[width:]
        if hi is None:
            return _Outcome(lo, None, "max_scale", rounds)
    elif P[zero].feasible:
        anchor = zero
        steps, s = [], fmpq(1, 2)
        while s >= min_scale:
            steps.append(s)
            s /= 2
        while True:
            lo, hi = _bracket(P, anchor)
            if lo.scale > 0 or not steps:
                break
            yield from ask(steps[:width])
            steps = steps[width:]
        if lo.scale == 0:
            return _Outcome(lo, hi, "min_scale", rounds)
    else:
        return _Outcome(None, P[zero], None, rounds)
    for _ in range(_MAX_ROUNDS):
        lo, hi = _bracket(P, anchor)
        if hi.scale - lo.scale <= precision * lo.scale:
            break
        pts = _inner_points(lo.scale, hi.scale, width)
        if not pts:  # pragma: no cover - impossible for lo < hi
            break
        yield from ask(pts)
    lo, hi = _bracket(P, anchor)
    limit = {INVALID: "invalid", ERROR: "error"}.get(hi.status)
    return _Outcome(lo, hi, limit, rounds)


# ------------------------------------------------------------------ results


@dataclass
class MarginResult:
    """The margin of one search: ``keys`` (the sources scaled together), the verified
    feasible ``lo`` probe (None when not feasible even at scale 0), the ``hi`` probe just
    above (None when the search reached ``max_scale``), ``limit`` (None, "max_scale",
    "min_scale", "invalid", "error"), every probe made (``probes``, increasing scale) and
    ``absent`` (the task has no bound in these sources: scaling changes nothing)."""

    keys: tuple[str, ...]
    precision: fmpq
    max_scale: fmpq
    lo: Probe | None
    hi: Probe | None
    limit: str | None
    probes: tuple[Probe, ...]
    rounds: int
    absent: bool = False
    scan: tuple[Probe, ...] = ()

    @property
    def scale(self) -> fmpq | None:
        return None if self.lo is None else self.lo.scale

    @property
    def monotone_in_probes(self) -> bool:
        """Every probe below ``scale`` was feasible and every probe above ``scale_above``
        was not (what a monotone class would give; not a proof of monotonicity)."""
        return _consistent(self.probes, self.lo, self.hi)

    @property
    def monotone_in_scan(self) -> bool | None:
        """The same check on the scan (None when no scan was made)."""
        return _consistent(self.scan, self.lo, self.hi) if self.scan else None

    def as_dict(self) -> dict:
        lo, hi = self.lo, self.hi
        return {
            "sources": list(self.keys),
            "absent": self.absent,
            "scale": None if lo is None else exact_text(lo.scale),
            "scale_float": None if lo is None else float(lo.scale),
            "class_at": None if lo is None else lo.path_class,
            "scale_above": None if hi is None else exact_text(hi.scale),
            "class_above": None if hi is None else hi.path_class,
            "status_above": None if hi is None else hi.status,
            "reason_above": None if hi is None else hi.reason,
            "first_failure": None if hi is None else hi.first_blocking,
            "limit": self.limit,
            "precision": exact_text(self.precision),
            "max_scale": exact_text(self.max_scale),
            "monotone_in_probes": self.monotone_in_probes,
            "monotone_in_scan": self.monotone_in_scan,
            "rounds": self.rounds,
            "probes": [p.as_dict() for p in self.probes],
            "scan": [p.as_dict() for p in self.scan],
        }


def _consistent(probes, lo, hi) -> bool:
    for p in probes:
        if lo is not None and p.scale < lo.scale and not p.feasible:
            return False
        if hi is not None and p.scale > hi.scale and p.feasible:
            return False
    return True


@dataclass
class MarginReport:
    """:func:`margin`'s result: ``joint`` (all sources together), ``per_source`` (source
    key -> :class:`MarginResult`, empty unless asked), ``given`` (the probe at scale 1,
    i.e. the task as given), wall ``seconds``, the number of ``verifications`` and how it
    ``ran``."""

    task_name: str
    source: str | None
    joint: MarginResult
    per_source: dict = field(default_factory=dict)
    given: Probe | None = None
    seconds: float = 0.0
    verifications: int = 0
    rounds: int = 0
    ran: str = ""

    @property
    def exit_code(self) -> int:
        """What ``pathval verify`` gives the task as given: 0 feasible, 1 not, 2 bad input
        (the evaluation raised a bad-input error), 3 internal failure."""
        g = self.given
        if g is None:
            return EXIT_NOT_FEASIBLE
        return g.exit_code if g.exit_code is not None else EXIT_BAD_INPUT

    def as_dict(self) -> dict:
        d = {"task": self.task_name, "source": self.source}
        d.update(self.joint.as_dict())
        d["per_source"] = {k: r.as_dict() for k, r in self.per_source.items()}
        d["class_given"] = None if self.given is None else self.given.path_class
        d["verifications"] = self.verifications
        d["seconds"] = self.seconds
        d["runner"] = self.ran
        d["exit_code"] = self.exit_code
        return d

    def summary(self) -> str:
        lines = [f"task: {self.task_name}" + (f" ({self.source})" if self.source else "")]
        j = self.joint
        what = ", ".join(SOURCE_NAMES[k] for k in j.keys) or "no source"
        lines.append(f"margin of {what} scaled together (relative precision "
                     f"{_num(j.precision)}):")
        lines.extend("  " + x for x in _result_lines(j))
        if self.per_source:
            lines.append("per source (the others at their bounds):")
            w = max(len(SOURCE_NAMES[k]) for k in self.per_source)
            for k, r in self.per_source.items():
                lines.append(f"  {SOURCE_NAMES[k]:<{w}}  {_short_line(r)}")
        lines.append(f"{self.verifications} certified verifications in {self.rounds} "
                     f"rounds, {self.seconds:.2f} s, {self.ran}")
        return "\n".join(lines)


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


def _num(q) -> str:
    s = exact_text(q)
    return s if len(s) <= 14 else f"~{float(q):.8g}"


def _result_lines(r: MarginResult) -> list[str]:
    if r.absent:
        return ["the task has no bound in these sources: scaling changes nothing"
                + (f" (the path is {r.lo.path_class} at every scale)" if r.lo else "")]
    if r.lo is None:
        hi = r.hi
        return [f"not feasible even without uncertainty (scale 0): {hi.path_class or hi.status}"
                + _failure_text(hi)]
    out = [f"s = {_num(r.scale)}: {r.lo.path_class} (verified feasible)"]
    hi = r.hi
    if hi is None:
        out.append(f"every probe up to the limit --max-scale {_num(r.max_scale)} was feasible")
    elif hi.status == INVALID:
        out.append(f"at {_num(hi.scale)} the scaled task is not valid: {hi.reason}")
    elif hi.status == ERROR:
        out.append(f"at {_num(hi.scale)} the evaluation failed: {hi.reason}")
    else:
        out.append(f"at {_num(hi.scale)}: {hi.path_class} (verified not feasible)"
                   + _failure_text(hi))
    if r.limit == "min_scale":
        out.append(f"(every probe down to {_num(MIN_SCALE)} failed; the search stopped there)")
    if r.hi is not None:
        out.append("guarantee: feasible at s and not at the scale above, both verified; "
                   "scales in between were not probed")
    mono = r.monotone_in_probes
    out.append("probes: " + ", ".join(f"{_num(p.scale)} {p.path_class or p.status}"
                                      for p in r.probes))
    out.append("the probes are consistent with a monotone class" if mono else
               "NOT monotone: some probe below s failed or some probe above was feasible; "
               "s is the first failure above the anchor, the conservative choice")
    if r.scan:
        ms = r.monotone_in_scan
        out.append(f"scan of {len(r.scan)} scales: " + (
            "consistent with a monotone class" if ms else
            "NOT monotone (see the plot / the JSON scan)"))
    return out


def _failure_text(p: Probe) -> str:
    b = p.first_blocking
    if not b:
        return ""
    conf = ", ".join(_num(Q(x)) for x in b["configuration_exact"])
    why = "; ".join(b["reasons"]) or b["class"]
    return f"; first blocking sample #{b['index']} at ({conf}): {b['class']}: {why}"


def _short_line(r: MarginResult) -> str:
    if r.absent:
        return "absent (all its bounds are zero)"
    if r.lo is None:
        return f"no feasible scale (at 0: {r.hi.path_class or r.hi.status})"
    above = ("reached --max-scale" if r.hi is None else
             f"at {_num(r.hi.scale)}: {r.hi.path_class or r.hi.status}")
    flag = "" if r.monotone_in_probes else " (probes NOT monotone)"
    return f"s = {_num(r.scale)} ({r.lo.path_class}); {above}{flag}"


# ------------------------------------------------------------------ driver


def _effective(task, keys: tuple[str, ...], scale: fmpq) -> tuple:
    """A cache key: the factor of every source that the task has (1 for the others)."""
    present = [k for k in SOURCES + (FRICTION,) if has_source(task, k)]
    return tuple((k, scale if k in keys else fmpq(1)) for k in present)


def _run_rounds(task, searches: dict, runner, cache: dict, progress, counter: list):
    """Drive the search generators together: each round, the scales every active search
    asks for go to ``runner`` in one batch (duplicates probed once). Returns the outcome
    and the set of scales asked, per search."""
    results, asks = {}, {}
    asked = {name: set() for name in searches}
    for name, (keys, gen) in searches.items():
        try:
            asks[name] = next(gen)
        except StopIteration as stop:
            results[name] = stop.value
    while asks:
        todo, seen = [], set()
        for name, scales in asks.items():
            keys = searches[name][0]
            asked[name].update(scales)
            for s in scales:
                ck = _effective(task, keys, s)
                if ck not in cache and ck not in seen:
                    seen.add(ck)
                    todo.append((ck, (task, keys, s)))
        if todo:
            got = runner.map(_probe, [item for _, item in todo])
            for (ck, _), p in zip(todo, got):
                cache[ck] = p
            counter[0] += len(todo)
            counter[1] += 1
            if progress is not None:
                progress(counter[0], counter[1])
        nxt = {}
        for name, scales in asks.items():
            keys, gen = searches[name]
            reply = [dataclasses.replace(cache[_effective(task, keys, s)], scale=s)
                     for s in scales]
            try:
                nxt[name] = gen.send(reply)
            except StopIteration as stop:
                results[name] = stop.value
        asks = nxt
    return results, asked


def check_margin_options(precision, max_scale, probes_per_round: int = 1) -> tuple[fmpq, fmpq]:
    """The exact precision and maximum scale, or :class:`MarginError` (one line) when
    ``precision`` is not in (0, 1), ``max_scale`` < 1 or ``probes_per_round`` < 1."""
    if probes_per_round < 1:
        raise MarginError(f"--probes-per-round: expected at least 1, got {probes_per_round}")
    try:
        p, m = Q(precision), Q(max_scale)
    except InvalidNumberError as e:
        raise MarginError(f"--precision/--max-scale: {e}") from None
    if not 0 < p < 1:
        raise MarginError(f"--precision: expected a relative precision strictly between 0 "
                          f"and 1 (e.g. 0.01), got {p}")
    if m < 1:
        raise MarginError(f"--max-scale: expected a scale >= 1, got {m}")
    return p, m


def margin(task, *, precision=DEFAULT_PRECISION, max_scale=DEFAULT_MAX_SCALE,
           friction: bool = False, per_source: bool = False, runner=None,
           probes_per_round: int = DEFAULT_PROBES_PER_ROUND, scan_points: int = 0,
           progress: Callable[[int, int], None] | None = None) -> MarginReport:
    """The tolerance margin of ``task`` (see the module docstring for the search and its
    guarantee). ``precision``: relative, exact (default 1/100); ``max_scale``: the largest
    scale tried (default 100); ``friction``: scale the friction interval's width too;
    ``per_source``: also the margin of each source alone; ``runner``: from
    :func:`pathval.parallel.open_runner` (default: serial in this process; the result does
    not depend on it); ``probes_per_round``: the k of the k-section (>= 1);
    ``scan_points``: also verify that many evenly spaced scales from 0 to twice the scale
    above (for the plot and a monotonicity check); ``progress(verifications, rounds)``."""
    p, m = check_margin_options(precision, max_scale, probes_per_round)
    runner = runner or SerialRunner()
    t0 = time.perf_counter()
    cache: dict = {}
    counter = [0, 0]
    wanted = SOURCES + ((FRICTION,) if friction else ())
    joint_keys = tuple(k for k in wanted if has_source(task, k))
    plan = {"joint": joint_keys}
    if per_source:
        for k in wanted:
            plan[k] = (k,) if has_source(task, k) else ()
    active = [n for n, keys in plan.items() if keys]
    width = probes_per_round
    searches = {n: (plan[n], _search(p, m, width)) for n in active}
    # the task as given (every factor 1) is a probe of every search; absent ones need it too
    outcomes, asked = _run_rounds(task, searches, runner, cache, progress, counter)
    if (ck := _effective(task, (), fmpq(1))) not in cache:
        cache[ck] = runner.map(_probe, [(task, (), fmpq(1))])[0]
        counter[0] += 1
        counter[1] += 1
    given = cache[ck]

    def result(name) -> MarginResult:
        keys = plan[name]
        if not keys:
            return MarginResult(keys, p, m, given if given.feasible else None,
                                None if given.feasible else given, "absent",
                                (given,), 0, absent=True)
        o = outcomes[name]
        probes = sorted((dataclasses.replace(cache[_effective(task, keys, s)], scale=s)
                         for s in asked[name]), key=lambda q: q.scale)
        return MarginResult(keys, p, m, o.lo, o.hi, o.limit, tuple(probes), o.rounds)

    joint = result("joint")
    per = {k: result(k) for k in plan if k != "joint"}
    if scan_points > 0 and joint_keys:
        top = m if joint.hi is None else min(m, 2 * joint.hi.scale)
        joint.scan = scan(task, joint_keys, top, scan_points, runner, cache, counter)
    return MarginReport(task.name, task.source, joint, per, given,
                        time.perf_counter() - t0, counter[0], counter[1], runner.describe())


def scan(task, keys: Sequence[str], top: fmpq, points: int, runner, cache=None,
         counter=None) -> tuple[Probe, ...]:
    """Verify the task with ``keys`` scaled by ``points`` short decimals evenly spread over
    ``[0, top]`` (both ends included); the probes in increasing scale."""
    cache = {} if cache is None else cache
    counter = [0, 0] if counter is None else counter
    top = Q(top)
    n = max(2, points)
    step = top / (n - 1)
    scales = sorted({fmpq(0), top} | {
        shortest_decimal_between(step * i - step / 8, step * i + step / 8) for i in range(1, n - 1)})
    todo = [s for s in scales if _effective(task, tuple(keys), s) not in cache]
    if todo:
        got = runner.map(_probe, [(task, tuple(keys), s) for s in todo])
        for s, pr in zip(todo, got):
            cache[_effective(task, tuple(keys), s)] = pr
        counter[0] += len(todo)
        counter[1] += 1
    return tuple(dataclasses.replace(cache[_effective(task, tuple(keys), s)], scale=s)
                 for s in scales)


# ------------------------------------------------------------------ writing the scaled task

WRITE_SUFFIXES = (".toml", ".json")


def check_write_target(target, task_path) -> None:
    """Refuse (:class:`MarginError`) a ``--write-scaled`` path that is the task file (also
    through a link), a directory, in a missing directory, or without a .toml/.json
    suffix. Checked before any work is done."""
    check_output_target(target, task_path, "--write-scaled", MarginError)


def check_output_target(target, task_path, option: str, error=InputError) -> None:
    """Refuse (``error``, one line naming ``option``) an output path that is the task file
    (also through a link), a directory, in a missing directory, or without a .toml/.json
    suffix: the one check of every command that writes a task file."""
    t = Path(target)
    if task_path is not None:
        same = False
        try:
            same = t.exists() and os.path.samefile(t, task_path)
        except OSError:
            same = False
        if same or os.path.realpath(t) == os.path.realpath(task_path):
            raise error(f"{option}: refusing to overwrite the task file "
                        f"{str(task_path)!r}; name a new file")
    if t.suffix.lower() not in WRITE_SUFFIXES:
        raise error(f"{option}: expected a file name ending in .toml or .json, "
                    f"got {str(target)!r}")
    parent = t.parent if str(t.parent) else Path(".")
    if not parent.is_dir():
        raise error(f"{option}: directory {str(parent)!r} does not exist")
    if t.is_dir():
        raise error(f"{option}: {str(target)!r} is a directory")


def decimal_strings(d, key=None):
    """``task_to_dict``'s exact number strings rewritten as decimals where they have a finite
    expansion (``"231/5000"`` -> ``"0.0462"``); names and the test's name
    (``method.corrective``) are left alone."""
    if isinstance(d, dict):
        return {k: (v if k in ("name", "corrective") else decimal_strings(v, k)) for k, v in d.items()}
    if isinstance(d, list):
        return [decimal_strings(v, key) for v in d]
    if isinstance(d, str):
        return exact_text(Q(d))
    return d


def write_scaled_task(task, keys: Iterable[str], scale, target) -> "object":
    """Write ``task`` with the sources ``keys`` scaled by ``scale`` to ``target`` (TOML or
    JSON by its suffix; every number an exact string) and return the scaled task. The file
    is read back and compared with the scaled task; a difference raises
    :class:`~pathval.errors.CertificationError` (a defect, never expected)."""
    keys = tuple(keys)
    scaled = scale_task(task, {k: scale for k in keys})
    data = decimal_strings(task_to_dict(scaled))
    target = Path(target)
    note = (f"written by pathval margin --write-scaled: the task {json.dumps(task.name)} with "
            f"the bounds of {', '.join(keys) or 'no source'} scaled by {exact_text(scale)}")
    if target.suffix.lower() == ".json":
        text = json.dumps(data, indent=1) + "\n"
    else:
        text = f"# {note}\n" + tomli_w.dumps(data)
    target.write_text(text, encoding="utf-8")
    back = load_task(target)
    if back != scaled:
        raise CertificationError(f"--write-scaled: {str(target)!r} does not read back as the "
                                 "scaled task (a defect of pathval)")
    return scaled
