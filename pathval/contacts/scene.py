"""Per-task data in one arithmetic, the samples of a path block, and bisection state.

:func:`scene_data` converts a task once per arithmetic (:mod:`exactgeo.arithmetics`) into
interval arrays: the object's and every obstacle's vertices (obstacles flattened into one
list of features), tolerance and pose-error boxes, certified world boxes of every obstacle
vertex and edge over its tolerance and placement error, the convexity of every vertex,
and the bisection trees of the parameter boxes. :class:`Samples` holds a block of path
samples as arrays; :class:`Item` is one (sample, basic contact) of a bisection. Everything
here is certified in the arithmetic it is built in (outward float or exact rational).

Built from the task's canonical polygons (:mod:`pathval.contacts.canonical`).

May use: :mod:`exactgeo`, :mod:`pathval.contacts.features`, :mod:`pathval.contacts.planar`,
:mod:`pathval.contacts.canonical`,
:mod:`pathval.errors`.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from exactgeo import ExactIntervals, Q
from exactgeo.floatintervals import TRUTH_TRUE, TRUTH_UNDETERMINED

from ..errors import UnsupportedError
from .features import (
    EDGE_VERTEX,
    VERTEX_EDGE,
    BasicContact,
    ParameterBox,
    body_pose_error_bound,
    parameter_box,
)
from .canonical import canonical_task
from .planar import cross, rotate, rotation, with_tolerance

__all__ = ["SceneData", "scene_data", "clear_cache", "BisectionTree", "Samples", "rerun_exact", "Item",
           "item_arrays", "convexity_code", "box_bounds", "params_of"]


class BisectionTree:
    """The bisection tree of one root ParameterBox: node 1 is the root, the halves of
    node k are 2k and 2k+1 (:meth:`ParameterBox.split` order). Node bounds are kept in
    the scalars of one arithmetic. ``split``: the halving rule of another kind of box
    (a function of a box returning its two halves or None; default
    :meth:`ParameterBox.split`), for instance the shared sub-boxes of the joint motion."""

    def __init__(self, root, cls, split=None):
        self.cls = cls
        self._split = split
        self.boxes = {1: root}
        self._bounds: dict = {}
        self._kids: dict = {}
        self._corners: dict = {}

    def box(self, node) -> ParameterBox:
        return self.boxes[node]

    def bounds(self, node):
        b = self._bounds.get(node)
        if b is None:
            b = self._bounds[node] = box_bounds(self.cls, self.boxes[node])
        return b

    def corners(self, node):
        """``ParameterBox.corners()`` of the node, each with its bounds (cached)."""
        c = self._corners.get(node)
        if c is None:
            c = self._corners[node] = [(p, box_bounds(self.cls, p))
                                       for p in self.boxes[node].corners()]
        return c

    def children(self, node):
        if node in self._kids:
            return self._kids[node]
        box = self.boxes[node]
        halves = box.split() if self._split is None else self._split(box)
        if halves is None:
            self._kids[node] = None
            return None
        a, b = 2 * node, 2 * node + 1
        self.boxes[a], self.boxes[b] = halves
        self._kids[node] = (a, b)
        return (a, b)


def box_bounds(cls, b: ParameterBox) -> tuple:
    """The six bounds (obj_rot, obs_rot, mu) of a parameter box in ``cls``'s scalars."""
    return tuple(x for iv in (b.obj_rot, b.obs_rot, b.mu) for x in cls.bounds_of(iv))


def params_of(cls, bounds) -> tuple:
    """Interval arrays (obj_rot, obs_rot, mu) from a list of six-bound tuples."""
    cols = list(zip(*bounds)) if bounds else [()] * 6
    return tuple(cls.from_bounds(cols[2 * k], cols[2 * k + 1]) for k in range(3))


def convexity_code(cls, vx, vy, prev, cur, nxt, box2, zero) -> np.ndarray:
    """Can vertex ``cur`` of a CCW polygon be convex (interior angle <= 180°) when every
    vertex moves within its tolerance box (``box2`` = twice the tolerance)? Kleene int8:
    TRUE certainly convex, FALSE certainly reflex."""
    ax = with_tolerance(cls, vx[cur], box2, zero) - vx[prev]
    ay = with_tolerance(cls, vy[cur], box2, zero) - vy[prev]
    bx = with_tolerance(cls, vx[nxt], box2, zero) - vx[cur]
    by = with_tolerance(cls, vy[nxt], box2, zero) - vy[cur]
    return cross(ax, ay, bx, by).is_nonnegative()


class SceneData:
    """One task in one arithmetic ``cls`` (module docstring). Lazy where costly."""

    def __init__(self, task, cls):
        self.task = task
        self.cls = cls
        obj = task.object
        self.n = n = len(obj.vertices)
        self.ovx = cls.from_fmpq([v[0] for v in obj.vertices])
        self.ovy = cls.from_fmpq([v[1] for v in obj.vertices])
        self.eo = obj.tolerance
        self.eo_box = cls.symmetric(obj.tolerance)
        self.eo2_box = cls.symmetric(2 * obj.tolerance)
        X, Y, TH = body_pose_error_bound(task)
        self.XB, self.YB, self.THB = cls.symmetric(X), cls.symmetric(Y), cls.symmetric(TH)
        ctl = task.control
        self.b = cls.from_fmpq(ctl.b)
        self.bt = cls.from_fmpq(ctl.b_theta)
        self.inv_L2 = cls.from_fmpq(ctl.b / ctl.b_theta)
        nx = (np.arange(n) + 1) % n  # midpoints of the object's edges
        self.omx, self.omy = (self.ovx + self.ovx[nx]) * 0.5, (self.ovy + self.ovy[nx]) * 0.5
        obs = task.obstacles
        self.obstacles = obs
        self.names = [ob.name for ob in obs]
        self.index = {name: k for k, name in enumerate(self.names)}
        self.m = np.array([len(ob.vertices) for ob in obs], dtype=np.int64)
        self.off = np.concatenate([[0], np.cumsum(self.m)[:-1]]).astype(np.int64)
        self.M = M = int(self.m.sum())
        self.g_obs = np.repeat(np.arange(len(obs)), self.m)
        local = np.arange(M) - self.off[self.g_obs]
        self.g_local = local
        self.g_next = self.off[self.g_obs] + (local + 1) % self.m[self.g_obs]
        self.g_prev = self.off[self.g_obs] + (local - 1) % self.m[self.g_obs]
        self.eO_zero = np.array([ob.tolerance == 0 for ob in obs], dtype=bool)
        self._per_obstacle: dict = {}
        # obstacles with the same placement angle share one bisection tree
        trees: dict = {}
        self.tree_of = []
        for ob in obs:
            key = (int(ob.placement.theta.p), int(ob.placement.theta.q))
            if key not in trees:
                trees[key] = BisectionTree(parameter_box(task, ob), cls)
            self.tree_of.append(trees[key])
        self._contacts: dict = {}

    # ------------------------------------------------------------ obstacle features (lazy)
    @cached_property
    def _features(self):
        cls, obs = self.cls, self.obstacles
        allv = [v for ob in obs for v in ob.vertices]
        gvx, gvy = cls.from_fmpq([v[0] for v in allv]), cls.from_fmpq([v[1] for v in allv])
        nx = self.g_next  # edge midpoints, in this arithmetic (exact in exact intervals)
        return gvx, gvy, (gvx + gvx[nx]) * 0.5, (gvy + gvy[nx]) * 0.5

    @property
    def gvx(self):
        """x of every obstacle vertex (obstacles flattened)."""
        return self._features[0]

    @property
    def gvy(self):
        return self._features[1]

    @property
    def gmx(self):
        """x of the midpoint of every obstacle edge."""
        return self._features[2]

    @property
    def gmy(self):
        return self._features[3]

    @cached_property
    def _placements(self):
        cls, obs = self.cls, self.obstacles
        return (cls.symmetric([ob.tolerance for ob in obs]),
                cls.symmetric([2 * ob.tolerance for ob in obs]),
                cls.symmetric([ob.placement.x for ob in obs]),
                cls.symmetric([ob.placement.y for ob in obs]),
                cls.symmetric([ob.placement.theta for ob in obs]),
                cls.from_fmpq([ob.origin[0] for ob in obs]),
                cls.from_fmpq([ob.origin[1] for ob in obs]))

    eO_box = property(lambda self: self._placements[0], doc="[-tol, tol] per obstacle")
    eO2_box = property(lambda self: self._placements[1], doc="[-2 tol, 2 tol] per obstacle")
    pxB = property(lambda self: self._placements[2], doc="placement x error box")
    pyB = property(lambda self: self._placements[3], doc="placement y error box")
    pthB = property(lambda self: self._placements[4], doc="placement angle error box")
    orx = property(lambda self: self._placements[5], doc="x of each obstacle's origin")
    ory = property(lambda self: self._placements[6], doc="y of each obstacle's origin")

    def obstacle_coords(self, o):
        """The vertex coordinate arrays of obstacle ``o`` alone (without building the
        arrays of every obstacle when they are not there yet)."""
        if "_features" in self.__dict__:
            off, m = int(self.off[o]), int(self.m[o])
            return self.gvx[off:off + m], self.gvy[off:off + m]
        hit = self._per_obstacle.get(o)
        if hit is None:
            vs = self.obstacles[o].vertices
            hit = self._per_obstacle[o] = (self.cls.from_fmpq([v[0] for v in vs]),
                                           self.cls.from_fmpq([v[1] for v in vs]))
        return hit

    def contact(self, kind, f_obj, o, j) -> BasicContact:
        """The BasicContact of (kind code 0/1, object feature, obstacle index, local j)."""
        key = (kind, f_obj, o, j)
        c = self._contacts.get(key)
        if c is None:
            c = self._contacts[key] = BasicContact(
                VERTEX_EDGE if kind == 0 else EDGE_VERTEX, int(f_obj), self.names[o], int(j))
        return c

    def contact_of(self, it) -> BasicContact:
        """The BasicContact of a bisection :class:`Item`."""
        return self.contact(it.kind, it.f_obj, it.obs, int(self.g_local[it.g]))

    def item_of(self, contact: BasicContact):
        """(kind code, object feature, obstacle index, global feature) of a contact."""
        o = self.index[contact.obstacle]
        return (0 if contact.kind == VERTEX_EDGE else 1, contact.object_feature, o,
                int(self.off[o]) + contact.obstacle_feature)

    # ---------------------------------------------------------------- scene boxes
    @cached_property
    def vertex_boxes(self):
        """World boxes (x, y) of every obstacle vertex over its tolerance and placement."""
        cls, go = self.cls, self.g_obs
        if self.M == 0:
            e = cls.zeros(0)
            return e, e
        vx = with_tolerance(cls, self.gvx, self.eO_box[go], self.eO_zero[go])
        vy = with_tolerance(cls, self.gvy, self.eO_box[go], self.eO_zero[go])
        rot = rotation(self.pthB[go])
        ox, oy = self.orx[go], self.ory[go]
        rx, ry = rotate(rot, vx - ox, vy - oy)
        return (rx + ox) + self.pxB[go], (ry + oy) + self.pyB[go]

    @cached_property
    def edge_boxes(self):
        vbx, vby = self.vertex_boxes
        nx = self.g_next
        return vbx.hull(vbx[nx]), vby.hull(vby[nx])

    @cached_property
    def obstacle_boxes(self):
        """(x lo, x hi, y lo, y hi) per obstacle: the hull of its vertex boxes."""
        vbx, vby = self.vertex_boxes
        if self.M == 0:
            return tuple(np.zeros(0) for _ in range(4))
        return tuple((np.minimum if low else np.maximum).reduceat(a, self.off)
                     for a, low in ((vbx.lo, True), (vbx.hi, False), (vby.lo, True),
                                    (vby.hi, False)))

    # ---------------------------------------------------------------- convexity, edges
    @cached_property
    def convexity(self):
        """(object vertices, obstacle vertices) Kleene int8, in this arithmetic (a float
        arithmetic may leave some undetermined: :meth:`convexity_at` decides those)."""
        cls, n, M = self.cls, self.n, self.M
        idx = np.arange(n)
        co = convexity_code(cls, self.ovx, self.ovy, (idx - 1) % n, idx, (idx + 1) % n,
                            self.eo2_box, self.eo == 0)
        if M:
            go = self.g_obs
            cO = convexity_code(cls, self.gvx, self.gvy, self.g_prev, np.arange(M),
                                self.g_next, self.eO2_box[go], self.eO_zero[go])
        else:
            cO = np.zeros(0, dtype=np.int8)
        return co, cO

    def convexity_at(self, obstacle: bool, idx) -> np.ndarray:
        """The convexity codes of object (or, with ``obstacle``, global obstacle) vertices
        ``idx``; entries this arithmetic leaves undetermined are decided once in exact
        arithmetic (same function, that vertex only)."""
        codes = self.convexity[1 if obstacle else 0]
        und = codes[idx] == TRUTH_UNDETERMINED
        if not und.any() or self.cls.exact:
            return codes[idx]
        for k in np.unique(np.asarray(idx)[und]):
            if obstacle:
                ob = self.obstacles[int(self.g_obs[k])]
                codes[k] = _exact_convexity(ob.vertices, int(self.g_local[k]), ob.tolerance)
            else:
                codes[k] = _exact_convexity(self.task.object.vertices, int(k), self.eo)
        return codes[idx]

    def convexity_untoleranced(self, obstacle: bool, idx) -> np.ndarray:
        """Convexity with zero tolerance (exact orientation of three vertices), decided
        in exact arithmetic for each vertex on first use."""
        out = np.empty(np.size(idx), dtype=np.int8)
        for k, i in enumerate(np.atleast_1d(idx)):
            key = (obstacle, int(i))
            code = self._per_obstacle.get(key)
            if code is None:
                if obstacle:
                    ob = self.obstacles[int(self.g_obs[i])]
                    code = _exact_convexity(ob.vertices, int(self.g_local[i]), 0)
                else:
                    code = _exact_convexity(self.task.object.vertices, int(i), 0)
                self._per_obstacle[key] = code
            out[k] = code
        return out

    @cached_property
    def edges_ok(self):
        """(object edges, obstacle edges): ``|a|² > 0`` certain for the realized edge
        vector a (exact for entries the floats leave open)."""
        cls, n = self.cls, self.n
        idx = np.arange(n)
        nxt = (idx + 1) % n
        ax = with_tolerance(cls, self.ovx[nxt], self.eo2_box, self.eo == 0) - self.ovx
        ay = with_tolerance(cls, self.ovy[nxt], self.eo2_box, self.eo == 0) - self.ovy
        ok_o = (ax * ax + ay * ay).is_positive() == TRUTH_TRUE
        if self.M:
            go, nx = self.g_obs, self.g_next
            bx = with_tolerance(cls, self.gvx[nx], self.eO2_box[go], self.eO_zero[go]) - self.gvx
            by = with_tolerance(cls, self.gvy[nx], self.eO2_box[go], self.eO_zero[go]) - self.gvy
            ok_O = (bx * bx + by * by).is_positive() == TRUTH_TRUE
        else:
            ok_O = np.zeros(0, dtype=bool)
        if not cls.exact and not (ok_o.all() and ok_O.all()):
            eo_, eO_ = self.exact().edges_ok
            ok_o, ok_O = ok_o | eo_, ok_O | eO_
        return ok_o, ok_O

    def check_edges(self, kinds, f_obj, g_obs) -> None:
        """Raise UnsupportedError when a tolerance can shrink an edge in use to a point."""
        ok_o, ok_O = self.edges_ok
        for k in np.flatnonzero((kinds == 1) & ~ok_o[f_obj]):
            v = self.task.object.vertices
            i = int(f_obj[k])
            _degenerate(v[i], v[(i + 1) % self.n], self.eo)
        if self.M:
            for k in np.flatnonzero((kinds == 0) & ~ok_O[g_obs]):
                g = int(g_obs[k])
                ob = self.obstacles[int(self.g_obs[g])]
                j = int(self.g_local[g])
                _degenerate(ob.vertices[j], ob.vertices[(j + 1) % len(ob.vertices)], ob.tolerance)

    def exact(self) -> SceneData:
        """The same task in exact rational intervals."""
        return self if self.cls.exact else scene_data(self.task, ExactIntervals)


def _exact_convexity(vertices, i, tol) -> int:
    """:func:`convexity_code` of vertex ``i`` alone, in exact rational intervals."""
    E = ExactIntervals
    n = len(vertices)
    three = [vertices[(i - 1) % n], vertices[i], vertices[(i + 1) % n]]
    vx, vy = E.from_fmpq([v[0] for v in three]), E.from_fmpq([v[1] for v in three])
    return int(convexity_code(E, vx, vy, np.array([0]), np.array([1]), np.array([2]),
                              E.symmetric(2 * tol), tol == 0)[0])


def _degenerate(p, q, tol):
    raise UnsupportedError(f"a tolerance of {tol} can shrink the edge from {p} to {q} to a point")


_CACHE: dict = {}


def scene_data(task, cls) -> SceneData:
    """The (cached) :class:`SceneData` of ``task`` in arithmetic ``cls``: of its canonical
    polygons (:func:`pathval.contacts.canonical.canonical_task`: flat vertices removed,
    abutting obstacles of one part fused), so ``SceneData.task`` is that canonical task
    and the contacts' vertex and edge numbers refer to it."""
    key = (id(task), cls)
    hit = _CACHE.get(key)
    if hit is not None and hit[0] is task:
        return hit[1]
    canon = canonical_task(task)
    if canon is not task:
        sd = scene_data(canon, cls)  # one SceneData for both: td.exact() finds it again
        if len(_CACHE) > 32:
            _CACHE.clear()
        _CACHE[key] = (task, sd)
        return sd
    sd = SceneData(task, cls)
    if len(_CACHE) > 32:
        _CACHE.clear()
    _CACHE[key] = (task, sd)
    return sd


def clear_cache() -> None:
    """Forget every cached :class:`SceneData` (benchmarks: cold runs)."""
    _CACHE.clear()


class Samples:
    """A block of path samples ``(c, v)`` as arrays of one arithmetic, with their exact
    values; ``start`` is the index of the first one in the path.

    **Pieces.** With ``ends`` (one end configuration per sample, or None for a point),
    sample k stands for the whole straight piece of path from ``c_exact[k]`` to
    ``c_end[k]`` (``docs/model.md``, "The path"): its pose arrays are the hull of both
    ends, which contains every configuration of the piece (each coordinate is linear
    along it). Every function that takes the poses as interval arrays (identification,
    collision status, motion regions, the error-corrective margin) then encloses its
    quantity over every configuration of the piece at once: the path parameter is one
    more interval dimension of the same code."""

    def __init__(self, cls, samples, start=0, ends=None):
        self.start = start
        self.cls = cls
        self.c_exact = [tuple(Q(x) for x in c) for c, _ in samples]
        self.v_exact = [tuple(Q(x) for x in v) for _, v in samples]
        self.S = S = len(samples)
        ends = list(ends) if ends is not None else [None] * S
        self.c_end = [None if e is None else tuple(Q(x) for x in e) for e in ends]
        flat_c = [x for c in self.c_exact for x in c]
        flat_v = [x for v in self.v_exact for x in v]
        C = cls.from_fmpq(flat_c).reshape(S, 3) if S else cls.zeros((0, 3))
        self._c0 = C
        if any(e is not None for e in self.c_end):
            flat_e = [x for c, e in zip(self.c_exact, self.c_end) for x in (c if e is None else e)]
            C = C.hull(cls.from_fmpq(flat_e).reshape(S, 3))
        V = cls.from_fmpq(flat_v).reshape(S, 3) if S else cls.zeros((0, 3))
        self.cx, self.cy, self.cth = C[:, 0], C[:, 1], C[:, 2]
        self.vx, self.vy, self.w = V[:, 0], V[:, 1], V[:, 2]

    def is_piece(self, s) -> bool:
        """Does sample ``s`` stand for a piece of positive length?"""
        e = self.c_end[s]
        return e is not None and e != self.c_exact[s]

    def subset(self, cls, smps) -> Samples:
        """Samples (or pieces) ``smps`` of this block in arithmetic ``cls`` (indices
        renumbered from 0): the exact re-runs of the certified mode."""
        return Samples(cls, [(self.c_exact[s], self.v_exact[s]) for s in smps],
                       ends=[self.c_end[s] for s in smps])

    def starts(self) -> Samples:
        """The same block with every piece replaced by its start configuration."""
        if all(e is None for e in self.c_end):
            return self
        pts = object.__new__(Samples)
        pts.__dict__.update(self.__dict__)
        pts.c_end = [None] * self.S
        C = self._c0
        pts.cx, pts.cy, pts.cth = C[:, 0], C[:, 1], C[:, 2]
        return pts

    def poses(self, smp):
        return self.cx[smp], self.cy[smp], self.cth[smp]

    def velocities(self, smp):
        return self.vx[smp], self.vy[smp], self.w[smp]


def rerun_exact(td, ch, samples, run):
    """The exact re-run of the certified mode, the one place it is done: ``run(tdx, chx,
    pos)`` on the samples ``samples`` of the block ``ch`` (indices into it), in exact
    rational intervals through the caller's own code (``tdx = td.exact()``, ``chx`` those
    samples renumbered from 0, ``pos`` the old index → the new one); returns what ``run``
    returns, or None when there is nothing to re-run. Which items go there is the
    caller's policy (:mod:`pathval.evaluation.escalation`; the identification's own tests
    in :mod:`pathval.contacts.identification`)."""
    smps = sorted(set(samples))
    if not smps:
        return None
    pos = {s: k for k, s in enumerate(smps)}
    return run(td.exact(), ch.subset(ExactIntervals, smps), pos)


class Item:
    """One (sample, basic contact) of a bisection: the state of the refinement driver
    (:func:`pathval.contacts.refinement.refine`) in :mod:`pathval.motion.regions` and
    :mod:`pathval.motion.corrective`. ``undecided``: the nodes the budget left undecided
    (empty: none), with their batch data in ``leaves``."""

    __slots__ = ("smp", "kind", "f_obj", "obs", "g", "level", "labels", "undecided",
                 "evaluated", "ill", "total", "saw_t", "saw_f", "result", "corr", "tree",
                 "leaves")

    def __init__(self, smp, kind, f_obj, obs, g, tree=None):
        self.smp, self.kind, self.f_obj, self.obs, self.g = smp, kind, f_obj, obs, g
        self.tree = tree  # None: the task's tree of the obstacle
        self.level = [1]
        self.labels: dict = {}
        self.undecided: list = []
        self.evaluated = 0
        self.ill = False
        self.total = None
        self.saw_t = self.saw_f = False
        self.result = None
        self.corr = None
        self.leaves: list = []  # (LevelData, index) of each undecided box

    def fresh(self) -> Item:
        """A new item for the same (sample, contact), to be run again from the root."""
        return Item(self.smp, self.kind, self.f_obj, self.obs, self.g)

    def tree_in(self, td) -> BisectionTree:
        return self.tree if self.tree is not None else td.tree_of[self.obs]


def item_arrays(items):
    return (np.array([it.kind for it in items], dtype=np.int64),
            np.array([it.f_obj for it in items], dtype=np.int64),
            np.array([it.obs for it in items], dtype=np.int64),
            np.array([it.g for it in items], dtype=np.int64))
