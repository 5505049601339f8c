"""The mechanics kernel: the reaction of the damping law and the error-corrective terms,
each written once over every arithmetic.

The law, the wrenches and the modes are those of :mod:`pathval.contacts.mechanics`
(``B v_o = B v_c + w_R``, ``w_R = f_n N + f_t T``, ``N = (ν, d × ν)``,
``T = (t̂, d × t̂)``, ``t̂ = ν`` rotated −90°). Here:

* :func:`contact_wrenches` — N and T of one contact (the one place they are formed, in
  :mod:`pathval.contacts.mechanics` beside the contact forms built on them; re-exported);
* :func:`dot3` — the pairing of a wrench with a twist or a configuration difference;
* :func:`stick_determinant`, :func:`stick_forces`, :func:`slide_forces` — the reaction of a
  sticking and of a sliding contact (``proofs/distinguishable.py`` derives them);
  :func:`mode_reactions` applies them to the items of a batch whose mode is certain, and
  :func:`reaction_forces` scatters the result into arrays;
* :func:`wrench` — ``w = f_n N + f_t T``;
* :func:`normal_pairing` (``N·Δ = −φ(c) ± K``), :func:`quadratic_term` (``wᵀ B⁻¹ w``) and
  :func:`margin_formula` (``E = 2 Δ·w + T wᵀB⁻¹w``) — the terms of the error-corrective
  margin of one contact (:mod:`pathval.motion.corrective`), of constrained motion
  (:mod:`pathval.motion.constrained`) and of a joint reaction (:mod:`pathval.motion.joint`).

Every function runs on exact numbers, sympy expressions (the proofs), interval arrays of
any arithmetic of :mod:`exactgeo.arithmetics` and the ``Differences`` arithmetic of
:mod:`pathval.motion.constrained`: the operations are written with the array operand first
(``x * b``, ``x * mu``) so that a non-array left operand is never asked to multiply one.
Certified for interval input (outward rounding of every operation).

May use: :mod:`exactgeo`, :mod:`pathval.contacts.mechanics`.
"""

from __future__ import annotations

import numpy as np
from flint import fmpq

from exactgeo import Q

from .mechanics import MODE_SLIDE_NEG, MODE_SLIDE_POS, MODE_STICK, contact_wrenches, dot3

__all__ = ["contact_wrenches", "dot3", "stick_determinant", "stick_forces", "slide_forces",
           "mode_reactions", "reaction_forces", "wrench", "normal_pairing", "quadratic_term",
           "margin_formula"]


def _sq(x):
    return x.square() if hasattr(x, "square") else x * x


def stick_determinant(f, b, b_theta):
    """The Gram determinant ``a γ − β²`` of the stick solve of the contact forms ``f``, in
    the form ``|ν|² (|ν|² + (N₃² + T₃²) b / b_θ)`` (:func:`_stick_det`)."""
    return _stick_det(f.N[0], f.N[1], f.N[2], f.T[2], b / b_theta)


def _stick_det(nx, ny, N3, T3, inv_L2):
    """``a γ − β² = |ν|² (|ν|² + (N₃² + T₃²) b / b_θ)`` (the same polynomial: the
    ``N₃² T₃²`` terms cancel), whose enclosure is > 0 whenever that of ``|ν|²`` is;
    ``a γ − β²`` evaluated as written can contain 0 near the ill-posed border through the
    dependency of its terms."""
    nn = _sq(nx) + _sq(ny)
    return nn * (nn + (_sq(N3) + _sq(T3)) * inv_L2)


def stick_forces(P, Qv, nx, ny, N3, T3, b, inv_L2):
    """``(f_n, f_t)`` of the stick solve (``N·v = T·v = 0``): ``f_n = b P / det``,
    ``f_t = −b Q / det``, ``det`` = :func:`_stick_det`. A divisor whose enclosure contains 0
    gives an unbounded quotient in every interval arithmetic (never an exception): that
    box stays undecided, never certain."""
    det = _stick_det(nx, ny, N3, T3, inv_L2)
    return (P * b) / det, -((Qv * b) / det)


def slide_forces(n_c, a, beta, mu, sigma, b):
    """``(f_n, f_t)`` of sliding σ = ±1 (``N·v = 0`` with ``w = f_n (N − σμT)``):
    ``f_n = −b n_c / (a − σμβ)``, ``f_t = −σ μ f_n``."""
    den = a - (beta * mu) * sigma
    fn = -((n_c * b) / den)
    return fn, -(fn * mu) * sigma


def mode_reactions(f, mode, mu, b, inv_L2):
    """``[(indices, f_n, f_t)]``: the reaction of the items of the contact forms ``f``
    (arrays, or ``Differences`` of arrays) whose certain mode code ``mode`` is stick or a
    slide (break: no reaction; not certain: none computed)."""
    parts = []
    st = np.flatnonzero(mode == MODE_STICK)
    if st.size:
        fn, ft = stick_forces(f.P[st], f.Q[st], f.N[0][st], f.N[1][st], f.N[2][st],
                              f.T[2][st], b, inv_L2)
        parts.append((st, fn, ft))
    for code, sigma in ((MODE_SLIDE_POS, 1), (MODE_SLIDE_NEG, -1)):
        sl = np.flatnonzero(mode == code)
        if sl.size:
            fn, ft = slide_forces(f.n_c[sl], f.a[sl], f.beta[sl], mu[sl], sigma, b)
            parts.append((sl, fn, ft))
    return parts


def reaction_forces(arith, f, mode, mu, b, inv_L2):
    """``(f_n, f_t)`` arrays of arithmetic ``arith`` (0 where the mode is break or not
    certain) from :func:`mode_reactions`."""
    K = mode.shape[0]
    fn, ft = arith.zeros(K), arith.zeros(K)
    for idx, fni, fti in mode_reactions(f, mode, mu, b, inv_L2):
        fn[idx], ft[idx] = fni, fti
    return fn, ft


def wrench(fn, ft, N, T):
    """``w = f_n N + f_t T`` (a 3-tuple)."""
    return tuple(fn * N[i] + ft * T[i] for i in range(3))


def normal_pairing(gap, curv):
    """An enclosure of ``N·Δ`` for a contact configuration on the contact's C-face:
    ``−φ(c) + ρ`` with ``|ρ| <= K`` (``curv`` = K >= 0, ``proofs/corrective.py``)."""
    return -gap + (-curv).hull(curv)


def quadratic_term(w, b, b_theta):
    """``wᵀ B⁻¹ w`` times b: ``(w_x² + w_y²) / b + τ² / b_θ``."""
    return (w[0].square() + w[1].square()) / b + w[2].square() / b_theta


def margin_formula(pairing, quad, step):
    """The error-corrective margin from ``pairing = Δ·w_R`` and ``quad = w_Rᵀ B⁻¹ w_R``:
    ``E = 2·pairing + T·quad`` with ``T = step`` the time to the next sample (the paper's
    T; any arithmetic, sympy too). ``step = 1``: the paper's one-step test
    (``(b/T)(|Δ + T B⁻¹w|²_M − |Δ|²_M)``); ``step = 0``: the continuous condition
    ``b·d/dt |Δ|²_M`` along the motion. ``proofs/continuous_corrective.py`` derives both
    from this function. (``T`` elsewhere in this module is the tangent wrench.)"""
    if step == 0:
        return pairing * 2
    if step == 1:
        return pairing * 2 + quad
    return pairing * 2 + quad * (Q(step) if isinstance(step, (int, fmpq)) else step)
