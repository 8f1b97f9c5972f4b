"""The beam case kinds: inverse problem recovers a known gap; parameter checks."""

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.study.kinds.beam import ring_of, run_beam_identify, run_beam_modes
from ringsuite.study.registry import ParamError, load_builtin_kinds

TABLE3 = {"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12, "J": 1.051e-12}


def full(**kw):
    base = {**TABLE3, "Iyz": 0.0, "y_alpha": 0.0, "z_alpha": 0.0, "E": 180e9, "G": 69.8e9,
            "rho": 7850.0, "R": 44.5e-3, "radius_is": "centroid", "gap": 10e-3,
            "bc": "free-free", "formulation": "curved", "discretisation": "hermite5",
            "n_modes": 4, "n": 8}
    base.update(kw)
    return base


def test_identify_recovers_a_known_gap():
    truth = full(gap=7.3e-3)
    f = solve_modes(build_model(ring_of(truth), "free-free"), 3).frequencies_hz
    p = full(targets=list(f), readings=["centroid"])
    res = run_beam_identify(p)
    assert res.attrs["gap"].value == pytest.approx(7.3e-3, rel=1e-4)
    assert res.attrs["rms_error"].value < 1e-6


def test_identify_tells_the_radius_readings_apart():
    """Targets made with R as the OUTER radius: the outer reading must win, exactly."""
    truth = full(R=42.0e-3, gap=9e-3)  # centroid 42 mm = outer 43.622 mm - 1.622 mm
    f = solve_modes(build_model(ring_of(truth), "free-free"), 3).frequencies_hz
    res = run_beam_identify(full(R=43.622e-3, targets=list(f), outer_to_centroid=1.622e-3,
                                 readings=["centroid", "outer"]))
    assert res.attrs["reading"].value == "outer"
    assert res.attrs["gap"].value == pytest.approx(9e-3, rel=1e-4)
    assert res.attrs["R_centroid"].value == pytest.approx(42.0e-3)
    assert res.attrs["rms_centroid"].value > 100 * res.attrs["rms_outer"].value


def test_outer_radius_reading():
    a = run_beam_modes(full(R=44.5e-3, radius_is="outer", outer_to_centroid=1.622e-3))
    b = run_beam_modes(full(R=44.5e-3 - 1.622e-3))
    np.testing.assert_allclose(a.arrays["frequencies"].value, b.arrays["frequencies"].value)
    assert a.attrs["R_centroid"].value == pytest.approx(42.878e-3)


def test_section_parameter_checks():
    load_builtin_kinds()
    from ringsuite.study.kinds.beam import _check_section

    with pytest.raises(ParamError, match="missing: J"):
        _check_section({"area": 1.0, "Iyy": 1.0, "Izz": 1.0})
    with pytest.raises(ParamError, match="not both"):
        _check_section({"section": "x", **TABLE3})
    with pytest.raises(ParamError, match="radius_is = 'outer'"):
        _check_section({**TABLE3, "radius_is": "outer"})


def _lib(**kw):
    base = {k: v for k, v in full(**kw).items() if k not in TABLE3}
    base.update(section="keystone", radius_is="outer")
    base.update(kw)
    return base


def test_radial_wall_scales_the_ring_as_dimensional_analysis_says():
    """Every length × s (section, R, gap), same material: every frequency ÷ s."""
    from ringsuite.section import library_section

    a0 = float(np.ptp(library_section("keystone").outer[:, 0]))
    base = run_beam_modes(_lib(R=45e-3, gap=10e-3))
    for s in (2.5, 0.8):
        big = run_beam_modes(_lib(R=s * 45e-3, gap=s * 10e-3, radial_wall=s * a0))
        np.testing.assert_allclose(big.arrays["frequencies"].value * s,
                                   base.arrays["frequencies"].value, rtol=1e-6)
        assert big.attrs["R_centroid"].value == pytest.approx(s * base.attrs["R_centroid"]
                                                              .value, rel=1e-12)


def test_wall_ratio_is_outer_diameter_over_radial_wall():
    by_ratio = run_beam_modes(_lib(R=0.1, wall_ratio=25.0, bc="clamped-free"))
    by_wall = run_beam_modes(_lib(R=0.1, radial_wall=0.2 / 25.0, bc="clamped-free"))
    np.testing.assert_array_equal(by_ratio.arrays["frequencies"].value,
                                  by_wall.arrays["frequencies"].value)


def test_scaled_section_keeps_the_shape():
    from ringsuite.section import library_section
    from ringsuite.section.geometry import geometric_properties
    from ringsuite.study.kinds.beam import scaled_section

    sec = library_section("napier")
    assert scaled_section(sec, {}) is sec
    big = scaled_section(sec, {"radial_wall": 9e-3})
    assert float(np.ptp(big.outer[:, 0])) == pytest.approx(9e-3, rel=1e-12)
    s = 9e-3 / float(np.ptp(sec.outer[:, 0]))
    assert float(np.ptp(big.outer[:, 1])) == pytest.approx(s * float(np.ptp(sec.outer[:, 1])))
    assert geometric_properties(big).area == pytest.approx(s**2 * geometric_properties(sec).area)
    assert scaled_section(sec, {"R": 0.05, "wall_ratio": 20.0}).outer == pytest.approx(
        scaled_section(sec, {"radial_wall": 0.1 / 20.0}).outer)


def test_scaling_parameter_checks():
    load_builtin_kinds()
    from ringsuite.study.kinds.beam import _check_section

    with pytest.raises(ParamError, match="not both"):
        _check_section({"section": "keystone", "radial_wall": 1e-3, "wall_ratio": 20.0,
                        "radius_is": "outer"})
    with pytest.raises(ParamError, match="scales a library 'section'"):
        _check_section({**TABLE3, "radial_wall": 1e-3})
    with pytest.raises(ParamError, match="radius_is = 'outer'"):
        _check_section({"section": "keystone", "wall_ratio": 20.0, "radius_is": "centroid"})
    with pytest.raises(ParamError, match="readings"):
        _check_section({"section": "keystone", "wall_ratio": 20.0, "radius_is": "outer",
                        "readings": ["centroid", "outer"]})


def test_identified_gap_is_a_function_of_the_inputs_not_of_the_search_path():
    """Targets that no gap fits exactly (the paper's situation): the identified gap is the
    stationary point of Σ r², so targets perturbed by 1e-12 move it by ~1e-8 of it (the
    eigensolver's ~1e-9 round-off on the frequencies, amplified by Jᵀr's cancellation at
    the optimum; measured 1.2e-8). The bounded search alone stops anywhere within its
    1e-7 m: measured 1.4e-5 (a last-bit change of the inputs moved printed frequencies:
    issue 20)."""
    truth = full(gap=7.3e-3)
    f = solve_modes(build_model(ring_of(truth), "free-free"), 3).frequencies_hz
    targets = f * np.array([1.004, 0.997, 1.002])            # no gap fits these exactly
    gaps = []
    for eps in (0.0, 1e-12, -1e-12):
        p = full(targets=list(targets * (1 + eps * np.array([1, -1, 1]))),
                 readings=["centroid"])
        gaps.append(run_beam_identify(p).attrs["gap"].value)
    assert max(gaps) - min(gaps) < 1e-7 * gaps[0]
    from ringsuite.study.kinds.beam import _fit_gap

    g0 = gaps[0]
    assert _fit_gap(full(readings=["centroid"]), targets, np.arange(3))[0] == \
        pytest.approx(g0, rel=1e-7)
