"""The margin search of one set of sources, as a generator (:func:`search_scales`): probe
1 and 0, bracket by doubling or halving, then k-section (see :mod:`pathval.margin`).
"""

from __future__ import annotations

from dataclasses import dataclass

from flint import fmpq

from .probes import ERROR, INVALID, Probe, inner_points

__all__ = ["DEFAULT_PRECISION", "DEFAULT_MAX_SCALE", "DEFAULT_PROBES_PER_ROUND", "MIN_SCALE",
           "Outcome", "search_scales"]

DEFAULT_PRECISION = fmpq(1, 100)
DEFAULT_MAX_SCALE = fmpq(100)
DEFAULT_PROBES_PER_ROUND = 2
#: The downward search (task infeasible as given) stops at this scale.
MIN_SCALE = fmpq(1, 1024)
_MAX_ROUNDS = 200


@dataclass
class Outcome:
    """What one search found: the bracket (lo, hi), why it stopped (``limit``), its rounds."""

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


def search_scales(precision: fmpq, max_scale: fmpq, width: int, min_scale: fmpq = MIN_SCALE):
    """The search of the module docstring as a generator: it yields a list of scales to
    probe and is sent the list of :class:`Probe` for them; it returns an :class:`Outcome`."""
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
            return Outcome(lo, None, "max_scale", rounds)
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
            return Outcome(lo, hi, "min_scale", rounds)
    else:
        return Outcome(None, P[zero], None, rounds)
    for _ in range(_MAX_ROUNDS):
        lo, hi = _bracket(P, anchor)
        if hi.scale - lo.scale <= precision * lo.scale:
            break
        pts = inner_points(lo.scale, hi.scale, width)
        if not pts:  # pragma: no cover - impossible for lo < hi
            break
        yield from ask(pts)
    lo, hi = _bracket(P, anchor)
    limit = {INVALID: "invalid", ERROR: "error"}.get(hi.status)
    return Outcome(lo, hi, limit, rounds)
