"""The figure of ``pathval margin --plot``: the path class against the scale factor.

Drawing only (floats for display): one panel per search (all sources together, then each
source alone with ``--per-source``); every verified scale is a dot at the height of its
class, the search's probes large, the scan's small; the margin ``s`` and the scale just
above it are marked by vertical lines.
"""

from __future__ import annotations

from ..report.path_report import exact_text
from .results import MarginReport
from .scaling import SOURCE_NAMES
from ..report.plot import CLASS_COLORS, require_matplotlib

__all__ = ["plot_margin", "CLASS_ROWS"]

#: The rows of the class axis, bottom to top.
CLASS_ROWS = ("free", "compliant", "guarded", "ambiguous", "invalid", "error")
_OTHER_COLORS = {"invalid": "#7f7f7f", "error": "#000000"}


def _row(p) -> str:
    return p.path_class if p.status in ("feasible", "infeasible") else p.status


def _panel(ax, r, title, rows):
    for group, size, alpha in ((r.scan, 14, 0.55), (r.probes, 44, 1.0)):
        for p in group:
            row = _row(p)
            ax.scatter([float(p.scale)], [rows.index(row)], s=size, alpha=alpha,
                       color=CLASS_COLORS.get(row, _OTHER_COLORS.get(row, "#000000")),
                       zorder=3, edgecolors="none")
    if r.lo is not None:
        ax.axvline(float(r.lo.scale), color="#2ca02c", ls="--", lw=1,
                   label=f"s = {exact_text(r.lo.scale)} ({r.lo.path_class})")
    if r.hi is not None:
        ax.axvline(float(r.hi.scale), color="#d62728", ls=":", lw=1.2,
                   label=f"above: {exact_text(r.hi.scale)} ({_row(r.hi)})")
    ax.axvline(1.0, color="#999999", lw=0.8, zorder=1)
    ax.set_yticks(range(len(rows)), rows)
    ax.set_ylim(-0.5, len(rows) - 0.5)
    ax.set_title(title, fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    if r.lo is not None or r.hi is not None:
        ax.legend(loc="upper left", fontsize=8)


def plot_margin(report: MarginReport, filename: str) -> str:
    """Write the class-against-scale figure of ``report`` to ``filename``; return it."""
    plt = require_matplotlib()
    panels = [("all sources together", report.joint)]
    panels += [(SOURCE_NAMES[k] + " alone", r)
               for k, r in report.per_source.items() if not r.absent]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8.5, 2.4 * len(panels) + 0.6),
                             squeeze=False)
    seen = {_row(p) for _, r in panels for p in r.probes + r.scan}
    rows = [c for c in CLASS_ROWS if c in CLASS_ROWS[:4] or c in seen]
    for ax, (title, r) in zip(axes[:, 0], panels):
        _panel(ax, r, title, rows)
    axes[-1, 0].set_xlabel("scale factor of the uncertainty bounds (1 = the task as given)")
    fig.suptitle(f"{report.task_name}: path class against scale", fontsize=11)
    fig.tight_layout()
    fig.savefig(filename, dpi=110)
    plt.close(fig)
    return filename
