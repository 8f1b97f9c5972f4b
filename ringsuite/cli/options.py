"""Options and argument parsing shared by the sub-commands.

The ring options (section, radius, gap, boundary condition, model) of ``modes`` and
``sweep`` and the parsing of ``key=value`` lists live here, once; lengths with units
are read by :func:`option_quantity`, which names the option in its errors.
"""

from __future__ import annotations

import argparse
from contextlib import contextmanager

from ringsuite.cli.parser import fraction, positive_int
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material, material_from
from ringsuite.ring import Ring, load_ring_properties
from ringsuite.units import implausible_bare, parse_quantity

# The beam's and the solid's names (their option choices, MAX_DOF) are imported where an
# option needs them: a command imports only the models it runs (`fea` no beam, `modes`
# no solid; tests/cli/test_main.py checks `fea`'s imports).


def add_geometry_options(p: argparse.ArgumentParser, *, props: bool = True,
                         rect: bool = False, isotropic: bool = False,
                         unused_material: dict[str, str] | None = None,
                         free_shape: bool = False) -> None:
    """Section (drawing, shipped name, with ``props`` a properties file, with ``rect`` a
    rectangle), radius, its reading and gap: every length with units, bare numbers metres.
    ``isotropic``: the command's models take G = E/2(1+ν) (the 3D solid), ``--G`` is
    refused (:func:`add_material_options`). With ``free_shape`` also
    :func:`add_free_shape_options` (``--radius`` and ``--gap`` are then checked by
    :func:`ring_from_options`: a contour file needs neither)."""
    add_section_options(p, props=props, rect=rect)
    p.add_argument("--radius", required=not free_shape,
                   help="ring radius, e.g. 44.5mm (bare numbers are metres); the centroid "
                        "radius unless --radius-is outer")
    p.add_argument("--radius-is", choices=("centroid", "outer"), default="centroid",
                   help="what --radius measures (outer needs --section)")
    p.add_argument("--gap", required=not free_shape,
                   help="free gap (arc length at the centroid), e.g. 10mm")
    if free_shape:
        add_free_shape_options(p)
    add_material_options(p, isotropic=isotropic, unused=unused_material)


#: The closed gap of a free-shape design when none is given [m] (the study key's default).
DEFAULT_CLOSED_GAP = 0.3e-3


def add_free_shape_options(p: argparse.ArgumentParser) -> None:
    """``--free-shape``, ``--closed-gap``, ``--bore``, ``--contour-units``: the ring's real
    free shape (:func:`free_shape_ring`; the study keys ``free_shape``, ``closed_gap``,
    ``bore`` of docs/studies.md, and the ``free-shape`` command's pattern spelling)."""
    g = p.add_argument_group("free shape (the real ring's free centroid line instead of the "
                             "circle with a gap; docs/free_shape.md)")
    g.add_argument("--free-shape", default=None, metavar="uniform|fourier:c2=..|FILE",
                   help="the ring of --radius and --gap (its developed length, its free "
                        "gap on the running face) made to press on a round bore with a "
                        "pattern: uniform, fourier:c2=-0.336,c4=0.05 or a table file of line "
                        "load (as 'ringsuite free-shape --pattern' spells it); or a measured "
                        "contour file of the running face ('# format: polar' or 'cartesian'), "
                        "which gives the ring alone (no --radius, --gap)")
    g.add_argument("--closed-gap", default=None,
                   help="gap closed in the bore (running face) of a --free-shape pattern, "
                        f"e.g. 0.3mm (default {DEFAULT_CLOSED_GAP * 1e3:g} mm)")
    add_bore_option(g, purpose="the bore a --free-shape pattern is designed for (default: "
                               "the bore the ring's length closes into)")
    g.add_argument("--contour-units", default=None,
                   help="length units of a --free-shape contour file (default: its "
                        "'# units:')")


def add_bore_option(p, *, required: bool = False, purpose: str = "") -> None:
    """``--bore D``, the bore's (nominal) diameter with units: the one definition of the
    commands that put a ring in a bore (``bore``, ``free-shape``, a ``--free-shape`` ring);
    read it with :func:`bore_diameter`. ``purpose`` ends the help."""
    p.add_argument("--bore", required=required, default=None, metavar="D",
                   help="bore (nominal) diameter, e.g. 89mm (bare numbers are metres)"
                        + (f"; {purpose}" if purpose else ""))


def bore_diameter(args: argparse.Namespace) -> float | None:
    """``--bore`` [m], None when not given; the error names the option."""
    return quantity_option(args, "--bore", "length")


def add_section_options(p: argparse.ArgumentParser, *, props: bool = True,
                        rect: bool = False) -> None:
    """The section: ``--section`` (a drawing or a shipped name), with ``props`` a
    properties file, with ``rect`` a rectangle; and ``--units`` of a drawing."""
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--section", metavar="FILE|NAME",
                     help="section drawing (.json, .csv, .dxf, .svg) or a shipped section name")
    if props:
        src.add_argument("--props", metavar="FILE",
                         help="section properties JSON (the output of 'ringsuite section --json')")
    if rect:
        src.add_argument("--rect", nargs=2, metavar=("WIDTH_RADIAL", "HEIGHT_AXIAL"),
                         help="rectangular section, e.g. 3.244mm 1.067mm (bare numbers are "
                              "metres)")
    p.add_argument("--units", default=None,
                   help="length units of the section drawing (m, mm, ...; default: the file's)")


#: Why ``--G`` is refused where the models are isotropic 3D elasticity.
ISOTROPIC_G = ("the 3D solid is isotropic: its shear modulus is G = E/2(1+nu), set by --E "
               "and --nu (an independent G would be silently ignored)")


def add_material_options(p: argparse.ArgumentParser, *, isotropic: bool = False,
                         unused: dict[str, str] | None = None) -> None:
    """``--material NAME`` and the ``--E --G --rho --nu`` overrides (with units).

    ``isotropic``: the command's models use G = E/2(1+ν) (the 3D solid; ``compare`` gives
    the beam the solid's G): ``--G`` is kept, so that it is refused by name
    (:func:`material_from_options`) rather than ignored. ``unused``: the overrides the
    command's model does not read (``{"rho": why}``), refused the same way."""
    g = p.add_argument_group("material (default: the paper's steel; 'ringsuite materials' "
                             "lists the library)")
    g.add_argument("--material", metavar="NAME", default=None,
                   help="a shipped material, e.g. grey_cast_iron")
    g.add_argument("--E", default=None, metavar="E", help="Young's modulus, e.g. 180GPa")
    g.add_argument("--G", default=None, metavar="G",
                   help="refused here: " + ISOTROPIC_G if isotropic else
                   "shear modulus, e.g. 69.8GPa (default: the material's, else E/2(1+nu))")
    p.set_defaults(isotropic_material=isotropic, unused_material=dict(unused or {}))
    g.add_argument("--rho", default=None, metavar="RHO", help="density, e.g. 7850kg/m3")
    g.add_argument("--nu", default=None, metavar="NU", help="Poisson's ratio, e.g. 0.3")


def material_from_options(args: argparse.Namespace, base: Material | None = None) -> Material:
    """The material the options describe: ``--material`` (else ``base``, else the paper's
    steel) with the ``--E --G --rho --nu`` overrides."""
    if getattr(args, "isotropic_material", False) and getattr(args, "G", None) is not None:
        raise RingsuiteError(f"--G {args.G}: {ISOTROPIC_G}")
    for name, why in getattr(args, "unused_material", {}).items():
        if getattr(args, name, None) is not None:
            raise RingsuiteError(f"--{name} {getattr(args, name)}: {why}")
    if getattr(args, "material", None) is not None:
        with naming("--material", args.material):
            base = material_from(args.material)
    base = base if base is not None else material_from(None)
    over = {k: None if getattr(args, k, None) is None
            else option_quantity(f"--{k}", getattr(args, k), dim)
            for k, dim in (("E", "pressure"), ("G", "pressure"), ("rho", "density"),
                           ("nu", "dimensionless"))}
    try:
        return base.with_overrides(**over)
    except RingsuiteError as exc:
        given = ", ".join(f"--{k} {getattr(args, k)}" for k, v in over.items() if v is not None)
        raise RingsuiteError(f"{exc}" + (f" (given {given})" if given else "")) from None


def add_shear_option(p: argparse.ArgumentParser) -> None:
    """``--shear`` / ``--no-shear``: the beam's transverse shear deformation (default: on
    wherever it can be built, :func:`ringsuite.beam.model.resolve_shear`)."""
    p.add_argument("--shear", action=argparse.BooleanOptionalAction, default=None,
                   help="transverse shear deformation (Timoshenko-type, the section's shear "
                        "areas); default on for the curved beam on Hermite elements with "
                        "shear areas, off for the paper formulation and fd; --no-shear: "
                        "Euler-Bernoulli bending")


def add_ring_options(p: argparse.ArgumentParser) -> None:
    """Geometry options (with the free shape) plus boundary condition, formulation and
    grid options."""
    from ringsuite.beam.discretisation import DISCRETISATIONS
    from ringsuite.beam.model import BOUNDARY_CONDITIONS, CLAMP_QUANTITIES, DEFAULT_DISCRETISATION
    from ringsuite.beam.strain_operators import FORMULATIONS

    add_geometry_options(p, free_shape=True)
    p.add_argument("--bc", choices=BOUNDARY_CONDITIONS, default="free-free",
                   help="boundary condition (default free-free)")
    p.add_argument("--formulation", choices=FORMULATIONS, default="curved",
                   help="curved beam (default) or the paper's straight-beam eqs. 1-4")
    p.add_argument("--discretisation", choices=DISCRETISATIONS, default=DEFAULT_DISCRETISATION,
                   help=f"default {DEFAULT_DISCRETISATION} (quintic Hermite elements)")
    p.add_argument("--nodes", type=positive_int, default=None,
                   help="grid points (fd) or elements (hermite); default converged to 0.1 %%")
    add_shear_option(p)
    p.add_argument("--clamp-springs", default=None, metavar="Q=K,...",
                   help="finite clamp stiffnesses, e.g. u=1e6,rot_r=5 "
                        f"({', '.join(CLAMP_QUANTITIES)}; N/m for u v w, N*m/rad for rotations)")
    add_clamp_arc_options(p)


def add_quiet_option(p: argparse.ArgumentParser) -> None:
    """``--quiet``: no progress messages on stderr (warnings and errors still print)."""
    p.add_argument("--quiet", action="store_true",
                   help="no progress messages on stderr (warnings and errors still print)")


def progress_printer(args: argparse.Namespace, name: str):
    """``progress(msg)`` printing ``name: msg`` on stderr, silent with ``--quiet``."""
    import sys

    quiet = bool(getattr(args, "quiet", False))

    def progress(msg: str) -> None:
        if not quiet:
            print(f"{name}: {msg}", file=sys.stderr, flush=True)

    return progress


def add_solid_refinement_options(p: argparse.ArgumentParser, tol_note: str = "") -> None:
    """``--tol`` and ``--max-dof``: climb the solid's preset ladder to a tolerance (``fea``,
    ``compare``; :func:`ringsuite.solid.refine.converged_modes`)."""
    from ringsuite.solid.refine import MAX_DOF

    p.add_argument("--tol", type=fraction, default=None,
                   help="refine the solid (climb the preset ladder) until every frequency's "
                        f"relative error estimate is below TOL, in (0, 1), e.g. 5e-4{tol_note}")
    p.add_argument("--max-dof", type=positive_int, default=None,
                   help=f"largest solid mesh --tol may solve (free DOF, default {MAX_DOF}; "
                        "needs --tol)")


def refinement_from_options(args: argparse.Namespace) -> tuple[float | None, int]:
    """``(tol, max_dof)`` of :func:`add_solid_refinement_options`: ``--max-dof`` without
    ``--tol`` is refused (it bounds the climb only)."""
    from ringsuite.solid.refine import MAX_DOF

    if args.max_dof is not None and args.tol is None:
        raise RingsuiteError(f"--max-dof {args.max_dof} bounds the refinement --tol climbs; "
                             "give --tol too, or drop --max-dof")
    return args.tol, MAX_DOF if args.max_dof is None else args.max_dof


def check_beam_resolves(n_modes: int, ring: Ring, bc: str, formulation: str,
                        discretisation: str, nodes: int | None, *, always: bool = False,
                        refine: str = ", or refine with --nodes", **model_options) -> None:
    """Refuse ``--modes`` above what the beam grid resolves to 0.1 % (against a grid twice
    as fine, :func:`ringsuite.beam.convergence.converged_mode_count`), before the solve
    the modes were asked of. The default grid is converged for the lowest 8 (tests/beam):
    the check runs above 8, or ``always``. ``refine`` ends the message (the option that
    refines the grid, where the command has one)."""
    if n_modes <= 8 and not always:
        return
    from ringsuite.beam.convergence import converged_mode_count

    ok = converged_mode_count(ring, bc, formulation, discretisation, nodes, n_modes,
                              **model_options)
    if ok < n_modes:
        grid = f"--nodes {nodes}" if nodes else "default"
        raise RingsuiteError(
            f"--modes {n_modes}: the {discretisation} beam grid ({grid}) resolves only the "
            f"lowest {ok} elastic modes to 0.1 % (against a grid twice as fine); ask for "
            f"--modes {ok} or less{refine}")


def check_start_within_max_dof(ring: Ring, bc: str, mesh: str, max_dof: int,
                               n_arc: int | None = None) -> None:
    """Refuse a ``--max-dof`` below the DOF of the ``--mesh`` preset: ``--tol`` solves that
    rung (and the two below it) before it climbs, whatever the bound."""
    from ringsuite.solid.memory import mesh_dof
    from ringsuite.solid.mesh import MESH_PRESETS

    spec = MESH_PRESETS[mesh]
    if spec.coarsened() == spec:   # the lowest rung: the estimate solves the one above too
        spec = spec.refined()
    n_dof = mesh_dof(ring, spec, bc, n_arc=n_arc)  # (counted, not swept)
    if n_dof > max_dof:
        raise RingsuiteError(
            f"--max-dof {max_dof} is below the {n_dof} DOF of the starting mesh (--mesh "
            f"{mesh}), which --tol solves first: raise --max-dof or start from a coarser "
            "--mesh")


def tolerance_status(estimate: dict, status: int = 0) -> int:
    """The exit status after the results were printed: ``status``, or 1 with one
    ``error:`` line when ``--tol`` was given and not met (``estimate``: the
    ``error_estimate`` dict of :meth:`ringsuite.solid.refine.ConvergedModes.estimate_dict`)."""
    import sys

    if estimate.get("tol") is None or estimate.get("converged", True):
        return status
    worst = max(estimate["relative_error_estimate"], default=float("nan"))
    reason = estimate["stop_reason"] + (f": {estimate['stop_detail']}"
                                        if estimate.get("stop_detail") else "")
    print(f"error: --tol {estimate['tol']:g} not met ({reason}): the largest "
          f"relative error estimate is {worst:.1e}; the frequencies printed are those of the "
          "finest mesh solved", file=sys.stderr)
    return max(status, 1)


def add_clamp_arc_options(p: argparse.ArgumentParser, *, foundation: bool = True) -> None:
    """``--clamp-arc LENGTH`` and (``foundation``) the ``--foundation-Q K`` stiffnesses; the
    study parameters ``clamp_arc`` and ``foundation_Q`` have the same names."""
    from ringsuite.beam.clamp import FOUNDATION_QUANTITIES, FOUNDATION_UNITS

    g = p.add_argument_group("clamp over an arc (clamped-free; docs/clamp.md)")
    g.add_argument("--clamp-arc", default=None, metavar="LENGTH",
                   help="clamped arc length from s = 0, e.g. 5mm (bare numbers are metres): "
                        "rigid" + (" unless a --foundation-* stiffness is given" if foundation
                                   else ""))
    if foundation:
        for q in FOUNDATION_QUANTITIES:
            unit = FOUNDATION_UNITS[q]
            g.add_argument(f"--foundation-{q}", default=None, metavar="K",
                           help=f"elastic foundation over the clamped arc, {q} [{unit}]"
                                + (", e.g. 1e11 or 100GPa" if unit == "N/m^2" else ""))


def clamp_params_from_options(args: argparse.Namespace) -> dict[str, float]:
    """The ``clamp_arc`` [m] and ``foundation_Q`` (SI) the options give, as study parameters
    (only those given)."""
    out: dict[str, float] = {}
    if getattr(args, "clamp_arc", None) is not None:
        out["clamp_arc"] = option_quantity("--clamp-arc", args.clamp_arc, "length")
        if out["clamp_arc"] < 0:
            raise RingsuiteError(f"--clamp-arc must be >= 0, got {args.clamp_arc!r}")
    given = _foundations_given(args)
    if given:       # the beam's clamp only when a foundation is given (fea imports no beam)
        from ringsuite.beam.clamp import FOUNDATION_UNITS, parse_foundation

        for q, v in given.items():
            dim = "pressure" if FOUNDATION_UNITS[q] == "N/m^2" else "dimensionless"
            out[f"foundation_{q}"] = option_quantity(f"--foundation-{q}", v, dim)
            with naming(f"--foundation-{q}", v):
                parse_foundation({q: out[f"foundation_{q}"]})
    return out


def _foundations_given(args: argparse.Namespace) -> dict[str, str]:
    """The ``--foundation-Q`` values given, by quantity Q, in the parser's order."""
    return {k[len("foundation_"):]: v for k, v in vars(args).items()
            if k.startswith("foundation_") and v is not None}


def clamp_inputs(args: argparse.Namespace) -> dict:
    """The clamp-arc options for the JSON ``inputs``: ``clamp_arc_m`` [m] (None: none) and
    ``foundation`` ({quantity: stiffness}, SI; N/m^2 for u v w, N*m/m/rad for phi)."""
    params = clamp_params_from_options(args)
    return {"clamp_arc_m": params.get("clamp_arc"),
            "foundation": {k.removeprefix("foundation_"): v for k, v in params.items()
                           if k.startswith("foundation_")}}


def clamp_from_options(args: argparse.Namespace) -> dict:
    """``build_model`` keywords (``clamp_arc``, ``foundation``) of the clamp-arc options."""
    from ringsuite.beam.clamp import clamp_model_kwargs

    return clamp_model_kwargs(clamp_params_from_options(args))


def check_clamp_options(args: argparse.Namespace) -> None:
    """Refuse, naming the options, the clamp options a boundary condition cannot use: the
    clamp springs, clamp arc and foundations belong to ``--bc clamped-free`` (``sweep`` is
    clamped-free), a foundation needs a ``--clamp-arc``, ``--shear`` the Hermite elements."""
    clamp_springs_from_options(args)      # each value read (and its error) first
    clamp_params_from_options(args)
    bc = getattr(args, "bc", "clamped-free")
    given = [o for o in ("--clamp-springs", "--clamp-arc")
             if getattr(args, o[2:].replace("-", "_"), None) is not None]
    given += [f"--foundation-{q}" for q in _foundations_given(args)]
    if given and bc != "clamped-free":
        raise RingsuiteError(f"{', '.join(given)}: the clamp belongs to --bc clamped-free, "
                             f"not --bc {bc}")
    found = [o for o in given if o.startswith("--foundation")]
    if found and getattr(args, "clamp_arc", None) is None:
        raise RingsuiteError(f"{', '.join(found)}: a foundation acts over a clamped arc: give "
                             "--clamp-arc too")
    if getattr(args, "shear", None) and getattr(args, "discretisation", None) == "fd":
        raise RingsuiteError("--shear needs the Hermite elements (--discretisation hermite3 "
                             "or hermite5): the finite differences carry no shear")


def ring_from_options(args: argparse.Namespace) -> Ring:
    """Build the :class:`~ringsuite.ring.Ring` the options describe (:meth:`Ring.from_section`;
    with ``--free-shape``, :func:`free_shape_ring`); the clamp options are checked first
    (:func:`check_clamp_options`)."""
    check_clamp_options(args)
    ring = _ring(args)
    arc = clamp_params_from_options(args).get("clamp_arc")
    if arc is not None and arc >= ring.length:
        raise RingsuiteError(f"--clamp-arc {args.clamp_arc} is not shorter than the ring's "
                             f"developed length {ring.length * 1e3:.5g} mm")
    return ring


def _ring(args: argparse.Namespace) -> Ring:
    if getattr(args, "free_shape", None) is not None:
        return free_shape_ring(args)
    # (only where the free-shape options are offered: `bore` has a --bore of its own)
    for option in ("--closed-gap", "--bore", "--contour-units") * hasattr(args, "free_shape"):
        if getattr(args, option[2:].replace("-", "_"), None) is not None:
            raise RingsuiteError(f"{option} belongs to a --free-shape ring: give --free-shape "
                                 "or leave it out")
    return _circle_ring(args)


def _circle_ring(args: argparse.Namespace) -> Ring:
    """The circle with a gap of ``--radius`` and ``--gap`` (on the section options)."""
    radius = option_quantity("--radius", _given(args, "--radius"), "length")
    if not radius > 0:
        raise RingsuiteError(f"--radius must be positive, got {args.radius!r}")
    gap = option_quantity("--gap", _given(args, "--gap"), "length")
    if getattr(args, "units", None) is not None and not getattr(args, "section", None):
        given = "--rect" if getattr(args, "rect", None) else "--props"
        raise RingsuiteError(f"--units gives the units of a --section drawing; {given} "
                             "lengths carry their own (e.g. 3.2mm; a properties file is SI)")
    if getattr(args, "rect", None):
        from ringsuite.section import Section

        w, h = _rect(args)
        return Ring.from_section(Section.rectangle(w, h), radius, gap,
                                 radius_is=args.radius_is, material=material_from_options(args))
    if getattr(args, "props", None):
        if args.radius_is == "outer":
            raise RingsuiteError("--radius-is outer needs --section (the section's radial extent)")
        section, material = load_ring_properties(args.props)
        return Ring.from_section(section, radius, gap,
                                 material=material_from_options(args, base=material))
    from ringsuite.section import load_section

    return Ring.from_section(load_section(args.section, units=args.units), radius, gap,
                             radius_is=args.radius_is, material=material_from_options(args))


def _given(args: argparse.Namespace, option: str) -> str:
    """The text of a required ``--option`` (required unless a free shape gives it)."""
    text = getattr(args, option[2:].replace("-", "_"), None)
    if text is None:
        raise RingsuiteError(f"{option} is required" + (
            " (or --free-shape FILE, a measured contour, which gives the ring alone)"
            if hasattr(args, "free_shape") else "") + "; --help lists the options")
    return text


#: What a free-shape ring cannot be built with: (option, value, why).
_FREE_SHAPE_REFUSED = (
    ("bc", "closed", "a free shape is a split ring (a closed ring has no gap to design)"),
    ("formulation", "paper", "the paper's straight beam has no curvature to vary: use "
                             "--formulation curved"),
    ("discretisation", "fd", "the finite differences carry a constant curvature: use the "
                             "Hermite elements (the default)"),
)


def free_shape_ring(args: argparse.Namespace) -> Ring:
    """The ring of ``--free-shape``.

    A pattern: the circle of ``--radius`` and ``--gap`` made with the free shape that
    presses on a round bore with it (:meth:`ringsuite.ring.Ring.with_free_shape`: the same
    developed length and running-face free gap; ``--closed-gap``, ``--bore``), as a study's
    ``free_shape``, ``closed_gap`` and ``bore`` keys make it. A contour file
    (:func:`is_contour_file`) smoothed onto the section's centroid line
    (:func:`ringsuite.free_shape.contour.contour_free_shape`, ``--contour-units``), which
    gives the ring alone. Refused with a closed ring, the paper's formulation, the finite
    differences and a properties file, by name.
    """
    for key, value, why in _FREE_SHAPE_REFUSED:
        if getattr(args, key, None) == value:
            raise RingsuiteError(f"--free-shape with --{key} {value}: {why}")
    if getattr(args, "props", None):
        raise RingsuiteError("--free-shape needs the section's drawing (its running face and "
                             "axial height): give --section, not --props")
    text = args.free_shape
    if not is_contour_file(text):
        if args.contour_units is not None:
            raise RingsuiteError(f"--contour-units is for a contour file; --free-shape {text} "
                                 "is a pressure pattern")
        closed = quantity_option(args, "--closed-gap", "length", positive=False, minimum=0)
        ring = _circle_ring(args)
        with naming("--free-shape", text):
            return ring.with_free_shape(text, DEFAULT_CLOSED_GAP if closed is None else closed,
                                        bore_diameter(args))
    from pathlib import Path

    from ringsuite.free_shape.contour import contour_free_shape, read_contour
    from ringsuite.free_shape.design import DesignSection

    given = [o for o in ("--radius", "--gap", "--closed-gap", "--bore")
             if getattr(args, o[2:].replace("-", "_"), None) is not None]
    if given:
        raise RingsuiteError(f"--free-shape {text} is a measured contour: it gives the ring "
                             f"alone ({', '.join(given)} are for a circle or a design)")
    section = _section(args)
    fit = contour_free_shape(read_contour(text, units=args.contour_units),
                             DesignSection.from_section(section).outer, name=Path(text).name)
    return Ring.from_section(section, None, None, material=material_from_options(args),
                             free_shape=fit.free_shape)


def _rect(args: argparse.Namespace) -> tuple[float, float]:
    """``--rect WIDTH HEIGHT`` [m], checked as a section; the error names the option."""
    from ringsuite.section import Section

    w, h = (option_quantity("--rect", x, "length") for x in args.rect)
    with naming("--rect", " ".join(args.rect)):
        Section.rectangle(w, h)
    return w, h


def _section(args: argparse.Namespace):
    """The section polygon of ``--rect`` or ``--section``."""
    if getattr(args, "rect", None):
        from ringsuite.section import Section

        return Section.rectangle(*_rect(args))
    from ringsuite.section import load_section

    return load_section(args.section, units=args.units)


def is_contour_file(text: str) -> bool:
    """True when ``text`` names a file that declares ``# format:`` (a measured contour,
    :func:`ringsuite.free_shape.contour.read_contour`), not a pattern table."""
    import re
    from pathlib import Path

    from ringsuite.errors import read_text

    path = Path(text)
    return path.is_file() and re.search(r"(?im)^\s*#\s*format\s*:",
                                        read_text(path, "--free-shape file")) is not None


def free_shape_note(ring: Ring) -> str:
    """`` (equivalent circle of the free shape ..., κ a..b 1/m)`` for a free-shape ring
    (its radius and gap are the circle of the same length and turning), else empty."""
    fs = ring.free_shape
    if fs is None:
        return ""
    k = fs.samples(361)[1]
    return (f" (the equivalent circle of the free shape '{fs.source}': curvature "
            f"{k.min():.5g}..{k.max():.5g} 1/m, centroid gap {fs.gap() * 1e3:.4g} mm)")


def check_gap_for_bc(args: argparse.Namespace, ring: Ring) -> None:
    """``--bc closed`` with ``--gap 0`` only, and a split ring's ``--bc`` with a gap > 0.

    A closed ring has no gap: it is given as ``--gap 0`` (``--gap`` stays required, as for
    every ring); a non-zero gap with ``--bc closed``, or ``--gap 0`` with a split ring's
    boundary condition, is an error naming both options.
    """
    if args.bc == "closed" and ring.gap != 0.0:
        raise RingsuiteError(f"--bc closed is the closed ring: it needs --gap 0, got --gap "
                             f"{args.gap}")
    if args.bc != "closed" and ring.gap == 0.0:
        raise RingsuiteError(f"--gap {args.gap} is the closed ring: give --bc closed (--bc "
                             f"{args.bc} needs a gap > 0)")


def ring_inputs(args: argparse.Namespace) -> dict:
    """The ring options as given on the command line, lengths in metres (``"radius_m"``),
    moduli in Pa: the ``"inputs"`` of the JSON document (docs/cli_json.md)."""
    out: dict = {}
    for key in ("section", "props"):
        if getattr(args, key, None) is not None:
            out[key] = getattr(args, key)
    if getattr(args, "rect", None):
        out["rect_m"] = list(_rect(args))
    out.update(units=getattr(args, "units", None),
               radius_m=None if args.radius is None
               else option_quantity("--radius", args.radius, "length"),
               radius_is=args.radius_is,
               gap_m=None if args.gap is None else option_quantity("--gap", args.gap, "length"))
    if hasattr(args, "free_shape"):
        out.update(free_shape=args.free_shape,
                   closed_gap_m=quantity_option(args, "--closed-gap", "length",
                                                positive=False, minimum=0),
                   bore_m=bore_diameter(args),
                   contour_units=args.contour_units)
    out.update(material_inputs(args))
    return out


def material_inputs(args: argparse.Namespace) -> dict:
    """``material`` (a library name or None) and the overrides given (``E_Pa``, ``G_Pa``,
    ``rho_kg_m3``, ``nu``), SI: the material part of the JSON ``inputs``."""
    out: dict = {"material": getattr(args, "material", None)}
    for key, dim, unit in (("E", "pressure", "Pa"), ("G", "pressure", "Pa"),
                           ("rho", "density", "kg_m3"), ("nu", "dimensionless", None)):
        text = getattr(args, key, None)
        if text is not None:
            out[f"{key}_{unit}" if unit else key] = option_quantity(f"--{key}", text, dim)
    return out


def json_document(command: str, inputs: dict, results: dict, timings_s: dict,
                  ring: Ring | None = None, material: dict | None = None) -> dict:
    """The one top-level layout of a command's ``--json`` (docs/cli_json.md): ``command``,
    ``inputs`` (echoed, SI, units in the key names), ``ring`` and ``material`` (as built,
    None for commands without a ring; ``material`` replaces the ring's when the models
    used another reading of it), ``results``, ``timings_s`` (wall times [s])."""
    ring_dict = None
    if ring is not None:
        name = ring.shape.name if ring.shape is not None else None
        ring_dict = {"radius_m": ring.radius, "radius_is": "centroid", "gap_m": ring.gap,
                     "length_m": ring.length, "section": name,
                     "free_shape": None if ring.free_shape is None
                     else ring.free_shape.to_dict()}
        material = ring.material.to_dict() if material is None else material
    return {"command": command, "inputs": inputs, "ring": ring_dict, "material": material,
            "results": results, "timings_s": timings_s}


def quantity_option(args: argparse.Namespace, option: str, dimension: str, *,
                    positive: bool = True, minimum: float | None = None) -> float | None:
    """The value [SI] of ``--option`` read with units of ``dimension`` (``10s``, ``2kHz``,
    ``44.5mm``; a bare number is SI), None when not given; the error names the option.
    ``positive``: refuse values <= 0; ``minimum`` (with ``positive=False``): refuse values
    below it."""
    text = getattr(args, option.lstrip("-").replace("-", "_"))
    if text is None:
        return None
    value = option_quantity(option, text, dimension)
    if positive and not value > 0:
        raise RingsuiteError(f"{option} must be positive, got {text!r}")
    if minimum is not None and value < minimum:
        raise RingsuiteError(f"{option} must be >= {minimum:g}, got {text!r}")
    return value


@contextmanager
def naming(option: str, text: str):
    """Re-raise a :class:`RingsuiteError` of reading ``option``'s value ``text`` with the
    option in front (``--pattern fourier:c0=1: ...``), unless the message names it."""
    try:
        yield
    except RingsuiteError as exc:
        if option in str(exc):
            raise
        raise RingsuiteError(f"{option} {text}: {exc}") from None


#: The SI unit of each dimension a bare number may be implausible in
#: (:func:`ringsuite.units.implausible_bare`).
_SI_UNIT = {"length": "m", "pressure": "Pa", "density": "kg/m^3"}

#: The (option, text) pairs warned about in this run (``cli.main`` clears it).
WARNED: set[tuple[str, str]] = set()


def option_quantity(option: str, text: str, dimension: str) -> float:
    """``text`` of ``option`` read as a quantity of ``dimension`` [SI]; the error names the
    option and its value (``--radius 44,5mm: cannot read ...``). A bare number that no
    piston ring has in SI (``--radius 44.5``: 44.5 m; ``--E 180``: 180 Pa; ``--rho 7.85``)
    is used as given, with one ``warning:`` line on stderr saying how it was read."""
    try:
        value = parse_quantity(text, dimension)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{option} {text}: {exc}") from None
    unit = _SI_UNIT.get(dimension)
    hint = implausible_bare(value, unit) if unit else None
    if hint and _is_bare(text) and (option, str(text)) not in WARNED:
        import sys

        WARNED.add((option, str(text)))
        print(f"warning: {option} {text} has no units: read as {value:g} {unit} (bare "
              f"numbers are SI); if other units were meant, write them ({hint})",
              file=sys.stderr)
    return value


def _is_bare(text) -> bool:
    """True for a number written without units (``44.5``, ``1e3``)."""
    try:
        float(str(text))
    except ValueError:
        return False
    return True


def clamp_springs_from_options(args: argparse.Namespace) -> dict[str, float] | None:
    """The ``--clamp-springs`` mapping, or None."""
    if not getattr(args, "clamp_springs", None):
        return None
    from ringsuite.beam.clamp import parse_springs

    springs = parse_key_values(args.clamp_springs, "--clamp-springs")
    with naming("--clamp-springs", args.clamp_springs):
        parse_springs(springs)
    return springs


def parse_key_values(text: str, what: str) -> dict[str, float]:
    """Parse ``'u=1e6,rot_z=inf'`` into ``{'u': 1e6, 'rot_z': inf}``."""
    out: dict[str, float] = {}
    for item in filter(None, (p.strip() for p in str(text).split(","))):
        key, sep, val = item.partition("=")
        if not sep:
            raise RingsuiteError(f"{what}: expected key=value, got {item!r}")
        if key.strip() in out:
            raise RingsuiteError(f"{what} {text}: {key.strip()} is given twice: which value "
                                 "is meant? give it once")
        try:
            out[key.strip()] = float(val)
        except ValueError:
            raise RingsuiteError(f"{what}: {key.strip()} must be a number, got {val!r}") from None
    return out
