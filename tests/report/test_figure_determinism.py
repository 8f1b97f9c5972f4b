"""The report's figures do not move with another machine's last bits (issue 20).

A machine with other CPU features returns the same computation with other last bits, mode
shapes with another sign, and errors at the reference's round-off anywhere below it. The
figures must not notice: every store below is rendered as written and again after its
every float (datasets and attributes) was multiplied by 1 + 1e-12·s (s a fixed sign
pattern, :func:`ringsuite.reproducibility.perturb.perturb_array`), every other mode
shape's sign flipped and every value below a figure's stated floor moved within it; the
PNG files must be the same bytes. Before the fixed grid, the floors and the oriented
shapes, the mode figure (flipped signs) and the convergence figure (round-off errors
drawn as values, the axis rescaled) differed.
"""

from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest

from ringsuite.report.convergence import BEAM_ERROR_FLOOR
from ringsuite.report.figures import save_figure
from ringsuite.report.writer import render_study
from ringsuite.reproducibility import perturb
from ringsuite.study.case_result import CaseResult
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


BUILDERS = (free_shape_store, table1_store, in_bore_store, conformability_store,
            sections_store, convergence_store)


def _another_machine(path, monkeypatch) -> None:
    """Rewrite the store at ``path`` as another machine might have written it."""
    monkeypatch.setenv(perturb.ENV, EPS)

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
        obj[...] = a

    with h5py.File(path, "r+") as f:
        f.visititems(visit)
    monkeypatch.delenv(perturb.ENV)


def _pngs(store, out) -> dict[str, bytes]:
    out.mkdir()
    figs = {stem: fig for r in render_study(store) for stem, fig in r.figures.items()}
    return {stem: save_figure(fig, out / f"{stem}.png", dpi=110).read_bytes()
            for stem, fig in figs.items()}


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_figures_are_the_same_bytes_from_another_machines_store(build, tmp_path, monkeypatch):
    (tmp_path / "a").mkdir()
    store = build(tmp_path / "a")
    (tmp_path / "b").mkdir()
    moved = tmp_path / "b" / store.path.name
    shutil.copy(store.path, moved)
    _another_machine(moved, monkeypatch)
    plain, other = _pngs(store, tmp_path / "pa"), _pngs(open_study(moved), tmp_path / "pb")
    assert plain and plain.keys() == other.keys()
    differ = [stem for stem in plain if plain[stem] != other[stem]]
    assert not differ, f"figures differ: {differ}"
    assert all(b"matplotlib" not in png for png in plain.values())   # no version chunk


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
