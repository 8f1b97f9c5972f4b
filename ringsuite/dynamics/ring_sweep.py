"""The paper's numerical experiment: the clamped-free ring driven at its clamp.

Glue between the beam model (:mod:`ringsuite.beam.model`) and the base-excitation
solver (:mod:`ringsuite.dynamics.base_excitation`): the clamp moves by ``z_f(t)`` along
the axial direction, the radial direction, or both; the response of the free
end (s = L) is sampled, axial (w) and radial (u). The modal basis is the model's
clamped-free :class:`~ringsuite.modal.result.ModalResult` below the cut-off, solved
once (or given by the caller, who often has it already).

The beam model supplies the exact relative-coordinate form (see
``docs/beam_models.md``, "Base excitation"): ``q = T x + p_d z_d(t)`` with the
static lift ``p_d``, so the load vector of direction d is ``Tᵀ M p_d`` and the
influence vector in reduced coordinates is ``p_d`` at the reduced DOFs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ringsuite.beam.model import BeamModel
from ringsuite.beam.modes import BeamExtras, solve_modes
from ringsuite.dynamics.base_excitation import ProgressHook, SweepResult, run_base_excitation
from ringsuite.dynamics.damping import ModalDamping
from ringsuite.dynamics.excitation import paper_sweep
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult

EXCITE_CHOICES: dict[str, tuple[str, ...]] = {
    "axial": ("axial",), "radial": ("radial",), "both": ("axial", "radial")}


@dataclass(frozen=True)
class RingSweep:
    """A sweep of the ring and what it was run with.

    Attributes
    ----------
    result : SweepResult
        Sampled free-end response; outputs ``axial`` (w) and ``radial`` (u) [m].
    excite : str
        ``axial``, ``radial`` or ``both``.
    natural_frequencies_hz : ndarray
        Clamped-free natural frequencies of the model below the cut-off [Hz].
    modes : ModalResult
        The modal basis the sweep ran on (clamped-free, complete to the cut-off).
    """

    result: SweepResult
    excite: str
    natural_frequencies_hz: np.ndarray
    modes: ModalResult


def free_end_outputs(model: BeamModel) -> dict[str, np.ndarray]:
    """Selection rows (reduced DOFs) of the free-end axial and radial displacement."""
    s = np.array([model.ring.length])
    return {"axial": model.field_operator(s, "w").toarray().ravel(),
            "radial": model.field_operator(s, "u").toarray().ravel()}


def run_ring_sweep(model: BeamModel | ModalResult, excite: str = "both", excitation=None,
                   duration: float = 10.0, rate: float = 8000.0,
                   cutoff_hz: float | None = None,
                   truncation_window: float | None = None,
                   static_correction: bool = True,
                   modes: ModalResult | None = None,
                   damping: ModalDamping | str | None = None,
                   progress: ProgressHook | None = None) -> RingSweep:
    """Drive the clamp of a clamped-free ring with ``excitation`` (default: the paper's eq. 5).

    Parameters
    ----------
    model : BeamModel or ModalResult
        A clamped-free beam model, or its modes (``solve_modes(model, cutoff_hz=...)``):
        a :class:`~ringsuite.modal.result.ModalResult` carries its model, so a sweep
        needs nothing else; its cut-off is the sweep's.
    excite : {'axial', 'radial', 'both'}
        Directions the clamp moves in; ``both`` moves it by ``z_f`` in each (the paper's
        shaker moved the clamp both ways, with amplitudes it does not separate).
    excitation : object, optional
        Clamp motion with ``displacement/velocity/acceleration(t)``.
    duration, rate : float
        Record length [s], sample rate [Hz].
    cutoff_hz : float, optional
        Modal cut-off [Hz]. Default: the cut-off of ``modes`` when they are given (they
        are complete up to it), else 2000 Hz. A cut-off above that of ``modes`` is refused.
    truncation_window : float, optional
        Measure the modal-truncation error over this window [s] against the full model.
    static_correction : bool
        Add the quasi-static response of the modes above the cut-off (default; it
        shrinks the measured truncation error, see ``docs/base_excitation.md``).
    modes : ModalResult, optional
        The clamped-free modes of ``model``, used as the modal basis instead of solving
        again. Default: solved here, once.
    damping : ModalDamping or str, optional
        Modal damping, e.g. ``"zeta=0.005"``, ``"modes=0.004,0.006,rest=0.01"`` or
        ``"rayleigh=0.84,2.97e-5"`` (α 1/s, β s); default undamped (the paper's model).
    progress : callable(str, float), optional
        Told each phase of the solve and the share of it done
        (:data:`~ringsuite.dynamics.base_excitation.ProgressHook`).
    """
    model, modes, cutoff_hz = _model_and_basis(model, modes, cutoff_hz)
    if excite not in EXCITE_CHOICES:
        raise RingsuiteError(f"unknown excitation direction {excite!r}; choose "
                             f"{', '.join(EXCITE_CHOICES)}")
    if modes is None:
        modes = solve_modes(model, cutoff_hz=cutoff_hz)
    exc = paper_sweep() if excitation is None else excitation
    r, loads = {}, {}
    for d in EXCITE_CHOICES[excite]:
        b, p = model.base_forcing(d)
        r[d] = model.reduced(p)
        loads[d] = -b
    result = run_base_excitation(model.M.toarray(), model.K.toarray(), r,
                                 free_end_outputs(model), exc, duration=duration, rate=rate,
                                 cutoff_hz=cutoff_hz, loads=loads,
                                 truncation_window=truncation_window,
                                 static_correction=static_correction, basis=modes,
                                 damping=damping, progress=progress)
    return RingSweep(result=result, excite=excite,
                     natural_frequencies_hz=np.asarray(result.modal_frequencies_hz),
                     modes=modes)


def _model_and_basis(model, modes, cutoff_hz):
    """(model, modes or None, cut-off) of :func:`run_ring_sweep`'s arguments, checked."""
    if isinstance(model, ModalResult):
        if modes is not None and modes is not model:
            raise RingsuiteError("give the modes once: run_ring_sweep(modes) or "
                                 "run_ring_sweep(model, modes=modes)")
        modes = model
        if not isinstance(modes.extras, BeamExtras):
            raise RingsuiteError("a sweep drives the beam model's clamp: give the "
                                 "ModalResult of solve_modes(beam_model, cutoff_hz=...)")
        model = modes.extras.model
    if not isinstance(model, BeamModel):
        raise RingsuiteError(f"run_ring_sweep needs a BeamModel or its ModalResult, got "
                             f"{type(model).__name__}")
    if model.bc != "clamped-free":
        raise RingsuiteError("a sweep drives the clamp: build the model with bc='clamped-free'")
    if modes is None:
        return model, None, 2000.0 if cutoff_hz is None else cutoff_hz
    if not (isinstance(modes, ModalResult) and isinstance(modes.extras, BeamExtras)
            and modes.extras.model is model):
        raise RingsuiteError("modes must be the ModalResult of this very model: pass the "
                             "modes alone, run_ring_sweep(modes)")
    if cutoff_hz is None:
        cutoff_hz = float(modes.cutoff_hz)
    elif cutoff_hz > modes.cutoff_hz * (1 + 1e-12):
        raise RingsuiteError(f"cutoff_hz = {cutoff_hz:g} Hz is above the {modes.cutoff_hz:g} Hz "
                             "the modes are complete to; leave it out to use theirs")
    return model, modes, cutoff_hz
