"""Stiffness and consistent mass of the 3D solid ring (isotropic linear elasticity).

Weak form, for virtual displacement δu and displacement u::

    δu·K u = ∫ λ (∇·δu)(∇·u) + 2μ ε(δu) : ε(u) dV,    δu·M u = ∫ ρ δu·u dV,

with the Lamé constants λ = Eν/((1+ν)(1−2ν)) and μ = G_iso = E/2(1+ν) taken
from E and ν of :class:`~ringsuite.materials.Material`. For the paper's
material this gives G_iso = 69.23 GPa, not the 69.8 GPa the paper quotes (the
two are not consistent with E = 180 GPa and ν = 0.3); the solid model uses
the isotropic value, the beam models the quoted one. The difference shifts
torsion-dominated frequencies by about √(69.2/69.8) − 1 ≈ −0.4 %.

In index form, with basis gradients g_ai = ∂N_a/∂x_i,

    K_(ai)(bj) = ∫ λ g_ai g_bj + μ g_aj g_bi + μ δ_ij g_ak g_bk dV,

so every element matrix is three contractions of the same batched Gram
tensor ∫ g_ai g_bj, formed for all elements at once with one batched matrix
product per chunk of elements (no Python loop per element). DOF 3·n + i is
displacement component i (global X, Y, Z) of node n.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.solid.elements import solid_element
from ringsuite.solid.mesh import SolidMesh

#: Upper bound of element-matrix entries formed at once (memory control).
_CHUNK_ENTRIES = 6_000_000


def lame(material: Material) -> tuple[float, float]:
    """Lamé constants (λ, μ) [Pa] from E and ν (μ = E/2(1+ν))."""
    E, nu = material.E, material.nu
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def element_geometry(mesh: SolidMesh, elements: np.ndarray):
    """Basis gradients (ne, nq, nen, 3) and quadrature weights x det J (ne, nq).

    Raises
    ------
    RingsuiteError
        If an element is inverted or degenerate (det J ≤ 0).
    """
    ref = solid_element(mesh.element_type)
    X = mesh.nodes[elements]  # (ne, nen, 3)
    J = np.einsum("eai,qad->eqid", X, ref.dN, optimize=True)
    # (y, z, θ) -> (r, Z, θ) is a left-handed map (e_r x e_Z = -e_θ): det J < 0 throughout.
    det = -np.linalg.det(J)
    if np.any(det <= 0):
        raise RingsuiteError("degenerate or inverted solid element (det J >= 0) in the mesh")
    invJ = np.linalg.inv(J)
    grad = np.einsum("qad,eqdi->eqai", ref.dN, invJ, optimize=True)
    return grad, det * ref.weights[None, :], ref


def _block_pattern(elements: np.ndarray, n_nodes: int):
    """Unique node pairs (3x3 blocks) of the mesh and, per element entry (a, b), its block id."""
    ne, nen = elements.shape
    rows = np.broadcast_to(elements[:, :, None], (ne, nen, nen)).ravel()
    cols = np.broadcast_to(elements[:, None, :], (ne, nen, nen)).ravel()
    key, inv = np.unique(rows * np.int64(n_nodes) + cols, return_inverse=True)
    return key // n_nodes, key % n_nodes, inv.reshape(ne, nen * nen)


def assemble(
    mesh: SolidMesh, material: Material | None = None
) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Assemble the global stiffness K [N/m] and consistent mass M [kg].

    Element matrices are formed for all elements at once (in chunks that
    bound memory) and summed into 3x3 node blocks with ``np.bincount``
    over a block pattern computed once; the result is built as a block
    (BSR) matrix and converted to CSR.

    Parameters
    ----------
    mesh : SolidMesh
        Swept quadratic mesh (:func:`ringsuite.solid.mesh.sweep_mesh`).
    material : Material, optional
        Isotropic material (E, ν, ρ used); default the paper's Table 3.

    Returns
    -------
    K, M : scipy.sparse.csr_matrix (3 n_nodes, 3 n_nodes)
        Symmetric; K is singular with the six rigid-body motions in its null space.
        DOF 3·n + i is global displacement component i of node n.
    """
    material = material or Material()
    lam, mu = lame(material)
    nn = mesh.n_nodes
    ne, nen = mesh.elements.shape
    brow, bcol, block_of = _block_pattern(mesh.elements, nn)
    nb = len(brow)
    kb = np.zeros(9 * nb)
    mb = np.zeros(nb)
    chunk = max(1, _CHUNK_ENTRIES // (9 * nen * nen))
    for start in range(0, ne, chunk):
        el = mesh.elements[start : start + chunk]
        grad, wdet, ref = element_geometry(mesh, el)
        nc, nq = wdet.shape
        g = grad.reshape(nc, nq, 3 * nen)  # column a*3 + i
        gram = np.matmul((g * wdet[:, :, None]).transpose(0, 2, 1), g)  # ∫ g_ai g_bj
        gram = gram.reshape(nc, nen, 3, nen, 3).transpose(0, 1, 3, 2, 4)  # (e, a, b, i, j)
        lap = np.trace(gram, axis1=3, axis2=4)
        ke = np.multiply(gram, lam)
        ke += mu * gram.swapaxes(3, 4)
        for i in range(3):
            ke[..., i, i] += mu * lap
        ms = material.rho * np.einsum("eq,qa,qb->eab", wdet, ref.N, ref.N, optimize=True)
        ids = block_of[start : start + nc].ravel()
        ids9 = (9 * ids[:, None] + np.arange(9)[None, :]).ravel()
        kb += np.bincount(ids9, weights=ke.ravel(), minlength=9 * nb)
        mb += np.bincount(ids, weights=ms.ravel(), minlength=nb)
    # blocks sorted by (row, col): BSR arrays directly
    indptr = np.searchsorted(brow, np.arange(nn + 1))
    K = sp.bsr_matrix((kb.reshape(nb, 3, 3), bcol, indptr), shape=(3 * nn, 3 * nn))
    ms_node = sp.csr_matrix((mb, bcol, indptr), shape=(nn, nn))
    M = sp.kron(ms_node, sp.identity(3, format="csr"), format="csr")
    return K.tocsr(), M
