"""The installed ring's pre-stress in its modes: geometric stiffness and load stiffness.

Linearised about a stressed equilibrium, the second variation of the total potential is
the elastic K plus two terms (docs/bore.md, "In-bore modes"):

* the **geometric stiffness** of the hoop force N(s) [N] (tension positive): N times the
  second-order part of the centroid line's Green strain,
  ε₂ = ½ [(v_c' + k u_c)² + (u_c' − k v_c)² + w_c'²]  (the stretch squared, the in-plane
  and the out-of-plane slope squared; (u_c, v_c, w_c) the centroid's motion), so
  ½ xᵀ K_G x = ∫ N ε₂ ds;
* the **load stiffness** of the loads that stay on the ring while it vibrates: the liner's
  line load pushes towards the bore's axis wherever the contact point is now (a centrally
  directed load, ½ ∫ F v_p² / r_p ds), the gas on the inner face is a follower pressure
  (normal to the deformed face: −P ΔA₂, the second-order change of the enclosed area);
  a dead load (fixed direction and point of action) has none.

* the **shear forces'** term: an Euler beam's section stays normal to its centroid line only
  to first order; the second-order shear strain γ₂ = −½ φ (β_r, β_z) of a section that
  twists by φ while it turns by β_r, β_z is worked by the shear forces (n_r, n_z):
  ½ xᵀ K_V x = −½ ∫ φ (n_r β_r + n_z β_z) ds, with n_r = −M_ip', n_z = −M_op' + T/R from
  the moment balance (docs/bore.md, "The second-order twist");

Every function returns a symmetric sparse matrix over the reference beam's DOFs; ``s`` and
``w`` are quadrature points [m] and weights [m] of the reference circle's arc length.
"""

from __future__ import annotations

import hashlib
import weakref
from types import SimpleNamespace

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.strain_operators import mass_kinematics, strain_measures

#: The field-derivative operators per discretisation, by the points' bytes and the highest
#: order (a pre-stress assembled again on an installation's quadrature points, as every
#: second-order solve does, evaluates them once).
_OPERATORS: dict[int, dict] = {}


def field_derivatives(ref, s: np.ndarray, top: int) -> dict:
    """``{(field, order): disc.evaluate(s, field, order)}`` for every field of ``ref`` and
    order 0 … ``top`` (sparse, (len(s), ndof)), memoised per discretisation and ``s``."""
    s = np.ascontiguousarray(s, dtype=float)
    disc = ref.model.disc
    cache = _OPERATORS.get(id(disc))
    if cache is None:          # (by id: the discretisation is unhashable; dropped with it)
        cache = _OPERATORS[id(disc)] = {}
        weakref.finalize(disc, _OPERATORS.pop, id(disc), None)
    key = (hashlib.blake2b(s.tobytes(), digest_size=16).digest(), s.size, tuple(ref.fields),
           top)
    d = cache.get(key)
    if d is None:
        d = cache[key] = {(f, o): ref.model.disc.evaluate(s, f, o)
                          for f in ref.fields for o in range(top + 1)}
    return d


def point_motion(ref, s: np.ndarray, eta: float, zeta: float, order: int = 0):
    """Radial, tangential and axial motion of the section point (η, ζ) from the shear
    centre [m] at ``s`` (sparse operators; ``order`` 1: their arc-length derivatives).

    A rigid section moves a point by u + φ ζ radially, v + β_z η − β_r ζ tangentially and
    w − φ η axially (the beam's kinetic-energy kinematics, shear strains included).
    """
    model = ref.model
    R, ya, za = ref.radius, model.ring.section.y_alpha, model.ring.section.z_alpha
    D = field_derivatives(ref, s, order + 1)
    d = {(f, o): D[f, o + order] for f in ref.fields for o in (0, 1)}
    kin = mass_kinematics(1.0 / R, d, R / (R + ya), ya, za)
    return SimpleNamespace(u=(kin["u"] + zeta * kin["phi"]).tocsr(),
                           v=(kin["v"] + eta * kin["beta_z"] - zeta * kin["beta_r"]).tocsr(),
                           w=(kin["w"] - eta * kin["phi"]).tocsr(),
                           phi=kin["phi"].tocsr(), beta_z=kin["beta_z"].tocsr(),
                           beta_r=kin["beta_r"].tocsr())


def load_height_stiffness(ref, s: np.ndarray, w: np.ndarray, f_out: np.ndarray, eta: float,
                          zeta: float, twist: bool = True) -> sp.csr_matrix:
    """A radial load ``f_out`` [N per m of s] (outward positive) at the section point (η, ζ)
    from the shear centre, on the point's second-order radial motion under the section's
    rotation ω = (φ, β_z, β_r): u₂ = −½ η (φ² + β_z²) + ½ ζ β_z β_r, V₂ = −f u₂.

    ``twist=False`` leaves out the φ² part: a load whose line of action stays through the
    shear centre as the section twists (the gas on the inner face, normal to it; the liner
    on a crowned running face, docs/bore.md).
    """
    p = point_motion(ref, s, eta, zeta, 0)
    wf = w * np.asarray(f_out, dtype=float)
    K = _gram(p.beta_z, wf * eta) - _gram(p.beta_z, wf * zeta, p.beta_r)
    if twist:
        K = K + _gram(p.phi, wf * eta)
    return K.tocsr()


def moment_stiffness(ref, s: np.ndarray, w: np.ndarray, m_ip: np.ndarray, m_op: np.ndarray,
                     torque: np.ndarray) -> sp.csr_matrix:
    """K_M of the pre-stress moments at ``s`` (the generalised forces conjugate to κ_ip,
    κ_op and the twist [N·m]): ∫ m · Δκ₂ ds with the second-order curvature change of a
    section turning by ω, Δκ₂ = −½ ω × κ₁ (κ₁ the linear curvature vector; docs/bore.md).

    In (e_r, e_θ, e_z): ω = (β_r, φ, β_z), κ₁ = (κ_op, τ, −κ_ip), m = (M_op, T, −M_ip).
    A rigid motion (κ₁ = 0) costs nothing; under a self-equilibrated moment it is a null
    vector.
    """
    model = ref.model
    R, ya, za = ref.radius, model.ring.section.y_alpha, model.ring.section.z_alpha
    d = field_derivatives(ref, s, 2)
    kin = mass_kinematics(1.0 / R, d, R / (R + ya), ya, za)
    eps = strain_measures(1.0 / R, d, R / (R + ya))
    br, ph, bz = kin["beta_r"].tocsr(), kin["phi"].tocsr(), kin["beta_z"].tocsr()
    kop, tau, kip = (eps[n].tocsr() for n in ("kappa_op", "twist", "kappa_ip"))
    wi, wo, wt = (w * np.asarray(a, dtype=float) for a in (m_ip, m_op, torque))
    # xᵀ K x = −∫ m · (ω × κ₁)
    K = (_gram(ph, wo, kip) + _gram(bz, wo, tau) - _gram(bz, wt, kop) - _gram(br, wt, kip)
         + _gram(br, wi, tau) - _gram(ph, wi, kop))
    return K.tocsr()


def _gram(A: sp.spmatrix, weights: np.ndarray, B: sp.spmatrix | None = None) -> sp.csr_matrix:
    """Aᵀ diag(weights) B, symmetrised (B = A by default)."""
    B = A if B is None else B
    G = A.T @ sp.diags(weights) @ B
    return ((G + G.T) * 0.5).tocsr()


def geometric_stiffness(ref, s: np.ndarray, w: np.ndarray, N: np.ndarray) -> sp.csr_matrix:
    """K_G of the hoop force ``N`` [N] at ``s``: ∫ N ε₂ ds, ε₂ the second-order Green strain
    of the centroid line (η = −y_α, ζ = −z_α from the shear centre)."""
    sec = ref.model.ring.section
    k = 1.0 / ref.radius
    p0 = point_motion(ref, s, -sec.y_alpha, -sec.z_alpha, 0)
    p1 = point_motion(ref, s, -sec.y_alpha, -sec.z_alpha, 1)
    N = np.asarray(N, dtype=float)
    wn = w * N
    # and the stretch k u₂ of the centroid's second-order radial motion under the section's
    # rotation about the shear centre (as a radial load −N/R at the centroid)
    lever = load_height_stiffness(ref, s, w, -N * k, -sec.y_alpha, -sec.z_alpha)
    return (_gram(p1.v + k * p0.u, wn) + _gram(p1.u - k * p0.v, wn) + _gram(p1.w, wn)
            + lever).tocsr()


def central_load_stiffness(ref, s: np.ndarray, w: np.ndarray, F: np.ndarray, eta: float,
                           zeta: float, radius: float) -> sp.csr_matrix:
    """A load of magnitude ``F`` [N per m of s] pointing at the bore's axis from the point
    (η, ζ), at ``radius`` [m] from the axis: V = ∫ F |r_p| ds, whose second order is
    ½ ∫ F v_p² / r_p ds (the axial motion keeps the distance to the axis)."""
    p = point_motion(ref, s, eta, zeta, 0)
    return _gram(p.v, w * np.asarray(F, dtype=float) / radius)


def follower_load_stiffness(ref, s: np.ndarray, w: np.ndarray, P: float, eta: float,
                            zeta: float) -> sp.csr_matrix:
    """An outward pressure ``P`` [N per m of the loaded line] normal to the deformed line of
    the point (η, ζ): V = −P ΔA, ΔA₂ = ½ ∫ [(u² + v²)/R + u v' − v u'] ds (R the reference
    radius, s its arc length; for a split ring the antisymmetric end terms are dropped, the
    symmetric part kept)."""
    R = ref.radius
    p0, p1 = point_motion(ref, s, eta, zeta, 0), point_motion(ref, s, eta, zeta, 1)
    ww = w * float(P)
    area = (_gram(p0.u, ww / R) + _gram(p0.v, ww / R) + _gram(p0.u, ww, p1.v)
            - _gram(p0.v, ww, p1.u))
    return (-area).tocsr()


def axial_support_stiffness(ref, s: np.ndarray, w: np.ndarray, k_axial: float,
                            y_support: float) -> sp.csr_matrix:
    """The groove's flank as a line support of ``k_axial`` [N/m²] (axial force per length of
    the support line per axial displacement) at ``y_support`` [m] radially from the
    centroid: ∫ k (w − η_g φ)² (1 + y_g/R) ds, η_g = y_g − y_α."""
    sec = ref.model.ring.section
    p = point_motion(ref, s, y_support - sec.y_alpha, 0.0, 0)
    return _gram(p.w, w * k_axial * (1.0 + y_support / ref.radius))


def shear_force_stiffness(ref, s: np.ndarray, w: np.ndarray, n_r: np.ndarray,
                          n_z: np.ndarray) -> sp.csr_matrix:
    """K_V of the shear forces ``n_r`` (radial) and ``n_z`` (axial) [N] at ``s``: their
    work through the second-order shear strain γ₂ = −½ φ (β_r, β_z) of a section twisting
    by φ while it turns by (β_r, β_z), xᵀ K_V x = −∫ φ (n_r β_r + n_z β_z) ds."""
    p = point_motion(ref, s, 0.0, 0.0, 0)
    K = _gram(p.phi, w * np.asarray(n_r, dtype=float), p.beta_r) + _gram(
        p.phi, w * np.asarray(n_z, dtype=float), p.beta_z)
    return (-K).tocsr()


def state_stiffness(ref, s: np.ndarray, w: np.ndarray, forces: np.ndarray,
                    rates: np.ndarray, moments: bool = True) -> sp.csr_matrix:
    """The geometric stiffness of a pre-stressed state with generalised forces ``forces``
    (C (e − e*), rows :data:`~ringsuite.beam.strain_operators.STRAINS`) and their arc-length
    derivatives ``rates`` at ``s``: the hoop force's K_G, the moments' K_M (``moments``)
    and the shear forces' K_V (n_r = −M_ip', n_z = −M_op' + T/R)."""
    K = geometric_stiffness(ref, s, w, forces[0])
    if moments:
        K = K + moment_stiffness(ref, s, w, forces[1], forces[2], forces[3])
        # the moment balance m' + K₀ × m + e_θ × n = 0, with m = (M_op, T, −M_ip)
        n_r, n_z = -rates[1], -rates[2] + forces[3] / ref.radius
        K = K + shear_force_stiffness(ref, s, w, n_r, n_z)
    return K.tocsr()
