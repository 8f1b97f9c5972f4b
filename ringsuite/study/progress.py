"""A dependency-free progress bar on stderr:
``label [####....] 3/8 cases 00:12 ETA 00:20``.

The one progress mechanism: the study runner's bar over cases, and the bar of a long
case over its own steps (:func:`case_progress`), both with an estimate of the remaining
time (elapsed / done × remaining, once one item is done).

On a terminal the bar redraws in place; otherwise (logs, pipes) it prints one
line per update, so CI logs stay readable.
"""

from __future__ import annotations

import os
import sys
import time
from typing import TextIO

#: Set to ``1`` by the study runner while it runs without progress (``--quiet``): a long
#: case's own bar (:func:`case_progress`, possibly in a worker process) stays silent too.
QUIET_ENV = "RINGSUITE_QUIET"


class Progress:
    """Count finished items of a known total and show it with elapsed time.

    Parameters
    ----------
    total : int
        Number of items.
    label : str
        Prefix (e.g. the study name).
    stream : TextIO or None
        Where to write (default ``sys.stderr``).
    enabled : bool
        Write nothing when False.
    width : int
        Bar width in characters.
    unit : str
        What is counted (``cases``, ``splits``, ``rungs`` ...).
    """

    def __init__(self, total: int, label: str = "", stream: TextIO | None = None,
                 enabled: bool = True, width: int = 24, unit: str = "cases") -> None:
        self.total = max(0, int(total))
        self.label = label
        self.unit = unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.done = 0
        self.start = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, note: str = "") -> str:
        """The current status line (without newline)."""
        frac = self.done / self.total if self.total else 1.0
        filled = round(frac * self.width)
        elapsed = time.perf_counter() - self.start
        bar = "#" * filled + "." * (self.width - filled)
        text = (f"{self.label} [{bar}] {self.done}/{self.total} {self.unit} "
                f"{_clock(elapsed)}")
        if 0 < self.done < self.total:
            text += f" ETA {_clock(elapsed / self.done * (self.total - self.done))}"
        return f"{text} {note}".rstrip()

    def update(self, n: int = 1, note: str = "") -> None:
        """Mark ``n`` more items done and redraw."""
        self.done = min(self.total, self.done + n)
        self._emit(note)

    def _emit(self, note: str) -> None:
        if not self.enabled:
            return
        if self._tty:
            self.stream.write("\r" + self.line(note) + "\x1b[K")
        else:
            self.stream.write(self.line(note) + "\n")
        self.stream.flush()

    def close(self, note: str = "") -> None:
        """Finish the bar (newline on a terminal)."""
        if self.enabled and self._tty:
            self.stream.write("\r" + self.line(note) + "\x1b[K\n")
            self.stream.flush()


def _clock(seconds: float) -> str:
    """``mm:ss`` (``h:mm:ss`` from an hour)."""
    minutes, secs = divmod(int(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes:02d}:{secs:02d}"


def case_progress(total: int, label: str, unit: str) -> Progress:
    """The progress bar of a long case's own steps, on stderr; silent when the runner runs
    quietly (:data:`QUIET_ENV`)."""
    return Progress(total, label=label, unit=unit,
                    enabled=os.environ.get(QUIET_ENV, "") != "1")
