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

import math

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.solid.elements import swept_element
from ringsuite.solid.mesh import SolidMesh
from ringsuite.solid.swept_stiffness import SweptStiffness, element_matrix

#: Upper bound of element-matrix entries formed at once (memory control).
_CHUNK_ENTRIES = 6_000_000


def lame(material: Material) -> tuple[float, float]:
    """Lamé constants (λ, μ) [Pa] from E and ν (μ = E/2(1+ν))."""
    E, nu = material.E, material.nu
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def _det_inv3(J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """det and inverse of stacked 3x3 matrices by cofactors: elementwise IEEE operations,
    the same bits on every CPU (LAPACK's LU takes the CPU's BLAS kernels)."""
    a, b, c = J[..., 0, 0], J[..., 0, 1], J[..., 0, 2]
    d, e, f = J[..., 1, 0], J[..., 1, 1], J[..., 1, 2]
    g, h, i = J[..., 2, 0], J[..., 2, 1], J[..., 2, 2]
    cof = np.stack([np.stack([e * i - f * h, c * h - b * i, b * f - c * e], axis=-1),
                    np.stack([f * g - d * i, a * i - c * g, c * d - a * f], axis=-1),
                    np.stack([d * h - e * g, b * g - a * h, a * e - b * d], axis=-1)], axis=-2)
    det = a * cof[..., 0, 0] + b * cof[..., 1, 0] + c * cof[..., 2, 0]
    return det, cof / det[..., None, None]


def _cos_sin(theta) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of ``theta`` by the C library, once per distinct angle (the stations'),
    numpy's dispatched SIMD loops give other last bits on another CPU."""
    t = np.asarray(theta, dtype=float)
    u, inv = np.unique(t, return_inverse=True)
    c = np.array([math.cos(x) for x in u])
    s = np.array([math.sin(x) for x in u])
    return c[inv].reshape(t.shape), s[inv].reshape(t.shape)


def element_geometry(mesh: SolidMesh, elements: np.ndarray):
    """Basis gradients (ne, nq, nen, 3) and quadrature weights x det J (ne, nq).

    Raises
    ------
    RingsuiteError
        If an element is inverted or degenerate (det J ≤ 0).
    """
    ref = swept_element(mesh.section_cell_type, mesh.arc_order)
    X = mesh.nodes[elements]  # (ne, nen, 3)
    J = np.einsum("eai,qad->eqid", X, ref.dN, optimize=False)   # (numpy's loops, no BLAS)
    # (y, z, θ) -> (r, Z, θ) is a left-handed map (e_r x e_Z = -e_θ): det J < 0 throughout.
    det, invJ = _det_inv3(J)
    det = -det
    if np.any(det <= 0):
        raise RingsuiteError("degenerate or inverted solid element (det J >= 0) in the mesh")
    grad = np.einsum("qad,eqdi->eqai", ref.dN, invJ, optimize=False)
    return grad, det * ref.weights[None, :], ref


def _block_pattern(elements: np.ndarray, n_nodes: int):
    """Unique node pairs (3x3 blocks) of the mesh and, per element entry (a, b), its block id."""
    ne, nen = elements.shape
    rows = np.broadcast_to(elements[:, :, None], (ne, nen, nen)).ravel()
    cols = np.broadcast_to(elements[:, None, :], (ne, nen, nen)).ravel()
    key, inv = np.unique(rows * np.int64(n_nodes) + cols, return_inverse=True)
    return key // n_nodes, key % n_nodes, inv.reshape(ne, nen * nen)


def _element_matrices(mesh: SolidMesh, elements: np.ndarray, lam: float, mu: float, rho: float):
    """Stiffness (e, a, b, i, j) in global components and scalar mass (e, a, b) of elements."""
    ne, nen = elements.shape
    ke_all = np.empty((ne, nen, nen, 3, 3))
    me_all = np.empty((ne, nen, nen))
    chunk = max(1, _CHUNK_ENTRIES // (9 * nen * nen))
    for start in range(0, ne, chunk):
        el = elements[start : start + chunk]
        grad, wdet, ref = element_geometry(mesh, el)
        nc, nq = wdet.shape
        g = grad.reshape(nc, nq, 3 * nen)  # column a*3 + i
        gram = np.einsum("eqA,eqB->eAB", g * wdet[:, :, None], g, optimize=False)  # ∫ g g
        gram = gram.reshape(nc, nen, 3, nen, 3).transpose(0, 1, 3, 2, 4)  # (e, a, b, i, j)
        lap = np.trace(gram, axis1=3, axis2=4)
        ke = np.multiply(gram, lam)
        ke += mu * gram.swapaxes(3, 4)
        for i in range(3):
            ke[..., i, i] += mu * lap
        ke_all[start : start + nc] = ke
        me_all[start : start + nc] = rho * np.einsum("eq,qa,qb->eab", wdet, ref.N, ref.N,
                                                     optimize=False)
    return ke_all, me_all


def _rotations(theta: np.ndarray) -> np.ndarray:
    """R(θ) (n, 3, 3) taking (radial, tangential, axial) components to global (X, Y, Z)."""
    c, s = _cos_sin(theta)
    r = np.zeros((len(theta), 3, 3))
    r[:, 0, 0], r[:, 0, 1], r[:, 1, 0], r[:, 1, 1], r[:, 2, 2] = c, -s, s, c, 1.0
    return r


def _rotate_blocks(b: np.ndarray, theta_a: np.ndarray, theta_b: np.ndarray) -> np.ndarray:
    """R(θ_a) B R(θ_b)ᵀ for stacks of 3x3 blocks B (n, 3, 3), rotations about the axis.

    Written out component by component: numpy's stacked 3x3 matmul is ~20x slower.
    """
    (ca, sa), (cb, sb) = _cos_sin(theta_a[:, None]), _cos_sin(theta_b[:, None])
    r0, r1 = b[:, 0, :], b[:, 1, :]
    left = np.stack([ca * r0 - sa * r1, sa * r0 + ca * r1, b[:, 2, :]], axis=1)
    c0, c1 = left[:, :, 0], left[:, :, 1]
    return np.stack([cb * c0 - sb * c1, sb * c0 + cb * c1, left[:, :, 2]], axis=2)


def _rotate_components(kb: np.ndarray, theta_a: np.ndarray, theta_b: np.ndarray) -> None:
    """In place, the (9, n) components b_ij (row 3i + j) of 3x3 blocks -> R(θ_a) B R(θ_b)ᵀ.

    The same rotation as :func:`_rotate_blocks`, one component row at a time (peak
    memory a few n-vectors instead of several copies of the blocks).
    """
    (ca, sa), (cb, sb) = _cos_sin(theta_a), _cos_sin(theta_b)
    for j in range(3):  # rows 0 and 1 mix: B <- R(θ_a) B
        b0, b1 = kb[j].copy(), kb[3 + j]
        kb[j] = ca * b0 - sa * b1
        kb[3 + j] = sa * b0 + ca * b1
    for i in range(3):  # columns 0 and 1 mix: B <- B R(θ_b)ᵀ
        c0, c1 = kb[3 * i].copy(), kb[3 * i + 1]
        kb[3 * i] = cb * c0 - sb * c1
        kb[3 * i + 1] = sb * c0 + cb * c1


def _arc_groups(mesh: SolidMesh) -> np.ndarray:
    """Group id of each arc element: arc elements of equal angular length share one on a
    circle; along a free shape (its curvature varies) each arc element is its own."""
    if not mesh.circular:
        return np.arange(mesh.n_arc)
    d = np.diff(mesh.element_edges())
    key = np.round(d / d.max() * 1e9).astype(np.int64)
    _, first, group = np.unique(key, return_index=True, return_inverse=True)
    return first[group.ravel()]  # the representative arc element of each arc element


def _pairs(conn: np.ndarray, n: int):
    """Node-pair pattern of cells ``conn`` (k, a) over n nodes, sorted by (row, col).

    Returns the rows and columns of the pairs, the CSR row pointer (n + 1,), and the
    pair id of every local pair (cell, a·a_count + b), shape (k, a²).
    """
    k, a = conn.shape
    key = conn[:, :, None].astype(np.int64) * n + conn[:, None, :]
    uniq, inv = np.unique(key.ravel(), return_inverse=True)
    rows, cols = uniq // n, uniq % n
    return rows, cols, np.searchsorted(rows, np.arange(n + 1)), inv.reshape(k, a * a)


def _scatter_upper(k_data: np.ndarray, k_ind: np.ndarray, base: np.ndarray, c: np.ndarray,
                   blk: np.ndarray, col3: np.ndarray, off_diagonal: np.ndarray) -> None:
    """Add the 3x3 blocks ``blk`` (9, n) (component 3i + j in row 3i + j) into K's upper
    triangle in CSR (:func:`assemble_upper`) and write their columns.

    ``base`` (n,) is each block's first entry in its node row's DOF row 3a (the row's
    start plus 3 e, e the block's place in the row), ``c`` (n,) the row's block count,
    ``col3`` (n,) the column 3b of the block's node, ``off_diagonal`` (n,) False for the
    diagonal node block, of which only the entries j >= i are stored: DOF row 3a + i
    holds 3c − i entries, so it starts 3ic − i(i − 1)/2 entries after row 3a, and entry
    (i, j) of block e lies 3e + j − i after the row's start.
    """
    for i in range(3):
        row = base + (3 * i * c - i * (i - 1) // 2 - i)  # entry (i, j) at row + j
        for jj in range(3):
            if jj < i:  # the diagonal block keeps j >= i only
                pos, val, col = (row[off_diagonal] + jj, blk[3 * i + jj][off_diagonal],
                                 col3[off_diagonal])
            else:
                pos, val, col = row + jj, blk[3 * i + jj], col3
            k_data[pos] += val
            k_ind[pos] = col + jj


def _group_sums(mesh: SolidMesh, rep: int, lam: float, mu: float, rho: float,
                s_of: np.ndarray, nnz_s: int, cell_chunk: int | None = None):
    """Arc element ``rep``'s stiffness in cylindrical components (p + 1, p + 1, 9, nnz_s)
    and scalar mass (p + 1, p + 1, nnz_s), summed over the section cells into the section
    pattern: entry [k₁, k₂, 3i + j, t] couples component i of section pair t's first
    node at arc layer k₁ with component j of its second node at layer k₂.

    ``cell_chunk`` section cells are formed at a time (None: all at once, the assembly's
    summation order); fewer bound the transient element matrices.
    """
    nc, nsec = mesh.section_cells.shape
    nen = mesh.elements.shape[1]
    p1 = mesh.arc_order + 1
    th = mesh.station_angle()
    sec_k = np.zeros((p1, p1, 9, nnz_s))
    sec_m = np.zeros((p1, p1, nnz_s))
    step = nc if cell_chunk is None else max(1, int(cell_chunk))
    for c0 in range(0, nc, step):
        cells = np.arange(c0, min(c0 + step, nc))
        el = mesh.elements[rep * nc + cells]
        ke, me = _element_matrices(mesh, el, lam, mu, rho)
        rot = _rotations(th[mesh.station[el]].ravel()).reshape(len(cells), nen, 3, 3)
        ke = np.einsum("eaji,eabjk,ebkl->eabil", rot, ke, rot, optimize=False)  # cylindrical
        del rot
        # sum over the cells into the section pattern, per arc-layer pair and component
        ke = ke.reshape(len(cells), p1, nsec, p1, nsec, 9).transpose(1, 3, 5, 0, 2, 4)
        ids = s_of[cells].ravel()
        for k1 in range(p1):
            for k2 in range(p1):
                for c in range(9):
                    sec_k[k1, k2, c] += np.bincount(ids, weights=ke[k1, k2, c].ravel(),
                                                    minlength=nnz_s)
        del ke
        me = me.reshape(len(cells), p1, nsec, p1, nsec).transpose(1, 3, 0, 2, 4)
        for k1 in range(p1):
            for k2 in range(p1):
                sec_m[k1, k2] += np.bincount(ids, weights=me[k1, k2].ravel(), minlength=nnz_s)
        del me
    return sec_k, sec_m


def assemble_upper(mesh: SolidMesh, material: Material | None = None):
    """K's upper triangle [N/m] and the scalar node mass M_s [kg], what the eigensolver reads.

    The ring is invariant under rotation about its axis, so an element's matrices in
    the cylindrical (radial, tangential, axial) components of its nodes depend only on
    its section cell and its arc length, not on where it sits on the ring. They are
    formed once per section cell and distinct arc-element length (one arc element of
    the uniform part, one per graded element at a clamp). Along a free shape the
    components are those of each station's frame (radial along its normal) and every
    arc element is formed (its curvature is its own).

    The mesh is a sweep (node ``j m + i`` is section node i at station j), so its
    node-block pattern is the Kronecker product of the arc pattern (stations sharing
    an arc element) and the section pattern (section nodes sharing a cell). The
    element matrices are first summed over the section cells into the section pattern,
    per pair of arc layers (k₁, k₂) of an arc element; each arc element then adds those
    sums, turned to global components K_ab = R(θ_a) K^cyl_ab R(θ_b)ᵀ (one rotation per
    station pair), straight into the CSR arrays at the positions the Kronecker pattern
    gives. No array of the size (elements x element-matrix entries) is formed.

    Only K's upper triangle is written (node blocks (a, b ≥ a), and of a diagonal node
    block the entries j ≥ i): half of K's memory, and its CSR arrays are the lower
    triangle in CSC that CHOLMOD factorises, so the eigensolver reads them without a
    copy (``solve_eigenproblem(..., k_triangle="upper")``). The consistent mass couples
    equal components only (M = M_s ⊗ I₃), so M is returned as the scalar node mass,
    both triangles (a third of M's entries; :class:`ringsuite.modal.storage.KroneckerMass`).
    Node row (station s₁, section node i) of the upper triangle holds the section pairs
    (i, i' ≥ i) of station pair (s₁, s₁), then all section pairs of i for each station
    s₂ > s₁; its DOF row 3a + i holds the diagonal block's entries j ≥ i, then three
    per further block.

    Parameters
    ----------
    mesh : SolidMesh
        Swept mesh (:func:`ringsuite.solid.mesh.sweep_mesh`).
    material : Material, optional
        Isotropic material (E, ν, ρ used); default the paper's Table 3.

    Returns
    -------
    K_upper : scipy.sparse.csr_matrix (3 n_nodes, 3 n_nodes)
        Upper triangle (diagonal included) of the symmetric stiffness; K is singular
        with the six rigid-body motions in its null space. DOF 3·n + i is global
        displacement component i of node n.
    M_node : scipy.sparse.csr_matrix (n_nodes, n_nodes)
        Scalar consistent mass ∫ ρ N_a N_b dV [kg], symmetric.
    """
    return _assemble(mesh, material or Material(), swept=False)


#: Section cells whose element matrices the swept stiffness forms at a time (bounds the
#: transient: 33 cells of the L's (4, 6, 4) mesh are 73 MB at once).
SWEPT_CELL_CHUNK = 8


def swept_stiffness_and_mass(mesh: SolidMesh, material: Material | None = None,
                             fixed: np.ndarray | None = None):
    """K as a :class:`~ringsuite.solid.swept_stiffness.SweptStiffness` (one matrix per
    distinct arc element, no assembled K) and the scalar node mass M_s [kg], of a sweep
    around the axis (``mesh.circular``).

    ``fixed`` (n_nodes,) bool marks clamped nodes, whole stations; the operator acts on
    the remaining DOFs. M_s is :func:`assemble_upper`'s, on every node.
    """
    if not mesh.circular:
        raise RingsuiteError("the swept stiffness needs a sweep around the axis (a free "
                             "shape's arc elements are all different)")
    groups, M = _assemble(mesh, material or Material(), swept=True)
    return SweptStiffness.of_mesh(mesh, groups, fixed), M


def _assemble(mesh: SolidMesh, material: Material, swept: bool):
    """:func:`assemble_upper` (``swept`` False: (K's upper triangle, M_s)) or, ``swept``,
    (the arc groups' cylindrical matrices with their arc elements, M_s)."""
    lam, mu = lame(material)
    nn = mesh.n_nodes
    cells = mesh.section_cells
    m = len(mesh.section_points)
    n_st = len(mesh.theta)
    p1 = mesh.arc_order + 1
    layers = mesh.element_layers()  # (n_arc, p + 1) stations
    s_rows, s_cols, s_ptr, s_of = _pairs(cells, m)
    a_rows, a_cols, a_ptr, a_of = _pairs(layers, n_st)
    nnz_s = len(s_rows)
    s_len, a_len = np.diff(s_ptr), np.diff(a_ptr)
    s_off = np.arange(nnz_s) - s_ptr[s_rows]
    a_off = np.arange(len(a_rows)) - a_ptr[a_rows]
    s_rlen = s_len[s_rows]  # section row length of each section pair
    # the scalar mass, both triangles: node row (s1, i) has a_len[s1] s_len[i] blocks
    c_node = (a_len[:, None] * s_len[None, :]).ravel()
    node_ptr = np.concatenate([[0], np.cumsum(c_node)])
    nb = int(node_ptr[-1])
    m_idx = np.int32 if nb < 2**31 else np.int64
    m_data = np.zeros(nb)
    m_ind = np.empty(nb, dtype=m_idx)
    # K's upper triangle: offsets of the diagonal pairs, blocks per node row
    s_dg = s_off[s_rows == s_cols][np.argsort(s_rows[s_rows == s_cols])]  # (m,)
    a_dg = a_off[a_rows == a_cols][np.argsort(a_rows[a_rows == a_cols])]  # (n_st,)
    s_up_len = s_len - s_dg  # section pairs (i, i' >= i) of row i
    c_up = ((a_len - a_dg - 1)[:, None] * s_len[None, :] + s_up_len[None, :]).ravel()
    dof_len = np.stack([3 * c_up, 3 * c_up - 1, 3 * c_up - 2], axis=1).ravel()
    row_ptr = np.concatenate([[0], np.cumsum(dof_len)])
    n_k = 0 if swept else int(row_ptr[-1])
    idx = np.int32 if n_k < 2**31 else np.int64
    k_data = np.zeros(n_k)
    k_ind = np.empty(n_k, dtype=idx)
    groups = []
    up = s_cols >= s_rows  # section pairs of a diagonal station pair that are kept
    e_same = s_off[up] - s_dg[s_rows[up]]  # their block in the node row (0: diagonal)
    e_next = s_up_len[s_rows] + s_off  # block of a pair of the next station, + q s_rlen
    rep_arc = _arc_groups(mesh)  # (n_arc,) representative arc element of each
    th = mesh.station_angle()
    for rep in np.unique(rep_arc):
        held = list(_group_sums(mesh, rep, lam, mu, material.rho, s_of, nnz_s,
                                SWEPT_CELL_CHUNK if swept else None))
        sec_m = held.pop()
        sec_k = None if swept else held[0]  # (swept: held has sec_k's one reference)
        for j in np.flatnonzero(rep_arc == rep):
            for k1 in range(p1):
                for k2 in range(p1):
                    t = a_of[j, k1 * p1 + k2]
                    st1, st2 = a_rows[t], a_cols[t]
                    mpos = node_ptr[st1 * m + s_rows] + a_off[t] * s_rlen + s_off
                    m_data[mpos] += sec_m[k1, k2]
                    m_ind[mpos] = st2 * m + s_cols
                    if st2 < st1 or swept:
                        continue
                    if st2 == st1:
                        sel, e = up, e_same
                    else:
                        sel, e = slice(None), e_next + (a_off[t] - a_dg[st1] - 1) * s_rlen
                    r = st1 * m + s_rows[sel]  # node rows of the section pairs
                    col3 = 3 * (st2 * m + s_cols[sel])
                    blk = sec_k[k1, k2][:, sel].copy()  # (a view for sel = all)
                    _rotate_components(blk, th[st1], th[st2])
                    _scatter_upper(k_data, k_ind, row_ptr[3 * r] + 3 * e, c_up[r], blk, col3,
                                   e > 0)
        if swept:  # (the mass is scattered first: element_matrix releases sec_k)
            groups.append((element_matrix(held, s_rows, s_cols, m),
                           np.flatnonzero(rep_arc == rep)))
        del sec_k, sec_m, held
    M = sp.csr_matrix((m_data, m_ind, node_ptr.astype(m_idx)), shape=(nn, nn))
    if swept:
        return groups, M
    K = sp.csr_matrix((k_data, k_ind, row_ptr.astype(idx)), shape=(3 * nn, 3 * nn))
    return K, M


def assemble(
    mesh: SolidMesh, material: Material | None = None
) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The whole stiffness K [N/m] and consistent mass M [kg] (tests, exports, small meshes).

    :func:`assemble_upper`'s triangle mirrored (K = U + strict(U)ᵀ) and its node mass
    expanded (M = M_s ⊗ I₃). The modal solve of :func:`ringsuite.solid.modes.solid_modes`
    takes the upper triangle and node mass themselves (half K's memory, a third of M's).

    Returns
    -------
    K, M : scipy.sparse.csr_matrix (3 n_nodes, 3 n_nodes)
        Symmetric; K is singular with the six rigid-body motions in its null space.
        DOF 3·n + i is global displacement component i of node n.
    """
    U, Ms = assemble_upper(mesh, material)
    K = (U + sp.triu(U, 1).T).tocsr()
    K.sort_indices()
    return K, sp.kron(Ms, sp.identity(3), format="csr")


def _to_csr(kb, mb, brow, bcol, nn):
    """K from its 3x3 node blocks and M = M_s ⊗ I₃ from the scalar mass, both CSR.

    ``kb`` (9, nb) holds block component 3i + j of every node block (a, b), ``mb`` (nb,)
    the scalar mass; the blocks are sorted by (row, col). Both matrices' CSR arrays
    are written directly: node row a has ``c_a`` blocks starting at block ``s_a``, so
    DOF row 3a + i starts at entry 9 s_a + 3 i c_a of K (3 s_a + i c_a of M), and block
    e of the row puts component (i, j) at 3 (e − s_a) + j after it (M: e − s_a), in
    column 3 b + j (M: 3 b + i). The same arrays as ``bsr_matrix(...).tocsr()`` and
    ``kron(M_s, I₃)`` (tested), without their intermediate copies.
    """
    nb = len(brow)
    indptr = np.searchsorted(brow, np.arange(nn + 1))
    counts = np.diff(indptr)
    idx = np.int32 if 9 * nb < 2**31 else np.int64
    e = np.arange(nb)
    start, c, col3 = indptr[brow], counts[brow], 3 * bcol
    k_data = np.empty(9 * nb)
    k_ind = np.empty(9 * nb, dtype=idx)
    m_data = np.empty(3 * nb)
    m_ind = np.empty(3 * nb, dtype=idx)
    for i in range(3):
        m_pos = 3 * start + i * c + (e - start)
        m_data[m_pos] = mb
        m_ind[m_pos] = col3 + i
        for j in range(3):
            pos = 9 * start + 3 * i * c + 3 * (e - start) + j
            k_data[pos] = kb[3 * i + j]
            k_ind[pos] = col3 + j
    del e, start, c, col3, pos, m_pos
    row_ptr = np.concatenate([[0], np.cumsum(np.repeat(counts, 3))])
    K = sp.csr_matrix((k_data, k_ind, (3 * row_ptr).astype(idx)), shape=(3 * nn, 3 * nn))
    M = sp.csr_matrix((m_data, m_ind, row_ptr.astype(idx)), shape=(3 * nn, 3 * nn))
    return K, M


def assemble_elementwise(
    mesh: SolidMesh, material: Material | None = None
) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """K and M with every element's matrices formed directly in global components.

    Same result as :func:`assemble` (which forms one element per section cell and arc
    length and rotates), at n_arc times the cost; kept as its reference.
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
        ke, ms = _element_matrices(mesh, el, lam, mu, material.rho)
        ids = block_of[start : start + len(el)].ravel()
        ids9 = (9 * ids[:, None] + np.arange(9)[None, :]).ravel()
        kb += np.bincount(ids9, weights=ke.ravel(), minlength=9 * nb)
        mb += np.bincount(ids, weights=ms.ravel(), minlength=nb)
    kb = np.ascontiguousarray(kb.reshape(nb, 9).T)
    return _to_csr(kb, mb, brow, bcol, nn)
