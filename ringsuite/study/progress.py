"""A dependency-free progress bar on stderr: ``label [####....] 3/8 cases 00:12``.

On a terminal the bar redraws in place; otherwise (logs, pipes) it prints one
line per update, so CI logs stay readable.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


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
    """

    def __init__(self, total: int, label: str = "", stream: TextIO | None = None,
                 enabled: bool = True, width: int = 24) -> None:
        self.total = max(0, int(total))
        self.label = label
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
        minutes, seconds = divmod(int(elapsed), 60)
        bar = "#" * filled + "." * (self.width - filled)
        text = f"{self.label} [{bar}] {self.done}/{self.total} cases {minutes:02d}:{seconds:02d}"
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
