"""pathval: certified validation of planar compliant-motion paths under uncertainty.

The reference implementation of Rosell, Suárez and Basañez, "Path validation in
constrained motion with uncertainty", on the exact kernel :mod:`exactgeo`. See
``docs/model.md`` for the uncertainty model and what each certified answer guarantees, and
``docs/conventions.md`` for signs and frames.
"""

from . import contacts, corrective, errors, evaluation, identification, mechanics, motion, task
from .contacts import BasicContact, ContactGeometry, ParameterBox, contact_geometry
from .corrective import CorrectiveResult, error_corrective
from .errors import *  # noqa: F401,F403
from .evaluation import (
    AMBIGUOUS,
    COLLIDING,
    COMPLIANT,
    FREE,
    GUARDED,
    ConfigurationResult,
    ContactResult,
    discretize_path,
    evaluate_configuration,
    evaluate_samples,
    identify_samples,
    path_class_of,
)
from .identification import ContactIdentification, identify_contacts
from .motion import MotionRegion, motion_region
from .witness import ContactRealization, prove_occurrence
from .task import *  # noqa: F401,F403
from .forces import force_compatible, force_domain
from .report import FEASIBLE_PATH_CLASSES, PathReport, configuration_as_dict, evaluate_path

__version__ = "0.1.0"

__all__ = sorted(
    set(
        errors.__all__
        + task.__all__
        + [
            "BasicContact",
            "ContactGeometry",
            "ParameterBox",
            "contact_geometry",
            "CorrectiveResult",
            "error_corrective",
            "AMBIGUOUS",
            "COLLIDING",
            "COMPLIANT",
            "FREE",
            "GUARDED",
            "ConfigurationResult",
            "ContactResult",
            "discretize_path",
            "evaluate_configuration",
            "path_class_of",
            "ContactIdentification",
            "identify_contacts",
            "MotionRegion",
            "motion_region",
            "ContactRealization",
            "prove_occurrence",
            "force_compatible",
            "force_domain",
            "FEASIBLE_PATH_CLASSES",
            "PathReport",
            "configuration_as_dict",
            "evaluate_path",
            "evaluate_samples",
            "identify_samples",
        ]
    )
)
