"""Running independent verifications in parallel: serially in this process, or on a Dask
cluster (``dask.distributed``).

:func:`open_runner` gives a runner whose :meth:`~SerialRunner.map` applies a function to a
list of items and returns the results **in the order of the items**, whatever order the
workers finish in. The function and the items must be picklable (module-level functions,
tasks, numbers). A runner never changes a result: a function run on a worker computes the
same thing as in this process, so the parallel results equal the serial ones (the tests
check it).

* ``jobs=1`` and no scheduler: :class:`SerialRunner`, no Dask at all.
* otherwise, without a scheduler: a local Dask cluster on the loopback interface (127.0.0.1)
  with ``jobs`` worker processes (default: the number of cores), one thread each, closed
  when the ``with`` block ends. One thread per worker because python-flint's working
  precision (``ctx.prec``) is process-wide: two threads of one process could change it
  under each other, and the evaluation is CPU-bound Python anyway (a second thread would
  not run it faster).
* ``scheduler="tcp://HOST:PORT"``: an existing cluster; its workers must be able to import
  this version of pathval (start them with ``--nthreads 1`` for the reason above).

Failures of the cluster itself (no scheduler at the address, Dask not installed, a worker
that died) raise :class:`ClusterError`, one line; the command line reports it with exit
code 2.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import subprocess
import sys
import tempfile
import time
from typing import Any, Callable, Iterator, Sequence

from .errors import InputError

__all__ = [
    "ClusterError",
    "SerialRunner",
    "DaskRunner",
    "open_runner",
    "DASK_MESSAGE",
    "separate_loopback_cluster",
]

DASK_MESSAGE = "parallel runs need dask.distributed: pip install 'pathval[dask]' (or use --jobs 1)"

#: Seconds to wait for a scheduler to answer, and for its first worker.
CONNECT_TIMEOUT = 20


class ClusterError(InputError):
    """The Dask cluster cannot be started or reached, or lost the work (one line)."""


def _require_distributed():
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise ClusterError(DASK_MESSAGE) from None
    return distributed


class SerialRunner:
    """Runs everything in this process, one item after the other."""

    workers = 1

    def describe(self) -> str:
        return "serially in this process (no cluster)"

    def map(self, fn: Callable, items: Sequence, progress: Callable[[int, int], None] | None = None
            ) -> list:
        """``[fn(x) for x in items]``, calling ``progress(done, total)`` after each."""
        out = []
        total = len(items)
        for i, x in enumerate(items):
            out.append(fn(x))
            if progress is not None:
                progress(i + 1, total)
        return out


class DaskRunner:
    """Runs on a ``distributed.Client``; results come back in the order of the items."""

    def __init__(self, client, description: str):
        self.client = client
        self._description = description

    @property
    def workers(self) -> int:
        """Threads across the cluster's workers (at least 1)."""
        try:
            return max(1, sum(self.client.nthreads().values()))
        except Exception:  # pragma: no cover - a cluster that went away
            return 1

    def describe(self) -> str:
        return self._description.format(workers=self.workers,
                                        s="s" if self.workers != 1 else "")

    def map(self, fn: Callable, items: Sequence, progress: Callable[[int, int], None] | None = None
            ) -> list:
        """``fn`` applied to every item on the cluster; the list of results in item order.
        ``progress(done, total)`` is called as results arrive (in completion order)."""
        from distributed import as_completed

        items = list(items)
        if not items:
            return []
        try:
            futures = self.client.map(fn, items, pure=False)
            total = len(futures)
            if progress is not None:
                for done, _ in enumerate(as_completed(futures), start=1):
                    progress(done, total)
            return self.client.gather(futures)
        except ClusterError:
            raise
        except Exception as e:  # KilledWorker, CommClosedError, a lost scheduler, ...
            raise ClusterError(f"the Dask cluster failed: {type(e).__name__}: "
                               f"{' '.join(str(e).split())}") from None


@contextlib.contextmanager
def open_runner(jobs: int | None = None, scheduler: str | None = None, *,
                processes: bool = True, connect_timeout: float = CONNECT_TIMEOUT
                ) -> Iterator[Any]:
    """A runner for the ``with`` block (see the module docstring): serial for ``jobs=1``
    without ``scheduler``; a new local cluster of ``jobs`` workers (default
    ``os.cpu_count()``) on 127.0.0.1, closed at the end of the block; or the cluster at
    ``scheduler``. ``processes=False`` runs the local workers as threads of this process
    (only for tests of the plumbing; see the module docstring about precision);
    ``connect_timeout``: seconds to wait for the scheduler and its first worker."""
    if jobs is not None and jobs < 1:
        raise ClusterError(f"--jobs: expected a number of workers >= 1, got {jobs}")
    if scheduler is None and jobs == 1:
        yield SerialRunner()
        return
    _require_distributed()
    from distributed import Client, LocalCluster

    with contextlib.ExitStack() as stack:
        if scheduler is not None:
            try:
                client = Client(scheduler, timeout=connect_timeout)
            except Exception as e:
                raise ClusterError(f"--scheduler: cannot connect to the Dask scheduler at "
                                   f"{scheduler!r}: {' '.join(str(e).split()) or type(e).__name__}"
                                   ) from None
            stack.callback(client.close)
            try:
                client.wait_for_workers(1, timeout=connect_timeout)
            except Exception:
                raise ClusterError(f"--scheduler: the Dask scheduler at {scheduler!r} has no "
                                   f"worker (waited {connect_timeout} s)") from None
            yield DaskRunner(client, f"on the Dask cluster at {scheduler} "
                                     "({workers} worker thread{s})")
            return
        n = jobs or os.cpu_count() or 1
        scratch = stack.enter_context(tempfile.TemporaryDirectory(prefix="pathval-dask-"))
        try:
            cluster = LocalCluster(
                n_workers=n, threads_per_worker=1, processes=processes,
                host="127.0.0.1", dashboard_address="127.0.0.1:0",
                silence_logs=logging.ERROR, local_directory=scratch,
            )
        except Exception as e:
            raise ClusterError(f"cannot start a local Dask cluster of {n} workers: "
                               f"{' '.join(str(e).split()) or type(e).__name__}") from None
        stack.callback(cluster.close)
        client = Client(cluster)
        stack.callback(client.close)
        kind = "processes" if processes else "threads"
        yield DaskRunner(client, f"on a local Dask cluster of {n} worker {kind}")


@contextlib.contextmanager
def separate_loopback_cluster(n_workers: int = 1, *, timeout: float = 60) -> Iterator[str]:
    """Start ``dask scheduler`` and ``dask worker`` (``n_workers`` processes of one thread)
    as separate processes listening on 127.0.0.1 only, yield the scheduler's address, and
    stop both (by their process ids) when the block ends. The workers import pathval from
    the directory that holds this package. For tests and benchmarks of ``--scheduler``."""
    _require_distributed()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    procs: list[subprocess.Popen] = []
    with tempfile.TemporaryDirectory(prefix="pathval-dask-") as tmp:
        sched_file = os.path.join(tmp, "scheduler.json")
        log = open(os.path.join(tmp, "log.txt"), "wb")
        try:
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                 "--no-dashboard", "--scheduler-file", sched_file],
                cwd=tmp, env=env, stdin=subprocess.DEVNULL, stdout=log, stderr=log))
            deadline = time.monotonic() + timeout
            address = None
            while address is None:
                if procs[0].poll() is not None or time.monotonic() > deadline:
                    raise ClusterError("the separate Dask scheduler did not start")
                try:
                    with open(sched_file) as f:
                        address = json.load(f)["address"]
                except (OSError, ValueError, KeyError):
                    time.sleep(0.1)
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "dask", "worker", "--scheduler-file", sched_file,
                 "--nthreads", "1", "--nworkers", str(n_workers), "--host", "127.0.0.1",
                 "--no-dashboard", "--local-directory", tmp],
                cwd=tmp, env=env, stdin=subprocess.DEVNULL, stdout=log, stderr=log))
            yield address
        finally:
            for p in reversed(procs):
                if p.poll() is None:
                    p.terminate()
                    try:
                        p.wait(timeout=15)
                    except subprocess.TimeoutExpired:
                        p.kill()
                        p.wait()
            log.close()
