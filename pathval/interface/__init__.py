"""The interface layer: the command line's parser, options, exit codes, failures,
progress line, output files, and one module per command.

* ``exits``: the exit codes and :class:`UsageError` (the one place of both);
* ``failures``: the one rule telling bad input (exit 2) from a defect of pathval (exit 3),
  and the one line of an internal failure;
* ``options``: the value types of the options (strict integers, exact triples, ...);
* ``progress``: the progress line on stderr (and the tqdm bar of ``simulate``);
* ``files``: the checks of every output path before any work, writing a figure, writing
  a task file and reading it back;
* ``parser``: the argument parser, built from the command modules;
* ``cmd_verify``, ``cmd_explain``, ``cmd_margin``, ``cmd_simulate``, ``cmd_plan``: one
  module per command (``add_parser``, ``run``).

:mod:`pathval.cli` (``main``) is above it and dispatches to the command modules. The
interface-level packages :mod:`pathval.planning`, :mod:`pathval.simulation` and
:mod:`pathval.margin`, and :mod:`pathval.batch`, use ``exits``, ``failures`` and ``files``
and never import :mod:`pathval.cli`. This package's ``__init__`` re-exports only those
helpers, not the command modules (so that importing a helper never imports a command).

May use: every stage of the pipeline (:mod:`pathval.report`, :mod:`pathval.evaluation`,
:mod:`pathval.task`, ...), :mod:`pathval.errors`, :mod:`pathval.limits`, :mod:`exactgeo`;
the command modules also the interface-level packages above.
"""

from .exits import (EXIT_OK, EXIT_NOT_FEASIBLE, EXIT_BAD_INPUT, EXIT_USAGE, EXIT_INTERNAL,
                    EXIT_DEFECT, EXIT_INTERRUPTED, UsageError, feasibility_code,
                    worst_exit_code)
from .failures import BAD_INPUT_ERRORS, classify_failure, internal_failure_line
from .progress import ProgressLine, ProgressBar, isatty, progress_wanted
from .files import check_plot_target, check_output_target, write_plot, write_task_file

__all__ = ["EXIT_OK", "EXIT_NOT_FEASIBLE", "EXIT_BAD_INPUT", "EXIT_USAGE", "EXIT_INTERNAL",
           "EXIT_DEFECT", "EXIT_INTERRUPTED", "UsageError", "feasibility_code",
           "worst_exit_code", "BAD_INPUT_ERRORS", "classify_failure", "internal_failure_line",
           "ProgressLine", "ProgressBar", "isatty", "progress_wanted", "check_plot_target",
           "check_output_target", "write_plot", "write_task_file"]
