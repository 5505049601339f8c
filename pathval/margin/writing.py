"""Writing the task with the bounds scaled (``pathval margin --write-scaled``).
"""

from __future__ import annotations

import json
from typing import Iterable

from ..interface.files import check_output_target, write_task_file
from ..report.path_report import exact_text
from .scaling import MarginError, scale_task

__all__ = ["check_write_target", "write_scaled_task"]

def check_write_target(target, task_path) -> None:
    """Refuse (:class:`MarginError`) a ``--write-scaled`` path that is the task file (also
    through a link), a directory, in a missing directory, or without a .toml/.json
    suffix. Checked before any work is done."""
    check_output_target(target, task_path, "--write-scaled", MarginError)


def write_scaled_task(task, keys: Iterable[str], scale, target) -> "object":
    """Write ``task`` with the sources ``keys`` scaled by ``scale`` to ``target`` (TOML or
    JSON by its suffix; every number an exact string) and return the scaled task. The file
    is read back and compared with the scaled task
    (:func:`pathval.interface.files.write_task_file`); a difference raises
    :class:`~pathval.errors.CertificationError` (a defect, never expected)."""
    keys = tuple(keys)
    scaled = scale_task(task, {k: scale for k in keys})
    note = (f"written by pathval margin --write-scaled: the task {json.dumps(task.name)} with "
            f"the bounds of {', '.join(keys) or 'no source'} scaled by {exact_text(scale)}")
    return write_task_file(scaled, target, option="--write-scaled", what="scaled task",
                           note=note)
