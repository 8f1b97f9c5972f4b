"""A dependency-free progress bar on stderr:
``label [####....] 3/8 cases 00:12 ETA 00:20``.

The one progress mechanism: the study runner's bar over cases, the bar of a long
case over its own steps (:func:`case_progress`), and one bar per phase of a run that
reports ``progress(phase, fraction)`` (:func:`phase_bars`: the sweep's integration,
truncation check and analysis), all with an estimate of the remaining time
(elapsed / done × remaining, once one item is done).

On a terminal the bar redraws in place; otherwise (logs, pipes) it prints one
line per update (a phase's percent bar at most one every :data:`LINE_SECONDS`), so CI
logs stay readable.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import TextIO

#: Set to ``1`` by the study runner while it runs without progress (``--quiet``): a long
#: case's own bar (:func:`case_progress`, possibly in a worker process) stays silent too.
QUIET_ENV = "RINGSUITE_QUIET"

#: Off a terminal, a phase's percent bar prints at most one line per this many seconds
#: (and its first and last line always).
LINE_SECONDS = 1.0

#: Inside :meth:`Progress.keep_alive`, a bar silent this long [s] draws its line again (the
#: time, and how long since the last item ended): a study of cases that each take minutes
#: said nothing between them.
ALIVE_SECONDS = 10.0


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
        self.last_item = self.last_draw = self.start
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._lock = threading.Lock()   # (the drawing thread and keep_alive's)

    def line(self, note: str = "") -> str:
        """The current status line (without newline)."""
        frac = self.done / self.total if self.total else 1.0
        filled = round(frac * self.width)
        elapsed = time.perf_counter() - self.start
        bar = "#" * filled + "." * (self.width - filled)
        count = (f"{self.done} %" if self.unit == "%" else
                 f"{self.done}/{self.total} {self.unit}")
        text = f"{self.label} [{bar}] {count} {_clock(elapsed)}"
        if 0 < self.done < self.total:
            text += f" ETA {_clock(elapsed / self.done * (self.total - self.done))}"
        return f"{text} {note}".rstrip()

    def update(self, n: int = 1, note: str = "") -> None:
        """Mark ``n`` more items done and redraw."""
        self.done = min(self.total, self.done + n)
        self.last_item = time.perf_counter()
        self._emit(note)

    def _emit(self, note: str) -> None:
        if not self.enabled:
            return
        with self._lock:
            if self._tty:
                self.stream.write("\r" + self.line(note) + "\x1b[K")
            else:
                self.stream.write(self.line(note) + "\n")
            self.stream.flush()
            self.last_draw = time.perf_counter()

    @contextlib.contextmanager
    def keep_alive(self, seconds: float | None = None) -> Iterator[None]:
        """While the block runs, draw the line again whenever nothing was drawn for
        ``seconds`` (default :data:`ALIVE_SECONDS`), noting how long the current items
        have run since the last one ended: ``3/8 cases 02:10 ETA 03:37 (still computing:
        00:40 since the last case)``. A daemon thread; nothing when disabled."""
        if not self.enabled:
            yield
            return
        interval = ALIVE_SECONDS if seconds is None else seconds
        stop = threading.Event()

        def beat() -> None:
            while not stop.wait(min(0.25, interval)):
                now = time.perf_counter()
                if now - self.last_draw >= interval and self.done < self.total:
                    since = "" if self.done == 0 else \
                        f": {_clock(now - self.last_item)} since the last {self.unit.rstrip('s')}"
                    self._emit(f"(still computing{since})")

        thread = threading.Thread(target=beat, name="progress-alive", daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def close(self, note: str = "") -> None:
        """Finish the bar (newline on a terminal)."""
        if self.enabled and self._tty:
            with self._lock:
                self.stream.write("\r" + self.line(note) + "\x1b[K\n")
                self.stream.flush()


def _clock(seconds: float) -> str:
    """``mm:ss`` (``h:mm:ss`` from an hour)."""
    minutes, secs = divmod(int(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes:02d}:{secs:02d}"


def _runner_quiet() -> bool:
    """True while the study runner runs without progress (:data:`QUIET_ENV`)."""
    return os.environ.get(QUIET_ENV, "") == "1"


def case_progress(total: int, label: str, unit: str) -> Progress:
    """The progress bar of a long case's own steps, on stderr; silent when the runner runs
    quietly (:data:`QUIET_ENV`)."""
    return Progress(total, label=label, unit=unit, enabled=not _runner_quiet())


class _PhaseBars:
    """``hook(phase, fraction)`` drawn as one percent bar per phase (see :func:`phase_bars`)."""

    def __init__(self, label: str, enabled: bool, stream: TextIO | None) -> None:
        self.label, self.enabled, self.stream = label, enabled, stream
        self.phase: str | None = None
        self.bar: Progress | None = None
        self.last_line = 0.0
        self.closed = False

    def __call__(self, phase: str, fraction: float) -> None:
        if self.closed:    # a computation abandoned to Ctrl-C draws no more
            return
        if phase != self.phase:
            self.close()
            self.phase = phase
            self.bar = Progress(100, label=f"{self.label}: {phase}", stream=self.stream,
                                enabled=self.enabled, unit="%")
            self.last_line = -float("inf")
        bar = self.bar
        done = min(100, max(bar.done, int(100 * fraction)))
        if done == bar.done and self.last_line > -float("inf"):
            return
        now = time.perf_counter()
        if (not bar._tty and 0 < done < 100 and self.last_line > -float("inf")
                and now - self.last_line < LINE_SECONDS):
            bar.done = done    # counted, drawn with the next line
            return
        self.last_line = now
        bar.update(done - bar.done)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        self.bar, self.phase = None, None

    def part(self, phase: str) -> Callable[[float], None]:
        """``fraction -> self(phase, fraction)``: the hook of a computation that reports
        a fraction only; the phase's line is drawn at once (its start)."""
        self(phase, 0.0)
        return lambda fraction: self(phase, fraction)


@contextlib.contextmanager
def phase_bars(label: str, quiet: bool | None = None, stream: TextIO | None = None
               ) -> Iterator[Callable[[str, float], None]]:
    """A progress hook ``hook(phase, fraction)`` that draws each phase as a bar on stderr,
    ``label: phase [#####...] 40 % 00:12 ETA 00:18``.

    A phase's first call (its start) prints its line at once, so a long single call (an
    eigen solve) is announced before it runs; the estimate of the remaining time is the
    phase's own (elapsed / fraction × the rest), shown once a percent is done. ``quiet``:
    draw nothing (None: quiet when the study runner runs quietly, :data:`QUIET_ENV`). The
    last bar is finished when the block exits, also on Ctrl-C.
    """
    bars = _PhaseBars(label, not (_runner_quiet() if quiet is None else quiet), stream)
    try:
        yield bars
    finally:
        bars.close()
        bars.closed = True
