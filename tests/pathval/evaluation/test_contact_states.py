"""The contact state identified by the sensed force (pathval.evaluation.contact_states):
a certain jam whose contact state is identified is GUARDED.

Oracles, independent of the certified code:

* sampled exact realizations of the jam example's last sample (examples/peg_in_hole_jam.toml),
  built from the exact geometry of the peg and the hole (rational rotations, the reference
  point's position solved by exact bisection so that the chosen contacts touch), each solved
  by the exact joint solution (tests.pathval.oracles.joint_exact.joint_motion, checked in
  test_joint.py): the sensed force of a state is its total reaction ``B (v − v_c)``. When the
  rule says GUARDED with the state identified, every sampled realization of another state
  (the side contact alone, the corner contact alone) must have a reaction more than 2e away
  from the jammed one in some component: a realization within 2e in every component (a
  sensed wrench that both could produce) fails the test. The realizations with both
  contacts must be jammed with reaction ``−B v_c``, and each lone realization's reaction
  must lie in the certified enclosure (:func:`lone_reactions`).
* monotonicity: over a sweep of sensor bounds, a smaller e never turns GUARDED into
  AMBIGUOUS (a rule that depended on e the wrong way fails it).
* a contact sticking alone and a jammed set sense the same wrench ``−B v_c``: never
  identified apart, whatever e (a rule that forgot the lone sticking state fails).
"""

import dataclasses
from pathlib import Path

import pytest
from flint import fmpq

from exactgeo import CertifiedFloats, ExactIntervals, Q
from pathval.contacts.identification import identify_block
from tests.pathval.oracles.joint_exact import UNIQUE, joint_motion
from pathval.contacts.scene import Item, Samples, scene_data
from pathval.evaluation.contact_states import lone_reactions, states_identified
from pathval.evaluation.evaluate import AMBIGUOUS, GUARDED, discretize_path, evaluate_samples
from pathval.task.loader import load_task
from pathval.task.model import ForceBound

ROOT = Path(__file__).resolve().parents[3]
JAM = ROOT / "examples" / "peg_in_hole_jam.toml"

SIDE = "object edge 3 on vertex 6 of 'hole'"  # the hole's left lip on the peg's left edge
CORNER = "object vertex 1 on edge 3 of 'hole'"  # the peg's bottom-right corner on the right wall
WALL = fmpq(51, 10)


def _with_sensor(task, force, torque):
    u = dataclasses.replace(task.uncertainty, force_sensor=ForceBound(Q(force), Q(torque)))
    return dataclasses.replace(task, uncertainty=u)


def _rot(t):
    """cos, sin of the rotation with tan(θ/2) = t (exact)."""
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)


def _side_touch_y(x, t):
    """y at which the peg's left edge (body x = −5) passes through the lip (−5.1, 0)."""
    c, s = _rot(t)
    along = (x - 5 * c + WALL) / s
    return 5 * s - along * c


def _solve_t(f, target, lo, hi):
    """t in [lo, hi] with f(t) ≈ target (f increasing; exact bisection to 1e-13)."""
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if f(mid) < target else (lo, mid)
    return lo


def _contacts(x, y, t, side, corner):
    c, s = _rot(t)
    out = []
    if side:
        out.append((((-WALL - x), -y), (c, s)))  # ν: the peg's inward normal of its left edge
    if corner:
        out.append(((5 * c, 5 * s), (-1, 0)))  # ν: away from the right wall
    return out


def _realizations(c, n=6):
    """Exact realizations near the sensed configuration ``c`` (inside the gripper bound
    0.005, 0.005, 0.0008 with margin): (state, x, y, t)."""
    cx, cy, _ = c
    out = []
    for k in range(n):
        dy = fmpq(-4 * (n - 1) + 8 * k, 1000 * max(1, n - 1))  # -0.004 .. 0.004
        ty = cy + dy
        # both contacts: x from the corner on the wall, θ from the side touch
        t = _solve_t(lambda u: _side_touch_y(WALL - 5 * _rot(u)[0], u), ty, fmpq(4, 1000), fmpq(6, 1000))
        x = WALL - 5 * _rot(t)[0]
        out.append(("both", x, _side_touch_y(x, t), t))
        # the side contact alone: the corner off the wall by g
        g = fmpq(1 + k, 2000)
        xs = cx - g
        t = _solve_t(lambda u: _side_touch_y(xs, u), ty, fmpq(4, 1000), fmpq(6, 1000))
        if WALL - 5 * _rot(t)[0] - xs > 0:
            out.append(("side", xs, _side_touch_y(xs, t), t))
        # the corner contact alone: the peg a little higher than the side touch
        tc = t - fmpq(1 + k, 10 ** 6)
        xc = WALL - 5 * _rot(tc)[0]
        if _side_touch_y(xc, tc) < ty:
            out.append(("corner", xc, ty, tc))
    for _, x, y, t in out:
        theta_ok = abs(2 * float(t) - float(c[2])) < 0.00079  # θ ≈ 2 t
        assert abs(x - cx) < fmpq(45, 10000) and abs(y - cy) < fmpq(45, 10000) and theta_ok
    return out


def _reaction(task, contacts, v):
    cf = task.control
    jm = joint_motion(contacts, v, cf.b, cf.b_theta, cf.mu_hi)
    assert jm.status == UNIQUE
    B = (cf.b, cf.b, cf.b_theta)
    return jm, tuple(B[i] * (jm.velocity[i] - v[i]) for i in range(3))


SWEEP = [(0, 0), ("0.001", "0.01"), ("0.01", "0.1"), ("0.02", "0.4"), ("0.025", "0.79"),
         ("0.05", "0.81"), ("1", "100")]


def _check(base, c, v):
    """The oracle and the e sweep at one (task, c, v); the verdicts, best sensor first."""
    cf = base.control
    jam_force = (-cf.b * v[0], -cf.b * v[1], -cf.b_theta * v[2])
    reals = _realizations(c)
    assert {s for s, *_ in reals} == {"both", "side", "corner"}
    forces = {"side": [], "corner": []}
    jammed = set()
    for state, x, y, t in reals:
        jm, w = _reaction(base, _contacts(x, y, t, state != "corner", state != "side"), v)
        if state == "both":
            jammed.add(jm.jammed)
            if jm.jammed:
                assert w == jam_force
        else:
            forces[state].append(w)
    verdicts = []
    for ef, et in SWEEP:
        task = _with_sensor(base, ef, et)
        (r,) = evaluate_samples(task, [(c, v)], mode="certified")
        verdicts.append(r.cls)
        if r.cls == GUARDED:
            assert r.identified is True and not r.distinguishable
            assert jammed == {True}  # every sampled two-contact realization is jammed
            e = (Q(ef), Q(ef), Q(et))
            for state, ws in forces.items():
                for w in ws:
                    assert any(abs(w[i] - jam_force[i]) > 2 * e[i] for i in range(3)), \
                        (ef, et, state, w, jam_force)
    # a better sensor never makes it less certain
    first = next((k for k, x in enumerate(verdicts) if x != GUARDED), len(verdicts))
    assert all(x != GUARDED for x in verdicts[first:]), verdicts
    return verdicts


def test_a_jam_identified_by_the_sensed_force_is_guarded_and_no_realization_contradicts_it():
    base = load_task(JAM)
    c, v = discretize_path(base)[-1]
    verdicts = _check(base, c, v)
    assert verdicts[:4] == [GUARDED] * 4 and verdicts[4:] == [AMBIGUOUS] * 3, verdicts


@pytest.mark.parametrize("mu, v", [
    ("0.4", ("0", "-0.05", "0.0004")), ("0.8", ("0", "-0.05", "0.0004")),
    ("0.5", ("0", "-0.05", "0.0002")), ("0.5", ("0.002", "-0.05", "0.0004")),
    ("0.35", ("0", "-0.04", "0.0006")), ("0.2", ("0", "-0.05", "0.0004"))])
def test_other_frictions_and_commands(mu, v):
    base = load_task(JAM)
    base = dataclasses.replace(base, control=dataclasses.replace(
        base.control, mu_lo=Q(mu), mu_hi=Q(mu)))
    c, _ = discretize_path(base)[-1]
    _check(base, c, tuple(Q(x) for x in v))


def test_lone_reactions_enclose_the_sampled_ones():
    base = load_task(JAM)
    c, v = discretize_path(base)[-1]
    want = {}
    for state, x, y, t in _realizations(c):
        if state != "both":
            want.setdefault(SIDE if state == "side" else CORNER, []).append(
                _reaction(base, _contacts(x, y, t, state == "side", state == "corner"), v)[1])
    for cls in (ExactIntervals, CertifiedFloats):
        td = scene_data(base, cls)
        ch = Samples(cls, [(c, v)], 0)
        (idf,) = identify_block(td, ch, certified=cls is CertifiedFloats)
        items = [Item(0, *it) for _, it in idf.pairs]
        got = {td.contact_of(it).describe(): f for it, f in zip(items, lone_reactions(td, ch, items))}
        for name, ws in want.items():
            assert got[name] is not None, name
            for w in ws:
                assert all(got[name][i][0] <= w[i] <= got[name][i][1] for i in range(3)), (name, w)


class _Region:
    def __init__(self, label):
        self.label = label


class _Result:
    def __init__(self, contact, label):
        self.contact, self.region, self.corrective = contact, _Region(label), None


class _Contact:
    def __init__(self, name):
        self.name = name

    def describe(self):
        return self.name


@dataclasses.dataclass
class _Joint:
    contacts: tuple
    occurs: bool = True
    modes: tuple = ("stick", "stick")
    velocity: tuple = (0, 0, 0)
    velocity_bounds: tuple = None
    jammed: bool = True

    @property
    def certain(self):
        return self.occurs and self.modes is not None


@pytest.mark.parametrize("e", [0, fmpq(1, 10 ** 9)])
def test_a_contact_sticking_alone_is_never_told_from_a_jam(e):
    a, b = _Contact("a"), _Contact("b")
    v = (fmpq(0), fmpq(-1, 20), fmpq(1, 2500))
    B = (1, 1, 4000)
    stick = tuple((-B[i] * v[i], -B[i] * v[i]) for i in range(3))
    zero = ((fmpq(0), fmpq(0)),) * 3
    # a sticks alone (region 5, reaction −B v_c), b breaks alone; together they jam
    ok, why = states_identified([_Result(a, 5), _Result(b, 0)], {a: stick, b: zero},
                                [_Joint((a, b))], v, 1, 4000, e, e)
    assert ok is False and "a alone" in why
    # with a sliding alone far from −B v_c, the jam is identified (and not at a huge e)
    far = ((fmpq(1), fmpq(2)), (fmpq(1), fmpq(2)), (fmpq(0), fmpq(1)))
    assert states_identified([_Result(a, 2), _Result(b, 0)], {a: far, b: zero},
                             [_Joint((a, b))], v, 1, 4000, e, e)[0] is True
    assert states_identified([_Result(a, 2), _Result(b, 0)], {a: far, b: zero},
                             [_Joint((a, b))], v, 1, 4000, 10, 10)[0] is False
