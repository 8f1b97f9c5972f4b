"""The Fourier closed form of the closed ring beam: one circumferential order n, the ansatz
u = U cos nθ, v = V sin nθ, w = W cos nθ, φ = Φ cos nθ, ψ = Ψ sin nθ, put through the beam's
own strain measures and inertia (the same beam theory, no finite elements), its energies
integrated exactly (a uniform grid of 64 angles integrates the products of order-n
harmonics exactly). Loads and pre-stress are written here from docs/bore.md's formulas."""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as la

from ringsuite.beam.strain_operators import (
    MASS_KINEMATICS,
    STRAINS,
    mass_kinematics,
    strain_measures,
)

GRID = 64
#: Each field's harmonic: cos or sin, and its amplitude's column.
ANSATZ = {"u": ("cos", 0), "v": ("sin", 1), "w": ("cos", 2), "phi": ("cos", 3),
          "psi": ("sin", 4)}


def _derivatives(n: int, R: float, fields) -> tuple[dict, np.ndarray]:
    """d[(field, order)] (GRID, 5) at the grid angles, and the arc-length weights."""
    th = 2 * math.pi * np.arange(GRID) / GRID
    d = {}
    for f in fields:
        kind, col = ANSATZ[f]
        for o in range(3):
            # the o-th θ-derivative of cos/sin nθ, over R^o
            phase = o * math.pi / 2 + (0.0 if kind == "cos" else -math.pi / 2)
            m = np.zeros((GRID, 5))
            m[:, col] = n**o * np.cos(n * th + phase) / R**o
            d[f, o] = m
    return d, np.full(GRID, 2 * math.pi * R / GRID)


def ring_matrices(coef, n: int, fields) -> tuple[np.ndarray, np.ndarray, dict, np.ndarray]:
    """K, M (5×5 over U, V, W, Φ, Ψ) of order n, the field derivatives and weights."""
    R = 1.0 / coef.curvature
    d, w = _derivatives(n, R, fields)
    eps = strain_measures(coef.curvature, d, coef.lam)
    zero = np.zeros((GRID, 5))
    B = np.stack([eps.get(name, zero) for name in STRAINS], axis=1)
    kin = mass_kinematics(coef.curvature, d, coef.lam, coef.y_alpha, coef.z_alpha)
    Nm = np.stack([kin.get(name, zero) for name in MASS_KINEMATICS], axis=1)
    K = np.einsum("q,qai,ab,qbj->ij", w, B, coef.C, B)
    M = np.einsum("q,qai,ab,qbj->ij", w, Nm, coef.m, Nm)
    return K, M, d, w


def gram(w, A, B=None):
    B = A if B is None else B
    G = A.T @ (w[:, None] * B)
    return 0.5 * (G + G.T)


def pressure_terms(coef, d, w, p: float, load: str) -> np.ndarray:
    """K_G + K_L of a uniform inward pressure p [N per m of the centroid line] acting on the
    centroid line (the shear centre's, for a doubly symmetric section): N = −p R and
    ε₂ = ½[(v' + u/R)² + (u' − v/R)² + w'²]; the load: ``follower`` ½ p ΔA₂·2,
    ``central`` ½ ∫ p v²/R, ``dead`` none."""
    R = 1.0 / coef.curvature
    N = -p * R
    u0, u1, v0, v1, w1 = d["u", 0], d["u", 1], d["v", 0], d["v", 1], d["w", 1]
    K = N * (gram(w, v1 + u0 / R) + gram(w, u1 - v0 / R) + gram(w, w1))
    if load == "central":
        K = K + p / R * gram(w, v0)
    elif load == "follower":
        K = K + p * (gram(w, u0) / R + gram(w, v0) / R + gram(w, u0, v1) - gram(w, v0, u1))
    return K


def frequencies(K: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Signed √λ / 2π [Hz] of the pencil, on the amplitudes the ansatz moves."""
    used = np.flatnonzero(np.diag(M) > 0)
    lam = la.eigh(K[np.ix_(used, used)], M[np.ix_(used, used)], eigvals_only=True)
    return np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * math.pi)


IN_PLANE, OUT_OF_PLANE = (0, 1), (2, 3, 4)


def buckling_pressure(coef, n: int, fields, load: str, block=IN_PLANE) -> float:
    """The lowest p > 0 with K(p) singular on the amplitudes of ``block`` (in-plane U, V or
    out-of-plane W, Φ, Ψ): K₀ x = p (−K₁) x, K₁ the terms per unit p."""
    K0, _, d, w = ring_matrices(coef, n, fields)
    K1 = pressure_terms(coef, d, w, 1.0, load)
    used = [i for i in block if K0[i, i] > 0]
    A, B = K0[np.ix_(used, used)], -K1[np.ix_(used, used)]
    mu = la.eigvals(B, A)           # 1/p
    mu = mu.real[np.abs(mu.imag) < 1e-9 * np.abs(mu).max()]
    return float(1.0 / mu.max())


def moment_terms(coef, d, w, M: float) -> np.ndarray:
    """K_M of a uniform pre-stress moment M [N·m] conjugate to κ_ip (a doubly symmetric
    section, λ = 1): ½ xᵀ K x = ∫ ½ M (β_r τ − φ κ_op) ds, β_r = w', τ = φ' + w'/R,
    κ_op = w'' − φ/R (docs/bore.md)."""
    R = 1.0 / coef.curvature
    br, ph = d["w", 1], d["phi", 0]
    tau, kop = d["phi", 1] + d["w", 1] / R, d["w", 2] - d["phi", 0] / R
    return M * (gram(w, br, tau) - gram(w, ph, kop))


def face_twist_foundation(coef, d, w, Kt: float, c=None) -> np.ndarray:
    """½ K_t ∫ φ_f² dℓ's K (5×5): a twist foundation K_t [N·m per m of ``w``'s length] on the
    face's rotation φ_f = φ + c · (ε, κ_ip, κ_op) (``c``: the face's Poisson turn per
    strain, :func:`ringsuite.beam.strain_operators.poisson_face_rotation`; None: φ alone)."""
    rot = d["phi", 0]
    if c is not None:
        eps = strain_measures(coef.curvature, d, coef.lam)
        for ci, name in zip(c, ("extension", "kappa_ip", "kappa_op"), strict=True):
            rot = rot + ci * eps.get(name, np.zeros_like(rot))
    return Kt * gram(w, rot)
