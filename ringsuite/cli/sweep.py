"""``ringsuite sweep``: the paper's 1-100 Hz shaker sweep on the clamped-free ring."""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from ringsuite.analysis.sweep_pipeline import response_table
from ringsuite.cli import budget
from ringsuite.cli.budget import add_memory_option
from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import (
    add_clamp_arc_options,
    add_geometry_options,
    add_quiet_option,
    clamp_inputs,
    clamp_params_from_options,
    json_document,
    naming,
    progress_printer,
    quantity_option,
    ring_from_options,
    ring_inputs,
)
from ringsuite.cli.outputs import Outputs, output_file
from ringsuite.cli.plots import Plots, add_plot_option
from ringsuite.errors import RingsuiteError
from ringsuite.study.store import not_a_store

#: Extensions ``--out`` takes (the HDF5 store ``ringsuite analyse`` and ``report`` read).
STORE_EXTENSIONS = ("h5", "hdf5")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep", help="shaker sweep of the clamped-free ring (RKN12) and its wavelet analysis",
        description="Drive the clamp of the ring with the paper's eq. 5 sweep, integrate "
                    "with the RKN12 propagator, sample the free end at --rate, write HDF5 "
                    "and list the response frequencies. Lengths accept units: 44.5mm.")
    add_geometry_options(p, free_shape=True)
    add_clamp_arc_options(p)
    p.add_argument("--excite", choices=("axial", "radial", "both"), default="both",
                   help="clamp motion directions (default both)")
    p.add_argument("--duration", default="10s",
                   help="record length, e.g. 10s or 500ms (bare numbers are seconds; default 10s)")
    p.add_argument("--rate", default="8kHz",
                   help="sample rate, e.g. 8kHz (bare numbers are Hz; default 8kHz)")
    p.add_argument("--cutoff", default="2kHz",
                   help="modal cut-off, e.g. 2kHz (bare numbers are Hz; default 2kHz)")
    p.add_argument("--damping", default="none", metavar="SPEC",
                   help="modal damping: none (default, the paper's), zeta=0.005, "
                        "modes=0.004,0.006,rest=0.01, or rayleigh=ALPHA,BETA (1/s, s)")
    p.add_argument("--check-truncation", default=None, metavar="TIME",
                   help="measure the modal-truncation error over this window against the "
                        "full model")
    p.add_argument("--out", default="sweep.h5",
                   help="HDF5 file to write (default sweep.h5 in the current folder; the "
                        "tracked results/ holds only what `ringsuite reproduce` writes)")
    add_plot_option(p, "PREFIX-scalogram-axial.png, PREFIX-scalogram-radial.png (free-end "
                       "scalograms), PREFIX-h1.png (|H1| and coherence) and "
                       "PREFIX-excitation.png (clamp motion and free-end response)")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI)")
    add_memory_option(p)
    add_quiet_option(p)
    p.set_defaults(func=run)


def _params(args: argparse.Namespace) -> tuple[dict, object]:
    """The ``ring_sweep`` case the options describe, validated and with defaults filled,
    and the :class:`~ringsuite.ring.Ring` it was read from."""
    from ringsuite.study.kinds.beam import SECTION_PROPERTY_KEYS
    from ringsuite.study.registry import get_case_kind, load_builtin_kinds

    ring = ring_from_options(args)  # the same reading of section, radius and gap as `modes`
    sec, mat = ring.section, ring.material
    # a free-shape ring is swept as built (the store records its free shape, the JSON its
    # options and FreeShape.to_dict()); the case parameters describe its equivalent circle
    params = dict({k: getattr(sec, k) for k in SECTION_PROPERTY_KEYS   # inf: shear-rigid
                   if math.isfinite(getattr(sec, k))},
                  material=mat.name.removesuffix(" (modified)") or None,
                  E=mat.E, G=mat.G, rho=mat.rho, nu=mat.nu,
                  R=ring.radius, gap=ring.gap, excite=args.excite,
                  duration=quantity_option(args, "--duration", "time"),
                  rate=quantity_option(args, "--rate", "frequency"),
                  cutoff_hz=quantity_option(args, "--cutoff", "frequency"), damping=args.damping,
                  **clamp_params_from_options(args))
    from ringsuite.dynamics.damping import ModalDamping

    with naming("--damping", args.damping):
        ModalDamping.parse(args.damping)
    if args.check_truncation is not None:
        window = quantity_option(args, "--check-truncation", "time")
        if window > params["duration"]:
            raise RingsuiteError(f"--check-truncation {args.check_truncation} is longer than "
                                 f"the record (--duration {params['duration']:g} s)")
        params["truncation_window"] = window
    load_builtin_kinds()
    params = get_case_kind("ring_sweep").normalise(params)
    _check_sampling(params["duration"], params["rate"], (params["band_lo"], params["band_hi"]))
    return params, ring


def _check_truncation_budget(args: argparse.Namespace, ring, params: dict) -> None:
    """Refuse a ``--check-truncation`` window whose full-model propagation (the stage
    forcing of every mode, up to the model's highest frequency) would take the sweep
    above the memory budget."""
    from ringsuite.study.kinds.sweep import truncation_check_size

    floats, n_dof = truncation_check_size(ring, params)
    window = params["truncation_window"]
    budget.check(args, f"a sweep of {params['duration'] * params['rate']:.3g} samples with a "
                       f"truncation check of {window:g} s over all {n_dof} modes",
                 budget.sweep_bytes(params["duration"], params["rate"], params["cutoff_hz"])
                 + budget.truncation_bytes(floats, n_dof),
                 "a shorter --check-truncation")


def _check_sampling(duration: float, rate: float, band: tuple[float, float]) -> None:
    """Refuse, before the model, a record that cannot show the analysis ``band`` [Hz] (the
    paper's 1-100 Hz): ``--rate`` at or below twice its top (Nyquist), fewer samples than
    the wavelet analysis takes, or a record so short that H1's Welch grid has no frequency
    inside the band (:func:`~ringsuite.analysis.response_frequencies.welch_band_bins`)."""
    from ringsuite.analysis.response_frequencies import welch_band_bins
    from ringsuite.analysis.wavelet import MIN_SAMPLES

    lo, hi = band
    if rate <= 2 * hi:
        raise RingsuiteError(f"--rate {rate:g} Hz cannot sample the band up to {hi:g} Hz: "
                             f"it needs more than {2 * hi:g} Hz (Nyquist)")
    n = int(duration * rate)
    bins, spacing = welch_band_bins(n, rate, band) if n >= 2 else (0, math.inf)
    if n < MIN_SAMPLES or bins == 0:
        why = (f"the analysis takes at least {MIN_SAMPLES}" if n < MIN_SAMPLES else
               f"its H1 resolves only every {spacing:.3g} Hz, no frequency of the band "
               f"{lo:g}-{hi:g} Hz")
        raise RingsuiteError(f"--duration {duration:g} s at --rate {rate:g} Hz gives {n} "
                             f"samples, too short: {why}; lengthen --duration (about "
                             f"{max(4 / hi, MIN_SAMPLES / rate):.3g} s or more)")


def _sweep(ring, params: dict, quiet: bool):
    """:func:`sweep_ring_case`'s case result (the store's content; the analysed sweep, which
    holds the beam model's closures, stays where it was computed), one bar per phase on
    stderr."""
    from ringsuite.study.kinds.sweep import sweep_ring_case
    from ringsuite.study.progress import phase_bars

    with phase_bars("sweep", quiet=quiet) as progress:
        return sweep_ring_case(ring, params, progress)[1]


def run(args: argparse.Namespace) -> int:
    from ringsuite.study.kinds.beam import stored_material

    plots = Plots.from_args(args)   # checked before any computing
    path = output_file(args.out, "--out", STORE_EXTENSIONS, "HDF5 store", not_a_store)
    t0 = time.perf_counter()
    params, ring = _params(args)
    budget.check(args, f"a sweep of {params['duration'] * params['rate']:.3g} samples",
                 budget.sweep_bytes(params["duration"], params["rate"], params["cutoff_hz"]),
                 "a shorter --duration, a lower --rate or --cutoff")
    if "truncation_window" in params:
        _check_truncation_budget(args, ring, params)
    progress_printer(args, "sweep")(
        f"{params['duration']:g} s at {params['rate']:g} Hz, excite {args.excite} ...")
    # the one sweep pipeline, one bar per phase on stderr; Ctrl-C acts at once, also
    # inside a long C call (the full model's eigen solve, a forcing product)
    # (the bars drawn where the work runs: cli/interrupt.py)
    result = interruptible(_sweep, ring, params, args.quiet)
    elapsed = time.perf_counter() - t0
    table = result.tables["response_frequencies"]
    rows = list(table.rows())
    if plots.enabled:
        from ringsuite.report.plot_sweep import sweep_figures

        progress_printer(args, "sweep")("drawing the figures ...")
        plots.save(sweep_figures(result), dpi=110)
    stats = {k: result.attrs[k].value for k in ("nfev", "nsteps", "wall_time", "eigen_time",
                                                "modes_kept")}
    trunc = {k.removeprefix("truncation_error_"): v.value for k, v in result.attrs.items()
             if k.startswith("truncation_error_")}
    if args.json:
        inputs = {**ring_inputs(args), "bc": "clamped-free", "excite": args.excite,
                  "duration_s": params["duration"], "rate_hz": params["rate"],
                  "cutoff_hz": params["cutoff_hz"], "damping": args.damping,
                  "check_truncation_s": params.get("truncation_window"), **clamp_inputs(args),
                  "out": str(path)}
        results = {
            "response_frequencies": [{"frequency_hz": float(r["frequency"]),
                                      "direction": r["direction"],
                                      "magnitude_m": float(r["magnitude"]),
                                      "time_s": float(r["time"]), "kind": r["kind"]}
                                     for r in rows],
            "natural_frequencies_hz": [float(f) for f in
                                       result.arrays["natural_frequencies"].value
                                       if f <= 100.0],
            "integrator": {"method": "RKN12(10) propagator", "nfev": stats["nfev"],
                           "steps": stats["nsteps"], "modes_kept": stats["modes_kept"],
                           "truncation_error": trunc or None},
            "store": str(path)}
        timings = {"integrator": stats["wall_time"], "eigen": stats["eigen_time"],
                   "total": time.perf_counter() - t0}
        # the material the store records (the library entry, not steel with overrides)
        print(json.dumps(json_document("sweep", inputs, results, timings, ring=ring,
                                       material=stored_material(result).to_dict()),
                         indent=2))
        return _finish(path, params, result, elapsed, plots)
    nat = [f for f in result.arrays["natural_frequencies"].value if f <= 100.0]
    print("clamped-free natural frequencies below 100 Hz: "
          + ", ".join(f"{f:.2f}" for f in nat) + " Hz")
    print(response_table((r["frequency"], r["direction"], r["magnitude"], r["time"], r["kind"])
                         for r in rows))
    print(f"integrator: RKN12 propagator, {stats['nfev']} forcing evaluations, "
          f"{stats['nsteps']} steps, {stats['wall_time']:.2f} s "
          f"(+{stats['eigen_time']:.2f} s eigen, {stats['modes_kept']} modes kept)")
    if trunc:
        print("modal truncation error vs the full model: "
              + ", ".join(f"{k} {v:.2e}" for k, v in trunc.items()))
    return _finish(path, params, result, elapsed, plots)


def _finish(path: Path, params: dict, result, elapsed: float, plots: Plots) -> int:
    """Write the store (after the results were printed); the exit status."""
    def write(p: Path) -> str:
        _write(p, params, result, elapsed)
        return f"({elapsed:.1f} s)"

    outputs = Outputs()
    outputs.write("--out", path, write)
    return max(outputs.finish(), plots.finish())


def _write(out: str | Path, params: dict, result, elapsed: float) -> Path:
    from ringsuite.study.registry import get_case_kind, load_builtin_kinds
    from ringsuite.study.runner import case_hash
    from ringsuite.study.store import StoredCase, StudyHeader, write_store

    load_builtin_kinds()
    units = get_case_kind("ring_sweep").units(params)
    header = StudyHeader(name=Path(out).stem, kinds=("ring_sweep",),
                         description="ringsuite sweep (command line)")
    h = case_hash("ring_sweep", params)
    case = StoredCase(case_id="sweep", kind="ring_sweep", input_hash=h, code_version="cli",
                      inputs=params, input_units=units, result=result, elapsed_s=elapsed)
    return write_store(out, header, [case])
