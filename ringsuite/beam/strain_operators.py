"""Curved-beam strain measures and the section constitutive / inertia matrices.

Kinematics (``docs/beam_models.md`` has the derivation)
--------------------------------------------------------
The DOF line is the line of shear centres, at radius ``R_s = R + y_α``; it
is parametrised by the arc length ``s = R θ`` of the centroid circle (so
that every field is sampled at the same ``s`` as the solid's centroid
stations), with ``λ = R / R_s`` converting derivatives to the shear-centre
line's own arc length. Per point four fields: ``u`` radial, ``v``
tangential, ``w`` axial displacement of the shear-centre line and ``φ`` the
twist of the section about the tangent (right-handed about e_θ). With
``k = 1/R`` (``k = 0`` and ``λ = 1`` for the paper's straight beam) the
strain measures, scaled to fibre strains, are::

    ε      = v' + k u                 extension
    κ_ip   = λ (u'' − k v')           in-plane curvature change
    κ_op   = λ w'' − k φ              out-of-plane curvature change
    τ      = φ' + λ k w'              twist rate            (× λ: per s_s)
    τ'     = φ'' + λ k w''            warping (rate of τ)   (× λ²: per s_s²)

Every rigid-body motion of the ring gives zero strain (tested): v = c,
w = c, (u, v) = (cos θ, −sin θ), (u, v) = (sin θ, cos θ),
(w, φ) = (R_s sin θ, −sin θ) and (w, φ) = (R_s cos θ, −cos θ).

The axial strain of a fibre at (η, ζ) = (y − y_α, z − z_α) from the shear
centre is ``ε_xx = ε − η κ_ip − ζ κ_op − λ ω_S τ'`` (a beam whose deflection
grows as s² in +y has its +y fibres on the concave side; ω_S the warping
function about the shear centre, orthogonal to 1, y and z), so the strain
energy per unit length is ``½ e^T C e`` with ``e = (ε, κ_ip, κ_op, τ, τ')``::

    C = [[EA,      EA y_α,           EA z_α,           0,      0    ],
         [EA y_α,  E(Izz + A y_α²),  E(Iyz + A y_α z_α), 0,     0    ],
         [EA z_α,  E(Iyz + A y_α z_α), E(Iyy + A z_α²),  0,     0    ],
         [0,       0,                0,                GJ,     0    ],
         [0,       0,                0,                0,      EΓ λ²]]

(the centroid's extension is ε + y_α κ_ip + z_α κ_op), to which
:func:`_curvature_corrections` adds the first-order terms in the section over R (the
R/r metric, the hoop strain of the section's Poisson contraction) and in which the
curved formulation's torsion constant is the curved bar's, J + dJ_dk / R
(``docs/beam_models.md``).

Inertia: a point at (η, ζ) moves by ``u + φ ζ`` radially, ``v + β_z η − β_r ζ``
tangentially and ``w − φ η`` axially, with the bending rotations
``β_z = λ (k v − u')`` (about e_z) and ``β_r = λ w'`` (about e_r) of a
shear-free section. The kinetic energy per unit length is ``½ ṙ^T m ṙ`` over
``r = (u, v, w, φ, β_z, β_r)`` with the section integrals about the shear
centre (its φφ entry is ρ I_s, its β entries the rotary inertia of bending).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring

#: Field order of the DOFs at a grid point (the public fields every model samples).
FIELDS: tuple[str, ...] = ("u", "v", "w", "phi")
#: The warping amplitude ψ, an internal fifth field of models with warping stiffness.
WARP_FIELD = "psi"
#: The transverse shear strains (radial, axial), internal fields of shear-deformable models.
SHEAR_FIELDS: tuple[str, str] = ("gamma_y", "gamma_z")
#: Order of the strain measures.
STRAINS: tuple[str, ...] = ("extension", "kappa_ip", "kappa_op", "twist", "warping",
                            "warp_shear", "shear_y", "shear_z")
#: Order of the kinematic quantities the kinetic energy is written in.
MASS_KINEMATICS: tuple[str, ...] = ("u", "v", "w", "phi", "psi", "beta_z", "beta_r")

FORMULATIONS: tuple[str, ...] = ("curved", "paper")

#: Below this share of GJ, the warping field's torsional stiffness at the section's own
#: wavelength (2π √A) is dropped: its effect on any frequency is below it (docs/beam_models.md,
#: "Sections without warping"). Round, annular and cross sections fall below it by 25 orders
#: and more; ring sections sit near 0.1.
WARPING_NEGLIGIBLE = 1e-8

#: Strain-energy parts: which entries (a, b) of C each part collects. The
#: centroid's extension (ε + y_α κ_ip + z_α κ_op) belongs to ``extension``,
#: the warping energy EΓ τ'² to ``twist``.
STIFFNESS_PARTS: dict[str, tuple[tuple[int, int], ...]] = {
    "extension": ((0, 0), (0, 1), (1, 0), (0, 2), (2, 0)),
    "bending_in_plane": ((1, 1), (6, 6)),
    "bending_out_of_plane": ((2, 2), (7, 7)),
    "bending_coupling": ((1, 2), (2, 1), (6, 7), (7, 6)),
    "twist": ((3, 3), (4, 4), (5, 5)),
}


def strain_measures(k: Any, d: Mapping[tuple[str, int], Any], lam: Any = 1.0,
                    dk: Any = None, dlam: Any = None) -> dict[str, Any]:
    """The five strain measures from field derivatives.

    Parameters
    ----------
    k : float
        Curvature of the centroid circle, 1/R [1/m] (0 for a straight beam).
    d : mapping
        ``d[(field, order)]`` is the ``order``-th derivative of ``field`` with
        respect to the centroid arc length -- arrays of values, or linear
        operators (matrices) acting on the DOF vector: the measures are
        linear, so both work.
    lam : float
        ``R / R_s``, centroid over shear-centre-line radius [-].
    dk, dlam : optional
        Arc-length derivatives of ``k`` [1/m²] and ``lam`` [1/m] along a free shape whose
        curvature varies (``k`` and ``lam`` are then arrays over the points): the
        curvature changes are the derivatives of the rotations, κ_ip = (λ (u' − k v))'
        and κ_op = (λ w')' − k φ, so that every rigid motion still gives zero strain.

    Returns
    -------
    dict
        ``extension``, ``kappa_ip``, ``kappa_op``, ``twist``; with the warping
        amplitude ψ in ``d`` also ``warping`` (ψ') and ``warp_shear`` (ψ − τ).
    """
    out = {
        "extension": d["v", 1] + k * d["u", 0],
        "kappa_ip": lam * (d["u", 2] - k * d["v", 1]),
        "kappa_op": lam * d["w", 2] - k * d["phi", 0],
        "twist": d["phi", 1] + (lam * k) * d["w", 1],
    }
    if dk is not None:  # a varying curvature: the derivatives of k and λ
        out["kappa_ip"] = (out["kappa_ip"] - (lam * dk) * d["v", 0]
                           + dlam * (d["u", 1] - k * d["v", 0]))
        out["kappa_op"] = out["kappa_op"] + dlam * d["w", 1]
    if (SHEAR_FIELDS[0], 0) in d:
        # Timoshenko: the section rotations lag the slopes by the shear strains γ
        gy, gz = SHEAR_FIELDS
        out["kappa_ip"] = out["kappa_ip"] + d[gy, 1]
        out["kappa_op"] = out["kappa_op"] + d[gz, 1]
        out["twist"] = out["twist"] + (lam * k) * d[gz, 0]
        out["shear_y"] = d[gy, 0]
        out["shear_z"] = d[gz, 0]
    if (WARP_FIELD, 0) in d:
        out["warping"] = d[WARP_FIELD, 1]
        out["warp_shear"] = d[WARP_FIELD, 0] - out["twist"]
    return out


def mass_kinematics(k: float, d: Mapping[tuple[str, int], Any], lam: float = 1.0,
                    ya: float = 0.0, za: float = 0.0) -> dict[str, Any]:
    """The quantities of :data:`MASS_KINEMATICS` from field derivatives (as
    :func:`strain_measures`): the four fields and the bending rotations of a
    section without mean shear, ``β_z = λ (k v − u') + z_α (φ' + λ k w')``
    and ``β_r = w' + y_α φ'`` (the slopes of the centroid line)."""
    out = {
        "u": d["u", 0], "v": d["v", 0], "w": d["w", 0], "phi": d["phi", 0],
        "beta_z": lam * (k * d["v", 0] - d["u", 1]) + za * (d["phi", 1] + (lam * k) * d["w", 1]),
        "beta_r": d["w", 1] + ya * d["phi", 1],
    }
    if (WARP_FIELD, 0) in d:
        out[WARP_FIELD] = d[WARP_FIELD, 0]
    if (SHEAR_FIELDS[0], 0) in d:
        out["beta_z"] = out["beta_z"] - d[SHEAR_FIELDS[0], 0]
        out["beta_r"] = out["beta_r"] + d[SHEAR_FIELDS[1], 0]
    return out


@dataclass(frozen=True)
class BeamCoefficients:
    """Per-unit-length stiffness and inertia of a formulation (SI).

    Attributes
    ----------
    C : ndarray, shape (6, 6)
        Constitutive matrix over (ε, κ_ip, κ_op, τ, ψ', ψ − τ, γ_y, γ_z)
        [N, N·m, N·m², ..., N·m⁴, N, N].
    m : ndarray, shape (7, 7)
        Mass density matrix over (u, v, w, φ, ψ, β_z, β_r) [kg/m, kg, kg·m].
    curvature : float
        Centroid-circle curvature k = 1/R [1/m]; 0 for the paper's straight beam.
    length : float
        Developed length L [m].
    formulation : str
        ``curved`` or ``paper``.
    profile : CurvatureProfile or None
        A free shape's varying curvature and section matrices
        (:mod:`ringsuite.beam.curvature_profile`); ``curvature``, ``lam``, ``C`` and ``m``
        are then their values at the beam's s = 0 / the equivalent circle's.
    """

    C: np.ndarray
    m: np.ndarray
    curvature: float
    length: float
    formulation: str
    lam: float = 1.0
    warping: bool = False
    shear: bool = False
    y_alpha: float = 0.0
    z_alpha: float = 0.0
    profile: Any = None

    @property
    def fields(self) -> tuple[str, ...]:
        """The fields a discretisation carries: FIELDS, plus ψ with warping stiffness."""
        return (FIELDS + ((WARP_FIELD,) if self.warping else ())
                + (SHEAR_FIELDS if self.shear else ()))


def _shear_centre_moments(sec, ya: float, za: float) -> dict[str, float]:
    """∫ η^a ζ^b dA (a + b ≤ 3) about the shear centre, η = y − y_α, ζ = z − z_α [m^(2+a+b)].

    From the centroidal moments (∫ y = ∫ z = 0) by the binomial shift.
    """
    A = sec.area
    return {
        "e": -A * ya, "z": -A * za,
        "ee": sec.Izz + A * ya**2, "zz": sec.Iyy + A * za**2, "ez": sec.Iyz + A * ya * za,
        "eee": sec.Iyyy - 3 * ya * sec.Izz - A * ya**3,
        "eez": sec.Iyyz - za * sec.Izz - 2 * ya * sec.Iyz - A * ya**2 * za,
        "ezz": sec.Iyzz - ya * sec.Iyy - 2 * za * sec.Iyz - A * ya * za**2,
        "zzz": sec.Izzz - 3 * za * sec.Iyy - A * za**3,
    }


def _poisson_gb(M: dict[str, float], nu: float) -> np.ndarray:
    """∫ g_i b_r,j dA (3 × 3): the fibre-strain pattern g = (1, −η, −ζ) against the radial
    Poisson field b_r = −ν (η, −(η² − ζ²)/2, −ηζ) per (ε, κ_ip, κ_op) (``M``: the section's
    moments about the shear centre, :func:`_shear_centre_moments`)."""
    return -nu * np.array([
        [M["e"], -(M["ee"] - M["zz"]) / 2, -M["ez"]],
        [-M["ee"], (M["eee"] - M["ezz"]) / 2, M["eez"]],
        [-M["ez"], (M["eez"] - M["zzz"]) / 2, M["ezz"]],
    ])


def _poisson_rigid_content(sec, nu: float, ya: float, za: float
                           ) -> tuple[np.ndarray, np.ndarray]:
    """The rigid content of the section's own Poisson field (b_r, b_z) = −ν ((η, −(η² − ζ²)/2,
    −ηζ), (ζ, −ηζ, −(ζ² − η²)/2)) per (ε, κ_ip, κ_op): its mean radial motion ⟨b_r⟩ and its
    mean rotation α about the tangent (the axial mean needs no removal for the radial part),
    so that ρ_r = b_r − ⟨b_r⟩ − α z (z = ζ + z_α) has neither: the beam's u, w, φ are the
    section's mean motion."""
    M = _shear_centre_moments(sec, ya, za)
    A = sec.area
    br_mean = _poisson_gb(M, nu)[0] / A                # ⟨b_r⟩ (g_0 = 1)
    bz_mean = -nu * np.array([M["z"], -M["ez"], -(M["zz"] - M["ee"]) / 2]) / A
    # rotation content ∫ (z ρ_r − y ρ_z) dA of the zero-mean field, per strain
    zr = -nu * np.array([M["ez"], -(M["eez"] - M["zzz"]) / 2, -M["ezz"]])   # ∫ ζ b_r
    yz = -nu * np.array([M["ez"], -M["eez"], -(M["ezz"] - M["eee"]) / 2])   # ∫ η b_z
    alpha = (zr - yz - br_mean * M["z"] + bz_mean * M["e"]) / (sec.Iyy + sec.Izz)
    return br_mean, alpha


def poisson_radial_motion(sec, nu: float, eta: float, zeta: float) -> np.ndarray:
    """The radial displacement of the section point (η, ζ) from the shear centre [m] by the
    section's own Poisson contraction, per unit (ε, κ_ip, κ_op) [m, m², m²] (3,).

    A fibre strain ε_xx = ε − η κ_ip − ζ κ_op under the uniaxial stress of a slender bar
    contracts the section in its plane: the Saint-Venant field b_r = −ν (η ε − ½ (η² − ζ²)
    κ_ip − η ζ κ_op) radially, without its rigid content (:func:`_poisson_rigid_content`:
    the beam's u and φ are the section's mean motion). The curved beam's stiffness holds
    the same field's hoop strain (:func:`_curvature_corrections`); a foundation on a face
    point of the section meets it directly (the liner on the running face: docs/bore.md,
    "The in-plane family: the section's Poisson contraction").
    """
    ya, za = sec.y_alpha, sec.z_alpha
    br_mean, alpha = _poisson_rigid_content(sec, nu, ya, za)
    b = -nu * np.array([eta, -(eta**2 - zeta**2) / 2, -eta * zeta])
    return b - br_mean - alpha * (zeta + za)


def poisson_face_rotation(sec, nu: float, eta: float, zeta: float) -> np.ndarray:
    """The rotation about the tangent [rad] that a radial face through the section point
    (η, ζ) from the shear centre takes from the section's own Poisson contraction, per unit
    (ε, κ_ip, κ_op) [-, m, m] (3,): ∂ρ_r/∂ζ of :func:`poisson_radial_motion`, ν (0, −ζ, η)
    − α (α its rigid rotation content). A face at η = a/2 of a bar bent out of plane turns
    by ν (a/2) κ_op against the section (the anticlastic field): what a liner spread over
    the face, resisting the face's rotation, meets beside the section's twist φ
    (docs/bore.md, "The flat face's residual: the face's anticlastic rotation")."""
    _, alpha = _poisson_rigid_content(sec, nu, sec.y_alpha, sec.z_alpha)
    return nu * np.array([0.0, -zeta, eta]) - alpha


def _curvature_corrections(C: np.ndarray, m: np.ndarray, sec, E: float, rho: float, nu: float,
                           R: float, ya: float, za: float, rotary: bool) -> None:
    """Add the first-order (y/R) terms of the curved beam, in place.

    Three sources (``docs/beam_models.md``, "First order in the section over R"):

    * the fibre strain carries the factor R/r ≈ 1 − y/R and the volume the
      factor r/R = 1 + y/R (r = R + y the fibre radius), so the stiffness
      gains −E ∫ y g gᵀ / R, g = (1, −η, −ζ) the fibre-strain pattern, and
      the mass +ρ ∫ y h hᵀ / R;
    * the hoop strain u_r / r of the section's own Poisson contraction: the
      fibre strain e = gᵀ e_beam contracts the section in its plane by −ν e,
      the in-plane field (b_r, b_z)ᵀ e_beam with b_r = −ν (η, −(η² − ζ²)/2, −η ζ),
      b_z = −ν (ζ, −η ζ, −(ζ² − η²)/2), taken without rigid content (zero mean
      and zero mean rotation about the tangent: the beam's u, w, φ are the
      section's mean motion, so the rigid-section kinetic energy stays exact
      to first order); its radial part ρ_r strains the fibres by ρ_r / R, and
      the stiffness gains (E/R) ∫ (g ρ_rᵀ + ρ_r gᵀ) dA, the first-order energy
      at the straight bar's uniaxial stress;
    * the curved bar's torsion constant J + dJ_dk / R (set by the caller).

    With η = y − y_α, ζ = z − z_α the integrals are the section's second and
    third moments shifted to the shear centre.
    """
    M = _shear_centre_moments(sec, ya, za)
    y_eta, y_zeta = sec.Izz, sec.Iyz                 # ∫ y η, ∫ y ζ
    y_eta2 = sec.Iyyy - 2 * ya * sec.Izz             # ∫ y η²
    y_zeta2 = sec.Iyzz - 2 * za * sec.Iyz            # ∫ y ζ²
    y_eta_zeta = sec.Iyyz - ya * sec.Iyz - za * sec.Izz   # ∫ y η ζ
    # metric: −(E/R) ∫ y g gᵀ with g = (1, −η, −ζ)
    metric = np.array([[0.0, y_eta, y_zeta],
                       [y_eta, -y_eta2, -y_eta_zeta],
                       [y_zeta, -y_eta_zeta, -y_zeta2]])
    # Poisson hoop strain: gb[i, j] = ∫ g_i ρ_r,j with ρ_r = b_r − ⟨b_r⟩ − α z (no rigid
    # content, :func:`_poisson_rigid_content`)
    A = sec.area
    gb = _poisson_gb(M, nu)
    br_mean, alpha = _poisson_rigid_content(sec, nu, ya, za)
    gb -= np.outer([A, -M["e"], -M["z"]], br_mean)     # ∫ g = (A, −∫η, −∫ζ)
    gb -= np.outer([0.0, -sec.Iyz, -sec.Iyy], alpha)   # ∫ g z = (0, −Iyz, −Iyy)
    C[:3, :3] += (E / R) * (metric + gb + gb.T)
    # mass: +(ρ/R) ∫ y h hᵀ; radial u + φζ, axial w − φη
    m[0, 3] += rho * y_zeta / R
    m[2, 3] -= rho * y_eta / R
    m[3, 0], m[3, 2] = m[0, 3], m[2, 3]
    m[3, 3] += rho * (y_zeta2 + y_eta2) / R
    if rotary:  # tangential v + β_z η − β_r ζ
        m[1, 5] += rho * y_eta / R
        m[1, 6] -= rho * y_zeta / R
        m[5, 1], m[6, 1] = m[1, 5], m[1, 6]
        m[5, 5] += rho * y_eta2 / R
        m[6, 6] += rho * y_zeta2 / R
        m[5, 6] -= rho * y_eta_zeta / R
        m[6, 5] = m[5, 6]


def warping_share(sec, E: float, G: float, J: float) -> float:
    """Torsional stiffness the warping field adds at the section's own wavelength, over GJ [-].

    The Benscoter energy E Γ ψ'² + G (I_s − J)(ψ − τ)² stiffens a twist of wavenumber k by
    the series combination of E Γ k² and G (I_s − J); at k = 2π / √A (a wavelength of the
    section's size, the shortest a beam represents) its share of GJ bounds the warping
    field's effect on every frequency of the beam. 0 when either part vanishes (a circle:
    Γ = 0 and I_s = J).
    """
    k2 = (2.0 * math.pi) ** 2 / sec.area
    a = E * max(sec.Gamma, 0.0) * k2
    b = G * max(sec.Is - J, 0.0)
    return 0.0 if a <= 0.0 or b <= 0.0 else a * b / ((a + b) * G * J)


def beam_coefficients(ring: Ring, formulation: str = "curved", warping: bool = True,
                      rotary_inertia: bool = True, shear: bool = False) -> BeamCoefficients:
    """Stiffness and inertia per unit length for ``formulation``.

    ``curved``: the matrices of the module docstring: k = 1/R, the
    shear-centre line at R_s = R + y_α (λ = R/R_s), the centroid's extension,
    Iyz coupling, rotary inertia I_s (about the shear centre) and, unless
    switched off, the rotary inertia of bending and the warping stiffness
    EΓ (the section's ``Gamma``; 0 leaves it out). ``shear`` adds the
    transverse shear strains γ_y, γ_z as fields with the energy
    ½ G γᵀ F⁻¹ γ of the section's shear flexibility F (shear areas and their
    coupling; a shear-rigid section cannot be made shear-deformable).

    ``paper``: eqs. 1-4 of the paper: k = 0 (straight beam of the developed
    length), no Iyz, no offsets in stiffness, no warping, no rotary inertia
    of bending, and the paper's use of Jp both as torsion constant and as
    polar inertia (rotary inertia ρ J). The paper's twist θx is −φ here
    (its eqs. 1-3 carry the opposite sign on the y_α, z_α terms); the
    frequencies do not depend on that sign choice.

    A ring with a free shape (``ring.free_shape``) gets the coefficients of its
    equivalent circle here; :func:`ringsuite.beam.curvature_profile.with_free_shape`
    makes them vary with the local curvature.
    """
    return section_coefficients(ring.section, ring.material, ring.radius, ring.length,
                                formulation, warping=warping, rotary_inertia=rotary_inertia,
                                shear=shear)


def section_coefficients(sec, mat, radius: float, length: float,
                         formulation: str = "curved", warping: bool = True,
                         rotary_inertia: bool = True, shear: bool = False) -> BeamCoefficients:
    """:func:`beam_coefficients` of a section and material bent to ``radius`` [m] (centroid),
    over a developed ``length`` [m]."""
    if formulation not in FORMULATIONS:
        raise RingsuiteError(
            f"unknown formulation {formulation!r}; choose one of {', '.join(FORMULATIONS)}"
        )
    E, G, rho = mat.E, mat.G, mat.rho
    ya, za, A = sec.y_alpha, sec.z_alpha, sec.area
    curved = formulation == "curved"
    if shear and not curved:
        raise RingsuiteError("shear deformation belongs to the curved formulation: the paper's "
                             "straight-beam eqs. 1-4 have none (drop --shear / shear, or use "
                             "the curved formulation)")
    if curved:
        Iyz, k, rot = sec.Iyz, 1.0 / radius, sec.Is
        r_s = radius + ya
        if r_s <= 0.0:
            raise RingsuiteError(f"shear-centre line radius R + y_alpha = {r_s:g} m is not "
                                 "positive")
        lam = radius / r_s
    else:
        Iyz, k, rot, lam = 0.0, 0.0, sec.J, 1.0
    C = np.zeros((8, 8))
    C[0, 0] = E * A
    # the twist rate of the centroid line, τ_C = (φ' + λ k w') / λ (zero mean shear); the
    # warping amplitude ψ is measured in the same units, its shear stiffness G (I_s − J)
    J = sec.J
    if curved:  # the curved bar's torsion constant, to first order in the section over R
        J = sec.J + sec.dJ_dk / radius
        if J <= 0.0:
            raise RingsuiteError(f"curved-bar torsion constant J + dJ_dk/R = {J:g} m^4 is not "
                                 "positive: the section is too deep for the ring radius")
    # a section without warping stiffness (a circle, Γ ≈ 0) carries no warping field: its
    # amplitude would have neither stiffness nor inertia and make the pencil singular
    keep_warping = curved and warping and warping_share(sec, E, G, J) >= WARPING_NEGLIGIBLE
    gamma = sec.Gamma if keep_warping else 0.0
    C[3, 3] = G * J / lam**2
    if gamma > 0.0:
        C[4, 4] = E * gamma / lam**2
        C[5, 5] = G * (sec.Is - J) / lam**2
    if curved:
        # bending about the shear centre: second moments about (y_α, z_α)
        C[1, 1] = E * (sec.Izz + A * ya**2)
        C[2, 2] = E * (sec.Iyy + A * za**2)
        C[1, 2] = C[2, 1] = E * (Iyz + A * ya * za)
        C[0, 1] = C[1, 0] = E * A * ya
        C[0, 2] = C[2, 0] = E * A * za
    else:
        C[1, 1], C[2, 2] = E * sec.Izz, E * sec.Iyy
    if shear and curved:
        if not (math.isfinite(sec.shear_area_y) and math.isfinite(sec.shear_area_z)):
            raise RingsuiteError("shear deformation needs the section's shear areas "
                                 "(shear_area_y, shear_area_z from ringsuite section)")
        fy, fz = 1.0 / sec.shear_area_y, 1.0 / sec.shear_area_z
        c = sec.shear_coupling * math.sqrt(fy * fz)
        C[6:8, 6:8] = G * np.linalg.inv(np.array([[fy, c], [c, fz]]))
    i_centroid = rot - A * (ya**2 + za**2)
    if i_centroid <= 0.0:
        what = "I_s" if curved else "the paper's Jp used as polar inertia"
        raise RingsuiteError(
            f"rotary inertia {what} = {rot:g} m^4 is not larger than A*(y_alpha^2+z_alpha^2) "
            f"= {A * (ya**2 + za**2):g} m^4: the mass matrix would not be positive definite"
        )
    T = np.eye(4)
    T[0, 3] = -za
    T[2, 3] = ya
    m = np.zeros((7, 7))
    m[:4, :4] = rho * T.T @ np.diag([A, A, A, i_centroid]) @ T
    m[4, 4] = rho * gamma  # axial warping velocity ω_S ψ̇
    if curved:
        _curvature_corrections(C, m, sec, E, rho, mat.nu, radius, ya, za, rotary_inertia)
    if curved and rotary_inertia:
        # tangential velocity v̇ + β̇_z η − β̇_r ζ integrated over the section
        rot_block = np.zeros((7, 7))
        rot_block[1, 5] = rot_block[5, 1] = -rho * A * ya
        rot_block[1, 6] = rot_block[6, 1] = rho * A * za
        rot_block[5, 5] = rho * (sec.Izz + A * ya**2)
        rot_block[6, 6] = rho * (sec.Iyy + A * za**2)
        rot_block[5, 6] = rot_block[6, 5] = -rho * (Iyz + A * ya * za)
        m += rot_block
    return BeamCoefficients(C=C, m=m, curvature=k, length=length, formulation=formulation,
                            lam=lam, warping=curved and gamma > 0.0, shear=shear and curved,
                            y_alpha=ya if curved else 0.0, z_alpha=za if curved else 0.0)
