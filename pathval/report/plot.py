"""Figures of a task, its evaluated path and one contact (matplotlib, a runtime dependency).

Drawing only: every number is converted to float for display and nothing here takes part
in a certified answer. matplotlib is imported lazily with the non-interactive Agg backend;
when it is missing, :func:`require_matplotlib` raises :class:`PlotUnavailable` with the
one-line message :data:`MATPLOTLIB_MESSAGE` saying what to install (a bad-input error:
exit code 2).

* :func:`plot_path` -- the scene, the sampled path coloured by configuration class, the
  object outline at the blocking configurations, legend, equal axes, the path class in the
  title; written to a file. When the evaluation carries a reachable tube (a non-None
  ``tube`` attribute), its swept region and outlines are drawn under the path
  (:func:`pathval.report.tube_plot.draw_tube`).
* the drawing tools of every figure (here and in :mod:`pathval.report.contact_plot`, the
  figures of one contact, and the figures of ``margin``, ``plan`` and ``simulate``):
  :func:`require_matplotlib`, :func:`check_drawable`, :func:`object_outline`,
  :func:`draw_obstacles`, :func:`draw_outline`, :func:`set_view`, ...
"""

from __future__ import annotations

import math

from exactgeo.numbers import format_number

from ..errors import InputError
from .tube_plot import draw_tube, tube_points

__all__ = [
    "PlotUnavailable",
    "CLASS_COLORS",
    "require_matplotlib",
    "object_outline",
    "outline_bbox",
    "set_view",
    "nominal_contact_frame",
    "plot_path",
    "check_drawable",
    "float_point",
    "unit_vector",
    "extent",
    "draw_obstacles",
    "draw_outline",
]

MATPLOTLIB_MESSAGE = ("plotting needs matplotlib, which is not installed: pip install "
                      "matplotlib (or pip install 'pathval[plot]')")

#: Colour of each configuration class in the figures.
CLASS_COLORS = {
    "free": "#2ca02c",
    "compliant": "#1f77b4",
    "guarded": "#ff7f0e",
    "ambiguous": "#d62728",
    "colliding": "#7b2d8e",
}

_OBSTACLE_FACE = "#c8c8c8"
_OBSTACLE_EDGE = "#505050"


class PlotUnavailable(InputError):
    """matplotlib is not installed (the message says how to install it)."""


def require_matplotlib():
    """Import matplotlib with the Agg backend and return ``matplotlib.pyplot``; raise
    :class:`PlotUnavailable` (one line) when it is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=True)
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotUnavailable(MATPLOTLIB_MESSAGE) from None
    return plt


class NotDrawable(InputError):
    """A value of the task or the command is too large (or too small and non-zero) to
    draw in floating point (exit code 2 from the command line: run without --plot)."""


#: Largest magnitude drawn (matplotlib computes in float64 and must not overflow).
DRAWABLE_MAGNITUDE = 10**100


def check_drawable(task, *extra) -> None:
    """Raise :class:`NotDrawable` naming the first value that a figure cannot hold: a
    magnitude above :data:`DRAWABLE_MAGNITUDE` (10^100), in the task's polygons, origins,
    path and step or in ``extra`` (a configuration, a command). Exact comparisons."""

    def values():
        yield "object.vertices", [x for p in task.object.vertices for x in p]
        for i, ob in enumerate(task.obstacles):
            yield f"obstacle[{i}].vertices", [x for p in ob.vertices for x in p]
            yield f"obstacle[{i}].placement.origin", list(ob.origin)
        yield "path.configurations", [x for c in task.path.configurations for x in c]
        yield "path.step", [task.path.step]
        for name, vals in extra:
            yield name, list(vals)

    for name, vals in values():
        for x in vals:
            if abs(x) > DRAWABLE_MAGNITUDE:
                raise NotDrawable(f"--plot: cannot draw {name} = {format_number(x)}: its "
                                  f"magnitude exceeds 1e100 (run without --plot)")


# ------------------------------------------------------------------ float geometry (display)


def float_point(p):
    return (float(p[0]), float(p[1]))


def object_outline(task, c) -> list[tuple[float, float]]:
    """The nominal object polygon placed at configuration ``c`` (floats, display only):
    ``world = t + R(θ) body``."""
    x, y, th = (float(v) for v in c)
    co, si = math.cos(th), math.sin(th)
    return [(x + co * bx - si * by, y + si * bx + co * by)
            for bx, by in (float_point(v) for v in task.object.vertices)]


def unit_vector(v):
    n = math.hypot(v[0], v[1])
    return (v[0] / n, v[1] / n) if n > 0 else (0.0, 0.0)


def nominal_contact_frame(task, c, contact):
    """``(p, nu)`` of ``contact`` at ``c`` without uncertainty, as floats for drawing: the
    contact point (an object vertex projected onto the obstacle edge, or the obstacle
    vertex) and the unit normal acting on the object (from the obstacle into the object,
    ``docs/conventions.md``)."""
    ob = task.obstacle(contact.obstacle)
    outline = object_outline(task, c)
    if contact.kind == "vertex-edge":
        P = outline[contact.object_feature]
        A, B = (float_point(v) for v in ob.edge(contact.obstacle_feature))
        a = (B[0] - A[0], B[1] - A[1])
        aa = a[0] ** 2 + a[1] ** 2
        lam = ((P[0] - A[0]) * a[0] + (P[1] - A[1]) * a[1]) / aa
        lam = min(1.0, max(0.0, lam))
        p = (A[0] + lam * a[0], A[1] + lam * a[1])
        nu = unit_vector((a[1], -a[0]))  # outward normal of the obstacle edge (CCW polygon)
    else:
        n = len(outline)
        U, V = outline[contact.object_feature], outline[(contact.object_feature + 1) % n]
        a = (V[0] - U[0], V[1] - U[1])
        p = float_point(ob.vertices[contact.obstacle_feature])
        nu = unit_vector((-a[1], a[0]))  # inward normal of the object edge
    return p, nu


def outline_bbox(points):
    """(x_min, x_max, y_min, y_max) of float points."""
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return min(xs), max(xs), min(ys), max(ys)


def set_view(ax, points, pad_frac=0.15, min_pad=1.0):
    """Equal-aspect limits of ``ax`` around ``points``, padded by ``pad_frac`` of the
    larger span and at least ``min_pad`` (the one view rule of every figure)."""
    x0, x1, y0, y1 = outline_bbox(points)
    pad = max(min_pad, pad_frac * max(x1 - x0, y1 - y0))
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal", adjustable="box")


def _figsize(points, width=8.5):
    """A figure size whose aspect follows the view (equal axes leave no wide margins)."""
    x0, x1, y0, y1 = outline_bbox(points)
    w, h = max(x1 - x0, 1e-9), max(y1 - y0, 1e-9)
    return (width, min(10.0, max(4.0, width * h / w + 1.3)))


def draw_obstacles(ax, task, highlight=None):
    from matplotlib.patches import Polygon

    for ob in task.obstacles:
        pts = [float_point(v) for v in ob.vertices]
        strong = highlight is None or ob.name == highlight
        ax.add_patch(Polygon(pts, closed=True, facecolor=_OBSTACLE_FACE,
                             edgecolor=_OBSTACLE_EDGE, alpha=1.0 if strong else 0.45,
                             linewidth=1.0, zorder=1))


def _label_obstacles(ax, task):
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    for ob in task.obstacles:
        pts = [float_point(v) for v in ob.vertices]
        # label at the centroid of the part of the polygon's vertices that is in view
        inside = [p for p in pts if x0 <= p[0] <= x1 and y0 <= p[1] <= y1] or pts
        cx = sum(p[0] for p in inside) / len(inside)
        cy = sum(p[1] for p in inside) / len(inside)
        cx, cy = min(max(cx, x0), x1), min(max(cy, y0), y1)
        ax.text(cx, cy, ob.name, ha="center", va="center", fontsize=8, color="#303030",
                zorder=2, clip_on=True)


def draw_outline(ax, task, c, color, lw=1.2, alpha=1.0, ls="-", label=None, zorder=3):
    from matplotlib.patches import Polygon

    ax.add_patch(Polygon(object_outline(task, c), closed=True, fill=False, edgecolor=color,
                         linewidth=lw, alpha=alpha, linestyle=ls, label=label, zorder=zorder))


# ------------------------------------------------------------------ path figure


def _spread(items, k):
    """At most k items spread evenly over the list (first and last included)."""
    n = len(items)
    if n <= k:
        return list(items)
    if k <= 1:
        return [items[0]]
    return [items[i] for i in sorted({round(j * (n - 1) / (k - 1)) for j in range(k)})]


def _draw_path_panel(ax, report, task, *, max_outlines, max_ghosts, legend):
    results = report.configurations
    draw_obstacles(ax, task)
    tube = getattr(report, "tube", None)
    if tube is not None:  # the reachable tube, when the evaluation provides it
        draw_tube(ax, task, tube)
    xs = [float(r.configuration[0]) for r in results]
    ys = [float(r.configuration[1]) for r in results]
    if len(results) > 2 and max_ghosts > 0:
        # faint outlines along the path show the swept area
        for r in _spread(results[1:-1], max_ghosts):
            draw_outline(ax, task, r.configuration, CLASS_COLORS[r.cls], lw=0.7,
                          alpha=0.3, zorder=2)
    if results:
        draw_outline(ax, task, results[0].configuration, "#606060", lw=1.0, alpha=0.7,
                      ls="--", label="object at start / end")
        draw_outline(ax, task, results[-1].configuration, "#606060", lw=1.0, alpha=0.7,
                      ls="--")
    block = list(report.blocking)
    # outlines at the blocking configurations, or at the compliant ones when none blocks
    marked = block or [r for r in results if r.cls == "compliant"]
    if marked:
        shown = _spread(marked, max_outlines)
        what = "blocking" if block else "compliant"
        for k, r in enumerate(shown):
            draw_outline(ax, task, r.configuration, CLASS_COLORS[r.cls], lw=1.4, zorder=6,
                          label=(f"object at {what} configurations ({len(shown)} of "
                                 f"{len(marked)} drawn)") if k == 0 else None)
        # nominal contact points of the marked configurations (distinct ones)
        cps = sorted({(round(p[0], 9), round(p[1], 9))
                      for r in marked for cr in r.contacts
                      for p in [nominal_contact_frame(task, r.configuration, cr.contact)[0]]})
        if cps:
            ax.scatter([p[0] for p in cps], [p[1] for p in cps], s=24, facecolor="none",
                       edgecolor="black", linewidths=1.0, zorder=9,
                       label=f"possible contact points ({what} configurations)")
    ax.plot(xs, ys, color="#808080", linewidth=0.8, zorder=7)
    _draw_pieces(ax, report)
    counts = report.counts
    for cls, color in CLASS_COLORS.items():
        pts = [(x, y) for x, y, r in zip(xs, ys, results) if r.cls == cls]
        if not pts and cls == "colliding":
            continue
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=10 if cls == "free" else 30,
                   color=color, zorder=8,
                   label=f"{cls} ({counts.get(cls, 0)})",
                   marker="o" if cls in ("free", "compliant") else "X")
    if block:
        r0 = block[0]
        ax.annotate(f"#{r0.index} {r0.cls}", (float(r0.configuration[0]),
                                               float(r0.configuration[1])),
                    xytext=(14, -16), textcoords="offset points", fontsize=8,
                    color=CLASS_COLORS[r0.cls],
                    arrowprops=dict(arrowstyle="-", color=CLASS_COLORS[r0.cls], lw=0.8),
                    zorder=10)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.grid(True, linewidth=0.3, alpha=0.5)
    if legend:
        ax.legend(loc="best", fontsize=7.5, framealpha=0.9)


def _draw_pieces(ax, report):
    """The pieces of path (the continuous motion) as thick strokes of their class's
    colour; a piece that only rotates gets a ring at its position."""
    from matplotlib.collections import LineCollection

    segs = getattr(report, "segments", ())
    if not segs:
        return
    seg_counts = report.segment_counts
    for cls, color in CLASS_COLORS.items():
        mine = [p for p in segs if p.cls == cls]
        if not mine:
            continue
        lines = [(float_point(p.start[:2]), float_point(p.end[:2])) for p in mine]
        ax.add_collection(LineCollection(lines, colors=color, linewidths=3.2, alpha=0.55,
                                         zorder=6.5, capstyle="butt",
                                         label=f"pieces {cls} ({seg_counts[cls]})"))
        still = [a for a, b in lines if a == b]
        if still and cls != "free":
            ax.scatter([a[0] for a in still], [a[1] for a in still], s=90, facecolor="none",
                       edgecolor=color, linewidths=2.0, zorder=6.5)


def _zoom_points(report, task):
    """The reference path and the nominal contact points of every sample with contacts."""
    pts = [float_point(r.configuration[:2]) for r in report.configurations]
    for r in report.configurations:
        for cr in r.contacts:
            pts.append(nominal_contact_frame(task, r.configuration, cr.contact)[0])
    return pts


def extent(points):
    x0, x1, y0, y1 = outline_bbox(points)
    return max(x1 - x0, y1 - y0)


def plot_path(report, task, filename, *, max_outlines: int = 8, max_ghosts: int = 12) -> str:
    """Draw ``task``'s scene and ``report``'s sampled path to ``filename`` (format from
    the suffix). Samples (the object's reference point) are coloured by configuration
    class; the object outline is drawn at the start, the end and at up to
    ``max_outlines`` blocking configurations (spread over them), faintly at
    ``max_ghosts`` samples along the path; the possible contacts of the first blocking
    configuration are circled; legend with counts; equal axes; the title names the path
    class. When the path and its contacts occupy a small part of the scene a second panel
    zooms on them. Returns ``filename``."""
    plt = require_matplotlib()
    check_drawable(task)
    results = report.configurations
    view_pts = []
    for r in results:
        view_pts.extend(object_outline(task, r.configuration))
    if not view_pts:
        view_pts = [float_point(v) for ob in task.obstacles for v in ob.vertices] or [(0, 0), (1, 1)]
    if getattr(report, "tube", None) is not None:
        view_pts.extend(tube_points(task, report.tube))
    zoom_pts = _zoom_points(report, task) if results else []
    zoom = bool(zoom_pts) and extent(zoom_pts) < 0.4 * extent(view_pts)
    if zoom:
        w, h = _figsize(view_pts, width=6.0)
        fig, (ax, az) = plt.subplots(1, 2, figsize=(13, max(6.0, min(h, 9.0))), dpi=110,
                                     gridspec_kw={"width_ratios": [1, 1.3]})
    else:
        fig, ax = plt.subplots(figsize=_figsize(view_pts), dpi=110)
        az = None
    try:
        _draw_path_panel(ax, report, task, max_outlines=max_outlines, max_ghosts=max_ghosts,
                         legend=az is None)
        set_view(ax, view_pts)
        _label_obstacles(ax, task)
        if az is not None:
            _draw_path_panel(az, report, task, max_outlines=max_outlines,
                             max_ghosts=max_ghosts, legend=True)
            set_view(az, zoom_pts, pad_frac=0.35, min_pad=0.5)
            _label_obstacles(az, task)
            az.set_title("zoom on the path of the reference point and its contacts",
                         fontsize=9)
            ax.set_title("scene", fontsize=9)
        feas = "feasible" if report.feasible else "NOT feasible"
        head = (f"{task.name}: path {report.path_class.upper()} ({feas}); "
                f"{len(results)} samples, step {float(task.path.step):g}")
        if az is None:
            ax.set_title(head, fontsize=11)
        else:
            fig.suptitle(head, fontsize=11)
        fig.tight_layout()
        fig.savefig(filename)
    finally:
        plt.close(fig)
    return str(filename)
