"""Batch Path-Evaluation in vectorised float interval arithmetic (certified).

:func:`evaluate_samples` runs the algorithm of :mod:`pathval.identification`,
:mod:`pathval.motion`, :mod:`pathval.corrective` and :mod:`pathval.evaluation` on a whole
discretized path at once, with :class:`exactgeo.floatintervals.FloatIntervalArray` in
place of exact rational intervals: the same formulas (``pathval.contacts._PoseFrame``,
``_vertex_edge``, ``_edge_vertex``; ``pathval.mechanics.contact_forms`` /
``mode_validity`` / ``region_label``; the margin E of ``pathval.corrective``), the same
parameter boxes, the same bisection (:meth:`pathval.contacts.ParameterBox.split`, level by
level, the same budgets and corner witnesses), vectorised over (configuration sample ×
basic contact) and over all the sub-boxes of one bisection level. The configuration class
is then decided by the shared :func:`pathval.evaluation.classify_configuration`; the
reasons are the exact path's texts.

Modes:

* ``"certified"`` (default). Float intervals rounded outward contain the exact
  enclosures' true values, so every certain float answer is a true answer:

  - *identification*: a candidate pair is dropped only when the float enclosure proves it
    cannot touch (certified bounding boxes first, then gap or along-edge position), so S
    contains every contact the exact path finds compatible; pairs that may touch are
    classified with the rules of :func:`pathval.identification.identify_contacts`; the
    collision status follows ``pathval.identification._collision_status`` (ported; its
    nominal-overlap test runs in floats, and where floats cannot decide it falls back to
    the exact ``_nominal_overlap``, with plain rationals when the rotation is exact).
    Those rules are not monotone in the touching pairs (a pair that may touch turns
    "every realization overlaps" into "treated as contact"), so where the status hangs on
    a pair that touches only within rounding of its float enclosure, the configuration
    goes to the exact :func:`pathval.identification.identify_contacts`;
  - *motion regions* and *error-corrective*: certified float labels; where the float
    answer stays undetermined without a witness and some decisive quantity lies within a
    relative distance 1e-10 of 0 (so the exact rationals might decide), the exact
    :func:`pathval.motion.motion_region` / :func:`pathval.corrective.error_corrective`
    is called for that (configuration, contact); otherwise −1 / UNDETERMINED with the
    exact path's reasons and witness semantics (a witness is two parameter boxes with
    different certain labels).

  Guarantee: certified, never wrong. Every float enclosure contains the exact path's
  enclosure (same formulas; outward rounding; sine/cosine ranges widened by 2^-27 of their
  width, more than the padding of exactgeo's arb ranges), so a certain float decision is
  one the exact path makes too, and S contains the exact S. The configuration class is
  the exact one or, where only exact arithmetic decides a tie and the thin test
  (THIN_RELATIVE) misses it, AMBIGUOUS (more conservative).
* ``"float"``: the same algorithm in plain round-to-nearest float64 (no outward rounding,
  numpy ``sin``/``cos``, no exact fallback). **Uncertified**: for benchmarks only.
* ``"exact"``: :func:`pathval.evaluation.evaluate_configuration` per sample.

Results are :class:`pathval.evaluation.ConfigurationResult` objects as the exact path
builds them; the ``ContactIdentification`` built on the way has an empty ``geometry``
dict (no exact enclosures are computed) and ``CorrectiveResult.margin`` is the exact
rational interval of the float margin.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from exactgeo import Interval, Q, Truth
from exactgeo.floatintervals import (
    SIGN_UNDETERMINED,
    TRUTH_FALSE,
    TRUTH_TRUE,
    TRUTH_UNDETERMINED,
    FloatIntervalArray,
    fmpq_to_float_up,
    truth_and,
    truth_or,
)

from . import identification as _ident
from .contacts import (
    EDGE_VERTEX,
    VERTEX_EDGE,
    BasicContact,
    ParameterBox,
    _edge_vector,
    body_pose_error_bound,
    parameter_box,
    polygon_vertex_convexity,
)
from .corrective import (DEFAULT_CORRECTIVE_BUDGET, corrective_verdict,
                         error_corrective)
from .errors import CertificationError, PathvalError
from .evaluation import (
    ConfigurationResult,
    ContactResult,
    classify_configuration,
    evaluate_configuration,
)
from .identification import COLLIDING as ST_COLLIDING
from .identification import ContactIdentification
from .motion import (DEFAULT_SPLIT_BUDGET, NOT_OCCURRING, MotionRegion, motion_region,
                     undecided_reason, witnessed_region)

__all__ = ["MODES", "THIN_RELATIVE", "FastpathStats", "evaluate_samples", "identify_samples"]

MODES = ("certified", "float", "exact")

#: A float-undetermined decision whose interval reaches past 0 by at most this fraction
#: of the magnitude of its terms is "thin": the exact rationals might decide it, so the
#: exact path is consulted (certified mode only).
THIN_RELATIVE = 1e-10

#: ... or by at most this much: exact zeros (a zero coordinate rotated by an exact
#: rotation) become subnormal-width intervals whose own magnitudes are no scale.
_THIN_ABSOLUTE = 1e-280

#: Samples per vectorised chunk.
_CHUNK = 512

_T, _F, _U = TRUTH_TRUE, TRUTH_FALSE, TRUTH_UNDETERMINED
_INF = math.inf


class FastpathStats:
    """Counters of one :func:`evaluate_samples` call (for benchmarks and tests):
    pairs examined, exact fallbacks of each kind, bisection rounds."""

    def __init__(self):
        self.samples = 0
        self.pairs = 0
        self.motion_items = 0
        self.corrective_items = 0
        self.exact_motion = 0
        self.exact_corrective = 0
        self.exact_overlap = 0
        self.exact_identify = 0
        self.rational_overlap = 0
        self.rounds = 0

    def as_dict(self) -> dict:
        return dict(vars(self))


# =========================================================================== arithmetics
class _PlainFloatArray(FloatIntervalArray):
    """Round-to-nearest bounds, numpy sin/cos: the uncertified "float" mode."""

    __slots__ = ()

    @staticmethod
    def _dn(x):
        return x

    @staticmethod
    def _upr(x):
        return x

    @classmethod
    def from_fmpq(cls, x):
        arr = np.asarray(x, dtype=object)
        out = np.empty(arr.shape, dtype=np.float64)
        flat = out.reshape(-1)
        for k, v in enumerate(arr.reshape(-1)):
            q = Q(v)
            flat[k] = int(q.p) / int(q.q)
        return cls._make(out, out.copy())

    def _sin_cos(self, method):
        lo, hi = self.lo, self.hi
        sl, sh = np.minimum(np.sin(lo), np.sin(hi)), np.maximum(np.sin(lo), np.sin(hi))
        cl, ch = np.minimum(np.cos(lo), np.cos(hi)), np.maximum(np.cos(lo), np.cos(hi))
        tp = 2 * math.pi

        def has(ph):
            return np.ceil((lo - ph) / tp) <= np.floor((hi - ph) / tp)

        sh = np.where(has(math.pi / 2), 1.0, sh)
        sl = np.where(has(-math.pi / 2), -1.0, sl)
        ch = np.where(has(0.0), 1.0, ch)
        cl = np.where(has(math.pi), -1.0, cl)
        return self._make(sl, sh), self._make(cl, ch)


#: Relative widening of every sine/cosine range enclosure (certified mode). The exact path
#: takes its ranges from exactgeo.intervals, whose arb union balls have 30-bit radii and so
#: exceed the true range by up to about 2^-30 of its width; widening ours by 2^-27 of the
#: width keeps each float enclosure a superset of the exact path's one, so that the float
#: path never decides where the exact one cannot (point angles need no widening: arb's
#: radius is ~2^-96 there, far inside our outward rounding).
_TRIG_PAD = 2.0**-27


def _sc(angles):
    s, c = angles._sin_cos("taylor")
    if angles._upr is _PlainFloatArray._upr:  # "float" mode: no widening
        return s, c
    return _pad(s), _pad(c)


def _pad(x):
    w = (x.hi - x.lo) * _TRIG_PAD
    return x._make(np.maximum(x.lo - w, -1.0), np.minimum(x.hi + w, 1.0))


def _rotate(cs, ax, ay):
    c, s = cs
    return c * ax - s * ay, s * ax + c * ay


def _inv(cs):
    return cs[0], -cs[1]


def _pos(x):
    return x.is_positive()


def _nonneg(x):
    return x.is_nonnegative()


def _in_edge(num, den):
    """Port of ``contacts._truth_in_edge``: is |num| <= den/2 (den > 0)?"""
    half = den * 0.5
    f = num.finite & half.finite
    false = f & ((num.lo > half.hi) | (num.hi < -half.hi))
    true = f & (num.hi <= half.lo) & (num.lo >= -half.lo)
    return np.where(false, _F, np.where(true, _T, _U)).astype(np.int8)


def _thin(x, scale) -> np.ndarray:
    """Undetermined, and within THIN_RELATIVE·scale of a certain answer (or non-finite)."""
    with np.errstate(invalid="ignore"):
        near = np.minimum(np.abs(x.lo), np.abs(x.hi)) <= THIN_RELATIVE * scale + _THIN_ABSOLUTE
        straddle = (x.lo <= 0) & (x.hi >= 0)
    return (straddle & near) | ~x.finite


class _Mag:
    """Magnitude arithmetic (|terms| add up) for the scales of the thin test."""

    __slots__ = ("m",)

    def __init__(self, m):
        self.m = m

    def __add__(self, o):
        return _Mag(self.m + _mv(o))

    __radd__ = __add__
    __sub__ = __add__
    __rsub__ = __add__

    def __mul__(self, o):
        return _Mag(self.m * _mv(o))

    __rmul__ = __mul__

    def __neg__(self):
        return self

    def _scale(self, f):
        return _Mag(self.m * abs(f))


def _mv(o):
    if isinstance(o, _Mag):
        return o.m
    if isinstance(o, FloatIntervalArray):
        return o.mag()
    return abs(float(o))


# =========================================================================== task data
class _NodeCache:
    """The bisection tree of one root ParameterBox: node 1 is the root, the halves of
    node k are 2k and 2k+1 (``ParameterBox.split`` order)."""

    def __init__(self, root: ParameterBox):
        self.boxes = {1: root}
        self.floats = {}
        self.kids = {}
        self.corner_cache = {}

    def box(self, node):
        return self.boxes[node]

    def bounds(self, node):
        f = self.floats.get(node)
        if f is None:
            f = self.floats[node] = _box_floats(self.boxes[node])
        return f

    def corners(self, node):
        """``ParameterBox.corners()`` of the node, each with its float bounds (cached)."""
        c = self.corner_cache.get(node)
        if c is None:
            c = [(p, _box_floats(p)) for p in self.boxes[node].corners()]
            self.corner_cache[node] = c
        return c

    def children(self, node):
        if node in self.kids:
            return self.kids[node]
        halves = self.boxes[node].split()
        if halves is None:
            self.kids[node] = None
            return None
        a, b = 2 * node, 2 * node + 1
        self.boxes[a], self.boxes[b] = halves
        self.kids[node] = (a, b)
        return (a, b)


def _box_floats(b: ParameterBox):
    return tuple(g(x) for iv in (b.obj_rot, b.obs_rot, b.mu)
                 for g, x in ((_fdown, iv.lo), (fmpq_to_float_up, iv.hi)))


def _fdown(q):
    from exactgeo.floatintervals import fmpq_to_float_down

    return fmpq_to_float_down(q)


class _TaskData:
    """Per task and arithmetic: float copies of the geometry, certified world boxes of
    the obstacle features, vertex convexity, bisection trees."""

    def __init__(self, task, cls):
        self.task = task
        self.cls = cls
        obj = task.object
        self.n = n = len(obj.vertices)
        self.ovx = cls.from_fmpq([v[0] for v in obj.vertices])
        self.ovy = cls.from_fmpq([v[1] for v in obj.vertices])
        self.eo = obj.tolerance
        self.eo_box = _sym(cls, obj.tolerance)
        self.eo2_box = _sym(cls, 2 * obj.tolerance)
        X, Y, TH = body_pose_error_bound(task)
        self.XB, self.YB, self.THB = _sym(cls, X), _sym(cls, Y), _sym(cls, TH)
        ctl = task.control
        self.b = cls.from_fmpq(ctl.b)
        self.bt = cls.from_fmpq(ctl.b_theta)
        self.inv_L2 = cls.from_fmpq(ctl.b / ctl.b_theta)
        # obstacles, flattened
        obs = task.obstacles
        self.obstacles = obs
        self.names = [ob.name for ob in obs]
        sizes = [len(ob.vertices) for ob in obs]
        self.m = np.array(sizes, dtype=np.int64)
        self.off = np.concatenate([[0], np.cumsum(self.m)[:-1]]).astype(np.int64)
        M = int(self.m.sum())
        self.M = M
        self.g_obs = np.repeat(np.arange(len(obs)), self.m)
        local = np.arange(M) - self.off[self.g_obs]
        self.g_local = local
        self.g_next = self.off[self.g_obs] + (local + 1) % self.m[self.g_obs]
        self.g_prev = self.off[self.g_obs] + (local - 1) % self.m[self.g_obs]
        allv = [v for ob in obs for v in ob.vertices]
        self.gvx = cls.from_fmpq([v[0] for v in allv])
        self.gvy = cls.from_fmpq([v[1] for v in allv])
        # exact midpoints of the edges (contacts._mid), edge j from vertex j to j+1
        allm = [_mid(ob.vertices[j], ob.vertices[(j + 1) % len(ob.vertices)])
                for ob in obs for j in range(len(ob.vertices))]
        self.gmx = cls.from_fmpq([p[0] for p in allm])
        self.gmy = cls.from_fmpq([p[1] for p in allm])
        om = [_mid(obj.vertices[k], obj.vertices[(k + 1) % n]) for k in range(n)]
        self.omx = cls.from_fmpq([p[0] for p in om])
        self.omy = cls.from_fmpq([p[1] for p in om])
        self.eO = [ob.tolerance for ob in obs]
        self.eO_zero = np.array([ob.tolerance == 0 for ob in obs])
        self.eO_box = _sym(cls, [ob.tolerance for ob in obs])
        self.eO2_box = _sym(cls, [2 * ob.tolerance for ob in obs])
        self.pxB = _sym(cls, [ob.placement.x for ob in obs])
        self.pyB = _sym(cls, [ob.placement.y for ob in obs])
        self.pthB = _sym(cls, [ob.placement.theta for ob in obs])
        self.orx = cls.from_fmpq([ob.origin[0] for ob in obs])
        self.ory = cls.from_fmpq([ob.origin[1] for ob in obs])
        self.roots = [parameter_box(task, ob) for ob in obs]
        # length scale of the scene (thin test of the certified mode)
        coords = [abs(float(x)) for v in obj.vertices for x in v]
        coords += [abs(float(x)) for ob in obs for v in ob.vertices for x in v]
        coords += [abs(float(x)) for ob in obs for x in ob.origin]
        self.L_scale = 2.0 * max(coords + [1.0])
        # margins that exceed every float-vs-exact discrepancy of a box bound (length) and
        # of a gap / along-edge bound (length²); see _touch_robust
        reach = self.L_scale + float(sum(body_pose_error_bound(task)[:2])) + 1.0
        self.delta_box = 1e-7 * reach
        self.delta_len2 = 1e-7 * reach * reach
        self._trees: dict = {}
        # obstacles with the same placement angle share one root box (the other
        # parameters are the task's); key on exact integers (fmpq hashing is slow)
        self.tree_of = [self._tree((int(ob.placement.theta.p), int(ob.placement.theta.q)), r)
                        for ob, r in zip(obs, self.roots)]
        self._contacts: dict = {}
        self._conv_exact: dict = {}
        self._scene_boxes()
        self._convexity()
        self._edges()

    def _tree(self, key, root):
        t = self._trees.get(key)
        if t is None:
            t = self._trees[key] = _NodeCache(root)
        return t

    def contact(self, kind, f_obj, o, j):
        key = (kind, f_obj, o, j)
        c = self._contacts.get(key)
        if c is None:
            c = self._contacts[key] = BasicContact(
                VERTEX_EDGE if kind == 0 else EDGE_VERTEX, int(f_obj), self.names[o], int(j))
        return c

    # ---------------------------------------------------------------- precomputation
    def _scene_boxes(self):
        """Port of identification._Scene: world boxes of every obstacle vertex over its
        tolerance and placement error, and each obstacle's and edge's hull."""
        cls = self.cls
        if self.M == 0:
            return
        go = self.g_obs
        vx = _tol(cls, self.gvx, self.eO_box[go], self.eO_zero[go])
        vy = _tol(cls, self.gvy, self.eO_box[go], self.eO_zero[go])
        ang = cls._make(self.pthB.lo[go], self.pthB.hi[go])
        sn, cn = _sc(ang)
        rot = (cn, sn)
        ox, oy = self.orx[go], self.ory[go]
        rx, ry = _rotate(rot, vx - ox, vy - oy)
        self.vbx = (rx + ox) + self.pxB[go]
        self.vby = (ry + oy) + self.pyB[go]
        nx = self.g_next
        self.ebx = self.vbx.hull(self.vbx[nx])
        self.eby = self.vby.hull(self.vby[nx])
        starts = self.off
        self.bb = tuple(np.minimum.reduceat(a, starts) if mn else np.maximum.reduceat(a, starts)
                        for a, mn in ((self.vbx.lo, True), (self.vbx.hi, False),
                                      (self.vby.lo, True), (self.vby.hi, False)))

    def _convexity(self):
        """Float port of contacts.polygon_vertex_convexity for every vertex (Kleene int8;
        undetermined ones are refined exactly on first use)."""
        cls = self.cls
        n = self.n
        idx = np.arange(n)
        self.conv_obj = _convex(cls, self.ovx, self.ovy, (idx - 1) % n, idx, (idx + 1) % n,
                                self.eo2_box, self.eo == 0)
        if self.M:
            go = self.g_obs
            self.conv_obs = _convex(cls, self.gvx, self.gvy, self.g_prev, np.arange(self.M),
                                    self.g_next, self.eO2_box[go], self.eO_zero[go])
        else:
            self.conv_obs = np.zeros(0, dtype=np.int8)

    def conv_obj_exact(self, i):
        key = ("o", int(i))
        if key not in self._conv_exact:
            t = polygon_vertex_convexity(self.task.object.vertices, int(i), self.eo)
            self._conv_exact[key] = _truth_code(t)
        return self._conv_exact[key]

    def conv_obs_exact(self, g):
        key = ("O", int(g))
        if key not in self._conv_exact:
            o = int(self.g_obs[g])
            ob = self.obstacles[o]
            t = polygon_vertex_convexity(ob.vertices, int(self.g_local[g]), ob.tolerance)
            self._conv_exact[key] = _truth_code(t)
        return self._conv_exact[key]

    def _edges(self):
        """Edges whose float ``|a|²`` lower bound is not > 0 are checked exactly on first
        use (``contacts._edge_vector`` raises UnsupportedError when degenerate)."""
        cls = self.cls
        n = self.n
        idx = np.arange(n)
        nxt = (idx + 1) % n
        ax = _tol(cls, self.ovx[nxt], self.eo2_box, self.eo == 0) - self.ovx
        ay = _tol(cls, self.ovy[nxt], self.eo2_box, self.eo == 0) - self.ovy
        self.obj_edge_ok = (ax * ax + ay * ay).lo > 0
        if self.M:
            go = self.g_obs
            nx = self.g_next
            bx = _tol(cls, self.gvx[nx], self.eO2_box[go], self.eO_zero[go]) - self.gvx
            by = _tol(cls, self.gvy[nx], self.eO2_box[go], self.eO_zero[go]) - self.gvy
            self.obs_edge_ok = (bx * bx + by * by).lo > 0
        else:
            self.obs_edge_ok = np.zeros(0, dtype=bool)

    def check_edges(self, kinds, f_obj, g_obs):
        """Raise the exact path's UnsupportedError for a degenerate edge in use."""
        bad_o = (kinds == 1) & ~self.obj_edge_ok[f_obj]
        bad_O = (kinds == 0) & ~self.obs_edge_ok[g_obs] if self.M else np.zeros_like(bad_o)
        for k in np.flatnonzero(bad_o):
            i = int(f_obj[k])
            v = self.task.object.vertices
            _edge_vector(v[i], v[(i + 1) % self.n], self.eo)
            self.obj_edge_ok[i] = True
        for k in np.flatnonzero(bad_O):
            g = int(g_obs[k])
            ob = self.obstacles[int(self.g_obs[g])]
            j = int(self.g_local[g])
            _edge_vector(ob.vertices[j], ob.vertices[(j + 1) % len(ob.vertices)], ob.tolerance)
            self.obs_edge_ok[g] = True


def _mid(p, q):
    """contacts._mid: the exact midpoint."""
    return ((Q(p[0]) + Q(q[0])) / 2, (Q(p[1]) + Q(q[1])) / 2)


def _sym(cls, q):
    """``[-q, q]`` for exact q >= 0 (a number or a list of them), outward."""
    h = cls.from_fmpq(q)
    return cls._make(-h.hi, h.hi.copy())


def _tol(cls, p, box, zero):
    """``tol_box``: p ± tol, or p itself where the tolerance is 0."""
    q = p + box
    if np.ndim(zero) == 0:
        return p if bool(zero) else q
    return cls.where(zero, p, q)


def _convex(cls, vx, vy, prev, cur, nxt, box2, zero):
    # a = box_around(cur, 2 tol) - prev ; b = box_around(nxt, 2 tol) - cur
    ax = _tol(cls, vx[cur], box2, zero) - vx[prev]
    ay = _tol(cls, vy[cur], box2, zero) - vy[prev]
    bx = _tol(cls, vx[nxt], box2, zero) - vx[cur]
    by = _tol(cls, vy[nxt], box2, zero) - vy[cur]
    o = ax * by - ay * bx
    f = o.finite
    return np.where(f & (o.lo >= 0), _T, np.where(f & (o.hi < 0), _F, _U)).astype(np.int8)


def _truth_code(t: Truth) -> np.int8:
    return _T if t is Truth.TRUE else (_F if t is Truth.FALSE else _U)


_TASK_CACHE: dict = {}


def _task_data(task, cls) -> _TaskData:
    key = (id(task), cls)
    hit = _TASK_CACHE.get(key)
    if hit is not None and hit[0] is task:
        return hit[1]
    td = _TaskData(task, cls)
    if len(_TASK_CACHE) > 16:
        _TASK_CACHE.clear()
    _TASK_CACHE[key] = (task, td)
    return td


# =========================================================================== geometry
class _Geom:
    """Float enclosures of ContactGeometry fields for a batch of items."""

    __slots__ = (
        "a_x",
        "a_y",
        "along",
        "along_max",
        "app",
        "curv",
        "drx",
        "dry",
        "dth",
        "dtx",
        "dty",
        "dx",
        "dy",
        "gap",
        "gap_c",
        "mu",
        "nrx",
        "nry",
        "nux",
        "nuy",
        "rel_x",
        "rel_y",
        "rot_obs",
    )

    def compatible(self):
        """Port of ContactGeometry.compatible (Kleene int8)."""
        return truth_and(self.gap.is_zero(), _in_edge(self.along, self.along_max), self.app)

    def touch(self):
        """Port of identification._touch_possible (bool: not FALSE for both)."""
        return (self.gap.is_zero() != _F) & (_in_edge(self.along, self.along_max) != _F)


def _geometry(td: _TaskData, sm, items, params, tolerances=True, exact_conv=True,
              need: str = "all") -> _Geom:
    """Vectorised port of contacts._PoseFrame / _vertex_edge / _edge_vertex.

    ``sm``: per-item sample arrays (cx, cy, cth); ``items``: (kind, f_obj, obs, g) arrays
    (kind 0 = vertex-edge, 1 = edge-vertex; g the global index of the obstacle feature);
    ``params``: (obj_rot, obs_rot, mu) arrays of the items' parameter boxes. ``need``:
    "ident" (gap, position along the edge, applicability), "motion" (also d, ν),
    "corrective" (also the fields of the error-corrective margin) or "all"."""
    motion = need in ("motion", "all")
    corr = need in ("corrective", "all")
    cls = td.cls
    kind, f_obj, obs, g = items
    K = kind.size
    cx, cy, cth = sm
    obj_rot, obs_rot, mu = params
    # ---- _PoseFrame
    theta_obj = obj_rot + cth
    theta_rel = theta_obj - obs_rot
    s_all, c_all = _sc(cls.concatenate([cth, theta_obj, obs_rot, theta_rel]))
    rot_c = (c_all[:K], s_all[:K])
    rot_obj = (c_all[K:2 * K], s_all[K:2 * K])
    rot_obs = (c_all[2 * K:3 * K], s_all[2 * K:3 * K])
    rot_rel = (c_all[3 * K:], s_all[3 * K:])
    rot_c_inv, rot_obs_inv, rot_rel_inv = _inv(rot_c), _inv(rot_obs), _inv(rot_rel)
    dtx, dty = _rotate(rot_c, td.XB, td.YB)
    ox, oy = td.orx[obs], td.ory[obs]
    inx = ((cx - ox) + dtx) - td.pxB[obs]
    iny = ((cy - oy) + dty) - td.pyB[obs]
    rx, ry = _rotate(rot_obs_inv, inx, iny)
    trx, try_ = rx + ox, ry + oy
    delta_tx, delta_ty = trx - cx, try_ - cy
    delta_theta = obj_rot - obs_rot

    G = _Geom()
    G.gap = cls.empty_like_shape(K)
    G.along = cls.empty_like_shape(K)
    G.along_max = cls.empty_like_shape(K)
    G.app = np.zeros(K, dtype=np.int8)
    names = ["a_x", "a_y", "rel_x", "rel_y"]
    if motion:
        names += ["dx", "dy", "nux", "nuy"]
    if corr:
        names += ["gap_c", "curv", "drx", "dry", "nrx", "nry"]
    for name in names:
        setattr(G, name, cls.empty_like_shape(K))
    G.dtx, G.dty, G.dth = delta_tx, delta_ty, delta_theta
    G.rot_obs = rot_obs
    G.mu = mu
    eo_zero = (td.eo == 0) or not tolerances
    n = td.n

    def sub(arr, idx):
        return arr[idx]

    ve = np.flatnonzero(kind == 0)
    ev = np.flatnonzero(kind == 1)
    if ve.size:
        I = ve
        o = obs[I]
        i = f_obj[I]
        gj = g[I]
        gn = td.g_next[gj]
        eO_zero = td.eO_zero[o] | (not tolerances)
        eOb, eO2b = td.eO_box[o], td.eO2_box[o]
        Pbx = _tol(cls, td.ovx[i], td.eo_box, eo_zero)
        Pby = _tol(cls, td.ovy[i], td.eo_box, eo_zero)
        Abx = _tol(cls, td.gmx[gj], eOb, eO_zero)  # Mbox: midpoint of the realized edge
        Aby = _tol(cls, td.gmy[gj], eOb, eO_zero)
        ax = _tol(cls, td.gvx[gn], eO2b, eO_zero) - td.gvx[gj]
        ay = _tol(cls, td.gvy[gn], eO2b, eO_zero) - td.gvy[gj]
        rr = (sub(rot_rel[0], I), sub(rot_rel[1], I))
        px, py = _rotate(rr, Pbx, Pby)
        relx = (trx[I] + px) - Abx
        rely = (try_[I] + py) - Aby
        G.gap[I] = -(ax * rely - ay * relx)
        G.along[I] = relx * ax + rely * ay
        G.along_max[I] = ax * ax + ay * ay
        nox, noy = ay, -ax
        app = np.full(I.size, _T, dtype=np.int8)
        for kk in ((i + 1) % n, (i - 1) % n):
            ex = _tol(cls, td.ovx[kk], td.eo2_box, eo_zero) - td.ovx[i]
            ey = _tol(cls, td.ovy[kk], td.eo2_box, eo_zero) - td.ovy[i]
            qx, qy = _rotate(rr, ex, ey)
            app = truth_and(app, _nonneg(nox * qx + noy * qy))
        conv = td.conv_obj[i] if tolerances else _convex_point(td, i, obj=True)
        if exact_conv:
            conv = _refine_conv(td, conv, i, obj=True, tolerances=tolerances)
        G.app[I] = truth_and(app, conv)
        if motion:
            ro = (rot_obj[0][I], rot_obj[1][I])
            G.dx[I], G.dy[I] = _rotate(ro, Pbx, Pby)
            rb = (rot_obs[0][I], rot_obs[1][I])
            G.nux[I], G.nuy[I] = _rotate(rb, nox, noy)
        if corr:
            rc = (rot_c[0][I], rot_c[1][I])
            pcx, pcy = _rotate(rc, Pbx, Pby)
            Pcx, Pcy = cx[I] + pcx, cy[I] + pcy
            G.gap_c[I] = -(ax * (Pcy - Aby) - ay * (Pcx - Abx))
            G.curv[I] = ((abs(nox) + abs(noy)) * (abs(Pbx) + abs(Pby))) * delta_theta[I].square() * 0.5
            G.drx[I], G.dry[I] = px, py
            G.nrx[I], G.nry[I] = nox, noy
        G.a_x[I], G.a_y[I], G.rel_x[I], G.rel_y[I] = ax, ay, relx, rely
    if ev.size:
        I = ev
        o = obs[I]
        k = f_obj[I]
        kn = (k + 1) % n
        gj = g[I]
        eO_zero = td.eO_zero[o] | (not tolerances)
        eOb, eO2b = td.eO_box[o], td.eO2_box[o]
        Ubx = _tol(cls, td.omx[k], td.eo_box, eo_zero)  # Mbox: midpoint of the realized edge
        Uby = _tol(cls, td.omy[k], td.eo_box, eo_zero)
        ax = _tol(cls, td.ovx[kn], td.eo2_box, eo_zero) - td.ovx[k]
        ay = _tol(cls, td.ovy[kn], td.eo2_box, eo_zero) - td.ovy[k]
        Wbx = _tol(cls, td.gvx[gj], eOb, eO_zero)
        Wby = _tol(cls, td.gvy[gj], eOb, eO_zero)
        rri = (rot_rel_inv[0][I], rot_rel_inv[1][I])
        wx, wy = _rotate(rri, Wbx - trx[I], Wby - try_[I])
        relx, rely = wx - Ubx, wy - Uby
        G.gap[I] = -(ax * rely - ay * relx)
        along = relx * ax + rely * ay
        along_max = ax * ax + ay * ay
        G.along[I] = along
        G.along_max[I] = along_max
        mx, my = ay, -ax
        app = np.full(I.size, _T, dtype=np.int8)
        for q in (td.g_next[gj], td.g_prev[gj]):
            ex = _tol(cls, td.gvx[q], eO2b, eO_zero) - td.gvx[gj]
            ey = _tol(cls, td.gvy[q], eO2b, eO_zero) - td.gvy[gj]
            qx, qy = _rotate(rri, ex, ey)
            app = truth_and(app, _nonneg(mx * qx + my * qy))
        conv = td.conv_obs[gj] if tolerances else _convex_point(td, gj, obj=False)
        if exact_conv:
            conv = _refine_conv(td, conv, gj, obj=False, tolerances=tolerances)
        G.app[I] = truth_and(app, conv)
        if motion or corr:
            lam = _clip_half(cls, along, along_max)
            pbx, pby = Ubx + ax * lam, Uby + ay * lam
        if motion:
            ro = (rot_obj[0][I], rot_obj[1][I])
            G.dx[I], G.dy[I] = _rotate(ro, pbx, pby)
            G.nux[I], G.nuy[I] = _rotate(ro, -ay, ax)
        if corr:
            rci = (rot_c_inv[0][I], rot_c_inv[1][I])
            wcx, wcy = _rotate(rci, Wbx - cx[I], Wby - cy[I])
            G.gap_c[I] = -(ax * (wcy - Uby) - ay * (wcx - Ubx))
            dti = (delta_tx[I], delta_ty[I])
            l1dt = abs(dti[0]) + abs(dti[1])
            w_dist = (abs(Wbx - cx[I]) + abs(Wby - cy[I])) + l1dt
            dth = delta_theta[I]
            G.curv[I] = (abs(ax) + abs(ay)) * (w_dist * dth.square() * 0.5 + l1dt * abs(dth))
            rr = (rot_rel[0][I], rot_rel[1][I])
            G.drx[I], G.dry[I] = _rotate(rr, pbx, pby)
            G.nrx[I], G.nry[I] = _rotate(rr, -ay, ax)
        G.a_x[I], G.a_y[I], G.rel_x[I], G.rel_y[I] = ax, ay, relx, rely
    return G


def _convex_point(td, idx, obj):
    """Convexity with zero tolerance (the corner witnesses use tolerances=False)."""
    # polygon_vertex_convexity with tolerance 0 is the exact orientation of three
    # vertices; decide it exactly (cached)
    out = np.empty(np.size(idx), dtype=np.int8)
    for k, i in enumerate(np.atleast_1d(idx)):
        key = ("o0" if obj else "O0", int(i))
        if key not in td._conv_exact:
            if obj:
                t = polygon_vertex_convexity(td.task.object.vertices, int(i), 0)
            else:
                ob = td.obstacles[int(td.g_obs[i])]
                t = polygon_vertex_convexity(ob.vertices, int(td.g_local[i]), 0)
            td._conv_exact[key] = _truth_code(t)
        out[k] = td._conv_exact[key]
    return out


def _refine_conv(td, conv, idx, obj, tolerances):
    if not tolerances:
        return conv
    und = np.flatnonzero(conv == _U)
    if und.size == 0:
        return conv
    conv = conv.copy()
    for k in und:
        conv[k] = td.conv_obj_exact(idx[k]) if obj else td.conv_obs_exact(idx[k])
    return conv


def _clip_half(cls, num, den):
    """Port of contacts._clip_half: num/den ∩ [-1/2, 1/2], or all of it when disjoint."""
    q = num / den
    lo = np.maximum(q.lo, -0.5)
    hi = np.minimum(q.hi, 0.5)
    bad = ~(lo <= hi)
    return cls._make(np.where(bad, -0.5, lo), np.where(bad, 0.5, hi))


# =========================================================================== mechanics
class _Forms:
    __slots__ = ("N", "P", "Q", "T", "a", "beta", "gamma", "n_c", "r", "t_c")


def _forms(dx, dy, nx, ny, v, b, bt, inv_L2) -> _Forms:
    """Port of mechanics.contact_forms (same operation order); works on FloatIntervalArray
    and on _Mag."""
    tx, ty = ny, -nx
    N3 = dx * ny - dy * nx
    T3 = dx * ty - dy * tx
    nn = nx * nx + ny * ny
    f = _Forms()
    f.a = nn + N3 * N3 * inv_L2
    f.beta = N3 * T3 * inv_L2
    f.gamma = nn + T3 * T3 * inv_L2
    vx, vy, w = v
    f.n_c = nx * vx + ny * vy + N3 * w
    f.t_c = tx * vx + ty * vy + T3 * w
    f.P = -f.gamma * f.n_c + f.beta * f.t_c
    f.Q = f.a * f.t_c - f.beta * f.n_c
    f.r = b * (vx * dy - vy * dx) + bt * w
    f.N = (nx, ny, N3)
    f.T = (tx, ty, T3)
    return f


def _decisions(f, mu):
    """The quantities whose signs decide the mode (mechanics.mode_validity/well_posed)."""
    muP = mu * f.P
    out = {
        "n_c": f.n_c,
        "P": f.P,
        "stick_lo": muP - f.Q,
        "stick_hi": muP + f.Q,
        "r": f.r,
    }
    for sigma, nm in ((1, "p"), (-1, "m")):
        out["den_" + nm] = f.a - (mu._scale(sigma) if hasattr(mu, "_scale") else mu) * f.beta
        out["dir_" + nm] = f.Q._scale(sigma) - muP
    out["wp_lo"] = f.a - mu * f.beta
    out["wp_hi"] = f.a + mu * f.beta
    return out


# mode codes
_M_NONE, _M_BREAK, _M_STICK, _M_SP, _M_SM = -1, 0, 1, 2, 3


def _mode_and_label(f, mu):
    """Vectorised ports of mechanics.region_label and corrective._certain_mode.

    Returns (label int8 array, certain-mode code array, well_posed truth array)."""
    q = _decisions(f, mu)
    wp = truth_and(_pos(q["wp_lo"]), _pos(q["wp_hi"]))
    brk = _nonneg(q["n_c"])
    stick = truth_and(_nonneg(q["P"]), _nonneg(q["stick_lo"]), _nonneg(q["stick_hi"]))
    num_fn = -q["n_c"]
    slides = []
    for nm in ("p", "m"):
        den = q["den_" + nm]
        nd = q["dir_" + nm]
        pos_case = truth_and(_pos(den), _nonneg(num_fn), _pos(nd))
        neg_case = truth_and(_pos(-den), _nonneg(-num_fn), _pos(-nd))
        slides.append(truth_or(pos_case, neg_case))
    valid = [brk, stick, slides[0], slides[1]]  # codes 0..3
    V = np.stack(valid)  # (4, K)
    K = brk.shape[0]
    mode = np.full(K, _M_NONE, dtype=np.int8)
    # well posed
    wpT = wp == _T
    nf = (V[1:] != _F)  # stick, s+, s- not FALSE
    one = nf.sum(axis=0) == 1
    which = np.argmax(nf, axis=0) + 1
    chosen_true = V[which, np.arange(K)] == _T
    m_wp = np.where(brk == _T, _M_BREAK,
                    np.where((brk == _F) & one & chosen_true, which, _M_NONE))
    # not well posed: every validity certain, exactly one TRUE
    allc = (V != _U).all(axis=0)
    tr = V == _T
    one_t = tr.sum(axis=0) == 1
    which_t = np.argmax(tr, axis=0)
    m_nwp = np.where(allc & one_t, which_t, _M_NONE)
    mode = np.where(wpT, m_wp, m_nwp).astype(np.int8)
    rt = _nonneg(q["r"])
    rneg = rt == _T
    lab_tab = np.array([[0, 0], [5, 6], [1, 2], [4, 3]], dtype=np.int8)  # [mode][r>=0]
    label = np.where(mode == _M_BREAK, 0,
                     np.where((mode > 0) & (rt != _U),
                              lab_tab[np.maximum(mode, 0), rneg.astype(np.int64)], -1))
    return label.astype(np.int8), mode, wp, q


def _thin_forms(f, fm, mu, q):
    """Any undetermined decision of the mode logic that is thin (see THIN_RELATIVE)."""
    qm = _decisions(fm, _Mag(mu.mag()))
    out = np.zeros(q["n_c"].shape, dtype=bool)
    for k, x in q.items():
        out |= _thin(x, qm[k].m)
    return out


# =========================================================================== samples
class _Chunk:
    """The samples of one chunk as float arrays, plus their exact values."""

    def __init__(self, td, samples, start):
        cls = td.cls
        self.start = start
        self.c_exact = [tuple(Q(x) for x in c) for c, _ in samples]
        self.v_exact = [tuple(Q(x) for x in v) for _, v in samples]
        S = len(samples)
        self.S = S
        flat_c = [x for c in self.c_exact for x in c]
        flat_v = [x for v in self.v_exact for x in v]
        C = cls.from_fmpq(flat_c).reshape(S, 3) if S else cls.point(np.zeros((0, 3)))
        V = cls.from_fmpq(flat_v).reshape(S, 3) if S else cls.point(np.zeros((0, 3)))
        self.cx, self.cy, self.cth = C[:, 0], C[:, 1], C[:, 2]
        self.vx, self.vy, self.w = V[:, 0], V[:, 1], V[:, 2]

    def sample_arrays(self, smp):
        return self.cx[smp], self.cy[smp], self.cth[smp]

    def velocity(self, smp):
        return self.vx[smp], self.vy[smp], self.w[smp]


# =========================================================================== identification
def _overlap(ax0, ax1, ay0, ay1, bx0, bx1, by0, by1):
    """boxes_may_overlap on float bounds (a superset of the exact answer)."""
    return ~((ax1 < bx0) | (bx1 < ax0) | (ay1 < by0) | (by1 < ay0))



def _screen_pairs(smp, kind_code, o, feats, ox, oy, bx, by, m_):
    """The (sample, object feature, obstacle feature) triples whose float boxes may
    overlap, with a flag for pairs that overlap robustly (by more than ``m_``)."""
    mask = _overlap(ox.lo[:, :, None], ox.hi[:, :, None], oy.lo[:, :, None],
                    oy.hi[:, :, None], bx.lo[feats][None, None, :],
                    bx.hi[feats][None, None, :], by.lo[feats][None, None, :],
                    by.hi[feats][None, None, :])
    a, i, j = np.nonzero(mask)
    if not a.size:
        return []
    rob = _overlap(ox.lo[a, i] + m_, ox.hi[a, i] - m_, oy.lo[a, i] + m_, oy.hi[a, i] - m_,
                   bx.lo[feats[j]] + m_, bx.hi[feats[j]] - m_,
                   by.lo[feats[j]] + m_, by.hi[feats[j]] - m_)
    return [(smp[a], np.full(a.size, kind_code, np.int64), i, np.full(a.size, o), feats[j], rob)]

def _identify(td: _TaskData, ch: _Chunk, stats):
    """Per sample: near obstacles, candidate pairs surviving the boxes, root geometry."""
    cls = td.cls
    S, n = ch.S, td.n
    # object vertex world boxes (port of identification._object_vertex_boxes)
    ang = ch.cth + td.THB  # [θc − Θ, θc + Θ]
    s_all, c_all = _sc(cls.concatenate([ch.cth, ang]))
    rot_c = (c_all[:S], s_all[:S])
    rot = (c_all[S:].reshape(S, 1), s_all[S:].reshape(S, 1))
    dtx, dty = _rotate(rot_c, td.XB, td.YB)
    tx, ty = ch.cx + dtx, ch.cy + dty
    vbx = _tol(cls, td.ovx, td.eo_box, td.eo == 0).reshape(1, n)
    vby = _tol(cls, td.ovy, td.eo_box, td.eo == 0).reshape(1, n)
    rx, ry = _rotate(rot, vbx, vby)
    OX = rx + tx.reshape(S, 1)  # (S, n)
    OY = ry + ty.reshape(S, 1)
    bb = (OX.lo.min(axis=1), OX.hi.max(axis=1), OY.lo.min(axis=1), OY.hi.max(axis=1))
    nobs = len(td.obstacles)
    if nobs == 0 or S == 0:
        near = np.zeros((S, nobs), dtype=bool)
    else:
        near = _overlap(bb[0][:, None], bb[1][:, None], bb[2][:, None], bb[3][:, None],
                        td.bb[0][None, :], td.bb[1][None, :], td.bb[2][None, :], td.bb[3][None, :])
    nxt = (np.arange(n) + 1) % n
    EX = OX.hull(OX[:, nxt])  # object edge boxes (S, n)
    EY = OY.hull(OY[:, nxt])
    pairs = []  # arrays (smp, kind, f_obj, obs, g)
    for o in np.flatnonzero(near.any(axis=0)):
        smp = np.flatnonzero(near[:, o])
        off, m = int(td.off[o]), int(td.m[o])
        gidx = np.arange(off, off + m)
        # pre-prune the obstacle's features against the hull of these samples' boxes
        hx0, hx1 = bb[0][smp].min(), bb[1][smp].max()
        hy0, hy1 = bb[2][smp].min(), bb[3][smp].max()
        ve_ok = _overlap(hx0, hx1, hy0, hy1, td.ebx.lo[gidx], td.ebx.hi[gidx],
                         td.eby.lo[gidx], td.eby.hi[gidx])
        ev_ok = _overlap(hx0, hx1, hy0, hy1, td.vbx.lo[gidx], td.vbx.hi[gidx],
                         td.vby.lo[gidx], td.vby.hi[gidx])
        je = gidx[ve_ok]
        jv = gidx[ev_ok]
        for kind_code, feats, (fx, fy), (bx, by) in (
                (0, je, (OX, OY), (td.ebx, td.eby)),   # object vertex on obstacle edge
                (1, jv, (EX, EY), (td.vbx, td.vby))):  # object edge on obstacle vertex
            if feats.size:
                pairs.extend(_screen_pairs(smp, kind_code, o, feats, fx[smp], fy[smp], bx, by,
                                           td.delta_box))
    if pairs:
        smp, kind, f_obj, obs, g, rob_box = (np.concatenate(p) for p in zip(*pairs))
    else:
        smp = kind = f_obj = obs = g = np.zeros(0, dtype=np.int64)
        rob_box = np.zeros(0, dtype=bool)
    stats.pairs += smp.size
    td.check_edges(kind, f_obj, g)
    touch = np.zeros(smp.size, dtype=bool)
    inS = np.zeros(smp.size, dtype=bool)
    robust = np.zeros(smp.size, dtype=bool)
    if smp.size:
        params = _root_params(td, obs)
        G = _geometry(td, ch.sample_arrays(smp), (kind, f_obj, obs, g), params, need="ident")
        touch = G.touch()
        inS = touch & (G.app != _F)
        robust = touch & rob_box & _touch_robust(td, G)
    return near, (smp, kind, f_obj, obs, g), touch, inS, robust


def _touch_robust(td, G):
    """Pairs whose float enclosures say "may touch" with a margin that exceeds any
    float-vs-exact discrepancy (rounding, the sine/cosine widening): the exact path then
    finds them touching too. Used where the collision status depends on a pair touching
    (the exact rules are not monotone there: an extra touching pair can turn "colliding"
    into "treated as contact")."""
    d = td.delta_len2
    gap_ok = (G.gap.lo < -d) & (G.gap.hi > d)
    half = G.along_max * 0.5
    edge_ok = (G.along.lo + d < half.hi - d) & (G.along.hi - d > -half.hi + d)
    return gap_ok & edge_ok


def _root_params(td, obs):
    cls = td.cls
    b = np.array([td.tree_of[o].bounds(1) for o in range(len(td.obstacles))]).reshape(-1, 6)
    b = b[obs]
    return (cls._make(b[:, 0].copy(), b[:, 1].copy()), cls._make(b[:, 2].copy(), b[:, 3].copy()),
            cls._make(b[:, 4].copy(), b[:, 5].copy()))


def _node_params(td, obs, nodes):
    cls = td.cls
    b = np.array([td.tree_of[o].bounds(nd) for o, nd in zip(obs, nodes)]).reshape(-1, 6)
    return (cls._make(b[:, 0].copy(), b[:, 1].copy()), cls._make(b[:, 2].copy(), b[:, 3].copy()),
            cls._make(b[:, 4].copy(), b[:, 5].copy()))


def _corner_params(td, boxes, cls):
    b = np.array([fl for _, fl in boxes]).reshape(-1, 6)
    return (cls._make(b[:, 0].copy(), b[:, 1].copy()), cls._make(b[:, 2].copy(), b[:, 3].copy()),
            cls._make(b[:, 4].copy(), b[:, 5].copy()))


# --------------------------------------------------------------------------- nominal overlap
def _sgn(x):
    return x.sign()


def _nominal_overlap_batch(td, ch, smp, o):
    """Vectorised port of identification._nominal_overlap for the samples ``smp`` and
    obstacle ``o`` (Kleene int8 per sample)."""
    S = smp.size
    n = td.n
    off, m = int(td.off[o]), int(td.m[o])
    sn, cn = _sc(ch.cth[smp])
    cn, sn = cn.reshape(S, 1), sn.reshape(S, 1)
    ovx, ovy = td.ovx.reshape(1, n), td.ovy.reshape(1, n)
    rx, ry = _rotate((cn, sn), ovx, ovy)
    Px = ch.cx[smp].reshape(S, 1) + rx  # (S, n)
    Py = ch.cy[smp].reshape(S, 1) + ry
    Ox = td.gvx[off:off + m]
    Oy = td.gvy[off:off + m]
    nx = (np.arange(n) + 1) % n
    mx = (np.arange(m) + 1) % m
    res = np.full(S, _F, dtype=np.int8)
    # object vertices strictly inside the obstacle: points (S, n, 1), edges (1, 1, m)
    r1 = _pip(Px.reshape(S, n, 1), Py.reshape(S, n, 1),
              Ox.reshape(1, 1, m), Oy.reshape(1, 1, m), Ox[mx].reshape(1, 1, m), Oy[mx].reshape(1, 1, m))
    res = np.maximum(res, r1.max(axis=1))
    # obstacle vertices strictly inside the object: points (1, m, 1), edges (S, 1, n)
    r2 = _pip(Ox.reshape(1, m, 1), Oy.reshape(1, m, 1),
              Px.reshape(S, 1, n), Py.reshape(S, 1, n), Px[:, nx].reshape(S, 1, n), Py[:, nx].reshape(S, 1, n))
    res = np.maximum(res, r2.reshape(S, m).max(axis=1) if m else res)
    # proper crossings: object edge i (S, n, 1) vs obstacle edge j (1, 1, m)
    a0x, a0y = Px.reshape(S, n, 1), Py.reshape(S, n, 1)
    a1x, a1y = Px[:, nx].reshape(S, n, 1), Py[:, nx].reshape(S, n, 1)
    b0x, b0y = Ox.reshape(1, 1, m), Oy.reshape(1, 1, m)
    b1x, b1y = Ox[mx].reshape(1, 1, m), Oy[mx].reshape(1, 1, m)
    ux, uy = a1x - a0x, a1y - a0y
    wx, wy = b1x - b0x, b1y - b0y
    s0 = _sgn(ux * (b0y - a0y) - uy * (b0x - a0x))
    s1 = _sgn(ux * (b1y - a0y) - uy * (b1x - a0x))
    s2 = _sgn(wx * (a0y - b0y) - wy * (a0x - b0x))
    s3 = _sgn(wx * (a1y - b0y) - wy * (a1x - b0x))
    und = (s0 == SIGN_UNDETERMINED) | (s1 == SIGN_UNDETERMINED) | (s2 == SIGN_UNDETERMINED) | \
        (s3 == SIGN_UNDETERMINED)
    cross_t = (s0.astype(np.int16) * s1 < 0) & (s2.astype(np.int16) * s3 < 0)
    r3 = np.where(und, _U, np.where(cross_t, _T, _F)).astype(np.int8)
    res = np.maximum(res, r3.reshape(S, -1).max(axis=1) if r3.size else res)
    return res


def _pip(ptx, pty, ax, ay, bx, by):
    """Vectorised port of identification._point_strictly_inside; the edges run along
    the last axis (in polygon order), the result drops that axis (Kleene int8)."""
    ex, ey = bx - ax, by - ay
    cr = ex * (pty - ay) - ey * (ptx - ax)
    scr = _sgn(cr)
    shape = scr.shape
    lo_ = (ptx - ax) * ex + (pty - ay) * ey
    hi_ = ex * ex + ey * ey
    s_lo = np.broadcast_to(_sgn(lo_), shape)
    s_d = np.broadcast_to(_sgn(lo_ - hi_), shape)
    zero = scr == 0
    col_und = zero & ((s_lo == SIGN_UNDETERMINED) | (s_d == SIGN_UNDETERMINED))
    col_bnd = zero & ~col_und & (s_lo >= 0) & (s_lo != SIGN_UNDETERMINED) & (s_d <= 0)
    ya = np.broadcast_to(_sgn(ay - pty), shape)
    yb = np.broadcast_to(_sgn(by - pty), shape)
    y_und = (ya == SIGN_UNDETERMINED) | (yb == SIGN_UNDETERMINED)
    ev_und = (scr == SIGN_UNDETERMINED) | col_und | (~col_bnd & y_und)
    ev_bnd = col_bnd
    ev = ev_und | ev_bnd
    up = np.where(yb == 1, 1, -1)
    toggle = ((ya == 1) != (yb == 1)) & ((scr.astype(np.int16) * up) > 0) & ~ev
    first = np.argmax(ev, axis=-1)
    any_ev = ev.any(axis=-1)
    first_und = np.take_along_axis(ev_und, first[..., None], axis=-1)[..., 0]
    parity = (toggle.sum(axis=-1) % 2) == 1
    return np.where(any_ev, np.where(first_und, _U, _F),
                    np.where(parity, _T, _F)).astype(np.int8)


def _nominal_overlap_rational(task, c, ob) -> Truth:
    """identification._nominal_overlap when the rotation at θc is exact (θc = 0): the same
    tests on plain rationals (its interval boxes are points then, so it is the same)."""
    cx, cy = Q(c[0]), Q(c[1])
    P = [(cx + Q(v[0]), cy + Q(v[1])) for v in task.object.vertices]
    O = [(Q(v[0]), Q(v[1])) for v in ob.vertices]

    def sg(x):
        return (x > 0) - (x < 0)

    def cross(ax, ay, bx, by):
        return ax * by - ay * bx

    def inside(pt, poly):
        ins = False
        k = len(poly)
        for i in range(k):
            a, b = poly[i], poly[(i + 1) % k]
            ex, ey = b[0] - a[0], b[1] - a[1]
            cr = sg(cross(ex, ey, pt[0] - a[0], pt[1] - a[1]))
            if cr == 0:
                lo = (pt[0] - a[0]) * ex + (pt[1] - a[1]) * ey
                hi = ex * ex + ey * ey
                if sg(lo) >= 0 and sg(lo - hi) <= 0:
                    return False
            ya, yb = sg(a[1] - pt[1]), sg(b[1] - pt[1])
            if (ya > 0) != (yb > 0):
                up = 1 if yb > 0 else -1
                if cr * up > 0:
                    ins = not ins
        return ins

    for A, B in ((P, O), (O, P)):
        for pt in A:
            if inside(pt, B):
                return Truth.TRUE
    for i in range(len(P)):
        a0, a1 = P[i], P[(i + 1) % len(P)]
        for j in range(len(O)):
            b0, b1 = O[j], O[(j + 1) % len(O)]
            ux, uy = a1[0] - a0[0], a1[1] - a0[1]
            wx, wy = b1[0] - b0[0], b1[1] - b0[1]
            s = [sg(cross(ux, uy, b0[0] - a0[0], b0[1] - a0[1])),
                 sg(cross(ux, uy, b1[0] - a0[0], b1[1] - a0[1])),
                 sg(cross(wx, wy, a0[0] - b0[0], a0[1] - b0[1])),
                 sg(cross(wx, wy, a1[0] - b0[0], a1[1] - b0[1]))]
            if s[0] * s[1] < 0 and s[2] * s[3] < 0:
                return Truth.TRUE
    return Truth.FALSE


def _collision_status(td, c, near_obs, touching, S, notes, overlap_of, robust) -> str | None:
    """identification._collision_status (shared rules) with the fast nominal overlap
    ``overlap_of(o)`` of obstacle index o. Returns None when the answer depends on a
    touching pair of an obstacle that is not in ``robust`` (the exact path must decide)."""
    index = {td.names[o]: o for o in near_obs}
    return _ident._collision_status(
        td.task, c, [td.obstacles[o] for o in near_obs], touching, S, notes,
        overlap_of=lambda ob: overlap_of(index[ob.name]),
        defer=lambda ob, touching_here, v: (touching_here and v is not Truth.FALSE
                                            and ob.name not in robust),
    )


# =========================================================================== bisection
class _Item:
    """One (sample, contact) item of a bisection: the state of motion_region's or
    error_corrective's level-by-level loop."""

    __slots__ = (
        "corr",
        "evaluated",
        "f_obj",
        "g",
        "ill",
        "kind",
        "labels",
        "level",
        "obs",
        "result",
        "saw_f",
        "saw_t",
        "smp",
        "total",
        "und",
        "undecided",
    )

    def __init__(self, smp, kind, f_obj, obs, g):
        self.smp, self.kind, self.f_obj, self.obs, self.g = smp, kind, f_obj, obs, g
        self.level = [1]
        self.labels = {}
        self.undecided = []
        self.evaluated = 0
        self.ill = False
        self.total = None
        self.saw_t = self.saw_f = self.und = False
        self.result = None
        self.corr = None


def _item_arrays(items):
    return (np.array([it.kind for it in items], dtype=np.int64),
            np.array([it.f_obj for it in items], dtype=np.int64),
            np.array([it.obs for it in items], dtype=np.int64),
            np.array([it.g for it in items], dtype=np.int64))


def _eval_boxes(td, ch, items, nodes=None, boxes=None, tolerances=True, want="label"):
    """One vectorised evaluation of the items at the given tree nodes (or explicit
    parameter boxes): the compatible truth and either the motion label data or the
    corrective margin data."""
    cls = td.cls
    smp = np.array([it.smp for it in items], dtype=np.int64)
    arr = _item_arrays(items)
    if boxes is not None:
        params = _corner_params(td, boxes, cls)
    else:
        params = _node_params(td, arr[2], nodes)
    G = _geometry(td, ch.sample_arrays(smp), arr, params, tolerances=tolerances,
                  need="motion" if want == "label" else "corrective")
    comp = G.compatible()
    vx, vy, w = ch.velocity(smp)
    if want == "label":
        f = _forms(G.dx, G.dy, G.nux, G.nuy, (vx, vy, w), td.b, td.bt, td.inv_L2)
        label, _mode, wp, q = _mode_and_label(f, G.mu)
        return comp, label, wp, (G, f, q, (vx, vy, w))
    return comp, _margin(td, G, (vx, vy, w))


def _next_level(td, it, pending, budget):
    """The exact loops' refinement step: the halves of every pending box, or None when a
    box cannot be split or the next level does not fit the budget."""
    tree = td.tree_of[it.obs]
    kids = [tree.children(nd) for nd in pending]
    if any(k is None for k in kids) or it.evaluated + 2 * len(pending) > budget:
        return None
    return [h for pair in kids for h in pair]


def _motion_levels(td, ch, items, budget, stats):
    """motion.motion_region's level-by-level loop, one vectorised evaluation per level
    for all items together."""
    active = list(items)
    while active:
        stats.rounds += 1
        flat, nodes = [], []
        for it in active:
            flat.extend([it] * len(it.level))
            nodes.extend(it.level)
        comp, label, wp, _ = _eval_boxes(td, ch, flat, nodes=nodes)
        cf = comp == _F
        wt = wp == _T
        k = 0
        nxt = []
        for it in active:
            pending = []
            for nd in it.level:
                it.evaluated += 1
                if not cf[k]:
                    lab = int(label[k])
                    if lab >= 0:
                        it.labels.setdefault(lab, nd)
                    else:
                        if not wt[k]:
                            it.ill = True
                        pending.append(nd)
                k += 1
            lv = _next_level(td, it, pending, budget)
            if lv is None:
                it.undecided.extend(pending)
                it.level = []
                continue
            it.level = lv
            if lv and len(it.labels) <= 1:
                nxt.append(it)
        active = nxt


def _item_contact(td, it):
    """The BasicContact of a batch item."""
    return td.contact(it.kind, it.f_obj, it.obs, int(td.g_local[it.g]))


def _motion_batch(td, ch, items, budget, stats, certified):
    """Vectorised port of motion.motion_region over many (sample, contact) items."""
    _motion_levels(td, ch, items, budget, stats)
    need_corners = [it for it in items if len(it.labels) <= 1 and it.undecided]
    if need_corners:
        _corner_witnesses(td, ch, need_corners)
    need_thin = [it for it in need_corners if it.result is None]
    thin = _thin_leaves(td, ch, need_thin) if (certified and need_thin) else {}
    for it in items:
        tree = td.tree_of[it.obs]
        if it.result is not None:
            continue
        if len(it.labels) > 1:
            (k1, n1), (k2, n2) = list(it.labels.items())[:2]
            it.result = witnessed_region(td.task, ch.c_exact[it.smp], _item_contact(td, it),
                                         (tree.box(n1), k1), (tree.box(n2), k2), it.evaluated)
            continue
        if not it.undecided:
            if not it.labels:
                it.result = MotionRegion(0, NOT_OCCURRING, None, it.evaluated)
            else:
                (k,) = it.labels
                it.result = MotionRegion(k, None, None, it.evaluated)
            continue
        if thin.get(id(it), False):
            stats.exact_motion += 1
            it.result = motion_region(td.task, ch.c_exact[it.smp], _item_contact(td, it),
                                      ch.v_exact[it.smp], budget=budget)
            continue
        it.result = MotionRegion(-1, undecided_reason(it.ill, it.evaluated), None, it.evaluated)


def _corner_witnesses(td, ch, items):
    """Port of motion._corner_witness over [root] + undecided (first four boxes), for
    each item; sets it.result when two corners give different certain labels."""
    flat_items, flat_boxes, owner = [], [], []
    for idx, it in enumerate(items):
        tree = td.tree_of[it.obs]
        for node in ([1] + it.undecided)[:4]:
            for pt in tree.corners(node):
                flat_items.append(it)
                flat_boxes.append(pt)
                owner.append(idx)
    if not flat_items:
        return
    comp, label, _, _ = _eval_boxes(td, ch, flat_items, boxes=flat_boxes, tolerances=False)
    found = [None] * len(items)
    for k, idx in enumerate(owner):
        it = items[idx]
        if it.result is not None:
            continue
        if found[idx] is None:
            tree = td.tree_of[it.obs]
            found[idx] = {lab: tree.box(nd) for lab, nd in it.labels.items()}
        if comp[k] == _F:
            continue
        lab = int(label[k])
        if lab >= 0:
            found[idx].setdefault(lab, flat_boxes[k][0])
            if len(found[idx]) > 1:
                (k1, b1), (k2, b2) = list(found[idx].items())[:2]
                it.result = witnessed_region(td.task, ch.c_exact[it.smp], _item_contact(td, it),
                                             (b1, k1), (b2, k2), it.evaluated)


def _geom_thin(td, G):
    """Thin decisions of the compatibility test (gap, position along the edge)."""
    L = td.L_scale
    ax, ay = np.maximum(G.a_x.mag(), L), np.maximum(G.a_y.mag(), L)
    rx, ry = np.maximum(G.rel_x.mag(), L), np.maximum(G.rel_y.mag(), L)
    s_gap = ax * ry + ay * rx
    s_al = ax * rx + ay * ry
    s_am = ax * ax + ay * ay
    half = G.along_max * 0.5
    return (_thin(G.gap, s_gap) | _thin(G.along - half, s_al + s_am)
            | _thin(G.along + half, s_al + s_am))


def _leaf_batch(items):
    flat, nodes = [], []
    for it in items:
        for nd in it.undecided:
            flat.append(it)
            nodes.append(nd)
    return flat, nodes


def _mag_forms(td, dx, dy, nx, ny, v):
    """Scales of the contact forms: the forms in magnitude arithmetic, with d and ν
    measured by at least the scene's length scale (a coordinate that cancels to a tiny
    float, such as 5.2 − 5.2, still carries rounding errors of the size of 5.2)."""
    L = td.L_scale

    def m(x):
        return _Mag(np.maximum(x.mag(), L))

    return _forms(m(dx), m(dy), m(nx), m(ny), tuple(_Mag(x.mag()) for x in v),
                  _Mag(td.b.mag()), _Mag(td.bt.mag()), _Mag(td.inv_L2.mag()))


def _thin_leaves(td, ch, items):
    """Does any undecided leaf box of an item have a thin decision? (dict id -> bool)"""
    flat, nodes = _leaf_batch(items)
    if not flat:
        return {}
    _comp, _label, _wp, (G, f, q, v) = _eval_boxes(td, ch, flat, nodes=nodes)
    fm = _mag_forms(td, G.dx, G.dy, G.nux, G.nuy, v)
    th = _thin_forms(f, fm, G.mu, q) | _geom_thin(td, G)
    out = {}
    for k, it in enumerate(flat):
        out[id(it)] = out.get(id(it), False) or bool(th[k])
    return out


# =========================================================================== corrective
def _margin(td, G, v):
    """Vectorised port of corrective._margin: (margin, has-margin bool array, data for the
    thin test). Entries without a certain contact mode have has-margin False."""
    cls = td.cls
    vx, vy, w = v
    vrx, vry = _rotate(_inv(G.rot_obs), vx, vy)
    f = _forms(G.drx, G.dry, G.nrx, G.nry, (vrx, vry, w), td.b, td.bt, td.inv_L2)
    mu = G.mu
    _, mode, _, q = _mode_and_label(f, mu)
    K = mode.shape[0]
    b, bt = td.b, td.bt
    has = mode >= 0
    margin = cls.point(np.zeros(K))
    fn = cls.point(np.zeros(K))
    ft = cls.point(np.zeros(K))
    st = np.flatnonzero(mode == _M_STICK)
    if st.size:
        # a γ − β² as |ν|² (|ν|² + (N₃² + T₃²) b/b_θ) (corrective.stick_determinant):
        # tighter, > 0 whenever |ν|² is; a divisor containing 0 gives [-inf, inf] here
        nn = f.N[0][st].square() + f.N[1][st].square()
        det = nn * (nn + (f.N[2][st].square() + f.T[2][st].square()) * td.inv_L2)
        fn[st] = b * f.P[st] / det
        ft[st] = -(b * f.Q[st]) / det
    for code, sigma in ((_M_SP, 1), (_M_SM, -1)):
        sl = np.flatnonzero(mode == code)
        if sl.size:
            den = f.a[sl] - (mu[sl] * f.beta[sl])._scale(sigma)
            fni = -(b * f.n_c[sl]) / den
            fn[sl] = fni
            ft[sl] = (-(fni * mu[sl]))._scale(sigma)
    act = np.flatnonzero(mode > 0)
    thin_data = None
    if act.size:
        fa, fta = fn[act], ft[act]
        Nn = [x[act] for x in f.N]
        Tt = [x[act] for x in f.T]
        wv = [fa * Nn[i] + fta * Tt[i] for i in range(3)]
        cu = G.curv[act]
        n_delta = -G.gap_c[act] + cls._make(-cu.hi, cu.hi.copy())
        t_delta = Tt[0] * G.dtx[act] + Tt[1] * G.dty[act] + Tt[2] * G.dth[act]
        pairing = fa * n_delta + fta * t_delta
        quad = (wv[0].square() + wv[1].square()) / b + wv[2].square() / bt
        margin[act] = pairing * 2.0 + quad
        scale = 2.0 * (fa.mag() * n_delta.mag() + fta.mag() * t_delta.mag()) + quad.mag()
        thin_data = (act, scale)
    return margin, has, (f, q, thin_data, (vrx, vry, w), G)


def _corrective_levels(td, ch, items, budget, stats):
    """corrective.error_corrective's level-by-level loop, vectorised over the items."""
    active = list(items)
    while active:
        stats.rounds += 1
        flat, nodes = [], []
        for it in active:
            flat.extend([it] * len(it.level))
            nodes.extend(it.level)
        comp, (margin, has, _) = _eval_boxes(td, ch, flat, nodes=nodes, want="margin")
        fin = margin.finite
        cf = comp == _F
        t_ok = has & fin & (margin.hi <= 0)
        f_ok = has & fin & (margin.lo > 0)
        lo, hi = margin.lo, margin.hi
        k = 0
        nxt = []
        for it in active:
            pending = []
            for nd in it.level:
                it.evaluated += 1
                if not cf[k]:
                    if t_ok[k] or f_ok[k]:
                        if t_ok[k]:
                            it.saw_t = True
                        else:
                            it.saw_f = True
                        _hull_total(it, float(lo[k]), float(hi[k]))
                    else:
                        pending.append((nd, k))
                k += 1
            if it.saw_t and it.saw_f:
                it.level = []
                continue
            lv = _next_level(td, it, [nd for nd, _ in pending], budget)
            if pending and lv is None:
                it.und = True
                it.undecided = [nd for nd, _ in pending]
                for _, kk in pending:
                    if has[kk]:
                        _hull_total(it, float(lo[kk]), float(hi[kk]))
                it.level = []
                continue
            it.level = lv or []
            if it.level:
                nxt.append(it)
        active = nxt


def _hull_total(it, lo, hi):
    it.total = (lo, hi) if it.total is None else (min(it.total[0], lo), max(it.total[1], hi))


def _corrective_batch(td, ch, items, budget, stats, certified):
    """Vectorised port of corrective.error_corrective (T = 1)."""
    _corrective_levels(td, ch, items, budget, stats)
    cand = [it for it in items if it.und and not (it.saw_t and it.saw_f)]
    thin = _thin_corrective(td, ch, cand) if (certified and cand) else {}
    for it in items:
        total = _total_interval(it.total)
        if thin.get(id(it), False):
            stats.exact_corrective += 1
            it.result = error_corrective(td.task, ch.c_exact[it.smp], _item_contact(td, it),
                                         ch.v_exact[it.smp], budget=budget)
            continue
        it.result = corrective_verdict(it.saw_t, it.saw_f, it.und, total)


def _total_interval(t):
    if t is None:
        return None
    lo, hi = t
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return None
    return Interval(Q(lo), Q(hi))


def _thin_corrective(td, ch, items):
    flat, nodes = _leaf_batch(items)
    if not flat:
        return {}
    _comp, (margin, _has, (f, q, thin_data, v, G)) = _eval_boxes(td, ch, flat, nodes=nodes,
                                                                want="margin")
    fm = _mag_forms(td, G.drx, G.dry, G.nrx, G.nry, v)
    th = _thin_forms(f, fm, G.mu, q) | _geom_thin(td, G)
    if thin_data is not None:
        act, scale = thin_data
        th[act] |= _thin(margin[act], scale)
    out = {}
    for k, it in enumerate(flat):
        out[id(it)] = out.get(id(it), False) or bool(th[k])
    return out


# =========================================================================== driver
def _arith(mode):
    if mode == "certified":
        return FloatIntervalArray
    if mode == "float":
        return _PlainFloatArray
    raise PathvalError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")


def evaluate_samples(task, samples, *, mode: str = "certified",
                     progress: Callable[[int, int], None] | None = None,
                     stats: FastpathStats | None = None,
                     motion_budget: int = DEFAULT_SPLIT_BUDGET,
                     corrective_budget: int = DEFAULT_CORRECTIVE_BUDGET,
                     chunk: int = _CHUNK,
                     stop_when: Callable[[ConfigurationResult], bool] | None = None,
                     ) -> list[ConfigurationResult]:
    """Classify every sample ``(c, v)`` of ``samples`` (the output of
    :func:`pathval.evaluation.discretize_path`; exact numbers) and return one
    :class:`~pathval.evaluation.ConfigurationResult` per sample, in order, with
    ``index`` = its position.

    ``mode``: "certified" (default; certified: may be more conservative than
    :func:`~pathval.evaluation.evaluate_configuration`, never wrong), "float" (uncertified,
    plain float64, benchmarks only) or "exact" (``evaluate_configuration`` per sample).
    ``progress(done, total)`` is called after each sample's result is built. ``stats``
    (optional :class:`FastpathStats`) receives counters. Budgets as in
    :func:`pathval.motion.motion_region` and :func:`pathval.corrective.error_corrective`.
    With ``stop_when``, samples are evaluated ``chunk`` at a time and the results end at
    the first one for which ``stop_when(result)`` is true (the rest is not evaluated).
    """
    samples = list(samples)
    total = len(samples)
    if mode == "exact":
        out = []
        for i, (c, v) in enumerate(samples):
            out.append(evaluate_configuration(task, c, v, index=i))
            if progress is not None:
                progress(i + 1, total)
            if stop_when is not None and stop_when(out[-1]):
                break
        return out
    cls = _arith(mode)
    certified = mode == "certified"
    stats = stats if stats is not None else FastpathStats()
    td = _task_data(task, cls)
    out: list[ConfigurationResult] = []
    for start in range(0, total, max(1, int(chunk))):
        part = samples[start:start + chunk]
        ch = _Chunk(td, part, start)
        done = len(out)
        out.extend(_evaluate_chunk(td, ch, certified, stats, motion_budget, corrective_budget,
                                   progress, total))
        stats.samples += len(part)
        if stop_when is not None:
            k = next((i for i in range(done, len(out)) if stop_when(out[i])), None)
            if k is not None:
                return out[:k + 1]
    return out


def _identify_chunk(td, ch, certified, stats):
    """ContactIdentification of every sample of the chunk, with the S pairs' indices."""
    S = ch.S
    near, pairs, touch, inS, robust = _identify(td, ch, stats)
    smp, kind, f_obj, obs, g = pairs
    order = np.argsort(smp, kind="stable")
    per_touch = [[] for _ in range(S)]
    per_robust = [set() for _ in range(S)]  # obstacles with a robustly touching pair
    per_pairs = [[] for _ in range(S)]
    per_S = [[] for _ in range(S)]
    per_examined = np.bincount(smp, minlength=S) if smp.size else np.zeros(S, dtype=np.int64)
    for k in order:
        if touch[k]:
            s = int(smp[k])
            c = td.contact(int(kind[k]), int(f_obj[k]), int(obs[k]), int(td.g_local[g[k]]))
            per_touch[s].append(c)
            per_pairs[s].append((c, k))
            if robust[k] or not certified:
                per_robust[s].add(c.obstacle)
            if inS[k]:
                per_S[s].append((c, k))
    # collision status (needs the nominal overlap only where nothing inapplicable touches)
    near_lists = [list(np.flatnonzero(near[s])) for s in range(S)]
    need = {}
    for s in range(S):
        Sset = {c for c, _ in per_S[s]}
        if any(t not in Sset for t in per_touch[s]):
            continue
        for o in near_lists[s]:
            need.setdefault(o, []).append(s)
    overlap = {}
    for o, ss in need.items():
        ss = np.array(ss, dtype=np.int64)
        res = _nominal_overlap_batch(td, ch, ss, o)
        for s, r in zip(ss, res):
            overlap[(int(s), o)] = r
    results_ident = []
    for s in range(S):
        c = ch.c_exact[s]
        touching = sorted(per_touch[s])
        Sl = sorted(per_S[s], key=lambda t: t[0])
        Sc = [t[0] for t in Sl]
        notes: list[str] = []

        def overlap_of(o, s=s, c=c):
            r = overlap.get((s, o), _U)
            if r == _T:
                return Truth.TRUE
            if r == _F:
                return Truth.FALSE
            if not certified:
                return Truth.UNDETERMINED
            ob = td.obstacles[o]
            if c[2] == 0:
                stats.rational_overlap += 1
                return _nominal_overlap_rational(td.task, c, ob)
            stats.exact_overlap += 1
            return _ident._nominal_overlap(td.task, c, ob)

        collision = _collision_status(td, c, near_lists[s], touching, Sc, notes, overlap_of,
                                      per_robust[s])
        if collision is None:
            # the status hangs on a pair that only the float enclosures may consider
            # touching: take the exact identification for this configuration
            stats.exact_identify += 1
            ex = _ident.identify_contacts(td.task, c)
            k_of = {t: k for t, k in per_pairs[s]}
            missing = [t for t in ex.contacts if t not in k_of]
            if missing:  # the float S contains the exact S: this is a bug, never an answer
                raise CertificationError(
                    f"fast identification missed {missing[0].describe()} at {c}")
            results_ident.append((ex, [(t, k_of[t]) for t in ex.contacts]))
            continue
        d = len(Sc) <= 1
        if len(Sc) > 1:
            notes.append(
                f"{len(Sc)} basic contacts are compatible; they may occur together, so the "
                "contact situation cannot be identified from the sensed force"
            )
        ident = ContactIdentification(c, tuple(Sc), d, collision, tuple(touching), {},
                                      tuple(notes), int(per_examined[s]))
        results_ident.append((ident, Sl))
    return results_ident, pairs


def identify_samples(task, samples, *, mode: str = "certified",
                     stats: FastpathStats | None = None) -> list[ContactIdentification]:
    """The Contact Identification of every sample ``(c, v)`` (or bare configuration
    ``c``) in one vectorised pass: a :class:`~pathval.identification.ContactIdentification`
    per sample (with an empty ``geometry`` dict).

    ``mode="certified"``: certified; S contains every contact that
    :func:`pathval.identification.identify_contacts` finds compatible (possibly more), and
    the collision status follows its rules. ``mode="float"``: uncertified (benchmarks).
    """
    cls = _arith(mode)
    stats = stats if stats is not None else FastpathStats()
    td = _task_data(task, cls)
    samples = [s if len(s) == 2 and len(s[0]) == 3 else (s, (0, 0, 0)) for s in samples]
    out = []
    for start in range(0, len(samples), _CHUNK):
        ch = _Chunk(td, samples[start:start + _CHUNK], start)
        res, _ = _identify_chunk(td, ch, mode == "certified", stats)
        out.extend(ident for ident, _ in res)
    return out


def _evaluate_chunk(td, ch, certified, stats, motion_budget, corrective_budget, progress, total):
    S = ch.S
    results_ident, (_smp, kind, f_obj, obs, g) = _identify_chunk(td, ch, certified, stats)
    # motion regions for every contact in S (not for colliding samples)
    items = []
    for s, (ident, Sl) in enumerate(results_ident):
        if ident.collision == ST_COLLIDING:
            continue
        for c, k in Sl:
            items.append(_Item(s, int(kind[k]), int(f_obj[k]), int(obs[k]), int(g[k])))
    stats.motion_items += len(items)
    if items:
        _motion_batch(td, ch, items, motion_budget, stats, certified)
    citems = []
    for it in items:
        if it.result.label > 0:
            ci = _Item(it.smp, it.kind, it.f_obj, it.obs, it.g)
            citems.append(ci)
            it.corr = ci
    stats.corrective_items += len(citems)
    if citems:
        _corrective_batch(td, ch, citems, corrective_budget, stats, certified)
    per_results = [[] for _ in range(S)]
    for it in items:
        corr = it.corr.result if it.corr is not None else None
        contact = _item_contact(td, it)
        per_results[it.smp].append(ContactResult(contact, it.result, corr))
    out = []
    for s, (ident, _) in enumerate(results_ident):
        out.append(classify_configuration(ch.c_exact[s], ch.v_exact[s], ident, per_results[s],
                                          index=ch.start + s))
        if progress is not None:
            progress(ch.start + s + 1, total)
    return out
