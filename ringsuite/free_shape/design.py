"""Pattern → free shape (:func:`design_free_shape`); the way back is
:func:`ringsuite.free_shape.installed.installed_pattern`.

Thin-ring statics of the ring closed into a round bore of diameter D (docs/free_shape.md):
centroid radius R = D/2 − e (e: centroid to running face), tips at θ_t = asin(s₁/D) and
2π − θ_t, line load q(θ) [N/m of bore] pressing inward. From a free tip,

    M(θ) = R (D/2) ∫_{θ_t}^{θ} q(α) sin(θ − α) dα,     κ_f(θ) = 1/R − M(θ) / (E Izz),

along s = R (θ − θ_t) (inextensible). The inverse is M = E Izz (1/R − κ_f) and
q = (M'' + M) / (R D/2). Everything is a Chebyshev series in θ on the material arc
(:mod:`ringsuite.free_shape.series`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.free_shape import series
from ringsuite.free_shape.pattern import PressurePattern
from ringsuite.free_shape.shape import FreeShape


@dataclass(frozen=True)
class DesignSection:
    """What the statics reads of a section (SI).

    Attributes
    ----------
    Izz : float
        In-plane second moment ∫ y² dA about the centroid [m⁴].
    outer : float
        Centroid to the running (outermost) face, radially [m].
    inner : float
        Centroid to the innermost fibre, radially [m].
    axial_height : float
        Axial extent h₁ of the section [m] (ISO 6621's ring width; p₀ = 2 Ft/(D h₁)).
    """

    Izz: float
    outer: float
    inner: float
    axial_height: float

    def __post_init__(self) -> None:
        for name in ("Izz", "outer", "inner", "axial_height"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v > 0):
                raise RingsuiteError(f"design section {name} must be positive, got {v!r}")
            object.__setattr__(self, name, v)

    @property
    def section_modulus(self) -> float:
        """W = Izz / max(outer, inner) [m³]: the fibre farthest from the centroid axis."""
        return self.Izz / max(self.outer, self.inner)

    @classmethod
    def from_section(cls, section) -> DesignSection:
        """From a :class:`~ringsuite.section.shape.Section` polygon (exact integrals)."""
        from ringsuite.section.geometry import geometric_properties

        g = geometric_properties(section)
        y, z = section.outer[:, 0], section.outer[:, 1]
        yc = g.centroid[0]
        return cls(g.Izz, float(y.max() - yc), float(yc - y.min()), float(z.max() - z.min()))


@dataclass(frozen=True)
class _Arc:
    """The closed ring in the bore: D, R, the tips, the moment factor c = R D/2."""

    bore: float
    radius: float
    a: float
    b: float

    @property
    def factor(self) -> float:
        return self.radius * 0.5 * self.bore

    @property
    def length(self) -> float:
        return self.radius * (self.b - self.a)


#: The closed gap of a free-shape design when none is given [m]: a typical 0.3 mm for a
#: 90 mm bore (the command line's ``--closed-gap`` and the study keys' default).
DEFAULT_CLOSED_GAP = 0.3e-3

#: Largest closed gap, as a fraction of the bore, of a ring the thin-ring statics and the
#: installation about the bore's circle take (a ring that nearly closes in its bore).
MAX_CLOSED_GAP_FRACTION = 0.2


def _arc(bore: float, closed_gap: float, section: DesignSection) -> _Arc:
    if not (math.isfinite(bore) and bore > 0):
        raise RingsuiteError(f"bore diameter must be positive, got {bore!r}")
    if not (math.isfinite(closed_gap) and 0 <= closed_gap < MAX_CLOSED_GAP_FRACTION * bore):
        raise RingsuiteError(f"closed gap {closed_gap * 1e3:.4g} mm must be >= 0 and less "
                             f"than a fifth of the bore ({bore * 1e3:.4g} mm)")
    R = 0.5 * bore - section.outer
    if R <= section.inner:
        raise RingsuiteError(f"bore {bore * 1e3:.4g} mm is too small for the section "
                             f"(radial extent {(section.outer + section.inner) * 1e3:.4g} mm)")
    ta = math.asin(closed_gap / bore)
    return _Arc(bore, R, ta, 2 * math.pi - ta)


#: A share [-] below this is round-off (a closed gap of 0 printed "first harmonic removed
#: 1.34e-14 %").
SHARE_ROUND_OFF = 1e-8


def _share(x: float) -> str:
    """A share [-] in %, 0 below :data:`SHARE_ROUND_OFF`."""
    return "0" if abs(x) <= SHARE_ROUND_OFF else f"{100 * x:.3g}"


def _equilibrated(g: np.ndarray, arc: _Arc) -> tuple[np.ndarray, float]:
    """``g`` minus the first harmonic A cos θ + B sin θ that makes its resultant on the
    material arc zero (the ring is in equilibrium on the liner), and |(A, B)|."""
    th = series.nodes(arc.a, arc.b, g.size)
    Ic = series.at_end(series.integral(series.interpolate(g * np.cos(th)), arc.a, arc.b))
    Is = series.at_end(series.integral(series.interpolate(g * np.sin(th)), arc.a, arc.b))
    a, b = arc.a, arc.b
    d2 = math.sin(2 * b) - math.sin(2 * a)
    gram = np.array([[(b - a) / 2 + d2 / 4, (math.sin(b)**2 - math.sin(a)**2) / 2],
                     [(math.sin(b)**2 - math.sin(a)**2) / 2, (b - a) / 2 - d2 / 4]])
    A, B = np.linalg.solve(gram, [Ic, Is])
    return g - A * np.cos(th) - B * np.sin(th), float(math.hypot(A, B))


def _gap_functional(M: np.ndarray, arc: _Arc) -> float:
    """∫ M (cos θ_t − cos θ) dθ [N·m]: times R²/(E I), the tips' relative tangential
    displacement (the gap's opening) of a curvature change −M/(E I), to first order."""
    th = series.nodes(arc.a, arc.b, M.size)
    return series.at_end(series.integral(series.interpolate(M * (math.cos(arc.a) - np.cos(th))),
                                         arc.a, arc.b))


def node_count(pattern: PressurePattern) -> int:
    """Nodes that resolve ``pattern`` to round-off: 48 + 8 n_max for a Fourier pattern of
    highest order n_max (uniform: 48), :data:`~ringsuite.free_shape.series.NODES` for a
    table (docs/free_shape.md, "Representation")."""
    if pattern.kind == "table":
        return series.NODES
    return 48 + 8 * max((n for n, _ in pattern.coefficients), default=0)


def pattern_moments(pattern: PressurePattern, arc: _Arc,
                    n: int | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """(q, M) at the arc's n nodes (default :func:`node_count`) per unit level (q̄ = 1 N/m;
    a table as given) and the first-harmonic correction removed (relative to the mean)."""
    pattern.check(arc.a, arc.b)
    th = series.nodes(arc.a, arc.b, node_count(pattern) if n is None else n)
    g, corr = _equilibrated(pattern.values(th), arc)
    M = arc.factor * series.sine_convolution(g, arc.a, arc.b)[0]
    mean = float(np.mean(pattern.values(np.linspace(arc.a, arc.b, 721))))
    return g, M, corr / mean


@dataclass(frozen=True, eq=False)
class FreeShapeDesign:
    """A ring designed for a pressure pattern in a round bore (SI).

    Attributes
    ----------
    free_shape : FreeShape
        The free centroid line.
    pattern : PressurePattern
        The pattern it was designed for.
    bore : float
        Bore (nominal) diameter D [m].
    closed_gap : float
        Closed gap s₁ at the running face (chord) [m].
    radius : float
        Centroid radius when closed, R = D/2 − e [m].
    theta_tip : float
        Angle of the first tip from the gap's centre, asin(s₁/D) [rad].
    section : DesignSection
        The section's Izz and extents.
    E : float
        Young's modulus [Pa].
    q_coefficients, moment_coefficients : numpy.ndarray
        Chebyshev series on θ ∈ [θ_t, 2π − θ_t] of the line load q [N/m of bore] and of
        the bending moment when closed M [N·m] (positive closes the ring).
    free_gap : float
        Free gap m: tip-to-tip distance on the running face, free [m].
    tangential_force : float
        Ft: the flexible band's tension closing the free ring to s₁ [N].
    p0 : float
        Nominal contact pressure 2 Ft / (D h₁) [Pa].
    mean_line_load : float
        Mean of q over the material arc [N/m].
    ovality_free, ovality_band : float
        Diameter across the gap minus the diameter at 90° to it, running face [m]:
        free; closed to s₁ in a flexible band (first order).
    max_stress : float
        Largest bending stress when closed, max|M| / W [Pa].
    max_stress_angle : float
        Where it is, from the gap's centre [rad].
    equilibrium_correction : float
        Amplitude of the first harmonic removed from the pattern so that the ring is in
        equilibrium on the liner, relative to the mean [-] (0 for a closed gap of 0).
    """

    free_shape: FreeShape
    pattern: PressurePattern
    bore: float
    closed_gap: float
    radius: float
    theta_tip: float
    section: DesignSection
    E: float
    q_coefficients: np.ndarray
    moment_coefficients: np.ndarray
    free_gap: float
    tangential_force: float
    p0: float
    mean_line_load: float
    ovality_free: float
    ovality_band: float
    max_stress: float
    max_stress_angle: float
    equilibrium_correction: float

    @property
    def _ab(self) -> tuple[float, float]:
        return self.theta_tip, 2 * math.pi - self.theta_tip

    def line_load(self, theta: np.ndarray | float) -> np.ndarray:
        """q(θ) [N/m of bore] at ``theta`` [rad] from the gap's centre."""
        return series.evaluate(self.q_coefficients, *self._ab, theta)

    def moment(self, theta: np.ndarray | float) -> np.ndarray:
        """Bending moment when closed M(θ) [N·m]."""
        return series.evaluate(self.moment_coefficients, *self._ab, theta)

    @property
    def curvature_variation(self) -> float:
        """(κ_tip − κ_back) / κ_tip of the free shape [-]: κ at the tips vs at 180°."""
        fs, L = self.free_shape, self.free_shape.length
        k0 = 0.5 * float(fs.kappa(0.0) + fs.kappa(L))
        return (k0 - float(fs.kappa(self.radius * (math.pi - self.theta_tip)))) / k0

    def to_dict(self, step_deg: float = 1.0) -> dict:
        """Scalars (SI, units in the keys), the free shape and the pattern sampled every
        ``step_deg`` over the material arc."""
        a, b = self._ab
        th = np.linspace(a, b, max(3, round(math.degrees(b - a) / step_deg) + 1))
        return {"bore_m": self.bore, "closed_gap_m": self.closed_gap,
                "radius_closed_m": self.radius, "theta_tip_deg": math.degrees(a),
                "E_Pa": self.E, "Izz_m4": self.section.Izz,
                "section_modulus_m3": self.section.section_modulus,
                "outer_to_centroid_m": self.section.outer,
                "axial_height_m": self.section.axial_height,
                "free_gap_m": self.free_gap, "tangential_force_N": self.tangential_force,
                "p0_Pa": self.p0, "mean_line_load_N_per_m": self.mean_line_load,
                "ovality_free_m": self.ovality_free, "ovality_band_m": self.ovality_band,
                "max_stress_Pa": self.max_stress,
                "max_stress_angle_deg": math.degrees(self.max_stress_angle),
                "curvature_variation": self.curvature_variation,
                "equilibrium_correction": self.equilibrium_correction,
                "pattern": self.pattern.to_dict(), "free_shape": self.free_shape.to_dict(),
                "installed": {"angle_deg": np.degrees(th).tolist(),
                              "line_load_N_per_m": self.line_load(th).tolist(),
                              "moment_Nm": self.moment(th).tolist()}}

    def summary(self) -> str:
        """The design quantities, one a line, in mm, N, MPa (SI with :meth:`to_dict`)."""
        d = self
        fs = d.free_shape
        rows = [
            ("pattern", d.pattern.name, ""),
            ("bore D", f"{d.bore * 1e3:.5g}", "mm"),
            ("closed gap s1", f"{d.closed_gap * 1e3:.5g}", "mm"),
            ("centroid radius closed R", f"{d.radius * 1e3:.6g}", "mm"),
            ("developed length L", f"{fs.length * 1e3:.6g}", "mm"),
            ("free gap m (running face)", f"{d.free_gap * 1e3:.5g}", "mm"),
            ("  on the centroid line", f"{fs.gap() * 1e3:.5g}", "mm"),
            ("tangential force Ft", f"{d.tangential_force:.5g}", "N"),
            ("nominal contact pressure p0", f"{d.p0 / 1e6:.5g}", "MPa"),
            ("mean line load", f"{d.mean_line_load:.5g}", "N/m"),
            ("ovality free", f"{d.ovality_free * 1e3:.5g}", "mm"),
            ("ovality in a flexible band", f"{d.ovality_band * 1e6:.5g}", "um"),
            ("largest bending stress closed", f"{d.max_stress / 1e6:.5g}", "MPa"),
            ("  at", f"{math.degrees(d.max_stress_angle):.4g}", "deg from the gap"),
            ("curvature, back vs tips", f"{-100 * d.curvature_variation:.4g}", "%"),
            ("equivalent circle R_eq, gap", f"{fs.equivalent_radius * 1e3:.6g}, "
                                            f"{fs.equivalent_gap * 1e3:.5g}", "mm"),
            ("first harmonic removed", _share(d.equilibrium_correction), "% of the mean"),
        ]
        width = max(len(r[0]) for r in rows)
        lines = [f"free shape of the ring in a {d.bore * 1e3:.5g} mm bore (E {d.E / 1e9:.4g} "
                 f"GPa, Izz {d.section.Izz * 1e12:.5g} mm^4, W "
                 f"{d.section.section_modulus * 1e9:.5g} mm^3; SI in to_dict and --json)"]
        lines += [f"  {n:<{width}}  {v}  {u}".rstrip() for n, v, u in rows]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (f"FreeShapeDesign({self.pattern.name} in a {self.bore * 1e3:.4g} mm bore: "
                f"m = {self.free_gap * 1e3:.4f} mm, Ft = {self.tangential_force:.4g} N, "
                f"p0 = {self.p0 / 1e6:.4g} MPa, ovality free {self.ovality_free * 1e6:.4g} um, "
                f"band {self.ovality_band * 1e6:.4g} um, sigma_max "
                f"{self.max_stress / 1e6:.4g} MPa, kappa back/tips "
                f"-{100 * self.curvature_variation:.3g} %)")


def design_free_shape(bore: float, closed_gap: float, pattern: PressurePattern,
                      section: DesignSection, E: float, *, ft: float | None = None,
                      p0: float | None = None, free_gap: float | None = None,
                      n: int | None = None) -> FreeShapeDesign:
    """The free shape that presses on a round bore with ``pattern`` at one load level.

    Parameters
    ----------
    bore, closed_gap : float
        Bore diameter D and closed gap s₁ (running face) [m].
    pattern : PressurePattern
        The pattern; a table carries its level (a level given rescales it).
    section : DesignSection
        Izz and extents.
    E : float
        Young's modulus [Pa].
    ft, p0, free_gap : float, optional
        The level, exactly one (none for a table): tangential force [N], nominal contact
        pressure [Pa] or free gap m [m].
    n : int, optional
        Chebyshev nodes on the arc (default :func:`node_count` of the pattern).

    Raises
    ------
    RingsuiteError
        Bad geometry, a pattern negative somewhere, not exactly one level, a level that
        is not positive or a free gap not larger than the closed gap.
    """
    _modulus(E)
    arc = _arc(bore, closed_gap, section)
    level = _one_level(pattern, ft=ft, p0=p0, free_gap=free_gap)
    n = node_count(pattern) if n is None else n
    g, Mg, corr = pattern_moments(pattern, arc, n)
    Mu = Mg if pattern.kind == "uniform" else pattern_moments(
        PressurePattern("uniform", name="uniform"), arc, n)[1]
    band = _gap_functional(Mg, arc) / _gap_functional(Mu, arc)   # q_b per unit level
    EI = E * section.Izz
    try:
        if level is None:
            scale = 1.0
        elif level[0] == "ft":
            scale = 2.0 * level[1] / bore / band
        elif level[0] == "p0":
            scale = level[1] * section.axial_height / band
        else:
            scale = _scale_for_free_gap(level[1], Mg, arc, section, EI)
        shape = _shape(scale * Mg, arc, EI, pattern.name)
    except RingsuiteError as exc:
        if "turns by" not in str(exc):
            raise
        what = "the pattern table's load" if level is None else {
            "ft": f"Ft {level[1]:.4g} N", "p0": f"p0 {level[1]:.4g} Pa",
            "free_gap": f"the free gap {level[1] * 1e3:.4g} mm"}[level[0]]
        raise RingsuiteError(
            f"{what} is too large for this ring in a {bore * 1e3:.4g} mm bore: the bending "
            f"moment it needs opens the free shape past a straight line ({exc}); lower the "
            "level, or check the bore and the units") from None
    return _result(shape, pattern, arc, section, E, scale * g, scale * Mg, scale * band * Mu,
                   scale * band, corr)


def bore_for_length(length: float, closed_gap: float, section: DesignSection) -> float:
    """The bore diameter D [m] a ring of developed length ``length`` [m] closes into with the
    closed gap ``closed_gap`` [m]: (D/2 − e)(2π − 2 asin(s₁/D)) = L (inextensible centroid
    line, e the centroid-to-running-face distance)."""
    from scipy.optimize import brentq

    L, s1, e = float(length), float(closed_gap), section.outer
    if not (math.isfinite(L) and L > 0 and math.isfinite(s1) and s1 >= 0):
        raise RingsuiteError(f"length {L!r} m and closed gap {s1!r} m must be positive")

    def f(D: float) -> float:
        return (0.5 * D - e) * (2 * math.pi - 2 * math.asin(min(s1 / D, 1.0))) - L

    lo, hi = 2 * (e + section.inner) + 2 * s1, 2 * (L / math.pi + e + s1)
    if f(lo) >= 0:
        raise RingsuiteError(f"a ring {L * 1e3:.4g} mm long is too short for its section")
    return brentq(f, lo, hi, xtol=1e-15 * hi, rtol=1e-15)


def _modulus(E: float) -> None:
    if not (math.isfinite(E) and E > 0):
        raise RingsuiteError(f"Young's modulus must be positive, got {E!r} Pa")


def _one_level(pattern: PressurePattern, **levels: float | None) -> tuple[str, float] | None:
    given = [(k, v) for k, v in levels.items() if v is not None]
    if len(given) > 1 or (not given and not pattern.has_level):
        raise RingsuiteError(
            "give exactly one load level: the tangential force Ft, the contact pressure p0 or "
            f"the free gap m (got {', '.join(k for k, _ in given) or 'none'})")
    if not given:
        return None
    k, v = given[0]
    if not (math.isfinite(v) and v > 0):
        raise RingsuiteError(f"load level {k} must be positive, got {v!r}")
    return k, float(v)


def _shape(M: np.ndarray, arc: _Arc, EI: float, name: str) -> FreeShape:
    return FreeShape.from_curvature(1.0 / arc.radius - M / EI, arc.length, f"design {name}")


def _scale_for_free_gap(m: float, Mg: np.ndarray, arc: _Arc, section: DesignSection,
                        EI: float) -> float:
    """The level whose free shape has running-face free gap ``m`` (secant from the
    first-order estimate; the gap is nearly linear in the level)."""
    s1 = arc.bore * math.sin(arc.a)
    if m <= s1:
        raise RingsuiteError(f"free gap {m * 1e3:.4g} mm must be larger than the closed gap "
                             f"{s1 * 1e3:.4g} mm")
    slope = arc.radius**2 * _gap_functional(Mg, arc) / EI      # centroid, first order

    def gap(x: float) -> float:
        return _shape(x * Mg, arc, EI, "").gap(section.outer) - m

    x0, x1 = (m - s1) / slope, 0.9 * (m - s1) / slope
    f0, f1 = gap(x0), gap(x1)
    for _ in range(30):
        if abs(f1) < 1e-13 * m or f1 == f0:
            break
        x0, x1, f0 = x1, x1 - f1 * (x1 - x0) / (f1 - f0), f1
        f1 = gap(x1)
    if abs(f1) > 1e-9 * m:
        raise RingsuiteError(f"no free shape of this pattern has a free gap of {m * 1e3:.4g} mm "
                             "(the secant did not converge)")
    return x1


def _result(shape: FreeShape, pattern: PressurePattern, arc: _Arc, section: DesignSection,
            E: float, q: np.ndarray, M: np.ndarray, Mb: np.ndarray, qb: float,
            corr: float) -> FreeShapeDesign:
    mcoef = series.chop(series.interpolate(M))
    qcoef = series.chop(series.interpolate(q))
    theta_max, m_max = _largest(mcoef, arc)
    ft = 0.5 * qb * arc.bore
    w = arc.radius**2 / (E * section.Izz) * series.sine_convolution(
        M - Mb, arc.a, arc.b, np.array([arc.a, arc.b, math.pi, math.pi / 2, 1.5 * math.pi]))[0]
    band_ovality = 0.5 * (w[0] + w[1]) + w[2] - w[3] - w[4]
    mean_q = series.at_end(series.integral(qcoef, arc.a, arc.b)) / (arc.b - arc.a)
    return FreeShapeDesign(
        shape, pattern, arc.bore, arc.bore * math.sin(arc.a), arc.radius, arc.a, section, E,
        qcoef, mcoef, shape.gap(section.outer), ft, 2 * ft / (arc.bore * section.axial_height),
        mean_q, free_ovality(shape, section.outer), float(band_ovality),
        m_max / section.section_modulus, theta_max, corr)


def _largest(coef: np.ndarray, arc: _Arc) -> tuple[float, float]:
    """(θ, |f|) of the largest |f| of a series on the arc: 241 samples, then 81 over the
    two intervals around the best."""
    th = np.linspace(arc.a, arc.b, 241)
    i = int(np.argmax(np.abs(series.evaluate(coef, arc.a, arc.b, th))))
    fine = np.linspace(th[max(i - 1, 0)], th[min(i + 1, th.size - 1)], 81)
    v = np.abs(series.evaluate(coef, arc.a, arc.b, fine))
    j = int(np.argmax(v))
    return float(fine[j]), float(v[j])


def free_ovality(shape: FreeShape, offset: float) -> float:
    """Diameter across the gap minus the diameter at 90° to it, on the line ``offset``
    [m] outward of the centroid line (the running face), free [m]: across the gap from
    the back's crossing of the gap axis (y = 0) to the midpoint of the tips; at 90° the
    two crossings of x = 0 (the shape's frame: gap on +x, centre at the origin)."""
    s = np.linspace(0.0, shape.length, 241)
    p = shape.offset_points(s, offset)
    yc = _crossings(shape, offset, s, p, 0)
    xc = _crossings(shape, offset, s, p, 1)
    tips = 0.5 * (p[0, 0] + p[-1, 0])
    return float((tips - xc.min()) - (yc.max() - yc.min()))


def _crossings(shape: FreeShape, offset: float, s: np.ndarray, p: np.ndarray,
               axis: int) -> np.ndarray:
    """The other coordinate where coordinate ``axis`` of the offset line is 0: brackets on
    the samples ``p`` at ``s``, narrowed three times by 16 (17 points each), then linear
    interpolation (the bracket is then 1/4096 of the sample spacing). A sample exactly on
    the axis counts as a crossing (a sign-product test missed it: no bracket at all)."""
    u = p[:, axis]
    side = u > 0.0                     # a sample exactly on the axis counts on the − side
    i = np.nonzero(side[:-1] != side[1:])[0]
    if i.size == 0:
        raise RingsuiteError(f"the free shape's offset line does not cross "
                             f"{'xy'[axis]} = 0: no ovality to measure")
    lo, hi = s[i], s[i + 1]
    r = np.arange(i.size)
    for _ in range(3):
        fine = np.linspace(lo, hi, 17, axis=-1)                # (brackets, 17)
        q = shape.offset_points(fine.ravel(), offset).reshape(*fine.shape, 2)
        uf, vf = q[..., axis], q[..., 1 - axis]
        k = np.argmax(np.sign(uf[:, :-1]) * np.sign(uf[:, 1:]) <= 0, axis=1)
        lo, hi = fine[r, k], fine[r, k + 1]
    t = uf[r, k] / (uf[r, k] - uf[r, k + 1])
    return vf[r, k] + t * (vf[r, k + 1] - vf[r, k])
