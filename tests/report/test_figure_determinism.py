"""The report's figures do not move with another machine's last bits (issue 20).

A machine with other CPU features returns the same computation with other last bits, mode
shapes with another sign, and errors at the reference's round-off anywhere below it. The
figures must not notice: every store below is rendered as written and again after its
every float (datasets and attributes) was multiplied by 1 + 1e-12·s (s a fixed sign
pattern, :func:`ringsuite.reproducibility.perturb.perturb_array`), every other mode
shape's sign flipped and every value below a figure's stated floor moved within it; the
PNG files must be the same bytes. Before the fixed grid, the floors and the oriented
shapes, the mode figure (flipped signs) and the convergence figure (round-off errors drawn
as values, the axis rescaled) differed.

Where a family's data carry a larger spread than 1e-12, measured between this machine and
an emulated other CPU (docs/reproducibility.md, "Figures across machines"), its store is
moved by that spread too (:data:`SPREADS`): a sweep's scalograms by 1.3e-6 of their top in
the record's last tenth (measured on the 10 s sweep; 8e-8 before it, not covered), its
free-end responses by up to 6.4e-6 of their largest value, growing with time (the phase
of the frequencies' 1e-8 spread, measured), the 3D solid's section-series frequencies
whose error is below 1e-5 by the measured 6e-7 of a ratio. The other machine's store is
also drawn as another CPU draws it: numpy's log10 (matplotlib's log axes and log colour
scales call it at draw time) one ulp off (:func:`_another_cpus_log10`). Not covered
(docs/reproducibility.md): the scalograms' 8e-8 outside the cone of influence. The solid's
arc errors under their measured spread (:data:`SOLID_MEASURED`: 1.1e-13 with the
CPU-independent assembly; 5.3e-7 of mode 1's Richardson limit before it, up to 0.2 px on
the figure, which no drawing survived).
"""

from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest

from ringsuite.report.convergence import BEAM_ERROR_FLOOR
from ringsuite.report.figures import save_figure
from ringsuite.report.plot_sweep import damped_comparison_figures, sweep_figures
from ringsuite.report.writer import render_study
from ringsuite.reproducibility import perturb
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.store import open_study
from tests.report.test_digits import (
    _case,
    _write,
    conformability_store,
    free_shape_store,
    in_bore_store,
    sections_store,
    table1_store,
)

EPS = "1e-12"

#: Datasets holding mode shapes, mode index first: their rows' signs are arbitrary.
SHAPES = ("shapes", "u", "v", "w", "phi")


def convergence_store(path):
    """Two beam convergence series whose finest errors lie below the reference's floor."""
    ndof = np.array([40.0, 80.0, 160.0, 320.0])
    cases = []
    for disc, form, bc, last in (("hermite5", "paper", "clamped-free", 1.8e-7),
                                 ("hermite3", "curved", "free-free", 3.3e-6)):
        err = np.array([5e-3, 2.5e-5, 2.6e-6, last])[:, None] * np.array([[1.0, 0.7, 0.4]])
        res = CaseResult(attrs={"order": (5.1, "1"), "size_for_0.1pct": (8, "1")},
                         arrays={"sizes": (np.array([4, 8, 16, 32]), "1"),
                                 "ndof": (ndof, "1"), "errors": (err, "1")})
        cases.append(_case(f"{disc}-{form}-{bc}", "beam_convergence",
                           {"discretisation": disc, "formulation": form, "bc": bc}, res))
    return _write(path, "convergence", ("beam_convergence",), cases, "convergence")


def solid_convergence_store(path):
    """A 3D solid convergence study like the report's: arc errors 1e-2 .. 1e-4, section
    series errors of three modes at 1.2e-6 .. 3.8e-6 (not determined: the measured spread
    of a frequency ratio is 6e-7)."""
    f_inf = np.array([80.34, 168.0, 218.4, 377.0])
    n_arc = np.array([40, 60, 80, 100, 20, 20, 20])
    e = np.array([[1.3e-3, 3.5e-3, 2.6e-3, 3.7e-3], [4.3e-4, 7.1e-4, 8.3e-4, 7.6e-4],
                  [1.8e-4, 2.3e-4, 3.5e-4, 2.5e-4], [9.3e-5, 9.5e-5, 1.8e-4, 1.0e-4]])
    sec = np.array([[8.2e-3, 1.19e-6, 4.5e-3, 3.8e-6], [5.6e-4, 1.2e-7, 3.0e-4, 2.3e-6],
                    [0.0, 0.0, 0.0, 0.0]])
    s3 = f_inf * 1.0003
    freqs = np.vstack([f_inf * (1 + e), s3 * (1 + sec)])
    ref = f_inf + (s3 - freqs[5])
    res = CaseResult(
        attrs={"n_arc_for_0.1pct": (60, "1"), "arc_order_min": (3.1, "1"),
               "arc_order_max": (3.4, "1")},
        arrays={"series": (np.array(["arc"] * 4 + ["section"] * 3), ""),
                "n_arc": (n_arc, "1"), "n_thick": (np.array([2, 2, 2, 2, 1, 2, 3]), "1"),
                "n_dof": (np.array([18225, 27225, 36225, 45225, 3321, 9225, 18081]), "1"),
                "frequencies": (freqs, "Hz"), "errors": (np.abs(freqs / ref - 1), "1"),
                "reference": (ref, "Hz"), "arc_order": (np.array([3.2, 3.3, 3.1, 3.4]), "1")})
    case = _case("solid-rectangle", "solid_convergence",
                 {"section": "paper_rectangle", "R": 0.0445, "gap": 0.01, "bc": "free-free",
                  "base_thick": 2, "base_arc": 20}, res)
    return _write(path, "convergence", ("solid_convergence",), [case], "convergence")


def _sweep(zeta: float) -> CaseResult:
    """A 10 s sweep 1 -> 41 Hz at 2 kHz past modes at 28 and 36 Hz (free-end records,
    stored scalograms with their cone of influence, H1), undamped or with modal damping
    ``zeta``."""
    t = np.arange(20000) / 2000.0
    phase = 2 * np.pi * (t + 2.0 * t**2)
    after = {t0: np.clip(t - t0, 0, None) for t0 in (6.75, 8.75)}
    ring = sum(a * np.sin(2 * np.pi * f * t) * after[t0] ** 0.5
               * np.exp(-zeta * 2 * np.pi * f * after[t0])
               for a, f, t0 in ((1e-4, 28.0, 6.75), (4e-5, 36.0, 8.75)))
    st = np.linspace(0.0, 10.0, 400, endpoint=False)
    sf = np.geomspace(1.0, 60.0, 60)
    mag = 1e-4 * np.exp(-0.5 * (np.log(sf[:, None] / (1 + 4 * st[None, :])) / 0.1) ** 2) \
        + sum(a * np.exp(-0.5 * (np.log(sf / f)[:, None] / 0.05) ** 2) * (st[None, :] > t0)
              for a, f, t0 in ((8e-5, 28.0, 6.75), (3e-5, 36.0, 8.75)))
    width = np.clip(12.0 / sf, 1.01, 3.0)      # the last tenth is inside the cone
    rows = Table.from_columns([("frequency", np.array([28.0, 36.0]), "Hz"),
                               ("direction", ["axial", "axial"], ""),
                               ("kind", ["mode", "mode"], "")])
    h1_f = np.linspace(0.0, 100.0, 201)
    return CaseResult(
        attrs={"sweep_rate": (4.0, "Hz/s"), "scalogram_n_cycles": (12.0, "1"),
               "scalogram_duration": (10.0, "s"), "damping": (f"zeta={zeta}", "")},
        arrays={"t": (t, "s"), "excitation": (1e-4 * np.sin(phase), "m"),
                "axial": (1e-5 * np.sin(phase) + ring, "m"),
                "radial": (0.3 * ring + 2e-6 * np.cos(phase), "m"),
                "swept_band": (np.array([1.0, 41.0]), "Hz"),
                "natural_frequencies": (np.array([28.0, 36.0]), "Hz"),
                "scalogram_t": (st, "s"), "scalogram_f": (sf, "Hz"),
                "scalogram_axial": (mag, "m"), "scalogram_radial": (0.3 * mag, "m"),
                "scalogram_cone_start": (width, "s"), "scalogram_cone_end": (10.0 - width, "s"),
                "h1_f": (h1_f, "Hz"), "h1_axial": (1.0 + h1_f ** 0.5, "1"),
                "h1_radial": (0.5 + h1_f ** 0.5, "1")},
        tables={"response_frequencies": rows})


def sweep_store(path):
    """An undamped sweep and its damped twin (Table 5's figures, drawn by
    :func:`sweep_figures` and :func:`damped_comparison_figures`)."""
    cases = [_case(cid, "ring_sweep", {"damping": d}, _sweep(z))
             for cid, d, z in (("sweep-u", "none", 0.0), ("sweep-d", "zeta=0.01", 0.01))]
    return _write(path, "table5", ("ring_sweep",), cases)


BUILDERS = (free_shape_store, table1_store, in_bore_store, conformability_store,
            sections_store, convergence_store, solid_convergence_store, sweep_store)


#: A sweep's free-end responses' spread at the record's end, relative to their largest value.
RESPONSE_SPREAD = 6.4e-6


def _late(a, top: float, share: float) -> np.ndarray:
    """The change of a record ``a`` (uniformly sampled) whose frequencies are all another
    machine's, 1 + κ times these: a(t (1 + κ)) − a(t) ≈ κ t ȧ(t), a phase drift growing
    with time; κ such that its largest value is ``share`` · ``top``."""
    drift = np.arange(a.size) * np.gradient(a)
    return share * top * drift / np.max(np.abs(drift))


def _scalogram_spread(a) -> np.ndarray:
    """1.3e-6 of the top in the record's last tenth (measured: 95 % of the expected colour
    flips of the 10 s sweep's axial scalogram are there, inside the cone of influence)."""
    top = float(np.max(np.abs(a)))
    late = np.arange(a.shape[-1]) >= 0.9 * a.shape[-1]
    s = perturb.fixed_signs("scalogram", a.size).reshape(a.shape)
    return a + top * np.where(late, 1.3e-6, 0.0) * s


def _below_floor_moved(f) -> np.ndarray:
    """A solid convergence store's frequencies (7 x m: 4 arc, then t = 1, 2, 3) with each
    t = 1 frequency whose error against t = 3 is below 1e-5 moved by the measured 6e-7 of
    a ratio of two solid frequencies (1.19e-6 becomes 1.79e-6: drawn as values at a floor
    of 1e-6, the figure differed)."""
    if f.shape[0] != 7:
        return f
    out = f.copy()
    low = np.abs(f[4] / f[6] - 1.0) < 1e-5
    out[4] = np.where(low, f[4] * (1.0 + 6e-7), f[4])
    return out


#: Per store (its name), dataset leaf -> the measured spread of another machine beyond
#: 1e-12 (module docstring).
SPREADS = {
    "convergence": {"frequencies": lambda a: _below_floor_moved(a)},
    "table5": {"axial": lambda a: a + _late(a, float(np.max(np.abs(a))), RESPONSE_SPREAD),
               "radial": lambda a: a + _late(a, float(np.max(np.abs(a))), RESPONSE_SPREAD),
               "scalogram_axial": _scalogram_spread, "scalogram_radial": _scalogram_spread},
}


def _another_machine(path, monkeypatch, spreads: dict | None = None) -> None:
    """Rewrite the store at ``path`` as another machine might have written it (``spreads``:
    dataset leaf -> its change, :data:`SPREADS` of the store's name by default)."""
    monkeypatch.setenv(perturb.ENV, EPS)
    spreads = SPREADS.get(path.stem, {}) if spreads is None else spreads

    def visit(name, obj):
        for key, val in obj.attrs.items():
            if isinstance(val, (float, np.floating)) or (
                    isinstance(val, np.ndarray) and val.dtype.kind == "f"):
                obj.attrs[key] = perturb.perturb_array(val, f"{name}@{key}")
        if not isinstance(obj, h5py.Dataset) or obj.dtype.kind != "f":
            return
        a = perturb.perturb_array(obj[()], name)
        leaf = name.rsplit("/", 1)[-1]
        if leaf in SHAPES and a.ndim >= 2:
            a[1::2] *= -1.0                           # another sign from the eigensolver
        if leaf == "errors":
            a = np.where(a < BEAM_ERROR_FLOOR, 0.37 * a, a)   # round-off moves anywhere
        if leaf in spreads and obj.ndim >= 1 and obj.shape[0] > 1:
            a = spreads[leaf](a)
        obj[...] = a

    with h5py.File(path, "r+") as f:
        f.visititems(visit)
    monkeypatch.delenv(perturb.ENV)


def _figures(store) -> dict:
    """The figures of ``store``: its renderers', or a sweep store's from its two cases."""
    if store.name == "table5":
        u, d = (store.cases[c].result for c in ("sweep-u", "sweep-d"))
        return {**sweep_figures(u), **damped_comparison_figures(u, d)}
    return {stem: fig for r in render_study(store) for stem, fig in r.figures.items()}


def _pngs(store, out) -> dict[str, bytes]:
    out.mkdir()
    figs = _figures(store)
    return {stem: save_figure(fig, out / f"{stem}.png", dpi=110).read_bytes()
            for stem, fig in figs.items()}


_LOG10 = np.log10


def _another_cpus_log10(x, *args, **kw):
    """numpy's log10 as another CPU's SIMD loop may return it: every finite result moved by
    one ulp, up or down in a fixed pattern, but the exact ones (log10 of a power of ten)
    kept (measured: numpy's log10 and power under the emulated CPU of
    docs/reproducibility.md differ in the last bit; matplotlib's log axes, LogNorm and the
    figures' own grids call it)."""
    out = _LOG10(x, *args, **kw)
    a = np.asarray(out)
    if a.dtype.kind != "f" or not a.size:
        return out
    s = perturb.fixed_signs("log10", a.size).reshape(a.shape)
    nudged = np.where(np.isfinite(a) & (a != np.round(a)), np.nextafter(a, s * np.inf), a)
    if np.ma.isMaskedArray(out):
        return np.ma.masked_array(nudged, np.ma.getmaskarray(out))
    return nudged if isinstance(out, np.ndarray) else type(out)(nudged)


def _differing_figures(build, tmp_path, monkeypatch, spreads: dict | None = None) -> list:
    """The figures of the store ``build`` writes that come out as other bytes from its
    copy as another machine wrote it (:func:`_another_machine`) and drawn as another CPU
    draws (:func:`_another_cpus_log10`)."""
    (tmp_path / "a").mkdir()
    store = build(tmp_path / "a")
    (tmp_path / "b").mkdir()
    moved = tmp_path / "b" / store.path.name
    shutil.copy(store.path, moved)
    _another_machine(moved, monkeypatch, spreads)
    plain = _pngs(store, tmp_path / "pa")
    with monkeypatch.context() as m:      # drawn as another CPU draws: log10's last bit
        m.setattr(np, "log10", _another_cpus_log10)
        other = _pngs(open_study(moved), tmp_path / "pb")
    assert plain and plain.keys() == other.keys()
    assert all(b"matplotlib" not in png for png in plain.values())   # no version chunk
    return [stem for stem in plain if plain[stem] != other[stem]]


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_figures_are_the_same_bytes_from_another_machines_store(build, tmp_path, monkeypatch):
    differ = _differing_figures(build, tmp_path, monkeypatch)
    assert not differ, f"figures differ: {differ}"


#: The solid convergence study's stored frequencies (rows n_arc = 40, 60, 80, 100 at t = 2,
#: then t = 1, 2, 3 at n_arc = 20; modes 1-4) and its reference under the emulated CPU of
#: docs/reproducibility.md, relative to this machine's. With BLAS in the assembly K and M
#: differed in their last bits and mode 1 by up to 3e-7 (its A∞ by 5.3e-7: no drawing was
#: bit-stable under that, the strict xfail this test was); the CPU-independent assembly
#: (solid.model) brings the frequencies within 1.1e-13 (measured at 18 k and 45 k DOF):
#: the old measured sign pattern at that bound, the reference at twice it (the old spread
#: of A∞ was 1.75 times the frequencies').
_OLD_PATTERN = np.sign(np.array([[7.61e-09, -7.91e-09, 8.63e-10, -3.50e-09],
                                 [1.33e-08, -9.14e-09, 1.50e-09, -1.60e-09],
                                 [3.49e-08, -1.05e-08, 4.51e-09, -3.36e-09],
                                 [-1.09e-07, -1.37e-08, -1.51e-08, -3.69e-09],
                                 [2.60e-08, -2.34e-09, 3.01e-09, -2.26e-10],
                                 [-6.86e-08, 1.84e-08, -9.15e-09, 7.15e-09],
                                 [3.03e-07, 1.14e-08, 3.79e-08, -1.94e-09]]))
SOLID_MEASURED = 1.1e-13 * _OLD_PATTERN
SOLID_REFERENCE_MEASURED = 2.2e-13 * np.sign([-1.58e-07, -2.62e-08, -2.49e-08, -1.34e-08])


def test_the_solid_arc_errors_under_their_measured_spread(tmp_path, monkeypatch):
    """The solid convergence store moved by the spread measured against the emulated CPU
    (:data:`SOLID_MEASURED`) draws the same bytes."""
    spreads = {"frequencies": lambda a: a * (1.0 + SOLID_MEASURED),
               "reference": lambda a: a * (1.0 + SOLID_REFERENCE_MEASURED)}
    differ = _differing_figures(solid_convergence_store, tmp_path, monkeypatch, spreads)
    assert not differ, f"figures differ: {differ}"


def test_the_perturbation_reaches_the_figures(tmp_path, monkeypatch):
    """The check can fail: the same store with its DOF 2 % larger draws other bytes."""
    (tmp_path / "a").mkdir()
    store = convergence_store(tmp_path / "a")
    moved = tmp_path / "moved.h5"
    shutil.copy(store.path, moved)
    with h5py.File(moved, "r+") as f:
        d = f[next(n for n in _datasets(f) if n.endswith("/ndof"))]
        d[...] = d[()] * 1.02
    assert _pngs(store, tmp_path / "pa") != _pngs(open_study(moved), tmp_path / "pb")


def _datasets(f) -> list[str]:
    names: list[str] = []
    f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
    return names


def test_a_value_on_a_grid_tie_goes_one_way():
    """60 · 455.7 / 12 = 2278.5 rpm sits on a tie of a 1 rpm grid: its last bits must not
    decide (they did in the Campbell diagram before the values were snapped first)."""
    from ringsuite.report.figures import _Grid
    from ringsuite.report.numbers import snapped

    x = 2278.5 * (1.0 + np.array([-3e-12, 0.0, 3e-12]))
    assert np.all(snapped(x) == 2278.5)
    grid = _Grid("linear", 0.0, 8000.0, 8000.0 / 8.0)          # a step of 1 rpm
    assert grid.step == 1.0
    assert len(set(grid(x))) == 1
    log = _Grid("log", 1e-7, 1e-1, 600.0)
    assert len(set(log(1e-6 * (1.0 + np.array([-3e-12, 3e-12]))))) == 1


def test_a_constant_curve_gets_the_same_axis_from_any_round_off(tmp_path):
    """|H1| of a response 3x its excitation is 3 to round-off: its y-limits span 1e-15, the
    grid snaps both ends onto one value (matplotlib warned of a singular axis and widened
    it). The widening is matplotlib's around the snapped value, without the warning, and the
    same bytes whatever the round-off."""
    import warnings

    from matplotlib.figure import Figure

    f = np.linspace(1.0, 100.0, 200)
    out = []
    for noise in (1e-15, -2e-15):
        fig = Figure(figsize=(6, 4))
        ax = fig.subplots()
        ax.semilogy(f, 3.0 * (1.0 + noise * np.sin(f)))
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            save_figure(fig, tmp_path / f"flat{noise}.png")
        lo, hi = ax.get_ylim()
        assert lo < 3.0 < hi
        out.append((tmp_path / f"flat{noise}.png").read_bytes())
    assert out[0] == out[1]


def test_the_envelope_is_the_records_extremes_and_a_slow_record_stays_a_line():
    """A 50 Hz sine of amplitude 2 sampled at 8 kHz over 10 s, 250 bins of 40 ms: each bin
    holds two cycles, so its band is [-2, 2] to the sampling's (1 − cos(π/160)) and every
    bin is dense; a 0.05 Hz sine (half a cycle in the record) has no dense bin, and the
    extremes of a bin are its samples' (an independent min/max)."""
    from ringsuite.report.figures import envelope

    t = np.arange(80000) / 8000.0
    edges, lo, hi, dense, idx = envelope(t, 2.0 * np.sin(2 * np.pi * 50.0 * t), 250)
    assert edges.size == 251 and edges[0] == 0.0 and edges[-1] == t[-1]
    assert dense.all()
    np.testing.assert_allclose(hi, 2.0, rtol=2e-4)
    np.testing.assert_allclose(lo, -2.0, rtol=2e-4)
    slow = np.sin(2 * np.pi * 0.05 * t)
    _, lo, hi, dense, idx = envelope(t, slow, 250)
    assert not dense.any()
    k = 77
    assert lo[k] == slow[idx == k].min() and hi[k] == slow[idx == k].max()
