"""Benchmark of the exact kernel against plain numpy and compiled libraries, side by side.

Run ``python bench/kernel.py [--n N] [--repeats R] [--grid K] [--hull-n M] [--quick]``. Not a test: it
prints timings (best of R interleaved repeats, in one process) and ratios, and checks
every exact answer against an independent exact oracle (Python integers / fmpq).
Optional competitors (the ``bench`` extra: scipy, shapely, cgal, shewchuk) are skipped
with a note when not installed. CGAL is GPL: used here only, never by the library.

1. orient2d_many on n random point triples: the best plain numpy we could write (chunked,
   contiguous, det and sign as int8; the fastest of several variants, all listed) against
   the certified batch.
2. The Kettner et al. near-degenerate grid (K x K consecutive doubles around (0.5, 0.5),
   q = (12, 12), r = (24, 24)): certified batch vs Shewchuk's adaptive predicates (the
   ``shewchuk`` C extension) called once per row, vs CGAL's Epick ``orientation`` on
   pre-built ``Point_2`` objects; wrong signs of each against the exact oracle.
3. Scalar orient2d per call on floats: exactgeo vs shewchuk vs CGAL (building points).
4. convex_hull of M points (default 10^5; square, disc, circle, grid): exactgeo (indices
   and the fmpq vertex list) vs scipy's qhull, shapely, CGAL (pre-built points and
   including building them), and the ratio exactgeo / qhull (goal <= 2); for the square
   also both on a list of tuples (each converts it); every exactgeo hull checked against
   the fmpq monotone chain.
5. Degenerate hull sets (collinear, duplicates, near-collinear at 1e300, subnormal grid):
   exactgeo against the exact oracle; what qhull, shapely and CGAL return.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from exactgeo.hulls import convex_hull, convex_hull_indices  # noqa: E402
from exactgeo.hulls.planar import _hull_indices_exact  # noqa: E402
from exactgeo.numbers import Q  # noqa: E402
from exactgeo.predicates import StageCounts, orient2d, orient2d_many  # noqa: E402

try:
    import shewchuk
except ImportError:  # pragma: no cover
    shewchuk = None
try:
    from CGAL import CGAL_Convex_hull_2
    from CGAL.CGAL_Kernel import Point_2
    from CGAL.CGAL_Kernel import orientation as cgal_orientation
except ImportError:  # pragma: no cover
    Point_2 = None
try:
    from scipy.spatial import ConvexHull
    from scipy.spatial import QhullError
except ImportError:  # pragma: no cover
    ConvexHull = None
try:
    import shapely
except ImportError:  # pragma: no cover
    shapely = None

CH = 16384


# ----------------------------------------------------------------------------- helpers
def best_times(fns: dict, repeats: int) -> dict:
    """Interleaved repeats: round i runs every fn once; the best time of each."""
    best = {k: float("inf") for k in fns}
    for _ in range(repeats):
        for k, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t0)
    return best


def exact_signs(P, Qa, R):
    """Exact orient2d signs with Python integers (every float is m 2^e; scale by 2^1100)."""

    def I(x):
        n, d = x.as_integer_ratio()
        return n * (2**1100 // d)

    out = np.empty(len(P), dtype=np.int8)
    Qa = np.broadcast_to(Qa, P.shape)
    R = np.broadcast_to(R, P.shape)
    for i, (p, q, r) in enumerate(zip(P.tolist(), Qa.tolist(), R.tolist())):
        px, py, qx, qy, rx, ry = I(p[0]), I(p[1]), I(q[0]), I(q[1]), I(r[0]), I(r[1])
        v = (qx - px) * (ry - py) - (qy - py) * (rx - px)
        out[i] = (v > 0) - (v < 0)
    return out


# ----------------------------------------------------------------------------- plain numpy
def plain_whole(P, Qa, R):
    """One expression on strided column views (seven full-size temporaries)."""
    d = (Qa[:, 0] - P[:, 0]) * (R[:, 1] - P[:, 1]) - (Qa[:, 1] - P[:, 1]) * (R[:, 0] - P[:, 0])
    return np.sign(d).astype(np.int8)


def plain_chunked_sign(P, Qa, R):
    """Chunked, contiguous (n, 2) differences, det, np.sign cast to int8."""
    n = len(P)
    out = np.empty(n, np.int8)
    u, v, L, Rr = np.empty((CH, 2)), np.empty((CH, 2)), np.empty(CH), np.empty(CH)
    for s in range(0, n, CH):
        e = min(n, s + CH)
        m = e - s
        uu, vv, LL, RR = u[:m], v[:m], L[:m], Rr[:m]
        np.subtract(Qa[s:e], P[s:e], out=uu)
        np.subtract(R[s:e], P[s:e], out=vv)
        np.multiply(uu[:, 0], vv[:, 1], out=LL)
        np.multiply(uu[:, 1], vv[:, 0], out=RR)
        np.subtract(LL, RR, out=LL)
        np.sign(LL, out=out[s:e], casting="unsafe")
    return out


def plain_chunked_bool(P, Qa, R):
    """As plain_chunked_sign, the sign as (det > 0) - (det < 0) on bool views (faster)."""
    n = len(P)
    out = np.empty(n, np.int8)
    u, v, L, Rr = np.empty((CH, 2)), np.empty((CH, 2)), np.empty(CH), np.empty(CH)
    b1, b2 = np.empty(CH, bool), np.empty(CH, bool)
    for s in range(0, n, CH):
        e = min(n, s + CH)
        m = e - s
        uu, vv, LL, RR, p1, p2 = u[:m], v[:m], L[:m], Rr[:m], b1[:m], b2[:m]
        np.subtract(Qa[s:e], P[s:e], out=uu)
        np.subtract(R[s:e], P[s:e], out=vv)
        np.multiply(uu[:, 0], vv[:, 1], out=LL)
        np.multiply(uu[:, 1], vv[:, 0], out=RR)
        np.subtract(LL, RR, out=LL)
        np.greater(LL, 0.0, out=p1)
        np.less(LL, 0.0, out=p2)
        np.subtract(p1.view(np.int8), p2.view(np.int8), out=out[s:e])
    return out


def plain_chunked_views(P, Qa, R, ch=CH):
    """As plain_chunked_bool, with every buffer view made once (the certified loop does
    the same): the fastest plain numpy we found."""
    n = len(P)
    out = np.empty(n, np.int8)
    u, v = np.empty((ch, 2)), np.empty((ch, 2))
    L, Rr = np.empty(ch), np.empty(ch)
    b1, b2 = np.empty(ch, bool), np.empty(ch, bool)
    u0, u1, v0, v1 = u[:, 0], u[:, 1], v[:, 0], v[:, 1]
    i1, i2 = b1.view(np.int8), b2.view(np.int8)
    sub, mul, gt, lt = np.subtract, np.multiply, np.greater, np.less
    for s in range(0, n, ch):
        e = min(n, s + ch)
        if e - s != ch:
            m = e - s
            u, v, L, Rr, b1, b2 = u[:m], v[:m], L[:m], Rr[:m], b1[:m], b2[:m]
            u0, u1, v0, v1 = u[:, 0], u[:, 1], v[:, 0], v[:, 1]
            i1, i2 = b1.view(np.int8), b2.view(np.int8)
        sub(Qa[s:e], P[s:e], out=u)
        sub(R[s:e], P[s:e], out=v)
        mul(u0, v1, out=L)
        mul(u1, v0, out=Rr)
        sub(L, Rr, out=L)
        gt(L, 0.0, out=b1)
        lt(L, 0.0, out=b2)
        sub(i1, i2, out=out[s:e])
    return out


PLAIN = {
    "plain numpy, whole arrays": plain_whole,
    "plain numpy, chunked + np.sign": plain_chunked_sign,
    "plain numpy, chunked + bool sign": plain_chunked_bool,
    "plain numpy, chunked, views once": plain_chunked_views,
    "plain numpy, same, chunk 8192": lambda P, Qa, R: plain_chunked_views(P, Qa, R, 8192),
    "plain numpy, same, chunk 32768": lambda P, Qa, R: plain_chunked_views(P, Qa, R, 32768),
}


# ----------------------------------------------------------------------------- sections
def section_random(n, repeats):
    rng = np.random.default_rng(20240601)
    P, Qa, R = rng.random((n, 2)), rng.random((n, 2)), rng.random((n, 2))
    fns = {k: (lambda f=f: f(P, Qa, R)) for k, f in PLAIN.items()}
    fns["certified orient2d_many"] = lambda: orient2d_many(P, Qa, R)
    t = best_times(fns, repeats)
    st = StageCounts()
    got = orient2d_many(P, Qa, R, stats=st)
    best_plain = min(t[k] for k in PLAIN)
    print(f"\n== 1. orient2d_many, {n} random triples in [0,1)^2 (best of {repeats})")
    for k, v in t.items():
        print(f"  {k:34s} {v * 1e3:9.2f} ms  {v / n * 1e9:7.2f} ns/row")
    ratio = t["certified orient2d_many"] / best_plain
    print(f"  certified / best plain numpy      : {ratio:6.3f}   (target <= 1.3)")
    print(f"  stage counts: {st.as_dict()}")
    m = min(n, 20000)
    agree = int((got[:m] == exact_signs(P[:m], Qa[:m], R[:m])).sum())
    print(f"  certified == exact on the first {m} rows: {agree} / {m}")
    return {"random_ratio": ratio}


def kettner_grid(k):
    ulp = 2.0**-53  # spacing of doubles in [0.5, 1)
    i, j = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    P = np.column_stack([0.5 + i.ravel() * ulp, 0.5 + j.ravel() * ulp])
    n = len(P)
    return P, np.tile([12.0, 12.0], (n, 1)), np.tile([24.0, 24.0], (n, 1))


def section_grid(k, repeats):
    P, Qa, R = kettner_grid(k)
    n = len(P)
    fns = {
        "certified orient2d_many": lambda: orient2d_many(P, Qa, R),
        "certified, q and r broadcast": lambda: orient2d_many(P, (12.0, 12.0), (24.0, 24.0)),
        "plain numpy (no guarantee)": lambda: plain_chunked_bool(P, Qa, R),
    }
    res = {}
    if shewchuk is not None:
        o = shewchuk.orientation
        rows = np.column_stack([P, Qa, R]).tolist()

        def shew():
            return [o(*r) for r in rows]

        fns["shewchuk.orientation per row"] = shew
    if Point_2 is not None:
        pts = [(Point_2(a, b), Point_2(c, d), Point_2(e, f)) for a, b, c, d, e, f in np.column_stack([P, Qa, R]).tolist()]

        def cgal():
            return [cgal_orientation(p, q, r) for p, q, r in pts]

        fns["CGAL Epick orientation, pre-built"] = cgal
    t = best_times(fns, repeats)
    st = StageCounts()
    got = orient2d_many(P, Qa, R, stats=st)
    ref = exact_signs(P, Qa, R)
    print(f"\n== 2. Kettner grid {k}x{k} = {n} rows: p = (0.5,0.5) + (i,j) ulp, q = (12,12), r = (24,24)"
          f" (best of {repeats})")
    tc = t["certified orient2d_many"]
    for name, v in t.items():
        print(f"  {name:36s} {v * 1e3:9.1f} ms   ratio to certified {v / tc:6.2f}")
    print(f"  stage counts: {st.as_dict()}")
    print(f"  wrong signs vs exact: certified {int((got != ref).sum())}, "
          f"plain numpy {int((plain_chunked_bool(P, Qa, R) != ref).sum())}", end="")
    if shewchuk is not None:
        print(f", shewchuk {int((np.array(fns['shewchuk.orientation per row']()) != ref).sum())}", end="")
        res["grid_vs_shewchuk"] = t["shewchuk.orientation per row"] / tc
    if Point_2 is not None:
        print(f", CGAL {int((np.array(fns['CGAL Epick orientation, pre-built']()) != ref).sum())}", end="")
        res["grid_vs_cgal"] = t["CGAL Epick orientation, pre-built"] / tc
    print(f"   (exactly 0: {int((ref == 0).sum())})")
    return res


def section_scalar(calls):
    p, q, r = (0.1, 0.2), (0.3, 0.5), (0.7, 0.1)
    pi, qi, ri = (1, 2), (3, 5), (7, 1)
    fns = {
        "exactgeo orient2d, floats": lambda: [orient2d(p, q, r) for _ in range(calls)],
        "exactgeo orient2d, ints": lambda: [orient2d(pi, qi, ri) for _ in range(calls)],
    }
    if shewchuk is not None:
        fns["shewchuk.orientation"] = lambda: [shewchuk.orientation(0.1, 0.2, 0.3, 0.5, 0.7, 0.1) for _ in range(calls)]
    if Point_2 is not None:
        fns["CGAL, building the points"] = lambda: [
            cgal_orientation(Point_2(0.1, 0.2), Point_2(0.3, 0.5), Point_2(0.7, 0.1)) for _ in range(calls)
        ]
    t = best_times(fns, 5)
    print(f"\n== 3. scalar orient2d, {calls} calls (best of 5)")
    for k, v in t.items():
        print(f"  {k:34s} {v / calls * 1e6:7.3f} us/call")
    return {"scalar_us": t["exactgeo orient2d, floats"] / calls * 1e6}


def layouts(n, rng):
    th = rng.random(n) * 2 * np.pi
    r = np.sqrt(rng.random(n))
    k = int(round(np.sqrt(n)))
    g = np.arange(float(k))
    gx, gy = np.meshgrid(g, g)
    return {
        "square": rng.random((n, 2)),
        "disc": np.column_stack([r * np.cos(th), r * np.sin(th)]),
        "circle": np.column_stack([np.cos(th), np.sin(th)]),
        "grid": np.column_stack([gx.ravel(), gy.ravel()]),
    }


def oracle_hull(X):
    pts = [(Q(a), Q(b)) for a, b in X.tolist()]
    return [pts[i] for i in _hull_indices_exact(pts)]


def section_hulls(n, repeats, check):
    rng = np.random.default_rng(7)
    res = {}
    print(f"\n== 4. convex hull of {n} points (best of {repeats}; 1 run for the circle)")
    for name, X in layouts(n, rng).items():
        X = X[rng.permutation(len(X))]
        fns = {"exactgeo convex_hull_indices": lambda: convex_hull_indices(X)}
        hv = len(convex_hull_indices(X))
        if hv < 10000:
            fns["exactgeo convex_hull (fmpq list)"] = lambda: convex_hull(X)
        if ConvexHull is not None:
            fns["scipy ConvexHull (qhull)"] = lambda: ConvexHull(X).vertices
        if name == "square":  # the same points as a list of (x, y) tuples, for both
            rows_t = [tuple(p) for p in X.tolist()]
            fns["exactgeo indices, list of tuples"] = lambda: convex_hull_indices(rows_t)
            if ConvexHull is not None:
                fns["qhull, list of tuples"] = lambda: ConvexHull(rows_t).vertices
        if shapely is not None:
            fns["shapely convex_hull"] = lambda: shapely.convex_hull(shapely.multipoints(X))
        if Point_2 is not None:
            rows = X.tolist()
            built = [Point_2(a, b) for a, b in rows]

            def cgal_prebuilt():
                out = []
                CGAL_Convex_hull_2.convex_hull_2(built, out)
                return out

            def cgal_build():
                out = []
                CGAL_Convex_hull_2.convex_hull_2([Point_2(a, b) for a, b in rows], out)
                return out

            fns["CGAL convex_hull_2, pre-built"] = cgal_prebuilt
            fns["CGAL convex_hull_2 + building"] = cgal_build
        t = best_times(fns, 1 if name == "circle" else repeats)
        te = t["exactgeo convex_hull_indices"]
        print(f"  -- {name}: {hv} exact hull vertices")
        for k, v in t.items():
            print(f"     {k:34s} {v * 1e3:10.1f} ms   ratio to exactgeo {v / te:7.2f}")
        counts = []
        if ConvexHull is not None:
            counts.append(f"qhull {len(ConvexHull(X).vertices)}")
        if Point_2 is not None:
            counts.append(f"CGAL {len(cgal_prebuilt())}")
        print(f"     vertices: exactgeo {hv}, " + ", ".join(counts))
        if ConvexHull is not None:
            res[f"hull_{name}_vs_qhull"] = r = te / t["scipy ConvexHull (qhull)"]
            print(f"     exactgeo convex_hull_indices / qhull: {r:6.2f}   (goal <= 2)")
            if name == "square":
                res["hull_square_list_vs_qhull_list"] = r = (
                    t["exactgeo indices, list of tuples"] / t["qhull, list of tuples"])
                print(f"     same, both on a list of tuples     : {r:6.2f}")
        if Point_2 is not None:
            res[f"hull_{name}_vs_cgal_build"] = t["CGAL convex_hull_2 + building"] / te
        if check and name != "circle":
            print(f"     exactgeo == fmpq oracle: {convex_hull(X) == oracle_hull(X)}")
    return res


def degenerate_sets(rng):
    t = rng.random(3000)
    k = 60
    ulp = 2.0**-53
    i, j = np.meshgrid(np.arange(k), np.arange(k))
    ket = np.column_stack([0.5 + i.ravel() * ulp, 0.5 + j.ravel() * ulp])
    g = np.arange(40.0)
    gx, gy = np.meshgrid(g, g)
    return {
        "collinear (x, x) floats": np.column_stack([t, t]),
        "collinear integers (i, 3i + 1)": np.column_stack([np.arange(3000.0), 3 * np.arange(3000.0) + 1]),
        "duplicates (100 points x 30)": np.repeat(rng.random((100, 2)), 30, axis=0),
        "near-collinear at 1e300": np.vstack([ket * 1e300, [[12e300, 12e300], [24e300, 24e300]]]),
        "Kettner grid + (12,12), (24,24)": np.vstack([ket, [[12.0, 12.0], [24.0, 24.0]]]),
        "subnormal grid (i, j) * 2^-1074": np.column_stack([gx.ravel(), gy.ravel()]) * 5e-324,
    }


def section_degenerate():
    rng = np.random.default_rng(3)
    print("\n== 5. degenerate hull sets: exactgeo against the fmpq oracle; what the others return")
    bad = 0
    for name, X in degenerate_sets(rng).items():
        X = X[rng.permutation(len(X))]
        t0 = time.perf_counter()
        h = convex_hull(X)
        te = time.perf_counter() - t0
        ok = h == oracle_hull(X)
        bad += not ok
        other = []
        if ConvexHull is not None:
            try:
                other.append(f"qhull {len(ConvexHull(X).vertices)} vertices")
            except QhullError as e:
                other.append(f"qhull raises {type(e).__name__}")
        if Point_2 is not None:
            out = []
            CGAL_Convex_hull_2.convex_hull_2([Point_2(a, b) for a, b in X.tolist()], out)
            other.append(f"CGAL {len(out)}")
        if shapely is not None:
            g = shapely.convex_hull(shapely.multipoints(X))
            other.append(f"shapely {g.geom_type} {len(shapely.get_coordinates(g)) - (g.geom_type == 'Polygon')}")
        print(f"  {name:34s} n={len(X):5d}  exactgeo {len(h)} vertices, exact: {ok}  ({te * 1e3:.1f} ms)   "
              + "; ".join(other))
    return bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10**6, help="number of random triples / hull points")
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repeats (best taken)")
    ap.add_argument("--grid", type=int, default=1000, help="side of the Kettner grid")
    ap.add_argument("--hull-n", type=int, default=10**5, help="number of hull points (section 4)")
    ap.add_argument("--quick", action="store_true", help="skip the hull oracle checks on large sets")
    args = ap.parse_args(argv)
    missing = [nm for nm, mod in (("shewchuk", shewchuk), ("cgal", Point_2), ("scipy", ConvexHull), ("shapely", shapely)) if mod is None]
    print(f"numpy {np.__version__}; optional competitors missing: {missing or 'none'}")
    res = {}
    res.update(section_random(args.n, args.repeats))
    res.update(section_grid(args.grid, max(1, args.repeats // 2)))
    res.update(section_scalar(100000))
    res.update(section_hulls(args.hull_n, args.repeats, not args.quick))
    bad = section_degenerate()
    print("\n== summary (ratios > 1 mean exactgeo is faster, except the first and the qhull ones)")
    for k, v in res.items():
        print(f"  {k:32s} {v:8.3f}")
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
