"""The ring the options describe: section, radius, gap, material, free shape, bore.

The options (:func:`add_geometry_options`, :func:`add_section_options`,
:func:`add_free_shape_options`, :func:`add_bore_option`), the one
:class:`~ringsuite.ring.Ring` they build (:func:`ring_from_options`: the circle with a
gap, or a ``--free-shape`` pattern or measured contour), the checks of the ring against
``--bc`` and the clamp, and the ring's echo in the JSON ``inputs`` (:func:`ring_inputs`).
"""

from __future__ import annotations

import argparse

from ringsuite.cli.clamp_options import check_clamp_options, clamp_params_from_options
from ringsuite.cli.material_options import (
    add_material_options,
    material_from_options,
    material_inputs,
)
from ringsuite.cli.values import naming, option_quantity, quantity_option
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DEFAULT_CLOSED_GAP
from ringsuite.ring import Ring, load_ring_properties


def add_geometry_options(p: argparse.ArgumentParser, *, props: bool = True,
                         rect: bool = False, isotropic: bool = False,
                         unused_material: dict[str, str] | None = None,
                         free_shape: bool = False, design_bore: bool = True) -> None:
    """Section (drawing, shipped name, with ``props`` a properties file, with ``rect`` a
    rectangle), radius, its reading and gap: every length with units, bare numbers metres.
    ``isotropic``: the command's models take G = E/2(1+ν) (the 3D solid), ``--G`` is
    refused (:func:`add_material_options`). With ``free_shape`` also
    :func:`add_free_shape_options` (``--radius`` and ``--gap`` are then checked by
    :func:`ring_from_options`: a contour file needs neither; ``design_bore`` False: the
    command's own ``--bore`` is the bore a pattern is designed for)."""
    add_section_options(p, props=props, rect=rect)
    p.add_argument("--radius", required=not free_shape,
                   help="ring radius, e.g. 44.5mm (bare numbers are metres); the centroid "
                        "radius unless --radius-is outer")
    p.add_argument("--radius-is", choices=("centroid", "outer"), default="centroid",
                   help="what --radius measures (outer needs --section)")
    p.add_argument("--gap", required=not free_shape,
                   help="free gap (arc length at the centroid), e.g. 10mm")
    if free_shape:
        add_free_shape_options(p, design_bore=design_bore)
    add_material_options(p, isotropic=isotropic, unused=unused_material)




def add_free_shape_options(p: argparse.ArgumentParser, design_bore: bool = True) -> None:
    """``--free-shape``, ``--closed-gap``, ``--bore``, ``--contour-units``: the ring's real
    free shape (:func:`free_shape_ring`; the study keys ``free_shape``, ``closed_gap``,
    ``bore`` of docs/studies.md, and the ``free-shape`` command's pattern spelling).
    ``design_bore`` False: no ``--bore`` here, the command's own (``ringsuite bore``: the
    bore the ring is installed in) is the one a pattern is designed for."""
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
    if design_bore:
        add_bore_option(g, purpose="the bore a --free-shape pattern is designed for (default: "
                                   "the bore the ring's length closes into)")
    p.set_defaults(bore_is_design=design_bore)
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
    # (only where the free-shape options are offered; `bore`'s --bore is its own)
    design = ("--closed-gap", "--contour-units") + (
        ("--bore",) if getattr(args, "bore_is_design", True) else ())
    for option in design * hasattr(args, "free_shape"):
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
    if not gap >= 0:                  # Ring's own 'ring gap must be >= 0' names no option
        raise RingsuiteError(f"--gap must be >= 0 (0: a closed ring), got {args.gap!r}")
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
    return Ring.from_section(drawing(args), radius, gap,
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

    design = ("--radius", "--gap", "--closed-gap") + (
        ("--bore",) if getattr(args, "bore_is_design", True) else ())
    given = [o for o in design if getattr(args, o[2:].replace("-", "_"), None) is not None]
    if getattr(args, "radius_is", None) not in (None, "centroid"):
        given.append(f"--radius-is {args.radius_is}")   # says what a --radius measures
    if given:
        raise RingsuiteError(f"--free-shape {text} is a measured contour: it gives the ring "
                             f"alone ({', '.join(given)} {'is' if len(given) == 1 else 'are'}"
                             " for a circle or a design)")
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
    return drawing(args)


def drawing(args: argparse.Namespace, text: str | None = None, **options):
    """The section drawing ``text`` (default ``--section``) in ``--units``, its file read
    only when its size fits the run's memory budget (``--max-memory``): a 72 MB point list
    peaked at 940 MB before the torsion meshes' own check refused it."""
    from ringsuite.cli.budget import memory_budget
    from ringsuite.section import load_section

    return load_section(args.section if text is None else text, units=args.units,
                        memory=memory_budget(args, "a drawing of fewer points"), **options)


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
