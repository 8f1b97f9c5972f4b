"""Error estimates of the solid frequencies from the rungs of a refinement ladder.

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

The section and the arc apart: the error is, to leading order, a section part plus an
arc part (:func:`direction_estimates`), each measured along its own line of meshes.
Nothing here solves a mesh: the ladders that do are :mod:`ringsuite.solid.ladder`,
driven by :mod:`ringsuite.solid.refine`; docs/solid_fea.md compares the estimates with
the true errors against converged references.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.solid.mesh import MeshSpec

#: Bounds of the observed per-rung error ratio used to extrapolate (three rungs or more).
RATIO_MIN = 0.2
RATIO_MAX = 0.9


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
