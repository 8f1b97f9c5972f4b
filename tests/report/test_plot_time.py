"""Time-domain figures: files written, secondary excitation axis, bad input."""

import numpy as np
import pytest

from ringsuite.analysis.frf import h1_estimate
from ringsuite.analysis.response_frequencies import ResponseFrequency
from ringsuite.analysis.wavelet import scalogram
from ringsuite.dynamics.excitation import paper_sweep
from ringsuite.errors import RingsuiteError
from ringsuite.report.plot_time import plot_frf, plot_scalogram, plot_time_history

FS = 500.0
T = np.arange(2000) / FS


def test_scalogram_figure_with_excitation_axis(tmp_path):
    sc = scalogram(np.sin(2 * np.pi * 20 * T), FS, band=(5, 60), n_freqs=60)
    sweep = paper_sweep()
    peak = ResponseFrequency(20.0, "axial", 1.0, 1.0, 1.7)
    path = tmp_path / "sub" / "s.png"
    fig = plot_scalogram(sc, path, title="t", excitation_frequency=sweep.instantaneous_frequency,
                         peaks=[peak])
    assert path.read_bytes()[:4] == b"\x89PNG"
    ax = fig.axes[0]
    assert ax.get_yscale() == "log"
    labels = [c.get_xlabel() for c in ax.child_axes]
    assert "excitation frequency [Hz]" in labels
    # secondary axis maps time to the sweep's instantaneous frequency
    sec = ax.child_axes[0]
    assert sec._functions[0](np.array([2.0]))[0] == pytest.approx(9.9 * 2 + 0.5, rel=1e-3)
    fig2 = plot_scalogram(sc, None, color_scale="linear",
                          excitation_frequency=(T, 9.9 * T + 0.5))
    assert fig2.axes


def test_frf_and_history(tmp_path):
    u = np.random.default_rng(0).normal(size=2000)
    frf = {"axial": h1_estimate(u, 3 * u, FS)}
    plot_frf(frf, tmp_path / "h.png", band=(1, 100))
    assert (tmp_path / "h.png").exists()
    fig = plot_time_history(T, {"axial": u, "radial": -u}, tmp_path / "x.png",
                            secondary=paper_sweep().instantaneous_frequency)
    assert len(fig.axes) >= 2 and (tmp_path / "x.png").exists()


def test_bad_input():
    sc = scalogram(np.sin(2 * np.pi * 20 * T), FS, band=(5, 60), n_freqs=20)
    with pytest.raises(RingsuiteError, match="color_scale"):
        plot_scalogram(sc, color_scale="cubic")
    with pytest.raises(RingsuiteError, match="no FRF"):
        plot_frf({})
    with pytest.raises(RingsuiteError, match="no signals"):
        plot_time_history(T, {})


def test_sweep_summary():
    import json

    from ringsuite.dynamics.base_excitation import run_base_excitation

    f = np.array([24.5, 42.1])
    res = run_base_excitation(np.eye(2), np.diag((2 * np.pi * f) ** 2), np.ones(2),
                              {"axial": np.array([1.0, 0.5])}, paper_sweep(), duration=10.0,
                              rate=500.0)
    summary = res.summary()
    json.dumps(summary)  # JSON-ready
    assert summary["nfev_model"] == 0 and summary["n_modes_kept"] == 2
    assert summary["sample_rate_hz"] == pytest.approx(500.0)


def test_scalogram_hatches_the_cone_and_labels_the_excitation_line():
    from ringsuite.analysis.wavelet import cone_of_influence

    sc = scalogram(np.sin(2 * np.pi * 20 * T), FS, band=(5, 60), n_freqs=40, n_cycles=10)
    fig = plot_scalogram(sc, excitation_frequency=paper_sweep().instantaneous_frequency)
    ax = fig.axes[0]
    cones = {c.get_gid(): c for c in ax.collections if c.get_gid() in ("cone-start",
                                                                        "cone-end")}
    assert set(cones) == {"cone-start", "cone-end"}
    assert all(c.get_hatch() for c in cones.values())
    st = 10 / (2 * np.pi * sc.frequencies_hz)          # σ_t of each row, from the definition
    for gid, expect in (("cone-start", 3 * st), ("cone-end", sc.duration - 3 * st)):
        v = cones[gid].get_paths()[0].vertices
        for f, te in zip(sc.frequencies_hz[::7], expect[::7], strict=True):
            at = v[np.isclose(v[:, 1], f), 0]
            # the hatched span at this row runs from the record end to 3 σ_t from it
            assert np.any(np.isclose(at, te, rtol=1e-9))
            edge = 0.0 if gid == "cone-start" else sc.duration
            assert np.any(np.isclose(at, edge, atol=1e-12))
    np.testing.assert_allclose(cone_of_influence(sc.frequencies_hz, 10, sc.duration)[0],
                               np.minimum(3 * st, sc.duration))
    labels = ax.get_legend_handles_labels()[1]
    assert "excitation frequency f(t)" in labels
    assert any(lbl.startswith("cone of influence") for lbl in labels)
    line = next(ln for ln in ax.lines if ln.get_gid() == "excitation")
    np.testing.assert_allclose(line.get_ydata(), 9.9 * line.get_xdata() + 0.5, rtol=1e-9)
    # a stored scalogram without a cone draws none unless given one
    from types import SimpleNamespace

    bare = SimpleNamespace(t=sc.t, frequencies_hz=sc.frequencies_hz, magnitude=sc.magnitude)
    ax2 = plot_scalogram(bare).axes[0]
    assert not [c for c in ax2.collections if c.get_gid() == "cone-start"]
    ax3 = plot_scalogram(bare, cone=cone_of_influence(sc.frequencies_hz, 10, sc.duration),
                         duration=sc.duration).axes[0]
    assert [c for c in ax3.collections if c.get_gid() == "cone-start"]
