"""Frequency response estimate H1 = S_xy / S_xx (Welch averages) and its peaks.

H1 is the least-squares FRF estimate for noise on the output: the input's own spectrum
(including the ripple of a finite chirp a few Hz below its end) divides out, so a peak
that is an artefact of the excitation shows in a plain response spectrum but not in H1.
The coherence γ² = |S_xy|² / (S_xx S_yy) tells where the estimate is meaningful.

Scale invariance: the spectra are formed of the records divided by a power of two near
their peaks (:func:`binary_scale`, exact in floating point), so records of any finite
magnitude give the same H1 to the last bit, rescaled (a record near 1e300 overflowed the
squares of the Welch averages, one near 1e-300 underflowed them to zero); an H1 beyond the
float range is :class:`FRFRangeError`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import csd, find_peaks, welch

from ringsuite.errors import RingsuiteError

#: Sample rates [Hz] whose Welch densities (∝ 1/fs) of unit-scaled records stay far from
#: the float range; outside, the spectra are formed at 1 Hz (H1 and γ² do not depend on it).
SAFE_RATE = (1e-100, 1e100)


def binary_scale(x: np.ndarray) -> int:
    """The exponent e with ``max |x| · 2^-e`` in [0.5, 1) (0 for an all-zero or empty
    ``x``): dividing by ``2^e`` (``np.ldexp(x, -e)``) is exact and brings any finite
    record to unit size, so that its squares neither overflow nor underflow."""
    top = float(np.max(np.abs(x))) if np.size(x) else 0.0
    return int(np.frexp(top)[1]) if top > 0 and np.isfinite(top) else 0


class FRFRangeError(RingsuiteError):
    """An H1 (or a fit of it) beyond the float range: the response is more than ~1e308
    times the excitation. ``response`` names the response when the caller knows it."""

    def __init__(self, message: str, response: str | None = None) -> None:
        super().__init__(message)
        self.response = response

    def __reduce__(self):
        return type(self), (str(self), self.response)


def times_power_of_two(values, exponent) -> np.ndarray:
    """``values · 2^exponent``, real or complex (``exponent`` an int or an array that
    broadcasts against ``values``): exact unless the result leaves the normal range."""
    values = np.asarray(values)
    if not np.iscomplexobj(values):
        return np.ldexp(values, exponent)
    out = np.empty(np.broadcast_shapes(values.shape, np.shape(exponent)), dtype=complex)
    out.real = np.ldexp(values.real, exponent)
    out.imag = np.ldexp(values.imag, exponent)
    return out


def rescale_to_range(values: np.ndarray, exponent: int, what: str) -> np.ndarray:
    """``values · 2^exponent``, or :class:`FRFRangeError` when that leaves the float range
    (``what`` names the quantity in the message)."""
    with np.errstate(over="ignore"):
        out = times_power_of_two(values, exponent)
    if not np.all(np.isfinite(out)):
        raise FRFRangeError(f"{what} exceeds the float range (about 1e308): the response "
                            f"is about 2^{exponent} = 1e{exponent * np.log10(2):.0f} times "
                            "the excitation; check the record's units")
    return out


def check_band(band) -> tuple[float, float]:
    """``(f_lo, f_hi)`` [Hz] as floats, or a RingsuiteError unless 0 < f_lo < f_hi."""
    if len(band) != 2 or not (0 < band[0] < band[1]):
        raise RingsuiteError(f"band must be (f_lo, f_hi) with 0 < f_lo < f_hi, got {band!r}")
    return float(band[0]), float(band[1])

@dataclass(frozen=True)
class FRF:
    """An H1 frequency-response estimate.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (nf,)
        Frequencies (Hz).
    h1 : ndarray, shape (nf,), complex
        S_xy / S_xx (output unit per input unit).
    coherence : ndarray, shape (nf,)
        Ordinary coherence γ² in [0, 1].
    resolution_hz : float
        Frequency spacing fs / nperseg (Hz).
    """

    frequencies_hz: np.ndarray
    h1: np.ndarray
    coherence: np.ndarray
    resolution_hz: float


@dataclass(frozen=True)
class FRFPeak:
    """A peak of |H1|: frequency (Hz, parabolic refinement), |H1| and coherence there."""

    frequency_hz: float
    magnitude: float
    coherence: float


def h1_estimate(x, y, fs: float, nperseg: int | None = None, window: str = "hann",
                overlap: float = 0.5) -> FRF:
    """H1 = S_xy / S_xx of input ``x`` and output ``y`` with Welch averaging.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Input (excitation) and output (response), same sampling.
    fs : float
        Sample rate (Hz).
    nperseg : int, optional
        Segment length; default ``n // 4`` (four segments, 50 % overlap: seven averages).
    window : str
        Window name for :func:`scipy.signal.welch`.
    overlap : float
        Segment overlap fraction in [0, 1).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 1 or x.shape != y.shape or x.size < 16:
        raise RingsuiteError(f"x and y must be 1-D of equal length >= 16, got {x.shape}, {y.shape}")
    if not (np.isfinite(fs) and fs > 0):
        raise RingsuiteError(f"sample rate must be positive, got {fs}")
    if not 0 <= overlap < 1:
        raise RingsuiteError(f"overlap must be in [0, 1), got {overlap}")
    nper = x.size // 4 if nperseg is None else int(nperseg)
    if not 8 <= nper <= x.size:
        raise RingsuiteError(f"nperseg must be in [8, {x.size}], got {nper}")
    nov = int(overlap * nper)
    ex, ey = binary_scale(x), binary_scale(y)
    x, y = np.ldexp(x, -ex), np.ldexp(y, -ey)    # (exact: see the module docstring)
    # the densities scale as 1/fs, H1 and γ² not: an extreme rate (1e300 Hz: γ² NaN,
    # 1e-300 Hz: overflow) is taken as 1 Hz and the frequencies scaled back
    rate = fs if SAFE_RATE[0] < fs < SAFE_RATE[1] else 1.0
    f, sxx = welch(x, rate, window=window, nperseg=nper, noverlap=nov)
    _, syy = welch(y, rate, window=window, nperseg=nper, noverlap=nov)
    _, sxy = csd(x, y, rate, window=window, nperseg=nper, noverlap=nov)
    f = f * (fs / rate)
    with np.errstate(divide="ignore", invalid="ignore"):
        h1 = np.where(sxx > 0, sxy / sxx, 0.0)
        coh = np.where((sxx > 0) & (syy > 0), np.abs(sxy) ** 2 / (sxx * syy), 0.0)
    h1 = rescale_to_range(h1, ey - ex, "H1 = S_xy/S_xx")
    return FRF(frequencies_hz=f, h1=h1, coherence=np.clip(coh.real, 0, 1),
               resolution_hz=float(fs / nper))


def frf_peaks(frf: FRF, band=None, prominence: float = 0.05,
              min_coherence: float = 0.0) -> list[FRFPeak]:
    """Peaks of |H1| inside ``band`` with coherence at least ``min_coherence``.

    ``prominence`` is a fraction of the largest |H1| in the band. The coherence filter is
    off by default: the free ringing of an undamped mode after a sweep has crossed it is
    not coherent with the excitation within a Welch segment, so γ² drops right at the
    resonances of a sweep response (each peak reports its γ²).
    """
    f, mag = frf.frequencies_hz, np.abs(frf.h1)
    sel = np.ones_like(f, dtype=bool) if band is None else (f >= band[0]) & (f <= band[1])
    if not np.any(sel):
        raise RingsuiteError(f"no FRF line inside band {band}")
    top = float(mag[sel].max())
    if not top > 0:
        return []
    unit = np.ldexp(mag, -binary_scale(mag[sel]))   # (exact: 2 y1 cannot overflow below)
    idx, _ = find_peaks(np.where(sel, unit, 0.0), prominence=prominence * float(unit[sel].max()))
    out = []
    for i in idx:
        if frf.coherence[i] < min_coherence:
            continue
        fi = f[i]
        if 0 < i < f.size - 1:
            y0, y1, y2 = unit[i - 1:i + 2]
            d = y0 - 2 * y1 + y2
            if d < 0:
                fi = f[i] + 0.5 * (y0 - y2) / d * (f[1] - f[0])
        out.append(FRFPeak(float(fi), float(mag[i]), float(frf.coherence[i])))
    return out
