"""The stage machinery every filtered predicate shares.

The switches that disable a stage (for tests: one suite with and without each filter),
the :class:`StageCounts` instrumentation, the checks that the process computes in IEEE
binary64 with round-to-nearest and gradual underflow (else the float stages are skipped),
and the two later stages -- arb balls at :data:`~.constants.BALL_PRECISION_BITS` bits,
then exact ``fmpq`` -- with the batch driver that runs a float stage over whole arrays
and hands only its undecided rows on.
"""

from __future__ import annotations

import contextlib
import contextvars

import numpy as np
from flint import arb, ctx, fmpq

from .constants import BALL_PRECISION_BITS
from ..errors import ExactGeoError, FilterRangeError, InvalidNumberError
from ..signs import Sign
from .parsing import _Arg, _common_n, _nonfloat_rows

__all__ = [
    "StageCounts",
    "float_filter_disabled",
    "adaptive_stage_disabled",
    "ball_filter_disabled",
]

# ----------------------------------------------------------------------------- switches

_FLOAT_ON: contextvars.ContextVar[bool] = contextvars.ContextVar("exactgeo_float_filter", default=True)
_ADAPT_ON: contextvars.ContextVar[bool] = contextvars.ContextVar("exactgeo_adaptive_stage", default=True)
_BALL_ON: contextvars.ContextVar[bool] = contextvars.ContextVar("exactgeo_ball_filter", default=True)


@contextlib.contextmanager
def float_filter_disabled():
    """Within the block, the predicates skip their float stages: the float filter and
    the adaptive (expansion) stage; ball and exact decide.

    Used by tests to run one suite with and without the filter; results are identical
    (every stage is exact), only :class:`StageCounts` change.
    """
    token = _FLOAT_ON.set(False)
    try:
        yield
    finally:
        _FLOAT_ON.reset(token)


@contextlib.contextmanager
def adaptive_stage_disabled():
    """Within the block, orient2d skips its adaptive (expansion) stage only."""
    token = _ADAPT_ON.set(False)
    try:
        yield
    finally:
        _ADAPT_ON.reset(token)


@contextlib.contextmanager
def ball_filter_disabled():
    """Within the block, the predicates skip their arb ball stage."""
    token = _BALL_ON.set(False)
    try:
        yield
    finally:
        _BALL_ON.reset(token)


class StageCounts:
    """How many answers each stage gave; pass one as ``stats=`` to accumulate.

    Attributes ``float`` (float filter), ``adaptive`` (orient2d's expansion stage),
    ``ball``, ``exact`` (ints). ``reset()`` zeroes them, ``as_dict()`` returns
    ``{"float": ..., "adaptive": ..., "ball": ..., "exact": ...}``, ``total`` is their
    sum (the number of answers given).
    """

    __slots__ = ("float", "adaptive", "ball", "exact")

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.float = 0
        self.adaptive = 0
        self.ball = 0
        self.exact = 0

    def as_dict(self) -> dict:
        return {"float": self.float, "adaptive": self.adaptive, "ball": self.ball, "exact": self.exact}

    @property
    def total(self) -> int:
        return self.float + self.adaptive + self.ball + self.exact

    def __repr__(self) -> str:
        return (
            f"StageCounts(float={self.float}, adaptive={self.adaptive}, ball={self.ball}, "
            f"exact={self.exact})"
        )


def _check_stats(stats, fname):
    if stats is not None and not isinstance(stats, StageCounts):
        raise ExactGeoError(f"{fname}: stats must be a StageCounts or None, got {type(stats).__name__}")


# ----------------------------------------------------------------------------- environment

_P_TINY = 2.0**-1073
_P_HALF = 0.5
_P_ONE = 1.0
_P_3U2 = 3.0 * 2.0**-54
_P_U2 = 2.0**-54
_P_1ULP = 1.0 + 2.0**-52
_P_M1ULP = -_P_1ULP
_NP_PROBE_A = np.array([2.0**-1073, 1.0, -1.0, 1.0])
_NP_PROBE_B = np.array([0.5, 3.0 * 2.0**-54, -3.0 * 2.0**-54, 2.0**-54])
_NP_EXPECT_MUL0 = 2.0**-1074


def _python_env_ok() -> bool:
    """Python floats: gradual underflow (no FTZ/DAZ) and round-to-nearest-even."""
    return (
        _P_TINY * _P_HALF == _NP_EXPECT_MUL0
        and _P_ONE + _P_3U2 == _P_1ULP
        and -_P_ONE - _P_3U2 == _P_M1ULP
        and _P_ONE + _P_U2 == _P_ONE
    )


def _numpy_env_ok() -> bool:
    """The same checks through numpy's vectorised loops."""
    m = _NP_PROBE_A * _NP_PROBE_B
    s = _NP_PROBE_A + _NP_PROBE_B
    return bool(
        m[0] == _NP_EXPECT_MUL0 and s[1] == _P_1ULP and s[2] == -_P_1ULP and s[3] == _P_ONE
    )


# ----------------------------------------------------------------------------- helpers

def _to_fmpq(v) -> fmpq:
    if type(v) is float:
        a, b = v.as_integer_ratio()
        return fmpq(a, b)
    return v


def _arb_sign(v: arb):
    """The sign of an arb ball when certain: +1, -1, 0 (exact zero ball), else None."""
    if v > 0:
        return 1
    if v < 0:
        return -1
    if v.is_zero():
        return 0
    return None


def _exact_sign(v: fmpq) -> int:
    return 1 if v > 0 else (-1 if v < 0 else 0)


def _later_stages(idx, out, stats, ball_fn, exact_fn, *args: _Arg):
    """Run the ball then the exact stage on result rows ``idx`` (writes ``out``)."""
    if len(idx) == 0:
        return
    cols = [a.values(idx) for a in args]
    nball = nexact = 0
    use_ball = _BALL_ON.get()
    if use_ball:
        pending = []
        with ctx.workprec(BALL_PRECISION_BITS):
            for pos, vals in enumerate(zip(*cols)):
                s = ball_fn(*[arb(v) for t in vals for v in t])
                if s is None:
                    pending.append(pos)
                else:
                    out[idx[pos]] = s
                    nball += 1
    else:
        pending = range(len(idx))
    for pos in pending:
        vals = [_to_fmpq(v) for c in cols for v in c[pos]]
        out[idx[pos]] = exact_fn(*vals)
        nexact += 1
    if stats is not None:
        stats.ball += nball
        stats.exact += nexact


def _scalar_later(vals, stats, ball_fn, exact_fn) -> Sign:
    if _BALL_ON.get():
        with ctx.workprec(BALL_PRECISION_BITS):
            s = ball_fn(*[arb(v) for v in vals])
        if s is not None:
            if stats is not None:
                stats.ball += 1
            return Sign(s)
    if stats is not None:
        stats.exact += 1
    return Sign(exact_fn(*[_to_fmpq(v) for v in vals]))


def _all_float(vals) -> bool:
    return all(type(v) is float for v in vals)


def _require_floats(vals, fname, names):
    if not _python_env_ok():
        raise FilterRangeError(f"{fname}: the process is not in round-to-nearest with subnormals")
    for v, nm in zip(vals, names):
        if type(v) is not float:
            raise InvalidNumberError(
                f"{fname}: the float stage needs binary64 inputs; {nm} = {v} is not exactly a float"
            )


_NO_ROWS = np.empty(0, dtype=np.intp)


def _run_batch(fname, args, stats, float_batch, ball_fn, exact_fn):
    n = _common_n(fname, *args)
    out = np.zeros(n, dtype=np.int8)
    if n == 0:
        return out
    nonfloat = _nonfloat_rows(n, *args)
    if (
        _FLOAT_ON.get()
        and (nonfloat is None or not nonfloat.all())
        and _numpy_env_ok()
        and _python_env_ok()
    ):
        und, ad = float_batch(args, n, out)
        if nonfloat is not None:
            # rows with a non-binary64 entry ran on placeholders: their answers do not count
            und = np.union1d(und[~nonfloat[und]], np.flatnonzero(nonfloat))
            ad = ad[~nonfloat[ad]]
        if stats is not None:
            stats.adaptive += len(ad)
            stats.float += n - len(und) - len(ad)
    else:
        und = np.arange(n)
    _later_stages(und, out, stats, ball_fn, exact_fn, *args)
    return out
