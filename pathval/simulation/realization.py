"""One realization of a task's uncertainty, sampled within its bounds (floats).

:func:`sample_realization` draws every uncertain quantity of ``docs/model.md``
("Uncertainty model"): (a) each vertex of the object and of every obstacle in its disc,
(b) each obstacle's placement error, (c) the gripper and (d) the object-in-gripper pose
errors, (e) the force-sensor error, and the friction coefficient from its interval. Each
scalar bound is hit at one of its two ends with probability 1/2 (the worst cases of a
bounded model sit at the bounds) and drawn uniformly inside otherwise; a vertex lies on
its tolerance circle with probability 1/2 and uniformly in the disc otherwise. Nothing is
assumed about the real distribution: the draws only explore the bounded set.

A realization is plain floats (the simulator's arithmetic) and is reproducible from
``(seed, index)``: rollout ``index`` of ``pathval simulate --seed S`` uses
``numpy.random.default_rng([S, index])``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Realization", "sample_realization", "realization_rng", "compose_pose",
           "place_points"]


def realization_rng(seed: int, index: int) -> np.random.Generator:
    """The generator of rollout ``index`` under ``seed`` (what reproduces a failure)."""
    return np.random.default_rng([int(seed), int(index)])


def compose_pose(p, q) -> tuple[float, float, float]:
    """``(t1, θ1) ∘ (t2, θ2) = (t1 + R(θ1) t2, θ1 + θ2)`` (docs/model.md)."""
    c, s = math.cos(p[2]), math.sin(p[2])
    return (p[0] + c * q[0] - s * q[1], p[1] + s * q[0] + c * q[1], p[2] + q[2])


def place_points(pose, pts) -> list[tuple[float, float]]:
    """Body points ``pts`` placed at ``pose``: ``t + R(θ) b``."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return [(pose[0] + c * x - s * y, pose[1] + s * x + c * y) for x, y in pts]


@dataclass(frozen=True)
class Realization:
    """Every uncertain quantity of one rollout (floats).

    ``object_vertices``: the object polygon in its body frame after (a). ``obstacles``:
    ``(name, world vertices)`` after (a) and (b). ``placements``: each obstacle's (b)
    error ``(dx, dy, dθ)`` (rotation about its ``origin``). ``gripper`` (c) and
    ``object_in_gripper`` (d): body-frame pose errors; the object's actual pose at the
    measured configuration ``c`` is ``c ∘ gripper ∘ object_in_gripper``. ``friction``: µ.
    ``force_sensor``: (e) error ``(fx, fy, τ)`` of the measured wrench. ``seed``, ``index``:
    how it was drawn (None when built by hand)."""

    object_vertices: tuple
    obstacles: tuple
    placements: tuple
    gripper: tuple
    object_in_gripper: tuple
    friction: float
    force_sensor: tuple
    seed: int | None = None
    index: int | None = None

    @property
    def grasp(self) -> tuple[float, float, float]:
        """The composed body-frame pose error δ = δc ∘ δd."""
        return compose_pose(self.gripper, self.object_in_gripper)

    def body_vertices(self) -> list[tuple[float, float]]:
        """The object's vertices in the frame of the *measured* configuration: δ applied to
        the realized body polygon (the gripper frame carries this polygon)."""
        return place_points(self.grasp, self.object_vertices)

    def as_dict(self) -> dict:
        """JSON form (floats; ``seed``/``index`` reproduce it with ``pathval simulate``)."""
        return {
            "seed": self.seed,
            "index": self.index,
            "friction": self.friction,
            "gripper": list(self.gripper),
            "object_in_gripper": list(self.object_in_gripper),
            "force_sensor": list(self.force_sensor),
            "object_vertices": [list(v) for v in self.object_vertices],
            "obstacles": {name: {"placement": list(pl), "vertices": [list(v) for v in vs]}
                          for (name, vs), pl in zip(self.obstacles, self.placements)},
        }

    @classmethod
    def nominal(cls, task) -> "Realization":
        """The realization with every error zero and µ at the middle of its interval."""
        return cls(
            tuple((float(x), float(y)) for x, y in task.object.vertices),
            tuple((ob.name, tuple((float(x), float(y)) for x, y in ob.vertices))
                  for ob in task.obstacles),
            tuple((0.0, 0.0, 0.0) for _ in task.obstacles),
            (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
            float((task.control.mu_lo + task.control.mu_hi) / 2), (0.0, 0.0, 0.0))


def _scalar(rng, bound) -> float:
    b = float(bound)
    if b == 0.0:
        return 0.0
    if rng.random() < 0.5:
        return b if rng.random() < 0.5 else -b
    return float(rng.uniform(-b, b))


def _disc(rng, radius) -> tuple[float, float]:
    r = float(radius)
    if r == 0.0:
        return (0.0, 0.0)
    a = rng.uniform(0.0, 2.0 * math.pi)
    rho = r if rng.random() < 0.5 else r * math.sqrt(rng.random())
    # stay inside the closed disc after rounding
    rho *= 1.0 - 1e-12
    return (rho * math.cos(a), rho * math.sin(a))


def _pose(rng, bound) -> tuple[float, float, float]:
    return (_scalar(rng, bound.x), _scalar(rng, bound.y), _scalar(rng, bound.theta))


def _perturbed(rng, vertices, tolerance):
    out = []
    for x, y in vertices:
        dx, dy = _disc(rng, tolerance)
        out.append((float(x) + dx, float(y) + dy))
    return tuple(out)


def sample_realization(task, rng: np.random.Generator, *, seed: int | None = None,
                       index: int | None = None) -> Realization:
    """Draw one realization of every uncertainty source of ``task`` within its bounds
    (module docstring); ``seed``/``index`` are recorded to reproduce it."""
    obj = _perturbed(rng, task.object.vertices, task.object.tolerance)
    obstacles, placements = [], []
    for ob in task.obstacles:
        va = _perturbed(rng, ob.vertices, ob.tolerance)
        dx, dy, dth = _pose(rng, ob.placement)
        ox, oy = float(ob.origin[0]), float(ob.origin[1])
        c, s = math.cos(dth), math.sin(dth)
        world = tuple((ox + c * (x - ox) - s * (y - oy) + dx, oy + s * (x - ox) + c * (y - oy) + dy)
                      for x, y in va)
        obstacles.append((ob.name, world))
        placements.append((dx, dy, dth))
    grip = _pose(rng, task.uncertainty.gripper)
    held = _pose(rng, task.uncertainty.object_in_gripper)
    lo, hi = float(task.control.mu_lo), float(task.control.mu_hi)
    if hi == lo:
        mu = lo
    elif rng.random() < 0.5:
        mu = lo if rng.random() < 0.5 else hi
    else:
        mu = float(rng.uniform(lo, hi))
    fs = task.uncertainty.force_sensor
    sensor = (_scalar(rng, fs.force), _scalar(rng, fs.force), _scalar(rng, fs.torque))
    return Realization(obj, tuple(obstacles), tuple(placements), grip, held, mu, sensor,
                       seed, index)
