"""Exit codes of the command line and the usage error (the one place of both).

Every command exits with one of these codes (docs: ``pathval --help`` of each command):

* :data:`EXIT_OK` 0: feasible (``verify``, ``explain``, ``margin``), every rollout succeeded
  (``simulate``), a certified path was written (``plan``);
* :data:`EXIT_NOT_FEASIBLE` 1: not feasible, some rollout failed, no certified path found;
* :data:`EXIT_BAD_INPUT` 2 (also :data:`EXIT_USAGE`): bad input or usage, including input
  beyond a documented limit (:mod:`pathval.limits`);
* :data:`EXIT_INTERNAL` 3: an internal failure, a defect of pathval
  (:mod:`pathval.interface.failures`); for ``simulate`` also a DEFECT (:data:`EXIT_DEFECT`,
  a failed rollout of a path certified free or compliant);
* :data:`EXIT_INTERRUPTED` 130: interrupted (Ctrl-C).

Several tasks at once exit with the worst (:func:`worst_exit_code`).
"""

from __future__ import annotations

from ..errors import InputError

__all__ = ["EXIT_OK", "EXIT_NOT_FEASIBLE", "EXIT_BAD_INPUT", "EXIT_USAGE", "EXIT_INTERNAL",
           "EXIT_DEFECT", "EXIT_INTERRUPTED", "UsageError", "feasibility_code",
           "worst_exit_code"]

EXIT_OK = 0
EXIT_NOT_FEASIBLE = 1
EXIT_BAD_INPUT = 2
EXIT_USAGE = EXIT_BAD_INPUT
EXIT_INTERNAL = 3
#: ``pathval simulate``: a rollout contradicts the certified verdict (a defect of pathval).
EXIT_DEFECT = EXIT_INTERNAL
EXIT_INTERRUPTED = 130

_RANK = {EXIT_OK: 0, EXIT_NOT_FEASIBLE: 1, EXIT_BAD_INPUT: 2}


class UsageError(InputError):
    """A command-line argument is malformed (exit code 2)."""


def feasibility_code(feasible: bool) -> int:
    """0 for feasible, 1 for not feasible."""
    return EXIT_OK if feasible else EXIT_NOT_FEASIBLE


def worst_exit_code(codes) -> int:
    """The worst of ``codes``: any code other than 0, 1, 2 (an internal failure) > 2 (bad
    input) > 1 (not feasible) > 0 (feasible); 0 for no code at all."""
    worst = EXIT_OK
    for c in codes:
        if _RANK.get(c, 3) > _RANK.get(worst, 3):
            worst = c
    return worst
