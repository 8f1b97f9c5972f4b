"""Beam model of the ring: discretised M and K with boundary conditions applied.

``build_model(ring, bc, formulation, discretisation, n)`` is the one entry
point. Boundary conditions:

* ``free-free``: nothing to impose, the free-end conditions are natural;
* ``clamped-free``: the end s = 0 is clamped. The six clamped quantities are
  (see :data:`CLAMP_QUANTITIES`) radial, tangential and axial displacement
  u, v, w; in-plane section rotation ψ = u' − k v; out-of-plane rotation w';
  twist φ. Each is either rigid (eliminated exactly) or held by a finite
  spring (translations in N/m, rotations in N·m/rad);
* ``closed``: periodic ring, gap 0 (verification against closed forms).

With ``clamp_arc = c`` the clamp holds a block s ∈ [0, c] (:mod:`ringsuite.beam.clamp`):
rigidly (the model is the free ring [c, L] clamped at s = c, exactly) or, with a
``foundation``, by springs per unit length over the arc (no point clamp).

Rigid constraints ``C q = 0`` are eliminated with ``q = T x``: a pivoted QR
of C picks the slave DOFs, ``T = [I; −C_s⁻¹ C_m]`` (permuted) keeps the
sparsity. The reduced matrices are ``Tᵀ K T`` and ``Tᵀ M T``.

Base excitation (the shaker moves the clamp by ``z_f(t)`` along a unit
direction): the clamp then prescribes ``C q = g z_f`` (rigid) or loads the
spring ``½ k (c q − g z_f)²``. Writing ``q = T x + p z_f`` with the static
lift ``p`` (the K-orthogonal response to a unit clamp displacement, so the
stiffness coupling vanishes exactly), the relative coordinates obey
``M_r ẍ + K_r x = −Tᵀ M p z̈_f``. See ``docs/beam_models.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.beam.clamp import (
    CLAMP_QUANTITIES,
    ClampSpec,
    arc_nodes,
    foundation_ground_load,
    foundation_rotation_stiffness,
    foundation_stiffness,
    ground_translation,
)
from ringsuite.beam.discretisation import DISCRETISATIONS, Discretisation
from ringsuite.beam.fd import fd_discretisation
from ringsuite.beam.hermite import hermite_discretisation
from ringsuite.beam.strain_operators import FIELDS, SHEAR_FIELDS, WARP_FIELD, beam_coefficients
from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.ring import Ring

BOUNDARY_CONDITIONS: tuple[str, ...] = ("free-free", "clamped-free", "closed")
#: Unit clamp displacement of each base-excitation direction (ground values g).
BASE_DIRECTIONS: dict[str, dict[str, float]] = {"axial": {"w": 1.0}, "radial": {"u": 1.0}}

#: Default discretisation: quintic Hermite elements, converged to 0.1 % (see tests).
DEFAULT_DISCRETISATION = "hermite5"
DEFAULT_SIZE = {"fd": 201, "hermite3": 40, "hermite5": 12}
#: Default sizes of a clamped-free ring with warping stiffness: the clamp stops warping, and
#: the twist's boundary layer there, of length √(EΓ / G(I_s − J)) (a fraction of a mm on ring
#: sections), needs finer elements for the same 0.1 % (docs/beam_models.md, tests/beam).
DEFAULT_SIZE_WARPING_CLAMP = {"fd": 401, "hermite3": 120, "hermite5": 32}


@dataclass(frozen=True)
class BeamModel:
    """A discretised ring with its boundary conditions applied.

    Attributes
    ----------
    ring : Ring
    formulation : str
        ``curved`` or ``paper``.
    bc : str
        Boundary condition.
    disc : Discretisation
        The unconstrained discretisation (full K, M, field evaluation).
    T : scipy.sparse.csr_matrix
        Full DOFs from reduced ones, ``q = T x``.
    K, M : scipy.sparse.csr_matrix
        Reduced stiffness (including clamp springs) and mass.
    springs : dict
        Finite clamp stiffnesses by clamped quantity (SI); rigid ones absent.
    clamp_rows : dict
        Sparse row of each clamped quantity at s = 0 over the full DOFs.
    constrained : tuple of str
        The clamped quantities eliminated as rigid constraints.
    masters : ndarray
        Full-DOF index of each reduced DOF (``T[masters] = I``).
    clamp_arc : float
        Clamped arc length c from s = 0 [m] (0: the clamp holds the end s = 0).
    foundation : dict
        Foundation stiffness over the clamped arc by direction (u, v, w in N/m²,
        phi in N·m/m per radian); empty for a rigid clamp.
    s_offset : float
        Arc length [m] of the discretisation's s = 0: c for a rigid arc clamp (the
        model is the free ring [c, L]), else 0.
    K_foundation : scipy.sparse.csr_matrix or None
        The foundation's stiffness over the full DOFs (already in ``K``).
    size : int
        Grid size the model was built with (grid points for fd, elements for Hermite).
    shear : bool
        Whether the model carries transverse shear deformation (resolved from the default).
    warping : bool
        Whether the model carries the warping field (dropped for sections without warping
        stiffness, :data:`ringsuite.beam.strain_operators.WARPING_NEGLIGIBLE`).
    """

    ring: Ring
    formulation: str
    bc: str
    disc: Discretisation
    T: sp.csr_matrix
    K: sp.csr_matrix
    M: sp.csr_matrix
    springs: dict = field(default_factory=dict)
    clamp_rows: dict = field(default_factory=dict)
    constrained: tuple = ()
    masters: np.ndarray | None = None
    clamp_arc: float = 0.0
    foundation: dict = field(default_factory=dict)
    s_offset: float = 0.0
    K_foundation: sp.csr_matrix | None = None
    size: int = 0
    shear: bool = False
    warping: bool = False

    @property
    def nodes(self) -> np.ndarray:
        """Arc-length positions of the discretisation's grid points on the ring [m]."""
        return np.asarray(self.disc.nodes, dtype=float) + self.s_offset

    @property
    def ndof(self) -> int:
        """Number of reduced DOFs."""
        return self.K.shape[0]

    @property
    def expected_rigid_modes(self) -> int:
        """Rigid-body modes this model has: 6 unless a clamp holds it."""
        return 0 if self.bc == "clamped-free" else 6

    def field_operator(self, s: np.ndarray, field_name: str, order: int = 0) -> sp.csr_matrix:
        """Operator from reduced DOFs to ``field``'s ``order``-th derivative at ``s`` [m].

        ``s`` is the ring's arc length; on a rigidly clamped arc (s < c) the fields are 0.
        """
        if field_name not in FIELDS:
            raise RingsuiteError(f"unknown field {field_name!r}; fields are {', '.join(FIELDS)}")
        local = np.atleast_1d(np.asarray(s, dtype=float)) - self.s_offset
        op = self.disc.evaluate(np.maximum(local, 0.0), field_name, order) @ self.T
        if self.s_offset:
            op = sp.diags((local >= -1e-12 * self.s_offset).astype(float)) @ op
        return op.tocsr()

    def ground_values(self, direction: str) -> dict[str, float]:
        """Values of the clamped quantities at the (point) clamp for a unit clamp translation.

        The clamp block translates along ``direction`` (see
        :func:`ringsuite.beam.clamp.ground_translation`); a translation rotates nothing.
        """
        if direction not in BASE_DIRECTIONS:
            raise RingsuiteError(f"unknown excitation direction {direction!r}; "
                                 f"choose {', '.join(BASE_DIRECTIONS)}")
        g = ground_translation(np.array([self.s_offset]), self.ring.radius, self.clamp_arc,
                               direction, self.ring.free_shape)
        return {q: float(g[q][0]) for q in ("u", "v", "w", "phi")}

    def base_lift(self, direction: str) -> np.ndarray:
        """Static response ``p`` (full DOFs) to a unit clamp displacement along ``direction``.

        ``direction`` is ``axial`` or ``radial``. The lift satisfies the
        clamp with ground value 1 and is K-orthogonal to every admissible
        relative motion, so ``Tᵀ K p = 0`` (rigid clamp) or balances the
        clamp springs (and the foundation, whose ground moves with the clamp) exactly.
        """
        if self.bc != "clamped-free":
            raise RingsuiteError("base excitation needs a clamped-free model")
        field_of = {"axial": "w", "radial": "u"}   # the beam field a clamp motion drives
        if self.K_foundation is not None and not self.foundation.get(field_of.get(direction)):
            q = field_of.get(direction, direction)
            raise RingsuiteError(
                f"an {direction} clamp motion reaches the ring only through the foundation's "
                f"{q} stiffness, which is not given (foundation_{q}, --foundation-{q}): the "
                "clamp would not move the ring")
        g = self.ground_values(direction)
        rigid = list(self.constrained)
        p0 = np.zeros(self.disc.ndof)
        if rigid:
            C = sp.vstack([self.clamp_rows[q] for q in rigid]).toarray()
            gv = np.array([g.get(q, 0.0) for q in rigid])
            p0 = np.linalg.lstsq(C, gv, rcond=None)[0]
        Ks = self.disc.K + sum((k * self.clamp_rows[q].T @ self.clamp_rows[q]
                                for q, k in self.springs.items()), sp.csr_matrix(self.disc.K.shape))
        rhs = sum((k * g.get(q, 0.0) * np.asarray(self.clamp_rows[q].todense()).ravel()
                   for q, k in self.springs.items()), np.zeros(self.disc.ndof))
        if self.K_foundation is not None:
            Ks = Ks + self.K_foundation
            rhs = rhs + foundation_ground_load(self.disc, self.clamp_arc, self.foundation,
                                               self.ring.radius, direction,
                                               self.ring.free_shape)
        rhs = self.T.T @ (rhs - Ks @ p0)
        lu = spla.splu(self.K.tocsc())
        x = lu.solve(rhs)
        x += lu.solve(rhs - self.K @ x)  # one step of iterative refinement (stiff foundations)
        return p0 + self.T @ x

    def base_forcing(self, direction: str) -> tuple[np.ndarray, np.ndarray]:
        """Relative-coordinate forcing of a unit clamp acceleration.

        Returns
        -------
        b : ndarray
            ``M_r ẍ + K_r x = b z̈_f(t)`` with ``b = −Tᵀ M p`` [kg per DOF].
        p : ndarray
            The static lift (full DOFs): the absolute motion is
            ``q = T x + p z_f(t)``.
        """
        p = self.base_lift(direction)
        return -(self.T.T @ (self.disc.M @ p)), p

    def reduced(self, q_full: np.ndarray) -> np.ndarray:
        """The reduced-DOF values of a full-DOF vector (its master entries).

        For the static lift ``p`` this gives ``r`` with ``(T r)_i = p_i`` at
        every DOF that is not a clamp slave, i.e. everywhere but s = 0.
        """
        masters = np.arange(self.ndof) if self.masters is None else self.masters
        return np.asarray(q_full)[masters]


def _elimination(C: np.ndarray, ndof: int) -> tuple[sp.csr_matrix, np.ndarray]:
    """Sparse ``T`` with ``C T = 0`` from a pivoted QR of the constraint rows, and the
    master DOFs (``T[masters] = I``)."""
    m = C.shape[0]
    _, R, piv = la.qr(C, pivoting=True, mode="economic")
    if np.abs(R[m - 1, m - 1]) < 1e-12 * np.abs(R[0, 0]):
        raise RingsuiteError("clamp constraints are linearly dependent")
    slaves, masters = piv[:m], np.sort(piv[m:])
    used = np.flatnonzero(np.any(C != 0.0, axis=0))
    used_m = np.intersect1d(used, masters)
    S = -np.linalg.solve(C[:, slaves], C[:, used_m])  # slaves in terms of the used masters
    col_of = np.full(ndof, -1)
    col_of[masters] = np.arange(masters.size)
    rows = np.r_[masters, np.repeat(slaves, used_m.size)]
    cols = np.r_[np.arange(masters.size), np.tile(col_of[used_m], m)]
    vals = np.r_[np.ones(masters.size), S.ravel()]
    keep = vals != 0.0
    T = sp.csr_matrix((vals[keep], (rows[keep], cols[keep])), shape=(ndof, masters.size))
    return T, masters


def resolve_shear(shear: bool | None, ring: Ring, formulation: str, discretisation: str) -> bool:
    """Whether a beam carries transverse shear deformation.

    ``None`` (the default) is the better beam wherever it can be built: on for the curved
    formulation on Hermite elements when the section has shear areas, off for the paper's
    equations (its physics), finite differences (no shear fields) and a section declared
    shear-rigid (infinite shear areas, nothing to add). ``True`` where shear cannot be
    built is refused, never dropped.
    """
    sec = ring.section
    has_areas = math.isfinite(sec.shear_area_y) and math.isfinite(sec.shear_area_z)
    if shear is None:
        return formulation == "curved" and discretisation != "fd" and has_areas
    if shear and formulation != "curved":
        raise RingsuiteError("shear deformation is a term of the curved formulation; the paper "
                             "formulation keeps the paper's equations (drop the shear option)")
    if shear and discretisation == "fd":
        raise RingsuiteError("shear deformation needs a Hermite discretisation")
    return bool(shear)


def _coefficients(ring: Ring, cut: float, formulation: str, discretisation: str, *,
                  warping: bool, rotary_inertia: bool, shear: bool | None):
    """The beam coefficients of ``ring`` without its first ``cut`` [m] (a rigid clamp arc:
    the model is then the free ring [c, L], clamped at its start), along its free shape
    when it has one."""
    on = resolve_shear(shear, ring, formulation, discretisation)
    free_ring = Ring(ring.section, ring.material, ring.radius, ring.gap + cut,
                     ring.shape) if cut else ring
    coef = beam_coefficients(free_ring, formulation, warping=warping,
                             rotary_inertia=rotary_inertia, shear=on)
    if ring.free_shape is None or not np.any(ring.free_shape.coefficients[1:]):
        return coef  # a circle (a constant curvature) is today's ring, bit for bit
    if discretisation == "fd":
        raise RingsuiteError("a free shape needs a Hermite discretisation")
    from ringsuite.beam.curvature_profile import with_free_shape

    return with_free_shape(coef, ring, cut, warping=warping, rotary_inertia=rotary_inertia,
                           shear=on)


@checked_call
def build_model(ring: Ring, bc: str = "free-free", formulation: str = "curved",
                discretisation: str = DEFAULT_DISCRETISATION, n: int | None = None,
                clamp_springs: Mapping[str, float] | None = None, warping: bool = True,
                rotary_inertia: bool = True, shear: bool | None = None,
                clamp_arc: float | None = None,
                foundation: Mapping[str, float] | None = None) -> BeamModel:
    """Discretise ``ring`` and apply boundary conditions.

    Parameters
    ----------
    ring : Ring
        Geometry, section and material.
    bc : {'free-free', 'clamped-free', 'closed'}
        Boundary condition; ``closed`` requires ``ring.gap == 0``.
    formulation : {'curved', 'paper'}
        Strain measures and inertia (see :mod:`ringsuite.beam.strain_operators`).
    discretisation : {'fd', 'hermite3', 'hermite5'}
        Finite differences (n = grid points) or Hermite elements
        (n = elements).
    n : int, optional
        Grid size; default :data:`DEFAULT_SIZE` (:data:`DEFAULT_SIZE_WARPING_CLAMP` for a
        clamped-free ring with warping stiffness and a rigid clamp).
    clamp_springs : mapping, optional
        Finite clamp stiffnesses for ``clamped-free`` by quantity
        (``u, v, w`` in N/m; ``rot_z, rot_r, phi`` in N·m/rad); missing or
        ``inf`` means rigid.
    warping : bool
        Warping stiffness (curved formulation, sections with ``Gamma > 0``):
        the warping amplitude ψ becomes a fifth field with energy
        E Γ ψ'² + G (I_s − J)(ψ − τ)² (Benscoter; Vlasov's ψ = τ is its stiff
        limit); a clamp then also stops the section warping, ψ(0) = 0.
    rotary_inertia : bool
        Rotary inertia of bending (curved formulation).
    shear : bool, optional
        Timoshenko shear deformation with the section's shear areas (curved
        formulation, Hermite discretisations); a clamp then holds the section
        rotations, not the slopes. Default: on wherever it can be built
        (:func:`resolve_shear`).
    clamp_arc : float, optional
        Clamped arc length c [m] from s = 0 (``clamped-free``): without a
        ``foundation`` every quantity is held rigidly over [0, c] (the model is then
        the free ring [c, L] clamped at s = c; ``clamp_springs`` act at s = c).
    foundation : mapping, optional
        Elastic foundation over the clamped arc instead of a rigid clamp, stiffness
        per unit length by direction (``u, v, w`` in N/m², ``phi`` in N·m/m per
        radian; see :mod:`ringsuite.beam.clamp`); needs ``clamp_arc > 0`` and a
        Hermite discretisation. There is then no point clamp.
    """
    if bc not in BOUNDARY_CONDITIONS:
        raise RingsuiteError(f"unknown boundary condition {bc!r}; choose one of "
                             f"{', '.join(BOUNDARY_CONDITIONS)}")
    if discretisation not in DISCRETISATIONS:
        raise RingsuiteError(f"unknown discretisation {discretisation!r}; choose one of "
                             f"{', '.join(DISCRETISATIONS)}")
    periodic = bc == "closed"
    if periodic and ring.gap != 0.0:
        raise RingsuiteError(f"a closed ring has no gap, got gap = {ring.gap:g} m")
    if not periodic and ring.gap == 0.0 and formulation == "curved":
        raise RingsuiteError("an incomplete ring needs a gap > 0 (use bc='closed' for gap 0)")
    clamp = ClampSpec.of(bc, ring.length, discretisation, clamp_springs, clamp_arc, foundation)
    springs, c, fnd = clamp.springs, clamp.arc, clamp.foundation
    coef = _coefficients(ring, c if clamp.rigid_arc else 0.0, formulation, discretisation,
                         warping=warping, rotary_inertia=rotary_inertia, shear=shear)
    if n is not None:
        size = int(n)
    elif bc == "clamped-free" and coef.warping and not clamp.has_foundation:
        size = DEFAULT_SIZE_WARPING_CLAMP[discretisation]
    else:
        size = DEFAULT_SIZE[discretisation]
    if discretisation == "fd":
        disc = fd_discretisation(coef, size, periodic=periodic,
                                 clamped_start=bc == "clamped-free")
    else:
        nodes = arc_nodes(ring.length, c, size) if clamp.has_foundation else None
        disc = hermite_discretisation(coef, size, degree=int(discretisation[-1]),
                                      periodic=periodic, nodes=nodes)
    ndof = disc.ndof
    T = sp.identity(ndof, format="csr")
    masters = np.arange(ndof)
    rows: dict[str, sp.csr_matrix] = {}
    rigid: list[str] = []
    K = disc.K
    Kf = None
    if clamp.has_foundation:
        Kf = foundation_stiffness(disc, c, fnd)
        if coef.shear and fnd.get("v", 0.0) > 0.0:
            Kf = Kf + foundation_rotation_stiffness(disc, c, fnd["v"], coef, ring.section)
        K = K + Kf
    elif bc == "clamped-free":
        k = coef.curvature
        z = np.zeros(1)
        rows = {
            "u": disc.evaluate(z, "u", 0), "v": disc.evaluate(z, "v", 0),
            "w": disc.evaluate(z, "w", 0),
            "rot_z": (disc.evaluate(z, "u", 1) - k * disc.evaluate(z, "v", 0)).tocsr(),
            "rot_r": disc.evaluate(z, "w", 1), "phi": disc.evaluate(z, "phi", 0),
        }
        if coef.shear:  # the section rotations, slope minus shear strain
            rows["rot_z"] = (rows["rot_z"] + disc.evaluate(z, SHEAR_FIELDS[0], 0) / coef.lam
                             ).tocsr()
            rows["rot_r"] = (rows["rot_r"] + disc.evaluate(z, SHEAR_FIELDS[1], 0)).tocsr()
        for q, kq in springs.items():
            K = K + kq * (rows[q].T @ rows[q])
        builtin = {"rot_z", "rot_r"} if disc.clamp_slopes_builtin else set()
        rigid = [q for q in CLAMP_QUANTITIES if q not in springs and q not in builtin]
        # warping restraint: the clamped face stays plane, ψ(0) = 0
        extra = [disc.evaluate(z, WARP_FIELD, 0)] if coef.warping else []
        if rigid or extra:
            C = sp.vstack([rows[q] for q in rigid] + extra).toarray()
            T, masters = _elimination(C, ndof)
    Kr = (T.T @ K @ T).tocsr()
    Mr = (T.T @ disc.M @ T).tocsr()
    return BeamModel(ring=ring, formulation=formulation, bc=bc, disc=disc, T=T,
                     K=((Kr + Kr.T) * 0.5).tocsr(), M=((Mr + Mr.T) * 0.5).tocsr(),
                     springs=springs, clamp_rows=rows, constrained=tuple(rigid),
                     masters=masters, clamp_arc=c, foundation=fnd,
                     s_offset=c if clamp.rigid_arc else 0.0, K_foundation=Kf, size=size,
                     shear=coef.shear, warping=coef.warping)
