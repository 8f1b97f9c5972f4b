"""Dynamics room: time integration of the ring in its modal basis.

* :mod:`~ringsuite.dynamics.excitation` -- the paper's sweep (eq. 5/6) and linear sweeps;
* :mod:`~ringsuite.dynamics.rkn12_tableau` -- the RKN12(10) tableau (its JSON beside it);
* :mod:`~ringsuite.dynamics.integrator` -- the generic Runge–Kutta–Nyström stepper;
* :mod:`~ringsuite.dynamics.propagator` -- the exact per-mode RKN12 step, damped or not;
* :mod:`~ringsuite.dynamics.damping` -- modal damping specifications (ζ, per mode, Rayleigh);
* :mod:`~ringsuite.dynamics.modal_propagation` -- all modes at once: stage forcing, scan;
* :mod:`~ringsuite.dynamics.influence` -- the influence vector of a clamp motion;
* :mod:`~ringsuite.dynamics.base_excitation` -- the driver: a clamped structure whose
  clamp moves (static correction, truncation check);
* :mod:`~ringsuite.dynamics.ring_sweep` -- the clamped-free ring driven at its clamp.

Derivations: ``docs/base_excitation.md``, ``docs/damping.md``.
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.dynamics import ...``), loaded on first use.
EXPORTS = {
    "LinearSweep": "excitation",
    "LogSweep": "excitation",
    "paper_sweep": "excitation",
    "ModalDamping": "damping",
    "influence_vector": "influence",
    "SweepResult": "base_excitation",
    "run_base_excitation": "base_excitation",
    "RingSweep": "ring_sweep",
    "run_ring_sweep": "ring_sweep",
    "solve_rkn": "integrator",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
