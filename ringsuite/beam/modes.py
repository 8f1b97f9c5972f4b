"""Natural modes of a beam model: the one eigensolver and the beam's post-processing.

:func:`solve_modes` solves the reduced K, M of a :class:`~ringsuite.beam.model.BeamModel`
with :func:`ringsuite.modal.solve.solve_eigenproblem` (rigid-body modes: the model's
:attr:`~ringsuite.beam.model.BeamModel.expected_rigid_modes`; shift scale: the first
Euler–Bernoulli bending mode of the developed ring, :func:`shift_scale`) and returns a
:class:`ringsuite.modal.result.ModalResult`:

* ``fractions``: kinetic shares of the centroid line (the same as the solid's). The
  beam's fields u, w are those of the shear-centre line; the centroid moves by
  u_C = u − z_α φ, w_C = w + y_α φ (docs/beam_models.md, "Inertia"), and the twist's
  rotary inertia is the formulation's centroidal polar moment. The line is sampled at
  Gauss–Legendre points of every element (:data:`LINE_GAUSS` per element), exact for
  the squared Hermite fields.
* ``kinds``: by strain energy (see :attr:`ModalResult.kind_rule`).
* ``extras`` (:class:`BeamExtras`): the strain-energy breakdown
  (:data:`STRAIN_ENERGY_KEYS`), the model-error estimate per mode
  (:mod:`ringsuite.beam.model_error`) and the model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ringsuite.beam.model import BeamModel
from ringsuite.beam.model_error import model_error
from ringsuite.beam.strain_operators import FIELDS, STIFFNESS_PARTS, beam_coefficients
from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.modal.fractions import CentroidLine, snap_shares
from ringsuite.modal.result import ModalResult
from ringsuite.modal.solve import first_bending_omega2, solve_eigenproblem

#: Strain-energy fraction keys of a beam mode (the Iyz cross term is split evenly
#: between the two bending planes; ``clamp`` is the energy of finite clamp springs).
STRAIN_ENERGY_KEYS: tuple[str, ...] = ("extension", "bending_in_plane", "bending_out_of_plane",
                                       "twist", "clamp")

#: Gauss–Legendre points per element of the centroid-line quadrature.
LINE_GAUSS = 6


@dataclass(frozen=True)
class BeamExtras:
    """What only the beam reports about its modes.

    Attributes
    ----------
    model : BeamModel
        The model solved.
    strain_energy : ndarray, shape (k, 5)
        Strain-energy fractions per mode, columns :data:`STRAIN_ENERGY_KEYS` [-]; rows
        sum to 1. The mode kinds are decided on these.
    model_error : ndarray, shape (k,)
        Relative model-error estimate per mode [-]: the size of the terms the beam
        leaves out (:mod:`ringsuite.beam.model_error`); NaN for the paper formulation.
    """

    model: BeamModel
    strain_energy: np.ndarray
    model_error: np.ndarray | None = None

    def strain_energy_fraction(self, key: str) -> np.ndarray:
        """One strain-energy column by name (see :data:`STRAIN_ENERGY_KEYS`)."""
        if key not in STRAIN_ENERGY_KEYS:
            raise RingsuiteError(f"unknown strain-energy fraction {key!r}; they are "
                                 f"{', '.join(STRAIN_ENERGY_KEYS)}")
        return self.strain_energy[:, STRAIN_ENERGY_KEYS.index(key)]

    def to_dict(self) -> dict:
        """Formulation, discretisation, grid size (elements or points, as built) and whether
        the model carries shear deformation and the warping field."""
        m = self.model
        return {"formulation": m.formulation, "discretisation": m.disc.name, "n": m.size,
                "shear": m.shear, "warping": m.warping}

    def mode_dict(self, i: int) -> dict:
        """The strain-energy fractions of mode ``i``, with their in-/out-of-plane sums."""
        se = {k: float(v) for k, v in zip(STRAIN_ENERGY_KEYS, self.strain_energy[i], strict=True)}
        se["in_plane"] = se["extension"] + se["bending_in_plane"]
        se["out_of_plane"] = se["bending_out_of_plane"] + se["twist"]
        err = None if self.model_error is None else float(self.model_error[i])
        return {"strain_energy": se,
                "model_error": None if err is None or not np.isfinite(err) else err}


def shift_scale(model: BeamModel) -> float:
    """The eigensolver's shift scale [rad²/s²]: the developed ring's first bending ω².

    :func:`~ringsuite.modal.solve.first_bending_omega2` of the section area, its smaller
    second moment and the length L, clamped-free or (else) free-free.
    """
    ring = model.ring
    sec = ring.section
    supports = "clamped-free" if model.bc == "clamped-free" else "free-free"
    return first_bending_omega2(ring.material.E, ring.material.rho, sec.area,
                                min(sec.Iyy, sec.Izz), ring.length, supports)


@checked_call
def solve_modes(model: BeamModel, n_modes: int | None = None, *,
                cutoff_hz: float | None = None, rigid_modes: int | None = None) -> ModalResult:
    """Lowest elastic modes of ``model``: ``n_modes`` of them (default 8, as the solid's), or all
    to ``cutoff_hz``.

    ``rigid_modes``: the rigid-body modes the model has, when not the boundary condition's
    (:attr:`BeamModel.expected_rigid_modes`): a ring in its bore keeps four of six.

    Raises
    ------
    RingsuiteError
        If both or bad counts are given, or the rigid-body modes are not clearly separated
        from the elastic ones (a sign of a broken model or a grid too coarse).
    """
    eig, strain, kinds = _solve_and_classify(model, n_modes, cutoff_hz, rigid_modes)
    shapes = eig.shapes
    line = beam_centroid_line(model, shapes)
    return ModalResult(model="beam", bc=model.bc, frequencies_hz=eig.frequencies_hz,
                       shapes=shapes, kinds=kinds, kind_rule="strain energy",
                       fractions=line.fractions(), centroid_line=line,
                       rigid_frequencies_hz=eig.rigid_frequencies_hz, n_dof=model.ndof,
                       cutoff_hz=eig.cutoff_hz,
                       extras=BeamExtras(model=model, strain_energy=strain,
                                         model_error=model_error(model, eig.frequencies_hz,
                                                                 kinds)))


def frequencies_and_kinds(model: BeamModel, n_modes: int) -> tuple[np.ndarray, tuple[str, ...]]:
    """The frequencies [Hz] and kinds of :func:`solve_modes` (the same solve, the same
    numbers), without the centroid line and the model-error estimate: for a fit that solves
    one model thousands of times and reads only these (the clamp identification)."""
    eig, _, kinds = _solve_and_classify(model, n_modes, None, None)
    return eig.frequencies_hz, kinds


def _solve_and_classify(model: BeamModel, n_modes: int | None, cutoff_hz: float | None,
                        rigid_modes: int | None):
    """The eigen solve of :func:`solve_modes`, its strain-energy fractions and mode kinds."""
    if n_modes is not None and cutoff_hz is not None:
        raise RingsuiteError("give either n_modes or cutoff_hz, not both")
    if n_modes is None and cutoff_hz is None:
        n_modes = 8
    if n_modes is not None and not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
        raise RingsuiteError(f"number of modes must be >= 1, got {n_modes}")
    eig = solve_eigenproblem(model.K, model.M, n_modes=n_modes, cutoff_hz=cutoff_hz,
                             rigid_modes=(model.expected_rigid_modes if rigid_modes is None
                                          else rigid_modes),
                             shift_scale=shift_scale(model))
    strain = strain_energy_fractions(model, eig.shapes)
    kinds = tuple("in-plane" if fr[0] + fr[1] >= fr[2] + fr[3] else "out-of-plane"
                  for fr in strain)
    return eig, strain, kinds


def strain_energy_fractions(model: BeamModel, shapes: np.ndarray) -> np.ndarray:
    """Strain-energy fractions (k, 5) of shapes (k, ndof) in reduced DOFs.

    Columns follow :data:`STRAIN_ENERGY_KEYS`; rows sum to 1 (a share below
    :data:`ringsuite.modal.fractions.SHARE_ROUND_OFF` is 0).
    """
    X = np.asarray(shapes).T
    if X.shape[0] != model.ndof:
        raise RingsuiteError(f"shapes must have {model.ndof} reduced DOFs per row, "
                             f"got {X.shape[0]}")
    Q = model.T @ X
    parts = {name: np.einsum("ik,ik->k", Q, model.disc.K_parts[name] @ Q)
             for name in STIFFNESS_PARTS}
    total = np.einsum("ik,ik->k", X, model.K @ X)
    clamp = total - sum(parts.values())
    cross = parts["bending_coupling"]
    cols = [parts["extension"], parts["bending_in_plane"] + 0.5 * cross,
            parts["bending_out_of_plane"] + 0.5 * cross, parts["twist"], clamp]
    return snap_shares(np.stack(cols, axis=1) / total[:, None])


def sample_fields(model: BeamModel, shapes: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Shapes (k, ndof) sampled along the ring: (k, 4, len(s)), u, v, w and φ per mode.

    The fields of the shear-centre line at arc length ``s`` [m] (u, v, w [kg^-1/2],
    φ [rad m^-1 kg^-1/2] for mass-normalised shapes).
    """
    X = np.asarray(shapes).T
    return np.stack([model.field_operator(s, f) @ X for f in FIELDS],
                    axis=0).transpose(2, 0, 1)


def sample_shapes(result: ModalResult, s: np.ndarray) -> np.ndarray:
    """The modes of a beam :class:`ModalResult` at arc length ``s``: (k, 4, len(s)).

    u, v, w and φ of the shear-centre line (see :func:`sample_fields`).
    """
    if not isinstance(getattr(result, "extras", None), BeamExtras):
        raise RingsuiteError("sample_shapes needs the modes of a beam model")
    return sample_fields(result.extras.model, result.shapes, s)


def line_stations(model: BeamModel) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre stations along every element and their weights [m]."""
    nodes = model.nodes
    edges = np.append(nodes, model.ring.length) if model.disc.periodic else nodes
    x, w = np.polynomial.legendre.leggauss(LINE_GAUSS)
    a, h = edges[:-1, None], np.diff(edges)[:, None]
    return (a + 0.5 * h * (x + 1.0)).ravel(), (0.5 * h * w).ravel()


def beam_centroid_line(model: BeamModel, shapes: np.ndarray, s: np.ndarray | None = None,
                       weights: np.ndarray | None = None) -> CentroidLine:
    """The beam modes (k, ndof) reduced to the centroid line.

    Parameters
    ----------
    model : BeamModel
    shapes : ndarray, shape (k, ndof)
        Mode shapes in reduced DOFs.
    s, weights : ndarray, optional
        Stations [m] and their arc quadrature weights [m]; default
        :func:`line_stations` (Gauss–Legendre in every element).

    Returns
    -------
    CentroidLine
        u_C = u − z_α φ, v, w_C = w + y_α φ and φ at ``s``; the section area and the
        formulation's centroidal polar moment (the twist's rotary inertia).
    """
    if s is None:
        s, weights = line_stations(model)
    elif weights is None:
        raise RingsuiteError("give the quadrature weights of the stations s")
    q = sample_fields(model, shapes, np.asarray(s, dtype=float))
    ring = model.ring
    sec = ring.section
    coef = beam_coefficients(ring, model.formulation)
    offset = sec.y_alpha**2 + sec.z_alpha**2
    polar = coef.m[3, 3] / ring.material.rho - sec.area * offset
    return CentroidLine(s=np.asarray(s, dtype=float), u=q[:, 0] - sec.z_alpha * q[:, 3],
                        v=q[:, 1], w=q[:, 2] + sec.y_alpha * q[:, 3], phi=q[:, 3],
                        weights=np.asarray(weights, dtype=float), area=float(sec.area),
                        polar_moment=float(polar))
