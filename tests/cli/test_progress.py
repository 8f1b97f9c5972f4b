"""Long commands say where they are: a bar per phase on stderr with an estimate of the
remaining time, silenced by --quiet (issue 20, "long work without a word")."""

import numpy as np
import pytest

from ringsuite.cli import sweep as sweep_cli
from ringsuite.cli.main import main
from ringsuite.study import progress as progress_mod
from tests.synthetic_records import sweep_record

RING = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm"]


@pytest.fixture
def coarse_sweep(monkeypatch):
    """Every line drawn (no 1 s throttle) and the beam cut to 4 elements (98 DOF), so the
    truncation check's propagation of every mode of the full model takes well under 1 s."""
    monkeypatch.setattr(progress_mod, "LINE_SECONDS", 0.0)
    params_of = sweep_cli._params

    def coarse(args):
        params, ring = params_of(args)
        return {**params, "n": 4}, ring

    monkeypatch.setattr(sweep_cli, "_params", coarse)


def test_sweep_check_truncation_shows_each_phase_with_an_eta(tmp_path, capsys, coarse_sweep):
    args = ["sweep", *RING, "--duration", "0.05", "--rate", "1kHz", "--cutoff", "300",
            "--check-truncation", "0.01", "--out", str(tmp_path / "s.h5")]
    assert main(args) == 0
    err = capsys.readouterr().err.splitlines()
    check = [ln for ln in err if ln.startswith("sweep: truncation check: integrating all")]
    assert check[0].endswith("] 0 % 00:00") and " 100 % " in check[-1]
    assert any(" ETA " in ln for ln in check[1:-1])
    percents = [int(ln.split("] ")[1].split(" %")[0]) for ln in check]
    assert percents == sorted(percents)
    for phase in ("sweep: integrating", "sweep: truncation check: eigen solve of the full "
                  "model (98 DOF)", "sweep: analysing the response"):
        assert any(ln.startswith(phase) and " 100 % " in ln for ln in err), phase
    # the same bars, off: one switch (phase_bars(quiet=...)) serves every phase
    assert main([*args[:-4], *args[-2:], "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "%" not in err and "ETA" not in err and "sweep:" not in err


def test_analyse_shows_the_wavelet_and_lscf_phases_with_an_eta(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(progress_mod, "LINE_SECONDS", 0.0)
    t, x, resp = sweep_record([30.0, 70.0], [0.02, 0.02], [[1.0, 0.5]], duration=2.0)
    rec = tmp_path / "rec.csv"
    np.savetxt(rec, np.column_stack([t, x, resp[0]]), delimiter=",", header="t,x,y",
               comments="")
    args = ["analyse", str(rec), "--excitation", "x", "--response", "axial=y",
            "--max-order", "20"]
    assert main(args) == 0
    err = capsys.readouterr().err.splitlines()
    lscf = [ln for ln in err if ln.startswith("analyse: identifying modes (LSCF")]
    assert lscf[0].endswith("] 0 % 00:00") and " 100 % " in lscf[-1]
    assert any(" ETA " in ln for ln in lscf[1:-1])
    assert any(ln.startswith("analyse: wavelet analysis, H1") and " 100 % " in ln for ln in err)
    assert main([*args, "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "%" not in err and "ETA" not in err and "analyse:" not in err


def test_section_says_each_j_mesh_with_its_nodes_and_an_eta(capsys):
    """``section --rtol`` was silent through its J meshes (8.5 s at 1e-9): each mesh has
    a line before its meshing and one before its solve; from the second mesh on, each with
    an ETA, and the mesh's nodes foretold from the last mesh's as 1/h² (within 5 %)."""
    from ringsuite.section import properties

    properties._MEMO.clear()
    assert main(["section", "paper_table3", "--rtol", "2e-6"]) == 0
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("section: J")]
    heads = [ln.split(":")[1].strip() for ln in err]
    assert heads[0].startswith("J mesh 1 (coarse, for the estimate, h = ")
    assert heads[2].startswith("J mesh 2 (fine, h = ")
    assert heads[1::2] == ["J mesh 1", "J mesh 2"]
    h = [float(x.split("h = ")[1].split(" mm")[0]) for x in heads[0::2]]
    assert h[0] / h[1] == pytest.approx(np.sqrt(2), rel=5e-3)   # the coarse mesh: √2 h
    assert "ETA" not in err[0] and "ETA" not in err[1]
    assert " ETA " in err[2] and " ETA " in err[3]
    foretold = float(err[2].split("about ")[1].split(" nodes")[0].replace(",", ""))
    actual = float(err[3].split(": ")[2].split(" nodes")[0].replace(",", ""))
    assert foretold == pytest.approx(actual, rel=0.05)
    properties._MEMO.clear()
    assert main(["section", "paper_table3", "--rtol", "2e-6", "--quiet"]) == 0
    assert "J mesh" not in capsys.readouterr().err


def test_bore_says_its_solve_and_quiet_silences_it(capsys):
    """``bore`` printed nothing on stderr until its figures were written (4 s at load 6)."""
    args = ["bore", "--section", "paper_table3", "--radius", "45.1mm", "--radius-is", "outer",
            "--gap", "12mm", "--bore", "89mm"]
    assert main(args) == 0
    assert capsys.readouterr().err.splitlines()[0] == \
        "bore: the ring in its 89 mm bore: contact and twist ..."
    assert main([*args, "--quiet"]) == 0
    assert "bore:" not in capsys.readouterr().err


def test_modes_in_bore_says_its_solve_and_quiet_silences_it(capsys):
    """``modes --in-bore`` printed nothing until its table (the installed state and the
    dense in-bore solve: 132 s silent at ``--nodes 2000``): a line before the work."""
    args = ["modes", *RING, "--in-bore", "89mm", "--modes", "2", "--nodes", "24"]
    assert main(args) == 0
    assert capsys.readouterr().err.splitlines()[0] == (
        "modes: the ring in its 89 mm bore: the installed state, then its 2 in-bore modes "
        "and the free ring's ...")
    assert main([*args, "--quiet"]) == 0
    assert "modes:" not in capsys.readouterr().err
