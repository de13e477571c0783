"""CFD check of the dynamic rollover threshold (sloshride.stages.rollover_cfd) and the lateral coupling under it.

References independent of the code under test: the monolithic lateral slosh-on half-car (its own block algorithm)
for the coupling driven by a fluid that *is* the equivalent model; the rollover stage's bisection
(:func:`sloshride.stages.rollover.dynamic_thresholds`) for the thresholds implied by linear scaling; the mirror
image of a manoeuvre. The committed CFD cases are checked against their own records and the solver's limits.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import ROOT, circular_wall_liquid

from sloshride import GRAVITY as G
from sloshride import config
from sloshride.coupling.fluids import EquivalentFluid
from sloshride.coupling.halfcar import simulate_with_loads
from sloshride.coupling.loads import rigid_part, sloshing_part
from sloshride.coupling.schemes import couple
from sloshride.stages import coupled_study as cs
from sloshride.stages import rollover as stage
from sloshride.stages import rollover_cfd as rc
from sloshride.tank import Tank
from sloshride.vehicle import simulate as sim
from sloshride.vehicle.halfcar import LiquidParameters, VehicleParameters, build_system

TANK = Tank(0.3, 1.0, 1000.0)
VEHICLE = VehicleParameters.from_config()
INERTIA = "point_mass"
SETTLE = 2.0


def spec(direction: str = "right") -> dict:
    """The schema's path change (2.5 s sine of a_y), as the config gives it to the stage."""
    return config.with_defaults({"m": {"type": "path_change", "direction": direction}},
                                config.block_schema("manoeuvres"))["m"]


def liquid(fill: float):
    return circular_wall_liquid(TANK, fill, share=0.4, omega=5.5, xi=0.02)


class Stand:
    """A "CFD" that is the equivalent model (the half-car's own fixed-part inertia); records runs."""

    def __init__(self, lq):
        self.fluid, self.runs = EquivalentFluid(lq, fixed_liquid_inertia=INERTIA), []

    def __call__(self, motion):
        self.runs.append({"wall_time": 0.5})
        return self.fluid(motion)


def rel_rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2) / np.mean(b**2)))


def coupled_roll_error(dt: float, fill: float = 0.5) -> float:
    lq = liquid(fill)
    on, u = rc.case_input(lq, VEHICLE, spec(), amplitude=0.2, settle=SETTLE, dt=dt, fixed_liquid_inertia=INERTIA)
    off = build_system(VEHICLE, lq, slosh=False, lateral=True)
    res = couple(off, u, dt, EquivalentFluid(lq, fixed_liquid_inertia=INERTIA), case="lateral", tolerance=1e-10,
                 max_iterations=60, relaxation=1.0, scheme="iqn_ils")
    reference = sim.simulate(on, u[None], dt, outputs=["roll_angle"])["roll_angle"][0]
    return rel_rms(res.solution.motion.roll_angle, reference)


@pytest.mark.parametrize("fill", [0.3, 0.7])
def test_lateral_coupling_converges_to_the_monolithic_halfcar(fill):
    """The loop with a_y in the tank motion reaches the lateral slosh-on half-car (the loads' hold aside)."""
    assert coupled_roll_error(5e-4, fill) < 1e-6  # as for the road inputs (tests/test_coupling.py)


def test_lateral_coupling_error_is_the_time_discretisation():
    """The fixed point differs from the monolithic run by the O(dt^2) holds only: halving dt quarters it."""
    assert 3.6 < coupled_roll_error(2e-3) / coupled_roll_error(1e-3) < 4.4


def test_loads_input_shape_is_checked():
    lq = liquid(0.5)
    off = build_system(VEHICLE, lq, slosh=False, lateral=True)
    with pytest.raises(ValueError, match=r"this system takes \(3, N\): left and right road, a_y"):
        simulate_with_loads(off, np.zeros((2, 10)), 0.01, np.zeros((10, 2)))


def _case(lq, direction="right", *, amplitude=0.2, dt=0.005, max_iterations=1):
    on, u = rc.case_input(lq, VEHICLE, spec(direction), amplitude=amplitude, settle=SETTLE, dt=dt,
                          fixed_liquid_inertia=INERTIA)
    ds = cs.run_cfd_case(Stand(lq), on, u, dt, case=rc.case_key("path_change", lq.fill),
                         max_iterations=max_iterations, tolerance=0.01, relaxation=1.0, scheme="aitken",
                         attrs={"fill": lq.fill, "manoeuvre": "path_change", "amplitude": amplitude})
    return on, u, ds


def test_case_carries_the_lateral_acceleration_into_the_tank_motion():
    lq = liquid(0.5)
    on, u, ds = _case(lq, amplitude=0.25)
    assert np.max(np.abs(ds.lateral_acceleration)) == pytest.approx(0.25 * G, rel=1e-4)  # sampled sine crest
    motion, _ = cs.cfd_sloshing(ds, 1, lq, G)
    np.testing.assert_array_equal(motion.a_y, u[2])
    # the motion the "CFD" saw is the lateral slosh-on half-car's (iteration 1, the one-way check), up to the
    # first-order hold of the loads against the monolithic block algorithm (O(dt^2): 1e-4 of the peak at 5 ms)
    ref = sim.simulate(on, u[None], 0.005, outputs=["roll_angle"])["roll_angle"][0]
    err = np.max(np.abs(ds.roll_angle.sel(iteration=1).values - ref)) / np.max(np.abs(ref))
    assert 0 < err < 1e-3


@pytest.fixture(scope="module")
def stand_in_check():
    """The check of a stand-in "CFD" (the equivalent model) at the frozen liquid's threshold, fills 0.3 and 0.7,
    and the rollover stage's bisection of the same manoeuvre (tolerance 1e-4 g)."""
    dt, tol = 0.005, 1e-4
    lqs = [liquid(f) for f in (0.3, 0.7)]
    thresholds, below, _ = stage.dynamic_thresholds(
        VEHICLE, lqs, {"path_change": spec()}, dt=dt, settle=SETTLE, tolerance=tol, max_amplitude=1.0,
        gravity_roll_stiffness=True, fixed_liquid_inertia=INERTIA)
    cases = {lq.fill: _case(lq, amplitude=float(thresholds[0, i, 0]), dt=dt)[2] for i, lq in enumerate(lqs)}
    ds = rc.check_dataset(cases, VEHICLE, {lq.fill: {"stand": lq} for lq in lqs}, manoeuvre="path_change",
                          source="stand", dt=dt, g=G, settings={}, fixed_liquid_inertia=INERTIA)
    return ds, thresholds[0], below[0], tol


def test_implied_thresholds_lie_in_the_bisection_bracket(stand_in_check):
    """amplitude / peak|LTR| (linear scaling) against the rollover stage's bisection, slosh off and on."""
    ds, hi, lo, tol = stand_in_check
    for slosh, model in enumerate(("frozen", "stand")):
        implied = ds.implied_threshold.sel(model=model).values
        assert np.all(implied >= lo[:, slosh] - 1e-9) and np.all(implied <= hi[:, slosh] + 1e-9)
    assert list(ds.iteration.values) == [1] and ds.convergence.dims == ("fill", "iteration")
    # the frozen liquid at its own threshold: peak |LTR| just at or above 1, by at most the bracket's width
    assert np.all((ds.peak_ltr.sel(model="frozen") >= 1) & (ds.peak_ltr.sel(model="frozen") <= 1 + tol / lo[:, 0]))


def test_a_stand_in_cfd_is_the_equivalent_model(stand_in_check):
    """One-way CFD = the equivalent model when the "CFD" is that model, up to the loads' O(dt^2) hold."""
    ds, *_ = stand_in_check
    np.testing.assert_allclose(ds.peak_ltr.sel(model="one_way_cfd"), ds.peak_ltr.sel(model="stand"), rtol=1e-3)
    assert np.all(ds.peak_ltr.sel(model="stand") > 1.05)  # the liquid costs threshold: the check is not trivial
    # the stand-in's one-way answer is already the coupled solution (residual below the tolerance at once)
    assert list(ds.cfd_status.values) == ["converged", "converged"]
    np.testing.assert_array_equal(ds.peak_ltr.sel(model="coupled_cfd"), ds.peak_ltr.sel(model="one_way_cfd"))


def test_left_and_right_cases_mirror():
    lq = liquid(0.5)
    _, _, right = _case(lq, "right")
    _, _, left = _case(lq, "left")
    for name in ("roll_angle", "cfd_roll_moment", "cfd_lateral_force", "lateral_acceleration"):
        np.testing.assert_allclose(left[name], -right[name], rtol=0, atol=1e-12 * float(np.max(np.abs(right[name]))))
    np.testing.assert_allclose(left.cfd_vertical_force, right.cfd_vertical_force, rtol=1e-12)


def test_manoeuvre_and_amplitude_errors_name_the_key():
    with pytest.raises(ValueError, match=r"manoeuvres.swerve has slope = 5.0"):
        rc.check_manoeuvre("swerve", {"type": "path_change", "slope": 5.0})
    thresholds = xr.Dataset({"dynamic_rollover_threshold": (("manoeuvre", "fill", "slosh"), [[[np.nan, 0.2]]])},
                            coords={"manoeuvre": ["path_change"], "fill": [0.5], "slosh": [0, 1]})
    with pytest.raises(ValueError, match="no finite frozen-liquid threshold"):
        rc.rigid_amplitude(thresholds, "path_change", 0.5)
    with pytest.raises(ValueError, match="allowed: a manoeuvres key and a fill of rollover.fills"):
        rc.rigid_amplitude(thresholds, "lane_change", 0.5)


class FrozenExact:
    """A "CFD" whose liquid stays frozen, with the exact kinematics of a rolled tank (C2)."""

    def __init__(self, lq):
        self.lq, self.runs = lq, []

    def __call__(self, motion):
        self.runs.append({"wall_time": 0.5})
        return rigid_part(motion, self.lq, linear=False)


def test_exact_reference_leaves_nothing_of_a_frozen_liquid_at_large_roll():
    """Near rollover the tank rolls by tens of degrees: the frozen liquid's exact loads (C2) minus the linear
    reference (C3) are a spurious "sloshing" load of second order in the roll; the exact reference leaves 0."""
    lq = liquid(0.7)
    on, u = rc.case_input(lq, VEHICLE, spec(), amplitude=0.2, settle=SETTLE, dt=0.005, fixed_liquid_inertia=INERTIA)
    motion, _ = cs.halfcar_motion(on, u, 0.005)
    theta = np.max(np.abs(motion.roll_angle))
    assert theta > np.radians(10)
    total = FrozenExact(lq)(motion)
    exact = sloshing_part(total, motion, lq, reference="exact").stack()
    np.testing.assert_array_equal(exact, 0.0)
    linear = sloshing_part(total, motion, lq, reference="linear")
    weight = lq.liquid_mass * G
    # (C2) - (C3) vertical: m g (1 - cos theta) - m a_y sin theta, at least the first term at the largest roll
    assert np.max(linear.vertical_force) >= weight * (1 - np.cos(theta)) * (1 - 1e-9)
    with pytest.raises(ValueError, match="allowed: linear, exact"):
        sloshing_part(total, motion, lq, reference="c2")


def test_case_records_its_reference_and_the_frozen_exact_case_is_the_frozen_halfcar():
    lq = liquid(0.5)
    on, u = rc.case_input(lq, VEHICLE, spec(), amplitude=0.2, settle=SETTLE, dt=0.005, fixed_liquid_inertia=INERTIA)
    ds = cs.run_cfd_case(FrozenExact(lq), on, u, 0.005, case="frozen", max_iterations=4, tolerance=1e-8,
                         relaxation=1.0, scheme="aitken", attrs={"fill": 0.5}, sloshing_reference="exact")
    assert ds.attrs["sloshing_reference"] == "exact" and ds.attrs["status"] == "converged"
    models = cs.ride_models(ds, VEHICLE, {"stand": lq}, 0.005, G, INERTIA)
    for name in ("one_way_cfd", "coupled_cfd"):
        np.testing.assert_allclose(models[name]["load_transfer_ratio"], models["frozen"]["load_transfer_ratio"],
                                   rtol=0, atol=1e-12)


# --------------------------------------------------------------------------- the committed CFD cases
SHIPPED = config.with_defaults(yaml.safe_load((ROOT / "config.yaml").read_text()), config.load_schema())
CHECK = SHIPPED["coupled"]["rollover"]
DATA = ROOT / CHECK["data_dir"]


def committed(fill: float) -> xr.Dataset:
    return xr.load_dataset(DATA / f"{rc.case_key(CHECK['manoeuvre'], fill)}.nc")


@pytest.mark.parametrize("fill", CHECK["fills"])
def test_committed_case_is_the_configured_manoeuvre_at_the_frozen_threshold(fill):
    """Input, reference and convergence of a committed case against the shipped config, and its amplitude
    against a fresh bisection of the frozen liquid (the rollover stage's own function, its tolerance)."""
    ds = committed(fill)
    name = CHECK["manoeuvre"]
    assert ds.attrs["manoeuvre"] == name and float(ds.attrs["fill"]) == fill
    assert ds.attrs["sloshing_reference"] == rc.SLOSHING_REFERENCE == "exact"
    settings = json.loads(ds.attrs["settings"])
    assert settings["manoeuvre_spec"] == SHIPPED["manoeuvres"][name] and settings["rollover"] == SHIPPED["rollover"]
    amplitude = float(ds.attrs["amplitude"])
    _, shape = stage.manoeuvre_settings(SHIPPED["manoeuvres"][name], settle=SHIPPED["rollover"]["settle"],
                                        dt=SHIPPED["rollover"]["dt"])
    np.testing.assert_allclose(ds.lateral_acceleration, amplitude * G * shape, rtol=0, atol=1e-12)
    # the frozen liquid's threshold depends on the tank and vehicle only: bisect it afresh
    lq = LiquidParameters.from_tank(Tank(**SHIPPED["tank"]), fill)
    hi, _, _ = stage.dynamic_thresholds(
        VehicleParameters.from_config(SHIPPED["halfcar"]["vehicle"]), [lq], {name: SHIPPED["manoeuvres"][name]},
        dt=SHIPPED["rollover"]["dt"], settle=SHIPPED["rollover"]["settle"],
        tolerance=SHIPPED["rollover"]["tolerance"], max_amplitude=SHIPPED["rollover"]["max_amplitude"],
        gravity_roll_stiffness=SHIPPED["halfcar"]["gravity_roll_stiffness"], fixed_liquid_inertia=INERTIA)
    assert amplitude == pytest.approx(float(hi[0, 0, 0]), abs=1e-12)
    key = rc.case_key(name, fill)
    if key in CHECK["two_way"]:
        assert ds.attrs["status"] == "converged"
        assert float(ds.roll_residual[-1]) < SHIPPED["coupled"]["tolerance"]
    assert np.all(np.isfinite(ds.cfd_roll_moment)) and np.all(np.isfinite(ds.cfd_vertical_force))


def test_committed_cases_have_their_provenance():
    text = (DATA / "PROVENANCE.md").read_text()
    assert text.startswith(f"# Provenance of {CHECK['data_dir']}")
    assert "**These are simulations, not measurements**" in text
    for fill in CHECK["fills"]:
        assert f"| {rc.case_key(CHECK['manoeuvre'], fill)} | {committed(fill).attrs['status']} |" in text


def test_timed_case_checkpoints_in_the_fluid_folder_and_records_its_settings(tmp_path):
    """The case scripts' runner (:func:`coupled_study.run_timed_case`), with a stand-in that has a case folder."""
    lq = liquid(0.5)
    fluid = Stand(lq)
    fluid.case, fluid.work_dir = "path_change/fill_0.500", tmp_path / "path_change/fill_0.500"
    fluid.work_dir.mkdir(parents=True)
    on, u = rc.case_input(lq, VEHICLE, spec(), amplitude=0.2, settle=SETTLE, dt=0.005, fixed_liquid_inertia=INERTIA)
    ds = cs.run_timed_case(fluid, on, u, 0.005, coupling={"max_iterations": 3, "relaxation": 1.0, "scheme": "aitken"},
                           tolerance=0.01, attrs={"fill": 0.5}, sloshing_reference="exact")
    assert ds.attrs["case"] == fluid.case and ds.attrs["sloshing_reference"] == "exact"
    assert ds.attrs["total_wall_time"] >= 0 and (fluid.work_dir / "partial.nc").is_file()
