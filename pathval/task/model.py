"""The task model: immutable task objects with exact rational coordinates.

Point, poses, the object and obstacle polygons, uncertainty bounds, control and path
(docs/model.md). Split from the former ``pathval/task/``; the loader is
:mod:`pathval.task.loader`, the checks :mod:`pathval.task.checks`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Iterator
from exactgeo import Interval, Q
from exactgeo.errors import InvalidNumberError
from flint import fmpq
from ..errors import TaskError

__all__ = [
    "Point",
    "PoseBound",
    "ForceBound",
    "ObjectModel",
    "Obstacle",
    "Uncertainty",
    "Control",
    "Pose",
    "PathSpec",
    "Task",
]


Point = tuple[fmpq, fmpq]

_ZERO = fmpq(0)


def _q_point(p) -> Point:
    x, y = p
    return (Q(x), Q(y))


def _q_points(ps) -> tuple[Point, ...]:
    return tuple(_q_point(p) for p in ps)


# --------------------------------------------------------------------------------------
# data model
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PoseBound:
    """Bounds on a pose error ``(dx, dy, dtheta)``: ``|dx| <= x``, ``|dy| <= y``,
    ``|dtheta| <= theta`` (lengths in the task unit, theta in radians). All >= 0."""

    x: fmpq
    y: fmpq
    theta: fmpq

    def __post_init__(self):
        for name in ("x", "y", "theta"):
            object.__setattr__(self, name, Q(getattr(self, name)))

    @classmethod
    def zero(cls) -> "PoseBound":
        """The bound of an error-free pose."""
        return cls(_ZERO, _ZERO, _ZERO)

    @property
    def is_zero(self) -> bool:
        return self.x == 0 and self.y == 0 and self.theta == 0

    def scaled(self, factor) -> "PoseBound":
        """Every bound multiplied by ``factor`` (exact)."""
        f = Q(factor)
        return PoseBound(self.x * f, self.y * f, self.theta * f)

    def swapped_xy(self) -> "PoseBound":
        """The same box with x and y exchanged (what a quarter turn does to it)."""
        return PoseBound(self.y, self.x, self.theta)


@dataclass(frozen=True)
class ForceBound:
    """Bounds on a force-sensor error: ``|each force component| <= force`` (N),
    ``|torque| <= torque`` (N times the length unit). Both >= 0."""

    force: fmpq
    torque: fmpq

    def __post_init__(self):
        object.__setattr__(self, "force", Q(self.force))
        object.__setattr__(self, "torque", Q(self.torque))

    @classmethod
    def zero(cls) -> "ForceBound":
        return cls(_ZERO, _ZERO)

    @property
    def is_zero(self) -> bool:
        return self.force == 0 and self.torque == 0

    def scaled(self, factor) -> "ForceBound":
        f = Q(factor)
        return ForceBound(self.force * f, self.torque * f)


@dataclass(frozen=True)
class ObjectModel:
    """The manipulated object: a CCW simple polygon in its body frame (the body origin is
    the reference point r) and the manufacturing tolerance (a) of its vertices."""

    vertices: tuple[Point, ...]
    tolerance: fmpq = _ZERO

    def __post_init__(self):
        object.__setattr__(self, "vertices", _q_points(self.vertices))
        object.__setattr__(self, "tolerance", Q(self.tolerance))

    def edge(self, j: int) -> tuple[Point, Point]:
        """Edge j: from vertex j to vertex j+1 (cyclically)."""
        n = len(self.vertices)
        return self.vertices[j % n], self.vertices[(j + 1) % n]


@dataclass(frozen=True)
class Obstacle:
    """A static object: a CCW simple polygon in the world frame, its manufacturing
    tolerance (a), the bound of its placement error (b) and the point ``origin`` (world
    frame) about which the placement's orientation error rotates."""

    name: str
    vertices: tuple[Point, ...]
    tolerance: fmpq = _ZERO
    placement: PoseBound = field(default_factory=PoseBound.zero)
    origin: Point = (_ZERO, _ZERO)

    def __post_init__(self):
        object.__setattr__(self, "vertices", _q_points(self.vertices))
        object.__setattr__(self, "tolerance", Q(self.tolerance))
        object.__setattr__(self, "origin", _q_point(self.origin))

    def edge(self, j: int) -> tuple[Point, Point]:
        """Edge j: from vertex j to vertex j+1 (cyclically)."""
        n = len(self.vertices)
        return self.vertices[j % n], self.vertices[(j + 1) % n]


@dataclass(frozen=True)
class Uncertainty:
    """Sources (c) gripper and (d) object-in-gripper pose errors (body frame) and (e) the
    force-sensor error. (a) and (b) live with the polygons they perturb."""

    gripper: PoseBound = field(default_factory=PoseBound.zero)
    object_in_gripper: PoseBound = field(default_factory=PoseBound.zero)
    force_sensor: ForceBound = field(default_factory=ForceBound.zero)

    @property
    def is_zero(self) -> bool:
        return self.gripper.is_zero and self.object_in_gripper.is_zero and self.force_sensor.is_zero

    def scaled(self, factor) -> "Uncertainty":
        return Uncertainty(
            self.gripper.scaled(factor),
            self.object_in_gripper.scaled(factor),
            self.force_sensor.scaled(factor),
        )


@dataclass(frozen=True)
class Control:
    """Damping control ``B v_o = B v_c + w_R`` with ``B = diag(b, b, b_theta)`` and the
    friction coefficient, known to lie in ``[mu_lo, mu_hi]``."""

    b: fmpq
    b_theta: fmpq
    mu_lo: fmpq
    mu_hi: fmpq

    def __post_init__(self):
        for name in ("b", "b_theta", "mu_lo", "mu_hi"):
            object.__setattr__(self, name, Q(getattr(self, name)))

    @property
    def mu(self) -> Interval:
        """The friction coefficient as an exact interval ``[mu_lo, mu_hi]``."""
        return Interval(self.mu_lo, self.mu_hi)


@dataclass(frozen=True)
class Pose:
    """A configuration ``(x, y, theta)`` of the object's reference point and orientation
    (radians, CCW). Unpacks like a tuple: ``x, y, theta = pose``."""

    x: fmpq
    y: fmpq
    theta: fmpq

    def __post_init__(self):
        for name in ("x", "y", "theta"):
            object.__setattr__(self, name, Q(getattr(self, name)))

    def __iter__(self) -> Iterator[fmpq]:
        return iter((self.x, self.y, self.theta))

    def __len__(self) -> int:
        return 3

    def __getitem__(self, i):
        return (self.x, self.y, self.theta)[i]


@dataclass(frozen=True)
class PathSpec:
    """The nominal path: the configurations in order and the sampling step, measured in
    the damping metric ``|(dx, dy, L dtheta)|`` with ``L = sqrt(b_theta / b)``."""

    configurations: tuple[Pose, ...]
    step: fmpq

    def __post_init__(self):
        object.__setattr__(
            self,
            "configurations",
            tuple(c if isinstance(c, Pose) else Pose(*c) for c in self.configurations),
        )
        object.__setattr__(self, "step", Q(self.step))


@dataclass(frozen=True)
class Task:
    """A whole task. ``source`` (the file it came from) takes no part in equality; ``goal``
    does (a task with the default goal, None, differs from one that states it)."""

    name: str
    object: ObjectModel
    obstacles: tuple[Obstacle, ...]
    uncertainty: Uncertainty
    control: Control
    path: PathSpec
    source: str | None = field(default=None, compare=False)
    #: the error-corrective test (``[method] corrective``): "constrained" or "paper"
    #: (:data:`pathval.motion.corrective.CORRECTIVE_METHODS`)
    corrective: str = "constrained"
    #: the goal region (``[goal] tolerance``): bounds on the deviation of the final
    #: configuration (x, y in the task's length unit, theta in radians, world frame of the
    #: reference point) from where the zero-error realization ends. None: the default, the
    #: initial domain (the composed gripper/grasp error box,
    #: :func:`pathval.contacts.features.body_pose_error_bound`); read it with
    #: :func:`pathval.contacts.features.goal_tolerance`, which supplies the default
    goal: PoseBound | None = None

    def __post_init__(self):
        object.__setattr__(self, "obstacles", tuple(self.obstacles))

    def obstacle(self, name: str) -> Obstacle:
        """The obstacle called ``name``; KeyError naming the known names otherwise."""
        for ob in self.obstacles:
            if ob.name == name:
                return ob
        raise KeyError(f"no obstacle named {name!r}; the task has {[o.name for o in self.obstacles]}")

    def has_uncertainty(self) -> bool:
        """True when any bound of the sources (a)-(e) is non-zero (exact). The friction
        interval is not one of them."""
        if self.object.tolerance != 0 or not self.uncertainty.is_zero:
            return True
        return any(ob.tolerance != 0 or not ob.placement.is_zero for ob in self.obstacles)

    def with_uncertainty_scaled(self, factor) -> "Task":
        """A copy with every bound of (a)-(e) multiplied by the non-negative rational
        ``factor`` (exact). Friction, damping, geometry and path are unchanged."""
        try:
            f = Q(factor)
        except InvalidNumberError as e:
            raise TaskError(self.source or "<task>", "factor", str(e)) from None
        if f < 0:
            raise TaskError(self.source or "<task>", "factor", f"expected a non-negative factor, got {f}")
        return dataclasses.replace(
            self,
            object=dataclasses.replace(self.object, tolerance=self.object.tolerance * f),
            obstacles=tuple(
                dataclasses.replace(ob, tolerance=ob.tolerance * f, placement=ob.placement.scaled(f))
                for ob in self.obstacles
            ),
            uncertainty=self.uncertainty.scaled(f),
        )

    def without_uncertainty(self) -> "Task":
        """The nominal task: every bound of (a)-(e) set to zero."""
        return self.with_uncertainty_scaled(0)

    def replace(self, **changes) -> "Task":
        """``dataclasses.replace`` (no re-validation; see the module docstring)."""
        return dataclasses.replace(self, **changes)
