"""Ctrl-C within 2 s whatever the computation does (ringsuite/cli/interrupt.py).

Run as a program, the CLI computes in a forked child and waits in a blocking read, so a
call that holds the GIL (rslab's symbolic analysis: 2.4 s at 245,310 DOF;
docs/resources.md, "Ctrl-C under load") cannot hold the Ctrl-C. The GIL-holding call here
is the C library's ``sleep`` through ``ctypes.PyDLL``, which keeps the GIL: a hold of a
known length, the same on every machine. ``ringsuite study`` (its serial loop in one child,
its pool's workers killed) is interrupted inside a case of ``tests/cli/holding_kind.py``,
which holds so with SIGINT blocked.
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


def _counting(n):
    for i in range(n):
        yield os.getpid(), i


def test_a_stream_hands_over_each_item_from_the_child(in_child):
    """:func:`interruptible_stream` (the study's serial loop): the items arrive in order,
    computed in one child; stopping early kills it."""
    items = interrupt.interruptible_stream(_counting, 4)
    got = list(items)
    assert [i for _, i in got] == [0, 1, 2, 3]
    assert len({pid for pid, _ in got}) == 1 and got[0][0] != os.getpid()
    items = interrupt.interruptible_stream(_counting, 10 ** 9)
    pid, first = next(items)
    items.close()
    assert first == 0 and not _running(pid)


def test_a_stream_in_the_worker_thread_stops_when_the_caller_does():
    items = interrupt.interruptible_stream(_counting, 10 ** 9)
    assert [i for _, i in (next(items), next(items))] == [0, 1]
    items.close()
    with pytest.raises(ZeroDivisionError):
        list(interrupt.interruptible_stream(map, lambda x: 1 / x, [1, 0]))


#: ``ringsuite ARGS`` run as a program (the child way), the test's holding case kind known.
STUDY_PROGRAM = """
import sys
import tests.cli.holding_kind
from ringsuite.cli.main import main
sys.argv = ["ringsuite", *sys.argv[1:]]
sys.exit(main())
"""

REPO = Path(__file__).resolve().parents[2]


def _session(sid: int) -> list[int]:
    """The live processes of session ``sid`` (the study, its child, pool, fork server)."""
    alive = []
    for d in Path("/proc").iterdir():
        try:
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if d.name.isdigit() and int(fields[3]) == sid and fields[0] != "Z":
            alive.append(int(d.name))
    return alive


def _holding_study(tmp_path, jobs: int, holders: int, executor: str = "process"):
    """``ringsuite study`` of the holding kind, started in a session of its own, once
    ``holders`` of its cases hold the GIL: (process, out folder, stderr file, study)."""
    from tests.cli.holding_kind import HOLD_ENV, STUDY

    study = tmp_path / "hold.toml"
    study.write_text(STUDY)
    out, err = tmp_path / "out", tmp_path / "err.txt"
    with open(err, "w") as f:
        p = subprocess.Popen(
            [sys.executable, "-c", STUDY_PROGRAM, "study", str(study), "--out", str(out),
             "--jobs", str(jobs), "--checkpoint-seconds", "0", "--quiet",
             "--executor", executor],
            stdout=subprocess.DEVNULL, stderr=f, cwd=REPO, start_new_session=True,
            env={**os.environ, HOLD_ENV: "30"},
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.perf_counter() + 120
    while err.read_text().count("holding") < holders:
        assert p.poll() is None, err.read_text()
        assert time.perf_counter() < deadline, "no case started holding"
        time.sleep(0.02)
    return p, out, err, study


def _interrupt_study(tmp_path, jobs: int, holders: int, to_group: bool,
                     executor: str = "process"):
    """SIGINT (to the group, as a terminal sends it, or to the study's process alone) 0.2 s
    after ``holders`` cases hold: the study exits within 2 s with status 130, one line
    on stderr, no process of its session left, and the fast first case kept; a re-run
    resumes it and computes the rest."""
    from ringsuite.study.runner import checkpoint_parts, run_study
    from ringsuite.study.store import open_study

    p, out, err, study = _holding_study(tmp_path, jobs, holders, executor)
    try:
        time.sleep(0.2)
        said = len(err.read_text())     # (what the command says from the signal on)
        t0 = time.perf_counter()
        (os.killpg if to_group else os.kill)(p.pid, signal.SIGINT)
        p.wait(timeout=2.0)
        seconds = time.perf_counter() - t0
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    lines = err.read_text()[said:].splitlines()
    kept = {cid for part in checkpoint_parts(out, "hold") for cid in open_study(part).cases}
    assert seconds < 2.0 and p.returncode == 130, lines
    assert lines == [f"interrupted: the finished cases are kept in {out / 'hold.partial'}; "
                     "run the same command again to compute only the rest" if kept else
                     "interrupted: no finished case was kept; run the same command again"]
    deadline = time.perf_counter() + 2.0
    while _session(p.pid) and time.perf_counter() < deadline:   # (the fork server's
        time.sleep(0.05)                                          #  exit takes a moment)
    assert _session(p.pid) == []
    assert "sweep-004" not in kept and (executor == "dask" or "sweep-001" in kept)
    assert sorted(os.listdir(out)) == (["hold.partial"] if kept else [])   # (dask: its
    #                                   scheduler may have queued case 1 behind a holder)
    s = run_study(study, out, jobs=1, progress=False)
    assert set(s.resumed) == kept and len(s.computed) == 4 - len(kept)


def _ctrl_c_into_the_hold(mark: Path) -> list:
    """A thread that sends SIGINT to this process 0.2 s after ``mark`` appears (a holding
    case started); the list it appends True to when it has."""
    sent: list = []

    def ctrl_c() -> None:
        deadline = time.perf_counter() + 60
        while not mark.exists() and time.perf_counter() < deadline:
            time.sleep(0.01)
        time.sleep(0.2)
        sent.append(True)
        os.kill(os.getpid(), signal.SIGINT)

    import threading

    threading.Thread(target=ctrl_c, daemon=True).start()
    return sent


def test_ctrl_c_of_reproduce_names_the_study_it_was_in(in_child, tmp_path, monkeypatch,
                                                       capsys):
    """``reproduce`` interrupted in its second study: the first study's store is complete,
    the second's finished case kept; exit 130 with the one line naming what was kept
    (main: its case ran in the main thread, 30 s, and said only ``error: interrupted``)."""
    from tests.cli.holding_kind import HOLD_ENV, MARK_ENV, STUDY

    (tmp_path / "first.toml").write_text(STUDY.replace('"hold"', '"first"').replace(
        '"1m", "2m", "3m", "4m"', '"0.5m"'))   # (none held, none shared with hold.toml)
    (tmp_path / "hold.toml").write_text(STUDY)
    (tmp_path / "paper.toml").write_text(
        '[reproduce]\nstudies = ["first.toml", "hold.toml"]\n')
    out, mark = tmp_path / "out", tmp_path / "holding"
    monkeypatch.setenv(HOLD_ENV, "30")
    monkeypatch.setenv(MARK_ENV, str(mark))
    sent = _ctrl_c_into_the_hold(mark)
    status = main(["reproduce", "--paper", str(tmp_path / "paper.toml"), "--out", str(out),
                   "--jobs", "1", "--quiet"])
    _assert_interrupted_in_the_hold(status, sent, mark, out, capsys)
    assert sorted(os.listdir(out)) == ["first.h5", "hold.partial"]


def _assert_interrupted_in_the_hold(status, sent, mark, out, capsys) -> None:
    """Exit 130 within 2.2 s of the hold's start (a hold in this process would also hold
    the signalling thread), and the one line saying where the finished cases are kept."""
    seconds = time.time() - mark.stat().st_mtime
    assert status == 130 and sent and seconds < 2.2
    err = [ln for ln in capsys.readouterr().err.splitlines()
           if not ln.startswith(("warning", "holding"))]
    assert err == [f"interrupted: the finished cases are kept in {out / 'hold.partial'}; "
                   "run the same command again to compute only the rest"]


def test_ctrl_c_of_a_serial_study_acts_within_two_seconds_inside_a_case(in_child, tmp_path,
                                                                       monkeypatch, capsys):
    """``study --jobs 1`` ran its cases in its main thread, where a SIGINT waits for the C
    call in progress (here 30 s; measured on the finer solid: docs/resources.md, "Ctrl-C
    on every long command"): its cases now come from one child process
    (:func:`interruptible_stream`), killed at once. The SIGINT sent to this process 0.2 s
    into the hold of case 2; case 1 kept, the child gone, a re-run resumes."""
    from ringsuite.study.runner import checkpoint_parts, run_study
    from ringsuite.study.store import open_study
    from tests.cli.holding_kind import HOLD_ENV, MARK_ENV, STUDY

    study, out, mark = tmp_path / "hold.toml", tmp_path / "out", tmp_path / "holding"
    study.write_text(STUDY)
    monkeypatch.setenv(HOLD_ENV, "30")
    monkeypatch.setenv(MARK_ENV, str(mark))
    sent = _ctrl_c_into_the_hold(mark)
    status = main(["study", str(study), "--out", str(out), "--jobs", "1", "--quiet",
                   "--checkpoint-seconds", "3600"])
    _assert_interrupted_in_the_hold(status, sent, mark, out, capsys)
    holder = int(mark.read_text().split()[0])
    assert holder != os.getpid() and not _running(holder)
    kept = {cid for part in checkpoint_parts(out, "hold") for cid in open_study(part).cases}
    assert kept == {"sweep-001"} and sorted(os.listdir(out)) == ["hold.partial"]
    monkeypatch.delenv(HOLD_ENV)
    s = run_study(study, out, jobs=1, progress=False)
    assert s.resumed == ("sweep-001",) and len(s.computed) == 3


@pytest.mark.slow
@pytest.mark.parametrize(("jobs", "to_group"), [(1, True), (1, False), (2, True), (2, False)])
def test_ctrl_c_of_a_study_program_acts_within_two_seconds(tmp_path, jobs, to_group):
    """``ringsuite study`` run as a program, SIGINT to its process group (a terminal's
    Ctrl-C) or to it alone. The process pool (``--jobs 2``): its shutdown waited for the
    running cases (57 s measured with the fine solid); now
    :func:`~ringsuite.study.runner.owned_pool` kills its workers, which ignore the
    terminal's SIGINT themselves. 3-5 s each at load 10."""
    _interrupt_study(tmp_path, jobs=jobs, holders=jobs, to_group=to_group)


def _untimed(doc):
    if isinstance(doc, dict):
        return {k: _untimed(v) for k, v in doc.items() if "timings" not in k}
    return [_untimed(v) for v in doc] if isinstance(doc, list) else doc


BORE_RING = ["--section", "paper_table3", "--radius", "45.1mm", "--radius-is", "outer",
             "--gap", "12mm"]


@pytest.mark.parametrize("argv", [
    ["modes", *BORE_RING, "--in-bore", "89mm", "--modes", "2", "--nodes", "24"],
    ["bore", *BORE_RING, "--bore", "89mm", "--conformability", "2"]])
def test_the_installed_ring_is_solved_in_the_child_with_the_same_result(in_child, capsys,
                                                                       argv, tmp_path,
                                                                       monkeypatch):
    """``modes --in-bore`` and ``bore`` solved in their main thread (a Ctrl-C waited for
    the contact and dense solves); now through :func:`interruptible`: the installed state
    is solved in the child, and its results, sent back pickled, print the JSON of the
    in-process solve."""
    from ringsuite.bore.install import Installation

    solve, where = Installation.solve, tmp_path / "pids"

    def spied(self, *args, **kwargs):
        with open(where, "a") as f:
            f.write(f"{os.getpid()}\n")
        return solve(self, *args, **kwargs)

    monkeypatch.setattr(Installation, "solve", spied)
    assert main([*argv, "--json", "--quiet"]) == 0
    child = json.loads(capsys.readouterr().out)
    assert str(os.getpid()) not in where.read_text().split()
    interrupt._CHILD_PROCESSES[0] = False
    assert main([*argv, "--json", "--quiet"]) == 0
    assert _untimed(json.loads(capsys.readouterr().out)) == _untimed(child)



@pytest.mark.slow
@pytest.mark.parametrize("to_group", [True, False])
def test_ctrl_c_of_a_dask_study_acts_within_two_seconds(tmp_path, to_group):
    """``--executor dask``: the LocalCluster's graceful close waited 4.8 s for its running
    tasks (measured with the fine solid), and a close that timed out was retried at exit
    for 10 s; now its worker processes are killed and the close is not retried
    (``executors._drop_local_cluster``). About 5 s each (the cluster's start)."""
    pytest.importorskip("distributed")
    _interrupt_study(tmp_path, jobs=2, holders=2, to_group=to_group, executor="dask")
