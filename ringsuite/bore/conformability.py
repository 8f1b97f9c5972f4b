"""Conformability of a split or closed ring: the largest bore distortion it follows.

Dunaevsky's closed ring follows a cos nθ distortion without light while the extra line load
it needs, E I (n² − 1)² a / R⁴, stays below the pre-load q₀: A_n = q₀ R⁴ / (E I (n² − 1)²)
(:func:`dunaevsky`). A split ring cannot follow any distortion whole: its free tips carry no
moment, while following the bore on the whole arc would need the moment
E I (n² − 1) a cos n(θ_t − φ) / R² there (a concentrated couple, which a unilateral
contact cannot give). It lifts off at the tips at once, over an arc growing like √a with a
gap like a² (docs/bore.md, "Conformability of the split ring"). Its conformability is
therefore the largest amplitude without light *away from the tips*
(:func:`conformability_limit`), found on the unilateral problem by secant steps inside a
bracket; the light
at the tips at that amplitude is reported beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.errors import RingsuiteError

#: Relative width of the search's final bracket, and its most solves.
RTOL = 1e-3
MAX_SOLVES = 40
#: A light arc counts when its largest gap exceeds this fraction of the amplitude (the
#: weighted gaps leave pointwise slack of that order in narrow patches, docs/bore.md).
GAP_FLOOR = 1e-4
#: A light arc away from the tips counts from this width [rad] (narrower: the line load
#: touching zero at one B-spline knot inside the contact, measured 0.25 deg wide with gaps
#: up to 3e-3 of the amplitude; a true lift-off was 3-12 deg wide at 1.1 A_n).
MIN_ARC = math.radians(1.0)
#: Light is where the line load is below this fraction of the pre-load (Clarabel's
#: interior-point answer, taken when the pivoting cycles, leaves up to ~1e-3 q₀ where the
#: ring lifts).
LOAD_FLOOR = 2e-3
#: Multiplier spacings from a tip within which a light arc is the tip's.
TIP_REACH = 2.0


#: The search for a limit ends at this many times Dunaevsky's A_n (the amplitude inf:
#: no light found up to there, which is not "no limit").
SEARCH_LIMIT = 8.0


@dataclass(frozen=True)
class Conformability:
    """The largest distortion of one order and phase a ring follows.

    Attributes
    ----------
    order : int
        Fourier order n of the distortion a cos(n (θ − φ)).
    phase : float
        φ [rad] from the gap's centre.
    amplitude : float
        Largest a [m] without light away from the tips (inf: none found up to
        ``8 × dunaevsky``).
    dunaevsky : float
        Dunaevsky's closed thin ring A_n [m] with the same pre-load and E I, R.
    tip_arc : float
        Largest angular extent [rad] of the light at a tip at ``amplitude`` (0 closed).
    tip_gap : float
        Largest light gap [m] at the tips at ``amplitude``.
    solves : int
        Unilateral solves the bisection took.
    searched_to : float
        The largest amplitude solved without light [m]: with ``amplitude`` inf, the limit
        is at least this (the search ends past :data:`SEARCH_LIMIT` A_n); else
        ``amplitude``.
    """

    order: int
    phase: float
    amplitude: float
    dunaevsky: float
    tip_arc: float
    tip_gap: float
    solves: int
    searched_to: float = math.nan


def preload(inst: Installation, bore: Bore) -> float:
    """q₀ [N/m of bore]: the mean contact line load of the ring installed in ``bore``."""
    return float(np.mean(inst.solve(bore, second_order=False).line_load))


def dunaevsky(inst: Installation, q0: float, order: int) -> float:
    """A_n = q₀ R⁴ / (E I (n² − 1)²) [m] of the installation's ring (centroid radius R,
    in-plane E I = E Izz); inf for n < 2 (rigid motions and the mean radius)."""
    if order < 2:
        return math.inf
    R = inst.ref.radius
    EI = inst.ring.material.E * inst.ring.section.Izz
    return q0 * R**4 / (EI * (order * order - 1) ** 2)


def _state(result, amplitude: float, q0: float, reach: float | None,
           spacing: float) -> tuple[bool, float, float, float]:
    """(light away from the tips, the least line load there / q₀, tip arc [rad], tip gap [m])
    of one installed state.

    Light: where the line load is below :data:`LOAD_FLOOR` × q₀ (an interior-point answer
    never makes a multiplier exactly 0) and the clearance above :data:`GAP_FLOOR` × the
    amplitude (the weighted gaps' pointwise slack under load), over at least
    :data:`MIN_ARC`. An arc is a tip's when it begins within ``reach`` [rad] of it (a
    pressing tip touches, the light starts behind it); the least line load is taken beyond
    the tips' arcs by ``reach`` more (where the load rises again). ``reach`` None: a closed
    ring, every arc counts. ``spacing``: the multipliers' [rad].
    """
    th, q = result.angle, result.line_load
    lit = (q <= LOAD_FLOOR * q0) & (result.gap > GAP_FLOOR * amplitude)
    edges = np.flatnonzero(np.diff(np.r_[0, lit.astype(int), 0]))
    bulk, arc, gap = False, 0.0, 0.0
    keep = np.ones(th.size, bool)
    if reach is not None:
        keep &= (th - th[0] > reach) & (th[-1] - th > reach)
    for i, j in zip(edges[::2], edges[1::2] - 1, strict=True):
        if reach is not None and (th[i] - th[0] <= reach or th[-1] - th[j] <= reach):
            arc = max(arc, float(th[j] - th[i]))
            gap = max(gap, float(result.gap[i:j + 1].max()))
            keep &= (th < th[i] - reach) | (th > th[j] + reach)
        elif th[j] - th[i] >= MIN_ARC:
            bulk = True
    # the least load over one multiplier interval's moving mean (a B-spline's line load may
    # touch zero at a single knot inside the contact)
    w = max(1, round(0.5 * spacing / float(th[1] - th[0])))
    mean = np.convolve(q, np.ones(w) / w, mode="same")
    least = float(mean[keep].min()) / q0 if keep.any() else 0.0
    return bulk or least <= LOAD_FLOOR, least, arc, gap


def distorted_state(inst: Installation, bore: Bore, order: int, phase: float,
                    amplitude: float, q0: float) -> tuple[bool, float, float, float]:
    """One installed state with a cos(n (θ − φ)) added to ``bore``, solved from full
    contact: (light away from the tips, the least line load there / q₀, tip arc [rad], tip
    gap [m]) as :func:`_state` says, the tips' reach :data:`TIP_REACH` multiplier
    spacings."""
    spacing = (inst.mult.knots[-1] - inst.mult.knots[0]) / (
        np.unique(inst.mult.knots).size - 1) / inst.ref.radius
    reach = None if inst.ref.closed else TIP_REACH * spacing
    dist = tuple(sorted((*bore.distortion, (order, amplitude, phase))))
    result = inst.solve(Bore(bore.diameter, dist, bore.contact_stiffness, bore.gas_pressure),
                        warm=False, second_order=False)
    return _state(result, amplitude, q0, reach, spacing)


def conformability_chart(inst: Installation, bore: Bore, order: int,
                         amplitudes: np.ndarray, phase: float = 0.0, *,
                         q0: float | None = None) -> np.ndarray:
    """The states of a cos(n (θ − φ)) added to ``bore`` at each of ``amplitudes`` [m]
    (:func:`distorted_state`, each from full contact): rows (light away from the tips as
    0/1, the least line load there / q₀, tip arc [rad], tip gap [m])."""
    q0 = preload(inst, bore) if q0 is None else q0
    return np.array([distorted_state(inst, bore, order, phase, float(a), q0)
                     for a in amplitudes], dtype=float).reshape(-1, 4)


def conformability_limit(inst: Installation, bore: Bore, order: int, phase: float = 0.0, *,
                         q0: float | None = None, rtol: float = RTOL) -> Conformability:
    """The largest amplitude of a cos(n (θ − φ)) added to ``bore`` that the ring follows
    without light away from its tips (all light for a closed ring), on the unilateral
    problem (each step one :meth:`Installation.solve` from full contact).

    The least line load away from the tips falls almost linearly with the amplitude until
    it touches zero: secant steps on it from a = 0 and Dunaevsky's A_n (``q0`` the pre-load,
    default :func:`preload`), each nudged up by ``rtol``/2, inside a bracket of the largest
    amplitude without light and the least with; ends when the bracket is narrower than
    ``rtol``. 0 when ``bore`` shows light away from the tips already; inf when no light is
    found before the search passes :data:`SEARCH_LIMIT` A_n (the limit is then at least
    :attr:`Conformability.searched_to`).
    """
    if not 2 <= order <= 12:
        raise RingsuiteError(f"conformability order {order} is not in 2..12 (0 and 1 are a "
                             "uniform widening and a shift, which every ring follows)")
    if any(n == order for n, _, _ in bore.distortion):
        raise RingsuiteError(f"the bore already carries order {order}: conformability adds it")
    q0 = preload(inst, bore) if q0 is None else q0
    A = dunaevsky(inst, q0, order)

    def state(a: float):
        return distorted_state(inst, bore, order, phase, a, q0)

    lifted, *rest = state(0.0)
    if lifted:                                # light away from the tips already
        return Conformability(order, phase, 0.0, A, *rest[1:], 1)
    below = [(0.0, *rest)]                    # (a, least load, tip arc, tip gap) without light
    lo, hi, a, solves = 0.0, math.inf, A, 1
    while solves < MAX_SOLVES:
        solves += 1
        lifted, *rest = state(a)
        if lifted:
            hi = a
        else:
            lo = a
            below.append((a, *rest))
        if math.isfinite(hi) and hi - lo <= rtol * hi:
            break
        (a1, f1, *_), (a2, f2, *_) = sorted(below)[-2:] if len(below) > 1 else (below[0],) * 2
        guess = a2 + f2 * (a2 - a1) / (f1 - f2) if f1 > f2 else math.inf
        guess *= 1.0 + 0.5 * rtol
        if not lo < guess < hi:
            guess = 0.5 * (lo + hi) if math.isfinite(hi) else 2.0 * max(lo, A)
        if guess > SEARCH_LIMIT * A:
            return Conformability(order, phase, math.inf, A, *below[-1][2:], solves, lo)
        a = guess
    best = max(below)
    return Conformability(order, phase, best[0], A, best[2], best[3], solves, best[0])


#: Where a distortion's crest sits, as a phase of order n: at the gap's centre (crest) and
#: half a wave on (trough at the gap), the two phases ``ringsuite bore --conformability``
#: searches.
PLACES = (("crest", 0.0), ("trough", 1.0))


@dataclass(frozen=True)
class ConformabilityLimits:
    """The largest distortion of each order a ring follows, its crest at the gap and its
    trough there (:func:`conformability_limits`).

    Attributes
    ----------
    bore : Bore
        The bore the orders are added to.
    limits : tuple of (Conformability, Conformability)
        Per order (ascending as given), the crest's limit and the trough's.
    """

    bore: Bore
    limits: tuple

    @property
    def orders(self) -> tuple:
        """The orders n [-]."""
        return tuple(c.order for c, _ in self.limits)

    def to_dict(self) -> dict:
        """``{"n": {"crest", "trough", "dunaevsky", "at_least"}}`` [m], the
        ``conformability_m`` of ``ringsuite bore --json``: None where the search found no
        limit, and then ``at_least[crest or trough]``, the largest amplitude solved without
        light (a lower bound, not "no limit")."""
        return {str(c.order): {"crest": _finite(c.amplitude), "trough": _finite(t.amplitude),
                               "dunaevsky": c.dunaevsky,
                               "at_least": {k: x.searched_to for k, x in
                                            (("crest", c), ("trough", t))
                                            if math.isinf(x.amplitude)}}
                for c, t in self.limits}

    def summary(self) -> str:
        """One line per order, in µm: the limits to the digits the search's bracket
        (:data:`RTOL`) determines, Dunaevsky's closed form to four."""
        return "\n".join(
            f"conformability order {c.order} (no light away from the tips): crest at the gap "
            f"{_limit(c)}, trough {_limit(t)} (Dunaevsky's closed ring {_um(c.dunaevsky)})"
            for c, t in self.limits)

    def __repr__(self) -> str:
        rows = ", ".join(f"{c.order}: {_um(min(c.amplitude, t.amplitude), _SEARCH_DIGITS)}"
                         for c, t in self.limits)
        return f"ConformabilityLimits(bore {self.bore.diameter * 1e3:.5g} mm; {rows})"


def conformability_limits(inst: Installation, bore: Bore, orders, *,
                          on_limit=None) -> ConformabilityLimits:
    """:func:`conformability_limit` of each of ``orders`` (2..12, each once) at the two
    :data:`PLACES`, from one pre-load; ``on_limit(order, place)`` is called after each
    (a progress bar's step)."""
    orders = [orders] if isinstance(orders, (int, np.integer)) else list(orders)
    if not all(isinstance(n, (int, np.integer)) and not isinstance(n, bool) for n in orders):
        raise RingsuiteError(f"conformability orders must be integers in 2..12, got "
                             f"{list(orders)!r}")
    orders = [int(n) for n in orders]
    if not orders:
        raise RingsuiteError("conformability: no orders given (e.g. 2, 3, 4)")
    if len(set(orders)) != len(orders):
        raise RingsuiteError(f"conformability: an order given twice in {orders}")
    q0 = preload(inst, bore)
    out = []
    for n in orders:
        pair = []
        for place, k in PLACES:
            pair.append(conformability_limit(inst, bore, n, k * math.pi / n, q0=q0))
            if on_limit is not None:
                on_limit(n, place)
        out.append(tuple(pair))
    return ConformabilityLimits(bore, tuple(out))


def _finite(a: float) -> float | None:
    return None if math.isinf(a) else a


def _limit(c: Conformability) -> str:
    """A limit to the digits its search determines; inf as the largest amplitude solved
    without light (it printed "no limit", a claim the search does not make: its secant
    step had passed :data:`SEARCH_LIMIT` A_n, after one solve at A_n)."""
    if math.isinf(c.amplitude):
        return (f">= {_um(c.searched_to, _SEARCH_DIGITS)} (solved without light up to "
                f"there; the least line load extrapolates to a limit past {SEARCH_LIMIT:g} x "
                "Dunaevsky's, not searched)")
    return _um(c.amplitude, _SEARCH_DIGITS)


#: Significant digits a limit searched to :data:`RTOL` determines.
_SEARCH_DIGITS = math.ceil(-math.log10(RTOL))


def _um(a: float, digits: int = 4) -> str:
    return "none found" if math.isinf(a) else f"{a * 1e6:.{digits}g} um"


__all__ = ["PLACES", "Conformability", "ConformabilityLimits", "conformability_chart",
           "conformability_limit", "conformability_limits", "distorted_state", "dunaevsky",
           "preload"]
