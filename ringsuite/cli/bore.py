"""``ringsuite bore``: the ring closed into its bore: contact line load, light gaps, Ft, stress."""

from __future__ import annotations

import argparse
import json
import time

from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import (
    add_bore_option,
    add_geometry_options,
    add_quiet_option,
    add_shear_option,
    bore_diameter,
    json_document,
    naming,
    progress_printer,
    quantity_option,
    ring_from_options,
    ring_inputs,
)
from ringsuite.cli.plots import Plots, add_plot_option
from ringsuite.errors import RingsuiteError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bore", help="the ring installed in its bore (contact, light gaps)",
                       description="The free ring closed into a round or distorted bore: "
                                   "linear statics of the curved beam with unilateral "
                                   "contact (docs/bore.md). Lengths and pressures accept "
                                   "units: 89mm, 5bar, 1e11Pa.")
    add_geometry_options(p, unused_material={
        "rho": "the installed ring is a static problem: density is not used"},
        free_shape=True, design_bore=False)
    add_bore_option(p, required=True, purpose="the bore the ring is installed in, and the "
                                              "one a --free-shape pattern is designed for")
    add_bore_condition_options(p, "default a rigid liner")
    add_groove_option(p)
    add_liner_load_option(p)
    p.add_argument("--conformability", default=None, metavar="N,...",
                   help="also print the largest amplitude of each order the ring follows "
                        "without light, e.g. 2,3,4")
    add_shear_option(p)
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    add_plot_option(p, "PREFIX-line_load.png and PREFIX-gap.png (polar), PREFIX-twist.png "
                       "(the twist and the section turned by it)")
    add_quiet_option(p)
    p.set_defaults(func=run)


def add_bore_condition_options(p: argparse.ArgumentParser, liner_default: str) -> None:
    """``--distortion`` or ``--bore-profile``, ``--contact-stiffness``, ``--gas-pressure``: the
    bore the ring sits in beside its diameter (the one vocabulary of ``bore`` and ``modes
    --in-bore``; the study keys ``distortion``, ``bore_profile``, ``contact_stiffness``,
    ``gas_pressure``)."""
    shape = p.add_mutually_exclusive_group()
    shape.add_argument("--distortion", default=None, metavar="N:AMP_UM:PHASE_DEG,...",
                       help="bore distortion, Fourier orders 0..12: order:amplitude in "
                            "um:phase in deg from the gap's centre, e.g. 2:10:0,4:3:45")
    shape.add_argument("--bore-profile", default=None, metavar="FILE",
                       help="a measured bore: CSV of angle [deg from the gap's centre] and "
                            "radius, or its deviation from D/2 ('# values: deviation'), in "
                            "the file's '# units: mm'; fitted to its orders 0..12 by least "
                            "squares (docs/bore.md)")
    p.add_argument("--contact-stiffness", default=None, metavar="K",
                   help="liner's radial contact stiffness per unit length [N/m^2 = Pa], e.g. "
                        f"1e11; {liner_default}")
    p.add_argument("--gas-pressure", default=None, metavar="P",
                   help="gas pressure behind the ring (its inner face), e.g. 5bar")


def add_groove_option(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """``--groove-stiffness``: the groove's axial support of the installed ring (one
    definition for ``bore``, ``modes --in-bore`` and ``compare --in-bore``; study key
    ``groove_stiffness``)."""
    p.add_argument("--groove-stiffness", default=None, metavar="K",
                   help="the groove's axial support of the ring, a line on the flank at the "
                        "section's radial middle [N/m^2], e.g. 1e9; default the groove holds "
                        "the ring's mean plane only")


def add_liner_load_option(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """``--liner-load``: where the liner's load acts as the section twists, in the installed
    statics' second-order twist and the in-bore modes alike (one definition for ``bore``,
    ``modes --in-bore`` and ``compare --in-bore``; study key ``liner_load``;
    :data:`ringsuite.bore.face.IN_BORE_LINER_LOADS`)."""
    from ringsuite.bore.face import IN_BORE_LINER_LOADS

    p.add_argument("--liner-load", default=None, choices=IN_BORE_LINER_LOADS,
                   help="where the beam's liner load acts as the section twists (the "
                        "second-order twist and the in-bore modes): patch (default: the "
                        "knife edge plus the liner patch's twist stiffness on the face's "
                        "profile while the turned face keeps it: a crown of radius rho "
                        "rolls, q rho; a flat face k h_f^2/12), central (its line of action "
                        "through the shear centre) or point (at the contact line's material "
                        "point, a knife edge); docs/bore.md")


def liner_load(args: argparse.Namespace) -> str:
    """``--liner-load``, default :data:`ringsuite.bore.face.DEFAULT_LINER_LOAD` (``patch``)."""
    from ringsuite.bore.face import DEFAULT_LINER_LOAD

    return getattr(args, "liner_load", None) or DEFAULT_LINER_LOAD


#: The options of :func:`add_bore_condition_options`.
BORE_CONDITION_OPTIONS = ("--distortion", "--bore-profile", "--contact-stiffness",
                          "--gas-pressure")


def bore_from_options(args: argparse.Namespace, diameter_option: str = "--bore",
                      default_stiffness: float | None = None):
    """The :class:`~ringsuite.bore.bore.Bore` of ``diameter_option`` and the bore-condition
    options (``default_stiffness`` [N/m²] when ``--contact-stiffness`` is not given)."""
    from ringsuite.bore.bore import Bore, parse_distortion

    D = (bore_diameter(args) if diameter_option == "--bore"
         else quantity_option(args, diameter_option, "length"))
    k = quantity_option(args, "--contact-stiffness", "pressure")
    p = quantity_option(args, "--gas-pressure", "pressure", positive=False)
    if p is not None and p < 0:
        raise RingsuiteError(f"--gas-pressure must be >= 0 (gauge), got {args.gas_pressure!r}")
    with naming("--distortion", args.distortion):
        dist = parse_distortion(args.distortion) if args.distortion else ()
    if args.bore_profile is not None:
        from ringsuite.bore.profile import read_bore_profile

        try:
            dist = read_bore_profile(args.bore_profile, D).distortion
        except RingsuiteError as exc:
            raise RingsuiteError(f"--bore-profile: {exc}") from None
    try:
        return Bore(D, dist, default_stiffness if k is None else k, p or 0.0)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{diameter_option}/--distortion: {exc}") from None


def profile_named(args: argparse.Namespace):
    """A context that puts ``--bore-profile FILE`` in front of an error of the installed
    state (the distortion the file was fitted to), a no-op without the option."""
    from contextlib import nullcontext

    if getattr(args, "bore_profile", None) is None:
        return nullcontext()
    return naming("--bore-profile", args.bore_profile)


def _orders(text: str | None) -> list[int]:
    if not text:
        return []
    try:
        out = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise RingsuiteError(f"--conformability: expected orders like 2,3,4, got {text!r}") \
            from None
    if not out or any(n < 2 or n > 12 for n in out):
        raise RingsuiteError(f"--conformability: orders must lie in 2..12 (0 and 1 widen and "
                             f"shift the bore, which every ring follows), got {text!r}")
    if len(set(out)) != len(out):
        raise RingsuiteError(f"--conformability {text}: an order given twice")
    return out


def _conformability(inst, bore, orders: list[int], quiet: bool):
    """The :class:`~ringsuite.bore.conformability.ConformabilityLimits` of ``orders`` (None
    without); a bar over the limits (each a unilateral contact solve) on stderr unless
    ``quiet``."""
    from ringsuite.bore.conformability import conformability_limits
    from ringsuite.study.progress import Progress

    if not orders:
        return None
    bar = Progress(2 * len(orders), label="bore: conformability", unit="limits",
                   enabled=not quiet)
    out = conformability_limits(inst, bore, orders, on_limit=lambda n, where: bar.update(
        1, note=f"order {n} {where}"))
    bar.close()
    return out


def _installed(ring, bore, groove: float, orders: list[int], args: argparse.Namespace
               ) -> tuple:
    """The installation, its installed state and the conformability limits of ``orders``
    (computed by :func:`~ringsuite.cli.interrupt.interruptible`)."""
    from ringsuite.bore.install import Installation

    inst = Installation(ring, bore.diameter, shear=args.shear)
    with profile_named(args):
        result = inst.solve(bore, groove_stiffness=groove, liner=liner_load(args))
    return inst, result, _conformability(inst, bore, orders, args.quiet)


def run(args: argparse.Namespace) -> int:
    plots = Plots.from_args(args)
    orders = _orders(args.conformability)
    t0 = time.perf_counter()
    ring = ring_from_options(args)
    bore = bore_from_options(args)
    both = sorted(set(orders) & {n for n, a, _ in bore.distortion if a})
    if both:      # refused before the work, not by the first search after the install
        given = "--bore-profile " + args.bore_profile if args.bore_profile else "--distortion"
        raise RingsuiteError(f"--conformability {args.conformability}: the bore of {given} "
                             f"already carries order(s) {', '.join(map(str, both))}, which "
                             "the conformability search adds: leave them out of one")
    groove = quantity_option(args, "--groove-stiffness", "pressure") or 0.0
    progress = progress_printer(args, "bore")
    progress(f"the ring in its {bore.diameter * 1e3:g} mm bore: contact and twist ...")
    # Ctrl-C at once, also inside a contact solve (cli/interrupt.py)
    inst, result, conf = interruptible(_installed, ring, bore, groove, orders, args)
    total = time.perf_counter() - t0
    if plots.enabled:
        from ringsuite.bore.plot import gap_figure, line_load_figure, twist_figure

        outline = ring.shape.outer if ring.shape is not None else None
        progress("drawing the figures ...")
        plots.save({"line_load": line_load_figure(result), "gap": gap_figure(result),
                    "twist": twist_figure(result, outline)})
    if args.json:
        inputs = {**ring_inputs(args), **{f"bore_{k}": v for k, v in bore.to_dict().items()},
                  "shear": inst.ref.model.shear, "conformability_orders": orders,
                  "groove_stiffness_N_per_m2": groove, "liner_load": liner_load(args)}
        results = result.to_dict()
        results["conformability_m"] = conf.to_dict() if conf is not None else {}
        print(json.dumps(json_document("bore", inputs, results, ring=ring,
                                       timings_s={**result.timings_s, "total": total}),
                         indent=2))
        return plots.finish()
    print(f"ring: L = {ring.length * 1e3:.3f} mm, closed onto R = "
          f"{inst.ref.radius * 1e3:.4f} mm (centroid); contact line from the "
          f"{inst.ref.geometry.source}")
    print(result.summary())
    if conf is not None:
        print(conf.summary())
    return plots.finish()
