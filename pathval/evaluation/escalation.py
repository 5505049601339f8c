"""The escalation policy of the certified mode: which float-undecided items the exact
arithmetic might decide.

The certified mode runs the method in :class:`exactgeo.CertifiedFloats` and re-runs, in
:class:`exactgeo.ExactIntervals` through the same code, the items whose float answer stays
undecided *and* is thin: some deciding quantity reaches past 0 by at most
:data:`THIN_RELATIVE` of the magnitude of its terms (or is not finite). Only there can the
float enclosures, which contain the exact ones and exceed them by rounding and the
trigonometric padding only, hide an answer the exact arithmetic would give. The
magnitudes come from running the same formulas in :class:`Magnitudes` arithmetic (|terms|
add up), another arithmetic of the same code.

This is a performance policy, not a soundness condition: an item that is not escalated
keeps its (certified) float answer, which is then at most more conservative than the
exact one. The collision status escalates on its own test (:func:`touch_robust`): where
it hangs on a pair that touches only within rounding of its float enclosure.

:func:`rerun_exact` (:mod:`pathval.contacts.scene`, re-exported here) is the one re-run:
the chosen items of a block, on the subset of its samples they belong to, in exact
rational intervals through the caller's own code; the callers choose the items by :func:`thin_motion` (motion regions), :func:`thin_corrective`
(error-corrective answers) and :func:`joint_needs_exact` (joint motions: every set left
undetermined after evaluating some sub-box, with no thin test: the joint rule keeps no
magnitudes to test, and a test would escalate fewer sets than today and could leave
undetermined a set the exact arithmetic decides). The identification
(:mod:`pathval.contacts.identification`, below this layer) takes :func:`robust_test` as an
argument and chooses its re-runs (through :func:`rerun_exact` too) by its own margins.

It reads the data the bisections of :mod:`pathval.motion.regions` and :mod:`pathval.motion.corrective`
keep for their undecided boxes (nothing is evaluated twice).

May use: :mod:`pathval.contacts.mechanics`, :mod:`pathval.contacts.features`,
:mod:`pathval.contacts.scene`.
"""

from __future__ import annotations

import numpy as np

from exactgeo.floatintervals import fmpq_to_float_up

from ..contacts.features import body_pose_error_bound
from ..contacts.scene import rerun_exact
from ..contacts.mechanics import contact_forms, decisions

__all__ = ["THIN_RELATIVE", "Magnitudes", "thin", "thin_motion", "thin_corrective",
           "joint_needs_exact", "robust_test", "rerun_exact"]

#: A float-undecided decision whose interval reaches past 0 by at most this fraction of
#: the magnitude of its terms is "thin": the exact rationals might decide it.
THIN_RELATIVE = 1e-10

#: ... or by at most this much: exact zeros (a zero coordinate rotated by an exact
#: rotation) become subnormal-width intervals whose own magnitudes are no scale.
_THIN_ABSOLUTE = 1e-280


class Magnitudes:
    """Magnitude arithmetic (|terms| add up) for the scales of the thin test."""

    __slots__ = ("m",)

    def __init__(self, m):
        self.m = m

    def __add__(self, o):
        return Magnitudes(self.m + _mv(o))

    __radd__ = __add__
    __sub__ = __add__
    __rsub__ = __add__

    def __mul__(self, o):
        return Magnitudes(self.m * _mv(o))

    __rmul__ = __mul__

    def __neg__(self):
        return self

    def _scale(self, f):
        return Magnitudes(self.m * abs(f))


def _mv(o):
    if isinstance(o, Magnitudes):
        return o.m
    if hasattr(o, "mag"):
        return o.mag()
    return abs(float(o))


def thin(x, scale) -> np.ndarray:
    """Undetermined, and within THIN_RELATIVE·scale of a certain answer (or non-finite)."""
    with np.errstate(invalid="ignore"):
        near = np.minimum(np.abs(x.lo), np.abs(x.hi)) <= THIN_RELATIVE * scale + _THIN_ABSOLUTE
        straddle = (x.lo <= 0) & (x.hi >= 0)
    return (straddle & near) | ~x.finite


_SCALES: dict = {}


def _float_up(x) -> float:
    """A float >= x (a float, or an exact number beyond the float range: +inf)."""
    if isinstance(x, (float, np.floating)):
        return float(x)
    return fmpq_to_float_up(x)


def _length_scale(td) -> float:
    """Twice the largest coordinate of the scene (at least 1)."""
    hit = _SCALES.get(id(td))
    if hit is not None and hit[0] is td:
        return hit[1]
    arrays = [td.ovx, td.ovy] + ([td.gvx, td.gvy, td.orx, td.ory] if td.M else [])
    L = 2.0 * max([1.0] + [_float_up(a.mag().max()) for a in arrays])
    if len(_SCALES) > 32:
        _SCALES.clear()
    _SCALES[id(td)] = (td, L)
    return L


def _thin_forms(fm, mu, q):
    qm = decisions(fm, Magnitudes(mu.mag()))
    out = np.zeros(q["n_c"].shape, dtype=bool)
    for k, x in q.items():
        out |= thin(x, qm[k].m)
    return out


def _geom_thin(td, G):
    """Thin decisions of the compatibility test (gap, position along the edge)."""
    L = _length_scale(td)
    ax, ay = np.maximum(G.a_x.mag(), L), np.maximum(G.a_y.mag(), L)
    rx, ry = np.maximum(G.rel_x.mag(), L), np.maximum(G.rel_y.mag(), L)
    s_gap = ax * ry + ay * rx
    s_al = ax * rx + ay * ry
    s_am = ax * ax + ay * ay
    half = G.along_max * 0.5
    return (thin(G.gap, s_gap) | thin(G.along - half, s_al + s_am)
            | thin(G.along + half, s_al + s_am))


def _mag_forms(td, dx, dy, nx, ny, v):
    """The contact forms in magnitude arithmetic, with d and ν measured by at least the
    scene's length scale (a coordinate that cancels to a tiny float, such as 5.2 − 5.2,
    still carries rounding errors of the size of 5.2)."""
    L = _length_scale(td)

    def m(x):
        return Magnitudes(np.maximum(x.mag(), L))

    return contact_forms((m(dx), m(dy)), (m(nx), m(ny)), tuple(Magnitudes(x.mag()) for x in v),
                         Magnitudes(td.b.mag()), Magnitudes(td.bt.mag()),
                         Magnitudes(td.inv_L2.mag()))


def _per_item(items, flags_of) -> dict:
    """{id(item): any leaf box thin}, from each leaf's batch (computed once per batch)."""
    out = {}
    for it in items:
        th = False
        for batch, k in it.leaves:
            if "thin" not in batch.cache:
                batch.cache["thin"] = flags_of(batch.data)
            th = th or bool(batch.cache["thin"][k])
        out[id(it)] = th
    return out


def thin_motion(td, items) -> dict:
    """Does any undecided leaf box of an item (motion) have a thin decision? {id: bool}
    (from the data the bisection kept: nothing is evaluated again)."""

    def flags(data):
        G, f, q, v = data
        fm = _mag_forms(td, G.dx, G.dy, G.nux, G.nuy, v)
        return _thin_forms(fm, G.mu, q) | _geom_thin(td, G)

    return _per_item(items, flags)


def thin_corrective(td, items) -> dict:
    """Does any undecided leaf box of an item (error-corrective) have a thin decision?"""

    def flags(data):
        margin, (f, q, (act, scale), v), G = data
        fm = _mag_forms(td, G.drx, G.dry, G.nrx, G.nry, v)
        th = _thin_forms(fm, G.mu, q) | _geom_thin(td, G)
        if act.size:
            th[act] |= thin(margin[act], scale)
            # the sign of the nominal gap chooses the reference of the constrained test
            L = _length_scale(td)
            th[act] |= thin(G.gap_c[act], np.full(act.size, 4.0 * L * L))
        return th

    return _per_item(items, flags)


def robust_test(td):
    """``(margin, touch_robust(G))`` for :func:`pathval.contacts.identification.identify_block`: box
    overlaps and touching pairs with a margin that exceeds any float-vs-exact discrepancy
    (rounding, the sine/cosine widening), so that the exact arithmetic finds them too."""
    reach = _length_scale(td) + _float_up(sum(body_pose_error_bound(td.task)[:2])) + 1.0
    d_box, d2 = 1e-7 * reach, 1e-7 * reach * reach

    def touch_robust(G):
        gap_ok = (G.gap.lo < -d2) & (G.gap.hi > d2)
        half = G.along_max * 0.5
        edge_ok = (G.along.lo + d2 < half.hi - d2) & (G.along.hi - d2 > -half.hi + d2)
        return gap_ok & edge_ok

    return d_box, touch_robust


def joint_needs_exact(result) -> bool:
    """Does a float joint motion go to the exact arithmetic? When the set may occur, its
    motion is not certain, and some sub-box was evaluated (module docstring)."""
    return result.occurs and result.modes is None and result.boxes > 0

