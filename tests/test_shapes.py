"""The shape comparison stage (sloshride.stages.shapes)."""

import numpy as np
import pytest

from sloshride import config
from sloshride.stages import shapes
from sloshride.tank import Tank
from sloshride.theory import modes

SECTIONS = config.defaults("shapes")["sections"]
TANK = Tank(**config.defaults("tank"))


def test_entries_are_scaled_to_the_tank_area():
    tanks = shapes.section_tanks(SECTIONS, TANK)
    assert list(tanks) == ["circular", "elliptical", "rounded_rectangle", "circular_compartments"]
    for t in tanks.values():
        assert t.section.area == pytest.approx(np.pi * TANK.radius**2, rel=1e-14)
    e = tanks["elliptical"].section
    assert np.ptp(e.extent(0)) / e.height == pytest.approx(1.6, rel=1e-14)
    assert tanks["circular_compartments"].section.compartments == (0.0,)
    assert tanks["circular"].circular and tanks["circular"].radius == pytest.approx(TANK.radius, rel=1e-15)


def test_comparison_dataset():
    ds = shapes.comparison({k: SECTIONS[k] for k in ("circular", "circular_compartments")}, TANK, [0.5],
                           resolution=48, gravity=modes.GRAVITY, viscosity=1e-6)
    assert ds.natural_frequency.dims == ("shape", "fill")
    for name, var in ds.data_vars.items():
        assert var.attrs["units"] and var.attrs["long_name"], name
    circle = modes.first_mode_parameters([0.5], TANK)
    assert float(ds.natural_frequency.sel(shape="circular", fill=0.5)) == pytest.approx(
        float(circle.natural_frequency[0]), rel=1e-5)
    assert float(ds.sloshing_mass_fraction.sel(shape="circular", fill=0.5)) == pytest.approx(
        float(circle.sloshing_mass[0] / TANK.liquid_mass(0.5)), rel=2e-4)
    # a central wall: two half-circles, each narrower, so a higher frequency and a smaller sloshing mass
    split = ds.sel(shape="circular_compartments", fill=0.5)
    whole = ds.sel(shape="circular", fill=0.5)
    assert split.natural_frequency > whole.natural_frequency
    assert split.sloshing_mass_fraction < whole.sloshing_mass_fraction
    assert float(split.liquid_mass) == pytest.approx(float(whole.liquid_mass), rel=1e-14)
