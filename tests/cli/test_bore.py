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
