"""The Contact Identification Tool (paper §3.2.1), certified.

:func:`identify_contacts` returns, for a measured configuration ``c``, the set S of basic
contacts that ``c`` is compatible with and the flag d (distinguishable), with the
certified collision status of ``c``.

Guarantees (``docs/model.md``, "Contact identification"):

* **Sound compatibility.** A basic contact that occurs for some realization of the
  uncertainty (gap zero, contact point within the edge, adjacent edges outside) is always
  in S. S may contain contacts that cannot occur (over-approximation is the safe side).
* **Collision status.** ``"free"`` only when no realization makes the object overlap an
  obstacle; ``"colliding"`` only when every realization does; ``"possible"`` otherwise.
  The proof is by connectivity: when no feature pair can touch for any realization, the
  overlap status is the same for all realizations, and it is decided at one of them. A
  nominal overlap is treated as contact only when every piece of evidence of it (a vertex
  inside the other polygon, a proper edge crossing) involves a feature pair that may
  touch; evidence that involves none persists in every realization: colliding.
* **Distinguishability.** d is TRUE only when S holds at most one basic contact. Any two
  compatible basic contacts are assumed able to occur together; the forces of the double
  contact then include the forces of each single one (zero force at the other), so the
  two situations produce the same sensed configuration and force and cannot be told
  apart, whatever the force magnitude. This is weaker than the paper (which could
  separate contacts that never co-occur) and never wrong.
* Far-away obstacles and features are pruned with certified bounding boxes first.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import numpy as np

from exactgeo import Interval, Q, Truth

from . import geometry as g
from .contacts import (
    BasicContact,
    ContactGeometry,
    _PoseFrame,
    body_pose_error_bound,
    contact_geometry,
    parameter_box,
    VERTEX_EDGE,
    EDGE_VERTEX,
)

__all__ = [
    "ContactIdentification",
    "identify_contacts",
    "force_domain_generators",
    "FREE_OF_COLLISION",
    "COLLIDING",
    "POSSIBLY_COLLIDING",
]

FREE_OF_COLLISION, COLLIDING, POSSIBLY_COLLIDING = "free", "colliding", "possible"


@dataclass(frozen=True)
class ContactIdentification:
    """Result of :func:`identify_contacts`.

    ``contacts``: S, sorted; ``distinguishable``: d; ``collision``: "free", "colliding"
    or "possible"; ``touching``: feature pairs that may touch (S plus inapplicable ones);
    ``geometry``: the enclosures of each contact in S; ``notes``: human-readable reasons.
    """

    configuration: tuple
    contacts: tuple[BasicContact, ...]
    distinguishable: bool
    collision: str
    touching: tuple[BasicContact, ...]
    geometry: dict = field(repr=False, compare=False, default_factory=dict)
    notes: tuple[str, ...] = ()
    pairs_examined: int = 0

    @property
    def compatible(self) -> bool:
        return bool(self.contacts)


class _Scene:
    """Per-task precomputation: certified world bounding boxes of every obstacle vertex
    over tolerance and placement error."""

    def __init__(self, task):
        self.vertex_boxes = {}
        self.bbox = {}
        self.float_boxes = {}  # name -> (vertex lo/hi, edge lo/hi) as outward float arrays
        for ob in task.obstacles:
            pb = ob.placement
            rot = g.rotation(Interval(-pb.theta, pb.theta))
            o = g.box(ob.origin)
            s = (Interval(-pb.x, pb.x), Interval(-pb.y, pb.y))
            boxes = []
            for vtx in ob.vertices:
                vb = g.box_around(vtx, ob.tolerance) if ob.tolerance else g.box(vtx)
                boxes.append(g.add(g.add(g.rotate(rot, g.sub(vb, o)), o), s))
            self.vertex_boxes[ob.name] = boxes
            self.bbox[ob.name] = g.box_hull(boxes)
            vlo = np.array([[_down(b[0].lo), _down(b[1].lo)] for b in boxes])
            vhi = np.array([[_up(b[0].hi), _up(b[1].hi)] for b in boxes])
            elo = np.minimum(vlo, np.roll(vlo, -1, axis=0))
            ehi = np.maximum(vhi, np.roll(vhi, -1, axis=0))
            self.float_boxes[ob.name] = (vlo, vhi, elo, ehi)
        names = [ob.name for ob in task.obstacles]
        self.names = names
        if names:
            self.obs_lo = np.array([[_down(self.bbox[n][0].lo), _down(self.bbox[n][1].lo)] for n in names])
            self.obs_hi = np.array([[_up(self.bbox[n][0].hi), _up(self.bbox[n][1].hi)] for n in names])


def _down(q) -> float:
    """A float <= q (outward rounding of an exact rational; -inf below the float range)."""
    try:
        f = float(q)
    except OverflowError:
        return -math.inf if q < 0 else math.nextafter(math.inf, 0)
    return f if Q(f) <= q else math.nextafter(f, -math.inf)


def _up(q) -> float:
    """A float >= q (+inf above the float range)."""
    try:
        f = float(q)
    except OverflowError:
        return math.inf if q > 0 else math.nextafter(-math.inf, 0)
    return f if Q(f) >= q else math.nextafter(f, math.inf)


def _overlapping(lo, hi, blo, bhi):
    """Indices of the rows whose float boxes [lo, hi] may overlap the box [blo, bhi]
    (outward floats: a row left out certainly does not overlap)."""
    keep = np.all((lo <= bhi) & (hi >= blo), axis=1)
    return np.nonzero(keep)[0]


_SCENES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_SCENES_BY_ID: dict = {}


def _scene(task) -> _Scene:
    key = id(task)
    hit = _SCENES_BY_ID.get(key)
    if hit is not None and hit[0] is task:
        return hit[1]
    sc = _Scene(task)
    if len(_SCENES_BY_ID) > 64:
        _SCENES_BY_ID.clear()
    _SCENES_BY_ID[key] = (task, sc)
    return sc


def _object_vertex_boxes(task, c):
    """Certified world boxes of the object's vertices over sources (a), (c), (d)."""
    X, Y, TH = body_pose_error_bound(task)
    thc = Q(c[2])
    rot_c = g.rotation(thc)
    rot = g.rotation(Interval(thc - TH, thc + TH))
    t = g.add(g.box((c[0], c[1])), g.rotate(rot_c, (Interval(-X, X), Interval(-Y, Y))))
    eo = task.object.tolerance
    out = []
    for vtx in task.object.vertices:
        vb = g.box_around(vtx, eo) if eo else g.box(vtx)
        out.append(g.add(t, g.rotate(rot, vb)))
    return out


def _touch_possible(geom: ContactGeometry) -> bool:
    from .contacts import _truth_contains_zero, _truth_in_edge

    return (
        _truth_contains_zero(geom.gap) is not Truth.FALSE
        and _truth_in_edge(geom.along, geom.along_max) is not Truth.FALSE
    )


def identify_contacts(task, c, measured_wrench=None) -> ContactIdentification:
    """S, d and the collision status at measured configuration ``c = (x, y, θ)``.

    With ``measured_wrench = (f_x, f_y, τ)`` (sensed reaction on the object, τ about the
    reference point, world axes), contacts whose force domain F(c, CS) cannot produce a
    wrench within the sensor error (e) of it are removed from S (certainly incompatible).
    Certified as stated in the module docstring.
    """
    c = (Q(c[0]), Q(c[1]), Q(c[2]))
    scene = _scene(task)
    obj_boxes = _object_vertex_boxes(task, c)
    obj_bbox = g.box_hull(obj_boxes)
    n = len(task.object.vertices)
    S: list[BasicContact] = []
    touching: list[BasicContact] = []
    geoms: dict = {}
    notes: list[str] = []
    examined = 0
    near_obstacles = []
    blo = np.array([_down(obj_bbox[0].lo), _down(obj_bbox[1].lo)])
    bhi = np.array([_up(obj_bbox[0].hi), _up(obj_bbox[1].hi)])
    near_idx = _overlapping(scene.obs_lo, scene.obs_hi, blo, bhi) if scene.names else []
    edge_boxes_obj = [g.box_hull([obj_boxes[k], obj_boxes[(k + 1) % n]]) for k in range(n)]
    for idx in near_idx:
        ob = task.obstacles[int(idx)]
        if not g.boxes_may_overlap(obj_bbox, scene.bbox[ob.name]):
            continue
        near_obstacles.append(ob)
        m = len(ob.vertices)
        ob_boxes = scene.vertex_boxes[ob.name]
        frame = _PoseFrame(task, c, ob, parameter_box(task, ob))
        vlo, vhi, elo, ehi = scene.float_boxes[ob.name]
        near_vertices = _overlapping(vlo, vhi, blo, bhi)
        near_edges = _overlapping(elo, ehi, blo, bhi)
        edge_boxes_ob = {int(j): g.box_hull([ob_boxes[j], ob_boxes[(j + 1) % m]]) for j in near_edges}
        pairs = [BasicContact(VERTEX_EDGE, i, ob.name, int(j)) for i in range(n) for j in near_edges]
        pairs += [BasicContact(EDGE_VERTEX, k, ob.name, int(j)) for k in range(n) for j in near_vertices]
        for contact in pairs:
            if contact.kind == VERTEX_EDGE:
                if not g.boxes_may_overlap(obj_boxes[contact.object_feature],
                                           edge_boxes_ob[contact.obstacle_feature]):
                    continue
            else:
                if not g.boxes_may_overlap(edge_boxes_obj[contact.object_feature],
                                           ob_boxes[contact.obstacle_feature]):
                    continue
            examined += 1
            geom = contact_geometry(task, c, contact, frame_params(task, ob), _frame=frame)
            if not _touch_possible(geom):
                continue
            touching.append(contact)
            if geom.applicable is not Truth.FALSE:
                if measured_wrench is not None and not force_compatible(task, geom, measured_wrench):
                    notes.append(f"{contact.describe()} excluded by the sensed force")
                    continue
                S.append(contact)
                geoms[contact] = geom
    S.sort()
    touching.sort()
    collision = _collision_status(task, c, near_obstacles, touching, S, notes)
    d = len(S) <= 1
    if len(S) > 1:
        notes.append(
            f"{len(S)} basic contacts are compatible; they may occur together, so the "
            "contact situation cannot be identified from the sensed force"
        )
    return ContactIdentification(c, tuple(S), d, collision, tuple(touching), geoms,
                                 tuple(notes), examined)


def force_compatible(task, geom, measured):
    from .forces import force_compatible as fc

    return fc(task, geom, measured)


def frame_params(task, ob):
    return parameter_box(task, ob)


def _collision_status(task, c, near_obstacles, touching, S, notes, overlap_of=None,
                      defer=None) -> str | None:
    """Certified overlap status (see module docstring).

    ``overlap_of(ob)`` gives the nominal overlap (default: :func:`_nominal_overlap`);
    ``defer(ob, touching_here, overlap)`` lets a caller (the fast path) ask for None when
    its own enclosures cannot settle an obstacle. Shared by every evaluation backend.
    """
    overlap_of = overlap_of or (lambda ob: _nominal_overlap(task, c, ob))
    inapplicable = [t for t in touching if t not in S]
    if inapplicable:
        notes.append(
            "features may touch in a way that is not a valid contact (the object would "
            f"penetrate): {inapplicable[0].describe()}"
        )
        return POSSIBLY_COLLIDING
    if not near_obstacles:
        return FREE_OF_COLLISION
    verdicts = []
    for ob in near_obstacles:
        v = overlap_of(ob)
        touching_here = [t for t in touching if t.obstacle == ob.name]
        if defer is not None and defer(ob, bool(touching_here), v):
            return None
        if v is Truth.TRUE and not touching_here:
            notes.append(f"every realization of the uncertainty overlaps obstacle '{ob.name}'")
            return COLLIDING
        if v is Truth.TRUE:
            e, why = _overlap_explained(task, c, ob, touching_here)
            if e is Truth.FALSE:
                notes.append(f"every realization of the uncertainty overlaps obstacle "
                             f"'{ob.name}': {why}")
                return COLLIDING
            if e is Truth.UNDETERMINED:
                verdicts.append(POSSIBLY_COLLIDING)
                notes.append(f"overlap with obstacle '{ob.name}' could not be decided")
                continue
            notes.append(
                f"the nominal configuration overlaps obstacle '{ob.name}' by less than the "
                "uncertainty: treated as contact"
            )
        elif v is Truth.UNDETERMINED and not touching_here:
            verdicts.append(POSSIBLY_COLLIDING)
            notes.append(f"overlap with obstacle '{ob.name}' could not be decided")
    if POSSIBLY_COLLIDING in verdicts:
        return POSSIBLY_COLLIDING
    # No realization touches except through valid contacts (S), and every nominal overlap
    # can vanish through them: the overlap is the contact the compliant controller keeps.
    return FREE_OF_COLLISION


def _overlap_explained(task, c, ob, touching) -> tuple[Truth, str | None]:
    """For an object that overlaps obstacle ``ob`` at the nominal c: can every piece of
    evidence of the overlap vanish through a feature pair that may touch?

    The evidence is each vertex of one polygon strictly inside the other and each proper
    crossing of two edges. A vertex stays inside, and a crossing stays a crossing, in every
    realization unless one of the feature pairs involved can touch (the realization set is
    connected). FALSE (with the reason) when some evidence involves no pair that can
    touch: then every realization overlaps. TRUE when all of it does. UNDETERMINED when
    the nominal tests cannot be decided."""
    n, m = len(task.object.vertices), len(ob.vertices)
    ve = {(t.object_feature, t.obstacle_feature) for t in touching if t.kind == VERTEX_EDGE}
    ev = {(t.object_feature, t.obstacle_feature) for t in touching if t.kind == EDGE_VERTEX}
    obj_v_touch = {i for i, _ in ve}
    obs_v_touch = {j for _, j in ev}
    rot = g.rotation(Q(c[2]))
    t = g.box((c[0], c[1]))
    P = [g.add(t, g.rotate(rot, g.box(v))) for v in task.object.vertices]
    O = [g.box(v) for v in ob.vertices]
    unsure = False
    for i, pt in enumerate(P):
        r = _point_strictly_inside(pt, O)
        if r is Truth.UNDETERMINED:
            unsure = True
        elif r is Truth.TRUE and i not in obj_v_touch:
            return Truth.FALSE, f"object vertex {i} is inside it and cannot reach its boundary"
    for j, pt in enumerate(O):
        r = _point_strictly_inside(pt, P)
        if r is Truth.UNDETERMINED:
            unsure = True
        elif r is Truth.TRUE and j not in obs_v_touch:
            return Truth.FALSE, f"its vertex {j} is inside the object and cannot reach its boundary"
    for k in range(n):
        for j in range(m):
            r = _proper_crossing(P[k], P[(k + 1) % n], O[j], O[(j + 1) % m])
            if r is Truth.UNDETERMINED:
                unsure = True
            elif r is Truth.TRUE:
                pairs = {(k, j) in ev, (k, (j + 1) % m) in ev, (k, j) in ve, ((k + 1) % n, j) in ve}
                if True not in pairs:
                    return Truth.FALSE, f"object edge {k} crosses its edge {j} and cannot stop crossing"
    return (Truth.UNDETERMINED, None) if unsure else (Truth.TRUE, None)


def _nominal_overlap(task, c, ob) -> Truth:
    """Do the interiors of the object at the nominal c (no uncertainty) and the nominal
    obstacle overlap?  Certified (interval boxes of the object's vertices at θc)."""
    rot = g.rotation(Q(c[2]))
    t = g.box((c[0], c[1]))
    P = [g.add(t, g.rotate(rot, g.box(v))) for v in task.object.vertices]
    O = [g.box(v) for v in ob.vertices]
    # proper edge crossings, or a vertex strictly inside the other polygon
    res = Truth.FALSE
    for poly_a, poly_b in ((P, O), (O, P)):
        for pt in poly_a:
            r = _point_strictly_inside(pt, poly_b)
            if r is Truth.TRUE:
                return Truth.TRUE
            res = res | r
    for i in range(len(P)):
        a0, a1 = P[i], P[(i + 1) % len(P)]
        for j in range(len(O)):
            b0, b1 = O[j], O[(j + 1) % len(O)]
            r = _proper_crossing(a0, a1, b0, b1)
            if r is Truth.TRUE:
                return Truth.TRUE
            res = res | r
    return res


def _sgn(iv: Interval):
    if iv.lo > 0:
        return 1
    if iv.hi < 0:
        return -1
    if iv.is_point:
        return 0
    return None


def _proper_crossing(a0, a1, b0, b1) -> Truth:
    """Do the open segments cross at a single interior point?"""
    s = [
        _sgn(g.cross(g.sub(a1, a0), g.sub(b0, a0))),
        _sgn(g.cross(g.sub(a1, a0), g.sub(b1, a0))),
        _sgn(g.cross(g.sub(b1, b0), g.sub(a0, b0))),
        _sgn(g.cross(g.sub(b1, b0), g.sub(a1, b0))),
    ]
    if None in s:
        return Truth.UNDETERMINED
    return Truth.of(s[0] * s[1] < 0 and s[2] * s[3] < 0)


def _point_strictly_inside(pt, poly) -> Truth:
    """Certified strict point-in-polygon (even-odd rule, ray towards +x)."""
    inside = False
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        # on the boundary?
        cr = g.cross(g.sub(b, a), g.sub(pt, a))
        if _sgn(cr) is None:
            return Truth.UNDETERMINED
        if _sgn(cr) == 0:
            # collinear with the edge line: on the edge -> not strictly inside
            lo = g.dot(g.sub(pt, a), g.sub(b, a))
            hi = g.dot(g.sub(b, a), g.sub(b, a))
            if _sgn(lo) is None or _sgn(lo - hi) is None:
                return Truth.UNDETERMINED
            if _sgn(lo) >= 0 and _sgn(lo - hi) <= 0:
                return Truth.FALSE
        ya = _sgn(a[1] - pt[1])
        yb = _sgn(b[1] - pt[1])
        if ya is None or yb is None:
            return Truth.UNDETERMINED
        # half-open rule: edge counts when exactly one endpoint is strictly above
        if (ya > 0) != (yb > 0):
            # x of crossing > pt.x  <=>  sign(cross) relative to edge direction
            up = 1 if yb > 0 else -1
            s = _sgn(cr)
            if s is None:
                return Truth.UNDETERMINED
            if s * up > 0:
                inside = not inside
    return Truth.of(inside)


def force_domain_generators(task, geom: ContactGeometry):
    """Exact wrenches whose non-negative combinations contain every reaction wrench the
    contact can produce over the uncertainty (the force domain F(c, CS)): the corners of
    the interval boxes of the friction-cone edges ``N ± μ_max T``. Sound: each edge vector
    lies in its box, and a cone over a box is generated by the box's corners."""
    from .mechanics import contact_forms

    cf = task.control
    f = contact_forms(geom.d, geom.nu, (Interval(0), Interval(0), Interval(0)),
                      Interval(cf.b), Interval(cf.b_theta))
    mu = geom.params.mu.hi
    gens = []
    for sgn in (1, -1):
        edge = [f.N[i] + f.T[i] * (sgn * mu) for i in range(3)]
        for cx in (edge[0].lo, edge[0].hi):
            for cy in (edge[1].lo, edge[1].hi):
                for ct in (edge[2].lo, edge[2].hi):
                    gens.append((cx, cy, ct))
    return sorted(set(gens))
