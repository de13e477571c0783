"""Half-car stage assembly: parameter selection, interpolation, scenario grid and metrics."""

import numpy as np
import pytest

from sloshride import config
from sloshride.slosh import equivalent
from sloshride.stages import extraction, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar, road

TANK = Tank(radius=0.3, length=1.0, density=1000.0)
ROADS = {"bump": {"type": "bump", "shape": "cosine", "height": 0.05, "length": 0.5, "left_start": 0.5,
                  "right_start": 1.0},
         "same": {"type": "iso8608", "class": "E", "seed": 3, "coherence": 1.0}}


def table4():
    return extraction.table4_parameters(extraction.paper_table("data/paper/table4_equivalent.csv"), tank=TANK, attrs={})


def test_interpolation_reproduces_identified_fills_and_flags_the_rest():
    params = table4()
    out = equivalent.interpolate(params, "paper_table4", [0.3, 0.35], TANK.liquid_mass([0.3, 0.35]))
    assert float(out.natural_frequency[0]) == pytest.approx(float(params.natural_frequency.sel(fill=0.3)[0]))
    assert list(out.interpolated.values) == [0, 1]
    w = params.natural_frequency.sel({"identification": "paper_table4"})
    # PCHIP is monotone between data: the value lies between its neighbours
    lo, hi = sorted([float(w.sel(fill=0.3)), float(w.sel(fill=0.4))])
    assert lo <= float(out.natural_frequency[1]) <= hi
    # consistency of the recomputed set
    assert float(out.stiffness[1]) == pytest.approx(float(out.sloshing_mass[1] * out.natural_frequency[1] ** 2))


def test_outside_identified_range_is_an_error():
    with pytest.raises(ValueError, match="fill 0.95 is outside the identified range"):
        equivalent.interpolate(table4(), "paper_table4", [0.95], TANK.liquid_mass([0.95]))


def test_flagged_parameters_are_refused_unless_allowed():
    with pytest.raises(ValueError, match=r"flagged and allow_flagged is false: fill 0.100: h1 = 1.54 m"):
        ride.select_parameters(table4(), method="paper_table4", fills=[0.1], tank=TANK, allow_flagged=False,
                               source="paper_table4")
    p = ride.select_parameters(table4(), method="paper_table4", fills=[0.1, 0.4], tank=TANK, allow_flagged=True,
                               source="paper_table4")
    assert list(p.flagged_source.values) == [1, 0]
    with pytest.raises(ValueError, match="available: \\['paper_table4'\\]"):
        ride.select_parameters(table4(), method="constrained", fills=[0.4], tank=TANK, allow_flagged=True, source="x")


@pytest.fixture(scope="module")
def stage():
    p = ride.select_parameters(table4(), method="paper_table4", fills=[0.4, 0.5], tank=TANK, allow_flagged=True,
                               source="paper_table4")
    h = ride.simulate_stage(p, tank=TANK, vehicle=halfcar.VehicleParameters.from_config(), roads=ROADS, duration=20.0,
                            dt=2e-3, hold="foh", gravity_roll_stiffness=True, attrs={},
                            **{k: config.defaults("halfcar")[k] for k in ("tyre_contact", "fixed_liquid_inertia")})
    return h, ride.metrics_dataset(h, roads=ROADS, speed=1.4, settle_band=0.05)


def test_dims_units_and_symmetry(stage):
    h, _m = stage
    assert h.body_acceleration.dims == ("fill", "road", "slosh", "time")
    assert h.time.attrs["units"] == "s" and h.roll_angle.attrs["units"] == "rad"
    # identical left and right tracks: no roll, no slosh, LTR = 0
    same = h.sel(road="same")
    assert np.abs(same.roll_angle).max() < 1e-12
    assert np.abs(same.slosh_displacement).max() < 1e-12
    assert np.abs(same.load_transfer_ratio).max() < 1e-12
    # slosh off: no slosh displacement anywhere
    assert np.abs(h.slosh_displacement.sel(slosh=0)).max() == 0


def test_metrics_and_their_slosh_change(stage):
    h, m = stage
    assert m.load_transfer_ratio_peak.dims == ("fill", "road", "slosh")
    rms = m.roll_angle_rms.sel(road="bump")
    np.testing.assert_allclose(rms, np.sqrt((h.roll_angle.sel(road="bump") ** 2).mean("time")))
    change = m.roll_angle_rms_slosh_change.sel(road="bump")
    np.testing.assert_allclose(change, rms.sel(slosh=1) / rms.sel(slosh=0) - 1)
    assert np.isfinite(m.roll_settling_time.sel(road="bump")).all()  # settles within the 20 s record
    assert np.isnan(m.roll_settling_time.sel(road="same")).all()
    # heave does not couple to the lateral slosh in the linear model: vertical acceleration is unchanged
    acc = h.body_acceleration.sel(road="bump")
    np.testing.assert_allclose(acc.sel(slosh=0), acc.sel(slosh=1), atol=1e-9)


def test_road_tracks_pass_the_track_width_to_the_isotropic_road():
    # the isotropic tracks' coherence depends on the track width: the stage must hand over the vehicle's own
    spec = {"type": "iso8608", "class": "E", "seed": 3, "coherence": "isotropic"}
    got = ride.road_tracks(spec, name="rough", speed=10.0, duration=2.0, dt=1e-3, track_width=1.5)
    want = road.two_track_profiles("E", 10.0, 2.0, 1e-3, 3, coherence="isotropic", track_width=1.5)
    np.testing.assert_array_equal(got, want)
