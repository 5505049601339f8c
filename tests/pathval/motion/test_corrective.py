"""Error-Corrective: soundness against exact sampled contact configurations.

For a pointed object on a slope, at a grid of measured configurations near the slope and a
downward command, ``error_corrective`` answers TRUE, FALSE or UNDETERMINED. For every
answer we sample exact contact configurations c_A of the domain (the tip exactly on the
realized slope edge, translation error within its bound, manufacturing errors within
their discs, no rotation error so that everything stays rational), solve the one-contact
damping problem exactly with the closed forms of ../shared/notes/mechanics.md (written
again here, independently of pathval.contacts.mechanics), and check the paper's distance test
exactly: a TRUE answer must hold at every sample, a FALSE answer must fail at every
sample. Any sign slip in the reaction, the pairing or the remainder bound makes this fail.
"""

import random
import zlib
from fractions import Fraction as F

import pytest
from flint import arb, ctx, fmpq

from exactgeo import Q, Truth
from tests.pathval.exact_oracles import disc_point, mode_kind, one_contact_reaction, \
    rational_rotation
from pathval.contacts.enclosures import BasicContact
from pathval.motion.corrective import error_corrective
from pathval.motion.regions import motion_region
from pathval.task.loader import parse_task

TASK = {
    "object": {"vertices": [[0, -6], [3, 0], [-3, 0]], "tolerance": "0.02"},
    "obstacle": [{"name": "slope", "vertices": [[-20, -30], [20, -30], [20, -5], [-20, -15]],
                  "tolerance": "0.02"}],
    "uncertainty": {"gripper": {"x": "0.3", "y": "0.3", "theta": "0.004"}},
    "control": {"damping": {"b": "1", "b_theta": "50"}, "friction": "0.1"},
    "path": {"configurations": [[0, 0, 0]], "step": "1"},
}
TIP = BasicContact("vertex-edge", 0, "slope", 2)


def sample_contacts(task, c, rng, n):
    """Exact contact configurations of the domain at measured c (θ_c = 0, no rotation error)."""
    X, Y = F(3, 10), F(3, 10)
    out = []
    tries = 0
    while len(out) < n and tries < 40 * n:
        tries += 1
        eP = (F(rng.randint(-14, 14), 1000), F(rng.randint(-14, 14), 1000))
        eA = (F(rng.randint(-14, 14), 1000), F(rng.randint(-14, 14), 1000))
        eB = (F(rng.randint(-14, 14), 1000), F(rng.randint(-14, 14), 1000))
        A = (F(20) + eA[0], F(-5) + eA[1])
        B = (F(-20) + eB[0], F(-15) + eB[1])
        Pb = (F(0) + eP[0], F(-6) + eP[1])
        lam = F(rng.randint(0, 1000), 1000)
        target = (A[0] + lam * (B[0] - A[0]), A[1] + lam * (B[1] - A[1]))
        pos = (target[0] - Pb[0], target[1] - Pb[1])
        dt = (pos[0] - F(str(c[0])), pos[1] - F(str(c[1])))
        if abs(dt[0]) <= X and abs(dt[1]) <= Y:
            a = (B[0] - A[0], B[1] - A[1])
            out.append(dict(pos=pos, d=Pb, nu=(a[1], -a[0]), delta=(dt[0], dt[1], F(0))))
    return out


@pytest.mark.parametrize("cy", ["-3.75", "-3.85", "-3.95", "-4.05", "-4.2"])
@pytest.mark.parametrize("cx", ["-0.5", "0", "0.4"])
def test_error_corrective_holds_on_sampled_contact_configurations(cx, cy):
    task = parse_task(TASK)
    c = (Q(cx), Q(cy), Q(0))
    v = (Q(0), Q("-0.5"), Q(0))
    res = error_corrective(task, c, TIP, v)
    samples = sample_contacts(task, (F(cx), F(cy)), random.Random(zlib.crc32(f"{cx},{cy}".encode())), 30)
    if not samples:
        pytest.skip("no contact configuration in the domain at this measured configuration")
    outcomes = set()
    b, bt, mu = F(1), F(50), F(1, 10)
    L2 = bt / b
    vv = (F(0), F(-1, 2), F(0))
    for s in samples:
        mode, w = one_contact_reaction(s["d"], s["nu"], vv, mu, b, bt)
        vA = (vv[0] + w[0] / b, vv[1] + w[1] / b, vv[2] + w[2] / bt)
        dlt = s["delta"]
        after = [dlt[i] + vA[i] - vv[i] for i in range(3)]
        d_after = after[0] ** 2 + after[1] ** 2 + L2 * after[2] ** 2
        d_before = dlt[0] ** 2 + dlt[1] ** 2 + L2 * dlt[2] ** 2
        outcomes.add(d_after <= d_before)
    if res.value is Truth.TRUE:
        assert outcomes == {True}
    elif res.value is Truth.FALSE:
        assert outcomes == {False}
    else:
        assert res.reason


def test_the_grid_exercises_both_answers():
    """The grid above must contain certain answers of both kinds, or it tests nothing."""
    task = parse_task(TASK)
    v = (Q(0), Q("-0.5"), Q(0))
    seen = set()
    for cx in ["-0.5", "0", "0.4"]:
        for cy in ["-3.75", "-3.85", "-3.95", "-4.05", "-4.2"]:
            seen.add(error_corrective(task, (Q(cx), Q(cy), 0), TIP, v).value)
    assert Truth.TRUE in seen and Truth.FALSE in seen, seen


def test_region_of_tip_on_slope():
    """Pushing the tip down on a slope of 1/4 with μ = 0.1 slides it downhill: S−
    (−t̂ points down-left along the edge from (20,-5) to (-20,-15)). Straight down, the
    applied force passes through the contact point, so R± depends on the uncertainty:
    −1 with a witness of S−R+ (3) against S−R− (4). A small CCW rotation in the command
    makes the torque about the contact point certainly positive: region 3."""
    task = parse_task(TASK)
    c = (Q(0), Q("-3.9"), Q(0))
    m = motion_region(task, c, TIP, (0, Q("-0.5"), 0))
    assert m.label == -1 and m.witness is not None
    assert {k for (_, k) in m.witness} == {3, 4}
    m2 = motion_region(task, c, TIP, (0, Q("-0.5"), Q("0.01")))
    assert m2.label == 3, m2


# ------------------------------------------------------------------ the hard cases
# Rotation error of the object and of the obstacle's placement, obstacle translation
# error, friction up to 0.9 (an interval in one task), commands that stick, slide either
# way and rotate, and measured configurations from clearly outside the slope to inside,
# through the band where E changes sign. Every realization is exact: rotations by
# rational points of the unit circle, so only the orientation error Δθ = 2 atan t is
# irrational, and the sign of E = 2Δ·w + wᵀB⁻¹w (T = 1) is decided with an arb ball.

DOWN, NORMAL, DOWNHILL, UPHILL, TURNING = (
    (F(0), F(-1, 2), F(0)),            # straight down: slides downhill (S-), sticks at high mu
    (F(1, 8), F(-1, 2), F(0)),         # along the inward normal of the slope: sticks
    (F(-1, 2), F(-1, 5), F(0)),        # downhill, shallow: slides S-
    (F(3, 5), F(-1, 10), F(0)),        # uphill, shallow: slides S+
    (F(-3, 10), F(-2, 5), F(1, 100)),  # with rotation
)
# name: (friction, object rotation error, obstacle rotation error, commands)
HARD_TASKS = {
    "mu0.1": ("0.1", "0.01", "0.004", [DOWN, DOWNHILL, UPHILL, TURNING]),
    "mu0.8": ("0.8", "0.01", "0.004", [DOWN, NORMAL, UPHILL]),
    "mu0.5-0.9": (["0.5", "0.9"], "0.006", "0", [DOWN, NORMAL]),
}
HARD_HEIGHTS = ["-3.45", "-3.55", "-3.65", "-3.8", "-3.9", "-4.0", "-4.2", "-4.4"]
HARD_X = ["-0.4", "0.3"]
HARD_TIP_TOL, HARD_OBS_TOL, HARD_XY, HARD_OBS_XY = F(1, 50), F(1, 50), F(1, 2), F(1, 20)


def hard_spec(mu, th, obs_th):
    return {
        "object": {"vertices": [[0, -6], [3, 0], [-3, 0]], "tolerance": "0.02"},
        "obstacle": [{"name": "slope", "vertices": [[-20, -30], [20, -30], [20, -5], [-20, -15]],
                      "tolerance": "0.02",
                      "placement": {"x": "0.05", "y": "0.05", "theta": obs_th}}],
        "uncertainty": {"gripper": {"x": "0.5", "y": "0.5", "theta": th}},
        "control": {"damping": {"b": "1", "b_theta": "50"}, "friction": mu},
        "path": {"configurations": [[0, 0, 0]], "step": "1"},
    }


def hard_contact_samples(c, th, obs_th, rng, n):
    """Exact contact configurations of the tip on the realized slope edge at measured
    c = (x, y, 0): tip, edge ends within their discs; obstacle rotated about the origin by
    at most obs_th and shifted within 0.05; object rotated by at most th, its translation
    error within 0.5 (solved from the contact, rejected when outside)."""
    out = []
    tries = 0
    while len(out) < n and tries < 60 * n:
        tries += 1
        eP = disc_point(rng, HARD_TIP_TOL)
        eA, eB = disc_point(rng, HARD_OBS_TOL), disc_point(rng, HARD_OBS_TOL)
        oc, os_, _ = rational_rotation(rng, obs_th)
        sh = (F(rng.randint(-1000, 1000), 1000) * HARD_OBS_XY, F(rng.randint(-1000, 1000), 1000) * HARD_OBS_XY)

        def place(p):
            return (oc * p[0] - os_ * p[1] + sh[0], os_ * p[0] + oc * p[1] + sh[1])

        A = place((F(20) + eA[0], F(-5) + eA[1]))
        B = place((F(-20) + eB[0], F(-15) + eB[1]))
        co, si, tq = rational_rotation(rng, th)
        Pb = (eP[0], F(-6) + eP[1])
        d = (co * Pb[0] - si * Pb[1], si * Pb[0] + co * Pb[1])  # p - r, world
        # contact point: x within the reach of the translation error, on the edge
        x = c[0] + d[0] + F(rng.randint(-1000, 1000), 1000) * HARD_XY
        lam = (x - A[0]) / (B[0] - A[0])
        if not 0 <= lam <= 1:
            continue
        target = (x, A[1] + lam * (B[1] - A[1]))
        pos = (target[0] - d[0], target[1] - d[1])
        dt = (pos[0] - c[0], pos[1] - c[1])
        if abs(dt[0]) <= HARD_XY and abs(dt[1]) <= HARD_XY:
            a = (B[0] - A[0], B[1] - A[1])
            out.append(dict(d=d, nu=(a[1], -a[0]), dxy=dt, t=tq))
    return out


def hard_outcomes(samples, v, mu_values, b=F(1), bt=F(50)):
    """For each sample and friction value: (mode, E <= 0) decided exactly (arb ball for
    the term in Δθ = 2 atan t); a sample whose ball straddles 0 is left out."""
    out = []
    with ctx.workprec(200):
        for s in samples:
            for mu in mu_values:
                mode, w = one_contact_reaction(s["d"], s["nu"], v, mu, b, bt)
                rational = 2 * (s["dxy"][0] * w[0] + s["dxy"][1] * w[1]) + \
                    (w[0] ** 2 + w[1] ** 2) / b + w[2] ** 2 / bt
                dtheta = 2 * arb(fmpq(s["t"].numerator, s["t"].denominator)).atan()
                E = arb(fmpq(rational.numerator, rational.denominator)) + \
                    2 * dtheta * arb(fmpq(w[2].numerator, w[2].denominator))
                if E < 0 or E == 0:
                    out.append((mode, True))
                elif E > 0:
                    out.append((mode, False))
    return out


def _hard_cases():
    for name, (mu, th, oth, commands) in HARD_TASKS.items():
        mus = [F(m) for m in mu] if isinstance(mu, list) else [F(mu)]
        yield name, hard_spec(mu, th, oth), mus, F(th), F(oth), commands


@pytest.mark.slow
def test_error_corrective_hard_cases_hold_on_exact_contact_realizations():
    """Every TRUE must give E <= 0 (the distance to the nominal path does not grow) at
    every sampled exact contact configuration and friction value, every FALSE E > 0 at
    every one. The grid must give many certain answers of both kinds, with sticking and
    sliding among the TRUE ones, and samples at most of them. This catches a wrong
    decision rule (TRUE on a box's lower bound, undecided boxes skipped, a wrong margin
    term such as the rotational quadratic term). It does not catch every slip inside the
    margin formula: with the model's symmetric uncertainty boxes the enclosure of T·Δ is
    symmetric, so a flipped tangential pairing gives the same enclosure, and a dropped
    remainder or a reaction with a flipped f_t changes verdicts only where the exact
    E is still <= 0 at every sample (measured: tools/mutate.py, docs/testing.md).
    proofs/corrective.py, which runs the code's corrective.margins against the damping law, does."""
    counts = {Truth.TRUE: 0, Truth.FALSE: 0, Truth.UNDETERMINED: 0}
    checked = {True: 0, False: 0}
    modes_true = set()
    for name, spec, mus, th, oth, commands in _hard_cases():
        task = parse_task(spec)
        for v in commands:
            for cx in HARD_X:
                for cy in HARD_HEIGHTS:
                    c = (F(cx), F(cy))
                    res = error_corrective(task, (Q(cx), Q(cy), 0), TIP, tuple(Q(x) for x in v))
                    counts[res.value] += 1
                    if res.value is Truth.UNDETERMINED:
                        continue
                    key = f"{name},{v},{cx},{cy}"
                    samples = hard_contact_samples(c, th, oth, random.Random(zlib.crc32(key.encode())), 12)
                    outs = hard_outcomes(samples, v, mus)
                    if res.value is Truth.TRUE:
                        assert all(ok for _, ok in outs), (key, outs)
                        modes_true |= {mode_kind(m) for m, _ in outs}
                    else:
                        assert not any(ok for _, ok in outs), (key, outs)
                    if outs:
                        checked[res.value is Truth.TRUE] += 1
    assert counts[Truth.TRUE] >= 20 and counts[Truth.FALSE] >= 20, counts
    assert checked[True] >= 15 and checked[False] >= 15, (checked, counts)
    assert {"stick", "slide"} <= modes_true, modes_true
