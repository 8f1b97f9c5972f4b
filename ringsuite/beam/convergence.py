"""Discretisation convergence of the beam models: error vs grid size, order, cost."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring


@dataclass(frozen=True)
class ConvergenceTable:
    """Frequency error of one discretisation against a reference.

    Attributes
    ----------
    discretisation, formulation, bc : str
    sizes : ndarray
        Grid points (fd) or elements (hermite) [-].
    ndof : ndarray
        Reduced DOFs per size [-].
    h : ndarray
        Grid spacing / element length [m].
    frequencies_hz : ndarray, shape (len(sizes), n_modes)
    errors : ndarray, shape (len(sizes), n_modes)
        |f / f_ref − 1| [-].
    seconds : ndarray
        Wall time of one build + solve per size (best of ``repeat``) [s].
    reference_hz : ndarray
        The reference frequencies [Hz].
    order : float
        Observed order: log-log slope of the worst mode's error vs h over the
        sizes whose errors lie in the asymptotic, resolved window
        [1e-6, 1e-2] (below 1e-6 the eigen solver's round-off floor, ~1e-7,
        pollutes the error), up to the first size that reaches the floor: past it the
        error is round-off, which grows with n (a 24-element quintic model read 1.4e-6
        and pulled the fit from 8 to 2.7).
    """

    discretisation: str
    formulation: str
    bc: str
    sizes: np.ndarray
    ndof: np.ndarray
    h: np.ndarray
    frequencies_hz: np.ndarray
    errors: np.ndarray
    seconds: np.ndarray
    reference_hz: np.ndarray
    order: float

    def size_for(self, tol: float = 1e-3) -> int | None:
        """Smallest size whose worst-mode error is below ``tol`` (None if none)."""
        ok = np.flatnonzero(np.nan_to_num(self.errors.max(axis=1), nan=np.inf) < tol)
        return int(self.sizes[ok[0]]) if ok.size else None


def reference_frequencies(ring: Ring, bc: str, formulation: str, n_modes: int) -> np.ndarray:
    """Reference: quintic Hermite elements, 20 of them (converged to the ~1e-7 round-off
    floor of the eigen solver, which grows with n beyond that)."""
    return solve_modes(build_model(ring, bc, formulation, "hermite5", 20), n_modes).frequencies_hz


def convergence_table(ring: Ring, bc: str, formulation: str, discretisation: str,
                      sizes: Sequence[int], n_modes: int = 6,
                      reference_hz: np.ndarray | None = None, repeat: int = 3
                      ) -> ConvergenceTable:
    """Measure error and cost of ``discretisation`` over ``sizes``."""
    ref = (reference_frequencies(ring, bc, formulation, n_modes) if reference_hz is None
           else np.asarray(reference_hz)[:n_modes])
    freqs, secs, ndofs, hs = [], [], [], []
    for n in sizes:
        best = np.inf
        model = build_model(ring, bc, formulation, discretisation, int(n))
        try:
            for _ in range(max(1, repeat)):
                t0 = time.perf_counter()
                model = build_model(ring, bc, formulation, discretisation, int(n))
                res = solve_modes(model, n_modes)
                best = min(best, time.perf_counter() - t0)
            f = res.frequencies_hz[:n_modes]
        except RingsuiteError:  # too coarse to separate the rigid-body modes
            f = np.full(n_modes, np.nan)
        freqs.append(f)
        secs.append(best)
        ndofs.append(model.ndof)
        hs.append(ring.length / (int(n) - 1 if discretisation == "fd" else int(n)))
    F = np.array(freqs)
    err = np.abs(F / ref[None, :] - 1.0)
    worst = err.max(axis=1)
    at_floor = np.flatnonzero(np.isfinite(worst) & (worst <= 1e-6))
    resolved = np.arange(worst.size) < (at_floor[0] if at_floor.size else worst.size)
    use = np.isfinite(worst) & (worst > 1e-6) & (worst < 1e-2) & resolved
    order = (float(-np.polyfit(np.log(1 / np.array(hs)[use]), np.log(worst[use]), 1)[0])
             if use.sum() >= 2 else float("nan"))
    return ConvergenceTable(discretisation=discretisation, formulation=formulation, bc=bc,
                            sizes=np.asarray(sizes), ndof=np.array(ndofs), h=np.array(hs),
                            frequencies_hz=F, errors=err, seconds=np.array(secs),
                            reference_hz=ref, order=order)


def format_table(t: ConvergenceTable) -> str:
    """Plain-text rendering of a convergence table."""
    lines = [f"{t.discretisation} / {t.formulation} / {t.bc}: observed order {t.order:.2f}, "
             f"size for 0.1 %: {t.size_for(1e-3)}",
             f"{'n':>5} {'ndof':>6} {'max err':>10} {'ms/solve':>9}"]
    for n, d, e, s in zip(t.sizes, t.ndof, t.errors.max(axis=1), t.seconds, strict=True):
        lines.append(f"{n:>5} {d:>6} {e:>10.2e} {1e3 * s:>9.2f}")
    return "\n".join(lines)


#: Agreement with the doubled grid that makes a mode "converged" (0.1 %, the default
#: grid's own target).
CONVERGED_RTOL = 1e-3


def converged_mode_count(ring: Ring, bc: str, formulation: str, discretisation: str,
                         n: int | None, n_modes: int, *, rtol: float = CONVERGED_RTOL,
                         **model_options) -> int:
    """How many of the lowest ``n_modes`` elastic modes the grid ``n`` resolves.

    The model is solved on grid ``n`` and on a grid twice as fine; the count is the
    number of leading modes whose frequencies agree within ``rtol`` (a mode the coarse
    grid does not resolve moves when the grid is refined; one it resolves does not).

    Parameters
    ----------
    ring, bc, formulation, discretisation, n, model_options
        As for :func:`ringsuite.beam.model.build_model` (``n`` None: its default).
    n_modes : int
        Modes asked for.
    rtol : float
        Relative agreement that counts as converged [-].

    Returns
    -------
    int
        The converged count, at most ``n_modes``.
    """
    coarse, fine = _grid_and_doubled(ring, bc, formulation, discretisation, n, n_modes,
                                     model_options)
    fc, ff = coarse.frequencies_hz, fine.frequencies_hz
    k = min(fc.size, ff.size)
    bad = np.flatnonzero(np.abs(fc[:k] - ff[:k]) > rtol * np.abs(ff[:k]))
    return int(bad[0]) if bad.size else k


#: The bound on the error of grid n from its difference to grid 2n: for an error C hᵖ of
#: order p ≥ 1, f(n) − f(2n) = e(n) (1 − 2⁻ᵖ) ≥ e(n) / 2 (docs/reproducibility.md, "What the
#: report's digits mean").
DOUBLED_GRID_FACTOR = 2.0


def _grid_and_doubled(ring: Ring, bc: str, formulation: str, discretisation: str,
                      n: int | None, n_modes: int, model_options: dict):
    """The modes on grid ``n`` (None: the default) and on the grid twice as fine."""
    model = build_model(ring, bc, formulation, discretisation, n, **model_options)
    coarse = solve_modes(model, n_modes)
    fine_size = 2 * model.size - 1 if discretisation == "fd" else 2 * model.size
    fine = solve_modes(build_model(ring, bc, formulation, discretisation, fine_size,
                                   **model_options), n_modes)
    return coarse, fine


def frequency_error(ring: Ring, bc: str, formulation: str, discretisation: str, size: int,
                    frequencies_hz: np.ndarray, **model_options) -> np.ndarray:
    """The bound on the discretisation error of ``frequencies_hz``, solved on grid ``size``:
    :data:`DOUBLED_GRID_FACTOR` × |f(size) − f(2 size)| per mode [Hz] (NaN where the
    doubled grid has fewer modes).

    Parameters
    ----------
    ring, bc, formulation, discretisation, model_options
        As for :func:`ringsuite.beam.model.build_model`.
    size : int
        The grid the frequencies were solved on (``BeamModel.size``).
    frequencies_hz : ndarray
        Its elastic frequencies [Hz].
    """
    f = np.asarray(frequencies_hz, dtype=float)
    fine_size = 2 * size - 1 if discretisation == "fd" else 2 * size
    ff = solve_modes(build_model(ring, bc, formulation, discretisation, fine_size,
                                 **model_options), f.size).frequencies_hz
    err = np.full(f.size, np.nan)
    k = min(f.size, ff.size)
    err[:k] = DOUBLED_GRID_FACTOR * np.abs(f[:k] - ff[:k])
    return err


def modes_with_error(ring: Ring, bc: str, formulation: str, discretisation: str,
                     n: int | None, n_modes: int, **model_options):
    """The modes on grid ``n`` and the bound on each frequency's discretisation error.

    Parameters
    ----------
    ring, bc, formulation, discretisation, n, model_options
        As for :func:`ringsuite.beam.model.build_model` (``n`` None: its default).
    n_modes : int
        Elastic modes.

    Returns
    -------
    result : ModalResult
        The modes on grid ``n`` (what a case reports).
    error_hz : ndarray
        :func:`frequency_error` of its frequencies [Hz].
    """
    model = build_model(ring, bc, formulation, discretisation, n, **model_options)
    coarse = solve_modes(model, n_modes)
    return coarse, frequency_error(ring, bc, formulation, discretisation, model.size,
                                   coarse.frequencies_hz, **model_options)
