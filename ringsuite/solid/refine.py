"""Solid modes with an error estimate per frequency; refinement to a tolerance.

:func:`converged_modes` solves the starting preset and the two rungs below it (cheap:
each rung costs a fraction of the next), estimates each frequency's error from them
(:mod:`ringsuite.solid.estimates`), then, with a tolerance, climbs the ladder
(:mod:`ringsuite.solid.ladder`) until every relative estimate is below it (or a rung
would exceed ``max_dof``, or the memory budget). ``ladder="directions"`` estimates the
section and the arc separately and refines the part that dominates
(:class:`~ringsuite.solid.ladder.DirectionLadder`). :func:`modes_with_error` is the
study kinds' cheaper reading: the modes on one rung and a bound from the rung above.
docs/solid_fea.md derives and measures both.

The estimates' and the ladders' public names are re-exported here (``RATIO_MIN``,
``Rung``, ``estimate_errors``, ``matched_frequencies``, ``direction_estimates``,
``DIRECTIONS_N_ARC``, ``next_rung_seconds``), where they were defined before the split.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.modal.result import ModalResult
from ringsuite.resources.memory import MemoryBudgetError, budget_or_default
from ringsuite.ring import Ring
from ringsuite.solid.estimates import (
    RATIO_MAX,
    RATIO_MIN,
    Rung,
    direction_estimates,
    estimate_errors,
    matched_frequencies,
)
from ringsuite.solid.ladder import DIRECTIONS_N_ARC, DirectionLadder, Ladder, next_rung_seconds
from ringsuite.solid.memory import check_rungs, mesh_dof
from ringsuite.solid.mesh import MESH_PRESETS, MeshSpec
from ringsuite.solid.modes import check_bc, rigid_body_count, solid_modes

__all__ = [
    "DIRECTIONS_N_ARC", "LADDERS", "MAX_DOF", "RATIO_MAX", "RATIO_MIN", "RUNG_ABOVE_FACTOR",
    "TOL_FLOOR", "ConvergedModes", "Rung", "check_tolerance", "converged_modes",
    "direction_estimates", "estimate_errors", "matched_frequencies", "modes_with_error",
    "next_rung_seconds",
]


#: Default largest problem :func:`converged_modes` will set up [free DOF].
MAX_DOF = 400_000


#: Smallest relative tolerance :func:`converged_modes` takes [-]: the frequencies of one
#: rung are resolved no better than the eigen solve's round-off (the same rung factorised
#: by rslab's LDLᵀ and by SuperLU: up to 2.5e-9 apart, the rectangle's rung 3, ten modes;
#: docs/resources.md), so an estimate below it is no measure of the mesh's error and no
#: mesh, in any budget, can be shown to meet a tolerance below it.
TOL_FLOOR = 1e-9


def check_tolerance(tol: float, name: str = "tol") -> None:
    """Refuse a ``tol`` no mesh can meet (below :data:`TOL_FLOOR`), before any solve;
    ``name`` is what the message calls it (the command line's ``--tol``)."""
    if tol < TOL_FLOOR:
        raise RingsuiteError(
            f"{name} {tol:g} is below what any mesh can meet: the solid's frequencies are "
            f"resolved to about 2.5e-9 (the eigen solve's round-off), so the smallest "
            f"tolerance is {TOL_FLOOR:g}")


#: The keyword options :func:`converged_modes` passes on to each rung's solve.
SOLID_OPTIONS = ("clamp_arc", "n_arc", "cell", "eigensolver", "memory")

#: The refinement ladders of :func:`converged_modes`.
LADDERS = ("rungs", "directions")


@dataclass(frozen=True)
class ConvergedModes:
    """The finest solved rung with an error estimate per frequency.

    Attributes
    ----------
    result : ModalResult
        Modes of the finest rung (the requested number).
    error_estimate_hz : ndarray (k,)
        Estimated |f − f_exact| of each frequency of ``result`` [Hz].
    rungs : list of Rung
        Every solved rung, coarsest first.
    tol : float or None
        Requested relative tolerance [-].
    converged : bool
        True when every relative estimate is ≤ ``tol`` (always True without one).
    stop_reason : str
        Why the ladder stopped ("tolerance met", "no tolerance", "max_dof", "max_level",
        "memory": the next rung's estimated peak was above the memory budget, or its
        factorisation ran out of memory).
    method : str or None
        How the estimate was made (None: from the rungs, "rung differences" with two and
        "geometric extrapolation" with three or more; "section + arc steps":
        :func:`direction_estimates`).
    stop_detail : str
        What stopped it, in words (the memory refusal's estimate and budget; "" else).
    """

    result: ModalResult
    error_estimate_hz: np.ndarray
    rungs: list = field(default_factory=list)
    tol: float | None = None
    converged: bool = True
    stop_reason: str = "no tolerance"
    method: str | None = None
    stop_detail: str = ""

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Frequencies of the finest rung [Hz]."""
        return self.result.frequencies_hz

    @property
    def relative_error_estimate(self) -> np.ndarray:
        """Estimated relative error of each frequency [-]."""
        return self.error_estimate_hz / self.result.frequencies_hz

    def estimate_dict(self) -> dict:
        """The estimates as plain data: per-mode estimates, method, tolerance and the ladder.

        This is what ``ringsuite fea --json`` prints under ``"error_estimate"`` (the rest
        of its keys are those of :meth:`ringsuite.modal.result.ModalResult.to_dict`).
        """
        k = len(self.result.frequencies_hz)
        return {
            "method": self.method or ("rung differences" if len(self.rungs) < 3
                                      else "geometric extrapolation"),
            "tol": self.tol,
            "converged": bool(self.converged),
            "stop_reason": self.stop_reason,
            "stop_detail": self.stop_detail,
            "error_estimate_hz": [float(e) for e in self.error_estimate_hz],
            "relative_error_estimate": [float(r) for r in self.relative_error_estimate],
            "rungs": [
                {"level": r.spec.level, "section_order": r.spec.section_order,
                 "arc_order": r.spec.arc_order, "tri_n_thick": r.spec.tri_n_thick,
                 "n_arc": r.spec.n_arc,
                 "n_dof": int(r.n_dof), "seconds": float(r.seconds),
                 "frequencies_hz": [float(f) for f in r.frequencies_hz[:k]]}
                for r in self.rungs
            ],
        }

    def table(self) -> str:
        """The modes as a text table: frequency, its estimated error (absolute and
        relative) and kind."""
        head = f"{'#':>3}  {'f [Hz]':>10}  {'± [Hz]':>9}  {'relative':>9}  kind"
        rows = [head] + [
            f"{i:>3}  {f:>10.3f}  {e:>9.2g}  {r:>9.1e}  {kind}"
            for i, (f, e, r, kind) in enumerate(zip(
                self.frequencies_hz, self.error_estimate_hz, self.relative_error_estimate,
                self.result.kinds, strict=True), 1)]
        return "\n".join(rows)

    def summary(self) -> str:
        """One screen: the finest rung, the ladder's stop and why, then :meth:`table`."""
        tol = "no tolerance" if self.tol is None else f"tol {self.tol:g}"
        met = "met" if self.converged else "NOT met"
        detail = f" ({self.stop_detail})" if self.stop_detail else ""
        return (f"3D solid modes, {self.result.bc}: {self.result.n_modes} elastic on "
                f"{self.result.n_dof} DOF after {len(self.rungs)} rungs; {tol} {met}, "
                f"stopped: {self.stop_reason}{detail}; estimate by "
                f"{self.estimate_dict()['method']}\n{self.table()}")

    def __repr__(self) -> str:
        shown = ", ".join(f"{f:.2f}" for f in self.frequencies_hz[:8])
        more = ", ..." if len(self.frequencies_hz) > 8 else ""
        worst = float(np.max(self.relative_error_estimate, initial=0.0))
        return (f"ConvergedModes(frequencies_hz=[{shown}{more}], worst relative estimate "
                f"{worst:.1e}, converged={self.converged}, stop_reason={self.stop_reason!r}, "
                f"n_dof={self.result.n_dof})")

    def to_dict(self) -> dict:
        """:meth:`ModalResult.to_dict` of the result plus ``"error_estimate"``."""
        out = self.result.to_dict()
        out["error_estimate"] = self.estimate_dict()
        return out


def _spec_of(mesh: str | MeshSpec) -> MeshSpec:
    if isinstance(mesh, MeshSpec):
        return mesh
    if mesh not in MESH_PRESETS:
        raise RingsuiteError(f"mesh must be one of {', '.join(MESH_PRESETS)}, got {mesh!r}")
    return MESH_PRESETS[mesh]


@checked_call
def converged_modes(
    ring: Ring,
    bc: str = "free-free",
    n_modes: int = 8,
    *,
    mesh: str | MeshSpec = "medium",
    tol: float | None = None,
    max_dof: int = MAX_DOF,
    max_level: int = 8,
    ladder: str = "rungs",
    progress=None,
    **options,
) -> ConvergedModes:
    """Solid modes on a preset with an error estimate, refined to ``tol`` if given.

    Parameters
    ----------
    ring, bc, n_modes
        As :func:`ringsuite.solid.modes.solid_modes`.
    mesh : str or MeshSpec
        Starting rung (a preset name or a recipe); the two rungs below it are solved
        too, for the estimate.
    tol : float, optional
        Relative tolerance on every frequency's estimate [-]: climb the ladder until
        every estimate is below it.
    max_dof : int
        Do not solve a rung with more free DOFs than this (the ladder stops there,
        ``converged = False``).
    max_level : int
        Highest rung index to climb to.
    ladder : {"rungs", "directions"}
        ``rungs``: the preset ladder (section and arc orders raised together).
        ``directions``: with ``tol``, a section estimate and an arc estimate, each from
        its own steps, summed (:func:`direction_estimates`), refining the direction
        whose estimate dominates (:class:`DirectionLadder`, docs/solid_fea.md), on
        ``n_arc`` arc elements (default :data:`DIRECTIONS_N_ARC`).
    progress : callable(str), optional
        Progress messages.
    **options
        The other mesh and clamp options of :func:`ringsuite.solid.modes.solid_modes`
        (``clamp_arc``, ``n_arc``, ``cell``, ``eigensolver``), applied on every rung, and
        its ``memory`` budget: a rung whose estimated peak exceeds it is not solved and the
        ladder stops at the last rung that fit (``stop_reason`` "memory"); the starting
        rungs must fit (else :class:`ringsuite.resources.memory.MemoryBudgetError`).

    Returns
    -------
    ConvergedModes
    """
    if tol is not None and not (isinstance(tol, (int, float)) and math.isfinite(tol)
                                and tol > 0):
        raise RingsuiteError(f"tol must be a positive number, got {tol!r}")
    if tol is not None:
        check_tolerance(tol)
    unknown = sorted(set(options) - set(SOLID_OPTIONS))
    if unknown:                # (a misspelt named argument lands here too: suggest those)
        import difflib
        import inspect

        named = [p for p in inspect.signature(converged_modes).parameters if p != "options"]
        near = difflib.get_close_matches(unknown[0], [*named, *SOLID_OPTIONS], n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise RingsuiteError(f"converged_modes: unknown keyword {', '.join(map(repr, unknown))}"
                             f"{hint} (options passed to each rung's solve: "
                             f"{', '.join(SOLID_OPTIONS)})")
    options["memory"] = budget_or_default(options.get("memory"))  # one limit per ladder
    if ladder not in LADDERS:
        raise RingsuiteError(f"ladder must be one of {', '.join(LADDERS)}, got {ladder!r}")
    if ladder == "directions" and tol is None:
        raise RingsuiteError("ladder 'directions' refines to a tolerance: give tol")
    spec = _spec_of(mesh)
    start = [spec.coarsened().coarsened(), spec.coarsened(), spec]
    start = [s for i, s in enumerate(start) if s not in start[:i]]
    if len(start) == 1:  # already the lowest rung: estimate from the rung above instead
        spec = spec.refined()
        start.append(spec)
    mesh_options = {k: v for k, v in options.items() if k in ("n_arc", "cell")}
    # every rung solves n_modes + 2 (the estimate matches modes by index): the coarsest
    # rung bounds what can be asked, checked before any solve (3 DOF per node, before the
    # clamp; solid_modes checks the free DOF exactly)
    check_bc(ring, bc)
    n_rigid = rigid_body_count(bc)
    dof = mesh_dof(ring, start[0], bc, **mesh_options)
    if n_modes + 2 + n_rigid >= dof - 1:
        raise RingsuiteError(
            f"{n_modes} elastic modes asked, but the error estimate's coarsest mesh ({dof} "
            f"DOF) gives at most {dof - 4 - n_rigid}; ask for fewer, a finer mesh, or no "
            "estimate")

    by_kind = bc == "closed"  # its pairs of one order sit close: match them by kind
    if ladder == "directions":
        walk = DirectionLadder(ring, bc, n_modes, options, progress, by_kind)
        first = replace(start[0], n_arc=DIRECTIONS_N_ARC)  # (an n_arc option overrides it)
        reason, converged = walk.climb(first, tol, max_dof, mesh_options)
        return ConvergedModes(_trim(walk.answer, n_modes), walk.final_estimate()[:n_modes],
                              walk.rungs, tol, converged, reason, "section + arc steps",
                              walk.stop_detail)
    # every starting rung is solved: refuse at once if one does not fit (its mesh counted
    # and its factor's symbolic analysis run, nothing assembled), not after the others
    check_rungs(options["memory"], ring, start, bc, n_modes + 2,
                options.get("eigensolver", "direct"), **mesh_options)
    steps = Ladder(ring, bc, n_modes, options, progress, by_kind)
    for s in start:
        steps.solve(s, tol)
    reason, converged = "no tolerance", True
    if tol is not None:
        reason, converged = steps.climb(spec, tol, max_dof, max_level, mesh_options)
    final = _trim(steps.last, n_modes)
    return ConvergedModes(final, steps.estimate()[:n_modes], steps.rungs, tol, converged,
                          reason, stop_detail=steps.stop_detail)


#: The bound on a rung's error from its difference to the rung above: when the error at
#: least halves per rung, e₁ = |f₁ − f₂| + e₂ ≤ |f₁ − f₂| + e₁/2, so e₁ ≤ 2 |f₁ − f₂|
#: (docs/reproducibility.md, "What the report's digits mean").
RUNG_ABOVE_FACTOR = 2.0


def modes_with_error(ring: Ring, bc: str = "free-free", n_modes: int = 8, *,
                     mesh: str | MeshSpec = "medium", max_dof: int = MAX_DOF,
                     **options) -> tuple[ModalResult, np.ndarray]:
    """The modes on ``mesh`` and the bound on each frequency's discretisation error from
    the rung above it.

    The rung above is solved for its frequencies only; the bound is
    :data:`RUNG_ABOVE_FACTOR` × |f(mesh) − f(rung above)|, matched as
    :func:`matched_frequencies` matches rungs. The ladder's own estimate of a rung from the
    rungs *below* it (:func:`converged_modes`) is not used: on the triangulated sections,
    re-meshed per rung, it came out below the difference to the rung above (the paper's
    section, medium, clamped-free, mode 1: 0.001 Hz against 0.0085 Hz; docs/reproducibility.md).

    Parameters
    ----------
    ring, bc, n_modes, options
        As :func:`ringsuite.solid.modes.solid_modes` (``clamp_arc``, ``n_arc``, ``cell``).
    mesh : str or MeshSpec
        The rung the modes are wanted on.
    max_dof : int
        The rung above is not solved beyond this many free DOF, nor above the ``memory``
        budget of ``options`` (the bound is then NaN).

    Returns
    -------
    result : ModalResult
        The ``n_modes`` modes on ``mesh``.
    error_hz : ndarray (n_modes,)
        The bound per frequency [Hz]; NaN where it is not known.
    """
    spec = _spec_of(mesh)
    above = spec.refined()
    res = solid_modes(ring, bc, n_modes + 2, mesh=spec, **options)
    err = np.full(n_modes, np.nan)
    mesh_options = {k: v for k, v in options.items() if k in ("n_arc", "cell")}
    if above != spec and mesh_dof(ring, above, bc, **mesh_options) <= max_dof:
        try:
            up = solid_modes(ring, bc, n_modes + 2, mesh=above, **options)
        except MemoryBudgetError:  # the rung above does not fit: the bound is not known
            return _trim(res, n_modes), err
        rungs = [Rung(spec, res.n_dof, 0.0, res.frequencies_hz, tuple(res.kinds)),
                 Rung(above, up.n_dof, 0.0, up.frequencies_hz, tuple(up.kinds))]
        f1, f2 = matched_frequencies(rungs[::-1], by_kind=bc == "closed")[::-1]
        k = min(n_modes, f1.size, f2.size)
        err[:k] = RUNG_ABOVE_FACTOR * np.abs(f1[:k] - f2[:k])
    return _trim(res, n_modes), err


def _trim(res: ModalResult, k: int) -> ModalResult:
    """The result restricted to its first ``k`` modes (shapes, kinds, fractions, centroid
    line and the solid extras' residual fractions); complete up to its last frequency."""
    if res.n_modes <= k:
        return res
    line = res.centroid_line
    line = replace(line, u=line.u[:k], v=line.v[:k], w=line.w[:k], phi=line.phi[:k])
    extras = res.extras
    if hasattr(extras, "residual_fraction"):
        extras = replace(extras, residual_fraction=extras.residual_fraction[:k])
    return replace(
        res,
        frequencies_hz=res.frequencies_hz[:k], shapes=res.shapes[:k], kinds=res.kinds[:k],
        fractions=res.fractions[:k], centroid_line=line,
        cutoff_hz=float(res.frequencies_hz[k - 1]), extras=extras,
    )
