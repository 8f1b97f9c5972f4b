"""Units at the border: look-alike letters read as the unit they look like, and a
milli/mega prefix never read in the other case."""

import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.units import length_scale, parse_length, parse_quantity


@pytest.mark.parametrize("text", ["44500\u03bcm", "44500\u00b5m", "44500um", "44.5mm", "44.5MM",
                                  " 44.5 mm "])
def test_the_greek_mu_is_the_micro_sign(text):
    """U+03BC (a Greek keyboard, NFKC) and U+00B5 (the micro sign) are one prefix: 'μm' was
    refused beside a list of known units showing 'µm', which looks the same."""
    assert parse_length(text) == pytest.approx(0.0445, rel=1e-15)
    assert parse_quantity(text, "length") == pytest.approx(0.0445, rel=1e-15)


def test_a_drawing_s_units_in_greek_mu():
    assert length_scale("\u03bcm") == length_scale("\u00b5m") == 1e-6
    assert parse_quantity("5\u03bcs", "time") == pytest.approx(5e-6, rel=1e-15)


@pytest.mark.parametrize("text, dimension", [("10mHz", "frequency"), ("44.5Mm", "length"),
                                             ("5mPa", "pressure"), ("2Ms", "time")])
def test_a_prefix_in_the_other_case_is_refused(text, dimension):
    """Read in any case, 'mHz' was 10 MHz (10⁹ off) and 'Mm' millimetres."""
    with pytest.raises(RingsuiteError, match=r"is (milli|mega); write"):
        parse_quantity(text, dimension)


@pytest.mark.parametrize("text, dimension, si", [("10MHz", "frequency", 1e7),
                                                 ("10MHZ", "frequency", 1e7),
                                                 ("0.2mpa", "pressure", 2e5),
                                                 ("0.2MPA", "pressure", 2e5),
                                                 ("3ms", "time", 3e-3),
                                                 ("5mbar", "pressure", 500.0)])
def test_one_case_throughout_is_read_as_the_table_spells_it(text, dimension, si):
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-15)


@pytest.mark.parametrize("text, dimension, si", [("7850kg/m\u00b3", "density", 7850.0),
                                                 ("7.85g/cm\u00b3", "density", 7850.0),
                                                 ("180000N/mm\u00b2", "pressure", 1.8e11),
                                                 ("1.8e11N/m\u00b2", "pressure", 1.8e11)])
def test_units_with_superscripts_as_the_tables_print_them(text, dimension, si):
    """kg/m³ and N/mm² (how the tables and docs write them) were unknown units."""
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-15)


def test_an_unknown_unit_lists_the_units_as_they_are_written():
    """The list named "mpa" and "khz" (the tables' lower-case keys): MPa and kHz now."""
    with pytest.raises(RingsuiteError, match=r"known: Pa, kPa, MPa, GPa, N/m2"):
        parse_quantity("5psi", "pressure")
    with pytest.raises(RingsuiteError, match=r"known: Hz, kHz, MHz"):
        parse_quantity("5rpm", "frequency")
