"""The dual-plane partition of the paper's §4.2 for one contact, exact.

Its figure is drawn by :mod:`pathval.report.dualplane_plot`.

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
``tests/pathval/motion/test_motion_oracle.py``). For an ill-posed contact the mode sets overlap;
:func:`region_by_dual_plane` then reads the valid modes off the same lines and returns the
single valid mode's label or −1.
"""

from __future__ import annotations

from dataclasses import dataclass

from exactgeo import (
    HPoint,
    Line,
    Membership,
    SignedCone,
    as_vector3,
    join,
    meet,
    plane_dual_line,
    signed_hull,
    wrench_dual,
)
from flint import fmpq

from .decomposition import (
    BREAK,
    SLIDE_NEG,
    SLIDE_POS,
    STICK,
    ContactFrame,
    _triple,
    contact_frame,
    label_of,
)
from ..errors import CertificationError

__all__ = [
    "DualPartition",
    "partition",
    "region_by_dual_plane",
    "classify_dual_point",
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
