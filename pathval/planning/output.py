"""Writing the planned task: a new task file that ``pathval verify`` accepts.

:func:`write_planned_task` writes the task with the planned path (every number an exact
decimal string where it has one), reads it back and checks that it is the same task; it
never writes over the task file it was planned from (:func:`check_output_target`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import tomli_w

from exactgeo import Q

from ..errors import CertificationError, InputError
from ..margin import exact_text
from ..task.loader import load_task, task_to_dict

__all__ = ["check_output_target", "write_planned_task", "OUTPUT_SUFFIXES"]

OUTPUT_SUFFIXES = (".toml", ".json")


def check_output_target(target, task_path, option: str = "-o") -> None:
    """Refuse (:class:`~pathval.errors.InputError`) an output path that is the task file
    (also through a link), a directory, in a missing directory, or without a .toml/.json
    suffix. Checked before any planning."""
    t = Path(target)
    if task_path is not None:
        try:
            same = t.exists() and os.path.samefile(t, task_path)
        except OSError:
            same = False
        if same or os.path.realpath(t) == os.path.realpath(task_path):
            raise InputError(f"{option}: refusing to overwrite the task file "
                             f"{str(task_path)!r}; name a new file")
    if t.suffix.lower() not in OUTPUT_SUFFIXES:
        raise InputError(f"{option}: expected a file name ending in .toml or .json, got "
                         f"{str(target)!r}")
    parent = t.parent if str(t.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"{option}: directory {str(parent)!r} does not exist")
    if t.is_dir():
        raise InputError(f"{option}: {str(target)!r} is a directory")


def _decimals(d, key=None):
    if isinstance(d, dict):
        return {k: (v if k == "name" else _decimals(v, k)) for k, v in d.items()}
    if isinstance(d, list):
        return [_decimals(v, key) for v in d]
    if isinstance(d, str):
        return exact_text(Q(d))
    return d


def write_planned_task(task, target, note: str = "") -> None:
    """Write ``task`` (with its planned path) to ``target`` (TOML or JSON by the suffix)
    and check that it reads back as the same task (a difference is a defect:
    :class:`~pathval.errors.CertificationError`)."""
    data = _decimals(task_to_dict(task))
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
