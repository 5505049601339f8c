"""exactgeo: exact and certified planar geometry.

Numbers are exact rationals (python-flint ``fmpq``); uncertain quantities are rational
intervals; predicates return :class:`Sign` or a three-valued result that is either proven
or explicitly undetermined. See ``docs/conventions.md`` for every sign and orientation
convention. The public API is the union of the submodules' ``__all__``.
"""

from . import (
    arithmetics,
    bands,
    constructions,
    duality,
    errors,
    exactarrays,
    floatintervals,
    hulls,
    intervals,
    numbers,
    polygons,
    predicates,
    primitives,
    signs,
)
from .arithmetics import CertifiedFloats, ExactIntervals, NearestFloats
from .bands import *  # noqa: F401,F403
from .constructions import *  # noqa: F401,F403
from .duality import *  # noqa: F401,F403
from .errors import *  # noqa: F401,F403
from .exactarrays import ExactIntervalArray
from .floatintervals import *  # noqa: F401,F403
from .hulls import *  # noqa: F401,F403
from .intervals import *  # noqa: F401,F403
from .numbers import *  # noqa: F401,F403
from .polygons import (
    is_simple,
    overlapping_box_pairs,
    point_strictly_inside,
    points_strictly_inside,
    segments_cross_properly,
    segments_meet,
    simplicity_violation,
    simplicity_violation_under_tolerance,
)
from .predicates import *  # noqa: F401,F403
from .primitives import *  # noqa: F401,F403
from .signs import *  # noqa: F401,F403

__version__ = "0.1.0"

__all__ = sorted(
    set(
        errors.__all__
        + numbers.__all__
        + signs.__all__
        + intervals.__all__
        + predicates.__all__
        + primitives.__all__
        + constructions.__all__
        + duality.__all__
        + hulls.__all__
        + bands.__all__
        + floatintervals.__all__
        + exactarrays.__all__
        + ["CertifiedFloats", "ExactIntervals", "NearestFloats"]
        + polygons.__all__
    )
)
