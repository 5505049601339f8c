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

:func:`contact_forms` runs on exact rationals, :class:`exactgeo.Interval` enclosures and
interval arrays of any arithmetic (:mod:`exactgeo.arithmetics`). The mode and label rule is
written once, over interval arrays: :func:`modes_and_labels` (certified: an undetermined
sign propagates to an undetermined mode, never to a wrong one). :func:`mode_validity`,
:func:`well_posed` and :func:`region_label` are its scalar forms (exact numbers or
Intervals, evaluated in exact rational intervals).

May use: :mod:`exactgeo`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from exactgeo import ExactIntervals, Interval, Truth
from exactgeo.floatintervals import (TRUTH_FALSE, TRUTH_TRUE, TRUTH_UNDETERMINED, as_truth,
                                     truth_and, truth_or)

__all__ = [
    "BREAK",
    "STICK",
    "SLIDE_POS",
    "SLIDE_NEG",
    "MODE_NONE",
    "MODE_BREAK",
    "MODE_STICK",
    "MODE_SLIDE_POS",
    "MODE_SLIDE_NEG",
    "MODES",
    "REGION_NAMES",
    "Region",
    "ContactForms",
    "contact_wrenches",
    "dot3",
    "contact_forms",
    "decisions",
    "modes_and_labels",
    "mode_validity",
    "well_posed",
    "region_label",
]

BREAK, STICK, SLIDE_POS, SLIDE_NEG = "break", "stick", "slide+", "slide-"
#: The mode codes of :func:`modes_and_labels` (index into MODES); MODE_NONE: not certain.
MODES = (BREAK, STICK, SLIDE_POS, SLIDE_NEG)
MODE_NONE = -1
MODE_BREAK, MODE_STICK, MODE_SLIDE_POS, MODE_SLIDE_NEG = range(len(MODES))

class Region(enum.IntEnum):
    """The paper's motion regions (equal to their numbers, −1 undetermined)."""

    UNDETERMINED = -1
    BREAK = 0
    S_PLUS_R_MINUS = 1
    S_PLUS_R_PLUS = 2
    S_MINUS_R_PLUS = 3
    S_MINUS_R_MINUS = 4
    S_ZERO_R_MINUS = 5
    S_ZERO_R_PLUS = 6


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


@dataclass(frozen=True)
class ContactForms:
    """The polynomial quantities of one contact and command (exact numbers, Intervals or
    interval arrays)."""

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


def contact_wrenches(dx, dy, nx, ny):
    """``(N, T)``: ``N = (ν, d × ν)``, ``T = (t̂, d × t̂)``, ``t̂ = (ν_y, −ν_x)``, for
    ``d = (dx, dy)`` and the (possibly unnormalized) normal ``ν = (nx, ny)``; not rounded.
    The one place the wrenches are formed (the contact forms, the joint motion)."""
    return (nx, ny, dx * ny - dy * nx), (ny, -nx, -(dx * nx) - dy * ny)


def dot3(a, b):
    """``a·b`` of two 3-vectors (wrench and twist, wrench and configuration difference)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def contact_forms(d, nu, v, b, b_theta, inv_L2=None) -> ContactForms:
    """Compute the quantities of the module docstring from ``d = p − r``, the (possibly
    unnormalized) contact normal ``nu`` on the object, the commanded velocity
    ``v = (v_x, v_y, ω)`` and the damping ``b``, ``b_θ`` (``inv_L2`` = b / b_θ, computed
    when not given). Exact for exact input, an enclosure for interval input."""
    dx, dy = d
    (nx, ny, N3), (tx, ty, T3) = contact_wrenches(dx, dy, *nu)
    if inv_L2 is None:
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
    """Outward rounding of interval values (sound); exact numbers pass unchanged."""
    return x.rounded(80) if hasattr(x, "rounded") else x


def decisions(f: ContactForms, mu) -> dict:
    """The quantities whose signs decide the contact mode and the label."""
    muP = mu * f.P
    out = {"n_c": f.n_c, "P": f.P, "stick_lo": muP - f.Q, "stick_hi": muP + f.Q, "r": f.r}
    for sigma, nm in ((1, "p"), (-1, "m")):
        out["den_" + nm] = f.a - mu._scale(sigma) * f.beta
        out["dir_" + nm] = f.Q._scale(sigma) - muP
    out["wp_lo"] = f.a - mu * f.beta
    out["wp_hi"] = f.a + mu * f.beta
    return out


def modes_and_labels(f: ContactForms, mu):
    """The mode and label rule, over interval arrays (Kleene int8 codes).

    Validity (module docstring): break iff n_c >= 0; stick iff P >= 0 and |Q| <= μP;
    slide σ iff −n_c/(a − σμβ) >= 0 and (σQ − μP)/(a − σμβ) > 0. Certain mode: for a
    well-posed contact (μ|β| < a certain) break when n_c >= 0 is certain, else the one
    of stick, slide+, slide− not excluded when n_c < 0 is certain and that one is TRUE;
    otherwise every validity must be certain with exactly one TRUE. The label is 0 for
    break and, for the other modes, needs the sign of r (R+ when r >= 0).

    Returns ``(label, mode, well_posed, valid, q)``: label int8 (−1..6; −1 undetermined),
    mode code (index into :data:`MODES`, :data:`MODE_NONE` when not certain), well-posed
    Kleene codes, the validity codes (4, K) in MODES order, and :func:`decisions`."""
    q = decisions(f, mu)
    wp = truth_and(q["wp_lo"].is_positive(), q["wp_hi"].is_positive())
    brk = q["n_c"].is_nonnegative()
    stick = truth_and(q["P"].is_nonnegative(), q["stick_lo"].is_nonnegative(),
                      q["stick_hi"].is_nonnegative())
    num_fn = -q["n_c"]
    slides = []
    for nm in ("p", "m"):
        den, nd = q["den_" + nm], q["dir_" + nm]
        pos_case = truth_and(den.is_positive(), num_fn.is_nonnegative(), nd.is_positive())
        neg_case = truth_and((-den).is_positive(), (-num_fn).is_nonnegative(), (-nd).is_positive())
        slides.append(truth_or(pos_case, neg_case))
    V = np.stack([brk, stick, slides[0], slides[1]])  # (4, K)
    K = brk.shape[0]
    nf = V[1:] != TRUTH_FALSE  # stick, slide+, slide- not excluded
    which = np.argmax(nf, axis=0) + 1
    chosen_true = V[which, np.arange(K)] == TRUTH_TRUE
    m_wp = np.where(brk == TRUTH_TRUE, MODE_BREAK,
                    np.where((brk == TRUTH_FALSE) & (nf.sum(axis=0) == 1) & chosen_true,
                             which, MODE_NONE))
    tr = V == TRUTH_TRUE
    m_nwp = np.where((V != TRUTH_UNDETERMINED).all(axis=0) & (tr.sum(axis=0) == 1),
                     np.argmax(tr, axis=0), MODE_NONE)
    mode = np.where(wp == TRUTH_TRUE, m_wp, m_nwp).astype(np.int8)
    rt = q["r"].is_nonnegative()
    lab_tab = np.array([[0, 0], [5, 6], [1, 2], [4, 3]], dtype=np.int8)  # [mode][r >= 0]
    label = np.where(mode == MODE_BREAK, Region.BREAK,
                     np.where((mode > MODE_BREAK) & (rt != TRUTH_UNDETERMINED),
                              lab_tab[np.maximum(mode, 0), (rt == TRUTH_TRUE).astype(np.int64)],
                              Region.UNDETERMINED)).astype(np.int8)
    return label, mode, wp, V, q


# --------------------------------------------------------------------------- scalar forms
def _arr(x):
    if isinstance(x, Interval):
        return ExactIntervals.from_interval([x])
    return ExactIntervals.from_fmpq([x])


def _scalar_rule(f: ContactForms, mu):
    fa = ContactForms(*(_arr(getattr(f, k)) for k in ("a", "beta", "gamma", "n_c", "t_c",
                                                       "P", "Q", "r")), (), ())
    return modes_and_labels(fa, _arr(mu))


def mode_validity(f: ContactForms, mu) -> dict[str, Truth]:
    """Which contact modes are valid (TRUE), invalid (FALSE) or undetermined (scalar
    form of :func:`modes_and_labels`)."""
    V = _scalar_rule(f, mu)[3]
    return {name: as_truth(V[k, 0]) for k, name in enumerate(MODES)}


def well_posed(f: ContactForms, mu) -> Truth:
    """μ|β| < a for every realization (TRUE), for none (FALSE), or undetermined."""
    return as_truth(_scalar_rule(f, mu)[2][0])


def region_label(f: ContactForms, mu) -> int:
    """The region label, or −1 when it is not determined (scalar form of
    :func:`modes_and_labels`).

    For exact input: 0..6 when exactly one contact mode holds (or the command breaks a
    well-posed contact), −1 when several modes hold (ill-posed contact). For Interval
    input: k only when every point of the enclosure gives k.
    """
    return int(_scalar_rule(f, mu)[0][0])
