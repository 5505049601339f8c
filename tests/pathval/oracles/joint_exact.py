"""Test oracle: the exact joint solution of several simultaneous contacts under damping control.

An **independent oracle** of the certified joint motion (:mod:`pathval.motion.joint`), which
the method never calls: it imports nothing of pathval (its own wrenches, assignment rows,
mode names and Fourier–Motzkin elimination), so where it and the method agree nothing is
shared that could be wrong in both. Used by the tests, ``tools/check_joint.py`` (against a
third, LCP-style oracle) and ``proofs/joint_modes.py``.

The law is ``B v = B v_c + Σ w_i`` (``docs/conventions.md``), ``B = diag(b, b, b_θ)``, with
one reaction ``w_i`` per contact ``i`` (point ``p_i``, ``d_i = p_i − r``, normal ``ν_i`` on
the object, any length; ``N_i = (ν_i, d_i × ν_i)``, ``T_i = (t̂_i, d_i × t̂_i)``,
``t̂_i = ν_i`` rotated −90°, as in ``pathval.contacts.mechanics``). Each contact is in
one of four modes (Coulomb friction, coefficient μ):

* break: ``w_i = 0`` and the gap rate ``N_i·v >= 0``;
* stick: ``N_i·v = 0``, ``T_i·v = 0``, ``w_i = f_n N_i + f_t T_i`` with ``|f_t| <= μ f_n``;
* slide σ = ±1 (the contact point slides along σ t̂_i): ``N_i·v = 0``, ``σ T_i·v > 0``,
  ``w_i = f_n (N_i − σμ T_i)`` with ``f_n >= 0`` (on the edge of the friction cone that
  opposes the sliding).

Write ``F = w / b`` and ``M = b B⁻¹ = diag(1, 1, b/b_θ)``, so ``v = v_c + M Σ F_i``. For a
mode assignment α (one mode per contact) the reactions are ``F = W x`` (the columns of W:
``N_i, T_i`` for a stick, ``N_i − σμT_i`` for a slide) and the equalities are ``R v = 0``
(the rows of R: ``N_i, T_i`` for a stick, ``N_i`` for a slide), i.e. the linear system
``(R M W) x = −R v_c``. Its solutions form an affine set ``x0 + K z``; the inequalities
above are affine in ``z``. :func:`joint_motion` enumerates all 4^k assignments, solves each
system exactly (``flint.fmpq_mat.rref``) and decides the inequalities exactly by
Fourier–Motzkin elimination (:func:`feasible_point`), which also handles the strict ones.
Every solution ``(v, w)`` of the law lies in some assignment's set and vice versa
(``proofs/joint_modes.py``).

The answer (:class:`JointMotion`):

* ``status = "unique"``: every solution has the same twist v (the reactions may still be
  statically indeterminate, as for a peg wedged at two points). ``modes[i]`` is the mode of
  contact i common to every solution, ``None`` when solutions with the same v differ in
  it. The mode of a solution's contact is "break" when its reaction is zero (whatever the
  assignment that produced it; as in :mod:`pathval.contacts.mechanics`, a grazing contact
  with no force is broken), otherwise the assignment's mode.
* ``status = "ill-posed"``: solutions with different twists exist ("several solutions
  (Painlevé-type)"): velocity, modes and jammed are ``None``.
* ``status = "inconsistent"``: no assignment is consistent: no quasi-static solution.
* ``status = "undetermined"``: more than :data:`MAX_JOINT_CONTACTS` contacts (not solved).

``jammed``: True when the unique twist is 0 although ``v_c ≠ 0``; False when the unique
twist is not 0, or the command is 0; None otherwise.

Scalar-only and exact (``fmpq``): one realization of the contacts. The certified version
over interval enclosures is :mod:`pathval.motion.joint`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from flint import fmpq, fmpq_mat

#: The mode names (the strings of ``pathval.contacts.mechanics.MODES``, the vocabulary the
#: answers are compared in; written here, not imported).
BREAK, STICK, SLIDE_POS, SLIDE_NEG = "break", "stick", "slide+", "slide-"
MODES = (BREAK, STICK, SLIDE_POS, SLIDE_NEG)

__all__ = [
    "assignment_rows",
    "MAX_JOINT_CONTACTS",
    "UNIQUE",
    "ILL_POSED",
    "INCONSISTENT",
    "UNDETERMINED",
    "ILL_POSED_REASON",
    "INCONSISTENT_REASON",
    "JointSolution",
    "JointMotion",
    "contact_wrenches",
    "assignment_system",
    "feasible_point",
    "solve_assignment",
    "joint_motion",
]

#: The largest number of simultaneous contacts :func:`joint_motion` solves (4^k assignments).
MAX_JOINT_CONTACTS = 4

UNIQUE, ILL_POSED, INCONSISTENT, UNDETERMINED = "unique", "ill-posed", "inconsistent", "undetermined"
#: The reason of an ill-posed joint motion.
ILL_POSED_REASON = "several solutions (Painlevé-type)"
#: The reason of an inconsistent one.
INCONSISTENT_REASON = "no consistent contact mode (no quasi-static solution)"

_Z = fmpq(0)


def _q(x) -> fmpq:
    """An exact rational from an fmpq, int, Fraction or decimal string."""
    if isinstance(x, fmpq):
        return x
    if isinstance(x, int):
        return fmpq(x)
    if isinstance(x, float):
        from fractions import Fraction
        f = Fraction(x)
        return fmpq(f.numerator, f.denominator)
    if hasattr(x, "numerator") and hasattr(x, "denominator"):
        return fmpq(int(x.numerator), int(x.denominator))
    if isinstance(x, str):
        from fractions import Fraction
        f = Fraction(x)
        return fmpq(f.numerator, f.denominator)
    raise TypeError(f"not an exact number: {x!r}")


def contact_wrenches(d, nu) -> tuple[tuple, tuple]:
    """``N = (ν, d × ν)`` and ``T = (t̂, d × t̂)``, ``t̂ = (ν_y, −ν_x)`` (exact)."""
    dx, dy = d
    nx, ny = nu
    return (nx, ny, dx * ny - dy * nx), (ny, -nx, -dx * nx - dy * ny)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@dataclass(frozen=True)
class JointSolution:
    """The solutions of one consistent mode assignment.

    ``assignment``: the mode of each contact (names of :data:`pathval.contacts.mechanics.MODES`);
    ``velocity``: the twist, the same for all of them, or None when it varies over them;
    ``wrenches``: the reactions ``w_i`` of one of them (exact); ``labels``: per contact,
    the set of modes its solutions show (a zero reaction shows "break"); ``indeterminate``:
    the reactions are not unique (statically indeterminate)."""

    assignment: tuple
    velocity: tuple | None
    wrenches: tuple
    labels: tuple
    indeterminate: bool


@dataclass(frozen=True)
class JointMotion:
    """The result of :func:`joint_motion` (module docstring)."""

    status: str
    modes: tuple
    velocity: tuple | None
    jammed: bool | None
    reason: str | None
    solutions: tuple

    @property
    def unique(self) -> bool:
        return self.status == UNIQUE


# --------------------------------------------------------------------------- Fourier–Motzkin
def _normalized(a, b, strict):
    s = max((abs(x) for x in a), default=_Z)
    if s == 0:
        return None if (b > 0 or (b == 0 and not strict)) else False
    return (tuple(x / s for x in a), b / s, strict)


def feasible_point(constraints, n: int):
    """A point ``z`` (tuple of n fmpq) with ``a·z + c >= 0`` (``> 0`` when strict) for
    every ``(a, c, strict)`` in ``constraints``, or None when there is none. Exact
    (Fourier–Motzkin elimination with back-substitution)."""
    cur = set()
    for a, c, s in constraints:
        r = _normalized(tuple(_q(x) for x in a), _q(c), bool(s))
        if r is False:
            return None
        if r is not None:
            cur.add(r)
    stages = []
    for j in range(n - 1, -1, -1):
        pos = [r for r in cur if r[0][j] > 0]
        neg = [r for r in cur if r[0][j] < 0]
        nxt = {r for r in cur if r[0][j] == 0}
        for (ap, cp, sp) in pos:
            for (an, cn, sn) in neg:
                lp, ln = ap[j], -an[j]
                a = tuple(ln * x + lp * y for x, y in zip(ap, an))
                r = _normalized(a, ln * cp + lp * cn, sp or sn)
                if r is False:
                    return None
                if r is not None:
                    nxt.add(r)
        stages.append((j, pos, neg))
        cur = nxt
    z = [_Z] * n
    for j, pos, neg in reversed(stages):
        lo = hi = None
        for a, c, s in pos:  # a_j z_j >= -(rest)
            rest = c + sum(a[k] * z[k] for k in range(j))
            t = -rest / a[j]
            if lo is None or t > lo[0] or (t == lo[0] and s):
                lo = (t, s)
        for a, c, s in neg:
            rest = c + sum(a[k] * z[k] for k in range(j))
            t = -rest / a[j]
            if hi is None or t < hi[0] or (t == hi[0] and s):
                hi = (t, s)
        if lo and hi:
            if lo[0] > hi[0] or (lo[0] == hi[0] and (lo[1] or hi[1])):
                return None  # cannot happen after a feasible elimination; kept as a guard
            z[j] = lo[0] if lo[0] == hi[0] else (lo[0] + hi[0]) / 2
        elif lo:
            z[j] = lo[0] + 1
        elif hi:
            z[j] = hi[0] - 1
    return tuple(z)


# --------------------------------------------------------------------------- one assignment
def assignment_rows(contacts, assignment, mu):
    """The reaction generators ``W`` (3-tuples), the constrained rows ``R`` and their
    owners ``(contact, "n" | "t")`` of one mode assignment: a stick contributes N and T
    to both, a slide its friction cone's edge ``N − σμT`` (σ = +1 for slide+) to W and N
    to R, a break nothing. ``contacts``: per contact ``(N, T)``; ``mu`` one coefficient
    per contact. (:mod:`pathval.motion.joint` writes its own: the oracle shares nothing
    with the code it checks.)"""
    W, R, owners = [], [], []
    for i, ((N, T), m) in enumerate(zip(contacts, assignment)):
        if m == BREAK:
            continue
        if m == STICK:
            W += [N, T]
            R += [N, T]
            owners += [(i, "n"), (i, "t")]
        else:
            mt = [mu[i] * t for t in T]
            W.append(tuple(n - x for n, x in zip(N, mt)) if m == SLIDE_POS
                     else tuple(n + x for n, x in zip(N, mt)))
            R.append(N)
            owners.append((i, "n"))
    return W, R, owners


def assignment_system(contacts, v_c, il2, mu, assignment):
    """The linear system of one mode assignment: ``(G, h, W, R, owners)`` with
    ``G = R M W``, ``h = R v_c`` (solve ``G x = −h``), ``W``, ``R`` and ``owners`` of
    :func:`assignment_rows`. ``il2 = b / b_θ``; ``mu`` one coefficient per contact."""
    W, R, owners = assignment_rows(contacts, assignment, mu)
    MW = [(w[0], w[1], il2 * w[2]) for w in W]
    G = [[_dot(r, mw) for mw in MW] for r in R]
    h = [_dot(r, v_c) for r in R]
    return G, h, W, R, owners


def _affine_solution(G, h):
    """``x = x0 + K z`` for every solution of ``G x = −h``, or None (no solution)."""
    m = len(G)
    if m == 0:
        return [], []
    aug = fmpq_mat(m, m + 1, [x for row, hh in zip(G, h) for x in (*row, -hh)])
    E, rank = aug.rref()
    rows = [[E[i, j] for j in range(m + 1)] for i in range(rank)]
    pivots = []
    for row in rows:
        j = next(j for j in range(m + 1) if row[j] != 0)
        if j == m:
            return None  # 0 = non-zero
        pivots.append(j)
    free = [j for j in range(m) if j not in pivots]
    x0 = [_Z] * m
    for row, p in zip(rows, pivots):
        x0[p] = row[m]
    K = [[_Z] * len(free) for _ in range(m)]
    for c, f in enumerate(free):
        K[f][c] = fmpq(1)
        for row, p in zip(rows, pivots):
            K[p][c] = -row[f]
    return x0, K


def _affine(coef_rows, x0, K):
    """The affine function ``a·x`` of x = x0 + K z as (coefficients on z, constant)."""
    nz = len(K[0]) if K else 0
    c = sum((a * x for a, x in zip(coef_rows, x0)), _Z)
    return tuple(sum((a * K[j][k] for j, a in enumerate(coef_rows)), _Z) for k in range(nz)), c


def solve_assignment(contacts, v_c, il2, mu, assignment, b=1):
    """The :class:`JointSolution` of one assignment, or None when it is inconsistent
    (exact). ``contacts``: ``(N, T)`` per contact (:func:`contact_wrenches`)."""
    G, h, W, R, owners = assignment_system(contacts, v_c, il2, mu, assignment)
    sol = _affine_solution(G, h)
    if sol is None:
        return None
    x0, K = sol
    m = len(x0)
    nz = len(K[0]) if K else 0
    unit = [[fmpq(1) if j == k else _Z for j in range(m)] for k in range(m)]
    # v = v_c + M W x: each component as an affine function of z
    MW = [(w[0], w[1], il2 * w[2]) for w in W]
    vz = []
    for comp in range(3):
        a, c = _affine([mw[comp] for mw in MW], x0, K)
        vz.append((a, c + v_c[comp]))

    def dot_v(row):  # row · v as affine in z
        a = tuple(sum((row[comp] * vz[comp][0][k] for comp in range(3)), _Z) for k in range(nz))
        return a, sum((row[comp] * vz[comp][1] for comp in range(3)), _Z)

    cons = []
    fn_of = {}
    for i, ((N, T), md) in enumerate(zip(contacts, assignment)):
        if md == BREAK:
            a, c = dot_v(N)
            cons.append((a, c, False))
            continue
        jn = owners.index((i, "n"))
        fn = _affine(unit[jn], x0, K)
        fn_of[i] = fn
        cons.append((fn[0], fn[1], False))
        if md == STICK:
            jt = owners.index((i, "t"))
            ft = _affine(unit[jt], x0, K)
            for sg in (1, -1):
                cons.append((tuple(mu[i] * p + sg * q for p, q in zip(fn[0], ft[0])),
                             mu[i] * fn[1] + sg * ft[1], False))
        else:
            s = 1 if md == SLIDE_POS else -1
            a, c = dot_v(T)
            cons.append((tuple(s * x for x in a), s * c, True))
    z = feasible_point(cons, nz)
    if z is None:
        return None
    x = [x0[j] + sum((K[j][k] * z[k] for k in range(nz)), _Z) for j in range(m)]
    v = tuple(vz[comp][1] + sum((vz[comp][0][k] * z[k] for k in range(nz)), _Z)
              for comp in range(3))
    velocity = v
    for comp in range(3):
        a = vz[comp][0]
        if any(a):
            rel = (a, -sum((a[k] * z[k] for k in range(nz)), _Z))
            for sg in (1, -1):
                extra = (tuple(sg * t for t in rel[0]), sg * rel[1], True)
                if feasible_point(cons + [extra], nz) is not None:
                    velocity = None
    wrenches, labels = [], []
    for i, md in enumerate(assignment):
        w = [_Z, _Z, _Z]
        for j, (o, _) in enumerate(owners):
            if o == i:
                w = [wk + b * x[j] * gk for wk, gk in zip(w, W[j])]
        wrenches.append(tuple(w))
        if md == BREAK:
            labels.append(frozenset({BREAK}))
            continue
        fn = fn_of[i]
        lab = set()
        if feasible_point(cons + [(tuple(-t for t in fn[0]), -fn[1], False)], nz) is not None:
            lab.add(BREAK)
        if feasible_point(cons + [(fn[0], fn[1], True)], nz) is not None:
            lab.add(md)
        labels.append(frozenset(lab))
    return JointSolution(tuple(assignment), velocity, tuple(wrenches), tuple(labels), nz > 0)


# --------------------------------------------------------------------------- all assignments
def joint_motion(contacts, v_c, b, b_theta, mu) -> JointMotion:
    """The exact quasi-static joint motion of k simultaneous contacts.

    ``contacts``: one ``(d, nu)`` per contact, ``d = p − r`` and the normal ``nu`` on the
    object (world axes, any non-zero length); ``v_c = (v_x, v_y, ω)`` the command;
    ``b``, ``b_theta`` the damping; ``mu`` the friction coefficient (one number, or one
    per contact). All exact numbers (anything :func:`exactgeo.Q` accepts). Returns a
    :class:`JointMotion` (module docstring): every consistent assignment is in
    ``solutions``; the status, velocity, modes and jammed follow from all of them."""
    cs = [contact_wrenches(tuple(map(_q, d)), tuple(map(_q, nu))) for d, nu in contacts]
    k = len(cs)
    v_c = tuple(_q(x) for x in v_c)
    b, b_theta = _q(b), _q(b_theta)
    mus = [_q(m) for m in mu] if isinstance(mu, (list, tuple)) else [_q(mu)] * k
    if k > MAX_JOINT_CONTACTS:
        return JointMotion(UNDETERMINED, (None,) * k, None, None,
                           f"{k} simultaneous contacts: more than {MAX_JOINT_CONTACTS} are not "
                           "solved", ())
    il2 = b / b_theta
    sols = []
    for assignment in itertools.product(MODES, repeat=k):
        s = solve_assignment(cs, v_c, il2, mus, assignment, b)
        if s is not None:
            sols.append(s)
    sols = tuple(sols)
    if not sols:
        return JointMotion(INCONSISTENT, (None,) * k, None, None, INCONSISTENT_REASON, sols)
    vels = {s.velocity for s in sols}
    if None in vels or len(vels) > 1:
        return JointMotion(ILL_POSED, (None,) * k, None, None, ILL_POSED_REASON, sols)
    (v,) = vels
    modes = []
    for i in range(k):
        lab = frozenset().union(*(s.labels[i] for s in sols))
        modes.append(next(iter(lab)) if len(lab) == 1 else None)
    moving = any(x != 0 for x in v)
    commanded = any(x != 0 for x in v_c)
    jammed = (not moving) and commanded
    return JointMotion(UNIQUE, tuple(modes), v, jammed, None, sols)
