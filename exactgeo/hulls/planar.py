"""Planar convex hulls: Andrew's monotone chain with exact orientation tests. Exact.

Float input is filtered (Akl-Toussaint discarding by a box and then by a fan of cones
over the candidates' polygon, refined quickhull-style, vectorised chain rounds, all
decided by the certified orient2d stages of :mod:`exactgeo.predicates`); other input runs
in ``fmpq``.
"""

from __future__ import annotations

from itertools import chain as _chained

import numpy as np

from ..errors import DegenerateError, InvalidNumberError, InvalidShapeError
from ..numbers import fmpq
from ..predicates import orient2d
from ..predicates.orientation import _orient2d_float_points
from ..primitives import _orient, as_point

__all__ = ["convex_hull", "convex_hull_indices"]

#: Inputs with at most this many points take the scalar monotone chain (Python floats and
#: the scalar filtered orient2d); larger float inputs the vectorised one.
_SMALL_HULL = 48

#: After this many vectorised rounds of the chain reduction, the rest of the chain is
#: scanned sequentially (a long cascade of removals would otherwise cost one round each).
_MAX_ROUNDS = 48

_TWO53 = 2**53

#: Above this many points left after the box, they are also tested against the candidates'
#: polygon by the fan filter (:func:`_fan_filter`: three vectorised exact orient2d signs per
#: point and round).
_EDGE_FILTER_MIN = 1024

#: At most this many refinement rounds of the fan filter (each adds up to one candidate
#: per edge of the candidates' polygon).
_FAN_ROUNDS = 4

#: Size of the probe that decides whether a fan round is worth running (see _fan_filter).
_FAN_PROBE = 512


def convex_hull(points) -> list[tuple[fmpq, fmpq]]:
    """The strictly convex hull of a finite set of affine points. Exact.

    Returns the hull vertices counter-clockwise, starting at the lexicographically
    smallest point (smallest x, then smallest y); duplicates and points on hull edges
    are dropped; the result does not depend on the input order. Degenerate input: one
    distinct point gives ``[p]``; collinear points give the two extreme points
    ``[min, max]``. Raises :class:`DegenerateError` for no points and
    :class:`InvalidShapeError` for malformed points.

    Input whose coordinates are all binary64 values (a float array, or floats and ints
    up to 2^53) takes the filtered path (:func:`convex_hull_indices`): Akl-Toussaint
    discarding (a box, then a fan of cones from a point inside the extreme points'
    polygon; only points certainly strictly inside it are dropped) and a vectorised
    monotone chain, all decided by the exact
    :func:`~exactgeo.predicates.orient2d` stages; other input (rationals, decimal
    strings, large ints) the exact ``fmpq`` monotone chain. Both are exact.
    """
    pts, X = _hull_input(points)
    if X is not None:
        idx = _hull_indices_float(X)
        return [(_q(x), _q(y)) for x, y in X[idx].tolist()]
    return [pts[i] for i in _hull_indices_exact(pts)]


def convex_hull_indices(points) -> np.ndarray:
    """Indices (int array) into ``points`` of the vertices of :func:`convex_hull`. Exact.

    Same order as :func:`convex_hull` (counter-clockwise from the lexicographically
    smallest vertex); among duplicate points the first occurrence is reported. Same
    input and errors as :func:`convex_hull`. For a float array of shape (n, 2) it works
    without building any ``fmpq`` unless a turn cannot be decided by the float filter
    and the adaptive stage.
    """
    pts, X = _hull_input(points)
    if X is not None:
        return _hull_indices_float(X)
    return np.asarray(_hull_indices_exact(pts), dtype=np.intp)


def _q(x: float) -> fmpq:
    n, d = x.as_integer_ratio()
    return fmpq(n, d)


def _hull_input(points):
    """``(pts, X)``: X a finite float64 array (n, 2) when every coordinate is exactly a
    binary64 number (pts is then None), else X None and pts the exact points."""
    if isinstance(points, np.ndarray):
        X = _float_array(points)
        if X is not None:
            if len(X) == 0:
                raise DegenerateError("convex_hull: no points given")
            return None, X
        seq = list(points)
    else:
        try:
            seq = list(points)
        except TypeError:
            raise InvalidShapeError("convex_hull: expected an iterable of (x, y) points") from None
        X = _float_list(seq)
        if X is not None:
            return None, X
    if not seq:
        raise DegenerateError("convex_hull: no points given")
    try:
        pts = [as_point(p) for p in seq]
    except TypeError:
        raise InvalidShapeError("convex_hull: expected an iterable of (x, y) points") from None
    return pts, None


def _float_array(a: np.ndarray):
    if a.ndim != 2 or a.shape[1] != 2:
        if a.size == 0:
            return np.empty((0, 2))
        return None
    k = a.dtype.kind
    if k == "f" and a.dtype.itemsize <= 8:
        X = np.ascontiguousarray(a, dtype=np.float64)
    elif k in "iu" and (a.size == 0 or (int(a.max()) <= _TWO53 and int(a.min()) >= -_TWO53)):
        X = a.astype(np.float64)
    else:
        return None
    if not np.isfinite(X).all():
        bad = int(np.flatnonzero(~np.isfinite(X).all(axis=1))[0])
        raise InvalidNumberError(f"convex_hull: point {bad} must have finite coordinates, got {X[bad].tolist()}")
    return X


def _float_list(seq):
    """A float64 array for a list of pairs of floats / ints up to 2^53, else None."""
    if not seq:
        return None
    try:
        if set(map(len, seq)) != {2}:
            return None  # the exact path raises the precise error
        types = set(map(type, _chained.from_iterable(seq)))
    except TypeError:
        return None
    if not types <= {float, int, np.float64}:
        return None
    if int in types and not all(-_TWO53 <= c <= _TWO53 for p in seq for c in p if type(c) is int):
        return None
    try:
        X = np.fromiter(_chained.from_iterable(seq), dtype=np.float64, count=2 * len(seq)).reshape(-1, 2)
    except (ValueError, TypeError):
        return None
    if not np.isfinite(X).all():
        return None  # the exact path raises the precise error
    return X


def _hull_indices_exact(pts) -> list[int]:
    """Monotone chain on exact points (any numbers), with exact orientation values."""
    order = sorted(range(len(pts)), key=pts.__getitem__)
    uniq = [order[0]]
    for i in order[1:]:
        if pts[i] != pts[uniq[-1]]:
            uniq.append(i)
    if len(uniq) == 1:
        return uniq

    def chain(seq):
        out: list = []
        for i in seq:
            while len(out) >= 2 and _orient(pts[out[-2]], pts[out[-1]], pts[i]) <= 0:
                out.pop()
            out.append(i)
        return out

    return chain(uniq)[:-1] + chain(uniq[::-1])[:-1]


def _scalar_chain(X, seq) -> list[int]:
    """Sequential monotone chain over the rows ``seq`` of X (Python floats, exact turns)."""
    pts = X[seq].tolist()
    out: list = []
    for j, p in enumerate(pts):
        while len(out) >= 2 and orient2d(pts[out[-2]], pts[out[-1]], p) <= 0:
            out.pop()
        out.append(j)
    return [int(seq[j]) for j in out]


def _sorted_unique(X, idx) -> np.ndarray:
    """The rows ``idx`` (increasing) of X in lexicographic order, first occurrence of each
    point (ties in x ordered by y then by index; equal points keep the first)."""
    x = X[:, 0].take(idx)
    order = np.argsort(x)
    xs = x[order]
    eq = xs[1:] == xs[:-1]
    if eq.any():
        tied = np.zeros(len(idx), dtype=bool)
        tied[1:] |= eq
        tied[:-1] |= eq
        T = np.flatnonzero(tied)
        gid = np.cumsum(np.concatenate(([True], ~eq)))
        sub = order[T]
        order[T] = sub[np.lexsort((sub, X[:, 1].take(idx[sub]), gid[T]))]
    idx = idx[order]
    if len(idx) > 1:
        P = X.take(idx, axis=0)
        new = np.empty(len(idx), dtype=bool)
        new[0] = True
        np.not_equal(P[1:, 0], P[:-1, 0], out=new[1:])
        new[1:] |= P[1:, 1] != P[:-1, 1]
        idx = idx[new]
    return idx


def _vector_chain(Xs) -> np.ndarray:
    """One monotone chain over the rows of Xs (lexicographically increasing for the lower
    chain, decreasing for the upper), by rounds of simultaneous removals; returns the
    kept row positions.

    Invariant: the chain keeps its first and last point, and a point is removed only when
    its turn with its current neighbours is not strictly left (exact sign), so it is not a
    vertex of this chain (a run of such points is a convex arc above the chord joining the
    kept neighbours). Only the kept neighbours of removed points are re-tested. Stops when
    every turn is a strict left turn.
    """
    chain = np.arange(len(Xs))
    dirty = np.ones(len(chain), dtype=bool)
    dirty[0] = dirty[-1] = False
    for _ in range(_MAX_ROUNDS):
        pos = np.flatnonzero(dirty)
        if len(pos) == 0:
            return chain
        c = chain[pos]
        s = _orient2d_float_points(
            Xs.take(chain[pos - 1], axis=0), Xs.take(c, axis=0), Xs.take(chain[pos + 1], axis=0)
        )
        rem = pos[s <= 0]
        if len(rem) == 0:
            return chain
        keep = np.ones(len(chain), dtype=bool)
        keep[rem] = False
        left = np.cumsum(keep)[rem] - 1  # new index of the kept left neighbour
        chain = chain[keep]
        dirty = np.zeros(len(chain), dtype=bool)
        dirty[left] = True
        dirty[np.minimum(left + 1, len(chain) - 1)] = True
        dirty[0] = dirty[-1] = False
    return np.asarray(_scalar_chain(Xs, chain), dtype=np.intp)


def _candidate_polygon(X, cand):
    """The exact hull (CCW, a (k, 2) array) of the candidate extreme points, or None when
    it has fewer than 3 vertices."""
    seq = _sorted_unique(X, cand)
    if len(seq) < 3:
        return None
    H = _scalar_chain(X, seq)[:-1] + _scalar_chain(X, seq[::-1])[:-1]
    return X[H] if len(H) >= 3 else None


def _interior_box(V):
    """An axis-parallel box strictly inside the convex polygon V (CCW, strictly convex):
    a heuristic box whose four corners are checked with exact orient2d against every
    edge (the closed box is then inside the open polygon), or None."""
    # heuristic box from the diagonal extremes, shrunk about its centre
    x = np.sort(V[:, 0])
    y = np.sort(V[:, 1])
    xl, xh = float(x[1]), float(x[-2])
    yl, yh = float(y[1]), float(y[-2])
    if not (xl < xh and yl < yh):
        return None
    cx, cy = 0.5 * xl + 0.5 * xh, 0.5 * yl + 0.5 * yh
    for t in (1.0 - 2.0**-20, 1.0 - 2.0**-10, 0.99, 0.97, 0.93, 0.85, 0.7, 0.5):
        hx, hy = t * (0.5 * xh - 0.5 * xl), t * (0.5 * yh - 0.5 * yl)
        box = (cx - hx, cy - hy, cx + hx, cy + hy)
        corners = np.array([[box[0], box[1]], [box[2], box[1]], [box[2], box[3]], [box[0], box[3]]])
        if not np.isfinite(corners).all():
            return None
        k = len(V)
        E0 = np.repeat(V, 4, axis=0)
        E1 = np.repeat(np.roll(V, -1, axis=0), 4, axis=0)
        C = np.tile(corners, (k, 1))
        if (_orient2d_float_points(E0, E1, C) > 0).all():
            return box
    return None


def _inner_centre(V):
    """A float point strictly inside the convex polygon V (CCW, strictly convex),
    certified with exact orient2d against every edge, or None."""
    with np.errstate(all="ignore"):
        c = np.array([[float(np.mean(V[:, 0])), float(np.mean(V[:, 1]))]])
    if not np.isfinite(c).all():
        return None
    if (_orient2d_float_points(V, np.roll(V, -1, axis=0), c) > 0).all():
        return c
    return None


def _inside_fan(V, c, P, i=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which rows of P (m, 2) are certainly strictly inside the convex polygon V (CCW,
    strictly convex), given c strictly inside V. Exact. Returns ``(inside, i, D)``: also
    each row's cone i and a float value D of ``orient(v_i, v_{i+1}, p)`` (not certified:
    only to pick new candidates).

    The fan of cones ``K_i = {c + a (v_i - c) + b (v_{i+1} - c) : a, b >= 0}`` covers the
    plane; a point of ``K_i`` strictly left of the edge ``v_i v_{i+1}`` lies in the
    triangle ``c v_i v_{i+1}`` off that edge, so strictly inside V (the other two sides
    are chords from an interior point). Each point is given a cone by a float angle (a
    guess, or the cones ``i`` given: a wrong guess only fails the test below), then three
    exact orient2d signs decide: ``orient(c, v_i, p) >= 0``, ``orient(c, v_{i+1}, p) <= 0``
    and ``orient(v_i, v_{i+1}, p) > 0`` (the last two only where the first holds).
    """
    k = len(V)
    if i is None:
        with np.errstate(all="ignore"):
            av = np.arctan2(V[:, 1] - c[0, 1], V[:, 0] - c[0, 0])
            ap = np.arctan2(P[:, 1] - c[0, 1], P[:, 0] - c[0, 0])
        order = np.argsort(av)
        i = order[(np.searchsorted(av[order], ap, side="right") - 1) % k]
    A = V.take(i, axis=0)
    B = V.take((i + 1) % k, axis=0)
    inside = _orient2d_float_points(A, B, P) > 0
    with np.errstate(all="ignore"):  # a float guess of the edge's orientation value
        D = (B[:, 0] - A[:, 0]) * (P[:, 1] - A[:, 1]) - (B[:, 1] - A[:, 1]) * (P[:, 0] - A[:, 0])
    sel = np.flatnonzero(inside)
    if len(sel):
        Ps, As, Bs = P.take(sel, axis=0), A.take(sel, axis=0), B.take(sel, axis=0)
        ok = (_orient2d_float_points(c, As, Ps) >= 0) & (_orient2d_float_points(c, Bs, Ps) <= 0)
        inside[sel[~ok]] = False
    return inside, i, D


def _fan_filter(X, cand, V, keep) -> np.ndarray:
    """The rows of ``keep`` left after discarding points certainly strictly inside the
    hull of the candidates (``V``, their exact hull), refined quickhull-style: each round
    adds, per edge of V, the point farthest beyond it (a float guess; any choice is sound,
    the candidates being input points whose hull is computed exactly), then discards by
    the fan test (:func:`_inside_fan`); a round whose probe of evenly spaced points is
    mostly not inside is skipped (the choice only changes the work, never the hull). The
    candidates are always kept (they lie on V's
    boundary, where the test would only cost exact stages). Points strictly inside the
    hull of some input points are not hull vertices, so discarding them is exact."""
    is_cand = np.zeros(len(X), dtype=bool)
    is_cand[cand] = True
    for _ in range(_FAN_ROUNDS):
        if V is None or len(keep) <= _EDGE_FILTER_MIN:
            break
        c = _inner_centre(V)
        if c is None:
            break
        rest = keep[~is_cand[keep]]
        if len(rest) > 8 * _FAN_PROBE:
            # a probe of evenly spaced rows first: when few of them are inside (points
            # near the hull: a circle, an annulus), the full test would discard little
            probe = rest[:: len(rest) // _FAN_PROBE]
            if 4 * np.count_nonzero(_inside_fan(V, c, X.take(probe, axis=0))[0]) < len(probe):
                break
        inside, i, D = _inside_fan(V, c, X.take(rest, axis=0))
        out = ~inside
        rest, i, D = rest[out], i[out], D[out]
        is_kept = is_cand.copy()
        is_kept[rest] = True
        keep = np.flatnonzero(is_kept)
        if len(rest) == 0 or 4 * len(rest) > 3 * len(out):
            break  # nothing left, or most points are near the hull (a circle): stop
        order = np.lexsort((D, i))  # per cone, the most negative D first
        i_s = i[order]
        first = order[np.flatnonzero(np.concatenate(([True], i_s[1:] != i_s[:-1])))]
        new = rest[first[D[first] < 0]]
        if len(new) == 0:
            break
        is_cand[new] = True
        cand = np.flatnonzero(is_cand)
        V = _candidate_polygon(X, cand)
    return keep


def _hull_indices_float(X) -> np.ndarray:
    """Exact hull vertex indices of a finite float64 array (n, 2) (see convex_hull)."""
    n = len(X)
    if n <= _SMALL_HULL:
        seq = _sorted_unique(X, np.arange(n))
        if len(seq) == 1:
            return seq
        return np.asarray(_scalar_chain(X, seq)[:-1] + _scalar_chain(X, seq[::-1])[:-1], dtype=np.intp)
    x, y = X[:, 0], X[:, 1]
    with np.errstate(all="ignore"):
        s, d = x + y, x - y  # only to pick candidate extreme points (any choice is sound)
    cand = np.unique(
        np.array(
            [x.argmin(), x.argmax(), y.argmin(), y.argmax(), s.argmin(), s.argmax(), d.argmin(), d.argmax()]
        )
    )
    V = _candidate_polygon(X, cand)
    box = None if V is None else _interior_box(V)
    if box is None:
        keep = np.arange(n)
    else:
        # Akl-Toussaint: points in the closed box are interior points of the hull of the
        # candidates, so not vertices; exact comparisons of floats
        inside = (x >= box[0]) & (x <= box[2]) & (y >= box[1]) & (y <= box[3])
        keep = np.flatnonzero(~inside)
    keep = _fan_filter(X, cand, V, keep)
    seq = _sorted_unique(X, keep)
    if len(seq) == 1:
        return seq
    Xs = X.take(seq, axis=0)  # sorted copy: the chain rounds then read it in increasing order
    m = len(seq)
    lower = _vector_chain(Xs)
    upper = (m - 1) - _vector_chain(Xs[::-1])
    return seq[np.concatenate([lower[:-1], upper[:-1]])]
