"""End-to-end checks of ``ringsuite modes`` (values checked against the library and
closed forms elsewhere; here: the CLI contract, units and errors)."""

import json
import math

import numpy as np
import pytest

from ringsuite.cli.main import main
from ringsuite.units import parse_length
from tests.paths import LIBRARY


@pytest.fixture
def props(tmp_path):
    p = tmp_path / "props.json"
    # the paper's Table 3 properties, plus a key the command must ignore
    p.write_text(json.dumps({"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12,
                             "J": 1.051e-12, "centroid": [0, 0]}))
    return p


def run_json(capsys, *argv):
    assert main(["modes", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_schema_and_rigid_modes(props, capsys):
    out = run_json(capsys, "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                   "--modes", "5")
    assert out["results"]["rigid_body_modes"] == 6
    assert len(out["results"]["modes"]) == 5
    f = [m["frequency_hz"] for m in out["results"]["modes"]]
    assert f == sorted(f) and f[0] > 1.0
    assert out["results"]["model"] == "beam"
    assert out["results"]["kind_rule"] == "strain energy"
    assert out["results"]["n_dof"] > 0 and out["ring"]["radius_m"] == pytest.approx(0.0445)
    for m in out["results"]["modes"]:
        assert m["kind"] in ("in-plane", "out-of-plane")
        assert sum(m["fractions"][k] for k in ("radial", "tangential", "axial", "twist")) \
            == pytest.approx(1.0)
        strain = m["extras"]["strain_energy"]
        assert sum(strain[k] for k in ("extension", "bending_in_plane",
                                       "bending_out_of_plane", "twist", "clamp")) \
            == pytest.approx(1.0)
        # the kind follows the strain energy (see kind_rule)
        assert (m["kind"] == "in-plane") == (strain["in_plane"] >= strain["out_of_plane"])


def test_units_on_lengths_are_honoured(props, capsys):
    a = run_json(capsys, "--props", str(props), "--radius", "44.5mm", "--gap", "10mm")
    b = run_json(capsys, "--props", str(props), "--radius", "0.0445", "--gap", "0.01")
    assert a["results"]["modes"][0]["frequency_hz"] == pytest.approx(
        b["results"]["modes"][0]["frequency_hz"], rel=1e-12)


def test_paper_formulation_table4_from_cli(props, capsys):
    L = 0.26225  # the developed length of tests/beam/test_model.py::test_..._table4
    gap = 2 * math.pi * 0.0445 - L
    out = run_json(capsys, "--props", str(props), "--radius", "0.0445", "--gap", str(gap),
                   "--formulation", "paper", "--modes", "2")
    assert [round(m["frequency_hz"], 1) for m in out["results"]["modes"]] == [77.2, 212.8]


def test_clamped_free_has_no_rigid_modes_and_springs_parse(props, capsys):
    out = run_json(capsys, "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                   "--bc", "clamped-free", "--clamp-springs", "w=1e3,rot_r=inf")
    assert out["results"]["rigid_body_modes"] == 0
    rigid = run_json(capsys, "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                     "--bc", "clamped-free")
    assert out["results"]["modes"][0]["frequency_hz"] < rigid["results"]["modes"][0]["frequency_hz"]


def test_plot_is_written(props, tmp_path, capsys):
    png = tmp_path / "m-modes.png"
    assert main(["modes", "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                 "--plot", str(tmp_path / "m")]) == 0
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv,message", [
    (["--radius", "44.5mm", "--gap", "300mm"], "circumference"),
    (["--radius=-1mm", "--gap", "1mm"], "--radius must be positive"),
    (["--radius", "44.5 furlongs", "--gap", "1mm"], "unknown length units"),
    (["--radius", "44.5mm", "--gap", "10mm", "--nodes", "1"], "at least 2 elements"),
    (["--radius", "44.5mm", "--gap", "10mm", "--clamp-springs", "u"], "key=value"),
])
def test_bad_input_gives_clear_error(props, capsys, argv, message):
    assert main(["modes", "--props", str(props), *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and message in err


def test_bad_props_file(tmp_path, capsys):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"area": 1e-6, "Iyy": 1e-13}))
    assert main(["modes", "--props", str(p), "--radius", "44.5mm", "--gap", "1mm"]) == 2
    assert "missing required key(s) Izz, J" in capsys.readouterr().err
    p.write_text("{not json")
    assert main(["modes", "--props", str(p), "--radius", "44.5mm", "--gap", "1mm"]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_parse_length():
    assert parse_length("44.5mm") == pytest.approx(0.0445)
    assert parse_length("1e-2 m") == pytest.approx(0.01)
    assert parse_length("3", default_units="mm") == pytest.approx(0.003)


def test_modes_from_a_section_drawing_and_a_library_name(capsys):
    """--section takes a drawing or a shipped name; --radius-is outer uses its extent."""

    from ringsuite.beam.model import build_model
    from ringsuite.beam.modes import solve_modes
    from ringsuite.ring import BeamSection, Ring
    from ringsuite.section import library_section, section_properties

    by_file = run_json(capsys, "--section", str(LIBRARY / "keystone.dxf"),
                       "--radius", "44.5mm", "--radius-is", "outer", "--gap", "12mm")
    by_name = run_json(capsys, "--section", "keystone", "--radius", "44.5mm",
                       "--radius-is", "outer", "--gap", "12mm")
    sec = library_section("keystone")
    props = section_properties(sec)
    R = 44.5e-3 - (sec.outer[:, 0].max() - props.centroid[0])
    ref = solve_modes(build_model(Ring(BeamSection.from_properties(props), radius=R,
                                       gap=12e-3)), 3).frequencies_hz
    for out in (by_file, by_name):
        got = [m["frequency_hz"] for m in out["results"]["modes"][:3]]
        np.testing.assert_allclose(got, ref, rtol=1e-6)


def test_text_table_prints_kinetic_shares_that_add_up(capsys):
    """The text table shows the kinetic shares (never negative, unlike strain-energy
    splits of a coupled section), one row per mode, each summing to 1 (to print rounding)."""
    assert main(["modes", "--section", "l_headland", "--radius", "44.5mm", "--radius-is",
                 "outer", "--gap", "12mm", "--modes", "4"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()
            if line.strip()[:1].isdigit()]
    assert len(rows) == 4
    for r in rows:
        shares = [float(x) for x in r[-4:]]
        assert all(0.0 <= s <= 1.0 for s in shares) and abs(sum(shares) - 1.0) < 2e-3


def test_shear_is_the_default_softens_and_is_echoed(capsys, props):
    """The default beam is shear-deformable (a drawn section has shear areas), every mode
    at or below the Euler-Bernoulli one (--no-shear), the resolved choice echoed in inputs;
    a properties file without shear areas gets the classical beam by default (echoed), and
    an explicit --shear on it, or with the paper formulation, is refused by name."""
    geo = ["--section", "l_headland", "--radius", "42.878mm", "--gap", "11.92mm",
           "--bc", "clamped-free", "--modes", "6"]
    eb = run_json(capsys, *geo, "--no-shear")
    sh = run_json(capsys, *geo)
    assert run_json(capsys, *geo, "--shear")["results"]["modes"] == sh["results"]["modes"]
    assert sh["inputs"]["shear"] is True and eb["inputs"]["shear"] is False
    f_eb = np.array([m["frequency_hz"] for m in eb["results"]["modes"]])
    f_sh = np.array([m["frequency_hz"] for m in sh["results"]["modes"]])
    assert np.all(f_sh < f_eb) and np.all(f_sh > 0.99 * f_eb)
    plain = run_json(capsys, "--props", str(props), "--radius", "44.5mm", "--gap", "10mm")
    assert plain["inputs"]["shear"] is False
    assert main(["modes", "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                 "--shear"]) == 2
    assert "shear areas" in capsys.readouterr().err
    assert main(["modes", *geo, "--formulation", "paper", "--shear"]) == 2
    assert "paper formulation" in capsys.readouterr().err
    paper = run_json(capsys, *geo, "--formulation", "paper")
    assert paper["inputs"]["shear"] is False


def test_the_header_names_the_clamp_the_model_has(capsys):
    """Clamp springs change the frequencies, so the header says so (it said '(clamped arc
    5 mm, rigid)' over a clamp on springs, and nothing for springs alone)."""
    base = ["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm",
            "--bc", "clamped-free", "--modes", "1"]
    heads = {}
    for name, extra in (("none", []), ("springs", ["--clamp-springs", "w=1e3"]),
                        ("arc", ["--clamp-arc", "5mm", "--clamp-springs", "u=1e3"])):
        assert main([*base, *extra]) == 0
        out = capsys.readouterr().out.splitlines()
        heads[name] = (out[0], float(out[-1].split()[1]))
    assert "springs" not in heads["none"][0]
    assert "(clamp springs w=1e3)" in heads["springs"][0]
    assert "(clamped arc 5 mm, clamp springs u=1e3 at its end)" in heads["arc"][0]
    assert heads["springs"][1] < heads["none"][1]  # an axially soft clamp: a lower first mode
