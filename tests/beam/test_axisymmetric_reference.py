"""The curved beam's uniform modes against axisymmetric 3D elasticity (the first-order terms).

A closed ring vibrating the same way at every θ — the breathing mode (the section moves
radially) and the eversion mode (the section turns about its tangent) — is an exact 2D
problem in the (r, z) half-plane: displacements (u_r, u_z), strains ε_rr, ε_zz,
ε_θθ = u_r/r, γ_rz, volume and mass weighted by r. It is solved here on the section's P2
mesh by a small independent solver (the beam code is not used). The beam's counterpart
is its C and m over uniform u, w, φ: e = (u/R, 0, −φ/R) and nothing else. The metric
(Winkler) terms and the hoop strain of the section's Poisson contraction are the beam's
first-order terms in the section over R; with them its two frequencies agree with the
solid's to O((h/R)²) (the error falls 4× when R doubles), without the Poisson term
(ν = 0 in the beam only) the eversion mode is off at O(h/R) (2×). An earlier version of
the Poisson term, whose contraction field kept its mean rotation, failed this test at
first order (+0.45 % on the 15° keystone at R = 10 √A).
"""

import math

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite import Material
from ringsuite.beam.strain_operators import beam_coefficients
from ringsuite.ring import BeamSection, Ring
from ringsuite.section import library_section, section_properties
from ringsuite.section.geometry import geometric_properties
from ringsuite.section.mesh import graded_mesh, quadratic_mesh, thickness_scale
from ringsuite.section.warping import _DN, _N, _QL, _QW

E, NU, RHO = 180e9, 0.3, 7850.0


def solid_uniform_modes(section, R: float, frac: float = 0.12) -> np.ndarray:
    """The two lowest non-rigid axisymmetric frequencies [Hz] of the closed ring of centroid
    radius R (3D elasticity in (r, z), P2 triangles)."""
    geo = geometric_properties(section)
    pts, tris = graded_mesh(section, frac * thickness_scale(section))
    nodes, el = quadratic_mesh(pts, tris)
    vtx = (nodes - np.asarray(geo.centroid))[el[:, :3]]
    d1, d2 = vtx[:, 1] - vtx[:, 0], vtx[:, 2] - vtx[:, 0]
    two_a = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    gl = np.empty((len(el), 3, 2))
    for i, (j, k) in enumerate(((1, 2), (2, 0), (0, 1))):
        gl[:, i, 0] = (vtx[:, j, 1] - vtx[:, k, 1]) / two_a
        gl[:, i, 1] = (vtx[:, k, 0] - vtx[:, j, 0]) / two_a
    q = np.einsum("qi,eik->qek", _QL, vtx)
    r = R + q[..., 0]
    w = _QW[:, None] * (0.5 * two_a)[None, :] * r / R        # (r/R) dA
    grad = np.matmul(_DN[:, None], gl[None])                # (q, e, 6, 2)
    n6 = np.broadcast_to(_N[:, None, :], grad.shape[:3])
    nq, ne = r.shape
    B = np.zeros((nq, ne, 4, 12))                           # (rr, zz, θθ, rz) from (u_r, u_z)
    B[..., 0, :6] = grad[..., 0]
    B[..., 1, 6:] = grad[..., 1]
    B[..., 2, :6] = n6 / r[..., None]
    B[..., 3, :6] = grad[..., 1]
    B[..., 3, 6:] = grad[..., 0]
    lam, mu = E * NU / ((1 + NU) * (1 - 2 * NU)), E / (2 * (1 + NU))
    D = lam * np.outer([1, 1, 1, 0], [1, 1, 1, 0]) + mu * np.diag([2, 2, 2, 1])
    ke = np.einsum("qe,qeai,ab,qebj->eij", w, B, D, B, optimize=True)
    Nm = np.zeros((nq, ne, 2, 12))
    Nm[..., 0, :6] = n6
    Nm[..., 1, 6:] = n6
    me = RHO * np.einsum("qe,qeai,qeaj->eij", w, Nm, Nm, optimize=True)
    n = len(nodes)
    dofs = np.concatenate([el, el + n], axis=1)
    rows = np.broadcast_to(dofs[:, :, None], ke.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], ke.shape).ravel()
    K = sp.csc_matrix((ke.ravel(), (rows, cols)), shape=(2 * n, 2 * n))
    M = sp.csc_matrix((me.ravel(), (rows, cols)), shape=(2 * n, 2 * n))
    lam2 = np.sort(spla.eigsh(K, k=4, M=M, sigma=-1.0, return_eigenvectors=False))
    return np.sqrt(lam2[lam2 > 1.0][:2]) / (2 * math.pi)   # the axial translation dropped


def beam_uniform_modes(props, R: float, nu: float) -> np.ndarray:
    """The beam's two uniform modes [Hz] from its C and m (uniform u, w, φ)."""
    mat = Material(E=E, G=E / (2 * (1 + NU)), rho=RHO, nu=nu)
    c = beam_coefficients(Ring(BeamSection.from_properties(props), mat, R, 1e-3))
    Bm = np.zeros((3, 3))     # (u, w, φ) → (ε, κ_ip, κ_op)
    Bm[0, 0], Bm[2, 2] = 1 / R, -1 / R
    lam2 = la.eigh(Bm.T @ c.C[:3, :3] @ Bm, c.m[np.ix_([0, 2, 3], [0, 2, 3])],
                   eigvals_only=True)
    return np.sqrt(lam2[lam2 > 1.0]) / (2 * math.pi)     # uniform w is rigid


@pytest.mark.parametrize("name", ["keystone_15", "l_headland"])
def test_uniform_modes_agree_with_axisymmetric_elasticity_to_second_order(name):
    sec = library_section(name)
    props = section_properties(sec)
    size = math.sqrt(props.area)
    err, err_no_poisson = [], []
    for ratio in (10, 20, 40):
        R = ratio * size
        f = solid_uniform_modes(sec, R)
        err.append(beam_uniform_modes(props, R, NU) / f - 1)
        err_no_poisson.append(beam_uniform_modes(props, R, 0.0) / f - 1)
    err, err_no_poisson = np.abs(err), np.abs(err_no_poisson)
    # eversion (mode 0): the Poisson term takes the error from O(h/R) to O((h/R)²)
    fall = err_no_poisson[:-1, 0] / err_no_poisson[1:, 0]
    assert np.all((fall > 1.6) & (fall < 2.5)), err_no_poisson[:, 0]
    assert np.all(err[:, 0] < 0.35 * err_no_poisson[:, 0]), (err[:, 0], err_no_poisson[:, 0])
    assert err[-1, 0] < 2e-4, err[:, 0]
    # breathing (mode 1): second order, the error falls 4x per doubling
    assert np.all(err[:-1, 1] / err[1:, 1] > 3.3), err[:, 1]
    if name == "keystone_15":   # the L's eversion error is near its discretisation floor
        assert np.all(err[:-1, 0] / err[1:, 0] > 3.3), err[:, 0]
