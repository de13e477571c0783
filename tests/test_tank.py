"""Tank geometry against closed forms and an independent quadrature."""

import numpy as np
import pytest
from scipy import integrate

from sloshride import tank

R = 0.3


def test_empty_half_full_closed_forms():
    assert tank.segment_area(0.0, R) == pytest.approx(0.0, abs=1e-15)
    assert tank.segment_area(0.5, R) == pytest.approx(np.pi * R**2 / 2, rel=1e-12)
    assert tank.segment_area(1.0, R) == pytest.approx(np.pi * R**2, rel=1e-12)
    assert tank.centroid_height(0.5, R) == pytest.approx(R - 4 * R / (3 * np.pi), rel=1e-12)
    assert tank.centroid_height(1.0, R) == pytest.approx(R, rel=1e-12)
    assert tank.free_surface_width(0.5, R) == pytest.approx(2 * R, rel=1e-12)
    assert tank.free_surface_width(1.0, R) == pytest.approx(0.0, abs=1e-12)
    # full disc about a point on its rim: pi R^4/2 + pi R^2 R^2
    assert tank.polar_moment_about_bottom(1.0, R) == pytest.approx(1.5 * np.pi * R**4, rel=1e-12)


def test_audit_formula_for_area():
    # audit's corrected Eq. 11: R^2 acos((R-H)/R) - (R-H) sqrt(2RH - H^2)
    for fill in (0.1, 0.37, 0.5, 0.9):
        h = 2 * R * fill
        expected = R**2 * np.arccos((R - h) / R) - (R - h) * np.sqrt(2 * R * h - h**2)
        assert tank.segment_area(fill, R) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("fill", [0.1, 0.5, 0.9])
def test_against_quadrature(fill):
    h = 2 * R * fill
    half = lambda z: np.sqrt(max(R**2 - (z - R) ** 2, 0.0))  # noqa: E731
    area = integrate.quad(lambda z: 2 * half(z), 0, h, epsabs=1e-14)[0]
    first = integrate.quad(lambda z: 2 * z * half(z), 0, h, epsabs=1e-14)[0]
    polar = integrate.quad(lambda z: 2 * z**2 * half(z) + 2 * half(z) ** 3 / 3, 0, h, epsabs=1e-14)[0]
    assert tank.segment_area(fill, R) == pytest.approx(area, rel=1e-9)
    assert tank.centroid_height(fill, R) == pytest.approx(first / area, rel=1e-8)
    assert tank.polar_moment_about_bottom(fill, R) == pytest.approx(polar, rel=1e-8)


def test_paper_liquid_mass_range():
    # Table 1: 14.2-258.9 kg; the segment gives 14.7 and 268.0 kg (the paper's numbers are lower, see docs)
    t = tank.Tank(radius=R, length=1.0, density=1000.0)
    assert t.liquid_mass(0.1) == pytest.approx(14.715, abs=1e-3)
    assert t.liquid_mass(0.9) == pytest.approx(268.028, abs=1e-3)


@pytest.mark.parametrize("bad", [-0.1, 1.2, np.nan])
def test_bad_fill(bad):
    with pytest.raises(ValueError, match="outside the allowed range"):
        tank.segment_area(bad, R)


def test_bad_tank():
    with pytest.raises(ValueError, match="tank.radius must be a positive number"):
        tank.Tank(radius=-1, length=1, density=1000)


def test_fill_from_area_inverts_segment_area():
    fills = np.array([0.0, 1e-4, 0.1, 0.5, 0.73, 0.9, 1.0])
    np.testing.assert_allclose(tank.fill_from_area(tank.segment_area(fills, R), R), fills, atol=1e-12)
    t = tank.Tank(radius=R, length=2.0, density=800.0)
    assert t.fill_from_mass(t.liquid_mass(0.37)) == pytest.approx(0.37, abs=1e-12)
    with pytest.raises(ValueError, match="area must lie in"):
        tank.fill_from_area(1.0, R)


def test_axis_height_and_with_section():
    t = tank.Tank(radius=0.3, length=2.0, density=800.0)
    assert t.axis_height == 0.3
    e = t.with_section({"shape": "elliptical", "width": 1.6, "height": 1.0, "equal_area": True})
    # the ellipse of the same area: a b = R^2 with a / b = 1.6, its axis at b; length and density kept
    assert (e.length, e.density, e.shape) == (2.0, 800.0, "elliptical")
    assert e.width / 2 * e.height / 2 == pytest.approx(0.09, rel=1e-14)
    assert e.axis_height == pytest.approx(0.3 / np.sqrt(1.6), rel=1e-14)
    as_given = t.with_section({"shape": "elliptical", "width": 1.6, "height": 1.0, "equal_area": False})
    assert (as_given.width, as_given.height, as_given.axis_height) == (1.6, 1.0, 0.5)


def test_tank_with_section_names_the_key():
    cfg = {"tank": {"radius": 0.3, "length": 1.0, "density": 1000.0},
           "shapes": {"sections": {"elliptical": {"shape": "elliptical", "width": 1.6, "height": 1.0}}}}
    assert tank.tank_with_section(cfg, None, key="k") == tank.Tank(0.3, 1.0, 1000.0)
    assert tank.tank_with_section(cfg, "elliptical", key="k").shape == "elliptical"
    with pytest.raises(ValueError, match=r"datasets\.x\.section = 'oval' is not a key of shapes\.sections; "
                                         r"allowed: elliptical"):
        tank.tank_with_section(cfg, "oval", key="datasets.x.section")
