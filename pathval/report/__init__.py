"""Reports: the path report, its JSON and text forms, and the figures.

Holds the JSON and text forms of a path evaluation (:class:`PathReport`, ``evaluate_path``:
:func:`pathval.evaluation.run.evaluate_path` with its report) and of each configuration
(``path_report``), and the matplotlib figures (``plot``: the path and the drawing tools;
``contact_plot``: one contact; matplotlib is an optional dependency). Formatting
only: the evaluation and the choice of arithmetic are :mod:`pathval.evaluation.run`'s.

May use: every stage below (:mod:`pathval.evaluation`, :mod:`pathval.motion`,
:mod:`pathval.contacts`, :mod:`pathval.task`), :mod:`pathval.errors`,
:mod:`pathval.limits`, :mod:`exactgeo`. Used by the interface layer.
"""

from . import path_report, plot, contact_plot
from .path_report import (
    PathReport,
    evaluate_path,
    configuration_as_dict,
    joint_motion_as_dict,
    segment_as_dict,
    format_number,
    format_tuple,
    FEASIBLE_PATH_CLASSES,
    FEASIBLE_CONFIGURATION_CLASSES,
    exact_text,
)
from .plot import (
    PlotUnavailable,
    CLASS_COLORS,
    require_matplotlib,
    object_outline,
    nominal_contact_frame,
    plot_path,
)
from .contact_plot import plot_contact_world, plot_explain

__all__ = [
    "PathReport",
    "evaluate_path",
    "configuration_as_dict",
    "joint_motion_as_dict",
    "segment_as_dict",
    "format_number",
    "format_tuple",
    "FEASIBLE_PATH_CLASSES",
    "FEASIBLE_CONFIGURATION_CLASSES",
    "exact_text",
    "PlotUnavailable",
    "CLASS_COLORS",
    "require_matplotlib",
    "object_outline",
    "nominal_contact_frame",
    "plot_path",
    "plot_contact_world",
    "plot_explain",
]
