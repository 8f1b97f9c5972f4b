"""In-bore modes: a closed ring on a uniform radial foundation against the Fourier closed
form of the same beam (its C and m matrices, the ansatz u = U cos nθ, v = V sin nθ)."""

import math

import numpy as np
import pytest
import scipy.linalg as la

from ringsuite.beam.strain_operators import beam_coefficients
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.shape import Section

D, MAT = 89e-3, Material()


def fourier_in_plane(ring, n: int, k: float, poisson: bool = True) -> np.ndarray:
    """ω [rad/s] of the in-plane pair of order n on a radial foundation k per bore length,
    the foundation on the running face's radial motion u + ρ_r: the rectangle's (a × h,
    centred) own Poisson contraction at its face's middle (η, ζ) = (a/2, 0), the Saint-Venant
    field −ν (η ε − ½ (η² − ζ²) κ_ip) less its section mean ½ ν (a² − h²)/12 κ_ip (no
    rotation content by symmetry): ρ_r = −ν a/2 ε + ½ ν (a²/4 − (a² − h²)/12) κ_ip
    (docs/bore.md, "The in-plane family"); ``poisson=False``: the rigid section's u."""
    c = beam_coefficients(ring, "curved", shear=False)
    R = ring.radius
    A = np.array([[1 / R, n / R], [-n * n / R**2, -n / R**2]])      # (ε, κ_ip) per (U, V)
    K = math.pi * R * A.T @ c.C[:2, :2] @ A
    a, h = ring.section_depths()
    nu = ring.material.nu if poisson else 0.0
    face = np.array([1.0, 0.0]) + nu * (-a / 2 * A[0] + 0.5 * (a**2 / 4 - (a**2 - h**2) / 12)
                                        * A[1])
    K += k * math.pi * D / 2 * np.outer(face, face)                  # ½ k ∫ u_face² dℓ
    b = np.array([n / R, 1 / R])                                      # β_z per (U, V)
    m = c.m
    eV = np.array([0.0, 1.0])
    M = math.pi * R * (np.diag([m[0, 0], m[1, 1]]) + m[1, 5] * (np.outer(eV, b)
                                                               + np.outer(b, eV))
                       + m[5, 5] * np.outer(b, b))
    return np.sqrt(la.eigh(K, M, eigvals_only=True))


def test_closed_ring_on_a_uniform_foundation():
    a, h = 3.244e-3, 1.067e-3
    R = D / 2 - a / 2
    ring = Ring.from_section(Section.rectangle(a, h), R, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=96, intervals=96)
    k = 1e7     # N/m²: the in-plane pairs at 2.2-9.6 kHz, among the first 40 modes
    installed = inst.solve(Bore(D, contact_stiffness=k, gas_pressure=1e5))
    assert not installed.light_gaps
    res = in_bore_modes(inst, installed, n_modes=40, prestress=False)   # the liner alone
    f = np.asarray(res.frequencies_hz)
    assert res.rigid_body_modes == 4          # rotation, axial, two tilts
    for n in range(1, 6):
        expected = fourier_in_plane(ring, n, k)[0] / (2 * math.pi)
        near = f[np.argmin(np.abs(f / expected - 1))]
        assert near == pytest.approx(expected, rel=1e-6), n


def test_the_instability_checks_lowest_eigenvalues_need_no_dense_matrix_above_its_limit():
    """An indefinite pencil above UNSTABLE_DENSE_LIMIT DOF (the check ran a dense eigh of
    any size: 16 n² B, ~7 GB at 1000 in-bore elements): the sparse shift-invert about
    −ω_s² finds the negative ω² and the rigid zeros, as the dense solve of the same pencil
    does (closed form: a diagonal K with M = 2 I; distinct values: one Krylov start vector
    spans one vector of a repeated eigenvalue's space)."""
    import scipy.sparse as sp

    from ringsuite.bore.modes import UNSTABLE_DENSE_LIMIT, lowest_eigenvalues

    n = UNSTABLE_DENSE_LIMIT + 500
    d = np.r_[-3.0, -0.5, 0.0, np.linspace(1.0, 50.0, n - 3)]
    K, M = sp.diags(d).tocsr(), sp.diags(np.full(n, 2.0)).tocsr()
    lam = lowest_eigenvalues(K, M, 5, shift=2.0)
    np.testing.assert_allclose(lam, np.sort(d)[:5] / 2.0, atol=1e-10)
    small = slice(0, UNSTABLE_DENSE_LIMIT)
    np.testing.assert_allclose(lowest_eigenvalues(K[small, small], M[small, small], 5, 2.0),
                               np.sort(d[small])[:5] / 2.0, atol=1e-10)


def test_a_lifted_flat_face_holds_the_tilts_without_the_pre_stress():
    """Without the groove and the pre-stress, a liner line or strip off the centroid's
    plane holds the two tilts (a tilt Ω moves a point ζ off the plane radially by
    ζ Ω·e_θ): the designed bevel, resting on an edge, has two free motions (rotation,
    axial), the symmetric paper section on its face's middle four. Before, four were asked
    for on the bevel and the solve refused it ("the largest is at 57.5 Hz")."""
    from ringsuite.section import library_section

    for name, free in (("internal_bevel", 2), ("paper_table3", 4)):
        ring = Ring.from_section(library_section(name), 45.1e-3, 12e-3, radius_is="outer",
                                 material=MAT).with_free_shape("uniform", bore=D)
        inst = Installation(ring, D)
        installed = inst.solve(Bore(D, contact_stiffness=8.42e9), second_order=False)
        res = in_bore_modes(inst, installed, n_modes=4, prestress=False)
        assert res.rigid_body_modes == free, name
        assert np.all(np.asarray(res.frequencies_hz) > 1.0), name
