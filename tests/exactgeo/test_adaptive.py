"""Tests of the adaptive orient2d stage, the expansion arithmetic and the filtered hull.

Oracles (independent of the code under test):
* orientation signs by Python integer arithmetic (every float is m 2^e; scale by 2^1200),
  and fmpq for rational inputs;
* error-free transformations checked with Fraction arithmetic;
* hulls by the fmpq monotone chain of the exact path (fmpq turns, no float) and, for small
  sets, by brute force (a point is a vertex iff it is not in the hull of the others).
A test fails when a sign differs from the oracle, when a transformation is not exact, when
a hull differs from the oracle or breaks the output contract, or when a stage that must
answer (by the stage counts) did not.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from flint import fmpq
from hypothesis import example, given, settings
from hypothesis import strategies as st

from exactgeo import expansions as ex
from exactgeo import predicates as pr
from exactgeo.predicates import adaptive
from exactgeo.errors import InvalidNumberError, InvalidShapeError
from exactgeo.hulls import convex_hull, convex_hull_indices
from exactgeo.hulls.planar import _hull_indices_exact
from exactgeo.numbers import Q
from exactgeo.predicates import (
    ORIENT2D_ADAPTIVE_RANGE,
    StageCounts,
    adaptive_stage_disabled,
    float_filter_disabled,
    orient2d,
    orient2d_many,
)

derand = settings(derandomize=True, max_examples=60, deadline=None)


def _I(x):
    n, d = float(x).as_integer_ratio()
    return n * (2**1200 // d)


def exact_sign_rows(rows):
    out = []
    for px, py, qx, qy, rx, ry in rows:
        px, py, qx, qy, rx, ry = map(_I, (px, py, qx, qy, rx, ry))
        v = (qx - px) * (ry - py) - (qy - py) * (rx - px)
        out.append((v > 0) - (v < 0))
    return np.array(out, dtype=np.int8)


def near_degenerate(rng, m, e, span, zeros=0.1):
    """m rows near collinear: r on segment pq up to a few ulps, exponents e-span..e."""

    def rnd():
        x = np.ldexp(rng.random(m) * 2 - 1, rng.integers(e - span, e + 1, m))
        x[rng.random(m) < zeros] = 0.0
        return x

    px, py, qx, qy = rnd(), rnd(), rnd(), rnd()
    t = rng.random(m)
    with np.errstate(all="ignore"):
        rx = px + (qx - px) * t
        ry = py + (qy - py) * t
        rx = rx + rng.integers(-2, 3, m) * np.spacing(rx)
    return [px, py, qx, qy, rx, ry]


# ----------------------------------------------------------------------------- expansions
in_range_float = st.one_of(
    st.just(0.0),
    st.floats(min_value=2.0**-400, max_value=2.0**400),
    st.floats(min_value=-(2.0**400), max_value=-(2.0**-400)),
)


@derand
@given(in_range_float, in_range_float)
@example(1.0, 2.0**-400)
@example(2.0**400, -(2.0**-400))
def test_two_sum_and_two_product_are_exact(a, b):
    """x + y = s + e and x * y = p + e exactly on the adaptive range (fails if an
    error-free transformation lost a bit)."""
    s, e = ex.two_sum(a, b)
    assert Fraction(s) + Fraction(e) == Fraction(a) + Fraction(b)
    s, e = ex.two_diff(a, b)
    assert Fraction(s) + Fraction(e) == Fraction(a) - Fraction(b)
    # products of differences: values the stage multiplies (multiples of 2^-452)
    x, xt = ex.two_diff(a, b)
    for u, v in ((x, x), (x, xt), (xt, xt), (a, b)):
        p, e = ex.two_product(u, v)
        assert Fraction(p) + Fraction(e) == Fraction(u) * Fraction(v)


def test_expansion_sum_sign_is_exact():
    """Sums of random exact products as expansions: the sign of the top non-zero
    component equals the exact sign, also for exact cancellations (fails on a sign or
    exactness error of expansion_sum / expansion_sign)."""
    rng = np.random.default_rng(3)
    m = 4000
    a, b = rng.standard_normal(m), rng.standard_normal(m)
    c, d = a.copy(), b.copy()
    c[::3] = rng.standard_normal(len(c[::3]))  # a third not cancelling exactly
    p1 = list(ex.two_product(a, b))[::-1]
    p2 = [-x for x in list(ex.two_product(c, d))[::-1]]
    e = ex.expansion_sum(p1, p2)
    got = ex.expansion_sign(e)
    want = [
        (v > 0) - (v < 0)
        for v in (Fraction(x) * Fraction(y) - Fraction(z) * Fraction(w) for x, y, z, w in zip(a, b, c, d))
    ]
    assert got.tolist() == want
    total = [sum(Fraction(float(comp[i])) for comp in e) for i in range(0, m, 97)]
    assert total == [Fraction(a[i]) * Fraction(b[i]) - Fraction(c[i]) * Fraction(d[i]) for i in range(0, m, 97)]


# ----------------------------------------------------------------------------- adaptive stage
@pytest.mark.parametrize("e,span", [(0, 3), (-30, 20), (380, 10), (-380, 10), (100, 60)])
def test_adaptive_stages_against_oracle(e, span):
    """Stage C (when its test passes) and stage D (always) give the exact sign on
    near-degenerate rows, exactly collinear rows (y = x) and duplicate points, across the
    adaptive range (fails on any wrong sign)."""
    rng = np.random.default_rng(abs(e) + span)
    for variant in range(3):
        cols = near_degenerate(rng, 1500, e, span)
        if variant == 1:
            cols[1], cols[3], cols[5] = cols[0].copy(), cols[2].copy(), cols[4].copy()
        if variant == 2:
            cols[4], cols[5] = cols[2].copy(), cols[3].copy()
        ok = adaptive._adaptive_in_range(*cols)
        assert ok.mean() > 0.9  # (a perturbed 0 becomes a subnormal: out of range)
        cols = [x[ok] for x in cols]
        ref = exact_sign_rows(np.column_stack(cols).tolist())
        det, T = adaptive._o2d_stage_c(*cols)
        dec = np.abs(det) > T
        assert (np.sign(det[dec]) == ref[dec]).all()
        assert (adaptive._o2d_expansion_sign(*cols) == ref).all()
        if variant == 0:
            assert dec.mean() > 0.5  # stage C decides most non-zero near-degenerate rows


def test_kettner_grid_is_decided_without_fmpq():
    """The 128 x 128 Kettner grid: the float filter and the adaptive stage answer every
    row, the ball and exact stages none, and every sign is exact (fails if rows fall
    through to fmpq or a sign is wrong)."""
    k = 128
    ulp = 2.0**-53
    i, j = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    P = np.column_stack([0.5 + i.ravel() * ulp, 0.5 + j.ravel() * ulp])
    c = StageCounts()
    got = orient2d_many(P, (12.0, 12.0), (24.0, 24.0), stats=c)
    ref = exact_sign_rows([(p[0], p[1], 12.0, 12.0, 24.0, 24.0) for p in P.tolist()])
    assert (got == ref).all()
    assert c.ball == 0 and c.exact == 0 and c.adaptive > 0 and c.total == len(P)
    with adaptive_stage_disabled():
        c2 = StageCounts()
        assert (orient2d_many(P, (12.0, 12.0), (24.0, 24.0), stats=c2) == ref).all()
        assert c2.adaptive == 0 and c2.ball + c2.exact > 0


@pytest.mark.parametrize("scale", [1e300, 2.0**-1060, 1e-300, 2.0**600])
def test_out_of_range_rows_rescaled_exactly(scale):
    """Rows far outside the adaptive range (1e300, subnormal) are scaled by powers of two
    and still decided by the adaptive stage, exactly (fails on a wrong sign, or if they
    went to the ball / exact stages)."""
    rng = np.random.default_rng(11)
    cols = near_degenerate(rng, 800, 0, 4)
    with np.errstate(all="ignore"):
        cols = [x * scale for x in cols]
    if scale < 2.0**-1000:  # subnormal: a coarse grid of integers times the scale
        cols = [np.round(x / scale) * scale for x in cols]
    P, Qa, R = (np.column_stack(cols[i : i + 2]) for i in (0, 2, 4))
    c = StageCounts()
    got = orient2d_many(P, Qa, R, stats=c)
    ref = exact_sign_rows(np.column_stack(cols).tolist())
    assert (got == ref).all()
    assert c.ball == 0 and c.exact == 0


def test_rows_beyond_rescaling_are_exact():
    """A row mixing 1e300 and 1e-300 cannot be scaled into range (a coordinate would
    flush to 0): it goes to the ball / exact stages, exactly (fails if the rescaling
    rounded a coordinate and answered)."""
    P = np.array([[1e-300, 0.0], [0.0, 1e-300], [3e-300, 1e300]])
    Qa = np.array([[1e300, 1e300], [1e300, 1e300], [1e300, 3e300]])
    R = np.array([[2e300, 2e300 + 1e284], [5e-324, 1e300], [1e-300, -1e300]])
    c = StageCounts()
    got = orient2d_many(P, Qa, R, stats=c)
    ref = exact_sign_rows(np.column_stack([P, Qa, R]).tolist())
    assert got.tolist() == ref.tolist()
    assert c.ball + c.exact == 3


@derand
@given(
    st.lists(
        st.tuples(*[st.one_of(st.integers(-5, 5), st.fractions(-3, 3, max_denominator=7),
                              st.floats(-4, 4, allow_nan=False)) for _ in range(6)]),
        min_size=1,
        max_size=20,
    )
)
def test_mixed_int_float_rational_rows(rows):
    """Mixed int / float / Fraction rows in orient2d and orient2d_many equal the fmpq
    oracle (fails if a rational row took a float stage on a rounded value)."""
    def oracle(r):
        px, py, qx, qy, rx, ry = (Q(v) for v in r)
        v = (qx - px) * (ry - py) - (qy - py) * (rx - px)
        return (v > 0) - (v < 0)

    want = [oracle(r) for r in rows]
    arr = [[(r[0], r[1]), (r[2], r[3]), (r[4], r[5])] for r in rows]
    got = orient2d_many([a[0] for a in arr], [a[1] for a in arr], [a[2] for a in arr])
    assert got.tolist() == want
    assert [int(orient2d(*a)) for a in arr] == want


def test_scalar_paths_agree_with_batch_and_oracle():
    """The scalar orient2d (fast path, adaptive stage C, later stages) equals the oracle on
    near-degenerate float rows, int rows and out-of-range rows (fails on any mismatch)."""
    rng = np.random.default_rng(5)
    rows = np.column_stack(near_degenerate(rng, 300, 0, 5)).tolist()
    rows += (np.array(rows[:50]) * 1e300).tolist()
    ref = exact_sign_rows(rows)
    c = StageCounts()
    got = [int(orient2d((r[0], r[1]), (r[2], r[3]), (r[4], r[5]), stats=c)) for r in rows]
    assert got == ref.tolist()
    assert c.adaptive > 0 and c.float > 0
    big = 2**60
    assert orient2d((0, 0), (big, big + 1), (big + 1, big + 2)) == -1  # ints beyond 2^53
    assert orient2d((1, 2), (3, 5), (7, 1)) == -1
    assert orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], stats=c) == 1


def test_adaptive_range_constants():
    assert ORIENT2D_ADAPTIVE_RANGE == (2.0**-400, 2.0**400)
    assert pr.ORIENT2D_ERRBOUND_C == 2.0**-102


# ----------------------------------------------------------------------------- hulls
def oracle_hull(X):
    pts = [(Q(float(a)), Q(float(b))) for a, b in np.asarray(X).tolist()]
    return [pts[i] for i in _hull_indices_exact(pts)]


def _hull_sets():
    rng = np.random.default_rng(8)
    t = rng.random(3000)
    k = 50
    ulp = 2.0**-53
    i, j = np.meshgrid(np.arange(k), np.arange(k))
    ket = np.column_stack([0.5 + i.ravel() * ulp, 0.5 + j.ravel() * ulp])
    g = np.arange(30.0)
    gx, gy = np.meshgrid(g, g)
    th = rng.random(4000) * 2 * np.pi
    r = np.sqrt(rng.random(9000))
    th2 = rng.random(9000) * 2 * np.pi
    return {
        "square": rng.random((9000, 2)),
        "disc": np.column_stack([r * np.cos(th2), r * np.sin(th2)]),
        "circle": np.column_stack([np.cos(th), np.sin(th)]),
        "grid": np.column_stack([gx.ravel(), gy.ravel()]),
        "collinear floats": np.column_stack([t, t]),
        "collinear ints": np.column_stack([np.arange(2000.0), 3 * np.arange(2000.0) + 1]),
        "duplicates": np.repeat(rng.random((60, 2)), 25, axis=0),
        "near-collinear 1e300": np.vstack([ket * 1e300, [[12e300, 12e300], [24e300, 24e300]]]),
        "kettner": np.vstack([ket, [[12.0, 12.0], [24.0, 24.0]]]),
        "subnormal grid": np.column_stack([gx.ravel(), gy.ravel()]) * 5e-324,
        "mixed scales": np.vstack([rng.random((100, 2)) * 1e300, rng.random((100, 2)) * 1e-300]),
        "one point": np.tile([[0.25, -3.0]], (100, 1)),
    }


@pytest.mark.parametrize("name", list(_hull_sets()))
def test_filtered_hull_equals_exact_hull(name):
    """The float path of convex_hull equals the fmpq monotone chain on random, circular,
    grid and degenerate sets (collinear, duplicates, near-collinear at 1e300, Kettner,
    subnormal grids), for two input orders; indices point at the same vertices (fails on
    a missed or extra vertex, wrong order, or an order-dependent result)."""
    X = _hull_sets()[name]
    rng = np.random.default_rng(1)
    want = oracle_hull(X)
    for perm in (np.arange(len(X)), rng.permutation(len(X))):
        Y = X[perm]
        assert convex_hull(Y) == want
        idx = convex_hull_indices(Y)
        assert [(Q(float(a)), Q(float(b))) for a, b in Y[idx].tolist()] == want
    if len(want) >= 3:
        n = len(want)
        for i in range(n):
            a, b, c = want[i], want[(i + 1) % n], want[(i + 2) % n]
            assert (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0
        assert want[0] == min(want)


def test_hull_float_list_int_list_and_rational_input():
    """Lists of float / int pairs take the float path, rationals and large ints the exact
    path; all give the exact hull (fails on a rounded input or a wrong hull)."""
    rng = np.random.default_rng(4)
    X = rng.integers(-50, 50, (400, 2))
    want = oracle_hull(X.astype(float))
    assert convex_hull(X.tolist()) == want
    assert convex_hull([tuple(map(float, p)) for p in X.tolist()]) == want
    assert convex_hull(X) == want  # int array
    big = 2**60
    pts = [(0, 0), (big, big + 1), (big + 1, big + 2), (1, 0)]
    hull = convex_hull(pts)
    assert (big + 1, big + 2) in [(int(a), int(b)) for a, b in hull]
    assert len(hull) == 4
    third = [(Fraction(1, 3), Fraction(1, 3)), (0, 0), (1, 1), (0.5, 0.25)]
    assert convex_hull(third) == [(0, 0), (fmpq(1, 2), fmpq(1, 4)), (1, 1)]
    with pytest.raises(InvalidNumberError):
        convex_hull(np.array([[0.0, 0.0], [np.nan, 1.0]]))


def test_hull_long_removal_cascade_falls_back_to_the_scan():
    """A convex arc ending far below needs one removal per round; after _MAX_ROUNDS the
    sequential scan finishes; the hull is still exact (fails if the fallback dropped or
    kept a wrong point)."""
    x = np.linspace(0.0, 1.0, 400)
    X = np.column_stack([x, x**2])
    X = np.vstack([X, [[1.01, -100.0], [0.5, 10.0]]])
    assert convex_hull(X) == oracle_hull(X)


def test_brute_force_small_float_hulls():
    """Small float sets (the scalar path) against brute force: a point is a vertex iff it
    lies in no triangle / segment of the others (fails on a wrong vertex set)."""
    rng = np.random.default_rng(9)
    for _ in range(30):
        X = rng.integers(0, 4, (rng.integers(1, 12), 2)).astype(float) / 2
        pts = sorted({(Fraction(a), Fraction(b)) for a, b in X.tolist()})

        def orient(a, b, c):
            return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

        def in_conv(p, others):
            for a in others:
                for b in others:
                    if orient(a, b, p) == 0 and min(a, b) <= p <= max(a, b) and a != b:
                        return True
                    for c in others:
                        o = (orient(a, b, p), orient(b, c, p), orient(c, a, p))
                        if orient(a, b, c) != 0 and (min(o) >= 0 or max(o) <= 0):
                            return True
            return False

        verts = {p for p in pts if not in_conv(p, [q for q in pts if q != p])}
        got = convex_hull(X)
        assert {(Fraction(int(a.p), int(a.q)), Fraction(int(b.p), int(b.q))) for a, b in got} == verts


def test_float_filter_disabled_hull_is_the_same():
    """With the float stages disabled the hull (every turn by ball / fmpq) is the same."""
    X = np.random.default_rng(2).random((300, 2))
    with float_filter_disabled():
        slow = convex_hull(X)
    assert slow == convex_hull(X) == oracle_hull(X)


# ----------------------------------------------------------------------------- fan filter
def _q_orient(a, b, c):
    a, b, c = [(Q(float(x)), Q(float(y))) for x, y in (a, b, c)]
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _ulp_walk(A, B, rng, m):
    """m points on the segments A->B of the rows (rounded), each moved by a few ulps."""
    t = rng.random((m, 1))
    i = rng.integers(0, len(A), m)
    P = A[i] + t * (B[i] - A[i])
    k = rng.integers(-4, 5, (m, 2)).astype(float)
    return P + k * np.spacing(np.abs(P) + 1e-300)


def _fan_sets(seed):
    """Sets on which the fan filter runs (more than _EDGE_FILTER_MIN points left after the
    box), with points within a few ulps of the first candidates' polygon edges and of the
    fan's rays (where its three orient2d signs are nearest 0), at several scales."""
    from exactgeo.hulls import planar

    rng = np.random.default_rng(seed)
    n = 6000
    th = rng.random(n) * 2 * np.pi
    r = np.sqrt(rng.random(n))
    g = np.arange(70.0)
    gx, gy = np.meshgrid(g, g)
    grid = np.column_stack([gx.ravel(), gy.ravel()])
    sets = {
        "square": rng.random((n, 2)),
        "disc": np.column_stack([r * np.cos(th), r * np.sin(th)]),
        "circle": np.column_stack([np.cos(th), np.sin(th)]),
        "grid + duplicates": np.vstack([grid, grid[rng.integers(0, len(grid), 2000)]]),
        "disc x 1e300": np.column_stack([r * np.cos(th), r * np.sin(th)]) * 1e300,
        "disc x 1e-300": np.column_stack([r * np.cos(th), r * np.sin(th)]) * 1e-300,
    }
    for name in ("square", "disc"):
        X = sets[name]
        x, y = X[:, 0], X[:, 1]
        ext = [x.argmin(), x.argmax(), y.argmin(), y.argmax(), (x + y).argmin(), (x + y).argmax(),
               (x - y).argmin(), (x - y).argmax()]
        V = planar._candidate_polygon(X, np.unique(ext))
        c = planar._inner_centre(V)
        edge = _ulp_walk(V, np.roll(V, -1, axis=0), rng, 3000)
        ray = _ulp_walk(np.repeat(c, len(V), axis=0), V, rng, 3000)
        sets[name + " + ulps off edges and rays"] = np.vstack([X, edge, ray, V, V])  # V twice: duplicates
    return sets


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fan_filtered_hull_equals_exact_oracle(seed, monkeypatch):
    """convex_hull / convex_hull_indices (box, fan filter rounds, vector chain) equal the
    fmpq monotone chain on squares, discs, circles (every point on the hull), grids with
    duplicates, discs at 1e300 and 1e-300, and sets with points within a few ulps of the
    candidates' polygon edges and of the fan's rays, in two input orders. Fails when the
    fan discards a hull vertex or a point equal to one (an uncertified orient2d sign, a
    wrong cone, a centre not strictly inside), or when a duplicate's first occurrence is
    not the index reported. The filter's size threshold is set to 0 so that the fan runs
    on every set (checked by counting its calls; on the ulps sets a full round, not only
    its probe)."""
    from exactgeo.hulls import planar

    calls = []
    fan = planar._inside_fan
    monkeypatch.setattr(planar, "_EDGE_FILTER_MIN", 0)
    monkeypatch.setattr(planar, "_inside_fan", lambda V, c, P, i=None: calls.append(len(P)) or fan(V, c, P, i))
    rng = np.random.default_rng(100 + seed)
    for name, X in _fan_sets(seed).items():
        calls.clear()
        want = oracle_hull(X)
        for Y in (X, X[rng.permutation(len(X))]):
            assert convex_hull(Y) == want, name
            idx = convex_hull_indices(Y)
            assert [(Q(float(a)), Q(float(b))) for a, b in Y[idx].tolist()] == want, name
            # first occurrence among duplicates
            first = {}
            for j, p in enumerate(map(tuple, Y.tolist())):
                first.setdefault(p, j)
            assert [first[tuple(p)] for p in Y[idx].tolist()] == idx.tolist(), name
        assert calls, name
        if "ulps" in name:  # a full round ran, not only the probe
            assert max(calls) > planar._FAN_PROBE, (name, calls)


@pytest.mark.slow
def test_inside_fan_is_sound_near_edges_and_rays():
    """_inside_fan says "inside" only for points strictly inside the polygon (exact fmpq
    test against every edge), on points within a few ulps of its edges, its vertices and
    the fan's rays (also beyond the vertices), with its own cone guesses and with random
    (wrong) cones, and says it for most points well inside. Fails on an uncertified sign,
    a wrong cone trusted (a missing or sign-flipped cone test), or a cone test that lets a
    boundary point through."""
    from exactgeo.hulls import planar

    rng = np.random.default_rng(5)
    for scale in (1.0, 1e300, 1e-300, 1e-310):
        X = rng.random((40, 2)) * scale
        V = planar._candidate_polygon(X, np.arange(len(X)))
        c = planar._inner_centre(V)
        assert c is not None
        k = len(V)
        P = np.vstack([
            _ulp_walk(V, np.roll(V, -1, axis=0), rng, 1500),
            _ulp_walk(np.repeat(c, k, axis=0), V, rng, 1500),
            _ulp_walk(V, V + 0.05 * (V - c), rng, 1500),
            V, c, rng.random((500, 2)) * scale,
        ])
        inside, _, _ = planar._inside_fan(V, c, P)
        wrong, _, _ = planar._inside_fan(V, c, P, rng.integers(0, k, len(P)))  # adversarial cones
        for p, ins, ins_w in zip(P.tolist(), inside.tolist(), wrong.tolist()):
            strict = all(_q_orient(V[i], V[(i + 1) % k], p) > 0 for i in range(k))
            assert not (ins or ins_w) or strict, (scale, p)
        deep = P[-500:]
        deep_in = [all(_q_orient(V[i], V[(i + 1) % k], p) > 0 for i in range(k)) for p in deep.tolist()]
        assert inside[-500:].sum() >= 0.9 * sum(deep_in)


def test_float_list_malformed_points_take_the_exact_path():
    """Lists with a point of the wrong length or an iterator point are not flattened into
    a float array but go to the exact path, which raises (fails if a wrong-length point is
    silently re-paired: 2 + 3 + 1 coordinates flatten to three pairs)."""
    with pytest.raises(InvalidShapeError):
        convex_hull([(0.0, 0.0), (1.0, 2.0, 3.0), (4.0,)])
    with pytest.raises(InvalidShapeError):
        convex_hull([iter(p) for p in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]])


def test_inner_centre_is_strictly_inside_or_none_on_thin_polygons():
    """_inner_centre gives a point strictly inside (exact fmpq test against every edge) or
    None, on thin near-degenerate polygons (a few ulps wide over a length of 24) where the
    rounded mean of the vertices is sometimes on or outside the boundary. Fails if the
    centre is returned without its exact check (the fan's cones would then not cover the
    polygon from inside)."""
    from exactgeo.hulls import planar

    rng = np.random.default_rng(0)
    ulp = 2.0**-53
    nones = 0
    for _ in range(300):
        k = rng.integers(2, 6)
        P = np.column_stack([0.5 + rng.integers(0, k, 6) * ulp, 0.5 + rng.integers(0, k, 6) * ulp])
        P = np.vstack([P, [[12.0, 12.0], [24.0, 24.0], [24.0, 24.0 + rng.integers(1, 4) * 2.0**-48]]])
        V = planar._candidate_polygon(P, np.arange(len(P)))
        if V is None:
            continue
        c = planar._inner_centre(V)
        if c is None:
            nones += 1
            continue
        n = len(V)
        assert all(_q_orient(V[i], V[(i + 1) % n], c[0]) > 0 for i in range(n))
    assert nones > 0  # the check is exercised: some rounded means are not inside
