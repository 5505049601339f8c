"""The figure of ``pathval simulate --plot``: rollouts over the scene (matplotlib).

Drawing only (floats). Two panels: the scene with the nominal path, the traces of the
object's reference point in every kept rollout (grey: succeeded, red: failed; a rollout
re-run at smaller steps is drawn at the finest step it ran) and the
realized object outlines at the end of a few rollouts; and a zoom on the places where
rollouts started touching an obstacle (orange dots: the contact points), with the
realized object outlines there (or on the path's end when no rollout touched). When the
rollouts were checked against a reachable tube (``report.tube``), both panels show its
swept region under the traces (:func:`pathval.report.tube_plot.draw_swept`: the nominal
reference point plus each piece's ``(dx, dy)`` box, light; a piece with a possible jam or
past the tube's failure in another colour).
"""

from __future__ import annotations

from ..report.plot import outline_bbox, require_matplotlib, set_view
from ..report.tube_plot import draw_swept, tube_points
from .realization import compose_pose, place_points

__all__ = ["plot_rollouts"]


def _panel(ax, task, report, outlines, dots=False, at_contact=False):
    from matplotlib.patches import Polygon

    for ob in task.obstacles:
        ax.add_patch(Polygon([(float(x), float(y)) for x, y in ob.vertices], closed=True,
                             facecolor="#c8c8c8", edgecolor="#505050", lw=1.0, zorder=1))
    tube = getattr(report, "tube", None)
    if tube is not None:
        draw_swept(ax, task, tube)
    nominal = [(float(c[0]), float(c[1])) for c in task.path.configurations]
    ax.plot([p[0] for p in nominal], [p[1] for p in nominal], "--", color="#1f77b4", lw=1.2,
            zorder=4, label="nominal path (reference point)")
    ok_label = fail_label = True
    for r in report.kept:
        tr = r.trajectory
        # the actual object's reference point: measured configuration ∘ grasp error
        pts = [compose_pose(row[1:], r.realization.grasp) for row in tr]
        color, z = ("#d62728", 6) if not r.succeeded else ("#707070", 3)
        lab = None
        if r.succeeded and ok_label:
            lab, ok_label = "rollout (succeeded)", False
        elif not r.succeeded and fail_label:
            lab, fail_label = "rollout (failed)", False
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=color, lw=0.7, alpha=0.6,
                zorder=z, label=lab)
    if dots:
        pts = [ev.point for r in report.kept for ev in r.events
               if ev.kind == "contact" and ev.point]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", ms=3, color="#ff7f0e",
                    zorder=7, label="contact point (contact begins)")
    drawn = 0
    for r in report.kept:
        if drawn >= outlines:
            break
        firsts = [ev for ev in r.events if ev.kind == "contact"]
        if at_contact and not firsts and any(x.events for x in report.kept):
            continue
        drawn += 1
        end = firsts[0].configuration if (at_contact and firsts) else tuple(r.trajectory[-1, 1:])
        poly = place_points(end, r.realization.body_vertices())
        ax.add_patch(Polygon(poly, closed=True, fill=False, lw=0.6, alpha=0.5,
                             edgecolor="#d62728" if not r.succeeded else "#2ca02c", zorder=5))


def plot_rollouts(report, filename, *, outlines: int = 12) -> str:
    """Draw the kept rollouts of ``report`` (a :class:`SimulationReport`) over the scene
    to ``filename``; returns ``filename``."""
    plt = require_matplotlib()
    task = report.task
    scene = [(float(x), float(y)) for c in task.path.configurations
             for x, y in place_points(tuple(float(v) for v in c),
                                      [(float(a), float(b)) for a, b in task.object.vertices])]
    if getattr(report, "tube", None) is not None:
        scene += tube_points(task, report.tube)
    focus = [ev.point for r in report.kept for ev in r.events
             if ev.kind in ("contact", "penetration") and ev.point]
    if not focus:
        last = tuple(float(v) for v in task.path.configurations[-1])
        focus = place_points(last, [(float(a), float(b)) for a, b in task.object.vertices])
    fig, (ax, az) = plt.subplots(1, 2, figsize=(13, 6.2), dpi=100,
                                 gridspec_kw={"width_ratios": [1, 1.2]})
    try:
        _panel(ax, task, report, outlines)
        set_view(ax, scene, pad_frac=0.12, min_pad=0.5)
        ax.set_title("scene, nominal path and rollouts", fontsize=9)
        _panel(az, task, report, outlines, dots=True, at_contact=True)
        x0, x1, y0, y1 = outline_bbox(focus)
        span = max(x1 - x0, y1 - y0, 8 * report.tolerances.goal)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        set_view(az, [(cx - span / 2, cy - span / 2), (cx + span / 2, cy + span / 2)],
              pad_frac=0.1, min_pad=0.0)
        az.set_title("zoom on the contacts (object outlines where contact begins)", fontsize=9)
        az.legend(loc="best", fontsize=8)
        failed = len(report.failures)
        nc = len(getattr(report, "not_converged", ()))
        fig.suptitle(f"{task.name}: {report.rollouts} rollouts, {report.succeeded} succeeded, "
                     f"{failed} failed" + (f", {nc} not converged" if nc else "")
                     + f"; certified {report.path_class}", fontsize=11)
        fig.tight_layout()
        fig.savefig(filename)
    finally:
        plt.close(fig)
    return str(filename)
