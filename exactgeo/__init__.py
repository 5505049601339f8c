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
from .bands import (  # noqa: F401
    HalfPlane,
    BandWitness,
    PointBand,
    LineBand,
    direction_cone_from_angles,
    pencil_dual_segment,
    PI_LOWER_BOUND,
)
from .constructions import (  # noqa: F401
    line_through,
    meet,
    join,
    intersection_point,
    SegmentIntersection,
    segment_intersection,
    is_simple_polygon,
    signed_area2,
    parallel_line_through,
    perpendicular_line_through,
    project_point_on_line,
)
from .duality import (  # noqa: F401
    dual_point,
    dual_line,
    dual,
    as_wrench,
    wrench_dual,
    wrench_from_dual,
    line_of_action,
    plane_dual_line,
    plane_normal_dual_point,
    signed_orientation,
    paper_main_text_dual,
)
from .errors import (  # noqa: F401
    ExactGeoError,
    InvalidNumberError,
    InvalidShapeError,
    DegenerateError,
    SingularEnclosureError,
    UndeterminedError,
    FilterRangeError,
)
from .exactarrays import ExactIntervalArray
from .floatintervals import (  # noqa: F401
    SIGN_UNDETERMINED,
    TRUTH_FALSE,
    TRUTH_TRUE,
    TRUTH_UNDETERMINED,
    FloatIntervalArray,
    as_truth,
    fmpq_to_float_down,
    fmpq_to_float_up,
    l1_norm,
    sin_cos,
    truth_and,
    truth_not,
    truth_or,
)
from .hulls import (  # noqa: F401
    convex_hull,
    convex_hull_indices,
    ConeKind,
    SignedCone,
    WrenchCone,
    signed_hull,
    cone_of_wrenches,
    DualPlanePiece,
    DualPlaneHull,
    signed_hull_in_dual_plane,
)
from .intervals import (  # noqa: F401
    Interval,
    as_interval,
    arb_to_interval,
    sin_interval,
    cos_interval,
    TRIG_PRECISION_BITS,
)
from .numbers import (  # noqa: F401
    Q,
    fmpq,
    MAX_DIGITS,
    MAX_EXPONENT,
    GRAMMAR,
    format_number,
    to_float_or_none,
)
from .polygons import (
    point_strictly_inside,
    points_strictly_inside,
    segments_cross_properly,
    segments_meet,
    simplicity_violation,
    simplicity_violation_under_tolerance,
)
from .predicates import (  # noqa: F401
    orient2d,
    orient2d_many,
    orient2d_float_stage,
    det3_sign,
    det3_sign_many,
    det3_float_stage,
    side_of_line,
    side_of_line_many,
    side_of_line_float_stage,
    StageCounts,
    float_filter_disabled,
    adaptive_stage_disabled,
    ball_filter_disabled,
    UNIT_ROUNDOFF,
    ORIENT2D_ERRBOUND_A,
    SIDE_OF_LINE_ERRBOUND_A,
    DET3_ERRBOUND_A,
    FLOAT_STAGE_TINY,
    ORIENT2D_SAFE_RANGE,
    SIDE_OF_LINE_SAFE_RANGE,
    DET3_ENTRY_RANGE,
    ORIENT2D_ADAPTIVE_RANGE,
    ORIENT2D_ERRBOUND_C,
    BALL_PRECISION_BITS,
)
from .primitives import (  # noqa: F401
    Line,
    HPoint,
    as_point,
    as_vector3,
)
from .signs import (  # noqa: F401
    Sign,
    Undetermined,
    UNDETERMINED,
    Truth,
    Membership,
    sign_of,
)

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
