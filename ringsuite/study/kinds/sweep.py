"""Case kind ``ring_sweep``: the paper's shaker sweep on the clamped-free ring.

One case: build the clamped-free beam model, solve its modes to the cut-off and hand
them to the one sweep pipeline (:func:`~ringsuite.analysis.sweep_pipeline.run_sweep_pipeline`:
the paper's eq. 5 sweep, axial, radial or both, the free end sampled at 8 kHz, the
relative response analysed with the Morlet scalogram and H1, every response frequency
classified). :func:`sweep_case_result` is the stored form the ``ringsuite sweep`` command
writes too: the time histories, the scalograms (decimated in time), H1, the classified
response frequencies, the swept band, the sample and sweep rates and the integrator
statistics, so figures and tables re-render from the store alone.
"""

from __future__ import annotations

import time

import numpy as np

from ringsuite.analysis.response_frequencies import grid_errors
from ringsuite.analysis.sweep_pipeline import AnalysedSweep, run_sweep_pipeline
from ringsuite.beam.clamp import clamp_model_kwargs
from ringsuite.beam.convergence import frequency_error
from ringsuite.beam.model import BeamModel, build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.dynamics.base_excitation import ProgressHook
from ringsuite.dynamics.damping import ModalDamping
from ringsuite.dynamics.modal_propagation import stage_forcing_floats
from ringsuite.dynamics.ring_sweep import EXCITE_CHOICES
from ringsuite.errors import RingsuiteError
from ringsuite.modal.solve import highest_frequency_hz
from ringsuite.section.library import library_version
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.kinds.beam import (
    CLAMP_PARAMS,
    FREE_SHAPE_PARAMS,
    MATERIAL_OUTPUTS,
    MODEL_PARAMS,
    SECTION_PARAMS,
    _check_section,
    check_clamp,
    check_free_shape,
    free_shape_attrs,
    material_attrs,
    ring_of,
)
from ringsuite.study.progress import phase_bars
from ringsuite.study.registry import Param, ParamError, register_case_kind

SWEEP_PARAMS = {
    **SECTION_PARAMS,
    "gap": Param("float", "m", 10e-3, "free gap", min=0.0),
    **{k: v for k, v in MODEL_PARAMS.items() if k != "n_modes"},
    **CLAMP_PARAMS,
    **FREE_SHAPE_PARAMS,
    "excite": Param("str", "", "both", "clamp motion directions", choices=tuple(EXCITE_CHOICES)),
    "duration": Param("float", "s", 10.0, "record length", positive=True),
    "rate": Param("float", "Hz", 8000.0, "sample rate", positive=True),
    "cutoff_hz": Param("float", "Hz", 2000.0, "modal cut-off", positive=True),
    "band_lo": Param("float", "Hz", 1.0, "analysis band, low edge", positive=True),
    "band_hi": Param("float", "Hz", 100.0, "analysis band, high edge", positive=True),
    "truncation_window": Param("float", "s", None, "measure the modal-truncation error over "
                               "this window against the full model", positive=True),
    "damping": Param("str", "", "none", "modal damping: none, zeta=Z, modes=Z1,Z2[,rest=Z] "
                     "or rayleigh=ALPHA,BETA (1/s, s)"),
}


def run_sweep_case(params: dict) -> CaseResult:
    """Run one ``ring_sweep`` case (SI inputs, see :data:`SWEEP_PARAMS`); its phases as
    progress bars on stderr, silent when the study runs quietly."""
    with phase_bars("ring_sweep", quiet=None) as progress:
        return sweep_ring_case(ring_of(params), params, progress)[1]


#: A cut-off may keep at most this share of the beam model's modes: the upper part of a
#: discrete model's spectrum is the grid's, not the ring's (``--cutoff 1e9Hz`` kept 684
#: of 686, up to 2.0 MHz, and ran 97 s).
RESOLVED_SHARE = 0.5


def sweep_ring_case(ring, params: dict, progress: ProgressHook | None = None
                    ) -> tuple[AnalysedSweep, CaseResult]:
    """Sweep ``ring`` as the ``ring_sweep`` case ``params`` says (model, cut-off, sweep):
    the analysed sweep and its stored form. The ``ringsuite sweep`` command calls it with
    the ring its options built. ``progress(phase, fraction)`` is told each phase and the
    share of it done (:data:`~ringsuite.dynamics.base_excitation.ProgressHook`)."""
    model = sweep_model(ring, params)
    t0 = time.perf_counter()
    modes = solve_modes(model, cutoff_hz=params["cutoff_hz"])  # the one modal solve
    eigen_time = time.perf_counter() - t0
    if not modes.frequencies_hz.size:   # frequency_error's "number of modes >= 1, got 0"
        first = float(solve_modes(model, n_modes=1).frequencies_hz[0])
        raise RingsuiteError(f"the modal cut-off {params['cutoff_hz']:g} Hz (--cutoff, study "
                             f"key cutoff_hz) is below the first elastic mode at {first:.4g} "
                             "Hz: no mode to sweep; raise it above the band's top "
                             f"({params['band_hi']:g} Hz)")
    kept = modes.frequencies_hz.size
    if kept > RESOLVED_SHARE * model.ndof:
        half = float(solve_modes(model, n_modes=int(RESOLVED_SHARE * model.ndof))
                     .frequencies_hz[-1])
        raise RingsuiteError(
            f"the modal cut-off {params['cutoff_hz']:g} Hz (--cutoff, study key cutoff_hz) "
            f"keeps {kept} of the beam model's {model.ndof} modes (up to "
            f"{modes.frequencies_hz[-1]:.4g} Hz): the upper half of a grid's spectrum is "
            "not the ring's (the grid does not resolve it) and costs the sweep most of its "
            f"time; give a cut-off below {half:.3g} Hz (the default 2 kHz keeps what a "
            "1-100 Hz sweep needs)")
    natural_error = frequency_error(ring, "clamped-free", params["formulation"],
                                    params["discretisation"], model.size, modes.frequencies_hz,
                                    **clamp_model_kwargs(params))
    sw = run_sweep_pipeline(modes, params["excite"], duration=params["duration"],
                            rate=params["rate"], band=(params["band_lo"], params["band_hi"]),
                            truncation_window=params.get("truncation_window"),
                            damping=params["damping"], progress=progress)
    return sw, sweep_case_result(sw, ring, eigen_time, natural_error)


def sweep_model(ring, params: dict) -> BeamModel:
    """The clamped-free beam model the ``ring_sweep`` case ``params`` sweeps."""
    return build_model(ring, "clamped-free", params["formulation"], params["discretisation"],
                       params.get("n"), **clamp_model_kwargs(params))


def truncation_check_size(ring, params: dict) -> tuple[int, int]:
    """What the truncation check of the case ``params`` (``truncation_window`` [s]) holds,
    known before it runs: (the most floats of its stage forcing, the full model's DOF).
    Every mode of the full model is propagated over the window, so its highest frequency
    sets the sub-steps (:func:`~ringsuite.dynamics.modal_propagation.stage_forcing_floats`;
    the sweep's one clamp motion drives both directions, one evaluation)."""
    return truncation_size(sweep_model(ring, params), params["duration"], params["rate"],
                           params["truncation_window"])


def truncation_size(model, duration: float, rate: float, window: float) -> tuple[int, int]:
    """:func:`truncation_check_size` of a built beam ``model`` (the front door's sweep,
    which has its model): a ``window`` [s] of a ``duration`` [s] record at ``rate`` [Hz]."""
    period = 1.0 / rate
    n_window = min(round(duration * rate), max(2, round(window / period)))
    omega = 2.0 * np.pi * highest_frequency_hz(model.K, model.M)
    return stage_forcing_floats(omega, period, n_window), int(model.K.shape[0])


def sweep_case_result(sw: AnalysedSweep, ring, eigen_time: float,
                      natural_error: np.ndarray | None = None) -> CaseResult:
    """The stored form of an analysed sweep (the datasets of ``docs/hdf5_schema.md``).

    Parameters
    ----------
    sw : AnalysedSweep
        From :func:`~ringsuite.analysis.sweep_pipeline.run_sweep_pipeline`.
    ring : Ring
        The ring swept (its centroid radius, length and material are recorded).
    eigen_time : float
        Wall time of the modal solve [s].
    natural_error : ndarray, optional
        The bound on the natural frequencies' discretisation error [Hz]
        (:func:`~ringsuite.beam.convergence.frequency_error`), stored as
        ``natural_frequency_error``. The response frequencies' grid-error bound is
        computed here (:func:`~ringsuite.analysis.response_frequencies.grid_errors`).
    """
    res = sw.sweep.result
    rel = res.displacement_relative
    arrays = {
        "t": (res.t, "s"), "excitation": (sw.excitation, "m"),
        "axial": (rel["axial"], "m"), "radial": (rel["radial"], "m"),
        "axial_velocity": (res.velocity_relative["axial"], "m/s"),
        "radial_velocity": (res.velocity_relative["radial"], "m/s"),
        "natural_frequencies": (sw.natural_frequencies_hz, "Hz"),
        **({} if natural_error is None else
           {"natural_frequency_error": (natural_error[:len(sw.natural_frequencies_hz)], "Hz")}),
        "damping_ratios": (np.asarray(res.damping_ratios, dtype=float), "1"),
        "swept_band": (np.asarray(sw.swept_band_hz, dtype=float), "Hz"),
        "band": (np.asarray(sw.band_hz, dtype=float), "Hz"),
    }
    for name, sc in sw.stored_scalograms().items():
        arrays[f"scalogram_{name}"] = (sc.magnitude, "m")
        arrays["scalogram_t"] = (sc.t, "s")
        arrays["scalogram_f"] = (sc.frequencies_hz, "Hz")
        cone = sc.cone_of_influence(3.0)
        arrays["scalogram_cone_start"], arrays["scalogram_cone_end"] = (cone[0], "s"), (cone[1],
                                                                                      "s")
    if sw.sweep.result.damping.describe() != "none":
        for name, rates in sw.decay_rates().items():
            arrays[f"decay_rate_{name}"] = (rates, "1/s")
    for name, frf in sw.analysis.frf.items():
        arrays[f"h1_{name}"] = (np.abs(frf.h1), "1")
        arrays["h1_f"] = (frf.frequencies_hz, "Hz")
    found = sw.response_frequencies
    n_cycles = next(iter(sw.analysis.scalograms.values())).n_cycles
    err = grid_errors({"axial": rel["axial"], "radial": rel["radial"]}, sw.rate_hz, found,
                      band=sw.band_hz, n_cycles=n_cycles)
    table = Table.from_columns([
        ("frequency", np.array([r.frequency_hz for r in found], dtype=float), "Hz"),
        ("frequency_error", err, "Hz"),
        ("direction", [r.direction for r in found], ""),
        ("magnitude", np.array([r.magnitude for r in found], dtype=float), "m"),
        ("time", np.array([r.time_s for r in found], dtype=float), "s"),
        ("resolution", np.array([r.frequency_resolution_hz for r in found], dtype=float),
         "Hz"),
        ("kind", [r.kind for r in found], "")])
    attrs = {"nfev": (int(res.nfev), "1"), "nsteps": (int(res.nsteps), "1"),
             "wall_time": (float(res.wall_time_s), "s"),
             "eigen_time": (float(eigen_time), "s"),
             "modes_kept": (int(res.truncation.n_modes_kept), "1"),
             "R_centroid": (float(ring.radius), "m"), "length": (float(ring.length), "m"),
             "damping": (res.damping.describe(), ""), "sample_rate": (sw.rate_hz, "Hz"),
             **material_attrs(ring.material), **free_shape_attrs(ring)}
    if sw.sweep_rate_hz_per_s is not None:
        attrs["sweep_rate"] = (sw.sweep_rate_hz_per_s, "Hz/s")
    if sw.analysis.scalograms:
        sc0 = next(iter(sw.analysis.scalograms.values()))
        attrs["scalogram_n_cycles"] = (float(sc0.n_cycles), "1")
        attrs["scalogram_duration"] = (float(sc0.duration), "s")
    trunc = res.truncation
    if trunc.relative_error:
        for name, err in trunc.relative_error.items():
            attrs[f"truncation_error_{name}"] = (float(err), "1")
        attrs["truncation_window"] = (float(trunc.window_s), "s")
    return CaseResult(attrs=attrs, arrays=arrays, tables={"response_frequencies": table})


def _check_sweep(params: dict) -> None:
    _check_section(params)
    check_clamp(params)
    check_free_shape(params)
    try:
        ModalDamping.parse(params.get("damping", "none"))
    except RingsuiteError as exc:
        raise ParamError(str(exc), "damping") from None


register_case_kind("ring_sweep", run_sweep_case, SWEEP_PARAMS, validate=_check_sweep,
                   version=library_version(),
                   outputs=("t", "excitation", "axial", "radial", "axial_velocity",
                            "radial_velocity", "natural_frequencies",
                            "natural_frequency_error", "scalogram_axial",
                            "scalogram_radial", "scalogram_t", "scalogram_f", "h1_axial",
                            "h1_radial", "h1_f", "response_frequencies", "nfev", "nsteps",
                            "wall_time", "eigen_time", "modes_kept", "R_centroid", "length",
                            "truncation_error_axial", "truncation_error_radial",
                            "truncation_window", "damping", "damping_ratios", "scalogram_n_cycles",
                            "scalogram_duration", "swept_band", "band", "sample_rate",
                            "sweep_rate", "scalogram_cone_start", "scalogram_cone_end",
                            "decay_rate_axial", "decay_rate_radial", *MATERIAL_OUTPUTS),
                   doc="the paper's shaker sweep on the clamped-free ring (RKN12)")
