"""Scaling the bounds of the uncertainty sources of a task (:func:`scale_task`).

The sources are (a)-(e) of ``docs/model.md`` and the friction interval's width
(:data:`FRICTION`); a scaled task is re-validated by the loader.
"""

from __future__ import annotations

import dataclasses
from typing import Mapping

from exactgeo import Q
from exactgeo.errors import InvalidNumberError
from flint import fmpq

from ..errors import InputError, TaskError
from ..task.loader import parse_task, task_to_dict

__all__ = ["SOURCES", "FRICTION", "SOURCE_NAMES", "MarginError", "has_source", "scale_task"]

#: The uncertainty sources of docs/model.md, scaled by ``margin``.
SOURCES = ("a", "b", "c", "d", "e")
#: The friction interval's width (scaled about the interval's midpoint), only when asked.
FRICTION = "friction"
SOURCE_NAMES = {
    "a": "(a) manufacturing tolerances",
    "b": "(b) obstacle placements",
    "c": "(c) gripper",
    "d": "(d) object in gripper",
    "e": "(e) force sensor",
    FRICTION: "friction interval width",
}


class MarginError(InputError):
    """A margin option is malformed (one line; exit code 2 from the command line)."""


def has_source(task, key: str) -> bool:
    """True when scaling source ``key`` (``"a"``..``"e"`` or ``"friction"``) changes the
    task, i.e. some bound of that source is non-zero (exact)."""
    if key == "a":
        return task.object.tolerance != 0 or any(ob.tolerance != 0 for ob in task.obstacles)
    if key == "b":
        return any(not ob.placement.is_zero for ob in task.obstacles)
    if key == "c":
        return not task.uncertainty.gripper.is_zero
    if key == "d":
        return not task.uncertainty.object_in_gripper.is_zero
    if key == "e":
        return not task.uncertainty.force_sensor.is_zero
    if key == FRICTION:
        return task.control.mu_hi != task.control.mu_lo
    raise MarginError(f"unknown uncertainty source {key!r}; expected one of "
                      f"{', '.join(SOURCES + (FRICTION,))}")


def _factor(value, task, key) -> fmpq:
    try:
        f = Q(value)
    except InvalidNumberError as e:
        raise TaskError(task.source or "<task>", f"scale of {key}", str(e)) from None
    if f < 0:
        raise TaskError(task.source or "<task>", f"scale of {key}",
                        f"expected a non-negative factor, got {f}")
    return f


def scale_task(task, factors: Mapping[str, object]):
    """The task with the bounds of each source ``k`` in ``factors`` multiplied by
    ``factors[k]`` (exact; sources not named keep their bounds). ``"friction"`` scales the
    width of the friction interval about its midpoint. Sources (a)-(e) all scaled by one
    factor use :meth:`~pathval.task.model.Task.with_uncertainty_scaled`.

    The result is re-validated by the loader (``parse_task(task_to_dict(...))``): raises
    :class:`~pathval.errors.TaskError` (one line) when the scaled task is not a valid task,
    e.g. a scaled tolerance under which a polygon may stop being simple, or a friction
    interval that would go below 0. The input task is not changed."""
    f = {k: _factor(v, task, k) for k, v in factors.items()}
    for k in f:
        has_source(task, k)  # refuses unknown keys
    scaled = [k for k in SOURCES if k in f]
    t = task
    if len(scaled) == len(SOURCES) and len({f[k] for k in SOURCES}) == 1:
        t = task.with_uncertainty_scaled(f["a"])
    elif scaled:
        one = fmpq(1)
        fa, fb = f.get("a", one), f.get("b", one)
        u = task.uncertainty
        t = dataclasses.replace(
            task,
            object=dataclasses.replace(task.object, tolerance=task.object.tolerance * fa),
            obstacles=tuple(dataclasses.replace(ob, tolerance=ob.tolerance * fa,
                                                placement=ob.placement.scaled(fb))
                            for ob in task.obstacles),
            uncertainty=dataclasses.replace(
                u, gripper=u.gripper.scaled(f.get("c", one)),
                object_in_gripper=u.object_in_gripper.scaled(f.get("d", one)),
                force_sensor=u.force_sensor.scaled(f.get("e", one))),
        )
    if FRICTION in f:
        c = t.control
        mid, half = (c.mu_lo + c.mu_hi) / 2, (c.mu_hi - c.mu_lo) / 2 * f[FRICTION]
        if mid - half < 0:
            raise TaskError(task.source or "<task>", "control.friction",
                            f"scaling the friction interval's width by {f[FRICTION]} gives "
                            f"[{mid - half}, {mid + half}], which goes below 0")
        t = dataclasses.replace(t, control=dataclasses.replace(c, mu_lo=mid - half,
                                                               mu_hi=mid + half))
    label = f"{task.source or task.name} scaled by " + ", ".join(
        f"{k}: {v}" for k, v in f.items())
    return parse_task(task_to_dict(t), label).replace(source=task.source)
