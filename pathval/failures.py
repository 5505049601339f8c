"""The old import path of :mod:`pathval.interface.failures` (how the command line tells bad
input from a defect of pathval); the rule lives there."""

from .interface.failures import (BAD_INPUT_ERRORS, EXIT_BAD_INPUT, EXIT_INTERNAL, REPORT_HINT,
                                 classify_failure, format_traceback, internal_failure_line,
                                 locate_failure)

__all__ = ["EXIT_BAD_INPUT", "EXIT_INTERNAL", "BAD_INPUT_ERRORS", "REPORT_HINT",
           "classify_failure", "internal_failure_line", "format_traceback", "locate_failure"]
