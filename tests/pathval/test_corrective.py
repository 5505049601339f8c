"""Error-Corrective: soundness against exact sampled contact configurations.

For a pointed object on a slope, at a grid of measured configurations near the slope and a
downward command, ``error_corrective`` answers TRUE, FALSE or UNDETERMINED. For every
answer we sample exact contact configurations c_A of the domain (the tip exactly on the
realized slope edge, translation error within its bound, manufacturing errors within
their discs, no rotation error so that everything stays rational), solve the one-contact
damping problem exactly with the closed forms of ../shared/notes/mechanics.md (written
again here, independently of pathval.mechanics), and check the paper's distance test
exactly: a TRUE answer must hold at every sample, a FALSE answer must fail at every
sample. Any sign slip in the reaction, the pairing or the remainder bound makes this fail.
"""

import random
import zlib
from fractions import Fraction as F

import pytest

from exactgeo import Q, Truth
from pathval.contacts import BasicContact
from pathval.corrective import error_corrective
from pathval.motion import motion_region
from pathval.task import parse_task

TASK = {
    "object": {"vertices": [[0, -6], [3, 0], [-3, 0]], "tolerance": "0.02"},
    "obstacle": [{"name": "slope", "vertices": [[-20, -30], [20, -30], [20, -5], [-20, -15]],
                  "tolerance": "0.02"}],
    "uncertainty": {"gripper": {"x": "0.3", "y": "0.3", "theta": "0.004"}},
    "control": {"damping": {"b": "1", "b_theta": "50"}, "friction": "0.1"},
    "path": {"configurations": [[0, 0, 0]], "step": "1"},
}
TIP = BasicContact("vertex-edge", 0, "slope", 2)


def oracle_reaction(d, nu, v, mu, b, bt):
    """Exact reaction wrench of the unique valid mode (notes' closed forms)."""
    nx, ny = nu
    tx, ty = ny, -nx
    N = (nx, ny, d[0] * ny - d[1] * nx)
    T = (tx, ty, d[0] * ty - d[1] * tx)
    A = (1 / b, 1 / b, 1 / bt)
    g = (b * v[0], b * v[1], bt * v[2])

    def ip(x, y):
        return sum(A[i] * x[i] * y[i] for i in range(3))

    def dot(x, y):
        return sum(x[i] * y[i] for i in range(3))

    if ip(N, g) >= 0:
        return ("break", (0, 0, 0))
    modes = []
    # stick: N·v = T·v = 0 with v = A(g + fn N + ft T)
    a11, a12, a22 = ip(N, N), ip(N, T), ip(T, T)
    r1, r2 = -ip(N, g), -ip(T, g)
    det = a11 * a22 - a12 * a12
    fn = (r1 * a22 - a12 * r2) / det
    ft = (a11 * r2 - a12 * r1) / det
    if fn >= 0 and abs(ft) <= mu * fn:
        modes.append(("stick", tuple(fn * N[i] + ft * T[i] for i in range(3))))
    for sigma in (1, -1):
        D = tuple(N[i] - sigma * mu * T[i] for i in range(3))
        fn = -ip(N, g) / ip(N, D)
        w = tuple(fn * D[i] for i in range(3))
        vel = tuple(A[i] * (g[i] + w[i]) for i in range(3))
        if fn >= 0 and sigma * dot(T, vel) > 0:
            modes.append(("slide", w))
    assert len(modes) == 1, modes
    return modes[0]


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
        mode, w = oracle_reaction(s["d"], s["nu"], vv, mu, b, bt)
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
