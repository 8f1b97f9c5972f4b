import concurrent.futures as cf
import io
import shutil
import threading
import time

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.study.file import parse_study
from ringsuite.study.progress import Progress
from ringsuite.study.registry import Param, register_case_kind
from ringsuite.study.runner import CaseResult, case_hash, checkpoint_parts, run_study
from ringsuite.study.store import open_study, validate_store
from tests.paths import STUDIES

EULER_STUDY = STUDIES / "euler_check.toml"

CALLS: list[float] = []
_LOCK = threading.Lock()


def counting_case(params: dict) -> CaseResult:
    """y = a·x², counting every call."""
    with _LOCK:
        CALLS.append(params["x"])
    if params["x"] == 13.0:
        raise RingsuiteError("unlucky x")
    if params["x"] == 99.0:
        raise KeyboardInterrupt("simulated Ctrl-C inside a case")
    y = params["a"] * params["x"] ** 2
    return CaseResult(attrs={"y": (y, "m^2")}, arrays={"xs": (np.full(3, params["x"]), "m")})


def bad_return_case(params: dict):
    return {"y": 1.0}


def slow_case(params: dict) -> CaseResult:
    """counting_case after 50 ms (cases long enough for a Ctrl-C to find some queued)."""
    if params["x"] != 99.0:
        time.sleep(0.05)
    return counting_case(params)


register_case_kind("test_slow", slow_case,
                   {"x": Param("float", "m"), "a": Param("float", "1", 1.0)}, replace=True)
register_case_kind("test_bad_return", bad_return_case, {"x": Param("float", "m")}, replace=True)
register_case_kind("test_counting", counting_case,
                   {"x": Param("float", "m"), "a": Param("float", "1", 1.0)}, replace=True)

STUDY = """\
[study]
name = "count"
kind = "test_counting"
[defaults]
a = 2.0
[sweep]
x = [1.0, 2.0, 3.0, 4.0]
"""


def checkpointed(out, name="count"):
    """Every case in the checkpoint parts of ``name``, by id (read independently)."""
    cases = {}
    for p in checkpoint_parts(out, name):
        cases.update(open_study(p).cases)
    return cases


@pytest.fixture(autouse=True)
def _reset():
    CALLS.clear()


def _write(tmp_path, text=STUDY):
    p = tmp_path / "count.toml"
    p.write_text(text)
    return p


def test_rerun_computes_nothing_and_changed_input_recomputes_one(tmp_path):
    study = _write(tmp_path)
    out = tmp_path / "results"
    s1 = run_study(study, out, jobs=1, progress=False)
    assert sorted(CALLS) == [1.0, 2.0, 3.0, 4.0] and len(s1.computed) == 4
    mtime = s1.store.stat().st_mtime_ns
    CALLS.clear()
    s2 = run_study(study, out, jobs=1, progress=False)
    assert CALLS == [] and s2.computed == () and len(s2.reused) == 4
    assert not s2.written and s2.store.stat().st_mtime_ns == mtime
    # change one input: only that case runs
    _write(tmp_path, STUDY.replace("3.0, 4.0", "3.0, 5.0"))
    s3 = run_study(study, out, jobs=1, progress=False)
    assert CALLS == [5.0] and s3.computed == ("sweep-004",)
    st = open_study(s3.store)
    assert st.cases["sweep-004"].result.attrs["y"].value == 50.0
    assert [c.inputs["x"] for c in st.cases.values()] == [1.0, 2.0, 3.0, 5.0]
    # force recomputes everything
    CALLS.clear()
    run_study(study, out, jobs=1, progress=False, force=True)
    assert len(CALLS) == 4


def test_hash_depends_on_kind_inputs_and_code():
    base = case_hash("k", {"x": 1.0, "a": 2.0}, "code")
    assert base == case_hash("k", {"a": 2.0, "x": 1.0}, "code")       # key order free
    assert base != case_hash("k", {"x": 1.0000000000000002, "a": 2.0}, "code")
    assert base != case_hash("k2", {"x": 1.0, "a": 2.0}, "code")
    assert base != case_hash("k", {"x": 1.0, "a": 2.0}, "code2")
    assert base != case_hash("k", {"x": 1.0, "a": 2.0}, "code", kind_version="2")


def test_thread_and_process_executors_give_identical_stores(tmp_path):
    study = EULER_STUDY
    with cf.ThreadPoolExecutor(max_workers=3) as ex:
        a = run_study(study, tmp_path / "threads", executor=ex, progress=False)
    b = run_study(study, tmp_path / "procs", progress=False)   # default: a process pool
    c = run_study(study, tmp_path / "serial", jobs=1, progress=False)
    sa, sb, sc = (open_study(s.store) for s in (a, b, c))
    assert list(sa.cases) == list(sb.cases) == list(sc.cases)
    assert len(sa.cases) == 13
    for cid in sa.cases:
        assert sa.cases[cid] == sb.cases[cid] == sc.cases[cid]
    assert sa.header == sb.header


class _LazyFuture:
    """Not a concurrent.futures.Future: only done() and result(), like dask's."""

    def __init__(self, fn, args):
        self.fn, self.args, self.polls = fn, args, 0

    def done(self):
        self.polls += 1
        return self.polls > 2

    def result(self):
        return self.fn(*self.args)


class _DuckExecutor:
    def __init__(self):
        self.submitted = 0

    def submit(self, fn, *args):
        self.submitted += 1
        return _LazyFuture(fn, args)


def test_any_executor_with_submit_and_duck_futures(tmp_path):
    ex = _DuckExecutor()
    s = run_study(_write(tmp_path), tmp_path / "r", executor=ex, progress=False)
    assert ex.submitted == 4 and len(s.computed) == 4
    assert validate_store(s.store) == []


def test_failed_case_checkpoints_and_resume(tmp_path):
    study = _write(tmp_path)
    out = tmp_path / "r"
    good = run_study(study, out, jobs=1, progress=False)
    old = open_study(good.store)
    _write(tmp_path, STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[1.0, 13.0, 6.0]"))
    CALLS.clear()
    with pytest.raises(RingsuiteError, match=r"1 case\(s\) failed \(sweep-002: unlucky x\)"):
        run_study(study, out, jobs=1, progress=False)
    assert sorted(CALLS) == [6.0, 13.0]
    # the previous store is intact; finished work sits in the checkpoint
    assert open_study(good.store).cases["sweep-004"] == old.cases["sweep-004"]
    partial = out / "count.partial"
    assert all(validate_store(p) == [] for p in checkpoint_parts(out, "count"))
    # the checkpoint holds what this run computed (sweep-001 is reused from count.h5)
    assert sorted(checkpointed(out)) == ["sweep-003"]
    # fix the bad value: only the fixed case runs (6.0 comes from the checkpoint)
    _write(tmp_path, STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[1.0, 12.0, 6.0]"))
    CALLS.clear()
    s = run_study(study, out, jobs=1, progress=False)
    assert CALLS == [12.0] and set(s.reused) == {"sweep-001", "sweep-003"}
    assert not partial.exists()
    assert [c.inputs["x"] for c in open_study(s.store).cases.values()] == [1.0, 12.0, 6.0]


def test_interrupted_study_keeps_old_store_and_resumes(tmp_path):
    study = _write(tmp_path)
    out = tmp_path / "r"
    first = run_study(study, out, jobs=1, progress=False)
    old = open_study(first.store)
    _write(tmp_path, STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[7.0, 99.0, 8.0]"))
    CALLS.clear()
    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, jobs=1, progress=False)
    assert CALLS == [7.0, 99.0]                     # stopped at the interrupt
    again = open_study(first.store)                 # previous store intact and readable
    assert list(again.cases) == list(old.cases)
    assert all(again.cases[k] == old.cases[k] for k in old.cases)
    assert list(checkpointed(out)) == ["sweep-001"]
    assert sorted(p.name for p in out.iterdir()) == ["count.h5", "count.partial"]
    _write(tmp_path, STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[7.0, 9.0, 8.0]"))
    CALLS.clear()
    s = run_study(study, out, jobs=1, progress=False)
    assert CALLS == [9.0, 8.0] and s.reused == ("sweep-001",)


def test_ctrl_c_says_what_it_keeps_and_the_note_tells_the_truth(tmp_path, capsys,
                                                               monkeypatch):
    """Ctrl-C with finished cases not yet checkpointed: one line, the note naming the
    checkpoint; with :data:`KEEP_LINE_CASES` or more to write (seconds of writing), a line
    before says they are being kept; with none finished, the note says nothing was kept
    (the name read without expanding the grid)."""
    from ringsuite.cli.main import main
    from ringsuite.study import runner

    study = _write(tmp_path, STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[7.0, 8.0, 99.0]"))
    out = tmp_path / "r"
    argv = ["study", str(study), "--jobs", "1", "--quiet"]
    assert main([*argv, "--out", str(out), "--checkpoint-seconds", "3600"]) == 130
    err = [ln for ln in capsys.readouterr().err.splitlines() if not ln.startswith("warning")]
    assert err == [f"interrupted: the finished cases are kept in {out / 'count.partial'}; "
                   "run the same command again to compute only the rest"]
    assert sorted(checkpointed(out)) == ["sweep-001", "sweep-002"]
    monkeypatch.setattr(runner, "KEEP_LINE_CASES", 2)
    shutil.rmtree(out)
    assert main([*argv, "--out", str(out), "--checkpoint-seconds", "3600"]) == 130
    err = capsys.readouterr().err
    assert f"count: interrupted: keeping the 2 case(s) finished since the last checkpoint " \
           f"in {out / 'count.partial'}" in err
    assert f"interrupted: the finished cases are kept in {out / 'count.partial'}" in err
    assert sorted(checkpointed(out)) == ["sweep-001", "sweep-002"]
    _write(tmp_path, STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[99.0]"))
    assert main([*argv, "--out", str(tmp_path / "r2")]) == 130
    err = capsys.readouterr().err
    assert "keeping" not in err and "interrupted: no finished case was kept" in err


def test_bad_jobs_and_bad_return(tmp_path):
    with pytest.raises(RingsuiteError, match="jobs"):
        run_study(_write(tmp_path), tmp_path / "r", jobs=0)
    bad = STUDY.replace("test_counting", "test_bad_return").replace("[defaults]\na = 2.0\n", "")
    with pytest.raises(RingsuiteError, match="returned dict, not a CaseResult"):
        run_study(_write(tmp_path, bad), tmp_path / "r", jobs=1, progress=False)


def test_progress_line():
    buf = io.StringIO()
    bar = Progress(4, label="demo", stream=buf)
    bar.update(1)
    bar.update(3, note="done")
    lines = buf.getvalue().splitlines()
    assert lines[0].startswith("demo [######..................] 1/4 cases 00:0")
    assert lines[1].endswith("4/4 cases 00:00 done")


def test_a_file_that_is_not_a_store_is_never_written_over(tmp_path):
    """A file at the store's path that is not a ringsuite store (the stores are written
    whole, so not one of ours: a user's file, a measured record) is refused before any
    case runs and left as it was; it was warned about and then replaced (data lost)."""
    out = tmp_path / "r"
    out.mkdir()
    (out / "count.h5").write_text("a user's notes")
    with pytest.raises(RingsuiteError, match=r"count\.h5: the existing file is not an HDF5 "
                                             r"file: the study's store would be written over"):
        run_study(_write(tmp_path), out, jobs=1, progress=False)
    assert (out / "count.h5").read_text() == "a user's notes"


def test_several_kinds_in_one_study(tmp_path):
    text = """\
[study]
name = "mixed"
kinds = ["test_counting", "euler_beam"]
[defaults]
a = 3.0
n_modes = 2
[[case]]
kind = "test_counting"
x = 2.0
[[case]]
kind = "euler_beam"
L = 0.262
"""
    s = run_study(_write(tmp_path, text), tmp_path / "r", jobs=1, progress=False)
    st = open_study(s.store)
    assert [c.kind for c in st.cases.values()] == ["test_counting", "euler_beam"]
    assert st.cases["case-001"].result.attrs["y"].value == 12.0
    assert "a" not in st.cases["case-002"].inputs and st.cases["case-002"].inputs["n_modes"] == 2
    # the kind's code version differs between a ringsuite kind and a test-module kind
    assert st.cases["case-001"].code_version != st.cases["case-002"].code_version


def test_identical_cases_compute_once_within_and_across_studies(tmp_path):
    out = tmp_path / "r"
    text = STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[1.0, 2.0, 1.0]")
    s = run_study(_write(tmp_path, text), out, jobs=1, progress=False)
    assert sorted(CALLS) == [1.0, 2.0] and s.computed == ("sweep-001", "sweep-002", "sweep-003")
    st = open_study(s.store)
    assert st.cases["sweep-003"].result == st.cases["sweep-001"].result
    # another study sharing a case with the first one reuses it from its store
    CALLS.clear()
    other = tmp_path / "other.toml"
    other.write_text(STUDY.replace('name = "count"', 'name = "other"')
                     .replace("[1.0, 2.0, 3.0, 4.0]", "[2.0, 9.0]"))
    s2 = run_study(other, out, jobs=1, progress=False)
    assert CALLS == [9.0] and s2.reused == ("sweep-001",)
    CALLS.clear()
    run_study(other, tmp_path / "r2", jobs=1, progress=False)     # other directory: no sharing
    assert sorted(CALLS) == [2.0, 9.0]


FIT = """\
[study]
name = "fit"
kind = "euler_beam"
[[case]]
id = "paper-fit"
f1_target = 77.2
"""
USE = """\
[study]
name = "use"
kind = "euler_beam"
[[case]]
id = "cantilever"
bc = "clamped-free"
L = {from = "fit", case = "paper-fit", output = "L"}
"""


def test_parameters_read_from_another_store(tmp_path):
    out = tmp_path / "r"
    (tmp_path / "fit.toml").write_text(FIT)
    (tmp_path / "use.toml").write_text(USE)
    with pytest.raises(RingsuiteError, match=r"use.toml:7: parameter 'L' refers to "
                                             r"fit/paper-fit/L, but .*fit.h5 does not exist"):
        run_study(tmp_path / "use.toml", out, jobs=1, progress=False)
    fit = open_study(run_study(tmp_path / "fit.toml", out, jobs=1, progress=False).store)
    s = run_study(tmp_path / "use.toml", out, jobs=1, progress=False)
    used = open_study(s.store).cases["cantilever"]
    L = fit.cases["paper-fit"].result.attrs["L"].value
    assert used.inputs["L"] == L and used.input_units["L"] == "m"
    # clamped-free at the fitted length: (β1 L)_cf² / (β1 L)_ff² · 77.2 Hz
    f = used.result.arrays["frequencies"].value[0]
    assert f == pytest.approx(77.2 * (1.87510407 / 4.73004074) ** 2, rel=1e-7)
    assert run_study(tmp_path / "use.toml", out, jobs=1, progress=False).computed == ()
    # the referenced value changes: the dependent case is recomputed
    (tmp_path / "fit.toml").write_text(FIT.replace("77.2", "80.0"))
    run_study(tmp_path / "fit.toml", out, jobs=1, progress=False)
    assert run_study(tmp_path / "use.toml", out, jobs=1, progress=False).computed == (
        "cantilever",)


@pytest.mark.parametrize("ref, message", [
    ('{from = "fit", case = "nope", output = "L"}', "has no case 'nope'"),
    ('{from = "fit", case = "paper-fit", output = "Q"}', "no scalar output or input 'Q'"),
    ('{from = "fit", case = "paper-fit", output = "bending_speed"}',
     "unit 'm^2/s' is not the parameter's unit 'm'"),
])
def test_bad_references_name_the_line(tmp_path, ref, message):
    out = tmp_path / "r"
    (tmp_path / "fit.toml").write_text(FIT)
    run_study(tmp_path / "fit.toml", out, jobs=1, progress=False)
    (tmp_path / "use.toml").write_text(USE.replace(
        '{from = "fit", case = "paper-fit", output = "L"}', ref))
    with pytest.raises(RingsuiteError, match=r"use\.toml:7: ") as info:
        run_study(tmp_path / "use.toml", out, jobs=1, progress=False)
    assert message in str(info.value)


def test_malformed_reference_and_unknown_key_beside_one(tmp_path):
    bad = USE.replace('output = "L"}', 'outptu = "L"}')
    with pytest.raises(RingsuiteError, match=r"<study>:7: a table value of parameter 'L'"):
        parse_study(bad)
    with pytest.raises(RingsuiteError, match=r"<study>:8: unknown parameter 'LL'"):
        parse_study(USE + "LL = 1.0\n")
    with pytest.raises(RingsuiteError, match=r"<study>:6: parameter 'bc' must be one of"):
        parse_study(USE.replace("clamped-free", "hinged"))


def test_case_function_must_be_module_level():
    with pytest.raises(RingsuiteError, match="module-level function"):
        register_case_kind("test_lambda", lambda p: CaseResult(), {})

    def local(params):
        return CaseResult()

    with pytest.raises(RingsuiteError, match="module-level function"):
        register_case_kind("test_local", local, {})


def test_failure_in_a_worker_process_is_reported(tmp_path):
    text = STUDY.replace("[1.0, 2.0, 3.0, 4.0]", "[1.0, 13.0, 2.0]")
    with pytest.raises(RingsuiteError, match=r"sweep-002: unlucky x"):
        run_study(_write(tmp_path, text), tmp_path / "r", jobs=2, progress=False)
    part = checkpointed(tmp_path / "r")
    assert sorted(part) == ["sweep-001", "sweep-003"]


def list_case(params: dict) -> CaseResult:
    return CaseResult(attrs={"total": (sum(params["xs"]), "m"),
                             "n": (len(params["names"]), "1")})


register_case_kind("test_lists", list_case, {"xs": Param("float[]", "m"),
                                             "names": Param("str[]", "", ["a"])}, replace=True)


def test_list_parameters_sweep_and_round_trip(tmp_path):
    text = """\
[study]
name = "lists"
kind = "test_lists"
[sweep]
xs = [[1, 2.5], [4.0]]
names = ["p", "q"]
"""
    s = run_study(_write(tmp_path, text), tmp_path / "r", jobs=1, progress=False)
    st = open_study(s.store)
    assert len(st.cases) == 2                      # names is a fixed list, xs is swept
    a, b = st.cases.values()
    assert a.inputs["xs"] == [1.0, 2.5] and b.inputs["xs"] == [4.0]
    assert a.inputs["names"] == ["p", "q"] and a.input_units["xs"] == "m"
    assert a.result.attrs["total"].value == 3.5 and b.result.attrs["n"].value == 2
    assert run_study(_write(tmp_path, text), tmp_path / "r", jobs=1,
                     progress=False).computed == ()


def test_periodic_checkpoints_while_cases_finish(tmp_path, monkeypatch):
    import ringsuite.study.runner as runner_mod

    writes = []
    real = runner_mod.write_store

    def spy(path, header, cases, **kw):
        writes.append((path.name, [c.case_id for c in cases]))
        return real(path, header, cases, **kw)

    monkeypatch.setattr(runner_mod, "write_store", spy)
    run_study(_write(tmp_path), tmp_path / "r", jobs=1, progress=False, checkpoint_seconds=0)
    # each checkpoint part holds only what finished since the last one
    assert writes == [("part-0001.h5", ["sweep-001"]), ("part-0002.h5", ["sweep-002"]),
                      ("part-0003.h5", ["sweep-003"]),
                      ("count.h5", ["sweep-001", "sweep-002", "sweep-003", "sweep-004"])]
    assert not (tmp_path / "r" / "count.partial").exists()


def test_ctrl_c_with_an_executor_cancels_the_queued_cases_and_keeps_the_finished(tmp_path):
    """A KeyboardInterrupt while collecting: queued futures are cancelled (not run), the
    finished case is checkpointed, and the rerun computes only the rest."""
    xs = [1.0, 99.0] + [float(x) for x in range(20, 40)]
    text = STUDY.replace("[1.0, 2.0, 3.0, 4.0]", str(xs)).replace("test_counting", "test_slow")
    out = tmp_path / "r"
    with cf.ThreadPoolExecutor(max_workers=1) as pool:
        with pytest.raises(KeyboardInterrupt):
            run_study(_write(tmp_path, text), out, executor=pool, progress=False)
    assert CALLS[:2] == [1.0, 99.0] and len(CALLS) <= 4      # the 20 queued: cancelled
    kept = set(checkpointed(out))       # sweep-001, and one that finished meanwhile, if any
    assert "sweep-001" in kept and "sweep-002" not in kept and len(kept) <= len(CALLS) - 1
    CALLS.clear()
    s = run_study(_write(tmp_path, text.replace("99.0", "9.0")), out, jobs=1, progress=False)
    assert set(s.reused) == set(s.resumed) == kept and len(s.computed) == len(xs) - len(kept)
    ids = [f"sweep-{i:03d}" for i in range(1, len(xs) + 1)]
    assert sorted(CALLS) == sorted(x if x != 99.0 else 9.0
                                   for x, i in zip(xs, ids, strict=True) if i not in kept)


def test_a_worker_killed_by_the_system_is_one_error_naming_the_case(tmp_path):
    """A pool worker the OOM killer ended (BrokenProcessPool) is the study's one error
    line naming the case and what to do, not concurrent.futures' traceback."""
    import concurrent.futures.process as cfp

    from ringsuite.study.runner import _raise_failures

    with pytest.raises(RingsuiteError, match=r"study 's': 1 case\(s\) failed \(c1: its "
                                             r"worker process died .* --jobs 1"):
        _raise_failures("s", [("c1", cfp.BrokenProcessPool("terminated abruptly"))],
                        tmp_path / "none")


def test_a_failed_case_is_translated_without_a_process_pool_ever_made():
    """In a process that never made a process pool (a --jobs 1 study), a failed case goes
    through the same translation: it read concurrent.futures.process off the package, an
    AttributeError traceback there (the module is loaded only by a pool)."""
    import subprocess
    import sys

    code = ("from ringsuite.study.runner import _memory_error; "
            "print(type(_memory_error(ValueError('x'))).__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "ValueError", out.stderr
