"""The contact line load as a B-spline with non-negative coefficients, and its weighted gaps.

Point constraints at as many stations as the beam has radial DOFs are not stable: the
station forces alternate from one to the next (measured: ±40 % on the paper ring with three
Gauss stations per quintic element, docs/bore.md). The line load q(s) [N/m of bore] is
instead a quadratic B-spline on a uniform grid over the ring's arc,

    q(s) = Σ_j λ_j ψ_j(s),      λ_j ≥ 0  ⇒  q ≥ 0,

the gap is asked to be non-negative in the same weighted sense, g_j = ∫ ψ_j (g₀ − u_c) dℓ ≥ 0
(dℓ = D/(2R) ds the bore's length), and λ_j g_j = 0: a mortar method with positive
multipliers. A split ring adds a point force at each tip, where the ring's free end may
press with a concentrated load (a circular free ring does). The grid must be coarser than
the beam's radial DOFs (inf-sup): :data:`DEFAULT_INTERVALS` over 96 quintic elements is
stable; at 180 intervals narrow contact patches make adjacent multipliers alternate in sign
and the active-set pivoting cycles (a circular ring in a bore distorted by 20 µm of order 3,
docs/bore.md).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import BSpline

from ringsuite.beam.strain_operators import (
    poisson_face_rotation,
    poisson_radial_motion,
    strain_measures,
)
from ringsuite.bore.prestress import field_derivatives
from ringsuite.bore.reference import Reference

#: B-spline degree of the line load, and the default number of grid intervals.
DEGREE = 2
DEFAULT_INTERVALS = 120
#: Gauss points per interval between breakpoints (beam nodes and knots).
GAUSS = 8


@dataclass(frozen=True, eq=False)
class Multipliers:
    """The contact multipliers of one reference ring.

    Attributes
    ----------
    knots : numpy.ndarray
        B-spline knots [m of the reference arc length].
    periodic : bool
        Closed ring: periodic splines.
    tips : bool
        Whether the first and last multipliers are point forces at the tips [N].
    B : numpy.ndarray
        Weighted-gap operator (multipliers, DOFs): the contact's load on the ring is −Bᵀ λ.
    gram : numpy.ndarray
        ∫ ψ_i ψ_j dℓ [m] over the spline multipliers (the elastic liner's compliance).
    greville : numpy.ndarray
        Arc length [m] each multiplier sits at (Greville abscissae; the tips for points).
    quad_s, quad_w : numpy.ndarray
        Quadrature points [m] and bore-length weights [m] the integrals used.
    """

    knots: np.ndarray
    periodic: bool
    tips: bool
    B: np.ndarray
    gram: np.ndarray
    greville: np.ndarray
    quad_s: np.ndarray
    quad_w: np.ndarray

    def spline_values(self, s: np.ndarray) -> sp.csr_matrix:
        """ψ_j(s) (len(s), number of spline multipliers)."""
        return _design(np.asarray(s, dtype=float), self.knots, self.periodic)

    def line_load(self, lam: np.ndarray, s: np.ndarray,
                  values: sp.csr_matrix | None = None) -> np.ndarray:
        """q(s) [N/m of bore] of multipliers ``lam`` (tip point forces left out);
        ``values``: :meth:`spline_values` at ``s`` when the caller keeps them."""
        spl = lam[1:-1] if self.tips else lam
        return (self.spline_values(s) if values is None else values) @ spl

    def weighted(self, g: np.ndarray) -> np.ndarray:
        """∫ ψ_j g dℓ of a function ``g`` given at the quadrature points (and g at the tips
        for the point multipliers, ``g`` then having two more entries, first and last)."""
        inner = g[1:-1] if self.tips else g
        out = self._quad_values_t @ (self.quad_w * inner)
        return np.r_[g[0], out, g[-1]] if self.tips else out

    @cached_property
    def _quad_values_t(self) -> sp.csr_matrix:
        """ψ_j at the quadrature points, transposed (computed once)."""
        return self.spline_values(self.quad_s).T.tocsr()


def _knots(length: float, intervals: int, periodic: bool) -> np.ndarray:
    h = length / intervals
    if periodic:
        return h * np.arange(-DEGREE, intervals + DEGREE + 1)
    inner = np.linspace(0.0, length, intervals + 1)
    return np.r_[[0.0] * DEGREE, inner, [length] * DEGREE]


def _design(s: np.ndarray, t: np.ndarray, periodic: bool) -> sp.csr_matrix:
    if not periodic:
        x = np.clip(s, t[0], t[-1] * (1.0 - 1e-15))
        return BSpline.design_matrix(x, t, DEGREE).tocsr()
    L = t[-DEGREE - 1]
    n = t.size - 2 * DEGREE - 1
    x = np.mod(s, L)
    full = BSpline.design_matrix(x, t, DEGREE).tocoo()
    return sp.csr_matrix((full.data, (full.row, full.col % n)), shape=(s.size, n))


def multipliers(ref: Reference, bore_diameter: float, intervals: int = DEFAULT_INTERVALS,
                tips: bool = True) -> Multipliers:
    """The multipliers of ``ref`` and their weighted-gap operator on the contact point's
    radial displacement u_c = u + (z_c − z_α) φ (the running face's line)."""
    model = ref.model
    L = model.ring.length
    periodic = ref.closed
    tips = tips and not periodic
    t = _knots(L, intervals, periodic)
    nodes = np.asarray(model.disc.nodes, dtype=float)
    bps = np.unique(np.r_[nodes, L, np.linspace(0.0, L, intervals + 1)])
    x, w = np.polynomial.legendre.leggauss(GAUSS)
    h = np.diff(bps)[:, None]
    qs = (bps[:-1, None] + 0.5 * h * (x + 1.0)).ravel()
    qw = (0.5 * h * w).ravel() * (0.5 * bore_diameter / ref.radius)
    Psi = _design(qs, t, periodic)
    Nc = contact_operator(ref, qs)
    B = (Psi.T @ sp.diags(qw) @ Nc).toarray()
    gram = (Psi.T @ sp.diags(qw) @ Psi).toarray()
    n = Psi.shape[1]
    if periodic:
        grev = np.mod(np.array([t[i + 1:i + DEGREE + 1].mean() for i in range(n)]), L)
    else:
        grev = np.array([t[i + 1:i + DEGREE + 1].mean() for i in range(n)])
    if tips:
        ends = contact_operator(ref, np.array([0.0, L])).toarray()
        B = np.vstack([ends[:1], B, ends[1:]])
        grev = np.r_[0.0, grev, L]
    return Multipliers(t, periodic, tips, B, gram, grev, qs, qw)


def contact_rows(ref: Reference, s: np.ndarray, offset: np.ndarray | None,
                 poisson: bool = False) -> sp.csr_matrix:
    """:func:`contact_operator` at ``s`` [m] with the contact line ``offset`` [m] (one per
    point; None: all 0) axially from the running face's middle: a flat face resting on an
    edge (±h_f/2) there (docs/bore.md, "The flat face rests on an edge")."""
    if offset is None or not np.any(offset):
        return contact_operator(ref, s, poisson)
    op = None
    for dz in np.unique(offset):
        part = sp.diags((offset == dz).astype(float)) @ contact_operator(ref, s, poisson, dz)
        op = part if op is None else op + part
    return op.tocsr()


def edge_multipliers(mult: Multipliers, ref: Reference, offset: np.ndarray) -> Multipliers:
    """``mult`` (of ``ref``) with its weighted-gap operator on the contact line ``offset``
    [m] from the running face's middle: one per quadrature point, then one per tip (a split
    ring's; :func:`contact_rows`)."""
    n = mult.quad_s.size
    Nc = contact_rows(ref, mult.quad_s, offset[:n])
    B = (mult.spline_values(mult.quad_s).T @ sp.diags(mult.quad_w) @ Nc).toarray()
    if mult.tips:
        ends = contact_rows(ref, np.array([0.0, ref.model.ring.length]), offset[n:]).toarray()
        B = np.vstack([ends[:1], B, ends[1:]])
    return replace(mult, B=B)


def contact_operator(ref: Reference, s: np.ndarray, poisson: bool = False,
                     offset: float = 0.0) -> sp.csr_matrix:
    """Radial displacement of the contact line at ``s`` [m]: u + (z_c − z_α) φ, the rigid
    section's (``offset`` [m]: the line that far axially from the running face's middle
    z_c, a flat face's edge).

    ``poisson``: plus the section's own Poisson contraction at the contact point,
    ρ_r · (ε, κ_ip, κ_op) (:func:`~ringsuite.beam.strain_operators.poisson_radial_motion`):
    the in-bore modes' liner, which holds the face and so meets the extensional family's
    −ν ε η_c (docs/bore.md, "The in-plane family: the section's Poisson contraction"). The
    statics take the rigid section's line: with the face's motion (and its free-state part
    −ρ_r · e* in the initial gap) the designed ring's load redistributes within 1–2° of its
    free tips, twelve closed-form tests fail and the 3D solid check gets worse
    (docs/bore.md, "The running face's Poisson contraction in the statics").
    """
    d = ref.model.disc
    sec = ref.model.ring.section
    zeta = ref.geometry.z_contact + offset - sec.z_alpha
    op = d.evaluate(s, "u", 0)
    if zeta:
        op = op + zeta * d.evaluate(s, "phi", 0)
    if poisson:
        R, ya = ref.radius, sec.y_alpha
        eps = strain_measures(1.0 / R, field_derivatives(ref, s, 2), R / (R + ya))
        rho = poisson_radial_motion(sec, ref.model.ring.material.nu,
                                    ref.geometry.outer - ya, zeta)
        for c, name in zip(rho, ("extension", "kappa_ip", "kappa_op"), strict=True):
            op = op + c * eps[name]
    return op.tocsr()


def contact_rotation_operator(ref: Reference, s: np.ndarray) -> sp.csr_matrix:
    """The running face's rotation about the tangent at the contact line at ``s`` [m]: the
    section's twist φ plus the face's own turn by the section's Poisson field,
    ∂ρ_r/∂ζ · (ε, κ_ip, κ_op) (:func:`~ringsuite.beam.strain_operators.
    poisson_face_rotation`; ν η_c κ_op on a symmetric section): the rotation a liner patch
    resists (the radial motion u + ζ φ + ρ_r of :func:`contact_operator`, its slope along
    the face)."""
    d = ref.model.disc
    sec = ref.model.ring.section
    R, ya = ref.radius, sec.y_alpha
    eps = strain_measures(1.0 / R, field_derivatives(ref, s, 2), R / (R + ya))
    c = poisson_face_rotation(sec, ref.model.ring.material.nu, ref.geometry.outer - ya,
                              ref.geometry.z_contact - sec.z_alpha)
    op = d.evaluate(s, "phi", 0)
    for ci, name in zip(c, ("extension", "kappa_ip", "kappa_op"), strict=True):
        if ci:
            op = op + ci * eps[name]
    return op.tocsr()
