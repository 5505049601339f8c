"""pathval.tube.dominance against an independent exact oracle: touching realizations built
in rational arithmetic.

``contact_relations(task, box, qa, qb, pairs)`` claims, for the vertex-edge pairs of an
identification of a box of body-frame deviations over a piece ``qa -> qb``, that a
*dropped* pair is made by no actual configuration (in every realization of the task's
uncertainty), and that a pair k with ``requires[k]`` is never in contact without each of
those partners. The oracle here uses no pathval geometry: it draws a realization (a point
s of the piece, a deviation in the box, every object and obstacle vertex coordinate
displaced within ±tolerance (the box the code encloses the model's disc by), every
obstacle placed within its placement bound), moves the object along a
direction so that the pair's vertex lies exactly on the realized edge segment (only kept
when the moved configuration is still in the box), and then decides exactly whether the
object overlaps an obstacle (the area of their intersection, Sutherland-Hodgman clipping
in rationals: the object may be non-convex, the obstacles are convex) and whether the
partners touch (on their edge segments). The pairs are the identification's
(``identify_box``) or every vertex-edge pair of the scene (a superset of any
identification, so a missing partner never decides a drop).

Exactness: every position is rational; the object's and the obstacles' rotations are
rational rotations ``((1 - t^2)/(1 + t^2), 2t/(1 + t^2))`` (angle ``2 atan t``), so the
vertices, the gaps and the overlap test are exact. Only the membership of the angle
``2 atan t - theta(s)`` in the box (and, on a turning piece, of the body-frame deviation
``R(-theta(s))(X - p(s))``) is decided with 50-digit mpmath, and a sample within 1e-35 of a
bound is discarded (a placement angle is admitted exactly: ``|2 atan t| <= 2|t|``).

The pairs and the canonical polygons they are numbered on (flat vertices removed,
abutting obstacles of one part fused: docs/model.md) are taken from the identification's
scene (only for their numbering); the oracle checks that numbering against its own
flat-vertex removal and, for a fused obstacle, that the canonical polygon has the parts'
total area and their vertices. The oracle catches these faults planted in dominance.py:
the depth's upper end used for its lower one, the inside test of the partner skipped
(caught by the non-convex arch over a step), a requirement admitted with the depth down
to -1.
"""

from __future__ import annotations

import math
import random
from fractions import Fraction

import pytest
from flint import fmpq
from mpmath.ctx_mp import MPContext

from exactgeo import CertifiedFloats, Interval, Q
from pathval.contacts.features import VERTEX_EDGE, BasicContact
from pathval.contacts.scene import scene_data
from pathval.task.loader import parse_task
from pathval.tube.dominance import certainly_overlapping, contact_relations
from pathval.tube.shave import identify_box, shave

M = MPContext()  # a context of its own: 50 digits, the global mpmath untouched
M.dps = 50
_MARGIN = M.mpf("1e-35")
_ZERO = fmpq(0)


# ---------------------------------------------------------------- exact oracle geometry

def _f(x) -> fmpq:
    """An exact rational from an int, a decimal string, a Fraction or an fmpq."""
    if isinstance(x, fmpq):
        return x
    fr = Fraction(x)
    return fmpq(fr.numerator, fr.denominator)


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def _area2(poly):
    n = len(poly)
    return sum(_cross(*poly[k], *poly[(k + 1) % n]) for k in range(n))


def _convex_ccw(poly) -> bool:
    n = len(poly)
    for k in range(n):
        (x0, y0), (x1, y1), (x2, y2) = poly[k - 1], poly[k], poly[(k + 1) % n]
        if not _cross(x1 - x0, y1 - y0, x2 - x1, y2 - y1) > 0:
            return False
    return True


def _without_flat(poly):
    """The polygon without its flat vertices (on the open segment of its neighbours)."""
    pts = list(poly)
    changed = True
    while changed and len(pts) > 3:
        changed = False
        for k in range(len(pts)):
            (x0, y0), (x1, y1), (x2, y2) = pts[k - 1], pts[k], pts[(k + 1) % len(pts)]
            if _cross(x1 - x0, y1 - y0, x2 - x0, y2 - y0) == 0 and \
                    (x1 - x0) * (x2 - x1) + (y1 - y0) * (y2 - y1) > 0:
                del pts[k]
                changed = True
                break
    return pts


def _overlap_area2(P, C):
    """Twice the area of ``P ∩ C`` for a simple CCW polygon P and a convex CCW polygon C
    (exact Sutherland-Hodgman: clipping by each of C's inner half-planes keeps the winding
    number of P inside it, so the shoelace area of the result is the intersection's)."""
    out = list(P)
    n = len(C)
    for k in range(n):
        (ax, ay), (bx, by) = C[k], C[(k + 1) % n]
        ex, ey = bx - ax, by - ay
        src, out = out, []
        m = len(src)
        for q in range(m):
            p0, p1 = src[q - 1], src[q]
            s0 = _cross(ex, ey, p0[0] - ax, p0[1] - ay)
            s1 = _cross(ex, ey, p1[0] - ax, p1[1] - ay)
            if (s0 >= 0) != (s1 >= 0):
                w = s0 / (s0 - s1)
                out.append((p0[0] + w * (p1[0] - p0[0]), p0[1] + w * (p1[1] - p0[1])))
            if s1 >= 0:
                out.append(p1)
        if len(out) < 3:
            return _ZERO
    return _area2(out)


def _interiors_overlap(P, C) -> bool:
    """Whether the interiors of the object P (simple) and the obstacle C (convex) meet."""
    return _overlap_area2(P, C) > 0


def _rational_rotation(t):
    """cos and sin of ``2 atan t`` (exact rationals)."""
    d = 1 + t * t
    return (1 - t * t) / d, 2 * t / d


def _mp(q: fmpq):
    return M.mpf(int(q.p)) / int(q.q)


def _to_q(x) -> fmpq:
    return fmpq(int(M.nint(x * 2 ** 80)), 2 ** 80)


def _inside(v, lo, hi) -> bool:
    """``lo <= v <= hi`` for a 50-digit mpmath value, refused within the margin of a bound
    (so admitted only when certainly inside)."""
    return _mp(lo) + _MARGIN < v < _mp(hi) - _MARGIN


def _on_segment(p, a, b) -> bool:
    ex, ey = b[0] - a[0], b[1] - a[1]
    rx, ry = p[0] - a[0], p[1] - a[1]
    return _cross(ex, ey, rx, ry) == 0 and 0 <= ex * rx + ey * ry <= ex * ex + ey * ey


# ---------------------------------------------------------------- the generated tasks

def _rot_str(alpha, pts):
    """The points turned by the float angle alpha, as decimal strings (rational)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    if alpha == 0:
        return [[str(x), str(y)] for x, y in pts]
    return [[repr(ca * x - sa * y), repr(sa * x + ca * y)] for x, y in pts]


OBJECTS = {  # body frames: the bottom edge on y = 0, CCW
    "rect": [(-14, 0), (14, 0), (14, 5), (-14, 5)],
    "trapezoid": [(-6, 0), (6, 0), (3, 4), (-3, 4)],
    "inverted trapezoid": [(-3, 0), (3, 0), (6, 4), (-6, 4)],
    "triangle": [(-5, 0), (5, 0), (0, 6)],
    "hexagon": [(-4, 0), (4, 0), (6, 3), (4, 6), (-4, 6), (-6, 3)],
    "rect with a flat vertex": [(-14, 0), (0, 0), (14, 0), (14, 5), (-14, 5)],
    # not convex: an arch whose right leg hangs 2 below the left one (the step scene only)
    "arch": [(-10, 0), (-8, 0), (-8, 4), (8, 4), (8, -2), (10, -2), (10, 6), (-10, 6)],
}


def _scene(kind, obj):
    """``(obstacles, nominal (x, y, theta) as floats, slide (dx, dy) as strings)`` of a
    scene: the object's bottom edge flush on the floor at the nominal configuration."""
    xs = [x for x, _ in obj]
    if kind.startswith("floor") and kind != "floor with a flat vertex":
        alpha = float(kind.split()[1])
        floor = _rot_str(alpha, [(-60, -20), (60, -20), (60, 0), (-60, 0)])
        slide = ("1", "0") if alpha == 0 else (repr(math.cos(alpha)), repr(math.sin(alpha)))
        return [{"name": "floor", "vertices": floor}], (0.0, 0.0, alpha), slide
    if kind == "chamfered floor":
        x0 = 12 - max(xs) + 3  # the right corner overhangs the chamfer by 3
        floor = [[-60, -20], [60, -20], [60, -3], [12, 0], [-60, 0]]
        return ([{"name": "floor", "vertices": floor}],
                (float(x0), 0.0, 0.0), ("1", "0"))
    if kind == "step":  # the right corner (the arch: its long leg) beyond the floor's end
        return ([{"name": "floor", "vertices": [[-60, -20], [12, -20], [12, 0], [-60, 0]]}],
                (float(12 - max(xs) + 3), 0.0, 0.0), ("-1", "0"))
    if kind == "corner":
        xm = max(xs)
        return ([{"name": "floor", "vertices": [[-60, -20], [xm, -20], [xm, 0], [-60, 0]]},
                 {"name": "wall", "vertices": [[xm, 0], [xm + 35, 0], [xm + 35, 60], [xm, 60]]}],
                (0.0, 0.0, 0.0), ("-1", "0"))
    if kind == "fused floor":
        return ([{"name": "left", "vertices": [[-60, -20], [0, -20], [0, 0], [-60, 0]]},
                 {"name": "right", "vertices": [[0, -20], [60, -20], [60, 0], [0, 0]]}],
                (20.0, 0.0, 0.0), ("1", "0"))
    if kind == "floor with a flat vertex":
        floor = [[-60, -20], [0, -20], [60, -20], [60, 0], [-60, 0]]
        return ([{"name": "floor", "vertices": floor}],
                (0.0, 0.0, 0.0), ("1", "0"))
    raise ValueError(kind)


SCENES = ("floor 0", "floor 0.2", "floor -0.5", "floor 0.218", "chamfered floor", "step",
          "corner", "fused floor", "floor with a flat vertex")

UNCERTAINTY = {  # (object tolerance, obstacle tolerance, placement or None)
    "exact": ("0", "0", None),
    "object tolerance": ("0.001", "0", None),
    "obstacle tolerance": ("0", "0.001", None),
    "placement": ("0", "0", {"x": "0.01", "y": "0.01", "theta": "0.001"}),
    "placement about (30, -10)": ("0", "0", {"x": "0.005", "y": "0.005", "theta": "0.0005",
                                             "origin": [30, -10]}),
    "all": ("0.0005", "0.0005", {"x": "0.003", "y": "0.003", "theta": "0.0003"}),
}

THETAS = (("0.001", "0.002"), ("-0.002", "-0.001"), ("0", "0.002"), ("-0.002", "0"),
          ("-0.001", "0.001"), ("0.004", "0.01"), ("-0.03", "-0.01"), ("0.0005", "0.05"))
DXS = (("-0.16", "0.16"), ("0.3", "0.7"), ("-0.02", "0.02"))
DYS = (("-0.035", "0.035"), ("-0.3", "0.05"), ("-0.6", "0.6"), ("0", "0.02"))
PIECES = ("point", "slide", "turn", "slide and turn")


class Case:
    """One (task, box, piece, pairs) of the oracle, with its exact model."""

    def __init__(self, obj_name, scene, unc, theta, dx, dy, piece, mode):
        self.label = (f"{obj_name} | {scene} | {unc} | dθ {theta} dx {dx} dy {dy} | {piece} | "
                      f"{mode}")
        objv = OBJECTS[obj_name]
        obstacles, nominal, slide = _scene(scene, objv)
        otol, btol, pl = UNCERTAINTY[unc]
        for o in obstacles:
            o["tolerance"] = btol
            if pl is not None:
                o["placement"] = dict(pl)
        x, y, th = nominal
        self.qa = (_f(repr(x)), _f(repr(y)), _f(repr(th)))
        qb = None
        if piece in ("slide", "slide and turn"):
            qb = (self.qa[0] + _f(slide[0]), self.qa[1] + _f(slide[1]),
                  self.qa[2])
        if piece in ("turn", "slide and turn"):
            qb = (qb or self.qa)[:2] + (self.qa[2] + fmpq(3, 1000),)
        self.qb = qb
        self.box = tuple((_f(lo), _f(hi)) for lo, hi in (dx, dy, theta))
        self.mode = mode
        self.data = {
            "name": "dominance-oracle",
            "object": {"vertices": [[str(a), str(b)] for a, b in objv], "tolerance": otol},
            "obstacle": obstacles,
            "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
            "path": {"configurations": [[x, y, th]], "step": "1"},
        }
        self.task = parse_task(self.data, source=self.label)
        # the oracle's own model of the drawn task (exact, from the dict)
        self.obj_tol = _f(otol)
        self.drawn_object = [(_f(a), _f(b)) for a, b in objv]
        self.drawn_obstacles = {o["name"]: [(_f(a), _f(b)) for a, b in o["vertices"]]
                                for o in obstacles}
        self.obs_tol = _f(btol)
        self.placement = None if pl is None else (
            _f(pl["x"]), _f(pl["y"]), _f(pl["theta"]),
            tuple(_f(v) for v in pl.get("origin", (0, 0))))

    def ibox(self):
        return tuple(Interval(Q(lo), Q(hi)) for lo, hi in self.box)

    def relations(self):
        """``(pairs, dropped, requires)`` of the code, and the canonical model the pairs
        are numbered on (checked here against the oracle's own reading of the dict)."""
        box = self.ibox()
        td = scene_data(self.task, CertifiedFloats)
        canon = td.task
        obj = [(_f(a), _f(b)) for a, b in canon.object.vertices]
        assert obj == _without_flat(self.drawn_object), self.label
        obstacles = {}
        for o in canon.obstacles:
            poly = [(_f(a), _f(b)) for a, b in o.vertices]
            if o.name in self.drawn_obstacles and len(canon.obstacles) == len(self.drawn_obstacles):
                assert poly == _without_flat(self.drawn_obstacles[o.name]), self.label
            else:  # fused: the parts' area, vertices among theirs
                parts = self.drawn_obstacles.values()
                assert _area2(poly) == sum(_area2(p) for p in parts), self.label
                assert all(v in [w for p in parts for w in p] for v in poly), self.label
            obstacles[o.name] = poly
        self.object, self.obstacles = obj, obstacles
        if self.mode == "identified pairs":
            (idf, _, _), = identify_box(self.task, [box], [(self.qa, self.qb)], (0, 0, 0))
            pairs = list(idf.pairs)
        else:  # every vertex-edge pair: a superset of any identification
            pairs = [(BasicContact(VERTEX_EDGE, i, name, g), None)
                     for name, poly in obstacles.items() for g in range(len(poly))
                     for i in range(len(obj))]
        dropped, requires = contact_relations(self.task, box, self.qa, self.qb, pairs)
        return pairs, dropped, requires


def _all_cases():
    out = []
    for obj in OBJECTS:
        for scene in SCENES if obj != "arch" else ("step",):
            for unc in UNCERTAINTY:
                out.append((obj, scene, unc))
    return out


#: Cases that certainly relate pairs (a flush block on a flat floor, in a corner, on a
#: tilted floor; the turn straddling or beside the flush angle), always checked; the one
#: with a flat object vertex is the block of
#: test_flat_object_vertex_shave_keeps_an_actual_configuration.
CORE = (
    ("rect", "floor 0", "exact", ("0", "0.002"), ("-0.16", "0.16"), ("-0.035", "0.035"), "point",
     "every pair"),
    ("rect", "floor 0", "exact", ("-0.002", "0"), ("-0.02", "0.02"), ("0", "0.02"), "slide",
     "identified pairs"),
    ("rect", "corner", "exact", ("0", "0.002"), ("-0.16", "0.16"), ("0", "0.02"), "point",
     "identified pairs"),
    ("hexagon", "corner", "exact", ("-0.002", "0"), ("-0.02", "0.02"), ("-0.035", "0.035"),
     "turn", "every pair"),
    ("trapezoid", "floor 0", "exact", ("-0.001", "0.001"), ("-0.16", "0.16"), ("0", "0.02"),
     "slide", "every pair"),
    ("rect", "floor 0.218", "exact", ("0.001", "0.002"), ("-0.16", "0.16"), ("-0.035", "0.035"),
     "point", "every pair"),
    ("rect", "floor -0.5", "all", ("-0.03", "-0.01"), ("-0.02", "0.02"), ("-0.6", "0.6"),
     "slide and turn", "every pair"),
    ("inverted trapezoid", "floor 0.2", "placement", ("0.004", "0.01"), ("-0.16", "0.16"),
     ("-0.3", "0.05"), "point", "every pair"),
    ("rect", "corner", "exact", ("0.001", "0.002"), ("-0.16", "0.16"), ("-0.035", "0.035"),
     "point", "every pair"),
    ("trapezoid", "floor 0.2", "object tolerance", ("0.001", "0.002"), ("-0.16", "0.16"),
     ("-0.035", "0.035"), "slide", "every pair"),
    ("triangle", "floor 0", "exact", ("0", "0.002"), ("-0.02", "0.02"), ("-0.035", "0.035"),
     "turn", "every pair"),
    ("rect with a flat vertex", "corner", "exact", ("-0.002", "0"), ("-0.16", "0.16"),
     ("0", "0.02"), "point", "identified pairs"),
    ("arch", "step", "exact", ("-0.001", "0.001"), ("-0.16", "0.16"), ("-0.035", "0.035"),
     "point", "every pair"),
    ("arch", "step", "object tolerance", ("-0.01", "-0.004"), ("-0.16", "0.16"), ("-0.3", "0.05"),
     "slide", "every pair"),
    ("hexagon", "floor 0.218", "placement about (30, -10)", ("0.004", "0.01"), ("-0.16", "0.16"),
     ("-0.3", "0.05"), "point", "every pair"),
)


def _draw_cases(rng, n):
    """The core cases and n cases drawn from the product (the flat-vertex and fused
    scenes among them)."""
    base = _all_cases()
    cases = [Case(*c) for c in CORE]
    for _ in range(n):
        obj, scene, unc = rng.choice(base)
        cases.append(Case(obj, scene, unc, rng.choice(THETAS), rng.choice(DXS), rng.choice(DYS),
                          rng.choice(PIECES), rng.choice(("identified pairs", "every pair"))))
    return cases


# ---------------------------------------------------------------- realizations

def _pick(rng, lo, hi, den=1 << 20):
    """A rational in [lo, hi]: an end a fifth of the time each, else a random point."""
    u = rng.random()
    if u < 0.2:
        return lo
    if u < 0.4:
        return hi
    return lo + (hi - lo) * fmpq(rng.randrange(den + 1), den)


class Realization:
    """A piece point, a body angle, a reference position and every displaced vertex."""

    def __init__(self, case, rng):
        self.case = case
        qa, qb = case.qa, case.qb
        self.s = _ZERO if qb is None else _pick(rng, _ZERO, fmpq(1))
        qb = qa if qb is None else qb
        self.ps = tuple(qa[k] + self.s * (qb[k] - qa[k]) for k in range(3))  # p(s), theta(s)
        self._trig = None  # mpmath cos, sin of theta(s)
        (xlo, xhi), (ylo, yhi), (tlo, thi) = case.box
        ths = self.ps[2]
        # the body angle psi = 2 atan t: exactly 0 when the box allows it, else near a target
        if tlo <= -ths <= thi and rng.random() < 0.35:
            self.t = _ZERO
        else:  # near an end of the box, not beyond it
            w = (thi - tlo) / 10 ** 9
            target = float(ths + _pick(rng, tlo + w, thi - w))
            self.t = _f(Fraction(math.tan(target / 2)).limit_denominator(10 ** 12))
        self.c, self.sn = _rational_rotation(self.t)
        self.dth = 2 * M.atan(_mp(self.t)) - _mp(ths)
        self.angle_ok = (self.t == 0 and tlo <= -ths <= thi) or _inside(self.dth, tlo, thi)
        dx, dy = _pick(rng, xlo, xhi), _pick(rng, ylo, yhi)
        self.X = self._world(dx, dy)
        tol = case.obj_tol
        self.obj_off = [(_pick(rng, -tol, tol), _pick(rng, -tol, tol)) for _ in case.object]
        self.body = [(x + u, y + w) for (x, y), (u, w) in zip(case.object, self.obj_off)]
        self.obstacles, self.obs_draw = {}, {}
        for name, poly in case.obstacles.items():
            bt = case.obs_tol
            off = [(_pick(rng, -bt, bt), _pick(rng, -bt, bt)) for _ in poly]
            placed = [(x + u, y + w) for (x, y), (u, w) in zip(poly, off)]
            draw = (off, None)
            if case.placement is not None:
                px, py, pt, (ox, oy) = case.placement
                tp = _pick(rng, -pt / 2, pt / 2)  # |2 atan tp| <= 2 |tp| <= pt
                sx, sy = _pick(rng, -px, px), _pick(rng, -py, py)
                cp, sp = _rational_rotation(tp)
                placed = [(ox + cp * (x - ox) - sp * (y - oy) + sx,
                           oy + sp * (x - ox) + cp * (y - oy) + sy) for x, y in placed]
                draw = (off, (tp, sx, sy))
            self.obstacles[name], self.obs_draw[name] = placed, draw

    def _world(self, dx, dy):
        """p(s) + R(theta(s)) (dx, dy), exact when theta(s) = 0, else rounded to 2^-80."""
        px, py, ths = self.ps
        if ths == 0:
            return (px + dx, py + dy)
        if self._trig is None:
            self._trig = (M.cos(_mp(ths)), M.sin(_mp(ths)))
        c, s = self._trig
        return (px + _to_q(c * _mp(dx) - s * _mp(dy)), py + _to_q(s * _mp(dx) + c * _mp(dy)))

    def in_box(self, X) -> bool:
        """Whether the reference position X is ``p(s) + R(theta(s)) delta`` with delta_xy in
        the box (exact when theta(s) = 0)."""
        (xlo, xhi), (ylo, yhi), _ = self.case.box
        px, py, ths = self.ps
        if ths == 0:
            return xlo <= X[0] - px <= xhi and ylo <= X[1] - py <= yhi
        # a float screen only rejects (a sample lost, never one admitted), mpmath admits
        cf, sf = math.cos(float(ths)), math.sin(float(ths))
        fx, fy = float(X[0] - px), float(X[1] - py)
        u, v = cf * fx + sf * fy, -sf * fx + cf * fy
        if not (float(xlo) - 1e-9 < u < float(xhi) + 1e-9
                and float(ylo) - 1e-9 < v < float(yhi) + 1e-9):
            return False
        if self._trig is None:
            self._trig = (M.cos(_mp(ths)), M.sin(_mp(ths)))
        c, s = self._trig
        ex, ey = _mp(X[0] - px), _mp(X[1] - py)
        return _inside(c * ex + s * ey, xlo, xhi) and _inside(-s * ex + c * ey, ylo, yhi)

    def vertices(self, X):
        c, s = self.c, self.sn
        return [(X[0] + c * x - s * y, X[1] + s * x + c * y) for x, y in self.body]

    def touching(self, i, name, g):
        """A reference position in the box at which object vertex i lies exactly on the
        line of edge g of obstacle ``name``, or None (moved along the edge normal, the
        world axes or the body axes, the first that stays in the box)."""
        poly = self.obstacles[name]
        (ax, ay), (bx, by) = poly[g], poly[(g + 1) % len(poly)]
        ex, ey = bx - ax, by - ay
        vx, vy = self.vertices(self.X)[i]
        gap = _cross(ex, ey, vx - ax, vy - ay)
        dirs = ((-ey, ex), (fmpq(1), _ZERO), (_ZERO, fmpq(1)), (self.c, self.sn),
                (-self.sn, self.c))
        for d in dirs:
            k = _cross(ex, ey, *d)
            if k == 0:
                continue
            lam = -gap / k
            X = (self.X[0] + lam * d[0], self.X[1] + lam * d[1])
            if self.in_box(X):
                return X
        return None

    def describe(self, X):
        return (f"s = {self.s}, body angle 2 atan({self.t}) (dθ = {M.nstr(self.dth, 20)}), "
                f"reference point {X} (theta(s) = {self.ps[2]}), object vertex offsets "
                f"{self.obj_off}, obstacles (vertex offsets, placement (t, sx, sy)) "
                f"{self.obs_draw}; realized object {self.vertices(X)}, obstacles {self.obstacles}")


class Tally:
    def __init__(self):
        self.cases = self.related = self.dropped = self.requires = 0
        self.drop_touch = self.req_touch = self.req_partner = self.req_overlap = 0
        self.skipped = self.off_segment = 0
        self.drop_exercised, self.req_exercised = set(), set()
        self.failures = []


def _check_case(case, rng, attempts, tally):
    """Build touching realizations for every related pair of ``case`` and check them: up
    to ``attempts`` per pair, a pair given up after 8 realizations where it cannot touch
    within the box."""
    pairs, dropped, requires = case.relations()
    tally.cases += 1
    if not dropped and not requires:
        return
    tally.related += 1
    tally.dropped += len(dropped)
    tally.requires += len(requires)
    tries = {k: 0 for k in sorted(dropped | set(requires))}
    done = {k: 0 for k in tries}
    for _ in range(4 * attempts):
        alive = [k for k in tries if done[k] < attempts and (done[k] > 0 or tries[k] < 8)]
        if not alive:
            break
        r = Realization(case, rng)
        if not r.angle_ok or not _area2(r.body) > 0 or \
                not all(_convex_ccw(p) for p in r.obstacles.values()):
            tally.skipped += 1
            continue
        for k in alive:
            tries[k] += 1
            ct = pairs[k][0]
            i, name, g = ct.object_feature, ct.obstacle, ct.obstacle_feature
            X = r.touching(i, name, g)
            if X is None:
                continue
            V = r.vertices(X)
            poly = r.obstacles[name]
            if not _on_segment(V[i], poly[g], poly[(g + 1) % len(poly)]):
                tally.off_segment += 1  # on the line only: no contact of the pair
                continue
            done[k] += 1
            overlap = any(_interiors_overlap(V, p) for p in r.obstacles.values())
            if k in dropped:
                tally.drop_touch += 1
                tally.drop_exercised.add((case.label, k))
                if not overlap:
                    tally.failures.append(
                        f"DROPPED pair {k} ({ct.describe()}) touches without overlap: case "
                        f"[{case.label}] box {case.box} piece {case.qa} -> {case.qb}; "
                        f"{r.describe(X)}")
                continue
            tally.req_touch += 1
            tally.req_exercised.add((case.label, k))
            if overlap:
                tally.req_overlap += 1
                continue
            for j in requires[k]:
                cj = pairs[j][0]
                pj = r.obstacles[cj.obstacle]
                gj = cj.obstacle_feature
                if not _on_segment(V[cj.object_feature], pj[gj], pj[(gj + 1) % len(pj)]):
                    tally.failures.append(
                        f"pair {k} ({ct.describe()}) REQUIRES pair {j} ({cj.describe()}), "
                        f"but touches alone: case [{case.label}] box {case.box} piece "
                        f"{case.qa} -> {case.qb}; {r.describe(X)}")
                    break
            else:
                tally.req_partner += 1


def _run(seed, n_cases, attempts):
    rng = random.Random(seed)
    tally = Tally()
    for case in _draw_cases(rng, n_cases):
        _check_case(case, rng, attempts, tally)
    return tally


def _summary(t):
    return (f"{t.cases} cases, {t.related} with relations ({t.dropped} dropped, {t.requires} "
            f"requires); touching realizations: {t.drop_touch} of dropped pairs "
            f"({len(t.drop_exercised)} pairs), {t.req_touch} of requiring pairs "
            f"({len(t.req_exercised)} pairs; {t.req_partner} with the partners touching, "
            f"{t.req_overlap} overlapping); {t.off_segment} off the edge, {t.skipped} skipped")


def _assert_sound(t):
    assert not t.failures, f"{len(t.failures)} counterexamples ({_summary(t)}):\n" + \
        "\n".join(t.failures[:5])


# ---------------------------------------------------------------- the tests

def test_dropped_and_required_pairs_against_touching_realizations():
    """Quick sweep: touching realizations of every dropped pair overlap an obstacle, and
    every realization of a requiring pair that touches without overlap has its partners
    touching. Fails if a pair claimed never to act touches without overlap in some
    realization (or a claimed partner is off its edge), or if fewer than 500 touching
    realizations, 6 dropped pairs, 3 requiring pairs or 50 touches of a requiring pair
    without overlap (its partners then on their edges) are exercised (a vacuous pass)."""
    t = _run(11, 8, 60)
    print(_summary(t))
    _assert_sound(t)
    assert t.drop_touch + t.req_touch >= 500, _summary(t)
    assert len(t.drop_exercised) >= 6 and len(t.req_exercised) >= 3, _summary(t)
    assert t.req_partner >= 50, _summary(t)


@pytest.mark.slow
def test_dropped_and_required_pairs_wide_sweep():
    """As the quick sweep, over the core cases and 500 drawn ones, up to 80 touching
    realizations per related pair. Fails on any counterexample, or with fewer than 5000
    touching realizations, 50 dropped and 5 requiring pairs, or 100 touches of a requiring
    pair without overlap exercised."""
    t = _run(2027, 500, 80)
    print(_summary(t))
    _assert_sound(t)
    assert t.drop_touch + t.req_touch >= 5000, _summary(t)
    assert len(t.drop_exercised) >= 50 and len(t.req_exercised) >= 5, _summary(t)
    assert t.req_partner >= 100, _summary(t)


def test_flat_object_vertex_is_numbered_canonically():
    """A block drawn with a flat vertex in its bottom edge (canonical vertices 0 = (-14, 0),
    1 = (14, 0)) turned clockwise by dθ in [-0.002, -0.001] on a flat floor: its right
    corner (canonical vertex 1) is the lower one, so it touches the floor alone at
    dy = -14 sin dθ ~ 0.02 (in the box) and must not be dropped; the left corner is the
    one that cannot touch. Fails if the pairs' canonical numbers are read on the drawn
    polygon."""
    case = Case("rect with a flat vertex", "floor 0", "exact", ("-0.002", "-0.001"),
                ("-0.1", "0.1"), ("-0.01", "0.03"), "point", "every pair")
    pairs, dropped, requires = case.relations()
    idx = {(ct.object_feature, ct.obstacle, ct.obstacle_feature): k
           for k, (ct, _) in enumerate(pairs)}
    # the geometry: at dθ = 2 atan(-3/4000) the right corner on y = 0, the left above it
    t = fmpq(-3, 4000)
    c, s = _rational_rotation(t)
    dy = -14 * s
    V = [(c * x - s * y, dy + s * x + c * y) for x, y in case.object]
    assert V[1][1] == 0 and all(v[1] > 0 for k, v in enumerate(V) if k != 1)  # no overlap
    assert case.box[1][0] <= dy <= case.box[1][1]  # dx = 0 and the angle are in the box too
    assert _mp(case.box[2][0]) < 2 * M.atan(_mp(t)) < _mp(case.box[2][1])
    assert idx[(1, "floor", 2)] not in dropped, "a corner that touches alone was dropped"


def test_flat_object_vertex_shave_keeps_an_actual_configuration():
    """The consequence in the tube's C-surface contraction (shave with ``touching``): the
    block of test_flat_object_vertex_is_numbered_canonically in a corner (floor top y = 0,
    wall x >= 14), box dx [-0.16, 0.16], dy [0, 0.02], dθ [-0.002, 0]. At δ = (-1/10,
    -14 sin ψ, ψ), ψ = 2 atan(-1/2000), its right corner is on the floor and every other
    vertex strictly above the floor and left of the wall (exact): an actual configuration
    in contact, which the shaved box must keep (it does for the block drawn without the
    flat vertex, the same point set). Fails if the contraction cuts it away."""
    t = fmpq(-1, 2000)
    c, s = _rational_rotation(t)
    dx, dy = fmpq(-1, 10), -14 * s
    block = [(-14, 0), (14, 0), (14, 5), (-14, 5)]
    V = [(dx + c * x - s * y, dy + s * x + c * y) for x, y in block]
    assert V[1][1] == 0 and all(y > 0 for k, (_, y) in enumerate(V) if k != 1)
    assert all(x < 14 for x, _ in V) and 0 <= dy <= fmpq(1, 50)
    psi = 2 * M.atan(_mp(t))
    for drawn in ("rect", "rect with a flat vertex"):
        case = Case(drawn, "corner", "exact", ("-0.002", "0"), ("-0.16", "0.16"), ("0", "0.02"),
                    "point", "identified pairs")
        out = shave(case.task, case.ibox(), case.qa, touching=True)
        assert out is not None, drawn
        assert out[0].lo <= dx <= out[0].hi and out[1].lo <= dy <= out[1].hi, (drawn, out)
        assert _mp(out[2].lo) <= psi <= _mp(out[2].hi), (drawn, out)


def _tilted_block(alpha, theta, exact_flush=False):
    """``(task, box, q, pairs)``: a 28 x 5 block flush on a floor tilted by alpha, box dθ =
    theta, pairs (vertex 0, floor top), (vertex 1, floor top). ``exact_flush``: the floor
    and the block's body frame both turned by the rational rotation of angle 2 atan(t)
    ~ alpha (the block is exactly flush at θ = 0); else the floor turned by the float
    angle and the block at the nominal angle alpha (the proof's setting)."""
    block = [(-14, 0), (14, 0), (14, 5), (-14, 5)]
    floor = [(-60, -20), (60, -20), (60, 0), (-60, 0)]
    if exact_flush:
        c, s = _rational_rotation(_f(Fraction(math.tan(alpha / 2)).limit_denominator(1000)))
        turn = lambda pts: [[str(c * x - s * y), str(s * x + c * y)] for x, y in pts]  # noqa: E731
        objv, floorv, q = turn(block), turn(floor), (Q(0), Q(0), Q(0))
    else:
        objv = [[str(x), str(y)] for x, y in block]
        floorv, q = _rot_str(alpha, floor), (Q(0), Q(0), Q(repr(alpha)))
    task = parse_task({
        "name": "tilted-flush", "object": {"vertices": objv},
        "obstacle": [{"name": "floor", "vertices": floorv}],
        "control": {"damping": {"b": "1", "b_theta": "1000"}, "friction": "0.5"},
        "path": {"configurations": [[0, 0, 0]], "step": "1"}}, source="tilted-flush")
    box = (Interval(Q("-0.16"), Q("0.16")), Interval(Q("-0.035"), Q("0.035")),
           Interval(Q(theta[0]), Q(theta[1])))
    pairs = [(BasicContact(VERTEX_EDGE, i, "floor", 2), None) for i in (0, 1)]
    return task, box, q, pairs


def _lower_corner(task, q_theta, dtheta):
    """Which of the bottom corners (0 or 1) is deeper across the floor's top edge (edge 2)
    at the body angle q_theta + dtheta (mpmath, 50 digits), and by how much."""
    (x0, y0), (x1, y1) = [(_mp(_f(a)), _mp(_f(b))) for a, b in task.object.vertices[:2]]
    fv = [(_mp(_f(a)), _mp(_f(b))) for a, b in task.obstacles[0].vertices]
    ex, ey = fv[3][0] - fv[2][0], fv[3][1] - fv[2][1]
    a = _mp(_f(q_theta)) + M.mpf(dtheta)
    c, s = M.cos(a), M.sin(a)
    dx, dy = c * (x0 - x1) - s * (y0 - y1), s * (x0 - x1) + c * (y0 - y1)
    depth = ex * dy - ey * dx  # > 0: corner 0 deeper (inside is to the left of the edge)
    return (0 if depth > 0 else 1), depth


@pytest.mark.parametrize("alpha", [0.218, -0.218])
def test_tilted_floor_higher_corner_is_dropped(alpha):
    """A block flush on a floor tilted by ±0.218, turned by dθ in [0.001, 0.002]
    (counter-clockwise relative to the floor): corner 0 (left) is lower by 28 sin dθ
    > 0.028 across the floor line, so corner 1 touches only while corner 0 penetrates:
    pair 1 dropped, pair 0 kept; mirrored for dθ in [-0.002, -0.001]. Fails if the lower
    corner were dropped or the higher one kept."""
    for theta, low in ((("0.001", "0.002"), 0), (("-0.002", "-0.001"), 1)):
        task, box, q, pairs = _tilted_block(alpha, theta)
        for d in (theta[0], theta[1]):
            who, depth = _lower_corner(task, q[2], d)
            assert who == low and abs(depth) > 120 * 28 * 0.0009
        dropped, requires = contact_relations(task, box, q, None, pairs)
        assert dropped == {1 - low} and not requires


def test_flat_floor_straddling_zero_requires_the_lower_corner():
    """A block flush on a flat floor, dθ in [0, 0.002]: at dθ = 0 both corners touch, for
    dθ > 0 corner 0 is lower, so corner 1 touches only together with corner 0 (pair 1
    requires pair 0) and neither is dropped; mirrored for [-0.002, 0]. Fails if a corner
    that can touch were dropped or the relation were missing or reversed."""
    for theta, low in ((("0", "0.002"), 0), (("-0.002", "0"), 1)):
        task, box, q, pairs = _tilted_block(0.0, theta)
        assert _lower_corner(task, q[2], theta[1] if low == 0 else theta[0])[0] == low
        assert _lower_corner(task, q[2], 0)[1] == 0
        dropped, requires = contact_relations(task, box, q, None, pairs)
        assert not dropped and requires == {1 - low: {low}}


@pytest.mark.parametrize("alpha", [0.218, -0.218])
def test_tilted_floor_straddling_zero_never_claims_a_false_relation(alpha):
    """A block exactly flush (rational rotation) on a floor tilted by ±0.218, dθ in
    [0, 0.002]: at dθ = 0 both corners touch, so neither pair may be dropped, and corner 0
    touches alone for dθ > 0, so pair 0 may not require pair 1. Fails on a false claim."""
    task, box, q, pairs = _tilted_block(alpha, ("0", "0.002"), exact_flush=True)
    assert _lower_corner(task, 0, 0)[1] == 0 and _lower_corner(task, 0, "0.001")[0] == 0
    dropped, requires = contact_relations(task, box, q, None, pairs)
    assert not dropped and 0 not in requires


@pytest.mark.xfail(strict=True, reason="incomplete, not unsound: on a tilted edge the depth "
                   "cross(a, R(θ) d) is evaluated term by term, so its cos terms do not cancel "
                   "and its lower end is below 0 (the relation is proven on axis-aligned edges)")
@pytest.mark.parametrize("alpha", [0.218, -0.218])
def test_tilted_floor_straddling_zero_requires_the_lower_corner(alpha):
    """The geometry of the exactly flush tilted block, dθ in [0, 0.002]: corner 1 touches
    only together with corner 0 (pair 1 requires pair 0)."""
    task, box, q, pairs = _tilted_block(alpha, ("0", "0.002"), exact_flush=True)
    dropped, requires = contact_relations(task, box, q, None, pairs)
    assert requires == {1: {0}}


# ---------------------------------------------------------------- certainly_overlapping
@pytest.mark.slow  # 6 s
def test_certainly_overlapping_boxes_hold_no_actual_configuration():
    """``certainly_overlapping(task, box, qa, qb)`` claims every actual configuration of
    the box overlaps an obstacle. Against the exact oracle: the core cases' boxes pushed
    down into the obstacles by several depths; wherever the code says True, every drawn
    realization whose angle and reference point are in the box must overlap some
    obstacle (exact clipping area > 0). Fails if a box claimed empty holds a realization
    clear of every obstacle; also fails if the claim is never made (vacuous)."""
    rng = random.Random(23)
    claimed = checked = 0
    for spec in CORE:
        for depth in ("0.05", "0.3", "1", "3"):
            lo, hi = spec[5]
            d = _f(depth)
            dy = (str(_f(lo) - d), str(_f(hi) - d))
            case = Case(spec[0], spec[1], spec[2], spec[3], spec[4], dy, spec[6], spec[7])
            case.relations()  # the canonical model (object, obstacles) of the oracle
            if not certainly_overlapping(case.task, case.ibox(), case.qa, case.qb):
                continue
            claimed += 1
            for _ in range(40):
                r = Realization(case, rng)
                if not r.angle_ok or not r.in_box(r.X):
                    continue
                P = r.vertices(r.X)
                assert any(_interiors_overlap(P, C) for C in r.obstacles.values()), \
                    f"{case.label}: clear of every obstacle: {r.describe(r.X)}"
                checked += 1
    assert claimed >= 10 and checked >= 200, (claimed, checked)
