"""``ringsuite bore`` end to end: the JSON layout, the plots, the conformability."""

import json

import pytest

from ringsuite.cli.main import main

RING = ["--section", "paper_table3", "--radius-is", "outer", "--radius", "45.1mm",
        "--gap", "12mm", "--bore", "89mm"]


def test_json_has_the_installed_state(capsys):
    assert main(["bore", *RING, "--gas-pressure", "2bar", "--conformability", "2",
                 "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["command"] == "bore"
    assert doc["inputs"]["bore_gas_pressure_Pa"] == 2e5
    res = doc["results"]
    # a circular free ring lifts off between the tips and the back: two light arcs
    assert len(res["light_gaps"]) == 2 and res["largest_gap_m"] > 0
    assert min(res["curves"]["line_load_N_per_m"]) >= 0.0
    assert res["tangential_force_N"] > 0 and res["closed_gap_m"] > 0
    # its light arcs start at the tips (a pressing tip, the light behind it): they are the
    # tips', so the ring still follows some distortion away from them
    conf = res["conformability_m"]["2"]
    assert conf["crest"] > 0 and conf["trough"] > 0 and conf["dunaevsky"] > 0


def test_plots_are_written(tmp_path, capsys):
    prefix = tmp_path / "b"
    assert main(["bore", *RING, "--distortion", "2:5:0", "--plot", str(prefix)]) == 0
    assert (tmp_path / "b-line_load.png").stat().st_size > 0
    assert (tmp_path / "b-gap.png").stat().st_size > 0
    assert (tmp_path / "b-twist.png").stat().st_size > 0
    assert "light gap" in capsys.readouterr().out


def test_the_liner_load_is_the_second_order_twists_and_recorded(capsys):
    """``--liner-load`` (default ``patch``, the in-bore modes' default) reaches the
    second-order twist: the library's eversion load factor for that liner load, recorded as
    ``inputs.liner_load``; on the crowned paper ring the rolling crown's q ρ stiffens the
    eversion (4.77 against 2.53 for ``central``)."""
    from ringsuite.bore.bore import Bore
    from ringsuite.bore.install import Installation
    from ringsuite.ring import Ring
    from ringsuite.section import library_section

    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer")
    inst = Installation(ring, 89e-3)
    lam = {}
    for liner in (None, "central"):
        assert main(["bore", *RING, "--json", *(["--liner-load", liner] if liner else [])]) == 0
        doc = json.loads(capsys.readouterr().out)
        said = doc["inputs"]["liner_load"]
        assert said == (liner or "patch")
        lam[said] = doc["results"]["eversion_load_factor"]
        assert lam[said] == pytest.approx(inst.solve(Bore(89e-3), liner=said).eversion_load_factor,
                                          rel=1e-9)
    assert lam["patch"] > 1.5 * lam["central"]


def test_a_free_shape_pattern_is_designed_for_the_bore_it_is_installed_in(tmp_path, capsys):
    """``bore --free-shape uniform`` (the issue's installed ring from its free shape; the
    command had only the circle): the pattern is designed for ``--bore``, and installed there
    the Euler beam gives back the uniform pattern, q = 2 Ft / D, with no light gap (docs/bore.md
    "A ring designed for a pattern gives it back": the paper section's thick-ring terms leave
    0.5 % here). A measured contour with ``--bore`` is installed (it was refused: "--bore is
    for a circle or a design")."""
    import numpy as np

    assert main(["bore", *RING, "--free-shape", "uniform", "--no-shear", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["inputs"]["free_shape"] == "uniform"
    res = doc["results"]
    q = np.asarray(res["curves"]["line_load_N_per_m"])
    q0 = 2.0 * res["tangential_force_N"] / 89e-3
    assert res["light_gaps"] == [] and np.all(np.abs(q / q0 - 1.0) < 1e-2)
    theta = np.linspace(0.2, 2 * np.pi - 0.2, 181)   # a measured circle with a gap
    contour = tmp_path / "c.csv"
    np.savetxt(contour, np.column_stack([np.degrees(theta), np.full(theta.size, 45.2)]),
               delimiter=",", header="# format: polar\n# units: mm\nangle_deg,r",
               comments="")
    assert main(["bore", "--section", "paper_table3", "--free-shape", str(contour),
                 "--bore", "89mm", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)["results"]
    assert len(res["light_gaps"]) == 2     # a circular free ring lifts off between tips and back


def test_a_conformability_limit_not_found_is_said_as_a_lower_bound(capsys):
    """The circle's order-2 trough: "no limit" before (the search had stopped at its
    extrapolation); now the lower bound solved without light, in text and --json."""
    assert main(["bore", *RING, "--conformability", "2"]) == 0
    out = capsys.readouterr().out
    assert "no limit" not in out and "trough >= " in out and "not searched" in out
    assert main(["bore", *RING, "--conformability", "2", "--json"]) == 0
    conf = json.loads(capsys.readouterr().out)["results"]["conformability_m"]["2"]
    assert conf["trough"] is None and conf["crest"] > 0
    assert 0 < conf["at_least"]["trough"] <= 8 * conf["dunaevsky"]
    assert "crest" not in conf["at_least"]
