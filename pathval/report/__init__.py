"""Reports: the path report, its JSON and text forms, and the figures.

Holds ``evaluate_path`` and :class:`PathReport` with the JSON of each configuration
(``path_report``) and the matplotlib figures (``plot``, optional dependency).

May use: every stage below (:mod:`pathval.evaluation`, :mod:`pathval.motion`,
:mod:`pathval.contacts`, :mod:`pathval.task`), :mod:`pathval.errors`,
:mod:`pathval.limits`, :mod:`exactgeo`. Used only by the command line.
"""

from . import path_report, plot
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
    fits_float_path,
)
from .plot import (
    PlotUnavailable,
    CLASS_COLORS,
    require_matplotlib,
    object_outline,
    nominal_contact_frame,
    plot_path,
    plot_contact_world,
    plot_explain,
)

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
    "fits_float_path",
    "PlotUnavailable",
    "CLASS_COLORS",
    "require_matplotlib",
    "object_outline",
    "nominal_contact_frame",
    "plot_path",
    "plot_contact_world",
    "plot_explain",
]
