"""The dual-plane figure of one contact (the paper's Figs. 2 and 3), drawn on matplotlib axes.

The construction is exact (:func:`pathval.motion.dualplane.partition`, the bands and
signed hulls of :mod:`exactgeo`); this module only converts it to floats and draws it.
No matplotlib import: the caller's axes do the drawing.

May use: :mod:`pathval.motion`, :mod:`pathval.contacts`, :mod:`exactgeo`.
"""

from __future__ import annotations

from exactgeo import (
    DualPlanePiece,
    HPoint,
    Interval,
    Line,
    LineBand,
    PointBand,
    signed_hull_in_dual_plane,
)
from flint import fmpq

from ..contacts.enclosures import contact_geometry
from ..motion.decomposition import REGION_NAMES, _triple
from ..motion.dualplane import _H, partition, region_by_dual_plane

__all__ = ["plot_dual_plane"]

_COLORS = {
    0: "#d9d9d9",
    1: "#f4a582",
    2: "#fddbc7",
    3: "#92c5de",
    4: "#4393c3",
    5: "#a6dba0",
    6: "#5aae61",
}


def _box_corners(box):
    """CCW distinct corners of an interval box (a point, a segment or a rectangle)."""
    xs = sorted({box[0].lo, box[0].hi})
    ys = sorted({box[1].lo, box[1].hi})
    pts = [(xs[0], ys[0]), (xs[-1], ys[0]), (xs[-1], ys[-1]), (xs[0], ys[-1])]
    out = []
    for p in pts:
        if p not in out:
            out.append(p)
    return out


def _direction_cone(box):
    """Extreme directions ``(u0, u1)`` (u1 CCW of u0) of the vectors of an interval box
    that does not contain the origin; None when it may."""
    xs, ys = box
    if xs.lo <= 0 <= xs.hi and ys.lo <= 0 <= ys.hi:
        return None
    cs = _box_corners(box)
    cr = lambda a, c: a[0] * c[1] - a[1] * c[0]  # noqa: E731
    u0 = next(u for u in cs if all(cr(u, c) >= 0 for c in cs))
    u1 = next(u for u in cs if all(cr(c, u) >= 0 for c in cs))
    return u0, u1


def _line_segment_in_window(coef, win):
    """The part of the line ``a x + b y + c = 0`` inside the window, as two float points."""
    a, b, c = (float(x) for x in coef)
    (x0, x1), (y0, y1) = win
    pts = []
    if b != 0:
        for x in (x0, x1):
            y = -(a * x + c) / b
            if y0 <= y <= y1:
                pts.append((x, y))
    if a != 0:
        for y in (y0, y1):
            x = -(b * y + c) / a
            if x0 <= x <= x1:
                pts.append((x, y))
    if len(pts) < 2:
        return None
    pts.sort()
    return pts[0], pts[-1]


def _affine_float(P: HPoint):
    return (float(P.X / P.W), float(P.Y / P.W))


def _sign_text(P: HPoint) -> str:
    return "+" if P.W > 0 else ("−" if P.W < 0 else "∞")


def plot_dual_plane(ax, task, c, contact, v, *, sign=None, window=None, samples=True):
    """Draw the dual-plane partition of ``contact`` at configuration ``c`` for command
    ``v`` on the matplotlib axes ``ax`` (as the paper's Figs. 2 and 3).

    The nominal partition uses the midpoints of the certified enclosures of d and ν
    (:func:`pathval.contacts.enclosures.contact_geometry`) and of the friction interval. Drawn: the
    regions 0–6 for the signed points of one sign (``sign``: +1 or −1; default the sign
    of the command's dual point), shaded and labelled; the lines π'_f, π'_t, π'_r and the
    edge lines; the points T'_r, N', T'_p, p and the segment FC (signed pieces); the
    uncertainty bands U(π'_f) (the contact point in its box: :class:`exactgeo.PointBand`)
    and U(N') (lines through the box with directions in the normal's cone:
    :class:`exactgeo.LineBand`); with ``samples``, the π'_t and FC of sampled
    realizations (box corners, friction ends) as thin lines; and the command's dual point
    with its sign. Returns the :class:`DualPartition` drawn. Drawing only (floats); the
    construction itself is exact."""
    # no matplotlib import is needed: the caller's axes do the drawing
    geom = contact_geometry(task, c, contact)
    d = (geom.d[0].mid, geom.d[1].mid)
    nu = (geom.nu[0].mid, geom.nu[1].mid)
    ctl = task.control
    mu = ctl.mu.mid
    part = partition(d, nu, mu, ctl.b, ctl.b_theta)
    cmd = _command_dual_point(part.frame, v)
    s = sign if sign is not None else (1 if cmd is None or cmd.W >= 0 else -1)
    s = 1 if s >= 0 else -1
    label = region_by_dual_plane(d, nu, mu, ctl.b, ctl.b_theta, v)
    pts = _points_of_interest(part, cmd)
    if window is None:
        window = _window_around(pts, cmd)
    (wx0, wx1), (wy0, wy1) = window
    fwin = ((fmpq(*_ratio(wx0)), fmpq(*_ratio(wx1))), (fmpq(*_ratio(wy0)), fmpq(*_ratio(wy1))))
    _draw_regions(ax, part, s, fwin)
    _draw_bands(ax, geom, fwin)
    if samples:
        _draw_sampled_pi_t(ax, geom, ctl, window)
    _draw_lines(ax, part, window)
    _draw_friction_segment(ax, part, fwin)
    _draw_points(ax, part, d, window)
    _draw_command(ax, cmd, window)
    ax.set_xlim(wx0, wx1)
    ax.set_ylim(wy0, wy1)
    ax.set_aspect("equal", adjustable="box")
    posed = "" if part.well_posed else " (ill-posed: regions overlap)"
    ax.set_title(f"{contact.describe()}\nregions of '{'+' if s > 0 else '−'}' points; "
                 f"command: region {label} ({REGION_NAMES[label]}){posed}", fontsize=9)
    return part


def _command_dual_point(fr, v):
    """The signed dual point of the applied force ``B v`` of the command (None for v = 0)."""
    vx, vy, w = _triple(v, "v")
    g = (fr.b * vx, fr.b * vy, fr.b_theta * w)
    X = _H(g)
    return HPoint(*X) if any(X) else None


def _points_of_interest(part, cmd):
    """The float affine points the default window is built around: r, T'_r, then the
    finite ones of N', the friction-cone ends, T'_p and the command."""
    pts = [(0.0, 0.0), _affine_float(part.T_r)]
    for P in (part.N_prime, *part.FC, part.T_p) + ((cmd,) if cmd is not None else ()):
        if P.W != 0:
            pts.append(_affine_float(P))
    return pts


def _window_around(pts, cmd):
    """A square window around the points of interest (those far beyond the scale of T'_r
    and the friction-cone ends are left out; the command is always shown)."""
    base = max(max(abs(x), abs(y)) for x, y in pts[:4]) or 1.0
    keep = [p for p in pts if max(abs(p[0]), abs(p[1])) <= 8 * base]
    if cmd is not None and cmd.W != 0:
        keep.append(_affine_float(cmd))  # the command is always shown
    x0 = min(p[0] for p in keep); x1 = max(p[0] for p in keep)
    y0 = min(p[1] for p in keep); y1 = max(p[1] for p in keep)
    span = max(x1 - x0, y1 - y0, 1e-9)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    half = 0.65 * span
    return ((cx - half, cx + half), (cy - half, cy + half))


def _draw_regions(ax, part, s, fwin):
    """The regions 0–6 for signed points of sign s (X in region iff h · (s X, s) >= 0),
    clipped exactly to the window, shaded and labelled (only region 0 when ill-posed)."""
    def piece(lines):
        return DualPlanePiece([Line(*(s * x for x in ln.coefficients)) for ln in lines])

    for k, rows in part.regions.items():
        if not part.well_posed and k != 0:
            continue
        poly = piece([ln for ln, _ in rows]).clip(fwin[0][0], fwin[1][0], fwin[0][1], fwin[1][1])
        if len(poly) >= 3:
            xs = [float(p[0]) for p in poly]
            ys = [float(p[1]) for p in poly]
            ax.fill(xs, ys, color=_COLORS[k], alpha=0.55, lw=0, zorder=0)
            cxp, cyp = sum(xs) / len(xs), sum(ys) / len(ys)
            name = REGION_NAMES[k]
            ax.text(cxp, cyp, f"{k}" if k == 0 else f"{k}\n{name}", ha="center", va="center",
                    fontsize=8, zorder=5, color="#333333")


def _draw_bands(ax, geom, fwin):
    """The uncertainty bands (Fig. 3): U(π'_f) = duals of the contact points in their box,
    U(N') = duals of the lines through that box with directions in the normal's cone."""
    iwin = (Interval(fwin[0][0], fwin[0][1]), Interval(fwin[1][0], fwin[1][1]))
    bands = [(PointBand(_box_corners(geom.d)), "#7b3294", "////", "U(π'_f)")]
    cone = _direction_cone(geom.nu)
    if cone is not None:
        bands.append((LineBand(_box_corners(geom.d), cone), "#008837", "\\\\", "U(N')"))
    for band, col, hatch, name in bands:
        for poly in band.polygons_in_window(*iwin):
            xs = [float(p[0]) for p in poly]
            ys = [float(p[1]) for p in poly]
            if len(poly) >= 3:
                ax.fill(xs, ys, facecolor=col, alpha=0.25, edgecolor=col, hatch=hatch, lw=0.3,
                        zorder=1)
            else:
                ax.plot(xs, ys, color=col, lw=2, alpha=0.6, zorder=1)


def _draw_sampled_pi_t(ax, geom, ctl, window):
    """The π'_t of sampled realizations (box corners of d and ν, friction ends), thin."""
    for dd in _box_corners(geom.d):
        for nn in _box_corners(geom.nu):
            if nn == (0, 0):
                continue
            for m in {ctl.mu_lo, ctl.mu_hi}:
                q = partition(dd, nn, m, ctl.b, ctl.b_theta)
                seg = _line_segment_in_window(q.pi_t.coefficients, window)
                if seg:
                    ax.plot(*zip(*seg), color="#b2182b", lw=0.4, alpha=0.4, zorder=2)


def _draw_lines(ax, part, window):
    """The lines π'_f, π'_t, π'_r and the edge lines ℓ⁺, ℓ⁻, labelled."""
    for ln, style, name in ((part.pi_f, dict(color="k", lw=1.2), "π'_f"),
                            (part.pi_t, dict(color="#b2182b", lw=1.2), "π'_t"),
                            (part.pi_r, dict(color="0.4", lw=0.8, ls=":"), "π'_r"),
                            (part.edge_plus, dict(color="#2166ac", lw=0.8, ls="--"), "ℓ⁺"),
                            (part.edge_minus, dict(color="#2166ac", lw=0.8, ls="-."), "ℓ⁻")):
        seg = _line_segment_in_window(ln.coefficients, window)
        if seg:
            ax.plot(*zip(*seg), zorder=3, **style)
            ax.annotate(name, seg[1], fontsize=8, xytext=(-14, -10), textcoords="offset points")


def _draw_friction_segment(ax, part, fwin):
    """The friction-cone segment FC as its signed pieces ("+" solid, "−" dashed)."""
    fc = signed_hull_in_dual_plane(list(part.FC))
    for pc, ls in ((fc.plus, "-"), (fc.minus, "--")):
        if pc.is_empty:
            continue
        poly = pc.clip(fwin[0][0], fwin[1][0], fwin[0][1], fwin[1][1])
        if len(poly) >= 2:
            ax.plot([float(p[0]) for p in poly], [float(p[1]) for p in poly], color="#e66101",
                    lw=3, ls=ls, zorder=4, solid_capstyle="butt")


def _draw_points(ax, part, d, window):
    """The points T'_r, N', T'_p and the friction-cone ends inside the window, with their
    signs; the contact point p and the reference point r."""
    (wx0, wx1), (wy0, wy1) = window
    for P, name, mk in ((part.T_r, "T'_r", "o"), (part.N_prime, "N'", "s"),
                        (part.T_p, "T'_p", "D"), (part.FC[0], "F'(N+μT)", "^"),
                        (part.FC[1], "F'(N−μT)", "v")):
        if P.W == 0:
            continue
        x, y = _affine_float(P)
        if wx0 <= x <= wx1 and wy0 <= y <= wy1:
            ax.plot([x], [y], mk, color="k", ms=5, zorder=6)
            ax.annotate(f"{name} ({_sign_text(P)})", (x, y), fontsize=8, xytext=(4, 4),
                        textcoords="offset points", zorder=7)
    ax.plot([float(d[0])], [float(d[1])], "x", color="#7b3294", ms=6, zorder=6)
    ax.annotate("p", (float(d[0]), float(d[1])), fontsize=8, xytext=(4, -10),
                textcoords="offset points", color="#7b3294")
    ax.plot([0], [0], "+", color="k", ms=8, zorder=6)
    ax.annotate("r", (0, 0), fontsize=8, xytext=(4, -10), textcoords="offset points")


def _draw_command(ax, cmd, window):
    """The command's dual point with its sign, or an arrow toward it when it is at
    infinity (a force through r)."""
    (wx0, wx1), (wy0, wy1) = window
    if cmd is not None and cmd.W != 0:
        x, y = _affine_float(cmd)
        ax.plot([x], [y], "*", color="#ffd700", mec="k", ms=14, zorder=8)
        ax.annotate(f"g_A' ({_sign_text(cmd)})", (x, y), fontsize=9, xytext=(6, 6),
                    textcoords="offset points", zorder=8, weight="bold")
    elif cmd is not None:
        # a force through r: its dual point is at infinity in direction (X, Y)
        cxw, cyw = (wx0 + wx1) / 2, (wy0 + wy1) / 2
        ux, uy = float(cmd.X), float(cmd.Y)
        nrm = max(abs(ux), abs(uy))
        r = 0.45 * min(wx1 - wx0, wy1 - wy0)
        tip = (cxw + r * ux / nrm, cyw + r * uy / nrm)
        ax.annotate("g_A' at infinity", tip, xytext=(cxw + 0.6 * r * ux / nrm, cyw + 0.6 * r * uy / nrm),
                    arrowprops=dict(arrowstyle="->", color="#b8860b", lw=1.5), fontsize=8,
                    color="#b8860b", zorder=8)

def _ratio(x: float):
    return float(x).as_integer_ratio()
