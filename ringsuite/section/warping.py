"""Warping and shear functions of a section on quadratic (P2) triangles.

Derivations (coordinates (y, z) about the centroid)
---------------------------------------------------
**Torsion.** Saint-Venant's warping function ω solves ∇²ω = 0 in Ω with
∂ω/∂n = z n_y − y n_z on ∂Ω. Since the vector g = (z, −y) is divergence
free, the Neumann data is g·n and the weak form is

    ∫ ∇ω·∇v dA = ∮ v g·n ds = ∫ ∇v·g dA = ∫ (z ∂v/∂y − y ∂v/∂z) dA.

With K ω = F (K the stiffness, F the load above; ω fixed at one node),
J = ∫ (y² + z² + y ∂ω/∂z − z ∂ω/∂y) dA = Iyy + Izz − ωᵀ K ω = Iyy + Izz − ωᵀF.
Because ωᵀKω is the discrete energy, which only grows under refinement,
J_h ≥ J: the finite-element J is an upper bound converging from above.
Checks: a circle has ω = 0 and J = Ip; a rectangle matches the series below.

**Torsion of the curved bar (first order in y/R).** In a ring of centroid
radius R a fibre at r = R + y (y radial, outward) under the twist rate τ of
the centroid line and the warping u_θ = (r/R) τ ω̃ has the shear strains
γ = τ [(r/R) ∇ω̃ + (R/r) p], p = (−z, y), and the energy per unit centroid
arc ½ G τ² ∫ (r/R) |(r/R) ∇ω̃ + (R/r) p|² dA (volume element r/R): J(R) is
the minimum over ω̃ (its Euler equation is the θ-equilibrium of a curved
bar, ∇·(r² τ) = 0). The first-order term at the straight bar's minimiser
ω (stationary, so its own change does not enter) is

    J(R) = J + dJ_dk / R,   dJ_dk = ∫ y (3 |τ̂|² − 4 τ̂·p) dA,   τ̂ = ∇ω + p,

which, with Prandtl's stress function Ψ (τ̂ = (∂Ψ/∂z, −∂Ψ/∂y), Ψ = 0 on the
boundary of a solid section), is −6 ∫ y Ψ dA = −3 J ȳ_Ψ: the torsion
stiffness falls where the section's shear flow lies outward. A thin strip of
thickness t(y) gives −∫ y t³ dy, the first-order term of the twisted annular
plate's ∫ t³/3 (R/r)³ dy. ``docs/beam_models.md`` has the whole derivation.

**Shear functions** (Pilkey, *Analysis and Design of Elastic Beams*; the
formulation sectionproperties documents, rewritten in the ring frame with
Iyy = ∫z², Izz = ∫y², Iyz = ∫yz). Ψ (shear along y) and Φ (shear along z)
satisfy

    ∇·(∇Ψ − d) = −2(1+ν)(Iyy y − Iyz z),  n·(∇Ψ − d) = 0,
    ∇·(∇Φ − h) = −2(1+ν)(Izz z − Iyz y),  n·(∇Φ − h) = 0,

    d = ν (Iyy r/2 − Iyz yz,  Iyy yz + Iyz r/2),
    h = ν (Izz yz − Iyz r/2, −Izz r/2 − Iyz yz),   r = y² − z²,

(the right-hand sides are the axial stress gradient of unsymmetric bending;
d, h are the Poisson corrections that make the stresses compatible), with
weak forms ∫∇Ψ·∇v = ∫ [∇v·d + 2(1+ν) v (Iyy y − Iyz z)] dA and likewise Φ.
The elasticity shear centre, with Δs = 2(1+ν)(Iyy Izz − Iyz²), is

    y_s = [ν/2 ∫ (Izz y + Iyz z)(y² + z²) dA − ∫ g·∇Φ dA] / Δs,
    z_s = [ν/2 ∫ (Iyy z + Iyz y)(y² + z²) dA + ∫ g·∇Ψ dA] / Δs,

and ∫ g·∇Φ dA = FᵀΦ with F the torsion load.

**Trefftz shear centre.** The warping function about a pole (a, b) is
ω_P = ω − b y + a z + c. Trefftz's centre is the pole for which ω_P is
orthogonal to y and z: ∫ y ω_P = ∫ z ω_P = 0, i.e.

    a = (Iyz I_yω − Izz I_zω) / D,  b = (Iyy I_yω − Iyz I_zω) / D,
    D = Iyy Izz − Iyz²,  I_yω = ∫ y ω dA,  I_zω = ∫ z ω dA.

For ν = 0 the two definitions coincide.

**Warping constant.** Vlasov's warping constant about the shear centre is
Γ = ∫ ω_S² dA with ω_S the zero-mean warping function about the Trefftz
centre (the pole that makes ω_S orthogonal to y and z, i.e. the pole that
minimises ∫ ω_P² dA; Γ is therefore the same whichever pole one starts from).
ω is P2, so ω_S² is a quartic and the degree-4 rule integrates it exactly.
Thin-walled checks: a channel of flange width b, web height h (centre
lines) and wall t has Γ → t b³ h² (3b + 2h) / (12 (6b + h)); an angle with
legs b₁, b₂ has no sectorial warping and Γ → t³ (b₁³ + b₂³) / 36 (the
through-thickness warping of each leg about the corner); a thin b × t strip
Γ → b³ t³ / 144.

**Shear areas.** The shear stresses of the shear functions are
τ = G/Δs·[V_y (∇Ψ − d) + V_z (∇Φ − h)]/G, so the complementary shear energy
per unit length is ½ Vᵀ F V / G with the shear flexibility

    F = [[κ_yy, κ_yz], [κ_yz, κ_zz]] / Δs²,
    κ_yy = ∫ |∇Ψ − d|² dA,  κ_zz = ∫ |∇Φ − h|² dA,  κ_yz = ∫ (∇Ψ − d)·(∇Φ − h) dA.

The shear areas are A_sy = 1/F_yy = Δs²/κ_yy (radial shear) and
A_sz = Δs²/κ_zz (axial shear); the coupling κ_yz/√(κ_yy κ_zz) vanishes for a
section symmetric about y or z. For ν = 0 a rectangle has the parabolic
shear flow and A_s = 5A/6 exactly in both directions; with ν > 0 the value
stays 5A/6 for shear along the long side of a thin rectangle and drops for
shear across a wide one (Poisson's anticlastic stresses).

All element matrices are built at once with ``numpy.einsum`` (a six-point,
degree-4 Dunavant rule integrates every integrand above exactly on
straight-sided P2 triangles) and the three right-hand sides share one sparse
LU factorisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["WarpingSolution", "solve_warping"]

# six-point degree-4 rule on the reference triangle (barycentric, weights sum to 1)
_A, _B = 0.445948490915965, 0.091576213509771
_W1, _W2 = 0.223381589678011, 0.109951743655322
_QL = np.array(
    [
        [_A, _A, 1 - 2 * _A],
        [_A, 1 - 2 * _A, _A],
        [1 - 2 * _A, _A, _A],
        [_B, _B, 1 - 2 * _B],
        [_B, 1 - 2 * _B, _B],
        [1 - 2 * _B, _B, _B],
    ]
)
_QW = np.array([_W1, _W1, _W1, _W2, _W2, _W2])


def _shape(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """P2 shape functions (q, 6) and their barycentric derivatives (q, 6, 3)."""
    l0, l1, l2 = lam[:, 0], lam[:, 1], lam[:, 2]
    n = np.column_stack(
        [l0 * (2 * l0 - 1), l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), 4 * l0 * l1, 4 * l1 * l2,
         4 * l2 * l0]
    )
    z = np.zeros_like(l0)
    dn = np.stack(
        [
            np.column_stack([4 * l0 - 1, z, z]),
            np.column_stack([z, 4 * l1 - 1, z]),
            np.column_stack([z, z, 4 * l2 - 1]),
            np.column_stack([4 * l1, 4 * l0, z]),
            np.column_stack([z, 4 * l2, 4 * l1]),
            np.column_stack([4 * l2, z, 4 * l0]),
        ],
        axis=1,
    )
    return n, dn


_N, _DN = _shape(_QL)
#: T[a, b] = Σ_q w_q ∂N/∂L_a ∂N/∂L_bᵀ, (3, 3, 6, 6): the stiffness in barycentric form
_T = np.einsum("q,qia,qjb->abij", _QW, _DN, _DN)


@dataclass(frozen=True)
class WarpingSolution:
    """Torsion and shear-centre results on one mesh (centroidal axes, SI).

    Attributes
    ----------
    J : float
        Saint-Venant torsion constant [m⁴] (an upper bound on the exact J).
    shear_centre : tuple of float
        Elasticity-based shear centre (y, z) relative to the centroid [m].
    shear_centre_trefftz : tuple of float
        Trefftz shear centre (y, z) relative to the centroid [m].
    n_nodes, n_elements : int
        Size of the P2 mesh.
    omega : numpy.ndarray
        Warping function at the nodes [m²], zero mean.
    Gamma : float
        Warping constant about the (Trefftz) shear centre, ∫ ω_S² dA [m⁶].
    dJ_dk : float
        First-order change of J with the ring curvature k = 1/R [m⁵]: a ring
        of centroid radius R (y radial, outward) has J(R) = J + dJ_dk / R.
    shear_area_y, shear_area_z : float
        Shear areas for shear along y (radial) and z (axial) [m²].
    shear_coupling : float
        κ_yz / √(κ_yy κ_zz) [-]: correlation of the two shear-stress fields
        (0 for a section symmetric about y or z).
    """

    J: float
    shear_centre: tuple[float, float]
    shear_centre_trefftz: tuple[float, float]
    n_nodes: int
    n_elements: int
    omega: np.ndarray
    Gamma: float = float("nan")
    dJ_dk: float = float("nan")
    shear_area_y: float = float("nan")
    shear_area_z: float = float("nan")
    shear_coupling: float = 0.0

    @property
    def shear_flexibility(self) -> np.ndarray:
        """F (2, 2) with shear energy ½ Vᵀ F V / G per unit length [1/m²]."""
        fy, fz = 1.0 / self.shear_area_y, 1.0 / self.shear_area_z
        c = self.shear_coupling * np.sqrt(fy * fz)
        return np.array([[fy, c], [c, fz]])


def solve_warping(
    nodes: np.ndarray,
    elements: np.ndarray,
    centroid: tuple[float, float],
    Iyy: float,
    Izz: float,
    Iyz: float,
    nu: float = 0.3,
) -> WarpingSolution:
    """Solve the torsion and shear problems on a P2 mesh.

    Parameters
    ----------
    nodes : (n, 2) float
        P2 node coordinates [m] (see :func:`ringsuite.section.mesh.quadratic_mesh`).
    elements : (m, 6) int
        Six-node triangles, counter-clockwise.
    centroid : (y_c, z_c)
        Centroid of the section [m].
    Iyy, Izz, Iyz : float
        Exact centroidal second moments (∫z², ∫y², ∫yz) [m⁴].
    nu : float
        Poisson's ratio for the elasticity shear centre.
    """
    # non-dimensionalise with L = sqrt(A) for conditioning
    xy = nodes - np.asarray(centroid, dtype=float)
    vtx = xy[elements[:, :3]]
    d1, d2 = vtx[:, 1] - vtx[:, 0], vtx[:, 2] - vtx[:, 0]
    two_a = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    scale = np.sqrt(0.5 * two_a.sum())
    xy = xy / scale
    vtx = vtx / scale
    two_a = two_a / scale**2
    area = 0.5 * two_a
    iyy, izz, iyz = Iyy / scale**4, Izz / scale**4, Iyz / scale**4

    # gradients of barycentric coordinates, (m, 3, 2)
    y, z = vtx[:, :, 0], vtx[:, :, 1]
    gl = np.empty((len(elements), 3, 2))
    for i, (j, k) in enumerate(((1, 2), (2, 0), (0, 1))):
        gl[:, i, 0] = (z[:, j] - z[:, k]) / two_a
        gl[:, i, 1] = (y[:, k] - y[:, j]) / two_a
    wa = _QW[:, None] * area[None, :]  # (q, m)
    pts = np.einsum("qi,eik->qek", _QL, vtx)  # (q, m, 2) quadrature points
    qy, qz = pts[..., 0], pts[..., 1]

    # stiffness: K_e = A_e Σ_ab (∇L_a·∇L_b) T_ab with T_ab = Σ_q w_q ∂N/∂L_a ∂N/∂L_bᵀ
    metric = np.einsum("eak,ebk->eab", gl, gl) * area[:, None, None]
    ke = (metric.reshape(-1, 9) @ _T.reshape(9, 36)).reshape(-1, 6, 6)
    grad = np.matmul(_DN[:, None], gl[None])  # (q, m, 6, 2)

    def grad_load(vec: np.ndarray) -> np.ndarray:  # ∫ ∇N · vec dA, vec (q, m, 2)
        weighted = wa[..., None] * vec
        return np.einsum("qeik,qek->ei", grad, weighted, optimize=True)

    def mass_load(fun: np.ndarray) -> np.ndarray:  # ∫ N fun dA, fun (q, m)
        return (wa * fun).T @ _N

    # torsion load, g = (z, -y)
    ft = grad_load(np.stack([qz, -qy], axis=-1))
    # shear-function loads
    r = qy * qy - qz * qz
    yz = qy * qz
    dvec = nu * np.stack([iyy * r / 2 - iyz * yz, iyy * yz + iyz * r / 2], axis=-1)
    hvec = nu * np.stack([izz * yz - iyz * r / 2, -izz * r / 2 - iyz * yz], axis=-1)
    fpsi = grad_load(dvec) + mass_load(2 * (1 + nu) * (iyy * qy - iyz * qz))
    fphi = grad_load(hvec) + mass_load(2 * (1 + nu) * (izz * qz - iyz * qy))

    n = len(xy)
    rows = np.broadcast_to(elements[:, :, None], ke.shape).ravel()
    cols = np.broadcast_to(elements[:, None, :], ke.shape).ravel()
    k = sp.csc_matrix((ke.ravel(), (rows, cols)), shape=(n, n))
    loads = np.zeros((n, 3))
    for c, fe in enumerate((ft, fpsi, fphi)):
        loads[:, c] = np.bincount(elements.ravel(), weights=fe.ravel(), minlength=n)

    # fix the free constant: drop node 0
    kr = k[1:, 1:]
    lu = spla.splu(kr, permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})
    sol = np.zeros((n, 3))
    sol[1:] = lu.solve(loads[1:])
    omega, psi, phi = sol[:, 0], sol[:, 1], sol[:, 2]

    j_nd = (iyy + izz) - float(omega @ loads[:, 0])

    # curved-bar torsion to first order in y/R: ∫ y (3|τ̂|² − 4 τ̂·p) dA, τ̂ = ∇ω + p, p = (−z, y)
    p_q = np.stack([-qz, qy], axis=-1)
    tau = np.einsum("qeik,ei->qek", grad, omega[elements], optimize=True) + p_q
    djdk_nd = float(np.sum(wa * qy * (3.0 * np.sum(tau * tau, axis=-1)
                                      - 4.0 * np.sum(tau * p_q, axis=-1))))

    # nodal fields at quadrature points
    def at_q(u: np.ndarray) -> np.ndarray:
        return np.einsum("qi,ei->qe", _N, u[elements])

    om_q = at_q(omega)
    mean = float(np.sum(wa * om_q)) / float(area.sum())
    om_q = om_q - mean
    i_yw = float(np.sum(wa * qy * om_q))
    i_zw = float(np.sum(wa * qz * om_q))
    det = iyy * izz - iyz * iyz
    tref = ((iyz * i_yw - izz * i_zw) / det, (iyy * i_yw - iyz * i_zw) / det)

    rr = qy * qy + qz * qz
    int_y = float(np.sum(wa * (izz * qy + iyz * qz) * rr))
    int_z = float(np.sum(wa * (iyy * qz + iyz * qy) * rr))
    delta_s = 2 * (1 + nu) * det
    ys = (nu / 2 * int_y - float(loads[:, 0] @ phi)) / delta_s
    zs = (nu / 2 * int_z + float(loads[:, 0] @ psi)) / delta_s

    # warping constant about the Trefftz centre: ω_S = ω − b y + a z (zero mean already)
    om_s = om_q - tref[1] * qy + tref[0] * qz
    gamma_nd = float(np.sum(wa * om_s * om_s))

    # shear flexibility from the shear-stress fields ∇Ψ − d, ∇Φ − h at the quadrature points
    def grad_at_q(u: np.ndarray) -> np.ndarray:  # (q, m, 2)
        return np.einsum("qeik,ei->qek", grad, u[elements], optimize=True)

    t_psi = grad_at_q(psi) - dvec
    t_phi = grad_at_q(phi) - hvec
    k_yy = float(np.sum(wa * np.sum(t_psi * t_psi, axis=-1)))
    k_zz = float(np.sum(wa * np.sum(t_phi * t_phi, axis=-1)))
    k_yz = float(np.sum(wa * np.sum(t_psi * t_phi, axis=-1)))

    return WarpingSolution(
        Gamma=gamma_nd * scale**6,
        dJ_dk=djdk_nd * scale**5,
        shear_area_y=delta_s**2 / k_yy * scale**2,
        shear_area_z=delta_s**2 / k_zz * scale**2,
        shear_coupling=k_yz / np.sqrt(k_yy * k_zz),
        J=j_nd * scale**4,
        shear_centre=(ys * scale, zs * scale),
        shear_centre_trefftz=(tref[0] * scale, tref[1] * scale),
        n_nodes=n,
        n_elements=len(elements),
        omega=(omega - mean) * scale**2,
    )
