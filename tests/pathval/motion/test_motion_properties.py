"""Motion regions and error-corrective answers under exact rigid motions and the mirror.

The mirror x -> -x reverses orientation: sliding senses and rotation senses swap, so the
labels map 1<->3, 2<->4, 5<->6 (0 and -1 stay). Quarter turns and translations change
nothing. The feature indices are mapped with pathval.task.transform's maps. A sign slip in the
sliding sense, the torque sign or the frame handling makes these fail."""

import random
from fractions import Fraction as F

import pytest

from pathval import error_corrective, identify_contacts, motion_region
from pathval.contacts.enclosures import BasicContact
from pathval.task.loader import parse_task
from pathval.task.transform import transform_task

MIRROR = {-1: -1, 0: 0, 1: 3, 3: 1, 2: 4, 4: 2, 5: 6, 6: 5}

TASK = {
    "object": {"vertices": [[0, -6], [4, 0], [1, 5], [-3, 1]], "tolerance": "0.01"},
    "obstacle": [{"name": "slope", "vertices": [[-20, -30], [20, -30], [20, -5], [-20, -15]],
                  "tolerance": "0.01"}],
    "uncertainty": {"gripper": {"x": "0.05", "y": "0.05", "theta": "0.001"}},
    "control": {"damping": {"b": "1", "b_theta": "30"}, "friction": ["0.1", "0.15"]},
    "path": {"configurations": [[0, 0, 0]], "step": "1"},
}


def map_contact(tr, k):
    if k.kind == "vertex-edge":
        return BasicContact(k.kind, tr.object_vertex_map[k.object_feature], k.obstacle,
                            tr.obstacle_edge_map[k.obstacle][k.obstacle_feature])
    return BasicContact(k.kind, tr.object_edge_map[k.object_feature], k.obstacle,
                        tr.obstacle_vertex_map[k.obstacle][k.obstacle_feature])


def cases(t, rng, n):
    out = []
    while len(out) < n:
        c = (F(rng.randint(-300, 300), 100), F(rng.randint(-420, -370), 100), F(0))
        s = identify_contacts(t, c).contacts
        if s:
            v = (F(rng.randint(-10, 10), 20), F(rng.randint(-10, 2), 20), F(rng.randint(-5, 5), 200))
            out.append((c, s[0], v))
    return out


@pytest.mark.parametrize("turns,shift,mirror", [(0, (0, 0), True), (1, (2, -3), False),
                                                (2, ("1/2", 0), True), (3, (0, 7), False)])
def test_regions_follow_the_motion(turns, shift, mirror):
    t = parse_task(TASK)
    tr = transform_task(t, quarter_turns=turns, translation=shift, mirror=mirror)
    rng = random.Random(turns * 10 + mirror)
    labels = []
    for c, k, v in cases(t, rng, 12):
        m = motion_region(t, c, k, v).label
        m2 = motion_region(tr.task, tuple(tr.map_configuration(c)), map_contact(tr, k),
                           tr.map_velocity(v)).label
        assert m2 == (MIRROR[m] if mirror else m), (c, k, v)
        labels.append(m)
        if m > 0:
            e = error_corrective(t, c, k, v).value
            e2 = error_corrective(tr.task, tuple(tr.map_configuration(c)), map_contact(tr, k),
                                  tr.map_velocity(v)).value
            assert e == e2
    assert any(x > 0 for x in labels)  # the sample exercises certain labels
