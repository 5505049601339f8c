"""The direct force-space decomposition of the paper's §4.1 (Propositions 1 and 2). Exact.

This module re-derives the motion region of one basic contact *without* the polynomial
criteria of :mod:`pathval.contacts.mechanics`, by building the paper's contact frame and applying
Propositions 1 and 2 literally, in exact rationals (``fmpq``). It serves as an
independent cross-check of the production classifier.

Conventions (``docs/conventions.md``, "Mechanics"): damping law ``B v_o = B v_c + w_R``,
``B = diag(b, b, b_θ)``, ``A = B⁻¹``, applied force ``g_A = B v_c``. Contact point p,
normal ν acting on the object (need not be a unit vector), ``t̂ = ν`` rotated −90°
(``|t̂| = |ν|``), ``d = p − r``, ``N = (ν, d × ν)``, ``T = (t̂, d × t̂)``.

The metric. The paper's frame ``[t_r, t_p, n]`` is orthogonal in the damping metric, in
which (coordinates ``(x, y, Lθ)``, forces ``(f_x, f_y, τ/L)``, ``L² = b_θ / b``) damping is
isotropic. ``L`` is usually irrational, so we never form it: every vector below is an
exact *wrench* ``(f_x, f_y, τ)`` and orthogonality is the B-weighted inner product
``⟨u, w⟩ = uᵀ B⁻¹ w`` (``proofs/contact_modes.py``). A wrench pairs with a twist by the
plain dot product; the twist of a wrench w is ``A w``. The frame, as wrenches:

* ``e_r = B t_r``, ``t_r = (d_y, −d_x, 1)`` the pure rotation about p (a twist);
  ``⟨w, e_r⟩ = w · t_r`` is the torque of w about p;
* ``e_n = N``: the C-face normal (the gradient of the gap function is ``N`` for both
  contact kinds), ``⟨w, N⟩ = N · A w``;
* ``e_p = (b A N) × t_r``: the unique direction A-orthogonal to both, oriented so that
  ``[t_r, t_p, n]`` is right-handed in the isotropic coordinates (``t_p = n × t_r``).

Planes: ``Π_f = {w : w · t_r = 0}`` (it holds N, T and the friction cone
``cone{N + μT, N − μT}``), ``Π_t = {w : N · A w = 0}`` (forces that produce a motion
tangent to the C-face), ``Π_r = {w : ⟨w, e_p⟩ = 0}``.

The procedure (:func:`decompose`):

1. ``g_A = g_f + g_tr`` with ``g_tr = (g_A · t_r / e_r · t_r) e_r`` along ``e_r`` and
   ``g_f`` in ``Π_f``.
2. Break: the command leaves the C-face iff ``N · A · g_A >= 0`` (the notes' condition; the
   paper's "f · n >= 0" with n the metric normal). Then ``g_R = 0`` and ``g_N = g_A``.
3. Proposition 1: ``g_R = −g_f`` if ``−g_f`` lies in the (closed) friction cone; otherwise
   ``−g_f`` is moved along ``e_p`` onto the edge of the cone on its side: the edge
   ``N + μT`` when ``−g_f`` is beyond it on the ``+e_p`` side, ``N − μT`` on the other.
4. Proposition 2: ``g_N = g_A + λ g_R`` in ``Π_t``; ``λ = −(N·A·g_A)/(N·A·g_R)`` (always
   1 here, ``proofs/contact_modes.py``).
5. Labels: R± is the sign of ``g_N · t_r = g_A · t_r`` (zero counts as R+); S± the sign of
   ``⟨g_N, e_p⟩`` when ``−g_f`` is outside the cone (``⟨T, e_p⟩ > 0``, so S+ is sliding
   along ``+t̂``), S⁰ inside. Region numbers as in :data:`REGION_NAMES`.

Well-posedness. Proposition 1's projection needs both cone edges on the contact side of
``Π_t``: ``⟨N ± μT, N⟩ > 0``, i.e. ``μ |⟨N, T⟩| < ⟨N, N⟩`` (``μ|d_t d_n| < L² + d_t²``
for unit ν). When this fails the decomposition is undefined (:func:`decompose` raises
:class:`IllPosedContactError`) and :func:`region_by_decomposition` falls back to
:func:`valid_modes`, the frame form of the mode conditions: the label of the single valid
mode, or −1 when several (or none) are valid.
"""

from __future__ import annotations

from dataclasses import dataclass

from exactgeo import Q
from exactgeo.errors import DegenerateError, ExactGeoError
from flint import fmpq

from ..errors import PathvalError

__all__ = [
    "BREAK",
    "STICK",
    "SLIDE_POS",
    "SLIDE_NEG",
    "REGION_NAMES",
    "ContactInputError",
    "IllPosedContactError",
    "ContactFrame",
    "Decomposition",
    "contact_frame",
    "decompose",
    "valid_modes",
    "region_by_decomposition",
    "label_of",
]

BREAK, STICK, SLIDE_POS, SLIDE_NEG = "break", "stick", "slide+", "slide-"

#: The paper's region numbers (same numbering as :data:`pathval.contacts.mechanics.REGION_NAMES`).
REGION_NAMES = {
    -1: "undetermined",
    0: "break",
    1: "S+R-",
    2: "S+R+",
    3: "S-R+",
    4: "S-R-",
    5: "S0R-",
    6: "S0R+",
}

_ZERO = fmpq(0)
_ZERO3 = (_ZERO, _ZERO, _ZERO)


class ContactInputError(ExactGeoError, PathvalError, ValueError):
    """Invalid contact data (wrong shape, non-positive damping, negative friction)."""


class IllPosedContactError(DegenerateError, PathvalError):
    """The contact is ill-posed (``μ |⟨N, T⟩| >= ⟨N, N⟩``): Proposition 1 is undefined."""


# --------------------------------------------------------------------------------------
# small exact vector helpers (3-vectors as tuples of fmpq)


def _dot(u, w):
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


def _cross(u, w):
    return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])


def _add(u, w):
    return (u[0] + w[0], u[1] + w[1], u[2] + w[2])


def _scale(k, u):
    return (k * u[0], k * u[1], k * u[2])


def _sgn(x) -> int:
    return (x > 0) - (x < 0)


# --------------------------------------------------------------------------------------
# input


def _pair(v, what):
    try:
        n = len(v)
    except TypeError:
        raise ContactInputError(f"{what}: expected a pair (x, y), got {type(v).__name__}") from None
    if n != 2:
        raise ContactInputError(f"{what}: expected a pair (x, y), got {n} components")
    return (Q(v[0]), Q(v[1]))


def _triple(v, what):
    try:
        n = len(v)
    except TypeError:
        raise ContactInputError(
            f"{what}: expected a triple (v_x, v_y, omega), got {type(v).__name__}"
        ) from None
    if n != 3:
        raise ContactInputError(f"{what}: expected a triple (v_x, v_y, omega), got {n} components")
    return (Q(v[0]), Q(v[1]), Q(v[2]))


def _contact_input(d, nu, mu, b, b_theta):
    d = _pair(d, "d")
    nu = _pair(nu, "nu")
    if nu[0] == 0 and nu[1] == 0:
        raise DegenerateError("nu: the contact normal is the zero vector")
    mu, b, b_theta = Q(mu), Q(b), Q(b_theta)
    if mu < 0:
        raise ContactInputError(f"mu: expected a friction coefficient >= 0, got {mu}")
    if b <= 0:
        raise ContactInputError(f"b: expected a translational damping b > 0, got {b}")
    if b_theta <= 0:
        raise ContactInputError(f"b_theta: expected a rotational damping b_theta > 0, got {b_theta}")
    return d, nu, mu, b, b_theta


# --------------------------------------------------------------------------------------
# the contact frame


@dataclass(frozen=True)
class ContactFrame:
    """The contact frame of one contact, exact. Wrenches are ``(f_x, f_y, τ)`` (τ about
    the reference point r), twists ``(v_x, v_y, ω)``.

    ``N``, ``T``: normal and tangent wrenches; ``t_r``: pure rotation about p (twist);
    ``e_r = B t_r``, ``e_p``, ``e_n = N``: the frame as wrenches, pairwise A-orthogonal,
    right-handed in the isotropic coordinates; ``t_p = A e_p`` and ``n = A N`` the
    corresponding twists; ``F_plus = N + μT``, ``F_minus = N − μT``: the friction cone
    edges; ``a = ⟨N, N⟩``, ``beta = ⟨N, T⟩``, ``gamma = ⟨T, T⟩`` (B-weighted, times b);
    ``well_posed``: ``μ |beta| < a``.
    """

    d: tuple
    nu: tuple
    mu: fmpq
    b: fmpq
    b_theta: fmpq
    N: tuple
    T: tuple
    t_r: tuple
    e_r: tuple
    e_p: tuple
    t_p: tuple
    n: tuple
    F_plus: tuple
    F_minus: tuple
    a: fmpq
    beta: fmpq
    gamma: fmpq
    well_posed: bool

    def inner(self, u, w) -> fmpq:
        """The B-weighted inner product ``uᵀ B⁻¹ w`` of two wrenches. Exact."""
        return (u[0] * w[0] + u[1] * w[1]) / self.b + u[2] * w[2] / self.b_theta

    def twist(self, w) -> tuple:
        """``A w``: the velocity a wrench produces under the damping law. Exact."""
        return (w[0] / self.b, w[1] / self.b, w[2] / self.b_theta)


def contact_frame(d, nu, mu, b, b_theta) -> ContactFrame:
    """The contact frame ``[t_r, t_p, n]`` of §4.1 for ``d = p − r``, normal ``nu`` (on the
    object, any length), friction ``mu`` and damping ``B = diag(b, b, b_theta)``. Exact.

    Raises :class:`ContactInputError` on malformed or out-of-range input and
    :class:`~exactgeo.errors.DegenerateError` for ``nu = 0``."""
    d, nu, mu, b, b_theta = _contact_input(d, nu, mu, b, b_theta)
    dx, dy = d
    nx, ny = nu
    tx, ty = ny, -nx  # ν rotated −90°
    N = (nx, ny, dx * ny - dy * nx)
    T = (tx, ty, dx * ty - dy * tx)
    t_r = (dy, -dx, fmpq(1))
    e_r = (b * dy, -b * dx, b_theta)
    bAN = (N[0], N[1], N[2] * b / b_theta)  # b · A N, a positive multiple of the twist n
    e_p = _cross(bAN, t_r)
    inner = lambda u, w: (u[0] * w[0] + u[1] * w[1]) + u[2] * w[2] * b / b_theta  # noqa: E731
    a, beta, gamma = inner(N, N), inner(N, T), inner(T, T)
    frame = ContactFrame(
        d=d, nu=nu, mu=mu, b=b, b_theta=b_theta, N=N, T=T, t_r=t_r, e_r=e_r, e_p=e_p,
        t_p=(e_p[0] / b, e_p[1] / b, e_p[2] / b_theta),
        n=(N[0] / b, N[1] / b, N[2] / b_theta),
        F_plus=_add(N, _scale(mu, T)), F_minus=_add(N, _scale(-mu, T)),
        a=a, beta=beta, gamma=gamma, well_posed=mu * abs(beta) < a,
    )
    return frame


# --------------------------------------------------------------------------------------
# Propositions 1 and 2


@dataclass(frozen=True)
class Decomposition:
    """The intermediate vectors of §4.1 for one command (all exact wrenches).

    ``g_A = B v``; ``g_tr`` (along ``e_r``) and ``g_f`` (in ``Π_f``) with
    ``g_A = g_f + g_tr``; ``breaks``: ``N·A·g_A >= 0``; ``inside_cone``: ``−g_f`` in the
    closed friction cone; ``edge``: ``None`` inside the cone (or on break), else ``"+"``
    (edge ``N + μT``) or ``"-"`` (edge ``N − μT``); ``g_R``: reaction direction of
    Proposition 1 (zero on break); ``lam``: the Proposition 2 factor; ``g_N = g_A + lam
    g_R``; ``v_o = A g_N``: the resulting motion; ``mode`` and ``label``.
    """

    frame: ContactFrame
    g_A: tuple
    g_tr: tuple
    g_f: tuple
    breaks: bool
    inside_cone: bool
    edge: str | None
    g_R: tuple
    lam: fmpq
    g_N: tuple
    v_o: tuple
    mode: str
    label: int


def _cone_coefficients(fr: ContactFrame, w):
    """``(α, β)`` with ``w = α F_plus + β F_minus`` for w in ``Π_f`` (μ > 0). Exact."""
    # coordinates in the A-orthogonal basis (N, e_p) of Π_f
    def coords(u):
        return (fr.inner(u, fr.N), fr.inner(u, fr.e_p))

    x, y = coords(w)
    px, py = coords(fr.F_plus)
    mx, my = coords(fr.F_minus)
    det = px * my - py * mx
    return (x * my - y * mx) / det, (px * y - py * x) / det


def _in_cone(fr: ContactFrame, w) -> bool:
    """Is the wrench w (in ``Π_f``) in the closed cone ``cone{N + μT, N − μT}``? Exact."""
    if fr.mu == 0:
        # the cone is the ray of N: w = k N with k >= 0
        return _cross(w, fr.N) == _ZERO3 and fr.inner(w, fr.N) >= 0
    al, be = _cone_coefficients(fr, w)
    return al >= 0 and be >= 0


def label_of(mode: str, torque_about_p) -> int:
    """Region number of a contact mode and the applied torque about p (zero is R+)."""
    if mode == BREAK:
        return 0
    r_plus = torque_about_p >= 0
    if mode == STICK:
        return 6 if r_plus else 5
    if mode == SLIDE_POS:
        return 2 if r_plus else 1
    if mode == SLIDE_NEG:
        return 3 if r_plus else 4
    raise ValueError(f"unknown contact mode {mode!r}")


def _split(fr: ContactFrame, g_A):
    k = _dot(g_A, fr.t_r) / _dot(fr.e_r, fr.t_r)
    g_tr = _scale(k, fr.e_r)
    g_f = _add(g_A, _scale(-1, g_tr))
    return g_tr, g_f


def decompose(d, nu, mu, b, b_theta, v) -> Decomposition:
    """Propositions 1 and 2 for command ``v = (v_x, v_y, ω)`` (at r, world axes). Exact.

    Returns the :class:`Decomposition`. Raises :class:`IllPosedContactError` when the
    contact is ill-posed and the command does not break it (Proposition 1 is undefined
    there; use :func:`valid_modes`), :class:`ContactInputError` /
    :class:`~exactgeo.errors.DegenerateError` on bad input."""
    fr = contact_frame(d, nu, mu, b, b_theta)
    vx, vy, w = _triple(v, "v")
    g_A = (fr.b * vx, fr.b * vy, fr.b_theta * w)
    g_tr, g_f = _split(fr, g_A)
    gAN = fr.inner(g_A, fr.N)
    torque_p = _dot(g_A, fr.t_r)
    if gAN >= 0 and fr.well_posed:
        return Decomposition(fr, g_A, g_tr, g_f, True, False, None, _ZERO3, fmpq(0), g_A,
                             fr.twist(g_A), BREAK, 0)
    if not fr.well_posed:
        raise IllPosedContactError(
            f"the contact is ill-posed (mu |<N,T>| = {fr.mu * abs(fr.beta)} >= <N,N> = {fr.a}): "
            "Proposition 1 is undefined; use valid_modes"
        )
    minus_gf = _scale(-1, g_f)
    if _in_cone(fr, minus_gf):
        g_R, edge = minus_gf, None
    else:
        # move −g_f along e_p onto the edge on its side (Proposition 1)
        x = fr.inner(minus_gf, fr.N)  # > 0: the command pushes into the C-face
        y = fr.inner(minus_gf, fr.e_p)
        xp, yp = fr.inner(fr.F_plus, fr.N), fr.inner(fr.F_plus, fr.e_p)  # xp > 0 (well posed)
        if y * xp > yp * x:  # beyond N + μT (on the +e_p side)
            g_R, edge = _scale(x / xp, fr.F_plus), "+"
        else:
            xm = fr.inner(fr.F_minus, fr.N)
            g_R, edge = _scale(x / xm, fr.F_minus), "-"
    lam = -gAN / fr.inner(g_R, fr.N)
    g_N = _add(g_A, _scale(lam, g_R))
    if edge is None:
        mode = STICK
    else:
        s = _sgn(fr.inner(g_N, fr.e_p))
        if s == 0:  # cannot happen for a well-posed contact (proofs/contact_modes.py)
            raise DegenerateError("Proposition 1 gave a sliding reaction with zero sliding speed")
        mode = SLIDE_POS if s > 0 else SLIDE_NEG
    return Decomposition(fr, g_A, g_tr, g_f, False, edge is None, edge, g_R, lam, g_N,
                         fr.twist(g_N), mode, label_of(mode, torque_p))


def valid_modes(d, nu, mu, b, b_theta, v) -> dict[str, bool]:
    """Which contact modes satisfy the damping law and Coulomb's law for command v. Exact.

    Written in the frame (not with :mod:`pathval.contacts.mechanics`' polynomials): break iff
    ``N·A·g_A >= 0``; stick iff ``−g_f`` is in the closed friction cone (then
    ``g_A + (−g_f) = g_tr`` moves along ``t_r``); slide σ (reaction on the edge
    ``D = N − σμT``) iff some ``λ >= 0`` makes ``g_A + λD`` tangent (``N·A·(g_A + λD) =
    0``) with ``σ ⟨g_A + λD, e_p⟩ > 0`` (the contact point slides along ``σ t̂``)."""
    fr = contact_frame(d, nu, mu, b, b_theta)
    vx, vy, w = _triple(v, "v")
    g_A = (fr.b * vx, fr.b * vy, fr.b_theta * w)
    _, g_f = _split(fr, g_A)
    gAN = fr.inner(g_A, fr.N)
    out = {BREAK: gAN >= 0, STICK: _in_cone(fr, _scale(-1, g_f))}
    for name, sigma, D in ((SLIDE_POS, 1, fr.F_minus), (SLIDE_NEG, -1, fr.F_plus)):
        DN = fr.inner(D, fr.N)
        if DN != 0:
            lam = -gAN / DN
            ok = lam >= 0 and sigma * fr.inner(_add(g_A, _scale(lam, D)), fr.e_p) > 0
        else:
            # tangent for every λ iff N·A·g_A = 0; σ⟨D, e_p⟩ = −μ⟨T, e_p⟩ <= 0, so λ = 0 is best
            ok = gAN == 0 and sigma * fr.inner(g_A, fr.e_p) > 0
        out[name] = ok
    return out


def region_by_decomposition(d, nu, mu, b, b_theta, v) -> int:
    """The motion region (0..6, or −1) of command v at one contact, by §4.1. Exact.

    Well-posed contact: the label of :func:`decompose`. Ill-posed contact
    (``μ|⟨N,T⟩| >= ⟨N,N⟩``): the label of the single valid mode of :func:`valid_modes`,
    −1 when several modes (or none) are valid. R± is the sign of the applied torque about
    the contact point ``g_A · t_r`` (zero is R+)."""
    fr = contact_frame(d, nu, mu, b, b_theta)
    if fr.well_posed:
        return decompose(d, nu, mu, b, b_theta, v).label
    modes = [m for m, ok in valid_modes(d, nu, mu, b, b_theta, v).items() if ok]
    if len(modes) != 1:
        return -1
    vx, vy, w = _triple(v, "v")
    g_A = (fr.b * vx, fr.b * vy, fr.b_theta * w)
    return label_of(modes[0], _dot(g_A, fr.t_r))
