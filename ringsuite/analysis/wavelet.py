"""Complex Morlet continuous wavelet transform, scalograms and response-frequency extraction.

Implementation: FFT-based (not PyWavelets), chosen because it is exact in the frequency
domain, normalised so that amplitudes read directly, and fast (the analytic wavelet is
band-limited, so each frequency row is inverse-transformed at a reduced length, which
is an exact decimation; no convolution in time). For a frequency f the wavelet is

    ψ_f(t) = exp(2πi f t) · exp(−t² / (2 σ_t²)),   σ_t = n_cycles / (2π f),

applied through its spectrum ``Ψ̂_f(ν) = exp(−(ν − f)² / (2 σ_f²))`` (ν > 0 only, the analytic
Morlet; σ_f = f / n_cycles = 1 / (2π σ_t)) with the *amplitude* (L1) normalisation

    W(f, t) = IFFT[ 2 X(ν) Ψ̂_f(ν) ](t),

so a tone ``A cos(2π f0 t)`` gives ``|W(f0, t)| = A`` and ``|W(f, t)| = A exp(−(f − f0)²/(2σ_f²))``:
its magnitude peak sits *exactly* at f0 on any frequency grid. (PyWavelets' ``cwt`` with
``cmorB-C`` is L2-normalised: its |W| carries an extra √scale, which moves a tone's peak
low, 1.7 % for ``cmor1.5-1.0``; dividing by √scale removes the bias. The tests check this
implementation against PyWavelets on that basis.)

Resolution (σ_t, σ_f from the definition). The wavelet of row f has the Gaussian envelope
``g(t) = exp(−t²/(2σ_t²))`` with σ_t = n_cycles / (2π f): read as a weight,
``∫ t² g dt / ∫ g dt = σ_t²``, so σ_t is the standard deviation of the envelope, the time
spread of a row (s). Its spectrum is the Fourier transform of g shifted to f,
``∝ exp(−(ν − f)²/(2σ_f²))`` with σ_f = 1/(2π σ_t) = f / n_cycles, the same kind of spread in
frequency (Hz): σ_t σ_f = 1/(2π), the Gabor limit for these (amplitude) spreads. Two lines
closer than ≈ 2σ_f merge. ``tests/analysis/test_wavelet.py`` measures both spreads on the
transform of an impulse and of a set of tones (an independent, numerical reading).

Cone of influence. The record is zero-padded, so a row at time t sees the record end through
the tail of its envelope. For a tone at the row's frequency that starts at t = 0, the
transform is the tone times the envelope's weight inside the record,
``|W(f, t)| = A Φ(t/σ_t)`` (Φ the standard normal CDF): at 1, 2, 3 σ_t from an end |W| is
84.1 %, 97.7 %, 99.87 % of A. :func:`cone_of_influence` gives, per row, the spans within
``n_sigma`` σ_t (default 3, a reduction below 0.14 %) of either end; the scalogram figures
hatch them and :func:`time_marginal` leaves them out.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.fft
from scipy.signal import find_peaks

from ringsuite.errors import RingsuiteError

#: Spectrum is treated as zero beyond this many σ_f from the centre frequency.
KERNEL_SIGMAS = 8.0


@dataclass(frozen=True)
class Scalogram:
    """Magnitude of a complex Morlet CWT on a time × frequency grid.

    Attributes
    ----------
    t : ndarray, shape (nt,)
        Times of the columns (s), measured from the first sample.
    frequencies_hz : ndarray, shape (nf,)
        Centre frequencies of the rows (Hz), ascending.
    magnitude : ndarray, shape (nf, nt)
        |W| in the units of the signal (a tone of amplitude A reads A).
    n_cycles : float
        Morlet parameter (cycles per ±1 σ_t·2π): σ_f = f / n_cycles.
    sample_rate : float
        Sample rate of the analysed signal (Hz).
    duration : float
        Record length (s).
    """

    t: np.ndarray
    frequencies_hz: np.ndarray
    magnitude: np.ndarray
    n_cycles: float
    sample_rate: float
    duration: float

    def __repr__(self) -> str:
        f = self.frequencies_hz
        return (f"Scalogram({f.size} x {self.t.size}, f = {f[0]:.3g}-{f[-1]:.3g} Hz, "
                f"t = 0-{self.duration:.3g} s, n_cycles={self.n_cycles:g})")

    def cone_of_influence(self, n_sigma: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
        """(t_start, t_end) per row [s]: :func:`cone_of_influence` of this scalogram."""
        return cone_of_influence(self.frequencies_hz, self.n_cycles, self.duration, n_sigma)

    @property
    def frequency_resolution_hz(self) -> np.ndarray:
        """σ_f = f / n_cycles per row (Hz)."""
        return self.frequencies_hz / self.n_cycles

    @property
    def time_resolution_s(self) -> np.ndarray:
        """σ_t = n_cycles / (2π f) per row (s)."""
        return self.n_cycles / (2 * np.pi * self.frequencies_hz)

    def inside_cone(self, n_sigma: float = 3.0) -> np.ndarray:
        """Boolean (nf, nt): True where the wavelet is ≥ n_sigma·σ_t from both record ends."""
        st = self.time_resolution_s[:, None]
        return (self.t[None, :] >= n_sigma * st) & (self.t[None, :] <= self.duration - n_sigma * st)


def cone_of_influence(frequencies_hz, n_cycles: float, duration: float,
                      n_sigma: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    """Edges of the cone of influence per analysis frequency.

    Parameters
    ----------
    frequencies_hz : array_like, shape (nf,)
        Analysis frequencies (Hz).
    n_cycles : float
        Morlet parameter (σ_t = n_cycles / (2π f)).
    duration : float
        Record length (s).
    n_sigma : float
        Width of the cone in σ_t (default 3: |W| of a tone reduced by less than 0.14 %
        outside it, see the module docstring).

    Returns
    -------
    t_start, t_end : ndarray, shape (nf,)
        Times (s) from which and up to which the row is ``n_sigma`` σ_t away from the
        record ends; the cone is [0, t_start) and (t_end, duration]. Both are clipped to
        [0, duration] (a row whose 2·n_sigma·σ_t exceeds the record is all cone: then
        t_start ≥ t_end).
    """
    f = np.asarray(frequencies_hz, dtype=float)
    if np.any(f <= 0) or not n_cycles > 0 or not duration > 0:
        raise RingsuiteError("cone of influence needs positive frequencies, n_cycles and "
                             "duration")
    width = n_sigma * n_cycles / (2 * np.pi * f)
    return np.minimum(width, duration), np.maximum(duration - width, 0.0)


@dataclass(frozen=True)
class SpectralPeak:
    """A peak of a scalogram's time marginal.

    Attributes
    ----------
    frequency_hz : float
        Peak frequency (Hz), parabolic refinement on the log-frequency grid.
    magnitude : float
        Marginal magnitude at the peak (signal units).
    time_s : float
        Time (s) at which |W| at this frequency is largest.
    frequency_resolution_hz : float
        σ_f at the peak (Hz).
    time_resolution_s : float
        σ_t at the peak (s).
    """

    frequency_hz: float
    magnitude: float
    time_s: float
    frequency_resolution_hz: float
    time_resolution_s: float


#: The fewest samples a signal may have.
MIN_SAMPLES = 8


def _check_signal(x, fs):
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < MIN_SAMPLES:
        raise RingsuiteError(f"signal must be 1-D with at least {MIN_SAMPLES} samples, got "
                             f"shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise RingsuiteError("signal contains NaN or inf")
    if not (np.isfinite(fs) and fs > 0):
        raise RingsuiteError(f"sample rate must be positive, got {fs}")
    return x


def _check_n_cycles(n_cycles) -> float:
    n = float(n_cycles)
    if not (np.isfinite(n) and n > 0):
        raise RingsuiteError(f"n_cycles (the Morlet parameter, sigma_f = f / n_cycles) must be "
                             f"a positive number, got {n_cycles!r}")
    return n


def morlet_cwt(x, fs: float, frequencies_hz, n_cycles: float = 12.0, stride: int = 1,
               block: int = 32, progress: Callable[[float], None] | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
    """Complex Morlet CWT with amplitude normalisation (see module docstring).

    Parameters
    ----------
    x : array_like, shape (n,)
        Real signal sampled at ``fs``.
    fs : float
        Sample rate (Hz).
    frequencies_hz : array_like, shape (nf,)
        Centre frequencies (Hz), each in (0, fs/2).
    n_cycles : float
        Morlet parameter; σ_f = f / n_cycles. At least 3 (the negative-frequency leak of
        the analytic approximation is then below 1e-4 and is cut exactly).
    stride : int
        Keep every ``stride``-th time sample. Done exactly in the frequency domain
        (inverse FFT at reduced length); needs ``fs / stride > f_max + 8 σ_f``.
    block : int
        Frequencies per batched inverse FFT (memory bound).
    progress : callable(float), optional
        Called with the share of the frequencies done after each batch (1 last).

    Returns
    -------
    W : ndarray, shape (nf, nt), complex
    t : ndarray, shape (nt,)
        Times (s) of the columns.
    """
    x = _check_signal(x, fs)
    n_cycles = _check_n_cycles(n_cycles)
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or np.any(f <= 0) or np.any(f >= fs / 2):
        raise RingsuiteError(f"frequencies must lie in (0, fs/2) = (0, {fs / 2:g}) Hz")
    if not n_cycles >= 3:
        raise RingsuiteError(f"n_cycles must be at least 3, got {n_cycles}")
    stride = int(stride)
    if stride < 1:
        raise RingsuiteError(f"stride must be a positive integer, got {stride}")
    sig_f = f / n_cycles
    if stride > 1 and fs / stride <= (f + KERNEL_SIGMAS * sig_f).max():
        raise RingsuiteError(
            f"stride {stride} too coarse: fs/stride = {fs / stride:g} Hz must exceed "
            f"{(f + KERNEL_SIGMAS * sig_f).max():g} Hz")
    n = x.size
    # zero padding: 8 σ_t of the lowest frequency (no circular wrap-around above e^-32),
    # length a multiple of stride
    pad = int(np.ceil(KERNEL_SIGMAS * n_cycles / (2 * np.pi * f.min()) * fs))
    L = scipy.fft.next_fast_len(n + pad)
    L = int(np.ceil(L / stride) * stride)
    Lr = L // stride
    X = scipy.fft.fft(x, L)
    nu = scipy.fft.fftfreq(L, 1.0 / fs)[:Lr]   # the kept bins: 0 .. fs/stride
    Xk = X[:Lr]
    nt = int(np.ceil(n / stride))
    W = np.empty((f.size, nt), dtype=complex)
    for i in range(0, f.size, block):
        fb, sb = f[i:i + block, None], sig_f[i:i + block, None]
        kern = np.where(nu[None, :] > 0, 2.0 * np.exp(-0.5 * ((nu[None, :] - fb) / sb) ** 2), 0.0)
        W[i:i + block] = scipy.fft.ifft(Xk[None, :] * kern, axis=1)[:, :nt] / stride
        if progress is not None:
            progress(min(i + block, f.size) / f.size)
    return W, np.arange(nt) * (stride / fs)


def default_frequencies(f_min: float, f_max: float, n: int = 300) -> np.ndarray:
    """Log-spaced analysis frequencies from f_min to f_max (Hz)."""
    if not (0 < f_min < f_max):
        raise RingsuiteError(f"need 0 < f_min < f_max, got {f_min}, {f_max}")
    return np.geomspace(f_min, f_max, int(n))


def scalogram(x, fs: float, frequencies_hz=None, *, band=(1.0, 100.0), n_freqs: int = 300,
              n_cycles: float = 12.0, stride: int | None = None,
              progress: Callable[[float], None] | None = None) -> Scalogram:
    """|CWT| of a signal on a log frequency grid.

    Parameters
    ----------
    x : array_like
        Signal (any unit; the magnitude is in the same unit).
    fs : float
        Sample rate (Hz).
    frequencies_hz : array_like, optional
        Analysis frequencies; default ``n_freqs`` log-spaced over ``band``.
    band : (float, float)
        Frequency range (Hz) when ``frequencies_hz`` is not given.
    n_cycles : float
        Morlet parameter.
    stride : int, optional
        Time decimation of the output; default the largest that keeps
        ``fs/stride ≥ 2.5 (f_max + 8σ_f)``.
    progress : callable(float), optional
        Told the share done (:func:`morlet_cwt`).
    """
    x = _check_signal(x, fs)
    n_cycles = _check_n_cycles(n_cycles)
    f = default_frequencies(*band, n_freqs) if frequencies_hz is None else np.asarray(
        frequencies_hz, dtype=float)
    if stride is None:
        fmax = float(np.max(f)) * (1 + KERNEL_SIGMAS / n_cycles)
        stride = max(1, int(fs // (2.5 * fmax)))
    W, t = morlet_cwt(x, fs, f, n_cycles=n_cycles, stride=stride, progress=progress)
    return Scalogram(t=t, frequencies_hz=f, magnitude=np.abs(W), n_cycles=float(n_cycles),
                     sample_rate=float(fs), duration=x.size / fs)


def time_marginal(sc: Scalogram, statistic: str = "mean", cone: bool = True) -> np.ndarray:
    """Marginal of the scalogram over time per frequency (signal units).

    ``statistic``: ``"mean"`` (default; favours lines that persist, such as free
    vibration after a resonance crossing) or ``"max"``. With ``cone`` the samples within
    3σ_t of the ends (where a record's truncation leaks into every row) are left out, and
    rows with no sample left (σ_t too long for the record) get 0.
    """
    if statistic not in ("mean", "max"):
        raise RingsuiteError(f"statistic must be 'mean' or 'max', got {statistic!r}")
    mag = sc.magnitude
    if cone:
        mask = sc.inside_cone()
        mag = np.where(mask, mag, np.nan)
        empty = ~mask.any(axis=1)
        mag[empty] = 0.0
    return np.nanmean(mag, axis=1) if statistic == "mean" else np.nanmax(mag, axis=1)


def _marginal_peaks(sc: Scalogram, m: np.ndarray, rel_height: float, prominence: float):
    """Indices, refined frequencies and magnitudes of the peaks of a marginal ``m``."""
    top = float(np.max(m))
    if not top > 0:
        return []
    idx, _ = find_peaks(m, height=rel_height * top, prominence=prominence * top)
    f = sc.frequencies_hz
    lf = np.log(f)
    out = []
    for i in idx:
        fi, mi = float(f[i]), float(m[i])
        if 0 < i < f.size - 1 and np.all(m[i - 1:i + 2] > 0):
            # parabola in (log f, log m) through the three points around the maximum
            y0, y1, y2 = np.log(m[i - 1:i + 2])
            x0, x1, x2 = lf[i - 1:i + 2]
            denom = (x0 - x1) * (x0 - x2) * (x1 - x2)
            a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / denom
            b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / denom
            if a < 0:
                xv = -b / (2 * a)
                if x0 <= xv <= x2:
                    fi = float(np.exp(xv))
                    mi = float(np.exp(a * xv * xv + b * xv + (y1 - a * x1 * x1 - b * x1)))
        out.append((int(i), fi, mi))
    return out


def find_spectral_peaks(sc: Scalogram, *, band=None, rel_height: float = 0.02,
                        prominence: float = 0.01, statistic: str = "hybrid"
                        ) -> list[SpectralPeak]:
    """Peaks of the scalogram's time marginal (response frequencies).

    Parameters
    ----------
    sc : Scalogram
    band : (float, float), optional
        Keep peaks inside this range (Hz); default the whole grid.
    rel_height : float
        Drop peaks lower than this fraction of the highest marginal value.
    prominence : float
        Minimum prominence, as a fraction of the highest marginal value.
    statistic : {"hybrid", "mean", "max"}
        ``"mean"``: peaks of the time-mean |W| (accurate for lines that ring for a long
        time, but a mode crossed late in a sweep rings too briefly to show);
        ``"max"``: peaks of the time-maximum |W| (finds every resonance of a sweep
        response, but biased 1–2 % in the sweep direction, where the forced response just
        past the resonance adds to the free vibration); ``"hybrid"`` (default): detect with
        ``"max"``, then move each peak to the ``"mean"`` peak within ±1 σ_f if there is one.

    Returns
    -------
    list of SpectralPeak, in ascending frequency.
    """
    if statistic not in ("hybrid", "mean", "max"):
        raise RingsuiteError(f"statistic must be 'hybrid', 'mean' or 'max', got {statistic!r}")
    base = "max" if statistic == "hybrid" else statistic
    found = _marginal_peaks(sc, time_marginal(sc, base), rel_height, prominence)
    if statistic == "hybrid" and found:
        mean_peaks = _marginal_peaks(sc, time_marginal(sc, "mean"), 0.0, prominence)
        refined = []
        for i, fi, mi in found:
            near = [(abs(np.log(fm / fi)), fm) for _, fm, _ in mean_peaks
                    if abs(fm - fi) <= fi / sc.n_cycles]
            refined.append((i, min(near)[1] if near else fi, mi))
        found = refined
    out = []
    for i, fi, mi in found:
        if band is not None and not (band[0] <= fi <= band[1]):
            continue
        out.append(SpectralPeak(
            frequency_hz=float(fi), magnitude=float(mi),
            time_s=float(sc.t[int(np.argmax(sc.magnitude[i]))]),
            frequency_resolution_hz=float(fi / sc.n_cycles),
            time_resolution_s=float(sc.n_cycles / (2 * np.pi * fi))))
    # two detections that collapse onto one line: keep the stronger
    out.sort(key=lambda p: p.frequency_hz)
    merged: list[SpectralPeak] = []
    for p in out:
        if merged and abs(p.frequency_hz - merged[-1].frequency_hz) < 1e-9 * p.frequency_hz:
            if p.magnitude > merged[-1].magnitude:
                merged[-1] = p
            continue
        merged.append(p)
    return merged


def ridge(sc: Scalogram, f_lo: float, f_hi: float) -> np.ndarray:
    """Frequency of the largest |W| inside [f_lo, f_hi] at each time (Hz), NaN if none."""
    sel = (sc.frequencies_hz >= f_lo) & (sc.frequencies_hz <= f_hi)
    if not np.any(sel):
        raise RingsuiteError(f"no analysis frequency inside [{f_lo}, {f_hi}] Hz")
    sub = sc.magnitude[sel]
    return sc.frequencies_hz[sel][np.argmax(sub, axis=0)]


def decay_rate(sc, frequency_hz: float, t_from: float, t_to: float) -> tuple[float, float]:
    """Exponential decay rate of |W| along the row nearest ``frequency_hz``.

    A free vibration ``A e^{−σt} cos(2π f_d t)`` has, away from the record ends,
    ``|W(f, t)| ∝ e^{−σt}`` on every row (the Gaussian window convolved with an exponential
    is the exponential times a constant), so the slope of ln|W| against time is −σ = −ζω_n.

    Parameters
    ----------
    sc : Scalogram
        Or any object with ``t``, ``frequencies_hz``, ``magnitude``.
    frequency_hz : float
        Frequency of the line (Hz); the nearest row (in log frequency) is used.
    t_from, t_to : float
        Fit window (s): the free decay, clear of the forcing and of the cone of influence.

    Returns
    -------
    rate : float
        σ (1/s) of the least-squares line through ln|W| over the window.
    frequency_used : float
        Centre frequency of the row fitted (Hz).
    """
    f = np.asarray(sc.frequencies_hz, dtype=float)
    t = np.asarray(sc.t, dtype=float)
    i = int(np.argmin(np.abs(np.log(f / float(frequency_hz)))))
    sel = (t >= t_from) & (t <= t_to)
    mag = np.asarray(sc.magnitude[i])[sel]
    if sel.sum() < 3 or not np.all(mag > 0):
        raise RingsuiteError(f"decay rate at {frequency_hz:g} Hz needs at least 3 positive "
                             f"samples in [{t_from:g}, {t_to:g}] s")
    slope = np.polyfit(t[sel], np.log(mag), 1)[0]
    return float(-slope), float(f[i])
