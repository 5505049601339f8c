"""Contraction of a tube box by non-penetration: slices where every realization collides.

No realization penetrates an obstacle (the contacts are rigid), so a part of a deviation
box where *every* configuration overlaps an obstacle for every realization of the static
uncertainty holds no actual configuration and can be cut away. :func:`shave` cuts the box
into equal slices along each coordinate in turn and keeps the hull of the slices whose
certified collision status (:func:`pathval.contacts.identification.identify_block`, run on
the effective task of the slice, :mod:`pathval.tube.effective`) is not "colliding".

With ``touching`` (every actual configuration in the box is in contact), slices where no
contact is possible go too: this is what absorbs the error normal to a surface the part
is held against (Mason's funnel, as a set operation).

Guarantee: every actual configuration ``q_nom(s) + δ`` with δ in ``box`` (s on the piece)
has δ in the returned box; None means no actual configuration lies in the box.

May use: :mod:`exactgeo`, :mod:`pathval.contacts`, :mod:`pathval.tube.effective`.
"""

from __future__ import annotations

from exactgeo import CertifiedFloats, Interval, Q

from ..contacts.collision import COLLIDING
from ..contacts.identification import identify_block
from ..contacts.scene import Samples, scene_data
from .dominance import certainly_overlapping, dominated
from .effective import effective

__all__ = ["shave", "identify_box", "acting_pairs"]


def identify_box(task, boxes, pieces, v):
    """The certified identification (:class:`pathval.contacts.identification.Identified`)
    of each world deviation box ``boxes[k]`` over the piece ``pieces[k] = (q_a, q_b)``
    (q_b None: a point) with command ``v``, grouped by effective task."""
    groups: dict = {}
    for k, (box, (qa, qb)) in enumerate(zip(boxes, pieces)):
        eff, ca, cb = effective(task, box, qa, qb)
        groups.setdefault(id(eff), (eff, []))[1].append((k, ca, cb, qb is not None))
    out = [None] * len(boxes)
    for eff, members in groups.values():
        td = scene_data(eff, CertifiedFloats)
        ch = Samples(CertifiedFloats, [(ca, v) for _, ca, _, _ in members], 0,
                     [cb if piece else None for _, _, cb, piece in members])
        for (k, _, _, _), idf in zip(members, identify_block(td, ch, certified=True, distinguish=False)):
            out[k] = (idf, td, ch)
    return out


def acting_pairs(task, box, qa, qb, pairs) -> list:
    """The pairs of an identification of ``box`` that some actual configuration may make:
    ``pairs`` without the dominated ones (:func:`pathval.tube.dominance.dominated`)."""
    drop = dominated(task, box, qa, qb, pairs)
    return [p for k, p in enumerate(pairs) if k not in drop]


def _slices(box, axis, n):
    iv = box[axis]
    w = (iv.hi - iv.lo) / n
    out = []
    for j in range(n):
        lo = iv.lo + w * j
        hi = iv.hi if j == n - 1 else lo + w
        out.append(tuple(Interval(lo, hi) if i == axis else box[i] for i in range(3)))
    return out


#: Most passes of :func:`shave` over the axes.
SHAVE_PASSES = 3

#: Bisection steps of the search for the empty slab at each end of each axis.
SHAVE_SEARCH = 3


def shave(task, box, qa, qb=None, v=(0, 0, 0), *, slices=6, axes=(0, 1, 2), touching=False,
          passes=None, search=None):
    """The contracted box (module docstring), or None when every slice collides.
    ``touching``: every actual configuration of the box is known to be in contact, so a
    slice where no contact is possible is cut away too (the C-surface contraction).

    Each pass cuts, along each axis in turn, the equal slices that are certainly empty,
    then (``search`` > 0) searches from each end for the thickest slab that is: bisection
    over its thickness, ``search`` steps (a slab inside an empty one is empty, so the
    thickness proven is a lower bound of the empty end). A new pass runs while the last
    one narrowed some coordinate by more than a tenth of its width, at most ``passes``
    (defaults: :data:`SHAVE_PASSES`, :data:`SHAVE_SEARCH`)."""
    passes = SHAVE_PASSES if passes is None else passes
    search = SHAVE_SEARCH if search is None else search

    def empty(b):
        (idf, _, _), = identify_box(task, [b], [(qa, qb)], v)
        return idf.ident.collision == COLLIDING or (
            touching and not acting_pairs(task, b, qa, qb, idf.pairs)) or \
            certainly_overlapping(task, b, qa, qb)

    if empty(box):
        return None
    for _ in range(max(1, passes)):
        before = box
        for axis in axes:
            if box[axis].hi == box[axis].lo:
                continue
            parts = _slices(box, axis, slices)
            ids = identify_box(task, parts, [(qa, qb)] * len(parts), v)
            keep = [p for p, (idf, _, _) in zip(parts, ids) if idf.ident.collision != COLLIDING
                    and not (touching and not acting_pairs(task, p, qa, qb, idf.pairs))
                    and not certainly_overlapping(task, p, qa, qb)]
            if not keep:
                return None
            lo = min(p[axis].lo for p in keep)
            hi = max(p[axis].hi for p in keep)
            box = _with(box, axis, Interval(lo, hi))
            if search > 0 and len(keep) > 0:
                box = _search_ends(box, axis, search, empty, box[axis].width / slices)
        if not any(_narrowed(a, b) for a, b in zip(before, box)):
            break
    return box


def _with(box, axis, iv):
    return tuple(iv if i == axis else box[i] for i in range(3))


def _narrowed(before, after) -> bool:
    w = before.hi - before.lo
    return w > 0 and (w - (after.hi - after.lo)) * 10 > w


def _search_ends(box, axis, steps, empty, span):
    """``box`` with the thickest slab proven empty (by ``empty``) cut from each end of
    ``axis``, the thickness bisected ``steps`` times over ``[0, span]``."""
    iv = box[axis]
    for upper in (False, True):
        good, bad = Q(0), min(span, iv.hi - iv.lo)
        for _ in range(steps):
            mid = (good + bad) / 2
            slab = Interval(iv.hi - mid, iv.hi) if upper else Interval(iv.lo, iv.lo + mid)
            if empty(_with(box, axis, slab)):
                good = mid
            else:
                bad = mid
        if good > 0:
            iv = Interval(iv.lo, iv.hi - good) if upper else Interval(iv.lo + good, iv.hi)
            box = _with(box, axis, iv)
    return box
