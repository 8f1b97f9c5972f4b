"""The beam's model-error estimate: the size of the terms a beam model leaves out, per mode.

The solid prints a discretisation estimate beside each frequency; the beam's grid is
converged to 0.1 % by default, so what separates it from 3D elasticity is the model
itself. This module sizes what the curved beam leaves out (``docs/beam_models.md``,
"The model-error estimate"), each term with a unit coefficient at the order it enters:

* second order in the section over the radius, ``(c / R)²`` (the curved beam carries
  every first-order term);
* the wavelength terms beyond Timoshenko's, ``(c k)⁴``, with ``k`` the mode's bending
  wavenumber in its dominant plane, ``k⁴ = ω² ρ A / (E I)``;
* for a clamped end, the 3D clamp face that also holds the section's own Poisson
  contraction and warping, ``ν (c k)²``;
* without shear deformation, the shear term itself, ``½ k² E I / (G A_s)``.

``c = √(3 (Iyy + Izz) / A)`` is the section's size (the half-diagonal of a rectangle).
The paper's straight-beam formulation leaves out the curvature itself (the paper's own
FEA is 11 % away): it gets no estimate (NaN).
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite.beam.model import BeamModel


def section_size(section) -> float:
    """The section's size c = √(3 (Iyy + Izz) / A) [m]: a rectangle's half-diagonal."""
    return math.sqrt(3.0 * (section.Iyy + section.Izz) / section.area)


def model_error(model: BeamModel, frequencies_hz: np.ndarray, kinds) -> np.ndarray:
    """Relative model-error estimate of each mode [-] (NaN for the paper formulation).

    Parameters
    ----------
    model : BeamModel
        The model the modes were solved on (its ring, end condition, shear choice).
    frequencies_hz : ndarray
        The elastic frequencies [Hz].
    kinds : sequence of str
        ``in-plane`` or ``out-of-plane`` per mode: the plane whose bending stiffness
        sets the mode's wavenumber.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    if model.formulation != "curved":
        return np.full(f.shape, np.nan)
    ring = model.ring
    sec, mat = ring.section, ring.material
    in_plane = np.asarray([k == "in-plane" for k in kinds], dtype=bool)
    inertia = np.where(in_plane, sec.Izz, sec.Iyy)
    omega2 = (2.0 * np.pi * f) ** 2
    k2 = np.sqrt(omega2 * mat.rho * sec.area / (mat.E * inertia))
    c = section_size(sec)
    err = (c / ring.radius) ** 2 + (c * c * k2) ** 2
    if model.bc == "clamped-free":
        err = err + mat.nu * c * c * k2
    if not model.shear:
        area = np.where(in_plane, sec.shear_area_y, sec.shear_area_z)
        # a section without shear areas (a properties file) is sized as a solid one's, 5A/6
        area = np.where(np.isfinite(area), area, 5.0 * sec.area / 6.0)
        err = err + 0.5 * k2 * mat.E * inertia / (mat.G * area)
    return err
