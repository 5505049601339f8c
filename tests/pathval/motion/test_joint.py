"""The exact joint solution of several contacts (tests.pathval.oracles.joint_exact) against oracles.

Oracles, each independent of the solver's code:
* k = 1: the single-contact damping solution of pathval.contacts.mechanics (closed forms);
* frictionless k = 2: the KKT enumeration of min ½ (v − v_c)ᵀB(v − v_c) s.t. N_i·v >= 0
  (tools/check_joint.py, Python fractions) and the KKT conditions checked exactly on the
  solver's own reactions;
* the Stewart–Trinkle complementarity formulation (tools/check_joint.py): a deterministic
  slice of its 2,400 generated cases;
* Whitney's two-point jamming condition of a peg in a hole, in closed form
  (proofs/joint_modes.py derives it).
What would make these fail: a wrong sign in a mode condition, a missed assignment, a
statically indeterminate (singular) system treated as inconsistent, two solutions reported
as one, or a strict inequality treated as non-strict.
"""

import random
import sys
from fractions import Fraction as Fr
from pathlib import Path

import pytest
from flint import fmpq

from pathval.contacts import mechanics
from tests.pathval.oracles.joint_exact import (ILL_POSED, ILL_POSED_REASON, UNIQUE, contact_wrenches,
                                               feasible_point, joint_motion)

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tools"))
import check_joint  # noqa: E402

LABEL_MODE = {0: "break", 5: "stick", 6: "stick", 1: "slide+", 2: "slide+", 3: "slide-",
              4: "slide-"}


def _r(rnd, n=6):
    return fmpq(rnd.randint(-n, n), rnd.randint(1, 3))


def test_one_contact_agrees_with_the_single_contact_solution():
    rnd = random.Random(5)
    seen = set()
    for _ in range(400):
        d, nu = (_r(rnd), _r(rnd)), (_r(rnd, 3), _r(rnd, 3))
        if nu == (0, 0):
            continue
        v = (_r(rnd), _r(rnd), _r(rnd, 2) / 10)
        b, bt = fmpq(rnd.randint(1, 3)), fmpq(rnd.randint(1, 50))
        mu = fmpq(rnd.randint(0, 12), 4)
        lab = mechanics.region_label(mechanics.contact_forms(d, nu, v, b, bt), mu)
        jm = joint_motion([(d, nu)], v, b, bt, mu)
        if lab >= 0:
            assert jm.status == UNIQUE and jm.modes == (LABEL_MODE[lab],), (d, nu, v, b, bt, mu)
        else:  # several modes valid (ill-posed contact): never a unique answer here
            assert jm.status == ILL_POSED and jm.velocity is None and jm.reason == ILL_POSED_REASON
        seen.add(lab)
    assert seen >= {-1, 0, 1, 2, 3, 4, 5, 6}, seen


@pytest.mark.slow
def test_generated_two_contact_cases_agree_with_the_complementarity_oracle():
    counts, bad = check_joint.run(4, seed=3, verbose=False)
    assert not bad, bad[:3]
    statuses = {key for _, key in counts}
    assert {"unique moving", "unique jammed"} <= statuses, counts


@pytest.mark.slow  # 2-5 s in the quick selection
def test_ill_posed_cases_give_null():
    # a shallow two-point contact (depth l < 2 mu r: Whitney's wedging) with a sliding
    # command: the wedged v = 0 and a sliding motion are both solutions
    found = 0
    rnd = random.Random(7)
    for _ in range(200):
        contacts, v = check_joint.gen_peg(rnd)
        b, bt, mu = Fr(1), Fr(100), Fr(3, 2)
        q = [(tuple(fmpq(x.numerator, x.denominator) for x in d),
              tuple(fmpq(x.numerator, x.denominator) for x in n)) for d, n in contacts]
        jm = joint_motion(q, tuple(fmpq(x.numerator, x.denominator) for x in v), 1, 100,
                          fmpq(3, 2))
        if jm.status != ILL_POSED:
            continue
        found += 1
        assert jm.velocity is None and jm.jammed is None and set(jm.modes) == {None}
        assert len(jm.solutions) >= 2
        # the independent oracle finds several twists too
        assert check_joint.lcp_oracle(contacts, v, b, bt, mu)[0] == "several"
        if found == 3:
            break
    assert found == 3


def test_frictionless_two_contacts_equal_the_quadratic_program():
    rnd = random.Random(9)
    checked = 0
    for gen in check_joint.FAMILIES.values():
        for _ in range(25):
            contacts, v = gen(rnd)
            b, bt = Fr(rnd.choice([1, 2])), Fr(rnd.choice([1, 25, 400]))
            qp = check_joint.qp_oracle(contacts, v, b, bt)
            if qp is None:  # dependent normals (flush face): the QP oracle needs independence
                continue
            q = [((fmpq(d[0].numerator, d[0].denominator), fmpq(d[1].numerator, d[1].denominator)),
                  (fmpq(n[0].numerator, n[0].denominator), fmpq(n[1].numerator, n[1].denominator)))
                 for d, n in contacts]
            vq = tuple(fmpq(x.numerator, x.denominator) for x in v)
            jm = joint_motion(q, vq, fmpq(b.numerator), fmpq(bt.numerator), 0)
            assert jm.status == UNIQUE
            assert tuple(Fr(int(x.p), int(x.q)) for x in jm.velocity) == qp[0]
            # KKT, exactly, on the solver's own reactions: B(v - v_c) = sum w_i, w_i = λ_i N_i,
            # λ_i >= 0, N_i·v >= 0, λ_i (N_i·v) = 0
            (sol,) = [s for s in jm.solutions]
            Bd = (fmpq(b.numerator), fmpq(b.numerator), fmpq(bt.numerator))
            tot = [sum(w[c] for w in sol.wrenches) for c in range(3)]
            assert all(Bd[c] * (jm.velocity[c] - vq[c]) == tot[c] for c in range(3))
            for (d, n), w in zip(q, sol.wrenches):
                N, _ = contact_wrenches(d, n)
                lam = next((w[c] / N[c] for c in range(3) if N[c] != 0), None)
                assert all(w[c] == lam * N[c] for c in range(3)) and lam >= 0
                nv = sum(N[c] * jm.velocity[c] for c in range(3))
                assert nv >= 0 and lam * nv == 0
            assert tuple(m != "break" for m in jm.modes) == qp[1]
            checked += 1
    assert checked >= 60


def whitney_jams(F_x, F_y, M, r, l, mu):
    """Whitney's two-point jamming condition (closed form, proofs/joint_modes.py): a peg of
    half-width r with its bottom-right corner on the right wall and its left side on the
    hole's top-left corner at height l above the tip, applied force (F_x, F_y, M) at the
    tip, F_y < 0: the peg is held (both contacts stick) iff this holds."""
    F = -F_y
    k = l / (2 * r)
    if k < mu:  # wedging: some internal force holds any applied force
        return True
    lower = [Fr(0), -F_x, -(mu * F_x + F / 2 - M / (2 * r)) / (k + mu),
             (F / 2 + M / (2 * r)) / (k + mu)]
    if k == mu:
        return mu * F_x - F / 2 + M / (2 * r) >= 0 and F / 2 + M / (2 * r) >= 0
    upper = [(mu * F_x - F / 2 + M / (2 * r)) / (k - mu), (F / 2 + M / (2 * r)) / (k - mu)]
    return max(lower) <= min(upper)


def test_whitney_two_point_jamming():
    rnd = random.Random(13)
    jams = {True: 0, False: 0}
    for _ in range(300):
        r = Fr(rnd.randint(2, 10))
        l = Fr(rnd.randint(1, 80), 2)
        mu = Fr(rnd.randint(0, 8), 8)
        b, bt = Fr(1), Fr(rnd.choice([1, 100, 400]))
        v = (Fr(rnd.randint(-8, 8), 8), Fr(rnd.randint(-16, -1), 8), Fr(rnd.randint(-8, 8), 64))
        g = (b * v[0], b * v[1], bt * v[2])
        expect = whitney_jams(*g, r, l, mu)
        contacts = [((r, 0), (-1, 0)), ((-r, l), (1, 0))]
        jm = joint_motion(contacts, v, b, bt, mu)
        stick_stick = any(s.assignment == ("stick", "stick") for s in jm.solutions)
        assert stick_stick == expect, (r, l, mu, v)
        if jm.status == UNIQUE:
            assert jm.jammed == expect
        jams[expect] += 1
    assert jams[True] > 20 and jams[False] > 20, jams


def test_feasible_point_strict_and_non_strict():
    # z >= 1 and z <= 1: the point 1; with one side strict: empty
    assert feasible_point([((1,), -1, False), ((-1,), 1, False)], 1) == (1,)
    assert feasible_point([((1,), -1, True), ((-1,), 1, False)], 1) is None
    # x + y > 0, x <= 0, y <= 0: empty; x + y >= 0 with them: (0, 0)
    assert feasible_point([((1, 1), 0, True), ((-1, 0), 0, False), ((0, -1), 0, False)], 2) is None
    assert feasible_point([((1, 1), 0, False), ((-1, 0), 0, False), ((0, -1), 0, False)], 2) == (0, 0)
    z = feasible_point([((1, -2), 3, True), ((-1, 0), 5, False), ((0, 1), 0, True)], 2)
    assert z[0] - 2 * z[1] + 3 > 0 and -z[0] + 5 >= 0 and z[1] > 0


def test_a_jammed_peg_is_jammed_and_a_sliding_one_moves():
    # deep insertion (l = 30 > 2 mu r = 3): a straight push slides the peg in...
    contacts = [((5, 0), (-1, 0)), ((-5, 30), (1, 0))]
    jm = joint_motion(contacts, (0, -1, 0), 1, 400, fmpq(3, 10))
    assert jm.status == UNIQUE and jm.jammed is False and jm.velocity[1] < 0
    # ... with a large friction it jams (both contacts stick, v = 0)
    jm = joint_motion(contacts, (fmpq(1, 2), -1, fmpq(1, 100)), 1, 400, 2)
    assert jm.status == UNIQUE and jm.jammed is True and jm.modes == ("stick", "stick")
    assert jm.velocity == (0, 0, 0)
