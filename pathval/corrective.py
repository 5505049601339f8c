"""The Error-Corrective function of paper §3.3, certified.

For a contact configuration ``c_A`` in the configuration domain of a basic contact, with
``Δ = c_A − c``, the compliant velocity ``v_A = v + A w_R`` and ``T`` the time to the next
path sample, the paper asks whether ``dist(c + T v, c_A + T v_A) <= dist(c, c_A)`` in the
damping metric ``|q|² = x² + y² + L² θ²``. Expanding the squares (``proofs/corrective.py``)
this is

    E = 2 Δ·w_R + T w_Rᵀ A w_R <= 0          (Δ·w: configuration/wrench pairing)

and, writing ``w_R = f_n N + f_t T`` and using that ``c_A`` is on the contact's C-face,
``N·Δ = −φ(c) + ρ`` with φ(c) the gap at the measured configuration (realized shapes) and
``|ρ| <= K`` (second-order remainder, :class:`~pathval.contacts.ContactGeometry`).

Choices (``docs/model.md``): ``c_A`` ranges over *every* contact configuration in the
configuration domain (all realizations of sources a-d); ``T = 1`` with the commanded
velocity equal to the displacement to the next sample, so ``c + T v`` is the next sample.

The paper claims the answer does not depend on the choice of ``c_A``. We check it: TRUE
only when ``E <= 0`` holds on the whole domain, FALSE only when ``E > 0`` on the whole
domain, UNDETERMINED otherwise (the claim fails there or the bound is not tight enough);
a caller must treat anything but TRUE as "not error-corrective".
"""

from __future__ import annotations

from dataclasses import dataclass

from exactgeo import Interval, Q, Truth
from exactgeo.errors import SingularEnclosureError

from . import geometry as g
from .contacts import BasicContact, ParameterBox, contact_geometry, parameter_box
from .mechanics import BREAK, SLIDE_NEG, SLIDE_POS, STICK, contact_forms, mode_validity, well_posed

__all__ = ["CorrectiveResult", "error_corrective", "corrective_verdict", "stick_determinant",
           "DEFAULT_CORRECTIVE_BUDGET"]

DEFAULT_CORRECTIVE_BUDGET = 16


@dataclass(frozen=True)
class CorrectiveResult:
    """``value``: Truth; ``reason``: why it is not TRUE; ``margin``: the enclosure of E over
    the domain (its upper bound <= 0 proves TRUE)."""

    value: Truth
    reason: str | None = None
    margin: Interval | None = None

    def as_json(self):
        return None if self.value is Truth.UNDETERMINED else bool(self.value)


def _certain_mode(f, mu):
    """The single contact mode certain over the enclosure, or None."""
    valid = mode_validity(f, mu)
    wp = well_posed(f, mu)
    if wp is Truth.TRUE:
        if valid[BREAK] is Truth.TRUE:
            return BREAK
        if valid[BREAK] is not Truth.FALSE:
            return None
        c = [m for m in (STICK, SLIDE_POS, SLIDE_NEG) if valid[m] is not Truth.FALSE]
        return c[0] if len(c) == 1 and valid[c[0]] is Truth.TRUE else None
    if any(v is Truth.UNDETERMINED for v in valid.values()):
        return None
    c = [m for m, v in valid.items() if v is Truth.TRUE]
    return c[0] if len(c) == 1 else None


def stick_determinant(f, b, b_theta):
    """The Gram determinant ``a γ − β²`` of the stick solve, in the form
    ``|ν|² (|ν|² + (N₃² + T₃²) b / b_θ)`` (the same polynomial: the ``N₃² T₃²`` terms
    cancel), whose enclosure is > 0 whenever that of ``|ν|²`` is; ``a γ − β²`` evaluated
    as written can contain 0 near the ill-posed border through the dependency of its
    terms. Works on exact numbers and on interval enclosures."""
    def sq(x):
        return x.square() if isinstance(x, Interval) else x * x

    nn = sq(f.N[0]) + sq(f.N[1])
    return nn * (nn + (sq(f.N[2]) + sq(f.T[2])) * (b / b_theta))


def _margin(task, geom, v, T) -> Interval | None:
    """Enclosure of E on one parameter box, or None when the contact mode is not certain
    or a divisor's enclosure contains 0 (the box is then split or left undetermined)."""
    cf = task.control
    b, bt = Interval(cf.b), Interval(cf.b_theta)
    mu = geom.params.mu
    # velocities in the obstacle's actual frame (rotation-invariant quantities)
    v_rel_xy = g.rotate(g.rotation(-geom.params.obs_rot), (Interval(v[0]), Interval(v[1])))
    v_rel = (v_rel_xy[0], v_rel_xy[1], Interval(v[2]))
    f = contact_forms(geom.d_rel, geom.nu_rel, v_rel, b, bt)
    mode = _certain_mode(f, mu)
    if mode is None:
        return None
    if mode == BREAK:
        return Interval(0)
    if mode == STICK:
        det = stick_determinant(f, b, bt)
        if not det.excludes_zero():  # |nu| may be 0 in the enclosure: cannot divide
            return None
        fn = b * f.P / det
        ft = -(b * f.Q) / det
    else:
        sigma = 1 if mode == SLIDE_POS else -1
        den = f.a - mu * f.beta * sigma
        if not den.excludes_zero():  # on the ill-posed border a = sigma mu beta
            return None
        fn = -(b * f.n_c) / den
        ft = -(fn * mu) * sigma
    fn, ft = fn.rounded(80), ft.rounded(80)
    w = [(fn * f.N[i] + ft * f.T[i]).rounded(80) for i in range(3)]
    n_delta = -geom.gap_at_c + Interval(-geom.curvature.hi, geom.curvature.hi)
    t_delta = f.T[0] * geom.delta_t[0] + f.T[1] * geom.delta_t[1] + f.T[2] * geom.delta_theta
    pairing = fn * n_delta + ft * t_delta
    quad = (w[0].square() + w[1].square()) / b + w[2].square() / bt
    return (pairing * 2 + quad * Q(T)).rounded(80)


def error_corrective(task, c, contact: BasicContact, v, *, T=1,
                     budget: int = DEFAULT_CORRECTIVE_BUDGET,
                     params: ParameterBox | None = None) -> CorrectiveResult:
    """Certified Error-Corrective answer for command ``v`` (displacement per unit time,
    world frame) at measured configuration ``c`` and basic contact ``contact``.

    TRUE only when every contact configuration of the domain is error-corrective.
    """
    v = tuple(Q(x) for x in v)
    obstacle = task.obstacle(contact.obstacle)
    total = None
    evaluated = 0
    undecided = False
    saw_true = saw_false = False
    # level by level, as in pathval.motion (order-independent answers)
    level = [params or parameter_box(task, obstacle)]
    while level:
        pending = []
        for box in level:
            geom = contact_geometry(task, c, contact, box)
            evaluated += 1
            if geom.compatible is Truth.FALSE:
                continue
            try:
                m = _margin(task, geom, v, T)
            except SingularEnclosureError:  # a divisor's enclosure contains 0: split
                m = None
            if m is not None and m.hi <= 0:
                saw_true = True
            elif m is not None and m.lo > 0:
                saw_false = True
            else:
                pending.append((box, m))
                continue
            total = m if total is None else total.hull(m)
        if saw_true and saw_false:
            break
        halves = [box.split() for box, _ in pending]
        if pending and (any(h is None for h in halves) or evaluated + 2 * len(pending) > budget):
            undecided = True
            for _, m in pending:
                if m is not None:
                    total = m if total is None else total.hull(m)
            break
        level = [half for pair in halves for half in pair]
    return corrective_verdict(saw_true, saw_false, undecided, total)


def corrective_verdict(saw_true: bool, saw_false: bool, undecided: bool, total) -> CorrectiveResult:
    """The answer from what the sub-boxes showed (shared by every backend): TRUE only when
    every sub-box where the contact may occur proved E <= 0, FALSE only when every one
    proved E > 0."""
    if not (saw_true or saw_false or undecided):
        return CorrectiveResult(Truth.TRUE, "the contact cannot occur here", total)
    if saw_true and not saw_false and not undecided:
        return CorrectiveResult(Truth.TRUE, None, total)
    if saw_false and not saw_true and not undecided:
        return CorrectiveResult(Truth.FALSE, "the contact motion moves the object away from "
                                "the nominal path for every contact configuration", total)
    if saw_true and saw_false:
        return CorrectiveResult(Truth.UNDETERMINED, "the answer depends on the contact "
                                "configuration c_A (the paper's independence claim fails here)",
                                total)
    return CorrectiveResult(Truth.UNDETERMINED, "could not prove the distance does not grow "
                            "for every contact configuration in the domain", total)
