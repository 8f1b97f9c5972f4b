"""``ringsuite bore`` end to end: the JSON layout, the plots, the conformability."""

import json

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
