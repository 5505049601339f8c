"""Motion analysis: motion regions, witnesses, the Error-Corrective test, the dual plane.

Holds the motion region with bisection (``regions``), the certified joint motion of
several contacts (``joint``, its mode rule ``joint_modes``), the proof that a witness contact
occurs (``witness``), the Error-Corrective margin of §3.3 (``corrective``) with the test of
constrained motion (``constrained``) and the exact
dual-plane construction of §4 (``decomposition``, ``dualplane``; its figure is in
:mod:`pathval.report.dualplane_plot`), and the validated integration step of the reachable
tube (``validated``: a priori enclosure, end enclosure, contraction, jam predicate).

May use: :mod:`pathval.contacts`, :mod:`pathval.task`, :mod:`pathval.errors`,
:mod:`pathval.limits`, :mod:`exactgeo`.
"""

from . import (regions, witness, constrained, corrective, decomposition, dualplane, joint_modes, joint,
               validated)
from .regions import (
    MotionRegion,
    motion_region,
    witnessed_region,
    witness_reason,
    undecided_reason,
    motion_batch,
    labels_at,
    NOT_OCCURRING,
    DEFAULT_SPLIT_BUDGET,
)
from .witness import (
    PoseError,
    Realization,
    ContactRealization,
    prove_occurrence,
)
from .constrained import Differences, constrained_margins, reference_shift
from .corrective import (
    CORRECTIVE_METHODS,
    CorrectiveResult,
    error_corrective,
    corrective_verdict,
    corrective_batch,
    margin_formula,
    margins,
    margins_at,
    stick_determinant,
    DEFAULT_CORRECTIVE_BUDGET,
)
from .decomposition import (
    BREAK,
    STICK,
    SLIDE_POS,
    SLIDE_NEG,
    REGION_NAMES,
    ContactInputError,
    IllPosedContactError,
    ContactFrame,
    Decomposition,
    contact_frame,
    decompose,
    valid_modes,
    region_by_decomposition,
    label_of,
)
from .dualplane import (
    DualPartition,
    partition,
    region_by_dual_plane,
    classify_dual_point,
)

__all__ = [
    "validated",
    "MotionRegion",
    "motion_region",
    "witnessed_region",
    "witness_reason",
    "undecided_reason",
    "motion_batch",
    "labels_at",
    "NOT_OCCURRING",
    "DEFAULT_SPLIT_BUDGET",
    "PoseError",
    "Realization",
    "ContactRealization",
    "prove_occurrence",
    "Differences",
    "constrained_margins",
    "reference_shift",
    "CORRECTIVE_METHODS",
    "CorrectiveResult",
    "error_corrective",
    "corrective_verdict",
    "corrective_batch",
    "margin_formula",
    "margins",
    "margins_at",
    "stick_determinant",
    "DEFAULT_CORRECTIVE_BUDGET",
    "BREAK",
    "STICK",
    "SLIDE_POS",
    "SLIDE_NEG",
    "REGION_NAMES",
    "ContactInputError",
    "IllPosedContactError",
    "ContactFrame",
    "Decomposition",
    "contact_frame",
    "decompose",
    "valid_modes",
    "region_by_decomposition",
    "label_of",
    "DualPartition",
    "partition",
    "region_by_dual_plane",
    "classify_dual_point",
]
