"""One probe of the margin search: the task scaled by one factor, verified
(:func:`probe`), and the choice of the scales to probe (short decimals).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from exactgeo import Q
from flint import fmpq

from ..errors import TaskError
from ..evaluation.run import evaluate_path
from ..interface.exits import EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_NOT_FEASIBLE, EXIT_OK
from ..interface.failures import BAD_INPUT_ERRORS
from ..report.path_report import exact_text
from .scaling import scale_task

__all__ = ["FEASIBLE", "INFEASIBLE", "INVALID", "ERROR", "Probe", "blocking_dict", "probe", "shortest_decimal_between",
           "inner_points"]

FEASIBLE, INFEASIBLE, INVALID, ERROR = "feasible", "infeasible", "invalid", "error"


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


def blocking_dict(r) -> dict:
    return {"index": r.index, "class": r.cls,
            "configuration": [float(x) for x in r.configuration],
            "configuration_exact": [str(x) for x in r.configuration],
            "reasons": list(r.reasons)}


def probe(item) -> Probe:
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
                 blocking_dict(block[0]) if block else None,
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


def inner_points(lo: fmpq, hi: fmpq, width: int) -> list[fmpq]:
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
