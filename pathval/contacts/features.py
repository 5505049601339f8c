"""Basic contacts, the uncertain parameters, and the rules that read contact enclosures.

A basic contact is a vertex of the object on an edge of an obstacle (``"vertex-edge"``)
or an edge of the object on a vertex of an obstacle (``"edge-vertex"``). The uncertain
parameters a caller may bisect (the object's and the obstacle's orientation errors,
friction) form a :class:`ParameterBox`. :class:`ContactGeometry` holds the certified
enclosures of one contact (computed by :func:`pathval.contacts.enclosures.contact_geometry`).

The two rules that read a contact's enclosures are written once here, over interval
arrays of any arithmetic (:mod:`exactgeo.arithmetics`), in Kleene int8 codes:
:func:`touch_code` (can the features touch: gap 0 possible, contact point within the edge
possible) and :func:`compatible_code` (can the contact occur: also applicable).
:meth:`ContactGeometry.compatible` and :func:`in_edge` are their scalar forms.

:func:`goal_tolerance` is a task's goal region (``[goal] tolerance``), the initial domain
(:func:`body_pose_error_bound`) when the task does not state one.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.geometry`, :mod:`pathval.task.model`,
:mod:`pathval.errors`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from exactgeo import ExactIntervals, Interval, Truth
from exactgeo.floatintervals import as_truth, truth_and
from flint import fmpq

from ..task.model import PoseBound
from .geometry import Box

__all__ = [
    "BasicContact",
    "ParameterBox",
    "ContactGeometry",
    "body_pose_error_bound",
    "goal_tolerance",
    "parameter_box",
    "realized_as_nominal",
    "candidate_contacts",
    "touch_code",
    "compatible_code",
    "in_edge",
    "VERTEX_EDGE",
    "EDGE_VERTEX",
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


def goal_tolerance(task) -> PoseBound:
    """The task's goal region: bounds on the deviation of the final configuration (x, y in
    the task's length unit, theta in radians, world frame of the reference point) from
    where the zero-error realization ends. ``task.goal`` when the task states one
    (``[goal] tolerance``), else the default, the initial domain: the composed
    gripper/grasp error box :func:`body_pose_error_bound`. Exact."""
    if task.goal is not None:
        return task.goal
    return PoseBound(*body_pose_error_bound(task))


def realized_as_nominal(task, obstacle) -> bool:
    """True when every realization has the nominal shapes and the nominal relative
    orientation of the object and ``obstacle`` (an Obstacle): no shape tolerance (a) of
    either, no orientation error of the gripper (c) nor of the grasp (d), none of the
    obstacle's placement (b). Only translations remain uncertain. Exact."""
    u = task.uncertainty
    return task.object.tolerance == 0 and obstacle.tolerance == 0 and \
        u.gripper.theta == 0 and u.object_in_gripper.theta == 0 and obstacle.placement.theta == 0


def parameter_box(task, obstacle) -> ParameterBox:
    """The full parameter box of a contact with ``obstacle`` (an Obstacle)."""
    _, _, th = body_pose_error_bound(task)
    ph = obstacle.placement.theta
    c = task.control
    return ParameterBox(Interval(-th, th), Interval(-ph, ph), Interval(c.mu_lo, c.mu_hi))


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
    d: Box
    nu: Box
    p: Box
    delta_t: Box
    delta_theta: Interval
    gap_at_c: Interval
    curvature: Interval
    d_rel: Box
    nu_rel: Box

    @property
    def compatible(self) -> Truth:
        """Can the contact occur: gap 0 possible, contact point within the edge possible,
        applicable possible. TRUE only when all three hold for every realization
        (:func:`compatible_code`)."""
        return as_truth(compatible_code(_exact(self.gap), _exact(self.along),
                                        _exact(self.along_max), np.int8(self.applicable.code)))


def _exact(iv: Interval):
    return ExactIntervals.from_interval(iv)


def in_edge_code(num, den) -> np.ndarray:
    """Is ``|num| <= den/2`` (den > 0), i.e. the contact point within the edge? Kleene
    int8 over interval arrays."""
    half = den * 0.5
    f = num.finite & half.finite
    false = f & ((num.lo > half.hi) | (num.hi < -half.hi))
    true = f & (num.hi <= half.lo) & (num.lo >= -half.lo)
    return np.where(false, np.int8(-1), np.where(true, np.int8(1), np.int8(0))).astype(np.int8)


def touch_code(gap, along, along_max) -> np.ndarray:
    """Can the two features touch: gap 0 and the contact point within the edge both
    possible? Kleene int8 (FALSE: certainly not; never TRUE unless both are certain)."""
    return truth_and(gap.is_zero(), in_edge_code(along, along_max))


def compatible_code(gap, along, along_max, applicable) -> np.ndarray:
    """Can the contact occur: :func:`touch_code` and applicable (``applicable``: Kleene
    int8 array)? Kleene int8."""
    return truth_and(touch_code(gap, along, along_max), applicable)


def in_edge(num: Interval, den: Interval) -> Truth:
    """Scalar form of :func:`in_edge_code` on :class:`Interval` values."""
    return as_truth(in_edge_code(_exact(num), _exact(den)))


def candidate_contacts(task, obstacle):
    """Every basic contact between the object and ``obstacle`` (both kinds)."""
    n, m = len(task.object.vertices), len(obstacle.vertices)
    for i in range(n):
        for j in range(m):
            yield BasicContact(VERTEX_EDGE, i, obstacle.name, j)
    for k in range(n):
        for j in range(m):
            yield BasicContact(EDGE_VERTEX, k, obstacle.name, j)
