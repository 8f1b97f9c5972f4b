import json
import math

import numpy as np
import pytest

from ringsuite import Material, RingsuiteError
from ringsuite.cli.main import main
from ringsuite.materials import material_entry, material_from, material_names
from ringsuite.units import length_scale, parse_quantity


def test_paper_defaults_are_table3():
    m = Material()
    assert (m.E, m.G, m.rho, m.nu) == (180e9, 69.8e9, 7850.0, 0.3)
    # the paper's G is not E/2(1+nu): record the difference so nobody "fixes" it silently
    assert m.G_isotropic == pytest.approx(69.23e9, rel=1e-3)


@pytest.mark.parametrize("field", ["E", "G", "rho"])
@pytest.mark.parametrize("bad", [-1.0, 0.0, float("nan"), float("inf")])
def test_bad_material_is_named(field, bad):
    with pytest.raises(RingsuiteError, match=field):
        Material(**{field: bad})


def test_units():
    assert length_scale("mm") == 1e-3
    assert length_scale(" MM ") == 1e-3
    with pytest.raises(RingsuiteError, match="unknown length units 'furlong'"):
        length_scale("furlong")


# --------------------------------------------------------------------------- the library


def test_library_entries_are_valid_and_cite_a_source():
    names = material_names()
    assert {"paper_steel", "grey_cast_iron", "ductile_iron", "nitrided_steel"} <= set(names)
    for n in names:
        entry = material_entry(n)
        assert entry["source"] and entry["description"]
        m = material_from(n)
        assert m.name == n and 50e9 < m.E < 300e9 and 6000 < m.rho < 9000
        if "G" not in entry:
            assert m.G == pytest.approx(m.E / (2 * (1 + m.nu)), rel=1e-15)
    assert material_from("paper_steel") == Material()  # the paper's Table 3, G as quoted


def test_overrides_and_the_shear_modulus_rule():
    steel = material_from(None)
    assert steel.with_overrides(rho=7800.0).G == 69.8e9  # E, nu unchanged: the quoted G stays
    assert steel.with_overrides(nu=0.3) is steel or steel.with_overrides(nu=0.3) == steel
    stiff = steel.with_overrides(E=200e9)
    assert stiff.G == pytest.approx(200e9 / 2.6) and stiff.name == "paper_steel (modified)"
    assert steel.with_overrides(E=200e9, G=80e9).G == 80e9
    with pytest.raises(RingsuiteError, match="did you mean grey_cast_iron"):
        material_from("grey_cast_irn")


@pytest.mark.parametrize(("text", "dim", "si"), [
    ("180GPa", "pressure", 180e9), ("180000 N/mm2", "pressure", 180e9),
    ("7.85g/cm3", "density", 7850.0), ("7850", "density", 7850.0),
    ("2kHz", "frequency", 2000.0), ("250ms", "time", 0.25), ("44.5mm", "length", 0.0445)])
def test_quantities_with_units(text, dim, si):
    assert parse_quantity(text, dim) == pytest.approx(si, rel=1e-15)


def test_quantity_errors_name_the_problem():
    with pytest.raises(RingsuiteError, match="'mm' in '3mm' is a length unit; the value is "
                                             "a pressure"):
        parse_quantity("3mm", "pressure")
    with pytest.raises(RingsuiteError, match="unknown pressure units 'psi'"):
        parse_quantity("3psi", "pressure")
    with pytest.raises(RingsuiteError, match="not finite"):
        parse_quantity("1e999", "time")


def _modes_json(capsys, *extra):
    assert main(["modes", "--section", "paper_rectangle", "--radius", "42.878mm", "--gap",
                 "12mm", "--modes", "4", "--json", *extra]) == 0
    return json.loads(capsys.readouterr().out)


def test_frequencies_scale_with_the_square_root_of_stiffness_over_density(capsys):
    """Invariant: E, G and rho scaled by one factor leave every frequency unchanged; E and
    G alone by 4 double them (the beam's frequencies are sqrt(stiffness/inertia))."""
    base = _modes_json(capsys)
    same = _modes_json(capsys, "--E", "360GPa", "--G", "139.6GPa", "--rho", "15700kg/m3")
    four = _modes_json(capsys, "--E", "720GPa", "--G", "279.2GPa")
    f0 = np.array([m["frequency_hz"] for m in base["results"]["modes"]])
    # to the eigen solver's round-off floor (about 1e-8 relative on the lowest mode)
    np.testing.assert_allclose([m["frequency_hz"] for m in same["results"]["modes"]], f0, rtol=1e-7)
    np.testing.assert_allclose([m["frequency_hz"] for m in four["results"]["modes"]], 2 * f0,
                               rtol=1e-7)
    assert base["material"]["name"] == "paper_steel" and base["material"]["G"] == 69.8e9


def test_material_option_is_the_library_entry(capsys):
    grey = _modes_json(capsys, "--material", "grey_cast_iron")
    assert grey["material"] == material_from("grey_cast_iron").to_dict()
    assert main(["modes", "--section", "paper_rectangle", "--radius", "42.878mm", "--gap",
                 "12mm", "--material", "unobtainium"]) == 2
    assert "unknown material 'unobtainium'" in capsys.readouterr().err


def test_properties_file_keys_are_checked(tmp_path, capsys):
    props = {"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12, "J": 1.051e-12}
    good = tmp_path / "good.json"
    good.write_text(json.dumps({**props, "material": "grey_cast_iron", "rho": 7000.0}))
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**props, "Rho": 2700.0}))
    args = ["modes", "--radius", "42.878mm", "--gap", "12mm", "--json", "--props"]
    assert main([*args, str(good)]) == 0
    mat = json.loads(capsys.readouterr().out)["material"]
    assert mat["rho"] == 7000.0 and mat["E"] == material_from("grey_cast_iron").E
    assert main([*args, str(bad)]) == 2
    err = capsys.readouterr().err
    assert "unknown key(s) 'Rho' (did you mean 'rho'?)" in err


def test_material_names_ignore_case_hyphens_and_spaces():
    grey = material_from("grey_cast_iron")
    assert material_from("grey-cast-iron") == grey
    assert material_from("  Grey cast iron ") == grey


RING = ["--section", "paper_rectangle", "--radius", "42.878mm", "--gap", "12mm"]


def _json(capsys, *argv):
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("command", [
    ["modes", *RING, "--modes", "4"],
    ["fea", *RING, "--modes", "4", "--mesh", "coarse", "--no-estimate"],
])
def test_material_change_scales_frequencies_as_sqrt_e_over_rho(capsys, command):
    """At fixed geometry, grey cast iron against steel with grey iron's Poisson ratio (so
    G/E is the same, E/2(1+ν), in both): every frequency scales by √(E ρ_s / (E_s ρ))."""
    grey = _json(capsys, *command, "--material", "grey-cast-iron")
    ref = _json(capsys, *command, "--material", "paper_steel", "--nu", "0.26")
    g, s = grey["material"], ref["material"]
    assert g["name"] == "grey_cast_iron" and g["G"] == pytest.approx(g["E"] / 2.52)
    assert s["G"] == pytest.approx(s["E"] / 2.52)
    scale = math.sqrt(g["E"] * s["rho"] / (s["E"] * g["rho"]))
    fg = np.array([m["frequency_hz"] for m in grey["results"]["modes"]])
    fs = np.array([m["frequency_hz"] for m in ref["results"]["modes"]])
    np.testing.assert_allclose(fg, scale * fs, rtol=1e-7)


def test_every_ring_command_takes_the_material(capsys, tmp_path):
    """sweep and compare record the library entry they were given (name and values)."""
    grey = material_from("grey_cast_iron").to_dict()
    sweep = _json(capsys, "sweep", *RING, "--material", "grey-cast-iron", "--duration", "0.5s",
                  "--out", str(tmp_path / "s.h5"))
    assert sweep["material"] == grey
    compare = _json(capsys, "compare", *RING, "--material", "Grey cast iron", "--modes", "2",
                    "--mesh", "coarse")
    assert compare["material"]["name"] == "grey_cast_iron"
    assert compare["material"]["E"] == grey["E"] and compare["material"]["rho"] == grey["rho"]
