"""The tracked report does not move with the last bits of its inputs (issue 20).

``RINGSUITE_PERTURB=1e-12`` multiplies every floating input (case parameters, section
coordinates, material constants) by 1 + 1e-12·s, s a fixed sign pattern: a stand-in for
a machine whose CPU features change the last bits. The report rendered from perturbed
stores must be byte-identical to the unperturbed one. The default run covers the
sensitive stages cheaply (every shipped section meshed and its J refined; the clamp fits
on a coarse beam; their report tables); the whole paper set is the slow version.
"""

import os
import subprocess
import sys

import pytest

from ringsuite.cli.main import main
from ringsuite.reproducibility import perturb
from tests.paths import REPO, STUDIES

EPS = "1e-12"

#: Table 5's clamp identification on a coarse beam (6 elements): the same fits, splits,
#: profiles and report table as the paper's case, a fraction of its cost.
CLAMP_STUDY = """
[study]
name = "table5"
kind = "clamp_identification"
renderer = "paper_table5"

[[case]]
id = "clamp-identification"
section = "paper_table3"
R = 0.0445
radius_is = "outer"
gap = 0.011861
n = 6
"""


def _render(tmp_path, name: str, studies: list, monkeypatch, eps: str | None) -> bytes:
    if eps is None:
        monkeypatch.delenv(perturb.ENV, raising=False)
    else:
        monkeypatch.setenv(perturb.ENV, eps)
    out = tmp_path / name
    for study in studies:
        assert main(["study", str(study), "--out", str(out), "--quiet", "--jobs", "1"]) == 0
    assert main(["report", str(out)]) == 0
    return (out / "REPORT.md").read_bytes()


def test_sections_and_clamp_fits_do_not_move_with_last_bits(tmp_path, monkeypatch, capsys):
    from ringsuite.study.kinds import clamp_identification

    # a 17 × 17 grid instead of 49 × 49 (0.375 decade apart): the same set logic, a ninth
    # of the model evaluations (the cases run in this process: --jobs 1)
    monkeypatch.setattr(clamp_identification, "GRID_POINTS", 17)
    clamp = tmp_path / "table5.toml"
    clamp.write_text(CLAMP_STUDY)
    studies = [STUDIES / "sections.toml", clamp]
    plain = _render(tmp_path, "plain", studies, monkeypatch, None)
    moved = _render(tmp_path, "perturbed", studies, monkeypatch, EPS)
    capsys.readouterr()
    text = plain.decode()
    assert "| `keystone` |" in text and "Clamp identification" in text
    assert "not determined" in text or "≥" in text   # a not-identifiable split's interval
    if plain != moved:
        diff = [(a, b) for a, b in zip(text.splitlines(), moved.decode().splitlines(),
                                       strict=False) if a != b]
        pytest.fail(f"{len(diff)} lines differ, first: {diff[:2]}")


@pytest.mark.slow
def test_whole_report_does_not_move_with_last_bits(tmp_path):
    """``ringsuite reproduce`` of the paper set, plain and perturbed: the same REPORT.md."""
    reports = []
    for name, eps in (("plain", ""), ("perturbed", EPS)):
        env = {**os.environ, perturb.ENV: eps}
        out = tmp_path / name
        run = subprocess.run([sys.executable, "-m", "ringsuite", "reproduce", "--out", str(out),
                              "--paper", str(STUDIES / "paper.toml"), "--quiet"],
                             cwd=REPO, env=env, capture_output=True, text=True, timeout=3600)
        assert run.returncode == 0, run.stderr
        reports.append((out / "REPORT.md").read_text())
    if reports[0] != reports[1]:
        diff = [(a, b) for a, b in zip(*(r.splitlines() for r in reports), strict=False)
                if a != b]
        pytest.fail(f"{len(diff)} lines differ: {diff}")
