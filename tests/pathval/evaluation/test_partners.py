"""Contacts that cannot act alone (pathval.evaluation.partners.lone_impossible) against
sampled exact realizations.

The flush wall example: the peg's left corners (vertices 0 and 3) on the wall's edge 1.
For each contact the rule declares unable to act alone, realizations are drawn with exact
rationals (the object's pose error and the wall's placement translation within their
bounds, the vertex put exactly on the wall's line); the partner must then lie on the
wall's edge too. Near the wall's top end the upper corner can pass beyond it, so the lower
corner can touch alone: the rule must not declare it, and the oracle finds a realization
where it does touch alone (or the case tests nothing). Orientations other than 0, shape
tolerances and orientation errors are outside the rule: nothing is declared.

What makes it fail: a partner not checked against the edge's extent, a slack that misses
the placement error, the rule applied with a tolerance or an orientation error.
"""

import pytest
import random
from fractions import Fraction as F
from pathlib import Path

from pathval import load_task
from pathval.contacts.canonical import canonical_task
from pathval.contacts.features import BasicContact
from pathval.evaluation.partners import lone_impossible

WALL = Path(__file__).resolve().parents[3] / "examples" / "peg_along_wall.toml"
LOW = BasicContact("vertex-edge", 0, "wall", 1)
HIGH = BasicContact("vertex-edge", 3, "wall", 1)


def _task(**changes):
    task = canonical_task(load_task(WALL))
    return task.replace(**changes) if changes else task


def _alone(task, c, contact, partner, rng, n=400):
    """Realizations (exact) where ``contact`` touches and ``partner`` is off the edge."""
    q = lambda x: F(str(x))  # noqa: E731  (fmpq -> Fraction, exactly)
    X = q(task.uncertainty.gripper.x + task.uncertainty.object_in_gripper.x)
    Y = q(task.uncertainty.gripper.y + task.uncertainty.object_in_gripper.y)
    ob = task.obstacle("wall")
    (ax, ay), (bx, by) = [(q(x), q(y)) for x, y in ob.edge(1)]
    verts = [(q(x), q(y)) for x, y in task.object.vertices]
    plx, ply = q(ob.placement.x), q(ob.placement.y)
    found = []
    for _ in range(n):
        ty = F(rng.randint(-1000, 1000), 1000) * Y
        py = F(rng.randint(-1000, 1000), 1000) * ply
        px = F(rng.randint(-1000, 1000), 1000) * plx
        vi, vj = verts[contact.object_feature], verts[partner.object_feature]
        # the object's translation along x solved so that vertex i is on the wall's line
        tx = (F(ax) + px) - (F(c[0]) + F(vi[0]))
        if abs(tx) > X:
            continue
        yi = F(c[1]) + F(vi[1]) + ty
        if not (F(ay) + py <= yi <= F(by) + py):
            continue  # vertex i is not on the edge itself
        xj, yj = F(c[0]) + F(vj[0]) + tx, F(c[1]) + F(vj[1]) + ty
        on = xj == F(ax) + px and F(ay) + py <= yj <= F(by) + py
        if not on:
            found.append((tx, ty, px, py))
    return found


def test_flush_corners_cannot_touch_alone():
    task = _task()
    rng = random.Random(3)
    c = (0, F(20), 0)
    got = lone_impossible(task, [LOW, HIGH], c)
    assert got == {LOW, HIGH}
    assert not _alone(task, c, LOW, HIGH, rng) and not _alone(task, c, HIGH, LOW, rng)
    # on a piece: both ends checked
    assert lone_impossible(task, [LOW, HIGH], c, (F(-1, 20), F(30), 0)) == {LOW, HIGH}


def test_a_corner_whose_partner_can_pass_the_wall_end_may_touch_alone():
    task = _task()
    rng = random.Random(4)
    c = (0, F(5497, 100), 0)  # the upper corner at y = 59.97, 0.03 below the wall's top
    got = lone_impossible(task, [LOW, HIGH], c)
    assert LOW not in got and HIGH in got
    assert _alone(task, c, LOW, HIGH, rng)  # the oracle: the lower corner touches alone
    assert not _alone(task, c, HIGH, LOW, rng)
    # a piece that ends there: the end decides
    assert LOW not in lone_impossible(task, [LOW, HIGH], (0, F(20), 0), c)


def test_outside_the_rule_nothing_is_declared():
    task = _task()
    assert lone_impossible(task, [LOW, HIGH], (0, F(20), F(1, 1000))) == frozenset()
    tol = task.replace(object=task.object.__class__(task.object.vertices, F(1, 50)))
    assert lone_impossible(tol, [LOW, HIGH], (0, F(20), 0)) == frozenset()
    u = task.uncertainty
    rot = task.replace(uncertainty=u.__class__(u.gripper.__class__(u.gripper.x, u.gripper.y,
                                                                   F(1, 1000)),
                                               u.object_in_gripper))
    assert lone_impossible(rot, [LOW, HIGH], (0, F(20), 0)) == frozenset()
    assert lone_impossible(task, [LOW], (0, F(20), 0)) == frozenset()
    # a "partner" whose vertex is not on the wall's line (the peg's lower-right corner)
    off = BasicContact("vertex-edge", 1, "wall", 1)
    assert lone_impossible(task, [LOW, off], (0, F(20), 0)) == frozenset()


def test_the_wall_placement_error_counts_in_the_extent():
    """The upper corner 0.1 below the wall's top, with the object's 0.1 of translation
    error: on the edge for every realization when the wall is placed exactly, not when the
    wall may also be 0.02 lower (then the lower corner can touch alone)."""
    import dataclasses

    from pathval.task.model import PoseBound

    task = _task()
    c = (0, F(549, 10), 0)  # the upper corner at y = 59.9
    assert LOW in lone_impossible(task, [LOW, HIGH], c)
    assert not _alone(task, c, LOW, HIGH, random.Random(5))
    ob = task.obstacle("wall")
    placed = task.replace(obstacles=(dataclasses.replace(
        ob, placement=PoseBound(F(1, 50), F(1, 50), 0)),))
    assert LOW not in lone_impossible(placed, [LOW, HIGH], c)
    assert _alone(placed, c, LOW, HIGH, random.Random(5), n=4000)


def test_a_lone_motion_is_skipped_only_where_the_set_is_analysed():
    """paired_contacts keeps a contact only when a joint result containing it exists:
    without the set's analysis the lone motion is still asked for."""
    import types

    from pathval.evaluation.partners import paired_contacts

    task = _task()
    res = [types.SimpleNamespace(contact=LOW), types.SimpleNamespace(contact=HIGH)]
    c = (0, F(20), 0)
    assert paired_contacts(task, res, (), c) == frozenset()
    both = types.SimpleNamespace(contacts=(LOW, HIGH))
    assert paired_contacts(task, res, (both,), c) == {LOW, HIGH}


def _random_flush(rng):
    """A rectangle peg with one face flush on a face of an axis-aligned box obstacle, near
    or away from the face's ends, with random pose and placement errors."""
    from pathval.task.loader import parse_task

    w, h = rng.randint(4, 12), rng.randint(4, 12)
    side = rng.choice(["left", "right", "bottom", "top"])  # the obstacle's face touched
    e = F(rng.randint(1, 30), 100)
    pl = F(rng.randint(0, 5), 100)
    along = F(rng.randint(-2000, 2000), 100)  # position of the peg's centre along the face
    if side == "right":    # the face x = 20, the peg to its right
        c = (20 + F(w, 2), along)
    elif side == "left":
        c = (-20 - F(w, 2), along)
    elif side == "top":
        c = (along, 20 + F(h, 2))
    else:
        c = (along, -20 - F(h, 2))
    d = {"object": {"vertices": [[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]]},
         "obstacle": [{"name": "box", "vertices": [[-20, -20], [20, -20], [20, 20], [-20, 20]],
                       "placement": {"x": str(pl), "y": str(pl), "theta": "0"}}],
         "uncertainty": {"gripper": {"x": str(e), "y": str(e), "theta": "0"}},
         "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
         "path": {"configurations": [[str(c[0]), str(c[1]), 0]], "step": "1"}}
    return canonical_task(parse_task(d)), c, side


def _alone_general(task, c, ci, cj, rng, n=300):
    """Exact realizations where vertex ci touches its edge and cj is off it (any
    axis-aligned edge)."""
    q = lambda x: F(str(x))  # noqa: E731
    X = q(task.uncertainty.gripper.x + task.uncertainty.object_in_gripper.x)
    Y = q(task.uncertainty.gripper.y + task.uncertainty.object_in_gripper.y)
    ob = task.obstacle(ci.obstacle)
    (ax, ay), (bx, by) = [(q(x), q(y)) for x, y in ob.edge(ci.obstacle_feature)]
    P = q(ob.placement.x)
    vi = [q(x) for x in task.object.vertices[ci.object_feature]]
    vj = [q(x) for x in task.object.vertices[cj.object_feature]]
    found = 0
    for _ in range(n):
        p = (F(rng.randint(-1000, 1000), 1000) * P, F(rng.randint(-1000, 1000), 1000) * P)
        t = [F(rng.randint(-1000, 1000), 1000) * X, F(rng.randint(-1000, 1000), 1000) * Y]
        k = 0 if ax == bx else 1  # the normal axis of the edge
        line = (ax if k == 0 else ay) + p[k]
        t[k] = line - (F(c[k]) + vi[k])  # vertex i on the edge's line
        if abs(t[k]) > (X if k == 0 else Y):
            continue
        lo = min(ay, by) if k == 0 else min(ax, bx)
        hi = max(ay, by) if k == 0 else max(ax, bx)
        lo, hi = lo + p[1 - k], hi + p[1 - k]
        si = F(c[1 - k]) + vi[1 - k] + t[1 - k]
        sj = F(c[1 - k]) + vj[1 - k] + t[1 - k]
        on_line = F(c[k]) + vj[k] + t[k] == line
        if lo <= si <= hi and not (on_line and lo <= sj <= hi):
            found += 1
    return found


@pytest.mark.slow
def test_random_flush_faces_against_sampled_realizations():
    """Random flush faces on the four faces of a box, anywhere along them (also past their
    ends): every contact lone_impossible declares has no sampled realization where it
    touches alone; both declared and undeclared cases occur, and some undeclared ones do
    touch alone (the oracle can see it)."""
    rng = random.Random(11)
    declared = undeclared_alone = 0
    for _ in range(120):
        task, c, side = _random_flush(rng)
        q = lambda x: F(str(x))  # noqa: E731
        ob = task.obstacle("box")
        want = {"left": (0, -20), "right": (0, 20), "bottom": (1, -20), "top": (1, 20)}[side]
        edge = next(j for j in range(len(ob.vertices))
                    if all(q(p[want[0]]) == want[1] for p in ob.edge(j)))
        verts = [(q(x), q(y)) for x, y in task.object.vertices]
        k, line = want
        on = [i for i, v in enumerate(verts) if c[k] + v[k] == line]
        assert len(on) == 2
        cs = [BasicContact("vertex-edge", i, "box", edge) for i in on]
        got = lone_impossible(task, cs, (c[0], c[1], 0))
        for ci in cs:
            cj = cs[1] if ci is cs[0] else cs[0]
            alone = _alone_general(task, c, ci, cj, rng)
            if ci in got:
                declared += 1
                assert alone == 0, (side, c, ci)
            else:
                undeclared_alone += alone > 0
    assert declared >= 40 and undeclared_alone >= 10, (declared, undeclared_alone)


def test_the_flush_set_rule_needs_one_edge_kept_contacts_no_tolerance_no_rotation():
    """pathval.motion.constrained.rigid_vertex_edge_set, the structural rule behind D = 0
    for a set (proofs/constrained_corrective.py, claim 9): True for the flush corners on
    one edge, both kept; False for contacts on two edges (a peg on both walls: they engage
    one after the other and turn in between), a contact that breaks, a shape tolerance,
    an orientation error, or a single contact."""
    import dataclasses

    from pathval.motion.constrained import rigid_vertex_edge_set as rule

    task = _task()
    kept = ("slide-", "slide-")
    assert rule(task, [LOW, HIGH], kept)
    assert not rule(task, [LOW, BasicContact("vertex-edge", 3, "wall", 2)], kept)
    assert not rule(task, [LOW, HIGH], ("slide-", "break"))
    assert not rule(task, [LOW], ("slide-",))
    tol = task.replace(object=task.object.__class__(task.object.vertices, F(1, 50)))
    assert not rule(tol, [LOW, HIGH], kept)
    ob = task.obstacle("wall")
    turned = task.replace(obstacles=(dataclasses.replace(
        ob, placement=dataclasses.replace(ob.placement, theta=F(1, 1000))),))
    assert not rule(turned, [LOW, HIGH], kept)
