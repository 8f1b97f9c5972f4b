"""What an installed ring is: :class:`InstalledRing`, recovered from the contact solution."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.strain_operators import STRAINS, beam_coefficients, strain_measures
from ringsuite.bore.contact import ROUND_OFF
from ringsuite.bore.mortar import contact_operator

#: Angular step of the sampled results [deg].
STEP_DEG = 0.25


@dataclass(frozen=True, eq=False)
class InstalledRing:
    """The ring closed into its bore (SI; angles from the gap's centre).

    Attributes
    ----------
    bore : Bore
    angle : numpy.ndarray
        Sample angles θ [rad] over the ring's material, every :data:`STEP_DEG`.
    line_load : numpy.ndarray
        Contact line load q(θ) ≥ 0 [N/m of bore].
    gap : numpy.ndarray
        Radial clearance between the running face and the bore [m] (< 0: pressed into an
        elastic liner).
    moment : numpy.ndarray
        In-plane bending moment [N·m], positive closing the ring.
    twist : numpy.ndarray
        Section twist φ [rad] (right-handed about the tangent): to second order, with the
        installed pre-stress (``twist_order`` says which; docs/bore.md, "The second-order
        twist").
    tip_forces : tuple of float
        Concentrated contact forces at the two tips [N] (0, 0 for a closed ring).
    light_gaps : tuple of (float, float, float)
        Arcs out of contact: (from [rad], to [rad], largest gap [m]).
    closed_gap : float
        Tip-to-tip chord on the running face, installed [m] (0 for a closed ring).
    tangential_force : float
        Ft: equal and opposite tip forces along the gap chord that close the free ring to
        the reference closed gap [N] (ISO 6621; nan for a closed ring).
    p0 : float
        Nominal contact pressure 2 Ft / (D h) [Pa].
    max_stress : float
        Largest bending stress |σ| over the section's fibres [Pa].
    max_stress_angle : float
        Where [rad].
    translation : tuple of float
        The ring's rigid translation (x along the gap's centre, y) [m].
    swaps : int
        Principal pivots of the contact solve.
    timings_s : dict
        ``setup`` (model, multipliers, compliance) and ``solve`` [s].
    contact_geometry : str
        ``polygon`` or ``equivalent rectangle`` (where the contact line and gas act).
    displacement : numpy.ndarray or None
        The installed displacement from the reference circle over its beam's DOFs [m, rad]
        (the linear state: the in-bore modes and the second-order twist are linearised
        about it).
    linear_twist : numpy.ndarray
        The linear twist φ [rad] (without the pre-stress; what the 3D solid check compares).
    twist_order : str
        ``"second order"`` (``twist`` with the pre-stress) or ``"linear"`` (``twist`` is
        the linear one: solved with ``second_order=False``).
    eversion_load_factor : float
        Λ [-]: the installed pre-stress times Λ is the ring's first eversion (or
        out-of-plane buckling) load, held on its contact (> 1; inf if none; nan with
        ``second_order=False``).
    contact_line_m : numpy.ndarray
        Axial offset [m] of the statics' contact line from the running face's middle at
        the sample angles: 0, or ±h_f/2 where a flat face rests on its upper (+) or lower
        (−) edge (docs/bore.md, "The flat face rests on an edge").
    contact_edge : numpy.ndarray
        The same as −1, 0, +1 at the contact quadrature points, then the tips
        (``Installation.contact_edge``; what ``Installation.use_line_of`` restores).
    twist_resolution : float
        The smallest twist [rad] the solve resolves (:func:`_twist_floor`): a twist below
        it is 0 in :meth:`summary` and :meth:`to_dict` (a symmetric section's twist came
        out ±1e-9 arcmin, printed as a number).
    force_resolution : float
        The smallest tip force [N] the solve resolves (the installation's Ft round-off,
        1e-8 E Izz / R²): below it a tip force is 0 in :meth:`summary` and :meth:`to_dict`
        (a designed ring's tips printed 1.215e-10, 2.798e-11 N).
    """

    bore: object
    angle: np.ndarray
    line_load: np.ndarray
    gap: np.ndarray
    moment: np.ndarray
    twist: np.ndarray
    tip_forces: tuple
    light_gaps: tuple
    closed_gap: float
    tangential_force: float
    p0: float
    max_stress: float
    max_stress_angle: float
    translation: tuple
    swaps: int
    timings_s: dict = field(default_factory=dict)
    contact_geometry: str = "polygon"
    displacement: np.ndarray | None = None
    linear_twist: np.ndarray = field(default_factory=lambda: np.zeros(0))
    twist_order: str = "linear"
    eversion_load_factor: float = math.nan
    twist_resolution: float = 0.0
    force_resolution: float = 0.0
    contact_line_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    contact_edge: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int8))

    @property
    def largest_gap(self) -> float:
        """Largest light gap [m] (0 without light)."""
        return max((g for _, _, g in self.light_gaps), default=0.0)

    def contact_edges(self) -> dict:
        """The share of the contact force [-] on the running face's lower edge, its middle
        (a crowned face's tip; a flat face pressed all over) and its upper edge, the line
        load's over the sample angles and the tip forces."""
        w = np.asarray(self.line_load, dtype=float)
        at = np.sign(self.contact_line_m) if self.contact_line_m.size else np.zeros(w.size)
        if self.contact_edge.size and any(self.tip_forces):
            w = np.r_[w, self.tip_forces]
            at = np.r_[at, self.contact_edge[-2:]]
        total = float(w.sum()) or 1.0
        return {name: float(w[at == side].sum()) / total
                for name, side in (("lower", -1), ("middle", 0), ("upper", 1))}

    def to_dict(self) -> dict:
        """Scalars (SI, units in the keys) and the sampled curves."""
        return {"bore": self.bore.to_dict(), "closed_gap_m": self.closed_gap,
                "tangential_force_N": self.tangential_force, "p0_Pa": self.p0,
                "tip_forces_N": self.resolved_tip_forces(),
                "light_gaps": [{"from_deg": math.degrees(a), "to_deg": math.degrees(b),
                                "largest_gap_m": g} for a, b, g in self.light_gaps],
                "largest_gap_m": self.largest_gap,
                "max_stress_Pa": self.max_stress,
                "max_stress_angle_deg": math.degrees(self.max_stress_angle),
                "twist_rad": _extremes(self.resolved_twist(self.twist)),
                "twist_order": self.twist_order,
                "linear_twist_rad": _extremes(self.resolved_twist(self.linear_twist)),
                "twist_resolution_rad": self.twist_resolution,
                "eversion_load_factor": (self.eversion_load_factor
                                         if math.isfinite(self.eversion_load_factor) else None),
                "translation_m": list(self.translation), "swaps": self.swaps,
                "contact_geometry": self.contact_geometry,
                "contact_edges": self.contact_edges(),
                "curves": {"angle_deg": np.degrees(self.angle).tolist(),
                           "line_load_N_per_m": self.line_load.tolist(),
                           "gap_m": self.gap.tolist(), "moment_Nm": self.moment.tolist(),
                           "twist_rad": self.resolved_twist(self.twist).tolist(),
                           "linear_twist_rad": self.resolved_twist(self.linear_twist).tolist(),
                           "contact_line_m": self.contact_line_m.tolist()},
                "timings_s": dict(self.timings_s)}

    def __repr__(self) -> str:
        light = (f"{len(self.light_gaps)} light arc(s), largest {self.largest_gap * 1e6:.3f} um"
                 if self.light_gaps else "no light gap")
        return (f"InstalledRing(bore {self.bore.diameter * 1e3:.5g} mm, Ft "
                f"{self.tangential_force:.4g} N, p0 {self.p0 / 1e6:.4g} MPa, closed gap "
                f"{self.closed_gap * 1e3:.4f} mm, {light}, max stress "
                f"{self.max_stress / 1e6:.4g} MPa)")

    def summary(self) -> str:
        """A few lines for a terminal."""
        q = self.line_load
        lines = [f"bore {self.bore.diameter * 1e3:.5g} mm: line load {q.min():.4g}.."
                 f"{q.max():.4g} N/m (mean {q.mean():.4g}), tip forces "
                 + ", ".join(f"{f:.4g}" for f in self.resolved_tip_forces()) + " N",
                 f"closed gap {self.closed_gap * 1e3:.4f} mm, Ft {self.tangential_force:.4g} N, "
                 f"p0 {self.p0 / 1e6:.4g} MPa, max bending stress {self.max_stress / 1e6:.4g} MPa"
                 f" at {math.degrees(self.max_stress_angle):.1f} deg",
                 f"twist {_arcmin(self.resolved_twist(self.twist))} arcmin ({self.twist_order}; "
                 f"linear {_arcmin(self.resolved_twist(self.linear_twist))}; eversion at "
                 f"{self.eversion_load_factor:.3g} x the installed load)"]
        edges = self.contact_edges()
        if edges["middle"] < 1.0:
            lines.append(f"the flat face rests on its edges: {100 * edges['lower']:.3g} % of "
                         f"the contact force on the lower, {100 * edges['upper']:.3g} % on the "
                         f"upper, {100 * edges['middle']:.3g} % pressed all over")
        if self.light_gaps:
            lines += [f"light gap {math.degrees(a):.2f}..{math.degrees(b):.2f} deg, largest "
                      f"{g * 1e6:.3f} um" for a, b, g in self.light_gaps]
        else:
            lines.append("no light gap")
        return "\n".join(lines)


    def resolved_tip_forces(self) -> list[float]:
        """The tip forces [N], 0 below :attr:`force_resolution`."""
        return [0.0 if abs(f) <= self.force_resolution else float(f) for f in self.tip_forces]

    def resolved_twist(self, twist: np.ndarray) -> np.ndarray:
        """``twist`` [rad] with the values below :attr:`twist_resolution` set to 0."""
        return np.where(np.abs(twist) <= self.twist_resolution, 0.0, twist)


def _extremes(v: np.ndarray) -> dict:
    return {"min": float(v.min()), "max": float(v.max()), "mean": float(v.mean())}


#: The printed twist's resolution [arcmin] (2.9e-7 rad): far above the solve's round-off
#: (a symmetric section's twist, 0 in theory, comes out ~1e-9 arcmin and printed as that
#: with ``.3g``), far below a twisted ring's (~1..60 arcmin, docs/bore.md).
TWIST_RESOLUTION_ARCMIN = 1e-3


def _arcmin(v: np.ndarray) -> str:
    """The extremes of ``v`` [rad] in arcmin to :data:`TWIST_RESOLUTION_ARCMIN` (no
    round-off digits, no ``-0.000``)."""
    digits = round(-math.log10(TWIST_RESOLUTION_ARCMIN))
    lo, hi = (round(math.degrees(x) * 60, digits) + 0.0 for x in (v.min(), v.max()))
    return f"{lo:.{digits}f}..{hi:.{digits}f}"


def with_second_order(inst, result: InstalledRing, x2: np.ndarray, load_factor: float,
                      solve_s: float) -> InstalledRing:
    """``result`` with the twist of the second-order state ``x2`` (the linear kept) and
    the eversion load factor."""
    twist = _operators(inst, _samples(inst))["phi", 0] @ x2
    return replace(result, twist=twist, linear_twist=result.twist, twist_order="second order",
                   eversion_load_factor=float(load_factor),
                   timings_s={**result.timings_s, "second_order": solve_s})


def _samples(inst) -> np.ndarray:
    L = inst.ref.model.ring.length
    n = max(3, round(math.degrees(L / inst.ref.radius) / STEP_DEG) + 1)
    if inst.ref.closed:
        return np.linspace(0.0, L, n - 1, endpoint=False)
    return np.linspace(0.0, L, n)


def _operators(inst, s: np.ndarray) -> dict:
    """The field-derivative operators at the samples, and the multipliers' splines there
    (``"psi"``), built once per installation."""
    ops = inst.__dict__.get("_sample_operators")
    if ops is None:
        ref = inst.ref
        ops = {(f, o): ref.model.disc.evaluate(s, f, o) for f in ref.fields for o in (0, 1, 2)}
        ops["psi"] = inst.mult.spline_values(s)      # the line load's splines
        inst._sample_operators = ops
    return ops


def _coefficients(inst) -> np.ndarray:
    """The beam's section stiffness C, once per installation."""
    C = inst.__dict__.get("_section_stiffness")
    if C is None:
        m = inst.ref.model
        C = beam_coefficients(m.ring, "curved", warping=m.warping, shear=m.shear).C
        inst._section_stiffness = C
    return C


def _strain_operator(inst, s: np.ndarray, ops: dict | None = None) -> sp.csr_matrix:
    """The strain measures e at ``s`` as one operator on the DOFs, (8 len(s), ndof) with
    row a len(s) + i the measure :data:`STRAINS`[a] at s_i (the measures are linear in the
    field derivatives); built once per installation for its samples (``ops`` None)."""
    E = None if ops is not None else inst.__dict__.get("_strain_operator")
    if E is None:
        ref = inst.ref
        R, ya = ref.radius, ref.model.ring.section.y_alpha
        eps = strain_measures(1.0 / R, ops or _operators(inst, s), R / (R + ya))
        zero = sp.csr_matrix((s.size, ref.model.disc.ndof))
        E = sp.vstack([eps.get(name, zero) for name in STRAINS]
                      + [zero] * (_coefficients(inst).shape[0] - len(STRAINS))).tocsr()
        if ops is None:
            inst._strain_operator = E
    return E


def _strains(inst, s: np.ndarray, x: np.ndarray, ops: dict | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
    """(e − e*) (8, len(s)) and C at the samples (``ops``: the operators at ``s`` when ``s``
    is not the samples)."""
    ref = inst.ref
    ya = ref.model.ring.section.y_alpha
    C = _coefficients(inst)
    e = (_strain_operator(inst, s, ops) @ x).reshape(C.shape[0], s.size)
    if not ref.closed:
        ring = inst.ring
        kf = ring.free_shape.kappa(s) if ring.free_shape is not None else 1.0 / ring.radius
        e[1] -= 1.0 / ref.radius - kf
        e[0] += ya * (1.0 / ref.radius - kf)
    return e, C


def stress_resultants(inst, s: np.ndarray, x: np.ndarray) -> np.ndarray:
    """C (e − e*) (8, len(s)) at ``s`` [m] of displacement ``x``: the generalised forces
    conjugate to the strain measures (row 0 the axial force N [N], tension positive; rows
    1–3 the moments conjugate to κ_ip, κ_op and the twist [N·m])."""
    from ringsuite.bore.prestress import field_derivatives

    ops = field_derivatives(inst.ref, s, 2)
    e, C = _strains(inst, s, x, ops)
    return C @ e


def stress_resultant_rates(inst, s: np.ndarray, x: np.ndarray) -> np.ndarray:
    """d/ds of :func:`stress_resultants` (8, len(s)) [N/m, N]: C (e' − e*') (the strain
    measures have constant coefficients on the reference circle, so e' is the measures of
    the fields' derivatives; e*' from the free shape's κ_f')."""
    from ringsuite.bore.prestress import field_derivatives

    ref = inst.ref
    D = field_derivatives(ref, s, 3)
    ops = {(f, o): D[f, o + 1] for f in ref.fields for o in (0, 1, 2)}
    C = _coefficients(inst)
    e = (_strain_operator(inst, s, ops) @ x).reshape(C.shape[0], s.size)
    ring = inst.ring
    if not ref.closed and ring.free_shape is not None:
        dk = ring.free_shape.kappa_derivative(s)
        e[1] += dk                       # e*' = (−κ_f', y_α κ_f') in rows 1, 0
        e[0] -= ref.model.ring.section.y_alpha * dk
    return C @ e


def _stress(inst, e: np.ndarray) -> np.ndarray:
    """Largest |σ| over the section's fibres at each sample [Pa]."""
    eta, zeta = _fibres(inst)
    fibre = e[0][None] - eta[:, None] * e[1][None] - zeta[:, None] * e[2][None]
    return inst.ref.model.ring.material.E * np.abs(fibre).max(axis=0)


def _fibres(inst) -> tuple[np.ndarray, np.ndarray]:
    """The section's outline points from the shear centre (η, ζ) [m], once per installation."""
    fib = inst.__dict__.get("_fibres")
    if fib is None:
        ref = inst.ref
        sec, geo = ref.model.ring.section, ref.geometry
        if ref.model.ring.shape is not None:
            from ringsuite.section.geometry import geometric_properties

            yc, zc = geometric_properties(ref.model.ring.shape).centroid
            pts = ref.model.ring.shape.outer - [yc, zc]
        else:
            pts = np.array([[geo.outer, geo.height / 2], [geo.outer, -geo.height / 2],
                            [-geo.inner, geo.height / 2], [-geo.inner, -geo.height / 2]])
        fib = inst._fibres = (pts[:, 0] - sec.y_alpha, pts[:, 1] - sec.z_alpha)
    return fib


def _light(angle: np.ndarray, q: np.ndarray, gap: np.ndarray, floor: float,
           tips: tuple = (0.0, 0.0)) -> tuple:
    """The runs of samples without load and with a clearance above ``floor`` [m] (what the
    solve resolves, :func:`_gap_floor`): (from, to, largest gap). A tip that carries a tip
    force (the first and last samples of a split ring) is in contact, whatever its line
    load."""
    lit = (q <= 0.0) & (gap > floor)
    lit[[0, -1]] &= np.asarray(tips, dtype=float) <= 0.0
    edges = np.flatnonzero(np.diff(np.r_[0, lit.astype(np.int8), 0]))
    return tuple((float(angle[i]), float(angle[j - 1]), float(gap[i:j].max()))
                 for i, j in zip(edges[::2], edges[1::2], strict=True))


def _gap_floor(clearance: np.ndarray, motion: np.ndarray) -> float:
    """The smallest gap [m] the contact solve resolves: its complementarity holds to
    :data:`ringsuite.bore.contact.ROUND_OFF` of the problem's gaps, and a sampled gap is the
    difference of the bore's clearance and the face's motion, so a gap below that share of
    the larger of them is round-off (a contact point's gap came out 9e-27 m, printed as a
    light gap of zero width and size)."""
    scale = max(float(np.abs(clearance).max(initial=0.0)),
                float(np.abs(motion).max(initial=0.0)))
    return ROUND_OFF * scale


def _chord_change(inst, x: np.ndarray) -> float:
    """Change of the tip-to-tip chord on the running face for displacement ``x`` [m]."""
    return float(_chord_row(inst) @ x)


def _chord_row(inst) -> np.ndarray:
    """The chord change as a row on the DOFs (it is linear), once per installation."""
    row = inst.__dict__.get("_chord")
    if row is None:
        ref = inst.ref
        L, R = ref.model.ring.length, ref.radius
        ends = np.array([0.0, L])
        d = ref.model.disc
        uc = contact_operator(inst.ref, ends)
        eta = ref.geometry.outer - ref.model.ring.section.y_alpha
        lam = R / (R + ref.model.ring.section.y_alpha)
        beta = lam * (d.evaluate(ends, "v", 0) / R - d.evaluate(ends, "u", 1))
        if ref.model.shear:
            beta = beta - d.evaluate(ends, "gamma_y", 0)
        t = (d.evaluate(ends, "v", 0) + eta * beta).toarray()
        uc = uc.toarray()
        th = ref.theta_tip
        row = inst._chord = (uc[0] + uc[1]) * math.sin(th) + (t[0] - t[1]) * math.cos(th)
    return row


def tangential_force(inst) -> float:
    """Ft [N] closing the free ring to the reference closed gap (tip forces along the chord);
    computed once per installation."""
    ref = inst.ref
    if ref.closed:
        return math.nan
    if "_ft" in inst.__dict__:
        return inst._ft
    d, L, th = ref.model.disc, ref.model.ring.length, ref.theta_tip
    ends = np.array([0.0, L])
    U, V = d.evaluate(ends, "u", 0).toarray(), d.evaluate(ends, "v", 0).toarray()
    f_tip = -math.sin(th) * (U[0] + U[1]) + math.cos(th) * (V[1] - V[0])
    x_tip = inst.flex.solve(f_tip)
    inst._ft = -_chord_change(inst, inst.Gf) / _chord_change(inst, x_tip)
    return inst._ft


def prepare(inst) -> None:
    """Build the recovery's per-installation operators (samples' field derivatives and
    splines, the strain operator, the chord row, the fibres, Ft) so that a solve does not."""
    _strain_operator(inst, _samples(inst))
    _fibres(inst)
    if not inst.ref.closed:
        _chord_row(inst)
        tangential_force(inst)


#: A twist [rad] below this is round-off whatever the ring (measured: 3e-13 rad on the
#: paper's circle, 7e-13 on its designed free shape, whose motion from the installed circle
#: is itself near round-off; a bevel's twist is 1e-3 … 1e-2 rad).
TWIST_ROUND_OFF = 1e-9


def _twist_floor(clearance: np.ndarray, motion: np.ndarray, height: float) -> float:
    """The smallest twist [rad] the solve resolves: a gap's round-off
    (:func:`_gap_floor`) across the section's axial height, the lever a twist moves the
    face by, and at least :data:`TWIST_ROUND_OFF`."""
    return max(_gap_floor(clearance, motion) / height, TWIST_ROUND_OFF)


def recover(inst, bore, x: np.ndarray, sol, solve_s: float) -> InstalledRing:
    """The :class:`InstalledRing` of displacement ``x`` and contact solution ``sol``."""
    ref = inst.ref
    s = _samples(inst)
    theta = ref.angle(s)
    ops = _operators(inst, s)
    q = np.maximum(inst.mult.line_load(sol.lam, s, ops["psi"]), 0.0)
    clearance = 0.5 * inst.diameter - (ref.radius + ref.geometry.outer)
    m = inst.mult
    offset = inst.contact_offset
    line = np.interp(theta, ref.angle(m.quad_s), offset[:m.quad_s.size])
    if m.tips:                          # the samples' first and last are the tips
        line[0], line[-1] = offset[-2], offset[-1]
    zeta = ref.geometry.z_contact - ref.model.ring.section.z_alpha + line
    opening = clearance + bore.deviation(theta)
    motion = ops["u", 0] @ x + zeta * (ops["phi", 0] @ x)
    gap = opening - motion
    e, C = _strains(inst, s, x)
    moment = -(C[1] @ e)
    stress = _stress(inst, e)
    tips = (float(sol.lam[0]), float(sol.lam[-1])) if inst.mult.tips else (0.0, 0.0)
    ft = tangential_force(inst)
    closed_gap = 0.0 if ref.closed else (
        inst.diameter * math.sin(ref.theta_tip) + _chord_change(inst, x))
    k = int(np.argmax(stress))
    twist = ops["phi", 0] @ x
    return InstalledRing(
        bore, theta, q, gap, moment, twist, tips,
        _light(theta, q, gap, _gap_floor(opening, motion), tips if m.tips else (0.0, 0.0)),
        closed_gap, ft,
        2 * ft / (inst.diameter * ref.geometry.height), float(stress[k]), float(theta[k]),
        (float(sol.translation[0]), float(sol.translation[1])), sol.swaps,
        {"setup": inst.setup_s, "solve": solve_s}, ref.geometry.source, x, twist,
        contact_line_m=line, contact_edge=inst.contact_edge.copy(),
        twist_resolution=_twist_floor(opening, motion, ref.geometry.height),
        force_resolution=inst.ft_floor())
