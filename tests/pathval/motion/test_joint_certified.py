"""The certified joint motion (pathval.motion.joint) and its use in Configuration-Evaluation.

Oracle: sampled exact realizations solved by the exact joint solution
(tests.pathval.oracles.joint_exact.joint_motion, itself checked against independent oracles in
test_joint.py). A certain mode or jammed value that some sampled realization inside the box
contradicts fails the test; so does a wedged peg certified COMPLIANT (the issue's first
case), or two contacts that are proven apart although a realization has both.
"""

import random
import sys
from pathlib import Path

import numpy as np
import pytest
from flint import fmpq

from exactgeo import CertifiedFloats, ExactIntervals, Q
from pathval.contacts.identification import identify_contacts
from tests.pathval.oracles.joint_exact import UNIQUE, joint_motion
from pathval.evaluation.evaluate import COMPLIANT, classify_configuration, evaluate_samples
from pathval.motion.joint import certified_joint_motion, joint_rule
from pathval.task.loader import parse_task

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tools"))
import check_joint  # noqa: E402


def _q(x):
    return fmpq(x.numerator, x.denominator)


@pytest.mark.parametrize("cls", [ExactIntervals, CertifiedFloats])
def test_no_certain_answer_is_contradicted_by_a_sampled_realization(cls):
    rnd = random.Random(21)
    cases = []
    for gen in check_joint.FAMILIES.values():
        for _ in range(12):
            contacts, v = gen(rnd)
            b, bt, mu = check_joint._common(rnd)
            eps = _q(rnd.choice([0, 0, 1, 10, 100])) / 10000
            mu_w = _q(rnd.choice([0, 1, 5])) / 100
            cases.append(([tuple(map(_q, d + n)) for d, n in contacts], tuple(map(_q, v)),
                          _q(b), _q(bt), _q(mu), eps, mu_w))

    # per-case widths: build each component with its own eps
    cs = []
    for i in range(2):
        comps = []
        for j in range(4):
            lo = [c[0][i][j] - c[5] for c in cases]
            hi = [c[0][i][j] + c[5] for c in cases]
            comps.append(_bounds(cls, lo, hi))
        cs.append(tuple(comps))
    vv = tuple(_bounds(cls, [c[1][j] for c in cases], [c[1][j] for c in cases]) for j in range(3))
    b = _bounds(cls, [c[2] for c in cases], [c[2] for c in cases])
    bt = _bounds(cls, [c[3] for c in cases], [c[3] for c in cases])
    mu = _bounds(cls, [c[4] for c in cases], [c[4] + c[6] for c in cases])
    which, modes, jammed, vel, _ = joint_rule(cs, vv, b, bt, mu)
    certain = 0
    for k, (cont, v, bb, bbt, m, eps, mw) in enumerate(cases):
        if modes[k] is None:
            continue
        certain += 1
        for _ in range(6):
            real = [tuple(x + eps * fmpq(rnd.randint(-8, 8), 8) for x in c) for c in cont]
            mm = m + mw * fmpq(rnd.randint(0, 8), 8)
            if any(r[2] == 0 and r[3] == 0 for r in real):
                continue
            jm = joint_motion([((r[0], r[1]), (r[2], r[3])) for r in real], v, bb, bbt, mm)
            assert jm.status == UNIQUE, (cont, v, bb, bbt, m, eps, real, mm)
            assert tuple(jm.modes) == modes[k], (cont, v, real, mm, jm.modes, modes[k])
            if jammed[k] != 0:
                assert jm.jammed == (jammed[k] == 1)
            if not jm.jammed:
                for c in range(3):
                    iv = vel[c].interval_at(k)
                    assert iv.lo <= jm.velocity[c] <= iv.hi
    print("certain", certain, "of", len(cases))
    assert certain >= 20, certain


def _bounds(cls, lo, hi):
    if cls is ExactIntervals:
        return cls.from_bounds(lo, hi)
    from exactgeo import Interval
    return cls.from_interval([Interval(a, b) for a, b in zip(lo, hi)])


# --------------------------------------------------------------------------- the wedged peg
#: walls at x = ±(5c + 20s) for the exact rotation with t = 1/400 (angle ≈ 0.005): a 10 × 40
#: peg, its reference point at the centre, touches both walls at that angle (0.1 clearance
#: per side at θ = 0)
T_WEDGE = fmpq(1, 400)
C_W = (1 - T_WEDGE ** 2) / (1 + T_WEDGE ** 2)
S_W = 2 * T_WEDGE / (1 + T_WEDGE ** 2)
W = 5 * C_W + 20 * S_W


def wedged_peg_task():
    w = str(W)
    return parse_task({
        "name": "wedged-peg",
        "object": {"vertices": [[-5, -20], [5, -20], [5, 20], [-5, 20]]},
        "obstacle": [
            {"name": "left", "vertices": [[-30, -40], ["-" + w, -40], ["-" + w, 30], [-30, 30]]},
            {"name": "right", "vertices": [[w, -40], [30, -40], [30, 30], [w, 30]]},
        ],
        "uncertainty": {"gripper": {"x": "0.01", "y": "0.01", "theta": "0.0015"}},
        "control": {"damping": {"b": "1", "b_theta": "400"}, "friction": "0.1"},
        "path": {"configurations": [[0, 0, "0.0036"], [0, 0, "0.0040"]], "step": "0.004"},
    })


def test_a_wedged_peg_is_not_compliant():
    task = wedged_peg_task()
    c, v = (Q(0), Q(0), Q("0.0036")), (Q(0), Q(0), Q("0.0004"))
    # the exact realization: rotation error making the angle exactly 2 atan(1/400), no
    # translation error; both corners touch and the exact joint solution is wedged
    pA = (-5 * C_W - 20 * S_W, -5 * S_W + 20 * C_W)  # top-left corner on the left wall
    pB = (5 * C_W + 20 * S_W, 5 * S_W - 20 * C_W)  # bottom-right corner on the right wall
    jm = joint_motion([(pB, (-1, 0)), (pA, (1, 0))], v, 1, 400, Q("0.1"))
    assert jm.status == UNIQUE and jm.modes == ("stick", "stick") and jm.jammed is True
    assert jm.velocity == (0, 0, 0)
    (r,) = evaluate_samples(task, [(c, v)], mode="certified")
    assert len(r.contacts) == 2 and all(x.region.label == 2 for x in r.contacts)
    # the per-contact rule alone (no joint sets) would certify it: the bug
    ident = identify_contacts(task, c)
    assert classify_configuration(c, v, ident, r.contacts).cls == COMPLIANT
    # with the joint motion it is not compliant: the pair is certified jammed
    assert r.cls != COMPLIANT
    (j,) = r.joint
    assert j.occurs and j.modes == ("stick", "stick") and j.jammed is True
    assert j.velocity == (0, 0, 0)
    assert any("jam" in why for why in r.reasons)


def test_contacts_proven_apart_and_together():
    task = wedged_peg_task()
    v = (Q(0), Q(0), Q("0.0004"))
    # at θ = 0.0036 the top-left and bottom-right corners touch together (the wedge)
    c = (Q(0), Q(0), Q("0.0036"))
    ident = identify_contacts(task, c)
    assert certified_joint_motion(task, c, ident.contacts, v).occurs
    # at θ = 0 both diagonals' corners may touch, but the top-left corner on the left wall
    # needs θ > 0 and the top-right corner on the right wall θ < 0: never together
    c0 = (Q(0), Q(0), Q(0))
    task0 = parse_task({**_dict(task), "uncertainty": {"gripper": {"x": "0.01", "y": "0.01",
                                                                   "theta": "0.006"}}})
    ident0 = identify_contacts(task0, c0)
    tl = [x for x in ident0.contacts if x.obstacle == "left" and x.object_feature == 3]
    tr = [x for x in ident0.contacts if x.obstacle == "right" and x.object_feature == 2]
    assert tl and tr, ident0.contacts
    r = certified_joint_motion(task0, c0, (tl[0], tr[0]), v)
    assert r.occurs is False and "cannot act together" in r.reason


def _dict(task):
    w = str(W)
    return {
        "name": "wedged-peg",
        "object": {"vertices": [[-5, -20], [5, -20], [5, 20], [-5, 20]]},
        "obstacle": [
            {"name": "left", "vertices": [[-30, -40], ["-" + w, -40], ["-" + w, 30], [-30, 30]]},
            {"name": "right", "vertices": [[w, -40], [30, -40], [30, 30], [w, 30]]},
        ],
        "control": {"damping": {"b": "1", "b_theta": "400"}, "friction": "0.1"},
        "path": {"configurations": [[0, 0, 0]], "step": "0.004"},
    }


def test_a_joint_motion_not_proven_nonzero_is_not_compliant():
    """The rule "the joint motion may be zero (jamming not excluded)" of joint_verdict
    decides the class where nothing else does: one contact carries a certain joint motion,
    the others break, the carrying contact alone has a certain contact motion, and the
    twist's enclosure does not exclude 0 (jammed None). Without the rule the set would
    allow COMPLIANT (the next rules look only at the corrective test of two or more
    carrying contacts and at the carrying contact's own region)."""
    from pathval.contacts.features import BasicContact
    from pathval.evaluation.evaluate import ContactResult
    from pathval.evaluation.joint_sets import joint_verdict
    from pathval.motion.corrective import CorrectiveResult
    from pathval.motion.joint import JointResult
    from pathval.motion.regions import MotionRegion
    from exactgeo import Truth

    floor = BasicContact("vertex-edge", 0, "floor", 2)
    wall = BasicContact("vertex-edge", 2, "wall", 1)
    results = [ContactResult(floor, MotionRegion(6), CorrectiveResult(Truth.TRUE)),
               ContactResult(wall, MotionRegion(0), None)]
    moving = JointResult((floor, wall), True, ("stick", "break"), None, None, False)
    assert joint_verdict(results, [moving])["compliant"] is True
    unproven = JointResult((floor, wall), True, ("stick", "break"), None, None, None)
    jv = joint_verdict(results, [unproven])
    assert jv["compliant"] is False and "may be zero" in jv["why"]
    jammed = JointResult((floor, wall), True, ("stick", "break"), (0, 0, 0), None, True)
    assert joint_verdict(results, [jammed])["compliant"] is False
