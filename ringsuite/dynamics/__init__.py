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
* :mod:`~ringsuite.dynamics.ring_sweep` -- the clamped-free ring driven at its clamp;
* :mod:`~ringsuite.dynamics.sweep_io` -- sweep records on disk.

Derivations: ``docs/base_excitation.md``, ``docs/damping.md``.
"""
