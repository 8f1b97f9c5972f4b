"""Materials in study files: a library name plus overrides with units, for every kind that
builds a ring; the frequencies scale as sqrt(E/rho) at fixed geometry (closed form: every
stiffness is a modulus times a geometric factor, every inertia rho times one); the store
records the material per case and gives it back."""

import math
import textwrap

import h5py
import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.materials import material_from
from ringsuite.study.file import parse_study
from ringsuite.study.kinds.beam import material_of, stored_material
from tests.study.kinds._studies import run_study_text

STEEL = material_from("paper_steel")
IRON = material_from("grey_cast_iron")

STUDY = textwrap.dedent(f"""\
    [study]
    name = "mat"
    kinds = ["beam_modes", "solid_modes", "ring_sweep"]

    [defaults]
    section = "paper_rectangle"
    R = "44.5mm"
    gap = "10mm"
    n_modes = 4

    [[case]]
    id = "beam-steel"
    kind = "beam_modes"

    [[case]]
    id = "beam-iron"
    kind = "beam_modes"
    material = "grey_cast_iron"

    [[case]]
    id = "beam-iron-same-G-ratio"       # G/E and nu of the steel: every mode scales alike
    kind = "beam_modes"
    material = "grey_cast_iron"
    G = "{IRON.E * STEEL.G / STEEL.E / 1e9!r}GPa"
    nu = {STEEL.nu!r}

    [[case]]
    id = "solid-steel"
    kind = "solid_modes"
    mesh = "coarse"
    n_modes = 3

    [[case]]
    id = "solid-iron-nu03"              # the steel's nu: the solid scales as sqrt(E/rho)
    kind = "solid_modes"
    mesh = "coarse"
    n_modes = 3
    material = "grey_cast_iron"
    nu = 0.3
    """)


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return run_study_text(tmp_path_factory, STUDY, "mat")


def _f(store, cid):
    return np.asarray(store.cases[cid].result.arrays["frequencies"].value)


def test_frequencies_scale_as_sqrt_E_over_rho(store):
    # to 1e-7: the eigensolver's own tolerance (the two solves are independent)
    ratio = math.sqrt((IRON.E / IRON.rho) / (STEEL.E / STEEL.rho))
    steel, iron = _f(store, "beam-steel"), _f(store, "beam-iron")
    same = _f(store, "beam-iron-same-G-ratio")
    np.testing.assert_allclose(same / steel, ratio, rtol=1e-7)
    # with the library's own G and nu the in-plane modes, which G does not enter for this
    # doubly symmetric section, scale but for nu's first-order Poisson hoop term (its
    # (1 + nu) E Izz / R extension-bending coupling); the others do not
    kinds = list(store.cases["beam-steel"].result.tables["modes"].data["kind"])
    ip = np.array([k == "in-plane" for k in kinds])
    assert ip.any() and (~ip).any()
    np.testing.assert_allclose(iron[ip] / steel[ip], ratio, rtol=1e-4)
    assert np.all(np.abs(iron[~ip] / steel[~ip] / ratio - 1) > 1e-3)
    np.testing.assert_allclose(_f(store, "solid-iron-nu03") / _f(store, "solid-steel"), ratio,
                               rtol=1e-7)


def test_store_records_and_gives_back_the_material(store):
    expect = {
        "beam-steel": STEEL,
        "beam-iron": IRON,
        "beam-iron-same-G-ratio": IRON.with_overrides(G=IRON.E * STEEL.G / STEEL.E,
                                                      nu=STEEL.nu),
        "solid-steel": STEEL.with_overrides(G=STEEL.G_isotropic),   # the solid's G
        "solid-iron-nu03": IRON.with_overrides(nu=0.3).with_overrides(
            G=STEEL.G_isotropic * IRON.E / STEEL.E),
    }
    for cid, mat in expect.items():
        got = stored_material(store.cases[cid].result)
        assert got == mat, cid
        for k in ("E", "G", "rho", "nu"):
            assert getattr(got, k) == pytest.approx(getattr(mat, k), rel=1e-12), (cid, k)
    assert stored_material(store.cases["beam-steel"].result).name == "paper_steel"
    assert stored_material(store.cases["beam-iron"].result).name == "grey_cast_iron"
    assert "modified" in stored_material(store.cases["solid-iron-nu03"].result).name
    # plain h5py sees the record, with units
    with h5py.File(store.path, "r") as f:
        out = f["cases/beam-iron/outputs"].attrs
        assert out["material"] == "grey_cast_iron"
        assert out["material_E"] == IRON.E and out["material_E__unit"] == "Pa"
        assert out["material_rho__unit"] == "kg/m^3" and out["material_nu__unit"] == "1"
        assert f["cases/beam-iron"].attrs["material"] == "grey_cast_iron"   # the input


def test_sweep_kind_takes_the_material_keys():
    spec = parse_study(STUDY + textwrap.dedent("""\
        [[case]]
        id = "sweep-iron"
        kind = "ring_sweep"
        material = "ductile_iron"
        E = "150GPa"
        rho = "7.1g/cm^3"
        """), "studies/mat.toml")
    c = next(c for c in spec.cases if c.case_id == "sweep-iron")
    m = material_of(c.params)
    assert (m.E, m.rho, m.nu) == (150e9, 7100.0, material_from("ductile_iron").nu)
    assert m.G == pytest.approx(150e9 / (2 * (1 + m.nu)), rel=1e-12)


@pytest.mark.parametrize("extra, match", [
    ('material = "grey_cast_irn"', r"mat.toml:\d+: .*unknown material 'grey_cast_irn'; did you "
                                   r"mean grey_cast_iron"),
    ('E = "100kg/m^3"', r"mat.toml:\d+: .*E"),
    ('nu = 0.7', r"mat.toml:\d+: .*nu"),
])
def test_bad_material_keys_name_the_line(extra, match):
    text = STUDY + f'\n[[case]]\nid = "bad"\nkind = "beam_modes"\n{extra}\n'
    with pytest.raises(RingsuiteError, match=match):
        parse_study(text, "studies/mat.toml")
