"""``ringsuite free-shape``: the design quantities, the JSON layout, the inverse from a
contour file, the figures."""

import json
import math

import numpy as np
import pytest

from ringsuite.cli.main import main

FS = ["free-shape", "--section", "paper_table3", "--bore", "89mm"]


def _json(capsys, *argv):
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_three_load_levels_give_one_design(capsys):
    """--free-gap, then --ft and --p0 of its answer, give the same ring back."""
    a = _json(capsys, *FS, "--closed-gap", "0.3mm", "--free-gap", "11.92mm")
    assert a["command"] == "free-shape" and a["ring"] is None
    assert a["material"]["E"] == 180e9 and a["inputs"]["free_gap_m"] == pytest.approx(11.92e-3)
    r = a["results"]
    assert r["mode"] == "design" and r["free_gap_m"] == pytest.approx(11.92e-3, rel=1e-9)
    b = _json(capsys, *FS, "--closed-gap", "0.3mm", "--ft", f"{r['tangential_force_N']!r}N")
    c = _json(capsys, *FS, "--closed-gap", "0.3mm", "--p0", f"{r['p0_Pa']!r}Pa")
    for doc in (b, c):
        assert doc["results"]["free_gap_m"] == pytest.approx(11.92e-3, rel=1e-9)
    # p0 = 2 Ft / (D h1), h1 the section's axial height
    assert r["p0_Pa"] == pytest.approx(2 * r["tangential_force_N"] / (0.089 * r["axial_height_m"]))
    inst = r["installed"]
    assert len(inst["angle_deg"]) == len(inst["line_load_N_per_m"]) > 300
    assert set(a["timings_s"]) == {"design", "total"}


def test_the_bore_may_be_given_as_the_ring_radius(capsys):
    """--radius 44.5mm --radius-is outer is the 89 mm bore; a centroid radius adds e."""
    a = _json(capsys, *FS, "--closed-gap", "0.3mm", "--ft", "8N")["results"]
    base = ["free-shape", "--section", "paper_table3", "--closed-gap", "0.3mm", "--ft", "8N"]
    b = _json(capsys, *base, "--radius", "44.5mm", "--radius-is", "outer")
    assert b["inputs"]["bore_m"] == pytest.approx(0.089, rel=1e-15)
    assert b["inputs"]["radius_is"] == "outer"
    c = _json(capsys, *base, "--radius", f"{a['radius_closed_m']!r}")
    assert c["inputs"]["bore_m"] == pytest.approx(0.089, rel=1e-12)
    assert b["results"]["free_gap_m"] == pytest.approx(a["free_gap_m"], rel=1e-12)


def test_the_table_names_every_design_quantity(capsys):
    assert main([*FS, "--closed-gap", "0.3mm", "--free-gap", "11.92mm",
                 "--pattern", "fourier:c2=-0.336"]) == 0
    out = capsys.readouterr().out
    for words in ("free gap m (running face)", "tangential force Ft", "p0", "ovality free",
                  "flexible band", "largest bending stress", "curvature, back vs tips",
                  "fourier:c2=-0.336"):
        assert words in out, words


def test_a_contour_file_gives_the_pattern_back(tmp_path, capsys):
    """Write the design's running face at 1° (no noise), read it with --contour: the same
    closed gap, Ft and a flat line load (the uniform design)."""
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import UNIFORM
    from ringsuite.section import library_section

    sec = DesignSection.from_section(library_section("paper_table3"))
    d = design_free_shape(0.089, 0.3e-3, UNIFORM, sec, 180e9, free_gap=11.92e-3)
    s = np.linspace(0, d.free_shape.length, 20001)
    face = d.free_shape.offset_points(s, sec.outer)
    ang = np.unwrap(np.arctan2(face[:, 1], face[:, 0]))
    psi = np.concatenate([[ang[0]], np.radians(np.arange(math.ceil(math.degrees(ang[0])),
                                                         math.degrees(ang[-1]))), [ang[-1]]])
    r = np.interp(psi, ang, np.hypot(face[:, 0], face[:, 1]))
    f = tmp_path / "face.csv"
    f.write_text("# format: polar\n# units: mm\n" + "".join(
        f"{math.degrees(p):.8f},{x * 1e3:.9f}\n" for p, x in zip(psi, r, strict=True)))
    doc = _json(capsys, *FS, "--contour", str(f))
    res = doc["results"]
    assert res["mode"] == "contour" and res["contour"]["points"] == psi.size
    assert res["closed_gap_m"] == pytest.approx(0.3e-3, rel=1e-4)
    assert res["tangential_force_N"] == pytest.approx(d.tangential_force, rel=1e-3)
    q = np.array(res["installed"]["line_load_N_per_m"])
    assert np.abs(q / d.mean_line_load - 1).max() < 0.02


def test_plots_are_written(tmp_path, capsys):
    prefix = tmp_path / "fs"
    assert main([*FS, "--closed-gap", "0.3mm", "--ft", "8N", "--plot", str(prefix)]) == 0
    assert (tmp_path / "fs-free-shape.png").stat().st_size > 0
    assert (tmp_path / "fs-pattern.png").stat().st_size > 0


def test_a_contour_of_the_bore_prints_no_round_off(tmp_path, capsys):
    """The bore's own circle written to 1 nm: Ft 0 N, q 0 within what the contour resolves,
    no "lifts off" (before: Ft -1.5213e-08 N, q -8.3e-07 .. 0.00024728 N/m "(negative: the
    ring lifts off there)"); --json gives 0.0 and the resolutions beside them."""
    psi = np.linspace(0.15, 2 * math.pi - 0.15, 201)
    f = tmp_path / "circle.csv"
    np.savetxt(f, np.column_stack([44.5 * np.cos(psi), 44.5 * np.sin(psi)]), delimiter=",",
               fmt="%.6f", header="format: cartesian\nunits: mm")
    assert main([*FS, "--contour", str(f)]) == 0
    out = capsys.readouterr().out
    assert "Ft 0 N, p0 0 MPa" in out and "line load q: 0 everywhere within" in out
    assert "lifts off" not in out and "moments at the tips 0, 0 N m" in out
    res = _json(capsys, *FS, "--contour", str(f))["results"]
    assert res["tangential_force_N"] == 0.0 and res["p0_Pa"] == 0.0
    assert set(res["installed"]["line_load_N_per_m"]) == {0.0}
    assert 0 < res["resolution"]["tangential_force_N"] < 1e-5


def test_a_closed_gap_of_zero_removes_no_first_harmonic(capsys):
    """The uniform pattern closing to no gap is in equilibrium as it is: the first harmonic
    removed is 0 (printed "1.34e-14 %" before), the paper's 0.3 mm gap needs 0.215 %."""
    import re

    for gap, share in (("0mm", "0"), ("0.3mm", "0.215")):
        assert main([*FS, "--closed-gap", gap, "--ft", "10N"]) == 0
        line = next(ln for ln in capsys.readouterr().out.splitlines() if "first harmonic" in ln)
        assert re.fullmatch(rf"\s*first harmonic removed\s+{re.escape(share)}  % of the mean",
                            line), line
