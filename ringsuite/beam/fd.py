"""Energy-consistent central finite differences (the paper's method, second order).

Grid: ``N`` points ``s_i = i h`` on [0, L] (``h = L/(N-1)``); for the closed
ring ``N`` points on [0, L) with ``h = L/N`` and wrap-around stencils.
DOFs: ``q[4 i + f]`` for field ``f`` in (u, v, w, φ).

Instead of discretising the Euler-Lagrange equations (which needs ghost
points for the free-end conditions M = V = 0), the *energy* is discretised
and differentiated, so K is symmetric by construction and the free-end
conditions are natural:

* curvatures κ_ip, κ_op live at the grid points: second derivatives by the
  central stencil (1, −2, 1)/h², first derivatives by (−1, 0, 1)/2h; at the
  two end points the one-sided second-order stencils (2, −5, 4, −1)/h² and
  (−3, 4, −1)/2h; weights of the trapezoidal rule;
* extension ε and twist rate τ live at the mid-points: (q_{i+1} − q_i)/h and
  (q_i + q_{i+1})/2; weights h (mid-point rule);
* mass lumped at the grid points with trapezoidal weights.

A clamped start (u'(0) = w'(0) = 0) uses the mirror ghost u₋₁ = u₁ in the
end curvature, ``κ₀ = 2 (u₁ − u₀)/h²``: the clamp's slopes are then built
into the stencil and only u, v, w, φ are constrained. (The one-sided end
stencil with the slope imposed as a constraint converges only as h; this was
measured, see ``tests/beam/test_model.py::test_observed_convergence_order``.)

All stencils are second-order accurate, so frequencies converge as h².
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.discretisation import Discretisation
from ringsuite.beam.strain_operators import (
    FIELDS,
    STIFFNESS_PARTS,
    BeamCoefficients,
    strain_measures,
)
from ringsuite.errors import RingsuiteError

MIN_NODES = 5


def _stencil_matrix(n: int, h: float, periodic: bool, clamped_start: bool = False
                    ) -> dict[str, sp.csr_matrix]:
    """Sparse derivative operators on the grid (node and mid-point)."""
    i = np.arange(n)
    if periodic:
        ip, im = (i + 1) % n, (i - 1) % n
        d1 = sp.csr_matrix((np.r_[np.full(n, -0.5), np.full(n, 0.5)] / h,
                            (np.r_[i, i], np.r_[im, ip])), shape=(n, n))
        d2 = sp.csr_matrix((np.r_[np.ones(n), -2 * np.ones(n), np.ones(n)] / h**2,
                            (np.r_[i, i, i], np.r_[im, i, ip])), shape=(n, n))
        m0 = sp.csr_matrix((np.full(2 * n, 0.5), (np.r_[i, i], np.r_[i, ip])), shape=(n, n))
        m1 = sp.csr_matrix((np.r_[-np.ones(n), np.ones(n)] / h, (np.r_[i, i], np.r_[i, ip])),
                           shape=(n, n))
        w_node = np.full(n, h)
        w_mid = np.full(n, h)
    else:
        inner = i[1:-1]
        rows1 = [inner, inner, [0, 0, 0], [n - 1] * 3]
        cols1 = [inner - 1, inner + 1, [0, 1, 2], [n - 1, n - 2, n - 3]]
        vals1 = [np.full(n - 2, -0.5), np.full(n - 2, 0.5), [-1.5, 2.0, -0.5], [1.5, -2.0, 0.5]]
        d1 = sp.csr_matrix((np.concatenate(vals1) / h,
                            (np.concatenate(rows1), np.concatenate(cols1))), shape=(n, n))
        start = [-2.0, 2.0, 0.0, 0.0] if clamped_start else [2.0, -5.0, 4.0, -1.0]
        rows2 = [inner, inner, inner, [0] * 4, [n - 1] * 4]
        cols2 = [inner - 1, inner, inner + 1, [0, 1, 2, 3], [n - 1, n - 2, n - 3, n - 4]]
        vals2 = [np.ones(n - 2), -2 * np.ones(n - 2), np.ones(n - 2), start,
                 [2.0, -5.0, 4.0, -1.0]]
        d2 = sp.csr_matrix((np.concatenate(vals2) / h**2,
                            (np.concatenate(rows2), np.concatenate(cols2))), shape=(n, n))
        j = i[:-1]
        m0 = sp.csr_matrix((np.full(2 * (n - 1), 0.5), (np.r_[j, j], np.r_[j, j + 1])),
                           shape=(n - 1, n))
        m1 = sp.csr_matrix((np.r_[-np.ones(n - 1), np.ones(n - 1)] / h,
                            (np.r_[j, j], np.r_[j, j + 1])), shape=(n - 1, n))
        w_node = np.full(n, h)
        w_node[[0, -1]] = h / 2
        w_mid = np.full(n - 1, h)
    eye = sp.identity(n, format="csr")
    return {"n0": eye, "n1": d1, "n2": d2, "m0": m0, "m1": m1,
            "w_node": w_node, "w_mid": w_mid}


def _field_selector(n: int, f: int) -> sp.csr_matrix:
    return sp.csr_matrix((np.ones(n), (np.arange(n), 4 * np.arange(n) + f)), shape=(n, 4 * n))


def fd_discretisation(coef: BeamCoefficients, nodes: int, periodic: bool = False,
                      clamped_start: bool = False) -> Discretisation:
    """Assemble K and M by energy-consistent finite differences.

    Parameters
    ----------
    coef : BeamCoefficients
        Per-unit-length stiffness and inertia.
    nodes : int
        Number of grid points N (at least 5).
    periodic : bool
        Closed ring: wrap the stencils around.
    clamped_start : bool
        Build the clamp's zero slopes at s = 0 into the end curvature stencil
        (then constrain only u, v, w, φ there).
    """
    n = int(nodes)
    if n < MIN_NODES:
        raise RingsuiteError(f"finite differences need at least {MIN_NODES} grid points, got {n}")
    h = coef.length / (n if periodic else n - 1)
    st = _stencil_matrix(n, h, periodic, clamped_start)
    sel = {name: _field_selector(n, f) for f, name in enumerate(FIELDS)}
    at_nodes = {(fld, o): st[f"n{o}"] @ sel[fld] for fld in FIELDS for o in (0, 1, 2)}
    at_mid = {(fld, o): st[f"m{o}"] @ sel[fld] for fld in FIELDS for o in (0, 1)}
    # extension and twist need no second derivatives: they are taken from the mid-points
    zero = sp.csr_matrix(at_mid["u", 0].shape)
    at_mid.update({(fld, 2): zero for fld in FIELDS})
    k = coef.curvature
    e_node = strain_measures(k, at_nodes)
    e_mid = strain_measures(k, at_mid)
    # curvatures at the grid points, extension and twist at the mid-points
    ops = [e_mid["extension"], e_node["kappa_ip"], e_node["kappa_op"], e_mid["twist"]]
    weights = [sp.diags(st["w_mid"]), sp.diags(st["w_node"]), sp.diags(st["w_node"]),
               sp.diags(st["w_mid"])]
    K_parts = {name: sum(coef.C[a, b] * (ops[a].T @ weights[a] @ ops[b]) for a, b in ab).tocsr()
               for name, ab in STIFFNESS_PARTS.items()}
    K = sum(K_parts.values())
    M = sp.kron(sp.diags(st["w_node"]), sp.csr_matrix(coef.m))
    s_nodes = h * np.arange(n)

    def evaluate(s: np.ndarray, field: str, order: int) -> sp.csr_matrix:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        if order == 0:
            x = s / h
            i0 = np.clip(np.floor(x).astype(int), 0, n - 1 if periodic else n - 2)
            t = x - i0
            i1 = (i0 + 1) % n
            rows = np.r_[np.arange(s.size), np.arange(s.size)]
            op = sp.csr_matrix((np.r_[1 - t, t], (rows, np.r_[i0, i1])), shape=(s.size, n))
        else:
            idx = np.rint(s / h).astype(int)
            if np.any(np.abs(idx * h - s) > 1e-9 * max(h, 1.0)):
                raise RingsuiteError("finite-difference derivatives exist at grid points only")
            op = st[f"n{order}"][idx % n]
        return (op @ sel[field]).tocsr()

    def interpolate(fields: dict) -> np.ndarray:
        q = np.zeros(4 * n)
        for f, name in enumerate(FIELDS):
            if name in fields:
                q[f::4] = fields[name](s_nodes, 0)
        return q

    return Discretisation(K=K.tocsr(), M=M.tocsr(), K_parts=K_parts, name="fd", nodes=s_nodes,
                          periodic=periodic, evaluate=evaluate, interpolate=interpolate,
                          clamp_slopes_builtin=clamped_start)
