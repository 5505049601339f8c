"""Exact rigid motions and mirroring of a whole task (for invariance property tests).

The world motion is ``g(p) = T + A p`` with ``A = R_k M^m``: first the mirror
``M: (x, y) -> (-x, y)`` (when ``mirror``), then the rotation ``R_k`` by ``k`` quarter
turns (CCW), then the translation ``T``. Every coordinate is mapped exactly (``R_k`` has
entries 0, +-1).

**Exactness trick.** Planar rotations commute, and ``M R(theta) = R(-theta) M``. So for an
object at configuration ``(t, theta)`` with body vertex ``b``,

    g(t + R(theta) b) = (T + A t) + R(s theta) (A b),     s = -1 if mirror else +1,

i.e. the moved object is the object with body vertices ``A b`` at configuration
``(T + A t, s theta)``: the angle stays the same rational number (up to sign) instead of
becoming ``theta + k pi/2``. The transformed task therefore has body vertices ``A b``, world
polygons ``g(v)``, configurations ``(T + A t, s theta)``.

**Uncertainty.** (a) discs are invariant. (c), (d) are body-frame boxes: a realisation
``delta = (d, dtheta)`` becomes ``(A d, s dtheta)`` (same derivation as above), so the
x and y bounds swap for odd ``k``. (b) is a world-frame box about ``origin``: the rotation
about ``origin`` by ``dtheta`` then translation ``d`` becomes the rotation about ``g(origin)``
by ``s dtheta`` then translation ``A d``; again x and y swap for odd ``k``. (e) is a square
box for the force (invariant under ``A``) and a symmetric torque bound (invariant under the
sign). Damping ``diag(b, b, b_theta)``, friction and the path step (measured in
``|(dx, dy, L dtheta)|``) are invariant.

**Goal.** The goal region (``Task.goal``, when stated) bounds the world-frame deviation
``(d, dtheta)`` of the final configuration, which becomes ``(A d, s dtheta)``: its x and
y bounds swap for odd ``k``, like the gripper's. The default (None) stays None: it is
computed from (c) and (d), which are mapped already.

**Numbering.** A mirror makes CCW polygons clockwise, so their vertex lists are reversed:
old vertex ``i`` becomes new vertex ``n-1-i``; old edge ``j`` (from ``v_j`` to ``v_{j+1}``)
becomes new edge ``(n-2-j) mod n`` (from the image of ``v_{j+1}`` to the image of
``v_j``). Without a mirror the numbering is unchanged. Obstacles keep their names and order.

**Vectors.** Velocities ``(vx, vy, omega)`` map to ``(A (vx, vy), s omega)``.
"""

from __future__ import annotations

import dataclasses
from typing import Iterable

from exactgeo import Q
from flint import fmpq

from .model import Obstacle, PathSpec, Point, Pose, Task, Uncertainty

__all__ = ["TaskTransform", "transform_task"]


def _rot(k: int, p) -> Point:
    x, y = p
    k %= 4
    if k == 0:
        return (x, y)
    if k == 1:
        return (-y, x)
    if k == 2:
        return (-x, -y)
    return (y, -x)


def _reverse_maps(n: int, mirror: bool) -> tuple[dict[int, int], dict[int, int]]:
    if not mirror:
        ident = {i: i for i in range(n)}
        return ident, dict(ident)
    return {i: n - 1 - i for i in range(n)}, {j: (n - 2 - j) % n for j in range(n)}


class TaskTransform:
    """The result of :func:`transform_task`: the new task, the exact maps of points,
    configurations and velocities, and the index maps (old index -> new index)
    of the object's and every obstacle's vertices and edges.

    Guarantee (exact): for every configuration ``q`` of the original task and every body
    point ``b``, ``map_point(world(q, b)) == world(map_configuration(q), map_body_point(b))``
    with ``world((x, y, theta), b) = (x, y) + R(theta) b``; new body vertex
    ``object_vertex_map[i]`` is ``map_body_point(old vertex i)`` and new obstacle vertex
    ``obstacle_vertex_map[name][i]`` is ``map_point(old vertex i)``.
    """

    def __init__(self, original: Task, quarter_turns: int, translation: Point, mirror: bool):
        self.original = original
        self.quarter_turns = quarter_turns % 4
        self.translation = translation
        self.mirror = mirror
        self._s = -1 if mirror else 1
        odd = self.quarter_turns % 2 == 1

        n = len(original.object.vertices)
        self.object_vertex_map, self.object_edge_map = _reverse_maps(n, mirror)
        body = self._polygon((self.map_body_point(b) for b in original.object.vertices))
        obj = dataclasses.replace(original.object, vertices=body)

        self.obstacle_vertex_map: dict[str, dict[int, int]] = {}
        self.obstacle_edge_map: dict[str, dict[int, int]] = {}
        obstacles: list[Obstacle] = []
        for ob in original.obstacles:
            m = len(ob.vertices)
            vm, em = _reverse_maps(m, mirror)
            self.obstacle_vertex_map[ob.name] = vm
            self.obstacle_edge_map[ob.name] = em
            obstacles.append(
                dataclasses.replace(
                    ob,
                    vertices=self._polygon((self.map_point(v) for v in ob.vertices)),
                    placement=ob.placement.swapped_xy() if odd else ob.placement,
                    origin=self.map_point(ob.origin),
                )
            )

        u = original.uncertainty
        unc = Uncertainty(
            u.gripper.swapped_xy() if odd else u.gripper,
            u.object_in_gripper.swapped_xy() if odd else u.object_in_gripper,
            u.force_sensor,
        )
        path = PathSpec(
            tuple(self.map_configuration(c) for c in original.path.configurations),
            original.path.step,
        )
        goal = original.goal
        if goal is not None and odd:
            goal = goal.swapped_xy()
        self.task = dataclasses.replace(
            original, object=obj, obstacles=tuple(obstacles), uncertainty=unc, path=path,
            goal=goal,
        )

    def _polygon(self, mapped: Iterable[Point]) -> tuple[Point, ...]:
        pts = tuple(mapped)
        return tuple(reversed(pts)) if self.mirror else pts

    # -- exact maps ---------------------------------------------------------------------
    def map_vector(self, v) -> Point:
        """The linear part ``A v`` (exact): directions, displacements, forces."""
        x, y = Q(v[0]), Q(v[1])
        if self.mirror:
            x = -x
        return _rot(self.quarter_turns, (x, y))

    def map_point(self, p) -> Point:
        """A world point: ``T + A p`` (exact)."""
        ax, ay = self.map_vector(p)
        return (ax + self.translation[0], ay + self.translation[1])

    def map_body_point(self, b) -> Point:
        """A body-frame point of the object: ``A b`` (exact)."""
        return self.map_vector(b)

    def map_angle(self, theta) -> fmpq:
        """An orientation or angle increment: ``s theta`` (exact)."""
        return self._s * Q(theta)

    def map_configuration(self, pose) -> Pose:
        """A configuration ``(x, y, theta)`` -> ``(T + A (x, y), s theta)`` (exact)."""
        x, y, th = pose
        px, py = self.map_point((x, y))
        return Pose(px, py, self.map_angle(th))

    def map_velocity(self, v) -> tuple[fmpq, fmpq, fmpq]:
        """A configuration velocity ``(vx, vy, omega)`` -> ``(A (vx, vy), s omega)``."""
        vx, vy, om = v
        ax, ay = self.map_vector((vx, vy))
        return (ax, ay, self.map_angle(om))

    # -- inverse ------------------------------------------------------------------------
    def inverse_parameters(self) -> dict:
        """Keyword arguments of :func:`transform_task` that undo this transform:
        ``g^-1(q) = A^-1 q - A^-1 T`` with ``A^-1 = R_{-k}`` (no mirror) or ``A`` itself
        (mirror: ``M R_{-k} = R_k M``, a reflection)."""
        tx, ty = self.translation
        if self.mirror:
            ax, ay = self.map_vector((tx, ty))
            return {"quarter_turns": self.quarter_turns, "translation": (-ax, -ay), "mirror": True}
        k = (-self.quarter_turns) % 4
        rx, ry = _rot(k, (tx, ty))
        return {"quarter_turns": k, "translation": (-rx, -ry), "mirror": False}

    def inverse(self) -> "TaskTransform":
        """The transform of ``self.task`` that gives back the original task (exactly equal)."""
        return transform_task(self.task, **self.inverse_parameters())

    def __repr__(self) -> str:
        return (
            f"TaskTransform(quarter_turns={self.quarter_turns}, translation="
            f"({self.translation[0]}, {self.translation[1]}), mirror={self.mirror})"
        )


def transform_task(task: Task, *, quarter_turns: int = 0, translation=(0, 0), mirror: bool = False) -> TaskTransform:
    """Apply ``g(p) = T + R_k M^m p`` (mirror ``x -> -x`` first if ``mirror``, then
    ``quarter_turns`` CCW quarter turns, then ``translation``) to the whole task. Exact.

    The new task is valid (CCW simple polygons, mirrored polygons reversed) and describes
    the same physical situation moved by ``g``; see the module docstring for how each
    part maps. Returns a :class:`TaskTransform` with the maps.
    """
    if isinstance(quarter_turns, bool) or not isinstance(quarter_turns, int):
        raise TypeError(f"quarter_turns must be an int, got {type(quarter_turns).__name__}")
    if not isinstance(mirror, bool):
        raise TypeError(f"mirror must be a bool, got {type(mirror).__name__}")
    t = (Q(translation[0]), Q(translation[1]))
    return TaskTransform(task, quarter_turns, t, mirror)
