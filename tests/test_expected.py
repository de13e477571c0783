"""Expected random-road indicators stage (sloshride.stages.expected)."""

import numpy as np
import pytest

from sloshride.stages import expected, extraction, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar, spectral

TANK = Tank(radius=0.3, length=1.0, density=1000.0)
VEHICLE = halfcar.VehicleParameters.from_config()
ROADS = {"bump": {"type": "bump", "shape": "cosine", "height": 0.05, "length": 0.5, "left_start": 0.5,
                  "right_start": 1.0},
         "iso_E": {"type": "iso8608", "class": "E", "seed": 3, "coherence": "isotropic"},
         "iso_D_ind": {"type": "iso8608", "class": "D", "seed": 3, "coherence": "independent"}}
COMMON = dict(tank=TANK, vehicle=VEHICLE, gravity_roll_stiffness=True, fixed_liquid_inertia="point_mass", attrs={})


@pytest.fixture(scope="module")
def params():
    table = extraction.table4_parameters(extraction.paper_table("data/paper/table4_equivalent.csv"), tank=TANK,
                                         attrs={})
    return table, ride.select_parameters(table, method="paper_table4", fills=[0.4, 0.5], tank=TANK,
                                         allow_flagged=True, source="paper_table4")


def test_expected_dataset_holds_the_spectral_values(params):
    _, p = params
    ds = expected.expected_dataset(p, roads=ROADS, duration=20.0, **COMMON)
    assert list(ds.road.values) == ["iso_E", "iso_D_ind"]  # the bump has no spectrum
    assert ds.roll_angle_rms.dims == ("fill", "road", "slosh")
    sys_ = expected.systems_at(p, 0.5, **{k: COMMON[k] for k in ("tank", "vehicle", "gravity_roll_stiffness",
                                                                     "fixed_liquid_inertia")})[1]
    one = spectral.expected_indicators(sys_, spectral.TwoTrackRoad("D", VEHICLE.speed, coherence="independent"),
                                       duration=20.0)
    for name, (value, unit, _) in one.items():
        assert float(ds[name].sel(fill=0.5, road="iso_D_ind", slosh=1)) == value, name
        assert ds[name].attrs["units"] == unit
    change = ds.roll_angle_rms.sel(slosh=1) / ds.roll_angle_rms.sel(slosh=0) - 1
    np.testing.assert_array_equal(ds.roll_angle_rms_slosh_change, change)
    assert "tyre_lift_off_left_slosh_change" not in ds and "slosh_displacement_rms_slosh_change" not in ds
    # heave is decoupled from roll in the symmetric car: the lateral slosh cannot change the Wk comfort value (the
    # two rules differ at the resonances of roll and slosh: each r.m.s. within QUADRATURE_RTOL / 2)
    np.testing.assert_allclose(ds.body_acceleration_wk_rms_slosh_change, 0.0, atol=spectral.QUADRATURE_RTOL)
    # the stored PSD integrates (trapezoid over 1 mHz - 20 Hz) to nearly all of the roll variance (the road corner
    # n00 u = 15 mHz: below 1 mHz lies (2 / pi) atan(1 / 15) = 4 % of a Lorentzian)
    area = np.trapezoid(ds.roll_angle_psd, ds.frequency, axis=-1)
    assert np.all(area < ds.roll_angle_rms.values ** 2) and np.all(area > 0.9 * ds.roll_angle_rms.values ** 2)
    with pytest.raises(ValueError, match="no ISO 8608 entry"):
        expected.expected_dataset(p, roads={"bump": ROADS["bump"]}, duration=20.0, **COMMON)


def test_curves_and_grid_fills(params):
    table, _ = params
    fills = expected.grid_fills(table, method="paper_table4", fills=[0.05, 0.35, 0.4, 0.45, 0.95],
                                allow_flagged=False)
    assert fills == [0.4]  # 0.05, 0.95 outside 0.1-0.9; 0.35, 0.45 bracket a flagged fill
    assert expected.grid_fills(table, method="paper_table4", fills=[0.05, 0.35, 0.95], allow_flagged=True) == [0.35]
    p = ride.select_parameters(table, method="paper_table4", fills=[0.4, 0.5], tank=TANK, allow_flagged=True,
                               source="paper_table4")
    curves = expected.curves_dataset(p, roads=ROADS, speeds=[1.4, 3.0], **COMMON)
    assert curves.roll_angle_rms.dims == ("road", "fill", "speed", "slosh")
    assert curves.equivalent_natural_frequency.dims == ("fill",)
    one = expected.curves_dataset(p, roads={"iso_E": ROADS["iso_E"]}, speeds=[1.4], **COMMON)  # one ISO road
    assert one.roll_angle_rms.dims == ("road", "fill", "speed", "slosh") and list(one.road.values) == ["iso_E"]
    ds = expected.expected_dataset(p, roads=ROADS, duration=20.0, **COMMON)
    for name in ("roll_angle_rms", "tyre_load_dynamic_rms", "roll_acceleration_we_rms_slosh_change"):
        np.testing.assert_allclose(curves[name].sel(speed=1.4), ds[name].transpose("road", ...),
                                   rtol=spectral.QUADRATURE_RTOL)


def test_map_fills_leave_out_flagged_brackets(params):
    table, _ = params
    fills = expected.map_fills(table, method="paper_table4", step=0.05, allow_flagged=False)
    assert fills == [0.4]  # Table 4 is usable at 0.4 only: every other bracket holds a flagged fill
    assert expected.map_fills(table, method="paper_table4", step=0.2, allow_flagged=True) == [0.1, 0.3, 0.5, 0.7, 0.9]
