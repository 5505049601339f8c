"""Force domains F(c, CS) and the force half of contact identification (paper §3.2.1).

``F(c, CS)`` is the set of reaction wrenches a basic contact can produce at c over the
uncertainty. It is enclosed by a cone of wrenches (:func:`force_domain`); the sensor
error (e) turns a measured wrench into a box of possible actual wrenches, and the contact
is compatible with the measurement only if the box meets the cone
(:func:`force_compatible`, exact Fourier–Motzkin elimination in three variables).
"""

from __future__ import annotations

from exactgeo import Q, SignedCone, cone_of_wrenches

from .contacts import ContactGeometry

__all__ = ["force_domain", "force_compatible", "box_meets_cone"]


def force_domain(task, geom: ContactGeometry) -> SignedCone:
    """A cone of wrenches ``(f_x, f_y, τ)`` (τ about the reference point, world axes)
    containing every reaction the contact can produce over the uncertainty. Sound."""
    from .identification import force_domain_generators

    return cone_of_wrenches(force_domain_generators(task, geom))


def _feasible(rows) -> bool:
    """Is {x in R^k : a·x >= b for every (a, b) in rows} non-empty?  Exact (Fourier–Motzkin)."""
    if not rows:
        return True
    k = len(rows[0][0])
    if k == 0:
        return all(0 >= b for _, b in rows)
    pos, neg, rest = [], [], []
    for a, b in rows:
        if a[0] > 0:
            pos.append((a, b))
        elif a[0] < 0:
            neg.append((a, b))
        else:
            rest.append((a[1:], b))
    for ap, bp in pos:
        for an, bn in neg:
            cp, cn = -an[0], ap[0]  # both > 0
            a = tuple(cp * ap[i] + cn * an[i] for i in range(1, k))
            rest.append((a, cp * bp + cn * bn))
    # drop duplicates to keep the elimination small
    seen, uniq = set(), []
    for a, b in rest:
        key = (a, b)
        if key not in seen:
            seen.add(key)
            uniq.append((a, b))
    return _feasible(uniq)


def box_meets_cone(cone: SignedCone, center, half_widths) -> bool:
    """Does the box ``center ± half_widths`` (3-vectors, exact) meet the closed cone?
    Exact."""
    rows = []
    for i in range(3):
        e = [Q(0)] * 3
        e[i] = Q(1)
        rows.append((tuple(e), Q(center[i]) - Q(half_widths[i])))
        e2 = [Q(0)] * 3
        e2[i] = Q(-1)
        rows.append((tuple(e2), -(Q(center[i]) + Q(half_widths[i]))))
    for h in cone.halfspaces():
        rows.append((tuple(Q(x) for x in h), Q(0)))
    return _feasible(rows)


def force_compatible(task, geom: ContactGeometry, measured) -> bool:
    """False only when no reaction of the contact is within the sensor error (e) of the
    measured wrench ``(f_x, f_y, τ)``: the contact is then certainly excluded by the
    force. True otherwise (sound over-approximation)."""
    fs = task.uncertainty.force_sensor
    return box_meets_cone(force_domain(task, geom), measured, (fs.force, fs.force, fs.torque))
