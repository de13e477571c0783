"""Draining tank: zero flow is the fixed-fill simulation, mass is conserved, slow drains are quasi-static."""

import numpy as np
import pytest

from sloshride import config
from sloshride.stages import drain, extraction, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar, road, simulate

TANK = Tank(radius=0.3, length=1.0, density=1000.0)
VEHICLE = halfcar.VehicleParameters.from_config()
PARAMS = extraction.table4_parameters(extraction.paper_table("data/paper/table4_equivalent.csv"), tank=TANK, attrs={})
DT = 2e-3
#: The half-car settings a drain takes from config `halfcar` (the schema's defaults).
HALFCAR = {k: config.defaults("halfcar")[k] for k in ("hold", "gravity_roll_stiffness", "tyre_contact",
                                                       "fixed_liquid_inertia")}


def tracks(duration, seed=5):
    return road.two_track_profiles("E", 1.4, duration, DT, seed, track_width=VEHICLE.track_width)


def test_zero_flow_reproduces_fixed_fill_simulation():
    u = tracks(12.0)
    h = drain.simulate_drain(PARAMS, method="paper_table4", tank=TANK, vehicle=VEHICLE, tracks=u, dt=DT,
                             initial_fill=0.5, flow_rate=0.0, segment=1.0, **HALFCAR)
    p = ride.select_parameters(PARAMS, method="paper_table4", fills=[0.5], tank=TANK, allow_flagged=True, source="t")
    system = halfcar.build_system(VEHICLE, ride.liquid_at(TANK, 0.5, p.isel(fill=0)), slosh=True)
    ref = simulate.simulate([system], u[None], DT, outputs=list(ride.HISTORIES))
    for name in ride.HISTORIES:
        scale = max(np.abs(ref[name][0]).max(), 1e-30)
        # segments restart the exact recursion from the carried state: only round-off differs
        np.testing.assert_allclose(h[name].values, ref[name][0], atol=1e-9 * scale, err_msg=name)


def test_mass_conservation():
    time = np.linspace(0, 300, 301)
    fill = drain.fill_history(time, tank=TANK, initial_fill=0.9, flow_rate=40.0)
    lost = TANK.liquid_mass(fill[0]) - TANK.liquid_mass(fill[-1])
    assert lost == pytest.approx(1000.0 * 40.0 / 60e3 * 300.0, rel=1e-10)
    assert drain.pass_duration(tank=TANK, initial_fill=0.9, final_fill=0.1, flow_rate=25.0) == pytest.approx(
        (TANK.liquid_mass(0.9) - TANK.liquid_mass(0.1)) / (1000.0 * 25.0 / 60e3))


def test_slow_drain_matches_frozen_fill_window_by_window():
    u = tracks(40.0)
    # 0.5 -> 0.49 over 40 s: the mass changes 0.9 %, the parameters less than 2 %
    flow = (TANK.liquid_mass(0.5) - TANK.liquid_mass(0.49)) / 1000.0 / 40.0 * 60e3
    h = drain.simulate_drain(PARAMS, method="paper_table4", tank=TANK, vehicle=VEHICLE, tracks=u, dt=DT,
                             initial_fill=0.5, flow_rate=float(flow), segment=0.5, **HALFCAR)
    w = drain.window_metrics(h, window=10.0)
    f = drain.frozen_window_metrics(PARAMS, method="paper_table4", tank=TANK, vehicle=VEHICLE, tracks=u, dt=DT,
                                    windows=w, **HALFCAR)
    for name in drain.WINDOW_METRICS:
        # within a 10 s window the instantaneous mass departs from the window mean by at most 0.12 %;
        # indicators move at most in proportion (measured: <= 0.24 %, the LTR peak), so 1 % must hold
        np.testing.assert_allclose(w[name].values, f[name].values, rtol=0.01, err_msg=name)


def test_segment_halving_converges():
    u = tracks(20.0)
    runs = [drain.simulate_drain(PARAMS, method="paper_table4", tank=TANK, vehicle=VEHICLE, tracks=u, dt=DT,
                                 initial_fill=0.6, flow_rate=300.0, segment=s, **HALFCAR) for s in (2.0, 1.0, 0.5)]
    e1 = np.abs(runs[0].roll_angle - runs[2].roll_angle).max()
    e2 = np.abs(runs[1].roll_angle - runs[2].roll_angle).max()
    assert e2 < 0.7 * e1  # first order in the segment length: halving it about halves the error


def test_leaving_the_identified_range_names_time_and_fill():
    with pytest.raises(ValueError,
                       match=r"the fill 0\.0\d+ at t = .* s leaves the identified range \[0\.100, 0\.900\]"):
        drain.simulate_drain(PARAMS, method="paper_table4", tank=TANK, vehicle=VEHICLE, tracks=tracks(60.0), dt=DT,
                             initial_fill=0.12, flow_rate=10.0, segment=1.0, **HALFCAR)
    with pytest.raises(ValueError, match="runs dry"):
        drain.fill_history(np.array([0.0, 1e4]), tank=TANK, initial_fill=0.2, flow_rate=60.0)


def test_fast_drain_positions_are_continuous_in_absolute_terms():
    # On a flat road the total tyre load k_t x (absolute tyre compression) is a function of the absolute
    # positions. At 250 L/min the liquid mass falls 4.2 kg per 1 s segment, so each boundary moves the static
    # tyre load by ~20 N; the histories are deviations from the current segment's equilibrium, so only the
    # equilibrium shift added at the boundary keeps static + dynamic load continuous there. Continuity test:
    # the load at the boundary sample against its linear extrapolation from the two samples before
    # (error ~ (omega dt)^2 x amplitude, well below 0.1 N here, measured).
    dt, duration, segment = 1e-3, 8.0, 1.0
    flat = np.zeros((2, round(duration / dt) + 1))
    h = drain.simulate_drain(PARAMS, method="paper_table4", tank=TANK, vehicle=VEHICLE, tracks=flat, dt=dt,
                             initial_fill=0.6, flow_rate=250.0, segment=segment, **HALFCAR)
    total = h.static_tyre_load.values + h.tyre_load_dynamic_left.values
    steps = round(segment / dt)
    boundaries = np.arange(steps, flat.shape[1] - 1, steps)
    assert boundaries.size == 7
    shift = h.static_tyre_load.values[boundaries] - h.static_tyre_load.values[boundaries - 1]
    assert np.all(np.abs(shift) > 15.0)  # the equilibrium does move at every boundary
    jump = total[boundaries] - (2 * total[boundaries - 1] - total[boundaries - 2])
    assert np.all(np.abs(jump) < 0.01 * np.abs(shift)), (jump, shift)
    # and the body starts from rest at the first segment's equilibrium: no motion before the first boundary
    assert np.abs(h.tyre_load_dynamic_left.values[:steps]).max() < 1e-9
