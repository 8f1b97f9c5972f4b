"""Figures for people (issue 20): one unit per figure family (mm, Hz), a legend on every
panel with more than one line, the deformation scale stated on every mode figure,
artefacts drawn unlike modes, a design chart of small multiples with plain ticks, and a
store table of a CLI sweep folder that is a few narrow tables with units in the headers.

Every check reads the matplotlib objects (labels, legends, lines, styles) or the
Markdown a user reads; none compares with a value taken from the code under test."""

from __future__ import annotations

import re
from itertools import pairwise
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from ringsuite.bore.plot import gap_figure, line_load_figure
from ringsuite.cli.main import main
from ringsuite.errors import RingsuiteError
from ringsuite.report.design_chart import render_design_chart
from ringsuite.report.plot_modes import mode_shape_figure
from ringsuite.report.plot_sweep import sweep_figures
from ringsuite.report.plot_time import plot_scalogram
from ringsuite.report.writer import generic_renderer, render_study
from ringsuite.section import library_section, section_properties
from ringsuite.section.plot import section_figure
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.runner import run_study
from ringsuite.study.store import StoredCase, StudyHeader, open_study, write_store
from tests.paths import STUDIES

#: A unit in metres (or m², m⁴, m$^4$, m^4) in a label: "[m]", "(m)", "m⁴", "m$^4$", "m^2";
#: not a density's kg/m³.
METRES = re.compile(r"\[m\]|\(m\)|(?<!/)\bm[²³⁴⁵⁶]|\bm\$?\^")
#: A tick label in scientific notation ("6×10¹", mathtext "6\times10^{1}", "1e+02").
SCIENTIFIC = re.compile(r"×|\\times|\^|e[+-]\d")


def labels(fig) -> list[str]:
    """Every axis label and title of ``fig`` (colour bars included) and its suptitle."""
    out = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    for ax in fig.axes:
        out += [ax.get_xlabel(), ax.get_ylabel(), ax.get_title()]
    return [t for t in out if t]


def assert_no_metres(fig) -> None:
    bad = [t for t in labels(fig) if METRES.search(t)]
    assert not bad, f"labels in metres: {bad}"


def assert_legend_where_several_lines(fig) -> None:
    for ax in fig.axes:
        if len(ax.get_lines()) > 1:
            assert ax.get_legend() is not None or fig.legends, (
                f"panel {ax.get_title()!r} has {len(ax.get_lines())} lines and no legend")


def legend_texts(ax) -> list[str]:
    leg = ax.get_legend()
    return [t.get_text() for t in leg.get_texts()] if leg is not None else []


# ------------------------------------------------------------------ mode shapes


def _shapes():
    R, gap = 0.0445, 0.01
    s = np.linspace(0.0, 2 * np.pi * R - gap, 121)
    k = 2 * np.pi * s / s[-1]
    shapes = np.zeros((4, 4, s.size))
    shapes[0, 0], shapes[0, 1] = 1e-3 * np.cos(2 * k), 2e-3 * np.sin(2 * k)   # in-plane
    shapes[1, 2], shapes[1, 3] = 3e-3 * np.cos(k), 0.02 * np.sin(k)           # out-of-plane
    shapes[2, 0], shapes[2, 1] = 5e-4 * np.cos(3 * k), 5e-4 * np.sin(3 * k)
    shapes[3, 2], shapes[3, 3] = np.sin(2 * k), np.cos(2 * k)
    kinds = ["in-plane", "out-of-plane", "in-plane", "out-of-plane"]
    return s, shapes, [24.5, 42.1, 76.2, 94.8], kinds, R, gap


def test_mode_figure_states_its_scale_in_mm_and_has_legends():
    s, shapes, f, kinds, R, gap = _shapes()
    fig = mode_shape_figure(s, shapes, f, kinds, R, gap, count=4, title="paper ring")
    assert_no_metres(fig)
    assert_legend_where_several_lines(fig)
    panels = [ax for ax in fig.axes if ax.get_lines()]
    assert len(panels) == 4
    in_plane = [ax for ax in panels if "in-plane" in ax.get_title()
                and "out-of-plane" not in ax.get_title()]
    assert len(in_plane) == 2
    for ax in in_plane:                       # plan view in mm, a stated scale in mm
        assert "mm" in ax.get_xlabel() and "mm" in ax.get_ylabel()
        assert any(re.search(r"max = [\d.]+ mm", t) for t in legend_texts(ax))
    for ax in panels:
        assert "Hz" in ax.get_title()
    suptitle = fig._suptitle.get_text()
    assert "paper ring" in suptitle and "normalised" in suptitle and "mm" in suptitle


def test_mode_figure_takes_the_drawn_scale_as_an_option():
    s, shapes, f, kinds, R, gap = _shapes()
    fig = mode_shape_figure(s, shapes, f, kinds, R, gap, count=1, max_drawn_mm=2.0)
    ax = fig.axes[0]
    assert any("max = 2 mm" in t for t in legend_texts(ax))
    base, moved = ax.get_lines()[0].get_xydata(), ax.get_lines()[1].get_xydata()
    assert np.hypot(*(moved - base).T).max() == pytest.approx(2.0, rel=1e-9)
    with pytest.raises(RingsuiteError, match="max_drawn_mm"):
        mode_shape_figure(s, shapes, f, kinds, R, gap, count=1, max_drawn_mm=0.0)


# ------------------------------------------------------------------ artefacts


def test_end_of_sweep_response_is_drawn_unlike_a_mode():
    t, f = np.linspace(0.0, 10.0, 50), np.geomspace(1.0, 100.0, 40)
    sc = SimpleNamespace(t=t, frequencies_hz=f, magnitude=1e-3 * np.ones((f.size, t.size)))
    peaks = [SimpleNamespace(frequency_hz=24.5, direction="axial", kind="mode"),
             SimpleNamespace(frequency_hz=42.1, direction="axial", kind="mode"),
             SimpleNamespace(frequency_hz=98.8, direction="axial", kind="end_of_sweep")]
    fig = plot_scalogram(sc, peaks=peaks, unit="m", title="axial")
    ax = fig.axes[0]
    modes = [ln for ln in ax.get_lines() if ln.get_gid() == "mode"]
    artefacts = [ln for ln in ax.get_lines() if ln.get_gid() == "artefact"]
    assert len(modes) == 2 and len(artefacts) == 1
    a, m = artefacts[0], modes[0]
    assert (a.get_linestyle(), a.get_color()) != (m.get_linestyle(), m.get_color())
    assert a.get_linestyle() == "--"
    entries = legend_texts(ax)
    assert "end-of-sweep response (not a mode)" in entries
    assert sum("mode" in e and "not a mode" not in e for e in entries) == 1   # once
    assert fig.axes[-1].get_ylabel() == "|W| [mm]"       # the colour bar, in mm
    fig.canvas.draw()
    ticks = [t.get_text() for t in ax.get_yticklabels()]
    assert "10" in ticks and not [t for t in ticks if SCIENTIFIC.search(t)], ticks


# ------------------------------------------------------------------ design chart


def _chart_store():
    """A fake store of beam cases: 2 sections × 4 diameters × 3 walls × 2 ends, f ∝ 1/D."""
    mat = {"material": ("steel", ""), "material_E": (180e9, "Pa"),
           "material_G": (69.8e9, "Pa"), "material_rho": (7850.0, "kg/m^3"),
           "material_nu": (0.3, "1")}
    beams = []
    for si, sec in enumerate(("paper_rectangle", "keystone")):
        for R in (0.03, 0.06, 0.09, 0.15):
            for wr in (20, 25, 30):
                for bc in ("clamped-free", "free-free"):
                    f = (1 + si) * (1.0 + (bc == "free-free")) * np.array([3.0, 5.0]) / (
                        R * wr)
                    beams.append(SimpleNamespace(
                        case_id=f"{sec}-{R}-{wr}-{bc}",
                        inputs={"section": sec, "R": R, "radius_is": "outer",
                                "wall_ratio": wr, "gap": 0.2 * R, "bc": bc},
                        result=CaseResult(attrs=mat, arrays={"frequencies": (f, "Hz")},
                                          tables={"modes": Table.from_columns(
                                              [("kind", ["in-plane", "out-of-plane"], "")])})))
    by_kind = {"beam_modes": beams, "solid_modes": []}
    return SimpleNamespace(cases_of_kind=lambda kind: by_kind[kind])


def test_design_chart_is_small_multiples_with_plain_ticks_in_mm():
    figs = render_design_chart(_chart_store()).figures
    assert len(figs) == 1
    fig = next(iter(figs.values()))
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    assert fig._suptitle.get_text().startswith("Design chart, ")    # read on its own
    panels = [ax for ax in fig.axes if ax.get_lines()]
    assert len(panels) > 1
    assert_no_metres(fig)
    for ax in panels:
        assert 1 < len(ax.get_lines()) <= 8
        assert ax.get_legend() is not None and len(legend_texts(ax)) == len(ax.get_lines())
        assert "mm" in ax.get_xlabel() and "Hz" in ax.get_ylabel()
        assert ax.get_xscale() == "linear"
        ticks = [t.get_text() for t in ax.get_xticklabels() + ax.get_yticklabels()
                 + ax.get_yticklabels(minor=True) + ax.get_xticklabels(minor=True)]
        assert not [t for t in ticks if SCIENTIFIC.search(t)], ticks
        assert any(t.get_text().strip() for t in ax.get_yticklabels())   # plain labels


# ------------------------------------------------------------------ other families


def test_section_figure_title_and_axes_in_mm():
    section = library_section("paper_table3")
    fig = section_figure(section, section_properties(section))
    assert_no_metres(fig)
    assert_legend_where_several_lines(fig)
    title = fig.axes[0].get_title()
    assert "mm⁴" in title and "mm²" in title
    assert "mm" in fig.axes[0].get_xlabel() and "mm" in fig.axes[0].get_ylabel()


def test_bore_figures_name_their_units_and_none_is_metres():
    theta = np.linspace(0.0, 2 * np.pi, 73)
    result = SimpleNamespace(angle=theta, line_load=2000.0 + 0 * theta, tip_forces=(1.0, 2.0),
                             gap=1e-6 * np.abs(np.sin(theta)), light_gaps=[(0.1, 0.2, 1e-6)],
                             largest_gap=1e-6)
    for fig, unit in ((line_load_figure(result), "N/mm"), (gap_figure(result), "µm")):
        assert unit in fig.axes[0].get_title()
        assert "um" not in fig.axes[0].get_title().replace("µm", "")
        assert_no_metres(fig)
    assert np.max(line_load_figure(result).axes[0].get_lines()[0].get_ydata()) == 2.0


def test_euler_chart_is_in_mm_and_hz_with_plain_ticks(tmp_path):
    run_study(STUDIES / "euler_check.toml", tmp_path, jobs=1, progress=False)
    (r,) = render_study(open_study(tmp_path / "euler_check.h5"))
    fig = r.figures["frequency_vs_length"]
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    assert_no_metres(fig)
    assert_legend_where_several_lines(fig)
    ax = fig.axes[0]
    assert "mm" in ax.get_xlabel() and "Hz" in ax.get_ylabel()
    assert ax.get_title() == "Euler–Bernoulli beam: bending frequencies against length"
    box = ax.get_legend().get_window_extent()          # placed between the lines, not 'best'
    (stars,) = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
    assert ax.get_legend()._loc != 0
    assert not any(box.contains(*ax.transData.transform(p)) for p in stars.get_xydata())
    ticks = [t.get_text() for t in ax.get_xticklabels() + ax.get_yticklabels()]
    assert "250" in ticks and not [t for t in ticks if SCIENTIFIC.search(t)], ticks


# ------------------------------------------------------------------ a CLI sweep folder


@pytest.fixture(scope="module")
def sweep_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweeps")
    for name, excite in (("both", "both"), ("axial", "axial")):
        assert main(["sweep", "--section", "paper_table3", "--radius", "44.5mm", "--gap",
                     "10mm", "--excite", excite, "--duration", "1s", "--rate", "2kHz",
                     "--cutoff", "500Hz", "--out", str(out / f"{name}.h5"), "--quiet"]) == 0
    return out


def _tables(markdown: str) -> list[list[str]]:
    """The header cells of every Markdown pipe table in ``markdown``."""
    lines = markdown.splitlines()
    return [[c.strip() for c in ln.strip("|").split("|")]
            for ln, nxt in pairwise(lines)
            if ln.startswith("|") and nxt.startswith("|---")]


def test_report_of_a_cli_sweep_folder_is_narrow_tables_in_mm_and_hz(sweep_folder, capsys):
    assert main(["report", str(sweep_folder)]) == 0
    capsys.readouterr()
    text = (sweep_folder / "REPORT.md").read_text()
    body = text[text.index("## axial"):]
    headers = _tables(body)
    assert len(headers) >= 3
    assert max(len(h) for h in headers) <= 12
    cells = [c for h in headers for c in h]
    assert "R (mm)" in cells and "gap (mm)" in cells and "frequency (Hz)" in cells
    assert any("mm⁴" in c for c in cells)
    bad = [c for c in cells if re.search(r"\((m|m\^\d|Pa)\)", c)]
    assert not bad, bad
    assert "| end-of-sweep response (not a mode) |" in body      # its kind, not end_of_sweep
    assert "end_of_sweep" not in body


def test_sweep_figures_of_a_cli_store_are_in_one_unit(sweep_folder):
    case = next(iter(open_study(sweep_folder / "both.h5").cases.values()))
    figs = sweep_figures(case.result)
    for fig in figs.values():
        assert_no_metres(fig)
        assert_legend_where_several_lines(fig)
    ylabels = [ax.get_ylabel() for ax in figs["excitation"].axes if ax.get_ylabel()]
    assert len(ylabels) == 3 and all(y.endswith("[mm]") for y in ylabels)  # clamp and response
    kinds = list(case.result.tables["response_frequencies"]["kind"])
    ax = figs["scalogram-axial"].axes[0]
    assert "end_of_sweep" in kinds          # a 1 s sweep ends in a forced response
    assert "end-of-sweep response (not a mode)" in legend_texts(ax)
    assert figs["h1"].axes[0].get_xlabel() == "frequency [Hz]"


def test_an_undriven_direction_is_not_drawn_as_content(sweep_folder):
    """``--excite axial``: the radial response is round-off (the flat ring's planes do not
    couple, ~1e-13 of the axial); its scalogram was a full colour scale of noise, its H1 a
    curve. Now the scalogram's place says so in words and H1 leaves it out."""
    case = next(iter(open_study(sweep_folder / "axial.h5").cases.values()))
    a = {k: v.value for k, v in case.result.arrays.items()}
    assert np.max(np.abs(a["radial"])) < 1e-12 * np.max(np.abs(a["axial"]))
    figs = sweep_figures(case.result)
    radial = figs["scalogram-radial"]
    assert not any(ax.collections or ax.images for ax in radial.axes)   # no colour mesh
    assert "round-off only" in " ".join(t.get_text() for ax in radial.axes for t in ax.texts)
    assert figs["scalogram-axial"].axes[0].collections                  # the driven one is
    h1 = figs["h1"].axes[0]
    assert legend_texts(h1)[0] == "|H1| axial" and "|H1| radial" not in legend_texts(h1)
    assert "radial: round-off, not drawn" in h1.get_title()
    both = next(iter(open_study(sweep_folder / "both.h5").cases.values()))
    assert "|H1| radial" in legend_texts(sweep_figures(both.result)["h1"].axes[0])


def test_a_store_of_two_kinds_is_laid_out_kind_by_kind(tmp_path):
    """Each kind keeps its own quantities (a summary over both would drop them)."""
    beam = CaseResult(attrs={"R_centroid": (0.0429, "m"), "n_dof": (600, "1")},
                      arrays={"frequencies": ([24.5, 42.1], "Hz")})
    solid = CaseResult(attrs={"R_centroid": (0.0429, "m"), "n_dof": (90000, "1"),
                              "mesh": ("medium", "")},
                       arrays={"frequencies": ([24.6, 42.3], "Hz")})
    cases = [StoredCase(case_id=f"{kind}-{i}", kind=kind, input_hash=f"{kind}{i}",
                        code_version="test", inputs={"R": 0.0445 + 0.01 * i, "bc": "free-free"},
                        input_units={"R": "m", "bc": ""}, result=res, elapsed_s=0.1)
             for kind, res in (("beam_modes", beam), ("solid_modes", solid)) for i in (0, 1)]
    write_store(tmp_path / "mixed.h5", StudyHeader(name="mixed",
                                                   kinds=("beam_modes", "solid_modes")), cases)
    md = generic_renderer(open_study(tmp_path / "mixed.h5")).markdown
    assert md.index("**beam_modes**") < md.index("**solid_modes**")
    assert "2 cases (solid_modes); the same in all: R_centroid (mm) 42.9, bc free-free, " \
           "mesh medium, n_dof 90000." in md
    assert "| case | R (mm) |" in md and "| beam_modes-1 | 54.5 |" in md
    assert "| solid_modes-0 | 24.6, 42.3 (2) |" in md
    assert max(len(h) for h in _tables(md)) <= 12


# ------------------------------------------------------------------ dense records


def _covered(intervals, lo, hi, tol) -> list[tuple[float, float]]:
    """The parts of [lo, hi] wider than ``tol`` that no interval covers."""
    gaps, reach = [], lo
    for a, b in sorted(intervals):
        if a > reach + tol:
            gaps.append((reach, a))
        reach = max(reach, b)
    if hi > reach + tol:
        gaps.append((reach, hi))
    return gaps


def _band_and_line(ax):
    """The band's areas as (x0, x1, y0, y1) and the line's drawn segments as x pairs."""
    (band,) = ax.collections
    areas = [(p.vertices[:, 0].min(), p.vertices[:, 0].max(), p.vertices[:, 1].min(),
              p.vertices[:, 1].max()) for p in band.get_paths()]
    xy = ax.get_lines()[0].get_xydata()
    ok = np.isfinite(xy[:, 1])
    segments = [(xy[i, 0], xy[i + 1, 0]) for i in np.flatnonzero(ok[:-1] & ok[1:])]
    return areas, segments, xy[ok]


def test_a_dense_record_is_drawn_without_a_break_between_band_and_line():
    """A record that oscillates in some stretches (drawn as the band of its extremes) and
    drifts slowly in the others (a line), among them one bin alone between slow
    stretches: the band and the line together cover the whole record, each end of the
    line that is not the record's lies on a band within its extremes, and the lone bin is
    a band of its full width. With the band drawn by ``step="post"`` over the dense flags
    the last bin of every run (the lone bin whole) was not filled and the line stopped up
    to a k-th sample short of it: white breaks that read as gaps in the signal."""
    from matplotlib.figure import Figure

    from ringsuite.report.figures import envelope, plot_envelope

    t = np.arange(100_000) / 10_000.0                 # 10 s at 10 kHz, 250 bins of 40 ms
    fast = (((t > 2.0) & (t < 4.0)) | ((t >= 6.0) & (t < 6.04))
            | ((t > 8.0) & (t < 9.0)))
    y = np.where(fast, np.sin(2 * np.pi * 200.0 * t), 0.0) + 0.1 * t
    dense = envelope(t, y, 250)[3]
    assert dense[150] and not dense[149] and not dense[151]          # the lone bin
    ax = Figure().subplots()
    plot_envelope(ax, t, y)
    areas, segments, ends = _band_and_line(ax)
    step = t[1] - t[0]
    gaps = _covered([a[:2] for a in areas] + segments, t[0], t[-1], 0.5 * step)
    assert not gaps, f"parts of the record drawn by neither band nor line: {gaps}"
    assert any(x0 <= 6.0 + step and x1 >= 6.04 - step for x0, x1, *_ in areas)
    xy = ax.get_lines()[0].get_xydata()
    for i in np.flatnonzero(np.diff(np.isfinite(xy[:, 1]).astype(int))):   # ends of NaN runs
        x, v = xy[i] if np.isfinite(xy[i, 1]) else xy[i + 1]
        assert any(x0 <= x <= x1 and y0 <= v <= y1 for x0, x1, y0, y1 in areas), (x, v)
    assert ends[0, 0] == t[0] and ends[-1, 0] == t[-1]


def test_a_period_near_the_bin_length_is_one_band_and_a_slow_stroke_stays_a_line():
    """A 20 Hz sine in 40 ms bins (0.8 of a period each) crosses its bins' mid-range once
    in 113 of them: drawn as lines between the others' bands they were white breaks; now
    every bin but the record's two end bins is band. A 4 Hz sine (0.16 of a period a bin)
    keeps its strokes as a line: only bins beside a turning point, t = (2k + 1)/16 s, are
    band (the turn's ink)."""
    from ringsuite.report.figures import envelope

    t = np.arange(100_000) / 10_000.0
    edges, *_, dense, _ = envelope(t, np.sin(2 * np.pi * 20.0 * t), 250)
    assert np.flatnonzero(~dense).tolist() == [0, 249]
    edges, *_, dense, _ = envelope(t, np.sin(2 * np.pi * 4.0 * t), 250)
    turns = (2 * np.arange(80) + 1) / 16.0
    mid = 0.5 * (edges[:-1] + edges[1:])[dense]
    assert dense.any() and np.abs(mid[:, None] - turns).min(axis=1).max() <= 0.06


def test_an_in_bore_store_without_its_renderer_is_read_in_bar_mpa_um_and_round_off_is_0(
        tmp_path):
    """A user's study of ``in_bore_modes`` cases (no ``renderer``): the installed state in
    a table of its own, the gas in bar, p0 in MPa, the light gap in µm (the GPa of the
    moduli made 2 bar 0.0002 and p0 5.9e-05); a value said once has the tables' digits
    (R_centroid was 43.471920664614224); round-off of the largest of its unit (Iyz beside
    Izz) and of a column (an out-of-plane mode's in-plane share) is 0, not 3.5e-17."""
    cases = []
    for i, (gas, gap) in enumerate(((0.0, 61.864e-6), (2e5, 14.796e-6))):
        res = CaseResult(
            attrs={"R_centroid": (0.043471920664614224, "m"), "gas_pressure": (gas, "Pa"),
                   "p0": (58770.0, "Pa"), "largest_gap": (gap, "m"),
                   "Izz": (3.07e-12, "m^4"), "Iyz": (-8.4e-30 * (1 + i), "m^4"),
                   "liner_stiffness": (8.42e9, "N/m^2"), "contact_fraction": (0.35 + i / 4, "1")},
            arrays={"frequencies": ([79.06, 240.7], "Hz")},
            tables={"modes": Table.from_columns([("mode", [1, 2], ""),
                                                 ("in_plane", [3.5e-17, 1.0], "1"),
                                                 ("twist", [0.6335, 3.0e-17], "1")])})
        cases.append(StoredCase(case_id=["cold", "gas"][i], kind="in_bore_modes",
                                input_hash=f"h{i}", code_version="test", inputs={},
                                input_units={}, result=res, elapsed_s=0.1))
    write_store(tmp_path / "inb.h5", StudyHeader(name="inb", kinds=("in_bore_modes",)), cases)
    md = generic_renderer(open_study(tmp_path / "inb.h5")).markdown
    assert "R_centroid (mm) 43.472," in md and "p0 (MPa) 0.05877" in md
    assert "liner_stiffness (N/m²) 8.42e+09" in md
    assert "In the bore:" in md
    assert "| case | gas_pressure (bar) | largest_gap (µm) | contact_fraction |" in md
    assert "| gas | 2 | 14.796 | 0.6 |" in md
    assert "Izz (mm⁴) 3.07, Iyz (mm⁴) 0," in md     # -8.4e-18 and -1.7e-17 mm⁴: both 0
    assert "| 1 | 0 | 0.6335 |" in md and "| 2 | 1 | 0 |" in md
    assert not re.search(r"\d[eE]-\d", md) and "GPa" not in md


# ------------------------------------------------------------------ titles and ticks


def _section_convergence_store(path):
    """Two sections' J series, each against its own fine reference (floors 3e-8, 3e-7)."""
    from tests.report.test_digits import _case, _write

    cases = []
    for sec, grade, rtol in (("paper_rectangle", True, 1e-8), ("internal_step", False, 1e-7)):
        nodes = np.array([60.0, 240.0, 960.0, 3840.0])
        res = CaseResult(attrs={"nodes_for_0.1pct": (900.0, "1"), "order_in_h": (2.0, "1"),
                                "nodes_for_1e-6": (9000.0, "1"), "rate_in_nodes": (1.0, "1"),
                                "J_reference": (1.04e-12, "m^4")},
                         arrays={"nodes": (nodes, "1"),
                                 "errors": (2e-2 * (nodes / 60.0) ** -1.5, "1")})
        cases.append(_case(f"{sec}-{grade}", "section_convergence",
                           {"section": sec, "grade": grade, "reference": "fine",
                            "reference_rtol": rtol}, res))
    return _write(path, "convergence", ("section_convergence",), cases, "convergence")


def test_report_figures_say_what_they_draw_and_count_in_plain_numbers(tmp_path):
    """A figure read on its own (a PNG of results/) says what it draws: the conformability
    chart, the Campbell diagram, the beam and section convergence figures had only axis
    labels or a panel's end condition. The beam figure's DOF axis read 4×10¹, 6×10¹ over
    less than a decade; the section figure's two floors were both 'fine reference's
    floor' (which series'?) in a legend placed by 'best' over the data."""
    from tests.report.test_digits import conformability_store, in_bore_store, sections_store
    from tests.report.test_figure_determinism import convergence_store

    figs = {}
    for i, build in enumerate((conformability_store, in_bore_store, convergence_store,
                               _section_convergence_store, sections_store)):
        (tmp_path / str(i)).mkdir()
        for r in render_study(build(tmp_path / str(i))):
            figs.update(r.figures)
    assert set(figs) == {"chart", "campbell", "beam", "section", "outlines"}
    for stem, fig in figs.items():
        titles = [t for t in labels(fig) if t not in
                  {ax.get_xlabel() for ax in fig.axes} | {ax.get_ylabel() for ax in fig.axes}]
        assert any(len(t) > 25 for t in titles), (stem, titles)
        assert_no_metres(fig)
    FigureCanvasAgg(figs["beam"])
    figs["beam"].canvas.draw()                                    # the tick labels' text
    for ax in figs["beam"].axes:
        ticks = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
        assert ticks and not [t for t in ticks if SCIENTIFIC.search(t)], ticks
    (ax,) = figs["section"].axes
    entries = legend_texts(ax)
    assert any(e.startswith("paper_rectangle, graded: fine reference's") and "3e-08" in e
               for e in entries)
    assert any(e.startswith("internal_step, uniform: fine reference's") and "3e-07" in e
               for e in entries)
    assert ax.get_legend()._loc != 0                         # not 'best': a fixed place


def test_analyse_figures_mark_only_what_they_draw_and_claim_no_mode_unasked():
    """``analyse --plot``: H1's peak beyond the band was a marker floating beside the
    curve (115.6 Hz on a 1-100 Hz curve) and unexplained; the record's response
    frequencies, which nothing classified, were 'response frequency (mode)'; with no mode
    identified the fit figure listed 'fitted modes' lines it could not draw (zeros on a
    log axis)."""
    from ringsuite.cli.plot_modal import plot_fit
    from ringsuite.report.plot_time import plot_frf

    f = np.linspace(0.5, 120.0, 240)
    frf = SimpleNamespace(frequencies_hz=f, h1=1.0 / np.abs(f - 50.0 + 0.5j),
                          coherence=np.ones_like(f))
    peaks = {"axial": [SimpleNamespace(frequency_hz=50.0, magnitude=2.0),
                       SimpleNamespace(frequency_hz=115.6, magnitude=0.02)]}
    ax = plot_frf({"axial": frf}, band=(1.0, 100.0), peaks=peaks).axes[0]
    marks = [ln for ln in ax.get_lines() if ln.get_marker() == "v"]
    assert [m.get_xdata()[0] for m in marks] == [50.0]
    assert legend_texts(ax) == ["|H1| axial", "H1 peak"]
    assert "H1 = S_xy / S_xx" in ax.get_title()

    t, fs = np.linspace(0.0, 10.0, 50), np.geomspace(1.0, 100.0, 40)
    sc = SimpleNamespace(t=t, frequencies_hz=fs, magnitude=np.ones((fs.size, t.size)))
    ax = plot_scalogram(sc, peaks=[SimpleNamespace(frequency_hz=27.8, direction="axial")],
                        unit="m").axes[0]
    assert legend_texts(ax) == ["response frequency (not classified)"]

    ident = SimpleNamespace(data={"axial": frf.h1}, model={"axial": 0 * f},
                            fit={"axial": 0 * f}, modes=[], method="lscf-h1",
                            frequencies_hz=f)
    ax = plot_fit(ident).axes[0]
    assert legend_texts(ax) == ["measured"]
    assert len(ax.get_lines()) == 1 and ax.get_title().startswith("no mode identified")


def test_a_response_label_at_the_top_of_a_scalogram_stays_inside_it():
    """The end-of-sweep response at 98.8 Hz on a 1–100 Hz scalogram: its label was written
    above the line, over the axes' top edge; in the top 6 % of the axis it hangs below."""
    t, fs = np.linspace(0.0, 10.0, 50), np.geomspace(1.0, 100.0, 40)
    sc = SimpleNamespace(t=t, frequencies_hz=fs, magnitude=np.ones((fs.size, t.size)))
    peaks = [SimpleNamespace(frequency_hz=98.8, direction="axial", kind="end_of_sweep"),
             SimpleNamespace(frequency_hz=27.8, direction="axial", kind="mode")]
    fig = plot_scalogram(sc, peaks=peaks, unit="m")
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    ax = fig.axes[0]
    box = ax.get_window_extent()
    (top,) = [a for a in ax.texts if a.get_text().startswith("98.8 Hz")]
    (low,) = [a for a in ax.texts if a.get_text().startswith("27.8 Hz")]
    assert top.get_window_extent().y1 <= box.y1
    assert top.get_va() == "top" and low.get_va() == "baseline"


def test_an_animation_frame_says_its_enlargement_on_its_axis():
    """A GIF frame of an out-of-plane mode draws w and R·φ ten times enlarged on an axis in
    mm: 'w, R·φ [mm]' read 4.45 mm for a largest displacement of 0.445 mm."""
    from matplotlib.figure import Figure

    from ringsuite.report.plot_modes import draw_mode

    s, shapes, _, kinds, R, gap = _shapes()
    ax = Figure().subplots()
    draw_mode(ax, s, shapes[1], kinds[1], R, gap, 4.45, phase=1.0, gain=10)
    assert ax.get_ylabel() == "w, R·φ × 10 [mm]"
    assert np.abs(ax.get_lines()[1].get_ydata()).max() == pytest.approx(4.45)


def test_the_solid_convergence_figure_says_what_it_draws_in_plain_numbers(tmp_path):
    """The 3D solid's convergence figure read on its own: a title naming the section, the
    arc axis at its meshes in plain numbers (it read 4×10¹, 6×10¹), and the section panel's
    legend at a fixed place (it sat by default over the falling lines)."""
    from tests.report.test_figure_determinism import solid_convergence_store

    figs = {}
    for r in render_study(solid_convergence_store(tmp_path)):
        figs.update(r.figures)
    fig = next(f for f in figs.values() if f._suptitle is not None
               and "3D solid" in f._suptitle.get_text())
    assert "arc elements" in fig._suptitle.get_text()
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    arc, sec = fig.axes[:2]
    ticks = [t.get_text() for t in arc.get_xticklabels() if t.get_text()]
    assert ticks and not [t for t in ticks if SCIENTIFIC.search(t)], ticks
    assert sec.get_legend() is not None and sec.get_legend()._loc != 0
    assert_no_metres(fig)
