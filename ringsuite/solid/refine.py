"""Error estimates of the solid frequencies from a refinement ladder; refinement to a tolerance.

The presets are rungs of a p-refinement ladder (:func:`ringsuite.solid.mesh.mesh_level`):
the same geometric mesh with the section and arc orders raised by one per rung. The
discrete spaces are nested (up to the polynomial approximation of the arc geometry),
so by the min-max principle every frequency falls monotonically toward the exact one
as the rung rises, and the differences between rungs estimate the error:

* two rungs, frequencies f₁ (coarser) and f₂: the error of f₂ is estimated as
  e₂ = |f₁ − f₂| — an upper bound whenever the error at least halves per rung;
* three or more rungs: the observed ratio ρ = |f₂ − f₃| / |f₁ − f₂| of the last two
  differences (clipped to [``RATIO_MIN``, ``RATIO_MAX``]) extrapolates the geometric
  tail, e₃ = |f₂ − f₃| ρ / (1 − ρ) (Aitken's Δ², Richardson with an observed rate).

Rungs are matched by mode index (the ring's low modes are well separated; each rung
is solved for two extra modes so that a swap at the last requested mode shows up as
a jump in the estimate rather than passing unnoticed); the closed ring's by kind and
rank within the kind (:func:`matched_frequencies`), since its in-plane and
out-of-plane pairs of one order can lie closer than a coarse rung's error.

:func:`converged_modes` solves the starting preset and the two rungs below it (cheap:
each rung costs a fraction of the next), then, with a tolerance, climbs the ladder
until every relative estimate is below it (or a rung would exceed ``max_dof``).
docs/solid_fea.md compares the estimates with the true errors against converged
references.

``ladder="directions"`` estimates the section and the arc separately: the error is, to
leading order, a section part plus an arc part (:func:`direction_estimates`), each
measured along its own line of meshes, and the ladder refines the part that dominates
(:class:`_DirectionLadder`); docs/solid_fea.md derives and measures it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult
from ringsuite.resources.eta import scaled_seconds
from ringsuite.resources.memory import MemoryBudgetError, budget_or_default
from ringsuite.ring import Ring
from ringsuite.solid.memory import check_rungs, mesh_dof
from ringsuite.solid.mesh import MESH_PRESETS, MeshSpec
from ringsuite.solid.modes import check_bc, rigid_body_count, solid_modes

#: Bounds of the observed per-rung error ratio used to extrapolate (three rungs or more).
RATIO_MIN = 0.2
RATIO_MAX = 0.9

#: Default largest problem :func:`converged_modes` will set up [free DOF].
MAX_DOF = 400_000

#: The refinement ladders of :func:`converged_modes`.
LADDERS = ("rungs", "directions")

#: Arc elements of the ``directions`` ladder when ``n_arc`` is not given: the fewest
#: ``fea --n-arc`` takes (a quarter of the ring each). The ladder refines the arc by its
#: order p, whose error falls faster than geometrically on the smooth modes; on fewer,
#: higher-order elements it meets a tolerance at fewer DOF (measured: docs/solid_fea.md).
DIRECTIONS_N_ARC = 4


@dataclass(frozen=True)
class Rung:
    """One solved mesh of a refinement ladder.

    Attributes
    ----------
    spec : MeshSpec
        The recipe.
    n_dof : int
        Free DOFs [-].
    seconds : float
        Wall time of mesh, assembly and solve [s].
    frequencies_hz : ndarray (k,)
        Elastic frequencies [Hz] (two more than requested).
    kinds : tuple of str
        ``in-plane`` / ``out-of-plane`` of each frequency (empty: unknown).
    cpu_seconds : float
        CPU time of this process for mesh, assembly and solve [s] (NaN: not measured).
    """

    spec: MeshSpec
    n_dof: int
    seconds: float
    frequencies_hz: np.ndarray
    kinds: tuple = ()
    cpu_seconds: float = math.nan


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

    def to_dict(self) -> dict:
        """:meth:`ModalResult.to_dict` of the result plus ``"error_estimate"``."""
        out = self.result.to_dict()
        out["error_estimate"] = self.estimate_dict()
        return out


def estimate_errors(frequencies: Sequence[np.ndarray]) -> np.ndarray:
    """Error estimate [Hz] of the last of successive rungs' frequencies (coarsest first).

    Parameters
    ----------
    frequencies : sequence of ndarray (k,)
        At least two rungs, matched by index.

    Returns
    -------
    ndarray (k,)
        Two rungs: |f₁ − f₂|. More: |Δ| ρ / (1 − ρ) with the observed ratio ρ of the
        last two differences, clipped to [RATIO_MIN, RATIO_MAX].
    """
    f = [np.asarray(x, dtype=float) for x in frequencies]
    if len(f) < 2:
        raise RingsuiteError("an error estimate needs at least two meshes")
    k = min(len(x) for x in f)
    f = [x[:k] for x in f]
    d_last = np.abs(f[-2] - f[-1])
    if len(f) == 2:
        return d_last
    d_prev = np.abs(f[-3] - f[-2])
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.where(d_prev > 0, d_last / d_prev, RATIO_MAX)
    rho = np.clip(rho, RATIO_MIN, RATIO_MAX)
    return d_last * rho / (1.0 - rho)


def matched_frequencies(rungs: Sequence[Rung], by_kind: bool = False) -> list[np.ndarray]:
    """Every rung's frequencies in the order of the last rung's modes [Hz].

    By index (``by_kind`` False), or, ``by_kind``, mode i of the last rung meets in every
    rung the mode of the same kind and the same rank among that kind (the j-th in-plane
    with the j-th in-plane), falling back to index i where a rung has too few of the
    kind. The closed ring's in-plane and out-of-plane pairs of one order n lie close
    (0.4 % apart at n = 6 on a round section) and a coarse rung can sort them the other
    way round; a degenerate pair keeps its two members adjacent within its kind, so the
    pair meets the pair.
    """
    last = rungs[-1]
    if not by_kind or any(len(r.kinds) != len(r.frequencies_hz) for r in rungs):
        return [r.frequencies_hz for r in rungs]
    ref = np.asarray(last.kinds)
    rank = np.array([np.count_nonzero(ref[:i] == k) for i, k in enumerate(ref)])
    out = []
    for r in rungs:
        kinds = np.asarray(r.kinds)
        idx = np.arange(min(len(r.frequencies_hz), len(ref)))
        for i in range(idx.size):
            same = np.flatnonzero(kinds == ref[i])
            if rank[i] < same.size:
                idx[i] = same[rank[i]]
        out.append(np.asarray(r.frequencies_hz)[idx])
    return out


def direction_estimates(freqs: dict, q: int, p: int, q_arc: int
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Section and arc error estimates [Hz] of the mesh of section order q, arc order p.

    The error splits into a section part and an arc part, f(q, p) − f ≈ S(q) + A(p)
    (docs/solid_fea.md derives it and measures it: an arc step changes the frequencies
    by the same amount at every section order, a section step by the same at every
    resolved arc order). Each part is estimated along its own line of meshes by
    :func:`estimate_errors`, and the estimate of (q, p) is their sum.

    Parameters
    ----------
    freqs : dict
        (section order, arc order) → frequencies [Hz] of the solved meshes, matched to
        the same modes.
    q, p : int
        The mesh estimated (it need not be solved).
    q_arc : int
        Section order of the arc line: (q_arc, p − 2), (q_arc, p − 1), (q_arc, p).

    Returns
    -------
    (ndarray, ndarray)
        The section estimate (from (q − 2, p′), (q − 1, p′), (q, p′) at the highest arc
        order p′ where at least the last two are solved) and the arc estimate (at least
        (q_arc, p − 1) and (q_arc, p) solved) [Hz]; inf where a line has fewer than two
        meshes.
    """
    k = min(len(f) for f in freqs.values())
    arc = _line(freqs, [(q_arc, p - 2), (q_arc, p - 1), (q_arc, p)], k)
    levels = sorted({b for (a, b) in freqs if a == q and (q - 1, b) in freqs}, reverse=True)
    section = (_line(freqs, [(q - 2, levels[0]), (q - 1, levels[0]), (q, levels[0])], k)
               if levels else np.full(k, np.inf))
    return section, arc


def _line(freqs: dict, keys: list, k: int) -> np.ndarray:
    """:func:`estimate_errors` of the solved tail of ``keys`` (inf: fewer than two)."""
    line = []
    for key in reversed(keys):
        if key not in freqs:
            break
        line.insert(0, np.asarray(freqs[key])[:k])
    return estimate_errors(line) if len(line) >= 2 else np.full(k, np.inf)


def _spec_of(mesh: str | MeshSpec) -> MeshSpec:
    if isinstance(mesh, MeshSpec):
        return mesh
    if mesh not in MESH_PRESETS:
        raise RingsuiteError(f"mesh must be one of {', '.join(MESH_PRESETS)}, got {mesh!r}")
    return MESH_PRESETS[mesh]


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
        whose estimate dominates (:class:`_DirectionLadder`, docs/solid_fea.md), on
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
    unknown = set(options) - {"clamp_arc", "n_arc", "cell", "eigensolver", "memory"}
    if unknown:
        raise RingsuiteError(f"converged_modes got unknown option(s) {', '.join(sorted(unknown))}"
                             " (clamp_arc, n_arc, cell, eigensolver, memory)")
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
        walk = _DirectionLadder(ring, bc, n_modes, options, progress, by_kind)
        first = replace(start[0], n_arc=DIRECTIONS_N_ARC)  # (an n_arc option overrides it)
        reason, converged = walk.climb(first, tol, max_dof, mesh_options)
        return ConvergedModes(_trim(walk.answer, n_modes), walk.final_estimate()[:n_modes],
                              walk.rungs, tol, converged, reason, "section + arc steps",
                              walk.stop_detail)
    # every starting rung is solved: refuse at once if one does not fit (its mesh counted
    # and its factor's symbolic analysis run, nothing assembled), not after the others
    check_rungs(options["memory"], ring, start, bc, n_modes + 2,
                options.get("eigensolver", "direct"), **mesh_options)
    steps = _Ladder(ring, bc, n_modes, options, progress, by_kind)
    for s in start:
        steps.solve(s, tol)
    reason, converged = "no tolerance", True
    if tol is not None:
        reason, converged = steps.climb(spec, tol, max_dof, max_level, mesh_options)
    final = _trim(steps.last, n_modes)
    return ConvergedModes(final, steps.estimate()[:n_modes], steps.rungs, tol, converged,
                          reason, stop_detail=steps.stop_detail)


class _Ladder:
    """The rungs solved so far, their estimate, and the cost printed as the ladder climbs.

    Only the last rung's modes are kept (``last``): a rung below it is needed for its
    frequencies alone, so its shapes and mesh go once the next rung is solved (kept until
    then: the answer when the next rung fails for memory).
    """

    def __init__(self, ring: Ring, bc: str, n_modes: int, options: dict, progress,
                 by_kind: bool) -> None:
        self.ring, self.bc, self.n_modes, self.options = ring, bc, n_modes, options
        self.progress, self.by_kind = progress, by_kind
        self.rungs: list[Rung] = []
        self.last: ModalResult | None = None
        self.stop_detail = ""

    def say(self, msg: str) -> None:
        if self.progress is not None:
            self.progress(msg)

    def estimate(self) -> np.ndarray:
        """Error estimate of the last rung's frequencies from it and the rungs below [Hz]."""
        return estimate_errors(matched_frequencies(self.rungs, self.by_kind))

    def worst(self) -> float:
        """Largest relative estimate of the asked modes on the last rung [-]."""
        f = self.rungs[-1].frequencies_hz[:self.n_modes]
        return float(np.max(self.estimate()[:self.n_modes] / f))

    def solve(self, s: MeshSpec, tol: float | None) -> None:
        """Solve rung ``s`` (``n_modes`` + 2 modes) and print its cost and worst estimate."""
        self.say(f"rung {s.level or '-'}: section order {s.section_order}, "
                 f"arc order {s.arc_order} ...")
        t0, c0 = time.perf_counter(), time.process_time()
        res = solid_modes(self.ring, self.bc, self.n_modes + 2, mesh=s, progress=self.progress,
                          **self.options)
        rung = Rung(s, res.n_dof, time.perf_counter() - t0, res.frequencies_hz,
                    tuple(res.kinds), time.process_time() - c0)
        self.rungs.append(rung)
        self.last = res
        total = sum(r.seconds for r in self.rungs)
        cpu = sum(r.cpu_seconds for r in self.rungs)
        est = (f"worst estimate {self.worst():.2g}" + (f" (tol {tol:g})" if tol else "")
               if len(self.rungs) > 1 else "no estimate yet")
        self.say(f"ladder: rung {s.level or '-'} {res.n_dof} DOF {rung.seconds:.1f} s, CPU "
                 f"{rung.cpu_seconds:.1f} s (ladder {total:.1f} s, CPU {cpu:.1f} s), {est}")

    def solve_within_memory(self, s: MeshSpec, tol: float | None, n_dof: int) -> bool:
        """:meth:`solve` rung ``s``; False (the reason in ``stop_detail``, said) when its
        estimated peak is above the memory budget (refused before its assembly or its
        numeric factorisation) or its factorisation runs out of memory."""
        try:
            self.solve(s, tol)
        except MemoryBudgetError as exc:
            self.stop_detail = f"rung {s.level or '-'}: {exc}"
        except MemoryError:  # SuperLU's factor outgrew its (32-bit) storage
            self.stop_detail = f"the factorisation of {n_dof} DOF ran out of memory"
        else:
            return True
        self.say(f"{self.stop_detail}: stopping at the last rung that fit")
        return False

    def climb(self, spec: MeshSpec, tol: float, max_dof: int, max_level: int,
              mesh_options: dict) -> tuple[str, bool]:
        """Refine from ``spec`` until the last rung's worst estimate is ≤ ``tol``: the
        first rung that meets it is the answer (its estimate is from it and the rungs
        below, none above). Returns (stop reason, converged)."""
        while self.worst() > tol:
            nxt = spec.refined()
            if nxt == spec or (nxt.level and nxt.level > max_level):
                return "max_level", False
            n_dof = mesh_dof(self.ring, nxt, self.bc, **mesh_options)
            if n_dof > max_dof:
                self.say(f"next rung needs {n_dof} DOF > max_dof {max_dof}: stopping")
                return "max_dof", False
            eta = next_rung_seconds(self.rungs, n_dof)
            if eta is not None:
                self.say(f"next rung: {n_dof} DOF, ETA {eta:.0f} s (the rungs so far scaled "
                         "as time ∝ DOF^p)")
            if not self.solve_within_memory(nxt, tol, n_dof):
                return "memory", False
            spec = nxt
        return "tolerance met", True


class _DirectionLadder(_Ladder):
    """The ``directions`` ladder: an arc line at the lowest section order (cheap), and
    section steps at the arc order reached, each direction estimated from its own steps
    (:func:`direction_estimates`); the direction whose estimate dominates on the worst
    mode is refined, the arc first while its estimate alone exceeds the tolerance (a
    section step measured on an arc that does not resolve the mode does not carry over:
    docs/solid_fea.md). The answer is the first mesh whose summed estimate meets the
    tolerance; the meshes of the highest section order solved keep their modes."""

    def run(self, q: int, p: int, tol: float, max_dof: int, mesh_options: dict) -> bool:
        """Solve (q, p) unless solved; False when it exceeds ``max_dof``."""
        if (q, p) in self.kept or any(self._key(r) == (q, p) for r in self.rungs):
            return True
        spec = replace(self.spec0, level=0, section_order=q, arc_order=p,
                       tri_n_thick=max(1, q - 1))
        n_dof = mesh_dof(self.ring, spec, self.bc, **mesh_options)
        if n_dof > max_dof:
            self.say(f"next mesh needs {n_dof} DOF > max_dof {max_dof}: stopping")
            return False
        at, self.at = getattr(self, "at", None), (q, p)  # (the estimate the solve prints)
        if not self.solve_within_memory(spec, tol, n_dof):
            self.at = at
            return False
        top = max(self._key(r)[0] for r in self.rungs)
        self.kept = {key: res for key, res in self.kept.items() if key[0] == top}
        if q == top:
            self.kept[(q, p)] = self.last
        return True

    @staticmethod
    def _key(r: Rung) -> tuple[int, int]:
        return r.spec.section_order, r.spec.arc_order

    def table(self) -> dict:
        """(section order, arc order) → frequencies of every solved mesh, matched [Hz]."""
        matched = matched_frequencies(self.rungs, self.by_kind)
        return {self._key(r): f for r, f in zip(self.rungs, matched, strict=True)}

    def relative(self, q: int, p: int) -> tuple[np.ndarray, np.ndarray]:
        """Relative section and arc estimates of (q, p), the asked modes [-]."""
        e_s, e_a = direction_estimates(self.table(), q, p, self.q_arc)
        f = self.rungs[-1].frequencies_hz[:e_s.size]
        return e_s[:self.n_modes] / f[:self.n_modes], e_a[:self.n_modes] / f[:self.n_modes]

    def worst(self) -> float:
        rel_s, rel_a = self.relative(*self.at)
        return float(np.max(rel_s + rel_a))

    @property
    def answer(self) -> ModalResult:
        """The modes of the answer mesh ``at``."""
        return self.kept[self.at]

    def final_estimate(self) -> np.ndarray:
        """Summed estimate of the answer's frequencies [Hz] (inf: a direction unmeasured)."""
        e_s, e_a = direction_estimates(self.table(), *self.at, self.q_arc)
        return e_s + e_a

    def climb(self, start: MeshSpec, tol: float, max_dof: int, mesh_options: dict
              ) -> tuple[str, bool]:
        """Refine from ``start`` until the summed estimate meets ``tol``; (reason,
        converged). Stopped short, the answer is the most refined mesh of the highest
        section order solved."""
        self.spec0, self.kept = start, {}
        reason = self._walk(start, tol, max_dof, mesh_options)
        if reason == "max_dof" and self.stop_detail:
            reason = "memory"
        if not self.kept:
            raise RingsuiteError(self.stop_detail or f"max_dof {max_dof} is below the first "
                                 "mesh of the directions ladder")
        if reason != "tolerance met":
            self.at = max(self.kept, key=lambda kp: kp[1])
        return reason, reason == "tolerance met"

    def _walk(self, start: MeshSpec, tol: float, max_dof: int, mesh_options: dict) -> str:
        """The refinement loop of :meth:`climb`; returns the stop reason."""
        self.q_arc = q = start.section_order
        p = start.arc_order
        for key in ((q, p), (q, p + 1)):
            if not self.run(*key, tol, max_dof, mesh_options):
                return "max_dof"
        p += 1
        while True:
            rel_s, rel_a = self.relative(q, p)
            worst = int(np.argmax(rel_s + rel_a))
            if rel_s[worst] + rel_a[worst] <= tol:
                return "tolerance met" if self.run(q, p, tol, max_dof, mesh_options) \
                    else "max_dof"
            arc = bool(np.max(rel_a) > tol or rel_a[worst] >= rel_s[worst])
            self.say(f"mode {worst + 1}: section estimate {rel_s[worst]:.2g}, arc estimate "
                     f"{rel_a[worst]:.2g}: refining the {'arc' if arc else 'section'}")
            q, p = (q, p + 1) if arc else (q + 1, p)
            if q > 8 or p > 10:
                return "max_level"
            for key in [(self.q_arc, p)] if arc else [(q - 1, p), (q, p)]:
                if not self.run(*key, tol, max_dof, mesh_options):
                    return "max_dof"


def next_rung_seconds(rungs: list[Rung], n_dof: int) -> float | None:
    """The estimated wall time [s] of a rung of ``n_dof`` DOF from the rungs solved
    (:func:`ringsuite.resources.eta.scaled_seconds`: the last one's time scaled by
    (n_dof / its DOF)^p, p the log-log slope of the last two clipped to [1, 3]; 1.5,
    sparse factorisation of a 3D mesh, with one rung); None with none."""
    return scaled_seconds([(r.n_dof, r.seconds) for r in rungs], n_dof, p_default=1.5)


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
