"""The one modal result of a ring model, beam or solid.

:class:`ModalResult` has the same fields, array axis order (mode index first) and
``to_dict()`` keys for both models. What only one model has (the beam's strain-energy
breakdown, the solid's residual fraction, mesh and timings) sits in ``extras``, an
object of the model's own type (:class:`ringsuite.beam.modes.BeamExtras`,
:class:`ringsuite.solid.modes.SolidExtras`) that follows :class:`ModalExtras`, and
under the key ``"extras"`` of the dictionaries.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.modal.fractions import FRACTION_KEYS, CentroidLine

#: The two mode kinds.
KINDS: tuple[str, ...] = ("in-plane", "out-of-plane")


class ModalExtras(Protocol):
    """What a model adds to its modes: plain-data views for ``to_dict()``."""

    def to_dict(self) -> dict:
        """Model-level extras (JSON-ready)."""

    def mode_dict(self, i: int) -> dict:
        """Extras of elastic mode ``i`` (JSON-ready)."""


@dataclass(frozen=True)
class ModalResult:
    """Elastic modes of a ring model, lowest first.

    Attributes
    ----------
    model : str
        ``"beam"`` or ``"solid"``.
    bc : str
        Boundary condition the modes were solved for (``free-free``, ``clamped-free``,
        ``closed``; ``in-bore`` for the installed ring's, :mod:`ringsuite.bore.modes`).
    frequencies_hz : ndarray, shape (k,)
        Elastic natural frequencies, ascending [Hz].
    shapes : ndarray, shape (k, ...)
        Mass-normalised mode shapes (φᵀ M φ = 1), mode index first: beam (k, ndof) in
        its reduced DOFs; solid (k, n_nodes, 3), global X, Y, Z displacement at every
        mesh node (zero at clamped nodes) [kg^-1/2].
    kinds : tuple of str
        ``"in-plane"`` or ``"out-of-plane"`` per mode, by the rule of :attr:`kind_rule`.
    kind_rule : str
        How ``kinds`` were decided. The beam (``"strain energy"``): in-plane when
        extension + in-plane bending hold at least as much strain energy as out-of-plane
        bending + twist. The solid (``"kinetic energy"``): in-plane when the radial +
        tangential kinetic shares exceed axial + twist.
    fractions : ndarray, shape (k, 6)
        Kinetic-energy shares of the centroid line, columns
        :data:`~ringsuite.modal.fractions.FRACTION_KEYS` (radial, tangential, axial,
        twist, in_plane, out_of_plane) [-]; the first four sum to 1.
    centroid_line : CentroidLine
        The modes reduced to the centroid line (stations, u, v, w, φ, quadrature).
    rigid_frequencies_hz : ndarray, shape (r,)
        Frequencies of the rigid-body modes split off (round-off around 0) [Hz].
    n_dof : int
        DOFs of the solved problem (the beam's reduced DOFs, the solid's free DOFs).
    cutoff_hz : float
        Frequency up to which the modes are complete [Hz]: the cut-off of a solve by
        cut-off, or the highest frequency of a solve by number of modes.
    extras : ModalExtras
        Model-specific results (see the module docstring).
    """

    model: str
    bc: str
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    kinds: tuple[str, ...]
    kind_rule: str
    fractions: np.ndarray
    centroid_line: CentroidLine
    rigid_frequencies_hz: np.ndarray
    n_dof: int
    cutoff_hz: float
    extras: ModalExtras

    def __post_init__(self) -> None:
        k = self.frequencies_hz.size
        if (self.shapes.shape[0] != k or len(self.kinds) != k
                or self.fractions.shape != (k, len(FRACTION_KEYS))
                or self.centroid_line.u.shape[0] != k):
            raise RingsuiteError("a modal result needs one shape, kind, fraction row and "
                                 "centroid-line row per frequency")
        if not set(self.kinds) <= set(KINDS):
            raise RingsuiteError(f"mode kinds must be {KINDS}, got {sorted(set(self.kinds))}")

    @property
    def n_modes(self) -> int:
        """Number of elastic modes."""
        return int(self.frequencies_hz.size)

    @property
    def rigid_body_modes(self) -> int:
        """Number of rigid-body modes split off (6 free-free, 0 clamped)."""
        return int(self.rigid_frequencies_hz.size)

    @property
    def omega(self) -> np.ndarray:
        """Elastic circular frequencies ω = 2π f [rad/s]."""
        return 2 * np.pi * self.frequencies_hz

    def fraction(self, key: str) -> np.ndarray:
        """One fraction column by name (see :data:`~ringsuite.modal.fractions.FRACTION_KEYS`)."""
        if key not in FRACTION_KEYS:
            raise RingsuiteError(f"unknown fraction {key!r}; fractions are "
                                 f"{', '.join(FRACTION_KEYS)}")
        return self.fractions[:, FRACTION_KEYS.index(key)]

    def table(self) -> str:
        """The modes as a text table: frequency, kind and the kinetic shares (%)."""
        head = f"{'#':>3}  {'f [Hz]':>10}  {'kind':<12}" + "".join(
            f"  {k:>12}" for k in FRACTION_KEYS)
        rows = [head] + [
            f"{i:>3}  {f:>10.3f}  {kind:<12}" + "".join(f"  {100 * x:>11.1f}%" for x in fr)
            for i, (f, kind, fr) in enumerate(zip(self.frequencies_hz, self.kinds,
                                                  self.fractions, strict=True), 1)]
        return "\n".join(rows)

    def summary(self) -> str:
        """One screen: model, boundary condition, size, then :meth:`table`."""
        cut = (f", complete to {self.cutoff_hz:.4g} Hz" if np.isfinite(self.cutoff_hz) else "")
        return (f"{self.model} modes, {self.bc}: {self.n_modes} elastic "
                f"({self.rigid_body_modes} rigid-body split off), {self.n_dof} DOF{cut}, "
                f"kinds by {self.kind_rule}\n{self.table()}")

    def __repr__(self) -> str:
        shown = ", ".join(f"{f:.2f}" for f in self.frequencies_hz[:8])
        more = ", ..." if self.n_modes > 8 else ""
        return (f"ModalResult(model={self.model!r}, bc={self.bc!r}, n_modes={self.n_modes}, "
                f"frequencies_hz=[{shown}{more}], n_dof={self.n_dof})")

    def to_dict(self) -> dict:
        """JSON-ready summary, the same keys for beam and solid (SI units).

        Top level: ``model``, ``bc``, ``n_dof``, ``kind_rule``, ``rigid_body_modes``,
        ``rigid_frequencies_hz``, ``cutoff_hz`` (None when every mode was solved),
        ``modes``, ``extras``. Each mode:
        ``frequency_hz``, ``kind``, ``fractions`` (the keys of ``FRACTION_KEYS``) and
        ``extras``.
        """
        modes = [{"frequency_hz": float(f), "kind": kind,
                  "fractions": {key: float(x) for key, x in zip(FRACTION_KEYS, fr, strict=True)},
                  "extras": self.extras.mode_dict(i)}
                 for i, (f, kind, fr) in enumerate(zip(self.frequencies_hz, self.kinds,
                                                       self.fractions, strict=True))]
        return {"model": self.model, "bc": self.bc, "n_dof": int(self.n_dof),
                "kind_rule": self.kind_rule, "rigid_body_modes": self.rigid_body_modes,
                "rigid_frequencies_hz": [float(x) for x in self.rigid_frequencies_hz],
                "cutoff_hz": float(self.cutoff_hz) if np.isfinite(self.cutoff_hz) else None,
                "modes": modes,
                "extras": self.extras.to_dict()}
