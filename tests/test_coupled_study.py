"""The coupled study's records and models (sloshride.stages.coupled_study) against a stand-in fluid, no OpenFOAM.

References independent of the code under test: the monolithic slosh-on half-car
(`simulate.simulate`, its own block algorithm and output matrices) for the
half-car driven by a fluid that *is* the equivalent model; the same for the
load transfer ratio of the frozen liquid.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from conftest import circular_wall_liquid

from sloshride import GRAVITY as G
from sloshride.coupling.fluids import EquivalentFluid, read_motion_table
from sloshride.coupling.loads import LiquidLoads
from sloshride.stages.coupled_study import (
    case_coupling,
    case_input,
    case_road,
    check_cases,
    compare_loads,
    largest_roll_window,
    load_comparison,
    ramped_window,
    ride_models,
    run_cfd_case,
)
from sloshride.tank import Tank
from sloshride.vehicle import road as roads
from sloshride.vehicle import simulate as sim
from sloshride.vehicle.halfcar import LiquidParameters, VehicleParameters, build_system

TANK = Tank(0.3, 1.0, 1000.0)
VEHICLE = VehicleParameters.from_config()
DT = 0.002


def liquid(fill: float, *, share: float = 0.5, omega: float = 6.0, xi: float = 0.05) -> LiquidParameters:
    return circular_wall_liquid(TANK, fill, share=share, omega=omega, xi=xi)


def bump(duration: float = 4.0) -> np.ndarray:
    t = roads.time_grid(duration, DT)
    return roads.two_track_bump(t, speed=1.4, height=0.05, length=0.5, left_start=1.0, right_start=1.5,
                                shape="cosine")


#: Fixed-part inertia of the stand-ins and of the motion-source half-car here (that of the committed CFD runs).
INERTIA = "proportional"


class Stand:
    """A "CFD" that is an equivalent model (optionally with another fixed-part inertia); records runs."""

    def __init__(self, lq: LiquidParameters, fixed_inertia: float | None = None):
        self.fluid, self.runs = EquivalentFluid(lq, fixed_inertia=fixed_inertia, fixed_liquid_inertia=INERTIA), []

    def __call__(self, motion):
        self.runs.append({"wall_time": 0.5})
        return self.fluid(motion)


def _case(lq, fluid, *, max_iterations=8, checkpoint=None):
    on = build_system(VEHICLE, lq, slosh=True, fixed_liquid_inertia=INERTIA)
    ds = run_cfd_case(fluid, on, bump(), DT, case="bump/fill_0.500", max_iterations=max_iterations, tolerance=0.01,
                      relaxation=1.0, scheme="aitken", attrs={"fill": lq.fill, "road": "bump"}, checkpoint=checkpoint)
    return on, ds


def test_equivalent_fluid_case_is_the_monolithic_halfcar():
    lq = liquid(0.5)
    on, ds = _case(lq, Stand(lq))
    assert ds.attrs["status"] == "converged" and ds.sizes["iteration"] == 1
    ref = sim.simulate(on, bump()[None], DT, outputs=["roll_angle", "load_transfer_ratio"])
    models = ride_models(ds, VEHICLE, {"theory": lq}, DT, G, INERTIA)
    for name in ("one_way_cfd", "coupled_cfd", "theory"):
        roll = models[name]["roll_angle"]
        assert np.sqrt(np.mean((roll - ref["roll_angle"][0]) ** 2) / np.mean(ref["roll_angle"][0] ** 2)) < 1e-4
        np.testing.assert_allclose(models[name]["load_transfer_ratio"], ref["load_transfer_ratio"][0],
                                   atol=1e-4 * np.max(np.abs(ref["load_transfer_ratio"][0])))
    # the motion the CFD saw is the slosh-on half-car's (iteration 1 = the one-way check), up to the first-order
    # hold of the loads against the monolithic block algorithm (O(dt^2), docs/model/coupled.md: ~1e-5 at 2 ms)
    peak = np.max(np.abs(ref["roll_angle"][0]))
    np.testing.assert_allclose(ds.roll_angle.sel(iteration=1), ref["roll_angle"][0], rtol=0, atol=1e-4 * peak)


def test_frozen_ltr_from_states_matches_the_output_matrices():
    lq = liquid(0.3)
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    off = build_system(VEHICLE, lq, slosh=False)
    ref = sim.simulate(off, bump()[None], DT, outputs=["roll_angle", "load_transfer_ratio"])
    frozen = ride_models(ds, VEHICLE, {"theory": lq}, DT, G)["frozen"]
    np.testing.assert_allclose(frozen["load_transfer_ratio"], ref["load_transfer_ratio"][0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(frozen["roll_angle"], ref["roll_angle"][0], rtol=0, atol=1e-9)
    # frozen liquid: tank moment = (C3) m h_c g theta - J theta''
    assert np.max(np.abs(frozen["tank_moment"])) > 0


def test_one_way_comparison_of_the_model_with_itself_and_with_another_inertia():
    lq = liquid(0.5)
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    same = load_comparison(ds, {"theory": lq}, period=1.0, g=G, fixed_liquid_inertia=INERTIA)["theory"]
    for load in ("lateral_force", "roll_moment"):
        assert same[load]["nrmse"] < 1e-9 and same[load]["lag"] == 0.0
    other = LiquidParameters.from_tank(TANK, 0.5, sloshing_mass=lq.sloshing_mass, stiffness=lq.stiffness * 1.3,
                                       damping=lq.damping, fixed_height=lq.fixed_height,
                                       sloshing_height=lq.sloshing_height)
    differ = load_comparison(ds, {"theory": lq, "stiffer": other}, period=1.0, g=G,
                             fixed_liquid_inertia=INERTIA)["stiffer"]
    assert differ["lateral_force"]["nrmse"] > 0.01
    # the point-mass model's sloshing part carries its inertia defect -(m0 h0^2 - (m0/m) J) theta'': the moment
    # differs from the proportional stand-in's, the lateral force (no inertia in it) does not
    point = load_comparison(ds, {"theory": lq}, period=1.0, g=G, fixed_liquid_inertia="point_mass")["theory"]
    assert point["lateral_force"]["nrmse"] < 1e-9 and point["roll_moment"]["nrmse"] > 0.01


def test_a_case_that_does_not_converge_is_kept_and_named(tmp_path):
    lq = liquid(0.9, share=0.2)
    fluid = Stand(lq, fixed_inertia=0.6 * lq.rigid_roll_inertia)  # the CFD's missing spin inertia
    _, one = _case(lq, fluid, max_iterations=1, checkpoint=tmp_path / "partial.nc")
    assert one.attrs["status"] == "one_way" and one.sizes["iteration"] == 1
    assert one.roll_residual.item() > 0.01
    partial = xr.open_dataset(tmp_path / "partial.nc")
    assert partial.attrs["status"] == "incomplete" and partial.sizes["iteration"] == 1
    _, two = _case(lq, Stand(lq, fixed_inertia=0.6 * lq.rigid_roll_inertia), max_iterations=2)
    assert two.attrs["status"] == "not_converged" and "bump/fill_0.500" in two.attrs["message"]
    assert two.sizes["iteration"] == 2 and np.all(np.isfinite(two.roll_residual))
    _, conv = _case(lq, Stand(lq, fixed_inertia=0.6 * lq.rigid_roll_inertia), max_iterations=10)
    assert conv.attrs["status"] == "converged" and conv.roll_residual.values[-1] < 0.01


def test_bump_case_road_and_window():
    lq = liquid(0.5)
    on = build_system(VEHICLE, lq, slosh=True)
    tracks = bump(6.0)
    u, t0 = case_road(tracks, on, road_type="bump", dt=DT, window=3.0, ramp=0.5, bump_duration=4.0)
    assert t0 == 0.0 and u.shape == (2, round(4.0 / DT) + 1)
    u, t0 = case_road(tracks, on, road_type="iso8608", dt=DT, window=3.0, ramp=0.5, bump_duration=4.0)
    assert u.shape == (2, round(3.0 / DT) + 1) and np.all(u[:, 0] == 0.0)
    with pytest.raises(ValueError, match="coupled.bump_duration"):
        case_road(tracks, on, road_type="bump", dt=DT, window=3.0, ramp=0.5, bump_duration=60.0)


def test_read_motion_table_rejects_a_bad_file(tmp_path):
    path = tmp_path / "acceleration.dat"
    path.write_text("2\n(\n(0 ((0 1 2) (0 0 0) (0 0 0)))\n)\n")
    with pytest.raises(ValueError, match="expected 2 rows of 10 numbers"):
        read_motion_table(path)


def test_stage_datasets_name_every_model_and_the_reference_errors():
    from sloshride.stages.coupled_study import coupled_stage
    lq = liquid(0.5)
    _, ds = _case(lq, Stand(lq))
    ds.attrs["data_provenance"] = "stand-in (equivalent model), not CFD"
    ride, metrics = coupled_stage({(0.5, "bump"): ds}, VEHICLE, {0.5: {"theory": lq}}, dt=DT, g=G, settings={},
                                  fixed_liquid_inertia=INERTIA)
    assert list(ride.model.values) == ["frozen", "theory", "theory_point_mass", "one_way_cfd", "coupled_cfd"]
    assert ride.attrs["fixed_liquid_inertia"] == INERTIA and metrics.attrs["fixed_liquid_inertia"] == INERTIA
    assert ride.attrs["motion_fixed_liquid_inertia"] == "proportional"  # the case records none: the old model
    for var in ("roll_angle", "load_transfer_ratio", "tank_lateral_force", "tank_moment"):
        assert ride[var].dims == ("model", "fill", "road", "time") and "units" in ride[var].attrs
    assert ride.convergence.dims == ("fill", "road", "iteration")
    err = metrics.roll_rms_error.sel(fill=0.5, road="bump")
    assert err.sel(model="coupled_cfd", reference="coupled_cfd") == 0.0
    assert abs(float(err.sel(model="theory", reference="coupled_cfd"))) < 1e-4  # the stand-in is the theory model
    assert abs(float(err.sel(model="frozen", reference="coupled_cfd"))) > 1e-3
    assert abs(float(err.sel(model="theory_point_mass", reference="coupled_cfd"))) > 1e-3  # the other option
    assert "stand-in" in metrics.attrs["data_provenance"]


def test_closing_an_interrupted_case_recomputes_the_loop_residuals():
    from sloshride.stages.coupled_study import close_interrupted
    lq = liquid(0.9, share=0.2)
    _, ds = _case(lq, Stand(lq, fixed_inertia=0.6 * lq.rigid_roll_inertia), max_iterations=3)
    ds.attrs.update(case="bump/fill_0.900", tolerance=0.01)
    closed = close_interrupted(ds.drop_vars(["roll_residual", "roll_change"]), lq, VEHICLE, dt=DT, reason="time box")
    np.testing.assert_allclose(closed.roll_residual, ds.roll_residual, rtol=1e-9)
    np.testing.assert_allclose(closed.roll_change[1:], ds.roll_change[1:], rtol=1e-9)
    assert closed.attrs["status"] == "not_converged" and "time box" in closed.attrs["message"]


def test_case_coupling_takes_the_override_then_the_block():
    block = {"two_way": ["bump/fill_0.500", "iso_E/fill_0.900"], "max_iterations": 8, "relaxation": 1.0,
             "scheme": "aitken", "case_overrides": {"bump/fill_0.500": {"scheme": "constant", "relaxation": 0.4}}}
    assert case_coupling(block, "bump/fill_0.500") == {"max_iterations": 8, "relaxation": 0.4, "scheme": "constant"}
    assert case_coupling(block, "iso_E/fill_0.900") == {"max_iterations": 8, "relaxation": 1.0, "scheme": "aitken"}
    assert case_coupling(block, "iso_E/fill_0.100")["max_iterations"] == 1  # not two-way: the one-way check


def test_a_tank_above_the_roll_axis_is_refused_naming_the_key():
    # the CFD rolls the tank about its bottom O: a roll axis below it is not this study's model
    lq, raised = liquid(0.5), VehicleParameters.from_config(tank_height=0.2)
    message = r"halfcar.vehicle.tank_height = 0.2 m is not supported by the coupled .*allowed: 0"
    with pytest.raises(ValueError, match=message):
        run_cfd_case(Stand(lq), build_system(raised, lq, slosh=True), bump(), DT, case="bump/fill_0.500",
                     max_iterations=1, tolerance=0.01, relaxation=1.0, scheme="aitken", attrs={})
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    with pytest.raises(ValueError, match=message):
        ride_models(ds, raised, {"theory": lq}, DT, G)
    with pytest.raises(ValueError, match=message):
        case_input(lq, raised, road="bump", road_spec={"type": "bump"}, dt=DT, duration=4.0, window=3.0, ramp=0.5,
                   bump_duration=4.0)


# --------------------------------------------------------------------------- cases, windows, load comparison
def test_unconfigured_fill_or_road():
    kw = {"configured_fills": [0.1, 0.5, 0.9], "configured_roads": ["bump", "iso_E"]}
    assert check_cases([0.1, 0.9], ["bump"], **kw) == [(0.1, "bump"), (0.9, "bump")]
    with pytest.raises(ValueError, match=r"coupled.fills\[1\] = 0.35 is not a configured fill \(config key `fills`"):
        check_cases([0.1, 0.35], ["bump"], **kw)
    with pytest.raises(ValueError, match=r"coupled.roads\[0\] = 'iso_X' is not a configured road.*bump, iso_E"):
        check_cases([0.1], ["iso_X"], **kw)


def test_largest_roll_window():
    t = np.arange(0, 30.0, 0.01)
    roll = np.sin(t) * np.exp(-((t - 25.0) ** 2))
    w = largest_roll_window(t, roll, window=10.0)
    assert w.stop - w.start == 1001 and t[w][0] <= t[np.argmax(np.abs(roll))] <= t[w][-1]
    assert w.stop <= t.size
    with pytest.raises(ValueError, match=r"coupled.window=40.0 s is longer than the record"):
        largest_roll_window(t, roll, window=40.0)


def test_ramped_window():
    dt = 0.01
    t = np.arange(0, 20.0, dt)
    tracks = np.stack([0.02 + np.sin(t), 0.01 + np.cos(t)])
    w = ramped_window(tracks, slice(500, 1501), dt=dt, ramp=1.0)
    assert w.shape == (2, 1001)
    np.testing.assert_array_equal(w[:, 0], 0.0)  # flat start
    np.testing.assert_array_equal(w[:, 100:], tracks[:, 600:1501])  # untouched after the ramp
    np.testing.assert_allclose(w[:, 50], 0.5 * tracks[:, 550], rtol=1e-12)  # half-way
    with pytest.raises(ValueError, match=r"coupled.ramp=20.0 s must be positive and shorter than the window"):
        ramped_window(tracks, slice(500, 1501), dt=dt, ramp=20.0)


def test_compare_loads_metrics():
    t = np.arange(0, 5.0, 1e-3)
    ref = LiquidLoads(t, np.sin(2 * np.pi * t), 0 * t, 3 * np.sin(2 * np.pi * t))
    same = compare_loads(t, ref, ref, period=1.0)
    assert same["roll_moment"]["nrmse"] == 0 and same["roll_moment"]["peak_error"] == 0
    assert same["lateral_force"]["lag"] == 0
    late = LiquidLoads(t, np.sin(2 * np.pi * (t - 0.05)), 0 * t, 1.1 * 3 * np.sin(2 * np.pi * (t - 0.05)))
    m = compare_loads(t, late, ref, period=1.0)
    assert m["roll_moment"]["lag"] == pytest.approx(0.05, abs=1e-3)
    assert m["roll_moment"]["peak_error"] == pytest.approx(0.1, rel=1e-3)
