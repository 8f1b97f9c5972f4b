"""Modal damping of a sweep: one ratio for all modes, a ratio per mode, or Rayleigh α, β.

The modal equations become ``η̈_m + 2ζ_m ω_m η̇_m + ω_m² η_m = f_m(t)``. With Rayleigh
damping ``C = α M + β K`` the mass-normalised modes stay uncoupled and ::

    ζ_m = α / (2 ω_m) + β ω_m / 2      (α in 1/s, β in s)

:class:`ModalDamping` holds the specification (it is what a sweep stores and what a study
file or ``--damping`` gives); :meth:`ModalDamping.ratios` turns it into ζ per mode for the
modal frequencies at hand. Text form (:meth:`ModalDamping.parse`)::

    none                      undamped
    zeta=0.01                 the same ratio for every mode
    modes=0.004,0.006,0.01    one ratio per mode, ascending frequency
    modes=0.004,0.006,rest=0.01   the first modes given, the rest share one ratio
    rayleigh=ALPHA,BETA       α (1/s), β (s)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError

KINDS = ("none", "ratio", "modes", "rayleigh")


def _ratio(value: float, what: str) -> float:
    v = float(value)
    if not (np.isfinite(v) and 0.0 <= v < 1.0):
        raise RingsuiteError(f"{what} must be a damping ratio in [0, 1), got {value!r}")
    return v


@dataclass(frozen=True)
class ModalDamping:
    """A modal damping specification.

    Attributes
    ----------
    kind : {"none", "ratio", "modes", "rayleigh"}
        How ζ per mode is obtained.
    ratios : tuple of float
        ``ratio``: one value; ``modes``: one value per mode in ascending frequency
        (dimensionless, fraction of critical).
    rest : float or None
        ``modes`` only: ratio of the modes beyond ``len(ratios)``; None requires one
        ratio per mode.
    alpha : float
        Rayleigh mass coefficient α (1/s).
    beta : float
        Rayleigh stiffness coefficient β (s).
    """

    kind: str = "none"
    ratios: tuple[float, ...] = ()
    rest: float | None = None
    alpha: float = 0.0
    beta: float = 0.0

    def __post_init__(self):
        if self.kind not in KINDS:
            raise RingsuiteError(f"unknown damping kind {self.kind!r}; choose {', '.join(KINDS)}")
        ratios = tuple(_ratio(v, "each modal damping value") for v in self.ratios)
        object.__setattr__(self, "ratios", ratios)
        if self.kind == "ratio" and len(ratios) != 1:
            raise RingsuiteError("damping kind 'ratio' takes exactly one ratio")
        if self.kind == "modes" and not ratios:
            raise RingsuiteError("damping kind 'modes' needs at least one ratio")
        if self.kind in ("none", "rayleigh") and ratios:
            raise RingsuiteError(f"damping kind {self.kind!r} takes no ratios")
        if self.rest is not None:
            if self.kind != "modes":
                raise RingsuiteError("'rest' applies to damping kind 'modes' only")
            object.__setattr__(self, "rest", _ratio(self.rest, "rest"))
        for name in ("alpha", "beta"):
            v = float(getattr(self, name))
            if not (np.isfinite(v) and v >= 0):
                raise RingsuiteError(f"Rayleigh {name} must be finite and >= 0, got {v!r}")
            if self.kind != "rayleigh" and v != 0:
                raise RingsuiteError(f"{name} applies to damping kind 'rayleigh' only")
            object.__setattr__(self, name, v)

    # ------------------------------------------------------------------ constructors

    @classmethod
    def coerce(cls, damping: ModalDamping | str | None) -> ModalDamping:
        """A :class:`ModalDamping`, its text form (:meth:`parse`), or None (undamped)."""
        if damping is None:
            return cls()
        if isinstance(damping, cls):
            return damping
        if isinstance(damping, str):
            return cls.parse(damping)
        raise RingsuiteError(f"damping must be a ModalDamping or its text form, got "
                             f"{type(damping).__name__}")

    @classmethod
    def uniform(cls, zeta: float) -> ModalDamping:
        """The same ratio ζ for every mode."""
        return cls("ratio", (zeta,))

    @classmethod
    def per_mode(cls, ratios, rest: float | None = None) -> ModalDamping:
        """One ratio per mode (ascending frequency); ``rest`` for the modes beyond."""
        return cls("modes", tuple(np.atleast_1d(np.asarray(ratios, dtype=float))), rest)

    @classmethod
    def rayleigh(cls, alpha: float, beta: float) -> ModalDamping:
        """Rayleigh damping C = αM + βK (α in 1/s, β in s)."""
        return cls("rayleigh", alpha=alpha, beta=beta)

    @classmethod
    def rayleigh_through(cls, f1_hz: float, zeta1: float, f2_hz: float,
                         zeta2: float) -> ModalDamping:
        """Rayleigh α, β whose ζ(f) passes through (f1, ζ1) and (f2, ζ2) (Hz, ratios).

        Solves ``ζ_i = α/(2ω_i) + βω_i/2``; raises if α or β comes out negative
        (the two points cannot lie on a Rayleigh curve).
        """
        w1, w2 = 2 * np.pi * float(f1_hz), 2 * np.pi * float(f2_hz)
        if not (w1 > 0 and w2 > 0 and w1 != w2):
            raise RingsuiteError("rayleigh_through needs two different positive frequencies")
        z1, z2 = _ratio(zeta1, "zeta1"), _ratio(zeta2, "zeta2")
        A = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
        alpha, beta = np.linalg.solve(A, [z1, z2])
        if alpha < -1e-15 or beta < -1e-15:
            raise RingsuiteError(
                f"no Rayleigh damping with α, β >= 0 passes through ζ = {z1} at {f1_hz} Hz "
                f"and ζ = {z2} at {f2_hz} Hz (α = {alpha:.3g} 1/s, β = {beta:.3g} s)")
        return cls.rayleigh(max(alpha, 0.0), max(beta, 0.0))

    @classmethod
    def parse(cls, text: str) -> ModalDamping:
        """Read ``none``, ``zeta=Z``, ``modes=Z1,Z2,...[,rest=Z]`` or ``rayleigh=ALPHA,BETA``."""
        s = str(text).strip().replace(" ", "")
        if s.lower() in ("", "none", "0"):
            return cls()
        key, sep, val = s.partition("=")
        key = key.lower()
        if not sep or not val:
            raise RingsuiteError(
                f"damping must be 'zeta=Z', 'modes=Z1,Z2,...[,rest=Z]', 'rayleigh=ALPHA,BETA' "
                f"or 'none', got {text!r}")
        items = val.split(",")
        try:
            if key in ("zeta", "ratio"):
                if len(items) != 1:
                    raise RingsuiteError(f"'zeta=' takes one ratio, got {val!r}")
                return cls.uniform(float(items[0]))
            if key == "modes":
                rest = None
                if items[-1].lower().startswith("rest="):
                    rest = float(items.pop()[5:])
                return cls.per_mode([float(v) for v in items], rest)
            if key == "rayleigh":
                if len(items) != 2:
                    raise RingsuiteError(f"'rayleigh=' takes ALPHA,BETA, got {val!r}")
                return cls.rayleigh(float(items[0]), float(items[1]))
        except ValueError as exc:
            if isinstance(exc, RingsuiteError):
                raise
            raise RingsuiteError(f"damping {text!r}: not a number ({exc})") from exc
        raise RingsuiteError(f"unknown damping {key!r}; use zeta=, modes=, rayleigh= or none")

    # ------------------------------------------------------------------ use

    @property
    def is_undamped(self) -> bool:
        """True when every mode gets ζ = 0."""
        if self.kind == "none":
            return True
        if self.kind == "rayleigh":
            return self.alpha == 0 and self.beta == 0
        return not any(self.ratios) and not self.rest

    def ratios_for(self, frequencies_hz) -> np.ndarray:
        """Damping ratio of each mode (ascending ``frequencies_hz``, Hz), checked ζ < 1.

        Raises
        ------
        RingsuiteError
            ``modes`` with fewer ratios than modes and no ``rest``, or more ratios than
            modes; Rayleigh damping that makes a mode critically or over-damped (the modal
            propagator is for ζ < 1).
        """
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        if np.any(~np.isfinite(f)) or np.any(f <= 0):
            raise RingsuiteError("modal frequencies must be positive and finite")
        m = f.size
        if self.kind == "none":
            return np.zeros(m)
        if self.kind == "ratio":
            return np.full(m, self.ratios[0])
        if self.kind == "modes":
            n = len(self.ratios)
            shown = ", ".join(f"{v:.4g}" for v in f[:8]) + (", ..." if m > 8 else "")
            if n > m:          # the ratios past the last mode were dropped without a word
                raise RingsuiteError(
                    f"damping gives {n} modal ratios but the model has only {m} mode(s) "
                    f"below the cut-off ({shown} Hz): the last {n - m} would not be used; "
                    f"give {m}, or raise the cut-off")
            if n < m and self.rest is None:
                raise RingsuiteError(
                    f"damping gives {n} modal ratio(s) but the model has {m} mode(s) below the "
                    f"cut-off ({shown} Hz); give one per mode, add ',rest=Z', or lower the "
                    "cut-off")
            z = np.full(m, self.rest if self.rest is not None else 0.0)
            z[:min(n, m)] = self.ratios[:m]
            return z
        w = 2 * np.pi * f
        z = self.alpha / (2 * w) + self.beta * w / 2
        bad = z >= 1
        if np.any(bad):
            raise RingsuiteError(
                f"Rayleigh damping α = {self.alpha:g} 1/s, β = {self.beta:g} s makes "
                f"{int(bad.sum())} mode(s) critically or over-damped (ζ >= 1 at "
                f"{', '.join(f'{v:.4g}' for v in f[bad][:5])} Hz); the modal propagator needs "
                "ζ < 1: lower α/β or the cut-off")
        return z

    def to_dict(self) -> dict:
        """JSON-ready form (ratios dimensionless, α in 1/s, β in s)."""
        return {"kind": self.kind, "ratios": list(self.ratios), "rest": self.rest,
                "alpha_per_s": self.alpha, "beta_s": self.beta}

    @classmethod
    def from_dict(cls, data: dict) -> ModalDamping:
        """Inverse of :meth:`to_dict`."""
        return cls(str(data.get("kind", "none")), tuple(data.get("ratios", ())),
                   data.get("rest"), float(data.get("alpha_per_s", 0.0)),
                   float(data.get("beta_s", 0.0)))

    def describe(self) -> str:
        """The text form accepted by :meth:`parse`."""
        if self.kind == "none":
            return "none"
        if self.kind == "ratio":
            return f"zeta={self.ratios[0]:g}"
        if self.kind == "modes":
            tail = f",rest={self.rest:g}" if self.rest is not None else ""
            return "modes=" + ",".join(f"{v:g}" for v in self.ratios) + tail
        return f"rayleigh={self.alpha:g},{self.beta:g}"
