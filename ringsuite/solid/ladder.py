"""The ladders that climb: the rungs solved so far, their estimate, and the cost printed.

:class:`Ladder` climbs the preset ladder (section and arc orders raised together) until
the last rung's worst estimate (:func:`ringsuite.solid.estimates.estimate_errors`) meets
the tolerance, a rung would exceed ``max_dof``, or its estimated peak the memory budget;
:class:`DirectionLadder` refines the section or the arc, whichever estimate dominates
(:func:`ringsuite.solid.estimates.direction_estimates`; docs/solid_fea.md derives and
measures it). Each says what a rung cost and what the next will (:func:`next_rung_seconds`).
Both are driven by :func:`ringsuite.solid.refine.converged_modes`.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult
from ringsuite.resources.eta import scaled_seconds
from ringsuite.resources.memory import MemoryBudgetError
from ringsuite.ring import Ring
from ringsuite.solid.estimates import (
    Rung,
    direction_estimates,
    estimate_errors,
    matched_frequencies,
)
from ringsuite.solid.memory import mesh_dof
from ringsuite.solid.mesh import MeshSpec, rung_name
from ringsuite.solid.modes import solid_modes

#: Arc elements of the ``directions`` ladder when ``n_arc`` is not given: the fewest
#: ``fea --n-arc`` takes (a quarter of the ring each). The ladder refines the arc by its
#: order p, whose error falls faster than geometrically on the smooth modes; on fewer,
#: higher-order elements it meets a tolerance at fewer DOF (measured: docs/solid_fea.md).
DIRECTIONS_N_ARC = 4


class Ladder:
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

    def tried(self, s: MeshSpec) -> str:
        """The rungs solved so far and ``s``, the one refused, by name (a message's start)."""
        name = rung_name(s)
        if not self.rungs:
            return f"the ladder's first rung, {name}"
        done = "; ".join(rung_name(r.spec) for r in self.rungs)
        return f"the ladder's next rung, {name} (after {done})"

    def solve_within_memory(self, s: MeshSpec, tol: float | None, n_dof: int) -> bool:
        """:meth:`solve` rung ``s``; False (the reason in ``stop_detail``, said) when its
        estimated peak is above the memory budget (refused before its assembly or its
        numeric factorisation) or its factorisation runs out of memory."""
        try:
            self.solve(s, tol)
        except MemoryBudgetError as exc:
            self.stop_detail = f"{self.tried(s)}: {exc}"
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


class DirectionLadder(Ladder):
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
