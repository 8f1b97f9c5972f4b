"""The one hand-off from a section to a ring: Ring.from_section."""

import math

import pytest

from ringsuite import Material, RingsuiteError
from ringsuite.ring import BeamSection, Ring
from ringsuite.section import Section, library_section, section_properties
from ringsuite.section.geometry import geometric_properties

B, H = 3.244e-3, 1.067e-3  # the paper's equivalent rectangle [m]


def rectangle(y0: float = 0.0) -> Section:
    return Section.from_points([(y0, 0.0), (y0 + B, 0.0), (y0 + B, H), (y0, H)])


def test_outer_radius_of_a_rectangle_is_half_its_width_outside_the_centroid():
    ring = Ring.from_section(rectangle(), 44.5e-3, 12e-3, radius_is="outer")
    assert ring.radius == pytest.approx(44.5e-3 - B / 2, rel=1e-14)
    assert ring.length == pytest.approx(2 * math.pi * ring.radius - 12e-3, rel=1e-14)


def test_outer_reading_does_not_depend_on_where_the_drawing_is_placed():
    a = Ring.from_section(rectangle(0.0), 44.5e-3, 12e-3, radius_is="outer")
    b = Ring.from_section(rectangle(40e-3), 44.5e-3, 12e-3, radius_is="outer")
    assert a.radius == pytest.approx(b.radius, rel=1e-13)
    assert a.section.Izz == pytest.approx(b.section.Izz, rel=1e-9)


def test_outer_reading_of_a_right_triangle():
    """Legs B (radial) and H: the centroid is B/3 from the vertical leg, 2B/3 from the tip."""
    tri = Section.from_points([(0.0, 0.0), (B, 0.0), (0.0, H)])
    ring = Ring.from_section(tri, 44.5e-3, 12e-3, radius_is="outer")
    assert ring.radius == pytest.approx(44.5e-3 - 2 * B / 3, rel=1e-13)


def test_outer_reading_of_an_asymmetric_section_uses_the_exact_centroid():
    sec = library_section("keystone")
    ring = Ring.from_section(sec, 44.5e-3, 12e-3, radius_is="outer")
    yc = geometric_properties(sec).centroid[0]
    assert ring.radius == pytest.approx(44.5e-3 - (sec.outer[:, 0].max() - yc), rel=1e-13)
    assert ring.shape is sec


def test_polygon_properties_and_beam_section_give_the_same_ring():
    sec = library_section("paper_table3")
    props = section_properties(sec)
    by_shape = Ring.from_section(sec, 42.9e-3, 12e-3, properties=props)
    by_props = Ring.from_section(props, 42.9e-3, 12e-3)
    by_beam = Ring.from_section(BeamSection.from_properties(props), 42.9e-3, 12e-3)
    assert by_shape == by_props == by_beam  # the polygon is not part of equality
    assert by_props.shape is None and by_shape.shape is sec


def test_material_is_kept_and_defaults_to_the_paper():
    steel = Material(E=210e9, G=80e9, rho=7800.0)
    assert Ring.from_section(rectangle(), 0.04, 0.01, material=steel).material == steel
    assert Ring.from_section(rectangle(), 0.04, 0.01).material == Material()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"radius_is": "inner"}, "radius_is must be one of centroid, outer"),
        ({"radius": 1e-3, "gap": 0.0}, "would cross its axis"),
        ({"radius": 3e-3, "radius_is": "outer", "gap": 0.0}, "would cross its axis"),
        ({"radius": 1e-3, "radius_is": "outer"}, "outer radius"),
        ({"radius": -0.04}, "ring radius must be a positive"),
        ({"gap": 1.0}, "not smaller than the ring's circumference"),
    ],
)
def test_bad_geometry_is_refused_with_a_clear_message(kwargs, match):
    args = {"radius": 0.04, "gap": 0.01, **kwargs}
    with pytest.raises(RingsuiteError, match=match):
        Ring.from_section(rectangle(), args.pop("radius"), args.pop("gap"), **args)


def test_outer_radius_needs_the_polygon_or_the_extent():
    props = section_properties(rectangle())
    with pytest.raises(RingsuiteError, match="radial extent"):
        Ring.from_section(props, 0.0445, 0.012, radius_is="outer")
    ring = Ring.from_section(props, 0.0445, 0.012, radius_is="outer", outer_to_centroid=B / 2)
    assert ring.radius == pytest.approx(0.0445 - B / 2)
    with pytest.raises(RingsuiteError, match="built from a Section"):
        Ring.from_section("paper_rectangle", 0.0445, 0.012)


# ---------------------------------------------------------------- the free shape


def test_without_a_free_shape_the_ring_is_unchanged():
    """free_shape defaults to None: the same fields, equality and hash as before."""
    a = Ring.from_section(rectangle(), 44.5e-3, 12e-3, radius_is="outer")
    assert a.free_shape is None
    b = Ring(a.section, a.material, a.radius, a.gap)
    assert a == b and hash(a) == hash(b)
    assert a.with_material(Material()).free_shape is None


def test_a_ring_carries_a_free_shape_as_its_equivalent_circle():
    from ringsuite.free_shape import FreeShape
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import UNIFORM

    circle = FreeShape.circle(42.87e-3, 11.8e-3)
    ring = Ring.from_section(rectangle(), None, None, free_shape=circle)
    assert ring.radius == pytest.approx(42.87e-3, rel=1e-12)
    assert ring.gap == pytest.approx(11.8e-3, rel=1e-10)
    assert ring.free_shape == circle
    design = design_free_shape(89e-3, 0.3e-3, UNIFORM, DesignSection.from_section(rectangle()),
                               180e9, free_gap=11.92e-3)
    real = Ring.from_section(rectangle(), None, None, free_shape=design.free_shape)
    assert real.length == pytest.approx(design.free_shape.length, rel=1e-12)
    assert real != Ring(real.section, real.material, real.radius, real.gap)
    assert real.with_material(Material()).free_shape == design.free_shape


def test_a_free_shape_with_a_radius_or_an_inconsistent_circle_is_refused():
    from ringsuite.free_shape import FreeShape

    circle = FreeShape.circle(42.87e-3, 11.8e-3)
    with pytest.raises(RingsuiteError, match="not both"):
        Ring.from_section(rectangle(), 42.87e-3, 11.8e-3, free_shape=circle)
    with pytest.raises(RingsuiteError, match="not both"):
        Ring.from_section(rectangle(), None, None)
    with pytest.raises(RingsuiteError, match="equivalent circle"):
        Ring(BeamSection.from_properties(section_properties(rectangle())), Material(),
             43e-3, 11.8e-3, free_shape=circle)
