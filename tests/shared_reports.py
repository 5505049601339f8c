"""One report per example task and options, per test session.

Every test that needs the evaluation of an example task (examples/*.toml) reads it here
(``report(name, ...)``, or the fixtures ``example_task`` / ``example_report`` of
tests/conftest.py, which are these functions): the report of that example with those
options is computed the first time a test asks and shared afterwards, so no example is
evaluated twice in a session, whichever tests and files are selected. Reports are frozen
dataclasses: tests read them and never change them.

A test that patches the code under test (``monkeypatch``) evaluates its own task with
``evaluate_path``, never through this cache: it would read, or leave behind, a report of
the patched code.

``SLOW`` names the examples whose evaluation takes seconds, ``SLOW_EXACT`` those whose
exact-only evaluation does; ``params(names)`` parametrizes a test over examples and marks
the slow ones ``slow``, so that the development loop's quick selection (``-m "not slow"``)
leaves their evaluations out.
"""
from __future__ import annotations

from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

#: the examples whose (default, certified) evaluation takes seconds (3.6 s of CPU; the
#: others take under a second: tilted 0.8 s, ambiguous 0.5 s, chamfer 0.3 s, the rest < 0.1 s)
SLOW = frozenset({"peg_along_wall.toml"})
#: the examples whose exact-only evaluation takes a second or more (tilted 5 s, ambiguous
#: 2.9 s, chamfer 1.1 s, the flush wall more; measured on a loaded machine)
SLOW_EXACT = SLOW | {"peg_along_wall_tilted.toml", "peg_in_hole_ambiguous.toml",
                     "peg_chamfer_insertion.toml"}

_TASKS: dict = {}
_REPORTS: dict = {}
#: evaluate_path calls made by this module, one per distinct (example, options)
EVALUATIONS: list = []


def file_name(name: str) -> str:
    return name if name.endswith(".toml") else name + ".toml"


def task(name: str):
    """The task of ``examples/<name>.toml`` (``name`` with or without ``.toml``), loaded once."""
    from pathval import load_task

    name = file_name(name)
    if name not in _TASKS:
        _TASKS[name] = load_task(EXAMPLES / name)
    return _TASKS[name]


def report(name: str, *, corrective: str | None = None, **options):
    """``evaluate_path`` of the example, with ``corrective`` replaced when given and
    ``evaluate_path``'s keyword ``options`` (``mode``, ``continuous``, ...): once."""
    from pathval.report.path_report import evaluate_path

    name = file_name(name)
    key = (name, corrective, tuple(sorted(options.items())))
    if key not in _REPORTS:
        t = task(name)
        if corrective is not None:
            t = t.replace(corrective=corrective)
        _REPORTS[key] = evaluate_path(t, **options)
        EVALUATIONS.append(key)
    return _REPORTS[key]


def params(names, slow=SLOW):
    """``pytest.param`` per example file name, those in ``slow`` marked ``slow``."""
    return [pytest.param(n, id=n, marks=[pytest.mark.slow] if file_name(n) in slow else [])
            for n in names]
