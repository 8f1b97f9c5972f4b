"""Hermite finite elements for the ring beam (cubic or quintic).

Every field (u, v, w, φ) is interpolated with the same Hermite polynomials
of degree ``p = 2 r + 1``: each node carries the field's value and its first
``r`` arc-length derivatives (r = 1: cubic, C¹; r = 2: quintic, C²). That is
the continuity the bending fields u, w need (their curvatures enter the
energy) and more than v, φ need, which costs nothing in accuracy.

Energy and mass integrals are evaluated by Gauss-Legendre quadrature exact
for the polynomial integrands. With uniform elements every element matrix
is the same, so one element matrix is computed and scattered to all
elements at once. For a 4th-order problem the eigenvalue error of degree-p
elements is O(h^(2(p-1))): h⁴ for cubics and h⁸ for quintics.

DOF layout: ``q[(n_f n + f) (r+1) + j]`` is the j-th derivative of field f at
node n, with n_f = 4 fields (u, v, w, φ) or 5 when the model carries the
warping amplitude ψ. The closed ring wraps the last node onto the first.
"""

from __future__ import annotations

from functools import lru_cache
from math import factorial

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.discretisation import Discretisation
from ringsuite.beam.strain_operators import (
    MASS_KINEMATICS,
    STIFFNESS_PARTS,
    STRAINS,
    BeamCoefficients,
    mass_kinematics,
    strain_measures,
)
from ringsuite.errors import RingsuiteError


@lru_cache(maxsize=4)
def hermite_reference(r: int) -> np.ndarray:
    """Monomial coefficients of the Hermite basis on ξ ∈ [0, 1].

    Returns ``H`` of shape (2(r+1), 2r+2): ``H[a*(r+1)+j]`` are the
    coefficients (ascending powers) of the function whose j-th derivative is
    1 at node a (ξ = a) and whose other nodal derivatives vanish.
    """
    p1 = 2 * r + 2
    V = np.zeros((p1, p1))
    for a, x in enumerate((0.0, 1.0)):
        for j in range(r + 1):
            for c in range(j, p1):
                V[a * (r + 1) + j, c] = factorial(c) / factorial(c - j) * x ** (c - j)
    return np.linalg.inv(V).T


def _basis_derivatives(r: int, xi: np.ndarray, h: float, order: int) -> np.ndarray:
    """Shape functions for *physical* nodal DOFs: d^order/ds^order at ξ.

    Returns shape (len(xi), 2(r+1)). The DOF of node a, derivative j is the
    j-th s-derivative, so its shape function is h^j times the reference one.
    """
    H = hermite_reference(r)
    p1 = H.shape[1]
    c = np.arange(p1)
    # d^order/dξ^order of ξ^c
    coef = np.array([factorial(ci) / factorial(ci - order) if ci >= order else 0.0 for ci in c])
    powers = np.clip(c - order, 0, None)
    mono = coef * xi[:, None] ** powers  # (nx, p1)
    ref = mono @ H.T  # (nx, nbasis)
    j = np.tile(np.arange(r + 1), 2)
    return ref * h ** (j - order)


def _element_field_matrix(r: int, xi: np.ndarray, h: float, field: int, order: int,
                          nf: int = 4) -> np.ndarray:
    """(len(xi), element ndof) operator of one field's derivative in one element."""
    nb = r + 1
    out = np.zeros((xi.size, 2 * nf * nb))
    B = _basis_derivatives(r, xi, h, order)
    for a in range(2):
        start = (a * nf + field) * nb
        out[:, start:start + nb] = B[:, a * nb:(a + 1) * nb]
    return out


def _varying_element_matrices(coef: BeamCoefficients, r: int, h_el: np.ndarray,
                              left: np.ndarray, fields: tuple[str, ...], n_gauss: int
                              ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Element mass and stiffness parts (ne, nde, nde) along a free shape: the curvature,
    its derivative and the section matrices at every quadrature point of every element."""
    nf, nb = len(fields), r + 1
    xg, wg = np.polynomial.legendre.leggauss(n_gauss)
    xi = 0.5 * (xg + 1.0)
    ne, nde = h_el.size, 2 * nf * nb
    Me = np.zeros((ne, nde, nde))
    Ke = {name: np.zeros((ne, nde, nde)) for name in STIFFNESS_PARTS}
    masks = {name: np.zeros((8, 8)) for name in STIFFNESS_PARTS}
    for name, ab in STIFFNESS_PARTS.items():
        for a, b in ab:
            masks[name][a, b] = 1.0
    h_unique, h_index = np.unique(np.round(h_el, 15), return_inverse=True)
    for i, h in enumerate(h_unique):
        els = np.flatnonzero(h_index == i)
        pt = coef.profile.at(left[els][:, None] + h * xi[None, :])     # (ne_h, nq)
        d = {(fld, o): _element_field_matrix(r, xi, h, f, o, nf)
             for f, fld in enumerate(fields) for o in (0, 1, 2)}
        col = {k: pt[k][..., None] for k in ("k", "dk", "lam", "dlam")}
        eps = strain_measures(col["k"], d, col["lam"], dk=col["dk"], dlam=col["dlam"])
        kin = mass_kinematics(col["k"], d, col["lam"], coef.y_alpha, coef.z_alpha)
        shape = (els.size, xi.size, nde)
        B = np.stack([np.broadcast_to(eps.get(n, 0.0), shape) for n in STRAINS], axis=2)
        N = np.stack([np.broadcast_to(kin.get(n, 0.0), shape) for n in MASS_KINEMATICS],
                     axis=2)
        wq = 0.5 * wg * h
        Me[els] = np.einsum("q,eqai,eqab,eqbj->eij", wq, N, pt["m"], N, optimize=True)
        for name, mask in masks.items():
            Ke[name][els] = np.einsum("q,eqai,eqab,eqbj->eij", wq, B, pt["C"] * mask, B,
                                      optimize=True)
    return Me, Ke


def hermite_discretisation(coef: BeamCoefficients, elements: int, degree: int = 5,
                           periodic: bool = False,
                           nodes: np.ndarray | None = None) -> Discretisation:
    """Assemble K and M with ``elements`` uniform Hermite elements (or at given nodes).

    Parameters
    ----------
    coef : BeamCoefficients
        Per-unit-length stiffness and inertia.
    elements : int
        Number of elements (at least 2; 3 for the closed ring).
    degree : {3, 5}
        Polynomial degree: cubic (C¹) or quintic (C²).
    periodic : bool
        Closed ring.
    nodes : ndarray, optional
        Increasing node positions from 0 to the length [m] of an open ring (non-uniform
        elements, e.g. a node at the end of a clamped arc); ``elements`` is then ignored.
        Each distinct element length gets its own element matrices.
    """
    if degree not in (3, 5):
        raise RingsuiteError(f"Hermite degree must be 3 or 5, got {degree}")
    ne = int(elements)
    if ne < (3 if periodic else 2):
        raise RingsuiteError(f"Hermite model needs at least {3 if periodic else 2} elements, "
                             f"got {ne}")
    r = (degree - 1) // 2
    nb = r + 1
    if nodes is not None:
        s_nodes = np.asarray(nodes, dtype=float)
        if periodic or s_nodes.ndim != 1 or s_nodes.size < 3 or np.any(np.diff(s_nodes) <= 0) \
                or s_nodes[0] != 0.0 or not np.isclose(s_nodes[-1], coef.length, rtol=1e-12):
            raise RingsuiteError("nodes must increase from 0 to the ring's length (open ring, "
                                 "at least 2 elements)")
        ne = s_nodes.size - 1
        h_el = np.diff(s_nodes)
    else:
        s_nodes = None
        h_el = np.full(ne, coef.length / ne)
    nn = ne if periodic else ne + 1
    if s_nodes is None:
        s_nodes = coef.length / ne * np.arange(nn)
    # one set of element matrices per distinct element length
    h_unique, h_index = np.unique(np.round(h_el, 15), return_inverse=True)
    fields = coef.fields
    nf = len(fields)
    ndof = nf * nb * nn
    xg, wg = np.polynomial.legendre.leggauss(degree + 2)

    def element_matrices(h: float) -> tuple[np.ndarray, np.ndarray]:
        """Mass and Gram tensor of one element of length ``h``."""
        xi, wq = 0.5 * (xg + 1.0), 0.5 * wg * h
        d = {(fld, o): _element_field_matrix(r, xi, h, f, o, nf)
             for f, fld in enumerate(fields) for o in (0, 1, 2)}
        zero = np.zeros((xi.size, 2 * nf * nb))
        eps = strain_measures(coef.curvature, d, coef.lam)
        B = np.stack([eps.get(name, zero) for name in STRAINS], axis=1)  # (nq, 6, nde)
        kin = mass_kinematics(coef.curvature, d, coef.lam, coef.y_alpha, coef.z_alpha)
        N = np.stack([kin.get(name, zero) for name in MASS_KINEMATICS], axis=1)  # (nq, 7, nde)
        Me = np.einsum("q,qai,ab,qbj->ij", wq, N, coef.m, N, optimize=True)
        # one Gram tensor of the strain operators, G[a, b] = Σ_q w_q B_aᵀ B_b, serves every part
        gram = np.einsum("q,qai,qbj->abij", wq, B, B, optimize=True)
        return Me, gram

    local = np.arange(2 * nf * nb)
    node_of_local = local // (nf * nb)
    edofs = ((np.arange(ne)[:, None] + node_of_local[None, :]) % nn) * nf * nb \
        + local % (nf * nb)
    rows = np.repeat(edofs, edofs.shape[1], axis=1).ravel()
    cols = np.tile(edofs, (1, edofs.shape[1])).ravel()

    def scatter(Ae: np.ndarray) -> sp.csr_matrix:
        # exactly symmetric element matrices (ne, nde, nde), hence global matrix
        Ae = 0.5 * (Ae + np.swapaxes(Ae, 1, 2))
        return sp.csr_matrix((Ae.ravel(), (rows, cols)), shape=(ndof, ndof))

    if coef.profile is None:  # element e uses its length's matrices
        mats = [element_matrices(float(h)) for h in h_unique]
        Me_all = np.stack([Me for Me, _ in mats])[h_index]
        Ke_all = {name: np.stack([sum(coef.C[a, b] * gram[a, b] for a, b in ab)
                                  for _, gram in mats])[h_index]
                  for name, ab in STIFFNESS_PARTS.items()}
    else:
        Me_all, Ke_all = _varying_element_matrices(coef, r, h_el, s_nodes[:ne], fields,
                                                   degree + 2)
    K_parts = {name: scatter(Ke) for name, Ke in Ke_all.items()}
    K = sum(K_parts.values()).tocsr()
    M = scatter(Me_all)
    edges = np.append(s_nodes, coef.length) if periodic else s_nodes

    def evaluate(s: np.ndarray, field: str, order: int) -> sp.csr_matrix:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        f = fields.index(field)
        e = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, ne - 1)
        he = h_el[e]
        t = (s - edges[e]) / he
        Bs = _basis_derivatives(r, t, he[:, None], order)  # (ns, 2 nb)
        a = np.repeat(np.arange(2), nb)
        j = np.tile(np.arange(nb), 2)
        cols = (((e[:, None] + a[None, :]) % nn) * nf + f) * nb + j[None, :]
        rows = np.repeat(np.arange(s.size), 2 * nb)
        return sp.csr_matrix((Bs.ravel(), (rows, cols.ravel())), shape=(s.size, ndof))

    def interpolate(given: dict) -> np.ndarray:
        q = np.zeros(ndof)
        for f, name in enumerate(fields):
            if name in given:
                for j in range(nb):
                    q[(nf * np.arange(nn) + f) * nb + j] = given[name](s_nodes, j)
        return q

    return Discretisation(K=K, M=M, K_parts=K_parts, name=f"hermite{degree}", nodes=s_nodes,
                          periodic=periodic, evaluate=evaluate, interpolate=interpolate)
