"""Executors for the study runner: the local process pool or a dask cluster.

:func:`open_executor` is a context manager giving what
:func:`ringsuite.study.runner.run_study` takes as ``executor``:

* ``"process"``: ``None`` — the runner makes its own ``ProcessPoolExecutor``
  (or runs serially for one job);
* ``"dask"``: ``client.get_executor(pure=False)`` of a ``dask.distributed.Client``
  connected to ``scheduler`` (an existing cluster, e.g. ``tcp://host:8786``), or,
  without an address, to a ``LocalCluster`` of ``jobs`` (default: all cores)
  single-threaded worker processes on this machine, closed on exit. Its futures
  are :class:`concurrent.futures.Future` objects whose ``cancel()`` cancels the
  dask task, so the runner's Ctrl-C handling is the same for both; on a Ctrl-C a
  LocalCluster's worker processes are killed, not waited for (as the process pool's).

dask and distributed are an optional dependency: ``pip install 'ringsuite[cluster]'``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from collections.abc import Iterator
from typing import Any, TextIO

from ringsuite.errors import RingsuiteError

#: Executor names ``ringsuite study --executor`` accepts.
EXECUTORS = ("process", "dask")


@contextlib.contextmanager
def open_executor(name: str = "process", *, jobs: int | None = None,
                  scheduler: str | None = None, log: TextIO | None = None
                  ) -> Iterator[Any]:
    """Yield the executor ``name`` (see the module docstring) and close what it opened.

    Parameters
    ----------
    name : {"process", "dask"}
        Which executor.
    jobs : int, optional
        Workers of a local pool or LocalCluster (default ``os.cpu_count()``).
    scheduler : str, optional
        Address of an existing dask scheduler (``dask`` only).
    log : TextIO, optional
        Where to say what was started (default ``sys.stderr``).

    Raises
    ------
    RingsuiteError
        For an unknown name, a scheduler without ``dask``, dask not installed,
        or a scheduler that cannot be reached.
    """
    log = log if log is not None else sys.stderr
    if name not in EXECUTORS:
        raise RingsuiteError(f"unknown executor {name!r}; known: {', '.join(EXECUTORS)}")
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise RingsuiteError(f"jobs must be a positive integer, got {jobs!r}")
    if name == "process":
        if scheduler:
            raise RingsuiteError("--scheduler needs --executor dask")
        yield None
        return
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise RingsuiteError("--executor dask needs dask and distributed: "
                             "pip install 'ringsuite[cluster]'") from None
    cluster = None
    if scheduler:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise RingsuiteError(f"cannot reach the dask scheduler at {scheduler!r}: "
                                 f"{exc}") from None
        where = f"dask scheduler {scheduler}"
    else:
        n = jobs or os.cpu_count() or 1
        # workers log at CRITICAL only: their heartbeat errors while the cluster closes
        # are noise, and a failing case reaches the runner through its future anyway
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.CRITICAL)
        client = Client(cluster)
        where = f"dask LocalCluster, {n} worker process(es) at {cluster.scheduler_address}"
    print(f"executor: {where}", file=log)
    try:
        yield client.get_executor(pure=False)
    except BaseException as exc:
        if not isinstance(exc, Exception) and cluster is not None:   # Ctrl-C
            _drop_local_cluster(client, cluster)
            client = cluster = None
        raise
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _drop_local_cluster(client: Any, cluster: Any) -> None:
    """Stop a LocalCluster at once: its worker processes SIGKILLed (their running tasks
    dropped, as the process pool's are), then the client and the cluster closed with
    0.5 s timeouts, and not retried at exit. The graceful close waited 4.1 s for two
    running tasks (measured: docs/resources.md, "Ctrl-C on every long command"); this one
    0.1-0.6 s."""
    import signal

    for worker in list(cluster.workers.values()):
        pid = getattr(worker, "pid", None)   # (a Nanny's worker process)
        if pid:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    for close in (client.close, cluster.close):
        with contextlib.suppress(Exception):   # (a timeout: what is left dies with us)
            close(timeout=0.5)
    # a close that timed out is retried at exit for 10 s (distributed's close_clusters,
    # for a cluster made with shutdown_on_close): 10.9 s to the exit in 1 run of 6
    cluster.shutdown_on_close = False
