"""The task: its model, the checks of a task description, the loader, rigid transforms.

Holds the immutable task objects (object and obstacle polygons, uncertainty bounds,
control, path), the validation of a task file (typed one-line errors), the TOML/JSON
loader and writer, and rigid transforms of a task (``pathval.task.transform``, not
re-exported here).

May use: :mod:`pathval.errors`, :mod:`pathval.limits`, :mod:`exactgeo`. Used by every
later stage; imports nothing from them.
"""

from . import model, checks, loader, transform
from .model import (
    Point,
    PoseBound,
    ForceBound,
    ObjectModel,
    Obstacle,
    Uncertainty,
    Control,
    Pose,
    PathSpec,
    Task,
)
from .loader import (
    load_task,
    parse_task,
    task_from_toml_string,
    task_to_dict,
)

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
    "load_task",
    "parse_task",
    "task_from_toml_string",
    "task_to_dict",
]
