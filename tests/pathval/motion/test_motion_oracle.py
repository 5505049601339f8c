"""An independent oracle for the motion regions of one contact.

The oracle is the exact one-contact damping solution of the mechanics notes, written here
from its closed forms with ``fractions.Fraction`` (no pathval or exactgeo code):
``B v_o = B v_c + f_n N + f_t T``; break iff ``N·v_c >= 0``; stick: solve the 2×2 system
``N·v_o = 0``, ``T·v_o = 0``, valid iff ``f_n >= 0`` and ``|f_t| <= μ f_n``; slide σ:
``D = N − σμT``, ``f_n = −(N·A·g_A)/(N·A·D)``, valid iff ``f_n >= 0`` and
``σ T·v_o > 0``; R± is the sign of ``g_A·t_r`` (zero is R+). The label is 0 for a
well-posed contact that the command breaks, the label of the single valid mode otherwise,
and −1 when several modes are valid.

It is compared against

(i)   ``pathval.contacts.mechanics.region_label(contact_forms(...))`` (the production classifier) on
      exact fmpq input,
(ii)  ``pathval.motion.decomposition.region_by_decomposition`` (Propositions 1–2),
(iii) ``pathval.motion.dualplane.region_by_dual_plane`` (the §4.2 partition),
(iv)  ``pathval.motion.regions.motion_region`` on synthetic tasks without uncertainty (θ = 0,
      rational geometry, a vertex–edge or edge–vertex contact exactly in contact),

and, with uncertainty, motion_region's certain labels are checked on exact sampled
realizations (soundness) and its −1 answers are searched for a witness (tightness).

A failure means: a sign slip in a classifier (R±, S±, the break side), a wrong mode
condition, a wrong reading of the geometry of a contact (d, ν) in motion_region, or an
unsound certified label under uncertainty.
"""

from __future__ import annotations

import os
import random
import time
from collections import Counter
from fractions import Fraction as F

import pytest
from flint import fmpq
from hypothesis import given
from hypothesis import strategies as st

from pathval.contacts.enclosures import BasicContact
from pathval.motion.decomposition import region_by_decomposition
from pathval.motion.dualplane import region_by_dual_plane
from pathval.contacts.mechanics import contact_forms, region_label
from pathval.motion.regions import motion_region
from pathval.task.loader import parse_task
from pathval.task.transform import transform_task

THOROUGH = os.environ.get("HYPOTHESIS_PROFILE", "quick") == "thorough"
N_FORMS = 30000 if THOROUGH else 3000
N_TASKS = 2000 if THOROUGH else 200
N_UNCERTAIN = 300 if THOROUGH else 40
SAMPLES = 50

MIRROR = {-1: -1, 0: 0, 1: 3, 2: 4, 3: 1, 4: 2, 5: 6, 6: 5}


# ======================================================================================
# the oracle


class Outcome:
    """The oracle's verdict: ``label`` (−1..6), ``modes`` (set of valid modes),
    ``boundary`` (the command or contact is exactly on a border where a tie is decided by
    a convention: those are skipped by the random comparisons), ``well_posed``."""

    __slots__ = ("label", "modes", "boundary", "well_posed")

    def __init__(self, label, modes, boundary, well_posed):
        self.label, self.modes, self.boundary, self.well_posed = label, modes, boundary, well_posed

    def __repr__(self):
        return f"Outcome({self.label}, {sorted(self.modes)}, boundary={self.boundary}, wp={self.well_posed})"


def oracle(d, nu, mu, b, bt, v) -> Outcome:
    d, nu, v = [tuple(F(x) for x in t) for t in (d, nu, v)]
    mu, b, bt = F(mu), F(b), F(bt)
    dx, dy = d
    nx, ny = nu
    tx, ty = ny, -nx
    N = (nx, ny, dx * ny - dy * nx)
    T = (tx, ty, dx * ty - dy * tx)
    Ad = (1 / b, 1 / b, 1 / bt)
    g = (b * v[0], b * v[1], bt * v[2])

    def dot(u, w):
        return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]

    def A(u, w):
        return u[0] * w[0] * Ad[0] + u[1] * w[1] * Ad[1] + u[2] * w[2] * Ad[2]

    nAn, nAt, tAt = A(N, N), A(N, T), A(T, T)
    nAg, tAg = A(N, g), A(T, g)
    boundary = nAg == 0
    modes = set()
    if nAg >= 0:
        modes.add("break")
    # stick: [[nAn, nAt], [nAt, tAt]] (f_n, f_t) = −(nAg, tAg)
    det = nAn * tAt - nAt * nAt
    fn = (-nAg * tAt + nAt * tAg) / det
    ft = (-nAn * tAg + nAt * nAg) / det
    if fn >= 0 and abs(ft) <= mu * fn:
        modes.add("stick")
    boundary |= fn == 0 or abs(ft) == mu * fn
    for s, name in ((1, "slide+"), (-1, "slide-")):
        D = tuple(x - s * mu * y for x, y in zip(N, T))
        den = A(N, D)
        if den == 0:
            boundary = True
            continue
        f = -nAg / den
        gN = tuple(x + f * y for x, y in zip(g, D))
        tv = A(T, gN)  # T · v_o
        if f >= 0 and s * tv > 0:
            modes.add(name)
        boundary |= f == 0 or tv == 0
    r = dot(g, (dy, -dx, 1))
    boundary |= r == 0
    wp = mu * abs(nAt) < nAn
    boundary |= mu * abs(nAt) == nAn
    if wp and "break" in modes:
        label = 0
    elif len(modes) == 1:
        (m,) = modes
        label = {"break": 0, "stick": 6 if r >= 0 else 5, "slide+": 2 if r >= 0 else 1,
                 "slide-": 3 if r >= 0 else 4}[m]
    else:
        label = -1
    return Outcome(label, modes, boundary, wp)


# ======================================================================================
# random exact contacts


def _rq(rng, lo, hi, den):
    return F(rng.randint(int(lo * den), int(hi * den)), den)


def random_contact(rng):
    """A random rational contact and command; one case in five is drawn where jamming
    (ill-posedness) is likely, one in eight has μ = 0."""
    den = rng.choice((7, 12, 97, 1000))
    jam = rng.random() < 0.2
    R = 10 if jam else 5
    d = (_rq(rng, -R, R, den), _rq(rng, -R, R, den))
    while True:
        nu = (_rq(rng, -3, 3, den), _rq(rng, -3, 3, den))
        if nu != (0, 0):
            break
    mu = F(0) if rng.random() < 0.125 else (_rq(rng, 1, 3, den) if jam else _rq(rng, 0, 2, den))
    b = _rq(rng, 1, 5, den)
    bt = b * (_rq(rng, 1, 20, den) / 10 if jam else _rq(rng, 1, 60, den))
    v = (_rq(rng, -3, 3, den), _rq(rng, -3, 3, den), _rq(rng, -1, 1, den))
    return d, nu, mu, b, bt, v


def _fq(x):
    x = F(x)
    return fmpq(x.numerator, x.denominator)


def lead_label(d, nu, mu, b, bt, v):
    f = contact_forms(tuple(map(_fq, d)), tuple(map(_fq, nu)), tuple(map(_fq, v)), _fq(b), _fq(bt))
    return region_label(f, _fq(mu))


CLASSIFIERS = {
    "mechanics.region_label": lead_label,
    "region_by_decomposition": region_by_decomposition,
    "region_by_dual_plane": region_by_dual_plane,
}


@pytest.fixture(scope="module")
def cases():
    rng = random.Random(20240517)
    out = []
    for _ in range(N_FORMS):
        c = random_contact(rng)
        out.append((c, oracle(*c)))
    return out


@pytest.mark.parametrize("name", list(CLASSIFIERS))
def test_classifier_matches_oracle(name, cases, record_property):
    """Every non-boundary random case: the classifier's label equals the oracle's. Fails on
    any disagreement (the message lists the exact inputs), and if the random cases do not
    cover every label 0..6 and the ill-posed −1 (a generator that tests nothing)."""
    fn = CLASSIFIERS[name]
    t0 = time.perf_counter()
    seen, skipped, bad = Counter(), 0, []
    for c, o in cases:
        if o.boundary:
            skipped += 1
            continue
        k = fn(*c)
        seen[o.label] += 1
        if k != o.label:
            bad.append((c, o, k))
    dt = time.perf_counter() - t0
    agree = sum(seen.values()) - len(bad)
    msg = f"{name}: {agree}/{sum(seen.values())} exact agreements, {skipped} boundary cases skipped, {dt:.2f} s; labels {dict(sorted(seen.items()))}"
    print(msg)
    record_property("agreement", msg)
    assert not bad, f"{len(bad)} disagreements, first: inputs (d, nu, mu, b, b_theta, v) = {bad[0][0]}, oracle {bad[0][1]}, got {bad[0][2]}"
    for k in range(-1, 7):
        assert seen[k] >= (1 if k == -1 else 20), f"label {k} drawn only {seen[k]} times"


def mirror(c):
    """x -> −x: d and ν are mirrored (ν still points from the obstacle into the object,
    the mirror is an isometry), so t̂ = ν rotated −90° becomes −(mirrored t̂): S flips;
    velocities (v_x, v_y, ω) -> (−v_x, v_y, −ω): torques flip, R flips."""
    d, nu, mu, b, bt, v = c
    return (-d[0], d[1]), (-nu[0], nu[1]), mu, b, bt, (-v[0], v[1], -v[2])


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CLASSIFIERS))
def test_mirror_swaps_sliding_and_rotation(name, cases):
    """Mirroring swaps S+/S− and R+/R− (1↔3, 2↔4, 5↔6; 0 and −1 fixed) away from
    boundaries. Fails when a classifier has a handedness slip (e.g. t̂ = ν rotated +90°)."""
    fn = CLASSIFIERS[name]
    n = 0
    for c, o in cases[: len(cases) // 2]:
        if o.boundary:
            continue
        m = mirror(c)
        assert oracle(*m).label == MIRROR[o.label], f"oracle is not mirror-symmetric at {c}"
        assert fn(*m) == MIRROR[fn(*c)], f"{name} at {c}"
        n += 1
    assert n > 500


@given(
    st.tuples(st.fractions(-8, 8, max_denominator=50), st.fractions(-8, 8, max_denominator=50)),
    st.tuples(st.fractions(-3, 3, max_denominator=50), st.fractions(-3, 3, max_denominator=50)),
    st.fractions(0, 3, max_denominator=50),
    st.fractions(F(1, 10), 10, max_denominator=50),
    st.fractions(F(1, 10), 100, max_denominator=50),
    st.tuples(st.fractions(-3, 3, max_denominator=50), st.fractions(-3, 3, max_denominator=50),
              st.fractions(-1, 1, max_denominator=50)),
)
@pytest.mark.slow
def test_classifiers_match_oracle_hypothesis(d, nu, mu, b, bt, v):
    """Hypothesis-driven variant (shrinks a failure to a small case): all three
    classifiers equal the oracle on non-boundary cases."""
    if nu == (0, 0):
        return
    o = oracle(d, nu, mu, b, bt, v)
    if o.boundary:
        return
    for name, fn in CLASSIFIERS.items():
        assert fn(d, nu, mu, b, bt, v) == o.label, name


# ---- boundaries: the conventions decide, and all classifiers must follow them --------


def _frame(d, nu, mu, b, bt):
    dx, dy = d
    nx, ny = nu
    N = (nx, ny, dx * ny - dy * nx)
    T = (ny, -nx, dx * (-nx) - dy * ny)
    e_r = (b * dy, -b * dx, bt)  # B t_r
    return N, T, e_r


def _v_of(g, b, bt):
    return (g[0] / b, g[1] / b, g[2] / bt)


@pytest.mark.slow
def test_boundary_conventions():
    """Commands exactly on region borders, where the conventions decide: zero torque about
    p is R+ (stick on π'_f gives 6, not 5); a force on a friction-cone edge sticks (|f_t| =
    μ f_n is stick, the slide needs a strictly positive speed); a command tangent to the
    C-face (N·v = 0) of a well-posed contact breaks (0). Fails when a classifier breaks
    one of these ties the other way."""
    rng = random.Random(7)
    n = Counter()
    for _ in range(300):
        d, nu, mu, b, bt, _v = random_contact(rng)
        if mu == 0:
            mu = F(1, 3)
        N, T, e_r = _frame(d, nu, mu, b, bt)
        o0 = oracle(d, nu, mu, b, bt, (1, 0, 0))
        if not o0.well_posed:
            continue
        k = _rq(rng, 1, 3, 10)
        # (a) g = −k N (inside the cone, torque about p zero) → stick, R+ → 6
        cases = [(_v_of(tuple(-k * x for x in N), b, bt), 6)]
        # (b) on the cone edges, with a rotation of either sign: stick, R by the sign
        for sgn in (1, -1):
            for s in (1, -1):
                g = tuple(-k * (x + s * mu * y) + sgn * z / 3 for x, y, z in zip(N, T, e_r))
                cases.append((_v_of(g, b, bt), 6 if sgn > 0 else 5))
        # (c) tangent command: v with N·v = 0 → break (well posed)
        vt = (N[1], -N[0], 0) if N[2] == 0 else (N[2], 0, -N[0])
        cases.append((vt, 0))
        for v, want in cases:
            o = oracle(d, nu, mu, b, bt, v)
            assert o.label == want, (d, nu, mu, b, bt, v, o)
            for name, fn in CLASSIFIERS.items():
                assert fn(d, nu, mu, b, bt, v) == want, (name, d, nu, mu, b, bt, v)
            n[want] += 1
    assert n[0] > 50 and n[5] > 50 and n[6] > 100


def test_ill_posed_several_modes_give_minus_one():
    """A jamming contact (unit normal ν = (0, 1), t̂ = (1, 0), d = (−4, 4): d_t = −4,
    d_n = 4; μ = 2, L² = 1, so μ|d_t d_n| = 32 >= L² + d_t² = 17) and random commands:
    every classifier equals the oracle, in particular −1 wherever the oracle finds several
    valid modes (asserted to happen > 20 times). Fails if a classifier returns a definite
    label for a command that admits several contact modes."""
    d, nu, mu, b, bt = (F(-4), F(4)), (F(0), F(1)), F(2), F(1), F(1)
    assert not oracle(d, nu, mu, b, bt, (0, -1, 0)).well_posed
    rng = random.Random(3)
    multi = 0
    for _ in range(400):
        v = (_rq(rng, -3, 3, 10), _rq(rng, -3, 3, 10), _rq(rng, -1, 1, 10))
        o = oracle(d, nu, mu, b, bt, v)
        if o.boundary:
            continue
        for name, fn in CLASSIFIERS.items():
            assert fn(d, nu, mu, b, bt, v) == o.label, (name, v, o)
        multi += len(o.modes) > 1
    assert multi > 20


# ======================================================================================
# (iv) motion_region on synthetic exact tasks


def _s(x):
    x = F(x)
    return f"{x.numerator}/{x.denominator}"


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _dot2(a, b):
    return a[0] * b[0] + a[1] * b[1]


def _outward_pair(rng, n_out, den):
    """Two edge vectors e1, e2 (CCW order) with n_out·e > 0 (both strictly outside)."""
    while True:
        e1 = (_rq(rng, -3, 3, den), _rq(rng, -3, 3, den))
        e2 = (_rq(rng, -3, 3, den), _rq(rng, -3, 3, den))
        if _dot2(e1, n_out) > 0 and _dot2(e2, n_out) > 0 and _cross(e1, e2) != 0:
            return (e1, e2) if _cross(e1, e2) > 0 else (e2, e1)


def synthetic_contact(rng, kind, unc=None):
    """A task dict with one triangle obstacle "o" and a triangle object, a configuration
    ``c = (x, y, 0)`` and a basic contact that is exactly in contact at c; returns
    ``(task_dict, c, contact, d, nu, spec)`` with the nominal d = p − r and ν (world)."""
    den = rng.choice((8, 37, 100))
    while True:
        A = (_rq(rng, -5, 5, den), _rq(rng, -5, 5, den))
        B = (_rq(rng, -5, 5, den), _rq(rng, -5, 5, den))
        if A != B and _dot2((B[0] - A[0], B[1] - A[1]), (B[0] - A[0], B[1] - A[1])) >= 1:
            break
    a = (B[0] - A[0], B[1] - A[1])
    right = (a[1], -a[0])  # rotation by −90°: the right of A→B
    lam = F(rng.randint(5, 95), 100)
    p = (A[0] + lam * a[0], A[1] + lam * a[1])
    k = _rq(rng, 1, 3, 10) / 4
    C = ((A[0] + B[0]) / 2 - k * right[0], (A[1] + B[1]) / 2 - k * right[1])  # left: CCW
    c = (_rq(rng, -4, 4, den), _rq(rng, -4, 4, den))
    if kind == "vertex-edge":
        # obstacle triangle A, B, C (edge 0 = A→B, outward normal `right`); object vertex 0
        # at p, its two edges strictly on the outer side
        e1, e2 = _outward_pair(rng, right, den)
        P = (p[0] - c[0], p[1] - c[1])
        obj = [P, (P[0] + e1[0], P[1] + e1[1]), (P[0] + e2[0], P[1] + e2[1])]
        obs = [A, B, C]
        d, nu = P, right
    else:
        # object triangle U, V, X in body frame (edge 0 = U→V), obstacle vertex 0 at p with
        # its two edges strictly outside the object edge (direction `right` in the world)
        e1, e2 = _outward_pair(rng, right, den)
        obj = [(A[0] - c[0], A[1] - c[1]), (B[0] - c[0], B[1] - c[1]), (C[0] - c[0], C[1] - c[1])]
        obs = [p, (p[0] + e1[0], p[1] + e1[1]), (p[0] + e2[0], p[1] + e2[1])]
        d, nu = (p[0] - c[0], p[1] - c[1]), (-right[0], -right[1])  # inward normal of the object edge
    mu_lo = _rq(rng, 0, 2, den)
    mu_hi = mu_lo
    b = _rq(rng, 1, 5, den)
    bt = b * _rq(rng, 1, 40, den) / 4
    task = {
        "object": {"vertices": [[_s(x), _s(y)] for x, y in obj]},
        "obstacle": [{"name": "o", "vertices": [[_s(x), _s(y)] for x, y in obs]}],
        "control": {"damping": {"b": _s(b), "b_theta": _s(bt)}, "friction": _s(mu_lo)},
        "path": {"configurations": [[_s(c[0]), _s(c[1]), 0]], "step": "1"},
    }
    spec = dict(obj=obj, obs=obs, c=c, b=b, bt=bt, mu=(mu_lo, mu_hi), kind=kind)
    if unc is not None:
        spec.update(unc)
        task["object"]["tolerance"] = _s(unc["eo"])
        task["obstacle"][0]["tolerance"] = _s(unc["eO"])
        task["obstacle"][0]["placement"] = {
            "x": _s(unc["pl"][0]), "y": _s(unc["pl"][1]), "theta": _s(unc["pl"][2]),
            "origin": [_s(unc["origin"][0]), _s(unc["origin"][1])]}
        task["uncertainty"] = {
            "gripper": dict(zip("x y theta".split(), map(_s, unc["gc"]))),
            "object_in_gripper": dict(zip("x y theta".split(), map(_s, unc["gd"]))),
        }
        task["control"]["friction"] = [_s(unc["mu"][0]), _s(unc["mu"][1])]
        spec["mu"] = unc["mu"]
    contact = BasicContact(kind, 0, "o", 0)
    return task, (c[0], c[1], 0), contact, d, nu, spec


@pytest.mark.slow
def test_motion_region_matches_oracle_without_uncertainty(record_property):
    """Synthetic exact tasks (θ = 0, rational geometry, the contact exactly in contact):
    motion_region equals the oracle for the contact's d = p − r and ν. Fails when
    motion_region reads the geometry wrongly (ν's orientation for either contact kind, d
    about the wrong point, the command's frame) or when its certified path answers −1 /
    a wrong label on exact input."""
    rng = random.Random(99)
    t0 = time.perf_counter()
    seen, skipped, bad, total = Counter(), 0, [], 0
    for i in range(N_TASKS):
        kind = "vertex-edge" if i % 2 == 0 else "edge-vertex"
        task_d, c, contact, d, nu, spec = synthetic_contact(rng, kind)
        task = parse_task(task_d)
        v = (_rq(rng, -3, 3, 50), _rq(rng, -3, 3, 50), _rq(rng, -1, 1, 50))
        o = oracle(d, nu, spec["mu"][0], spec["b"], spec["bt"], v)
        if o.boundary:
            skipped += 1
            continue
        total += 1
        m = motion_region(task, c, contact, v)
        seen[(kind, o.label)] += 1
        if m.label != o.label:
            bad.append((task_d, c, contact, v, o, m))
    dt = time.perf_counter() - t0
    msg = f"motion_region (no uncertainty): {total - len(bad)}/{total} exact agreements, {skipped} boundary cases skipped, {dt:.2f} s"
    print(msg)
    record_property("agreement", msg)
    assert not bad, f"{len(bad)} disagreements; first: {bad[0]}"
    for kind in ("vertex-edge", "edge-vertex"):
        assert sum(n for (kk, _), n in seen.items() if kk == kind) > N_TASKS // 3
        assert len({lab for (kk, lab) in seen if kk == kind and lab >= 0}) == 7, seen


def test_motion_region_mirrored_task():
    """Mirroring a whole task with pathval.task.transform (x -> −x) maps motion_region's label
    by 1↔3, 2↔4, 5↔6. Fails on a handedness slip in the contact geometry of either kind
    (or in the transform's renumbering)."""
    rng = random.Random(5)
    n = 0
    for i in range(60):
        kind = "vertex-edge" if i % 2 == 0 else "edge-vertex"
        task_d, c, contact, d, nu, spec = synthetic_contact(rng, kind)
        v = (_rq(rng, -3, 3, 50), _rq(rng, -3, 3, 50), _rq(rng, -1, 1, 50))
        o = oracle(d, nu, spec["mu"][0], spec["b"], spec["bt"], v)
        if o.boundary:
            continue
        task = parse_task(task_d)
        tr = transform_task(task, mirror=True)
        ct = BasicContact(
            kind,
            (tr.object_vertex_map if kind == "vertex-edge" else tr.object_edge_map)[0],
            "o",
            (tr.obstacle_edge_map if kind == "vertex-edge" else tr.obstacle_vertex_map)["o"][0],
        )
        k = motion_region(task, c, contact, v).label
        km = motion_region(tr.task, tr.map_configuration(c), ct, tr.map_velocity(v)).label
        assert k == o.label and km == MIRROR[k], (kind, task_d, v, k, km)
        n += 1
    assert n > 40


# ======================================================================================
# with uncertainty: soundness on sampled exact realizations, tightness of −1


def _rot(t):
    """The exact rational rotation (cos, sin) of angle 2·atan(t); |2 atan t| <= 2|t|."""
    return ((1 - t * t) / (1 + t * t), 2 * t / (1 + t * t))


def _apply(cs, p):
    c, s = cs
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def _compose(r1, r2):
    return (r1[0] * r2[0] - r1[1] * r2[1], r1[1] * r2[0] + r1[0] * r2[1])


# The sampler runs in fmpq (5x faster than Fraction; exact all the same); the oracle
# converts its input to Fraction.
def _q(x):
    if isinstance(x, fmpq):
        return x
    x = F(x)
    return fmpq(x.numerator, x.denominator)


def _frac(x):
    return x if isinstance(x, (int, F)) else F(int(x.p), int(x.q))


def _in_box(rng, bx):
    return fmpq(rng.randint(-1000, 1000), 1000) * bx


def _in_disc(rng, r):
    while True:
        x, y = rng.randint(-50, 50), rng.randint(-50, 50)
        if x * x + y * y <= 2500:
            return (fmpq(x, 50) * r, fmpq(y, 50) * r)


def _angle(rng, bound):
    # rational t with |t| <= bound/2, so the angle 2 atan t is within the bound
    return _rot(fmpq(rng.randint(-1000, 1000), 2000) * bound)


_TRANSLATIONS = (("gc", 0), ("gc", 1), ("gd", 0), ("gd", 1), ("pl", 0), ("pl", 1))


def _realized(spec, R):
    """World geometry of realization R (θ_c = 0): actual = c ∘ δc ∘ δd for the object,
    origin + R(φ_b)(v + e − origin) + s for the obstacle; returns r, object, obstacle."""
    c = spec["c"]
    dc, dd = R["gc"], R["gd"]
    rd = _apply(R["rot_c"], dd)
    r = (c[0] + dc[0] + rd[0], c[1] + dc[1] + rd[1])
    Ro = _compose(R["rot_c"], R["rot_d"])
    obj = []
    for P, e in zip(spec["obj"], R["eo"]):
        q = _apply(Ro, (P[0] + e[0], P[1] + e[1]))
        obj.append((r[0] + q[0], r[1] + q[1]))
    o = spec["origin"]
    obs = []
    for V, e in zip(spec["obs"], R["eO"]):
        q = _apply(R["rot_b"], (V[0] + e[0] - o[0], V[1] + e[1] - o[1]))
        obs.append((o[0] + q[0] + R["pl"][0], o[1] + q[1] + R["pl"][1]))
    return r, obj, obs


def _contact_quantities(spec, R):
    """(gap, along, along_max, applicable, d, ν) of the realization (exact)."""
    r, obj, obs = _realized(spec, R)
    if spec["kind"] == "vertex-edge":
        P, A, B = obj[0], obs[0], obs[1]
        a = (B[0] - A[0], B[1] - A[1])
        n_out = (a[1], -a[0])
        rel = (P[0] - A[0], P[1] - A[1])
        d = (P[0] - r[0], P[1] - r[1])
        nu = n_out
        app = all(_dot2(n_out, (q[0] - P[0], q[1] - P[1])) >= 0 for q in (obj[1], obj[2]))
    else:
        U, V, W = obj[0], obj[1], obs[0]
        a = (V[0] - U[0], V[1] - U[1])
        n_out = (a[1], -a[0])  # outward normal of the object edge
        rel = (W[0] - U[0], W[1] - U[1])
        d = (W[0] - r[0], W[1] - r[1])
        nu = (-n_out[0], -n_out[1])
        app = all(_dot2(n_out, (q[0] - W[0], q[1] - W[1])) >= 0 for q in (obs[1], obs[2]))
    gap = -_cross(a, rel)
    return gap, _dot2(rel, a), _dot2(a, a), app, d, nu


def sample_realization(spec, rng, tries=40):
    """An exact realization of the uncertainty in which the contact really occurs (gap 0,
    contact point within the edge, adjacent edges outside): ``(mu, d, ν)``, or None. The
    gap is closed exactly by solving for one translation variable (chosen at random; the
    gap is affine in each) and keeping it only when it stays within its bound."""
    for _ in range(tries):
        R = {
            "rot_c": _angle(rng, spec["gc"][2]),
            "rot_d": _angle(rng, spec["gd"][2]),
            "rot_b": _angle(rng, spec["pl"][2]),
            "gc": [_in_box(rng, spec["gc"][0]), _in_box(rng, spec["gc"][1])],
            "gd": [_in_box(rng, spec["gd"][0]), _in_box(rng, spec["gd"][1])],
            "pl": [_in_box(rng, spec["pl"][0]), _in_box(rng, spec["pl"][1])],
            "eo": [_in_disc(rng, spec["eo"]) for _ in spec["obj"]],
            "eO": [_in_disc(rng, spec["eO"]) for _ in spec["obs"]],
        }
        mu_lo, mu_hi = spec["mu"]
        mu = mu_lo + fmpq(rng.randint(0, 20), 20) * (mu_hi - mu_lo)
        order = list(_TRANSLATIONS)
        rng.shuffle(order)
        for name, i in order:
            bound = spec[name][i]
            if bound == 0:
                continue
            R[name][i] = fmpq(0)
            g0 = _contact_quantities(spec, R)[0]
            R[name][i] = fmpq(1)
            g1 = _contact_quantities(spec, R)[0]
            R[name][i] = fmpq(0)
            if g1 == g0:
                continue
            t = -g0 / (g1 - g0)
            if abs(t) <= bound:
                R[name][i] = t
                gap, along, amax, app, d, nu = _contact_quantities(spec, R)
                assert gap == 0
                if 0 <= along <= amax and app:
                    return mu, d, nu
                R[name][i] = fmpq(0)
    return None


def random_uncertainty(rng):
    s = rng.choice((F(1, 1000), F(1, 200), F(1, 50)))
    j = lambda: s * F(rng.randint(2, 10), 10)  # noqa: E731
    mu_lo = _rq(rng, 0, 1, 50)
    return dict(
        eo=j() / 2, eO=j() / 2,
        pl=(j(), j(), j() / 10), origin=(_rq(rng, -3, 3, 10), _rq(rng, -3, 3, 10)),
        gc=(j(), j(), j() / 10), gd=(j(), j(), j() / 10),
        mu=(mu_lo, mu_lo + s * rng.randint(0, 20)), scale=s,
    )


def _near_border_command(rng, d, nu, mu, b, bt, eps):
    """A command close to a random region border of the nominal contact (within a
    relative distance ~eps): a random command projected on one of the planes
    ``g·t_r = 0``, ``N·A·g = 0`` or a friction-edge plane, then perturbed."""
    N, T, e_r = _frame(d, nu, mu, b, bt)
    sg = rng.choice((1, -1))
    planes = [
        (d[1], -d[0], F(1)),  # torque about p
        (N[0] / b, N[1] / b, N[2] / bt),  # break
    ]
    for s in (1, -1):
        Fe = tuple(x + s * mu * y for x, y in zip(N, T))
        planes.append((e_r[1] * Fe[2] - e_r[2] * Fe[1], e_r[2] * Fe[0] - e_r[0] * Fe[2],
                       e_r[0] * Fe[1] - e_r[1] * Fe[0]))
    n = rng.choice(planes)
    g = (b * _rq(rng, -3, 3, 50), b * _rq(rng, -3, 3, 50), bt * _rq(rng, -1, 1, 50))
    if rng.random() < 0.5:  # aim at the non-break half-space
        g = tuple(-x * sg for x in N)
        g = tuple(x + y * _rq(rng, -1, 1, 10) for x, y in zip(g, e_r))
    k = sum(x * y for x, y in zip(n, g)) / sum(x * x for x in n)
    g = tuple(x - k * y for x, y in zip(g, n))
    size = max(abs(x) for x in g) or F(1)
    g = tuple(x + size * eps * _rq(rng, -1, 1, 100) for x in g)
    return (g[0] / b, g[1] / b, g[2] / bt)


@pytest.mark.slow
def test_motion_region_sound_with_uncertainty(record_property):
    """Soundness: when motion_region certifies a label k >= 0 under uncertainty, every
    sampled exact realization in which the contact occurs has oracle label k. Fails on an
    unsound label (an enclosure that misses a realization, a wrong composition of the
    pose errors, a friction end not covered). Tightness (reported, not asserted): the
    fraction of −1 answers for which the samples show two different labels (or an
    ill-posed realization with several modes), and how many −1 answers carry
    motion_region's own witness. Half the commands are random, half are placed near a
    region border so that −1 answers occur."""
    rng = random.Random(424242)
    t0 = time.perf_counter()
    certain = minus = witnessed = own_witness = either = samples_checked = 0
    labels = Counter()
    t_motion = 0.0
    for i in range(N_UNCERTAIN):
        kind = "vertex-edge" if i % 2 == 0 else "edge-vertex"
        unc = random_uncertainty(rng)
        task_d, c, contact, d0, nu0, spec = synthetic_contact(rng, kind, unc)
        task = parse_task(task_d)
        qspec = dict(spec)
        for key in ("eo", "eO"):
            qspec[key] = _q(spec[key])
        for key in ("pl", "gc", "gd", "mu", "origin", "c"):
            qspec[key] = tuple(_q(x) for x in spec[key])
        qspec["obj"] = [tuple(map(_q, p)) for p in spec["obj"]]
        qspec["obs"] = [tuple(map(_q, p)) for p in spec["obs"]]
        reals = [r for r in (sample_realization(qspec, rng) for _ in range(SAMPLES)) if r]
        reals = [(_frac(m), tuple(map(_frac, d)), tuple(map(_frac, nu))) for m, d, nu in reals]
        mu_mid = (spec["mu"][0] + spec["mu"][1]) / 2
        for j in range(4):
            if j % 2 == 0:
                v = (_rq(rng, -3, 3, 50), _rq(rng, -3, 3, 50), _rq(rng, -1, 1, 50))
            else:
                v = _near_border_command(rng, d0, nu0, mu_mid, spec["b"], spec["bt"],
                                         unc["scale"] * rng.choice((1, 10, 50)))
            t1 = time.perf_counter()
            m = motion_region(task, c, contact, v)
            t_motion += time.perf_counter() - t1
            outs = [oracle(d, nu, mu, spec["b"], spec["bt"], v) for mu, d, nu in reals]
            if m.label >= 0:
                certain += 1
                labels[m.label] += 1
                for o in outs:
                    samples_checked += 1
                    assert o.label == m.label, (
                        f"unsound: motion_region says {m.label}, a realization gives {o} "
                        f"(task {task_d}, c {c}, {contact}, v {v})")
            else:
                minus += 1
                own_witness += m.witness is not None
                ks = {o.label for o in outs}
                w = len(ks) > 1 or -1 in ks
                witnessed += w
                either += w or m.witness is not None
    dt = time.perf_counter() - t0
    msg = (f"with uncertainty: {certain} certain answers checked on {samples_checked} "
           f"realizations (labels {dict(sorted(labels.items()))}), 0 unsound; "
           f"{minus} answers -1, {witnessed} of them witnessed by sampled realizations, "
           f"{own_witness} carry motion_region's own witness, {either} have one or the other; "
           f"{dt:.2f} s "
           f"({t_motion:.2f} s in motion_region)")
    print(msg)
    record_property("soundness", msg)
    assert certain >= N_UNCERTAIN and samples_checked >= 20 * certain
    assert minus >= N_UNCERTAIN // 4


# ======================================================================================
# proven witnesses: the contact really occurs at a realization of each witness box

N_WITNESS = 400 if THOROUGH else 100


def _mp_realized(spec, R, mp):
    """World geometry of the realization R of pathval.motion.witness (θ_meas = 0), in mpmath:
    r = c + t_c + R(θ_c) t_d, the object rotated by θ_c + θ_d, vertex i of the object at
    r + R(θ_c + θ_d)(P_i + e_i); obstacle vertex j at o + R(φ)(V_j + e_j − o) + s."""
    def rot(t, p):
        ct, st = mp.cos(t), mp.sin(t)
        return (ct * p[0] - st * p[1], st * p[0] + ct * p[1])

    q = lambda x: mp.mpf(int(_q(x).p)) / int(_q(x).q)  # noqa: E731
    gc, gd, pl = R.gripper, R.object_in_gripper, R.placement
    th_c, th_d, phi = q(gc.theta), q(gd.theta), q(pl.theta)
    rd = rot(th_c, (q(gd.x), q(gd.y)))
    c = spec["c"]
    r = (q(c[0]) + q(gc.x) + rd[0], q(c[1]) + q(gc.y) + rd[1])
    obj = []
    for i, P in enumerate(spec["obj"]):
        e = R.object_vertices.get(i, (0, 0))
        w = rot(th_c + th_d, (q(P[0]) + q(e[0]), q(P[1]) + q(e[1])))
        obj.append((r[0] + w[0], r[1] + w[1]))
    o = [q(x) for x in spec["origin"]]
    obs = []
    for j, V in enumerate(spec["obs"]):
        e = R.obstacle_vertices.get(j, (0, 0))
        w = rot(phi, (q(V[0]) + q(e[0]) - o[0], q(V[1]) + q(e[1]) - o[1]))
        obs.append((o[0] + w[0] + q(pl.x), o[1] + w[1] + q(pl.y)))
    return r, obj, obs


def _mp_contact(spec, R, mp):
    """(gap, along/along_max from the edge's start, applicable, d, ν) of a realization."""
    r, obj, obs = _mp_realized(spec, R, mp)
    if spec["kind"] == "vertex-edge":
        P, A, B, adj = obj[0], obs[0], obs[1], (obj[1], obj[2])
        a = (B[0] - A[0], B[1] - A[1])
        nu = (a[1], -a[0])
        n_out = nu
    else:
        A, B, P, adj = obj[0], obj[1], obs[0], (obs[1], obs[2])
        a = (B[0] - A[0], B[1] - A[1])
        n_out = (a[1], -a[0])
        nu = (-n_out[0], -n_out[1])
    rel = (P[0] - A[0], P[1] - A[1])
    gap = -(a[0] * rel[1] - a[1] * rel[0])
    lam = (rel[0] * a[0] + rel[1] * a[1]) / (a[0] ** 2 + a[1] ** 2)
    app = all(n_out[0] * (x[0] - P[0]) + n_out[1] * (x[1] - P[1]) >= 0 for x in adj)
    return gap, lam, app, (P[0] - r[0], P[1] - r[1]), nu


def _mp_separated(P, Q_, eps=10 ** -30):
    """Separating-axis test for two convex CCW polygons (mpmath): is there an edge of one
    with every vertex of the other on its outer side (up to eps)? True iff their
    interiors are disjoint."""
    for A, B in ((P, Q_), (Q_, P)):
        n = len(A)
        for i in range(n):
            a, b = A[i], A[(i + 1) % n]
            if all((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]) <= eps
                   for q in B):
                return True
    return False


def _lerp_realization(Ra, Rb, t):
    from pathval.motion.witness import PoseError, Realization

    def mix(x, y):
        return fmpq(x) + t * (fmpq(y) - fmpq(x))

    def pe(a, b):
        return PoseError(mix(a.x, b.x), mix(a.y, b.y), mix(a.theta, b.theta))

    def vs(a, b):
        return {k: (mix(a[k][0], b[k][0]), mix(a[k][1], b[k][1])) for k in a}

    return Realization(pe(Ra.gripper, Rb.gripper), pe(Ra.object_in_gripper, Rb.object_in_gripper),
                       pe(Ra.placement, Rb.placement), vs(Ra.object_vertices, Rb.object_vertices),
                       vs(Ra.obstacle_vertices, Rb.obstacle_vertices))


def _within_bounds(spec, R):
    """Exact check that a realization respects every bound of the task (sources a-d)."""
    gc, gd, pl = R.gripper, R.object_in_gripper, R.placement
    ok = True
    for err, name in ((gc, "gc"), (gd, "gd"), (pl, "pl")):
        bx, by, bt = (_q(x) for x in spec[name])
        ok = ok and abs(err.x) <= bx and abs(err.y) <= by and abs(err.theta) <= bt
    for vs, tol in ((R.object_vertices, spec["eo"]), (R.obstacle_vertices, spec["eO"])):
        ok = ok and all(fmpq(x) ** 2 + fmpq(y) ** 2 <= _q(tol) ** 2 for x, y in vs.values())
    return ok


@pytest.mark.slow
def test_proven_witnesses_are_real_contacts(record_property):
    """Every proven witness (MotionRegion.occurs) is checked independently, in 50-digit
    mpmath from the task's raw numbers: both ends of each segment respect every bound of
    the uncertainty; the gap changes sign between them; at the zero of the gap (the gap
    is affine along the segment, so the zero is found by interpolation) the contact point
    is strictly within the edge, the adjacent edges are outside and the two triangles'
    interiors are disjoint (separating axis); and the one-contact oracle at that
    realization gives the witness box's label, while the two labels differ. Fails on a
    proof that claims a contact where none occurs (or where the object penetrates the
    obstacle), a realization outside the stated uncertainty, or a witness label that a
    real contact contradicts.
    Reported: how many witnesses were proven."""
    import mpmath

    mp = mpmath.mp
    mp.dps = 50
    rng = random.Random(777)
    witnesses = proven = checked = 0
    for i in range(N_WITNESS):
        kind = "vertex-edge" if i % 2 == 0 else "edge-vertex"
        unc = random_uncertainty(rng)
        task_d, c, contact, d0, nu0, spec = synthetic_contact(rng, kind, unc)
        task = parse_task(task_d)
        mu_mid = (spec["mu"][0] + spec["mu"][1]) / 2
        for _ in range(2):
            v = _near_border_command(rng, d0, nu0, mu_mid, spec["b"], spec["bt"],
                                     unc["scale"] * rng.choice((1, 10, 50)))
            m = motion_region(task, c, contact, v)
            if m.label != -1 or m.witness is None:
                continue
            witnesses += 1
            occ = m.occurs
            if occ is None:
                continue
            proven += 1
            labels = [k for _, k in m.witness]
            assert labels[0] != labels[1]
            for (box, k), cr in zip(m.witness, occ):
                assert box.mu.lo <= cr.mu <= box.mu.hi
                rho = fmpq(cr.a.gripper.theta) + fmpq(cr.a.object_in_gripper.theta)
                assert box.obj_rot.lo <= rho <= box.obj_rot.hi
                assert box.obs_rot.lo <= cr.a.placement.theta <= box.obs_rot.hi
                for R in (cr.a, cr.b):
                    assert _within_bounds(spec, R), (task_d, c, v, R)
                ga, *_ = _mp_contact(spec, cr.a, mp)
                gb, *_ = _mp_contact(spec, cr.b, mp)
                assert ga * gb < 0, (ga, gb, task_d, c, v)
                tq = _q(F(mpmath.nstr(ga / (ga - gb), 40)))
                Rz = _lerp_realization(cr.a, cr.b, tq)
                gz, lam, app, d, nu = _mp_contact(spec, Rz, mp)
                assert abs(gz) < mpmath.mpf(10) ** -25
                assert 0 < lam < 1 and app, (lam, app, task_d, c, v)
                _, obj_w, obs_w = _mp_realized(spec, Rz, mp)
                assert _mp_separated(obj_w, obs_w), ("the object overlaps the obstacle",
                                                     task_d, c, v)
                to_f = lambda x: F(mpmath.nstr(x, 45))  # noqa: E731
                o = oracle(tuple(map(to_f, d)), tuple(map(to_f, nu)), _frac(cr.mu), spec["b"],
                           spec["bt"], v)
                assert o.label == k, (o, k, task_d, c, v)
                checked += 1
    msg = (f"witnesses: {witnesses} -1 answers carry one, {proven} proven "
           f"({checked} realizations checked independently)")
    print(msg)
    record_property("witnesses", msg)
    assert witnesses >= 5 and proven >= witnesses // 2


def _square(name, x0, y0, w):
    return {"name": name, "vertices": [[str(x0), str(y0)], [str(x0 + w), str(y0)],
                                       [str(x0 + w), str(y0 + w)], [str(x0), str(y0 + w)]]}


@pytest.mark.parametrize("intruder,proven", [
    (None, True),
    (("far", F(30), F(30), F(1)), True),                     # far away: no effect
    (("across", F(31, 10), F(-31, 10), F(1, 5)), False),     # crosses the object's edge 1
    (("inside", F(13, 4), F(-39, 20), F(1, 10)), False),     # wholly inside the object
])
def test_witness_needs_the_object_clear_of_other_obstacles(intruder, proven):
    """tests/pathval/data/witness_friction.toml has a proven witness (the low and the high
    friction give regions 2 and 6). An obstacle that the object would overlap at the
    witness realizations (one crossing its boundary, one nested inside it) must make the
    proof fail; a far one must not. Fails if prove_occurrence ignores the rest of the
    scene."""
    import tomllib
    from pathlib import Path

    d = tomllib.loads((Path(__file__).resolve().parents[1] / "data" / "witness_friction.toml").read_text())
    if intruder is not None:
        d["obstacle"].append(_square(*intruder))
    task = parse_task(d)
    m = motion_region(task, (F(3, 4), F(13, 8), 0), BasicContact("edge-vertex", 0, "o", 0),
                      (F(-269, 125), F(-197, 250), F(39, 1000)))
    assert m.label == -1 and m.witness is not None
    assert (m.occurs is not None) == proven


# ======================================================================================
# one certain label in some sub-boxes, the others undecided: the answer is −1


def _spec_of(task_d, kind):
    """The sampler's description (see synthetic_contact) of a stored synthetic task."""
    q = lambda s: _q(F(s))  # noqa: E731
    obs = task_d["obstacle"][0]
    pl, unc = obs["placement"], task_d["uncertainty"]
    xyz = lambda d: tuple(q(d[k]) for k in ("x", "y", "theta"))  # noqa: E731
    cfg = task_d["path"]["configurations"][0]
    assert F(cfg[2]) == 0  # the sampler's realizations assume θ_c = 0
    return dict(
        obj=[tuple(map(q, p)) for p in task_d["object"]["vertices"]],
        obs=[tuple(map(q, p)) for p in obs["vertices"]],
        c=(q(cfg[0]), q(cfg[1])), kind=kind,
        b=F(task_d["control"]["damping"]["b"]), bt=F(task_d["control"]["damping"]["b_theta"]),
        mu=tuple(map(q, task_d["control"]["friction"])),
        eo=q(task_d["object"]["tolerance"]), eO=q(obs["tolerance"]),
        pl=xyz(pl), origin=tuple(map(q, pl["origin"])),
        gc=xyz(unc["gripper"]), gd=xyz(unc["object_in_gripper"]),
    )


def _one_label_cases():
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "data" / "one_label_and_undecided.json"
    return json.loads(path.read_text())


@pytest.mark.parametrize("case", _one_label_cases(), ids=lambda c: c["command"][0][:12])
def test_one_certain_label_among_undecided_boxes_is_not_certified(case):
    """Stored synthetic tasks (tests/pathval/data/one_label_and_undecided.json) on which
    motion_region's bisection proves one label in some parameter sub-boxes, leaves the
    others undecided within its budget, and finds no second label at the corners. 150
    exact realizations of the uncertainty in which the contact occurs are sampled; the
    oracle (and, independently, region_by_decomposition) gives them two different labels,
    or an ill-posed contact with several valid modes (−1), so no label is true for every
    realization and the certified answer must be −1. Fails if motion_region reports the
    single label it proved on part of the box while other parts are undecided (the
    mutation `mo-label-with-undecided` of tools/mutations.toml), or on any certain label."""
    task_d = case["task"]
    spec = _spec_of(task_d, case["kind"])
    v = tuple(F(x) for x in case["command"])
    rng = random.Random(7)
    reals = [r for r in (sample_realization(spec, rng) for _ in range(150)) if r]
    labels = Counter()
    for mu, d, nu in reals:
        d, nu, mu = tuple(map(_frac, d)), tuple(map(_frac, nu)), _frac(mu)
        o = oracle(d, nu, mu, spec["b"], spec["bt"], v)
        assert region_by_decomposition(d, nu, mu, spec["b"], spec["bt"], v) == o.label
        labels[o.label] += 1
    assert len(reals) >= 100
    assert len(labels) >= 2 or -1 in labels, labels  # the motion really varies (or is ill-posed)
    c = tuple(F(x) for x in task_d["path"]["configurations"][0])
    m = motion_region(parse_task(task_d), c, BasicContact(case["kind"], 0, "o", 0), v)
    assert m.label == -1, (m, dict(labels))


# ======================================================================================
# applicability undecided: the contact may occur, so it is neither dropped nor "broken"


def _flat_corner_task():
    """A triangle object under the edge 0 of a triangle obstacle ("o", outward normal
    −y): object vertex 0 at the origin, its edge 0 lying along the obstacle edge (so
    the applicability of the vertex–edge contact depends on the manufacturing errors:
    the discs of 1/100 tilt that edge either way), its other edge pointing away. No
    rotation error; gripper translations 1/50 (the gap can be closed)."""
    obj = [(F(0), F(0)), (F(-2), F(0)), (F(1), F(-2))]  # CCW, below y = 0
    obs = [(F(-3), F(0)), (F(3), F(0)), (F(0), F(1))]  # CCW, above y = 0
    c = (F(1, 4), F(-1, 3))
    eo, gc = F(1, 100), (F(1, 50), F(1, 50), F(0))
    task_d = {
        "object": {"vertices": [[_s(x - c[0]), _s(y - c[1])] for x, y in obj],
                   "tolerance": _s(eo)},
        "obstacle": [{"name": "o", "vertices": [[_s(x), _s(y)] for x, y in obs],
                      "tolerance": "0",
                      "placement": {"x": "0", "y": "0", "theta": "0", "origin": ["0", "0"]}}],
        "control": {"damping": {"b": "1", "b_theta": "3"}, "friction": ["1/2", "1/2"]},
        "path": {"configurations": [[_s(c[0]), _s(c[1]), "0"]], "step": "1"},
        "uncertainty": {"gripper": dict(zip(("x", "y", "theta"), map(_s, gc))),
                        "object_in_gripper": {"x": "0", "y": "0", "theta": "0"}},
    }
    return task_d, c


@pytest.mark.parametrize("v", [(F(0), F(1), F(0)), (F(1, 2), F(1), F(0)), (F(-1), F(1), F(1, 5))])
def test_contact_with_undecided_applicability_is_kept_and_analysed(v):
    """The vertex–edge contact of _flat_corner_task: its applicability is undetermined
    (the adjacent edge lies along the obstacle edge up to the tolerance), and exact
    sampled realizations show it occurring (gap 0, within the edge, both adjacent edges
    outside). So it must stay in S, and motion_region must analyse it: its label must
    hold at every sampled realization (or be −1), never 0 "cannot occur" when the
    sampled realizations push into the obstacle. Fails if an undetermined applicability
    is taken as FALSE, in identification (the contact dropped from S) or in the
    compatibility of the motion bisection (`ident-applicable-needs-proof` of
    tools/mutations.toml: every sub-box skipped, the contact reported as not occurring)."""
    from pathval import identify_contacts

    task_d, c = _flat_corner_task()
    task = parse_task(task_d)
    contact = BasicContact("vertex-edge", 0, "o", 0)
    q = lambda x: _q(x)  # noqa: E731
    spec = dict(obj=[(q(x - c[0]), q(y - c[1])) for x, y in
                     [(F(0), F(0)), (F(-2), F(0)), (F(1), F(-2))]],
                obs=[(q(-3), q(0)), (q(3), q(0)), (q(0), q(1))], c=(q(c[0]), q(c[1])),
                kind="vertex-edge", b=F(1), bt=F(3), mu=(q(F(1, 2)), q(F(1, 2))),
                eo=q(F(1, 100)), eO=q(0), pl=(q(0), q(0), q(0)), origin=(q(0), q(0)),
                gc=(q(F(1, 50)), q(F(1, 50)), q(0)), gd=(q(0), q(0), q(0)))
    rng = random.Random(3)
    reals = [r for r in (sample_realization(spec, rng) for _ in range(60)) if r]
    assert len(reals) >= 30  # the contact occurs at many exact realizations
    outs = [oracle(tuple(map(_frac, d)), tuple(map(_frac, nu)), _frac(mu), spec["b"],
                   spec["bt"], v) for mu, d, nu in reals]
    assert all(o.label != 0 for o in outs)  # every sampled realization keeps the contact

    cfg = (c[0], c[1], 0)
    ident = identify_contacts(task, cfg)
    assert contact in ident.contacts, ident
    m = motion_region(task, cfg, contact, v)
    assert m.label == -1 or all(o.label == m.label for o in outs), (m, [o.label for o in outs])
    assert m.label != 0, m
