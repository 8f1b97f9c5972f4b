"""Numbers quoted in docs/resources.md, "Ctrl-C under load": the GIL held in a solid solve
and how long a Ctrl-C waits for it, the worker thread against the child process.

    OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 python tools/ctrl_c_measure.py holds 6
    OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 python tools/ctrl_c_measure.py ctrl-c 6 3.0

``holds LEVEL``: the paper section's rung LEVEL solved in a worker thread while the main
thread sleeps 10 ms at a time and records each wake more than 50 ms late (the GIL held
that long) with the worker's stack; the solve stops after its DOF-level rslab analysis
(no numeric factorisation: rung 6, 245,310 DOF, peaks at 2.6 GB instead of 6 GB), and
the analysis's wall and CPU time are printed. ``ctrl-c LEVEL DELAY``: the same solve
through :func:`ringsuite.cli.interrupt.interruptible`, the worker thread and the child
process in turn, a SIGINT sent DELAY s after the analysis starts; prints the seconds to
the exit. Each run is a fresh process (a fork after rslab has run hangs).
``command ARGS...``: the same monitor over ``ringsuite ARGS`` in this process.
``pairs N ARGS...``: ``ringsuite ARGS`` N times each way, alternating, the CPU and the peak
resident size of each run (the cost of the child process).

    python tools/ctrl_c_measure.py command section paper_table3 --rtol 1e-9 --quiet
    python tools/ctrl_c_measure.py pairs 5 fea --section paper_table3 --radius 44.5mm \
        --gap 12mm --mesh fine --no-estimate --quiet
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
import traceback

import ringsuite.cli.interrupt as interrupt
import ringsuite.modal.factor as factor
from ringsuite.resources.memory import MemoryBudget
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid.mesh import mesh_level
from ringsuite.solid.modes import solid_modes

RING = Ring.from_section(library_section("paper_table3"), 44.5e-3, 12e-3)


def _stop_after_the_analysis(say) -> None:
    """rslab's DOF-level analysis timed, then the solve stopped (a RuntimeError)."""
    calls = []

    def analysis(rslab, A):
        calls.append(A.shape[0])
        big = len(calls) == 2   # (the first: the node graph's, before the assembly)
        if big:
            say(f"analysis of {A.shape[0]:,} DOF starts")
        t, c = time.perf_counter(), time.process_time()
        sym = rslab.analyze(A, path="ldlt", ordering="metis", threads=factor._threads())
        if big:
            say(f"analysis: wall {time.perf_counter() - t:.2f} s, CPU "
                f"{time.process_time() - c:.2f} s, {sym.factor_nnz / 1e6:.1f}M factor entries")
            raise RuntimeError("stopped after the analysis")
        return sym
    factor._ldlt_analysis = analysis


def _solve(level: int) -> None:
    try:
        solid_modes(RING, "free-free", 8, mesh=mesh_level(level),
                    memory=MemoryBudget(float("inf")))
    except Exception as exc:   # (the stop, reported by the factorisation as an error)
        if "stopped after the analysis" not in str(exc):
            raise


def _watch(target) -> None:
    """Run ``target`` in a thread; print the 8 longest GIL holds the main thread saw
    (each wake more than 50 ms late) with the other threads' stacks."""
    worker = threading.Thread(target=target, daemon=True)
    t0 = time.perf_counter()
    worker.start()
    late = []
    while worker.is_alive():
        t = time.perf_counter()
        time.sleep(0.01)
        d = time.perf_counter() - t - 0.01
        if d > 0.05:
            stacks = [" < ".join(f"{f.name}:{f.lineno}"
                                 for f in reversed(traceback.extract_stack(frame)[-4:]))
                      for ident, frame in sys._current_frames().items()
                      if ident != threading.main_thread().ident]
            late.append((d, time.perf_counter() - t0, " | ".join(stacks)))
    print(f"{time.perf_counter() - t0:.1f} s; longest GIL holds:")
    for d, at, where in sorted(late, reverse=True)[:8]:
        print(f"  {d:.3f} s (woken at {at:.2f} s): {where}")


def holds(level: int) -> None:
    _stop_after_the_analysis(print)
    _watch(lambda: _solve(level))


def command(argv: list[str]) -> None:
    """The GIL holds of ``ringsuite ARGV`` (in-process, the worker-thread way)."""
    from ringsuite.cli.main import main

    _watch(lambda: main(argv))


def pairs(n: int, argv: list[str]) -> None:
    """``ringsuite ARGV`` run ``n`` times each way, alternating: the program (the child
    way) and ``main(ARGV)`` in a process of its own (the worker thread); per run the
    user and system CPU [s] of the process and its children, and the largest peak
    resident size among them [MB] (``wait4``)."""
    ways = {"child": [sys.executable, "-m", "ringsuite", *argv],
            "thread": [sys.executable, "-c", "import sys; from ringsuite.cli.main import "
                       f"main; sys.exit(main({argv!r}))"]}
    for _ in range(n):
        for way, cmd in ways.items():
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
            _, status, use = os.wait4(p.pid, 0)
            p.returncode = os.waitstatus_to_exitcode(status)
            print(f"{way:6s} status {p.returncode} user {use.ru_utime:.2f} sys "
                  f"{use.ru_stime:.2f} user+sys {use.ru_utime + use.ru_stime:.2f} "
                  f"peak {use.ru_maxrss / 1024:.0f} MB", flush=True)


def _interrupted(way: str, level: int) -> None:
    """(the measured process) the solve through interruptible, the way given."""
    _stop_after_the_analysis(lambda msg: print(msg, file=sys.stderr, flush=True))
    interrupt.run_in_child_processes(way == "child")
    try:
        interrupt.interruptible(_solve, level)
    except KeyboardInterrupt:
        print("error: interrupted (Ctrl-C)", file=sys.stderr, flush=True)
        os._exit(130)


def ctrl_c(level: int, delay: float) -> None:
    for way in ("thread", "child"):
        p = subprocess.Popen([sys.executable, __file__, "_interrupted", way, str(level)],
                             stderr=subprocess.PIPE, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        while "starts" not in (line := p.stderr.readline()):
            if not line:
                raise SystemExit("the solve ended before its analysis")
        time.sleep(delay)
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        p.communicate(timeout=300)
        print(f"{way:6s} rung {level}: SIGINT {delay:g} s into the analysis, status "
              f"{p.returncode} after {time.perf_counter() - t0:.2f} s")


if __name__ == "__main__":
    what, *rest = sys.argv[1:] or ["holds", "4"]
    if what == "holds":
        holds(int(rest[0]))
    elif what == "ctrl-c":
        ctrl_c(int(rest[0]), float(rest[1]))
    elif what == "command":
        command(rest)
    elif what == "pairs":
        pairs(int(rest[0]), rest[1:])
    else:
        _interrupted(rest[0], int(rest[1]))
