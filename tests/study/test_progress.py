"""Progress with an estimate of the remaining time, on stderr, silent with --quiet: the
runner's bar over cases and a long case's own bar (the clamp identification's splits)."""

import io

from ringsuite.cli.main import main
from ringsuite.study.progress import QUIET_ENV, Progress, case_progress
from ringsuite.study.registry import Param, register_case_kind
from ringsuite.study.runner import CaseResult


def stepping_case(params: dict) -> CaseResult:
    """A case that reports its own steps, as a long case does."""
    bar = case_progress(int(params["steps"]), "stepping", "steps")
    for _ in range(int(params["steps"])):
        bar.update(1)
    bar.close()
    return CaseResult(attrs={"steps": (int(params["steps"]), "1")})


register_case_kind("test_stepping", stepping_case, {"steps": Param("int", "1", 4)},
                   replace=True)


def test_eta_is_elapsed_per_item_times_the_rest():
    bar = Progress(4, label="demo", stream=io.StringIO(), unit="splits")
    bar.start -= 30.0                  # 30 s elapsed when the first of four is done
    bar.done = 1
    assert bar.line().endswith("1/4 splits 00:30 ETA 01:30")   # 30 s × 3 to go
    bar.done = 4
    assert "ETA" not in bar.line()     # nothing left to estimate
    bar.start -= 3600.0
    assert "1:00:30" in bar.line()


def test_a_long_case_shows_eta_lines_and_quiet_silences_them(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv(QUIET_ENV, raising=False)
    study = tmp_path / "s.toml"
    study.write_text('[study]\nname = "s"\nkind = "test_stepping"\n[[case]]\nid = "a"\n')
    assert main(["study", str(study), "--out", str(tmp_path / "loud"), "--jobs", "1"]) == 0
    err = capsys.readouterr().err
    steps = [line for line in err.splitlines() if line.startswith("stepping [")]
    assert len(steps) == 4 and all(" ETA " in line for line in steps[:3])
    assert main(["study", str(study), "--out", str(tmp_path / "quiet"), "--jobs", "1",
                 "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "stepping [" not in err and "ETA" not in err


GRID = """[study]
name = "g"
kind = "test_stepping"

[[grid]]
id = "g"
steps = {{from = 1, to = {n}, steps = {n}}}
"""


def test_the_phases_before_the_first_case_each_print_a_line(tmp_path, capsys, monkeypatch):
    """A large grid was silent for tens of seconds before its first case (the kinds'
    imports, the expansion, the hashing, the store look-up): each phase now has a line,
    the first before the study file is even parsed; --quiet silences them."""
    from ringsuite.study import file as study_file

    monkeypatch.delenv(QUIET_ENV, raising=False)
    monkeypatch.setattr(study_file, "REPORT_EVERY", 2)   # a share line every two cases
    monkeypatch.setattr("ringsuite.study.progress.LINE_SECONDS", 0.0)
    study = tmp_path / "g.toml"
    study.write_text(GRID.format(n=6))
    assert main(["study", str(study), "--out", str(tmp_path / "loud"), "--jobs", "1"]) == 0
    lines = capsys.readouterr().err.splitlines()
    phases = [ln.split(" [")[0] for ln in lines]
    first = ["g: reading the study file (importing the case kinds)",
             "g: expanding grid 'g' (6 cases)"]
    assert phases[:2] == first
    expanding = [ln for ln in lines if ln.startswith(first[1])]
    assert [ln.split("] ")[1].split(" ")[0] for ln in expanding] == ["0", "33", "66", "100"]
    assert " ETA " in expanding[1]
    order = [next(i for i, ln in enumerate(lines) if ln.startswith(w))
             for w in ("g: reading", "g: expanding", "g: hashing 6 cache keys",
                       "g: looking up 1 store(s) for results to reuse",
                       "g: computing 6 of 6 case(s)", "g [")]
    assert order == sorted(order)
    assert main(["study", str(study), "--out", str(tmp_path / "quiet"), "--jobs", "1",
                 "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "reading the study" not in err and "expanding" not in err and "ETA" not in err


def sleeping_case(params: dict) -> CaseResult:
    """A case of ``seconds`` s (the GIL released), as a long solid case is for minutes."""
    import time

    time.sleep(params["seconds"])
    return CaseResult(attrs={"seconds": (params["seconds"], "s")})


register_case_kind("test_sleeping", sleeping_case, {"seconds": Param("float", "s")},
                   replace=True)


def test_long_cases_keep_the_bar_alive_and_quiet_silences_it(tmp_path, capsys, monkeypatch):
    """The case bar drew its first line when the first case ended, then a line per case:
    between them a study of minute-long cases said nothing (55 s measured at ``--jobs 2``
    on the fine solid). Now the bar draws again after :data:`ALIVE_SECONDS` of silence,
    with the time since the last case ended; the ETA once a case has ended."""
    from ringsuite.study import progress

    monkeypatch.setattr(progress, "ALIVE_SECONDS", 0.1)
    monkeypatch.delenv(QUIET_ENV, raising=False)
    study = tmp_path / "s.toml"
    text = '[study]\nname = "s"\nkind = "test_sleeping"\n[sweep]\nseconds = {}\n'
    study.write_text(text.format('["0.3s", "0.3s", "0.31s"]'))
    argv = ["study", str(study), "--jobs", "1"]
    assert main([*argv, "--out", str(tmp_path / "loud")]) == 0
    bars = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("s [")]
    first = bars.index(next(ln for ln in bars if " 1/3 cases " in ln))
    assert first >= 2 and all(ln.endswith(" 0/3 cases 00:00 (still computing)")
                              for ln in bars[:first])
    alive = [ln for ln in bars[first:] if "still computing" in ln]
    assert alive and all(" ETA " in ln and ln.endswith("since the last case)")
                         for ln in alive)
    study.write_text(text.format('["0.3s"]'))
    assert main([*argv, "--out", str(tmp_path / "quiet"), "--quiet"]) == 0
    assert "still computing" not in capsys.readouterr().err
