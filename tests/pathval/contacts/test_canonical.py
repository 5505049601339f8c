"""One physical contact however a polygon is drawn (issue 11): flat vertices and obstacles
of one part drawn as abutting plates (:mod:`pathval.contacts.canonical`).

What would make these fail: a verdict, a sample's class, S, d or the collision status
that changes when a collinear vertex is inserted into an edge of the object or of an
obstacle, or when an obstacle is drawn as two plates sharing an edge; a fusion of
obstacles that do not share an edge or have different uncertainty; a flat-vertex test
that accepts a corner.
"""

from __future__ import annotations

import dataclasses
import math
import random
from pathlib import Path

import pytest
from flint import fmpq

from pathval import load_task
from pathval.errors import TaskError
from pathval.contacts.canonical import (
    canonical_task,
    flat_vertices,
    fused_obstacles,
    glue,
    without_flat_vertices,
)
from pathval.evaluation.evaluate import identify_samples
from pathval.report.path_report import evaluate_path
from pathval.task.loader import parse_task, task_to_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
WEDGE = EXAMPLES / "guarded_wedge_on_floor.toml"


def _variant(task, *, obj=None, obstacles=None):
    d = task_to_dict(task)
    if obj is not None:
        d["object"]["vertices"] = [[str(x), str(y)] for x, y in obj]
    if obstacles is not None:
        base = d["obstacle"][0]
        d["obstacle"] = [dict(base, name=name, vertices=[[str(x), str(y)] for x, y in vs])
                         for name, vs in obstacles]
    return parse_task(d)


def _classes(report):
    return ([r.cls for r in report.configurations], [p.cls for p in report.segments],
            report.path_class, report.feasible)


@pytest.fixture(scope="module")
def wedge(example_task, example_report):
    """The wedge example and its report (the session's: tests/shared_reports.py)."""
    return example_task(WEDGE.name), example_report(WEDGE.name)


def _floor_split(task):
    return _variant(task, obstacles=[("floor", [(-30, -10), (30, -10), (30, 0), (-2, 0),
                                                (-30, 0)])])


def _floor_plates(task):
    return _variant(task, obstacles=[("floor", [(-30, -10), (-2, -10), (-2, 0), (-30, 0)]),
                                     ("floor-right", [(-2, -10), (30, -10), (30, 0), (-2, 0)])])


def _floor_three_plates(task):
    # listed out of order: the middle plate last, so the fusion needs two rounds
    return _variant(task, obstacles=[("floor", [(-30, -10), (-2, -10), (-2, 0), (-30, 0)]),
                                     ("floor-far", [(5, -10), (30, -10), (30, 0), (5, 0)]),
                                     ("floor-mid", [(-2, -10), (5, -10), (5, 0), (-2, 0)])])


def _tip_flat(task):
    # a flat vertex on the object's edge 0, 0.1 above the tip along the edge (the nominal
    # path presses it onto the floor: drawn as a corner it would be a second contact)
    return _variant(task, obj=[(-2, -5), (fmpq(-193, 100), fmpq(-49, 10)), (5, 5), (-5, 5)])


@pytest.mark.parametrize("make", [_floor_split, _floor_plates, _floor_three_plates, _tip_flat],
                         ids=["split-floor", "two-plates", "three-plates", "flat-vertex-at-tip"])
def test_wedge_drawn_differently_gets_the_wedges_classes(wedge, make):
    """Every sample's class, every piece's class, the path class and feasibility equal
    the wedge's (before the merge: GUARDED turned AMBIGUOUS, exit 0 -> 1)."""
    task, rep = wedge
    other = make(task)
    assert canonical_task(other) is not other  # the variant is drawn differently
    assert _classes(evaluate_path(other)) == _classes(rep)
    assert rep.path_class == "guarded"


def test_flat_vertex_test_is_exact():
    sq = [(0, 0), (2, 0), (2, 2), (0, 2)]
    assert flat_vertices(sq) == [False] * 4
    with_flat = [(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)]
    assert flat_vertices(with_flat) == [False, True, False, False, False]
    assert without_flat_vertices(with_flat) == tuple(sq)
    # a vertex off the line by 1e-30 is a corner, not flat
    off = [(0, 0), (1, fmpq(1, 10**30)), (2, 0), (2, 2), (0, 2)]
    assert not flat_vertices([(fmpq(x), fmpq(y)) for x, y in off])[1]


def test_fusion_needs_a_shared_edge_and_equal_uncertainty():
    task = load_task(WEDGE)
    plates = _floor_plates(task)
    (body,) = fused_obstacles(plates.obstacles)
    assert body.vertices == task.obstacles[0].vertices and body.name == "floor"
    # different placement: two parts, not fused
    a, b = plates.obstacles
    b2 = dataclasses.replace(b, placement=dataclasses.replace(b.placement, x=fmpq(1, 10)))
    assert len(fused_obstacles((a, b2))) == 2
    b3 = dataclasses.replace(b, tolerance=fmpq(1, 100))
    assert len(fused_obstacles((a, b3))) == 2
    # touching along a part of an edge only (not the same two vertices): not fused
    b4 = dataclasses.replace(b, vertices=tuple((x, y) for x, y in
                                               [(fmpq(-2), fmpq(-5)), (fmpq(30), fmpq(-5)),
                                                (fmpq(30), fmpq(0)), (fmpq(-2), fmpq(0))]))
    assert glue(a.vertices, b4.vertices) is None and len(fused_obstacles((a, b4))) == 2


def _convex_polygon(rng, n, radius):
    """A random convex polygon (CCW, rational vertices) of n vertices."""
    while True:
        angles = sorted(rng.sample(range(360), n))
        pts = []
        for a in angles:
            # rational points near the circle, rounded to 1/16
            pts.append((fmpq(round(radius * math.cos(math.radians(a)) * 16), 16),
                        fmpq(round(radius * math.sin(math.radians(a)) * 16), 16)))
        if len(set(pts)) == n and not any(flat_vertices(pts)):
            return pts


def _insert_flat(rng, pts, k):
    out = list(pts)
    for _ in range(k):
        i = rng.randrange(len(out))
        p, q = out[i], out[(i + 1) % len(out)]
        t = fmpq(rng.randint(1, 7), 8)
        out.insert(i + 1, (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


def test_generated_polygons_with_inserted_flat_vertices_identify_the_same():
    """Random convex object and obstacle, the object lowered onto the obstacle: with flat
    vertices inserted in both, S (as physical contacts: the canonical numbering equals
    the undrawn polygon's), d and the collision status are identical at every sample."""
    rng = random.Random(11)
    base = load_task(WEDGE)
    checked = cases = 0
    while cases < 6:
        obj = _convex_polygon(rng, rng.randint(3, 6), 4)
        obs = _convex_polygon(rng, rng.randint(3, 6), 6)
        low = min(y for _, y in obj)
        top = max(y for _, y in obs)
        t0 = _variant(base, obj=obj, obstacles=[("block", obs)])
        d = task_to_dict(t0)
        d["path"]["configurations"] = [["0", str(top - low + 1), "0"],
                                       ["0", str(top - low - fmpq(1, 2)), "0"]]
        d["path"]["step"] = "0.25"
        try:  # a drawn polygon the loader refuses (a corner too sharp for the tolerance)
            t0 = parse_task(d)
            t1 = _variant(t0, obj=_insert_flat(rng, obj, 2),
                          obstacles=[("block", _insert_flat(rng, obs, 3))])
        except TaskError:
            continue
        cases += 1
        assert canonical_task(t1).object.vertices == t0.object.vertices
        assert canonical_task(t1).obstacles[0].vertices == t0.obstacles[0].vertices
        samples = [((fmpq(x, 2), top - low + 1 - fmpq(k, 8), fmpq(r, 20)), (0, -1, 0))
                   for x in (-3, 0, 2) for r in (-1, 0) for k in range(13)]
        a = identify_samples(t0, samples)
        b = identify_samples(t1, samples)
        for x, y in zip(a, b):
            assert (x.contacts, x.distinguishable, x.collision) == \
                   (y.contacts, y.distinguishable, y.collision)
            checked += bool(x.contacts)
    assert checked > 0  # some samples had contacts
