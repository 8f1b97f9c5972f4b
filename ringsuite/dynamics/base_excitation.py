"""Base excitation of a clamped structure in relative coordinates: the driver.

Equation (derivation in ``docs/base_excitation.md``)::

    M q̈ + K q = −Σ_d (M r_d) a_d(t),      u = q + Σ_d r_d z_d(t)

``M, K`` are the mass and stiffness of the *clamped* structure's free DOFs, ``q`` the
displacement relative to the moving clamp, ``r_d`` the influence vector of clamp direction
d (the free DOFs' rigid-body displacement for a unit clamp translation, see
:mod:`ringsuite.dynamics.influence`), ``z_d`` the clamp displacement and ``a_d = z̈_d``.

:func:`run_base_excitation` reduces the system to its modes below ``cutoff_hz`` (the
eigensolver of :mod:`ringsuite.modal.solve`, or a basis the caller already has; mass-
normalised shapes Φ), describes the reduced problem once (:class:`ReducedProblem`), and
advances each modal equation ``η̈ + ω² η = −Σ_d (Φᵀ M r_d) a_d(t)`` with
:func:`ringsuite.dynamics.modal_propagation.propagate_modes`. Optionally it adds the
dropped modes' quasi-static response and measures the truncation error against the full
model.

Progress: a long solve says where it is through one hook, ``progress(phase, fraction)``
(:data:`ProgressHook`): for each phase (an eigen solve, the propagation of the kept modes,
the truncation check's full eigen solve and propagation) it is called with 0 when the phase
starts, with the share done as it goes (monotone) and with 1 when it ends. The command
line draws it as a bar with an estimate of the remaining time
(:func:`ringsuite.study.progress.phase_bars`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from ringsuite.dynamics.damping import ModalDamping
from ringsuite.dynamics.modal_propagation import propagate_modes
from ringsuite.errors import RingsuiteError
from ringsuite.modal.solve import as_square_matrix, solve_eigenproblem

#: ``progress(phase, fraction)``: a phase's name and the share of it done, in [0, 1].
ProgressHook = Callable[[str, float], None]


def progress_phase(progress: ProgressHook | None, phase: str) -> Callable[[float], None]:
    """``fraction -> progress(phase, fraction)``; does nothing without a hook."""
    def report(fraction: float) -> None:
        if progress is not None:
            progress(phase, fraction)

    return report


@dataclass(frozen=True)
class TruncationInfo:
    """What the modal reduction dropped and what it cost.

    Attributes
    ----------
    cutoff_hz : float
        Modes above this frequency (Hz) were dropped.
    n_modes_kept, n_dof : int
        Modes kept and size of the full model.
    window_s : float or None
        Length of the check window (s) if the truncation error was measured.
    relative_error : dict or None
        Per output: max |reduced − full| / max |full| of the relative displacement over
        the window (the full model solved through all its modes).
    static_correction : bool
        Whether the dropped modes' quasi-static response was added (mode-acceleration
        correction, see :func:`run_base_excitation`).
    """

    cutoff_hz: float
    n_modes_kept: int
    n_dof: int
    window_s: float | None = None
    relative_error: dict | None = None
    static_correction: bool = False


@dataclass(frozen=True)
class SweepResult:
    """Sampled response of a base-excited structure.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s), ``n / rate`` for n = 0..N−1.
    displacement, velocity : dict[str, ndarray]
        Absolute displacement (m) and velocity (m/s) of each output, shape (N,) for a
        selection vector or (k, N) for a k-row selection matrix.
    displacement_relative, velocity_relative : dict[str, ndarray]
        The same relative to the moving clamp.
    excitation : dict[str, ndarray]
        Clamp displacement z_d (m) at the samples, per direction.
    excitations : dict[str, object]
        The excitation objects, per direction.
    modal_frequencies_hz : ndarray
        Frequencies of the modes used (Hz).
    substeps : ndarray of int
        RKN12 steps per sample period, per mode.
    nfev : int
        Forcing evaluations: stage times at which the clamp accelerations were evaluated.
    nfev_model : int
        Evaluations of the model (K·y): always 0 for the propagator.
    nsteps : int
        RKN12 steps, summed over modes.
    wall_time_s : float
        Wall time of the solve (s), eigen solve excluded (see ``eigen_time_s``).
    eigen_time_s : float
        Wall time of the modal reduction (s).
    truncation : TruncationInfo
        Cut-off, modes kept and (optionally) the measured truncation error.
    damping : ModalDamping
        The modal damping the sweep ran with (``none``: the paper's undamped model).
    damping_ratios : ndarray
        Damping ratio ζ of each mode used [-].
    """

    t: np.ndarray
    displacement: dict
    velocity: dict
    displacement_relative: dict
    velocity_relative: dict
    excitation: dict
    excitations: dict
    modal_frequencies_hz: np.ndarray
    substeps: np.ndarray
    nfev: int
    nfev_model: int
    nsteps: int
    wall_time_s: float
    eigen_time_s: float
    truncation: TruncationInfo = field(default_factory=lambda: TruncationInfo(np.inf, 0, 0))
    damping: ModalDamping = field(default_factory=ModalDamping)
    damping_ratios: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def summary(self) -> dict:
        """JSON-ready integrator statistics and reduction info (SI units)."""
        tr = self.truncation
        return {
            "n_samples": int(self.t.size),
            "sample_rate_hz": float(1.0 / (self.t[1] - self.t[0])) if self.t.size > 1 else None,
            "nfev": int(self.nfev),
            "nfev_model": int(self.nfev_model),
            "nsteps": int(self.nsteps),
            "substeps": {str(int(k)): int(c) for k, c in
                         zip(*np.unique(self.substeps, return_counts=True), strict=True)},
            "wall_time_s": float(self.wall_time_s),
            "eigen_time_s": float(self.eigen_time_s),
            "modal_frequencies_hz": [float(v) for v in self.modal_frequencies_hz],
            "cutoff_hz": float(tr.cutoff_hz),
            "n_modes_kept": int(tr.n_modes_kept),
            "n_dof": int(tr.n_dof),
            "static_correction": bool(tr.static_correction),
            "truncation_window_s": tr.window_s,
            "truncation_relative_error": tr.relative_error,
            "damping": self.damping.to_dict(),
            "damping_ratios": [float(v) for v in self.damping_ratios],
        }


def _normalise_directions(r, excitation, n):
    if isinstance(r, Mapping):
        if not isinstance(excitation, Mapping):
            excitation = {d: excitation for d in r}
        missing = set(r) - set(excitation)
        if missing:
            raise RingsuiteError(f"no excitation given for direction(s) {sorted(missing)}")
        names = list(r)
    else:
        if isinstance(excitation, Mapping):
            raise RingsuiteError("excitation is a dict of directions but r is a single vector")
        names = ["base"]
        r, excitation = {"base": r}, {"base": excitation}
    vecs = {}
    for d in names:
        v = np.asarray(r[d], dtype=float).ravel()
        if v.shape != (n,):
            raise RingsuiteError(f"influence vector {d!r} has {v.size} entries, model has {n}")
        if not np.all(np.isfinite(v)) or not np.any(v):
            raise RingsuiteError(f"influence vector {d!r} must be finite and non-zero")
        ex = excitation[d]
        for meth in ("displacement", "velocity", "acceleration"):
            if not callable(getattr(ex, meth, None)):
                raise RingsuiteError(f"excitation {d!r} has no {meth}(t) method")
        vecs[d] = v
    return names, vecs, {d: excitation[d] for d in names}


def _normalise_outputs(outputs, n):
    if not isinstance(outputs, Mapping) or not outputs:
        raise RingsuiteError("outputs must be a non-empty dict name -> selection vector/matrix")
    sel = {}
    for name, S in outputs.items():
        S = np.asarray(S.toarray() if scipy.sparse.issparse(S) else S, dtype=float)
        if S.shape[-1] != n or S.ndim > 2:
            raise RingsuiteError(f"output {name!r} must have {n} columns, got shape {S.shape}")
        sel[name] = S
    return sel


@dataclass(frozen=True)
class ReducedProblem:
    """What the modal propagation needs of a base-excitation problem, besides the modes.

    Attributes
    ----------
    directions : tuple of str
        Clamp directions, in order.
    influence : dict[str, ndarray]
        Influence vector r_d (n,) of each direction [m/m].
    loads : dict[str, ndarray]
        Effective load vector p_d (n,) of each direction (``M r_d`` unless given) [kg].
    excitations : dict[str, object]
        Clamp motion of each direction (``displacement/velocity/acceleration(t)``).
    rows : dict[str, ndarray]
        Output name → selection rows (k, n).
    period : float
        Sample period [s].
    initial : str
        ``relative_rest`` or ``absolute_rest``.
    drift_tol : float
        Relative drift budget of the sub-step choice.
    damping : ModalDamping
        Modal damping (ζ per mode from the modal frequencies).
    vector_outputs : tuple of str
        Outputs given as one selection vector (sampled as (N,), not (1, N)).
    """

    directions: tuple[str, ...]
    influence: dict[str, np.ndarray]
    loads: dict[str, np.ndarray]
    excitations: dict[str, object]
    rows: dict[str, np.ndarray]
    period: float
    initial: str
    drift_tol: float
    damping: ModalDamping = field(default_factory=ModalDamping)
    vector_outputs: tuple[str, ...] = ()

    @property
    def output_rows(self) -> np.ndarray:
        """All selection rows stacked in output order, shape (n_out, n)."""
        return np.concatenate([self.rows[name] for name in self.rows], axis=0)


def _modal_basis(basis, n: int, cutoff_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (m,) [Hz] and shapes Φ (n, m) of a given basis, its modes ≤ cutoff_hz.

    ``basis`` is an :class:`~ringsuite.modal.solve.Eigenpairs` or a
    :class:`~ringsuite.modal.result.ModalResult`: ``frequencies_hz`` (m,), ``shapes``
    (m, n), ``rigid_body_modes`` and ``cutoff_hz`` (complete up to) are what is used.
    """
    f = np.asarray(basis.frequencies_hz, dtype=float)
    shapes = np.asarray(basis.shapes)
    if shapes.ndim != 2 or shapes.shape != (f.size, n):
        raise RingsuiteError(f"the modal basis must hold one shape of {n} DOFs per frequency, "
                             f"got shapes of shape {shapes.shape} for {f.size} frequencies")
    if basis.rigid_body_modes:
        raise RingsuiteError("the modal basis has rigid-body modes: base excitation needs the "
                             "modes of the clamped model")
    if basis.cutoff_hz < cutoff_hz:
        raise RingsuiteError(f"the modal basis is complete only up to {basis.cutoff_hz:.6g} Hz, "
                             f"below the cut-off {cutoff_hz:.6g} Hz: solve it with that cut-off")
    keep = f <= cutoff_hz
    if not keep.all():
        f, shapes = f[keep], shapes[keep]
    return f, shapes.T


def _check_clamped(freqs: np.ndarray) -> None:
    """Relative coordinates need a clamped structure: no zero or negative ω² among the modes."""
    w2 = np.sign(freqs) * (2 * np.pi * freqs) ** 2
    if w2.size and w2[0] <= 1e-10 * max(1.0, abs(w2[-1])):
        raise RingsuiteError(
            f"the structure has a rigid-body or unstable mode (ω² = {w2[0]:.3e} rad²/s²); "
            "base excitation needs the clamped model")


def run_base_excitation(M, K, r, outputs, excitation, duration: float = 10.0,
                        rate: float = 8000.0, cutoff_hz: float = 2000.0, *, loads=None,
                        initial: str = "relative_rest", drift_tol: float = 1e-9,
                        truncation_window: float | None = None,
                        static_correction: bool = False,
                        basis=None, damping: ModalDamping | str | None = None,
                        progress: ProgressHook | None = None) -> SweepResult:
    """Response of a clamped structure to prescribed clamp motion, sampled at ``rate``.

    Parameters
    ----------
    M, K : (n, n) arrays or sparse matrices
        Mass and stiffness of the clamped structure's free DOFs (SI).
    r : ndarray (n,) or dict[str, ndarray]
        Influence vector(s): free-DOF rigid-body displacement per unit clamp translation
        (see :func:`ringsuite.dynamics.influence.influence_vector`). A dict gives several
        directions, e.g. ``{"axial": r_ax, "radial": r_rad}``, each with its own excitation.
    outputs : dict[str, ndarray]
        Output name → selection vector (n,) or matrix (k, n), e.g. ``{"axial": e_w_tip}``.
    excitation : object or dict[str, object]
        Clamp motion with vectorised ``displacement(t)``, ``velocity(t)``,
        ``acceleration(t)`` (see :mod:`ringsuite.dynamics.excitation`); a dict keyed like ``r``,
        or one object used for every direction.
    duration, rate : float
        Length (s) and sample rate (Hz); samples at ``n / rate``, n = 0..N−1 with
        ``N = round(duration · rate)``.
    cutoff_hz : float
        Modes above this frequency are dropped (``inf`` keeps all).
    loads : dict[str, ndarray], optional
        Effective load vectors per direction replacing ``M r_d`` (consistent-mass models:
        ``M_ff r + M_fc e`` from :func:`~ringsuite.dynamics.influence.influence_vector`).
    initial : {"relative_rest", "absolute_rest"}
        ``relative_rest``: q = q̇ = 0 at t = 0 (the structure moves with the clamp);
        ``absolute_rest``: q = 0, q̇ = −Σ r_d ż_d(0) (the structure is at rest).
    drift_tol : float
        Per-mode accumulated phase/amplitude drift allowed when choosing sub-steps.
    truncation_window : float, optional
        If given (s), measure the truncation error over ``[0, window]`` against the full
        model solved through all of its modes.
    static_correction : bool
        Add the dropped modes' quasi-static response (mode-acceleration method):
        ``q += −(K⁻¹ − Φ Ω⁻² Φᵀ) Σ_d p_d a_d(t)`` and its rate with the jerk ``ȧ_d``
        (the excitation needs a ``jerk(t)`` method). Exact for modes far above the forcing.
    basis : Eigenpairs or ModalResult, optional
        Modes of (K, M) already solved (:func:`ringsuite.modal.solve.solve_eigenproblem`
        or a clamped model's :class:`~ringsuite.modal.result.ModalResult`): used instead
        of an eigen solve. They must be complete up to ``cutoff_hz`` (``basis.cutoff_hz``
        ≥ ``cutoff_hz``); the modes above the cut-off are dropped.
    damping : ModalDamping or str, optional
        Modal damping of the kept modes (a ratio for all, one per mode, or Rayleigh α, β;
        text forms as :meth:`~ringsuite.dynamics.damping.ModalDamping.parse`). Default:
        undamped, as the paper. The exact damped propagator keeps RKN12's order
        (``docs/damping.md``).
    progress : callable(str, float), optional
        Told each phase and the share of it done (:data:`ProgressHook`).

    Returns
    -------
    SweepResult
    """
    Mc = as_square_matrix(M, "M")
    Kc = as_square_matrix(K, "K")
    if Mc.shape != Kc.shape:
        raise RingsuiteError(f"M and K differ in shape: {Mc.shape} vs {Kc.shape}")
    problem = reduced_problem(Mc, r, outputs, excitation, rate, loads=loads, initial=initial,
                              drift_tol=drift_tol, damping=damping)
    if not (duration > 0 and np.isfinite(duration)):
        raise RingsuiteError(f"duration must be positive, got {duration}")
    if not cutoff_hz > 0:
        raise RingsuiteError(f"cutoff_hz must be positive, got {cutoff_hz}")
    if truncation_window is not None and not truncation_window > 0:
        raise RingsuiteError(f"truncation_window must be positive, got {truncation_window}")
    if truncation_window is not None and truncation_window > duration:
        raise RingsuiteError(f"truncation_window {truncation_window:g} s is longer than the "
                             f"record ({duration:g} s)")
    n_samples = round(duration * rate)
    if n_samples < 1:
        raise RingsuiteError("duration * rate gives no samples")
    return solve_reduced(problem, Mc, Kc, n_samples, cutoff_hz, basis=basis,
                         static_correction=static_correction,
                         truncation_window=truncation_window, progress=progress)


def reduced_problem(M, r, outputs, excitation, rate: float, *, loads=None,
                    initial: str = "relative_rest", drift_tol: float = 1e-9,
                    damping: ModalDamping | str | None = None) -> ReducedProblem:
    """The :class:`ReducedProblem` of a clamped structure (arguments as
    :func:`run_base_excitation`; ``M`` a square matrix), checked."""
    n = M.shape[0]
    names, rvec, exc = _normalise_directions(r, excitation, n)
    sel = _normalise_outputs(outputs, n)
    if not (rate > 0 and np.isfinite(rate)):
        raise RingsuiteError(f"rate must be positive, got {rate}")
    if initial not in ("relative_rest", "absolute_rest"):
        raise RingsuiteError(f"initial must be 'relative_rest' or 'absolute_rest', got {initial!r}")
    load = {}
    for d in names:
        if loads is not None and d in loads:
            load[d] = np.asarray(loads[d], dtype=float).ravel()
            if load[d].shape != (n,):
                raise RingsuiteError(f"load vector {d!r} must have {n} entries")
        else:
            load[d] = np.asarray(M @ rvec[d]).ravel()
    return ReducedProblem(directions=tuple(names), influence=rvec, loads=load,
                          excitations=exc, rows={name: S.reshape(-1, n)
                                                 for name, S in sel.items()},
                          period=1.0 / rate, initial=initial, drift_tol=drift_tol,
                          damping=ModalDamping.coerce(damping),
                          vector_outputs=tuple(k for k, S in sel.items() if S.ndim == 1))


def solve_reduced(problem: ReducedProblem, M, K, n_samples: int, cutoff_hz: float, *,
                  basis=None, static_correction: bool = False,
                  truncation_window: float | None = None,
                  progress: ProgressHook | None = None) -> SweepResult:
    """Solve ``problem`` on the modes of (K, M) below ``cutoff_hz`` (``basis`` when given),
    ``n_samples`` samples; options as :func:`run_base_excitation`."""
    t_eig = time.perf_counter()
    if basis is None:
        eigen = progress_phase(progress, f"eigen solve ({M.shape[0]} DOF)")
        eigen(0.0)
        eig = solve_eigenproblem(K, M, cutoff_hz=cutoff_hz)
        eigen(1.0)
        freqs, Phi = eig.frequencies_hz, eig.shapes.T
    else:
        freqs, Phi = _modal_basis(basis, M.shape[0], cutoff_hz)
    _check_clamped(freqs)
    omega = 2 * np.pi * freqs
    eigen_time = time.perf_counter() - t_eig
    t_solve = time.perf_counter()

    t = np.arange(n_samples) * problem.period
    disp, vel, stats = _modal_response(
        problem, omega, Phi, n_samples,
        progress_phase(progress, f"integrating {freqs.size} modes, {n_samples} samples"))
    if static_correction:
        _add_static_correction(problem, K, omega, Phi, t, disp, vel)
    out, zs = _outputs(problem, t, disp, vel)
    wall = time.perf_counter() - t_solve

    trunc = TruncationInfo(float(cutoff_hz), int(freqs.size), M.shape[0],
                           static_correction=bool(static_correction))
    if truncation_window is not None:
        trunc = _measure_truncation(problem, M, K, truncation_window, disp, trunc, progress)
    zeta = problem.damping.ratios_for(freqs)
    return SweepResult(
        t=t,
        displacement={k_: v[0] for k_, v in out.items()},
        velocity={k_: v[1] for k_, v in out.items()},
        displacement_relative={k_: v[2] for k_, v in out.items()},
        velocity_relative={k_: v[3] for k_, v in out.items()},
        excitation=zs,
        excitations=dict(problem.excitations),
        modal_frequencies_hz=freqs.copy(),
        substeps=stats["substeps"],
        nfev=stats["nfev"],
        nfev_model=0,
        nsteps=stats["nsteps"],
        wall_time_s=wall,
        eigen_time_s=eigen_time,
        truncation=trunc,
        damping=problem.damping,
        damping_ratios=zeta,
    )


def _outputs(problem: ReducedProblem, t: np.ndarray, disp: np.ndarray, vel: np.ndarray
             ) -> tuple[dict, dict]:
    """({output: (absolute disp, absolute vel, relative disp, relative vel)}, clamp z_d(t))
    from the stacked relative response at the outputs."""
    names, exc = problem.directions, problem.excitations
    zs = {d: np.asarray(exc[d].displacement(t), dtype=float) for d in names}
    vs = {d: np.asarray(exc[d].velocity(t), dtype=float) for d in names}
    out = {}
    i0 = 0
    for name, rows in problem.rows.items():
        k = rows.shape[0]
        rd, rv = disp[i0:i0 + k], vel[i0:i0 + k]
        ad, av = rd.copy(), rv.copy()
        for d in names:
            rs = rows @ problem.influence[d]
            ad += np.outer(rs, zs[d])
            av += np.outer(rs, vs[d])
        shape = (t.size,) if name in problem.vector_outputs else (k, t.size)
        out[name] = tuple(x.reshape(shape) for x in (ad, av, rd, rv))
        i0 += k
    return out, zs


def _modal_response(problem: ReducedProblem, omega: np.ndarray, Phi: np.ndarray,
                    n_samples: int, progress: Callable[[float], None] | None = None
                    ) -> tuple[np.ndarray, np.ndarray, dict]:
    """Relative response at the outputs through the modes (ω, Φ): (disp, vel, stats).

    Projects the loads on the modes (P = Φᵀ p_d), sets the initial modal velocity and
    runs :func:`~ringsuite.dynamics.modal_propagation.propagate_modes` (which tells
    ``progress`` the share done).
    """
    names, exc = problem.directions, problem.excitations
    P = np.stack([Phi.T @ problem.loads[d] for d in names], axis=1)
    qd0 = None
    if problem.initial == "absolute_rest":
        # q̇(0) = -Σ r_d ż_d(0) -> modal: Φᵀ M q̇(0) = -Σ P_d ż_d(0)
        qd0 = -sum(P[:, i] * float(exc[d].velocity(0.0)) for i, d in enumerate(names))
    accs = [exc[d].acceleration for d in names]
    zeta = problem.damping.ratios_for(omega / (2 * np.pi))
    return propagate_modes(omega, P, accs, problem.period, n_samples,
                           problem.output_rows @ Phi, qd0=qd0, drift_tol=problem.drift_tol,
                           zeta=zeta, progress=progress)


def _add_static_correction(problem: ReducedProblem, Kc, omega: np.ndarray, Phi: np.ndarray,
                           t: np.ndarray, disp: np.ndarray, vel: np.ndarray) -> None:
    """Add −C (K⁻¹ − Φ Ω⁻² Φᵀ) p_d a_d(t) (and the jerk term) in place."""
    C_all = problem.output_rows
    for d in problem.directions:
        ex = problem.excitations[d]
        if not callable(getattr(ex, "jerk", None)):
            raise RingsuiteError(f"static_correction needs a jerk(t) method on excitation {d!r}")
        p = problem.loads[d]
        if scipy.sparse.issparse(Kc):
            kp = scipy.sparse.linalg.spsolve(Kc.tocsc(), p)
        else:
            kp = np.linalg.solve(Kc, p)
        resid = kp - Phi @ ((Phi.T @ p) / omega**2)
        row = C_all @ resid
        disp -= np.outer(row, ex.acceleration(t))
        vel -= np.outer(row, ex.jerk(t))


def _measure_truncation(problem: ReducedProblem, Mc, Kc, window: float,
                        disp_reduced: np.ndarray, info: TruncationInfo,
                        progress: ProgressHook | None = None) -> TruncationInfo:
    """Truncation error of ``disp_reduced`` over ``window`` against every mode of (K, M)."""
    n_w = min(disp_reduced.shape[1], max(2, round(window / problem.period)))
    eigen = progress_phase(progress, f"truncation check: eigen solve of the full model "
                                     f"({Mc.shape[0]} DOF)")
    eigen(0.0)
    full = solve_eigenproblem(Kc, Mc, cutoff_hz=np.inf)
    eigen(1.0)
    d_full, _, _ = _modal_response(
        problem, full.omega, full.shapes.T, n_w,
        progress_phase(progress, f"truncation check: integrating all {full.omega.size} "
                                 f"modes, {n_w} samples"))
    errs = {}
    i0 = 0
    for name, rows in problem.rows.items():
        k = rows.shape[0]
        ref = d_full[i0:i0 + k]
        diff = disp_reduced[i0:i0 + k, :n_w] - ref
        scale = np.abs(ref).max()
        errs[name] = float(np.abs(diff).max() / scale) if scale > 0 else float(np.abs(diff).max())
        i0 += k
    return TruncationInfo(info.cutoff_hz, info.n_modes_kept, info.n_dof,
                          float(n_w * problem.period), errs, info.static_correction)
