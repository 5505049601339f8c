"""Figures of one contact (matplotlib, optional): ``pathval explain --plot``.

Drawing only (floats for display; nothing here takes part in a certified answer), with the
tools of :mod:`pathval.report.plot`.

* :func:`plot_contact_world` -- on a given axes: obstacle, object outline at a
  configuration, contact point, friction cone (two rays), commanded velocity arrow.
* :func:`plot_joint_dual` -- the contacts acting together in the dual plane.
* :func:`plot_explain` -- a file with the world view and, when :mod:`pathval.report.dualplane_plot`
  provides ``plot_dual_plane``, the dual-plane view (a placeholder panel otherwise).
"""

from __future__ import annotations

import math

from exactgeo.errors import ExactGeoError

from ..contacts.enclosures import contact_geometry
from ..errors import PathvalError
from .plot import (check_drawable, draw_obstacles, draw_outline, extent,
                   nominal_contact_frame, object_outline, require_matplotlib, set_view,
                   unit_vector)

__all__ = ["plot_contact_world", "plot_joint_dual", "plot_explain", "dual_panel"]


def plot_contact_world(ax, task, c, contact, v, *, mu=None):
    """World view of ``contact`` (a BasicContact or None) at configuration ``c`` for the
    command ``v = (v_x, v_y, ω)``, drawn on the matplotlib axes ``ax``: the obstacles (the
    contact's own one emphasised), the object outline at ``c``, its reference point, the
    contact point, the friction cone as the two rays ``ν ± μ t̂`` (reaction directions on
    the object, μ the upper friction bound unless ``mu`` is given) and the commanded
    velocity as an arrow at the reference point. The view is centred on the contact point
    and the reference point. Display only (floats, no uncertainty)."""
    require_matplotlib()
    outline = object_outline(task, c)
    draw_obstacles(ax, task, highlight=None if contact is None else contact.obstacle)
    draw_outline(ax, task, c, "#1f77b4", lw=1.5, label="object at c")
    r = (float(c[0]), float(c[1]))
    ax.plot([r[0]], [r[1]], marker="+", color="#1f77b4", markersize=10, zorder=6,
            linestyle="none", label="reference point r")
    if contact is not None:
        p, nu = nominal_contact_frame(task, c, contact)
        size = max(math.hypot(p[0] - r[0], p[1] - r[1]), 1.0)
    else:
        p, nu = None, None
        size = max(extent(outline), 1.0)
    view = [r]
    if p is not None:
        t_hat = (nu[1], -nu[0])
        m = float(task.control.mu_hi if mu is None else mu)
        L = 0.6 * size
        for sgn in (1, -1):
            d = unit_vector((nu[0] + sgn * m * t_hat[0], nu[1] + sgn * m * t_hat[1]))
            ax.plot([p[0], p[0] + L * d[0]], [p[1], p[1] + L * d[1]], color="#d62728",
                    linewidth=1.4, zorder=7,
                    label=f"friction cone, mu = {m:g} (reaction on the object)" if sgn == 1 else None)
            view.append((p[0] + L * d[0], p[1] + L * d[1]))
        ax.plot([p[0], p[0] + 0.5 * L * nu[0]], [p[1], p[1] + 0.5 * L * nu[1]], color="#d62728",
                linewidth=0.8, linestyle=":", zorder=7, label="contact normal")
        ax.plot([p[0]], [p[1]], marker="o", color="#d62728", markersize=6, zorder=8,
                linestyle="none", label="contact point")
        view.append(p)
        ax.set_title(f"world: {contact.describe()}", fontsize=9)
    else:
        view.extend(outline)
        ax.set_title("world: no compatible contact", fontsize=9)
    vx, vy, om = (float(x) for x in v)
    vn = math.hypot(vx, vy)
    if vn > 0:
        A = 0.6 * size
        tip = (r[0] + A * vx / vn, r[1] + A * vy / vn)
        ax.annotate("", xy=tip, xytext=r,
                    arrowprops=dict(arrowstyle="-|>", color="#2ca02c", lw=1.8), zorder=9)
        ax.plot([], [], color="#2ca02c", lw=1.8,
                label=f"command v (|v| = {vn:.3g}, omega = {om:.3g})")
        view.append(tip)
    elif om != 0:
        ax.plot([], [], color="#2ca02c", lw=1.8, label=f"command: rotation only, omega = {om:.3g}")
    set_view(ax, view, pad_frac=0.3, min_pad=0.5)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(loc="best", fontsize=7, framealpha=0.85)
    return ax


def dual_panel(ax, task, c, contact, v):
    """The dual-plane panel from :mod:`pathval.report.dualplane_plot` when it exists, or a
    placeholder text; returns a short note saying which was drawn."""
    try:
        from .dualplane_plot import plot_dual_plane  # optional (matplotlib)
    except ImportError:
        plot_dual_plane = None
    if plot_dual_plane is None or contact is None:
        ax.set_axis_off()
        why = ("no compatible contact" if contact is None
               else "the dual-plane view is not available (pathval.report.dualplane_plot is missing)")
        ax.text(0.5, 0.5, why, ha="center", va="center", wrap=True, fontsize=10,
                transform=ax.transAxes)
        ax.set_title("dual plane", fontsize=9)
        return "placeholder"
    try:
        plot_dual_plane(ax, task, c, contact, v)
    except (PathvalError, ExactGeoError) as e:
        # the dual-plane construction has no answer here (e.g. a degenerate contact)
        ax.cla()
        ax.set_axis_off()
        ax.text(0.5, 0.5, "dual-plane view unavailable:\n" + " ".join(str(e).split()),
                ha="center", va="center", wrap=True, fontsize=9, transform=ax.transAxes)
        ax.set_title("dual plane", fontsize=9)
        return "placeholder"
    return "dual plane"


def _dual_point(w):
    """The signed dual point H(w) = (−f_y, f_x, τ) as (X, Y, sign) floats (τ != 0)."""
    tau = float(w[2])
    return (-float(w[1]) / tau, float(w[0]) / tau, 1 if tau > 0 else -1)


def plot_joint_dual(ax, task, c, contacts, v, *, note=None):
    """The friction cones of several contacts acting together in the dual plane (the
    style of the paper's Fig. 2): for each contact the dual points of its cone edges
    ``N ± μT`` (the segment between them when they have the same sign) and its contact
    point p (the pole of its π'float_point), and the dual points of the applied force ``g_A = B v``
    and of ``−g_A``: the contacts can hold the object still (both sticking) when ``−g_A``
    lies in the non-negative hull of the cones' edges. Nominal enclosure midpoints and the
    friction interval's midpoint; a cone whose edges have opposite signs passes through
    infinity (two rays) and only its edge points are drawn. Drawing only (floats)."""
    ctl = task.control
    mu = ctl.mu.mid
    pts, poles = [], []
    colors = ["tab:red", "tab:purple", "tab:brown", "tab:olive"]
    for k, ct in enumerate(contacts):
        geom = contact_geometry(task, c, ct)
        dx, dy = geom.d[0].mid, geom.d[1].mid
        nx, ny = geom.nu[0].mid, geom.nu[1].mid
        N = (nx, ny, dx * ny - dy * nx)
        T = (ny, -nx, -dx * nx - dy * ny)
        col = colors[k % len(colors)]
        ends = []
        for s, mk in ((1, "^"), (-1, "v")):
            w = tuple(a + s * mu * t for a, t in zip(N, T))
            if w[2] == 0:
                continue
            X, Y, sg = _dual_point(w)
            ends.append((X, Y, sg))
            ax.plot([X], [Y], mk, color=col, ms=7)
            ax.annotate(f"[{k}] N{'+' if s > 0 else '-'}muT ({'+' if sg > 0 else '-'})", (X, Y),
                        fontsize=7, color=col, xytext=(4, 4), textcoords="offset points")
            pts.append((X, Y))
        if len(ends) == 2 and ends[0][2] == ends[1][2]:
            ax.plot([ends[0][0], ends[1][0]], [ends[0][1], ends[1][1]], "-", color=col, lw=3,
                    alpha=0.7, label=f"[{k}] {ct.describe()}: friction cone")
        poles.append((float(dx), float(dy), col, k))
    g = (ctl.b * v[0], ctl.b * v[1], ctl.b_theta * v[2])
    for w, lab, mk in ((g, "g_A'", "*"), (tuple(-x for x in g), "-g_A'", "X")):
        if float(w[2]) != 0:
            X, Y, sg = _dual_point(w)
            ax.plot([X], [Y], mk, color="gold" if mk == "*" else "black", ms=12, mec="black")
            ax.annotate(f"{lab} ({'+' if sg > 0 else '-'})", (X, Y), fontsize=8,
                        xytext=(5, 5), textcoords="offset points")
            pts.append((X, Y))
    xs, ys = [p[0] for p in pts] or [0.0], [p[1] for p in pts] or [0.0]
    px = max(1e-9, (max(xs) - min(xs)) * 0.15)
    py = max(1e-9, (max(ys) - min(ys)) * 0.15)
    win = (min(xs) - px, max(xs) + px, min(ys) - py, max(ys) + py)
    for X, Y, col, k in poles:  # the contact points, when they fall in the window
        if win[0] <= X <= win[1] and win[2] <= Y <= win[3]:
            ax.plot([X], [Y], "o", color=col, ms=5)
            ax.annotate(f"p[{k}]", (X, Y), fontsize=7, color=col, xytext=(4, -10),
                        textcoords="offset points")
    ax.set_xlim(win[0], win[1])
    ax.set_ylim(win[2], win[3])
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.set_title("dual plane: the friction cones of the contacts acting together"
                 + (f"\n{note}" if note else ""), fontsize=9)
    ax.legend(loc="best", fontsize=7, framealpha=0.85)
    return ax


def plot_explain(task, c, contact, v, filename, *, title=None, joint=None) -> str:
    """Two panels written to ``filename``: :func:`plot_contact_world` and the dual plane
    (or a placeholder when :mod:`pathval.report.dualplane_plot` is unavailable or has no answer);
    only the world view when ``contact`` is None. ``joint``: ``(contacts, note)`` of
    contacts acting together adds a third panel (:func:`plot_joint_dual`). Returns
    ``filename``."""
    plt = require_matplotlib()
    check_drawable(task, ("--at", c), ("--velocity", v))
    a3 = None
    if contact is None:
        fig, a1 = plt.subplots(figsize=(7, 6), dpi=110)
        a2 = None
    elif joint:
        fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(19, 6), dpi=110)
    else:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 6), dpi=110)
    try:
        plot_contact_world(a1, task, c, contact, v)
        if a2 is not None:
            dual_panel(a2, task, c, contact, v)
        if a3 is not None:
            plot_joint_dual(a3, task, c, joint[0], v, note=joint[1])
        if title:
            fig.suptitle(title, fontsize=11)
        fig.tight_layout()
        fig.savefig(filename)
    finally:
        plt.close(fig)
    return str(filename)
