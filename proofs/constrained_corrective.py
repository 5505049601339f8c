"""Claims behind the error-corrective test of constrained motion (pathval.motion.constrained).

The reference is the nominal constrained configuration c_P = c + s, s = −φ(c) ν_P/|ν_P|²
(the nominal configuration moved along the contact normal onto the contact's C-surface,
its orientation kept), moving with the nominal compliant velocity v_P = v + B⁻¹ w_R(c_P).
A contact configuration c_A moves with v_A = v + B⁻¹ w_R(c_A), so Δ' = c_A − c_P moves
with dΔ'/dt = B⁻¹ D, D = w_R(c_A) − w_R(c_P). This script shows:

1. b · d/dt |Δ'|²_M = margin_formula(Δ'·D, DᵀB⁻¹D, T=0) = 2 Δ'·D along that motion, and
   the one-step change (b/T)(|Δ' + T B⁻¹D|²_M − |Δ'|²_M) = margin_formula(Δ'·D, DᵀB⁻¹D, T)
   (pathval.contacts.reactions.margin_formula, the code's own formula); the one-step margin
   exceeds the continuous one by T DᵀB⁻¹D >= 0, so a sample's TRUE implies the continuous
   condition at it; a piece's T = 0 condition at every configuration of it gives a
   non-increasing |Δ'| along the piece (proofs/continuous_corrective.py, claim 5);
2. the shift puts c_P on the C-surface of the feature pair exactly, for both contact kinds
   (the gap is affine along ν_P with slope |ν_P|²); when c is on the surface (φ = 0),
   c_P = c: the reference coincides with the nominal configuration;
3. the Differences arithmetic propagates actual − reference exactly (sums, products,
   quotients, squares, on symbols);
4. for an object vertex on an obstacle edge with no relative rotation error, the contact
   quantities (d, ν) at c_A and c_P coincide, so D = 0 and the margin is 0;
5. the code (pathval.motion.constrained.constrained_margins, through
   pathval.motion.corrective.margins with method="constrained") run on random exact
   point enclosures (both kinds, every mode, T in 0, 1, rigid and rotating items) encloses
   E' computed here independently: geometry built in the world frame, the surface through
   c_A, φ(c), c_P and both reactions solved afresh from the damping law (50-digit
   mpmath); and margins(method="constrained") decides by the definition: TRUE when the
   paper's E <= 0 or E' <= 0 is certain, FALSE when both > 0 are;
6. deliberately wrong variants fail claim 5: the shift with its sign flipped, the
   reference's normal left at c_A's orientation for an edge-vertex contact, the T term
   dropped;
7. a realization of the peg along the wall (tilted 0.05 rad, sliding up) with a rotation
   error of 0.002 rad where E' > 0: the deviation from the constrained nominal motion
   grows, so the test must not certify rotating single contacts (docs/model.md);
8. with no rotation error at all, two realizations of that peg reaching the wall at
   different times turn apart (the single corner's reaction has a moment) and then E' > 0
   for a slip along the wall, and likewise for the corner of the chamfer-following
   insertion on its 45° chamfer: E' certifies nothing where the motion turns, and the code
   reports `still` only where the moments at c_A and c_P are exactly 0 (checked against
   the reference at the random points), and margins(method="constrained") uses E' only
   there (the decision rule of claim 5);
9. two kept vertex-edge contacts on one edge force ω = 0 (the flush face,
   pathval.motion.constrained.rigid_vertex_edge_set).
"""
import os
import random
import sys
import types

import mpmath as mp
import numpy as np
import sympy as sp
from flint import fmpq

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from _check import claim, finish, zero  # noqa: E402

from exactgeo import ExactIntervals  # noqa: E402
from pathval.contacts import mechanics  # noqa: E402
import pathval.motion.constrained as con  # noqa: E402
import pathval.motion.corrective as code  # noqa: E402

mp.mp.dps = 50

# 1. ------------------------------------------------------------------------------------
b, bt, T, t = sp.symbols("b b_theta T t", positive=True)
M = sp.diag(1, 1, bt / b)
Binv = sp.diag(1 / b, 1 / b, 1 / bt)
Dfun = sp.Matrix([sp.Function(n)(t) for n in ("X", "Y", "Th")])
wfun = sp.Matrix([sp.Function(n)(t) for n in ("Dx", "Dy", "Dt")])
flow = {sp.Derivative(Dfun[i], t): (Binv * wfun)[i] for i in range(3)}
ddt = sp.diff((Dfun.T * M * Dfun)[0], t).subs(flow)
claim("b · d/dt |Δ'|²_M = margin_formula(Δ'·D, DᵀB⁻¹D, 0) along dΔ'/dt = B⁻¹D",
      zero(b * ddt - code.margin_formula(Dfun.dot(wfun), (wfun.T * Binv * wfun)[0], 0)))
Dp = sp.Matrix(sp.symbols("P_x P_y P_t", real=True))
Dw = sp.Matrix(sp.symbols("D_x D_y D_t", real=True))
pairing, quad = Dp.dot(Dw), (Dw.T * Binv * Dw)[0]
step = ((Dp + T * Binv * Dw).T * M * (Dp + T * Binv * Dw))[0] - (Dp.T * M * Dp)[0]
claim("(b/T)(|Δ' + T B⁻¹D|² − |Δ'|²) = margin_formula(Δ'·D, DᵀB⁻¹D, T)",
      zero(b / T * step - code.margin_formula(pairing, quad, T)))
claim("margin(T) − margin(0) = T DᵀB⁻¹D = T((D_x² + D_y²)/b + D_θ²/b_θ) >= 0",
      zero(code.margin_formula(pairing, quad, T) - code.margin_formula(pairing, quad, 0)
           - T * ((Dw[0]**2 + Dw[1]**2) / b + Dw[2]**2 / bt)))

# 2. ------------------------------------------------------------------------------------
x, y, th, Px, Py, h, ax, ay, Ux, Uy, Wx, Wy = sp.symbols(
    "x y theta P_x P_y h a_x a_y U_x U_y W_x W_y", real=True)


def R(q):
    return sp.Matrix([[sp.cos(q), -sp.sin(q)], [sp.sin(q), sp.cos(q)]])


J = sp.Matrix([[0, -1], [1, 0]])
tv = sp.Matrix([x, y])
nu = sp.Matrix([ay, -ax])  # vertex-edge: outward normal of the obstacle edge a
gap_ve = lambda q, ang: nu.dot(q + R(ang) * sp.Matrix([Px, Py])) - h  # noqa: E731
phi = gap_ve(tv, th)
sP = -phi * nu / nu.dot(nu)
claim("vertex-edge: gap(c + s) = 0 with s = −φ ν/|ν|²", zero(gap_ve(tv + sP, th)))
nb = J * sp.Matrix([ax, ay])  # edge-vertex: inward normal of the object edge (body)
gap_ev = lambda q, ang: nb.dot(sp.Matrix([Ux, Uy]) - R(-ang) * (sp.Matrix([Wx, Wy]) - q))  # noqa: E731
phi_e = gap_ev(tv, th)
nP = R(th) * nb
sE = -phi_e * nP / nP.dot(nP)
claim("edge-vertex: gap(c + s) = 0 with s = −φ ν_P/|ν_P|², ν_P = R(θ_c) ν_b",
      zero(sp.simplify(gap_ev(tv + sE, th))))
phs = sp.symbols("phi_c", real=True)
claim("φ(c) = 0 gives s = 0 (c_P = c)",
      all(zero((-phs * nu / nu.dot(nu))[i].subs(phs, 0)) for i in range(2)))

# 3. ------------------------------------------------------------------------------------
p1, d1, p2, d2 = sp.symbols("p1 d1 p2 d2", real=True)
X1, X2 = con.Differences(p1, d1), con.Differences(p2, d2)
A1, A2 = p1 + d1, p2 + d2
ok3 = True
for name, got, want in (("+", X1 + X2, A1 + A2), ("−", X1 - X2, A1 - A2), ("×", X1 * X2, A1 * A2),
                        ("/", X1 / X2, A1 / A2), ("square", X1.square(), A1**2),
                        ("−x", -X1, -A1), ("x×3", X1 * 3, 3 * A1), ("1−x", 1 - X1, 1 - A1)):
    okk = zero(got.p + got.d - want) and zero(got.p - want.subs({d1: 0, d2: 0}))
    claim(f"Differences {name}: p + d is the actual value, p the reference's", okk)
    ok3 = ok3 and okk

# 4. ------------------------------------------------------------------------------------
dth = sp.symbols("dth", real=True)
Pb = sp.Matrix([Px, Py])
claim("vertex-edge, no relative rotation: d_A − d_P = (R(θ_c + Δθ) − R(θ_c)) P_b = 0 at Δθ = 0 "
      "and ν_A = ν_P (the edge's), so D = 0",
      zero(((R(th + dth) - R(th)) * Pb).subs(dth, 0)[0]) and
      zero(((R(th + dth) - R(th)) * Pb).subs(dth, 0)[1]))

# 5. ------------------------------------------------------------------------------------


def _q(rng, lo, hi, den=10**6):
    return fmpq(rng.randint(int(lo * den), int(hi * den)), den)


def mpf(q):
    return mp.mpf(int(q.p)) / int(q.q)


def rot(a):
    return mp.matrix([[mp.cos(a), -mp.sin(a)], [mp.sin(a), mp.cos(a)]])


def forms(d, n):
    tt = (n[1], -n[0])
    N = mp.matrix([n[0], n[1], d[0] * n[1] - d[1] * n[0]])
    Tm = mp.matrix([tt[0], tt[1], d[0] * tt[1] - d[1] * tt[0]])
    return N, Tm


def reaction(N, Tm, v, bb, bbt, mu, mode):
    """w_R of the damping law B v_o = B v + w, w = f_n N + f_t T, solved afresh."""
    A = mp.diag([1 / bb, 1 / bb, 1 / bbt])
    Bv = mp.matrix([bb * v[0], bb * v[1], bbt * v[2]])
    # N·A(Bv + fn N + ft T) = 0 (and T·(...) = 0 for stick)
    aNN = (N.T * A * N)[0]
    aNT = (N.T * A * Tm)[0]
    aTT = (Tm.T * A * Tm)[0]
    nB, tB = (N.T * A * Bv)[0], (Tm.T * A * Bv)[0]
    if mode == mechanics.STICK:
        det = aNN * aTT - aNT**2
        fn = (-nB * aTT + tB * aNT) / det
        ft = (-tB * aNN + nB * aNT) / det
    else:
        sg = 1 if mode == mechanics.SLIDE_POS else -1
        fn = -nB / (aNN - sg * mu * aNT)
        ft = -sg * mu * fn
    return fn * N + ft * Tm, fn, ft


def draw(rng, kind, rigid):
    """A random scene in the world frame with c_A on the surface (exact inputs)."""
    P = dict(kind=kind, b=_q(rng, 0.5, 3), bt=_q(rng, 10, 100), mu=_q(rng, 0, 1.0),
             th=_q(rng, -0.3, 0.3), dth=fmpq(0) if rigid else _q(rng, -0.02, 0.02),
             dt=(_q(rng, -0.3, 0.3), _q(rng, -0.3, 0.3)), c=(_q(rng, -3, 3), _q(rng, -3, 3)),
             n=(_q(rng, -2, 2), _q(rng, 0.2, 2)), U=(_q(rng, -6, 6), _q(rng, -6, 6)),
             v=(_q(rng, -1, 1), _q(rng, -1, 1), _q(rng, -0.05, 0.05)),
             off=_q(rng, -0.4, 0.4))
    return P


def geometry(P):
    """c_A, φ(c), c_P, d and ν at both, in 50 digits (independent of the code)."""
    th_c, dthv = mpf(P["th"]), mpf(P["dth"])
    th_a = th_c + dthv
    c = mp.matrix([mpf(P["c"][0]), mpf(P["c"][1])])
    tA = c + mp.matrix([mpf(P["dt"][0]), mpf(P["dt"][1])])
    n = mp.matrix([mpf(P["n"][0]), mpf(P["n"][1])])
    U = mp.matrix([mpf(P["U"][0]), mpf(P["U"][1])])
    if P["kind"] == 0:  # object vertex U (body) on an obstacle edge of normal n
        dA = rot(th_a) * U
        hh = (n.T * (tA + dA))[0]  # the edge's line through the vertex at c_A
        ph = (n.T * (c + rot(th_c) * U))[0] - hh
        nA = nP = n
        tP = c - ph * nP / (nP.T * nP)[0]
        dP = rot(th_c) * U
    else:  # object edge (inward normal n, body, through U) on an obstacle vertex W
        W = tA + rot(th_a) * U  # the vertex on the edge at c_A
        ph = (n.T * (U - rot(-th_c) * (W - c)))[0]
        nA, nP = rot(th_a) * n, rot(th_c) * n
        tP = c - ph * nP / (nP.T * nP)[0]
        dA, dP = W - tA, W - tP
    NA = mp.matrix([nA[0], nA[1], dA[0] * nA[1] - dA[1] * nA[0]])
    rho = NA[0] * (tA[0] - c[0]) + NA[1] * (tA[1] - c[1]) + NA[2] * dthv + ph  # N·Δ = −φ + ρ
    return dict(tA=tA, tP=tP, c=c, dA=dA, dP=dP, nA=nA, nP=nP, phi=ph, dth=dthv, rho=rho)


def tiny(vals, eps=mp.mpf(10)**-40):
    lo = [fmpq(int(mp.floor((v - eps) * 10**45)), 10**45) for v in vals]
    hi = [fmpq(int(mp.ceil((v + eps) * 10**45)), 10**45) for v in vals]
    return ExactIntervals.from_bounds(lo, hi)


def run(pts, Tv, bb, bbt):
    """pathval.motion.corrective.margins(method="constrained") on one batch."""
    X = ExactIntervals
    geo = [geometry(P) for P in pts]
    exact = lambda f: X.from_fmpq([f(P) for P in pts])  # noqa: E731
    td = types.SimpleNamespace(cls=X, b=X.from_fmpq(bb), bt=X.from_fmpq(bbt),
                               inv_L2=X.from_fmpq(bb / bbt))
    G = types.SimpleNamespace(
        drx=tiny([g["dA"][0] for g in geo]), dry=tiny([g["dA"][1] for g in geo]),
        nrx=tiny([g["nA"][0] for g in geo]), nry=tiny([g["nA"][1] for g in geo]),
        rot_obs=(X.from_fmpq([fmpq(1)] * len(pts)), X.from_fmpq([fmpq(0)] * len(pts))),
        mu=exact(lambda P: P["mu"]), gap_c=tiny([g["phi"] for g in geo]),
        curv=X.from_fmpq([fmpq(int(mp.ceil(abs(g["rho"]) * 10**45)), 10**45) for g in geo]),
        dtx=exact(lambda P: P["dt"][0]), dty=exact(lambda P: P["dt"][1]),
        dth=exact(lambda P: P["dth"]))
    v = tuple(exact(lambda P, k=k: P["v"][k]) for k in range(3))
    kinds = np.array([P["kind"] for P in pts])
    rigid = np.array([P["dth"] == 0 for P in pts])
    paper, _, data = code.margins(td, G, v, Tv, "paper")
    _, mode, _, _, _ = mechanics.modes_and_labels(data[0], G.mu)
    act = np.flatnonzero(mode > 0)
    margin = X.zeros(len(pts))
    has = np.zeros(len(pts), dtype=bool)
    m_c, has_c, _, still_c = con.constrained_margins(td, G, v, mode, act, kinds[act],
                                                     rigid[act], Tv)
    margin[act] = m_c
    has[act] = has_c
    still = np.zeros(len(pts), dtype=bool)
    still[act] = still_c
    comb, has_comb, _ = code.margins(td, G, v, Tv, "constrained", kinds, rigid)
    COMBINED.append((paper, margin, has & still, comb, has_comb, mode))
    STILL.append((pts, geo, mode, still, Tv, bb, bbt))
    return geo, mode, has, margin


COMBINED: list = []
STILL: list = []


def reference(P, g, mode, Tv, bb, bbt):
    """E' at the point, from scratch (c_P for any sign of φ(c))."""
    v = [mpf(x) for x in P["v"]]
    mu = mpf(P["mu"])
    NA, TA = forms(g["dA"], g["nA"])
    wA, fnA, ftA = reaction(NA, TA, v, bb, bbt, mu, mode)
    A = mp.diag([1 / bb, 1 / bb, 1 / bbt])
    NP, TP = forms(g["dP"], g["nP"])
    wP, fnP, ftP = reaction(NP, TP, v, bb, bbt, mu, mode)
    D = wA - wP
    Dp_ = mp.matrix([g["tA"][0] - g["tP"][0], g["tA"][1] - g["tP"][1], g["dth"]])
    return 2 * (Dp_.T * D)[0] + Tv * (D.T * A * D)[0], (fnA, ftA, fnP, ftP, mu)


def check(seed=20261216, n=48):
    """Failures of claim 5 (the code against the reference) and the modes seen."""
    rng = random.Random(seed)
    bad, seen = [], {}
    for Tv in (0, 1):
        for kind in (0, 1):
            for rigid in (True, False):
                bb, bbt = _q(rng, 0.5, 3), _q(rng, 10, 100)
                pts = [draw(rng, kind, rigid) for _ in range(n)]
                geo, mode, has, margin = run(pts, Tv, bb, bbt)
                for k, (P, g) in enumerate(zip(pts, geo)):
                    if mode[k] <= 0 or not has[k]:
                        continue
                    m = mechanics.MODES[mode[k]]
                    e, (fnA, ftA, fnP, ftP, mu) = reference(P, g, m, Tv, mpf(bb), mpf(bbt))
                    valid = fnA >= 0 and abs(ftA) <= mu * fnA * (1 + mp.mpf(10)**-30)
                    valid = valid and fnP >= 0 and abs(ftP) <= mu * fnP * (1 + mp.mpf(10)**-30)
                    lo, hi = mpf(margin.lo[k]), mpf(margin.hi[k])
                    tol = mp.mpf(10)**-25 * (1 + abs(e))
                    ok = valid and lo - tol <= e <= hi + tol and \
                        hi - lo <= mp.mpf(10)**-20 * (1 + abs(e))
                    key = (kind, rigid, m, bool(g["phi"] > 0))
                    seen[key] = seen.get(key, 0) + 1
                    if not ok:
                        bad.append((Tv, kind, rigid, m, k, float(e), float(lo), float(hi)))
    return bad, seen


bad, seen = check()
for kind in (0, 1):
    for m in (mechanics.STICK, mechanics.SLIDE_POS, mechanics.SLIDE_NEG):
        cnt = sum(v for (kk, _, mm, _), v in seen.items() if kk == kind and mm == m)
        claim(f"kind {kind}, mode {m} occurs ({cnt} items)", cnt >= 3)
claim("the nominal configuration occurs outside (φ(c) > 0) and on or beyond the surface",
      any(k[3] for k in seen) and any(not k[3] for k in seen))
claim(f"the code's constrained margin encloses the reference E' at {sum(seen.values())} random "
      f"points; failures: {bad[:4]}", not bad)


def rule(pc, cc, hc):
    """The definition: error-corrective when E <= 0 or E' <= 0, not when both > 0; E' only
    where the reference's mode is certain and the motion certainly does not turn (hc)."""
    if pc == -1 or (hc and cc == -1):
        return -1  # certainly <= 0
    if pc == 1 and hc and cc == 1:
        return 1
    return None


mism = 0
for paper, m_c, has_c, comb, has_comb, mode in COMBINED:
    pc, cc, ck = paper.is_positive(), m_c.is_positive(), comb.is_positive()
    for k in np.flatnonzero(mode > 0):
        want = rule(int(pc[k]), int(cc[k]), bool(has_c[k]))
        got = int(ck[k]) if has_comb[k] and ck[k] != 0 else None
        mism += want != got
claim(f"margins(method='constrained') decides as 'E <= 0 or E' <= 0' / 'both > 0' from the "
      f"two margins ({sum(int((m > 0).sum()) for *_, m in COMBINED)} items; mismatches {mism})",
      mism == 0)
# the rotation gate: `still` only where the reaction's moment is 0 at c_A and at c_P
turning_still = 0
for pts_, geo_, mode_, still_, Tv_, bb_, bbt_ in STILL:
    for k in np.flatnonzero(still_):
        m = mechanics.MODES[mode_[k]]
        NA, TA = forms(geo_[k]["dA"], geo_[k]["nA"])
        NP, TP = forms(geo_[k]["dP"], geo_[k]["nP"])
        wA = reaction(NA, TA, [mpf(x) for x in pts_[k]["v"]], mpf(bb_), mpf(bbt_),
                      mpf(pts_[k]["mu"]), m)[0]
        wP = reaction(NP, TP, [mpf(x) for x in pts_[k]["v"]], mpf(bb_), mpf(bbt_),
                      mpf(pts_[k]["mu"]), m)[0]
        turning_still += abs(wA[2]) > mp.mpf(10)**-30 or abs(wP[2]) > mp.mpf(10)**-30
claim(f"constrained_margins reports `still` (no turn) only where the reference's moments at "
      f"c_A and c_P are 0 ({sum(int(x[3].sum()) for x in STILL)} items still, "
      f"{turning_still} of them turning)", turning_still == 0)
# rigid vertex-edge items with φ(c) <= 0: exactly zero
rng = random.Random(7)
pts = [draw(rng, 0, True) for _ in range(40)]
geo, mode, has, margin = run(pts, 1, fmpq(1), fmpq(400))
zeros = [k for k in range(len(pts)) if mode[k] > 0 and has[k] and geo[k]["phi"] <= 0]
claim(f"rigid vertex-edge, φ(c) <= 0: the margin is exactly [0, 0] ({len(zeros)} items)",
      len(zeros) >= 5 and all(margin.lo[k] == 0 and margin.hi[k] == 0 for k in zeros))

# 6. ------------------------------------------------------------------------------------
orig_shift, orig_formula = con.reference_shift, code.margin_formula


def flipped_shift(gap, nu):
    sx, sy = orig_shift(gap, nu)
    return -sx, -sy


con.reference_shift = flipped_shift
bad_flip, _ = check(n=24)
con.reference_shift = orig_shift
claim(f"a flipped shift (c_P = c + φν/|ν|²) fails claim 5 ({len(bad_flip)} failures)",
      len(bad_flip) > 0)

orig_rotate = con.rotate
con.rotate = lambda cs, ax_, ay_, bits=80: (ax_, ay_)  # ν_P and d_P left at c_A's orientation
bad_rot, _ = check(n=24)
con.rotate = orig_rotate
claim(f"the reference's normal and contact point left at c_A's orientation fail claim 5 "
      f"({len(bad_rot)} failures)", len(bad_rot) > 0)

# the T term dropped, in the one formula both margins use (imported by each module)
code.margin_formula = con.margin_formula = lambda pr, qd, T_: pr * 2
bad_t, _ = check(n=24)
code.margin_formula = con.margin_formula = orig_formula
claim(f"dropping T DᵀB⁻¹D fails claim 5 ({len(bad_t)} failures)", len(bad_t) > 0)

# 7. ------------------------------------------------------------------------------------
# the peg along the wall, tilted by 0.05 rad: its upper-left corner U = (−5, 5) on the wall
# x = −5 (normal (1, 0)), command up and slightly into the wall, μ = 0.3, B = diag(1, 1, 400)
U_ = mp.matrix([-5, 5])
n_ = mp.matrix([1, 0])
v_ = [-mp.mpf(1) / 840, mp.mpf(83) / 168, 0]
worst = None
for dy_ in (mp.mpf("-0.1"), mp.mpf("0.1")):
    dA_ = rot(mp.mpf("0.052")) * U_
    dP_ = rot(mp.mpf("0.05")) * U_
    wA_, fa_, _ = reaction(*forms(dA_, n_), v_, 1, 400, mp.mpf("0.3"), mechanics.SLIDE_NEG)
    wP_, fp_, _ = reaction(*forms(dP_, n_), v_, 1, 400, mp.mpf("0.3"), mechanics.SLIDE_NEG)
    # slide− (the contact point moves up the wall) is the mode at both: f_n >= 0 and the
    # velocity of the contact point along +y
    for dd, ww, ff in ((dA_, wA_, fa_), (dP_, wP_, fp_)):
        vo = [v_[0] + ww[0], v_[1] + ww[1], v_[2] + ww[2] / 400]
        slip = vo[1] + vo[2] * dd[0]  # y-velocity of the contact point
        claim("  the witness's mode is slide− at c_A and c_P (f_n >= 0, slipping up)",
              ff >= 0 and slip > 0)
    tA_ = mp.matrix([0, dy_])  # both on the wall: x follows from the corner's position
    tA_[0] = (-5 - dA_[0]) - (-5 - dP_[0])
    Dd = mp.matrix([tA_[0], tA_[1], mp.mpf("0.002")])
    e_ = 2 * (Dd.T * (wA_ - wP_))[0]
    worst = e_ if worst is None else max(worst, e_)
claim(f"peg along the wall, rotation error 0.002 rad, slip ±0.1 along the wall: "
      f"max E' = {mp.nstr(worst, 6)} > 0 (the deviation grows: not certifiable)", worst > 0)

# 8. ------------------------------------------------------------------------------------
# the same tilted peg with NO rotation error: two realizations whose translations differ
# by 0.1 along the wall's normal. The reference touches the wall first and, while the other
# still moves freely (at the command's normal speed 1/840), it turns with ω = w_R,θ / b_θ;
# when the second touches, their orientations differ by ω·Δt (first order), and with that
# difference the deviation grows for one sign of the slip along the wall.
dP8 = rot(mp.mpf("0.05")) * U_
wP8, fp8, _ = reaction(*forms(dP8, n_), v_, 1, 400, mp.mpf("0.3"), mechanics.SLIDE_NEG)
omega = wP8[2] / 400
dt8 = mp.mpf("0.1") / (mp.mpf(1) / 840)
dth8 = omega * dt8
claim(f"a single corner on the wall turns: ω = {mp.nstr(omega, 6)} rad per unit time "
      f"(f_n = {mp.nstr(fp8, 6)} > 0)", fp8 > 0 and abs(omega) > mp.mpf(10)**-6)
worst8 = None
for dy_ in (mp.mpf("-0.1"), mp.mpf("0.1")):
    dA8 = rot(mp.mpf("0.05") + dth8) * U_
    wA8, fa8, _ = reaction(*forms(dA8, n_), v_, 1, 400, mp.mpf("0.3"), mechanics.SLIDE_NEG)
    Dd = mp.matrix([(-5 - dA8[0]) - (-5 - dP8[0]), dy_, dth8])
    e8 = 2 * (Dd.T * (wA8 - wP8))[0]
    worst8 = e8 if worst8 is None else max(worst8, e8)
claim(f"the second realization reaches the wall {mp.nstr(dt8, 4)} time units later, turned "
      f"apart by {mp.nstr(dth8, 4)} rad; with a slip of ±0.1 along the wall max E' = "
      f"{mp.nstr(worst8, 6)} > 0: the deviation grows, so a motion that turns is not "
      f"certified by E' (the rotation gate, pathval.motion.corrective.margins)",
      worst8 > 0 and abs(dth8) > 0)

# the chamfer-following insertion (peg_chamfer_insertion.toml): the peg's lower-left
# corner d = (−5, 0) (r at the bottom's middle) on the 45° chamfer of outward normal
# (1, 1)/√2, command of the chamfer segment (1.8, −1.9)/53 per step, μ = 0.2,
# B = diag(1, 1, 400); the realizations 0.1 apart across the chamfer
n8 = mp.matrix([1, 1]) / mp.sqrt(2)
t8 = mp.matrix([n8[1], -n8[0]])
v8 = [mp.mpf("1.8") / 53, mp.mpf("-1.9") / 53, 0]
U8 = mp.matrix([-5, 0])
found8 = None
for m8 in (mechanics.SLIDE_POS, mechanics.SLIDE_NEG):
    wP, fP8, _ = reaction(*forms(U8, n8), v8, 1, 400, mp.mpf("0.2"), m8)
    vo = [v8[0] + wP[0], v8[1] + wP[1], wP[2] / 400]
    slip = (vo[0] - vo[2] * U8[1]) * t8[0] + (vo[1] + vo[2] * U8[0]) * t8[1]
    normal = (vo[0] - vo[2] * U8[1]) * n8[0] + (vo[1] + vo[2] * U8[0]) * n8[1]
    if fP8 >= 0 and (slip > 0) == (m8 == mechanics.SLIDE_POS) and abs(normal) < mp.mpf(10)**-15:
        found8 = (m8, wP)
claim("  the chamfer witness has one consistent sliding mode (f_n >= 0, slip along it)",
      found8 is not None)
m8, wP8c = found8
vn8 = -(v8[0] * n8[0] + v8[1] * n8[1])  # the command's speed into the chamfer
dth8c = wP8c[2] / 400 * (mp.mpf("0.1") / vn8)
worst8c = None
for sl in (mp.mpf("-0.1"), mp.mpf("0.1")):
    dA = rot(dth8c) * U8
    wA, fA8, _ = reaction(*forms(dA, n8), v8, 1, 400, mp.mpf("0.2"), m8)
    # c_A − c_P: the slip along the chamfer plus what keeps the turned corner on it
    shift = -((dA[0] - U8[0]) * n8[0] + (dA[1] - U8[1]) * n8[1])
    Dd = mp.matrix([sl * t8[0] + shift * n8[0], sl * t8[1] + shift * n8[1], dth8c])
    e8c = 2 * (Dd.T * (wA - wP8c))[0]
    worst8c = e8c if worst8c is None else max(worst8c, e8c)
claim(f"the chamfer insertion: the corner's reaction turns the peg "
      f"(ω = {mp.nstr(wP8c[2] / 400, 4)}), realizations 0.1 apart across the chamfer turn "
      f"apart by {mp.nstr(dth8c, 4)} rad, and then max E' = {mp.nstr(worst8c, 6)} > 0",
      worst8c > 0 and abs(dth8c) > 0)

# 9. ------------------------------------------------------------------------------------
# two kept contacts on one edge: the constraint rows ν·v + (d_i × ν) ω = 0 with
# d₁ − d₂ = s·τ (τ the edge's direction, τ ⟂ ν, s ≠ 0) force ω = 0 and ν·v = 0
nx_, ny_, s_, px_, py_, vx_, vy_, om_ = sp.symbols("n_x n_y s p_x p_y v_x v_y omega", real=True)
nu9 = sp.Matrix([nx_, ny_])
tau9 = sp.Matrix([-ny_, nx_])
d1 = sp.Matrix([px_, py_])
d2 = d1 - s_ * tau9
crs = lambda a, c: a[0] * c[1] - a[1] * c[0]  # noqa: E731
rows = [nu9.dot(sp.Matrix([vx_, vy_])) + crs(d, nu9) * om_ for d in (d1, d2)]
diff = sp.expand(rows[0] - rows[1])
claim("two kept contacts on one edge: the difference of their rows is −s |ν|² ω, so ω = 0",
      zero(diff + s_ * (nx_**2 + ny_**2) * om_))
finish()
