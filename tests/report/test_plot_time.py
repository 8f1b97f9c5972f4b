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


def test_plot_sweep_and_summary(tmp_path):
    import json

    from ringsuite.analysis.response_frequencies import response_frequencies
    from ringsuite.dynamics.base_excitation import run_base_excitation
    from ringsuite.report.plot_time import plot_sweep

    f = np.array([24.5, 42.1])
    res = run_base_excitation(np.eye(2), np.diag((2 * np.pi * f) ** 2), np.ones(2),
                              {"axial": np.array([1.0, 0.5])}, paper_sweep(), duration=10.0,
                              rate=500.0)
    summary = res.summary()
    json.dumps(summary)  # JSON-ready
    assert summary["nfev_model"] == 0 and summary["n_modes_kept"] == 2
    assert summary["sample_rate_hz"] == pytest.approx(500.0)
    paths = plot_sweep(res, tmp_path / "sw", peaks=response_frequencies(res))
    assert len(paths) == 2
    for p in paths:
        assert open(p, "rb").read(4) == b"\x89PNG"
