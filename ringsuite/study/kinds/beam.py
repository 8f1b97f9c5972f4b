"""Study case kinds of the ring beam models: ``beam_modes``, ``beam_identify``,
``beam_convergence``.

A ring's section is named from the section library (``section = "paper_table3"``)
or given by its properties (``area``, ``Iyy``, ``Izz``, ``J`` and optionally
``Iyz``, ``y_alpha``, ``z_alpha``, ``Gamma``, ``Iyyy``, ``Iyyz``, ``Iyzz``, ``Izzz``,
``dJ_dk``; SI).
``radius_is = "outer"`` reads ``R`` as the outer radius (needs a library section
for the radial extent). ``radial_wall`` (m) or ``wall_ratio`` (outer diameter /
radial wall, with ``radius_is = "outer"``) scales a library section uniformly
(:func:`scaled_section`).

The material: ``material`` names a library entry (``ringsuite materials``; default the
paper's steel) and ``E``, ``G``, ``rho``, ``nu`` (with units, e.g. ``E = "100GPa"``) override
it, through :func:`ringsuite.materials.material_from` (:func:`material_of`). Every kind
that builds a ring records the material it used in its attributes ``material``,
``material_E``, ``material_G``, ``material_rho``, ``material_nu`` (:func:`material_attrs`);
:func:`stored_material` reads it back.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import replace

import numpy as np
from scipy.optimize import minimize_scalar

from ringsuite.beam.clamp import FOUNDATION_QUANTITIES, FOUNDATION_UNITS, clamp_model_kwargs
from ringsuite.beam.convergence import convergence_table, modes_with_error
from ringsuite.beam.discretisation import DISCRETISATIONS
from ringsuite.beam.model import BOUNDARY_CONDITIONS, build_model
from ringsuite.beam.modes import (
    STRAIN_ENERGY_KEYS,
    frequencies_and_kinds,
    sample_shapes,
    solve_modes,
)
from ringsuite.beam.strain_operators import FORMULATIONS
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DEFAULT_CLOSED_GAP
from ringsuite.materials import PAPER_MATERIAL, Material, material_entry, material_from
from ringsuite.modal.solve import DENSE_LIMIT
from ringsuite.ring import BeamSection, Ring
from ringsuite.section.library import library_names, library_version
from ringsuite.section.shape import Section
from ringsuite.study.case_result import (  # stored_material: re-exported
    CaseResult,
    Table,
    stored_material,  # noqa: F401
)
from ringsuite.study.registry import Param, ParamError, register_case_kind

#: The beam-section properties a case may give instead of a library name (BeamSection fields).
SECTION_PROPERTY_KEYS: tuple[str, ...] = ("area", "Iyy", "Izz", "J", "Iyz", "y_alpha", "z_alpha",
                                          "Gamma", "Iyyy", "Iyyz", "Iyzz", "Izzz", "dJ_dk",
                                          "shear_area_y", "shear_area_z", "shear_coupling")

SECTION_PARAMS = {
    "section": Param("str", "", None, "section library name (or give the properties)"),
    "area": Param("float", "m^2", None, "area", positive=True),
    "Iyy": Param("float", "m^4", None, "∫z² dA", positive=True),
    "Izz": Param("float", "m^4", None, "∫y² dA", positive=True),
    "J": Param("float", "m^4", None, "torsion constant", positive=True),
    "Iyz": Param("float", "m^4", 0.0, "∫yz dA"),
    "y_alpha": Param("float", "m", 0.0, "shear centre − centroid, radial"),
    "z_alpha": Param("float", "m", 0.0, "shear centre − centroid, axial"),
    "Gamma": Param("float", "m^6", 0.0, "warping constant about the shear centre", min=0.0),
    "Iyyy": Param("float", "m^5", 0.0, "∫y³ dA about the centroid"),
    "Iyyz": Param("float", "m^5", 0.0, "∫y²z dA about the centroid"),
    "Iyzz": Param("float", "m^5", 0.0, "∫yz² dA about the centroid"),
    "Izzz": Param("float", "m^5", 0.0, "∫z³ dA about the centroid"),
    "dJ_dk": Param("float", "m^5", 0.0, "first-order change of J with the curvature 1/R"),
    "shear_area_y": Param("float", "m^2", None, "shear area, radial shear (default: "
                          "shear-rigid, the classical beam)", positive=True),
    "shear_area_z": Param("float", "m^2", None, "shear area, axial shear (default: "
                          "shear-rigid)", positive=True),
    "shear_coupling": Param("float", "1", 0.0, "correlation of the two shear fields",
                            min=-0.99, max=0.99),
    "material": Param("str", "", PAPER_MATERIAL.name, "material library name ('ringsuite "
                      "materials'); E, G, rho, nu override its values"),
    "E": Param("float", "Pa", None, "Young's modulus (default: the material's)", positive=True),
    "G": Param("float", "Pa", None, "shear modulus (default: the material's, else "
               "E/2(1+nu))", positive=True),
    "rho": Param("float", "kg/m^3", None, "density (default: the material's)", positive=True),
    "nu": Param("float", "1", None, "Poisson's ratio (default: the material's)", min=-0.99,
                max=0.49),
    "R": Param("float", "m", 44.5e-3, "ring radius (see radius_is)", positive=True),
    "radius_is": Param("str", "", "centroid", "what R measures", choices=("centroid", "outer")),
    "outer_to_centroid": Param("float", "m", None, "radial distance outer face − centroid "
                               "(for radius_is = 'outer' without a library section)",
                               positive=True),
    "radial_wall": Param("float", "m", None, "scale the library section uniformly to this "
                         "radial wall (its radial extent)", positive=True),
    "wall_ratio": Param("float", "1", None, "scale the library section uniformly to a radial "
                        "wall of outer diameter 2R / wall_ratio (radius_is = 'outer')",
                        positive=True),
}
#: The real ring's free shape instead of the circle with a gap (docs/free_shape.md): the
#: same ring (developed length, running-face free gap) made to press on a round bore with a
#: pattern, :meth:`ringsuite.ring.Ring.with_free_shape`.
FREE_SHAPE_PARAMS = {
    "free_shape": Param("str", "", "", "pressure pattern of the free shape: '' (the circle with "
                        "a gap), 'uniform', 'fourier:c2=-0.336' or a table file"),
    "closed_gap": Param("float", "m", DEFAULT_CLOSED_GAP,
                        "gap closed in the bore (free shape only; a typical 0.3 mm for a "
                        "90 mm bore, not the paper's: it gives none)",
                        min=0.0, unused_without="free_shape"),
    "bore": Param("float", "m", None, "bore diameter the free shape is designed for (default: "
                  "the bore a ring of this length closes into)", positive=True,
                  unused_without="free_shape"),
}
#: A measured bore (the bore kinds; ``--bore-profile`` of ``bore``, ``modes --in-bore``):
#: the file's path as written, read from the working directory (as the free shape's table
#: files), and its SHA-256 set from it so that its content enters the case hash.
BORE_PROFILE_PARAMS = {
    "bore_profile": Param("str", "", None, "a measured bore profile file (angle deg, radius "
                          "or deviation; docs/bore.md) the ring is also installed in"),
    "bore_profile_sha256": Param("str", "", None, "the profile file's SHA-256, set from the "
                                 "file so that its content enters the case hash"),
}


def check_bore_profile(params: dict, diameter_key: str = "bore") -> None:
    """Check ``bore_profile`` (read and fitted against the bore diameter
    ``params[diameter_key]``: one error naming the key and the file) and set its
    ``bore_profile_sha256``; that key alone is refused."""
    if params.get("bore_profile") is None and params.get("bore_profile_sha256") is not None:
        raise ParamError("bore_profile_sha256 is set from the bore_profile file: give the file",
                         "bore_profile_sha256")
    if params.get("bore_profile") is not None:
        import hashlib
        from pathlib import Path

        from ringsuite.bore.profile import read_bore_profile

        try:
            read_bore_profile(params["bore_profile"], params[diameter_key])
        except RingsuiteError as exc:
            raise ParamError(f"bore_profile: {exc}", "bore_profile") from None
        params["bore_profile_sha256"] = hashlib.sha256(
            Path(params["bore_profile"]).read_bytes()).hexdigest()


MODEL_PARAMS = {
    "formulation": Param("str", "", "curved", "beam formulation", choices=FORMULATIONS),
    "discretisation": Param("str", "", "hermite5", "discretisation", choices=DISCRETISATIONS),
    "n": Param("int", "1", None, "grid points (fd) or elements (hermite)", min=2),
    "n_modes": Param("int", "1", 8, "elastic modes", min=1, max=60),
}
#: The clamp over an arc (clamped-free), the names of the CLI's --clamp-arc, --foundation-Q.
CLAMP_PARAMS = {
    "clamp_arc": Param("float", "m", None, "clamped arc length from s = 0 (rigid unless a "
                       "foundation is given; docs/clamp.md)", min=0.0),
    **{f"foundation_{q}": Param("float", FOUNDATION_UNITS[q].replace("*", "·"), None,
                                f"elastic foundation over the clamped arc, {q}", min=0.0)
       for q in FOUNDATION_QUANTITIES},
}
N_SAMPLES = 121


def check_clamp(params: dict, bc: str = "clamped-free") -> None:
    """A clamp arc only with a clamped-free ring, a foundation only with a clamp arc."""
    given = [k for k in CLAMP_PARAMS if k in params]
    if given and bc != "clamped-free":
        raise ParamError(f"{', '.join(given)} apply to bc = 'clamped-free' only", given[0])
    found = [k for k in given if k.startswith("foundation_")]
    if found and not params.get("clamp_arc"):
        raise ParamError(f"{found[0]} needs a clamp_arc > 0 to act over", found[0])


MATERIAL_KEYS = ("material", "E", "G", "rho", "nu")


def material_of(params: dict) -> Material:
    """The case's material: the library entry ``material`` with the E, G, rho, nu given
    (:func:`ringsuite.materials.material_from`, the one material path)."""
    return material_from(params.get("material"), E=params.get("E"), G=params.get("G"),
                         rho=params.get("rho"), nu=params.get("nu"))


def check_material(params: dict) -> None:
    """Raise :class:`ParamError` for an unknown material name or an impossible override."""
    try:
        material_entry(params.get("material") or PAPER_MATERIAL.name)
    except RingsuiteError as exc:
        raise ParamError(str(exc), "material") from None
    try:
        material_of(params)
    except RingsuiteError as exc:
        raise ParamError(str(exc)) from None


def material_attrs(mat: Material, G_used: float | None = None) -> dict:
    """The result attributes that record a material (SI): ``material`` (its name),
    ``material_E``, ``material_G`` (``G_used`` when the model uses another G, as the solid's
    E/2(1+ν)), ``material_rho``, ``material_nu``."""
    return {"material": (mat.name, ""), "material_E": (float(mat.E), "Pa"),
            "material_G": (float(mat.G if G_used is None else G_used), "Pa"),
            "material_rho": (float(mat.rho), "kg/m^3"), "material_nu": (float(mat.nu), "1")}


#: Output names of :func:`material_attrs`.
MATERIAL_OUTPUTS = ("material", "material_E", "material_G", "material_rho", "material_nu")


def _check_section(params: dict) -> None:
    check_material(params)
    given = [k for k in ("area", "Iyy", "Izz", "J") if k in params]
    if "section" in params and given:
        raise ParamError(f"give either 'section' or the properties, not both ({given})")
    if "section" not in params and len(given) < 4:
        missing = sorted({"area", "Iyy", "Izz", "J"} - set(given))
        raise ParamError(f"section properties missing: {', '.join(missing)} (or name a "
                         "'section')")
    scaling = [k for k in ("radial_wall", "wall_ratio") if k in params]
    if len(scaling) > 1:
        raise ParamError("give either 'radial_wall' or 'wall_ratio', not both")
    if scaling and "section" not in params:
        raise ParamError(f"{scaling[0]!r} scales a library 'section': name one")
    if "wall_ratio" in params and (params.get("radius_is") != "outer"
                                   or "centroid" in params.get("readings", ())):
        raise ParamError("'wall_ratio' reads R as the outer radius: set radius_is = 'outer'"
                         + (" and readings = ['outer']" if "readings" in params else ""))
    wants_outer = params.get("radius_is") == "outer" or "outer" in params.get("readings", ())
    if wants_outer and "section" not in params and "outer_to_centroid" not in params:
        raise ParamError("radius_is = 'outer' needs a library 'section' or 'outer_to_centroid'")
    if "section" in params and params["section"] not in library_names():
        close = difflib.get_close_matches(str(params["section"]), library_names(), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise ParamError(f"no shipped section named {params['section']!r}; {hint}(shipped: "
                         f"{', '.join(library_names())})", "section")


def scaled_section(section: Section, params: dict) -> Section:
    """``section`` scaled uniformly about its origin to the case's radial wall.

    The radial wall is ``params["radial_wall"]`` [m], or ``2 R / wall_ratio``
    (``R`` the outer radius); the factor is wall / (radial extent of the
    polygon), applied to both axes (the section keeps its shape). Without
    either parameter ``section`` is returned as it is.
    """
    if "wall_ratio" in params:
        wall = 2.0 * params["R"] / params["wall_ratio"]
    elif "radial_wall" in params:
        wall = params["radial_wall"]
    else:
        return section
    extent = float(np.ptp(section.outer[:, 0]))
    return section.transformed(np.eye(2) * (wall / extent))


def ring_of(params: dict, gap: float | None = None) -> Ring:
    """The :class:`Ring` of a case (``gap`` overrides the case's), by :meth:`Ring.from_section`."""
    if "section" in params:
        from ringsuite.section import library_section

        section = scaled_section(library_section(params["section"]), params)
    else:
        section = BeamSection(**{k: params[k] for k in SECTION_PROPERTY_KEYS
                                 if params.get(k) is not None})
    mat = material_of(params)
    ring = Ring.from_section(section, params["R"], params["gap"] if gap is None else gap,
                             radius_is=params.get("radius_is", "centroid"), material=mat,
                             outer_to_centroid=params.get("outer_to_centroid"))
    if params.get("free_shape"):
        ring = ring.with_free_shape(params["free_shape"], params["closed_gap"],
                                    params.get("bore"))
    return ring


def free_shape_attrs(ring: Ring) -> dict:
    """The free shape a case used: its source, curvature range and running-face free gap."""
    fs = ring.free_shape
    if fs is None:
        return {"free_shape": ("circle", "")}
    k = fs.samples(721)[1]
    from ringsuite.free_shape.design import DesignSection

    outer = DesignSection.from_section(ring.shape).outer
    return {"free_shape": (fs.source, ""), "kappa_min": (float(k.min()), "1/m"),
            "kappa_max": (float(k.max()), "1/m"), "free_gap_running_face": (fs.gap(outer), "m")}


def _modes_result(result, ring: Ring, extra: dict | None = None,
                  error_hz: np.ndarray | None = None) -> CaseResult:
    """A case's modes; ``error_hz`` the bound on each frequency's discretisation error
    (:func:`~ringsuite.beam.convergence.modes_with_error`), stored as ``frequency_error``."""
    f = result.frequencies_hz
    s = np.linspace(0.0, ring.length, N_SAMPLES)
    fr = result.extras.strain_energy
    ip = fr[:, 0] + fr[:, 1]
    table = Table.from_columns([
        ("mode", np.arange(1, f.size + 1), "1"), ("frequency", f, "Hz"),
        ("kind", list(result.kinds), ""), ("in_plane", ip, "1"),
        ("twist", fr[:, STRAIN_ENERGY_KEYS.index("twist")], "1")])
    attrs = {"ndof": (int(result.n_dof), "1"),
             "rigid_body_modes": (int(result.rigid_body_modes), "1"),
             "R_centroid": (float(ring.radius), "m"), "length": (float(ring.length), "m"),
             "gap_used": (float(ring.gap), "m"), **material_attrs(ring.material),
             **free_shape_attrs(ring)}
    attrs.update(extra or {})
    arrays = {} if error_hz is None else {"frequency_error": (error_hz[:f.size], "Hz")}
    return CaseResult(attrs=attrs,
                      arrays={"frequencies": (f, "Hz"), **arrays, "fractions": (fr, "1"),
                              "s": (s, "m"), "shapes": (sample_shapes(result, s), "m")},
                      tables={"modes": table})


def run_beam_modes(params: dict) -> CaseResult:
    """One beam-model modal solve."""
    ring = ring_of(params)
    result, err = modes_with_error(ring, params["bc"], params["formulation"],
                                   params["discretisation"], params.get("n"),
                                   params["n_modes"], **clamp_model_kwargs(params))
    return _modes_result(result, ring, error_hz=err)


def _fit_gap(params: dict, targets: np.ndarray, modes: np.ndarray) -> tuple[float, float]:
    """Gap minimising Σ (f_i / f_target,i − 1)² for the radius reading in ``params``."""
    n_modes = int(modes.max()) + 1
    ring = ring_of(params, gap=0.0)  # the section analysed once; only the gap varies

    def residuals(gap: float) -> np.ndarray:
        model = build_model(replace(ring, gap=gap), params["bc"], params["formulation"],
                            params["discretisation"], params.get("n"))
        return frequencies_and_kinds(model, n_modes)[0][modes] / targets - 1.0

    def cost(gap: float) -> float:
        return float(np.sum(residuals(gap) ** 2))

    hi = 0.5 * 2 * math.pi * ring.radius
    grid = np.linspace(0.0, hi, 21)[1:]
    i = int(np.argmin([cost(g) for g in grid]))
    bounds = (grid[i - 1] if i > 0 else 1e-6, grid[min(i + 1, grid.size - 1)])
    opt = minimize_scalar(cost, bounds=bounds, method="bounded", options={"xatol": 1e-7})
    gap = _polish_gap(residuals, float(opt.x), bounds)
    return gap, float(np.sqrt(cost(gap) / targets.size))


def _polish_gap(residuals, gap: float, bounds: tuple[float, float]) -> float:
    """Gauss-Newton steps from the bounded search's ``gap`` to the stationary point of
    Σ r², steps below 1e-10 of the gap. The search stops anywhere within its 1e-7 m tolerance, on a
    path a last-bit change of the inputs redirects (a 1e-12 perturbation moved printed
    frequencies by 1e-6); the stationary point moves with the inputs only
    (docs/reproducibility.md). The Jacobian is a fourth-order central difference with
    h = 1e-2 of the gap: the frequencies carry ~1e-9 of eigensolver round-off, which a
    small h would turn into Jacobian noise and, through Jᵀr's cancellation at the
    optimum, into a wandering gap; the stencil's truncation (~1e-8) only biases it."""
    lo, hi = bounds
    for _ in range(12):
        h = 1e-2 * gap
        r = residuals(gap)
        J = (8 * (residuals(gap + h) - residuals(gap - h))
             - (residuals(gap + 2 * h) - residuals(gap - 2 * h))) / (12 * h)
        if not (J @ J > 0):
            break
        step = -(J @ r) / (J @ J)
        new = min(max(gap + step, lo), hi)
        done = abs(new - gap) <= 1e-10 * gap
        gap = new
        if done:
            break
    return gap


def _gap_error(params: dict, targets: np.ndarray, modes: np.ndarray, gap: float,
               error_hz: np.ndarray) -> float:
    """The bound on the fitted gap's error from the frequencies' discretisation bounds
    ``error_hz`` [Hz] [m].

    At the least-squares gap, Σ Jᵢ rᵢ = 0 with rᵢ = fᵢ/tᵢ − 1 and Jᵢ = ∂rᵢ/∂gap; a change
    δrᵢ of the residuals moves the gap by −Σ Jᵢ δrᵢ / Σ Jᵢ² (to first order, the Gauss-Newton
    step), so |δgap| ≤ Σ |Jᵢ| eᵢ/tᵢ / Σ Jᵢ² for |δfᵢ| ≤ eᵢ. J by a central difference of
    1e-2 of the gap (its ~1e-4 truncation is immaterial to a bound).
    """
    ring = ring_of(params, gap=0.0)

    def freqs(g: float) -> np.ndarray:
        model = build_model(replace(ring, gap=g), params["bc"], params["formulation"],
                            params["discretisation"], params.get("n"))
        return solve_modes(model, int(modes.max()) + 1).frequencies_hz[modes]

    h = 1e-2 * gap
    J = (freqs(gap + h) - freqs(gap - h)) / (2 * h) / targets
    return float(np.sum(np.abs(J) * error_hz / targets) / np.sum(J * J))


def run_beam_identify(params: dict) -> CaseResult:
    """Identify the radius reading and the free gap from target frequencies.

    For each reading of ``R`` in ``readings`` (``centroid``, ``outer``) the gap
    minimising Σ (f_i / f_target,i − 1)² is found by a grid scan then a bounded
    scalar search; the reading with the smaller RMS error wins. ``target_modes``
    (1-based) say which computed elastic modes the targets are.
    """
    targets = np.asarray(params["targets"], dtype=float)
    modes = np.asarray(params.get("target_modes") or np.arange(1, targets.size + 1)) - 1
    if modes.size != targets.size:
        raise ParamError("target_modes must list one mode per target")
    fits = {reading: _fit_gap({**params, "radius_is": reading}, targets, modes)
            for reading in params["readings"]}
    best = min(fits, key=lambda k: fits[k][1])
    gap = fits[best][0]
    chosen = {**params, "radius_is": best}
    ring = ring_of(chosen, gap=gap)
    result, err = modes_with_error(ring, params["bc"], params["formulation"],
                                   params["discretisation"], params.get("n"),
                                   max(int(modes.max()) + 1, params["n_modes"]))
    f = result.frequencies_hz[modes]
    extra = {"gap": (gap, "m"), "reading": (best, ""), "rms_error": (fits[best][1], "1"),
             "gap_error": (_gap_error(chosen, targets, modes, gap, err[modes]), "m"),
             "R_centroid": (float(ring.radius), "m")}
    for reading, (g, rms) in fits.items():
        extra[f"gap_{reading}"] = (g, "m")
        extra[f"rms_{reading}"] = (rms, "1")
    out = _modes_result(result, ring, extra, error_hz=err)
    tables = dict(out.tables)
    tables["fit"] = Table.from_columns([("mode", modes + 1, "1"), ("target", targets, "Hz"),
                                        ("fitted", f, "Hz"), ("fitted_error", err[modes], "Hz")])
    return CaseResult(attrs=out.attrs, arrays=out.arrays, tables=tables)


def run_beam_convergence(params: dict) -> CaseResult:
    """Frequency error and cost vs grid size of one discretisation."""
    ring = ring_of(params)
    t = convergence_table(ring, params["bc"], params["formulation"], params["discretisation"],
                          params["sizes"], n_modes=params["n_modes"], repeat=3)
    return CaseResult(
        attrs={**material_attrs(ring.material), "order": (float(t.order), "1"),
               "size_for_0.1pct": (int(t.size_for(1e-3) or -1), "1"),
               # above this many DOF the sparse Lanczos replaced dense LAPACK (the report
               # states it from the store)
               "dense_limit": (int(DENSE_LIMIT), "1")},
        arrays={"sizes": (t.sizes, "1"), "ndof": (t.ndof, "1"), "h": (t.h, "m"),
                "frequencies": (t.frequencies_hz, "Hz"), "errors": (t.errors, "1"),
                "seconds": (t.seconds, "s"), "reference": (t.reference_hz, "Hz")},
        tables={"convergence": Table.from_columns([
            ("n", t.sizes, "1"), ("ndof", t.ndof, "1"),
            ("max_error", np.nan_to_num(t.errors.max(axis=1), nan=-1.0), "1"),
            ("ms_per_solve", 1e3 * t.seconds, "ms")])})


_BC = {"bc": Param("str", "", "free-free", "boundary condition", choices=BOUNDARY_CONDITIONS)}
_GAP = {"gap": Param("float", "m", 10e-3, "free gap (arc length at the centroid)", min=0.0)}

def check_free_shape(params: dict) -> None:
    """A free shape is designed from a library section's drawing, for a split ring."""
    if not params.get("free_shape"):
        return
    if "section" not in params:
        raise ParamError("a free shape is designed from the section drawing: give a library "
                         "'section', not its properties", "free_shape")
    if params.get("bc") == "closed":
        raise ParamError("a closed ring has no free shape (bc = 'closed')", "free_shape")
    from ringsuite.free_shape.pattern import parse_pattern

    try:        # read with the file, not when the case runs (a contour file failed there)
        parse_pattern(params["free_shape"])
    except RingsuiteError as exc:
        raise ParamError(str(exc), "free_shape") from None


def _check_beam_modes(params: dict) -> None:
    _check_section(params)
    check_clamp(params, params.get("bc", "free-free"))
    check_free_shape(params)


register_case_kind("beam_modes", run_beam_modes,
                   {**SECTION_PARAMS, **_GAP, **_BC, **MODEL_PARAMS, **CLAMP_PARAMS,
                    **FREE_SHAPE_PARAMS},
                   validate=_check_beam_modes,
                   version=library_version(),
                   outputs=("frequencies", "frequency_error", "fractions", "s", "shapes",
                            "modes", "ndof",
                            "rigid_body_modes", "R_centroid", "length", "gap_used",
                            "free_shape", *MATERIAL_OUTPUTS),
                   doc="natural modes of the ring, beam model")
register_case_kind("beam_identify", run_beam_identify,
                   {**SECTION_PARAMS, **_BC, **MODEL_PARAMS,
                    "targets": Param("float[]", "Hz", doc="target frequencies", positive=True),
                    "readings": Param("str[]", "", ["centroid", "outer"],
                                      "readings of R to try", choices=("centroid", "outer")),
                    "target_modes": Param("int[]", "1", None, "1-based modes of the targets",
                                          min=1)},
                   validate=_check_section, version=library_version(),
                   outputs=("frequencies", "frequency_error", "fractions", "s", "shapes",
                            "modes", "fit", "gap", "gap_error",
                            "reading", "rms_error", "R_centroid", "length", "ndof",
                            "rigid_body_modes", "gap_used", "gap_centroid", "gap_outer",
                            "rms_centroid", "rms_outer", *MATERIAL_OUTPUTS),
                   doc="identify the radius reading and the free gap from target frequencies")
register_case_kind("beam_convergence", run_beam_convergence,
                   {**SECTION_PARAMS, **_GAP, **_BC, **MODEL_PARAMS,
                    "sizes": Param("int[]", "1", doc="grid sizes", min=2)},
                   validate=_check_section, version=library_version(),
                   outputs=("sizes", "ndof", "h", "frequencies", "errors", "seconds",
                            "reference", "convergence", "order", "size_for_0.1pct",
                            "dense_limit", *MATERIAL_OUTPUTS),
                   doc="discretisation convergence of the beam model")
