import math

import pytest

from ringsuite.cli.main import main
from ringsuite.errors import RingsuiteError
from ringsuite.report.writer import (
    comparison_table,
    generic_renderer,
    percent_difference,
    write_report,
)
from ringsuite.study import registry
from ringsuite.study.registry import Param, register_case_kind
from ringsuite.study.runner import CaseResult, Table, run_study
from ringsuite.study.store import open_study
from tests.paths import STUDIES

EULER_STUDY = STUDIES / "euler_check.toml"


def test_comparison_table_percentages():
    t = comparison_table([(1, 77.2, 86.9), (2, 212.8, 193.0), (3, 1.0, None)],
                         "ours", "paper FEA")
    assert t.rows[0].diff_percent == pytest.approx(100 * (77.2 - 86.9) / 86.9)   # −11.16 %
    assert t.rows[1].diff_percent == pytest.approx(100 * 19.8 / 193.0)           # +10.26 %
    assert math.isnan(t.rows[2].diff_percent)
    assert t.max_abs_diff_percent == pytest.approx(11.1622554660529)
    md = t.to_markdown().splitlines()
    assert md[0] == "| Mode | ours (Hz) | paper FEA (Hz) | Δ (%) |"
    assert md[2] == "| 1 | 77.2 | 86.9 | -11.2 |"
    assert md[3] == "| 2 | 212.8 | 193.0 | +10.3 |"
    assert md[4] == "| 3 | 1.0 | — | — |"
    # the paper's Table 5 convention: absolute differences
    t5 = comparison_table([("1", 24.5, 27.3)], "prediction", "experiment", absolute=True)
    assert t5.to_markdown().splitlines()[2] == "| 1 | 24.5 | 27.3 | 10.3 |"
    assert math.isnan(percent_difference(1.0, 0.0))
    with pytest.raises(RingsuiteError):
        comparison_table([(1, 2.0)], "a", "b")


def test_report_renders_from_the_stores_alone(tmp_path, monkeypatch):
    study = tmp_path / "euler.toml"
    study.write_text(EULER_STUDY.read_text())
    out = tmp_path / "results"
    run_study(study, out, jobs=1, progress=False)
    study.unlink()                                   # no study file any more

    def refuse(params):
        raise AssertionError("the report must not recompute")

    kind = registry.get_case_kind("euler_beam")
    monkeypatch.setitem(registry._KINDS, "euler_beam",
                        registry.CaseKind("euler_beam", refuse, kind.params))
    path = write_report(out)
    text = path.read_text()
    assert "## euler_check" in text
    assert "**L = 0.26225 m**" in text               # fitted developed length
    assert "| 2 (predicted) | 212.80 | 212.80 | +0.002 |" in text  # paper: 212.8
    assert "| 1 | 77.2 | 86.9 | -11.2 |" in text       # vs the paper's FEA
    png = out / "euler_check-frequency_vs_length.png"
    assert png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "(euler_check-frequency_vs_length.png)" in text


def _table_case(params):
    return CaseResult(attrs={"v": (params["x"] * 2, "m")},
                      tables={"t": Table.from_columns([("k", [1, 2], "1"),
                                                       ("w", [params["x"], 3.0], "m")])})


register_case_kind("test_plain", _table_case, {"x": Param("float", "m")}, replace=True)


def test_generic_renderer_and_cli(tmp_path, capsys):
    study = tmp_path / "plain.toml"
    study.write_text('[study]\nname = "plain"\nkind = "test_plain"\n[sweep]\nx = [1.0, 2.0]\n')
    out = tmp_path / "res"
    assert main(["study", str(study), "--out", str(out), "--jobs", "1", "--quiet"]) == 0
    assert "2 computed, 0 reused" in capsys.readouterr().out
    assert main(["study", str(study), "--out", str(out), "--json", "--quiet"]) == 0
    assert '"computed": []' in capsys.readouterr().out
    md = generic_renderer(open_study(out / "plain.h5")).markdown
    assert "| case | x (mm) | v (mm) |" in md          # display units in the headers
    assert "| sweep-002 | 2000 | 4000 |" in md        # x = 2 m, v = 4 m
    assert md.startswith("2 cases (test_plain)")        # the kind said once, not per row
    assert "| case | k | w (mm) |" in md
    (out / "foreign.h5").write_bytes(b"not a store")
    assert main(["report", str(out)]) == 0
    report = (out / "REPORT.md").read_text()
    assert report.count("## plain") == 1
    assert "Skipped (not valid ringsuite stores): foreign.h5." in report
    assert "warning: skipping" in capsys.readouterr().err


def test_cli_errors_name_the_line(tmp_path, capsys):
    study = tmp_path / "bad.toml"
    study.write_text('[study]\nname = "bad"\nkind = "euler_beam"\n[[case]]\nL = 0.2\nLL = 1\n')
    assert main(["study", str(study), "--out", str(tmp_path)]) == 2
    assert f"error: {study}:6: unknown parameter 'LL'" in capsys.readouterr().err
    assert main(["report", str(tmp_path / "nowhere")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_reproduce_runs_the_paper_set(tmp_path, capsys):
    studies = tmp_path / "studies"
    studies.mkdir()
    (studies / "e.toml").write_text(EULER_STUDY.read_text())
    (studies / "paper.toml").write_text('[reproduce]\nstudies = ["e.toml"]\n')
    out = tmp_path / "results"
    assert main(["reproduce", "--paper", str(studies / "paper.toml"), "--out", str(out),
                 "--jobs", "1", "--quiet"]) == 0
    assert (out / "REPORT.md").exists() and (out / "euler_check.h5").exists()
    assert "wrote" in capsys.readouterr().out
    (studies / "paper.toml").write_text("[reproduce]\n")
    assert main(["reproduce", "--paper", str(studies / "paper.toml"), "--out", str(out)]) == 2


def test_kinds_command_lists_schema(capsys):
    import json

    assert main(["kinds", "--json"]) == 0
    kinds = json.loads(capsys.readouterr().out)
    euler = kinds["euler_beam"]["params"]
    assert euler["I"] == {"type": "float", "unit": "m^4", "default": 3.356e-13,
                          "doc": "second moment about the bending axis (Jyy)", "choices": []}
    assert euler["L"]["default"] is None and euler["bc"]["choices"] == ["free-free",
                                                                      "clamped-free"]


@pytest.mark.slow
def test_reproduce_command_end_to_end(tmp_path):
    """The real CLI in a subprocess: the shipped paper set, default process pool."""
    import subprocess
    import sys

    root = EULER_STUDY.parent.parent
    out = tmp_path / "results"
    run = subprocess.run([sys.executable, "-m", "ringsuite", "reproduce", "--out", str(out),
                          "--paper", str(root / "studies" / "paper.toml")],
                         cwd=root, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "cases 00:" in run.stderr                      # the progress bar
    text = (out / "REPORT.md").read_text()
    assert "**L = 0.26225 m**" in text
    again = subprocess.run([sys.executable, "-m", "ringsuite", "reproduce", "--out", str(out),
                            "--paper", str(root / "studies" / "paper.toml"), "--json"],
                           cwd=root, capture_output=True, text=True, timeout=300)
    assert '"computed": []' in again.stdout


def _render_parent(store):
    from ringsuite.report.writer import Rendered
    return Rendered("parent body\n", title="The parent section")


def _render_child(store):
    from ringsuite.report.writer import Rendered
    return Rendered("### Child\n\nchild body\n", parent="The parent section")


register_case_kind("test_parent", _table_case, {"x": Param("float", "m")}, replace=True)
register_case_kind("test_child", _table_case, {"x": Param("float", "m")}, replace=True)


def test_a_subsection_study_continues_its_parent_section(tmp_path, capsys, monkeypatch):
    """``Rendered.parent``: the child's ``###`` follows the parent's ``##`` (one heading,
    not two); alone, it gets the parent's heading; a parent whose store is gone is named.
    The two test renderers are this test's only (monkeypatched: registered for good they
    made test_digits' every-renderer check fail when this file ran first)."""
    from ringsuite.report import writer

    monkeypatch.setitem(writer._RENDERERS, "test_parent", _render_parent)
    monkeypatch.setitem(writer._RENDERERS, "test_child", _render_child)
    out = tmp_path / "res"
    for name, kind, order in (("p", "test_parent", 1), ("c", "test_child", 2)):
        study = tmp_path / f"{name}.toml"
        study.write_text(f'[study]\nname = "{name}"\nkind = "{kind}"\norder = {order}\n'
                         '[[case]]\nx = 1.0\n')
        run_study(study, out, jobs=1, progress=False)
    text = write_report(out).read_text()
    assert text.count("## The parent section") == 1 and "## c" not in text
    assert text.index("parent body") < text.index("### Child") < text.index("child body")
    (out / "p.h5").unlink()                          # the parent's store is gone
    text = write_report(out).read_text()
    assert text.count("## The parent section") == 1 and "### Child" in text
    assert "missing): p" in text or "missing): The parent section" in text
    assert "the new report lacks them" in capsys.readouterr().err
