"""``ringsuite modes --in-bore D``: the installed ring's modes beside the free ring's.

The ring is closed into the bore of ``--in-bore`` (``bore``'s statics, docs/bore.md) with
the bore options of ``ringsuite bore`` (:func:`ringsuite.cli.bore.add_bore_condition_options`)
and vibrates about that state: the liner's stiffness over the contact arcs (default the
cast-iron liner estimate, :func:`ringsuite.bore.modes.liner_stiffness`), the pre-stress,
and with ``--groove-stiffness`` the groove's axial support. Not a command module: the
options and the run of ``modes``'s in-bore branch.
"""

from __future__ import annotations

import argparse
import json
import time

from ringsuite.cli.bore import (
    BORE_CONDITION_OPTIONS,
    add_bore_condition_options,
    add_groove_option,
    add_liner_load_option,
    liner_load,
    profile_named,
)
from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import json_document, progress_printer, quantity_option, ring_inputs
from ringsuite.cli.plots import animate_modes, animation_paths
from ringsuite.errors import RingsuiteError

#: What the in-bore branch cannot take from ``modes``'s options: (dest, default, why).
_REFUSED = (
    ("bc", "free-free", "the installed ring's ends are the bore's (free-free or a closed "
                        "ring by its gap 0)"),
    ("formulation", "curved", "the installed ring is the curved beam"),
    ("discretisation", "hermite5", "the installed ring is on quintic Hermite elements"),
    ("clamp_springs", None, "a ring in its bore has no clamp"),
    ("clamp_arc", None, "a ring in its bore has no clamp"),
    *((f"foundation_{q}", None, "a ring in its bore has no clamp") for q in "uvw"),
    ("foundation_phi", None, "a ring in its bore has no clamp"),
)


def add_in_bore_options(p: argparse.ArgumentParser, in_bore_help: str | None = None) -> None:
    """``--in-bore D``, the bore options of ``ringsuite bore``, ``--groove-stiffness``,
    ``--no-prestress`` (``in_bore_help``: the command's own help of ``--in-bore``)."""
    from ringsuite.bore.modes import LINER_E, LINER_WALL

    g = p.add_argument_group("the ring installed in its bore (docs/bore.md, 'In-bore modes')")
    g.add_argument("--in-bore", default=None, metavar="D",
                   help=in_bore_help or "the installed ring's modes in a bore of diameter "
                        "D, e.g. 89mm, beside the free ring's (a --free-shape is designed for "
                        "it unless --bore says otherwise)")
    add_bore_condition_options(
        g, f"default a grey cast-iron liner, E {LINER_E / 1e9:g} GPa, wall "
           f"{LINER_WALL * 1e3:g} mm (about 8.4e9 for an 89 mm bore; docs/bore.md)")
    add_groove_option(g)
    g.add_argument("--no-prestress", dest="prestress", action="store_false",
                   help="leave out the installed hoop force's and moments' geometric "
                        "stiffness and the loads' stiffness")
    add_liner_load_option(g)


def in_bore_requested(args: argparse.Namespace) -> bool:
    """True with ``--in-bore``; the in-bore options without it are refused by name."""
    if args.in_bore is not None:
        for dest, default, why in _REFUSED:
            if getattr(args, dest, default) != default:
                raise RingsuiteError(f"--in-bore with --{dest.replace('_', '-')}: {why}")
        if getattr(args, "liner_load", None) is not None and not args.prestress:
            raise RingsuiteError("--liner-load with --no-prestress: the liner load's "
                                 "stiffness is part of the pre-stress")
        return True
    given = [o for o in (*BORE_CONDITION_OPTIONS, "--groove-stiffness", "--liner-load")
             if getattr(args, o[2:].replace("-", "_")) is not None]
    if not args.prestress:
        given.append("--no-prestress")

    if given:
        verb = "belongs" if len(given) == 1 else "belong"
        raise RingsuiteError(f"{', '.join(given)} {verb} to the installed ring: give "
                             "--in-bore D or leave them out")
    return False


def bore_setup_from_options(args: argparse.Namespace):
    """The ring, its bore and the groove's stiffness [N/m²] of ``--in-bore`` and the bore
    options (``modes`` and ``compare``)."""
    from ringsuite.bore.modes import liner_stiffness
    from ringsuite.cli.bore import bore_from_options
    from ringsuite.cli.options import is_contour_file, ring_from_options

    D = quantity_option(args, "--in-bore", "length")
    if args.free_shape is not None and args.bore is None and not is_contour_file(
            args.free_shape):
        args.bore = args.in_bore          # a pattern is designed for the bore it goes in
    ring = ring_from_options(args)
    bore = bore_from_options(args, "--in-bore", default_stiffness=liner_stiffness(D))
    groove = quantity_option(args, "--groove-stiffness", "pressure") or 0.0
    return ring, bore, groove


def installed_from_options(args: argparse.Namespace, elements: int | None = None):
    """The ring, its bore, the groove's stiffness [N/m²], the beam's installation and the
    installed state of ``--in-bore`` and the bore options (``modes``)."""
    from ringsuite.bore.install import Installation

    ring, bore, groove = bore_setup_from_options(args)
    kwargs = {"elements": elements} if elements else {}
    inst = Installation(ring, bore.diameter, shear=args.shear, **kwargs)
    # the installed state to second order with the groove's support the modes have (the
    # contact state alone without the pre-stress; docs/bore.md, "The second-order twist")
    with profile_named(args):
        state = inst.solve(bore, groove_stiffness=groove,
                           second_order=getattr(args, "prestress", True),
                           liner=liner_load(args))
    return ring, bore, groove, inst, state


def _in_bore_solution(args: argparse.Namespace) -> tuple:
    """The ring, bore, groove stiffness, installation, installed state, in-bore modes and
    the free ring's modes of ``--in-bore`` (computed by :func:`interruptible`)."""
    from ringsuite.beam.model import build_model
    from ringsuite.beam.modes import solve_modes
    from ringsuite.bore.modes import in_bore_modes

    ring, bore, groove, inst, state = installed_from_options(args, args.nodes)
    result = in_bore_modes(inst, state, args.modes, groove_stiffness=groove,
                           prestress=args.prestress, liner=liner_load(args))
    bc = "closed" if ring.gap == 0.0 and ring.free_shape is None else "free-free"
    free = solve_modes(build_model(ring, bc, shear=args.shear), args.modes)
    return ring, bore, groove, inst, state, result, free


def run_in_bore(args: argparse.Namespace, plots, anim) -> int:
    """Install, solve the in-bore modes and the free ring's, print or --json them; the
    ``--plot`` figure and the ``--animate`` GIFs of the in-bore modes."""
    t0 = time.perf_counter()
    progress_printer(args, "modes")(
        f"the ring in its {quantity_option(args, '--in-bore', 'length') * 1e3:g} mm bore: "
        f"the installed state, then its {args.modes} in-bore modes and the free ring's ...")
    # Ctrl-C at once, also inside the dense solves of a fine --nodes (cli/interrupt.py)
    ring, bore, groove, inst, state, result, free = interruptible(_in_bore_solution, args)
    total = time.perf_counter() - t0
    if plots.enabled:
        from ringsuite.report.plot_modes import plot_mode_shapes

        radius, gap = inst.ref.radius, inst.ref.model.ring.gap
        title = (f"{result.model}, in-bore modes in a {bore.diameter * 1e3:.5g} mm bore, "
                 f"installed R = {radius * 1e3:.2f} mm, gap = {gap * 1e3:.2f} mm")
        plots.draw("modes", lambda p: plot_mode_shapes(result, p, radius, gap,
                                                           count=min(args.modes, 6),
                                                           title=title))
    settings = {"liner_stiffness_N_per_m2": bore.contact_stiffness,
                "groove_stiffness_N_per_m2": groove, "prestress": args.prestress,
                "liner_load": liner_load(args)}
    if args.json:
        inputs = {**ring_inputs(args), **{f"bore_{k}": v for k, v in bore.to_dict().items()},
                  **settings, "shear": inst.ref.model.shear, "modes": args.modes}
        results = result.to_dict()
        results["free_frequencies_hz"] = free.frequencies_hz.tolist()
        results["installed"] = {k: v for k, v in state.to_dict().items() if k != "curves"}
        results["animations"] = animation_paths(anim, len(result.frequencies_hz))
        print(json.dumps(json_document("modes", inputs, results, ring=ring,
                                       timings_s={"total": total}), indent=2))
        return _finish(plots, anim, result, inst)
    print(f"ring: L = {ring.length * 1e3:.3f} mm in a {bore.diameter * 1e3:.5g} mm bore "
          f"(centroid R = {inst.ref.radius * 1e3:.4f} mm), liner {bore.contact_stiffness:.3g} "
          f"N/m^2, groove {groove:.3g} N/m^2, pre-stress {'on' if args.prestress else 'off'}"
          f", liner load {liner_load(args)}")
    print(state.summary())
    print(f"rigid-body modes: {result.rigid_body_modes}")
    print(f"{'mode':>4}  {'in bore [Hz]':>12}  {'kind':<12}  {'free [Hz]':>10}  {'kind':<12}")
    for i, (f, k, g, kf) in enumerate(zip(result.frequencies_hz, result.kinds,
                                          free.frequencies_hz, free.kinds, strict=False), 1):
        print(f"{i:>4}  {f:>12.3f}  {k:<12}  {g:>10.3f}  {kf:<12}")
    return _finish(plots, anim, result, inst)


def _finish(plots, anim, result, inst) -> int:
    """Write the GIFs of the in-bore modes (after the numbers); the exit status."""
    animate_modes(anim, result, inst.ref.radius, inst.ref.model.ring.gap)
    return max(plots.finish(), anim.finish())
