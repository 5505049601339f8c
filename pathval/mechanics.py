"""One basic contact under damping control: contact modes and motion-region labels.

The law is ``B v_o = B v_c + w_R`` (``docs/conventions.md``), ``B = diag(b, b, b_θ)``,
``A = B⁻¹``, the reaction ``w_R = f_n N + f_t T`` with ``N = (ν, d × ν)``,
``T = (t̂, d × t̂)``, ``t̂ = ν`` rotated −90°. With the Gram entries (in the metric ``A``,
scaled by b) ``a = ⟨N,N⟩``, ``β = ⟨N,T⟩``, ``γ = ⟨T,T⟩`` and the command's components
``n_c = N·v_c``, ``t_c = T·v_c``, define ``P = −γ n_c + β t_c`` and ``Q = a t_c − β n_c``.
Then (``proofs/contact_modes.py``):

* break is valid iff ``n_c >= 0`` (w_R = 0);
* stick is valid iff ``P >= 0`` and ``|Q| <= μ P``;
* slide σ = ±1 is valid iff ``−n_c / (a − σμβ) >= 0`` and ``(σQ − μP)/(a − σμβ) > 0``;
* the contact is well posed iff ``μ|β| < a``; then ``n_c >= 0`` gives break, and for
  ``n_c < 0`` exactly one of stick, slide+, slide− holds.

Every formula is homogeneous in ν, so ν need not be a unit vector (no square roots).
R± is the sign of ``g_A·t_r = b(v_x d_y − v_y d_x) + b_θ ω`` (zero counts as R+).

The same functions run on exact rationals (``fmpq``; exact answers) and on
:class:`exactgeo.Interval` enclosures (certified: an undetermined sign propagates to an
undetermined mode, never to a wrong one).
"""

from __future__ import annotations

from dataclasses import dataclass

from exactgeo import Interval, Truth

__all__ = [
    "BREAK",
    "STICK",
    "SLIDE_POS",
    "SLIDE_NEG",
    "REGION_NAMES",
    "ContactForms",
    "contact_forms",
    "mode_validity",
    "region_label",
    "label_of_mode",
]

BREAK, STICK, SLIDE_POS, SLIDE_NEG = "break", "stick", "slide+", "slide-"

#: The paper's region numbers.
REGION_NAMES = {
    -1: "undetermined",
    0: "break (no contact motion)",
    1: "S+R-",
    2: "S+R+",
    3: "S-R+",
    4: "S-R-",
    5: "S0R-",
    6: "S0R+",
}


def _truth(x, strict: bool) -> Truth:
    """Is x > 0 (strict) or x >= 0 -- for an exact number or an Interval."""
    if isinstance(x, Interval):
        if strict:
            return x.is_positive()
        return x.is_nonnegative()
    return Truth.of(x > 0 if strict else x >= 0)


@dataclass(frozen=True)
class ContactForms:
    """The polynomial quantities of one contact and command (exact numbers or Intervals)."""

    a: object
    beta: object
    gamma: object
    n_c: object
    t_c: object
    P: object
    Q: object
    r: object
    N: tuple
    T: tuple


def contact_forms(d, nu, v, b, b_theta) -> ContactForms:
    """Compute the quantities of the module docstring from ``d = p − r``, the (possibly
    unnormalized) contact normal ``nu`` on the object, the commanded velocity
    ``v = (v_x, v_y, ω)`` and the damping ``b``, ``b_θ``. Exact for exact input, an
    enclosure for Interval input."""
    dx, dy = d
    nx, ny = nu
    tx, ty = ny, -nx
    N3 = dx * ny - dy * nx
    T3 = dx * ty - dy * tx
    inv_L2 = b / b_theta  # 1 / L², L² = b_θ / b
    nn = nx * nx + ny * ny
    a = nn + N3 * N3 * inv_L2
    beta = N3 * T3 * inv_L2  # ν·t̂ = 0
    gamma = nn + T3 * T3 * inv_L2
    vx, vy, w = v
    n_c = nx * vx + ny * vy + N3 * w
    t_c = tx * vx + ty * vy + T3 * w
    P = -gamma * n_c + beta * t_c
    Q = a * t_c - beta * n_c
    r = b * (vx * dy - vy * dx) + b_theta * w
    a, beta, gamma, n_c, t_c, P, Q, r, N3, T3 = map(
        _rounded, (a, beta, gamma, n_c, t_c, P, Q, r, N3, T3))
    return ContactForms(a, beta, gamma, n_c, t_c, P, Q, r, (nx, ny, N3), (tx, ty, T3))


def _rounded(x):
    """Outward rounding for Interval values (sound); exact numbers pass unchanged."""
    return x.rounded(80) if isinstance(x, Interval) else x


def mode_validity(f: ContactForms, mu) -> dict[str, Truth]:
    """Which contact modes are valid (TRUE), invalid (FALSE) or undetermined."""
    brk = _truth(f.n_c, strict=False)
    stick = _truth(f.P, False) & _truth(mu * f.P - f.Q, False) & _truth(mu * f.P + f.Q, False)
    out = {BREAK: brk, STICK: stick}
    for name, sigma in ((SLIDE_POS, 1), (SLIDE_NEG, -1)):
        den = f.a - sigma * mu * f.beta
        den_pos = _truth(den, True)
        den_neg = _truth(-den, True)
        num_fn = -f.n_c  # f_n = -n_c / den
        num_dir = sigma * f.Q - mu * f.P
        # valid iff (den > 0 and -n_c >= 0 and num_dir > 0) or (den < 0 and -n_c <= 0 and num_dir < 0)
        pos_case = den_pos & _truth(num_fn, False) & _truth(num_dir, True)
        neg_case = den_neg & _truth(-num_fn, False) & _truth(-num_dir, True)
        out[name] = pos_case | neg_case
    return out


def well_posed(f: ContactForms, mu) -> Truth:
    """μ|β| < a for every realization (TRUE), for none (FALSE), or undetermined."""
    return _truth(f.a - mu * f.beta, True) & _truth(f.a + mu * f.beta, True)


def label_of_mode(mode: str, r_nonneg: bool) -> int:
    """The paper's region number of a mode and the sign of the torque about p."""
    if mode == BREAK:
        return 0
    if mode == STICK:
        return 6 if r_nonneg else 5
    if mode == SLIDE_POS:
        return 2 if r_nonneg else 1
    return 3 if r_nonneg else 4


def region_label(f: ContactForms, mu) -> int:
    """The region label, or −1 when it is not determined by the enclosure.

    For exact input: 0..6 when exactly one contact mode holds (or the command breaks a
    well-posed contact), −1 when several modes hold (ill-posed contact). For Interval
    input: k only when every point of the enclosure gives k.
    """
    wp = well_posed(f, mu)
    brk = _truth(f.n_c, strict=False)
    if wp is Truth.TRUE and brk is Truth.TRUE:
        return 0
    valid = mode_validity(f, mu)
    if wp is Truth.TRUE:
        if brk is not Truth.FALSE:
            return -1
        cands = [m for m in (STICK, SLIDE_POS, SLIDE_NEG) if valid[m] is not Truth.FALSE]
    else:
        if any(v is Truth.UNDETERMINED for v in valid.values()):
            return -1
        cands = [m for m, v in valid.items() if v is Truth.TRUE]
    if len(cands) != 1 or valid[cands[0]] is not Truth.TRUE:
        return -1
    mode = cands[0]
    if mode == BREAK:
        return 0
    rt = _truth(f.r, strict=False)
    if rt is Truth.UNDETERMINED:
        return -1
    return label_of_mode(mode, rt is Truth.TRUE)
