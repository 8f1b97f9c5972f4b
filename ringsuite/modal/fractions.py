"""Energy fractions every ring model reports: kinetic shares of the centroid line.

Both the beam and the solid reduce a mode to its centroid line: at stations of arc
length s, the centroid displacement u (radial), v (tangential), w (axial) and the
section twist φ about the tangent (the beam from its fields moved from the shear centre
to the centroid, the solid from area means over each section; see
:mod:`ringsuite.beam.modes` and :mod:`ringsuite.solid.modes`). The kinetic energy of
that reduction splits as

    E_u = ∫ ρA u² ds,  E_v = ∫ ρA v² ds,  E_w = ∫ ρA w² ds,  E_φ = ∫ ρ I_C φ² ds,

with I_C the polar second moment of the section about its centroid. The shares
E_i / Σ E are the fractions of :data:`FRACTION_KEYS` (ρ is uniform and cancels), plus
``in_plane`` = radial + tangential and ``out_of_plane`` = axial + twist.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError

#: The fractions of every mode, beam and solid alike: kinetic-energy shares of the
#: centroid line, then the in-plane (radial + tangential) and out-of-plane
#: (axial + twist) sums.
FRACTION_KEYS: tuple[str, ...] = ("radial", "tangential", "axial", "twist", "in_plane",
                                  "out_of_plane")

#: An energy share below this is round-off (the eigenvector's residual, squared): 0 (an
#: out-of-plane mode's radial share came out 2e-28, its strain energy in extension
#: -2.4e-19, printed by ``--json`` as numbers).
SHARE_ROUND_OFF = 1e-12


def snap_shares(shares: np.ndarray) -> np.ndarray:
    """``shares`` (k, n), rows summing to 1, with every entry of magnitude below
    :data:`SHARE_ROUND_OFF` set to 0 and each row summing to 1 again."""
    shares = np.atleast_2d(np.asarray(shares, dtype=float))
    snapped = np.where(np.abs(shares) < SHARE_ROUND_OFF, 0.0, shares)
    return snapped / snapped.sum(axis=1, keepdims=True)


@dataclass(frozen=True)
class CentroidLine:
    """Mode shapes reduced to the section centroid line, with their quadrature.

    Attributes
    ----------
    s : ndarray, shape (n_st,)
        Arc length of the stations [m].
    u, v, w : ndarray, shape (k, n_st)
        Radial, tangential and axial centroid displacement of each mode (mass-normalised
        shapes) [kg^-1/2].
    phi : ndarray, shape (k, n_st)
        Twist of the section about the tangent [rad m^-1 kg^-1/2].
    weights : ndarray, shape (n_st,)
        Quadrature weights along the arc: ∫ f ds ≈ Σ weights · f(s) [m].
    area : float
        Section area A [m²].
    polar_moment : float
        Polar second moment of the section about its centroid, I_C [m⁴] (the twist's
        rotary inertia per unit ρ and length).
    """

    s: np.ndarray
    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    phi: np.ndarray
    weights: np.ndarray
    area: float
    polar_moment: float

    def kinetic_parts(self) -> np.ndarray:
        """Kinetic energy per unit ρ of each field, shape (k, 4): A∫u², A∫v², A∫w², I_C∫φ²."""
        return kinetic_parts(self.u, self.v, self.w, self.phi, self.weights, self.area,
                             self.polar_moment)

    def fractions(self) -> np.ndarray:
        """Kinetic shares of each mode, shape (k, 6), columns :data:`FRACTION_KEYS`."""
        return kinetic_shares(self.kinetic_parts())

    def circumferential_orders(self, n_max: int = 12) -> np.ndarray:
        """Dominant circumferential order n of each mode of a closed ring, shape (k,).

        θ = 2π s / Σ weights (the stations span the closed circle); the Fourier
        coefficients c_n = Σ_j w_j f(θ_j) e^{−i n θ_j} of u, v, w and r_g φ (r_g² = I_C/A,
        the twist with its kinetic weight) are summed in |c_n|², and the n in 0 … n_max
        of largest sum is the mode's order (u ∝ cos nθ, v ∝ sin nθ for an in-plane
        flexural pair; w, φ ∝ cos nθ out of plane).
        """
        theta = 2 * np.pi * self.s / self.weights.sum()
        rg = np.sqrt(self.polar_moment / self.area)
        fields = np.stack([self.u, self.v, self.w, rg * self.phi], axis=1)  # (k, 4, n_st)
        basis = np.exp(-1j * np.outer(np.arange(n_max + 1), theta))  # (n, n_st)
        coef = np.einsum("kfs,ns->kfn", fields * self.weights, basis)
        return np.argmax(np.sum(np.abs(coef) ** 2, axis=1), axis=1)


def kinetic_parts(u: np.ndarray, v: np.ndarray, w: np.ndarray, phi: np.ndarray,
                  weights: np.ndarray, area: float, polar_moment: float) -> np.ndarray:
    """Kinetic energy per unit ρ of centroid-line fields, shape (k, 4).

    Parameters
    ----------
    u, v, w, phi : ndarray, shape (k, n_st)
        Radial, tangential, axial centroid displacement [kg^-1/2] and twist
        [rad m^-1 kg^-1/2] at the stations (mass-normalised shapes).
    weights : ndarray, shape (n_st,)
        Arc quadrature weights [m].
    area, polar_moment : float
        Section area [m²] and centroidal polar moment I_C [m⁴].

    Returns
    -------
    ndarray, shape (k, 4)
        ``A ∫u² ds, A ∫v² ds, A ∫w² ds, I_C ∫φ² ds`` [m³/kg]. Times ρ they sum to
        φᵀMφ = 1 when the reduction holds all of a mode's kinetic energy.
    """
    wts = np.asarray(weights, dtype=float)
    fields = [np.atleast_2d(np.asarray(f, dtype=float)) for f in (u, v, w, phi)]
    if any(f.shape != fields[0].shape or f.shape[-1] != wts.size for f in fields):
        raise RingsuiteError("centroid-line fields must share one shape (k, stations) "
                             "matching the quadrature weights")
    if not (area > 0 and polar_moment > 0):
        raise RingsuiteError(f"section area and polar moment must be positive, got "
                             f"{area!r}, {polar_moment!r}")
    fu, fv, fw, fp = fields
    return np.stack([area * (fu**2) @ wts, area * (fv**2) @ wts, area * (fw**2) @ wts,
                     polar_moment * (fp**2) @ wts], axis=1)


def kinetic_shares(parts: np.ndarray) -> np.ndarray:
    """Fractions (k, 6) of :data:`FRACTION_KEYS` from kinetic parts (k, 4).

    The four shares sum to 1 in each row (to :data:`SHARE_ROUND_OFF`, below which a share
    is 0); ``in_plane`` and ``out_of_plane`` are the sums radial + tangential and axial +
    twist.
    """
    parts = np.atleast_2d(np.asarray(parts, dtype=float))
    total = parts.sum(axis=1)
    if np.any(total <= 0):
        raise RingsuiteError("a mode with no kinetic energy on the centroid line has no "
                             "energy fractions")
    sh = snap_shares(parts / total[:, None])
    return np.column_stack([sh, sh[:, 0] + sh[:, 1], sh[:, 2] + sh[:, 3]])
