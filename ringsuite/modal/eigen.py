"""Natural modes of a beam model: K φ = ω² M φ, energy fractions, MAC.

Small models are solved dense (LAPACK ``eigh``); large ones by sparse
shift-invert Lanczos (``eigsh``) with a negative shift, which keeps the
factorisation non-singular for free-free models. The rigid-body modes
(six unless clamped) are reported separately from the elastic ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse.linalg as spla

from ringsuite.beam.model import BeamModel
from ringsuite.beam.strain_operators import FIELDS, STIFFNESS_PARTS
from ringsuite.errors import RingsuiteError

#: Above this many DOFs the sparse shift-invert solver is faster (measured: 804 DOF
#: dense 90 ms vs sparse 5 ms; the two agree to 1e-8-8e-8 relative).
DENSE_LIMIT = 400

#: Energy-fraction keys of a mode (strain-energy shares; the Iyz cross term is
#: split evenly between the two bending planes).
FRACTION_KEYS: tuple[str, ...] = ("extension", "bending_in_plane", "bending_out_of_plane",
                                  "twist", "clamp")


@dataclass(frozen=True)
class ModalResult:
    """Modes of a beam model.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (k,)
        Elastic natural frequencies, lowest first [Hz].
    shapes : ndarray, shape (ndof, k)
        Mass-normalised elastic mode shapes in reduced DOFs (xᵀ M x = 1).
    fractions : ndarray, shape (k, 5)
        Strain-energy fractions per mode, columns :data:`FRACTION_KEYS` [-].
    kinds : tuple of str
        ``in-plane`` (extension + in-plane bending dominate) or
        ``out-of-plane`` (out-of-plane bending + twist dominate).
    rigid_frequencies_hz : ndarray
        Frequencies of the rigid-body modes (ideally 0) [Hz].
    model : BeamModel
        The model solved.
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    fractions: np.ndarray
    kinds: tuple[str, ...]
    rigid_frequencies_hz: np.ndarray
    model: BeamModel

    @property
    def rigid_body_modes(self) -> int:
        """Number of rigid-body modes separated from the elastic ones."""
        return int(self.rigid_frequencies_hz.size)

    def fraction(self, key: str) -> np.ndarray:
        """One energy-fraction column by name (see :data:`FRACTION_KEYS`)."""
        return self.fractions[:, FRACTION_KEYS.index(key)]

    def sample(self, s: np.ndarray) -> np.ndarray:
        """Mode shapes sampled along the ring.

        Returns shape (k, 4, len(s)): u, v, w [m] and φ [rad] per mode at
        arc length ``s`` [m].
        """
        return np.stack([self.model.field_operator(s, f) @ self.shapes for f in FIELDS],
                        axis=0).transpose(2, 0, 1)

    def to_dict(self) -> dict:
        """JSON-ready summary: ``modes`` (frequency_hz, kind, fractions) and rigid count."""
        modes = []
        for f, kind, fr in zip(self.frequencies_hz, self.kinds, self.fractions, strict=True):
            fractions = {k: float(v) for k, v in zip(FRACTION_KEYS, fr, strict=True)}
            fractions["in_plane"] = fractions["extension"] + fractions["bending_in_plane"]
            fractions["out_of_plane"] = fractions["bending_out_of_plane"] + fractions["twist"]
            modes.append({"frequency_hz": float(f), "kind": kind, "fractions": fractions})
        return {"modes": modes, "rigid_body_modes": self.rigid_body_modes,
                "rigid_frequencies_hz": [float(x) for x in self.rigid_frequencies_hz]}


def _solve(model: BeamModel, k: int) -> tuple[np.ndarray, np.ndarray]:
    n = model.ndof
    if n <= DENSE_LIMIT:
        # symmetric diagonal scaling: Hermite derivative DOFs differ by powers of h,
        # and unscaled LAPACK loses ~6 digits on the low modes to that alone
        d = 1.0 / np.sqrt(model.M.diagonal())
        Ks = d[:, None] * model.K.toarray() * d[None, :]
        Ms = d[:, None] * model.M.toarray() * d[None, :]
        lam, X = la.eigh(Ks, Ms, subset_by_index=[0, min(k, n) - 1])
        return lam, d[:, None] * X
    # shift below zero, K + |σ| M is positive definite even with rigid modes; |σ| at the
    # scale of the lowest bending mode, E I_min / (ρ A L⁴), keeps the low modes separated
    ring = model.ring
    sec = ring.section
    sigma = -(ring.material.E * min(sec.Iyy, sec.Izz)
              / (ring.material.rho * sec.area * ring.length**4))
    v0 = np.random.default_rng(0).standard_normal(n)  # repeatable, unlike ARPACK's own start
    lam, X = spla.eigsh(model.K.tocsc(), k=min(k, n - 2), M=model.M.tocsc(), sigma=sigma,
                        which="LM", v0=v0)
    order = np.argsort(lam)
    return lam[order], X[:, order]


def solve_modes(model: BeamModel, n_modes: int = 10) -> ModalResult:
    """Lowest ``n_modes`` elastic modes of ``model`` (plus its rigid-body modes).

    Raises
    ------
    RingsuiteError
        If ``n_modes`` < 1, or the rigid-body modes are not clearly separated
        from the elastic ones (a sign of a broken model).
    """
    if int(n_modes) < 1:
        raise RingsuiteError(f"number of modes must be >= 1, got {n_modes}")
    n_rigid = model.expected_rigid_modes
    k = min(int(n_modes) + n_rigid, model.ndof)
    lam, X = _solve(model, k)
    omega = np.sqrt(np.abs(lam)) * np.sign(lam)
    freqs = omega / (2.0 * np.pi)
    rigid = freqs[:n_rigid]
    elastic = freqs[n_rigid:]
    if n_rigid and elastic.size and np.max(np.abs(rigid)) > 0.05 * elastic[0]:
        raise RingsuiteError(
            f"rigid-body modes not separated: {np.max(np.abs(rigid)):.3g} Hz against the first "
            f"elastic mode at {elastic[0]:.3g} Hz (refine the grid)")
    shapes = X[:, n_rigid:]
    fractions = energy_fractions(model, shapes)
    kinds = tuple("in-plane" if fr[0] + fr[1] >= fr[2] + fr[3] else "out-of-plane"
                  for fr in fractions)
    return ModalResult(frequencies_hz=elastic, shapes=shapes, fractions=fractions, kinds=kinds,
                       rigid_frequencies_hz=rigid, model=model)


def energy_fractions(model: BeamModel, shapes: np.ndarray) -> np.ndarray:
    """Strain-energy fractions of each column of ``shapes`` (reduced DOFs).

    Columns follow :data:`FRACTION_KEYS`; rows sum to 1.
    """
    Q = model.T @ shapes
    parts = {name: np.einsum("ik,ik->k", Q, model.disc.K_parts[name] @ Q)
             for name in STIFFNESS_PARTS}
    total = np.einsum("ik,ik->k", shapes, model.K @ shapes)
    clamp = total - sum(parts.values())
    cross = parts["bending_coupling"]
    cols = [parts["extension"], parts["bending_in_plane"] + 0.5 * cross,
            parts["bending_out_of_plane"] + 0.5 * cross, parts["twist"], clamp]
    out = np.stack(cols, axis=1) / total[:, None]
    return out


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between two sets of sampled shapes.

    Parameters
    ----------
    a, b : ndarray, shape (ka, ...) and (kb, ...)
        Mode shapes, one per row, sampled at the same points (any trailing
        shape; flattened). Scale rotations to lengths first (e.g. φ·R) if
        they are mixed with displacements.

    Returns
    -------
    ndarray, shape (ka, kb)
        ``|aᵢ·bⱼ|² / (|aᵢ|² |bⱼ|²)`` in [0, 1].
    """
    A = np.reshape(a, (a.shape[0], -1))
    B = np.reshape(b, (b.shape[0], -1))
    if A.shape[1] != B.shape[1]:
        raise RingsuiteError("MAC needs both mode sets sampled at the same points")
    num = np.abs(A @ B.T) ** 2
    den = np.outer(np.einsum("ij,ij->i", A, A), np.einsum("ij,ij->i", B, B))
    return num / den
