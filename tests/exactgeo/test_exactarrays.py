"""Exact interval arrays, the arithmetics, and the polygon tests written once over them.

Oracles: the scalar :class:`exactgeo.Interval` (tightest exact interval arithmetic, an
independent implementation) for every array operation; arb's ranges for the sines and
cosines; shapely (floats, on points far from the boundary) and exact rational
orientations (fractions.Fraction) for the polygon tests. What would make these fail: a
bound that differs from the scalar interval's, a float enclosure that misses the exact
one (the containment the certified filter relies on), a wrong strict-inside answer or a
crossing reported where the segments only touch.
"""

import math
import random
from fractions import Fraction as F

import numpy as np
import pytest
import shapely.geometry as sg

from exactgeo import (CertifiedFloats, ExactIntervals, Interval, NearestFloats, Q,
                      cos_interval, point_strictly_inside, points_strictly_inside,
                      segments_cross_properly, sin_interval)


def rand_iv(rng, scale=10):
    a = Q(F(rng.randint(-1000 * scale, 1000 * scale), rng.choice([1, 3, 7, 1000])))
    if rng.random() < 0.3:
        return Interval(a)
    b = a + Q(F(rng.randint(0, 500), rng.choice([1, 9, 1000])))
    return Interval(a, b)


def arr(ivs):
    return ExactIntervals.from_interval(ivs)


def as_list(x):
    return [x.interval_at(k) for k in range(x.size)]


@pytest.mark.parametrize("seed", range(4))
def test_operations_equal_the_scalar_intervals(seed):
    rng = random.Random(seed)
    xs = [rand_iv(rng) for _ in range(40)]
    ys = [rand_iv(rng) for _ in range(40)]
    X, Y = arr(xs), arr(ys)
    P = ExactIntervals.from_fmpq([x.lo for x in xs])  # point arrays take the fast path
    cases = [(X + Y, [a + b for a, b in zip(xs, ys)]),
             (X - Y, [a - b for a, b in zip(xs, ys)]),
             (X * Y, [a * b for a, b in zip(xs, ys)]),
             (P * Y, [Interval(a.lo) * b for a, b in zip(xs, ys)]),
             (Y * P, [b * Interval(a.lo) for a, b in zip(xs, ys)]),
             (P * P, [Interval(a.lo * a.lo) for a in xs]),
             (P - P, [Interval(0) for _ in xs]),
             (X.square(), [a.square() for a in xs]),
             (abs(X), [abs(a) for a in xs]),
             (-X, [-a for a in xs]),
             (X.hull(Y), [a.hull(b) for a, b in zip(xs, ys)]),
             (X * 0.5, [a * Q("1/2") for a in xs])]
    for got, want in cases:
        assert as_list(got) == want
    for k, (a, b) in enumerate(zip(xs, ys)):
        q = (X / Y)
        if b.lo <= 0 <= b.hi:
            assert q.interval_at(k) is None  # unbounded: every predicate undetermined
            assert q.is_positive()[k] == 0 and q.sign()[k] == 2
        else:
            assert q.interval_at(k) == a / b
        assert X.is_positive()[k] == {True: 1, False: -1, None: 0}[a.is_positive().value]
        assert X.is_nonnegative()[k] == {True: 1, False: -1, None: 0}[a.is_nonnegative().value]
        s = a.sign()
        assert X.sign()[k] == (2 if not isinstance(s, int) else int(s))


def test_rounded_trig_and_clip():
    rng = random.Random(9)
    xs = [Interval(Q(F(rng.randint(-7000, 7000), 997)), Q(F(rng.randint(7000, 7100), 997)))
          if k % 2 else Interval(Q(F(rng.randint(-7000, 7000), 997))) for k in range(30)]
    X = arr(xs)
    s, c = X.trig()
    assert as_list(s) == [sin_interval(x) for x in xs]
    assert as_list(c) == [cos_interval(x) for x in xs]
    R = (X * X).rounded(80)
    for x, r in zip(xs, as_list(R)):
        e = x * x
        assert r.lo <= e.lo and e.hi <= r.hi
        assert r.hi - r.lo <= e.hi - e.lo + 2 * abs(e.hi) * Q(2) ** -78 + 2 * abs(e.lo) * Q(2) ** -78
    C = X.clip(-1, 1)
    for x, r in zip(xs, as_list(C)):
        if x.hi < -1 or x.lo > 1:
            assert r == Interval(-1, 1)
        else:
            assert r == Interval(max(x.lo, -1), min(x.hi, 1))


@pytest.mark.parametrize("seed", range(3))
def test_certified_floats_contain_the_exact_arithmetic(seed):
    """The same compound expression (products, rotation by an uncertain angle, rounding)
    in CertifiedFloats contains its ExactIntervals value: the containment the certified
    mode's filter relies on."""
    rng = random.Random(seed)
    ivs = [[rand_iv(rng, 1) for _ in range(50)] for _ in range(3)]
    ang = [Interval(x.lo / 10, x.hi / 10) for x in ivs[2]]

    def expr(cls, a, b, t):
        s, c = t.trig()
        u = (c * a - s * b).rounded(80)
        return (u * u - a * b * 0.5 + s.square()).rounded(80) / (abs(c) + 2)

    lo = [x.lo for x in ivs[0]]
    ex = expr(ExactIntervals, arr(ivs[0]), arr(ivs[1]), arr(ang))
    fl = expr(CertifiedFloats, CertifiedFloats.from_interval(ivs[0]),
              CertifiedFloats.from_interval(ivs[1]), CertifiedFloats.from_interval(ang))
    for k in range(50):
        e, f = ex.interval_at(k), fl.interval_at(k)
        assert f.lo <= e.lo and e.hi <= f.hi, (k, e, f)
    # the uncertified arithmetic runs the same code (no containment promised)
    nf = expr(NearestFloats, NearestFloats.from_fmpq(lo), NearestFloats.from_fmpq(lo),
              NearestFloats.from_interval(ang))
    assert nf.shape == (50,)


def _star(rng, n):
    """A random simple star-shaped polygon with rational vertices (CCW)."""
    angs = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
    return [(Q(F(round(1000 * r * math.cos(a)), 100)), Q(F(round(1000 * r * math.sin(a)), 100)))
            for a, r in ((a, rng.uniform(2, 10)) for a in angs)]


def test_points_strictly_inside_against_shapely_and_the_boundary():
    rng = random.Random(4)
    checked = 0
    for _ in range(15):
        poly = _star(rng, rng.randint(3, 9))
        shp = sg.Polygon([(float(x), float(y)) for x, y in poly])
        if not shp.is_valid:
            continue
        n = len(poly)
        vx = ExactIntervals.from_fmpq([p[0] for p in poly])
        vy = ExactIntervals.from_fmpq([p[1] for p in poly])
        nx = [(k + 1) % n for k in range(n)]
        pts = [(Q(F(rng.randint(-1200, 1200), 100)), Q(F(rng.randint(-1200, 1200), 100)))
               for _ in range(60)]
        # boundary points: vertices and edge midpoints are never strictly inside
        pts += poly + [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in zip(poly, poly[1:])]
        px = ExactIntervals.from_fmpq([p[0] for p in pts]).reshape(-1, 1)
        py = ExactIntervals.from_fmpq([p[1] for p in pts]).reshape(-1, 1)
        got = points_strictly_inside(px, py, vx.reshape(1, n), vy.reshape(1, n),
                                     vx[nx].reshape(1, n), vy[nx].reshape(1, n))
        for k, p in enumerate(pts):
            fp = sg.Point(float(p[0]), float(p[1]))
            if k >= 60:
                assert got[k] == -1, ("boundary", p)
            elif shp.exterior.distance(fp) > 1e-6:
                assert got[k] == (1 if shp.contains(fp) else -1), p
                checked += 1
        box = (Interval(pts[0][0]), Interval(pts[0][1]))
        poly_boxes = [(Interval(x), Interval(y)) for x, y in poly]
        assert point_strictly_inside(box, poly_boxes).value is \
            {1: True, -1: False, 0: None}[int(got[0])]
    assert checked > 300


def _orient(a, b, c):
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def test_segments_cross_properly_against_exact_orientations():
    rng = random.Random(5)
    segs = []
    for _ in range(400):
        pts = [(F(rng.randint(-6, 6)), F(rng.randint(-6, 6))) for _ in range(4)]
        segs.append(pts)
    cols = [ExactIntervals.from_fmpq([Q(s[i][j]) for s in segs]) for i in range(4) for j in range(2)]
    got = segments_cross_properly(*cols)
    crossings = 0
    for k, (a0, a1, b0, b1) in enumerate(segs):
        want = (_orient(a0, a1, b0) * _orient(a0, a1, b1) < 0
                and _orient(b0, b1, a0) * _orient(b0, b1, a1) < 0)
        assert got[k] == (1 if want else -1), (a0, a1, b0, b1)
        crossings += want
    assert crossings > 20  # integer grid: many touching, collinear and crossing cases
    # interval input that straddles a touching configuration is undetermined
    w = ExactIntervals.from_interval([Interval(-1, 1)])
    z, one = ExactIntervals.from_fmpq([0]), ExactIntervals.from_fmpq([1])
    assert segments_cross_properly(-one, z, one, z, z, w, z, one + 1)[0] == 0
    assert np.all(got != 0)
