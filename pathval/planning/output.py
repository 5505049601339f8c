"""Writing the planned task: a new task file that ``pathval verify`` accepts.

:func:`write_planned_task` writes the task with the planned path (every number an exact
decimal string where it has one), reads it back and checks that it is the same task
(:func:`pathval.interface.files.write_task_file`); it never writes over the task file it
was planned from (:func:`check_output_target`).
"""

from __future__ import annotations

from ..errors import InputError
from ..interface import files

__all__ = ["check_output_target", "write_planned_task"]


def check_output_target(target, task_path, option: str = "-o") -> None:
    """Refuse (:class:`~pathval.errors.InputError`) an output path that is the task file
    (also through a link), a directory, in a missing directory, or without a .toml/.json
    suffix (:func:`pathval.interface.files.check_output_target`). Checked before any
    planning."""
    files.check_output_target(target, task_path, option, InputError)


def write_planned_task(task, target, note: str = "") -> None:
    """Write ``task`` (with its planned path) to ``target`` (TOML or JSON by the suffix)
    and check that it reads back as the same task (a difference is a defect:
    :class:`~pathval.errors.CertificationError`)."""
    files.write_task_file(task, target, option="-o", what="planned task", note=note)
