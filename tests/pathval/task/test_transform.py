"""Tests of pathval.task.transform: exact rigid motions and mirrors of a whole task.

The oracle builds the world motion independently, as an integer matrix
``[[c, -s], [s, c]] @ diag(-1 if mirror, 1)`` with ``(c, s)`` the exact cosine and sine of
``k`` quarter turns, in plain Fractions. Each test says what would make it fail.
"""

from __future__ import annotations

from fractions import Fraction as F
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactgeo import Q, cos_interval, sin_interval
from pathval.task.model import PathSpec, Pose
from pathval.task.loader import load_task, parse_task, task_to_dict
from pathval.task.transform import TaskTransform, transform_task

DATA = Path(__file__).resolve().parents[1] / "data"
TASKS = {name: load_task(DATA / f"{name}.toml") for name in ("peg_in_hole", "l_shape")}

COS = [1, 0, -1, 0]
SIN = [0, 1, 0, -1]


def fr(q) -> F:
    return F(int(q.p), int(q.q))


def frp(p):
    return tuple(fr(c) for c in p)


class Oracle:
    """g(p) = T + A p with A = R_k diag(m, 1), written with integer matrices."""

    def __init__(self, k, t, mirror):
        c, s = COS[k % 4], SIN[k % 4]
        m = -1 if mirror else 1
        self.A = ((c * m, -s), (s * m, c))
        self.T = (F(t[0]), F(t[1]))
        self.det = m

    def lin(self, v):
        (a, b), (c, d) = self.A
        return (a * v[0] + b * v[1], c * v[0] + d * v[1])

    def point(self, p):
        x, y = self.lin(p)
        return (x + self.T[0], y + self.T[1])


def rot(c, s, v):
    """R v for a 'rotation' with entries (c, s); exact for any rationals c, s."""
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def area2(pts):
    n = len(pts)
    return sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n))


rationals = st.fractions(min_value=-50, max_value=50, max_denominator=12)
params = st.tuples(
    st.sampled_from(sorted(TASKS)),
    st.integers(-5, 9),
    st.tuples(rationals, rationals),
    st.booleans(),
)


def with_configurations(task, cfgs):
    return task.replace(path=PathSpec(tuple(Pose(*c) for c in cfgs), task.path.step))


configs = st.lists(
    st.tuples(rationals, rationals, st.fractions(min_value=-3, max_value=3, max_denominator=20)),
    min_size=1,
    max_size=4,
)


@given(params)
def test_inverse_gives_back_the_task_and_result_is_valid(p):
    """Fails if transform-then-inverse is not exactly the original task, if the new task
    does not pass the loader's full validation (CCW, simple, ...), or if a non-identity
    transform leaves the task unchanged."""
    name, k, t, mirror = p
    task = TASKS[name]
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    assert parse_task(task_to_dict(tr.task)) == tr.task
    assert tr.inverse().task == task
    if k % 4 or t != (0, 0) or mirror:
        assert tr.task != task


@pytest.mark.slow
@given(params, configs)
def test_world_vertices_map_exactly_at_theta_zero(p, cfgs):
    """At theta = 0, world positions are rational: fails unless g(world vertex i at q) equals
    the new task's world vertex object_vertex_map[i] at map_configuration(q), exactly."""
    name, k, t, mirror = p
    task = with_configurations(TASKS[name], [(x, y, 0) for x, y, _ in cfgs])
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    g = Oracle(k, t, mirror)
    for q, q2 in zip(task.path.configurations, tr.task.path.configurations):
        assert q2 == tr.map_configuration(q)
        assert fr(q2.theta) == 0
        for i, b in enumerate(task.object.vertices):
            world = add(frp((q.x, q.y)), frp(b))
            b2 = tr.task.object.vertices[tr.object_vertex_map[i]]
            assert g.point(world) == add(frp((q2.x, q2.y)), frp(b2))


@pytest.mark.slow  # 2-5 s in the quick selection
@given(params, configs, st.tuples(rationals, rationals))
def test_world_vertices_map_exactly_as_polynomials(p, cfgs, cs):
    """The identity g(t + R(theta) b) = t' + R(s theta) b' is linear in (cos, sin), so it
    must hold for arbitrary rationals (c, s) in place of (cos theta, sin theta): fails if
    the angle sign, body map or configuration map is wrong."""
    name, k, t, mirror = p
    task = with_configurations(TASKS[name], cfgs)
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    g = Oracle(k, t, mirror)
    c, s = cs
    sgn = -1 if mirror else 1
    for q, q2 in zip(task.path.configurations, tr.task.path.configurations):
        assert fr(q2.theta) == sgn * fr(q.theta)
        for i, b in enumerate(task.object.vertices):
            lhs = g.point(add(frp((q.x, q.y)), rot(c, s, frp(b))))
            b2 = tr.task.object.vertices[tr.object_vertex_map[i]]
            rhs = add(frp((q2.x, q2.y)), rot(c, sgn * s, frp(b2)))
            assert lhs == rhs


def world_interval(q, b):
    """Certified enclosure of t + R(theta) b, with exactgeo's sin/cos enclosures."""
    ci, si = cos_interval(q.theta), sin_interval(q.theta)
    return (ci * b[0] - si * b[1] + q.x, si * b[0] + ci * b[1] + q.y)


@pytest.mark.slow
@given(params, configs)
def test_world_vertices_with_certified_trig(p, cfgs):
    """With certified sin/cos at theta != 0: the image under g of the enclosure of each old
    world vertex and the enclosure of the new one contain the same real point, so they must
    overlap; both are narrow (< 1e-15), so a wrong map would make them disjoint."""
    name, k, t, mirror = p
    task = with_configurations(TASKS[name], cfgs)
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    (a, b), (c, d) = Oracle(k, t, mirror).A
    T = tr.translation
    tol = Q("1e-15")
    for q, q2 in zip(task.path.configurations, tr.task.path.configurations):
        for i, bv in enumerate(task.object.vertices):
            wx, wy = world_interval(q, bv)
            gx = wx * a + wy * b + T[0]  # interval image (A has entries 0, +-1: exact)
            gy = wx * c + wy * d + T[1]
            nx, ny = world_interval(q2, tr.task.object.vertices[tr.object_vertex_map[i]])
            for old, new in ((gx, nx), (gy, ny)):
                assert old.overlaps(new), (old, new)
                assert old.width < tol and new.width < tol


@given(params)
def test_mirror_keeps_ccw_and_obstacles_map_exactly(p):
    """Fails if a polygon loses CCW orientation or its area, or if a new obstacle vertex is
    not g(old vertex) at the mapped index, or a body vertex not A b."""
    name, k, t, mirror = p
    task = TASKS[name]
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    g = Oracle(k, t, mirror)
    old_body = [frp(v) for v in task.object.vertices]
    new_body = [frp(v) for v in tr.task.object.vertices]
    assert area2(new_body) == area2(old_body) > 0
    for i, v in enumerate(old_body):
        assert new_body[tr.object_vertex_map[i]] == g.lin(v)
    for ob, ob2 in zip(task.obstacles, tr.task.obstacles):
        assert ob.name == ob2.name
        old, new = [frp(v) for v in ob.vertices], [frp(v) for v in ob2.vertices]
        assert area2(new) == area2(old) > 0
        vm = tr.obstacle_vertex_map[ob.name]
        for i, v in enumerate(old):
            assert new[vm[i]] == g.point(v)
        assert frp(ob2.origin) == g.point(frp(ob.origin))


@given(params)
def test_index_maps_are_bijections_preserving_edges(p):
    """Fails if a vertex or edge map is not a bijection of 0..n-1, or if old edge (j, j+1)
    is not sent to the new edge whose endpoints are the mapped vertices."""
    name, k, t, mirror = p
    task = TASKS[name]
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    cases = [(len(task.object.vertices), tr.object_vertex_map, tr.object_edge_map)]
    cases += [(len(o.vertices), tr.obstacle_vertex_map[o.name], tr.obstacle_edge_map[o.name]) for o in task.obstacles]
    for n, vm, em in cases:
        assert sorted(vm) == sorted(vm.values()) == list(range(n))
        assert sorted(em) == sorted(em.values()) == list(range(n))
        for j in range(n):
            e = em[j]
            assert {e, (e + 1) % n} == {vm[j], vm[(j + 1) % n]}
        if mirror:
            assert all(vm[i] == n - 1 - i for i in range(n))
        else:
            assert all(vm[i] == i and em[i] == i for i in range(n))


@pytest.mark.slow
@given(params, st.tuples(rationals, rationals), st.tuples(rationals, rationals), st.sampled_from([-1, 1]),
       st.sampled_from([-1, 1]))
def test_uncertainty_realisations_map_into_the_new_boxes(p, cs1, cs2, sx, sy):
    """(c)/(d): a body-frame error (d, dtheta) at a corner of the old box, composed with the
    configuration, must equal (under g) the new configuration composed with (A d, s dtheta)
    -- checked as a polynomial identity in (cos, sin) -- and (A d) must lie in the new box.
    (b): the same for the placement error about the origin. Fails if x/y are not swapped
    for odd k or the origin is not mapped."""
    name, k, t, mirror = p
    task = TASKS[name]
    tr = transform_task(task, quarter_turns=k, translation=t, mirror=mirror)
    g = Oracle(k, t, mirror)
    sg = -1 if mirror else 1
    (c1, s1), (c2, s2) = cs1, cs2
    q = task.path.configurations[-1]
    q2 = tr.map_configuration(q)
    for src in ("gripper", "object_in_gripper"):
        old_box = getattr(task.uncertainty, src)
        new_box = getattr(tr.task.uncertainty, src)
        assert fr(new_box.theta) == fr(old_box.theta)
        d = (sx * fr(old_box.x), sy * fr(old_box.y))
        d2 = g.lin(d)
        assert abs(d2[0]) <= fr(new_box.x) and abs(d2[1]) <= fr(new_box.y)
        for i, b in enumerate(task.object.vertices):
            # actual world point: t + R(theta) (d + R(dtheta) b), with (c1,s1) ~ theta, (c2,s2) ~ dtheta
            old = add(frp((q.x, q.y)), rot(c1, s1, add(d, rot(c2, s2, frp(b)))))
            b2 = frp(tr.task.object.vertices[tr.object_vertex_map[i]])
            new = add(frp((q2.x, q2.y)), rot(c1, sg * s1, add(d2, rot(c2, sg * s2, b2))))
            assert g.point(old) == new
    for ob, ob2 in zip(task.obstacles, tr.task.obstacles):
        assert fr(ob2.placement.theta) == fr(ob.placement.theta)
        d = (sx * fr(ob.placement.x), sy * fr(ob.placement.y))
        d2 = g.lin(d)
        assert abs(d2[0]) <= fr(ob2.placement.x) and abs(d2[1]) <= fr(ob2.placement.y)
        o, o2 = frp(ob.origin), frp(ob2.origin)
        vm = tr.obstacle_vertex_map[ob.name]
        for i, v in enumerate(ob.vertices):
            old = add(add(o, rot(c2, s2, sub(frp(v), o))), d)
            new = add(add(o2, rot(c2, sg * s2, sub(frp(ob2.vertices[vm[i]]), o2))), d2)
            assert g.point(old) == new
    # (a), (e), damping, friction and step are invariant
    assert tr.task.uncertainty.force_sensor == task.uncertainty.force_sensor
    assert tr.task.object.tolerance == task.object.tolerance
    assert (tr.task.control, tr.task.path.step) == (task.control, task.path.step)


@given(params, st.tuples(rationals, rationals, rationals), st.tuples(rationals, rationals))
def test_velocity_map(p, v, d):
    """Fails unless the velocity of a body point (v + omega J d) transforms consistently
    with map_velocity."""
    name, k, t, mirror = p
    tr = transform_task(TASKS[name], quarter_turns=k, translation=t, mirror=mirror)
    g = Oracle(k, t, mirror)
    vx, vy, om = v
    point_vel = (vx - om * d[1], vy + om * d[0])
    vx2, vy2, om2 = (fr(c) for c in tr.map_velocity(v))
    d2 = g.lin(d)
    assert g.lin(point_vel) == (vx2 - om2 * d2[1], vy2 + om2 * d2[0])


def test_known_quarter_turn_and_mirror():
    """Hand-checked values: a quarter turn sends (1, 0) to (0, 1); the mirror sends
    (x, y, theta) to (-x, y, -theta) and numbers edge j of an n-gon as n-2-j."""
    task = TASKS["l_shape"]
    tr = transform_task(task, quarter_turns=1)
    assert tr.map_point((1, 0)) == (0, 1)
    assert tr.map_configuration(Pose(2, 3, "1/7")) == Pose(-3, 2, "1/7")
    # the gripper box (x=0.1, y=0.25) becomes (0.25, 0.1)
    assert (tr.task.uncertainty.gripper.x, tr.task.uncertainty.gripper.y) == (Q("0.25"), Q("0.1"))
    m = transform_task(task, mirror=True)
    assert m.map_configuration(Pose(2, 3, "1/7")) == Pose(-2, 3, "-1/7")
    n = len(task.object.vertices)
    assert m.object_edge_map == {j: (n - 2 - j) % n for j in range(n)}
    assert m.task.object.vertices[0] == (-task.object.vertices[-1][0], task.object.vertices[-1][1])
    assert m.task.uncertainty == task.uncertainty
    with pytest.raises(TypeError):
        transform_task(task, quarter_turns=1.0)
    assert isinstance(tr, TaskTransform)
