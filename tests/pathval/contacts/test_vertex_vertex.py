"""Vertex–vertex contacts (issue 11): a corner of the object resting on a corner of an
obstacle is a valid contact exactly when the two corners can be separated
(:func:`pathval.contacts.enclosures.vertex_vertex_code`; ``proofs/vertex_vertex.py``), in
exact and in certified (floats first) mode.

Before, such a touch was "may touch, not applicable", so the collision status was
"possible" even without uncertainty. What would make these fail: a corner on a corner
certified free although the interiors meet (unsound), or a valid one left "possible"
when nothing is uncertain (the exact case the rule is for); under uncertainty the
contact point is never certainly at the corner and the old answer stays.
"""

from __future__ import annotations

import pytest
import math
import random

from shapely.geometry import Polygon

from exactgeo import Q
from pathval import identify_contacts
from pathval.evaluation.evaluate import identify_samples
from pathval.task.loader import parse_task


def _task(obj, obs, grip=None):
    d = {"object": {"vertices": [[str(x), str(y)] for x, y in obj]},
         "obstacle": [{"name": "block", "vertices": [[str(x), str(y)] for x, y in obs]}],
         "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
         "path": {"configurations": [[0, 0, 0]], "step": "1"}}
    if grip:
        d["uncertainty"] = {"gripper": grip}
    return parse_task(d)


BLOCK = [(-4, -4), (4, -4), (4, 4), (-4, 4)]


def test_valid_corner_on_corner_is_a_contact():
    # the object's edge (4, -2) passes below the block's top edge line, beyond its end
    r = identify_contacts(_task([(0, 0), (4, -2), (2, 6)], BLOCK), (Q(4), Q(4), Q(0)))
    assert r.collision == "free"
    kinds = {(c.kind, c.object_feature, c.obstacle_feature) for c in r.contacts}
    assert ("vertex-edge", 0, 2) in kinds and ("vertex-edge", 0, 1) in kinds
    assert not r.distinguishable  # the two edge contacts of the corner act together


def test_corner_entering_the_block_is_not_free():
    r = identify_contacts(_task([(0, 0), (-2, -1), (3, 1)], BLOCK), (Q(4), Q(4), Q(0)))
    assert r.collision != "free"


def test_corner_on_corner_under_uncertainty_keeps_the_old_answer():
    r = identify_contacts(_task([(0, 0), (4, -2), (2, 6)], BLOCK,
                                grip={"x": "0.01", "y": "0.01", "theta": "0"}),
                          (Q(4), Q(4), Q(0)))
    assert r.collision == "possible"


def _convex(rng, n, radius):
    while True:
        angles = sorted(rng.sample(range(0, 360, 5), n))
        pts = [(round(radius * math.cos(math.radians(a))), round(radius * math.sin(math.radians(a))))
               for a in angles]
        if len(set(pts)) < n:
            continue
        ok = all((pts[(i + 1) % n][0] - pts[i][0]) * (pts[(i + 2) % n][1] - pts[(i + 1) % n][1])
                 - (pts[(i + 1) % n][1] - pts[i][1]) * (pts[(i + 2) % n][0] - pts[(i + 1) % n][0]) > 0
                 for i in range(n))
        if ok:
            return pts


@pytest.mark.slow
def test_generated_corners_on_corners_match_exact_overlap():
    """Random convex integer polygons, a vertex of the object put on a vertex of the
    obstacle, no uncertainty: "free" exactly when the interiors do not meet (shapely's
    DE-9IM on integer coordinates as the oracle), and never "free" when they do."""
    rng = random.Random(7)
    free = blocked = 0
    for _ in range(40):
        obj, obs = _convex(rng, rng.randint(3, 5), 6), _convex(rng, rng.randint(3, 5), 8)
        i, j = rng.randrange(len(obj)), rng.randrange(len(obs))
        c = (obs[j][0] - obj[i][0], obs[j][1] - obj[i][1])
        placed = Polygon([(x + c[0], y + c[1]) for x, y in obj])
        meet = placed.relate_pattern(Polygon(obs), "T********")
        task = _task(obj, obs)
        r = identify_contacts(task, (Q(c[0]), Q(c[1]), Q(0)))
        # the certified mode (floats first) gives the exact answer: a corner on a corner
        # is handed to the exact arithmetic
        (f,) = identify_samples(task, [((Q(c[0]), Q(c[1]), Q(0)), (0, -1, 0))])
        assert (f.collision, f.contacts) == (r.collision, r.contacts)
        if meet:
            assert r.collision != "free", (obj, obs, i, j)
            blocked += 1
        else:
            assert r.collision == "free", (obj, obs, i, j, r.notes)
            assert r.contacts
            free += 1
    assert free > 5 and blocked > 5, (free, blocked)
