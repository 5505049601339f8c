"""The joint mode rule of several simultaneous contacts, over interval arrays.

For each mode assignment α of a set of contacts (:func:`assignment_code`) and for all of
them (:func:`joint_rule`): "consistent" (TRUE), "inconsistent" (FALSE) or undetermined for
every realization in the enclosures, by the conditions stated in :mod:`pathval.motion.joint`
(every contact breaks; v = 0 forced, friction-cone membership of the target
(:func:`cone_membership`); Cramer's rule on ``G x = −h``, ``G = R M W``). Written once over
the arithmetics of :mod:`exactgeo.arithmetics`; the wrenches are
:func:`pathval.contacts.mechanics.contact_wrenches`.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.mechanics`.
"""

from __future__ import annotations

import itertools

import numpy as np

from exactgeo.floatintervals import (TRUTH_FALSE, TRUTH_TRUE, TRUTH_UNDETERMINED, truth_and,
                                     truth_or)

from ..contacts.mechanics import BREAK, MODES, SLIDE_POS, STICK, contact_wrenches, dot3

__all__ = ["joint_rule", "assignment_code", "cone_membership", "assignment_rows", "cramer",
           "nonzero", "NO_ASSIGNMENT"]

#: The ``which`` of :func:`joint_rule` where no assignment is certain.
NO_ASSIGNMENT = -1


def _det2(a, b, c, d):
    return a * d - b * c


def _det3(r0, r1, r2):
    return (r0[0] * _det2(r1[1], r1[2], r2[1], r2[2]) - r0[1] * _det2(r1[0], r1[2], r2[0], r2[2])
            + r0[2] * _det2(r1[0], r1[1], r2[0], r2[1]))


def _det(G):
    m = len(G)
    if m == 1:
        return G[0][0]
    if m == 2:
        return _det2(G[0][0], G[0][1], G[1][0], G[1][1])
    return _det3(G[0], G[1], G[2])


def nonzero(x):
    return truth_or(x.is_positive(), (-x).is_positive())


def cone_membership(gens, u):
    """Kleene codes: ``u`` in the cone of the generators ``gens`` (3-tuples of interval
    arrays) for every realization (TRUE), for none (FALSE), or undetermined. TRUE is
    proven by a triple with certain non-negative Cramer coefficients, FALSE by a plane
    through two generators that certainly separates u from all the others."""
    K = u[0].shape[0]
    inside = np.full(K, TRUTH_FALSE, dtype=np.int8)
    outside = np.full(K, TRUTH_FALSE, dtype=np.int8)
    for a, b, c in itertools.combinations(range(len(gens)), 3):
        ea, eb, ec = gens[a], gens[b], gens[c]
        D = _det3(ea, eb, ec)
        lam = (_det3(u, eb, ec), _det3(ea, u, ec), _det3(ea, eb, u))
        for s in (1, -1):
            ok = (D._scale(s)).is_positive()
            for x in lam:
                ok = truth_and(ok, x._scale(s).is_nonnegative())
            inside = truth_or(inside, ok)
    # facets: a pair whose plane has every other generator strictly on one side; u is
    # inside when every pair is certainly a facet or certainly not one and u is on the
    # inner side of every facet (robust where u lies on a diagonal plane of the cone)
    facets_ok = np.full(K, TRUTH_TRUE, dtype=np.int8)
    for a, b in itertools.combinations(range(len(gens)), 2):
        side_u = _det3(gens[a], gens[b], u)
        others = [_det3(gens[a], gens[b], gens[c]) for c in range(len(gens)) if c not in (a, b)]
        pos = np.full(K, TRUTH_TRUE, dtype=np.int8)
        neg = np.full(K, TRUTH_TRUE, dtype=np.int8)
        mixed = np.full(K, TRUTH_FALSE, dtype=np.int8)
        anyp = np.full(K, TRUTH_FALSE, dtype=np.int8)
        anyn = np.full(K, TRUTH_FALSE, dtype=np.int8)
        for x in others:
            pos = truth_and(pos, x.is_positive())
            neg = truth_and(neg, (-x).is_positive())
            anyp = truth_or(anyp, x.is_positive())
            anyn = truth_or(anyn, (-x).is_positive())
        mixed = truth_and(anyp, anyn)
        ok = np.where(mixed == TRUTH_TRUE, TRUTH_TRUE,
                      np.where(pos == TRUTH_TRUE, side_u.is_nonnegative(),
                               np.where(neg == TRUTH_TRUE, (-side_u).is_nonnegative(),
                                        TRUTH_UNDETERMINED))).astype(np.int8)
        facets_ok = truth_and(facets_ok, np.where(ok == TRUTH_TRUE, TRUTH_TRUE,
                                                  TRUTH_UNDETERMINED).astype(np.int8))
        for s in (1, -1):
            sep = side_u._scale(-s).is_positive()  # y·u < 0
            for x in others:
                sep = truth_and(sep, x._scale(s).is_nonnegative())
            outside = truth_or(outside, sep)
    inside = truth_or(inside, facets_ok)
    return np.where(inside == TRUTH_TRUE, TRUTH_TRUE,
                    np.where(outside == TRUTH_TRUE, TRUTH_FALSE, TRUTH_UNDETERMINED)).astype(np.int8)


def assignment_code(C, v, il2, mu, alpha):
    """The Kleene code of one mode assignment ``alpha`` (mode names) over interval arrays
    (module docstring), with ``(forced_zero, det, vdet)``: where v = 0 is forced, and
    otherwise the determinant and ``det·v`` of the Cramer solution (None when not used).
    ``C``: per contact ``(N, T)``; ``v``: the command; ``il2 = b/b_θ``."""
    K = v[0].shape[0]
    W, R, owners = assignment_rows(C, alpha, mu)
    m = len(W)
    if m == 0:
        code = np.full(K, TRUTH_TRUE, dtype=np.int8)
        for N, _ in C:
            code = truth_and(code, dot3(N, v).is_nonnegative())
        return code, np.zeros(K, dtype=bool), None, None
    forced = np.full(K, TRUTH_FALSE, dtype=np.int8)
    if m >= 3:
        for rows in itertools.combinations(R, 3):
            forced = truth_or(forced, nonzero(_det3(*rows)))
    forced = forced == TRUTH_TRUE
    code = np.full(K, TRUTH_UNDETERMINED, dtype=np.int8)
    if forced.any():
        if any(md not in (BREAK, STICK) for md in alpha):
            c1 = np.full(K, TRUTH_FALSE, dtype=np.int8)
        else:
            gens = [tuple(n + (mu * t)._scale(s) for n, t in zip(N, T))
                    for (N, T), md in zip(C, alpha) if md == STICK for s in (1, -1)]
            u = (-v[0], -v[1], -(v[2] / il2))
            c1 = cone_membership(gens, u)
        code = np.where(forced, c1, code)
    det = vdet = None
    if m <= 3:
        MW, det, Dj = cramer(W, R, v, il2)
        vdet = tuple((det * v[c] + _sum(MW[j][c] * Dj[j] for j in range(m))).rounded(80)
                     for c in range(3))
        per_sign = []
        for s in (1, -1):
            ok = np.full(K, TRUTH_TRUE, dtype=np.int8)
            for i, ((N, T), md) in enumerate(zip(C, alpha)):
                if md == BREAK:
                    ok = truth_and(ok, dot3(N, vdet)._scale(s).is_nonnegative())
                    continue
                dn = Dj[owners.index((i, "n"))]._scale(s)
                ok = truth_and(ok, dn.is_nonnegative())
                if md == STICK:
                    dt = Dj[owners.index((i, "t"))]._scale(s)
                    ok = truth_and(ok, (mu * dn - dt).is_nonnegative(), (mu * dn + dt).is_nonnegative())
                else:
                    sg = s if md == SLIDE_POS else -s
                    ok = truth_and(ok, dot3(T, vdet)._scale(sg).is_positive())
            per_sign.append(ok)
        pos, neg = det.is_positive() == TRUTH_TRUE, (-det).is_positive() == TRUTH_TRUE
        c2 = np.where(pos, per_sign[0], np.where(neg, per_sign[1], TRUTH_UNDETERMINED))
        c2 = np.where(_slides_contradict(C, alpha), TRUTH_FALSE, c2)
        code = np.where(forced, code, c2).astype(np.int8)
    return code, forced, det, vdet


def assignment_rows(C, alpha, mu):
    """The reaction generators ``W``, the constrained rows ``R`` and their owners
    ``(contact, "n" | "t")`` of the mode assignment ``alpha``: a stick contributes N and T
    to both, a slide its friction cone's edge ``N − σμT`` (σ = +1 for slide+) to W and N
    to R, a break nothing (``C``: per contact ``(N, T)``; ``mu``: the friction array)."""
    W, R, owners = [], [], []
    for i, ((N, T), md) in enumerate(zip(C, alpha)):
        if md == BREAK:
            continue
        if md == STICK:
            W += [N, T]
            R += [N, T]
            owners += [(i, "n"), (i, "t")]
        else:
            mt = [mu * t for t in T]
            W.append(tuple(n - x for n, x in zip(N, mt)) if md == SLIDE_POS
                     else tuple(n + x for n, x in zip(N, mt)))
            R.append(N)
            owners.append((i, "n"))
    return W, R, owners


def cramer(W, R, v, il2):
    """The system ``G x = −h`` of an assignment, ``G = R M W``, ``h = R v``,
    ``M = diag(1, 1, b/b_θ)``, solved by Cramer's rule: ``(M W, det G, [det G_j])`` (x_j
    det G = det G_j, G_j: column j replaced by −h)."""
    m = len(W)
    MW = [(w[0], w[1], w[2] * il2) for w in W]
    G = [[dot3(r, mw) for mw in MW] for r in R]
    h = [dot3(r, v) for r in R]
    det = _det(G).rounded(80)
    Dj = [_det([[(-h[r]) if c == j else G[r][c] for c in range(m)] for r in range(m)]).rounded(80)
          for j in range(m)]
    return MW, det, Dj


def _slides_contradict(C, alpha):
    """Two sliding contacts and nothing else: N_1·v = N_2·v = 0 and σ_i T_i·v > 0 are
    contradictory when the linear relation c_1 T_1 + c_2 T_2 + c_3 N_1 + c_4 N_2 = 0 of the
    four vectors of R³ (c_1 = det[T_2, N_1, N_2], c_2 = −det[T_1, N_1, N_2]) has σ_1 c_1
    and σ_2 c_2 certainly non-negative and one certainly positive (then
    σ_1 c_1 (σ_1 T_1·v) + σ_2 c_2 (σ_2 T_2·v) = 0 cannot hold with both rates > 0;
    proofs/joint_modes.py). Bool per item (True: proven inconsistent)."""
    sl = [i for i, m in enumerate(alpha) if m != BREAK]
    if len(alpha) != 2 or len(sl) != 2 or any(m == STICK for m in alpha):
        return False
    (N1, T1), (N2, T2) = C
    s1 = 1 if alpha[0] == SLIDE_POS else -1
    s2 = 1 if alpha[1] == SLIDE_POS else -1
    c1 = _det3(T2, N1, N2)._scale(s1)
    c2 = (-_det3(T1, N1, N2))._scale(s2)
    out = np.zeros(c1.shape[0], dtype=bool)
    for g in (1, -1):
        a, b = c1._scale(g), c2._scale(g)
        nn = truth_and(a.is_nonnegative(), b.is_nonnegative())
        p = truth_or(a.is_positive(), b.is_positive())
        out |= truth_and(nn, p) == TRUTH_TRUE
    return out


def _sum(terms):
    terms = list(terms)
    out = terms[0]
    for t in terms[1:]:
        out = out + t
    return out


def joint_rule(contacts, v, b, b_theta, mu, il2=None):
    """The certified joint motion of one set of k contacts over interval arrays (shape K):
    ``contacts`` one ``(dx, dy, nx, ny)`` per contact. Returns ``(which, modes, jammed,
    velocity, codes)``: the index of the certain assignment (−1 none), the mode names
    (None where not certain) per item, jammed Kleene codes, the twist enclosure of the
    certain assignment ((3,) arrays; meaningless where not certain) and the (4^k, K)
    assignment codes."""
    il2 = b / b_theta if il2 is None else il2
    C = [contact_wrenches(*c) for c in contacts]
    k = len(C)
    K = v[0].shape[0]
    zero = v[0] * 0
    alphas = list(itertools.product(MODES, repeat=k))
    codes, forced, vel = [], [], []
    open_ = np.zeros(K, dtype=np.int64)  # assignments not proven inconsistent, per item
    for alpha in alphas:
        if (open_ >= 2).all():  # no item can be certain any more: the rest is not needed
            codes.append(np.full(K, TRUTH_UNDETERMINED, dtype=np.int8))
            forced.append(np.zeros(K, dtype=bool))
            vel.append((zero, zero, zero))
            continue
        code, fz, det, vdet = assignment_code(C, v, il2, mu, alpha)
        open_ += code != TRUTH_FALSE
        codes.append(code)
        forced.append(fz)
        if det is None:  # every contact breaks (v = v_c), or only the v = 0 branch applies
            vel.append(tuple(v) if all(m == BREAK for m in alpha) else (zero, zero, zero))
        else:
            vel.append(tuple(x / det for x in vdet))
    V = np.stack(codes)
    certain = ((V == TRUTH_TRUE).sum(axis=0) == 1) & ((V == TRUTH_FALSE).sum(axis=0) == len(alphas) - 1)
    which = np.where(certain, np.argmax(V == TRUTH_TRUE, axis=0), NO_ASSIGNMENT)
    modes = [alphas[w] if w != NO_ASSIGNMENT else None for w in which.tolist()]
    jammed = np.full(K, TRUTH_UNDETERMINED, dtype=np.int8)
    arith = type(v[0])
    vel_out = (zero, zero, zero)
    commanded = truth_or(*(nonzero(x) for x in v))
    for w in sorted(set(which.tolist()) - {NO_ASSIGNMENT}):
        sel = which == w
        vw = tuple(arith.where(forced[w], zero, vel[w][c]) for c in range(3))
        vel_out = tuple(arith.where(sel, vw[c], vel_out[c]) for c in range(3))
        moving = truth_or(*(nonzero(x) for x in vw))
        jam_w = np.where(forced[w], commanded,
                         np.where(moving == TRUTH_TRUE, TRUTH_FALSE, TRUTH_UNDETERMINED))
        jammed = np.where(sel, jam_w, jammed).astype(np.int8)
    return which, modes, jammed, vel_out, V
