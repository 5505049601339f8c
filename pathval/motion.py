"""The Contact Motion Analysis Tool (paper §3.2.2, §4): certified motion regions.

:func:`motion_region` labels a commanded velocity at a configuration compatible with a
basic contact: 1 = S⁺R⁻, 2 = S⁺R⁺, 3 = S⁻R⁺, 4 = S⁻R⁻, 5 = S⁰R⁻, 6 = S⁰R⁺, 0 = the
command breaks the contact, −1 = cannot be determined.

Guarantee (certified): a label k >= 0 is returned only when *every* realization of the
uncertainty (sources a-d, friction interval) gives k under the exact one-contact damping
solution; otherwise −1, with a reason. The enclosure of the contact geometry
(:mod:`pathval.contacts`) is evaluated on the whole parameter box, and the box is bisected
(object rotation, obstacle rotation, friction) up to a budget while the label is
undetermined. When two sub-boxes of the parameters give different certain labels, the −1
carries them as a witness: each witness box gives its label for every realization inside
it. :attr:`MotionRegion.occurs` (computed on first access, by
:func:`pathval.witness.prove_occurrence`) looks in each of the two boxes for a realization
at which the contact really occurs; when both are found the ambiguity is proven real: two
realizations of the stated uncertainty, each with the contact, give different motions.
Otherwise the witness only shows that the contact is not excluded in the two boxes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from exactgeo import Interval, Q
from exactgeo.errors import SingularEnclosureError

from .contacts import BasicContact, ContactGeometry, ParameterBox, contact_geometry, parameter_box
from .mechanics import REGION_NAMES, contact_forms, region_label, well_posed
from .witness import prove_occurrence
from exactgeo import Truth

__all__ = ["MotionRegion", "motion_region", "region_of_geometry", "witnessed_region",
           "DEFAULT_SPLIT_BUDGET"]

#: How many sub-boxes :func:`motion_region` may evaluate before it gives up on a −1.
DEFAULT_SPLIT_BUDGET = 32


@dataclass(frozen=True)
class MotionRegion:
    """The result of :func:`motion_region`. ``label`` is the region number (−1..6);
    ``reason`` explains a −1; ``witness`` holds two parameter sub-boxes, each with one
    certain label, when two different labels were found (``None`` otherwise);
    :attr:`occurs` proves (on first access) that the contact occurs in both witness
    boxes."""

    label: int
    reason: str | None = None
    witness: tuple | None = None
    boxes_evaluated: int = 1
    _prover: object = field(default=None, compare=False, repr=False)

    @cached_property
    def occurs(self):
        """For a witness: one :class:`pathval.witness.ContactRealization` per witness box,
        each proving a realization in that box at which the contact occurs, so the two
        different certain labels are outcomes of real contacts and the ambiguity is real.
        None when there is no witness or no proof was found (computed on first access,
        a few milliseconds of exact arithmetic per box)."""
        if self.witness is None or self._prover is None:
            return None
        return self._prover()

    def __int__(self) -> int:
        return self.label

    def __eq__(self, other):
        if isinstance(other, int):
            return self.label == other
        if isinstance(other, MotionRegion):
            return (self.label, self.reason, self.witness) == (other.label, other.reason, other.witness)
        return NotImplemented

    def __hash__(self):
        return hash(self.label)

    @property
    def name(self) -> str:
        return REGION_NAMES[self.label]

    def as_dict(self, prove: bool = True) -> dict:
        """JSON-ready: ``region``, ``region_name``, ``reason``; for a witness, ``witness``
        (each box with its ``region`` and ``contact_occurs``, the proven realization or
        null) and ``witness_proven`` (true/false; null when ``prove`` is False: the proof
        was not attempted)."""
        out = {"region": self.label, "region_name": self.name}
        if self.reason:
            out["reason"] = self.reason
        if self.witness:
            occ = self.occurs if prove else None
            out["witness"] = [
                {"parameters": p.as_dict(), "region": k,
                 "contact_occurs": r.as_dict() if r is not None else None}
                for (p, k), r in zip(self.witness, occ or (None, None))
            ]
            out["witness_proven"] = (occ is not None) if prove else None
        return out


def _velocity(v):
    if len(v) != 3:
        raise ValueError(f"expected a velocity (vx, vy, omega), got {v!r}")
    return tuple(Q(x) for x in v)


def region_of_geometry(task, geom: ContactGeometry, v) -> int:
    """The label certified by one enclosure (−1 when it does not decide)."""
    c = task.control
    f = contact_forms(geom.d, geom.nu, _velocity(v), Interval(c.b), Interval(c.b_theta))
    return region_label(f, geom.params.mu)


def motion_region(task, c, contact: BasicContact, v, *, budget: int = DEFAULT_SPLIT_BUDGET,
                  params: ParameterBox | None = None) -> MotionRegion:
    """Certified motion region of command ``v = (v_x, v_y, ω)`` (world frame, at the
    object's reference point) at measured configuration ``c = (x, y, θ)`` for ``contact``.

    Returns a :class:`MotionRegion`; see the module docstring for the guarantee.
    """
    v = _velocity(v)
    obstacle = task.obstacle(contact.obstacle)
    root = params or parameter_box(task, obstacle)
    labels: dict[int, ParameterBox] = {}
    undecided: list[ParameterBox] = []
    evaluated = 0
    ill_posed = singular = False
    cf = task.control
    # Level by level: a level is refined only when the whole next level fits the budget,
    # so the answer does not depend on the order of the boxes (mirror-invariant).
    level = [root]
    while level and len(labels) <= 1:
        pending: list[ParameterBox] = []
        for box in level:
            evaluated += 1
            try:
                geom = contact_geometry(task, c, contact, box)
                if geom.compatible is Truth.FALSE:
                    continue  # the contact cannot occur in this sub-box: it imposes nothing
                k = region_of_geometry(task, geom, v)
                if k >= 0:
                    labels.setdefault(k, box)
                    continue
                f = contact_forms(geom.d, geom.nu, v, Interval(cf.b), Interval(cf.b_theta))
                if well_posed(f, box.mu) is not Truth.TRUE:
                    ill_posed = True
            except SingularEnclosureError:  # an enclosure met a singular point: split
                singular = True
            pending.append(box)
        halves = [box.split() for box in pending]
        if any(h is None for h in halves) or evaluated + 2 * len(pending) > budget:
            undecided.extend(pending)
            break
        level = [half for pair in halves for half in pair]
    if len(labels) > 1:
        (k1, b1), (k2, b2) = list(labels.items())[:2]
        return witnessed_region(task, c, contact, (b1, k1), (b2, k2), evaluated)
    if not undecided:
        if not labels:
            # no sub-box admits the contact: the caller asked about an incompatible contact
            return MotionRegion(0, NOT_OCCURRING, None, evaluated)
        (k,) = labels
        return MotionRegion(k, None, None, evaluated)
    # try to find a real witness among parameter corners of the undecided boxes
    witness = _corner_witness(task, c, contact, v, [root] + undecided, labels)
    if witness is not None:
        return witnessed_region(task, c, contact, witness[0], witness[1], evaluated)
    return MotionRegion(-1, undecided_reason(ill_posed, evaluated, singular), None, evaluated)


#: The reason of a 0 label for a contact that no sub-box admits.
NOT_OCCURRING = "the contact cannot occur at this configuration"


def witness_reason(k1: int, k2: int) -> str:
    """The reason of a −1 with a witness (shared by every backend)."""
    return (f"different parts of the uncertainty give different outcomes: {REGION_NAMES[k1]} "
            f"and {REGION_NAMES[k2]}")


def undecided_reason(ill_posed: bool, evaluated: int, singular: bool = False) -> str:
    """The reason of a −1 without a witness (shared by every backend)."""
    if singular:
        return ("an enclosure of the contact quantities contains a singular point (a "
                f"divisor that may be 0) in {evaluated} sub-boxes: the bound could not be "
                "tightened")
    if ill_posed:
        return ("the contact may be ill-posed (mu |<N,T>| >= <N,N>): several contact modes "
                "can hold at once, or the bound could not be tightened")
    return (f"the bound could not be tightened within {evaluated} sub-boxes: the command "
            "lies on or near a region border under the uncertainty")


class _OccurrenceProof:
    """The deferred proof of :attr:`MotionRegion.occurs` (run on first access)."""

    __slots__ = ("task", "c", "contact", "boxes")

    def __init__(self, task, c, contact, boxes):
        self.task, self.c, self.contact, self.boxes = task, c, contact, boxes

    def __call__(self):
        found = []
        for box in self.boxes:
            r = prove_occurrence(self.task, self.c, self.contact, box)
            if r is None:
                return None
            found.append(r)
        return tuple(found)


def witnessed_region(task, c, contact, w1, w2, evaluated: int) -> MotionRegion:
    """The −1 for two witness boxes ``w1 = (box, k1)``, ``w2 = (box, k2)`` with certain
    labels k1 != k2 (shared by every backend). The proof that the contact occurs in both
    boxes (:attr:`MotionRegion.occurs`) runs when it is first asked for."""
    (b1, k1), (b2, k2) = w1, w2
    return MotionRegion(-1, witness_reason(k1, k2), (w1, w2), evaluated,
                        _OccurrenceProof(task, c, contact, (b1, b2)))


def _corner_witness(task, c, contact, v, undecided, labels):
    """Evaluate parameter corners (point rotations and friction, zero manufacturing error);
    two different certain labels make a witness. The translations are kept as boxes, so
    each corner label is certified for all of them."""
    found = dict(labels)
    for box in undecided[:4]:
        for pt in box.corners():
            try:
                geom = contact_geometry(task, c, contact, pt, tolerances=False)
                if geom.compatible is Truth.FALSE:
                    continue
                k = region_of_geometry(task, geom, v)
            except SingularEnclosureError:  # no certain label at this corner
                continue
            if k >= 0:
                found.setdefault(k, pt)
                if len(found) > 1:
                    items = list(found.items())[:2]
                    return ((items[0][1], items[0][0]), (items[1][1], items[1][0]))
    return None
