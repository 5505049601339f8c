"""The driver of the margin searches (:func:`margin`): every search of one round probed in
one batch on the runner, each scale once (a cache); :func:`scan` verifies a grid.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable, Sequence

from exactgeo import Q
from exactgeo.errors import InvalidNumberError
from flint import fmpq

from ..parallel import SerialRunner
from .probes import Probe, probe, shortest_decimal_between
from .results import MarginReport, MarginResult
from .scaling import FRICTION, SOURCES, MarginError, has_source
from .search import DEFAULT_MAX_SCALE, DEFAULT_PRECISION, DEFAULT_PROBES_PER_ROUND, search_scales

__all__ = ["check_margin_options", "margin", "scan"]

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
            got = runner.map(probe, [item for _, item in todo])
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
    searches = {n: (plan[n], search_scales(p, m, width)) for n in active}
    # the task as given (every factor 1) is a probe of every search; absent ones need it too
    outcomes, asked = _run_rounds(task, searches, runner, cache, progress, counter)
    if (ck := _effective(task, (), fmpq(1))) not in cache:
        cache[ck] = runner.map(probe, [(task, (), fmpq(1))])[0]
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
        got = runner.map(probe, [(task, tuple(keys), s) for s in todo])
        for s, pr in zip(todo, got):
            cache[_effective(task, tuple(keys), s)] = pr
        counter[0] += len(todo)
        counter[1] += 1
    return tuple(dataclasses.replace(cache[_effective(task, tuple(keys), s)], scale=s)
                 for s in scales)
