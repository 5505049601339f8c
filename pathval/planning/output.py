"""Writing the planned task: a new task file that ``pathval verify`` accepts.

:func:`write_planned_task` writes the task with the planned path (every number an exact
decimal string where it has one), reads it back and checks that it is the same task; it
never writes over the task file it was planned from (:func:`check_output_target`).
"""

from __future__ import annotations

import json
from pathlib import Path

import tomli_w

from ..errors import CertificationError, InputError
from ..margin import WRITE_SUFFIXES, decimal_strings
from ..margin import check_output_target as _check_output_target
from ..task.loader import load_task, task_to_dict

__all__ = ["check_output_target", "write_planned_task", "OUTPUT_SUFFIXES"]

OUTPUT_SUFFIXES = WRITE_SUFFIXES


def check_output_target(target, task_path, option: str = "-o") -> None:
    """Refuse (:class:`~pathval.errors.InputError`) an output path that is the task file
    (also through a link), a directory, in a missing directory, or without a .toml/.json
    suffix (:func:`pathval.margin.check_output_target`). Checked before any planning."""
    _check_output_target(target, task_path, option, InputError)


def write_planned_task(task, target, note: str = "") -> None:
    """Write ``task`` (with its planned path) to ``target`` (TOML or JSON by the suffix)
    and check that it reads back as the same task (a difference is a defect:
    :class:`~pathval.errors.CertificationError`)."""
    data = decimal_strings(task_to_dict(task))
    target = Path(target)
    if target.suffix.lower() == ".json":
        text = json.dumps(data, indent=1) + "\n"
    else:
        head = "".join(f"# {line}\n" for line in note.splitlines())
        text = head + tomli_w.dumps(data)
    target.write_text(text, encoding="utf-8")
    if load_task(target) != task:
        raise CertificationError(f"-o: {str(target)!r} does not read back as the planned "
                                 "task (a defect of pathval)")
