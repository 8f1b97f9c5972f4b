"""Every script in examples/ runs (figures into a temporary folder) and says what it should;
the README's quick start is examples/quickstart.py, verbatim."""

import re
import runpy
import sys

import numpy as np
import pytest

from tests.paths import REPO

EXAMPLES = REPO / "examples"


def run_example(name: str, *argv: str, monkeypatch, capsys) -> str:
    monkeypatch.setattr(sys, "argv", [name, *argv])
    monkeypatch.chdir(REPO)
    runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    return capsys.readouterr().out


def _rows(out: str) -> list[tuple[float, str, str]]:
    """(frequency, direction, kind) rows of an AnalysedSweep.table()."""
    return [(float(m[1]), m[2], m[3]) for m in
            re.finditer(r"^\s*\d+\s+([\d.]+)\s+(\w+)\s+[\d.e+-]+\s+[\d.]+\s+(\w+)$", out, re.M)]


def test_every_example_is_tested():
    tested = {"quickstart.py", "section_to_frequencies.py", "beam_beside_solid.py",
              "paper_sweep.py", "record_to_f_zeta.py", "design_study.py", "ring_in_bore.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_the_readme_quick_start_is_the_example_verbatim():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    code = (EXAMPLES / "quickstart.py").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert code in blocks
    lines = [ln for ln in code.splitlines() if ln.strip()]
    assert lines[0] == "import ringsuite as rs" and 4 <= len(lines) <= 6


def test_quickstart_tags_the_paper_sweep(monkeypatch, capsys):
    out = run_example("quickstart.py", monkeypatch=monkeypatch, capsys=capsys)
    rows = _rows(out)
    kinds = [k for _, _, k in rows]
    assert kinds.count("mode") == 3 and kinds[-1] == "end_of_sweep"
    # eq. 5 ends at f0 + rate T = 0.5 + 9.9 * 10 = 99.5 Hz; the last response sits near it
    assert rows[-1][0] == pytest.approx(99.5, rel=0.05)


def test_section_to_frequencies_draws_its_figures(tmp_path, monkeypatch, capsys):
    out = run_example("section_to_frequencies.py", "--out", str(tmp_path),
                      monkeypatch=monkeypatch, capsys=capsys)
    assert "beam modes, free-free: 8 elastic (6 rigid-body split off)" in out
    assert "beam modes, clamped-free: 8 elastic (0 rigid-body split off)" in out
    for stem in ("bevel-section", "bevel-free-free-modes", "bevel-clamped-free-modes"):
        assert (tmp_path / f"{stem}.png").read_bytes()[:4] == b"\x89PNG"


def test_beam_beside_solid_agree(monkeypatch, capsys):
    out = run_example("beam_beside_solid.py", monkeypatch=monkeypatch, capsys=capsys)
    diffs = [float(d) for d in re.findall(r"solid\s+[\d.]+ Hz \([\w-]+\), ([+-][\d.]+) %", out)]
    assert len(diffs) == 6
    # the shear-free curved beam is a little softer than the solid, by under 3 %
    assert all(-3.0 < d < 0.5 for d in diffs)
    macs = [float(m) for m in re.findall(r"\| (0\.\d+|1\.0+) \|$", out, re.M)]
    assert len(macs) == 6 and min(macs) > 0.99


def test_paper_sweep_stopped_early(tmp_path, monkeypatch, capsys):
    """3.5 s of eq. 5 reach 0.5 + 9.9 * 3.5 = 35.15 Hz: only the first mode is crossed."""
    out = run_example("paper_sweep.py", "--duration", "3.5s", "--out", str(tmp_path),
                      monkeypatch=monkeypatch, capsys=capsys)
    assert "0.50 -> 35.15 Hz in 3.5 s" in out
    assert [k for _, _, k in _rows(out)].count("mode") == 1
    for name in ("axial", "radial"):
        assert (tmp_path / f"sweep-scalogram-{name}.png").read_bytes()[:4] == b"\x89PNG"


def test_record_to_f_zeta_recovers_the_damping_put_in(tmp_path, monkeypatch, capsys):
    out = run_example("record_to_f_zeta.py", "--out", str(tmp_path),
                      monkeypatch=monkeypatch, capsys=capsys)
    nat = [float(f) for f in re.search(r"model: (.*) Hz", out)[1].split(",")]
    found = [(float(f), float(z)) for f, z in
             re.findall(r"^\s*\d+\s+([\d.]+)\s+([\d.]+)\s+\w+$", out, re.M)]
    assert len(found) == len(nat) == 2
    for (f, z), fn in zip(found, nat, strict=True):
        assert f == pytest.approx(fn, rel=2e-3)
        assert z == pytest.approx(0.5, rel=0.05)      # ζ = 0.5 % in every mode
    assert (tmp_path / "record.csv").exists()


def test_design_study_runs_and_reuses(tmp_path, monkeypatch, capsys):
    out = run_example("design_study.py", "--out", str(tmp_path),
                      monkeypatch=monkeypatch, capsys=capsys)
    table = np.array([[float(x) for x in ln.split()] for ln in out.splitlines()
                      if re.match(r"^\s+\d+\.\d+(\s+\d+\.\d+){4}$", ln)])
    assert table.shape == (5, 5)
    np.testing.assert_allclose(table[:, 0], [4, 8, 12, 16, 20])
    # a larger gap is a shorter ring: every frequency rises with it
    assert np.all(np.diff(table[:, 1:], axis=0) > 0)
    assert (tmp_path / "gap_study.h5").exists()


def test_the_readme_time_domain_block_runs(capsys):
    """The README's library block (a 3-node spring chain driven at its clamp) defines every
    name it uses; its response frequencies are the chain's, (3 ∓ √5)/2 · k/m, within σ_f."""
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    block = next(b for b in re.findall(r"```python\n(.*?)```", readme, re.S)
                 if "influence_vector(K_full" in b)
    exec(compile(block, "README.md", "exec"), {})
    rows = re.findall(r"^\s*\d+\s+([\d.]+)\s+axial\s+[\d.e+-]+\s+[\d.]+\s+([\d.]+)$",
                      capsys.readouterr().out, re.M)
    k, m = 64.6, 1e-3
    exact = np.sqrt(np.array([3 - np.sqrt(5), 3 + np.sqrt(5)]) / 2 * k / m) / (2 * np.pi)
    assert len(rows) == 2
    for (f, sigma), fe in zip(rows, exact, strict=True):
        assert abs(float(f) - fe) < float(sigma)


def test_ring_in_bore_gives_back_its_pattern_and_lifts_off_past_the_limit(monkeypatch, capsys):
    out = run_example("ring_in_bore.py", monkeypatch=monkeypatch, capsys=capsys)
    num = r"([-\d.]+)"
    ft = float(re.search(rf"tangential force Ft\s+{num}\s+N", out)[1])
    R = float(re.search(rf"centroid radius closed R\s+{num}\s+mm", out)[1]) * 1e-3
    izz = float(re.search(rf"Izz {num} mm\^4", out)[1]) * 1e-12
    # the uniform design in the round bore: no light, Ft given back to 1 % (docs/bore.md)
    round_line = next(ln for ln in out.splitlines() if ln.startswith("round bore:"))
    assert "no light gap" in round_line
    assert float(re.search(rf"Ft {num} N", round_line)[1]) == pytest.approx(ft, rel=0.01)
    # Dunaevsky's closed thin ring, A_n = q0 R^4 / (E I (n^2 - 1)^2), q0 = 2 Ft / D
    q0, EI = 2 * ft / 89e-3, 180e9 * izz
    limits = {int(m[1]): (float(m[2]), float(m[3])) for m in re.finditer(
        rf"order (\d+) .*?crest at the gap {num} um.*?closed ring {num} um", out)}
    assert sorted(limits) == [2, 3, 4]
    for n, (split, closed) in limits.items():
        assert closed * 1e-6 == pytest.approx(q0 * R**4 / (EI * (n * n - 1) ** 2), rel=0.02)
        assert split == pytest.approx(closed, rel=0.1)     # the split ring follows ~as much
    # 40 um of order 2 is below its limit, 8 um of order 4 above: light, four arcs of order 4
    assert 40 < limits[2][0] and limits[4][0] < 8
    assert len(re.findall(r"^light gap ", out, re.M)) == 4
    rows = re.findall(rf"^\s+\d+\s+{num}\s+\S+\s+{num}\s+(in-plane|out-of-plane)$", out, re.M)
    assert len(rows) == 6 and all(float(f) > 0 for row in rows for f in row[:2])
