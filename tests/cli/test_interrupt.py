"""Ctrl-C within 2 s whatever the computation does (ringsuite/cli/interrupt.py).

Run as a program, the CLI computes in a forked child and waits in a blocking read, so a
call that holds the GIL (rslab's symbolic analysis: 2.4 s at 245,310 DOF;
docs/resources.md, "Ctrl-C under load") cannot hold the Ctrl-C. The GIL-holding call here
is the C library's ``sleep`` through ``ctypes.PyDLL``, which keeps the GIL: a hold of a
known length, the same on every machine.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import ringsuite.cli.interrupt as interrupt
import ringsuite.modal.factor as factor
from ringsuite.cli.main import main
from ringsuite.errors import RingsuiteError

TOOL = Path(__file__).resolve().parents[2] / "tools" / "ctrl_c_measure.py"

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the child-process way is Linux's")

HOLD = """
import ctypes, os, sys
from ringsuite.cli.interrupt import interruptible, run_in_child_processes
run_in_child_processes({child})
def hold(seconds):
    print("holding", os.getpid(), flush=True)
    ctypes.PyDLL(None).sleep(seconds)   # the C library's sleep, the GIL held
try:
    interruptible(hold, 30)
except KeyboardInterrupt:
    print("error: interrupted (Ctrl-C)", file=sys.stderr)
    sys.exit(130)
"""


def _holding(child: bool) -> tuple[subprocess.Popen, int]:
    """The HOLD script started, once its call holds the GIL: (process, the holder's pid)."""
    p = subprocess.Popen([sys.executable, "-c", HOLD.format(child=child)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    word, pid = p.stdout.readline().split()
    assert word == "holding"
    return p, int(pid)


def _hold_and_interrupt(child: bool) -> tuple[float, int, str]:
    """SIGINT 0.2 s into a 30 s call that holds the GIL: (seconds to exit, status, stderr)."""
    p, _ = _holding(child)
    try:
        time.sleep(0.2)
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=2.0)
        return time.perf_counter() - t0, p.returncode, err
    finally:
        p.kill()
        p.wait()


def test_ctrl_c_acts_within_two_seconds_while_the_computation_holds_the_gil():
    """Fails before the change (the worker thread: exit after the whole 30 s hold,
    measured 19.7 s of a 20 s one): the main thread cannot run its handler without the
    GIL."""
    seconds, status, err = _hold_and_interrupt(child=True)
    assert seconds < 2.0
    assert status == 130
    assert err == "error: interrupted (Ctrl-C)\n"


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"   # (a zombie has ended)
    except FileNotFoundError:
        return False


def test_the_child_dies_with_the_program():
    """The program killed (SIGKILL: no handler runs) takes its computation with it
    (``PR_SET_PDEATHSIG``), rather than leave it computing for minutes."""
    p, pid = _holding(child=True)
    assert pid != p.pid and _running(pid)
    p.kill()
    p.wait()
    deadline = time.perf_counter() + 2.0
    while _running(pid) and time.perf_counter() < deadline:
        time.sleep(0.02)
    assert not _running(pid)


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.3, 1.0])
def test_ctrl_c_inside_rslab_s_analysis_of_the_largest_rung_the_budget_admits(delay):
    """The paper section's rung 6 (245,310 DOF; 6.07 GB planned, admitted by the default
    budget on a machine with 20 GB available): rslab's analysis held the GIL 2.4-2.7 s
    (2.3 s wall on an idle machine), and a SIGINT into it waited in the worker thread for
    the rest of it, 1.05-4.94 s (docs/resources.md). Sent 0.3 or 1 s into the analysis, the
    child way ends within 1 s (measured 0.03-0.08 s), where the thread would wait the
    analysis' remaining 1.3-2 s. (At 2.5 and 3 s, as this test first had it, an idle
    machine's analysis had ended.) The solve (``tools/ctrl_c_measure.py``, through
    :func:`~ringsuite.cli.interrupt.interruptible` the child way) stops after the analysis,
    so that it peaks at 2.6 GB, not 6 GB. About 30 s."""
    p = subprocess.Popen([sys.executable, str(TOOL), "_interrupted", "child", "6"],
                         stderr=subprocess.PIPE, text=True,
                         env={**os.environ, "OPENBLAS_NUM_THREADS": "1",
                              "OMP_NUM_THREADS": "1"},
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        while "starts" not in (line := p.stderr.readline()):
            assert line, "the solve ended before its analysis"
        time.sleep(delay)
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=2.0)
        assert time.perf_counter() - t0 < 1.0
    finally:
        p.kill()
        p.wait()
    assert p.returncode == 130, err
    assert "error: interrupted (Ctrl-C)" in err and "analysis:" not in err  # (inside it)


@pytest.fixture
def in_child(monkeypatch):
    """The child-process way on, in a process that has run no native factorisation."""
    monkeypatch.setattr(interrupt, "_CHILD_PROCESSES", [True])
    monkeypatch.setattr(factor, "_CHOLMOD_PID", None)


def _report(x):
    print("to stdout")
    print("to stderr", file=sys.stderr)
    return os.getpid(), np.arange(5.0) * x


def test_the_child_computes_and_sends_back_the_result_and_its_output(in_child, capfd):
    pid, arr = interrupt.interruptible(_report, 2.0)
    assert pid != os.getpid()                       # computed elsewhere
    np.testing.assert_array_equal(arr, [0.0, 2.0, 4.0, 6.0, 8.0])
    out, err = capfd.readouterr()
    assert out == "to stdout\n" and err == "to stderr\n"


def _with_a_closure():
    scale = 3.0

    def evaluate(x):
        return scale * x
    return {"values": np.ones(3), "evaluate": evaluate}


def test_a_local_function_in_the_result_comes_back_as_an_error_to_call(in_child):
    """A beam model's ``evaluate`` is a closure (compare's pairs hold one), which pickle
    cannot send: the rest of the result comes back, the closure as a stand-in that says so."""
    back = interrupt.interruptible(_with_a_closure)
    np.testing.assert_array_equal(back["values"], np.ones(3))
    with pytest.raises(RingsuiteError, match="evaluate stayed in the computation's process"):
        back["evaluate"](1.0)


def _refuse():
    raise RingsuiteError("--max-memory 1GB is below the plan")


def _bug():
    return 1 / 0


def test_errors_of_the_child_are_raised_in_the_parent(in_child):
    with pytest.raises(RingsuiteError, match="--max-memory 1GB is below the plan"):
        interrupt.interruptible(_refuse)
    with pytest.raises(ZeroDivisionError) as info:
        interrupt.interruptible(_bug)
    assert isinstance(info.value.__cause__, interrupt.ChildTraceback)
    assert "in _bug" in str(info.value.__cause__)   # the child's own traceback


def _killed():
    os.kill(os.getpid(), signal.SIGKILL)            # as the kernel's OOM killer does


def test_a_child_killed_is_one_error_naming_the_signal(in_child):
    with pytest.raises(RingsuiteError, match=r"ended by signal SIGKILL \(out of memory"):
        interrupt.interruptible(_killed)


def test_after_a_native_factorisation_the_worker_thread_computes(in_child, monkeypatch):
    """A fork of a process that has run rslab or CHOLMOD hangs in its next
    factorisation (modal/factor.py): the call stays in this process."""
    monkeypatch.setattr(factor, "_CHOLMOD_PID", os.getpid())
    pid, _ = interrupt.interruptible(_report, 1.0)
    assert pid == os.getpid()


FEA = ["fea", "--rect", "3mm", "1mm", "--radius", "44.5mm", "--gap", "10mm", "--mesh",
       "fine", "--modes", "3", "--no-estimate", "--json", "--quiet"]


def test_the_program_solves_in_a_child_and_prints_the_same_result(capsys):
    """``python -m ringsuite fea ...``: the solve (rslab's LDLt, 3 075 DOF) ran in a child,
    so the program's own process never ran rslab; the frequencies are the in-process
    (worker-thread) solve's, bit for bit."""
    code = ("import sys, ringsuite.cli.main as m, ringsuite.modal.factor as f\n"
            f"sys.argv = ['ringsuite', *{FEA!r}]\n"
            "rc = m.main()\n"
            "print(rc, f.native_factorization_ran(), file=sys.stderr)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stderr.split() == ["0", "False"]
    child = json.loads(done.stdout)
    assert main(FEA) == 0
    here = json.loads(capsys.readouterr().out)
    assert child["results"]["extras"]["solver"]["factorization"] == "ldlt"
    assert [m["frequency_hz"] for m in child["results"]["modes"]] == \
        [m["frequency_hz"] for m in here["results"]["modes"]]
