"""The exact joint solution of two contacts against independent oracles (a check, not a test).

Run ``python tools/check_joint.py [--cases N] [--seed S]``. It generates exact two-contact
configurations of four families (N per family, default 600):

* ``peg``: a rectangular peg tilted in a chamferless hole, its leading corner on one wall
  and its side on the opposite top corner (two-point contact), insertion commands;
* ``groove``: a wedge with one vertex on each face of a V-groove;
* ``corner``: a block with one vertex on a floor and one on a wall;
* ``flush``: a block face flush on a floor (two corner contacts, the same normal),

with random exact damping, friction (including 0) and commands, and compares
:func:`tests.pathval.oracles.joint_exact.joint_motion` (a test oracle) with :func:`lcp_oracle`, a different
formulation solved by different code: the quasi-static Stewart–Trinkle linear
complementarity problem of the two contacts (per contact c_n, β⁺, β⁻, s >= 0 complementary
to N·v, s + T·v, s − T·v, μc_n − β⁺ − β⁻), every complementarity pattern a polyhedron
``{x >= 0 : A x = b}`` in standard form whose vertices and extreme rays are enumerated
exactly (Python ``fractions``, own Gaussian elimination; no flint, no pathval code). The
oracle's answer is the set of twists over all solutions and, when there is one, the mode
each contact shows. Frictionless cases are also compared with :func:`qp_oracle`, the KKT
enumeration of ``min ½ (v − v_c)ᵀ B (v − v_c)`` subject to ``N_i·v >= 0``.

A case agrees when both give the same status (one twist / several / none), the same twist
and the same modes. Prints the counts per family and status; exit status 1 on any
disagreement.
"""

from __future__ import annotations

import argparse
import itertools
import random
import sys
import time
from collections import Counter
from fractions import Fraction as Fr
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

# --------------------------------------------------------------------------- exact linear algebra
def _rref(rows, ncols):
    """Reduced row echelon form of a list of Fraction rows; returns (rows, pivots)."""
    R = [list(r) for r in rows]
    piv = []
    r = 0
    for c in range(ncols):
        p = next((i for i in range(r, len(R)) if R[i][c] != 0), None)
        if p is None:
            continue
        R[r], R[p] = R[p], R[r]
        inv = 1 / R[r][c]
        R[r] = [x * inv for x in R[r]]
        for i in range(len(R)):
            if i != r and R[i][c] != 0:
                f = R[i][c]
                R[i] = [x - f * y for x, y in zip(R[i], R[r])]
        piv.append(c)
        r += 1
        if r == len(R):
            break
    return R[:r], piv


def _basic_solutions(A, b, n):
    """The basic feasible solutions (vertices) of {x >= 0 : A x = b}, exact; None when
    the system has no solution at all."""
    E, piv = _rref([list(a) + [bb] for a, bb in zip(A, b)], n + 1)
    if n in piv:
        return None
    rank = len(piv)
    out = []
    for basis in itertools.combinations(range(n), rank):
        F, p2 = _rref([[row[j] for j in basis] + [row[n]] for row in E], rank + 1)
        if len(p2) < rank or rank in p2:
            continue
        xb = [F[i][rank] for i in range(rank)]
        if all(x >= 0 for x in xb):
            x = [Fr(0)] * n
            for j, val in zip(basis, xb):
                x[j] = val
            out.append(tuple(x))
    return out


def _vertices_and_rays(A, b, n):
    """Vertices and extreme rays of {x >= 0 : A x = b} (exact), or None when empty. The
    extreme rays are the vertices of {d >= 0 : A d = 0, Σ d = 1}."""
    verts = _basic_solutions(A, b, n)
    if not verts:
        return None
    rays = _basic_solutions(list(A) + [[Fr(1)] * n], [Fr(0)] * len(A) + [Fr(1)], n) or []
    return verts, rays


def _wrenches(d, nu):
    dx, dy = d
    nx, ny = nu
    return (nx, ny, dx * ny - dy * nx), (ny, -nx, -dx * nx - dy * ny)


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


# --------------------------------------------------------------------------- the LCP oracle
def lcp_oracle(contacts, v_c, b, b_theta, mu):
    """The independent solution: ``("unique", v, modes)``, ``("several", None, None)`` or
    ``("none", None, None)``. Contacts ``(d, nu)``, all Fractions."""
    k = len(contacts)
    NT = [_wrenches(d, nu) for d, nu in contacts]
    Ainv = (1 / b, 1 / b, 1 / b_theta)
    # z = (c_n, β+, β−, s) per contact; v = v_c + A Σ (c_n N + (β+ − β−) T)
    nz = 4 * k
    # v as affine in z: v = v_c + V z
    V = [[Fr(0)] * nz for _ in range(3)]
    for i, (N, T) in enumerate(NT):
        for comp in range(3):
            V[comp][4 * i] = Ainv[comp] * N[comp]
            V[comp][4 * i + 1] = Ainv[comp] * T[comp]
            V[comp][4 * i + 2] = -Ainv[comp] * T[comp]
    # y = M z + q (4 per contact)
    M, q = [], []
    for i, (N, T) in enumerate(NT):
        nv = [_dot(N, [V[c][j] for c in range(3)]) for j in range(nz)]
        tv = [_dot(T, [V[c][j] for c in range(3)]) for j in range(nz)]
        n0, t0 = _dot(N, v_c), _dot(T, v_c)
        s_col = [Fr(1) if j == 4 * i + 3 else Fr(0) for j in range(nz)]
        M.append(nv); q.append(n0)
        M.append([a + s for a, s in zip(tv, s_col)]); q.append(t0)
        M.append([s - a for a, s in zip(tv, s_col)]); q.append(-t0)
        fr = [Fr(0)] * nz
        fr[4 * i], fr[4 * i + 1], fr[4 * i + 2] = mu, Fr(-1), Fr(-1)
        M.append(fr); q.append(Fr(0))
    sols = []  # (set of v over the pattern or None if v varies, min-c_n-zero flags, c_n>0 flags)
    for pattern in itertools.product((0, 1), repeat=nz):
        # pattern[j] = 0: z_j = 0 (y_j free >= 0); 1: y_j = 0 (z_j free >= 0)
        S = [j for j in range(nz) if pattern[j]]
        var = [("z", j) if p else ("y", j) for j, p in enumerate(pattern)]
        # fast path: the equalities M_SS z_S = -q_S with a unique solution
        E, piv = _rref([[M[r][j] for j in S] + [-q[r]] for r in S], len(S) + 1)
        if len(S) in piv:
            continue
        if len(piv) == len(S):
            zS = [E[i][len(S)] for i in range(len(S))]
            z = [Fr(0)] * nz
            for j, val in zip(S, zS):
                z[j] = val
            if any(x < 0 for x in zS) or any(
                    sum(M[r][j] * z[j] for j in S) + q[r] < 0 for r in range(nz) if not pattern[r]):
                continue
            x = tuple(z[j] if kind == "z" else sum(M[j][jj] * z[jj] for jj in S) + q[j]
                      for kind, j in var)
            verts, rays = [x], []
        else:
            A, rhs = [], []
            for r in range(nz):
                row = []
                for kind, j in var:
                    if kind == "z":
                        row.append(M[r][j])
                    else:
                        row.append(Fr(-1) if j == r else Fr(0))
                A.append(row)
                rhs.append(-q[r])
            res = _vertices_and_rays(A, rhs, nz)
            if res is None:
                continue
            verts, rays = res

        def zvec(x):
            z = [Fr(0)] * nz
            for (kind, j), val in zip(var, x):
                if kind == "z":
                    z[j] = val
            return z

        def vel(z, with_vc=True):
            return tuple((v_c[c] if with_vc else 0) + sum(V[c][j] * z[j] for j in range(nz))
                         for c in range(3))

        vs = {vel(zvec(x)) for x in verts}
        varies = len(vs) > 1 or any(any(x != 0 for x in vel(zvec(r), False)) for r in rays)
        cn_zero = [any(zvec(x)[4 * i] == 0 for x in verts) for i in range(k)]
        cn_pos = [any(zvec(x)[4 * i] > 0 for x in verts) or any(zvec(r)[4 * i] > 0 for r in rays)
                  for i in range(k)]
        sols.append((None if varies else next(iter(vs)), cn_zero, cn_pos))
    if not sols:
        return "none", None, None
    vset = {s[0] for s in sols}
    if None in vset or len(vset) > 1:
        return "several", None, None
    (v,) = vset
    modes = []
    for i, (N, T) in enumerate(NT):
        tv = _dot(T, v)
        active = "stick" if tv == 0 else ("slide+" if tv > 0 else "slide-")
        lab = set()
        for _, cz, cp in sols:
            if cz[i]:
                lab.add("break")
            if cp[i]:
                lab.add(active)
        modes.append(lab.pop() if len(lab) == 1 else None)
    return "unique", v, tuple(modes)


# --------------------------------------------------------------------------- the QP oracle
def qp_oracle(contacts, v_c, b, b_theta):
    """Frictionless: the minimizer of ½ (v − v_c)ᵀ B (v − v_c) s.t. N_i·v >= 0 by KKT
    enumeration over active sets (needs linearly independent N_i); returns (v, active
    flags), or None when the normals are dependent."""
    Ns = [_wrenches(d, nu)[0] for d, nu in contacts]
    Ainv = (1 / b, 1 / b, 1 / b_theta)
    k = len(Ns)
    E, piv = _rref([list(N) for N in Ns], 3)
    if len(piv) < k:
        return None
    found = []
    for S in itertools.product((0, 1), repeat=k):
        act = [i for i in range(k) if S[i]]
        # v = v_c + A Σ λ_i N_i, N_j·v = 0 for j in act
        rows = []
        for j in act:
            rows.append([_dot(Ns[j], [Ainv[c] * Ns[i][c] for c in range(3)]) for i in act]
                        + [-_dot(Ns[j], v_c)])
        lam = []
        if act:
            F, p = _rref(rows, len(act) + 1)
            if len(p) < len(act):
                continue
            lam = [F[r][len(act)] for r in range(len(act))]
        if any(x < 0 for x in lam):
            continue
        v = tuple(v_c[c] + sum(l * Ainv[c] * Ns[i][c] for l, i in zip(lam, act)) for c in range(3))
        if all(_dot(Ns[j], v) >= 0 for j in range(k)):
            found.append((v, tuple(bool(S[i]) and lam[act.index(i)] > 0 for i in range(k))))
    return found[0] if found else None


# --------------------------------------------------------------------------- generators
def _rot(t):
    """An exact rotation: (cos, sin) of the angle 2 atan t."""
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)


def _fr(rnd, lo, hi, den=8):
    return Fr(rnd.randint(int(lo * den), int(hi * den)), den)


def _common(rnd):
    b = Fr(rnd.choice([1, 2, 5]))
    bt = b * Fr(rnd.choice([1, 4, 25, 100, 400]))
    mu = rnd.choice([Fr(0), Fr(1, 10), Fr(1, 4), Fr(1, 2), Fr(3, 4), Fr(1), Fr(3, 2)])
    return b, bt, mu


def gen_peg(rnd):
    """Peg of half-width r tilted CCW by φ: its bottom-right corner on the right wall
    x = w, its left side on the hole's top-left corner (−w, 0) at depth s along the side.
    Reference point: the peg's tip (bottom centre). Insertion-like commands."""
    r = _fr(rnd, 2, 10, 2)
    c, s_ = _rot(Fr(rnd.randint(1, 40), 400))
    sB = _fr(rnd, 1, 40, 2)
    w = r * c + sB * s_ / 2
    p0 = (-w - (c * (-r) - s_ * sB), -(s_ * (-r) + c * sB))
    cBR = (p0[0] + c * r, p0[1] + s_ * r)
    dA = (cBR[0] - p0[0], cBR[1] - p0[1])
    dB = (-w - p0[0], -p0[1])
    contacts = [(dA, (Fr(-1), Fr(0))), (dB, (c, s_))]
    v = (_fr(rnd, -1, 1), _fr(rnd, -3, 1), _fr(rnd, -1, 1, 64) / 4)
    return contacts, v


def gen_groove(rnd):
    """Wedge with one vertex on each face of a V-groove (faces y = −sL x and y = sR x)."""
    sL, sR = _fr(rnd, 1, 4, 4), _fr(rnd, 1, 4, 4)
    a1, a2 = _fr(rnd, 1, 6, 2), _fr(rnd, 1, 6, 2)
    p1, p2 = (-a1, sL * a1), (a2, sR * a2)
    ref = (_fr(rnd, -3, 3, 2), _fr(rnd, 2, 12, 2))
    contacts = [((p1[0] - ref[0], p1[1] - ref[1]), (sL, Fr(1))),
                ((p2[0] - ref[0], p2[1] - ref[1]), (-sR, Fr(1)))]
    v = (_fr(rnd, -2, 2), _fr(rnd, -3, 1), _fr(rnd, -1, 1, 64) / 4)
    return contacts, v


def gen_corner(rnd):
    """Block with a vertex on the floor y = 0 and one on the wall x = 0."""
    p1, p2 = (_fr(rnd, 1, 10, 2), Fr(0)), (Fr(0), _fr(rnd, 1, 10, 2))
    ref = (_fr(rnd, 0, 10, 2), _fr(rnd, 0, 10, 2))
    contacts = [((p1[0] - ref[0], p1[1] - ref[1]), (Fr(0), Fr(1))),
                ((p2[0] - ref[0], p2[1] - ref[1]), (Fr(1), Fr(0)))]
    v = (_fr(rnd, -2, 2), _fr(rnd, -2, 2), _fr(rnd, -1, 1, 64) / 4)
    return contacts, v


def gen_flush(rnd):
    """Block face flush on the floor: two corner contacts with the same normal."""
    x1 = _fr(rnd, -8, 0, 2)
    x2 = x1 + _fr(rnd, 1, 10, 2)
    ref = (_fr(rnd, -6, 6, 2), _fr(rnd, 0, 8, 2))
    contacts = [((x1 - ref[0], -ref[1]), (Fr(0), Fr(1))), ((x2 - ref[0], -ref[1]), (Fr(0), Fr(1)))]
    v = (_fr(rnd, -2, 2), _fr(rnd, -2, 1), _fr(rnd, -1, 1, 64) / 4)
    return contacts, v


FAMILIES = {"peg": gen_peg, "groove": gen_groove, "corner": gen_corner, "flush": gen_flush}


# --------------------------------------------------------------------------- comparison
def _status_of(jm):
    return {"unique": "unique", "ill-posed": "several", "inconsistent": "none"}.get(jm.status,
                                                                                jm.status)


def compare_case(contacts, v, b, bt, mu):
    """None when the solver and the oracles agree, else a description of the difference.
    Also returns the solver's result."""
    from flint import fmpq

    from tests.pathval.oracles.joint_exact import joint_motion

    def q(x):
        return fmpq(x.numerator, x.denominator)

    jm = joint_motion([((q(d[0]), q(d[1])), (q(n[0]), q(n[1]))) for d, n in contacts],
                      tuple(q(x) for x in v), q(b), q(bt), q(mu))
    st, ov, om = lcp_oracle(contacts, v, b, bt, mu)
    mine = _status_of(jm)
    if mine != st:
        return f"status {jm.status} vs oracle {st}", jm
    if st == "unique":
        jv = tuple(Fr(int(x.p), int(x.q)) for x in jm.velocity)
        if jv != ov:
            return f"velocity {jv} vs oracle {ov}", jm
        if tuple(jm.modes) != om:
            return f"modes {jm.modes} vs oracle {om}", jm
        if mu == 0:
            qp = qp_oracle(contacts, v, b, bt)
            if qp is not None and qp[0] != jv:
                return f"velocity {jv} vs QP {qp[0]}", jm
    elif mu == 0:
        return "frictionless case not unique", jm
    return None, jm


def run(cases_per_family: int, seed: int, families=FAMILIES, verbose=True):
    rnd = random.Random(seed)
    counts, bad = Counter(), []
    for fam, gen in families.items():
        for _ in range(cases_per_family):
            contacts, v = gen(rnd)
            b, bt, mu = _common(rnd)
            diff, jm = compare_case(contacts, v, b, bt, mu)
            key = jm.status
            if jm.status == "unique":
                key += " jammed" if jm.jammed else " moving"
            counts[(fam, key)] += 1
            if diff:
                bad.append((fam, contacts, v, b, bt, mu, diff))
    if verbose:
        for (fam, key), n in sorted(counts.items()):
            print(f"{fam:8s} {key:18s} {n}")
    return counts, bad


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=600, help="cases per family")
    ap.add_argument("--seed", type=int, default=11)
    a = ap.parse_args(argv)
    t = time.time()
    counts, bad = run(a.cases, a.seed)
    total = sum(counts.values())
    print(f"{total} cases, {total - len(bad)} agree, {len(bad)} disagree "
          f"({time.time() - t:.1f} s)")
    for b in bad[:10]:
        print("DISAGREE", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
