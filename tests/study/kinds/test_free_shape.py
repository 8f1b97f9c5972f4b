"""The ``beam_modes`` kind with a free shape (issue 21), and the ``free_shape`` renderer.

Expected values: the ring a free shape replaces keeps its developed length and its
running-face free gap (by construction, checked through the store), and the thin-ring
closed form of the curvature variation of a uniform pressure, Δκ/κ = 2 m / (3π R)
(M at the back 2 q R², m = 3π q R⁴ / (E I)).
"""

import math

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.report.free_shape import render_free_shape
from ringsuite.section import library_section
from ringsuite.section.geometry import outer_to_centroid
from ringsuite.study.file import parse_study
from tests.study.kinds._studies import run_study_text

R, GAP = 42.878e-3, 11.86e-3

STUDY = f"""
[study]
name = "fs"
kinds = ["beam_modes"]
renderer = "free_shape"
[defaults]
section = "paper_table3"
R = {R}
gap = {GAP}
n_modes = 6
""" + "".join(f"""
[[case]]
id = "{name}-{bc}"
kind = "beam_modes"
bc = "{bc}"
free_shape = "{shape}"
""" for name, shape in (("circle", ""), ("uniform", "uniform")) for bc in ("free-free",
                                                                           "clamped-free"))


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return run_study_text(tmp_path_factory, STUDY, "fs")


def test_the_free_shape_ring_keeps_the_length_and_the_free_gap(store):
    circle = store.cases["circle-free-free"].result.attrs
    shaped = store.cases["uniform-free-free"].result.attrs
    assert circle["free_shape"].value == "circle"
    assert shaped["free_shape"].value == "design uniform"
    assert shaped["length"].value == pytest.approx(circle["length"].value, rel=1e-12)
    e = outer_to_centroid(library_section("paper_table3"))
    chord = 2 * (R + e) * math.sin(GAP / (2 * R))
    assert shaped["free_gap_running_face"].value == pytest.approx(chord, rel=1e-9)


def test_uniform_pressure_curvature_variation_matches_thin_ring_theory(store):
    a = store.cases["uniform-free-free"].result.attrs
    k_min, k_max = a["kappa_min"].value, a["kappa_max"].value
    m = a["free_gap_running_face"].value
    expect = 2 * m / (3 * math.pi * R)                 # 6 % for the paper's ring
    assert (k_max - k_min) / k_max == pytest.approx(expect, rel=0.1)


def test_renderer_tables_and_figure(store):
    out = render_free_shape(store)
    md = out.markdown
    assert "Table 5 with the true free shape" in md
    for fe in (27.3, 42.3, 76.0, 94.8):
        assert f"| {fe:.1f} |" in md
    assert "42.3 Hz peak" in md and set(out.figures) == {"frequencies"}
    # the shaped ring's clamped frequencies differ from the circle's, but by less than 2 %
    f0 = np.asarray(store.cases["circle-clamped-free"].result.arrays["frequencies"].value)
    f1 = np.asarray(store.cases["uniform-clamped-free"].result.arrays["frequencies"].value)
    assert 1e-4 < np.max(np.abs(f1 / f0 - 1)) < 2e-2


@pytest.mark.parametrize(("extra", "match"), [
    ('area = 3.4e-6\nIyy = 3e-13\nIzz = 3e-12\nJ = 1e-12', "drawing"),
    ('section = "paper_table3"\nbc = "closed"', "closed ring"),
])
def test_free_shape_needs_a_drawing_and_a_split_ring(tmp_path, extra, match):
    text = f"""
[study]
name = "bad"
kinds = ["beam_modes"]
[[case]]
id = "x"
kind = "beam_modes"
R = 0.04
gap = {0.0 if 'closed' in extra else 0.01}
free_shape = "uniform"
{extra}
"""
    with pytest.raises(RingsuiteError, match=match):
        parse_study(text, str(tmp_path / "bad.toml"))
