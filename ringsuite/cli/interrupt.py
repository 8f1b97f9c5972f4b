"""Ctrl-C that acts within a fraction of a second, even inside a long C call.

A factorisation or an eigen solve of the 3D solid can sit minutes in one call into
SuperLU, CHOLMOD or ARPACK; Python delivers a ``KeyboardInterrupt`` only when that call
returns. :func:`interruptible` runs the work in one daemon worker thread (always the
same one: the solid's LDLᵀ factorisation crashed when successive solves ran in fresh
threads) and has the main thread wait in short polls, so Ctrl-C raises in the main
thread at once (the libraries release the GIL while they compute); the CLI then prints
its one line and leaves with status 130 without waiting for the abandoned thread
(:data:`ABANDONED`, read by :func:`ringsuite.cli.main.main`). The work writes no files,
so nothing is left half-written.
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


_JOBS: queue.Queue = queue.Queue()
_WORKER: list[threading.Thread] = []


def _serve() -> None:
    """The one worker thread: every solve runs here, so libraries that keep per-thread
    state (a factorisation's thread pool) always see the same thread."""
    while True:
        fn, box, done = _JOBS.get()
        try:
            box["value"] = fn()
        except BaseException as exc:   # re-raised in the caller's thread
            box["error"] = exc
        finally:
            done.set()


def interruptible(fn: Callable[..., T], *args, **kwargs) -> T:
    """``fn(*args, **kwargs)``, computed in the worker thread; Ctrl-C acts at once."""
    if not _WORKER or not _WORKER[0].is_alive():
        _WORKER[:] = [threading.Thread(target=_serve, name="ringsuite-solve", daemon=True)]
        _WORKER[0].start()
    box: dict = {}
    done = threading.Event()
    _JOBS.put((lambda: fn(*args, **kwargs), box, done))
    try:
        while not done.wait(POLL_SECONDS):
            pass
    except KeyboardInterrupt:
        ABANDONED.append(_WORKER[0])
        raise
    if "error" in box:
        raise box["error"]
    return box["value"]
