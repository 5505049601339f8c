"""One rollout of the damping controller in a rigid-body engine (pymunk, Chipmunk2D).

The model (``docs/conventions.md``, "Mechanics"): the controller commands the nominal
motion as a velocity, ``v_c`` constant along each segment of the path, and the object
moves with ``B v = B v_c + w_R`` (quasi-static damping, ``B = diag(b, b, b_θ)``).

How the engine realizes it. The gripper frame (the *measured* configuration ``c_m``) is a
dynamic body whose origin is the object's reference point r and whose centre of gravity
is r; its shapes are the realized object polygon placed by the grasp error δ = δc ∘ δd
(so the actual object is ``c_m ∘ δ``). Its mass m and moment I satisfy ``I / m = b_θ / b
= L²``, so the engine's mass matrix is ``(m / b) B``. Each step the body's velocity is
set to the command (the limit of the damping law when the mass is negligible: the
velocity relaxes to ``v_c`` within one step), and the contact solver then adds the
impulses that keep the contacts (Coulomb friction µ, no restitution): the velocity it
finds is ``v_c + M⁻¹ Jᵀλ`` with the contact conditions, in the metric of M ∝ B, i.e. the
damping law's ``v = v_c + B⁻¹ w_R``. Obstacles are static shapes of the realized
polygons; a non-convex polygon is cut into triangles (pymunk shapes are convex).

Time is scaled so that no point of the nominal object moves faster than 1 length unit
per time unit (the path's motion bound, :func:`pathval.evaluation.evaluate.motion_bound`):
``dt`` is the largest motion of a point per engine step. Where the object is clear of
every obstacle by more than it can move, it is advanced kinematically (exactly the
damping law without contact: ``v = v_c``), which keeps long free stretches cheap.

Outcome of a rollout: ``penetration`` when some contact's depth exceeds
``penetration_tolerance`` (the rigid contact failed), ``jam`` when the object's speed
stays below ``jam_speed`` times the commanded one while the command travels
``jam_distance``, ``goal missed`` when the final deviation of the object from the nominal
goal exceeds ``goal_tolerance``; otherwise success. The deviation is the distance
``|(dx, dy, L dθ)|`` between the actual object pose ``c_m ∘ δ`` and the nominal pose at the
same time (at the start it is ``|δ|``).

The force-sensor error (e) of the realization is drawn and reported but does not enter
the motion: pathval's model uses it only to identify contacts from the sensed force
(``docs/model.md``), and the damping law above is written with the actual reaction
``w_R``. A controller that fed the measured wrench back would move by ``B⁻¹ e`` more; that
is not the model pathval certifies.

The engine is an optional dependency (``pip install 'pathval[sim]'``): pymunk is imported
when a rollout is built.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from exactgeo import Q
from exactgeo.numbers import format_number

from ..errors import InputError
from ..evaluation.evaluate import motion_bound, object_reach
from ..contacts.features import body_pose_error_bound
from .realization import Realization
from .world import World, triangulate

__all__ = ["Rollout", "Event", "Tolerances", "default_tolerances", "rollout",
           "SimulatorUnavailable", "require_pymunk", "triangulate", "check_float_task",
           "FLOAT_TASK_MAGNITUDE", "timed_segments"]

#: Largest magnitude of a length or angle the float engines (pymunk, OMPL) are given.
FLOAT_TASK_MAGNITUDE = 10 ** 9


def check_float_task(task, command: str) -> None:
    """Refuse (one line, :class:`~pathval.errors.InputError`) a task with a coordinate,
    tolerance, bound or step beyond :data:`FLOAT_TASK_MAGNITUDE` in magnitude, or a
    non-zero one below its inverse: the engines compute in float64."""
    def numbers():
        yield from (x for p in task.object.vertices for x in p)
        yield task.object.tolerance
        for ob in task.obstacles:
            yield from (x for p in ob.vertices for x in p)
            yield from ob.origin
            yield from (ob.tolerance, ob.placement.x, ob.placement.y, ob.placement.theta)
        for c in task.path.configurations:
            yield from c
        yield task.path.step
        yield from (task.control.b, task.control.b_theta, task.control.mu_lo, task.control.mu_hi)
    for x in numbers():
        if abs(x) > FLOAT_TASK_MAGNITUDE or (x != 0 and abs(x) < Q("1e-9")):
            raise InputError(f"{task.source or 'task'}: pathval {command} computes in floats: "
                             f"every number of the task must lie within 1e-9..1e9 in magnitude "
                             f"(or be 0), got {format_number(x)}")



class SimulatorUnavailable(InputError):
    """pymunk is not installed (``pip install 'pathval[sim]'``); exit code 2."""


def require_pymunk():
    """Import pymunk or raise :class:`SimulatorUnavailable` (one line)."""
    try:
        import pymunk
    except ImportError:  # pragma: no cover - the test extra installs it
        raise SimulatorUnavailable("pathval simulate needs pymunk: pip install 'pathval[sim]'") from None
    return pymunk


@dataclass(frozen=True)
class Tolerances:
    """The settings that decide a rollout's outcome (lengths in the task's unit; time in
    units of the motion bound, so ``dt`` is a length too)."""

    dt: float
    penetration: float
    goal: float
    jam_distance: float
    jam_speed: float = 0.05
    #: the step the contact-correction rate is tied to (set by :meth:`halved`)
    base_dt: float | None = None

    def halved(self) -> "Tolerances":
        """The same outcome thresholds and correction rate per unit time, with half the
        time step (the quasi-static check)."""
        return Tolerances(self.dt / 2, self.penetration, self.goal, self.jam_distance,
                          self.jam_speed, self.base_dt or self.dt)

    def as_dict(self) -> dict:
        return {"dt": self.dt, "penetration": self.penetration, "goal": self.goal,
                "jam_distance": self.jam_distance, "jam_speed": self.jam_speed}


def default_tolerances(task, dt: float | None = None) -> Tolerances:
    """Defaults from the task: ``dt = step / 10``; penetration tolerance ``4 dt`` (a contact
    is found after the step that makes it, and corrected over a few steps); goal
    tolerance: the radius of the uncertainty domain in ``(x, y, Lθ)`` (the grasp error
    box, plus each obstacle's placement error at its farthest vertex and both
    tolerances, over which a contact may move the object) plus the penetration tolerance;
    jam distance: the goal tolerance (a jam that long cannot end within the goal)."""
    if dt is None:
        dt = float(task.path.step) / 10
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise InputError(f"--dt: expected a positive time step, got {dt!r}")
    X, Y, TH = (float(v) for v in body_pose_error_bound(task))
    L = math.sqrt(float(task.control.b_theta / task.control.b))
    tol_o = float(task.object.tolerance)
    extra_xy, extra_th = 0.0, 0.0
    for ob in task.obstacles:
        pl = ob.placement
        ox, oy = float(ob.origin[0]), float(ob.origin[1])
        far = max(math.hypot(float(x) - ox, float(y) - oy) for x, y in ob.vertices)
        extra_xy = max(extra_xy, math.hypot(float(pl.x), float(pl.y)) + float(pl.theta) * far
                       + math.sqrt(2) * (tol_o + float(ob.tolerance)))
        extra_th = max(extra_th, float(pl.theta))
    pen = 4 * dt
    goal = math.hypot(math.hypot(X, Y) + extra_xy, L * (TH + extra_th)) + pen
    return Tolerances(float(dt), pen, goal, goal)


@dataclass(frozen=True)
class Event:
    """Something that happened in a rollout: ``kind`` is ``contact`` (the object starts
    touching ``obstacle``), ``separation``, ``jam`` or ``penetration``; ``time``, the
    measured configuration then, and ``value`` (penetration depth, speed ratio)."""

    kind: str
    time: float
    configuration: tuple
    obstacle: str | None = None
    value: float | None = None
    point: tuple | None = None  # a contact point (world), for contact and penetration

    def as_dict(self) -> dict:
        return {"kind": self.kind, "time": self.time, "configuration": list(self.configuration),
                "obstacle": self.obstacle, "value": self.value,
                "point": list(self.point) if self.point else None}


@dataclass(frozen=True)
class Rollout:
    """The result of :func:`rollout`. ``trajectory``: rows ``(t, x, y, θ)`` of the measured
    configuration (the gripper frame; the actual object is it composed with
    ``realization.grasp``), recorded at least every ``record`` engine steps and at every
    event; ``nominal_end``: the last nominal configuration; ``max_deviation``,
    ``final_deviation``: of the actual object pose from the nominal one at the same time,
    in ``(x, y, Lθ)``; ``max_penetration``: the deepest contact; ``reason``: None on
    success, else why it failed."""

    succeeded: bool
    reason: str | None
    realization: Realization
    tolerances: Tolerances
    trajectory: np.ndarray
    events: tuple[Event, ...]
    max_deviation: float
    final_deviation: float
    max_penetration: float
    steps: int
    free_advances: int
    contact_time: float = 0.0
    failure: str | None = field(default=None)  # "jam", "penetration", "goal missed"
    initial_deviation: float = 0.0

    @property
    def deviation_growth(self) -> float:
        """How much the deviation grew beyond its start value |δ| (0 when it never did)."""
        return max(0.0, self.max_deviation - self.initial_deviation)

    @property
    def final_configuration(self) -> tuple:
        return tuple(float(v) for v in self.trajectory[-1, 1:])

    def as_dict(self, trajectory: bool = False) -> dict:
        d = {"succeeded": self.succeeded, "failure": self.failure, "reason": self.reason,
             "max_deviation": self.max_deviation, "final_deviation": self.final_deviation,
             "deviation_growth": self.deviation_growth,
             "max_penetration": self.max_penetration, "steps": self.steps,
             "contact_time": self.contact_time,
             "final_configuration": list(self.final_configuration),
             "events": [e.as_dict() for e in self.events[:50]],
             "realization": self.realization.as_dict()}
        if trajectory:
            d["trajectory"] = self.trajectory.tolist()
        return d


# ------------------------------------------------------------------ the rollout


def timed_segments(task) -> tuple[list, list]:
    """The nominal path as the rollout follows it: the configurations (floats) and, in
    path order, ``(k, a, v, T)`` for each segment ``k`` (from configuration ``k`` to
    ``k + 1``) along which the object moves: its start ``a``, the commanded twist ``v`` and
    its duration ``T`` (time in units of the motion bound). Segments with ``T = 0`` (no
    motion) take no time and are left out."""
    cs = [tuple(float(v) for v in p) for p in task.path.configurations]
    reach = object_reach(task)
    segs = []
    for k, (a, b) in enumerate(zip(cs, cs[1:])):
        d = tuple(bi - ai for ai, bi in zip(a, b))
        T = motion_bound(d, reach)
        if T > 0:
            segs.append((k, a, tuple(di / T for di in d), T))
    return cs, segs


def _segments(task):
    cs, segs = timed_segments(task)
    return cs, [(a, v, T) for _, a, v, T in segs]


def rollout(task, realization: Realization, *, tolerances: Tolerances | None = None,
            dt: float | None = None, iterations: int = 30, record: int = 25) -> Rollout:
    """Run the damping controller along ``task``'s nominal path in the world of
    ``realization`` (module docstring) and return what happened.

    ``tolerances`` (default :func:`default_tolerances` with ``dt``) fix the time step and
    the outcome thresholds; ``iterations``: the contact solver's iterations per step;
    ``record``: record the pose at least every ``record`` engine steps."""
    pymunk = require_pymunk()
    tol = tolerances if tolerances is not None else default_tolerances(task, dt)
    L2 = float(task.control.b_theta / task.control.b)
    cs, segs = _segments(task)
    world = World(pymunk, realization, cs[0], L2, tol, iterations)
    run = _Run(world, tol, L2, record, realization.grasp)
    if not run.starts_clear(cs[0]):
        segs = []
    for a, v, T in segs:
        run.follow(a, v, T)
        if run.failure is not None:
            break
    return run.finish(realization, segs, cs)


class _Run:
    """The state of one rollout in a :class:`~pathval.simulation.world.World`: the time ``t``, the recorded rows,
    the events, the obstacles touching, the deepest penetration, the largest deviation,
    the counters and the first failure (``failure``, ``reason``)."""

    def __init__(self, world: World, tol: Tolerances, L2: float, record: int, grasp):
        self.world, self.tol, self.L2, self.record, self.grasp = world, tol, L2, record, grasp
        self.h = tol.dt
        self.margin = 2 * self.h
        self.rows, self.events = [], []
        self.touching = set()
        self.max_pen = 0.0
        self.max_dev = 0.0
        self.dev0 = 0.0
        self.steps = 0
        self.free = 0
        self.slow = 0.0
        self.contact_time = 0.0
        self.failure = None
        self.reason = None
        self.since_record = 0
        self.t = 0.0

    def fail(self, kind: str, reason: str) -> None:
        self.failure, self.reason = kind, reason

    def deviation(self, nominal) -> float:
        # actual object pose (c_m ∘ δ) against the nominal pose (nominal ∘ δ would be the
        # same up to the offset; the nominal path is the object's, so compare with it)
        act = _compose(self.world.pose(), self.grasp)
        return math.sqrt((act[0] - nominal[0]) ** 2 + (act[1] - nominal[1]) ** 2
                         + self.L2 * (act[2] - nominal[2]) ** 2)

    def starts_clear(self, c0) -> bool:
        """Record the start; False (a penetration failure) when the object already overlaps
        an obstacle deeper than the tolerance (the free-flight advance relies on a start
        that does not)."""
        w, tol = self.world, self.tol
        self.rows.append((self.t,) + w.pose())
        self.dev0 = self.deviation(c0)
        self.max_dev = self.dev0
        start = w.overlaps()
        self.touching = set(start)
        self.max_pen = max(start.values(), default=0.0)
        if self.max_pen > tol.penetration:
            name = max(start, key=start.get)
            self.events.append(Event("penetration", 0.0, w.pose(), name, self.max_pen))
            self.fail("penetration", f"penetration: the object starts {self.max_pen:.3g} "
                      f"deep in '{name}' (tolerance {tol.penetration:.3g})")
            return False
        return True

    def follow(self, a, v, T) -> None:
        """One segment of the path: the twist ``v`` commanded for time ``T`` from the
        nominal pose ``a``; kinematic advances while the object is clear of every
        obstacle, engine steps otherwise, until the segment ends or the rollout fails."""
        w = self.world
        w.command(v)
        speed_bound = math.hypot(v[0], v[1]) + abs(v[2]) * w.rho
        vnorm = math.sqrt(v[0] ** 2 + v[1] ** 2 + self.L2 * v[2] ** 2)
        s = 0.0
        check_in = 0
        while T - s > 1e-12 * max(1.0, T) and self.failure is None:
            if not self.touching and check_in <= 0:
                d = w.clearance()
                if d > 2 * self.margin and speed_bound > 0:
                    s = self._fly(a, v, s, min(T - s, (d - self.margin) / speed_bound))
                    continue
                check_in = max(1, int((d - 0.0) / max(speed_bound * self.h, 1e-300)) // 2)
            check_in -= 1
            s = self._step(a, v, s, min(self.h, T - s), vnorm, speed_bound)
            if self.touching:
                check_in = 0

    def _fly(self, a, v, s, tau) -> float:
        """Advance kinematically by ``tau`` (exactly the damping law without contact);
        the new segment time."""
        w = self.world
        p = w.pose()
        w.move_to((p[0] + v[0] * tau, p[1] + v[1] * tau, p[2] + v[2] * tau))
        s += tau
        self.t += tau
        self.free += 1
        nominal = (a[0] + v[0] * s, a[1] + v[1] * s, a[2] + v[2] * s)
        self.max_dev = max(self.max_dev, self.deviation(nominal))
        self.rows.append((self.t,) + w.pose())
        return s

    def _step(self, a, v, s, tau, vnorm, speed_bound) -> float:
        """One engine step of ``tau``: contacts, penetration, deviation, jam, recording;
        the new segment time."""
        w, tol = self.world, self.tol
        before = w.pose()
        w.space.step(tau)
        self.steps += 1
        s += tau
        self.t += tau
        t = self.t
        nominal = (a[0] + v[0] * s, a[1] + v[1] * s, a[2] + v[2] * s)
        after = w.pose()
        found = w.contacts()
        if found:
            self.contact_time += tau
        self._contact_events(set(found), after)
        depth = max(found.values(), default=0.0)
        self.max_pen = max(self.max_pen, depth)
        if depth > tol.penetration:
            name = max(found, key=found.get)
            self.events.append(Event("penetration", t, after, name, depth, w.where.get(name)))
            self.fail("penetration", f"penetration: depth {depth:.3g} into '{name}' "
                      f"exceeds the tolerance {tol.penetration:.3g} at t = {t:.4g}")
        self.max_dev = max(self.max_dev, self.deviation(nominal))
        moved = math.sqrt((after[0] - before[0]) ** 2 + (after[1] - before[1]) ** 2
                          + self.L2 * (after[2] - before[2]) ** 2)
        self._jam_check(moved / (vnorm * tau) if vnorm * tau > 0 else 1.0, speed_bound, tau,
                        after)
        self.since_record += 1
        if self.since_record >= self.record or len(self.events) and self.events[-1].time == t:
            self.rows.append((t,) + after)
            self.since_record = 0
        return s

    def _contact_events(self, now: set, after) -> None:
        """The contacts made and lost in the last step."""
        for name in sorted(now - self.touching):
            self.events.append(Event("contact", self.t, after, name,
                                     point=self.world.where.get(name)))
        for name in sorted(self.touching - now):
            self.events.append(Event("separation", self.t, after, name))
        self.touching = now

    def _jam_check(self, ratio, speed_bound, tau, after) -> None:
        """A jam: the speed ratio below ``jam_speed`` over ``jam_distance`` of commanded
        motion."""
        tol = self.tol
        if ratio < tol.jam_speed:
            self.slow += speed_bound * tau
            if self.slow >= tol.jam_distance and self.failure is None:
                self.events.append(Event("jam", self.t, after,
                                         next(iter(sorted(self.touching)), None), ratio))
                self.fail("jam", f"jam: the object moved at {ratio:.2g} of the "
                          f"commanded speed over {self.slow:.3g} of commanded "
                          f"motion, at t = {self.t:.4g} near {after_str(after)}")
        else:
            self.slow = 0.0

    def finish(self, realization: Realization, segs, cs) -> Rollout:
        """The last row, the final deviation (the goal test) and the :class:`Rollout`."""
        t = self.t
        if self.rows[-1][0] != t:
            self.rows.append((t,) + self.world.pose())
        nominal_now = cs[-1] if self.failure is None else _nominal_at(segs, t, cs)
        final_dev = self.deviation(nominal_now)
        if self.failure is None and final_dev > self.tol.goal:
            self.fail("goal missed", f"goal missed: the object ends {final_dev:.3g} from the "
                      f"nominal goal, more than the goal tolerance {self.tol.goal:.3g}")
        return Rollout(self.failure is None, self.reason, realization, self.tol,
                       np.array(self.rows, float), tuple(self.events), self.max_dev,
                       final_dev, self.max_pen, self.steps, self.free, self.contact_time,
                       self.failure, self.dev0)


def after_str(p) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in p) + ")"


def _compose(p, q):
    c, s = math.cos(p[2]), math.sin(p[2])
    return (p[0] + c * q[0] - s * q[1], p[1] + s * q[0] + c * q[1], p[2] + q[2])


def _nominal_at(segs, t, cs):
    for a, v, T in segs:
        if t <= T:
            return (a[0] + v[0] * t, a[1] + v[1] * t, a[2] + v[2] * t)
        t -= T
    return cs[-1]
