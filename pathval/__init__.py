"""pathval: certified validation of planar compliant-motion paths under uncertainty.

The reference implementation of Rosell, Suárez and Basañez, "Path validation in
constrained motion with uncertainty", on the exact kernel :mod:`exactgeo`. See
``docs/model.md`` for the uncertainty model and what each certified answer guarantees, and
``docs/conventions.md`` for signs and frames.
"""

#: Set before the imports below (the interface's ``--version`` falls back to it).
__version__ = "0.1.0"

from . import contacts, motion, errors, evaluation, task
from .contacts.enclosures import BasicContact, ContactGeometry, ParameterBox, contact_geometry
from .motion.corrective import CorrectiveResult, error_corrective
from .errors import (  # noqa: F401
    PathvalError,
    InputError,
    InternalError,
    TaskError,
    TaskFileNotFound,
    UnsupportedError,
    UnsupportedTaskError,
    CertificationError,
)
from .evaluation.evaluate import (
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
from .contacts.identification import ContactIdentification, identify_contacts
from .motion.regions import MotionRegion, motion_region
from .motion.witness import ContactRealization, prove_occurrence
from .task import (  # noqa: F401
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
    load_task,
    parse_task,
    task_from_toml_string,
    task_to_dict,
)
from .contacts.forces import force_compatible, force_domain
from .report.path_report import (
    FEASIBLE_PATH_CLASSES,
    PathReport,
    configuration_as_dict,
    evaluate_path,
)

from .simulation.montecarlo import simulate
from .simulation import rollout, sample_realization
from .planning.planner import plan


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
            "simulate",
            "rollout",
            "sample_realization",
            "plan",
        ]
    )
)
