"""Base-excitation signals: the paper's shaker sweep (eqs. 5–6) and generic sweeps.

Every sweep is ``z(t) = A(t) sin φ(t)`` with a polynomial amplitude envelope ``A(t)``
(metres, coefficients in ascending powers of t in seconds) and a phase ``φ(t)``; the
displacement, velocity and acceleration are exact analytic derivatives::

    ż = A' sin φ + A φ' cos φ
    z̈ = (A'' − A φ'²) sin φ + (2 A' φ' + A φ'') cos φ

The paper's sweep (eq. 5) is a *linear* sweep: φ = 9.9π t² + π t, so the instantaneous
frequency is φ'/2π = 9.9 t + 0.5 Hz (0.5 → 99.5 Hz over 10 s), with the envelope
``A(t) = 1.11e-7 t⁴ − 3.32e-6 t³ + 3.80e-5 t² − 2.08e-4 t + 5.76e-4`` m
(0.576 mm falling to 0.086 mm at 10 s).

The paper prints its velocity, eq. 6, with envelope-derivative coefficients
``4.43e-7 t³ − 9.95e-6 t² + 7.60e-5 t − 2.08e-4``; the derivative of eq. 5's envelope is
``4.44e-7 t³ − 9.96e-6 t² + 7.60e-5 t − 2.08e-4`` (4 × 1.11e-7 and 3 × 3.32e-6). The two
printed coefficients are presumably derived from unrounded fit coefficients. The library
uses the exact derivative of eq. 5 (so that z, ż and z̈ are consistent); eq. 6 as printed
is available as :func:`paper_velocity_printed` for comparison.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from ringsuite.errors import RingsuiteError

#: Envelope of eq. 5 in ascending powers of t (m, m/s, m/s², ...).
PAPER_ENVELOPE: tuple[float, ...] = (5.76e-4, -2.08e-4, 3.80e-5, -3.32e-6, 1.11e-7)
#: Envelope-derivative coefficients as printed in eq. 6 (ascending powers of t).
PAPER_ENVELOPE_DERIVATIVE_PRINTED: tuple[float, ...] = (-2.08e-4, 7.60e-5, -9.95e-6, 4.43e-7)
#: The paper's sweep: start frequency (Hz), sweep rate (Hz/s), duration (s).
PAPER_F0_HZ, PAPER_RATE_HZ_PER_S, PAPER_DURATION_S = 0.5, 9.9, 10.0


def _check_envelope(envelope) -> tuple[float, ...]:
    env = tuple(float(v) for v in np.atleast_1d(envelope))
    if len(env) == 0 or not all(np.isfinite(env)):
        raise RingsuiteError("envelope must be a non-empty list of finite coefficients")
    return env


@dataclass(frozen=True)
class _Sweep:
    """Shared fields, checks and analytic machinery; subclasses define
    ``_phase(t) -> (φ, φ', φ'')`` and ``_phase3(t) -> φ‴``."""

    f0_hz: float
    f1_hz: float
    duration: float
    envelope: tuple[float, ...] = (1.0,)
    phase0: float = 0.0

    def __post_init__(self):
        if not (self.duration > 0 and np.isfinite(self.duration)):
            raise RingsuiteError(f"sweep duration must be positive, got {self.duration}")
        if not (np.isfinite(self.f0_hz) and np.isfinite(self.f1_hz)):
            raise RingsuiteError("sweep frequencies must be finite")
        self._check_frequencies()
        object.__setattr__(self, "envelope", _check_envelope(self.envelope))

    def _check_frequencies(self) -> None:
        """Subclass hook for further checks of f0_hz, f1_hz."""

    def _amp(self, t, order: int = 2):
        """A and its first ``order`` derivatives by one Horner pass."""
        c = self.envelope
        d = [np.full_like(t, c[-1])] + [np.zeros_like(t) for _ in range(order)]
        for coef in c[-2::-1]:
            for k in range(order, 0, -1):
                d[k] = d[k] * t + k * d[k - 1]
            d[0] = d[0] * t + coef
        return tuple(d)

    def _phase(self, t):  # pragma: no cover - abstract
        raise NotImplementedError

    def amplitude(self, t):
        """Envelope A(t) (m)."""
        return self._amp(np.asarray(t, dtype=float))[0]

    def displacement(self, t):
        """Clamp displacement z(t) (m); vectorised over ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        a = self.amplitude(t)
        return a * np.sin(self._phase(t)[0])

    def velocity(self, t):
        """Clamp velocity ż(t) (m/s), the exact derivative of :meth:`displacement`."""
        t = np.asarray(t, dtype=float)
        a, da, _ = self._amp(t)
        ph, dph, _ = self._phase(t)
        return da * np.sin(ph) + a * dph * np.cos(ph)

    def acceleration(self, t):
        """Clamp acceleration z̈(t) (m/s²), the exact second derivative."""
        t = np.asarray(t, dtype=float)
        a, da, dda = self._amp(t)
        ph, dph, ddph = self._phase(t)
        return (dda - a * dph * dph) * np.sin(ph) + (2.0 * da * dph + a * ddph) * np.cos(ph)

    def jerk(self, t):
        """Third derivative of the clamp displacement (m/s³), exact.

        ``z⃛ = (A‴ − 3A′φ′² − 3Aφ′φ″) sin φ + (3A″φ′ + 3A′φ″ + Aφ‴ − Aφ′³) cos φ``;
        used by the static (mode-acceleration) correction of truncated modes.
        """
        t = np.asarray(t, dtype=float)
        p, d1, d2, d3 = self._amp(t, order=3)
        ph, w, dw = self._phase(t)
        ddw = self._phase3(t)
        return ((d3 - 3 * d1 * w * w - 3 * p * w * dw) * np.sin(ph)
                + (3 * d2 * w + 3 * d1 * dw + p * ddw - p * w**3) * np.cos(ph))

    def instantaneous_frequency(self, t):
        """Instantaneous frequency φ'(t)/2π (Hz)."""
        return self._phase(np.asarray(t, dtype=float))[1] / (2 * np.pi)


@dataclass(frozen=True)
class LinearSweep(_Sweep):
    """Linear sweep: frequency ``f0 + (f1 − f0) t / duration``.

    Attributes
    ----------
    f0_hz, f1_hz : float
        Frequency at t = 0 and at t = ``duration`` (Hz).
    duration : float
        Sweep duration (s); the formulas extend beyond it.
    envelope : tuple of float
        Amplitude polynomial in ascending powers of t (m, m/s, ...).
    phase0 : float
        Phase at t = 0 (rad).
    """

    @property
    def rate_hz_per_s(self) -> float:
        """Sweep rate (Hz/s)."""
        return (self.f1_hz - self.f0_hz) / self.duration

    def _phase(self, t):
        k = self.rate_hz_per_s
        ph = self.phase0 + 2 * np.pi * (self.f0_hz * t + 0.5 * k * t * t)
        return ph, 2 * np.pi * (self.f0_hz + k * t), np.full_like(t, 2 * np.pi * k)

    def _phase3(self, t):
        return np.zeros_like(t)


@dataclass(frozen=True)
class LogSweep(_Sweep):
    """Logarithmic (exponential) sweep: frequency ``f0 (f1/f0)^(t/duration)``.

    Attributes are those of :class:`LinearSweep`; ``f0_hz`` and ``f1_hz`` must be positive.
    Phase: ``φ = φ0 + 2π f0 T (k^(t/T) − 1) / ln k`` with ``k = f1/f0``.
    """

    def _check_frequencies(self) -> None:
        if not (self.f0_hz > 0 and self.f1_hz > 0) or self.f0_hz == self.f1_hz:
            raise RingsuiteError(
                "a logarithmic sweep needs two different positive frequencies, "
                f"got {self.f0_hz} and {self.f1_hz}")

    def _phase(self, t):
        lnk = np.log(self.f1_hz / self.f0_hz)
        g = np.exp(lnk * t / self.duration)
        w0 = 2 * np.pi * self.f0_hz
        ph = self.phase0 + w0 * self.duration * (g - 1) / lnk
        return ph, w0 * g, w0 * g * lnk / self.duration

    def _phase3(self, t):
        lnk = np.log(self.f1_hz / self.f0_hz)
        g = np.exp(lnk * t / self.duration)
        return 2 * np.pi * self.f0_hz * g * (lnk / self.duration) ** 2


def paper_sweep() -> LinearSweep:
    """The paper's shaker sweep, eq. 5: 0.5 → 99.5 Hz in 10 s, 0.576 → 0.086 mm."""
    return LinearSweep(
        f0_hz=PAPER_F0_HZ,
        f1_hz=PAPER_F0_HZ + PAPER_RATE_HZ_PER_S * PAPER_DURATION_S,
        duration=PAPER_DURATION_S,
        envelope=PAPER_ENVELOPE,
    )


def paper_velocity_printed(t):
    """Eq. 6 exactly as printed in the paper (m/s), for comparison with the derivative."""
    t = np.asarray(t, dtype=float)
    ph = 9.9 * np.pi * t**2 + np.pi * t
    da = Polynomial(PAPER_ENVELOPE_DERIVATIVE_PRINTED)(t)
    a = Polynomial(PAPER_ENVELOPE)(t)
    return da * np.sin(ph) + a * (19.8 * np.pi * t + np.pi) * np.cos(ph)
