"""Curved beam model versus the 3D solid: the same ring, modes paired by MAC.

Both models see the same section polygon, centroid radius, gap, E, ρ and the
same shear modulus: the beam is built with ``G = E/2(1+ν)`` (what 3D
elasticity implies), not the paper's quoted 69.8 GPa, unless told otherwise.

Pairing. Both models reduce their modes to the section centroid line
(:class:`ringsuite.modal.fractions.CentroidLine`): the solid by area means over each
section (:func:`ringsuite.solid.modes.centroid_line`), the beam by moving its
shear-centre fields to the centroid (:func:`ringsuite.beam.modes.beam_centroid_line`;
u_C = u − z_α φ, w_C = w + y_α φ, docs/asymmetric_sections.md, "Kinematics"),
here sampled at the solid's node stations. Both are stacked as (u, v, w, r_g φ) with
r_g = √(I_p/A) the section's polar radius of gyration (so that the twist enters the MAC
with its kinetic-energy weight). Each beam mode is paired with the solid mode of largest
MAC. The kinetic shares of both are their results' ``fractions``. A closed ring's modes
come in degenerate pairs (cos nθ / sin nθ) whose basis each eigensolver picks at will:
there the beam mode meets the solid pair as a subspace (:func:`pair_modes`), and the MAC
reported is its share in the pair's span.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import beam_centroid_line, solve_modes
from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.materials import Material
from ringsuite.modal.fractions import CentroidLine
from ringsuite.modal.mac import degenerate_groups, mac, subspace_mac
from ringsuite.modal.result import ModalResult
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.modes import solid_modes
from ringsuite.solid.refine import converged_modes


@dataclass(frozen=True)
class ModePairs:
    """Beam modes paired with solid modes.

    Attributes
    ----------
    beam_hz : ndarray (k,)
        Beam frequencies [Hz], lowest first.
    beam_kinds : tuple of str
        ``in-plane`` / ``out-of-plane`` of each beam mode.
    solid_index : ndarray (k,)
        Index of the paired solid mode (0-based, among the solid's elastic modes).
    solid_hz : ndarray (k,)
        Frequency of the paired solid mode [Hz].
    mac : ndarray (k,)
        MAC of each pair [-].
    mac_matrix : ndarray (k, n_solid)
        All beam-vs-solid MAC values.
    radius : float
        Centroid radius both models used [m].
    beam : ModalResult
        The beam solution (its ``fractions``: kinetic shares of the centroid line, by the
        same formula as the solid's, so the plane coupling of both can be compared).
    solid : ModalResult
        The solid solution.
    solid_error_hz : ndarray (k,) or None
        Estimated |f − f_exact| of each paired solid frequency [Hz]
        (:func:`ringsuite.solid.refine.converged_modes`; None when the solid was solved on
        one mesh only).
    solid_estimate : dict or None
        The solid's refinement ladder and stop reason
        (:meth:`ringsuite.solid.refine.ConvergedModes.estimate_dict`), or None.
    """

    beam_hz: np.ndarray
    beam_kinds: tuple
    solid_index: np.ndarray
    solid_hz: np.ndarray
    mac: np.ndarray
    mac_matrix: np.ndarray
    radius: float
    beam: ModalResult
    solid: ModalResult
    solid_error_hz: np.ndarray | None = None
    solid_estimate: dict | None = None

    @property
    def solid_relative_error(self) -> np.ndarray | None:
        """Estimated relative error of each paired solid frequency [-], or None."""
        return None if self.solid_error_hz is None else self.solid_error_hz / self.solid_hz

    @property
    def difference(self) -> np.ndarray:
        """Beam / solid − 1 of each pair [-]."""
        return self.beam_hz / self.solid_hz - 1.0

    def first_of_each_plane(self, n: int = 3) -> np.ndarray:
        """Indices of the first ``n`` beam modes of each plane (in-plane first)."""
        kinds = np.asarray(self.beam_kinds)
        return np.concatenate([np.flatnonzero(kinds == k)[:n]
                               for k in ("in-plane", "out-of-plane")])

    def rows(self) -> list[tuple]:
        """(mode, kind, beam Hz, solid mode, solid Hz, difference, MAC) per beam mode."""
        return [(i + 1, k, float(fb), int(j) + 1, float(fs), float(d), float(m))
                for i, (k, fb, j, fs, d, m) in enumerate(zip(
                    self.beam_kinds, self.beam_hz, self.solid_index, self.solid_hz,
                    self.difference, self.mac, strict=True))]

    def pair_records(self) -> list[dict]:
        """One JSON record per pair: ``mode``, ``kind``, ``beam_hz``, ``solid_mode``,
        ``solid_hz``, ``difference``, ``mac`` (and ``solid_error_hz``,
        ``solid_relative_error`` when the solid was refined): the ``pairs`` of ``ringsuite
        compare --json``."""
        est = self.solid_relative_error
        return [{"mode": i, "kind": k, "beam_hz": fb, "solid_mode": j, "solid_hz": fs,
                 "difference": d, "mac": m,
                 **({} if est is None else {"solid_error_hz": float(self.solid_error_hz[n]),
                                            "solid_relative_error": float(est[n])})}
                for n, (i, k, fb, j, fs, d, m) in enumerate(self.rows())]

    def to_dict(self) -> dict:
        """``radius_m``, ``solid_n_dof``, ``pairs`` (:meth:`pair_records`) and the solid's
        ``solid_error_estimate`` when it was refined."""
        return {"radius_m": self.radius, "solid_n_dof": int(self.solid.n_dof),
                "pairs": self.pair_records(),
                **({} if self.solid_estimate is None
                   else {"solid_error_estimate": self.solid_estimate})}

    def summary(self) -> str:
        """The pairs as the table :meth:`to_markdown` prints."""
        return self.to_markdown()

    def __repr__(self) -> str:
        worst = float(np.max(np.abs(self.difference), initial=0.0))
        return (f"ModePairs({self.beam_hz.size} beam modes paired with the solid's "
                f"({self.solid.n_dof} DOF): largest |beam - solid| {100 * worst:.3g} %, "
                f"least MAC {float(np.min(self.mac, initial=1.0)):.3f})")

    def to_markdown(self) -> str:
        """The pairs as a Markdown table (with the solid's error estimate when known)."""
        est = self.solid_relative_error
        head = "| beam mode | kind | beam [Hz] | solid mode | solid [Hz] |"
        rule = "|---|---|---|---|---|"
        if est is not None:
            head, rule = head + " solid ± (est.) |", rule + "---|"
        lines = [head + " beam − solid | MAC |", rule + "---|---|"]
        for n, (i, k, fb, j, fs, d, m) in enumerate(self.rows()):
            e = "" if est is None else f" {100 * est[n]:.3f} % |"
            lines.append(f"| {i} | {k} | {fb:.3f} | {j} | {fs:.3f} |{e} {100 * d:+.3f} % | "
                         f"{m:.4f} |")
        return "\n".join(lines)


def beam_ring(section: Section, radius: float | None, gap: float | None,
              material: Material | None = None, props=None, free_shape=None) -> Ring:
    """The beam :class:`Ring` of a section, with G = E/2(1+ν) of ``material``.

    ``radius`` is the centroid radius; ``props`` (a
    :class:`ringsuite.section.SectionProperties`) skips the section analysis; with
    ``free_shape`` (a :class:`~ringsuite.free_shape.FreeShape`; ``radius`` and ``gap``
    None) the ring along that free centroid line.
    """
    mat = material or Material()
    beam_mat = Material(E=mat.E, G=mat.G_isotropic, rho=mat.rho, nu=mat.nu)
    return Ring.from_section(section, radius, gap, material=beam_mat, properties=props,
                             free_shape=free_shape)


def pair_modes(beam_line: CentroidLine, solid_line: CentroidLine,
               solid_hz: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """MAC matrix and best solid match of each beam mode.

    ``beam_line`` sampled at the stations of ``solid_line`` (the centroid line of both).
    Without ``solid_hz`` each beam mode takes the solid mode of largest MAC. With the
    solid's frequencies (ascending, [Hz]) its degenerate sets
    (:func:`ringsuite.modal.mac.degenerate_groups`: the closed ring's cos nθ / sin nθ
    pairs, whose basis is the eigensolver's arbitrary choice) are compared as subspaces:
    each beam mode takes the set of largest :func:`~ringsuite.modal.mac.subspace_mac`, the
    beam modes that take one set get its members in order (the first the lower one), and
    the MAC reported for the pair is the subspace MAC. Simple modes pair as before.

    Returns
    -------
    tuple
        (mac_matrix (k, n_solid) mode by mode, best solid index (k,), MAC of each pair (k,)).
    """
    if beam_line.s.shape != solid_line.s.shape or not np.allclose(beam_line.s, solid_line.s):
        raise RingsuiteError("pair the modes on the same stations (sample the beam at the "
                             "solid's)")
    rg = math.sqrt(solid_line.polar_moment / solid_line.area)
    a = np.stack([beam_line.u, beam_line.v, beam_line.w, rg * beam_line.phi], axis=1)
    b = np.stack([solid_line.u, solid_line.v, solid_line.w, rg * solid_line.phi], axis=1)
    m = mac(a, b)
    if solid_hz is None:
        best = np.argmax(m, axis=1)
        return m, best, m[np.arange(len(best)), best]
    groups = degenerate_groups(solid_hz)
    sub = subspace_mac(a, b, groups)
    choice = np.argmax(sub, axis=1)
    best = np.empty(len(choice), dtype=int)
    for j in np.unique(choice):
        takers, members = np.flatnonzero(choice == j), groups[j]
        for r, i in enumerate(takers):  # surplus takers: the member of largest MAC
            best[i] = members[r] if r < len(members) else members[np.argmax(m[i, members])]
    return m, best, sub[np.arange(len(choice)), choice]


@checked_call
def compare_beam_solid(
    section: Section,
    radius: float | None,
    gap: float | None,
    bc: str = "free-free",
    n_beam: int = 6,
    n_solid: int | None = None,
    material: Material | None = None,
    props=None,
    beam_n: int | None = None,
    clamp_arc: float | None = None,
    estimate: bool = False,
    tol: float | None = None,
    shear: bool | None = None,
    free_shape=None,
    **solid_kwargs,
) -> ModePairs:
    """Solve the curved beam model and the 3D solid of one ring and pair their modes.

    Parameters
    ----------
    section : Section
        Section polygon [m].
    radius : float or None
        CENTROID radius [m] (None with ``free_shape``).
    gap : float or None
        Gap arc length at the centroid radius [m] (None with ``free_shape``).
    bc : {"free-free", "clamped-free", "closed"}
        (closed: ``gap`` 0, the closed ring of both models)
    n_beam : int
        Beam modes to pair.
    n_solid : int, optional
        Solid modes to search (default ``n_beam + 4``).
    material : Material, optional
        E, ν, ρ of both; the beam's G is E/2(1+ν).
    props : SectionProperties, optional
        Precomputed section properties.
    beam_n : int, optional
        Beam elements (default of the hermite5 discretisation).
    clamp_arc : float, optional
        Clamped arc length [m] (clamped-free) of both models: the beam's rigid arc clamp
        and the solid's fixed nodes at arc coordinate ≤ ``clamp_arc``.
    estimate : bool
        Solve the solid through :func:`ringsuite.solid.refine.converged_modes` (the preset
        and the two rungs below it) and report its error estimate per paired mode.
    tol : float, optional
        Relative tolerance of the solid [-]: climb the preset ladder until every
        estimate is below it (implies ``estimate``).
    shear : bool, optional
        The beam with transverse shear deformation (Timoshenko-type, the section's
        shear areas; :func:`ringsuite.beam.model.build_model`; default: on wherever it can
        be built, :func:`ringsuite.beam.model.resolve_shear`).
    free_shape : FreeShape, optional
        The ring's free centroid line (:mod:`ringsuite.free_shape`): both models follow
        it (the beam's κ(s), the solid swept along it, :func:`ringsuite.solid.mesh.
        station_frames`) and are paired on its arc length and frame.
    **solid_kwargs
        Passed to :func:`ringsuite.solid.modes.solid_modes` (``mesh``, ``size``, ``n_arc``, ...)
        or, with an estimate, to :func:`ringsuite.solid.refine.converged_modes` (``mesh``,
        ``max_dof``, ``progress``, ...).
    """
    if n_beam < 1:
        raise RingsuiteError(f"n_beam must be >= 1, got {n_beam}")
    mat = material or Material()
    ring = beam_ring(section, radius, gap, mat, props, free_shape)
    if clamp_arc is not None:
        solid_kwargs["clamp_arc"] = clamp_arc
    k_solid = n_solid or n_beam + 4
    err_all = est_dict = None
    if estimate or tol is not None:
        conv = converged_modes(ring, bc, k_solid, tol=tol, **solid_kwargs)
        solid, err_all, est_dict = conv.result, conv.error_estimate_hz, conv.estimate_dict()
    else:
        solid = solid_modes(ring, bc, k_solid, **solid_kwargs)
    return pair_with_solid(ring, bc, solid, n_beam, beam_n=beam_n, clamp_arc=clamp_arc,
                           shear=shear, solid_error_hz=err_all, solid_estimate=est_dict)


def pair_with_solid(ring: Ring, bc: str, solid: ModalResult, n_beam: int = 6, *,
                    beam_n: int | None = None, clamp_arc: float | None = None,
                    shear: bool | None = None, solid_error_hz: np.ndarray | None = None,
                    solid_estimate: dict | None = None) -> ModePairs:
    """Solve the curved beam of ``ring`` and pair its modes with a solved solid's.

    ``ring`` is the beam's ring (:func:`beam_ring`); ``solid`` the solid of the same ring,
    boundary condition and clamp; ``solid_error_hz`` its error estimate per solid mode
    (all of them), ``solid_estimate`` its ladder. Other arguments as for
    :func:`compare_beam_solid`; one solid serves several beam models this way.
    """
    beam = solve_modes(build_model(ring, bc, "curved", "hermite5", beam_n,
                                   clamp_arc=clamp_arc, shear=shear), n_beam)
    sl = solid.centroid_line
    on_solid = beam_centroid_line(beam.extras.model, beam.shapes, sl.s, sl.weights)
    m, best, best_mac = pair_modes(on_solid, sl, solid.frequencies_hz)
    return ModePairs(beam_hz=beam.frequencies_hz, beam_kinds=tuple(beam.kinds),
                     solid_index=best, solid_hz=solid.frequencies_hz[best], mac=best_mac,
                     mac_matrix=m, radius=float(ring.radius), beam=beam, solid=solid,
                     solid_error_hz=None if solid_error_hz is None
                     else np.asarray(solid_error_hz)[best],
                     solid_estimate=solid_estimate)


@dataclass(frozen=True, eq=False)
class InBoreComparison:
    """The installed beam beside the installed 3D solid (``compare --in-bore``, the
    ``beam_vs_solid`` kind's ``in_bore`` cases; SI).

    Attributes
    ----------
    pairs : ModePairs
        The beam's in-bore modes paired by MAC with the solid's (no solid error estimate:
        one mesh).
    installation : Installation
        The beam's installation (G = E/2(1+ν), the solid's).
    installed : InstalledRing
        The installed state both vibrate about.
    contact : str
        Where the solid meets the liner (``face`` or ``line``).
    groove_stiffness : float
        The groove's axial support [N/m²] (0: the mean plane held).
    prestress : bool
        Whether the pre-stress and the loads' stiffness are in both.
    liner_load : str
        The beam's liner load as the section twists (:func:`beam_liner_load`).
    not_like_for_like : tuple of str
        What differs between the two models beyond the beam's own error, one sentence
        each (:func:`not_like_for_like`); empty where they are like for like.
    """

    pairs: ModePairs
    installation: object
    installed: object
    contact: str
    groove_stiffness: float
    prestress: bool
    liner_load: str = ""
    not_like_for_like: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        """The pairs (:meth:`ModePairs.to_dict`), the settings and the installed state
        (without its sampled curves)."""
        return {**self.pairs.to_dict(), "contact": self.contact,
                "groove_stiffness_N_per_m2": self.groove_stiffness, "prestress": self.prestress,
                "liner_load": self.liner_load,
                "not_like_for_like": list(self.not_like_for_like),
                "installed": {k: v for k, v in self.installed.to_dict().items()
                              if k != "curves"}}

    def summary(self) -> str:
        """The installed state's summary, what is not like for like, the pairs' table."""
        differs = "".join(f"not like for like: {line}\n" for line in self.not_like_for_like)
        return f"{self.installed.summary()}\n{differs}{self.pairs.to_markdown()}"

    def __repr__(self) -> str:
        return (f"InBoreComparison({self.installed!r}, liner on the solid's {self.contact}; "
                f"{self.pairs!r})")


def beam_liner_load(contact: str, liner: str | None = None) -> str:
    """The beam's liner load beside the solid on ``contact``: ``liner`` when given, else
    the like-for-like model: ``point`` (a knife edge, as the solid's contact line on a
    section node) for ``line``, the beam's default (the face's patch) for ``face``."""
    from ringsuite.bore.face import DEFAULT_LINER_LOAD

    if liner:
        return liner
    return "point" if contact == "line" else DEFAULT_LINER_LOAD


def compare_in_bore(ring: Ring, bore, n_modes: int, *, spec, groove_stiffness: float = 0.0,
                    prestress: bool = True, contact: str = "face", liner: str | None = None,
                    shear: bool | None = None, memory=None) -> InBoreComparison:
    """Install ``ring`` in ``bore`` (a :class:`~ringsuite.bore.bore.Bore` with its liner
    stiffness) by the beam with G = E/2(1+ν), solve the beam's ``n_modes`` in-bore modes
    (:func:`ringsuite.bore.modes.in_bore_modes`) and the solid's on mesh ``spec``
    (:func:`ringsuite.bore.solid_modes.solid_in_bore_modes`, the liner on ``contact``, its
    ``memory`` budget), and pair them by MAC as the free modes (:func:`pair_modes`)."""
    from ringsuite.bore.install import Installation
    from ringsuite.bore.modes import in_bore_modes
    from ringsuite.bore.solid_modes import solid_in_bore_modes

    mat = ring.material
    ring = ring.with_material(Material(E=mat.E, G=mat.G_isotropic, rho=mat.rho, nu=mat.nu))
    inst = Installation(ring, bore.diameter, shear=shear)
    # the installed state to second order with the groove's support the modes have (the
    # contact state alone without the pre-stress; docs/bore.md, "The second-order twist")
    beam_liner = beam_liner_load(contact, liner)
    state = inst.solve(bore, groove_stiffness=groove_stiffness, second_order=prestress,
                       liner=beam_liner)
    solid = solid_in_bore_modes(inst, state, n_modes + 4, spec=spec,
                                groove_stiffness=groove_stiffness, prestress=prestress,
                                contact=contact, memory=memory)
    beam = in_bore_modes(inst, state, n_modes, groove_stiffness=groove_stiffness,
                         prestress=prestress, liner=beam_liner)
    sl = solid.centroid_line
    on_solid = beam_centroid_line(beam.extras.model, beam.shapes, sl.s, sl.weights)
    m, best, best_mac = pair_modes(on_solid, sl, solid.frequencies_hz)
    pairs = ModePairs(beam_hz=beam.frequencies_hz, beam_kinds=tuple(beam.kinds),
                      solid_index=best, solid_hz=solid.frequencies_hz[best], mac=best_mac,
                      mac_matrix=m, radius=float(inst.ref.radius), beam=beam, solid=solid)
    differs = not_like_for_like(inst, state, contact, beam_liner, groove_stiffness,
                                bore.contact_stiffness, prestress)
    return InBoreComparison(pairs, inst, state, contact, float(groove_stiffness),
                            bool(prestress), beam_liner, differs)


def not_like_for_like(inst, installed, contact: str, liner: str, groove_stiffness: float,
                      stiffness: float | None, prestress: bool) -> tuple[str, ...]:
    """What differs between the beam's and the solid's in-bore models beyond the beam's
    own error, one sentence each: a beam liner load ``liner`` that is not the solid
    ``contact``'s like-for-like one, and what the solid's model has that the beam's has
    not (:func:`ringsuite.bore.solid_modes.unlike_beam`). Printed by ``compare --in-bore``,
    stored by the ``beam_vs_solid`` kind, shown by its report."""
    from ringsuite.bore.solid_modes import unlike_beam

    out = []
    if liner != beam_liner_load(contact):
        out.append(f"the beam's liner load {liner} beside the solid's {contact} contact (like "
                   f"for like: {beam_liner_load(contact)}; the differences include the two "
                   "liner models)")
    return (*out, *unlike_beam(inst, installed, contact, groove_stiffness, stiffness,
                               prestress))
