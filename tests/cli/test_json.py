"""One JSON layout (docs/cli_json.md): ``modes``, ``fea``, ``sweep`` (and ``compare``) print
the same top-level keys, echo their inputs in SI with units in the key names, and
every command has ``--json``."""

import json

import pytest

from ringsuite.cli.main import COMMAND_MODULES, build_parser, main

LAYOUT = {"command", "inputs", "ring", "material", "results", "timings_s"}
GEO = ["--section", "paper_rectangle", "--radius", "44.5mm", "--radius-is", "outer",
       "--gap", "12mm"]


def _json(capsys, *argv):
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_modes_fea_sweep_share_one_layout(tmp_path, capsys):
    docs = {
        "modes": _json(capsys, "modes", *GEO, "--modes", "3"),
        "fea": _json(capsys, "fea", *GEO, "--modes", "3", "--mesh", "coarse",
                     "--no-estimate"),
        "sweep": _json(capsys, "sweep", *GEO, "--duration", "500ms",
                       "--out", str(tmp_path / "s.h5")),
    }
    r_centroid = 44.5e-3 - 3.244e-3 / 2     # paper_rectangle is 3.244 mm wide radially
    for command, doc in docs.items():
        assert set(doc) == LAYOUT, command
        assert doc["command"] == command
        # the inputs as typed (44.5mm outer), the ring as built (centroid radius)
        assert doc["inputs"]["radius_m"] == pytest.approx(44.5e-3, rel=1e-12)
        assert doc["inputs"]["radius_is"] == "outer" and doc["inputs"]["gap_m"] == 12e-3
        assert doc["ring"]["radius_m"] == pytest.approx(r_centroid, rel=1e-12)
        assert doc["ring"]["section"] == "paper_rectangle"
        assert doc["material"]["name"] == "paper_steel"
        assert doc["timings_s"]["total"] > 0
    assert docs["sweep"]["timings_s"]["integrator"] <= docs["sweep"]["timings_s"]["total"]
    assert docs["sweep"]["inputs"]["duration_s"] == 0.5
    # the sweep's clamped-free modes below 100 Hz are `modes --bc clamped-free`'s
    cf = _json(capsys, "modes", *GEO, "--modes", "3", "--bc", "clamped-free")
    below = [m["frequency_hz"] for m in cf["results"]["modes"] if m["frequency_hz"] <= 100]
    assert docs["sweep"]["results"]["natural_frequencies_hz"] == pytest.approx(below, rel=1e-6)


def test_every_command_has_json():
    parser = build_parser(None)
    sub = next(a for a in parser._actions if a.dest == "command")
    for name in COMMAND_MODULES:
        options = {o for a in sub.choices[name.replace("_", "-")]._actions
                   for o in a.option_strings}
        assert "--json" in options, name


def test_sweep_writes_into_the_current_folder_by_default(tmp_path, monkeypatch, capsys):
    """`sweep` without --out writes ./sweep.h5, never into the tracked results/."""
    monkeypatch.chdir(tmp_path)
    doc = _json(capsys, "sweep", *GEO, "--duration", "200ms")
    assert doc["inputs"]["out"] == "sweep.h5" and doc["results"]["store"] == "sweep.h5"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep.h5"]
