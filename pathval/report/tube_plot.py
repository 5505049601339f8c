"""The reachable tube drawn over a scene (matplotlib; floats, display only).

A piece of the tube (:class:`pathval.tube.model.TubePiece`) bounds the deviation
``(dx, dy, dθ)`` of the object's reference point from the nominal configuration over the
piece of path ``[start, end]``. Its *swept region* is where the reference point may be: the
nominal reference point moves along straight lines between the path's configurations, so
over each straight part ``[p, q]`` of the piece the region is the convex hull of the
``(dx, dy)`` box placed at ``p`` and at ``q`` (the union of the two boxes and the hull
between them). :func:`draw_swept` draws these regions as light polygons;
:func:`draw_tube` adds the object outline at the nominal configuration and at the eight
corners of the deviation box on about eight pieces. Pieces that are not certified
motion (``possible_jam``, or at and after the tube's ``failure``) are drawn in another
colour.

The tube is read by its attributes only (``pieces``, ``failure``; a piece's ``start``,
``end``, ``deviation``, ``possible_jam``; a path point's ``segment`` and ``t``).
"""

from __future__ import annotations

import math


__all__ = ["TUBE_COLORS", "nominal_at", "swept_polygons", "draw_swept", "draw_tube",
           "tube_points"]

#: ``(face, edge)`` colours of the swept region: certified pieces, and the pieces with a
#: possible jam or at and after the tube's failure.
TUBE_COLORS = {"certified": ("#dbe9f6", "#7fb2dc"), "uncertain": ("#fbd9c9", "#e7895f")}


def nominal_at(task, point) -> tuple[float, float, float]:
    """The nominal configuration (floats) at a path point: segment ``point.segment`` of
    the path at the fraction ``point.t`` (the command is constant along a segment)."""
    return _configuration(task, point.segment, float(point.t))


def _configuration(task, k: int, t: float) -> tuple[float, float, float]:
    cs = task.path.configurations
    if k >= len(cs) - 1:
        return tuple(float(v) for v in cs[-1])
    return tuple(float(a) + t * (float(b) - float(a)) for a, b in zip(cs[k], cs[k + 1]))


def _piece_configurations(task, piece) -> list[tuple]:
    """The nominal configurations where the piece's straight parts begin and end: its
    start, the path's configurations strictly inside it, its end."""
    cs = task.path.configurations
    out = [nominal_at(task, piece.start)]
    last = min(piece.end.segment, len(cs) - 1)
    for k in range(piece.start.segment + 1, last + 1):
        out.append(tuple(float(v) for v in cs[k]))
    out.append(nominal_at(task, piece.end))
    return out


def _hull(points) -> list[tuple[float, float]]:
    """The convex hull of float points, counter-clockwise (monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def swept_polygons(task, piece) -> list[list[tuple[float, float]]]:
    """The swept region of ``piece`` (module docstring): one convex polygon per straight
    part of the nominal path over the piece."""
    (x0, x1), (y0, y1) = ((float(d.lo), float(d.hi)) for d in piece.deviation[:2])
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    confs = _piece_configurations(task, piece)
    polys = []
    for p, q in zip(confs, confs[1:]):
        if polys and p == q:
            continue
        polys.append(_hull([(c[0] + dx, c[1] + dy) for c in (p, q) for dx, dy in corners]))
    return polys


def _uncertain(tube, piece) -> bool:
    f = getattr(tube, "failure", None)
    return bool(piece.possible_jam) or (f is not None and piece.start >= f.at)


def tube_points(task, tube) -> list[tuple[float, float]]:
    """Every vertex of the swept regions (to fit a view around the tube)."""
    return [v for piece in tube.pieces for poly in swept_polygons(task, piece) for v in poly]


def draw_swept(ax, task, tube, *, zorder: float = 0.5) -> int:
    """Draw the swept region of every piece of ``tube`` onto ``ax``: light filled polygons
    (opaque, so overlaps do not darken; below the obstacles) with thin edges over the
    obstacles; the number of polygons drawn."""
    labels = {"certified": "reachable tube (reference point)",
              "uncertain": "reachable tube: possible jam or not certified"}
    drawn = 0
    for piece in tube.pieces:
        kind = "uncertain" if _uncertain(tube, piece) else "certified"
        face, edge = TUBE_COLORS[kind]
        for poly in swept_polygons(task, piece):
            if len(poly) < 3:
                poly = poly + poly[:1] * (3 - len(poly))
            xs, ys = [v[0] for v in poly], [v[1] for v in poly]
            ax.fill(xs, ys, facecolor=face, edgecolor="none", zorder=zorder,
                    label=labels.pop(kind, None))
            ax.fill(xs, ys, fill=False, edgecolor=edge, lw=0.4, alpha=0.8,
                    zorder=zorder + 1.0)
            drawn += 1
    return drawn


def _mid(task, piece) -> tuple[float, float, float]:
    """The nominal configuration to draw the piece's outlines at: its middle when it lies
    on one segment, else its start."""
    a, b = piece.start, piece.end
    if a.segment == b.segment:
        return _configuration(task, a.segment, (float(a.t) + float(b.t)) / 2)
    return nominal_at(task, a)


def _corner_configurations(c, deviation) -> list[tuple]:
    """``c`` plus each of the eight corners of the deviation box (floats)."""
    bounds = [(float(d.lo), float(d.hi)) for d in deviation]
    return [(c[0] + dx, c[1] + dy, c[2] + dth)
            for dx in bounds[0] for dy in bounds[1] for dth in bounds[2]]


def _outline(ax, task, c, edge, **style) -> None:
    """The nominal object polygon placed at ``c`` (``t + R(θ) b``), unfilled."""
    co, si = math.cos(c[2]), math.sin(c[2])
    pts = [(c[0] + co * float(x) - si * float(y), c[1] + si * float(x) + co * float(y))
           for x, y in task.object.vertices]
    ax.fill([p[0] for p in pts], [p[1] for p in pts], fill=False, edgecolor=edge, **style)


def draw_tube(ax, task, tube, *, outlines: int = 8, zorder: float = 0.5) -> int:
    """Draw ``tube`` onto ``ax`` (an existing matplotlib axes): the swept regions
    (:func:`draw_swept`) and, on every k-th piece (k such that about ``outlines`` pieces
    get them), the object outline at the nominal configuration and, lighter, at the eight
    corners of the piece's deviation box (in the piece's colour); the number of polygons
    and outlines drawn."""
    drawn = draw_swept(ax, task, tube, zorder=zorder)
    pieces = list(tube.pieces)
    if not pieces or outlines <= 0:
        return drawn
    k = max(1, math.ceil(len(pieces) / outlines))
    label = "object: nominal and at the tube's corners"
    for piece in pieces[::k]:
        edge = TUBE_COLORS["uncertain" if _uncertain(tube, piece) else "certified"][1]
        c = _mid(task, piece)
        for corner in _corner_configurations(c, piece.deviation):
            _outline(ax, task, corner, edge, lw=0.4, alpha=0.45, zorder=zorder + 1.2)
            drawn += 1
        _outline(ax, task, c, edge, lw=0.9, alpha=0.9, zorder=zorder + 1.3, label=label)
        label = None
        drawn += 1
    return drawn
