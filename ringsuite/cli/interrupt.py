"""Ctrl-C that acts within a fraction of a second, even inside a long C call.

A factorisation or an eigen solve of the 3D solid can sit minutes in one call into
SuperLU, CHOLMOD or ARPACK; Python delivers a ``KeyboardInterrupt`` only when that call
returns. :func:`interruptible` runs the work in a daemon thread and has the main thread
wait in short joins, so Ctrl-C raises in the main thread at once (the libraries release
the GIL while they compute); the CLI then prints its one line and leaves with status 130
without waiting for the abandoned thread (:data:`ABANDONED`, read by
:func:`ringsuite.cli.main.main`). The work writes no files, so nothing is left
half-written.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")

#: Threads left computing after a Ctrl-C (the process must not wait for them at exit).
ABANDONED: list[threading.Thread] = []

#: How often the main thread wakes to see a Ctrl-C [s].
POLL_SECONDS = 0.1


def interruptible(fn: Callable[..., T], *args, **kwargs) -> T:
    """``fn(*args, **kwargs)``, computed in a daemon thread; Ctrl-C acts at once."""
    box: dict = {}

    def work() -> None:
        try:
            box["value"] = fn(*args, **kwargs)
        except BaseException as exc:   # re-raised in the caller's thread
            box["error"] = exc

    thread = threading.Thread(target=work, name=f"ringsuite-{getattr(fn, '__name__', 'work')}",
                              daemon=True)
    thread.start()
    try:
        while thread.is_alive():
            thread.join(POLL_SECONDS)
    except KeyboardInterrupt:
        ABANDONED.append(thread)
        raise
    if "error" in box:
        raise box["error"]
    return box["value"]
