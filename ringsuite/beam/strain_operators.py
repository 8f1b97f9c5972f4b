"""Curved-beam strain measures and the section constitutive / inertia matrices.

Kinematics (``docs/beam_models.md`` has the derivation)
--------------------------------------------------------
Arc length ``s = R θ`` along the ring; per point four fields: ``u`` radial,
``v`` tangential, ``w`` axial displacement of the shear-centre line and
``φ`` the twist of the section about the tangent (right-handed about the
tangent e_θ). With curvature ``k = 1/R`` (``k = 0`` for the paper's straight
beam) the linear strain measures are::

    ε     = v' + k u          extension of the reference line
    κ_ip  = u'' − k v'        in-plane curvature change   (E Izz)
    κ_op  = w'' − k φ         out-of-plane curvature change (E Iyy)
    τ     = φ' + k w'         twist rate                  (G J)

Every rigid-body motion of the ring gives zero strain (tested): v = c,
w = c, (u, v) = (cos θ, −sin θ), (u, v) = (sin θ, cos θ),
(w, φ) = (R sin θ, −sin θ) and (w, φ) = (R cos θ, −cos θ).

The axial strain of a fibre at (y, z) from the section's centroid is
``ε_xx = ε − y κ_ip − z κ_op`` (a beam whose deflection grows as s² in +y
has its +y fibres on the concave side), so the strain energy per unit length
is ``½ e^T C e`` with ``e = (ε, κ_ip, κ_op, τ)`` and::

    C = [[EA, 0,     0,     0 ],
         [0,  E Izz, E Iyz, 0 ],
         [0,  E Iyz, E Iyy, 0 ],
         [0,  0,     0,     GJ]]

Inertia: the centroid sits at (−y_α, −z_α) from the shear centre; a twist φ
moves a point at section offset (y, z) by ``φ (z e_r − y e_z)``, so the
centroid velocity is ``(u̇ − z_α φ̇, v̇, ẇ + y_α φ̇)`` and the kinetic energy
per unit length is ``½ q̇^T m q̇`` with ``m = ρ Tᵀ diag(A, A, A, I_C) T``.
Its φφ entry is ρ I_s, the polar moment about the shear centre.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring

#: Field order of the DOFs at a grid point.
FIELDS: tuple[str, ...] = ("u", "v", "w", "phi")
#: Order of the strain measures.
STRAINS: tuple[str, ...] = ("extension", "kappa_ip", "kappa_op", "twist")

FORMULATIONS: tuple[str, ...] = ("curved", "paper")

#: Strain-energy parts: which entries (a, b) of C each part collects.
STIFFNESS_PARTS: dict[str, tuple[tuple[int, int], ...]] = {
    "extension": ((0, 0),),
    "bending_in_plane": ((1, 1),),
    "bending_out_of_plane": ((2, 2),),
    "bending_coupling": ((1, 2), (2, 1)),
    "twist": ((3, 3),),
}


def strain_measures(k: float, d: Mapping[tuple[str, int], Any]) -> dict[str, Any]:
    """The four strain measures from field derivatives.

    Parameters
    ----------
    k : float
        Curvature of the reference line, 1/R [1/m] (0 for a straight beam).
    d : mapping
        ``d[(field, order)]`` is the ``order``-th arc-length derivative of
        ``field`` -- arrays of values, or linear operators (matrices) acting
        on the DOF vector: the measures are linear, so both work.

    Returns
    -------
    dict
        ``extension``, ``kappa_ip``, ``kappa_op``, ``twist``.
    """
    return {
        "extension": d["v", 1] + k * d["u", 0],
        "kappa_ip": d["u", 2] - k * d["v", 1],
        "kappa_op": d["w", 2] - k * d["phi", 0],
        "twist": d["phi", 1] + k * d["w", 1],
    }


@dataclass(frozen=True)
class BeamCoefficients:
    """Per-unit-length stiffness and inertia of a formulation (SI).

    Attributes
    ----------
    C : ndarray, shape (4, 4)
        Constitutive matrix over (ε, κ_ip, κ_op, τ) [N, N·m², N·m², N·m²].
    m : ndarray, shape (4, 4)
        Mass density matrix over (u, v, w, φ) [kg/m, kg·m for φφ].
    curvature : float
        Reference-line curvature k [1/m]; 0 for the paper's straight beam.
    length : float
        Developed length L [m].
    formulation : str
        ``curved`` or ``paper``.
    """

    C: np.ndarray
    m: np.ndarray
    curvature: float
    length: float
    formulation: str


def beam_coefficients(ring: Ring, formulation: str = "curved") -> BeamCoefficients:
    """Stiffness and inertia per unit length for ``formulation``.

    ``curved``: the matrices of the module docstring, k = 1/R, rotary inertia
    I_s (about the shear centre), Iyz coupling included.

    ``paper``: eqs. 1-4 of the paper: k = 0 (straight beam of the developed
    length), no Iyz, and the paper's use of Jp both as torsion constant and
    as polar inertia (rotary inertia ρ J). The paper's twist θx is −φ here
    (its eqs. 1-3 carry the opposite sign on the y_α, z_α terms); the
    frequencies do not depend on that sign choice.
    """
    if formulation not in FORMULATIONS:
        raise RingsuiteError(
            f"unknown formulation {formulation!r}; choose one of {', '.join(FORMULATIONS)}"
        )
    sec, mat = ring.section, ring.material
    E, G, rho = mat.E, mat.G, mat.rho
    ya, za, A = sec.y_alpha, sec.z_alpha, sec.area
    if formulation == "curved":
        Iyz, k, rot = sec.Iyz, 1.0 / ring.radius, sec.Is
    else:
        Iyz, k, rot = 0.0, 0.0, sec.J
    C = np.diag([E * A, E * sec.Izz, E * sec.Iyy, G * sec.J])
    C[1, 2] = C[2, 1] = E * Iyz
    i_centroid = rot - A * (ya**2 + za**2)
    if i_centroid <= 0.0:
        what = "I_s" if formulation == "curved" else "the paper's Jp used as polar inertia"
        raise RingsuiteError(
            f"rotary inertia {what} = {rot:g} m^4 is not larger than A*(y_alpha^2+z_alpha^2) "
            f"= {A * (ya**2 + za**2):g} m^4: the mass matrix would not be positive definite"
        )
    T = np.eye(4)
    T[0, 3] = -za
    T[2, 3] = ya
    m = rho * T.T @ np.diag([A, A, A, i_centroid]) @ T
    return BeamCoefficients(C=C, m=m, curvature=k, length=ring.length, formulation=formulation)
