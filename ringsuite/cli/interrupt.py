"""Ctrl-C that acts within a fraction of a second, even inside a long C call.

A factorisation or an eigen solve of the 3D solid can sit minutes in one call into
SuperLU, CHOLMOD, rslab or ARPACK; Python delivers a ``KeyboardInterrupt`` only when that
call returns, and only to the main thread, which needs the GIL to run its handler.
:func:`interruptible` computes elsewhere and has the main thread wait, so Ctrl-C raises
in the main thread at once; the CLI then prints its one line and leaves with status 130.
Two ways, chosen per call:

- **A child process** (:func:`_in_child`), where the command line owns the process
  (:func:`run_in_child_processes`, set by :func:`ringsuite.cli.main.main` when run as a
  program) on Linux, and no CHOLMOD or rslab factorisation has run in this process yet
  (a fork of a process that ran one hangs in its next: :mod:`ringsuite.modal.factor`).
  The process forks; the child computes with the parent's memory (copy on write: nothing
  is copied in) and sends the result back pickled through a pipe; the parent waits in a
  blocking read, which a SIGINT interrupts whatever the child does, kills the child
  (SIGKILL) and re-raises. A call that holds the GIL in the child (rslab's symbolic
  analysis: 2.4 s at 245,310 DOF, the largest rung the default budget admitted on the
  2-core machine; docs/resources.md, "Ctrl-C under load") holds the child's GIL, not
  the parent's. The child dies with the parent (``PR_SET_PDEATHSIG``); a function local
  to the computation in the result comes back as :class:`Unavailable`.
- **A worker thread** (:func:`_in_worker`) elsewhere (the library's tests call
  :func:`ringsuite.cli.main.main` in their own process; other systems): the libraries
  release the GIL while they compute, so the main thread's 0.1 s polls see the Ctrl-C;
  a call that holds the GIL delays it by its length. The abandoned thread is left
  computing (:data:`ABANDONED`, read by :func:`ringsuite.cli.main.main`).

Both ways hand over a stream of results as well as one (:func:`interruptible_stream`):
the child sends each item as a frame (its length, then its pickle) as soon as it is made,
so the study runner's serial loop records, shows and checkpoints each case while the next
one computes in the same child (one fork for the whole loop: a fork per case would cost
more than a small case). The work writes no files (the runner, in the parent, writes its
checkpoints and store atomically), so nothing is left half-written.
"""

from __future__ import annotations

import gc
import io
import os
import pickle
import queue
import signal
import struct
import sys
import threading
import traceback
import types
from collections.abc import Callable, Iterator
from typing import TypeVar

from ringsuite.errors import RingsuiteError

T = TypeVar("T")

#: Threads left computing after a Ctrl-C (the process must not wait for them at exit).
ABANDONED: list[threading.Thread] = []

#: How often the main thread wakes to see a Ctrl-C [s] (the worker-thread way).
POLL_SECONDS = 0.1

#: Whether :func:`interruptible` may compute in a child process (:func:`run_in_child_processes`).
_CHILD_PROCESSES = [False]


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
            self.jobs.get()()


_WORKER: list[_Worker] = []


def _worker() -> _Worker:
    if not _WORKER or _WORKER[0].thread in ABANDONED:
        _WORKER[:] = [_Worker()]
    return _WORKER[0]


def _in_worker(gen: Callable[..., Iterator[T]], args: tuple, kwargs: dict) -> Iterator[T]:
    """The items of ``gen(*args, **kwargs)`` computed in the worker thread, the main
    thread polling for each; the worker stops after its item when the caller stops."""
    items: queue.Queue = queue.Queue()
    stop = threading.Event()

    def job() -> None:
        try:
            for item in gen(*args, **kwargs):
                items.put(("value", item))
                if stop.is_set():
                    return
            items.put(("end",))
        except BaseException as exc:   # re-raised in the caller's thread
            items.put(("error", exc))

    worker = _worker()
    worker.jobs.put(job)
    try:
        while (sent := _next_item(items, worker))[0] == "value":
            yield sent[1]
    finally:
        stop.set()
    if sent[0] == "error":
        raise sent[1]


def _next_item(items: queue.Queue, worker: _Worker) -> tuple:
    """The worker's next ``("value", item)``, ``("error", exception)`` or ``("end",)``,
    waited for in :data:`POLL_SECONDS` polls; a Ctrl-C meanwhile abandons the worker."""
    try:
        while True:
            try:
                return items.get(timeout=POLL_SECONDS)
            except queue.Empty:
                continue
    except KeyboardInterrupt:
        ABANDONED.append(worker.thread)
        raise


def run_in_child_processes(enabled: bool = True) -> None:
    """Let :func:`interruptible` compute in child processes: for a process the command
    line owns (it exits when the command ends), not for one that calls the CLI as a
    library (a test's process: its monkeypatches and captured streams stay there)."""
    _CHILD_PROCESSES[0] = bool(enabled)


def _child_process_wanted() -> bool:
    """A child process for the next call (the module docstring's conditions)."""
    if not (_CHILD_PROCESSES[0] and sys.platform.startswith("linux") and hasattr(os, "fork")):
        return False
    from ringsuite.modal.factor import native_factorization_ran

    return not native_factorization_ran()


class ChildTraceback(Exception):
    """The traceback of an unexpected error in the child process (the cause of the error
    re-raised in the parent)."""


def _die_with_parent(parent: int) -> None:
    """SIGKILL this (child) process when its parent ends (Linux ``prctl``)."""
    import ctypes

    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:   # the parent ended before the prctl
        os._exit(1)


class Unavailable:
    """Stands, in the parent, for a function local to the computation (a closure: a beam
    discretisation's ``evaluate``), which pickle cannot send; calling it is an error."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __call__(self, *args, **kwargs):
        raise RingsuiteError(f"{self.name} stayed in the computation's process (a local "
                             "function cannot be sent back)")


class _Pickler(pickle.Pickler):
    """Pickles a result, a function local to the computation as :class:`Unavailable`."""

    def reducer_override(self, obj):
        if isinstance(obj, types.FunctionType) and "<" in obj.__qualname__:
            return Unavailable, (obj.__qualname__,)
        return NotImplemented


def _dumps(sent: tuple) -> bytes:
    buffer = io.BytesIO()
    _Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(sent)
    return buffer.getvalue()


def _frame(sent: tuple) -> bytes:
    """``sent`` pickled, length first (8 bytes, little-endian): one item of the stream,
    ``("value", item)``, ``("error", exception, traceback)`` or ``("end",)``."""
    try:
        payload = _dumps(sent)
        if sent[0] == "error":
            pickle.loads(payload)   # (not every exception class unpickles)
    except Exception as exc:
        kind = RingsuiteError if sent[0] == "error" and isinstance(sent[1], RingsuiteError) \
            else RuntimeError
        what = sent[1] if sent[0] == "error" else f"its result could not be sent back ({exc})"
        payload = pickle.dumps(("error", kind(str(what)), sent[2] if sent[0] == "error" else ""))
    return struct.pack("<Q", len(payload)) + payload


def _send_all(gen: Callable, args: tuple, kwargs: dict, pipe) -> None:
    """Compute ``gen``'s items and write each as a frame as soon as it is made."""
    try:
        for item in gen(*args, **kwargs):
            pipe.write(_frame(("value", item)))
            pipe.flush()
        sent: tuple = ("end",)
    except BaseException as exc:   # re-raised in the parent
        sent = ("error", exc,
                "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))
    pipe.write(_frame(sent))


def _child(gen: Callable, args: tuple, kwargs: dict, parent: int, write_fd: int) -> None:
    """The child's whole life: compute, send, flush, ``_exit`` (never returns)."""
    status = 1
    try:
        _die_with_parent(parent)
        signal.signal(signal.SIGINT, signal.SIG_DFL)   # a terminal's Ctrl-C ends it too
        with os.fdopen(write_fd, "wb") as pipe:
            _send_all(gen, args, kwargs, pipe)
        sys.stdout.flush()
        sys.stderr.flush()
        status = 0
    finally:
        os._exit(status)


def _died(status: int) -> BaseException:
    """The error of a child that ended without a result (its ``waitpid`` status)."""
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        if sig == signal.SIGINT:
            return KeyboardInterrupt()
        why = " (out of memory? a lower --max-memory refuses a solve before it)" \
            if sig == signal.SIGKILL else ""
        return RingsuiteError(f"the computation's process was ended by signal "
                              f"{signal.Signals(sig).name}{why}")
    return RingsuiteError(f"the computation's process exited with status "
                          f"{os.waitstatus_to_exitcode(status)} without a result")


def _read_frame(pipe) -> tuple | None:
    """The next item the child sent, None at the end of the pipe (the child died)."""
    head = pipe.read(8)
    if len(head) < 8:
        return None
    return pickle.loads(pipe.read(struct.unpack("<Q", head)[0]))


def _in_child(gen: Callable[..., Iterator[T]], args: tuple, kwargs: dict) -> Iterator[T]:
    """The items of ``gen(*args, **kwargs)`` computed in a forked child, the main thread in
    a blocking read of each (a Ctrl-C there kills the child and is re-raised; so does the
    caller's stopping early)."""
    sys.stdout.flush()   # (else both processes would write what is buffered)
    sys.stderr.flush()
    parent = os.getpid()
    read_fd, write_fd = os.pipe()
    gc.freeze()   # the child's collector leaves the parent's objects (and pages) alone
    pid = os.fork()
    if pid == 0:
        os.close(read_fd)
        _child(gen, args, kwargs, parent, write_fd)
    gc.unfreeze()
    os.close(write_fd)
    reaped = False
    try:
        with os.fdopen(read_fd, "rb") as pipe:
            while (sent := _read_frame(pipe)) is not None and sent[0] == "value":
                yield sent[1]
        status = os.waitpid(pid, 0)[1]
        reaped = True
    finally:   # Ctrl-C, the caller stopping early, any error here: the child goes too
        if not reaped:
            _kill(pid)
    if sent is None:
        raise _died(status)
    if sent[0] == "error":
        exc = sent[1]
        if not isinstance(exc, RingsuiteError) and sent[2]:
            raise exc from ChildTraceback("in the computation's process:\n" + sent[2])
        raise exc


def _kill(pid: int) -> None:
    """SIGKILL the child ``pid`` and reap it."""
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass


def interruptible_stream(gen: Callable[..., Iterator[T]], *args, **kwargs) -> Iterator[T]:
    """The items of the generator ``gen(*args, **kwargs)``, each handed over as soon as it
    is made, computed in a child process or the worker thread (the module docstring);
    Ctrl-C acts at once, between items or inside one. Stopping early (``close()``, or
    leaving a ``for`` loop over it) ends the computation: the child is killed, the worker
    stops after its item. The study runner's serial loop reads its cases this way
    (:func:`ringsuite.study.runner.run_study`'s ``stream``)."""
    if _child_process_wanted():
        return _in_child(gen, args, kwargs)
    return _in_worker(gen, args, kwargs)


def _one(fn: Callable[..., T], args: tuple, kwargs: dict) -> Iterator[T]:
    yield fn(*args, **kwargs)


def interruptible(fn: Callable[..., T], *args, **kwargs) -> T:
    """``fn(*args, **kwargs)``, computed in a child process or the worker thread (the
    module docstring); Ctrl-C acts at once. The one-item case of
    :func:`interruptible_stream`, read to its end (the child's output flushed)."""
    (value,) = interruptible_stream(_one, fn, args, kwargs)
    return value
