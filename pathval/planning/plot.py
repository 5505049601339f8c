"""The figure of ``pathval plan --plot``: the planner's tree and the path over the scene.

Drawing only (floats). The edges of OMPL's planner data (the reference point of each
state), the planned path (its samples coloured by their certified class) or the best path
found with its blocking pieces in red, the object outline at the path's configurations,
the start and the goal.
"""

from __future__ import annotations

from ..report.plot import CLASS_COLORS, object_outline, require_matplotlib, set_view

__all__ = ["plot_plan"]


def _panel(ax, result, cs, outlines, legend):
    from matplotlib.patches import Polygon

    task = result.task
    verts, edges = result.tree
    for ob in task.obstacles:
        ax.add_patch(Polygon([(float(x), float(y)) for x, y in ob.vertices], closed=True,
                             facecolor="#c8c8c8", edgecolor="#505050", lw=1.0, zorder=1))
    for k, (i, j) in enumerate(edges):
        a, b = verts[i], verts[j]
        ax.plot([a[0], b[0]], [a[1], b[1]], color="#9ecae1", lw=0.6, zorder=2,
                label="planner tree (reference point)" if k == 0 else None)
    ax.plot([c[0] for c in cs], [c[1] for c in cs], "-", color="#303030", lw=1.0, zorder=3,
            label="certified path" if result.certified else "best path found")
    seen = set()
    for r in result.report.configurations:
        c = r.configuration
        lab = r.cls if r.cls not in seen else None
        seen.add(r.cls)
        ax.plot([float(c[0])], [float(c[1])], "o", ms=2.5, color=CLASS_COLORS.get(r.cls, "k"),
                zorder=4, label=lab)
    for k, b in enumerate(x for x in result.blocking if x["kind"] == "piece"):
        ax.plot([b["start"][0], b["end"][0]], [b["start"][1], b["end"][1]], color="#d62728",
                lw=3, zorder=5, label="blocking piece" if k == 0 else None)
    if outlines:
        step = max(1, len(cs) // outlines)
        for c in cs[::step] + cs[-1:]:
            ax.add_patch(Polygon(object_outline(task, c), closed=True, fill=False, lw=0.8,
                                 edgecolor="#1f77b4", alpha=0.7, zorder=4))
    ax.plot([cs[0][0]], [cs[0][1]], "s", color="k", ms=6, zorder=6, label="start")
    ax.plot([cs[-1][0]], [cs[-1][1]], "*", color="k", ms=10, zorder=6, label="goal")
    if legend:
        ax.legend(loc="best", fontsize=8)


def plot_plan(result, filename, *, outlines: int = 4) -> str:
    """Draw ``result`` (a :class:`~pathval.planning.planner.PlanResult`) to ``filename``:
    the scene with the path and the object outline along it, and a zoom on the
    planner's tree; returns ``filename``."""
    plt = require_matplotlib()
    task = result.task
    verts = result.tree[0]
    cs = [tuple(float(v) for v in c) for c in task.path.configurations]
    scene = [p for c in cs for p in object_outline(task, c)]
    tree = [(c[0], c[1]) for c in cs] + [(v[0], v[1]) for v in verts]
    fig, (ax, az) = plt.subplots(1, 2, figsize=(13, 6.2), dpi=100)
    try:
        _panel(ax, result, cs, outlines, legend=False)
        set_view(ax, scene, pad_frac=0.08, min_pad=8e-5)
        ax.set_title("scene: the path and the object along it", fontsize=9)
        _panel(az, result, cs, 0, legend=True)
        set_view(az, tree, pad_frac=0.08, min_pad=8e-5)
        az.set_title("zoom: the planner's tree and the path of the reference point "
                     "(samples coloured by class)", fontsize=9)
        verdict = (f"certified {result.report.path_class}" if result.certified
                   else "NO certified path")
        fig.suptitle(f"{task.name}: {result.planner}, {len(verts)} tree states, {verdict} "
                     f"({result.time:.1f} s)", fontsize=11)
        fig.tight_layout()
        fig.savefig(filename)
    finally:
        plt.close(fig)
    return str(filename)
