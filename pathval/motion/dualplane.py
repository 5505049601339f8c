"""The dual-plane partition of the paper's §4.2 for one contact, exact, and its drawing.

Conventions (``docs/conventions.md``): the signed dual point of a wrench
``w = (f_x, f_y, τ)`` is ``H(w) = (−f_y, f_x, τ)``; a wrench-space plane
``{w : n·w = 0}`` is the dual-plane line with coefficients ``H(n)`` and its positive side
is ``{n·w > 0}`` (Proposition 3; :func:`exactgeo.plane_dual_line`). Every region below is
a cone of wrenches, so membership of a signed dual point is decided by the signs of dot
products with homogeneous line vectors: exact, no affine division.

The metric (``proofs/dual_partition.py``). The frame ``[t_r, t_p, n]`` of §4.1 is
orthogonal in the damping metric, so each plane must be taken with the normal that pairs
with wrenches (a twist), and each direction as the wrench that is metric-orthogonal to a
plane (see :mod:`pathval.motion.decomposition`; ``A = B⁻¹``, ``L² = b_θ / b``):

=========  =========================================  =====================================
element    wrench-space object                        dual-plane object
=========  =========================================  =====================================
π'_f       ``Π_f = {w : w·t_r = 0}`` (torque about p)  line ``H(t_r) = (d_x, d_y, 1)``: the
                                                      dual line of the contact point p
π'_t       ``Π_t = {w : N·A·w = 0}`` (tangent motion)  line ``H(b A N)``; positive side =
                                                      break
T'_r       ``e_r = B t_r`` (pure rotation about p)     "+" point ``p / L²``
N'         ``N = (ν, d × ν)``                          ``H(N)``: the dual of the line normal
                                                      to the edge through p
T'_p       ``e_p = (b A N) × t_r``                     ``meet(π'_t, π'_f)``
π'_r       ``Π_r = {w : ⟨w, e_p⟩ = 0}``                line ``join(T'_r, N')``
FC         ``cone{N + μT, N − μT}``                    signed segment ``[H(N+μT), H(N−μT)]``
                                                      on π'_f (Property 2)
=========  =========================================  =====================================

So the paper's steps (1)–(8) hold literally when lengths are measured in units of L
(``b_θ = b``). In general T'_r is the point ``p / L²``, not p: the triangle
``T'_r, T'_p, N'`` is self-polar for the polarity in the circle of radius ``1/L`` about r
(each vertex is the pole of the opposite side), which reduces to Property 1 for L = 1;
π'_f is still the (Property 1) dual line of p, and N' still the dual of the normal line
through p.

Regions (each a set of signed points; the applied force opposes the reaction, so the
sticking forces are combinations of ``±T'_r`` with the *antipodes* of FC):

* 0 break: ``π'_t >= 0``;
* 6 S⁰R⁺ = signed hull ``{T'_r, −FC}`` (the "positive combination of T'_r and FC"),
  5 S⁰R⁻ = signed hull ``{−T'_r, −FC}``, minus the break side and (for 5) ``π'_f``;
* 1 S⁺R⁻, 2 S⁺R⁺: ``π'_t < 0`` and strictly beyond the edge line ``ℓ⁺ = join(T'_r,
  H(N − μT))``; 3 S⁻R⁺, 4 S⁻R⁻: beyond ``ℓ⁻ = join(T'_r, H(N + μT))``; R⁺ is
  ``π'_f >= 0`` (the applied torque about p, zero counts as R⁺).

For a well-posed contact (``μ |⟨N, T⟩| < ⟨N, N⟩``) these seven sets partition the signed
plane and the label equals the exact damping solution's (``proofs/dual_partition.py``,
``tests/pathval/test_motion_oracle.py``). For an ill-posed contact the mode sets overlap;
:func:`region_by_dual_plane` then reads the valid modes off the same lines and returns the
single valid mode's label or −1.
"""

from __future__ import annotations

from dataclasses import dataclass

from exactgeo import (
    DualPlanePiece,
    HPoint,
    Interval,
    Line,
    LineBand,
    Membership,
    SignedCone,
    as_vector3,
    join,
    meet,
    PointBand,
    plane_dual_line,
    signed_hull,
    signed_hull_in_dual_plane,
    wrench_dual,
)
from flint import fmpq

from .decomposition import (
    BREAK,
    REGION_NAMES,
    SLIDE_NEG,
    SLIDE_POS,
    STICK,
    ContactFrame,
    _triple,
    contact_frame,
    label_of,
)
from ..contacts.enclosures import contact_geometry
from ..errors import CertificationError

__all__ = [
    "DualPartition",
    "partition",
    "region_by_dual_plane",
    "classify_dual_point",
    "plot_dual_plane",
]

_STRICT, _CLOSED = True, False


def _dot(u, w):
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


def _H(w):
    """H(w) = (−f_y, f_x, τ) as a raw tuple (also for the zero wrench)."""
    return (-w[1], w[0], w[2])


@dataclass(frozen=True)
class DualPartition:
    """The elements of the §4.2 partition for one contact (exact; see the module table).

    Points are :class:`~exactgeo.HPoint` (signed), lines :class:`~exactgeo.Line`
    (oriented). ``contact_point`` is the "+" point p (the Property 1 pole of π'_f).
    ``FC = (H(N + μT), H(N − μT))``. ``edge_plus`` / ``edge_minus``: the lines ``ℓ⁺``,
    ``ℓ⁻`` oriented so that their positive side is the S⁺ / S⁻ side (beyond the stick
    wedge). ``pi_f`` positive side R⁺ (torque about p > 0); ``pi_t`` positive side break;
    ``pi_r`` positive side ``⟨w, e_p⟩ > 0``. ``stick_plus`` / ``stick_minus``: the signed
    hulls ``{T'_r, −FC}`` (region 6) and ``{−T'_r, −FC}`` (region 5) as
    :class:`~exactgeo.SignedCone`. ``regions[k]``: region k as a tuple of
    ``(line, strict)``: the signed point P is in it iff ``line · P > 0`` (strict) or
    ``>= 0`` for every entry. ``well_posed``: ``μ |⟨N, T⟩| < ⟨N, N⟩``; the regions
    partition the signed plane only then.
    """

    frame: ContactFrame
    contact_point: HPoint
    T_r: HPoint
    N_prime: HPoint
    T_p: HPoint
    pi_f: Line
    pi_t: Line
    pi_r: Line
    FC: tuple
    edge_plus: Line
    edge_minus: Line
    stick_plus: SignedCone
    stick_minus: SignedCone
    regions: dict
    well_posed: bool


def _oriented_join(P: HPoint, Q: HPoint, toward) -> Line:
    """``join(P, Q)`` oriented so that the homogeneous vector ``toward`` is on its
    positive side (it must not be on the line)."""
    ln = join(P, Q)
    s = _dot(ln.coefficients, toward)
    if s == 0:  # pragma: no cover - excluded by construction (proofs/dual_partition.py)
        raise CertificationError("dual-plane partition: orientation point lies on the edge line")
    return ln if s > 0 else -ln


def partition(d, nu, mu, b, b_theta) -> DualPartition:
    """Steps (1)–(8) of the paper's dual-plane partition for the contact ``d = p − r``,
    normal ``nu`` (on the object, any length), friction ``mu``, damping
    ``B = diag(b, b, b_theta)``. Exact constructions (exactgeo: ``wrench_dual``,
    ``plane_dual_line``, ``meet``, ``join``, ``signed_hull``).

    Raises :class:`~pathval.motion.decomposition.ContactInputError` on malformed input and
    :class:`~exactgeo.errors.DegenerateError` for ``nu = 0``."""
    fr = contact_frame(d, nu, mu, b, b_theta)
    one = fmpq(1)
    # (1) T'_r: the wrench e_r = B t_r (finite "+" point p/L²); p itself is the pole of π'_f
    T_r = wrench_dual(fr.e_r)
    P = HPoint(fr.d[0], fr.d[1], one)
    # (2) N' = H(N): the dual point of the line normal to the edge through p
    N_prime = HPoint(*_H(fr.N))
    # (3) π'_f: Π_f = {w : w·t_r = 0}, the dual line of p (positive side: R+)
    pi_f = plane_dual_line(fr.t_r)
    # (4) π'_t: Π_t = {w : (bAN)·w = 0} (positive side: break)
    bAN = (fr.N[0], fr.N[1], fr.N[2] * fr.b / fr.b_theta)
    pi_t = plane_dual_line(bAN)
    # (5) T'_p = π'_t ∧ π'_f = H(e_p) (H is a rotation: H(u) × H(v) = H(u × v))
    T_p = meet(pi_t, pi_f)
    # Π_r = {w : ⟨w, e_p⟩ = 0}: normal A e_p; its line joins T'_r and N'
    pi_r = plane_dual_line(fr.t_p)
    # (6) FC: the dual segment of the friction cone, on π'_f
    FCp, FCm = wrench_dual(fr.F_plus), wrench_dual(fr.F_minus)
    # (7) the stick regions: signed hulls of ±T'_r and the antipodes of FC (Property 3)
    stick_plus = signed_hull([T_r, FCp.antipode(), FCm.antipode()])
    stick_minus = signed_hull([T_r.antipode(), FCp.antipode(), FCm.antipode()])
    # (8) the slide regions: beyond the edge lines ℓ± through T'_r and an FC end.
    HT = _H(fr.T)
    edge_plus = _oriented_join(T_r, FCm, HT)  # positive side holds H(T): slide+
    edge_minus = _oriented_join(T_r, FCp, tuple(-x for x in HT))  # holds H(−T): slide−
    nt = -pi_t
    regions = {
        0: ((pi_t, _CLOSED),),
        1: ((nt, _STRICT), (edge_plus, _STRICT), (-pi_f, _STRICT)),
        2: ((nt, _STRICT), (edge_plus, _STRICT), (pi_f, _CLOSED)),
        3: ((nt, _STRICT), (edge_minus, _STRICT), (pi_f, _CLOSED)),
        4: ((nt, _STRICT), (edge_minus, _STRICT), (-pi_f, _STRICT)),
        5: ((nt, _STRICT), (-edge_plus, _CLOSED), (-edge_minus, _CLOSED), (-pi_f, _STRICT)),
        6: ((nt, _STRICT), (-edge_plus, _CLOSED), (-edge_minus, _CLOSED), (pi_f, _CLOSED)),
    }
    return DualPartition(fr, P, T_r, N_prime, T_p, pi_f, pi_t, pi_r, (FCp, FCm), edge_plus,
                         edge_minus, stick_plus, stick_minus, regions, fr.well_posed)


def _in_region(rows, X) -> bool:
    for ln, strict in rows:
        s = _dot(ln.coefficients, X)
        if s < 0 or (strict and s == 0):
            return False
    return True


def classify_dual_point(part: DualPartition, X) -> int:
    """The region (0..6) of the signed point with homogeneous coordinates X (a 3-tuple or
    an :class:`~exactgeo.HPoint`; ``(0, 0, 0)`` stands for the zero command, which breaks)
    in a well-posed partition. Exact.

    Checks that exactly one region holds X and that the half-plane description of the
    stick regions agrees with the signed hulls (Property 3); a failure raises
    :class:`~pathval.errors.CertificationError` (a bug, never the input)."""
    X = X.coordinates if isinstance(X, HPoint) else as_vector3(X)
    if not part.well_posed:
        raise ValueError("classify_dual_point: the partition of an ill-posed contact is not a "
                         "partition; use region_by_dual_plane")
    hits = [k for k, rows in part.regions.items() if _in_region(rows, X)]
    if len(hits) != 1:
        raise CertificationError(f"dual-plane partition: point {X} lies in regions {hits}")
    k = hits[0]
    if any(x != 0 for x in X):
        off_break = _dot(part.pi_t.coefficients, X) < 0
        in6 = off_break and part.stick_plus.contains(X) is not Membership.OUTSIDE
        in5 = (off_break and _dot(part.pi_f.coefficients, X) < 0
               and part.stick_minus.contains(X) is not Membership.OUTSIDE)
        if in6 != (k == 6) or in5 != (k == 5):
            raise CertificationError(
                f"dual-plane partition: signed hulls (5: {in5}, 6: {in6}) disagree with "
                f"the half-planes (region {k}) at {X}"
            )
    return k


def _valid_modes_dual(part: DualPartition, X) -> dict:
    """The valid contact modes of the signed point X, read off the partition's lines (any
    contact, also ill-posed). Exact."""
    fr = part.frame
    t = _dot(part.pi_t.coefficients, X)  # sign of N·A·g
    # stick: X in the wedge R·T'_r − FC (either signed hull; the apex 0 is in both)
    in_stick = (part.stick_plus.contains(X) is not Membership.OUTSIDE
                or part.stick_minus.contains(X) is not Membership.OUTSIDE)
    out = {BREAK: t >= 0, STICK: in_stick}
    for name, edge, D in ((SLIDE_POS, part.edge_plus, fr.F_minus),
                          (SLIDE_NEG, part.edge_minus, fr.F_plus)):
        DN = fr.inner(D, fr.N)
        s = _dot(edge.coefficients, X)  # sign of the sliding speed times sign(⟨D, N⟩)
        if DN > 0:
            ok = t <= 0 and s > 0
        elif DN < 0:
            ok = t >= 0 and s < 0
        else:
            sigma = 1 if name == SLIDE_POS else -1
            ok = t == 0 and sigma * _dot(part.pi_r.coefficients, X) > 0
        out[name] = ok
    return out


def region_by_dual_plane(d, nu, mu, b, b_theta, v) -> int:
    """The motion region (0..6, or −1) of command ``v = (v_x, v_y, ω)`` by the dual-plane
    partition: classify the signed dual point ``H(g_A)``, ``g_A = B v``. Exact.

    Well-posed contact: the region of :func:`classify_dual_point`. Ill-posed contact: the
    label of the single valid mode read off the partition's lines, −1 when several (or
    none) are valid."""
    part = partition(d, nu, mu, b, b_theta)
    fr = part.frame
    vx, vy, w = _triple(v, "v")
    g = (fr.b * vx, fr.b * vy, fr.b_theta * w)
    X = _H(g)
    if part.well_posed:
        return classify_dual_point(part, X)
    modes = [m for m, ok in _valid_modes_dual(part, X).items() if ok]
    if len(modes) != 1:
        return -1
    return label_of(modes[0], _dot(part.pi_f.coefficients, X))


# --------------------------------------------------------------------------------------
# drawing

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
