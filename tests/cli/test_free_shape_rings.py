"""``--free-shape`` on ``modes``, ``fea`` and ``compare``: the ring designed for a pressure
pattern (or read from a contour), recorded in the JSON, and its bad combinations.

Expected values come from the library called directly (the design, then the beam or the
solid of that ring): the CLI must build the same ring from the same words (the bore from
``--radius``, the free gap from ``--gap``) and record it.
"""

import json
import math

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.cli.main import main
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section
from ringsuite.solid.modes import solid_modes
from ringsuite.units import parse_length

PAPER = ["--section", "paper_table3", "--radius", "44.5mm", "--radius-is", "outer",
         "--gap", "12mm"]


def _circle(section=None) -> Ring:
    return Ring.from_section(section or library_section("paper_table3"), 44.5e-3, 12e-3,
                             radius_is="outer")


def _json(capsys, argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_modes_of_the_ring_made_with_a_free_shape_and_the_record(capsys):
    doc = _json(capsys, ["modes", *PAPER, "--free-shape", "fourier:c2=-0.336",
                         "--bc", "clamped-free", "--modes", "4"])
    circle = _circle()
    ring = circle.with_free_shape("fourier:c2=-0.336", 0.3e-3)   # the study keys' ring
    ref = solve_modes(build_model(ring, "clamped-free"), 4).frequencies_hz
    got = [m["frequency_hz"] for m in doc["results"]["modes"]]
    np.testing.assert_allclose(got, ref, rtol=1e-12)
    fs = doc["ring"]["free_shape"]
    assert fs == json.loads(json.dumps(ring.free_shape.to_dict()))
    # the circle's developed length and its running-face free gap (the chord), kept
    e = DesignSection.from_section(library_section("paper_table3")).outer
    assert doc["ring"]["length_m"] == pytest.approx(circle.length, rel=1e-9)
    assert ring.free_shape.gap(e) == pytest.approx(
        2 * (circle.radius + e) * math.sin(6e-3 / circle.radius), rel=1e-6)
    assert doc["ring"]["radius_m"] == pytest.approx(fs["equivalent_radius_m"], rel=1e-12)
    assert doc["inputs"]["free_shape"] == "fourier:c2=-0.336"
    assert doc["inputs"]["closed_gap_m"] is None and doc["inputs"]["bore_m"] is None
    # the shape changes the frequencies (against the circle's, same length)
    plain = _json(capsys, ["modes", *PAPER, "--bc", "clamped-free", "--modes", "4"])
    assert plain["ring"]["free_shape"] is None and plain["inputs"]["free_shape"] is None
    f0 = [m["frequency_hz"] for m in plain["results"]["modes"]]
    assert np.abs(np.array(got) / f0 - 1).max() > 5e-3


def test_bore_and_closed_gap_make_the_design_of_that_bore(capsys):
    """--bore D, --closed-gap s1: the ring closed in D, its centroid line inextensible, is
    (D/2 − e)(2π − 2 asin(s1/D)) long (e the centroid-to-running-face distance)."""
    doc = _json(capsys, ["modes", *PAPER, "--free-shape", "uniform", "--bore", "89mm",
                         "--closed-gap", "0.5mm", "--modes", "2"])
    e = DesignSection.from_section(library_section("paper_table3")).outer
    L = (44.5e-3 - e) * (2 * math.pi - 2 * math.asin(0.5 / 89))
    assert doc["ring"]["length_m"] == pytest.approx(L, rel=1e-9)
    assert doc["inputs"]["bore_m"] == pytest.approx(89e-3)
    assert doc["inputs"]["closed_gap_m"] == pytest.approx(0.5e-3)


def test_fea_solves_the_solid_along_the_free_shape(capsys):
    argv = ["fea", "--rect", "3.244mm", "1.067mm", *PAPER[2:], "--free-shape", "uniform",
            "--bc", "clamped-free", "--modes", "3", "--mesh", "coarse", "--no-estimate"]
    doc = _json(capsys, argv)
    rect = Section.rectangle(parse_length("3.244mm"), parse_length("1.067mm"))
    ring = _circle(rect).with_free_shape("uniform", 0.3e-3)
    ref = solid_modes(ring, "clamped-free", 3, mesh="coarse").frequencies_hz
    np.testing.assert_allclose([m["frequency_hz"] for m in doc["results"]["modes"]], ref,
                               rtol=1e-9)
    assert doc["ring"]["free_shape"]["source"] == "design uniform"
    assert main(argv) == 0      # the text table
    assert "equivalent circle of the free shape" in capsys.readouterr().out


def test_compare_pairs_beam_and_solid_of_the_free_shape(capsys):
    argv = ["compare", "--section", "paper_rectangle", *PAPER[2:], "--free-shape",
            "fourier:c2=0.336", "--mesh", "coarse", "--modes", "4"]
    doc = _json(capsys, argv)
    pairs = doc["results"]["pairs"]
    assert [p["mode"] for p in pairs] == [1, 2, 3, 4]
    for p in pairs:   # the coarse solid (1125 DOF) within 2 %, the frames alike
        assert p["mac"] > 0.99 and abs(p["difference"]) < 0.02
    assert doc["ring"]["free_shape"]["source"] == "design fourier:c2=0.336"


def _ring(section, pattern, bore=89e-3) -> Ring:
    """The paper's design: 89 mm bore, closed gap 0.3 mm, free gap 11.92 mm."""
    d = design_free_shape(bore, 0.3e-3, pattern, DesignSection.from_section(section),
                          Material().E, free_gap=11.92e-3)
    return Ring.from_section(section, None, None, free_shape=d.free_shape)


def _write_contour(path, ring, outer):
    """The running face of ``ring``'s free shape at 1° steps, cartesian, mm."""
    fs = ring.free_shape
    s = np.linspace(0.0, fs.length, round(math.degrees(fs.turning)) + 1)
    pts = fs.offset_points(s, outer) * 1e3
    path.write_text("# format: cartesian\n# units: mm\nx, y\n"
                    + "\n".join(f"{x:.6f}, {y:.6f}" for x, y in pts) + "\n")


def test_a_contour_file_gives_the_ring_of_the_design_that_drew_it(tmp_path, capsys):
    sec = library_section("paper_table3")
    ring = _ring(sec, UNIFORM)
    path = tmp_path / "face.csv"
    _write_contour(path, ring, DesignSection.from_section(sec).outer)
    doc = _json(capsys, ["modes", "--section", "paper_table3", "--free-shape", str(path),
                         "--bc", "clamped-free", "--modes", "4"])
    ref = solve_modes(build_model(ring, "clamped-free"), 4).frequencies_hz
    # the contour is smoothed (a Chebyshev fit of r(ψ), 1 µm rounding): the same ring to 1e-4
    np.testing.assert_allclose([m["frequency_hz"] for m in doc["results"]["modes"]], ref,
                               rtol=1e-4)
    assert doc["ring"]["free_shape"]["source"] == "contour face.csv"
    assert doc["ring"]["length_m"] == pytest.approx(ring.length, rel=1e-5)


BAD = [
    (["--bc", "closed"], ["--free-shape", "--bc closed"]),
    (["--formulation", "paper"], ["--free-shape", "--formulation paper"]),
    (["--discretisation", "fd"], ["--free-shape", "--discretisation fd"]),
]


@pytest.mark.parametrize("argv, words", [
    *[(["modes", *PAPER, "--free-shape", "uniform", *extra], w) for extra, w in BAD],
    (["fea", *PAPER, "--free-shape", "uniform", "--bc", "closed"], ["--bc closed"]),
    (["compare", *PAPER, "--free-shape", "uniform", "--bc", "closed"], ["--bc closed"]),
    (["modes", "--props", "p.json", *PAPER[2:], "--free-shape", "uniform"],
     ["--free-shape", "--section", "--props"]),
    (["modes", *PAPER[:6], "--free-shape", "uniform"], ["--gap", "required"]),
    (["modes", *PAPER, "--bore", "89mm"], ["--bore", "--free-shape"]),
    (["modes", *PAPER, "--closed-gap", "0.3mm"], ["--closed-gap", "--free-shape"]),
    (["modes", "--section", "paper_table3", "--gap", "12mm"], ["--radius", "required"]),
    (["modes", *PAPER, "--free-shape", "fourier:c2=x"], ["c2", "'x'"]),
    (["modes", *PAPER, "--free-shape", "none.csv"], ["none.csv"]),
    (["modes", *PAPER, "--free-shape", "uniform", "--contour-units", "mm"],
     ["--contour-units", "contour"]),
    (["modes", "--section", "paper_table3", "--free-shape", "face.csv", "--gap", "12mm"],
     ["contour", "--gap"]),
], ids=["closed", "paper", "fd", "fea-closed", "compare-closed", "props", "no-gap",
        "bore-alone", "closed-gap-alone", "no-radius", "bad-pattern", "no-file",
        "contour-units", "contour-and-gap"])
def test_bad_combinations_are_one_error_line(argv, words, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "p.json").write_text('{"area": 1e-6, "Iyy": 1e-13, "Izz": 1e-12, "J": 1e-13}')
    _write_contour(tmp_path / "face.csv", _ring(library_section("paper_table3"), UNIFORM),
                   DesignSection.from_section(library_section("paper_table3")).outer)
    assert main(argv) == 2
    err = capsys.readouterr().err
    errors = [ln for ln in err.splitlines() if "error:" in ln]
    assert len(errors) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in errors[0], (w, errors[0])


def test_sweep_drives_the_ring_made_with_a_free_shape(capsys, tmp_path):
    """sweep --free-shape sweeps the free-shape ring: its natural frequencies below the band's
    end are those of `modes --free-shape --bc clamped-free` (the same ring, one reading),
    not the circle's; the store records the free shape."""
    argv = [*PAPER, "--free-shape", "uniform"]
    modes = _json(capsys, ["modes", *argv, "--bc", "clamped-free"])
    f_modes = [m["frequency_hz"] for m in modes["results"]["modes"]]
    out = tmp_path / "s.h5"
    sweep = _json(capsys, ["sweep", *argv, "--duration", "1s", "--out", str(out)])
    nat = sweep["results"]["natural_frequencies_hz"]
    np.testing.assert_allclose(nat, [f for f in f_modes if f <= 100.0], rtol=1e-6)
    circle = _json(capsys, ["modes", *PAPER, "--bc", "clamped-free"])
    assert abs(circle["results"]["modes"][0]["frequency_hz"] / nat[0] - 1) > 1e-3
    assert sweep["ring"]["free_shape"]["source"] == "design uniform"
    from ringsuite.study.store import open_study

    case = next(iter(open_study(out).cases.values()))
    assert case.result.attrs["free_shape"].value == "design uniform"
