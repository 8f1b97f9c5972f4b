"""``ringsuite modes``: natural frequencies and mode shapes of the ring beam model."""

from __future__ import annotations

import argparse
import json
import time
from contextlib import nullcontext

from ringsuite.beam.model import DEFAULT_SIZE_WARPING_CLAMP, build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.cli import budget
from ringsuite.cli.budget import add_memory_option
from ringsuite.cli.in_bore import add_in_bore_options, in_bore_requested, run_in_bore
from ringsuite.cli.options import (
    add_quiet_option,
    add_ring_options,
    check_beam_resolves,
    clamp_from_options,
    clamp_inputs,
    clamp_springs_from_options,
    free_shape_note,
    json_document,
    naming,
    progress_printer,
    ring_from_options,
    ring_inputs,
)
from ringsuite.cli.parser import positive_int
from ringsuite.cli.plots import (
    Plots,
    add_animate_option,
    add_plot_option,
    animate_modes,
    animation_paths,
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("modes", help="natural modes of the ring (beam model)",
                       description="Natural frequencies [Hz] and mode shapes of the incomplete "
                                   "ring, beam model. Lengths accept units: 44.5mm.")
    add_ring_options(p)
    p.add_argument("--modes", type=positive_int, default=8,
                   help="elastic modes to report (default 8)")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    add_plot_option(p, "PREFIX-modes.png (the mode shapes, up to 6)")
    add_animate_option(p)
    add_memory_option(p)
    add_quiet_option(p)
    add_in_bore_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    plots = Plots.from_args(args)   # checked before any computing
    anim = Plots.animations(args)
    in_bore = in_bore_requested(args)
    nodes = args.nodes or max(DEFAULT_SIZE_WARPING_CLAMP.values())
    # --modes above 8 checks against a grid twice as fine; the modes' Lanczos basis is
    # counted on a --nodes grid (the default grid's few DOF bound it, and --modes beyond
    # what that grid resolves is refused before its solve: check_beam_resolves)
    if in_bore:    # (the installed state's dense compliances: its own law)
        from ringsuite.bore.reference import DEFAULT_ELEMENTS

        elements = args.nodes or DEFAULT_ELEMENTS
        from ringsuite.bore.modes import holds_mean_plane
        from ringsuite.cli.values import quantity_option

        groove = quantity_option(args, "--groove-stiffness", "pressure") or 0.0
        dense = holds_mean_plane(getattr(args, "prestress", True), groove)
        budget.check(args, f"the installed beam of {elements} elements and its {args.modes} "
                           "in-bore modes", budget.in_bore_bytes(elements, args.modes, dense),
                     "fewer --nodes or --modes")
        return run_in_bore(args, plots, anim)
    budget.check(args, f"the beam model of {nodes} nodes and its {args.modes} modes",
                 budget.beam_bytes(nodes * (2 if args.modes > 8 else 1),
                                   args.modes if args.nodes else 0),
                 "fewer --nodes or --modes")
    t0 = time.perf_counter()
    ring = ring_from_options(args)
    grid = dict(shear=args.shear, clamp_springs=clamp_springs_from_options(args),
                **clamp_from_options(args))
    with _nodes_named(args):   # --modes the grid cannot resolve: refused before the solve
        check_beam_resolves(args.modes, ring, args.bc, args.formulation, args.discretisation,
                            args.nodes, **grid)
    t1 = time.perf_counter()
    with _nodes_named(args):
        model = build_model(ring, args.bc, args.formulation, args.discretisation, args.nodes,
                            **grid)
        progress_printer(args, "modes")(
            f"solving the beam model ({model.disc.ndof:,} DOF) for its {args.modes} lowest "
            f"modes ...")
        result = solve_modes(model, args.modes)
    t_solve = time.perf_counter() - t1
    if result.frequencies_hz.size < args.modes:     # fewer modes than asked (a coarse grid)
        check_beam_resolves(args.modes, ring, args.bc, args.formulation, args.discretisation,
                            args.nodes, always=True, **grid)
    if plots.enabled:
        from ringsuite.report.plot_modes import plot_mode_shapes

        plots.draw("modes", lambda p: plot_mode_shapes(result, p, ring.radius, ring.gap,
                                                           count=min(args.modes, 6)))
    if args.json:
        inputs = {**ring_inputs(args), "bc": args.bc, "formulation": args.formulation,
                  "discretisation": args.discretisation, "nodes": args.nodes,
                  "clamp_springs": clamp_springs_from_options(args),
                  "shear": model.shear, **clamp_inputs(args), "modes": args.modes}
        # results: the keys of `ringsuite fea --json` (ModalResult.to_dict); the clamp as
        # `ringsuite fea --json` gives it (clamp_arc_m None: no clamp arc)
        results = result.to_dict()
        results["clamp"] = {"clamp_arc_m": model.clamp_arc if model.clamp_arc else None,
                            "foundation": model.foundation}
        results["animations"] = animation_paths(anim, len(result.frequencies_hz))
        print(json.dumps(json_document(
            "modes", inputs, results, ring=ring,
            timings_s={"solve": t_solve, "total": time.perf_counter() - t0}), indent=2))
        return _finish(plots, anim, result, ring)
    print(f"ring: R = {ring.radius * 1e3:.3f} mm (centroid), gap = {ring.gap * 1e3:.3f} mm, "
          f"L = {ring.length * 1e3:.2f} mm{free_shape_note(ring)}; {args.bc}"
          + _clamp_note(model, args.clamp_springs)
          + f", {args.formulation} formulation, "
          f"{model.disc.name} ({model.ndof} DOF); material {ring.material.name or 'as given'} "
          f"(E {ring.material.E / 1e9:.4g} GPa, G {ring.material.G / 1e9:.4g} GPa, "
          f"rho {ring.material.rho:.5g} kg/m3)")
    print(f"rigid-body modes: {result.rigid_body_modes}")
    print("kinetic-energy shares on the centroid line (as `ringsuite fea` prints them):")
    print("(model ±: the size of the terms the beam leaves out, relative; docs/beam_models.md)")
    print(f"{'mode':>4}  {'f [Hz]':>10}  {'model ±':>8}  {'kind':<12}  {'radial':>7}  "
          f"{'tang.':>7}  {'axial':>7}  {'twist':>7}")
    for i, mode in enumerate(result.to_dict()["modes"], start=1):
        fr = mode["fractions"]
        err = mode["extras"]["model_error"]
        err_txt = "n/a" if err is None else f"{100 * err:.2g} %"
        print(f"{i:>4}  {mode['frequency_hz']:>10.3f}  {err_txt:>8}  {mode['kind']:<12}  "
              f"{fr['radial']:>7.3f}  {fr['tangential']:>7.3f}  {fr['axial']:>7.3f}  "
              f"{fr['twist']:>7.3f}")
    return _finish(plots, anim, result, ring)


def _nodes_named(args):
    """A context that names ``--nodes N`` in the grid's errors (a no-op without it)."""
    return naming("--nodes", str(args.nodes)) if args.nodes else nullcontext()


def _clamp_note(model, springs: str | None) -> str:
    """`` (clamped arc 5 mm, rigid)``, `` (clamp springs u=1e6)``: the clamp the model
    has, as the table's header says it (springs act at the clamp's end, s = arc)."""
    at = f"clamp springs {springs}" if model.springs else ""
    if not model.clamp_arc:
        return f" ({at})" if at else ""
    how = (f"foundation {model.foundation}" if model.foundation else   # (not both: the
           f"{at} at its end" if at else "rigid")                          # model refuses)
    return f" (clamped arc {model.clamp_arc * 1e3:.3g} mm, {how})"


def _finish(plots: Plots, anim: Plots, result, ring) -> int:
    """Write the ``--animate`` GIFs (after the numbers were printed); the exit status."""
    animate_modes(anim, result, ring.radius, ring.gap)
    return max(plots.finish(), anim.finish())
