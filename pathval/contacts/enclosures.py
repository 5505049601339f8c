"""Certified enclosures of basic contacts, written once over interval arrays.

For measured configurations ``c`` and the uncertainty of the task (``docs/model.md``),
:func:`contact_enclosures` encloses, for a batch of (sample, basic contact, parameter box)
items and every realization of the uncertainty sources (a)-(d):

* the gap function ``phi`` (signed, unnormalized: positive when the features are apart),
* the position of the contact point along the edge, and the applicability conditions
  (the adjacent edges outside the other feature's edge line; at an end of the edge, a
  corner resting on a corner: :func:`vertex_vertex_code`),
* the contact quantities used by the motion analysis: ``d = p - r`` and the contact normal
  ``nu`` (acting on the object, unnormalized), both in world axes,
* for the error-corrective test, the configuration error ``Delta = c_A - c`` and the gap
  at the nominal configuration with realized shapes.

The same code runs in every arithmetic of :mod:`exactgeo.arithmetics` (outward floats,
exact rationals); every enclosure is sound in it. :func:`contact_geometry` is the scalar
form: one contact at one configuration, exact, as a :class:`ContactGeometry`.

Frames. The object's actual pose is ``c ∘ δ`` with δ the composed body-frame error of
sources (c) and (d) (``docs/model.md``); the obstacle's actual pose is the placement error
(b) about its ``origin``. Gaps are computed in *relative* frames (object vertex in the
obstacle's frame, obstacle vertex in the object's body frame) so that each edge carries
only its own tolerance.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.features`, :mod:`pathval.contacts.scene`,
:mod:`pathval.contacts.planar`.
"""

from __future__ import annotations

import numpy as np

from exactgeo import ExactIntervals
from exactgeo.floatintervals import (TRUTH_FALSE, TRUTH_TRUE, TRUTH_UNDETERMINED, as_truth,
                                     truth_and, truth_or)

from .features import (
    EDGE_VERTEX,
    VERTEX_EDGE,
    BasicContact,
    ContactGeometry,
    ParameterBox,
    body_pose_error_bound,
    candidate_contacts,
    compatible_code,
    parameter_box,
    touch_code,
)
from .planar import cross, dot, inverse, norm2, rotate, rotation, with_tolerance
from .scene import Samples, box_bounds, item_arrays, params_of, scene_data

__all__ = [
    "BasicContact",
    "ParameterBox",
    "ContactGeometry",
    "Enclosures",
    "VERTEX_EDGE",
    "EDGE_VERTEX",
    "body_pose_error_bound",
    "parameter_box",
    "contact_enclosures",
    "enclosures_at",
    "contact_geometry",
    "candidate_contacts",
    "vertex_vertex_code",
    "edge_end_code",
]


class Enclosures:
    """Enclosures of ContactGeometry's fields for a batch of items (interval arrays)."""

    def compatible(self) -> np.ndarray:
        """Kleene int8: can the contact occur (:func:`pathval.contacts.features.compatible_code`)."""
        return compatible_code(self.gap, self.along, self.along_max, self.app)

    def touch(self) -> np.ndarray:
        """bool: may the features touch (:func:`pathval.contacts.features.touch_code` not FALSE)."""
        return touch_code(self.gap, self.along, self.along_max) != TRUTH_FALSE


_FIELDS = {"ident": ("a_x", "a_y", "rel_x", "rel_y"),
           "motion": ("dx", "dy", "nux", "nuy"),
           "corrective": ("gap_c", "curv", "drx", "dry", "nrx", "nry"),
           "all": ("px", "py")}
_WANT = {"ident": ("ident",), "motion": ("ident", "motion"),
         "corrective": ("ident", "corrective"), "all": ("ident", "motion", "corrective", "all")}


def _frame(td, poses, params, obs, dt_body, shift):
    """The relative pose of the object w.r.t. each item's obstacle (rotations and
    translations as enclosures)."""
    cls = td.cls
    cx, cy, cth = poses
    obj_rot, obs_rot, _ = params
    K = cx.size
    theta_obj = obj_rot + cth
    theta_rel = theta_obj - obs_rot
    c_all, s_all = rotation(cls.concatenate([cth, theta_obj, obs_rot, theta_rel,
                                             cth - obs_rot, obj_rot]))
    F = {}
    F["rot_c"] = (c_all[:K], s_all[:K])
    F["rot_obj"] = (c_all[K:2 * K], s_all[K:2 * K])
    F["rot_obs"] = (c_all[2 * K:3 * K], s_all[2 * K:3 * K])
    F["rot_rel"] = (c_all[3 * K:4 * K], s_all[3 * K:4 * K])
    F["rot_psi"] = (c_all[4 * K:5 * K], s_all[4 * K:5 * K])  # R(θ_c − φ_obs)
    F["rot_err"] = (c_all[5 * K:], s_all[5 * K:])  # R(orientation error)
    XB, YB = dt_body if dt_body is not None else (td.XB, td.YB)
    zero = cls.zeros(K)
    F["eps"] = (XB + zero, YB + zero)  # per item (the bound may be one for all)
    dtx, dty = rotate(F["rot_c"], XB, YB)
    F["twx"], F["twy"] = cx + dtx, cy + dty
    sx, sy = shift if shift is not None else (td.pxB[obs], td.pyB[obs])
    ox, oy = td.orx[obs], td.ory[obs]
    rx, ry = rotate(inverse(F["rot_obs"]), ((cx - ox) + dtx) - sx, ((cy - oy) + dty) - sy)
    F["trx"], F["try"] = rx + ox, ry + oy
    # the same without the body-frame translation error ε: trx = trx0 + R(θ_c − φ_obs) ε.
    # The gaps take ε through one rotation of the edge instead of the rotated box of ε
    # (a box turned twice grows by up to 2x; proofs/enclosure_frames.py)
    r0x, r0y = rotate(inverse(F["rot_obs"]), (cx - ox) - sx, (cy - oy) - sy)
    F["trx0"], F["try0"] = r0x + ox, r0y + oy
    # Δt = trx − c, written so that the pose c enters only through the small factor
    # (R(−φ_obs) − I) (c − origin): for a piece of path (an interval c) this is Δ against
    # the nominal configuration of the *same* path parameter, not the piece's hull
    # (the same value as trx − c; proofs/continuous_corrective.py)
    co, so = F["rot_obs"]
    ux, uy = rotate(inverse(F["rot_obs"]), dtx - sx, dty - sy)
    ax_, ay_ = cx - ox, cy - oy
    cm1 = co - 1
    F["dtx"] = (ux + (cm1 * ax_ + so * ay_)).rounded(80)
    F["dty"] = (uy + (cm1 * ay_ - so * ax_)).rounded(80)
    F["dth"] = obj_rot - obs_rot
    return F


def contact_enclosures(td, poses, items, params, *, tolerances=True, need="all",
                       dt_body=None, shift=None) -> Enclosures:
    """Enclosures of a batch of items in ``td``'s arithmetic.

    ``poses``: per-item (cx, cy, cθ) arrays; ``items``: (kind, f_obj, obs, g) int arrays
    (kind 0 vertex-edge, 1 edge-vertex; g the global index of the obstacle feature);
    ``params``: per-item (obj_rot, obs_rot, mu) arrays. ``need``: "ident" (gap, position
    along the edge, applicability), "motion" (also d, ν), "corrective" (also the fields of
    the error-corrective margin) or "all" (also the world contact point). ``tolerances``
    False: zero manufacturing tolerances (the corner witnesses). ``dt_body`` / ``shift``:
    boxes replacing the full translation errors (c)+(d) / (b) (the witness proofs).
    Certified: every realization's value lies in its enclosure."""
    cls = td.cls
    kind = items[0]
    K = kind.size
    want = _WANT[need]
    G = Enclosures()
    G.gap, G.along, G.along_max = (cls.empty_like_shape(K) for _ in range(3))
    G.app = np.zeros(K, dtype=np.int8)
    for lv in want:
        for name in _FIELDS[lv]:
            setattr(G, name, cls.empty_like_shape(K))
    F = _frame(td, poses, params, items[2], dt_body, shift)
    G.dtx, G.dty, G.dth = F["dtx"], F["dty"], F["dth"]
    G.rot_obs, G.mu = F["rot_obs"], params[2]
    for k, part in ((0, _vertex_edge), (1, _edge_vertex)):
        I = np.flatnonzero(kind == k)
        if I.size:
            part(td, G, F, poses, items, I, tolerances, want)
    return G


def _sub(pair, I):
    return pair[0][I], pair[1][I]


def _vertex_edge(td, G, F, poses, items, I, tolerances, want):
    cls, n = td.cls, td.n
    _, f_obj, obs, g = items
    o, i, gj = obs[I], f_obj[I], g[I]
    gn = td.g_next[gj]
    eo0 = (td.eo == 0) or not tolerances
    eO0 = td.eO_zero[o] | (not tolerances)
    Pbx = with_tolerance(cls, td.ovx[i], td.eo_box, eo0)
    Pby = with_tolerance(cls, td.ovy[i], td.eo_box, eo0)
    Mx = with_tolerance(cls, td.gmx[gj], td.eO_box[o], eO0)  # midpoint of the realized edge
    My = with_tolerance(cls, td.gmy[gj], td.eO_box[o], eO0)
    ax = with_tolerance(cls, td.gvx[gn], td.eO2_box[o], eO0) - td.gvx[gj]
    ay = with_tolerance(cls, td.gvy[gn], td.eO2_box[o], eO0) - td.gvy[gj]
    rr = _sub(F["rot_rel"], I)
    px, py = rotate(rr, Pbx, Pby)
    relx, rely = (F["trx"][I] + px) - Mx, (F["try"][I] + py) - My
    # rel = rel0 + R(ψ) ε, ψ = θ_c − φ_obs: cross(a, R(ψ) ε) = cross(R(−ψ) a, ε) and
    # dot(R(ψ) ε, a) = dot(ε, R(−ψ) a) (rotations keep both)
    r0x, r0y = (F["trx0"][I] + px) - Mx, (F["try0"][I] + py) - My
    bx, by = rotate(inverse(_sub(F["rot_psi"], I)), ax, ay)
    ex, ey = F["eps"][0][I], F["eps"][1][I]
    G.gap[I] = -(cross(ax, ay, r0x, r0y) + cross(bx, by, ex, ey))
    G.along[I] = dot(r0x, r0y, ax, ay) + dot(ex, ey, bx, by)
    G.along_max[I] = norm2(ax, ay)
    nox, noy = ay, -ax  # outward normal of the obstacle edge (obstacle frame)
    app = np.full(I.size, TRUTH_TRUE, dtype=np.int8)
    qs = []
    for kk in ((i + 1) % n, (i - 1) % n):
        ex = with_tolerance(cls, td.ovx[kk], td.eo2_box, eo0) - td.ovx[i]
        ey = with_tolerance(cls, td.ovy[kk], td.eo2_box, eo0) - td.ovy[i]
        qx, qy = rotate(rr, ex, ey)
        qs.append((qx, qy))
        app = truth_and(app, dot(nox, noy, qx, qy).is_nonnegative())
    conv = td.convexity_at(False, i) if tolerances else td.convexity_untoleranced(False, i)
    app = truth_and(app, conv)
    # at an end of the edge the vertex rests on the obstacle's vertex there: a
    # vertex–vertex contact, applicable when the two corners can be separated
    for end, W in ((edge_end_code(cls, G.along[I], G.along_max[I], 1), gn),
                   (edge_end_code(cls, G.along[I], G.along_max[I], -1), gj)):
        J = np.flatnonzero(end != TRUTH_FALSE)
        if J.size:
            oJ, WJ = o[J], W[J]
            rs = [_obstacle_edge(td, cls, WJ, q, oJ, eO0[J]) for q in (td.g_next[WJ], td.g_prev[WJ])]
            cW = td.convexity_at(True, WJ) if tolerances else td.convexity_untoleranced(True, WJ)
            vv = truth_and(vertex_vertex_code(qs[0][0][J], qs[0][1][J], qs[1][0][J],
                                              qs[1][1][J], *rs[0], *rs[1]), conv[J], cW)
            app[J] = truth_or(app[J], truth_and(end[J], vv))
    G.app[I] = app
    G.a_x[I], G.a_y[I], G.rel_x[I], G.rel_y[I] = ax, ay, relx, rely
    if "motion" in want:
        G.dx[I], G.dy[I] = rotate(_sub(F["rot_obj"], I), Pbx, Pby)
        G.nux[I], G.nuy[I] = rotate(_sub(F["rot_obs"], I), nox, noy)
    if "all" in want:
        G.px[I], G.py[I] = F["twx"][I] + G.dx[I], F["twy"][I] + G.dy[I]
    if "corrective" in want:
        cx, cy, _ = poses
        pcx, pcy = rotate(_sub(F["rot_c"], I), Pbx, Pby)
        G.gap_c[I] = -cross(ax, ay, (cx[I] + pcx) - Mx, (cy[I] + pcy) - My)
        # |½ g''| <= ½ |nu| |P_b'| Δθ²   (vertex-edge: no mixed term; proofs/corrective.py)
        G.curv[I] = ((abs(nox) + abs(noy)) * (abs(Pbx) + abs(Pby))) * F["dth"][I].square() * 0.5
        G.drx[I], G.dry[I] = px, py
        G.nrx[I], G.nry[I] = nox, noy


def _edge_vertex(td, G, F, poses, items, I, tolerances, want):
    cls, n = td.cls, td.n
    _, f_obj, obs, g = items
    o, k, gj = obs[I], f_obj[I], g[I]
    kn = (k + 1) % n
    eo0 = (td.eo == 0) or not tolerances
    eO0 = td.eO_zero[o] | (not tolerances)
    Mx = with_tolerance(cls, td.omx[k], td.eo_box, eo0)  # midpoint of the realized edge
    My = with_tolerance(cls, td.omy[k], td.eo_box, eo0)
    ax = with_tolerance(cls, td.ovx[kn], td.eo2_box, eo0) - td.ovx[k]
    ay = with_tolerance(cls, td.ovy[kn], td.eo2_box, eo0) - td.ovy[k]
    Wx = with_tolerance(cls, td.gvx[gj], td.eO_box[o], eO0)
    Wy = with_tolerance(cls, td.gvy[gj], td.eO_box[o], eO0)
    rri = inverse(_sub(F["rot_rel"], I))
    # W in the object's body frame: R(−θ_rel)(W − trx0) − R(−δ_θ) ε, as
    # R(−θ_rel) R(θ_c − φ_obs) = R(−δ_θ) (δ_θ the orientation error): ε turned by the
    # small error only, not by θ_rel and back
    w0x, w0y = rotate(rri, Wx - F["trx0"][I], Wy - F["try0"][I])
    ux, uy = rotate(inverse(_sub(F["rot_err"], I)), F["eps"][0][I], F["eps"][1][I])
    wx, wy = w0x - ux, w0y - uy
    relx, rely = wx - Mx, wy - My
    G.gap[I] = -cross(ax, ay, relx, rely)
    along = dot(relx, rely, ax, ay)
    along_max = norm2(ax, ay)
    G.along[I], G.along_max[I] = along, along_max
    mx, my = ay, -ax  # outward normal of the object edge (body frame)
    app = np.full(I.size, TRUTH_TRUE, dtype=np.int8)
    rs = []
    for q in (td.g_next[gj], td.g_prev[gj]):
        ex = with_tolerance(cls, td.gvx[q], td.eO2_box[o], eO0) - td.gvx[gj]
        ey = with_tolerance(cls, td.gvy[q], td.eO2_box[o], eO0) - td.gvy[gj]
        qx, qy = rotate(rri, ex, ey)
        rs.append((qx, qy))
        app = truth_and(app, dot(mx, my, qx, qy).is_nonnegative())
    conv = td.convexity_at(True, gj) if tolerances else td.convexity_untoleranced(True, gj)
    app = truth_and(app, conv)
    # at an end of the object's edge the obstacle's vertex rests on the object's vertex
    # there: a vertex–vertex contact (as in _vertex_edge, in the object's frame)
    for end, V in ((edge_end_code(cls, along, along_max, 1), kn),
                   (edge_end_code(cls, along, along_max, -1), k)):
        J = np.flatnonzero(end != TRUTH_FALSE)
        if J.size:
            VJ = V[J]
            qs = [_object_edge(td, cls, VJ, w, eo0) for w in ((VJ + 1) % n, (VJ - 1) % n)]
            cV = td.convexity_at(False, VJ) if tolerances else td.convexity_untoleranced(False, VJ)
            vv = truth_and(vertex_vertex_code(*qs[0], *qs[1], rs[0][0][J], rs[0][1][J],
                                              rs[1][0][J], rs[1][1][J]), conv[J], cV)
            app[J] = truth_or(app[J], truth_and(end[J], vv))
    G.app[I] = app
    G.a_x[I], G.a_y[I], G.rel_x[I], G.rel_y[I] = ax, ay, relx, rely
    if len(want) == 1:
        return
    # contact point on the object edge: M' + λ a, λ in [-1/2, 1/2] ∩ along/along_max (an
    # along_max enclosure containing 0 gives an unbounded quotient, clipped to [-1/2, 1/2]:
    # the true λ lies there either way)
    lam = (along / along_max).clip(-0.5, 0.5).rounded(80)
    pbx, pby = Mx + ax * lam, My + ay * lam
    if "motion" in want:
        G.dx[I], G.dy[I] = rotate(_sub(F["rot_obj"], I), pbx, pby)
        G.nux[I], G.nuy[I] = rotate(_sub(F["rot_obj"], I), -ay, ax)  # inward normal
    if "all" in want:
        G.px[I], G.py[I] = F["twx"][I] + G.dx[I], F["twy"][I] + G.dy[I]
    if "corrective" in want:
        cx, cy, _ = poses
        wcx, wcy = rotate(inverse(_sub(F["rot_c"], I)), Wx - cx[I], Wy - cy[I])
        G.gap_c[I] = -cross(ax, ay, wcx - Mx, wcy - My)
        dtx, dty = F["dtx"][I], F["dty"][I]
        l1dt = abs(dtx) + abs(dty)
        w_dist = (abs(Wx - cx[I]) + abs(Wy - cy[I])) + l1dt
        dth = F["dth"][I]
        # |½ g''| <= |nu| (½ |W - t| Δθ² + |Δt| |Δθ|)   (proofs/corrective.py)
        G.curv[I] = (abs(ax) + abs(ay)) * (w_dist * dth.square() * 0.5 + l1dt * abs(dth))
        rr = _sub(F["rot_rel"], I)
        G.drx[I], G.dry[I] = rotate(rr, pbx, pby)
        G.nrx[I], G.nry[I] = rotate(rr, -ay, ax)


def edge_end_code(cls, along, along_max, side) -> np.ndarray:
    """Is the contact point at an end of its edge (``side`` +1: the end vertex, −1: the
    start; ``along`` is measured from the midpoint)? Kleene int8: TRUE when certain;
    in a float arithmetic also UNDETERMINED where the enclosure holds the end and is so
    thin (below 1e-9 of the edge's squared length) that it may be a point in exact
    arithmetic (the certified mode then decides that configuration exactly); FALSE
    otherwise. Exact arithmetic answers only TRUE or FALSE: it is the last word."""
    x = along - along_max * (0.5 * side)
    out = np.where(x.is_zero() == TRUTH_TRUE, TRUTH_TRUE, TRUTH_FALSE).astype(np.int8)
    if not cls.exact:
        lo, hi = np.asarray(x.lo, dtype=float), np.asarray(x.hi, dtype=float)
        size = np.abs(np.asarray(along_max.hi, dtype=float))
        thin = np.isfinite(lo) & np.isfinite(hi) & (lo <= 0) & (hi >= 0) & \
            (hi - lo <= 1e-9 * size)
        out = np.where((out != TRUTH_TRUE) & thin, TRUTH_UNDETERMINED, out).astype(np.int8)
    return out


def _obstacle_edge(td, cls, W, q, o, zero):
    """The vector from obstacle vertex W to its neighbour q (global indices), with the
    tolerance box of both ends, in the obstacle's frame."""
    ex = with_tolerance(cls, td.gvx[q], td.eO2_box[o], zero) - td.gvx[W]
    ey = with_tolerance(cls, td.gvy[q], td.eO2_box[o], zero) - td.gvy[W]
    return ex, ey


def _object_edge(td, cls, V, w, zero):
    """The vector from object vertex V to its neighbour w, with the tolerance box of both
    ends, in the body frame."""
    ex = with_tolerance(cls, td.ovx[w], td.eo2_box, zero) - td.ovx[V]
    ey = with_tolerance(cls, td.ovy[w], td.eo2_box, zero) - td.ovy[V]
    return ex, ey


def _outside(ray_x, ray_y, in_x, in_y, out_x, out_y):
    """Kleene: is the ray not strictly inside the convex corner whose edges leave the
    apex along ``out`` (the edge after the apex, CCW) and arrive along ``−in``
    (``in``: the vector from the apex to the vertex before it)? Strictly inside means on
    the inner side of both edge lines: ``n·ray < 0`` for both outward normals."""
    n_out = (out_y, -out_x)   # outward normal of the edge apex → apex + out
    n_in = (-in_y, in_x)      # outward normal of the edge apex + in → apex
    return truth_or(dot(n_out[0], n_out[1], ray_x, ray_y).is_nonnegative(),
                    dot(n_in[0], n_in[1], ray_x, ray_y).is_nonnegative())


def vertex_vertex_code(q_next_x, q_next_y, q_prev_x, q_prev_y,
                       r_next_x, r_next_y, r_prev_x, r_prev_y) -> np.ndarray:
    """Can a convex corner of the object (edges from its vertex along ``q_next`` and
    ``q_prev``) rest on a convex corner of an obstacle (edges along ``r_next``,
    ``r_prev``) at the same point without their interiors meeting? All four vectors in
    one frame, pointing away from the common vertex. Kleene int8 (TRUE certainly).

    Two convex corners with a common apex have disjoint interiors iff no edge ray of one
    lies strictly inside the other and they are not the same corner; the sum of a
    corner's two edge vectors lies inside it and excludes the latter
    (``proofs/vertex_vertex.py``)."""
    code = np.full(np.shape(q_next_x.lo), TRUTH_TRUE, dtype=np.int8)
    obstacle = (r_prev_x, r_prev_y, r_next_x, r_next_y)
    body = (q_prev_x, q_prev_y, q_next_x, q_next_y)
    for ray in ((q_next_x, q_next_y), (q_prev_x, q_prev_y),
                (q_next_x + q_prev_x, q_next_y + q_prev_y)):
        code = truth_and(code, _outside(*ray, *obstacle))
    for ray in ((r_next_x, r_next_y), (r_prev_x, r_prev_y),
                (r_next_x + r_prev_x, r_next_y + r_prev_y)):
        code = truth_and(code, _outside(*ray, *body))
    return code


def enclosures_at(td, ch, items, bounds, *, tolerances=True, need="all"):
    """:func:`contact_enclosures` of bisection items (:class:`pathval.contacts.scene.Item`) of the
    samples ``ch`` at parameter boxes given by their bounds (one six-tuple per item).
    Returns the enclosures and the items' sample indices."""
    smp = np.array([it.smp for it in items], dtype=np.int64)
    G = contact_enclosures(td, ch.poses(smp), item_arrays(items), params_of(td.cls, bounds),
                           tolerances=tolerances, need=need)
    return G, smp


# --------------------------------------------------------------------------- scalar forms
def contact_geometry(task, c, contact: BasicContact, params: ParameterBox | None = None,
                     *, tolerances: bool = True, dt_body=None, shift=None) -> ContactGeometry:
    """Certified enclosures of ``contact`` at measured configuration ``c`` = (x, y, θ):
    :func:`contact_enclosures` for one item in exact rational intervals.

    Guarantee: for every realization of the uncertainty whose object/obstacle rotation
    errors and friction lie in ``params`` (default: the task's full box) every quantity of
    :class:`ContactGeometry` lies in its enclosure. ``dt_body`` / ``shift``: (Interval,
    Interval) boxes replacing the translation errors (c)+(d) in the body frame and the
    placement translation (b). Raises UnsupportedError when a tolerance is so large that
    an edge could shrink to a point.
    """
    obstacle = task.obstacle(contact.obstacle)
    if params is None:
        params = parameter_box(task, obstacle)
    td = scene_data(task, ExactIntervals)
    item = tuple(np.array([x], dtype=np.int64) for x in td.item_of(contact))
    td.check_edges(item[0], item[1], item[3])
    ch = Samples(ExactIntervals, [(c, (0, 0, 0))])
    E = ExactIntervals
    box = None if dt_body is None else (E.from_interval(dt_body[0]), E.from_interval(dt_body[1]))
    sh = None if shift is None else (E.from_interval([shift[0]]), E.from_interval([shift[1]]))
    G = contact_enclosures(td, ch.poses(np.zeros(1, dtype=np.int64)), item,
                           params_of(E, [box_bounds(E, params)]), tolerances=tolerances,
                           need="all", dt_body=box, shift=sh)

    def iv(x):
        return x.interval_at(0)

    def pair(a, b):
        return (iv(a), iv(b))

    return ContactGeometry(contact, params, iv(G.gap), iv(G.along), iv(G.along_max),
                           as_truth(G.app[0]), pair(G.dx, G.dy), pair(G.nux, G.nuy),
                           pair(G.px, G.py), pair(G.dtx, G.dty), iv(G.dth), iv(G.gap_c),
                           iv(G.curv), pair(G.drx, G.dry), pair(G.nrx, G.nry))

