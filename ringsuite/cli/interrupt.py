"""Ctrl-C that acts within a fraction of a second, even inside a long C call.

A factorisation or an eigen solve of the 3D solid can sit minutes in one call into
SuperLU, CHOLMOD or ARPACK; Python delivers a ``KeyboardInterrupt`` only when that call
returns. :func:`interruptible` runs the work in a daemon worker thread and has the main thread
wait in short polls, so Ctrl-C raises in the main thread at once (the libraries release
the GIL while they compute); the CLI then prints its one line and leaves with status 130
without waiting for the abandoned thread (:data:`ABANDONED`, read by
:func:`ringsuite.cli.main.main`). The work writes no files, so nothing is left
half-written.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")

#: Threads left computing after a Ctrl-C (the process must not wait for them at exit).
ABANDONED: list[threading.Thread] = []

#: How often the main thread wakes to see a Ctrl-C [s].
POLL_SECONDS = 0.1


class _Worker:
    """One daemon thread that computes every interruptible call of the process in turn.

    One thread, not one per call: rslab's LDLᵀ (the default install's factorisation of
    the solid) crashed the process -- a segmentation fault in its analysis -- on its third
    call from a third thread (measured: three ``solid_modes`` in three threads; the same
    calls in one long-lived thread, or in the main thread, run). A worker abandoned to a
    Ctrl-C is replaced by a new one.
    """

    def __init__(self) -> None:
        self.jobs: queue.Queue = queue.Queue()
        self.thread = threading.Thread(target=self._loop, name="ringsuite-work", daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        while True:
            fn, args, kwargs, box, done = self.jobs.get()
            try:
                box["value"] = fn(*args, **kwargs)
            except BaseException as exc:   # re-raised in the caller's thread
                box["error"] = exc
            finally:
                done.set()


_WORKER: list[_Worker] = []


def _worker() -> _Worker:
    if not _WORKER or _WORKER[0].thread in ABANDONED:
        _WORKER[:] = [_Worker()]
    return _WORKER[0]


def interruptible(fn: Callable[..., T], *args, **kwargs) -> T:
    """``fn(*args, **kwargs)``, computed in the worker thread; Ctrl-C acts at once."""
    box: dict = {}
    done = threading.Event()
    worker = _worker()
    worker.jobs.put((fn, args, kwargs, box, done))
    try:
        while not done.wait(POLL_SECONDS):
            pass
    except KeyboardInterrupt:
        ABANDONED.append(worker.thread)
        raise
    if "error" in box:
        raise box["error"]
    return box["value"]
