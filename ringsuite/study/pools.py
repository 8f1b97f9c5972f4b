"""The runner's process pools: workers that exit with their owner and are killed, not
waited for, on a Ctrl-C (docs/studies.md; docs/resources.md, "Ctrl-C on every long
command")."""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import os
import signal
import time
from collections.abc import Iterator


def _exit_with_parent(parent: int) -> None:
    """Pool-worker initializer: exit when the owner process is gone.

    A ``ProcessPoolExecutor`` worker whose parent is killed with SIGKILL would
    otherwise wait on its task queue forever (it holds the queue's pipe open
    itself); a daemon thread checks once a second that the owner (``parent``, the pid of
    the process that made the pool) still exists.
    """
    import threading

    def alive() -> bool:
        try:
            os.kill(parent, 0)  # the owner, not os.getppid(): a fork server's child
        except ProcessLookupError:
            return False
        except PermissionError:  # a pid reused by another user's process: the owner is gone
            return False
        return True

    def watch() -> None:
        while alive():
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()
    # a terminal's Ctrl-C reaches the whole process group: the owner stops the workers
    # (owned_pool), which would otherwise stop inside their case when its C call returns
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def process_pool(n_workers: int) -> cf.ProcessPoolExecutor:
    """The runner's process pool: ``n_workers`` processes that exit if this one is killed.

    The workers come from a fork server (a fresh process that imports what the cases need,
    then forks them), not forks of this process: a fork of a process that has run
    CHOLMOD hangs in its next factorisation (:data:`ringsuite.modal.solve._CHOLMOD_PID`),
    and a fresh worker factorises every case as a dask worker does, so the two executors
    give the same last digits.
    """
    import multiprocessing as mp

    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["ringsuite.study.registry", "ringsuite.study.kinds"])
    return cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=ctx,
                                  initializer=_exit_with_parent, initargs=(os.getpid(),))


def _kill_workers(pool: cf.ProcessPoolExecutor) -> None:
    """SIGKILL the pool's worker processes (Python 3.14's ``kill_workers``; before it, the
    executor's table of its processes)."""
    if hasattr(pool, "kill_workers"):
        pool.kill_workers()
        return
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        with contextlib.suppress(OSError, ValueError, AttributeError):
            proc.kill()


@contextlib.contextmanager
def owned_pool(n_workers: int) -> Iterator[cf.ProcessPoolExecutor]:
    """:func:`process_pool` of ``n_workers``, shut down on leaving the block; left by a
    Ctrl-C (a ``BaseException`` that is no ``Exception``), its workers are killed first,
    not waited for: a case inside a factorisation held the exit of ``study --jobs 2`` 57 s
    (docs/resources.md, "Ctrl-C on every long command"). The runner's own pool and
    ``ringsuite reproduce``'s, shared by its studies."""
    pool = process_pool(n_workers)
    try:
        yield pool
    except BaseException as exc:
        if not isinstance(exc, Exception):
            _kill_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


__all__ = ["owned_pool", "process_pool"]
