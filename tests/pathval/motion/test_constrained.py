"""The error-corrective test of constrained motion: soundness against exact realizations.

A pointed object's tip on a slope (as in test_corrective.py), measured configurations from
outside the slope to pressing into it, commands that slide it either way, stick or turn,
with and without rotation errors of the object and of the obstacle's placement.
``error_corrective(..., method="constrained")`` answers TRUE, FALSE or UNDETERMINED. For
every certain answer we sample exact contact realizations in the relative frame (the tip
within its disc, exactly on the realized edge; edge ends within their discs; placement
shift and rotation, object rotation by rational points of the unit circle; the object's
translation error solved from the contact and kept within its bound), and compute, from
the damping law solved here again (independently of pathval), the margin of the test's
own definition (docs/model.md): the paper's E = 2Δ·w_A + T w_AᵀB⁻¹w_A and
E' = 2Δ'·(w_A − w_P) + T DᵀB⁻¹D with c_P = c − φ(c)ν/|ν|² and w_P the reaction of the same
contact at c_P. TRUE must give E <= 0 or E' <= 0 at every sample, FALSE both > 0 at every
one.

What makes it fail: a TRUE where the reaction at c_A differs from the reference's (a
rotation error treated as none, an edge-vertex contact treated as rigid), a wrong shift,
the reference's mode not checked, a FALSE where only the paper's E is positive.
The grid must produce TRUE answers the paper's test does not give (pressing
configurations) and samples with E' > 0 (rotation errors), or it tests nothing.
"""

import random
import zlib
from fractions import Fraction as F

import pytest
from flint import arb, ctx, fmpq

from exactgeo import Q, Truth
from tests.pathval.exact_oracles import disc_point, one_contact_reaction, rational_rotation
from pathval.contacts.enclosures import BasicContact
from pathval.motion.corrective import error_corrective
from pathval.task.loader import parse_task

TIP = BasicContact("vertex-edge", 0, "slope", 2)
TOL, XY, OBS_XY = F(1, 50), F(1, 2), F(1, 20)


def spec(th, obs_th, mu="0.3"):
    return {
        "object": {"vertices": [[0, -6], [3, 0], [-3, 0]], "tolerance": "0.02"},
        "obstacle": [{"name": "slope", "vertices": [[-20, -30], [20, -30], [20, -5], [-20, -15]],
                      "tolerance": "0.02",
                      "placement": {"x": "0.05", "y": "0.05", "theta": obs_th}}],
        "uncertainty": {"gripper": {"x": "0.5", "y": "0.5", "theta": th}},
        "control": {"damping": {"b": "1", "b_theta": "50"}, "friction": mu},
        "path": {"configurations": [[0, 0, 0]], "step": "1"},
    }


def _apply(cs, p):
    return (cs[0] * p[0] - cs[1] * p[1], cs[1] * p[0] + cs[0] * p[1])


def realizations(c, th, obs_th, rng, n):
    """Exact contact realizations at measured c = (x, y, 0), in the relative frame (the
    obstacle at its nominal placement): the edge ends and the tip within their discs, the
    object's relative pose R(−φ)(c + δt − s) with rotation ψ − φ and the tip on the edge."""
    out, tries = [], 0
    while len(out) < n and tries < 80 * n:
        tries += 1
        eP, eA, eB = disc_point(rng, TOL), disc_point(rng, TOL), disc_point(rng, TOL)
        A = (F(20) + eA[0], F(-5) + eA[1])
        B = (F(-20) + eB[0], F(-15) + eB[1])
        Pb = (eP[0], F(-6) + eP[1])
        oc, os_, to = rational_rotation(rng, obs_th)
        pc, ps, tp = rational_rotation(rng, th)
        s = (F(rng.randint(-1000, 1000), 1000) * OBS_XY, F(rng.randint(-1000, 1000), 1000) * OBS_XY)
        rel = (pc * oc + ps * os_, ps * oc - pc * os_)  # R(ψ − φ)
        d = _apply(rel, Pb)
        lam = F(rng.randint(0, 1000), 1000)
        target = (A[0] + lam * (B[0] - A[0]), A[1] + lam * (B[1] - A[1]))
        tA = (target[0] - d[0], target[1] - d[1])
        # δt = R(φ) t_A + s − c   (the placement rotates about the origin)
        rt = _apply((oc, os_), tA)
        dt = (rt[0] + s[0] - c[0], rt[1] + s[1] - c[1])
        if abs(dt[0]) <= XY and abs(dt[1]) <= XY:
            nu = (B[1] - A[1], -(B[0] - A[0]))
            phi = nu[0] * (c[0] + Pb[0] - A[0]) + nu[1] * (c[1] + Pb[1] - A[1])
            nn = nu[0] ** 2 + nu[1] ** 2
            cP = (c[0] - phi * nu[0] / nn, c[1] - phi * nu[1] / nn)
            out.append(dict(tA=tA, d=d, dP=Pb, nu=nu, phi=phi, cP=cP, t=(tp, to)))
    return out


def margins_of(samples, c, v, mu, T, b=F(1), bt=F(50)):
    """At each sample, whether the test's definition holds: the paper's E <= 0 or the
    constrained E' <= 0 (True), both > 0 (False), or undecided (None: an arb ball for the
    orientation error 2 atan t_ψ − 2 atan t_φ straddles 0, or the reference moves in
    another mode, where E' is not defined)."""
    out = []
    with ctx.workprec(200):
        for s in samples:
            mode, wA = one_contact_reaction(s["d"], s["nu"], v, mu, b, bt)
            dth = 2 * arb(fmpq(s["t"][0].numerator, s["t"][0].denominator)).atan() - \
                2 * arb(fmpq(s["t"][1].numerator, s["t"][1].denominator)).atan()
            modeP, wP = one_contact_reaction(s["dP"], s["nu"], v, mu, b, bt)
            signs = []
            refs = [((c[0], c[1]), wA)]
            if modeP == mode:
                refs.append((s["cP"], tuple(wA[i] - wP[i] for i in range(3))))
            for ref, w in refs:
                rational = 2 * ((s["tA"][0] - ref[0]) * w[0] + (s["tA"][1] - ref[1]) * w[1]) + \
                    T * ((w[0] ** 2 + w[1] ** 2) / b + w[2] ** 2 / bt)
                E = arb(fmpq(rational.numerator, rational.denominator)) + \
                    2 * dth * arb(fmpq(w[2].numerator, w[2].denominator))
                signs.append(True if (E < 0 or E == 0) else (False if E > 0 else None))
            if True in signs:
                out.append((mode, True))
            elif len(signs) == 2 and signs == [False, False]:
                out.append((mode, False))
            else:
                out.append((mode, None))
    return out


# sliding downhill, uphill, sticking (along the inward normal), turning
COMMANDS = [(F(-1, 2), F(-1, 5), F(0)), (F(3, 5), F(-1, 10), F(0)),
            (F(1, 8), F(-1, 2), F(0)), (F(-3, 10), F(-2, 5), F(1, 100))]
HEIGHTS = ["-3.55", "-3.9", "-4.05", "-4.3"]
CASES = [("0", "0", "0.3"), ("0.004", "0", "0.3"), ("0", "0.002", ["0.2", "0.4"])]


@pytest.mark.slow
@pytest.mark.parametrize("th,obs_th,mu", CASES)
def test_constrained_answers_hold_on_exact_realizations(th, obs_th, mu):
    task = parse_task(spec(th, obs_th, mu))
    mus = [F(m) for m in mu] if isinstance(mu, list) else [F(mu)]
    counts = {Truth.TRUE: 0, Truth.FALSE: 0, Truth.UNDETERMINED: 0}
    gained, violated, checked = 0, 0, 0
    for T in (0, 1):
        for v in COMMANDS:
            for cy in HEIGHTS:
                c = (F(0), F(cy))
                qv = tuple(Q(x) for x in v)
                res = error_corrective(task, (Q(0), Q(cy), 0), TIP, qv, T=T, method="constrained")
                counts[res.value] += 1
                key = f"{th},{obs_th},{v},{cy},{T}"
                samples = realizations(c, F(th), F(obs_th), random.Random(zlib.crc32(key.encode())), 8)
                outs = [o for mu_ in mus for o in margins_of(samples, c, v, mu_, T)]
                violated += sum(1 for _, ok in outs if ok is False)
                if res.value is Truth.TRUE:
                    assert all(ok is not False for _, ok in outs), (key, outs)
                    checked += bool(outs)
                    paper = error_corrective(task, (Q(0), Q(cy), 0), TIP, qv, T=T, method="paper")
                    gained += paper.value is not Truth.TRUE
                elif res.value is Truth.FALSE:
                    assert not any(ok for _, ok in outs), (key, outs)
    assert counts[Truth.TRUE] >= 5, counts
    assert checked >= 5, checked
    if th == "0" and obs_th == "0":
        # no rotation error, but the tip's reaction turns the object (its moment is not 0):
        # E' is not used (realizations reaching the slope at different times turn apart,
        # docs/model.md), so only what the paper's test certifies is certified
        assert gained == 0, gained
    else:
        # a rotation error: the deviation from the constrained reference grows at some samples
        assert violated >= 5, violated


def floor_spec(mu="0", tol="0"):
    """The tip of the pointed object right below r, over a level floor (edge 2, y = −5)."""
    d = spec("0", "0", mu)
    d["object"]["tolerance"] = tol
    d["obstacle"][0]["vertices"] = [[-20, -30], [20, -30], [20, -5], [-20, -5]]
    d["obstacle"][0]["tolerance"] = tol
    return d


FLOOR = BasicContact("vertex-edge", 0, "slope", 2)


def test_a_motion_that_does_not_turn_is_certified_when_pressing():
    """A frictionless tip right below r on a level floor, no tolerance and no rotation
    error: the reaction has no moment (d × ν = 0, f_t = 0), so the compliant motion does not
    turn at any c_A nor at c_P, and E' is used: configurations pressing into the floor are
    TRUE where the paper's test is not. At sampled realizations (placement shift and
    object translation within their bounds, the tip on the floor) the reaction solved here
    again at c_A and at c_P is the same and E' = 0. With friction (or a tolerance) the
    reaction turns the object and nothing the paper's test refuses is certified. Fails if the rotation gate
    refused a motion that does not turn, or let one that turns through."""
    task = parse_task(floor_spec())
    rng = random.Random(5)
    gained = 0
    for v in [(F(3, 10), F(-1, 5), F(0)), (F(-1, 2), F(-1, 10), F(0))]:
        qv = tuple(Q(x) for x in v)
        for cy in ["0.9", "0.8", "0.7"]:
            for T in (0, 1):
                c = (Q(0), Q(cy), 0)
                res = error_corrective(task, c, FLOOR, qv, T=T, method="constrained")
                paper = error_corrective(task, c, FLOOR, qv, T=T, method="paper")
                assert res.value is Truth.TRUE, (v, cy, T, res)
                gained += paper.value is not Truth.TRUE
                for _ in range(6):  # the oracle: c_A and c_P have one reaction, E' = 0
                    px = F(rng.randint(-50, 50), 1000)
                    tx = F(rng.randint(-500, 500), 1000)
                    nu = (F(0), F(40))
                    d = (F(0), F(-6))  # the tip relative to r, at c_A and at c_P
                    wA = one_contact_reaction(d, nu, v, F(0), F(1), F(50))[1]
                    wP = one_contact_reaction(d, nu, v, F(0), F(1), F(50))[1]
                    dP = (tx - px, F(0), F(0))  # c_A − c_P: along the floor
                    D = [a - b for a, b in zip(wA, wP)]
                    assert wA[2] == 0 and sum(x * y for x, y in zip(dP, D)) == 0
    assert gained >= 6, gained
    turning = parse_task(floor_spec(mu="0.3"))
    for cy in ["0.9", "0.8"]:
        c = (Q(0), Q(cy), 0)
        qv = (Q(F(3, 10)), Q(F(-1, 5)), Q(0))
        con = error_corrective(turning, c, FLOOR, qv, T=0, method="constrained").value
        paper = error_corrective(turning, c, FLOOR, qv, T=0, method="paper").value
        assert paper is not Truth.TRUE and con is not Truth.TRUE, (cy, con, paper)


def test_rotation_error_is_never_certified_when_pressing():
    """With a rotation error the reaction at c_A differs from the reference's to first
    order and Δ' takes both signs along the surface: a pressing configuration is never
    TRUE (proofs/constrained_corrective.py, claim 7, gives a realization with E' > 0)."""
    task = parse_task(spec("0.004", "0"))
    for cy in ["-4.05", "-4.3"]:
        for v in COMMANDS[:2]:
            r = error_corrective(task, (Q(0), Q(cy), 0), TIP, tuple(Q(x) for x in v),
                                 T=0, method="constrained")
            assert r.value is not Truth.TRUE, (cy, v, r)


# ------------------------------------------------------------------ the choice of the test
from pathlib import Path  # noqa: E402

from pathval.cli import main  # noqa: E402
from pathval.errors import TaskError  # noqa: E402
from pathval.motion.corrective import CORRECTIVE_METHODS  # noqa: E402
from pathval.task.loader import CORRECTIVE_CHOICES, task_to_dict  # noqa: E402

WALL = Path(__file__).resolve().parents[3] / "examples" / "peg_along_wall.toml"


def test_the_task_key_chooses_the_test():
    assert CORRECTIVE_CHOICES == CORRECTIVE_METHODS
    base = spec("0", "0")
    assert parse_task(base).corrective == "constrained"  # the default
    t = parse_task({**base, "method": {"corrective": "paper"}})
    assert t.corrective == "paper" and parse_task(task_to_dict(t)) == t
    assert parse_task(task_to_dict(parse_task(base))) == parse_task(base)
    for bad, why in (("papers", "expected one of constrained, paper"), (3, "expected a string")):
        with pytest.raises(TaskError, match=why):
            parse_task({**base, "method": {"corrective": bad}})
    with pytest.raises(TaskError, match="unknown key 'test'"):
        parse_task({**base, "method": {"test": "paper"}})


@pytest.mark.slow
def test_cli_option_chooses_the_test(capsys, tmp_path):
    # the first eighth of the flush wall's slide (the whole slide is checked by
    # test_examples.py): compliant under the default test, ambiguous under the paper's
    text = WALL.read_text().replace('["-0.05", "41.5", 0]', '["-0.00625", "5.1875", 0]')
    short = tmp_path / "wall_short.toml"
    short.write_text(text)
    assert text != WALL.read_text()
    assert main(["verify", str(short), "-q"]) == 0
    assert capsys.readouterr().out.strip().lower().startswith("compliant")
    assert main(["verify", str(short), "-q", "--corrective", "paper"]) == 1
    assert capsys.readouterr().out.strip().lower().startswith("ambiguous")
    assert main(["verify", str(short), "--corrective", "strict"]) == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'strict'" in err and "Traceback" not in err


def test_flush_face_joint_motion_is_unique_and_slides_without_turning():
    """A face flush on a wall is two corner contacts (issue 11's joint motion,
    tests.pathval.oracles.joint_exact.joint_motion, exact). Without rotation error, a contact
    configuration c_A and the constrained reference c_P have the same contact points
    relative to r and the same normals, so their joint motions are one and the same
    exactly when that motion is unique. Checked at exact realizations of the flush wall
    example with vertex tolerances added (both corners displaced within 0.02, friction
    over its interval): the joint solution is unique, both corners slide up the wall and
    the peg does not turn (each corner alone, as the single-contact test sees it, would
    also turn: region 3, S-R+). Fails if the pair could jam, turn or had several
    solutions. Sampled realizations only: the certified joint test over the whole domain
    (interval joint motion) is not built here."""
    from pathval import load_task
    from tests.pathval.oracles.joint_exact import joint_motion
    from pathval.evaluation.evaluate import discretize_path

    task = load_task(WALL)
    _, v = discretize_path(task)[40]
    rng = random.Random(12)
    nu = (F(80), F(0))  # the wall's edge (0, 80) turned: (a_y, -a_x)
    for _ in range(12):
        e0, e3 = disc_point(rng, TOL), disc_point(rng, TOL)
        d0 = (F(-5) + e0[0], F(-5) + e0[1])
        d3 = (F(-5) + e3[0], F(5) + e3[1])
        mu = F(rng.randint(200, 400), 1000)
        jm = joint_motion([(d0, nu), (d3, nu)], tuple(F(str(x)) for x in v), 1, 400, mu)
        assert jm.unique, jm
        vx, vy, w = jm.velocity
        assert vx == 0 and vy > 0 and w == 0, jm.velocity
        assert set(jm.modes) == {"slide-"}, jm.modes
