"""The theory stage's dataset for any section (sloshride.theory.section_theory) against known answers.

The section finite elements themselves are tested in tests/test_section_fem.py; here, what this module adds:
frequencies and masses assembled from them, modes of several chambers in one list (multiplicity, order), the
free-surface shapes (sampled, scaled) and the dispatch of results/theory/modes.nc by the tank's section.

Tolerances: the circle solved as an ellipse of equal axes against the conformal finite elements of
sloshride.theory.modes (an independent discretisation) at fills 0.3 / 0.5 / 0.7, modes 1-2, default resolutions:
measured at most 3.0e-6 (frequency), 1.5e-5 (mass ratio and mass), 2.1e-5 (stiffness), 1.6e-6 (spring height),
1.4e-6 (damping estimate), asserted 10x, and 1.3e-3 (surface shape, max |shape| = 1: linear interpolation
between the P2 surface nodes), asserted 3x. The rectangle's closed forms as in tests/test_section_fem.py
(kappa_3 to 5e-5).
"""

import numpy as np
import pytest
import xarray as xr

from sloshride.tank import Tank
from sloshride.theory import modes, section_fem, section_theory

G = modes.GRAVITY
FILLS = [0.3, 0.5, 0.7]


@pytest.fixture(scope="module")
def circle_pair():
    circle = Tank(0.3, 1.0, 1000.0)
    as_ellipse = Tank(0.3, 1.0, 1000.0, shape="elliptical", width=0.6, height=0.6)
    return (modes.theory_dataset(FILLS, circle, n_modes=2),
            section_theory.theory_dataset(FILLS, as_ellipse, n_modes=2))


@pytest.mark.parametrize(("name", "rel"), [("natural_frequency", 3e-5), ("sloshing_mass_ratio", 1.5e-4),
                                           ("sloshing_mass", 1.5e-4), ("stiffness", 2e-4), ("spring_height", 1.6e-5),
                                           ("damping_ratio_estimate", 1.4e-5), ("liquid_mass", 1e-12)])
def test_circle_through_the_section_path_matches_the_conformal_theory(circle_pair, name, rel):
    conformal, fem = circle_pair
    np.testing.assert_allclose(fem[name].values, conformal[name].values, rtol=rel)


def test_circle_surface_shapes_match_the_conformal_theory(circle_pair):
    conformal, fem = circle_pair
    np.testing.assert_allclose(fem.surface_position.values,
                               np.broadcast_to(conformal.surface_position.values[:, None, :], fem.surface_shape.shape),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(fem.surface_shape.values, conformal.surface_shape.values, rtol=0, atol=4e-3)
    assert np.all(fem.surface_shape.isel(surface=-1).values > 0)  # P_n > 0: here positive at the +y wall
    # scaled by the largest |f_n| over the surface nodes: the samples reach it at the walls or stay below
    assert np.all(np.abs(fem.surface_shape).max("surface").values <= 1 + 1e-12)
    assert np.all(np.abs(fem.surface_shape).isel(fill=0).max("surface").values == pytest.approx(1.0, abs=1e-12))


def _rectangle_tank(width, height, walls=None):
    vertices = [[-width / 2, 0.0], [width / 2, 0.0], [width / 2, height], [-width / 2, height]]
    return Tank(0.3, 2.0, 800.0, shape="polygon", vertices=vertices, compartments=walls)


def test_rectangle_frequencies_masses_and_shapes_are_the_closed_forms():
    width, height, fill = 1.0, 0.8, 0.5
    depth = fill * height
    ds = section_theory.theory_dataset([fill], _rectangle_tank(width, height), n_modes=2).isel(fill=0)
    k = np.array([1, 3]) * np.pi / width  # laterally excited: odd n
    np.testing.assert_allclose(ds.natural_frequency.values, np.sqrt(G * k * np.tanh(k * depth)), rtol=5e-5)
    ratio = 8 * np.tanh(k * depth) / (depth * k**3 * width**2)
    np.testing.assert_allclose(ds.sloshing_mass_ratio.values, ratio, rtol=1e-4)
    mass = 800.0 * 2.0 * width * depth
    np.testing.assert_allclose(ds.sloshing_mass.values, mass * ratio, rtol=1e-4)
    np.testing.assert_allclose(ds.stiffness.values, ds.sloshing_mass.values * ds.natural_frequency.values**2,
                               rtol=1e-12)
    # f_n ~ cos(k (y + W/2)), scaled to 1 and positive at +y: sin(pi y / W) and -sin(3 pi y / W)
    y = ds.surface_position.values
    np.testing.assert_allclose(y, np.broadcast_to(np.linspace(-0.5, 0.5, y.shape[1]), y.shape), atol=1e-12)
    expected = np.array([np.sin(np.pi * y[0]), -np.sin(3 * np.pi * y[1])])
    np.testing.assert_allclose(ds.surface_shape.values, expected, rtol=0, atol=2e-3)


def test_modes_of_unequal_chambers_form_one_list_lowest_first():
    width, height, fill = 1.0, 0.8, 0.375
    walls = [-0.1, 0.2]  # chambers 0.4, 0.3, 0.3 wide, none mirroring another
    depth = fill * height
    ds = section_theory.theory_dataset([fill], _rectangle_tank(width, height, walls), n_modes=3).isel(fill=0)
    widths = np.array([0.4, 0.3, 0.3])
    k = np.pi / widths
    np.testing.assert_allclose(ds.natural_frequency.values, np.sqrt(G * k * np.tanh(k * depth)), rtol=1e-5)
    chamber_mass = 8 * np.tanh(k * depth) / (widths * k**3)  # per unit length and density, each chamber
    np.testing.assert_allclose(ds.sloshing_mass_ratio.values, chamber_mass / (width * depth), rtol=1e-5)
    first = ds.surface_position.sel(mode=1).values
    assert first[0] == pytest.approx(-0.5, abs=1e-12) and first[-1] == pytest.approx(-0.1, abs=1e-12)
    spans = sorted((float(ds.surface_position.sel(mode=m)[0]), float(ds.surface_position.sel(mode=m)[-1]))
                   for m in (2, 3))
    np.testing.assert_allclose(spans, [(-0.1, 0.2), (0.2, 0.5)], atol=1e-12)


def test_mirror_chambers_count_twice():
    tank = Tank(0.3, 1.0, 1000.0, compartments=[0.0])
    ds = section_theory.theory_dataset([0.5], tank, n_modes=1).isel(fill=0, mode=0)
    (half, count), = section_fem.section_modes(tank.section, 0.5, n_modes=1)
    assert count == 2
    assert float(ds.sloshing_mass_ratio) == pytest.approx(2 * half.sloshing_mass[0] / (2 * half.area), rel=1e-12)
    assert float(ds.sloshing_mass) == pytest.approx(1000.0 * 2 * half.sloshing_mass[0], rel=1e-12)
    assert float(ds.natural_frequency) == pytest.approx(np.sqrt(G * half.kappa[0]), rel=1e-12)


def test_the_modes_file_of_a_circular_tank_is_the_conformal_theory():
    tank = Tank(0.3, 1.0, 1000.0)
    ours = section_theory.tank_theory_dataset([0.5], tank, n_modes=2, resolution=4, section_resolution=32)
    xr.testing.assert_identical(ours, modes.theory_dataset([0.5], tank, n_modes=2, resolution=4))


def test_the_modes_file_of_another_section_is_the_section_theory():
    tank = Tank(0.3, 1.0, 1000.0, shape="elliptical", width=0.76, height=0.47)
    ours = section_theory.tank_theory_dataset([0.5], tank, n_modes=1, resolution=4, section_resolution=32)
    xr.testing.assert_identical(ours, section_theory.theory_dataset([0.5], tank, n_modes=1, resolution=32))
    assert ours.attrs["section_shape"] == "elliptical"
