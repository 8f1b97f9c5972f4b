"""The free ring closed into its bore: linear statics with unilateral contact.

:func:`install` builds the installed reference (:mod:`ringsuite.bore.reference`), the
contact multipliers (:mod:`ringsuite.bore.mortar`) and solves the complementarity problem
(:mod:`ringsuite.bore.contact`) on the inertia-relief compliance
H = B Π K_c⁻¹ Πᵀ Bᵀ (+ the liner's compliance), then recovers the displacement, the line
load, the gaps, the bending moment and stress and the twist (:class:`InstalledRing`).
:func:`conformability` gives the largest distortion amplitude of one order the ring follows
without lifting off. Derivations and measurements: docs/bore.md.
"""

from __future__ import annotations

import math
import time

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from ringsuite.bore.bore import Bore, spelled_distortion
from ringsuite.bore.contact import solve_contact
from ringsuite.bore.face import DEFAULT_LINER_LOAD, face_profile, pressed_edge
from ringsuite.bore.mortar import DEFAULT_INTERVALS, edge_multipliers, multipliers
from ringsuite.bore.reference import (
    DEFAULT_ELEMENTS,
    FREE_MODES,
    Flexibility,
    Reference,
    reference,
)
from ringsuite.bore.result import (
    InstalledRing,
    prepare,
    recover,
    tangential_force,
    with_second_order,
)
from ringsuite.bore.second_order import second_order_displacement
from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring

#: Iterative-refinement steps of the active-set solve on the sparse system's residual.
REFINE = 2
#: Re-solves at most that move a flat face's contact line to the edge it rests on
#: (:meth:`Installation.solve`; one move and a check on the sections measured).
EDGE_PASSES = 8


#: Tangential force below which a ring presses on nothing, relative to E Izz / R².
FT_ROUND_OFF = 1e-8

#: Largest foundation stiffness [N/m²] (liner, groove) as a multiple of the ring's E.
MAX_STIFFNESS = 1e5
#: Largest sink of the ring into an elastic liner, q_max / k, as a share of its radial wall.
MAX_SINK = 0.05

#: Largest multiplier [N/m] of a ring that presses on nothing, relative to the line load
#: 2 Ft / D of the same ring in the nominal bore (a widened bore's refusal, :meth:`solve`).
NO_LOAD = 1e-4


class Installation:
    """Everything about one ring in one bore diameter that does not depend on the
    distortion, the liner stiffness or the gas: the reference, the multipliers, the
    compliance. :meth:`solve` then costs one complementarity solve, started from the last
    solve's contact (a sweep over amplitudes pivots little)."""

    def __init__(self, ring: Ring, diameter: float, *, elements: int = DEFAULT_ELEMENTS,
                 intervals: int = DEFAULT_INTERVALS, shear: bool | None = None,
                 tips: bool = True) -> None:
        t0 = time.perf_counter()
        self.ring, self.diameter = ring, float(diameter)
        self._options = {"elements": elements, "intervals": intervals, "shear": shear,
                         "tips": tips}
        self.ref: Reference = reference(ring, diameter, elements=elements, shear=shear)
        self.flex = Flexibility(self.ref)
        self.Gf = self.flex.solve(self.ref.eigen_load)
        rig = self.ref.rigid
        self.Rt = np.column_stack([rig[k] for k in FREE_MODES])
        K = self.ref.model.K.tocsr()
        self.K_kk = K[self.flex.keep][:, self.flex.keep]
        self._face_profile = face_profile(ring)
        self._base = multipliers(self.ref, diameter, intervals, tips)
        n = self._base.quad_s.size + (2 if self._base.tips else 0)
        #: the contact line's edge per quadrature point, then per tip (−1 the running
        #: face's lower edge, 0 its middle, +1 its upper edge) -> its operators
        self._lines: dict[bytes, dict] = {}
        self.contact_edge = np.zeros(n, dtype=np.int8)
        self._use_line(self.contact_edge)
        prepare(self)
        self.setup_s = time.perf_counter() - t0

    def __repr__(self) -> str:
        return (f"Installation({self.ring!r} in a {self.diameter * 1e3:.6g} mm bore, "
                f"{self._options['elements']} elements, {self._base.quad_s.size} contact "
                "quadrature points)")

    @property
    def contact_offset(self) -> np.ndarray:
        """The contact line's axial offset [m] from the running face's middle at the
        contact quadrature points, then at the tips: ±h_f/2 where a flat face rests on
        an edge, else 0."""
        return self.contact_edge * (0.5 * self._face_profile.height)

    def use_line_of(self, installed: InstalledRing) -> None:
        """Put this installation on the contact line ``installed`` (one of its solves)
        rests on, for what is linearised about it (the in-bore modes, K_σ)."""
        edge = np.asarray(installed.contact_edge, dtype=np.int8)
        self._use_line(edge if edge.size == self.contact_edge.size
                       else np.zeros_like(self.contact_edge))

    def _use_line(self, edge: np.ndarray) -> None:
        """Put the statics' contact line on ``edge`` (:attr:`contact_edge`): the
        multipliers and their compliances, built once per pattern."""
        edge = np.asarray(edge, dtype=np.int8)
        key = edge.tobytes()
        line = self._lines.get(key)
        if line is None:
            if len(self._lines) > 16:                  # a sweep's patterns: keep a few
                self._lines.pop(next(iter(self._lines)))
            line = self._lines[key] = self._contact_line(edge)
        self.__dict__.update(line)
        self.contact_edge = edge

    def _contact_line(self, edge: np.ndarray) -> dict:
        """The multipliers and compliances of the contact line on ``edge``."""
        mult = self._base
        if np.any(edge):
            mult = edge_multipliers(mult, self.ref, edge * (0.5 * self._face_profile.height))
        GB = self.flex.solve(np.ascontiguousarray(mult.B.T))
        W = mult.B @ GB
        rig = self.ref.rigid
        # the held motions, made neutral to the contact line: a tilt moves the contact line
        # radially by ζ_c φ, the translation along it by as much back (ζ_c the line's mean
        # over the arc where a flat face rests on its edges)
        off = edge * (0.5 * self._face_profile.height)
        n = mult.quad_s.size
        zeta = (self.ref.geometry.z_contact - self.ring.section.z_alpha
                + float(mult.quad_w @ off[:n]) / float(mult.quad_w.sum()))
        R4 = np.column_stack([rig["rotation"], rig["axial"],
                              rig["tilt_a"] + zeta * rig["translation_y"],
                              rig["tilt_b"] + zeta * rig["translation_x"]])
        # the pinned beam's compliance to the multipliers (the active-set solve's Schur
        # complement, _primal)
        Bk = sp.csr_matrix(mult.B[:, self.flex.keep])
        G0 = self.flex.pinned(Bk.T.toarray())
        return {"mult": mult, "GB": GB, "W": 0.5 * (W + W.T), "Q": mult.B @ self.Rt,
                "R4": R4, "MR4": self.ref.model.M @ R4, "Bk": Bk, "G0": G0, "W0": Bk @ G0}

    # ------------------------------------------------------------------ loads and gaps
    def gas_load(self, pressure: float) -> np.ndarray:
        """The gas on the inner face: p h_g (R + y_g) per unit angle, outward, on its axial
        line ``Geometry.gas_axial(R)`` [N per DOF] (p h r_i at the section's axial middle on
        a straight back; docs/bore.md, "Gas pressure")."""
        if pressure == 0.0:
            return np.zeros(self.ref.model.disc.ndof)
        geo, R = self.ref.geometry, self.ref.radius
        s, w = self.mult.quad_s, self.mult.quad_w / (0.5 * self.diameter / R)
        d = self.ref.model.disc
        op = d.evaluate(s, "u", 0)
        zeta = geo.gas_axial(R) - self.ref.model.ring.section.z_alpha
        if zeta:
            op = op + zeta * d.evaluate(s, "phi", 0)
        return op.T @ (w * pressure * geo.gas_height * (R + geo.gas_offset) / R)

    def initial_gap(self, bore: Bore) -> np.ndarray:
        """Radial clearance g₀ [m] of the undeformed reference's contact line from the bore
        at the quadrature points (and the tips first and last): r_b(θ) − (R + e)."""
        s = self.mult.quad_s
        if self.mult.tips:
            s = np.r_[0.0, s, self.ref.model.ring.length]
        clearance = 0.5 * self.diameter - (self.ref.radius + self.ref.geometry.outer)
        return clearance + bore.deviation(self.ref.angle(s))

    # ------------------------------------------------------------------ the solve
    def solve(self, bore: Bore, *, warm: bool = True, second_order: bool = True,
              groove_stiffness: float = 0.0, liner: str = DEFAULT_LINER_LOAD,
              edges: bool = True) -> InstalledRing:
        """The installed state in ``bore`` (its diameter must be this installation's),
        the pivoting started from the last solve's contact (``warm``) or from full contact.

        ``second_order``: the twist with the installed pre-stress
        (:mod:`ringsuite.bore.second_order`; the linear twist is kept beside it); False
        for the contact state alone (the conformability searches, which read the load).
        ``groove_stiffness`` [N/m²]: the groove's axial support in it (0: the mean plane
        held), as the in-bore modes take it; ``liner``: where the liner's load acts as the
        section twists in it, the in-bore modes' liner load (``"patch"``, the default,
        ``"central"``, ``"point"``; :func:`ringsuite.bore.modes.prestress_stiffness`,
        docs/bore.md "The liner's patch in the statics").

        A flat running face whose twist turns its edges by more than the liner's
        penetration rests on the edge the twist turns outward
        (:func:`~ringsuite.bore.face.pressed_edge`): solved with the contact line at the
        face's middle, the line is moved, point by point along the arc, to the edge each
        point rests on, and re-solved until no point moves (:data:`EDGE_PASSES`), the
        linear state first, then the second-order one from there. ``contact_edge`` and
        ``contact_line_m`` of the result say where it is; the in-bore modes linearise
        about that line too (docs/bore.md, "The flat face rests on an edge"). ``edges``
        False keeps the line at the face's middle (the model before; the solid checks
        that compare two states on one line).
        """
        if abs(bore.diameter - self.diameter) > 1e-12 * self.diameter:
            raise RingsuiteError("the bore's diameter is not this installation's")
        if abs(bore.diameter - self.diameter) > 1e-12 * self.diameter:
            raise RingsuiteError("the bore's diameter is not this installation's")
        self._use_line(np.zeros_like(self.contact_edge))
        if not edges:
            return self._solve_line(bore, warm, second_order, groove_stiffness, liner)
        out = self._settle(bore, warm, False, groove_stiffness, liner)
        if second_order:                # from the line the linear state rests on
            out = self._settle(bore, warm, True, groove_stiffness, liner)
        return out

    def _settle(self, *args) -> InstalledRing:
        """:meth:`_solve_line` (``args``) from the current contact line, the line moved to
        where the solved state rests (:meth:`_pressed_line`) and re-solved until no point
        moves (at most :data:`EDGE_PASSES` moves). Where that does not settle — a point
        sent to both edges in turn, as where a gas's moment about the pressed edge turns
        the face back (5 bar behind the internal bevel on a rigid liner) — the face is held
        flush there, which these single contact lines cannot express: the state at the
        face's middle everywhere is taken (docs/bore.md, "The flat face rests on an
        edge")."""
        out = self._solve_line(*args)
        seen = {-1: self.contact_edge == -1, 1: self.contact_edge == 1}
        for _ in range(EDGE_PASSES):
            edge = self._pressed_line(out, args[0])
            if np.array_equal(edge, self.contact_edge):
                return out
            for side in seen:
                seen[side] |= edge == side
            if np.any(seen[-1] & seen[1]):
                break
            self._use_line(edge)
            out = self._solve_line(*args)
        if not np.any(self.contact_edge):
            return out
        self._use_line(np.zeros_like(self.contact_edge))
        return self._solve_line(*args)

    def _pressed_line(self, out: InstalledRing, bore: Bore) -> np.ndarray:
        """The edge (:attr:`contact_edge`) the state ``out`` rests on at each contact
        quadrature point and tip: the edge its twist turns outward where that turn is
        more than the liner's penetration (:func:`~ringsuite.bore.face.pressed_edge`; the
        tips rigid point contacts), else the middle; all middle on a crowned face."""
        prof = self._face_profile
        if not np.isinf(prof.crown_radius):
            return np.zeros_like(self.contact_edge)
        m = self.mult
        theta = self.ref.angle(m.quad_s)
        q = np.interp(theta, out.angle, out.line_load)
        edge = pressed_edge(prof, q, bore.contact_stiffness,
                            np.interp(theta, out.angle, out.twist))
        if m.tips:
            tips = np.asarray(out.tip_forces, dtype=float)
            edge = np.r_[edge, pressed_edge(prof, tips, None, out.twist[[0, -1]])]
        return edge.astype(np.int8)

    def _solve_line(self, bore: Bore, warm: bool, second_order: bool,
                    groove_stiffness: float, liner: str) -> InstalledRing:
        """:meth:`solve` on the current contact line."""
        t0 = time.perf_counter()
        self._check_stiffness(bore.contact_stiffness, "liner's contact stiffness "
                              "(--contact-stiffness, study key contact_stiffness)")
        self._check_stiffness(groove_stiffness or None, "groove's stiffness "
                              "(--groove-stiffness, study key groove_stiffness)")
        self._check_presses(bore)
        fg = self.gas_load(bore.gas_pressure)
        Gg = self.flex.solve(fg) if bore.gas_pressure else np.zeros_like(self.Gf)
        f = self.ref.eigen_load + fg
        C = self.liner_compliance(bore.contact_stiffness)
        H = self.W if C is None else self.W + C
        # C as H − W, as before liner_compliance: its last bits move the active-set
        # solve's λ by ~3e-9 (its Schur complement's condition, ~1e13)
        C = None if C is None else H - self.W
        b0 = self.mult.weighted(self.initial_gap(bore))
        b = b0 - self.mult.B @ (self.Gf + Gg)
        e = self.Rt.T @ f
        primal = {}

        def polish(act):
            """The active set re-solved in the sparse primal form; keeps x."""
            primal["x"], lam, t = self._primal(act, f, b0, C)
            g = b0 - self.mult.B @ primal["x"]
            return lam, g if C is None else g + C @ lam, t

        start = getattr(self, "_active", None) if warm else None
        sol = solve_contact(H, b, self.Q, e, active=start, polish=polish)
        self._active = sol.lam > 0.0      # the next solve starts from this contact
        if not (self.ref.closed or bore.gas_pressure) and _order0(bore) > 0.0:
            # just short of the widened bore's Ft = 0 (the linearisation about D lets the
            # contact go at 0.5916 against 0.6 mm on a free circle 0.6 mm over the bore)
            # nothing presses either: no load (4e-10 of 5693 N/m), or the interior point's
            # (the pivoting cycled) 1.6e-3 N/m, 2.4e-5 of the pressing ring's 2 Ft / D
            ft = tangential_force(self)
            if not sol.lam.max() > NO_LOAD * 2.0 * ft / self.diameter:
                self._refuse_widened(bore, ft)
        if not sol.polished:              # the interior point's λ, t: the dual's x
            primal["x"] = self._held_out(self.Gf + Gg - self.GB @ sol.lam
                                         + self.Rt @ sol.translation)
        out = recover(self, bore, primal["x"], sol, time.perf_counter() - t0)
        self._check_sink(bore, out)
        if not self.ref.closed and out.closed_gap <= 0.0:
            spelled = spelled_distortion(bore.distortion)
            raise RingsuiteError(
                f"distortion {spelled} is larger than the closed gap allows: the tips would "
                f"overlap (installed closed gap {out.closed_gap * 1e3:.4g} mm, "
                f"{self.diameter * math.sin(self.ref.theta_tip) * 1e3:.4g} mm round)")
        if second_order:
            t1 = time.perf_counter()
            x2, load_factor = second_order_displacement(self, out, self._active, f, b0, C,
                                                        groove_stiffness, liner)
            out = with_second_order(self, out, x2, load_factor, time.perf_counter() - t1)
        return out

    def liner_compliance(self, stiffness: float | None) -> np.ndarray | None:
        """The elastic liner's compliance C [m/N per multiplier pair] of the multipliers:
        the line load's Gram over the liner's ``stiffness`` [N/m²], zero on the tips' point
        contacts (rigid); None for a rigid liner (``stiffness`` None)."""
        if stiffness is None:
            return None
        C = np.zeros_like(self.W)
        n0 = 1 if self.mult.tips else 0
        n1 = C.shape[0] - n0
        C[n0:n1, n0:n1] = self.mult.gram / stiffness
        return C

    def _check_stiffness(self, k: float | None, what: str) -> None:
        """Refuse a foundation stiffness [N/m²] above :data:`MAX_STIFFNESS` E: rigid to
        double precision (the in-bore modes' pencil loses the ring's own stiffness to
        round-off: 1e20 N/m² on the paper's ring read as 'rigid-body modes not separated',
        1e30 as 'unstable'), where a real liner or groove is 1e9..1e11."""
        E = self.ring.material.E
        if k is not None and k > MAX_STIFFNESS * E:
            raise RingsuiteError(
                f"the {what} {k:.3g} N/m^2 is more than {MAX_STIFFNESS:.0e} times the ring's E "
                f"({E:.3g} Pa): rigid to double precision, and the solve would lose the "
                "ring's own stiffness to round-off; a liner or groove is about 1e9..1e11 N/m^2")

    def _check_sink(self, bore: Bore, out: InstalledRing) -> None:
        """Refuse a liner so soft that the ring sinks into it by more than
        :data:`MAX_SINK` of its radial wall: the installation is linear about the bore's
        circle (1 kPa let the paper's ring sink 2.4 mm, and its closed gap stay open)."""
        k = bore.contact_stiffness
        if k is None or not out.line_load.size:
            return
        sink = float(np.max(out.line_load)) / k
        wall = self.ref.geometry.outer + self.ref.geometry.inner
        if sink > MAX_SINK * wall:
            raise RingsuiteError(
                f"the liner's contact stiffness {k:.3g} N/m^2 (--contact-stiffness, study key "
                f"contact_stiffness) lets the ring sink {sink * 1e3:.3g} mm into it, "
                f"{sink / wall:.2g} of its radial wall {wall * 1e3:.3g} mm: the installation is "
                "linear about the bore's circle (small deflections); a liner is about "
                "1e9..1e11 N/m^2 (docs/bore.md)")

    def _check_presses(self, bore: Bore) -> None:
        """Refuse a ring that nothing presses onto the liner (it would float in the bore)."""
        if bore.gas_pressure > 0.0:
            return
        if self.ref.closed:
            clearance = 0.5 * self.diameter - (self.ref.radius + self.ref.geometry.outer)
            if clearance + min(0.0, -sum(a for _, a, _ in bore.distortion)) >= 0.0:
                raise RingsuiteError(
                    f"the closed ring (outer radius {(self.diameter / 2 - clearance) * 1e3:.5g}"
                    f" mm) does not press on a {self.diameter * 1e3:.5g} mm bore: give a gas "
                    "pressure or a larger ring")
            return
        ft = tangential_force(self)
        if not ft > self.ft_floor():
            raise RingsuiteError(
                f"the free ring is not larger than the {self.diameter * 1e3:.5g} mm bore: it "
                f"does not press on the liner (Ft = {ft:.4g} N); give a smaller bore, a larger "
                "ring or a gas pressure")
        widened = _widened(bore)
        if widened > 0.0 and not self._widened_force(widened) > self.ft_floor():
            self._refuse_widened(bore, ft)

    def ft_floor(self) -> float:
        """Ft [N] that is round-off: :data:`FT_ROUND_OFF` of the ring's force scale
        E Izz / R² (a measured contour of the bore's own radius gave Ft 8.1e-9 N, 2.7e-11 of
        its 300 N, and line loads of 3e-4 N/m with exit 0)."""
        sec = self.ring.section
        return FT_ROUND_OFF * self.ring.material.E * sec.Izz / self.ref.radius**2

    def _refuse_widened(self, bore: Bore, ft: float) -> None:
        widened = _order0(bore)       # the bore's own widening, as the user gave it
        raise RingsuiteError(
            f"the bore's order 0 widens it by {widened * 1e6:.4g} um to "
            f"{(self.diameter + 2 * widened) * 1e3:.5g} mm, not smaller than the free "
            f"ring (Ft {ft:.4g} N at {self.diameter * 1e3:.5g} mm): it does not press on "
            "the liner; give a smaller order 0 (or bore profile radius), a larger ring or "
            "a gas pressure")

    def _widened_force(self, widened: float) -> float:
        """Ft [N] of the free ring closed into the round bore ``widened`` [m] larger in
        radius (:func:`_widened`: the circle the distorted bore holds everywhere); ≤ 0:
        the free ring fits inside it and touches nothing. Cached per amplitude: the
        searches solve one bore many times."""
        cache = self.__dict__.setdefault("_widened", {})
        if widened <= 0.0:
            return math.inf
        if widened not in cache:
            try:
                wide = Installation(self.ring, self.diameter + 2.0 * widened, **self._options)
                cache[widened] = tangential_force(wide)
            except RingsuiteError:        # too large a bore for the ring: nothing presses
                cache[widened] = 0.0
        return cache[widened]

    def _held_out(self, x: np.ndarray) -> np.ndarray:
        """``x`` mass-orthogonal to the held rigid motions (which leave the gaps alone)."""
        return x - self.R4 @ np.linalg.solve(self.R4.T @ self.MR4, self.MR4.T @ x)

    def _primal(self, act: np.ndarray, f: np.ndarray, b0: np.ndarray,
                C: np.ndarray | None):
        """The active set's system in (x on the unpinned DOFs, t, λ_A):
        K x + B_Aᵀ λ = f, Q_Aᵀ λ = R_tᵀ f, B_A x + Q_A t − C_AA λ = b₀_A.

        Solved by eliminating x with the pinned beam's banded Cholesky (its Schur complement
        W₀_AA + C_AA, W₀ = B K_c⁻¹ Bᵀ cached per installation: one dense LU of the active
        set; ``C`` the liner's compliance, None on a rigid liner), then :data:`REFINE`
        steps of iterative refinement on the residual of the sparse system itself: the
        Schur complement's condition (~1e13) costs digits that the refinement gives back
        (λ to ~1e-8, as the former sparse LU of the whole system, at a tenth of its cost).
        """
        keep, ia = self.flex.keep, np.flatnonzero(act)
        BA, QA = self.Bk[ia], self.Q[ia]
        CA = None if C is None else C[np.ix_(ia, ia)]
        k = QA.shape[1]
        S = np.empty((ia.size + k, ia.size + k))
        S[:ia.size, :ia.size] = self.W0[np.ix_(ia, ia)]
        if CA is not None:
            S[:ia.size, :ia.size] += CA
        S[:ia.size, ia.size:], S[ia.size:, :ia.size], S[ia.size:, ia.size:] = -QA, QA.T, 0.0
        lu = la.lu_factor(S, overwrite_a=True, check_finite=False)
        spread = np.zeros(act.size)

        def step(r1, r2, r3):
            y = self.flex.pinned(r1)
            w = la.lu_solve(lu, np.r_[BA @ y - r3, r2], check_finite=False)
            spread[ia] = w[:ia.size]
            return y - self.G0 @ spread, w[ia.size:], w[:ia.size]

        r1, r2, r3 = f[keep], self.Rt.T @ f, b0[ia]
        xk, t, lam_a = step(r1, r2, r3)
        for _ in range(REFINE):
            r3_ = r3 - BA @ xk - QA @ t
            dx, dt, dl = step(r1 - self.K_kk @ xk - BA.T @ lam_a, r2 - QA.T @ lam_a,
                              r3_ if CA is None else r3_ + CA @ lam_a)
            xk, t, lam_a = xk + dx, t + dt, lam_a + dl
        x = np.zeros(self.ref.model.disc.ndof)
        x[keep] = xk
        spread[:] = 0.0
        spread[ia] = lam_a
        return self._held_out(x + self.Rt @ t), spread, t

    def full_contact(self, bore: Bore, extra: np.ndarray | None = None) -> np.ndarray:
        """Multipliers with every one active (bonded contact), optionally for the initial
        gap plus ``extra`` (weighted, per multiplier): the linear branch of the LCP, on the
        installation's current contact line (:attr:`contact_edge`)."""
        fg = self.gas_load(bore.gas_pressure)
        Gg = self.flex.solve(fg) if bore.gas_pressure else np.zeros_like(self.Gf)
        b = self.mult.weighted(self.initial_gap(bore)) - self.mult.B @ (self.Gf + Gg)
        if extra is not None:
            b = b + extra
        H = self.W
        k = self.Q.shape[1]
        S = np.block([[H, -self.Q], [self.Q.T, np.zeros((k, k))]])
        z = np.linalg.solve(S, np.r_[-b, self.Rt.T @ (self.ref.eigen_load + fg)])
        return z[:-k]


def install(ring: Ring, bore: Bore, **kwargs) -> InstalledRing:
    """The free ``ring`` (circle with a gap, a free shape, or closed) in ``bore``.

    Keywords go to :class:`Installation` (``elements``, ``intervals``, ``shear``, ``tips``).
    """
    return Installation(ring, bore.diameter, **kwargs).solve(bore)


def conformability(inst: Installation, bore: Bore, order: int, phase: float = 0.0) -> float:
    """Largest amplitude [m] of the distortion a cos(n (θ − φ)) added to ``bore`` that the
    ring follows without lifting off anywhere (the contact stays whole), on the contact
    line the ring rests on in ``bore`` (:meth:`Installation.solve`).

    While the contact is whole the problem is linear in the amplitude, q = q₀ + a q₁; the
    answer is the smallest q₀ / (−q₁) where q₁ < 0, over the line load sampled every
    1/16 deg and the tip forces. 0 when the ring already shows light in ``bore``; inf if the
    load falls nowhere.
    """
    if bore.contact_stiffness is not None:
        raise RingsuiteError("conformability is defined on a rigid liner")
    # on the contact line the ring rests on in ``bore`` (a flat face's edge; not the last
    # solve's, whatever it was); the face's middle where nothing presses it
    inst._use_line(np.zeros_like(inst.contact_edge))
    if np.isinf(inst._face_profile.crown_radius):
        try:
            inst.use_line_of(inst.solve(bore, second_order=False))
        except RingsuiteError:
            inst._use_line(np.zeros_like(inst.contact_edge))
    lam0 = inst.full_contact(bore)
    if np.any(lam0 < 0.0):
        return 0.0
    s = inst.mult.quad_s
    if inst.mult.tips:
        s = np.r_[0.0, s, inst.ref.model.ring.length]
    unit = Bore(bore.diameter, ((int(order), 1.0, float(phase)),))
    extra = inst.mult.weighted(unit.deviation(inst.ref.angle(s)))
    lam1 = inst.full_contact(Bore(bore.diameter), extra) - inst.full_contact(Bore(bore.diameter))
    # the line load itself, finely sampled (a B-spline's coefficients only bound it), and
    # the tip forces
    grid = np.linspace(0.0, inst.ref.model.ring.length, 4 * 1440 + 1)
    m = inst.mult
    v0, v1 = m.line_load(lam0, grid), m.line_load(lam1, grid)
    if m.tips:
        v0, v1 = np.r_[v0, lam0[0], lam0[-1]], np.r_[v1, lam1[0], lam1[-1]]
    down = v1 < -1e-12 * np.abs(v1).max(initial=0.0)
    if not np.any(down):
        return math.inf
    return float(np.min(np.maximum(v0[down], 0.0) / -v1[down]))


__all__ = ["Installation", "conformability", "install"]


def _order0(bore: Bore) -> float:
    """The bore's order-0 amplitude [m]: its uniform widening (negative: narrower)."""
    return sum(a for n, a, _ in bore.distortion if n == 0)


def _widened(bore: Bore) -> float:
    """The radius [m] by which the bore's narrowest circle about its (order-1 shifted)
    centre exceeds D/2 at least: order 0 less the amplitudes of orders 2..12."""
    return _order0(bore) - sum(a for n, a, _ in bore.distortion if n >= 2)
