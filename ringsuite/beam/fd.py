"""Energy-consistent central finite differences (the paper's method, second order).

Grid: ``N`` points ``s_i = i h`` on [0, L] (``h = L/(N-1)``); for the closed
ring ``N`` points on [0, L) with ``h = L/N`` and wrap-around stencils.
DOFs: ``q[n_f i + f]`` for field ``f`` in (u, v, w, φ) and, with warping
stiffness, the warping amplitude ψ (n_f = 5).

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
    MASS_KINEMATICS,
    STIFFNESS_PARTS,
    BeamCoefficients,
    mass_kinematics,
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


def _field_selector(n: int, f: int, nf: int = 4) -> sp.csr_matrix:
    return sp.csr_matrix((np.ones(n), (np.arange(n), nf * np.arange(n) + f)), shape=(n, nf * n))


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
    fields = coef.fields
    nf = len(fields)
    sel = {name: _field_selector(n, f, nf) for f, name in enumerate(fields)}
    at_nodes = {(fld, o): st[f"n{o}"] @ sel[fld] for fld in fields for o in (0, 1, 2)}
    at_mid = {(fld, o): st[f"m{o}"] @ sel[fld] for fld in fields for o in (0, 1)}
    # extension and twist need no second derivatives: they are taken from the mid-points
    zero = sp.csr_matrix(at_mid["u", 0].shape)
    at_mid.update({(fld, 2): zero for fld in fields})
    k, lam = coef.curvature, coef.lam
    e_node = strain_measures(k, at_nodes, lam)
    e_mid = strain_measures(k, at_mid, lam)
    w_node, w_mid = sp.diags(st["w_node"]), sp.diags(st["w_mid"])
    # Extension lives at the mid-points, curvatures and warping at the grid points. The
    # centroid's extension ε + c₁ κ_ip + c₂ κ_op (c = C[0, 1:3] / EA) is completed as a
    # square at the mid-points (curvatures averaged there), the rest of the bending energy
    # is the Schur complement at the nodes: K stays positive semi-definite.
    C = coef.C
    EA = C[0, 0]
    c1, c2 = C[0, 1] / EA, C[0, 2] / EA
    ext = e_mid["extension"]
    k_ext = ext.T @ w_mid @ ext
    if c1 or c2:
        # curvatures at the mid-points: averaged second derivatives, mid-point slopes and
        # values (which annihilate v = c exactly); the square is expanded, not summed first
        m0 = st["m0"]
        x = (c1 * lam) * (m0 @ at_nodes["u", 2] - k * at_mid["v", 1]) \
            + c2 * (lam * (m0 @ at_nodes["w", 2]) - k * at_mid["phi", 0])
        k_ext = k_ext + ext.T @ w_mid @ x + x.T @ w_mid @ ext + x.T @ w_mid @ x
    Cb = C[1:3, 1:3] - EA * np.outer([c1, c2], [c1, c2])
    kip, kop = e_node["kappa_ip"], e_node["kappa_op"]
    K_parts = {
        "extension": (EA * k_ext).tocsr(),
        "bending_in_plane": (Cb[0, 0] * (kip.T @ w_node @ kip)).tocsr(),
        "bending_out_of_plane": (Cb[1, 1] * (kop.T @ w_node @ kop)).tocsr(),
        "bending_coupling": (Cb[0, 1] * (kip.T @ w_node @ kop + kop.T @ w_node @ kip)).tocsr(),
        "twist": (C[3, 3] * (e_mid["twist"].T @ w_mid @ e_mid["twist"])).tocsr(),
    }
    if coef.warping:  # ψ' and ψ − τ at the mid-points
        K_parts["twist"] = (K_parts["twist"]
                            + C[4, 4] * (e_mid["warping"].T @ w_mid @ e_mid["warping"])
                            + C[5, 5] * (e_mid["warp_shear"].T @ w_mid @ e_mid["warp_shear"])
                            ).tocsr()
    if set(K_parts) != set(STIFFNESS_PARTS):
        raise RingsuiteError("finite differences out of step with STIFFNESS_PARTS")
    K = sum(K_parts.values())
    # lumped translational and twist mass; rotary inertia of bending from node slopes
    M = sp.kron(sp.diags(st["w_node"]), sp.csr_matrix(coef.m[:nf, :nf]))
    kin = mass_kinematics(k, at_nodes, lam, coef.y_alpha, coef.z_alpha)
    for a in range(5, 7):
        for b in range(7):
            mab = coef.m[a, b]
            if mab != 0.0 and MASS_KINEMATICS[b] in kin:
                pa, pb = kin[MASS_KINEMATICS[a]], kin[MASS_KINEMATICS[b]]
                M = M + mab * (pa.T @ w_node @ pb + (pb.T @ w_node @ pa if b < 5 else 0))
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

    def interpolate(given: dict) -> np.ndarray:
        q = np.zeros(nf * n)
        for f, name in enumerate(fields):
            if name in given:
                q[f::nf] = given[name](s_nodes, 0)
        return q

    return Discretisation(K=K.tocsr(), M=M.tocsr(), K_parts=K_parts, name="fd", nodes=s_nodes,
                          periodic=periodic, evaluate=evaluate, interpolate=interpolate,
                          clamp_slopes_builtin=clamped_start)
