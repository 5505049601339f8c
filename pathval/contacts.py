"""Basic contacts and their certified geometry at a measured configuration.

A basic contact is a vertex of the object on an edge of an obstacle (``"vertex-edge"``)
or an edge of the object on a vertex of an obstacle (``"edge-vertex"``). For a measured
configuration ``c`` and the uncertainty of the task (``docs/model.md``), this module
encloses, for every realization of the uncertainty sources (a)-(d):

* the gap function ``phi`` (signed, unnormalized: positive when the features are apart),
* the position of the contact point along the edge, and the applicability conditions,
* the contact quantities used by the motion analysis: ``d = p - r`` and the contact normal
  ``nu`` (acting on the object, unnormalized), both in world axes,
* for the error-corrective test, the configuration error ``Delta = c_A - c`` and the gap
  at the nominal configuration with realized shapes.

Every enclosure is sound (interval arithmetic over exact rationals, certified sin/cos):
each quantity of every realization lies in its interval. The uncertain parameters that
matter most (the object's orientation error, the obstacle's orientation error, friction)
are carried in a :class:`ParameterBox` so that callers can subdivide it.

Frames. The object's actual pose is ``c ∘ δ`` with δ the composed body-frame error of
sources (c) and (d) (``docs/model.md``); the obstacle's actual pose is the placement error
(b) about its ``origin``. Gaps are computed in *relative* frames (object vertex in the
obstacle's frame, obstacle vertex in the object's body frame) so that each edge carries
only its own tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from exactgeo import Interval, Q, Truth
from flint import fmpq

from . import geometry as g
from .errors import UnsupportedError

__all__ = [
    "BasicContact",
    "ParameterBox",
    "ContactGeometry",
    "body_pose_error_bound",
    "parameter_box",
    "contact_geometry",
    "candidate_contacts",
    "polygon_vertex_convexity",
]

VERTEX_EDGE = "vertex-edge"
EDGE_VERTEX = "edge-vertex"


@dataclass(frozen=True, order=True)
class BasicContact:
    """A pair of features: ``kind`` is "vertex-edge" (object vertex ``object_feature`` on
    edge ``obstacle_feature`` of obstacle ``obstacle``) or "edge-vertex" (object edge on
    obstacle vertex). Edge j runs from vertex j to vertex j+1."""

    kind: str
    object_feature: int
    obstacle: str
    obstacle_feature: int

    def __post_init__(self):
        if self.kind not in (VERTEX_EDGE, EDGE_VERTEX):
            raise ValueError(f"contact kind must be 'vertex-edge' or 'edge-vertex', got {self.kind!r}")

    def describe(self) -> str:
        if self.kind == VERTEX_EDGE:
            return (
                f"object vertex {self.object_feature} on edge {self.obstacle_feature} "
                f"of '{self.obstacle}'"
            )
        return (
            f"object edge {self.object_feature} on vertex {self.obstacle_feature} "
            f"of '{self.obstacle}'"
        )

    def as_dict(self) -> dict:
        return {
            "kind": self.kind,
            "object_feature": self.object_feature,
            "obstacle": self.obstacle,
            "obstacle_feature": self.obstacle_feature,
        }


@dataclass(frozen=True)
class ParameterBox:
    """The uncertain parameters a caller may subdivide.

    ``obj_rot``: orientation error of the object (sources c + d), radians;
    ``obs_rot``: orientation error of the obstacle's placement (b), radians;
    ``mu``: the friction coefficient.
    """

    obj_rot: Interval
    obs_rot: Interval
    mu: Interval

    def split(self) -> tuple["ParameterBox", "ParameterBox"] | None:
        """Bisect the widest parameter (angles weighted 100x over friction); None if all
        are points."""
        cands = [
            (self.obj_rot.width * 100, "obj_rot"),
            (self.obs_rot.width * 100, "obs_rot"),
            (self.mu.width, "mu"),
        ]
        w, name = max(cands, key=lambda t: t[0])
        if w == 0:
            return None
        iv = getattr(self, name)
        m = iv.mid
        return (
            replace(self, **{name: Interval(iv.lo, m)}),
            replace(self, **{name: Interval(m, iv.hi)}),
        )

    def corners(self):
        """The (at most 8) corner parameter points (as point boxes)."""
        out = []
        for a in {self.obj_rot.lo, self.obj_rot.hi}:
            for b in {self.obs_rot.lo, self.obs_rot.hi}:
                for m in {self.mu.lo, self.mu.hi}:
                    out.append(ParameterBox(Interval(a), Interval(b), Interval(m)))
        return out

    def midpoint(self) -> "ParameterBox":
        return ParameterBox(
            Interval(self.obj_rot.mid), Interval(self.obs_rot.mid), Interval(self.mu.mid)
        )

    def as_dict(self) -> dict:
        def f(iv):
            return str(iv.lo) if iv.is_point else [str(iv.lo), str(iv.hi)]

        return {"object_rotation_error": f(self.obj_rot), "obstacle_rotation_error": f(self.obs_rot),
                "mu": f(self.mu)}


def body_pose_error_bound(task) -> tuple[fmpq, fmpq, fmpq]:
    """Bounds ``(X, Y, Θ)`` of the composed body-frame pose error δ = δc ∘ δd of sources
    (c) and (d): ``|δθ| <= Θc + Θd``, ``|δx| <= xc + xd + yd·Θc``,
    ``|δy| <= yc + yd + xd·Θc`` (``|sin t| <= |t|``, ``|cos t| <= 1``;
    ``proofs/pose_composition.py``)."""
    gc = task.uncertainty.gripper
    gd = task.uncertainty.object_in_gripper
    return (
        gc.x + gd.x + gd.y * gc.theta,
        gc.y + gd.y + gd.x * gc.theta,
        gc.theta + gd.theta,
    )


def parameter_box(task, obstacle) -> ParameterBox:
    """The full parameter box of a contact with ``obstacle`` (an Obstacle)."""
    _, _, th = body_pose_error_bound(task)
    ph = obstacle.placement.theta
    c = task.control
    return ParameterBox(Interval(-th, th), Interval(-ph, ph), Interval(c.mu_lo, c.mu_hi))


def polygon_vertex_convexity(vertices, i, tolerance) -> Truth:
    """Can vertex i of a CCW polygon be convex (interior angle <= 180°) when every vertex
    moves within ``tolerance`` (box)?  TRUE: certainly convex; FALSE: certainly reflex."""
    n = len(vertices)
    prev, cur, nxt = vertices[(i - 1) % n], vertices[i], vertices[(i + 1) % n]
    a = g.sub(g.box_around(cur, 2 * tolerance), g.box(prev))
    b = g.sub(g.box_around(nxt, 2 * tolerance), g.box(cur))
    o = g.cross(a, b)
    if o.lo >= 0:
        return Truth.TRUE
    if o.hi < 0:
        return Truth.FALSE
    return Truth.UNDETERMINED


@dataclass(frozen=True)
class ContactGeometry:
    """Certified enclosures of one basic contact at one measured configuration, over the
    realizations allowed by ``params`` (and the full boxes of the other sources).

    ``gap``: gap function (unnormalized; > 0 apart). ``along``/``along_max``: the contact
    point's position along the edge, measured from the edge's midpoint, is
    ``along / along_max`` in [-1/2, 1/2] (the midpoint makes the enclosures independent of
    the edge's direction, so mirrored tasks get mirrored enclosures).
    ``applicable``: can the adjacent edges stay outside (TRUE certain, FALSE impossible).
    ``d``, ``nu``: contact point relative to the object's reference point, and the contact
    normal on the object (unnormalized), world axes. ``p``: the contact point, world.
    ``delta_t``, ``delta_theta``: configuration error c_A - c (relative pose of the object
    with respect to the obstacle minus the measured one); ``d_rel``, ``nu_rel``: d and ν in
    the axes of the obstacle's actual frame (the frame of ``delta_t``). ``gap_at_c``: the gap at the
    measured configuration with realized shapes and nominal placement. ``curvature``: a
    bound K with |N·Δ + gap_at_c| <= K (second-order remainder, ``proofs/corrective.py``).
    """

    contact: BasicContact
    params: ParameterBox
    gap: Interval
    along: Interval
    along_max: Interval
    applicable: Truth
    d: g.Box
    nu: g.Box
    p: g.Box
    delta_t: g.Box
    delta_theta: Interval
    gap_at_c: Interval
    curvature: Interval
    d_rel: g.Box
    nu_rel: g.Box

    @property
    def compatible(self) -> Truth:
        """Can the contact occur: gap 0 possible, contact point within the edge possible,
        applicable possible. TRUE only when all three hold for every realization."""
        zero_gap = _truth_contains_zero(self.gap)
        inside = _truth_in_edge(self.along, self.along_max)
        return zero_gap & inside & self.applicable

    @property
    def certainly_penetrating(self) -> bool:
        """Every realization puts the vertex strictly on the inner side within the edge."""
        return self.gap.hi < 0 and _truth_in_edge(self.along, self.along_max) is Truth.TRUE


def _truth_contains_zero(iv: Interval) -> Truth:
    if iv.lo > 0 or iv.hi < 0:
        return Truth.FALSE
    if iv.is_point:  # [0, 0]
        return Truth.TRUE
    return Truth.UNDETERMINED


def _truth_in_edge(num: Interval, den: Interval) -> Truth:
    """Is |num| <= den/2 (den > 0), i.e. the point within the edge?"""
    half = den * Q("1/2")
    if num.lo > half.hi or num.hi < -half.hi:
        return Truth.FALSE
    if num.hi <= half.lo and num.lo >= -half.lo:
        return Truth.TRUE
    return Truth.UNDETERMINED


def _nonneg_possible(iv: Interval) -> Truth:
    if iv.lo >= 0:
        return Truth.TRUE
    if iv.hi < 0:
        return Truth.FALSE
    return Truth.UNDETERMINED


class _PoseFrame:
    """The relative pose of the object w.r.t. one obstacle at configuration c, for one
    parameter box: rotations and translations as enclosures."""

    __slots__ = ("theta_obj", "rot_obj", "rot_rel", "rot_rel_inv", "rot_obs", "t_rel",
                 "delta_t", "delta_theta", "rot_c", "t_c", "rot_c_inv", "t_world")

    def __init__(self, task, c, obstacle, params: ParameterBox, *, dt_body=None, shift=None):
        # dt_body: the composed body-frame translation error δt (default: its whole
        # bounding box); shift: the obstacle placement translation s (default: its box).
        X, Y, _ = body_pose_error_bound(task)
        pb = obstacle.placement
        tc = (Q(c[0]), Q(c[1]))
        thc = Q(c[2])
        self.t_c = tc
        self.rot_c = g.rotation(thc)
        self.rot_c_inv = g.rotation(-thc)
        self.theta_obj = params.obj_rot + thc
        self.rot_obj = g.rotation(self.theta_obj)
        self.rot_obs = g.rotation(params.obs_rot)
        rot_obs_inv = g.rotation(-params.obs_rot)
        theta_rel = self.theta_obj - params.obs_rot
        self.rot_rel = g.rotation(theta_rel)
        self.rot_rel_inv = g.rotation(-theta_rel)
        # actual position of the reference point: t_c + R(θc) δt
        if dt_body is None:
            dt_body = (Interval(-X, X), Interval(-Y, Y))
        dt = g.rotate(self.rot_c, dt_body)
        self.t_world = g.add(g.box(tc), dt)
        o = g.box(obstacle.origin)
        s = shift if shift is not None else (Interval(-pb.x, pb.x), Interval(-pb.y, pb.y))
        inner = g.sub(g.add(g.sub(g.box(tc), o), dt), s)
        self.t_rel = g.add(g.rotate(rot_obs_inv, inner), o)
        self.delta_t = g.sub(self.t_rel, g.box(tc))
        self.delta_theta = params.obj_rot - params.obs_rot


def _tol_box(p, tol) -> g.Box:
    return g.box_around(p, tol) if tol else g.box(p)


def contact_geometry(task, c, contact: BasicContact, params: ParameterBox | None = None,
                     _frame: _PoseFrame | None = None, *, tolerances: bool = True) -> ContactGeometry:
    """Certified enclosures of ``contact`` at measured configuration ``c`` = (x, y, θ).

    Guarantee: for every realization of the uncertainty whose object/obstacle rotation
    errors and friction lie in ``params`` (default: the task's full box) every quantity of
    :class:`ContactGeometry` lies in its enclosure. Raises UnsupportedError when a
    tolerance is so large that an edge could shrink to a point.
    """
    obstacle = task.obstacle(contact.obstacle)
    if params is None:
        params = parameter_box(task, obstacle)
    fr = _frame or _PoseFrame(task, c, obstacle, params)
    obj = task.object
    eo, eO = (obj.tolerance, obstacle.tolerance) if tolerances else (fmpq(0), fmpq(0))
    if contact.kind == VERTEX_EDGE:
        return _vertex_edge(task, c, contact, params, fr, obj, obstacle, eo, eO)
    return _edge_vertex(task, c, contact, params, fr, obj, obstacle, eo, eO)


def _edge_vector(p, q, tol) -> g.Box:
    a = g.sub(_tol_box(q, 2 * tol) if tol else g.box(q), g.box(p))
    aa = a[0].square() + a[1].square()  # > 0 unless both components may be 0
    if aa.lo <= 0:  # excluded by the loader (every edge spans more than 2 tol in x or y)
        raise UnsupportedError(
            f"a tolerance of {tol} can shrink the edge from {p} to {q} to a point"
        )
    return a


def _vertex_edge(task, c, contact, params, fr, obj, obstacle, eo, eO) -> ContactGeometry:
    n = len(obj.vertices)
    m = len(obstacle.vertices)
    i, j = contact.object_feature, contact.obstacle_feature
    Pb = obj.vertices[i]
    Pbox = _tol_box(Pb, eo)
    A, B = obstacle.vertices[j], obstacle.vertices[(j + 1) % m]
    Mbox = _tol_box(_mid(A, B), eO)  # midpoint of the realized edge
    a = _edge_vector(A, B, eO)  # B' - A' (each endpoint within eO)
    P_rel = g.add(fr.t_rel, g.rotate(fr.rot_rel, Pbox))
    rel = g.sub(P_rel, Mbox)
    gap = -g.cross(a, rel)
    along = g.dot(rel, a)
    along_max = g.dot(a, a)
    n_o = g.rot_minus_90(a)  # outward normal of the obstacle edge (obstacle frame)
    app = Truth.TRUE
    for k in ((i + 1) % n, (i - 1) % n):
        e_body = g.sub(_tol_box(obj.vertices[k], 2 * eo), g.box(Pb))
        app = app & _nonneg_possible(g.dot(n_o, g.rotate(fr.rot_rel, e_body)))
    app = app & _possibly(polygon_vertex_convexity(obj.vertices, i, eo))
    d = g.rotate(fr.rot_obj, Pbox)
    nu = g.rotate(fr.rot_obs, n_o)
    p = g.add(fr.t_world, d)  # the contact point, world
    # gap at the measured configuration (no pose error), realized shapes, nominal placement
    P_c = g.add(g.box(fr.t_c), g.rotate(fr.rot_c, Pbox))
    gap_c = -g.cross(a, g.sub(P_c, Mbox))
    # |½ g''| <= ½ |nu| |P_b'| Δθ²   (vertex-edge: no mixed term; proofs/corrective.py)
    curv = g.l1_norm(n_o) * g.l1_norm(Pbox) * fr.delta_theta.square() * Q("1/2")
    d_rel = g.rotate(fr.rot_rel, Pbox)
    return ContactGeometry(contact, params, gap, along, along_max, app, d, nu, p,
                           fr.delta_t, fr.delta_theta, gap_c, curv, d_rel, n_o)


def _possibly(t: Truth) -> Truth:
    return Truth.UNDETERMINED if t is Truth.UNDETERMINED else t


def _edge_vertex(task, c, contact, params, fr, obj, obstacle, eo, eO) -> ContactGeometry:
    n = len(obj.vertices)
    m = len(obstacle.vertices)
    k, j = contact.object_feature, contact.obstacle_feature
    U, V = obj.vertices[k], obj.vertices[(k + 1) % n]
    Mbox = _tol_box(_mid(U, V), eo)  # midpoint of the realized edge
    a = _edge_vector(U, V, eo)
    W = obstacle.vertices[j]
    Wbox = _tol_box(W, eO)
    W_body = g.rotate(fr.rot_rel_inv, g.sub(Wbox, fr.t_rel))
    rel = g.sub(W_body, Mbox)
    gap = -g.cross(a, rel)
    along = g.dot(rel, a)
    along_max = g.dot(a, a)
    m_out = g.rot_minus_90(a)  # outward normal of the object edge (body frame)
    app = Truth.TRUE
    for q in ((j + 1) % m, (j - 1) % m):
        e_obs = g.sub(_tol_box(obstacle.vertices[q], 2 * eO), g.box(W))
        app = app & _nonneg_possible(g.dot(m_out, g.rotate(fr.rot_rel_inv, e_obs)))
    app = app & _possibly(polygon_vertex_convexity(obstacle.vertices, j, eO))
    # contact point on the object edge: M' + λ a, λ in [-1/2, 1/2] ∩ enclosure of along/along_max
    lam = _clip_half(along, along_max)
    pb = g.add(Mbox, g.scale(lam, a))
    d = g.rotate(fr.rot_obj, pb)
    nu = g.rotate(fr.rot_obj, g.rot_plus_90(a))  # inward normal of the object edge
    p = g.add(fr.t_world, d)
    W_c = g.rotate(fr.rot_c_inv, g.sub(Wbox, g.box(fr.t_c)))
    gap_c = -g.cross(a, g.sub(W_c, Mbox))
    # |½ g''| <= |nu| (½ |W - t| Δθ² + |Δt| |Δθ|)   (proofs/corrective.py)
    w_dist = g.l1_norm(g.sub(Wbox, g.box(fr.t_c))) + g.l1_norm(fr.delta_t)
    curv = g.l1_norm(a) * (
        w_dist * fr.delta_theta.square() * Q("1/2") + g.l1_norm(fr.delta_t) * abs(fr.delta_theta)
    )
    d_rel = g.rotate(fr.rot_rel, pb)
    nu_rel = g.rotate(fr.rot_rel, g.rot_plus_90(a))
    return ContactGeometry(contact, params, gap, along, along_max, app, d, nu, p,
                           fr.delta_t, fr.delta_theta, gap_c, curv, d_rel, nu_rel)


def _clip_half(num: Interval, den: Interval) -> Interval:
    """An enclosure of num/den intersected with [-1/2, 1/2] (den > 0); the whole of
    [-1/2, 1/2] if disjoint or if the enclosure of den contains 0 (the true value is in
    [-1/2, 1/2] either way)."""
    h = fmpq(1, 2)
    if not den.excludes_zero():
        return Interval(-h, h)
    q = num / den
    lo, hi = max(q.lo, -h), min(q.hi, h)
    if lo > hi:
        return Interval(-h, h)
    return Interval(lo, hi).rounded(80)


def _mid(p, q):
    return ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2)


def candidate_contacts(task, obstacle):
    """Every basic contact between the object and ``obstacle`` (both kinds)."""
    n, m = len(task.object.vertices), len(obstacle.vertices)
    for i in range(n):
        for j in range(m):
            yield BasicContact(VERTEX_EDGE, i, obstacle.name, j)
    for k in range(n):
        for j in range(m):
            yield BasicContact(EDGE_VERTEX, k, obstacle.name, j)
