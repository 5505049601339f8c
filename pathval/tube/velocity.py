"""Enclosures of the deviation velocity ``δ̇ = B⁻¹ w_R`` of the reachable tube.

Under the damping law ``B (v − v_c) = w_R`` (``docs/conventions.md``) the deviation
``δ = q_A − q_nom`` of the actual configuration from the nominal one moves with
``δ̇ = v − v_c = B⁻¹ w_R`` (both move with the command). Two enclosures:

* :func:`passive_box` — for *every* contact situation at once. A rigid contact with
  Coulomb friction does no positive work on the object (``f_n·(n·v_p) = 0`` by
  complementarity, ``f_t·(t·v_p) <= 0`` by the friction law), so ``w_R·v <= 0``; with
  ``w_R = B u`` and ``v = v_c + u`` this is ``|u + v_c/2|_B <= |v_c|_B / 2``: the actual
  velocity lies in the ball on the diameter from 0 to the command, in the damping metric
  ``|q|² = x² + y² + L²θ²`` (``proofs/tube_velocity.py``). Its bounding box is returned.
* :func:`contact_velocities` — one basic contact, over a box of realizations: the hull of
  ``B⁻¹ w_R`` over every contact mode (stick, slide ±, and 0 for break) not proven
  invalid by the mode rule of :mod:`pathval.contacts.mechanics`, each mode's reaction from
  the mechanics kernel (:mod:`pathval.contacts.reactions`). The exact one-contact solution
  of every realization is one of those modes, so its velocity lies in the hull.

Guarantee: every returned box encloses the deviation velocity of every realization it
covers (exact :class:`exactgeo.Interval` bounds, rounded outward). ``None`` where an
enclosure is unbounded (a divisor that may vanish near an ill-posed contact): the caller
then uses :func:`passive_box`.

May use: :mod:`exactgeo`, :mod:`pathval.contacts`, :mod:`pathval.motion`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from flint import fmpq, fmpq_mat

from exactgeo import Interval, Q
from exactgeo.floatintervals import TRUTH_FALSE, TRUTH_TRUE

from ..contacts.enclosures import contact_enclosures
from ..contacts.features import in_edge_code
from ..contacts.mechanics import BREAK, MODES, contact_forms, contact_wrenches, dot3, modes_and_labels
from ..motion.joint_modes import assignment_code, assignment_rows
from ..contacts.reactions import slide_forces, stick_forces, wrench
from ..contacts.scene import params_of

__all__ = ["sqrt_upper", "passive_box", "contact_velocities", "joint_velocities",
           "solve_linear", "ContactMotion", "box_hull", "box_meet", "ZERO_BOX"]


def sqrt_upper(x: fmpq) -> fmpq:
    """A rational ``r >= sqrt(x)`` (x >= 0), within a relative 1e-12 of it. Exact check."""
    x = Q(x)
    if x < 0:
        raise ValueError(f"sqrt of a negative number {x}")
    if x == 0:
        return fmpq(0)
    r = Q(repr(math.sqrt(float(x)) * (1 + 1e-12) + 1e-300))
    while r * r < x:
        r = r * 2
    return r


def passive_box(v, b, b_theta) -> tuple:
    """The bounding box of ``{u : |u + v/2|_B <= |v|_B / 2}`` (module docstring) for the
    command ``v = (v_x, v_y, ω)`` (exact), ``B = diag(b, b, b_θ)``. Certified."""
    vx, vy, w = (Q(c) for c in v)
    L2 = Q(b_theta) / Q(b)
    r = sqrt_upper((vx * vx + vy * vy + L2 * w * w) / 4)
    rt = sqrt_upper((vx * vx + vy * vy + L2 * w * w) / (4 * L2))
    return (Interval(-vx / 2 - r, -vx / 2 + r), Interval(-vy / 2 - r, -vy / 2 + r),
            Interval(-w / 2 - rt, -w / 2 + rt))


def box_hull(a, b):
    """The smallest box containing boxes ``a`` and ``b`` (either may be None)."""
    if a is None:
        return b
    if b is None:
        return a
    return tuple(x.hull(y) for x, y in zip(a, b))


def box_meet(a, b):
    """The intersection of two boxes, or None when it is empty."""
    out = []
    for x, y in zip(a, b):
        lo, hi = max(x.lo, y.lo), min(x.hi, y.hi)
        if lo > hi:
            return None
        out.append(Interval(lo, hi))
    return tuple(out)


#: The zero deviation velocity (no contact acts).
ZERO_BOX = _ZERO = (Interval(0), Interval(0), Interval(0))


def _mode_velocities(td, f, mu):
    """``[(code, (ux, uy, uθ))]`` arrays of B⁻¹w for stick (1), slide + (2), slide − (3)."""
    out = []
    fn, ft = stick_forces(f.P, f.Q, f.N[0], f.N[1], f.N[2], f.T[2], td.b, td.inv_L2)
    out.append((1, fn, ft))
    for code, sigma in ((2, 1), (3, -1)):
        fn, ft = slide_forces(f.n_c, f.a, f.beta, mu, sigma, td.b)
        out.append((code, fn, ft))
    res = []
    for code, fn, ft in out:
        w = wrench(fn, ft, f.N, f.T)
        res.append((code, (w[0] / td.b, w[1] / td.b, w[2] / td.bt)))
    return res


@dataclass(frozen=True)
class ContactMotion:
    """What :func:`contact_velocities` proves of one contact over a box: ``box`` encloses
    B⁻¹w_R over every mode other than break not proven invalid (None: none, or
    ``bounded`` False: an enclosure is unbounded), ``modes`` the codes not proven
    invalid (0 break, 1 stick, 2 slide +, 3 slide −), ``within``: the contact point is
    certainly inside its edge (it cannot slide off an end)."""

    box: tuple | None
    modes: frozenset
    within: bool
    bounded: bool = True


def contact_velocities(td, ch, smp, items):
    """For each item (``items``: (kind, f_obj, obs, g) int arrays, ``smp`` its sample
    index in ``ch``) at the root parameter box of its obstacle, a :class:`ContactMotion`.
    Certified (module docstring)."""
    smp = np.asarray(smp, dtype=np.int64)
    if smp.size == 0:
        return []
    roots = [td.tree_of[int(o)].bounds(1) for o in items[2]]
    G = contact_enclosures(td, ch.poses(smp), items, params_of(td.cls, roots), need="motion")
    f = contact_forms((G.dx, G.dy), (G.nux, G.nuy), ch.velocities(smp), td.b, td.bt, td.inv_L2)
    _label, _mode, _wp, V, _q = modes_and_labels(f, G.mu)
    per_mode = _mode_velocities(td, f, G.mu)
    within = in_edge_code(G.along, G.along_max) == TRUTH_TRUE
    out = []
    for k in range(smp.size):
        modes = {m for m in range(4) if V[m, k] != TRUTH_FALSE}
        box, bounded = None, True
        for code, u in per_mode:
            if code not in modes:
                continue
            iv = [comp.interval_at(k) for comp in u]
            if any(x is None for x in iv):
                bounded = False
                break
            box = box_hull(box, tuple(iv))
        out.append(ContactMotion(box if bounded else None, frozenset(modes), bool(within[k]),
                                 bounded))
    return out


def joint_velocities(td, ch, s, items):
    """For the basic contacts ``items`` (a list of (kind, f_obj, obs, g) tuples, 2 or 3 of
    them) of sample ``s`` acting together: ``(box, all_break)``, ``box`` enclosing
    B⁻¹w_R = v − v_c over every mode assignment other than "all break" the joint mode
    rule (:mod:`pathval.motion.joint_modes`) does not prove inconsistent among those in
    which every contact acts (None: none; one with a break moves as a smaller subset, which
    the caller encloses too), ``all_break`` False (kept for the signature: the single
    contacts' break modes tell the caller when u = 0 is possible); or None when some assignment's
    velocity is unbounded or not determined by its constraints. Each contact over its obstacle's root parameter box. Certified:
    every realization in which these contacts are all closed moves with one of the
    consistent assignments."""
    k = len(items)
    arr = tuple(np.array([it[i] for it in items], dtype=np.int64) for i in range(4))
    smp = np.full(k, s, dtype=np.int64)
    roots = [td.tree_of[int(o)].bounds(1) for o in arr[2]]
    G = contact_enclosures(td, ch.poses(smp), arr, params_of(td.cls, roots), need="motion")
    C = [contact_wrenches_of(G, i) for i in range(k)]
    v = tuple(x[s:s + 1] for x in ch.velocities(np.arange(ch.S)))
    mu = G.mu[0:1].hull(G.mu[k - 1:k]) if k > 1 else G.mu[0:1]
    box, all_break = None, False
    vc = [x.interval_at(0) for x in v]
    # an assignment in which some contact breaks moves as the smaller subset without it
    # (the caller encloses every subset), and "all break" is u = 0: only the assignments
    # where every contact acts are solved here
    for alpha in itertools.product([m for m in MODES if m != BREAK], repeat=k):
        code, fz, det, vdet = assignment_code(C, v, td.inv_L2, mu, alpha)
        if code[0] == TRUTH_FALSE:
            continue
        if fz[0]:
            box = box_hull(box, tuple(Interval(-c.hi, -c.lo) for c in vc))
            continue
        if det is None:
            return None
        u = _assignment_velocity(C, alpha, mu, v, td.inv_L2)
        if u is None:
            vel = [(x / det).interval_at(0) for x in vdet]
            if any(x is None for x in vel):
                return None
            u = tuple(Interval(a.lo - c.hi, a.hi - c.lo) for a, c in zip(vel, vc))
        box = box_hull(box, u)
    return box, all_break


def _assignment_velocity(C, alpha, mu, v, il2):
    """``u = Σ_j (M W)_j x_j`` with ``G x = −h`` (:func:`pathval.motion.joint_modes.cramer`'s
    system) solved by :func:`solve_linear`: tighter than Cramer's quotients where G is
    nearly singular (two contacts on one face). None when the solve is not verified."""
    W, R, _owners = assignment_rows(C, alpha, mu)
    m = len(W)
    if m == 0 or m > 3:
        return None
    MW = [(w[0], w[1], w[2] * il2) for w in W]
    iv = lambda x: x.interval_at(0)  # noqa: E731
    G = [[iv(dot3(r, mw)) for mw in MW] for r in R]
    h = [iv(dot3(r, v)) for r in R]
    if any(x is None for row in G for x in row) or any(x is None for x in h):
        return None
    x = solve_linear(G, [Interval(-e.hi, -e.lo) for e in h])
    if x is None:
        return None
    MWi = [[iv(c) for c in mw] for mw in MW]
    if any(c is None for mw in MWi for c in mw):
        return None
    out = []
    for c in range(3):
        acc = Interval(0)
        for j in range(m):
            acc = acc + MWi[j][c] * x[j]
        out.append(acc)
    return tuple(out)


def solve_linear(A, b):
    """An enclosure of ``{x : A x = b}`` for every A and b within the interval matrix ``A``
    (m×m lists of :class:`Interval`) and vector ``b``, or None. Preconditioned
    (Krawczyk–Hansen): with Y the exact inverse of the midpoint matrix and x̃ = Y·mid(b),
    ``x − x̃ = Y(b − A x̃) + (I − Y A)(x − x̃)``, so ``|x − x̃|∞ <= |r|∞ / (1 − ‖I − YA‖∞)``
    when that norm is below 1 (``proofs/tube_velocity.py``). Exact rationals."""
    m = len(A)
    Am = fmpq_mat(m, m, [a.mid for row in A for a in row])
    try:
        Y = Am.inv()
    except ZeroDivisionError:
        return None
    Y = [[Y[i, j] for j in range(m)] for i in range(m)]
    xt = [sum((Y[i][j] * b[j].mid for j in range(m)), fmpq(0)) for i in range(m)]
    r = []
    for i in range(m):
        acc = Interval(0)
        for j in range(m):
            res = b[j] - sum((A[j][k] * Interval(xt[k]) for k in range(m)), Interval(0))
            acc = acc + Interval(Y[i][j]) * res
        r.append(acc)
    norm = fmpq(0)
    for i in range(m):
        row = fmpq(0)
        for k in range(m):
            e = Interval(1 if i == k else 0) - sum(
                (Interval(Y[i][j]) * A[j][k] for j in range(m)), Interval(0))
            row += e.mag
        norm = max(norm, row)
    if norm >= 1:
        return None
    rad = max(x.mag for x in r) / (1 - norm)
    rad = Q(repr(float(rad) * (1 + 1e-9))) if rad > 0 else rad  # short bound, still >= rad
    while rad < max(x.mag for x in r) / (1 - norm):
        rad *= 2
    return [Interval(x - rad, x + rad) for x in xt]


def contact_wrenches_of(G, i):
    """``(N, T)`` of contact ``i`` of the enclosures ``G`` (arrays of shape 1)."""
    return contact_wrenches(G.dx[i:i + 1], G.dy[i:i + 1], G.nux[i:i + 1], G.nuy[i:i + 1])
