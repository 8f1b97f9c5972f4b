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
