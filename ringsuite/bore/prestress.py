"""The installed ring's pre-stress in its modes: geometric stiffness and load stiffness.

Linearised about a stressed equilibrium, the second variation of the total potential is
the elastic K plus two terms (docs/bore.md, "In-bore modes"):

* the **geometric stiffness** of the hoop force N(s) [N] (tension positive): N times the
  second-order part of the centroid line's Green strain,
  ε₂ = ½ [(v_c' + k u_c)² + (u_c' − k v_c)² + w_c'²]  (the stretch squared, the in-plane
  and the out-of-plane slope squared; (u_c, v_c, w_c) the centroid's motion), so
  ½ xᵀ K_G x = ∫ N ε₂ ds;
* the **load stiffness** of the loads that stay on the ring while it vibrates: the liner's
  line load pushes towards the bore's axis wherever the contact point is now (a centrally
  directed load, ½ ∫ F v_p² / r_p ds), the gas on the inner face is a follower pressure
  (normal to the deformed face: −P ΔA₂, the second-order change of the enclosed area);
  a dead load (fixed direction and point of action) has none.

* the **shear forces'** term: an Euler beam's section stays normal to its centroid line only
  to first order; the second-order shear strain γ₂ = −½ φ (β_r, β_z) of a section that
  twists by φ while it turns by β_r, β_z is worked by the shear forces (n_r, n_z):
  ½ xᵀ K_V x = −½ ∫ φ (n_r β_r + n_z β_z) ds, with n_r = −M_ip', n_z = −M_op' + T/R from
  the moment balance (docs/bore.md, "The second-order twist");

Every function returns a symmetric sparse matrix over the reference beam's DOFs; ``s`` and
``w`` are quadrature points [m] and weights [m] of the reference circle's arc length.
"""

from __future__ import annotations

import hashlib
import weakref
from types import SimpleNamespace

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.strain_operators import mass_kinematics, strain_measures

#: The field-derivative operators per discretisation, by the points' bytes and the highest
#: order (a pre-stress assembled again on an installation's quadrature points, as every
#: second-order solve does, evaluates them once).
_OPERATORS: dict[int, dict] = {}


def _cache(ref) -> dict:
    """The memo of ``ref``'s discretisation (by id: it is unhashable; dropped with it)."""
    disc = ref.model.disc
    cache = _OPERATORS.get(id(disc))
    if cache is None:
        cache = _OPERATORS[id(disc)] = {}
        weakref.finalize(disc, _OPERATORS.pop, id(disc), None)
    return cache


def field_derivatives(ref, s: np.ndarray, top: int) -> dict:
    """``{(field, order): disc.evaluate(s, field, order)}`` for every field of ``ref`` and
    order 0 … ``top`` (sparse, (len(s), ndof)), memoised per discretisation and ``s``."""
    s = np.ascontiguousarray(s, dtype=float)
    return _memo(ref, s, ("derivatives", top),
                 lambda: {(f, o): ref.model.disc.evaluate(s, f, o)
                          for f in ref.fields for o in range(top + 1)})


def _memo(ref, s: np.ndarray, key: tuple, make):
    """``make()`` memoised per discretisation, ``s`` and ``key`` (operators that depend on
    the geometry alone, not on the state: every second-order solve reuses them)."""
    cache = _cache(ref)
    sec = ref.model.ring.section
    digest = hashlib.blake2b(np.ascontiguousarray(s, dtype=float).tobytes(),
                             digest_size=16).digest()
    full = (key, float(ref.radius), float(sec.y_alpha), float(sec.z_alpha), digest, s.size,
            tuple(ref.fields))
    if full not in cache:
        cache[full] = make()
    return cache[full]


def point_motion(ref, s: np.ndarray, eta: float, zeta: float, order: int = 0):
    """Radial, tangential and axial motion of the section point (η, ζ) from the shear
    centre [m] at ``s`` (sparse operators; ``order`` 1: their arc-length derivatives).

    A rigid section moves a point by u + φ ζ radially, v + β_z η − β_r ζ tangentially and
    w − φ η axially (the beam's kinetic-energy kinematics, shear strains included).
    Memoised (:func:`_memo`): they depend on the geometry alone.
    """
    return _memo(ref, s, ("motion", float(eta), float(zeta), int(order)),
                 lambda: _point_motion(ref, s, eta, zeta, order))


def _point_motion(ref, s: np.ndarray, eta: float, zeta: float, order: int):
    """:func:`point_motion`, evaluated."""
    model = ref.model
    R, ya, za = ref.radius, model.ring.section.y_alpha, model.ring.section.z_alpha
    D = field_derivatives(ref, s, order + 1)
    d = {(f, o): D[f, o + order] for f in ref.fields for o in (0, 1)}
    kin = mass_kinematics(1.0 / R, d, R / (R + ya), ya, za)
    return SimpleNamespace(u=(kin["u"] + zeta * kin["phi"]).tocsr(),
                           v=(kin["v"] + eta * kin["beta_z"] - zeta * kin["beta_r"]).tocsr(),
                           w=(kin["w"] - eta * kin["phi"]).tocsr(),
                           phi=kin["phi"].tocsr(), beta_z=kin["beta_z"].tocsr(),
                           beta_r=kin["beta_r"].tocsr())


def load_height_terms(ref, s: np.ndarray, w: np.ndarray, f_out: np.ndarray, eta: float,
                      zeta: float, twist: bool = True) -> list:
    """The Gram terms (:func:`assemble`) of :func:`load_height_stiffness`."""
    p = point_motion(ref, s, eta, zeta, 0)
    wf = w * np.asarray(f_out, dtype=float)
    terms = [(p.beta_z, wf * eta, p.beta_z), (p.beta_z, -wf * zeta, p.beta_r)]
    if twist:
        terms.append((p.phi, wf * eta, p.phi))
    return terms


def load_height_stiffness(ref, s: np.ndarray, w: np.ndarray, f_out: np.ndarray, eta: float,
                          zeta: float, twist: bool = True) -> sp.csr_matrix:
    """A radial load ``f_out`` [N per m of s] (outward positive) at the section point (η, ζ)
    from the shear centre, on the point's second-order radial motion under the section's
    rotation ω = (φ, β_z, β_r): u₂ = −½ η (φ² + β_z²) + ½ ζ β_z β_r, V₂ = −f u₂.

    ``twist=False`` leaves out the φ² part: a load whose line of action stays through the
    shear centre as the section twists (the gas on the inner face, normal to it; the liner
    on a crowned running face, docs/bore.md).
    """
    return assemble(load_height_terms(ref, s, w, f_out, eta, zeta, twist))


def _moment_operators(ref, s: np.ndarray) -> tuple:
    """(β_r, φ, β_z, κ_op, τ, κ_ip) at ``s`` (CSR), memoised: the geometry's alone."""
    def make():
        model = ref.model
        R, ya, za = ref.radius, model.ring.section.y_alpha, model.ring.section.z_alpha
        d = field_derivatives(ref, s, 2)
        kin = mass_kinematics(1.0 / R, d, R / (R + ya), ya, za)
        eps = strain_measures(1.0 / R, d, R / (R + ya))
        return tuple([kin[n].tocsr() for n in ("beta_r", "phi", "beta_z")]
                     + [eps[n].tocsr() for n in ("kappa_op", "twist", "kappa_ip")])
    return _memo(ref, s, ("moments",), make)


def moment_terms(ref, s: np.ndarray, w: np.ndarray, m_ip: np.ndarray, m_op: np.ndarray,
                 torque: np.ndarray) -> list:
    """The Gram terms (:func:`assemble`) of :func:`moment_stiffness`."""
    br, ph, bz, kop, tau, kip = _moment_operators(ref, s)
    wi, wo, wt = (w * np.asarray(a, dtype=float) for a in (m_ip, m_op, torque))
    # xᵀ K x = −∫ m · (ω × κ₁)
    return [(ph, wo, kip), (bz, wo, tau), (bz, -wt, kop), (br, -wt, kip), (br, wi, tau),
            (ph, -wi, kop)]


def moment_stiffness(ref, s: np.ndarray, w: np.ndarray, m_ip: np.ndarray, m_op: np.ndarray,
                     torque: np.ndarray) -> sp.csr_matrix:
    """K_M of the pre-stress moments at ``s`` (the generalised forces conjugate to κ_ip,
    κ_op and the twist [N·m]): ∫ m · Δκ₂ ds with the second-order curvature change of a
    section turning by ω, Δκ₂ = −½ ω × κ₁ (κ₁ the linear curvature vector; docs/bore.md).

    In (e_r, e_θ, e_z): ω = (β_r, φ, β_z), κ₁ = (κ_op, τ, −κ_ip), m = (M_op, T, −M_ip).
    A rigid motion (κ₁ = 0) costs nothing; under a self-equilibrated moment it is a null
    vector.
    """
    return assemble(moment_terms(ref, s, w, m_ip, m_op, torque))


def assemble(terms: list) -> sp.csr_matrix:
    """Σ Aᵀ diag(w) B over the terms (A, w, B) (sparse, one row per point), symmetrised:
    :func:`_assemble_rows` on the terms of each row count (the quadrature points, the
    tips)."""
    sizes = sorted({A.shape[0] for A, _, _ in terms})
    G = sum(_assemble_rows([t for t in terms if t[0].shape[0] == n]) for n in sizes)
    return G.tocsr()


#: :func:`_row_layout` of the last operator sets, by their ids (the entry holds the
#: operators, so the ids stay theirs); a few sets: an installation's K_σ uses two.
_LAYOUTS: dict[tuple, SimpleNamespace] = {}


def _row_layout(ops: list) -> SimpleNamespace:
    """The row-local layout of sparse operators of one row count, memoised by the
    operators' identity (they are themselves memoised, geometry-only): per row the columns
    any of them touches (``cols``, (n_q, width), padded with the row's first), the rows'
    groups of equal columns (an element's points: ``groups``, ``inverse``) and every
    operator dense on its rows' columns, by group (``dense``, by id, (groups, rows of the
    largest group, width); ``members`` the groups' rows, n_q for the padding)."""
    key = tuple(id(op) for op in ops)
    hit = _LAYOUTS.get(key)
    if hit is not None:
        return hit
    csr = [sp.csr_matrix(op) for op in ops]
    for op in csr:
        op.sum_duplicates()                 # canonical: one stored entry per position
    union = abs(sum(csr)).tocsr()
    union.sort_indices()
    n_q, n_dof = union.shape
    width = int(np.diff(union.indptr).max())
    row_of = np.repeat(np.arange(n_q), np.diff(union.indptr))
    slot = np.arange(union.nnz) - union.indptr[row_of]
    cols = np.repeat(union.indices[union.indptr[:-1], None], width, axis=1)  # padding
    cols[row_of, slot] = union.indices
    groups, inverse = np.unique(cols, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    # each group's column -> its slot (n_groups × n_dof small integers: an element's DOFs)
    slot_of = np.zeros((groups.shape[0], n_dof), dtype=np.int32)
    slot_of[inverse[row_of], union.indices] = slot
    # the groups' rows, padded to the largest group with a row of zeros (index n_q)
    order = np.argsort(inverse, kind="stable")
    counts = np.bincount(inverse)
    starts = np.r_[0, np.cumsum(counts)[:-1]]
    rank = np.arange(n_q) - np.repeat(starts, counts)
    members = np.full((groups.shape[0], int(counts.max())), n_q)
    members[inverse[order], rank] = order
    dense = {}
    for op, A in zip(ops, csr, strict=True):
        r = np.repeat(np.arange(n_q), np.diff(A.indptr))
        out = np.zeros((n_q + 1, width))
        out[r, slot_of[inverse[r], A.indices]] = A.data
        dense[id(op)] = out[members]        # (groups, their rows, width)
    width_idx = np.arange(width)
    layout = SimpleNamespace(
        ops=ops, dense=dense, members=members, n_dof=n_dof,
        rows=groups[:, width_idx, None].repeat(width, axis=2).ravel(),
        cols=groups[:, None, width_idx].repeat(width, axis=1).ravel())
    while len(_LAYOUTS) >= 8:
        _LAYOUTS.pop(next(iter(_LAYOUTS)))
    _LAYOUTS[key] = layout
    return layout


def _assemble_rows(terms: list) -> sp.csr_matrix:
    """Σ Aᵀ diag(w) B over terms of one row count: row by row, the operators restricted to
    the columns the row touches (its element's DOFs, the union over the terms) are dense
    (:func:`_row_layout`), so the sum over the terms and the rows of a group (an
    element's points) is one dense product per group, scattered once. The operators
    stacked for that product depend on the terms' operators alone and are memoised with
    the layout (:func:`_stacked`); only the weights are multiplied in per call."""
    ops = list({id(op): op for A, _, B in terms for op in (A, B)}.values())
    lay = _row_layout(ops)
    left, right = _stacked(lay, terms)                    # (g, i, m, k), (g, m k, j)
    n_g, width, m, k = left.shape
    n_q = ops[0].shape[0]
    weights = np.stack([_padded(w, n_q) for _, w, _ in terms], axis=1)[lay.members]
    summed = (left * weights[:, None]).reshape(n_g, width, m * k) @ right
    indptr, indices, slot, mirror = _pattern(lay)
    data = np.bincount(slot, weights=summed.ravel(), minlength=indices.size)
    return sp.csr_matrix((0.5 * (data + data[mirror]), indices, indptr),
                         shape=(lay.n_dof, lay.n_dof))


def _pattern(lay: SimpleNamespace) -> tuple:
    """The CSR pattern of the groups' blocks scattered (``indptr``, ``indices``), each
    block entry's position in it (``slot``: the scatter is one bincount) and each
    position's transpose (``mirror``: the symmetrisation ½ (G + Gᵀ) on the stored
    values); memoised on the layout."""
    if not hasattr(lay, "pattern"):
        key = lay.rows.astype(np.int64) * lay.n_dof + lay.cols
        uniq, slot = np.unique(key, return_inverse=True)
        r, c = np.divmod(uniq, lay.n_dof)
        indptr = np.r_[0, np.cumsum(np.bincount(r, minlength=lay.n_dof))]
        mirror = np.searchsorted(uniq, c * lay.n_dof + r)
        lay.pattern = (indptr, c.astype(np.int32), slot.ravel(), mirror)
    return lay.pattern


def _stacked(lay: SimpleNamespace, terms: list) -> tuple[np.ndarray, np.ndarray]:
    """The terms' left operators dense by group, (groups, width, rows, terms), and their
    right ones, (groups, rows × terms, width), for the operators in the terms' order;
    kept on the layout for the last two orders (an installation's K_σ reuses one;
    22 MB on the bench ring)."""
    key = tuple((id(A), id(B)) for A, _, B in terms)
    stacks = lay.__dict__.setdefault("stacks", {})
    hit = stacks.get(key)                   # one lookup: safe beside another thread's
    if hit is None:
        left = np.stack([lay.dense[id(A)] for A, _, _ in terms], axis=3)    # (g, m, i, k)
        right = np.stack([lay.dense[id(B)] for *_, B in terms], axis=2)     # (g, m, k, j)
        n_g, m, width, k = left.shape
        hit = (np.ascontiguousarray(left.transpose(0, 2, 1, 3)),
               right.reshape(n_g, m * k, width))
        if len(stacks) >= 2:
            stacks.clear()
        stacks[key] = hit
    return hit


def _padded(w: np.ndarray, n: int) -> np.ndarray:
    """The ``n`` weights (a scalar broadcast) and a zero for the padding row."""
    return np.r_[np.broadcast_to(np.asarray(w, dtype=float), n), 0.0]


def _rows_scaled(A: sp.spmatrix, w: np.ndarray) -> sp.csr_matrix:
    """diag(w) A (CSR), by scaling A's stored values row by row."""
    A = sp.csr_matrix(A, copy=True)
    A.data *= np.repeat(np.broadcast_to(np.asarray(w, dtype=float), A.shape[0]),
                        np.diff(A.indptr))
    return A


def _gram(A: sp.spmatrix, weights: np.ndarray, B: sp.spmatrix | None = None) -> sp.csr_matrix:
    """Aᵀ diag(weights) B, symmetrised (B = A by default)."""
    return assemble([(A, weights, A if B is None else B)])


def geometric_terms(ref, s: np.ndarray, w: np.ndarray, N: np.ndarray) -> list:
    """The Gram terms (:func:`assemble`) of :func:`geometric_stiffness`."""
    sec = ref.model.ring.section
    k = 1.0 / ref.radius
    p0 = point_motion(ref, s, -sec.y_alpha, -sec.z_alpha, 0)
    p1 = point_motion(ref, s, -sec.y_alpha, -sec.z_alpha, 1)
    wn = w * np.asarray(N, dtype=float)
    stretch = _memo(ref, s, ("stretch",), lambda: (p1.v + k * p0.u, p1.u - k * p0.v))
    # and the stretch k u₂ of the centroid's second-order radial motion under the section's
    # rotation about the shear centre (as a radial load −N/R at the centroid)
    return ([(a, wn, a) for a in (*stretch, p1.w)]
            + load_height_terms(ref, s, w, -np.asarray(N, dtype=float) * k, -sec.y_alpha,
                                -sec.z_alpha))


def geometric_stiffness(ref, s: np.ndarray, w: np.ndarray, N: np.ndarray) -> sp.csr_matrix:
    """K_G of the hoop force ``N`` [N] at ``s``: ∫ N ε₂ ds, ε₂ the second-order Green strain
    of the centroid line (η = −y_α, ζ = −z_α from the shear centre)."""
    return assemble(geometric_terms(ref, s, w, N))


def central_load_terms(ref, s: np.ndarray, w: np.ndarray, F: np.ndarray, eta: float,
                       zeta: float, radius: float) -> list:
    """The Gram terms (:func:`assemble`) of :func:`central_load_stiffness`."""
    p = point_motion(ref, s, eta, zeta, 0)
    return [(p.v, w * np.asarray(F, dtype=float) / radius, p.v)]


def central_load_stiffness(ref, s: np.ndarray, w: np.ndarray, F: np.ndarray, eta: float,
                           zeta: float, radius: float) -> sp.csr_matrix:
    """A load of magnitude ``F`` [N per m of s] pointing at the bore's axis from the point
    (η, ζ), at ``radius`` [m] from the axis: V = ∫ F |r_p| ds, whose second order is
    ½ ∫ F v_p² / r_p ds (the axial motion keeps the distance to the axis)."""
    return assemble(central_load_terms(ref, s, w, F, eta, zeta, radius))


def follower_load_terms(ref, s: np.ndarray, w: np.ndarray, P: float, eta: float,
                        zeta: float) -> list:
    """The Gram terms (:func:`assemble`) of :func:`follower_load_stiffness`."""
    R = ref.radius
    p0, p1 = point_motion(ref, s, eta, zeta, 0), point_motion(ref, s, eta, zeta, 1)
    ww = w * float(P)
    return [(p0.u, -ww / R, p0.u), (p0.v, -ww / R, p0.v), (p0.u, -ww, p1.v),
            (p0.v, ww, p1.u)]


def follower_load_stiffness(ref, s: np.ndarray, w: np.ndarray, P: float, eta: float,
                            zeta: float) -> sp.csr_matrix:
    """An outward pressure ``P`` [N per m of the loaded line] normal to the deformed line of
    the point (η, ζ): V = −P ΔA, ΔA₂ = ½ ∫ [(u² + v²)/R + u v' − v u'] ds (R the reference
    radius, s its arc length; for a split ring the antisymmetric end terms are dropped, the
    symmetric part kept)."""
    return assemble(follower_load_terms(ref, s, w, P, eta, zeta))


def axial_support_stiffness(ref, s: np.ndarray, w: np.ndarray, k_axial: float,
                            y_support: float) -> sp.csr_matrix:
    """The groove's flank as a line support of ``k_axial`` [N/m²] (axial force per length of
    the support line per axial displacement) at ``y_support`` [m] radially from the
    centroid: ∫ k (w − η_g φ)² (1 + y_g/R) ds, η_g = y_g − y_α."""
    sec = ref.model.ring.section
    p = point_motion(ref, s, y_support - sec.y_alpha, 0.0, 0)
    return _gram(p.w, w * k_axial * (1.0 + y_support / ref.radius))


def shear_force_terms(ref, s: np.ndarray, w: np.ndarray, n_r: np.ndarray,
                      n_z: np.ndarray) -> list:
    """The Gram terms (:func:`assemble`) of :func:`shear_force_stiffness`."""
    p = point_motion(ref, s, 0.0, 0.0, 0)
    return [(p.phi, -w * np.asarray(n_r, dtype=float), p.beta_r),
            (p.phi, -w * np.asarray(n_z, dtype=float), p.beta_z)]


def shear_force_stiffness(ref, s: np.ndarray, w: np.ndarray, n_r: np.ndarray,
                          n_z: np.ndarray) -> sp.csr_matrix:
    """K_V of the shear forces ``n_r`` (radial) and ``n_z`` (axial) [N] at ``s``: their
    work through the second-order shear strain γ₂ = −½ φ (β_r, β_z) of a section twisting
    by φ while it turns by (β_r, β_z), xᵀ K_V x = −∫ φ (n_r β_r + n_z β_z) ds."""
    return assemble(shear_force_terms(ref, s, w, n_r, n_z))


def state_terms(ref, s: np.ndarray, w: np.ndarray, forces: np.ndarray, rates: np.ndarray,
                moments: bool = True) -> list:
    """The Gram terms (:func:`assemble`) of :func:`state_stiffness`."""
    terms = geometric_terms(ref, s, w, forces[0])
    if moments:
        terms += moment_terms(ref, s, w, forces[1], forces[2], forces[3])
        # the moment balance m' + K₀ × m + e_θ × n = 0, with m = (M_op, T, −M_ip)
        n_r, n_z = -rates[1], -rates[2] + forces[3] / ref.radius
        terms += shear_force_terms(ref, s, w, n_r, n_z)
    return terms


def state_stiffness(ref, s: np.ndarray, w: np.ndarray, forces: np.ndarray,
                    rates: np.ndarray, moments: bool = True) -> sp.csr_matrix:
    """The geometric stiffness of a pre-stressed state with generalised forces ``forces``
    (C (e − e*), rows :data:`~ringsuite.beam.strain_operators.STRAINS`) and their arc-length
    derivatives ``rates`` at ``s``: the hoop force's K_G, the moments' K_M (``moments``)
    and the shear forces' K_V (n_r = −M_ip', n_z = −M_op' + T/R)."""
    return assemble(state_terms(ref, s, w, forces, rates, moments))
