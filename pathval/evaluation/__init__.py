"""Evaluation: Configuration-Evaluation and Path-Evaluation in the three modes.

Holds the classification of a configuration (§3.1, §3.3), path sampling, the §3.1
table, the certified / exact / float runs (``evaluate``), the escalation policy of
the certified mode (``escalation``), the sets of contacts acting together
(``joint_sets``) and whether the sensed force identifies the contact state
(``contact_states``).

May use: :mod:`pathval.motion`, :mod:`pathval.contacts`, :mod:`pathval.task`,
:mod:`pathval.errors`, :mod:`pathval.limits`, :mod:`exactgeo`.
"""

from . import escalation, joint_sets, contact_states, evaluate
from .escalation import (
    THIN_RELATIVE,
    Magnitudes,
    thin,
    thin_motion,
    thin_corrective,
    robust_test,
    joint_needs_exact,
    rerun_exact,
)
from .evaluate import (
    FREE,
    COMPLIANT,
    GUARDED,
    AMBIGUOUS,
    COLLIDING,
    CONFIGURATION_CLASSES,
    ConfigurationClass,
    ARITHMETIC_MODES,
    EvaluationStats,
    evaluate_samples,
    identify_samples,
    ContactResult,
    ConfigurationResult,
    evaluate_configuration,
    classify_configuration,
    discretize_path,
    path_class_of,
    Piece,
    PieceResult,
    DEFAULT_PIECE_DEPTH,
    object_reach,
    motion_bound,
    path_pieces,
    evaluate_pieces,
)

__all__ = [
    "THIN_RELATIVE",
    "Magnitudes",
    "thin",
    "thin_motion",
    "thin_corrective",
    "robust_test",
    "joint_needs_exact",
    "rerun_exact",
    "FREE",
    "COMPLIANT",
    "GUARDED",
    "AMBIGUOUS",
    "COLLIDING",
    "CONFIGURATION_CLASSES",
    "ConfigurationClass",
    "ARITHMETIC_MODES",
    "EvaluationStats",
    "evaluate_samples",
    "identify_samples",
    "ContactResult",
    "ConfigurationResult",
    "evaluate_configuration",
    "classify_configuration",
    "discretize_path",
    "path_class_of",
    "Piece",
    "PieceResult",
    "DEFAULT_PIECE_DEPTH",
    "object_reach",
    "motion_bound",
    "path_pieces",
    "evaluate_pieces",
]
