"""Response frequencies of a synthetic chirp response: natural frequencies, tagging."""

import numpy as np
import pytest

from ringsuite.analysis.response_frequencies import (
    analyse_signals,
    check_band_content,
    format_table,
    response_frequencies,
    tag_peaks,
    welch_band_bins,
)
from ringsuite.analysis.wavelet import scalogram
from ringsuite.dynamics.base_excitation import run_base_excitation
from ringsuite.dynamics.excitation import paper_sweep
from ringsuite.errors import RingsuiteError

# the paper's Table 5 numerical frequencies plus two modes above the band
FREQS = np.array([24.5, 42.1, 76.2, 96.4, 180.0, 600.0])
AXIAL = np.array([1.0, 0.3, 0.02, 0.05, 0.1, 0.1])   # modes 1, 2 out-of-plane
RADIAL = np.array([0.1, 0.01, 0.5, 1.0, 0.1, 0.1])   # modes 3, 4 in-plane


@pytest.fixture(scope="module")
def sweep():
    M, K = np.eye(6), np.diag((2 * np.pi * FREQS) ** 2)
    return run_base_excitation(M, K, 0.5 * np.ones(6), {"axial": AXIAL, "radial": RADIAL},
                               paper_sweep(), duration=10.0, rate=2000.0)


def test_extracted_frequencies_are_the_natural_frequencies(sweep):
    found = response_frequencies(sweep, band=(1, 100))
    assert len(found) == 4
    for rf, f_n in zip(found, FREQS[:4], strict=True):
        # within a quarter of the wavelet's resolution, and within 1 %
        assert abs(rf.frequency_hz - f_n) < 0.25 * rf.frequency_resolution_hz
        assert rf.frequency_hz == pytest.approx(f_n, rel=0.01)
    assert [rf.direction for rf in found] == ["axial", "axial", "radial", "radial"]
    for rf in found:
        assert rf.magnitudes[rf.direction] == max(rf.magnitudes.values())
        assert rf.magnitude > 0 and 0 <= rf.time_s <= 10.0


def test_velocity_and_matrix_outputs(sweep):
    vel = response_frequencies(sweep, quantity="velocity")
    assert [round(rf.frequency_hz / 10) for rf in vel] == [2, 4, 8, 10]
    with pytest.raises(RingsuiteError, match="quantity"):
        response_frequencies(sweep, quantity="strain")
    with pytest.raises(RingsuiteError, match="frame"):
        response_frequencies(sweep, frame="rotating")


def test_single_output_tags_everything_with_it():
    fs = 1000.0
    t = np.arange(8000) / fs
    x = np.cos(2 * np.pi * 30 * t) + 0.2 * np.cos(2 * np.pi * 55 * t)
    res = analyse_signals({"radial": x}, fs, band=(10, 100))
    assert [rf.direction for rf in res.response_frequencies] == ["radial", "radial"]
    assert [round(rf.frequency_hz) for rf in res.response_frequencies] == [30, 55]
    assert res.frf == {}
    text = format_table(res.response_frequencies)
    assert "30.0" in text and "radial" in text


def test_two_outputs_same_tone_tagged_by_the_stronger():
    fs = 1000.0
    t = np.arange(8000) / fs
    x = np.cos(2 * np.pi * 40 * t)
    found = tag_peaks({"axial": scalogram(0.1 * x, fs, band=(10, 100)),
                       "radial": scalogram(x, fs, band=(10, 100))})
    assert len(found) == 1 and found[0].direction == "radial"
    assert found[0].magnitudes["axial"] == pytest.approx(0.1 * found[0].magnitude, rel=1e-6)


def test_h1_next_to_the_wavelet():
    fs = 1000.0
    rng = np.random.default_rng(3)
    u = rng.normal(size=20000)
    res = analyse_signals({"axial": 2.0 * u}, fs, excitation=u, band=(5, 100))
    np.testing.assert_allclose(np.abs(res.frf["axial"].h1[5:200]), 2.0, rtol=1e-10)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"band": (10, 5)}, "band"),
        ({"band": (1, 600)}, "fs/2"),
        ({"responses": {}}, "no responses"),
        ({"fs": 0.0}, "sample rate"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"responses": {"axial": np.ones(1000)}, "fs": 1000.0}
    args.update(kwargs)
    with pytest.raises(RingsuiteError, match=match):
        analyse_signals(**args)


def test_classify_response_never_calls_a_sweep_artefact_a_mode():
    from ringsuite.analysis.response_frequencies import classify_response

    nat = [24.5, 42.1, 76.2, 131.0]  # the last one above the swept band
    swept = (0.5, 99.5)
    assert classify_response(24.8, nat, swept, 0.4) == "mode"
    assert classify_response(76.0, nat, swept, 1.0) == "mode"
    assert classify_response(99.0, nat, swept, 1.3) == "end_of_sweep"  # 131 Hz is not crossed
    assert classify_response(99.0, [*nat, 101.0], swept, 8.0) == "end_of_sweep"  # nor 101 Hz
    assert classify_response(0.9, nat, swept, 0.2) == "edge"
    assert classify_response(60.0, nat, swept, 0.8) == "other"
    # a natural frequency just inside the band makes the same response a mode
    assert classify_response(99.0, [*nat, 98.5], swept, 1.3) == "mode"


def test_welch_band_bins_counts_the_grid_it_does_not_build():
    """The band's bins of the Welch grid (a quarter of the record, >= 8 samples), counted
    in closed form, equal those of the grid itself (``np.fft.rfftfreq``), edges included;
    a 10 ms record at 1 kHz has none in 1-100 Hz (bins every 125 Hz)."""
    rng = np.random.default_rng(7)
    for n, fs in [(10, 1e3), (39, 1e3), (40, 1e3), (7, 210.0), (2000, 1e3),
                  *zip(rng.integers(8, 5000, 40), rng.uniform(201.0, 2e4, 40), strict=True)]:
        nper = min(int(n), max(8, int(n) // 4))
        f = np.fft.rfftfreq(nper, 1.0 / fs)
        assert welch_band_bins(int(n), fs, (1.0, 100.0))[0] == \
            np.count_nonzero((f >= 1.0) & (f <= 100.0)), (n, fs)
    assert welch_band_bins(10, 1e3, (1.0, 100.0)) == (0, 125.0)
    with pytest.raises(RingsuiteError, match="too short for the band"):
        check_band_content(np.sin(np.arange(30.0)), 1e3, (1.0, 100.0))
