"""K of a sweep around the axis applied without assembling it: one matrix per arc element.

The ring's mesh is its section mesh swept around the axis, and the ring is invariant
under rotation about the axis, so in the cylindrical (radial, tangential, axial)
components of its nodes an arc element's stiffness depends only on its angular length
(:func:`ringsuite.solid.model.assemble_upper` already forms it once per length). With
Q the nodes' rotations to global components (R(θ_s) at station s) and G_j the gather of
arc element j's p + 1 stations,

    K = Q (Σ_j G_jᵀ S_g(j) G_j) Qᵀ,

S_g the cylindrical stiffness of length group g, of size 3 m (p + 1) (m section nodes).
:class:`SweptStiffness` holds the S_g (their lower triangles: the free ring's arc is
uniform, one S for all arc elements, ≈ K / n_arc of K's memory) and applies K to a
block of vectors by rotating it into cylindrical components, gathering every arc
element's stations as the columns of one matrix per group (one sparse product per
group for all its elements and vectors), scattering back and rotating out: the same
floating-point work as the assembled K's product (the stations two arc elements share
are summed after the products instead of in K's entries). It is the two-level
eigensolver's K (:class:`ringsuite.modal.block.StiffnessOperator`); docs/solid_fea.md
("K without the assembled K") derives and measures it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.modal.block import StiffnessOperator, exact_lower_product, lower_product


def element_matrix(held: list, s_rows: np.ndarray, s_cols: np.ndarray,
                   m: int) -> sp.csc_matrix:
    """The lower triangle (CSC) of one arc element's stiffness in cylindrical components.

    ``held`` is a one-element list holding ``sec_k`` (p + 1, p + 1, 9, nnz_s), the
    element summed over the section cells into the section pattern
    (``model._group_sums``); it is taken out and released once its entries are copied
    into the triangle's (row, column, value) arrays, before they are sorted into CSC, so
    the build holds at most two of the three at a time (docs/solid_fea.md, "The
    two-level solve's peak"). Section pair t joins node
    ``s_rows[t]`` and node ``s_cols[t]`` of the m section nodes. Local DOF k·3m + 3i + a
    is component a of section node i at the element's arc layer k.
    """
    sec_k = held.pop()
    p1, nnz_s = sec_k.shape[0], sec_k.shape[-1]
    n = 3 * m * p1
    it = np.int32 if n < 2**31 else np.int64
    # on a diagonal layer block (k₁ = k₂) only rows 3i + a >= 3j + b are kept
    keep = [(s_rows > s_cols) | ((s_rows == s_cols) & (c // 3 >= c % 3)) for c in range(9)]
    total = p1 * (p1 - 1) // 2 * 9 * nnz_s + p1 * sum(int(k.sum()) for k in keep)
    rows, cols, vals = np.empty(total, it), np.empty(total, it), np.empty(total)
    pos = 0
    for k1 in range(p1):
        for k2 in range(k1 + 1):
            for c in range(9):
                a, b = divmod(c, 3)
                sel = keep[c] if k1 == k2 else slice(None)
                r = k1 * 3 * m + 3 * s_rows[sel] + a
                end = pos + len(r)
                rows[pos:end] = r
                cols[pos:end] = k2 * 3 * m + 3 * s_cols[sel] + b
                vals[pos:end] = sec_k[k1, k2, c][sel]
                pos = end
    del sec_k
    S = sp.coo_matrix((vals, (rows, cols)), shape=(n, n))
    del rows, cols, vals
    S = S.tocsc()  # (the COO arrays go with the old S)
    S.sum_duplicates()
    return S


#: Columns of a block of vectors K is applied to at a time: the product's gathered and
#: scattered copies are a few times the columns' size, so the two-level solve's
#: products of its 3 (b + 2)-column bases do not set its peak (docs/solid_fea.md).
PRODUCT_COLUMNS = 8


class SweptStiffness(StiffnessOperator):
    """The stiffness K of a circular sweep held as one matrix per arc-element length.

    Attributes
    ----------
    groups : tuple of scipy.sparse.csc_matrix
        Lower triangle of each length group's arc element stiffness in cylindrical
        components (:func:`element_matrix`) [N/m].
    members : tuple of ndarray of int
        The arc elements of each group.
    layers : ndarray of int, shape (n_arc, p + 1)
        Station of each arc layer of each arc element.
    angle : ndarray, shape (n_st,)
        Each station's radial direction [rad].
    section_nodes : int
        Nodes of the section, m.
    free_stations : ndarray of int
        The stations whose DOFs the operator acts on (all but the clamped ones), in
        order: DOF 3 m f + 3 i + a is component a of section node i at station
        ``free_stations[f]``.
    """

    def __init__(self, groups, members, layers: np.ndarray, angle: np.ndarray,
                 section_nodes: int, free_stations: np.ndarray):
        self.groups, self.members = tuple(groups), tuple(members)
        self.layers, self.angle = layers, angle
        self.section_nodes, self.free_stations = section_nodes, free_stations
        n = 3 * section_nodes * len(free_stations)
        self.shape = (n, n)
        self._products = [lower_product(S) for S in self.groups]
        self._exact = [exact_lower_product(S, rounded=False) for S in self.groups]

    @classmethod
    def of_mesh(cls, mesh, groups, fixed: np.ndarray | None = None) -> SweptStiffness:
        """The operator of ``mesh`` from its groups [(S_g, arc elements)] and the clamped
        nodes ``fixed`` (whole stations)."""
        n_st, m = len(mesh.theta), len(mesh.section_points)
        fixed = np.zeros((n_st, m), bool) if fixed is None else fixed.reshape(n_st, m)
        if np.any(fixed.any(axis=1) != fixed.all(axis=1)):
            raise RingsuiteError("the swept stiffness clamps whole stations only")
        return cls([g for g, _ in groups], [j for _, j in groups], mesh.element_layers(),
                   mesh.station_angle(), m, np.flatnonzero(~fixed.any(axis=1)))

    @property
    def nbytes(self) -> int:
        """Memory of the held matrices [B]."""
        return sum(S.data.nbytes + S.indices.nbytes + S.indptr.nbytes for S in self.groups)

    @staticmethod
    def _rotate(X: np.ndarray, angle: np.ndarray, sign: float) -> None:
        """In place, X (n, m, 3, k) at stations of angles ``angle`` (n,): global →
        cylindrical components (sign +1) or back (−1)."""
        c = np.cos(angle).astype(X.dtype)[:, None, None]
        s = sign * np.sin(angle).astype(X.dtype)[:, None, None]
        x0 = X[:, :, 0].copy()
        X[:, :, 0] = c * x0 + s * X[:, :, 1]
        X[:, :, 1] = c * X[:, :, 1] - s * x0

    def _apply(self, X: np.ndarray, exact: bool) -> np.ndarray:
        """K X, :data:`PRODUCT_COLUMNS` columns at a time; ``exact``: in long double
        throughout, rounded once."""
        X = np.asarray(X, dtype=float)
        vec = X.ndim == 1
        X = X.reshape(X.shape[0], -1)
        out = np.empty(X.shape)
        for c0 in range(0, X.shape[1], PRODUCT_COLUMNS):
            cols = slice(c0, c0 + PRODUCT_COLUMNS)
            out[:, cols] = self._apply_columns(X[:, cols], exact)
        return out[:, 0] if vec else out

    def _apply_columns(self, X: np.ndarray, exact: bool) -> np.ndarray:
        """K X for a few columns X (n, k): rotate, gather, one product per group,
        scatter, rotate back (its transients are a few times X's size)."""
        k, m = X.shape[1], self.section_nodes
        dt = np.longdouble if exact else float
        p1 = self.layers.shape[1]
        Xc = np.zeros((len(self.angle), m, 3, k), dtype=dt)
        Xc[self.free_stations] = X.reshape(len(self.free_stations), m, 3, k)
        self._rotate(Xc, self.angle, 1.0)
        Y = np.zeros_like(Xc)
        for j, product in zip(self.members, self._exact if exact else self._products, strict=True):
            G = Xc[self.layers[j]].transpose(1, 2, 3, 0, 4).reshape(3 * m * p1, len(j) * k)
            H = product(G).reshape(p1, m, 3, len(j), k)
            del G
            for a in range(p1):  # (an arc layer's stations differ from element to element)
                Y[self.layers[j, a]] += H[a].transpose(2, 0, 1, 3)
            del H
        del Xc
        self._rotate(Y, self.angle, -1.0)
        return Y[self.free_stations].reshape(-1, k)

    def __matmul__(self, X: np.ndarray) -> np.ndarray:
        return self._apply(X, exact=False)

    def exact_product(self, X: np.ndarray) -> np.ndarray:
        return self._apply(X, exact=True)

    def _station_cylindrical(self, station: int) -> sp.csc_matrix:
        """The whole (both triangles) cylindrical diagonal block of a station."""
        n3 = 3 * self.section_nodes
        D = None
        for S, j in zip(self.groups, self.members, strict=True):
            for a in np.nonzero(self.layers[j] == station)[1]:  # its arc layers
                L = S[a * n3:(a + 1) * n3, a * n3:(a + 1) * n3]
                D = L if D is None else D + L
        return (D + sp.tril(D, -1).T).tocsc()

    def diagonal_block(self, start: int, stop: int) -> sp.csc_matrix:
        """One station's block (``start`` at a station's first DOF, ``stop − start`` = 3 m),
        rotated to global components: R D Rᵀ, R = I_m ⊗ R(θ_s)."""
        n3 = 3 * self.section_nodes
        if stop - start != n3 or start % n3:
            raise RingsuiteError(f"the swept stiffness's diagonal blocks are its stations "
                                 f"({n3} DOF), not DOFs {start}..{stop}")
        station = int(self.free_stations[start // n3])
        c, s = np.cos(self.angle[station]), np.sin(self.angle[station])
        R = sp.kron(sp.identity(self.section_nodes),
                    np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), format="csr")
        A = sp.tril(R @ self._station_cylindrical(station) @ R.T).tocsc()
        A.sort_indices()
        return A

    def block_frames(self, block: int):
        """The stations' blocks in cylindrical components: stations met by the same arc
        layers of the same length groups have one block there (the free ring's (4, 6, 4):
        8 classes of 25 stations), T_j = I_m ⊗ R(θ_j), which commutes with the mass's
        station block M_s ⊗ I₃. See :meth:`StiffnessOperator.block_frames`."""
        if block != 3 * self.section_nodes:
            return None
        keys = [tuple(sorted((g, int(a)) for g, j in enumerate(self.members)
                             for a in np.nonzero(self.layers[j] == st)[1]))
                for st in self.free_stations]
        index = {key: c for c, key in enumerate(dict.fromkeys(keys))}
        classes = np.array([index[key] for key in keys])
        first = {c: int(self.free_stations[j]) for j, c in reversed(list(enumerate(classes)))}

        def frame_block(c: int) -> sp.csc_matrix:
            A = sp.tril(self._station_cylindrical(first[c])).tocsc()
            A.sort_indices()
            return A

        def turn(X: np.ndarray, j: int, sign: float) -> np.ndarray:
            Y = X.reshape(1, self.section_nodes, 3, -1).copy()
            self._rotate(Y, self.angle[self.free_stations[j:j + 1]], sign)
            return Y.reshape(X.shape)

        return (classes, frame_block, lambda X, j: turn(X, j, 1.0),
                lambda Y, j: turn(Y, j, -1.0))

    def diagonal(self) -> np.ndarray:
        """diag(K) (n,): each node's 3 x 3 block B in cylindrical components turned to
        global ones, (c² B_rr − 2cs B_rt + s² B_tt, s² B_rr + 2cs B_rt + c² B_tt, B_zz)."""
        out = []
        for station in self.free_stations:
            D = self._station_cylindrical(int(station))
            d = D.diagonal().reshape(-1, 3)
            i = np.arange(0, D.shape[0], 3)
            rt = np.asarray(D[i + 1, i]).ravel()
            c, s = np.cos(self.angle[station]), np.sin(self.angle[station])
            out.append(np.stack([c * c * d[:, 0] - 2 * c * s * rt + s * s * d[:, 1],
                                 s * s * d[:, 0] + 2 * c * s * rt + c * c * d[:, 1],
                                 d[:, 2]], axis=1).ravel())
        return np.concatenate(out)
