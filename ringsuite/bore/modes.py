"""The installed ring's modes, linearised about its installed state (docs/bore.md).

Four stiffnesses join the reference beam's K:

* the liner's radial stiffness over the contact arcs, a Winkler foundation
  K_f = k ∫_contact N_cᵀ N_c dℓ on the contact line's radial motion u_c over the arcs where
  q > 0 (the mortar quadrature; dℓ the bore's length), the section's own Poisson
  contraction at the contact point included (the liner holds the face: the extensional
  family's hoop strain carries ν ε η_c / R more, docs/bore.md); on a flat face its
  installed twist lifts, with ``liner="patch"``, the pressed strip's tangent instead:
  k c/h_f at the strip's centre and k c³/(12 h_f) on the face's rotation
  (:func:`contact_foundation`; docs/bore.md, "The lifted face's strip, linearised");
* the geometric stiffness of the installed hoop force and moments
  (:mod:`ringsuite.bore.prestress`);
* the load stiffness of the contact line load (directed at the bore's axis) and of the gas
  on the inner face (a follower pressure) (:mod:`ringsuite.bore.prestress`);
* optionally the groove's axial support, a line on the lower flank at its radial middle.

Without the pre-stress and the groove, the rotation about the bore axis, the axial
translation and the two tilts (each with the translation that keeps the contact line still)
are rigid: four rigid-body modes. The pre-stress makes the tilts unstable (the liner's load
points at the bore's axis, not into the tilted ring's plane), so without the groove's
stiffness the groove holds the ring's mean plane (the axial translation and the tilts,
mass-orthogonally); with the groove's stiffness it is a spring. Either way one rigid mode
is left, the rotation. A tip that presses on the liner is a point contact, as in the
statics (u_c = 0 there).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.model import _elimination
from ringsuite.beam.modes import solve_modes
from ringsuite.bore.face import (
    DEFAULT_LINER_LOAD,
    LINER_LOADS,
    face_profile,
    liner_twist_support,
)
from ringsuite.bore.mortar import contact_operator, contact_rotation_operator, contact_rows
from ringsuite.bore.prestress import (
    _memo,
    assemble,
    axial_support_stiffness,
    central_load_terms,
    follower_load_terms,
    load_height_terms,
    state_terms,
)
from ringsuite.bore.result import stress_resultant_rates, stress_resultants
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult

#: The ``bc`` of the in-bore modes' :class:`~ringsuite.modal.result.ModalResult`.
IN_BORE_BC = "in-bore"
#: Rigid-body modes of a ring on a radial foundation (rotation, axial, two tilts).
IN_BORE_RIGID_MODES = 4
#: ... and held axially by the groove too (the rotation about the bore axis).
GROOVE_RIGID_MODES = 1

#: The liner estimate (docs/bore.md, "The liner's stiffness"): grey cast iron, a wall of
#: LINER_WALL, the radial stiffness of a long cylindrical shell under a ring line load.
LINER_E, LINER_NU, LINER_WALL = 110e9, 0.26, 6e-3


def liner_stiffness(bore_diameter: float, E: float = LINER_E, nu: float = LINER_NU,
                    wall: float = LINER_WALL) -> float:
    """Radial stiffness [N/m²] of a long cylindrical liner (radius R = D/2, wall t) under a
    narrow axisymmetric ring line load: k = P/w = 2 (E t / R²) / β, β⁴ = 3 (1 − ν²) / (R t)²
    (the shell as a beam on an elastic foundation, docs/bore.md; a band of the ring's height
    h ≪ 1/β loads it as a line). 8.4e9 N/m² for the default liner of an 89 mm bore."""
    R = 0.5 * float(bore_diameter)
    beta = (3.0 * (1.0 - nu**2) / (R * wall) ** 2) ** 0.25
    return 2.0 * E * wall / (R**2 * beta)


@dataclass(frozen=True)
class InBoreSettings:
    """What the in-bore modes add to the beam (SI).

    Attributes
    ----------
    liner_stiffness : float
        Winkler stiffness of the liner over the contact arcs [N/m²].
    groove_stiffness : float
        Axial line support of the groove's flank [N/m²] (0: none).
    prestress : bool
        Whether the hoop force's geometric stiffness and the loads' stiffness are included.
    """

    liner_stiffness: float
    groove_stiffness: float = 0.0
    prestress: bool = True

    def __post_init__(self) -> None:
        k, g = self.liner_stiffness, self.groove_stiffness
        if not (math.isfinite(k) and k > 0.0):
            raise RingsuiteError(f"in-bore modes need a liner contact stiffness > 0 (N/m^2), "
                                 f"got {k!r} (a rigid liner is a constraint, not modelled)")
        if not (math.isfinite(g) and g >= 0.0):
            raise RingsuiteError(f"groove stiffness must be >= 0 and finite (N/m^2), got {g!r}")

    def to_dict(self) -> dict:
        """``liner_stiffness_N_per_m2``, ``groove_stiffness_N_per_m2``, ``prestress``."""
        return {"liner_stiffness_N_per_m2": self.liner_stiffness,
                "groove_stiffness_N_per_m2": self.groove_stiffness,
                "prestress": self.prestress}


def _touching(inst, installed) -> np.ndarray:
    q = np.interp(inst.ref.angle(inst.mult.quad_s), installed.angle, installed.line_load)
    return q


def contact_foundation(inst, installed, stiffness: float, strip: bool = False
                       ) -> sp.csr_matrix:
    """K_f over the reference beam's DOFs [N/m per DOF] (``installed``: an InstalledRing of
    ``inst``; the contact arcs are where its line load is positive), on the contact point's
    radial motion with the section's Poisson contraction (``contact_operator(...,
    poisson=True)``).

    ``strip``: where the statics rest a flat face on an edge and its installed twist keeps
    it lifted, the Winkler liner's own tangent there, the pressed strip's
    (:func:`~ringsuite.bore.face.lifted_strip`): k c/h_f on the radial motion at the
    strip's centre and k c³/(12 h_f) on the face's rotation
    (:func:`~ringsuite.bore.mortar.contact_rotation_operator`), c from the installed load
    and twist at each point; elsewhere, and without ``strip``, k on the statics' contact
    line (the knife edge where lifted: docs/bore.md, "The lifted face's strip,
    linearised")."""
    m = inst.mult
    q = _touching(inst, installed)
    touching = (q > 0.0).astype(float)
    offset, radial, twist = _quad_offset(inst), np.full(q.size, float(stiffness)), None
    if strip:
        on = lifted_face_strip(inst, installed, stiffness, q)
        if np.any(on.lifted):
            offset = np.where(on.lifted, on.centre, 0.0 if offset is None else offset)
            radial = np.where(on.lifted, on.radial, radial)
            twist = on.twist
    N = _rows_at(inst.ref, m.quad_s, offset, 0.5 * _profile(inst).height)
    Kf = N.T @ sp.diags(radial * m.quad_w * touching) @ N
    if twist is not None:
        phi = _face_rotation(inst.ref, m.quad_s)
        Kf = Kf + phi.T @ sp.diags(twist * m.quad_w * touching) @ phi
    return ((Kf + Kf.T) * 0.5).tocsr()


def lifted_face_strip(inst, installed, stiffness: float, q: np.ndarray | None = None):
    """:func:`~ringsuite.bore.face.lifted_strip` at the contact quadrature points, from the
    installed line load ``q`` [N/m of bore] (default the installed state's) and twist
    (:func:`installed_twist`), kept only where the statics' contact line is on the edge the
    strip presses (``Installation.contact_edge``): where the statics kept the face's middle
    the knife edge stays there."""
    from ringsuite.bore.face import lifted_strip

    m = inst.mult
    q = _touching(inst, installed) if q is None else q
    on = lifted_strip(_profile(inst), np.maximum(q, 0.0), stiffness,
                      installed_twist(inst, installed, m.quad_s)[0])
    edge = np.asarray(inst.contact_edge[:m.quad_s.size])
    keep = on.lifted & (edge == np.sign(on.centre))
    return dataclasses.replace(on, lifted=keep, **{f: np.where(keep, getattr(on, f), 0.0)
                                                   for f in ("width", "centre", "load_line",
                                                             "radial", "twist")})


def _profile(inst):
    """The running face's profile of ``inst``'s ring (memoised on it: the polygon's, once)."""
    profile = inst.__dict__.get("_face_profile")
    if profile is None:
        profile = inst._face_profile = face_profile(inst.ref.model.ring)
    return profile


def _rows_at(ref, s: np.ndarray, offset: np.ndarray | None, half: float) -> sp.csr_matrix:
    """The contact rows (``contact_operator(..., poisson=True)``) at the axial ``offset``
    [m] from the face's middle, one per point (None: 0; ``half`` the face's half-height
    h_f/2 [m]). On the middle and the edges :func:`~ringsuite.bore.mortar.contact_rows`;
    otherwise (the pressed strips' centres, point by point) from the rows at the middle and
    both edges: a face point's radial motion is quadratic in its offset (u + ζ φ and the
    Poisson field's ζ²), so their quadratic interpolation is exact."""
    if offset is None or np.all(np.isin(offset, (-half, 0.0, half))):
        return contact_rows(ref, s, offset, poisson=True)
    x = np.asarray(offset, dtype=float)
    op = None
    for dz, lw in ((-half, x * (x - half) / (2 * half**2)), (0.0, 1.0 - (x / half) ** 2),
                   (half, x * (x + half) / (2 * half**2))):
        part = sp.diags(lw) @ contact_operator(ref, s, True, dz)
        op = part if op is None else op + part
    return op.tocsr()


def _quad_offset(inst) -> np.ndarray | None:
    """The contact line's offset [m] from the face's middle at the quadrature points
    (``Installation.contact_offset``; None for an installation without one)."""
    off = getattr(inst, "contact_offset", None)
    return None if off is None else off[:inst.mult.quad_s.size]


def _tip_offset(inst) -> np.ndarray:
    """... and at the two tips (0 on a closed ring)."""
    off = getattr(inst, "contact_offset", None)
    return np.zeros(2) if off is None or not inst.mult.tips else off[-2:]


def prestress_stiffness(inst, installed, moments: bool = True,
                        liner: str = "central", stiffness: float | None = None,
                        twist: tuple[np.ndarray, np.ndarray] | None = None
                        ) -> sp.csr_matrix:
    """K_G of the installed hoop force (and, with ``moments``, of the installed moments and
    shear forces) plus the load stiffness of the contact line load and of the gas on the
    inner face (a follower pressure).

    ``liner``: ``"central"`` (the liner's load points at the bore's axis from wherever the
    contact point is, its line of action through the shear centre as the section twists:
    the ring in its bore), ``"point"`` (the same from a material point of the face, a knife
    edge whose point twists with the section: the 3D solid's contact line on a section node,
    docs/bore.md "The two lowest modes of the cold case"), ``"patch"`` (the knife edge
    plus the twist stiffness of the liner's patch on the face's profile, :mod:`ringsuite.
    bore.face`: q ρ on a crown of radius ρ, the load rolling through the crown's centre;
    k h_f²/12 on a flat face; ``stiffness`` [N/m²] the liner's, default the bore's, None
    on a rigid liner; ``twist`` [rad], the face's turn at the quadrature points and the two
    tips, default the installed state's twist: where the turned face has lost its patch,
    the knife edge alone, :func:`~ringsuite.bore.face.liner_twist_support`) or
    ``"dead"`` (fixed in direction at material points of the face: the 3D solid check's
    prescribed load).
    """
    if installed.displacement is None:
        raise RingsuiteError("the installed state carries no displacement (solve it with "
                             "Installation.solve)")
    if liner not in LINER_LOADS:
        raise RingsuiteError(f"liner load must be one of {', '.join(LINER_LOADS)}, "
                             f"got {liner!r}")
    ref, m = inst.ref, inst.mult
    sec, geo, R = ref.model.ring.section, ref.geometry, ref.radius
    s, w = m.quad_s, m.quad_w * R / (0.5 * inst.diameter)      # centroid-length weights
    x = installed.displacement
    terms = state_terms(ref, s, w, stress_resultants(inst, s, x),
                        stress_resultant_rates(inst, s, x), moments)
    F = np.maximum(_touching(inst, installed), 0.0) * 0.5 * inst.diameter / R
    ends = np.array([0.0, ref.model.ring.length])
    P = np.asarray(installed.tip_forces, dtype=float)
    eta_c, zeta_c = geo.outer - sec.y_alpha, geo.z_contact - sec.z_alpha
    q_off = _quad_offset(inst)
    for at, wt, load, off in ((s, w, F, np.zeros(s.size) if q_off is None else q_off),
                              (ends, np.ones(2), P, _tip_offset(inst))):   # and the tips
        for dz in np.unique(off):                # at the contact line: a flat face's edge
            part = np.where(off == dz, load, 0.0)
            if np.any(part):
                if liner != "dead":
                    terms += central_load_terms(ref, at, wt, part, eta_c, zeta_c + dz,
                                                R + geo.outer)
                terms += load_height_terms(ref, at, wt, -part, eta_c, zeta_c + dz,
                                           twist=liner != "central")
    if liner == "patch":
        terms += _patch_terms(inst, installed, s, w, F, P, stiffness, twist)
    p = installed.bore.gas_pressure
    if p:
        eta_g, zeta_g = geo.gas_offset - sec.y_alpha, geo.gas_axial(R) - sec.z_alpha
        terms += follower_load_terms(ref, s, w, p * geo.gas_height, eta_g, zeta_g)
        g = np.full(s.size, p * geo.gas_height * (R + geo.gas_offset) / R)
        terms += load_height_terms(ref, s, w, g, eta_g, zeta_g, twist=False)
    K = assemble(terms)
    return K.tocsr()


def _patch_terms(inst, installed, s, w, F, P, stiffness: float | None,
                 twist: tuple[np.ndarray, np.ndarray] | None) -> list:
    """The liner patch's twist support (``liner="patch"``): ½ ∫ K_t φ_f² dℓ over the contact
    arcs and P ρ at the pressing tips that roll (:func:`liner_patch`). φ_f is the face's
    rotation, the section's twist plus the face's anticlastic turn ν η_c κ_op
    (:func:`~ringsuite.bore.mortar.contact_rotation_operator`; docs/bore.md, "The flat
    face's residual")."""
    Kt, tips = liner_patch(inst, installed, stiffness, twist, F, P)
    ref = inst.ref
    phi = _face_rotation(ref, s)                     # the face's: φ + ν η_c κ_op
    terms = [(phi, w * Kt, phi)]
    if np.any(tips):
        ends = np.array([0.0, ref.model.ring.length])
        tip = _face_rotation(ref, ends)
        terms.append((tip, tips, tip))
    return terms


def _face_rotation(ref, s: np.ndarray):
    """:func:`~ringsuite.bore.mortar.contact_rotation_operator`, memoised per discretisation
    and ``s`` as the other operators of K_σ (:func:`ringsuite.bore.prestress.point_motion`):
    a new operator each solve made :func:`~ringsuite.bore.prestress.assemble` rebuild its
    layout (the installed state with the patch 56 ms against 38 ms, bench ring)."""
    geo, ring = ref.geometry, ref.model.ring
    sec = ring.section
    key = ("face rotation", float(ring.material.nu), float(geo.outer), float(geo.z_contact),
           *(float(getattr(sec, a)) for a in ("area", "Iyy", "Izz", "Iyz", "Iyyy", "Iyyz",
                                              "Iyzz", "Izzz")))
    return _memo(ref, s, key, lambda: contact_rotation_operator(ref, s))


def liner_patch(inst, installed, stiffness: float | None = None,
                twist: tuple[np.ndarray, np.ndarray] | None = None,
                F: np.ndarray | None = None, P: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """(K_t per centroid length [N·m/m] at the contact quadrature points, the tips' P ρ
    [N·m]): the liner patch's twist support (:func:`~ringsuite.bore.face.
    liner_twist_support`; F ρ per centroid length on a crown), and P ρ at a pressing tip of
    a crowned face while its contact stays on the crown, ρ |φ| inside the face (the point
    force rolls on the crown; a flat face's tip keeps the knife edge). ``stiffness`` None:
    the bore's (None on a rigid liner); ``twist``: (φ at the quadrature points, φ at the
    tips) [rad], default :func:`installed_twist`; ``F``, ``P`` the contact loads (default
    the installed state's)."""
    k = stiffness if stiffness is not None else installed.bore.contact_stiffness
    ref, m = inst.ref, inst.mult
    scale = 0.5 * inst.diameter / ref.radius                    # bore length per s
    if F is None:
        F = np.maximum(_touching(inst, installed), 0.0) * scale
    if P is None:
        P = np.asarray(installed.tip_forces, dtype=float)
    profile = _profile(inst)
    phi_s, phi_t = installed_twist(inst, installed, m.quad_s) if twist is None else twist
    Kt = liner_twist_support(profile, F / scale, k, phi_s) * scale
    rho = profile.crown_radius
    tips = np.zeros(2)
    if np.isfinite(rho) and np.any(P):
        z0 = float(profile.z[np.argmin(profile.gap)])
        room = min(z0 - profile.z[0], profile.z[-1] - z0)
        tips = P * rho * (rho * np.abs(phi_t) <= room)
    return Kt, tips


def installed_twist(inst, installed, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The installed state's twist [rad] at the arc lengths ``s`` and at the two tips (from
    its 0.25° samples; the tips are the first and last sample of a split ring)."""
    tw = np.asarray(installed.twist, dtype=float)
    return np.interp(inst.ref.angle(s), installed.angle, tw), tw[[0, -1]]


def groove_support(inst, stiffness: float) -> sp.csr_matrix:
    """The groove's lower flank as an axial line support at the section's radial middle."""
    ref, m = inst.ref, inst.mult
    y_mid = 0.5 * (ref.geometry.outer - ref.geometry.inner)
    return axial_support_stiffness(ref, m.quad_s, m.quad_w * ref.radius / (0.5 * inst.diameter),
                                   stiffness, y_mid)


def in_bore_modes(inst, installed, n_modes: int = 10, stiffness: float | None = None,
                  groove_stiffness: float = 0.0, prestress: bool = True,
                  liner: str = DEFAULT_LINER_LOAD) -> ModalResult:
    """The lowest ``n_modes`` elastic modes of the ring installed as ``installed``.

    ``stiffness`` [N/m²]: the liner's, default the bore's contact stiffness;
    ``groove_stiffness`` [N/m²]: the groove's axial support (0: none); ``prestress``: the
    hoop force's geometric stiffness and the loads' stiffness; ``liner``: how the contact
    load follows the twisting section (:func:`prestress_stiffness`: ``"patch"``, the
    default, the liner's patch on the face's profile: a crown rolls, a lifted flat face
    rests on its pressed strip (:func:`contact_foundation`); ``"central"``, the
    line of action through the shear centre; ``"point"``, the 3D solid's knife edge on its
    contact line).

    Raises
    ------
    RingsuiteError
        Without a finite liner stiffness (a rigid liner is a constraint, not modelled).
    """
    k = stiffness if stiffness is not None else installed.bore.contact_stiffness
    if k is None:
        raise RingsuiteError("in-bore modes need the liner's contact stiffness (N/m^2): the "
                             "bore's liner is rigid (a constraint, not modelled); give it, or "
                             "liner_stiffness(D), the cast-iron estimate")
    if liner not in LINER_LOADS:
        raise RingsuiteError(f"liner load must be one of {', '.join(LINER_LOADS)}, "
                             f"got {liner!r}")
    settings = InBoreSettings(math.nan if k is None else float(k), float(groove_stiffness),
                              bool(prestress))
    inst.use_line_of(installed)      # the contact line it rests on (a flat face's edge)
    model = inst.ref.model
    # the liner's own tangent: on a lifted flat face the pressed strip's (with the patch)
    Kf = contact_foundation(inst, installed, settings.liner_stiffness,
                            strip=liner == "patch")
    K = model.K + Kf
    if settings.prestress:
        K = K + prestress_stiffness(inst, installed, liner=liner,
                                    stiffness=settings.liner_stiffness)
    rigid = IN_BORE_RIGID_MODES
    held = []
    if settings.groove_stiffness > 0.0:
        K = K + groove_support(inst, settings.groove_stiffness)
        rigid = GROOVE_RIGID_MODES
    elif holds_mean_plane(settings.prestress, settings.groove_stiffness):
        # the held motions (axial, the two tilts) carry the pre-stress's energy (the liner's
        # load points at the axis, not into the ring's plane: a tilt is unstable); without
        # the groove's stiffness the groove holds the ring's mean plane, R₃ᵀ M x = 0
        held.append(inst.MR4[:, 1:].T)
        rigid = GROOVE_RIGID_MODES
    else:
        rigid = _free_rigid_motions(inst, K, model.M)
    tips = np.flatnonzero(np.asarray(installed.tip_forces) > 0.0)
    if tips.size:   # a tip pressing on the liner is a point contact, as in the statics
        ends = np.array([0.0, model.ring.length])[tips]
        held.append(contact_rows(inst.ref, ends, _tip_offset(inst)[tips],
                                 poisson=True).toarray())
    M, T = model.M, model.T
    if held:
        Tp, _ = _elimination(np.vstack(held), model.disc.ndof)
        K, M, T = Tp.T @ K @ Tp, Tp.T @ M @ Tp, T @ Tp
    on_liner = dataclasses.replace(model, K=((K + K.T) * 0.5).tocsr(),
                                   M=((M + M.T) * 0.5).tocsr(), T=T.tocsr(), K_foundation=Kf)
    try:
        result = solve_modes(on_liner, n_modes, rigid_modes=rigid)
    except RingsuiteError:
        _refuse_unstable(on_liner, rigid, settings)
        raise
    # the bore holds the ring, not the reference beam's free-free ends: said so in the
    # summary, the figures' titles and the JSON (they read "free-free" before)
    return dataclasses.replace(result, bc=IN_BORE_BC)


def holds_mean_plane(prestress: bool, groove_stiffness: float) -> bool:
    """Whether the in-bore modes hold the ring's mean plane (axial, the two tilts) by
    elimination: with the pre-stress and without the groove's stiffness. Those three rows
    are dense in the beam's DOF, so is the reduced stiffness (its memory is counted by
    :func:`ringsuite.resources.estimates.in_bore_bytes` with ``dense``)."""
    return bool(prestress) and not groove_stiffness > 0.0


def _free_rigid_motions(inst, K: sp.spmatrix, M: sp.spmatrix) -> int:
    """How many of the ring's four motions a radial liner alone leaves free (rotation,
    axial, two tilts; :attr:`Installation.R4`) under ``K``, without the groove and the
    pre-stress: a contact line or a pressed strip off the centroid's plane holds the two
    tilts elastically (a tilt Ω moves a point ζ off that plane radially by ζ Ω·e_θ), so
    2 on a lifted flat face, 4 on a symmetric one. A motion is free where its Rayleigh
    quotient is at the round-off of K (its entries' 1e-12 relative), not a stiffness."""
    import scipy.linalg

    R = inst.R4
    lam = scipy.linalg.eigh(R.T @ (K @ R), R.T @ (M @ R), eigvals_only=True)
    scale = float(np.max(np.abs(K.diagonal()) / np.abs(M.diagonal())))
    return int(np.sum(np.abs(lam) <= 1e-10 * scale))


#: Above this many DOF the instability check's lowest eigenvalues come from a sparse
#: shift-invert solve, not a dense one (16 n² bytes: 64 MB at 2 000 DOF).
UNSTABLE_DENSE_LIMIT = 2000


def lowest_eigenvalues(K, M, k: int, shift: float) -> np.ndarray:
    """The ``k`` lowest ω² [rad²/s²] of an indefinite sparse pencil (K, M): dense up to
    :data:`UNSTABLE_DENSE_LIMIT` DOF, else shift-invert Lanczos about σ = −``shift``
    (ω_s² > 0, the model's shift scale), which finds first every negative ω² within
    (−2 ω_s², 0): they lie nearer σ than the rigid modes' 0."""
    n = K.shape[0]
    if n <= UNSTABLE_DENSE_LIMIT:
        import scipy.linalg as la

        return la.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, k - 1])
    import scipy.sparse.linalg as spla

    lam = spla.eigsh(K.tocsc(), k=k, M=M.tocsc(), sigma=-shift, which="LM",
                     return_eigenvectors=False, v0=np.ones(n))
    return np.sort(lam)


def _refuse_unstable(model, rigid: int, settings: InBoreSettings) -> None:
    """Raise a clear error when the pre-stressed ring has a negative ω² (it buckles)."""
    from ringsuite.beam.modes import shift_scale

    lam = lowest_eigenvalues(model.K, model.M, rigid + 2, shift_scale(model))
    scale = abs(lam[-1])
    negative = lam[lam < -1e-6 * scale]
    if negative.size:
        f = math.sqrt(-negative[0]) / (2.0 * math.pi)
        hint = ("give the groove's axial support (--groove-stiffness / groove_stiffness)"
                if settings.groove_stiffness == 0.0 else "the groove's support is too soft")
        raise RingsuiteError(
            f"the installed ring is unstable in the bore: {negative.size} mode(s) with "
            f"ω² < 0 (the lowest at {f:.3g}i Hz; the installed hoop force and moments buckle "
            f"it out of plane without axial support); {hint}, or leave out the pre-stress "
            "(--no-prestress)")
