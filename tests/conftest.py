"""The suite's shared set-up: Hypothesis profiles, one report per example, background jobs.

**Hypothesis profiles.** 'quick' (default, what CI runs): deterministic. ``derandomize=True``
seeds every test from a hash of the test itself and ``database=None`` keeps earlier failures
from being replayed, so a run tests the same examples every time: a mutant that the suite
kills is killed on every run, not by luck (tools/mutate.py relies on this). 120 examples per
property keeps the whole suite within a few minutes on 2 cores.

'thorough' (local use: ``HYPOTHESIS_PROFILE=thorough pytest``): random, 2000 examples,
with the example database, for long hunts.

**One report per example** (fixtures ``example_task`` and ``example_report``, the functions
of tests/shared_reports.py): the report of an example task with given options is computed
once per session and shared by every test that reads it; see that module.

**Background jobs** (fixture ``background_result``). A test module whose tests each wait on
a subprocess (the README's commands in fresh virtual environments, the proof scripts)
defines ``background_job(item) -> (key, job, seconds) | None``: ``job(background)`` runs
the subprocesses with ``background.run``, ``seconds`` is a rough duration. Once the
session's tests are collected and selected, the jobs of the selected tests start, longest
first, on the cores the test process does not use (``os.cpu_count() - 1``, at least 1;
all of them when the selection is little more than these tests); each test then asserts
on its job's result exactly as it asserted on the subprocess it used to run itself. A
deselected test starts nothing; ``PATHVAL_BACKGROUND=0`` runs each job in its own test.
"""
from __future__ import annotations

import os
import signal
import subprocess
import threading
from concurrent.futures import Future, ThreadPoolExecutor

import pytest
from hypothesis import HealthCheck, settings

from tests import shared_reports

settings.register_profile(
    "quick", max_examples=120, deadline=None, derandomize=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "thorough", max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "quick"))

# --- one report per example (tests/shared_reports.py) -------------------------------------

@pytest.fixture(scope="session")
def example_task():
    """``example_task("peg_along_wall")``: the example's task, loaded once."""
    return shared_reports.task


@pytest.fixture(scope="session")
def example_report():
    """``example_report("peg_along_wall", corrective="paper", continuous=False)``: the
    example's report with those options, evaluated once per session."""
    return shared_reports.report


# --- background jobs ----------------------------------------------------------------------

class Background:
    """Jobs run by a thread pool; their subprocesses are started by :meth:`run`, so that a
    session that ends early (an interrupt, ``-x``) kills the ones still running."""

    def __init__(self):
        self._pool = None
        self._futures: dict = {}
        self._procs: set = set()
        self._lock = threading.Lock()

    def start(self, workers: int) -> None:
        if workers > 0 and self._pool is None:
            self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="pathval-bg")

    def submit(self, key, job) -> None:
        if key in self._futures:
            return
        if self._pool is None:  # PATHVAL_BACKGROUND=0: run it when the test asks
            self._futures[key] = None
        else:
            self._futures[key] = self._pool.submit(job, self)

    def result(self, key, job):
        fut = self._futures.get(key)
        if fut is None:  # not started (not selected at collection, or no pool): run it now
            fut = Future()
            try:
                fut.set_result(job(self))
            except BaseException as e:  # noqa: BLE001 - re-raised in the test below
                fut.set_exception(e)
            self._futures[key] = fut
        return fut.result()

    def run(self, args, *, timeout, **kw) -> subprocess.CompletedProcess:
        """``subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)``,
        in its own process group (killed whole on a timeout or at the session's end)."""
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True, **kw)
        with self._lock:
            self._procs.add(p)
        try:
            out, err = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill_group(p)
            out, err = p.communicate()
            raise subprocess.TimeoutExpired(args, timeout, out, err) from None
        finally:
            with self._lock:
                self._procs.discard(p)
        return subprocess.CompletedProcess(args, p.returncode, out, err)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        with self._lock:
            procs = list(self._procs)
        for p in procs:
            _kill_group(p)


def _kill_group(p: subprocess.Popen) -> None:
    if p.poll() is None:
        try:
            os.killpg(p.pid, signal.SIGKILL)  # the group we started (start_new_session)
        except ProcessLookupError:
            pass


def _workers(others: int) -> int:
    """Every core but the test process's, or every core when at most ten selected tests
    have no job (the test process then mostly waits); 0 with ``PATHVAL_BACKGROUND=0``."""
    if os.environ.get("PATHVAL_BACKGROUND") == "0":
        return 0
    cores = os.cpu_count() or 2
    return cores if others <= 10 else max(1, cores - 1)


BACKGROUND = Background()


def _job_of(item):
    hook = getattr(getattr(item, "module", None), "background_job", None)
    return hook(item) if hook is not None else None


def pytest_collection_finish(session):
    jobs, others = {}, 0
    for item in session.items:  # the selected tests only
        job = _job_of(item)
        if job is None:
            others += 1
            continue
        key, fn, seconds = job
        jobs.setdefault(key, (seconds, fn))
    if not jobs:
        return
    BACKGROUND.start(_workers(others))
    for key, (_, fn) in sorted(jobs.items(), key=lambda kv: -kv[1][0]):  # longest first
        BACKGROUND.submit(key, fn)


def pytest_sessionfinish(session):
    BACKGROUND.close()


@pytest.fixture(scope="session")
def background():
    """The session's :class:`Background` (its :meth:`~Background.run` for jobs)."""
    return BACKGROUND


@pytest.fixture
def background_result(request):
    """The result of this test's background job (started at collection, or run now)."""
    job = _job_of(request.node)
    assert job is not None, f"{request.node.nodeid}: its module's background_job gives none"
    key, fn, _ = job
    return BACKGROUND.result(key, fn)
