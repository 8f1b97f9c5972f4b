"""The front door: the notebook path through ringsuite, one import away.

    >>> import ringsuite as rs
    >>> ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm",
    ...                             radius_is="outer")
    >>> modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=2000.0)
    >>> rs.sweep(modes).frequencies("mode")          # doctest: +SKIP

Everything here is a re-export of the room that owns it, or a wrapper of a few lines
that calls it (the beam's modes are :func:`~ringsuite.beam.model.build_model` then
:func:`~ringsuite.beam.modes.solve_modes`). ``import ringsuite`` stays cheap: the names
below load on first use (``ringsuite.__getattr__``).

* sections: :func:`load_section` (a drawing or a shipped name), :func:`section_properties`,
  :func:`library_names`, :class:`Section`, :class:`SectionProperties`;
* the ring: :class:`Ring` (``Ring.from_section``, lengths as SI numbers or ``"44.5mm"``,
  material by name), :class:`BeamSection`, :class:`Material`, :func:`material`;
* modes, beam and solid in one shape of call and result: :func:`beam_modes`,
  :func:`solid_modes` (both ``(ring, bc, n_modes=8, ...)`` to a
  :class:`~ringsuite.modal.result.ModalResult`), :func:`compare_beam_solid`; the solid
  refined to a tolerance with an error estimate per frequency, :func:`converged_modes`
  (``ringsuite fea --tol``) to a :class:`ConvergedModes`;
* the sweep: :func:`sweep` (from a clamped-free beam ``ModalResult`` alone: the one
  pipeline, its response frequencies classified), :func:`paper_sweep`;
* records: :func:`read_record`, :func:`analyse_record` (wavelet, H1, f and ζ);
* studies: :func:`run_study`, :func:`open_study`, :func:`write_report` (``ringsuite
  report``); the material library's names, :func:`material_names` (``ringsuite materials``);
* the real ring's free shape: :func:`design_free_shape` (a section, a bore, a closed gap
  and a :func:`pressure_pattern` to a :class:`FreeShapeDesign`), :func:`read_free_shape`
  (a measured contour file to a :class:`ContourFit`), :class:`FreeShape`,
  :class:`PressurePattern`; a ring on it is ``Ring.from_section(section, None, None,
  free_shape=design.free_shape)``;
* the ring in its bore: :class:`Bore` (diameter, distortion, liner, gas; lengths and
  pressures as numbers in SI or ``"89mm"``, ``"5bar"``), :func:`read_bore_profile` (a
  measured bore), :func:`install` (an :class:`InstalledRing`: line load, light gaps, Ft,
  stress, twist), :func:`in_bore_modes` (a ``ModalResult``), :func:`compare_in_bore` (the
  installed beam beside the installed 3D solid), :func:`conformability` (a
  :class:`ConformabilityLimits`), :class:`Installation` (the reusable setup of one ring in
  one bore).

Every wrapper checks its arguments as the command line checks its options (and each call
of a front-door function against its signature, :func:`~ringsuite.errors.checked_call`,
the rooms' re-exported ones too): a wrong type,
a unit of another dimension, NaN, a count of 0 or one no grid resolves, an unknown keyword
is a :class:`RingsuiteError` naming the argument and the value; the steps a user sizes
(beam nodes and modes, sweep samples) are estimated and checked against a memory budget
(``memory=``, default a share of the available memory: :mod:`ringsuite.resources`) before
they are spent.
"""

from __future__ import annotations

import numpy as np

from ringsuite.analysis.beam_vs_solid import compare_beam_solid
from ringsuite.analysis.record_analysis import RecordAnalysis, analyse_record
from ringsuite.analysis.records import read_record
from ringsuite.analysis.sweep_pipeline import AnalysedSweep
from ringsuite.beam.model import (
    DEFAULT_DISCRETISATION,
    DEFAULT_SIZE_WARPING_CLAMP,
    build_model,
)
from ringsuite.beam.modes import solve_modes
from ringsuite.bore.bore import Bore
from ringsuite.bore.conformability import ConformabilityLimits, conformability_limits
from ringsuite.bore.face import DEFAULT_LINER_LOAD
from ringsuite.bore.install import Installation
from ringsuite.bore.profile import BoreProfile
from ringsuite.bore.result import InstalledRing
from ringsuite.dynamics.excitation import LinearSweep, paper_sweep
from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.free_shape.contour import ContourFit
from ringsuite.free_shape.design import FreeShapeDesign
from ringsuite.free_shape.pattern import PressurePattern
from ringsuite.free_shape.shape import FreeShape
from ringsuite.materials import Material, material_from, material_names
from ringsuite.modal.result import ModalResult
from ringsuite.report.writer import write_report
from ringsuite.resources import estimates
from ringsuite.resources.memory import MemoryBudget, budget_or_default
from ringsuite.ring import BeamSection, Ring
from ringsuite.section import (
    Section,
    SectionProperties,
    library_names,
    library_section,
    load_section,
    section_properties,
)
from ringsuite.solid.modes import solid_modes
from ringsuite.solid.refine import ConvergedModes, converged_modes
from ringsuite.study.runner import run_study
from ringsuite.study.store import open_study
from ringsuite.units import as_si

#: Elastic modes asked for when no number and no cut-off is given, beam and solid alike.
DEFAULT_MODES = 8


@checked_call
def beam_modes(ring: Ring, bc: str = "free-free", n_modes: int | None = None, *,
               cutoff_hz: float | str | None = None, memory: MemoryBudget | None = None,
               **model_options) -> ModalResult:
    """Lowest elastic modes of the beam model of ``ring`` (the call shape of :func:`solid_modes`).

    Parameters
    ----------
    ring : Ring
        The ring (:meth:`Ring.from_section`).
    bc : {'free-free', 'clamped-free', 'closed'}
        Boundary condition.
    n_modes : int, optional
        Elastic modes wanted (default :data:`DEFAULT_MODES`, as the solid); or give
        ``cutoff_hz`` [Hz] (or ``"2kHz"``) for every mode below it (what a sweep needs).
        Above 8, refused when the grid does not resolve that many to 0.1 % (as
        ``ringsuite modes --modes``).
    memory : MemoryBudget, optional
        The budget the model and its solve are estimated against before they are built
        (default a share of the available memory, :mod:`ringsuite.resources.memory`).
    **model_options
        Keywords of :func:`~ringsuite.beam.model.build_model` (``formulation``,
        ``discretisation``, ``n``, ``shear``, ``clamp_springs``, ``clamp_arc``, ...); any
        other is refused by name.

    Returns
    -------
    ModalResult
        ``model = "beam"``; ``extras.model`` is the :class:`~ringsuite.beam.model.BeamModel`.
    """
    _checked_ring(ring)
    _keywords("beam_modes", model_options, build_model, skip=("ring", "bc"))
    if n_modes is None and cutoff_hz is None:
        n_modes = DEFAULT_MODES
    if n_modes is not None:
        n_modes = _count("n_modes", n_modes)
    if cutoff_hz is not None:
        cutoff_hz = _positive("cutoff_hz", cutoff_hz, "frequency")
    grid = model_options.get("n")
    nodes = _count("n", grid) if grid is not None else max(DEFAULT_SIZE_WARPING_CLAMP.values())
    # as ringsuite modes counts: above 8 modes the grid twice as fine that checks them; the
    # modes' Lanczos basis on a given n (the default grids' few DOF bound it, and more modes
    # than they resolve are refused below, before the solve)
    budget_or_default(memory).check(
        f"the beam model of {nodes} nodes and its {n_modes or 'cut-off'} modes",
        estimates.beam_bytes(nodes * (2 if (n_modes or 0) > 8 else 1),
                             (n_modes or 0) if grid is not None else 0),
        "a smaller n or fewer n_modes")
    model = build_model(ring, bc, **model_options)
    if n_modes is not None and n_modes > 8:
        _refuse_unresolved(ring, bc, n_modes, model_options)
    return solve_modes(model, n_modes, cutoff_hz=cutoff_hz)


def _refuse_unresolved(ring: Ring, bc: str, n_modes: int, model_options: dict) -> None:
    """Refuse more modes than the grid resolves to 0.1 % against a grid twice as fine
    (:func:`~ringsuite.beam.convergence.converged_mode_count`, as ``modes --modes``)."""
    from ringsuite.beam.convergence import converged_mode_count

    options = dict(model_options)
    grid = options.pop("n", None)
    ok = converged_mode_count(ring, bc, options.pop("formulation", "curved"),
                              options.pop("discretisation", DEFAULT_DISCRETISATION), grid,
                              n_modes, **options)
    if ok < n_modes:
        raise RingsuiteError(f"n_modes={n_modes}: the beam grid (n={grid or 'default'}) "
                             f"resolves only the lowest {ok} elastic modes to 0.1 % (against "
                             f"a grid twice as fine); ask for {ok} or fewer, or a finer n")


@checked_call
def material(name: str | None = None, *, E: float | str | None = None,
             G: float | str | None = None, rho: float | str | None = None,
             nu: float | str | None = None) -> Material:
    """A material from the library (default the paper's steel, ``ringsuite materials``)
    with overrides, numbers in SI or strings with units (``E="180GPa"``,
    ``rho="7.2g/cm3"``): :func:`~ringsuite.materials.material_from`."""
    given = {k: v for k, v in (("E", E), ("G", G), ("rho", rho), ("nu", nu)) if v is not None}
    dims = {"E": "pressure", "G": "pressure", "rho": "density", "nu": "dimensionless"}
    return material_from(name, **{k: as_si(v, dims[k], k) for k, v in given.items()})


@checked_call
def sweep(modes: ModalResult, excite: str = "both", *, duration: float | str = 10.0,
          rate: float | str = 8000.0, memory: MemoryBudget | None = None,
          **options) -> AnalysedSweep:
    """The clamp of a clamped-free ring swept and analysed: the one sweep pipeline,
    :func:`~ringsuite.analysis.sweep_pipeline.run_sweep_pipeline` (its keywords:
    ``band``, ``excitation``, ``damping``, ``truncation_window``, ``static_correction``,
    ``progress``), after its samples are estimated against ``memory`` (as ``ringsuite
    sweep`` does).

    Parameters
    ----------
    modes : ModalResult
        Clamped-free beam modes with a cut-off (``beam_modes(ring, "clamped-free",
        cutoff_hz=2000)``).
    excite : {'axial', 'radial', 'both'}
        Directions the clamp moves in.
    duration, rate : float or str
        Record length [s] (``"10s"``) and sample rate [Hz] (``"8kHz"``).
    memory : MemoryBudget, optional
        The budget (default a share of the available memory).
    """
    from ringsuite.analysis.sweep_pipeline import run_sweep_pipeline

    if not isinstance(modes, ModalResult):
        raise RingsuiteError(f"sweep: modes must be a ModalResult (rs.beam_modes(ring, "
                             f"'clamped-free', cutoff_hz=...)), got {type(modes).__name__}")
    _keywords("sweep", options, run_sweep_pipeline, skip=("modes", "excite", "duration",
                                                         "rate"))
    duration = _positive("duration", duration, "time")
    rate = _positive("rate", rate, "frequency")
    cutoff = modes.cutoff_hz or float(np.max(modes.frequencies_hz, initial=0.0))
    need, what = estimates.sweep_bytes(duration, rate, cutoff), ""
    window = options.get("truncation_window")
    if window is not None:
        window = options["truncation_window"] = _positive("truncation_window", window, "time")
    model = getattr(modes.extras, "model", None)
    if window is not None and model is not None:       # the full model over the window
        from ringsuite.study.kinds.sweep import truncation_size

        floats, n_dof = truncation_size(model, duration, rate, window)
        need += estimates.truncation_bytes(floats, n_dof)
        what = f" with a truncation check of {window:g} s over all {n_dof} modes"
    budget_or_default(memory).check(
        f"a sweep of {duration:g} s at {rate:g} Hz ({duration * rate:.3g} samples){what}",
        need, "a shorter duration, a lower rate or a shorter truncation_window")
    return run_sweep_pipeline(modes, excite, duration=duration, rate=rate, **options)


@checked_call
def pressure_pattern(pattern: PressurePattern | str | dict) -> PressurePattern:
    """A :class:`PressurePattern` from how a user writes one: itself, ``"uniform"``,
    ``"fourier:c2=-0.336,c4=0.05"`` or a table file's path (as ``ringsuite free-shape
    --pattern``), or ``{2: -0.336, 4: 0.05}`` (q/q̄ = 1 + Σ cₙ cos nθ, θ from the gap)."""
    from ringsuite.free_shape.pattern import fourier_pattern, parse_pattern

    if isinstance(pattern, PressurePattern):
        return pattern
    if isinstance(pattern, dict):
        return fourier_pattern(pattern)
    if isinstance(pattern, str):
        return parse_pattern(pattern)
    raise RingsuiteError(f"pattern must be 'uniform', 'fourier:c2=...', a table file, a dict "
                         f"{{n: c_n}} or a PressurePattern, got {type(pattern).__name__}")


@checked_call
def design_free_shape(section: Section | str, bore: float | str, closed_gap: float | str,
                      pattern: PressurePattern | str | dict = "uniform", *,
                      material: Material | str | None = None, ft: float | str | None = None,
                      p0: float | str | None = None,
                      free_gap: float | str | None = None) -> FreeShapeDesign:
    """The free shape a ring of ``section`` needs to press on a round bore with ``pattern``
    (``ringsuite free-shape``; docs/free_shape.md).

    Parameters
    ----------
    section : Section or str
        The section polygon, or a drawing / shipped name (:func:`load_section`).
    bore, closed_gap : float or str
        Bore diameter D and the gap closed in it (running face) [m] (``"89mm"``).
    pattern : PressurePattern, str or dict
        :func:`pressure_pattern`'s spellings (default uniform).
    material : Material or str, optional
        Its E is read (default the paper's material).
    ft, p0, free_gap : float or str, optional
        The load level, exactly one (none for a table, which carries its own): the
        tangential force [N] (``"20N"``), the nominal contact pressure [Pa] or the free
        gap on the running face [m].
    """
    from ringsuite.free_shape.design import DesignSection
    from ringsuite.free_shape.design import design_free_shape as design

    section = _section(section)
    E = _material(material).E
    levels = {k: None if v is None else _positive(k, v, dim) for k, v, dim in (
        ("ft", ft, "force"), ("p0", p0, "pressure"), ("free_gap", free_gap, "length"))}
    return design(_positive("bore", bore, "length"),
                  _nonnegative("closed_gap", closed_gap, "length"),
                  pressure_pattern(pattern), DesignSection.from_section(section), E, **levels)


@checked_call
def read_free_shape(path, section: Section | str, *, units: str | None = None) -> ContourFit:
    """A measured free running face (a contour file, ``# format: polar`` or
    ``cartesian``; ``units`` overrides its ``# units:``) smoothed onto the centroid line of
    ``section``: ``fit.free_shape`` is the ring's (``ringsuite free-shape --contour``)."""
    from pathlib import Path

    from ringsuite.free_shape.contour import contour_free_shape, read_contour
    from ringsuite.free_shape.design import DesignSection

    section = _section(section)
    if not Path(_path("path", path)).is_file():
        raise RingsuiteError(f"contour {path}: no such file")
    points = read_contour(path, units=units)
    return contour_free_shape(points, DesignSection.from_section(section).outer,
                              name=Path(path).name)


@checked_call
def read_bore_profile(path, diameter: float | str, *, units: str | None = None) -> BoreProfile:
    """A measured bore file (radius or deviation against angle, docs/bore.md) about the
    nominal ``diameter`` [m] (``"89mm"``), fitted to its orders 0..12: give its
    ``distortion`` to :class:`Bore` (``ringsuite bore --bore-profile``)."""
    from ringsuite.bore.profile import read_bore_profile as read

    return read(_path("path", path), _positive("diameter", diameter, "length"), units=units)


@checked_call
def install(ring: Ring, bore: Bore | float | str, *, groove_stiffness: float | str = 0.0,
            liner: str = DEFAULT_LINER_LOAD, second_order: bool = True,
            shear: bool | None = None) -> InstalledRing:
    """The free ``ring`` (circle with a gap, a free shape, or closed) closed into ``bore``
    (a :class:`Bore`, or its diameter for a round rigid one): ``ringsuite bore``.

    ``groove_stiffness`` [N/m²]: the groove's axial support (0: the mean plane held);
    ``liner``: where the liner's load acts as the section twists (``"patch"``,
    ``"central"``, ``"point"``); ``second_order``: the twist with the installed
    pre-stress. For many bores of one diameter, :class:`Installation` keeps the setup.
    """
    bore, ring = _bore(bore), _checked_ring(ring)
    groove = _nonnegative("groove_stiffness", groove_stiffness, "pressure")
    second_order, liner = _flag("second_order", second_order), _choice("liner", liner)
    inst = Installation(ring, bore.diameter, shear=_shear(shear))
    return inst.solve(bore, groove_stiffness=groove, second_order=second_order, liner=liner)


@checked_call
def in_bore_modes(ring: Ring, bore: Bore | float | str, n_modes: int = DEFAULT_MODES, *,
                  groove_stiffness: float | str = 0.0, prestress: bool = True,
                  liner: str = DEFAULT_LINER_LOAD, shear: bool | None = None,
                  n: int | None = None, memory: MemoryBudget | None = None) -> ModalResult:
    """The lowest ``n_modes`` elastic modes of ``ring`` installed in ``bore``
    (``ringsuite modes --in-bore``): linearised about the installed state, the liner's
    stiffness over the contact arcs (the bore's ``contact_stiffness``, default the
    cast-iron liner estimate :func:`~ringsuite.bore.modes.liner_stiffness`), the pre-stress
    (``prestress``), the groove's axial support (``groove_stiffness`` [N/m²]); ``n`` the
    installed beam's elements (``--nodes``; default
    :data:`~ringsuite.bore.reference.DEFAULT_ELEMENTS`), estimated against ``memory`` first.

    Returns
    -------
    ModalResult
        ``bc = "in-bore"``; the rigid-body mode split off is the rotation about the bore's
        axis.
    """
    from ringsuite.bore.modes import holds_mean_plane
    from ringsuite.bore.modes import in_bore_modes as modes_in_bore
    from ringsuite.bore.reference import DEFAULT_ELEMENTS

    bore = _bore(bore)
    ring = _checked_ring(ring)
    n_modes = _count("n_modes", n_modes)
    groove = _nonnegative("groove_stiffness", groove_stiffness, "pressure")
    prestress, liner = _flag("prestress", prestress), _choice("liner", liner)
    elements = DEFAULT_ELEMENTS if n is None else _count("n", n)
    dense = holds_mean_plane(prestress, groove)
    budget_or_default(memory).check(
        f"the installed beam of {elements} elements and its {n_modes} in-bore modes",
        estimates.in_bore_bytes(elements, n_modes, dense), "a smaller n or fewer n_modes")
    bore = _liner_bore(bore)
    inst = Installation(ring, bore.diameter, shear=_shear(shear), elements=elements)
    state = inst.solve(bore, groove_stiffness=groove, second_order=prestress, liner=liner)
    out = modes_in_bore(inst, state, n_modes, groove_stiffness=groove, prestress=prestress,
                        liner=liner)
    if out.n_modes < n_modes:        # never fewer than asked, silently
        raise RingsuiteError(f"n_modes={n_modes}: the installed beam of {elements} "
                             f"elements gives {out.n_modes} elastic modes; ask for fewer or a "
                             "larger n")
    return out


@checked_call
def compare_in_bore(ring: Ring, bore: Bore | float | str, n_modes: int = 6, *,
                    mesh: str = "fine", contact: str = "face", liner: str | None = None,
                    groove_stiffness: float | str = 0.0, prestress: bool = True,
                    shear: bool | None = None, memory: MemoryBudget | None = None):
    """The installed beam's modes beside the installed 3D solid's, paired by MAC
    (``ringsuite compare --in-bore``): :func:`~ringsuite.analysis.beam_vs_solid.compare_in_bore`
    on the mesh preset ``mesh``, the liner on the solid's ``contact`` (``face``, ``line``,
    ``patch``, ``unilateral``), the beam's ``liner`` load (default the like-for-like one);
    the bore's ``contact_stiffness``, default the cast-iron liner estimate. Returns an
    :class:`~ringsuite.analysis.beam_vs_solid.InBoreComparison` (``.summary()``,
    ``.to_dict()``, ``.pairs``)."""
    from ringsuite.analysis.beam_vs_solid import beam_liner_load
    from ringsuite.analysis.beam_vs_solid import compare_in_bore as compare
    from ringsuite.bore.solid_liner import SOLID_CONTACTS
    from ringsuite.solid.mesh import MESH_PRESETS

    bore, ring, n_modes = _liner_bore(_bore(bore)), _checked_ring(ring), _count("n_modes",
                                                                                  n_modes)
    if mesh not in MESH_PRESETS:
        raise RingsuiteError(f"mesh must be one of {', '.join(MESH_PRESETS)}, got {mesh!r}")
    if contact not in SOLID_CONTACTS:
        raise RingsuiteError(f"contact must be one of {', '.join(SOLID_CONTACTS)}, got "
                             f"{contact!r}")
    return compare(ring, bore, n_modes, spec=MESH_PRESETS[mesh],
                   groove_stiffness=_nonnegative("groove_stiffness", groove_stiffness,
                                                 "pressure"),
                   prestress=_flag("prestress", prestress), contact=contact,
                   liner=beam_liner_load(contact, None if liner is None
                                         else _choice("liner", liner)),
                   shear=_shear(shear), memory=budget_or_default(memory))


@checked_call
def conformability(ring: Ring, bore: Bore | float | str, orders=range(2, 13), *,
                   shear: bool | None = None) -> ConformabilityLimits:
    """The largest distortion amplitude of each of ``orders`` (2..12) the ring follows in
    ``bore`` (rigid liner) without light away from its tips, with the order's crest at the
    gap and its trough there, beside Dunaevsky's closed ring (``ringsuite bore
    --conformability``; docs/bore.md)."""
    bore = _bore(bore)
    inst = Installation(_checked_ring(ring), bore.diameter, shear=_shear(shear))
    return conformability_limits(inst, bore, orders)


# ---------------------------------------------------------------- the arguments' checks
def _checked_ring(ring: object) -> Ring:
    if not isinstance(ring, Ring):
        raise RingsuiteError(f"ring must be a Ring (rs.Ring.from_section(section, radius, gap)"
                             f"), got {type(ring).__name__}")
    return ring


def _bore(bore: object) -> Bore:
    """A :class:`Bore`, or a round rigid one of a diameter (``"89mm"``)."""
    if isinstance(bore, Bore):
        return bore
    if isinstance(bore, (str, int, float, np.number)) and not isinstance(bore, bool):
        return Bore(bore)
    raise RingsuiteError(f"bore must be a Bore (rs.Bore('89mm', distortion='2:10:0')) or a "
                         f"diameter, got {type(bore).__name__}")


def _named(value: object, kind: type, load, what: str, example: str):
    """``value`` when a ``kind``, ``load(value)`` when a name (a string), else the error."""
    if isinstance(value, str):
        return load(value)
    if not isinstance(value, kind):
        raise RingsuiteError(f"{what} must be a {kind.__name__} ({example}) or a name, got "
                             f"{type(value).__name__}")
    return value


def _liner_bore(bore: Bore) -> Bore:
    """``bore`` with the cast-iron liner estimate where it has no contact stiffness (the
    in-bore modes' default, ``modes --in-bore``)."""
    from ringsuite.bore.modes import liner_stiffness

    if bore.contact_stiffness is not None:
        return bore
    return Bore(bore.diameter, bore.distortion, liner_stiffness(bore.diameter),
                bore.gas_pressure)


def _section(section: object) -> Section:
    """A section polygon, or a drawing or shipped name loaded."""
    return _named(section, Section, load_section, "section", "rs.load_section(...)")


def _material(material: object) -> Material:
    """A material, a library name, or None for the paper's."""
    return Material() if material is None else _named(
        material, Material, material_from, "material", "rs.material('grey_cast_iron')")


def _path(what: str, path: object) -> str:
    import os

    if not isinstance(path, (str, os.PathLike)):
        raise RingsuiteError(f"{what} must be a file path, got {type(path).__name__}")
    return os.fspath(path)


def _count(what: str, value: object) -> int:
    """A positive integer (not a bool, a float or a string)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise RingsuiteError(f"{what} must be a positive integer, got {value!r}")
    if value < 1:
        raise RingsuiteError(f"{what} must be >= 1, got {value}")
    return int(value)


def _positive(what: str, value: object, dimension: str) -> float:
    x = as_si(value, dimension, what)
    if not (np.isfinite(x) and x > 0.0):
        raise RingsuiteError(f"{what} must be positive and finite, got {value!r}")
    return x


def _nonnegative(what: str, value: object, dimension: str) -> float:
    x = as_si(value, dimension, what)
    if not (np.isfinite(x) and x >= 0.0):
        raise RingsuiteError(f"{what} must be >= 0 and finite, got {value!r}")
    return x


def _flag(what: str, value: object) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise RingsuiteError(f"{what} must be True or False, got {value!r}")
    return bool(value)


def _shear(value: object) -> bool | None:
    """The shear beam's switch: None (the model's default), True or False."""
    return None if value is None else _flag("shear", value)


def _choice(what: str, value: object) -> str:
    from ringsuite.bore.face import IN_BORE_LINER_LOADS

    if value not in IN_BORE_LINER_LOADS:
        raise RingsuiteError(f"{what} must be one of {', '.join(IN_BORE_LINER_LOADS)}, got "
                             f"{value!r}")
    return value


def _keywords(name: str, given: dict, target, skip: tuple = ()) -> None:
    """Refuse keywords ``target`` does not take (a typo is never swallowed), naming the
    closest one."""
    import difflib
    import inspect

    known = [p for p in inspect.signature(target).parameters if p not in skip]
    for key in given:
        if key not in known:
            near = difflib.get_close_matches(key, known, n=1)
            raise RingsuiteError(f"{name}: unknown keyword {key!r}"
                                 + (f"; did you mean {near[0]!r}?" if near else "")
                                 + f" (known: {', '.join(known)})")


__all__ = [
    "DEFAULT_MODES",
    "AnalysedSweep",
    "BeamSection",
    "Bore",
    "BoreProfile",
    "ConformabilityLimits",
    "ContourFit",
    "ConvergedModes",
    "FreeShape",
    "FreeShapeDesign",
    "Installation",
    "InstalledRing",
    "LinearSweep",
    "Material",
    "MemoryBudget",
    "ModalResult",
    "PressurePattern",
    "RecordAnalysis",
    "Ring",
    "RingsuiteError",
    "Section",
    "SectionProperties",
    "analyse_record",
    "beam_modes",
    "build_model",
    "compare_beam_solid",
    "compare_in_bore",
    "conformability",
    "converged_modes",
    "design_free_shape",
    "in_bore_modes",
    "install",
    "library_names",
    "library_section",
    "load_section",
    "material",
    "material_names",
    "open_study",
    "paper_sweep",
    "pressure_pattern",
    "read_bore_profile",
    "read_free_shape",
    "read_record",
    "run_study",
    "section_properties",
    "solid_modes",
    "solve_modes",
    "sweep",
    "write_report",
]
