"""Contact Identification Tool: golden cases, properties, soundness by sampling.

Golden cases are worked out by hand in the comments. Properties: compatibility only grows
with the uncertainty; exact rigid motions (quarter turns, translations) and the mirror map
S onto S through the feature maps. Soundness: contacts found by exact sampled
realizations are always in S.
"""

import random
from fractions import Fraction as F

import pytest

from exactgeo import Q
from pathval import identify_contacts
from pathval.contacts.enclosures import BasicContact
from pathval.contacts.identification import COLLIDING, FREE_OF_COLLISION
from pathval.task.loader import parse_task
from pathval.task.transform import transform_task


def task_dict(obj, obstacles, *, tol="0", grip=None, fr="0.3"):
    d = {
        "object": {"vertices": obj, "tolerance": tol},
        "obstacle": obstacles,
        "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": fr},
        "path": {"configurations": [[0, 0, 0]], "step": "1"},
    }
    if grip:
        d["uncertainty"] = {"gripper": grip}
    return d


SQUARE = [[-5, 0], [5, 0], [5, 10], [-5, 10]]
FLOOR = {"name": "floor", "vertices": [[-50, -10], [50, -10], [50, 0], [-50, 0]]}
WALL = {"name": "wall", "vertices": [[-60, -10], [-5, -10], [-5, 60], [-60, 60]]}
PEG = [[-5, 0], [5, 0], [5, 40], [-5, 40]]
LEFT = {"name": "left", "vertices": [[-50, -20], [-5.2, -20], [-5.2, 0], [-50, 0]]}
RIGHT = {"name": "right", "vertices": [[5.2, -20], [50, -20], [50, 0], [5.2, 0]]}


def VE(i, ob, j):
    return BasicContact("vertex-edge", i, ob, j)


def EV(i, ob, j):
    return BasicContact("edge-vertex", i, ob, j)


def test_block_resting_on_floor():
    # Both bottom vertices lie on the floor's top edge (edge 2, from (50,0) to (-50,0)).
    t = parse_task(task_dict(SQUARE, [FLOOR]))
    r = identify_contacts(t, (0, 0, 0))
    assert set(r.contacts) == {VE(0, "floor", 2), VE(1, "floor", 2)}
    assert r.distinguishable is False  # two contacts may act together
    assert r.collision == FREE_OF_COLLISION


def test_block_above_floor_is_free_and_inside_is_colliding():
    t = parse_task(task_dict(SQUARE, [FLOOR]))
    up = identify_contacts(t, (0, 1, 0))
    assert up.contacts == () and up.collision == FREE_OF_COLLISION and up.distinguishable
    down = identify_contacts(t, (0, -5, 0))  # half sunk into the floor, no uncertainty
    assert down.contacts == () and down.collision == COLLIDING


def test_block_on_floor_with_uncertainty_above_the_floor():
    # 0.3 above the floor with 0.5 gripper uncertainty in y: contact possible.
    t = parse_task(task_dict(SQUARE, [FLOOR], grip={"x": "0.1", "y": "0.5", "theta": "0"}))
    r = identify_contacts(t, (0, Q("0.3"), 0))
    assert set(r.contacts) == {VE(0, "floor", 2), VE(1, "floor", 2)}
    far = identify_contacts(t, (0, Q("0.6"), 0))
    assert far.contacts == ()


def test_single_tilted_vertex_is_distinguishable():
    # A square rotated slightly so only its lowest vertex can touch.
    t = parse_task(task_dict(SQUARE, [FLOOR], grip={"x": "0", "y": "0.001", "theta": "0"}))
    # at theta = 0.1 the lowest vertex is vertex 0 (-5, 0) rotated: y = -5 sin(0.1) < 0.
    import math

    y = Q(5 * math.sin(0.1))  # float value of the height that puts vertex 0 near the floor
    r = identify_contacts(t, (0, y, Q("0.1")))
    assert set(r.contacts) == {VE(0, "floor", 2)}
    assert r.distinguishable is True


def test_peg_corner_on_hole_corner():
    # The peg shifted right by 0.2 puts its vertex 1 exactly on the right block's corner
    # (5.2, 0): the vertex-vertex contact is seen as four applicable basic contacts.
    t = parse_task(task_dict(PEG, [LEFT, RIGHT]))
    r = identify_contacts(t, (Q(5.2) - 5, 0, 0))  # 5.2 is a float in the task: exact binary value
    assert set(r.contacts) == {VE(1, "right", 2), VE(1, "right", 3), EV(0, "right", 3),
                               EV(1, "right", 3)}


def test_peg_centred_at_mouth_has_no_contact_without_uncertainty():
    t = parse_task(task_dict(PEG, [LEFT, RIGHT]))
    assert identify_contacts(t, (0, 0, 0)).contacts == ()
    assert identify_contacts(t, (0, -5, 0)).contacts == ()  # inside the hole, 0.2 clearance


def test_part_in_corner():
    # The square in the corner between the floor and the wall (wall face at x = -5).
    t = parse_task(task_dict(SQUARE, [FLOOR, WALL]))
    r = identify_contacts(t, (0, 0, 0))
    got = set(r.contacts)
    assert {VE(0, "floor", 2), VE(1, "floor", 2), VE(0, "wall", 1), VE(3, "wall", 1)} <= got
    assert r.collision != COLLIDING


def _near_contact_configs(rng, n):
    out = []
    for _ in range(n):
        out.append((F(rng.randint(-40, 40), 100), F(rng.randint(-30, 60), 100),
                    F(rng.randint(-10, 10), 1000)))
    return out


def test_compatibility_grows_with_uncertainty():
    """S at uncertainty u is a subset of S at 2u (and at 0 a subset of S at u)."""
    base = task_dict(PEG, [dict(LEFT, tolerance="0.02", placement={"x": "0.05", "y": "0.05", "theta": "0.001"}),
                           dict(RIGHT, tolerance="0.02")],
                     tol="0.02", grip={"x": "0.05", "y": "0.05", "theta": "0.002"})
    t1 = parse_task(base)
    t0 = t1.with_uncertainty_scaled(0)
    t2 = t1.with_uncertainty_scaled(2)
    rng = random.Random(3)
    grew = 0
    for c in _near_contact_configs(rng, 25):
        s0 = set(identify_contacts(t0, c).contacts)
        s1 = set(identify_contacts(t1, c).contacts)
        s2 = set(identify_contacts(t2, c).contacts)
        assert s0 <= s1 <= s2, c
        grew += len(s2) > len(s0)
    assert grew > 0  # the sample really exercises the property


@pytest.mark.parametrize("turns,shift,mirror", [(1, (3, -7), False), (2, (0, 0), False),
                                                (3, ("1/3", 2), False), (0, (0, 0), True),
                                                (1, (5, 5), True)])
def test_rigid_motions_and_mirror_map_S_onto_S(turns, shift, mirror):
    base = task_dict(PEG, [dict(LEFT, tolerance="0.02"), dict(RIGHT, tolerance="0.02")],
                     tol="0.02", grip={"x": "0.05", "y": "0.08", "theta": "0.002"})
    t = parse_task(base)
    tr = transform_task(t, quarter_turns=turns, translation=shift, mirror=mirror)
    rng = random.Random(7)
    nonempty = 0
    for c in _near_contact_configs(rng, 20):
        s = identify_contacts(t, c)
        s2 = identify_contacts(tr.task, tuple(tr.map_configuration(c)))
        mapped = set()
        for k in s.contacts:
            if k.kind == "vertex-edge":
                mapped.add(VE(tr.object_vertex_map[k.object_feature], k.obstacle,
                              tr.obstacle_edge_map[k.obstacle][k.obstacle_feature]))
            else:
                mapped.add(EV(tr.object_edge_map[k.object_feature], k.obstacle,
                              tr.obstacle_vertex_map[k.obstacle][k.obstacle_feature]))
        assert mapped == set(s2.contacts), c
        assert s.distinguishable == s2.distinguishable and s.collision == s2.collision
        nonempty += bool(s.contacts)
    assert nonempty > 0


def _rot(t):
    t = F(t)
    return ((1 - t * t) / (1 + t * t), 2 * t / (1 + t * t))


def test_sampled_contacts_are_in_S():
    """Soundness by sampling: choose a realization of the uncertainty exactly (θ = 0,
    rational rotations), move the object so that a chosen vertex lies exactly on a chosen
    realized obstacle edge (inside the edge), and check that at the *measured*
    configuration of that realization the contact is in S. Missing it would be unsound."""
    rng = random.Random(11)
    base = task_dict(SQUARE, [dict(FLOOR, tolerance="0.03",
                                   placement={"x": "0.05", "y": "0.05", "theta": "0.004"})],
                     tol="0.03", grip={"x": "0.1", "y": "0.1", "theta": "0.004"})
    t = parse_task(base)
    ob = t.obstacles[0]
    hits = 0
    for _ in range(40):
        # realization: object rotation, translation error, vertex errors, placement
        rc = _rot(F(rng.randint(-100, 100), 100) * F(1, 500))  # |angle| <= 0.004
        dt = (F(rng.randint(-100, 100), 1000), F(rng.randint(-100, 100), 1000))
        e = [(F(rng.randint(-70, 70), 10000 * 1), F(rng.randint(-70, 70), 10000)) for _ in range(4)]
        eo = [(F(rng.randint(-20, 20), 1000), F(rng.randint(-20, 20), 1000)) for _ in range(4)]
        phi = _rot(F(rng.randint(-100, 100), 100) * F(1, 500))
        s = (F(rng.randint(-50, 50), 1000), F(rng.randint(-50, 50), 1000))
        # realized floor top edge (edge 2 from v2 to v3), rotated about the origin (0, 0)
        def place(p, err):
            q = (F(str(p[0])) + err[0], F(str(p[1])) + err[1])
            return (phi[0] * q[0] - phi[1] * q[1] + s[0], phi[1] * q[0] + phi[0] * q[1] + s[1])
        A = place(ob.vertices[2], eo[2])
        B = place(ob.vertices[3], eo[3])
        i = rng.choice([0, 1])
        Pb = (F(str(t.object.vertices[i][0])) + e[i][0], F(str(t.object.vertices[i][1])) + e[i][1])
        # actual vertex = pos + R(rc) Pb must equal A + lam (B - A), lam in (0.3, 0.7)
        lam = F(rng.randint(30, 70), 100)
        target = (A[0] + lam * (B[0] - A[0]), A[1] + lam * (B[1] - A[1]))
        rP = (rc[0] * Pb[0] - rc[1] * Pb[1], rc[1] * Pb[0] + rc[0] * Pb[1])
        pos = (target[0] - rP[0], target[1] - rP[1])
        # measured configuration: pos minus the translation error (θ_c = 0, the rotation
        # error stays in the realization)
        c = (pos[0] - dt[0], pos[1] - dt[1], F(0))
        r = identify_contacts(t, c)
        assert VE(i, "floor", 2) in r.contacts, (c, i)
        hits += 1
    assert hits == 40


def test_deep_overlap_is_colliding_even_when_another_pair_may_touch():
    """A bar lies across the gap of a U-shaped obstacle: its right end is 0.05 from the
    inner face of the right arm (a valid contact that may occur), but its left end is 5
    deep inside the left arm and cannot leave it in any realization. The status must be
    colliding; 'treated as contact' would call a penetrating configuration contact."""
    U = {"name": "U", "vertices": [[-20, -10], [20, -10], [20, 10], [10, 10], [10, 0],
                                   [-10, 0], [-10, 10], [-20, 10]]}
    bar = [[-15, 4], [9.95, 4], [9.95, 6], [-15, 6]]
    t = parse_task(task_dict(bar, [U], grip={"x": "0.1", "y": "0.1", "theta": "0"}))
    res = identify_contacts(t, (0, 0, 0))
    assert {VE(1, "U", 3), VE(2, "U", 3)} <= set(res.contacts)
    assert res.collision == COLLIDING, res.notes
    assert any("cannot" in n for n in res.notes)
