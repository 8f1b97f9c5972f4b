"""The ``ringsuite section`` command."""

import json

import pytest

from ringsuite.cli.main import main
from ringsuite.section import PROPERTY_KEYS
from tests.paths import LIBRARY


def test_json_output_has_interface_keys(capsys):
    assert main(["section", str(LIBRARY / "paper_rectangle.json"), "--json", "--rtol", "1e-5"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(PROPERTY_KEYS) <= set(data)
    assert data["area"] == pytest.approx(3.244e-3 * 1.067e-3, rel=1e-12)
    assert len(data["centroid"]) == 2 and len(data["shear_centre"]) == 2
    # the warping analysis's Γ and shear areas: positive, and A_s below A
    assert 0 < data["shear_area_z"] < data["shear_area_y"] < data["area"]
    assert data["Gamma"] > 0


def test_table_shows_gamma_and_shear_areas(capsys):
    assert main(["section", str(LIBRARY / "paper_rectangle.json"), "--rtol", "1e-4"]) == 0
    out = capsys.readouterr().out
    assert "warping constant Gamma" in out and "mm⁶" in out
    assert "shear area y (radial)" in out and "shear area z (axial)" in out


def test_table_prints_what_the_method_determines(capsys):
    """The rectangle, symmetric about both axes through its centroid: Iyz = 0 and the shear
    centre at the centroid (closed forms). Their computed values are round-off (Iyz 3e-17
    mm⁴, y_alpha 2e-9 mm: the table printed them so) and the table shows zeros; J to the
    digits its error estimate determines (the JSON keeps the SI values)."""
    assert main(["section", str(LIBRARY / "paper_rectangle.json"), "--rtol", "1e-4"]) == 0
    rows = {line[:31].strip(): line[31:].strip() for line in
            capsys.readouterr().out.splitlines()[1:]}
    assert rows["Iyz = ∫yz dA"] == "+0.000000  mm⁴"
    alpha, unit = rows["y_alpha, z_alpha"].rsplit(maxsplit=1)
    assert unit == "mm" and [float(v) for v in alpha.strip("()").split(",")] == [0.0, 0.0]
    assert "e-" not in alpha
    assert rows["centroid (y, z)"] == "(1.622000, 0.533500)  mm"
    assert "e-" not in rows["shear coupling"]
    j, unit = rows["torsion constant J"].split()
    assert unit == "mm⁴" and len(j.split(".")[1]) < 7      # rtol 1e-4: fewer decimals


def test_table_output_and_units_flag(capsys):
    bevel = str(LIBRARY / "internal_bevel.csv")
    assert main(["section", bevel, "--units", "mm", "--rtol", "1e-4"]) == 0
    out = capsys.readouterr().out
    assert "torsion constant J" in out and "mm⁴" in out
    # --units m reads the same numbers as metres: area 1e6 times larger
    assert main(["section", str(LIBRARY / "internal_bevel.csv"), "--units", "m", "--json",
                 "--rtol", "1e-3"]) == 0
    big = json.loads(capsys.readouterr().out)
    assert big["area"] == pytest.approx(3.356348, rel=1e-6)


def test_plot_writes_png(tmp_path, capsys):
    out = tmp_path / "napier-section.png"
    assert main(["section", str(LIBRARY / "napier.svg"), "--plot", str(tmp_path / "napier"),
                 "--rtol", "1e-4"]) == 0
    assert out.stat().st_size > 10_000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"matplotlib" not in out.read_bytes()     # saved the one way: no version chunk


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["section", str(LIBRARY / "paper_rectangle.json"), "--units", "furlong"],
         "unknown length units"),
        (["section", "nonexistent.json"], "file not found"),
        (["section", "pyproject.toml"], "unknown section file type"),
    ],
)
def test_errors_exit_2(capsys, args, message):
    assert main(args) == 2
    assert message in capsys.readouterr().err
