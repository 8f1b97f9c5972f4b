"""Bias of scalogram-read natural frequencies on a damped sweep response.

A damped mode driven by a sweep rings down after the sweep has crossed it, so the part of
the record where it is forced *below* resonance (as the sweep approaches) weighs more in
the scalogram than for an undamped mode, whose free ringing lasts to the end of the
record. The wavelet ridge then sits below the natural frequency (a pure free decay alone
would put it at f_n√(1 − ζ²): the Morlet's Gaussian window does not move the peak of a
decaying exponential beyond O(ζ²)). :func:`measure_bias` measures it on a one-mode record
for every peak reading the suite has: the wavelet response frequency of ``ringsuite
analyse`` (the ``hybrid`` statistic), the time-mean and time-max marginals, the Welch H1
peak, and the modal identification (LSCF).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ringsuite.analysis.frf import frf_peaks, h1_estimate
from ringsuite.analysis.modal_identification import identify_modes
from ringsuite.analysis.wavelet import find_spectral_peaks, scalogram
from ringsuite.dynamics.excitation import LinearSweep
from ringsuite.dynamics.modal_propagation import propagate_modes
from ringsuite.errors import RingsuiteError


@dataclass(frozen=True)
class RidgeBias:
    """Relative errors (f_read − f_n)/f_n of each peak reading on one record.

    Attributes
    ----------
    frequency_hz : float
        Natural frequency f_n of the mode (Hz).
    damping_ratio : float
        Its damping ratio ζ.
    sweep_rate_hz_per_s : float
        Rate of the linear sweep (Hz/s).
    wavelet : float
        ``ringsuite analyse``'s response frequency (hybrid statistic), relative error.
    wavelet_mean, wavelet_max : float
        Peaks of the time-mean and time-max scalogram marginals, relative errors.
    h1_peak : float
        Peak of the Welch H1 (n/4 segments), relative error.
    lscf : float
        Modal identification (LSCF on whole-record H1), relative error (NaN if missed).
    lscf_damping : float
        Relative error of the identified damping ratio (NaN if missed).
    """

    frequency_hz: float
    damping_ratio: float
    sweep_rate_hz_per_s: float
    wavelet: float
    wavelet_mean: float
    wavelet_max: float
    h1_peak: float
    lscf: float
    lscf_damping: float


def one_mode_sweep_record(frequency_hz: float, damping_ratio: float, sweep_rate_hz_per_s: float,
                          rate: float = 1000.0, f_start_hz: float = 0.5,
                          f_end_hz: float = 100.0, envelope=(1e-3,)):
    """Relative response of one mode to a linear clamp sweep ``f_start → f_end``.

    The mode obeys ``η̈ + 2ζωη̇ + ω²η = −z̈(t)`` from rest; the record lasts until the sweep
    reaches ``f_end_hz`` (like the paper's, which stops at the end of the sweep).

    Returns
    -------
    t, z, eta : ndarray
        Times (s), clamp displacement (m) and response (m).
    """
    if not sweep_rate_hz_per_s > 0:
        raise RingsuiteError(f"sweep rate must be positive, got {sweep_rate_hz_per_s}")
    duration = (f_end_hz - f_start_hz) / sweep_rate_hz_per_s
    sweep = LinearSweep(f_start_hz, f_end_hz, duration, envelope=envelope)
    n = round(duration * rate)
    d, _, _ = propagate_modes([2 * np.pi * frequency_hz], [[1.0]], [sweep.acceleration],
                              1 / rate, n, [[1.0]], zeta=damping_ratio, drift_tol=1e-10)
    t = np.arange(n) / rate
    return t, sweep.displacement(t), d[0]


def _nearest(values, f):
    values = [v for v in values if np.isfinite(v)]
    if not values:
        return np.nan
    return float(min(values, key=lambda v: abs(v - f)) / f - 1)


def measure_bias(frequency_hz: float, damping_ratio: float, sweep_rate_hz_per_s: float,
                 rate: float = 1000.0, n_cycles: float = 12.0, band=(1.0, 100.0)
                 ) -> RidgeBias:
    """Relative error of every peak reading for one mode, ζ and sweep rate (no noise)."""
    _, z, eta = one_mode_sweep_record(frequency_hz, damping_ratio, sweep_rate_hz_per_s, rate)
    f = np.geomspace(band[0] / 1.15, min(band[1] * 1.15, 0.45 * rate), 300)
    sc = scalogram(eta, rate, f, n_cycles=n_cycles)
    read = {stat: _nearest([p.frequency_hz for p in find_spectral_peaks(sc, band=band,
                                                                       statistic=stat)],
                           frequency_hz)
            for stat in ("hybrid", "mean", "max")}
    h1 = h1_estimate(z, eta, rate)
    h1_read = _nearest([p.frequency_hz for p in frf_peaks(h1, band=band)], frequency_hz)
    ident = identify_modes({"response": eta}, rate, excitation=z, band=band)
    near = [m for m in ident.modes if abs(m.frequency_hz / frequency_hz - 1) < 0.02]
    best = min(near, key=lambda m: abs(m.frequency_hz - frequency_hz)) if near else None
    return RidgeBias(float(frequency_hz), float(damping_ratio), float(sweep_rate_hz_per_s),
                     read["hybrid"], read["mean"], read["max"], h1_read,
                     best.frequency_hz / frequency_hz - 1 if best else np.nan,
                     best.damping_ratio / damping_ratio - 1 if best and damping_ratio > 0
                     else np.nan)
