"""The curved beam along a free shape: coefficients that vary with the local curvature.

A real ring's free centroid line (:class:`ringsuite.free_shape.FreeShape`) has a curvature
κ(s) that is not constant (6 % lower at the back than at the tips for the paper's ring
under a uniform pressure). The beam's strain measures take κ(s) and κ'(s) at each
quadrature point (:func:`ringsuite.beam.strain_operators.strain_measures`), and its
section matrices C and m are those of the section bent to the local radius 1/κ(s).

Those matrices are polynomials of degree at most 3 in κ (the first-order terms are
linear in κ, the shear-centre factor 1/λ² = (1 + y_α κ)² multiplies a J that is linear
in κ), so four evaluations of :func:`ringsuite.beam.strain_operators.section_coefficients`
at Chebyshev knots over the shape's curvature range give them exactly at every point by
Lagrange interpolation (``docs/beam_models.md``, "A free shape").
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ringsuite.beam.strain_operators import BeamCoefficients, section_coefficients
from ringsuite.errors import RingsuiteError

#: Knots of the κ interpolation: Chebyshev points over the shape's range, widened by this.
KNOT_MARGIN = 0.05


@dataclass(frozen=True)
class CurvatureProfile:
    """κ(s) along the beam and the section matrices at every κ.

    Attributes
    ----------
    kappa, dkappa : callable
        Curvature κ(s) [1/m] and its arc-length derivative [1/m²] at the beam's arc length
        ``s`` [m] (from the beam's own s = 0, after a rigid clamp arc).
    knots : ndarray, shape (4,)
        Curvatures [1/m] the section matrices were evaluated at.
    C, m : ndarray, shapes (4, 8, 8), (4, 7, 7)
        The constitutive and mass matrices at the knots (SI, as in BeamCoefficients).
    y_alpha : float
        Radial shear-centre offset [m] (λ = 1 / (1 + y_α κ)).
    """

    kappa: Callable[[np.ndarray], np.ndarray]
    dkappa: Callable[[np.ndarray], np.ndarray]
    knots: np.ndarray
    C: np.ndarray
    m: np.ndarray
    y_alpha: float

    def _weights(self, k: np.ndarray) -> np.ndarray:
        """Lagrange weights (…, 4) of the knots at curvatures ``k``."""
        x = self.knots
        w = np.ones((*k.shape, x.size))
        for i in range(x.size):
            for j in range(x.size):
                if i != j:
                    w[..., i] *= (k - x[j]) / (x[i] - x[j])
        return w

    def at(self, s: np.ndarray) -> dict[str, np.ndarray]:
        """κ, κ', λ, λ' and the matrices C (…, 8, 8), m (…, 7, 7) at arc lengths ``s``."""
        s = np.asarray(s, dtype=float)
        k, dk = self.kappa(s), self.dkappa(s)
        lam = 1.0 / (1.0 + self.y_alpha * k)
        w = self._weights(k)
        return {"k": k, "dk": dk, "lam": lam, "dlam": -self.y_alpha * dk * lam**2,
                "C": np.einsum("...i,iab->...ab", w, self.C),
                "m": np.einsum("...i,iab->...ab", w, self.m)}


def with_free_shape(coef: BeamCoefficients, ring, offset: float = 0.0, *,
                    warping: bool = True, rotary_inertia: bool = True,
                    shear: bool = False) -> BeamCoefficients:
    """``coef`` of ``ring``'s equivalent circle, made to follow ``ring.free_shape``.

    ``offset`` [m] is the free shape's arc length at the beam's s = 0 (a rigid clamp arc
    cuts the first ``offset`` of the ring). The warping choice is the equivalent circle's.
    """
    shape = ring.free_shape
    if coef.formulation != "curved":
        raise RingsuiteError("a free shape needs the curved formulation (the paper's straight "
                             "beam has no curvature to vary)")
    k_probe = shape.kappa(np.linspace(0.0, shape.length, 721))
    if np.any(k_probe <= 0.0):
        raise RingsuiteError("the free shape's curvature changes sign: the beam models convex "
                             "rings only")
    lo, hi = float(k_probe.min()), float(k_probe.max())
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo) + KNOT_MARGIN * hi
    knots = mid + half * np.cos(np.pi * (np.arange(4) + 0.5) / 4)
    mats = [section_coefficients(ring.section, ring.material, 1.0 / kn, coef.length,
                                 coef.formulation, warping=coef.warping and warping,
                                 rotary_inertia=rotary_inertia, shear=shear)
            for kn in knots]
    profile = CurvatureProfile(
        kappa=lambda s: shape.kappa(np.asarray(s) + offset),
        dkappa=lambda s: shape.kappa_derivative(np.asarray(s) + offset),
        knots=knots, C=np.stack([c.C for c in mats]), m=np.stack([c.m for c in mats]),
        y_alpha=coef.y_alpha)
    k0 = float(shape.kappa(offset))
    return dataclasses.replace(coef, curvature=k0, lam=1.0 / (1.0 + coef.y_alpha * k0),
                               profile=profile)
