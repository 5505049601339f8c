"""The task the method analyses on a piece of the tube: the tube's box as the pose error.

The contact identification, the collision status and the motion analysis of
:mod:`pathval.contacts` and :mod:`pathval.motion` hold for every realization of a task's
uncertainty around a measured configuration: actual pose ``c ∘ ε = (c_xy + R(c_θ) ε_xy,
c_θ + ε_θ)`` with the body-frame error ε in the composed gripper/grasp box.
:func:`effective` turns a box ``E`` of body-frame deviations over a piece of path into such
a task: with ``m`` the box's centre (rounded) and ``w`` its half-widths, the piece is
shifted by ``(R(θ) m_xy, m_θ)`` at each end and the half-widths become the gripper error
(grasp error zero), the shapes, placements, friction and sensor of the task unchanged.
Then every actual configuration ``(p(s) + R(θ(s)) δ_xy, θ(s) + δ_θ)`` (δ ∈ E, s on the
piece) is a realization of the effective task at the shifted piece, so whatever the
method proves there holds for it.

Guarantee (:func:`effective`): for every s in [0, 1] and δ ∈ E, with ``c(s) = (1 − s)·c_a
+ s·c_b``, that configuration equals ``c(s) ∘ ε`` for an ε within the effective task's
gripper bound: ``ε = R(−m_θ)(e + R(−θ(s)) r(s))`` with ``e = δ − m`` and ``r(s)`` the
error of the rounded, interpolated offset (``|r| <= ρ``: the rounding, plus ``|m| Δ²/8``
when the piece turns by Δ), so ``|ε_x| <= w_x + ρ + |m_θ| (w_y + ρ)`` and ``|ε_y| <=
|m_θ| (w_x + ρ) + w_y + ρ``, ``|ε_θ| <= w_θ`` (``proofs/tube_velocity.py``).

May use: :mod:`exactgeo`, :mod:`pathval.task`.
"""

from __future__ import annotations

import dataclasses
import math

from flint import fmpq

from exactgeo import Interval, Q
from exactgeo.intervals import cos_interval, sin_interval

from ..task.model import PoseBound

__all__ = ["round_up", "effective", "zero_error_task", "world_box_of_body", "rotate_box",
           "rotate_point"]

_CACHE: dict = {}


def round_up(x: fmpq, bits: int = 5) -> fmpq:
    """The smallest dyadic ``>= x`` with ``bits`` significant bits (x >= 0): keeps the
    effective tasks few and their numbers short (at most 2^(1-bits) wider)."""
    x = Q(x)
    if x <= 0:
        return fmpq(0)
    e = math.floor(math.log2(float(x))) - bits + 1
    unit = fmpq(2) ** e if e >= 0 else fmpq(1, 2 ** (-e))
    k = math.ceil(x / unit)
    r = unit * k
    while r < x:
        r += unit
    return r


def _round_near(x: fmpq, unit: fmpq) -> fmpq:
    return unit * math.floor(Q(x) / unit + fmpq(1, 2)) if unit > 0 else Q(x)


def _trig_max(lo: float, hi: float) -> tuple[fmpq, fmpq]:
    """Upper bounds of ``|cos|`` and ``|sin|`` over ``[lo, hi]`` (radians), rational."""
    eps = 1e-9
    a, b = lo - eps, hi + eps

    def contains(offset):  # a point offset + kπ in [a, b]?
        k = math.ceil((a - offset) / math.pi)
        return offset + k * math.pi <= b

    c = 1.0 if contains(0.0) else max(abs(math.cos(a)), abs(math.cos(b)))
    s = 1.0 if contains(math.pi / 2) else max(abs(math.sin(a)), abs(math.sin(b)))
    return (min(Q(1), Q(repr(min(1.0, c + 1e-9)))), min(Q(1), Q(repr(min(1.0, s + 1e-9)))))


def effective(task, box, qa, qb=None):
    """``(task_E, c_a, c_b)``: the effective task of the body-frame deviation box ``box``
    (3 Intervals) over the piece from nominal ``qa`` to ``qb`` (None: a point), with the
    shifted piece ends (module docstring). The tasks are cached by their half-widths."""
    qb = qa if qb is None else qb
    w = [(iv.hi - iv.lo) / 2 for iv in box]
    m = [(iv.hi + iv.lo) / 2 for iv in box]
    mr, wr = [], []
    for mi, wi in zip(m, w):
        unit = round_up(wi, 5) / 64 if wi > 0 else fmpq(0)
        mm = _round_near(mi, unit) if unit > 0 else mi
        mr.append(mm)
        wr.append(wi + abs(mi - mm))
    ta, tb = Q(qa[2]), Q(qb[2])
    # the world offsets R(θ_a) m, R(θ_b) m, rounded to rationals (error rho)
    ends, rho = [], fmpq(0)
    for th in (ta, tb):
        M, err = rotate_point((mr[0], mr[1]), th, unit_of=max(wr[0], wr[1]))
        ends.append(M)
        rho = max(rho, err)
    if ta != tb:  # the chord of the turning offset: |R(θ(s)) m − M(s)| <= |m| Δ² / 8
        d = tb - ta
        rho += (abs(mr[0]) + abs(mr[1])) * d * d / 8
    ca = (Q(qa[0]) + ends[0][0], Q(qa[1]) + ends[0][1], ta + mr[2])
    cb = (Q(qb[0]) + ends[1][0], Q(qb[1]) + ends[1][1], tb + mr[2])
    sm = min(abs(mr[2]), Q(1))  # |sin m_θ| <= |m_θ|
    hx = round_up(wr[0] + rho + sm * (wr[1] + rho))
    hy = round_up(sm * (wr[0] + rho) + wr[1] + rho)
    ht = round_up(wr[2])
    return _task_with(task, hx, hy, ht), ca, cb


def rotate_point(p, theta, unit_of=None) -> tuple[tuple, fmpq]:
    """``(M, err)``: a rational point M within Euclidean distance ``err`` of ``R(θ)·p``
    (θ rational, radians; exact and ``err = 0`` when θ = 0). ``unit_of``: a length whose
    2^-20 is fine enough a grid for M (keeps the numbers short); default exact midpoints."""
    x, y = Q(p[0]), Q(p[1])
    theta = Q(theta)
    if theta == 0 or (x == 0 and y == 0):
        return (x, y), fmpq(0)
    c, s = cos_interval(Interval(theta)), sin_interval(Interval(theta))
    X = Interval(x) * c - Interval(y) * s
    Y = Interval(x) * s + Interval(y) * c
    out, err = [], fmpq(0)
    for iv in (X, Y):
        mid = (iv.lo + iv.hi) / 2
        if unit_of is not None and unit_of > 0:
            mid = _round_near(mid, round_up(unit_of) / 2**20)
        out.append(mid)
        err += max(iv.hi - mid, mid - iv.lo)
    return tuple(out), err


def rotate_box(box, theta_lo, theta_hi=None) -> tuple:
    """A box containing ``(R(θ)·(x, y), t)`` for every ``(x, y, t)`` in ``box`` and every
    θ in ``[theta_lo, theta_hi]`` (default the one angle): body-frame deviations to world
    (and, with ``-θ``, world velocities to body). Exact (the identity) at θ = 0."""
    lo = Q(theta_lo)
    hi = lo if theta_hi is None else Q(theta_hi)
    if lo > hi:
        lo, hi = hi, lo
    if lo == 0 and hi == 0:
        return tuple(box)
    th = Interval(lo, hi)
    c, s = cos_interval(th), sin_interval(th)
    x, y, t = box
    return (x * c - y * s, x * s + y * c, t)


def _task_with(task, hx, hy, ht):
    key = (id(task), hx, hy, ht)
    hit = _CACHE.get(key)
    if hit is not None and hit[0] is task:
        return hit[1]
    u = task.uncertainty
    eff = dataclasses.replace(task, uncertainty=dataclasses.replace(
        u, gripper=PoseBound(hx, hy, ht), object_in_gripper=PoseBound.zero()))
    if len(_CACHE) > 256:
        _CACHE.clear()
    _CACHE[key] = (task, eff)
    return eff


def zero_error_task(task):
    """The task of the zero-error realization: no pose, placement or shape error and the
    friction coefficient at the middle of its interval (as in
    :meth:`pathval.simulation.realization.Realization.zero`)."""
    c = task.control
    mid = (c.mu_lo + c.mu_hi) / 2
    obs = tuple(dataclasses.replace(o, tolerance=fmpq(0), placement=PoseBound.zero())
                for o in task.obstacles)
    return dataclasses.replace(
        task, object=dataclasses.replace(task.object, tolerance=fmpq(0)), obstacles=obs,
        uncertainty=dataclasses.replace(task.uncertainty, gripper=PoseBound.zero(),
                                        object_in_gripper=PoseBound.zero()),
        control=dataclasses.replace(c, mu_lo=mid, mu_hi=mid))


def world_box_of_body(bound, theta, theta_hi=None) -> tuple:
    """A world-frame deviation box containing ``R(θ)·ε`` for every body-frame error ε
    within ``bound = (X, Y, Θ)`` at every nominal angle θ in ``[theta, theta_hi]``
    (default: the one angle ``theta``; exact rational bounds)."""
    X, Y, T = (Q(b) for b in bound)
    hi = theta if theta_hi is None else theta_hi
    C, S = _trig_max(float(theta), float(hi))
    wx, wy = C * X + S * Y, S * X + C * Y
    return (Interval(-wx, wx), Interval(-wy, wy), Interval(-T, T))
