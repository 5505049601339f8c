"""Force domains and force-based identification.

Soundness: reactions of sampled exact realizations (a friction-cone wrench at the realized
contact, plus a sensor error within its bounds) are always compatible. Usefulness: a
measured wrench far outside the friction cone excludes the contact."""

import random
from fractions import Fraction as F

from exactgeo import Q
from pathval import identify_contacts
from pathval.contacts.enclosures import BasicContact
from pathval.contacts.forces import force_compatible, force_domain
from pathval.task.loader import parse_task

TASK = {
    "object": {"vertices": [[-5, 0], [5, 0], [5, 10], [-5, 10]], "tolerance": "0.01"},
    "obstacle": [{"name": "floor", "vertices": [[-50, -10], [50, -10], [50, 0], [-50, 0]]}],
    "uncertainty": {"gripper": {"x": "0.1", "y": "0.1", "theta": "0.002"},
                    "force_sensor": {"force": "0.2", "torque": "1"}},
    "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
    "path": {"configurations": [[0, 0, 0]], "step": "1"},
}
C0 = BasicContact("vertex-edge", 0, "floor", 2)


def test_sampled_reactions_are_compatible():
    t = parse_task(TASK)
    r = identify_contacts(t, (0, 0, 0))
    geom = r.geometry[C0]
    rng = random.Random(2)
    for _ in range(200):
        # realization with zero rotation: d = (-5, 0) + e, nu = (0, 1) (floor top edge)
        e = (F(rng.randint(-7, 7), 1000), F(rng.randint(-7, 7), 1000))
        d = (F(-5) + e[0], e[1])
        nu, tt = (F(0), F(1)), (F(1), F(0))
        N = (nu[0], nu[1], d[0] * nu[1] - d[1] * nu[0])
        T = (tt[0], tt[1], d[0] * tt[1] - d[1] * tt[0])
        s = F(rng.randint(-300, 300), 1000)  # |s| <= mu
        fn = F(rng.randint(1, 100), 10)
        w = tuple(fn * (N[i] + s * T[i]) for i in range(3))
        noise = (F(rng.randint(-20, 20), 100), F(rng.randint(-20, 20), 100), F(rng.randint(-100, 100), 100))
        meas = tuple(Q(w[i] + noise[i]) for i in range(3))
        assert force_compatible(t, geom, meas)


def test_sideways_force_excludes_the_floor_contacts():
    t = parse_task(TASK)
    assert C0 in identify_contacts(t, (0, 0, 0), measured_wrench=(0, 10, -50)).contacts
    r = identify_contacts(t, (0, 0, 0), measured_wrench=(10, 1, 0))  # mostly horizontal
    assert r.contacts == () and any("excluded by the sensed force" in n for n in r.notes)


def test_force_domain_is_a_pointed_cone_around_the_normal():
    t = parse_task(TASK)
    geom = identify_contacts(t, (0, 0, 0)).geometry[C0]
    cone = force_domain(t, geom)
    from exactgeo import Membership

    assert cone.contains((0, 1, -5)) is Membership.INSIDE  # pure normal force at (-5, 0)
    assert cone.contains((0, -1, 5)) is Membership.OUTSIDE  # pulling
