"""H1 estimate on a known SDOF system."""

import numpy as np
import pytest
from scipy import signal

from ringsuite.analysis.frf import frf_peaks, h1_estimate
from ringsuite.errors import RingsuiteError

FS, F0, ZETA = 1000.0, 40.0, 0.02


@pytest.fixture(scope="module")
def sdof_record():
    rng = np.random.default_rng(0)
    n = 200_000
    u = rng.normal(size=n)
    w = 2 * np.pi * F0
    sys = signal.StateSpace([[0, 1], [-w * w, -2 * ZETA * w]], [[0], [1]], [[1, 0]], [[0]])
    _, y, _ = signal.lsim(sys, u, np.arange(n) / FS)
    noise = 0.005 * np.std(y) * rng.normal(size=n)  # output noise: H1 stays unbiased
    return u, y + noise


def test_h1_matches_sdof_receptance(sdof_record):
    u, y = sdof_record
    frf = h1_estimate(u, y, FS, nperseg=4096)
    f = frf.frequencies_hz
    w, om = 2 * np.pi * F0, 2 * np.pi * f
    exact = 1 / (w * w - om**2 + 2j * ZETA * w * om)
    # lsim interpolates the input linearly between samples: the effective input is the
    # sampled one filtered by sinc²(f/fs)
    exact = exact * np.sinc(f / FS) ** 2
    sel = (f > 5) & (f < 100)
    assert np.abs(np.abs(frf.h1[sel]) / np.abs(exact[sel]) - 1).max() < 0.05
    assert frf.resolution_hz == pytest.approx(FS / 4096)
    assert np.all(frf.coherence[sel] > 0.8)


def test_h1_peak_at_natural_frequency(sdof_record):
    u, y = sdof_record
    peaks = frf_peaks(h1_estimate(u, y, FS, nperseg=4096), band=(5, 150))
    assert len(peaks) == 1
    # damped peak of the receptance: f0 sqrt(1 - 2ζ²)
    assert peaks[0].frequency_hz == pytest.approx(F0 * np.sqrt(1 - 2 * ZETA**2), abs=0.25)


@pytest.mark.parametrize(
    "args, match",
    [
        ((np.ones(10), np.ones(10), 100.0), "length"),
        ((np.ones(100), np.ones(99), 100.0), "length"),
        ((np.ones(100), np.ones(100), -1.0), "sample rate"),
        ((np.ones(100), np.ones(100), 100.0, 4), "nperseg"),
    ],
)
def test_bad_input(args, match):
    with pytest.raises(RingsuiteError, match=match):
        h1_estimate(*args)


def test_bad_band():
    frf = h1_estimate(np.random.default_rng(1).normal(size=256), np.ones(256), 100.0)
    with pytest.raises(RingsuiteError, match="band"):
        frf_peaks(frf, band=(200, 300))


def test_chirp_artefacts_show_in_the_plain_spectrum_but_not_in_h1():
    from ringsuite.dynamics.excitation import paper_sweep

    fs = 1000.0
    t = np.arange(10000) / fs
    x = paper_sweep().displacement(t)
    w = 2 * np.pi * F0
    sys = signal.StateSpace([[0, 1], [-w * w, -2 * ZETA * w]], [[0], [w * w]], [[1, 0]], [[0]])
    _, y, _ = signal.lsim(sys, x, t)
    _, syy = signal.welch(y, fs, nperseg=2500)
    plain, _ = signal.find_peaks(syy, prominence=1e-3 * syy.max())
    assert len(plain) > 1  # the response spectrum carries the chirp's own structure
    peaks = frf_peaks(h1_estimate(x, y, fs, nperseg=2500), band=(1, 99))
    assert len(peaks) == 1 and peaks[0].frequency_hz == pytest.approx(F0, abs=0.5)


@pytest.mark.parametrize("ex, ey", [(1000, 0), (0, 1000), (1000, 1000), (-1000, 0),
                                    (0, -1000), (-1000, -1000)])
def test_h1_is_scale_invariant_to_the_last_bit(sdof_record, ex, ey):
    """H1 is linear in the response and inverse in the excitation, the coherence neither:
    records scaled by 2^±1000 (about 1e±301, finite) give the unscaled H1 times
    2^(ey - ex) and the same coherence, bit for bit (the Welch squares overflowed near
    1e300: |H1| nan, γ² nan; underflowed near 1e-300: H1 = 0)."""
    u, y = (v[:8192] for v in sdof_record)
    ref = h1_estimate(u, y, FS, nperseg=1024)
    got = h1_estimate(np.ldexp(u, ex), np.ldexp(y, ey), FS, nperseg=1024)
    assert np.array_equal(got.h1.real, np.ldexp(ref.h1.real, ey - ex))
    assert np.array_equal(got.h1.imag, np.ldexp(ref.h1.imag, ey - ex))
    assert np.array_equal(got.coherence, ref.coherence)


def test_h1_beyond_the_float_range_is_a_clear_error(sdof_record):
    from ringsuite.analysis.frf import FRFRangeError

    u, y = (v[:4096] for v in sdof_record)
    with pytest.raises(FRFRangeError, match=r"exceeds the float range.*units"):
        h1_estimate(1e-300 * u, 1e300 * y, FS)


def test_peaks_of_an_h1_near_the_float_limit(sdof_record):
    """|H1| in [2^1023, 2^1024) (9e307-1.8e308): the parabolic refinement's y0 - 2 y1 + y2
    overflowed (inf - inf, the peak's frequency NaN); the peaks are those of the
    unit-scaled H1 (2^k scaling exact)."""
    import dataclasses

    from ringsuite.analysis.frf import binary_scale, times_power_of_two

    u, y = sdof_record
    ref = h1_estimate(u, y, FS, nperseg=4096)
    big = dataclasses.replace(ref, h1=times_power_of_two(ref.h1, 1024 - binary_scale(ref.h1)))
    got, want = frf_peaks(big, band=(5, 100)), frf_peaks(ref, band=(5, 100))
    assert want and [p.frequency_hz for p in got] == pytest.approx(
        [p.frequency_hz for p in want], rel=1e-12)


@pytest.mark.parametrize("fs", [1e300, 1e-300, 1e-310, 1.7e308])
def test_h1_at_extreme_sample_rates(sdof_record, fs):
    """H1 and γ² do not depend on the sample rate, the frequencies scale with it: at
    1e300 Hz γ² was NaN (the densities, ∝ 1/fs, underflowed), at 1e-300 Hz and below the
    squares overflowed."""
    u, y = (v[:8192] for v in sdof_record)
    ref = h1_estimate(u, y, FS, nperseg=1024)
    got = h1_estimate(u, y, fs, nperseg=1024)
    # (the densities' factor 1/(fs Σw²) rounds differently at 1 Hz: last bits)
    assert np.abs(got.h1 - ref.h1).max() <= 1e-13 * np.abs(ref.h1).max()
    assert got.coherence == pytest.approx(ref.coherence, rel=1e-12, abs=1e-14)
    assert got.frequencies_hz == pytest.approx(ref.frequencies_hz * (fs / FS), rel=1e-12)
    assert got.resolution_hz == pytest.approx(fs / 1024, rel=1e-15)
