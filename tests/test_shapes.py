"""The shape comparison stage (sloshride.stages.shapes)."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from sloshride import GRAVITY, config, config_checks
from sloshride.slosh import equivalent
from sloshride.stages import expected, extraction, ride, rollover, shapes
from sloshride.tank import Tank
from sloshride.theory import modes
from sloshride.vehicle import halfcar
from sloshride.vehicle import rollover as statics

SECTIONS = config.defaults("shapes")["sections"]
TANK = Tank(**config.defaults("tank"))
ROAD = {"type": "iso8608", "class": "E", "seed": 8608, "coherence": "isotropic"}  # config.yaml's iso_E
CAR = shapes.HalfCar(halfcar.VehicleParameters.from_config(), "iso_E", ROAD, gravity_roll_stiffness=True,
                     fixed_liquid_inertia="point_mass")
FILLS = [0.25, 0.5, 0.75]


@pytest.fixture(scope="module")
def circle():
    """The comparison of the circle alone at the block's fills."""
    return shapes.comparison({"circular": SECTIONS["circular"]}, TANK, FILLS, resolution=48, gravity=modes.GRAVITY,
                             viscosity=1e-6, car=CAR)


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
                           resolution=48, gravity=modes.GRAVITY, viscosity=1e-6, car=CAR)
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
    # the central wall halves each chamber's surface: a lower liquid shift, so a higher threshold
    assert split.static_rollover_threshold > whole.static_rollover_threshold
    assert "class E, isotropic tracks) at 1.4 m/s" in ds.roll_angle_rms_slosh_change.attrs["long_name"]


def test_circular_threshold_is_the_rollover_stages_exact_model(circle):
    """The same function, vehicle and tank (the equal-area circle is the tank's circle, radius 0.3 exactly)."""
    stage = rollover.static_thresholds(TANK, CAR.vehicle, FILLS, {}, [])
    np.testing.assert_array_equal(circle.static_rollover_threshold.sel(shape="circular"),
                                  stage.static_rollover_threshold.sel(liquid_model="exact"))


def test_rectangle_threshold_with_the_trapezoid_centroid():
    """A W x H rectangle at depth h: the section's exact shift through the whole threshold against the closed-form
    trapezoid centroid y = tan(a) W^2 / (12 h), z = h/2 + tan(a)^2 W^2 / (24 h) (free surface on the side walls)."""
    width, height = 0.6, 0.6
    rect = Tank(0.3, 1.0, 1000.0, shape="polygon", vertices=[[-0.3, 0.0], [0.3, 0.0], [0.3, 0.6], [-0.3, 0.6]])
    for fill in (0.4, 0.5, 0.6):
        h = fill * height
        m = float(rect.liquid_mass(fill))
        assert m == pytest.approx(1000.0 * width * h, rel=1e-14)

        def trapezoid(gy, gz, h=h, m=m):
            t = gy / gz
            return ((m, t * width**2 / (12 * h), h / 2 + t**2 * width**2 / (24 * h)),)
        closed = statics.Liquid("exact", m, trapezoid)
        srt = shapes.static_threshold(rect, fill, CAR)
        tilt = statics.equilibrium(CAR.vehicle, closed, lateral=srt * GRAVITY).liquid_tilt
        assert abs(np.tan(tilt)) * width / 2 < min(h, height - h)  # the surface stays on the side walls
        # both thresholds are roots to ROOT_XTOL (g) of loads that agree to rounding (centroid levels by Brent's
        # method to rounding): they differ by at most a few ROOT_XTOL
        assert srt == pytest.approx(statics.static_rollover_threshold(CAR.vehicle, closed), rel=0,
                                    abs=4 * statics.ROOT_XTOL)
        # and the rectangle's liquid shift costs threshold against the frozen liquid
        assert srt < statics.static_rollover_threshold(CAR.vehicle, statics.liquid_model("rigid", rect, fill))


def theory_source(fills):
    """The `theory` parameter source as the pipeline makes it (workflow/scripts/theory_parameters.py with the
    schema's theory settings) and selects it for the half-car (ride.select_parameters)."""
    s = config.defaults("theory")
    p = modes.first_mode_parameters(fills, TANK, resolution=s["resolution"], viscosity=s["viscosity"])
    rows = []
    for fill in p.fill.values:
        values = {k: float(p[k].sel(fill=fill)) for k in equivalent.PARAMETERS}
        rows.append((values, {}, equivalent.physical_flags(values, float(TANK.liquid_mass(fill)), 2 * TANK.radius)))
    table = extraction.assemble_parameters({"theory": rows}, p.fill.values, tank=TANK, attrs={})
    return ride.select_parameters(table, method="theory", fills=fills, tank=TANK, allow_flagged=False,
                                  source="theory")


def test_circular_roll_change_is_the_expected_stages_theory_value(circle):
    """Same road (class E, isotropic, 1.4 m/s), vehicle and settings as config.yaml's expected stage."""
    p = theory_source(FILLS)
    stage = expected.expected_dataset(p, tank=TANK, vehicle=CAR.vehicle, roads={"iso_E": ROAD}, duration=300.0,
                                      gravity_roll_stiffness=True, fixed_liquid_inertia="point_mass", attrs={})
    for fill in FILLS:
        # the same functions on the same parameters: the same number
        assert shapes.roll_slosh_change(p, fill, TANK, CAR) == float(
            stage.roll_angle_rms_slosh_change.sel(road="iso_E", fill=fill))
    # the comparison's circle: the section FEM's parameters (not the conformal FEM's): they agree to <= 2.5e-6
    # (docs/model/sections.md, accuracy table: omega1, m1, h1, zeta); the r.m.s. ratio on/off moves by at most
    # its O(1) sensitivity times each: 4 x 2.5e-6 = 1e-5 (the quadrature's 1e-6 is common to both, same poles)
    np.testing.assert_allclose(circle.roll_angle_rms_slosh_change.sel(shape="circular"),
                               stage.roll_angle_rms_slosh_change.sel(road="iso_E"), rtol=0, atol=1e-5)


def test_road_must_be_an_iso_road():
    cfg = {"shapes": {"road": "bump"}, "roads": {"bump": {"type": "bump"}, "iso_E": ROAD}}
    (problem,) = shapes.config_problems(cfg, "config.yaml")
    assert "shapes.road = 'bump'" in problem and "allowed: iso_E" in problem
    assert shapes.config_problems({"shapes": {"road": "iso_E"}, "roads": cfg["roads"]}, "c") == []


def _parameters(fills, omega, m1, usable, dataset="cfd_x") -> xr.Dataset:
    """A results/parameters/<dataset>.nc-like Dataset (two methods) with known constrained values."""
    n = len(fills)
    liquid = np.array([float(TANK.liquid_mass(f)) for f in fills])
    return xr.Dataset(
        {"natural_frequency": (("identification", "fill"), [np.full(n, 99.0), omega]),
         "sloshing_mass": (("identification", "fill"), [np.full(n, 99.0), m1]),
         "usable": (("identification", "fill"), np.array([np.ones(n), usable], dtype=np.int8)),
         "liquid_mass": ("fill", liquid)},
        coords={"identification": ["paper", "constrained"], "fill": list(fills)},
        attrs={"dataset": dataset, "data_provenance": "cfd"})


def test_cfd_columns_sit_at_their_shape_and_fill(circle):
    # the dataset has 0.5 and 0.75 of the comparison's fills (0.75 flagged) and a fill the comparison lacks
    params = _parameters([0.3, 0.5, 0.75], omega=[1.0, 2.0, 3.0], m1=[10.0, 20.0, 30.0], usable=[1, 1, 0])
    ds = shapes.with_cfd(circle, {"circular": params})
    w, frac = ds.cfd_natural_frequency.sel(shape="circular"), ds.cfd_sloshing_mass_fraction.sel(shape="circular")
    np.testing.assert_array_equal(np.isnan(w.values), [True, False, True])  # 0.25: none; 0.75: not usable
    assert float(w.sel(fill=0.5)) == 2.0  # the constrained method's value, not the paper method's
    assert float(frac.sel(fill=0.5)) == pytest.approx(20.0 / float(TANK.liquid_mass(0.5)), rel=1e-15)
    assert ds.cfd_natural_frequency.attrs["units"] == "rad/s"
    assert '"dataset": "cfd_x"' in ds.attrs["cfd_datasets"] and '"method": "constrained"' in ds.attrs["cfd_datasets"]
    # without CFD the columns are all NaN
    assert np.isnan(shapes.with_cfd(circle, {}).cfd_natural_frequency).all()


def test_cfd_dataset_must_have_the_compared_section():
    cfg = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
    cfg["shapes"]["cfd"] = {"elliptical": "openfoam"}
    with pytest.raises(config.ConfigError, match=r"shapes\.cfd\.elliptical = 'openfoam': the dataset's tank section "
                                                 r"\(datasets\.openfoam\.section = None\) is not the compared "
                                                 r"section 'elliptical'"):
        config_checks.validate(cfg, config.load_schema())
    cfg["shapes"]["cfd"] = {"oval": "openfoam"}
    with pytest.raises(config.ConfigError, match=r"shapes\.cfd\.oval: 'oval' is not a key of shapes\.sections"):
        config_checks.validate(cfg, config.load_schema())
    cfg["shapes"]["cfd"] = {}
    cfg["dataset"] = "openfoam_elliptical"
    with pytest.raises(config.ConfigError, match=r"datasets\.openfoam_elliptical\.section = 'elliptical' is not the "
                                                 r"section of `tank` \(shape 'circular'\)"):
        config_checks.validate(cfg, config.load_schema())
    # the circle of shapes.sections is the tank's own section (equal area): the openfoam dataset is its CFD
    tank = Tank(**cfg["tank"])
    assert shapes.same_section(tank.with_section(SECTIONS["circular"]), tank)
    assert not shapes.same_section(tank.with_section(SECTIONS["elliptical"]), tank)
