"""Cross-section geometry (sloshride.section) against closed forms, polygon clips of fine outlines, and errors."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import config_with

from sloshride import config, config_checks, section, tank

R = 0.3
FILLS = (0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.97)
EPS = np.finfo(float).eps


def _fine_polygon(sec: section.Section, n: int) -> section.Section:
    """Inscribed polygon of the outline (n points per arc) with the same walls."""
    pts = sec.outline(n).T
    pts[:, 1] -= pts[:, 1].min()
    return section.polygon(pts.tolist(), sec.compartments)


def _bound(sec: section.Section, fine: section.Section) -> tuple[float, float, float]:
    """Bounds on the error of (area, first moment, second moment) of any sub-region of the polygon clip.

    The inscribed polygon of a convex outline misses a set of area dA = A - A_poly; a clipped region misses
    a subset of it, so the error of int w dA is at most max|w| dA over the section.
    """
    d_area = sec.area - fine.area
    r = np.hypot(*[max(abs(v) for v in sec.extent(k)) for k in (0, 1)])
    return d_area, r * d_area, r**2 * d_area


@pytest.mark.parametrize("fill", (0.0, *FILLS, 1.0))
def test_circle_matches_the_closed_forms_of_tank(fill):
    sec = section.circular(R)
    tol = 64 * EPS
    assert sec.liquid_area(fill) == pytest.approx(tank.segment_area(fill, R), rel=tol, abs=tol * R**2)
    assert sec.centroid_height(fill) == pytest.approx(tank.centroid_height(fill, R), rel=tol, abs=tol * R)
    assert sec.free_surface_width(fill) == pytest.approx(tank.free_surface_width(fill, R), rel=tol, abs=tol * R)
    assert sec.polar_moment_about_bottom(fill) == pytest.approx(tank.polar_moment_about_bottom(fill, R),
                                                                rel=tol, abs=tol * R**4)


@pytest.mark.parametrize("fill", FILLS)
def test_ellipse_is_the_scaled_circle(fill):
    a, b = 0.4, 0.25
    sec = section.elliptical(2 * a, 2 * b)
    tol = 64 * EPS
    assert sec.height == pytest.approx(2 * b, rel=tol)
    assert sec.liquid_area(fill) == pytest.approx(a * b * tank.segment_area(fill, 1.0), rel=tol)
    assert sec.centroid_height(fill) == pytest.approx(b * tank.centroid_height(fill, 1.0), rel=tol)
    assert sec.free_surface_width(fill) == pytest.approx(a * tank.free_surface_width(fill, 1.0), rel=tol)


@pytest.mark.parametrize("make", [lambda: section.elliptical(0.76, 0.47),
                                  lambda: section.rounded_rectangle(0.68, 0.43, 0.107),
                                  lambda: section.circular(R, [0.0]),
                                  lambda: section.rounded_rectangle(0.68, 0.43, 0.107, [-0.1, 0.2])])
@pytest.mark.parametrize("fill", (0.1, 0.5, 0.9))
def test_level_liquid_against_a_fine_polygon(make, fill):
    sec = make()
    fine = _fine_polygon(sec, 400)
    e_area, e_first, e_second = _bound(sec, fine)
    for exact, poly in zip(sec.liquid(fill), fine.liquid(fill * sec.height / fine.height)):
        assert exact.region.area == pytest.approx(poly.region.area, abs=e_area)
        assert exact.region.first == pytest.approx(poly.region.first, abs=e_first)
        assert exact.region.second == pytest.approx(poly.region.second, abs=e_second)


def test_rounded_rectangle_surface_width_closed_form():
    w, h, r = 0.8, 0.5, 0.12
    sec = section.rounded_rectangle(w, h, r)
    for depth in (0.03, 0.1, 0.25, 0.45):
        gap = r - np.sqrt(r**2 - (r - depth) ** 2) if depth < r else (
            r - np.sqrt(r**2 - (depth - (h - r)) ** 2) if depth > h - r else 0.0)
        assert sec.free_surface_width(depth / h) == pytest.approx(w - 2 * gap, rel=16 * EPS)
    assert sec.area == pytest.approx(w * h - (4 - np.pi) * r**2, rel=16 * EPS)


def test_polygon_rectangle_is_exact():
    w, h = 1.2, 0.7
    sec = section.polygon([[-w / 2, 0], [w / 2, 0], [w / 2, h], [-w / 2, h]])
    for fill in FILLS:
        d = fill * h
        (ch,) = sec.liquid(fill)
        assert ch.region.area == pytest.approx(w * d, rel=16 * EPS)
        assert ch.region.centroid == pytest.approx([0.0, d / 2], rel=16 * EPS, abs=16 * EPS * w)
        assert ch.region.polar_moment == pytest.approx(w**3 * d / 12 + w * d**3 / 3, rel=16 * EPS)
        assert ch.surface_inertia == pytest.approx(w**3 / 12, rel=16 * EPS)


def test_tilted_rectangle_trapezoid_closed_form():
    # surface z = d + y tan(angle) while it stays off the bottom and the top
    w, h, d = 1.0, 1.0, 0.5
    sec = section.polygon([[-w / 2, 0], [w / 2, 0], [w / 2, h], [-w / 2, h]])
    for angle in (-0.6, -0.1, 0.0, 0.2, 0.7):
        t = np.tan(angle)
        y, z = sec.tilted_liquid_centroid(d / h, angle)
        assert y == pytest.approx(t * w**2 / (12 * d), abs=64 * EPS)
        assert z == pytest.approx(d / 2 + t**2 * w**2 / (24 * d), rel=64 * EPS)


@pytest.mark.parametrize("fill", FILLS)
def test_tilted_circle_rotates_about_the_axis(fill):
    sec = section.circular(R)
    d = R - float(tank.centroid_height(fill, R))
    angles = np.linspace(-1.2, 1.2, 7)
    y, z = sec.tilted_liquid_centroid(fill, angles)
    assert y == pytest.approx(d * np.sin(angles), abs=1e-13 * R)
    assert z == pytest.approx(R - d * np.cos(angles), abs=1e-13 * R)
    assert np.hypot(y, z - R) == pytest.approx(np.full(7, d), abs=1e-13 * R)


def test_tilted_circle_half_and_full():
    sec = section.circular(R)
    y, z = sec.tilted_liquid_centroid(0.5, 0.4)
    assert np.hypot(y, z - R) == pytest.approx(4 * R / (3 * np.pi), rel=1e-13)
    y, z = sec.tilted_liquid_centroid(1.0, [0.3, -0.8])
    assert y == pytest.approx([0.0, 0.0], abs=16 * EPS * R) and z == pytest.approx([R, R], rel=16 * EPS)


@pytest.mark.parametrize("make", [lambda: section.elliptical(0.76, 0.47),
                                  lambda: section.circular(R, [0.0]),
                                  lambda: section.rounded_rectangle(0.68, 0.43, 0.107, [0.1])])
@pytest.mark.parametrize("fill,angle", [(0.25, 0.3), (0.5, -0.5), (0.8, 0.9)])
def test_tilted_liquid_against_a_fine_polygon(make, fill, angle):
    sec = make()
    fine = _fine_polygon(sec, 400)
    e_area, e_first, _ = _bound(sec, fine)
    exact = sec.tilted_chambers(fill, angle)
    poly = fine.tilted_chambers(fill, angle)
    for a, b in zip(exact, poly):
        assert a.area == pytest.approx(b.area, abs=2 * e_area)
        # the centroid: first moments over equal areas, both bounded; the level of the re-levelled surface moves
        # by at most dA / width, which adds at most dA times the reach to the first moment
        assert a.first == pytest.approx(b.first, abs=4 * e_first)


def test_tilt_keeps_each_chamber_area():
    sec = section.rounded_rectangle(0.68, 0.43, 0.107, [-0.2, 0.05])
    level = [c.region.area for c in sec.liquid(0.6)]
    tilted = [r.area for r in sec.tilted_chambers(0.6, 0.5)]
    assert tilted == pytest.approx(level, rel=1e-13)


def test_compartments_reduce_the_shift():
    whole, split = section.circular(R), section.circular(R, [0.0])
    y_whole, _ = whole.tilted_liquid_centroid(0.5, 0.3)
    y_split, _ = split.tilted_liquid_centroid(0.5, 0.3)
    assert 0 < y_split < y_whole


def test_fill_from_area_inverts():
    sec = section.rounded_rectangle(0.68, 0.43, 0.107)
    fills = np.array([0.0, 0.1, 0.33, 0.8, 1.0])
    assert sec.fill_from_area(sec.liquid_area(fills)) == pytest.approx(fills, abs=1e-13)


def test_tank_with_a_section():
    t = tank.Tank(R, 2.0, 1000.0, shape="elliptical", width=0.8, height=0.5)
    assert t.liquid_mass(0.5) == pytest.approx(1000 * 2 * np.pi * 0.4 * 0.25 / 2, rel=64 * EPS)
    assert t.depth(0.5) == pytest.approx(0.25)
    circle = tank.Tank(R, 2.0, 1000.0, shape="circular", compartments=[])
    assert circle.circular and circle.liquid_mass(0.3) == tank.Tank(R, 2.0, 1000.0).liquid_mass(0.3)


@pytest.mark.parametrize("block,key", [
    ({"shape": "polygon", "vertices": [[0, 0], [1, 1], [1, 0], [0, 1]]}, "tank.vertices"),
    ({"shape": "polygon", "vertices": [[0, 0.1], [1, 0.1], [1, 1]]}, "tank.vertices"),
    ({"shape": "circular", "radius": 0.3, "compartments": [0.31]}, "tank.compartments[0]"),
    ({"shape": "elliptical", "width": 1.0}, "tank.height"),
    ({"shape": "elliptical", "width": 1.0, "height": 0.5, "corner_radius": 0.1}, "tank.corner_radius"),
    ({"shape": "rounded_rectangle", "width": 1.0, "height": 0.5, "corner_radius": 0.3}, "tank.corner_radius"),
    ({"shape": "circular", "radius": 0.3, "vertices": [[0, 0], [1, 0], [0, 1]]}, "tank.vertices"),
])
def test_bad_sections_name_the_key(block, key):
    problems = section.config_problems(block)
    assert len(problems) == 1 and problems[0].startswith(key)
    with pytest.raises(ValueError, match=key.replace("[", r"\[").replace("]", r"\]")):
        section.from_config(block)


def test_a_non_circular_tank_refuses_what_exists_only_for_the_paper_s_circular_tank():
    base = yaml.safe_load(Path("tests/config/test.yaml").read_text())
    schema = config.load_schema()
    bad = {**base, "tank": {**base["tank"], "shape": "elliptical", "width": 0.8, "height": 0.5}}
    with pytest.raises(config.ConfigError) as err:
        config_checks.validate(bad, schema)
    problems = str(err.value)
    assert "halfcar.sources.paper_table4: tank.shape = 'elliptical'" in problems
    assert "validation.equivalent.sources: tank.shape = 'elliptical'" in problems
    assert "datasets.paper: tank.shape = 'elliptical'" in problems  # the synthetic reconstruction (dataset: paper)
    shipped = yaml.safe_load(Path("config.yaml").read_text())
    elliptical = yaml.safe_load(config_with("elliptical.yaml"))
    with pytest.raises(config.ConfigError, match=r"coupled: tank.shape = 'elliptical'.*no `coupled` block"):
        config_checks.validate({**elliptical, "coupled": shipped["coupled"]}, schema)
    config_checks.validate(elliptical, schema)  # the test config of an elliptical tank is valid
    # its dataset holds the tank's section; on a circular tank it is refused as the run's dataset
    with pytest.raises(config.ConfigError, match=r"datasets\.openfoam_elliptical\.section = 'elliptical' is not the "
                                                 r"section of `tank`"):
        config_checks.validate({**elliptical, "tank": base["tank"]}, schema)


def test_config_refuses_bad_comparison_entries():
    base = yaml.safe_load(Path("tests/config/test.yaml").read_text())
    bad = {**base, "shapes": {"sections": {"mine": {"shape": "polygon", "vertices": [[0, 0], [1, 1], [1, 0],
                                                                                      [0, 1]]}}}}
    with pytest.raises(config.ConfigError, match="shapes.sections.mine.vertices"):
        config_checks.validate(bad, config.load_schema())


def test_surface_inertia_of_an_off_centre_chamber():
    w, h = 1.0, 0.6
    sec = section.polygon([[-w / 2, 0], [w / 2, 0], [w / 2, h], [-w / 2, h]], [0.1])
    left, right = sec.liquid(0.5)
    assert left.surface_width == pytest.approx(0.6, rel=16 * EPS)
    assert left.surface_inertia == pytest.approx(0.6**3 / 12, rel=64 * EPS)
    assert right.surface_inertia == pytest.approx(0.4**3 / 12, rel=64 * EPS)
