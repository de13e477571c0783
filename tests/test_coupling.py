"""Tests of the coupling subpackage, sloshride.coupling (no OpenFOAM).

References independent of the code under test: the monolithic half-car with
the slosh on (sloshride.vehicle.halfcar + sloshride.vehicle.simulate, its own block
algorithm), closed forms of planar rigid-body kinematics, the centroid's
inertial position differentiated numerically, and the frame's own Newton-Euler
balance written from the half-car's suspension forces.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sloshride import GRAVITY as G
from sloshride import config
from sloshride.coupling.fluids import EquivalentFluid, OpenFOAMFluid
from sloshride.coupling.halfcar import simulate_with_loads
from sloshride.coupling.loads import LiquidLoads, resample_loads, rigid_part, sloshing_part
from sloshride.coupling.motion import TankMotion, motion_table
from sloshride.coupling.schemes import CouplingError, couple, iqn_ils_update
from sloshride.tank import Tank
from sloshride.vehicle import road as roads
from sloshride.vehicle import simulate as sim
from sloshride.vehicle.halfcar import LiquidParameters, VehicleParameters, build_system

TANK = Tank(0.3, 1.0, 1000.0)
VEHICLE = VehicleParameters.from_config()
#: Coupling settings of these tests: the schema's tolerance, first relaxation and scheme, and 20 iterations (the
#: schema's 5 bound the cost of a CFD case; the stand-ins here are cheap and some converge slowly on purpose).
COUPLING = {**{k: config.defaults("coupled")[k] for k in ("tolerance", "relaxation", "scheme")}, "max_iterations": 20}


def liquid(fill: float, *, share: float = 0.5, omega: float = 6.0, xi: float = 0.05) -> LiquidParameters:
    """Equivalent model with the conventions' heights h0 = R, h1 = R - g / omega^2."""
    m1 = share * float(TANK.liquid_mass(fill))
    return LiquidParameters.from_tank(TANK, fill, sloshing_mass=m1, stiffness=m1 * omega**2,
                                      damping=2 * xi * omega * m1, fixed_height=TANK.radius,
                                      sloshing_height=TANK.radius - G / omega**2)


def bump(dt: float, duration: float = 3.0) -> np.ndarray:
    t = roads.time_grid(duration, dt)
    return roads.two_track_bump(t, speed=1.4, height=0.05, length=0.5, left_start=1.0, right_start=1.5,
                                shape="cosine")


def offset_road(dt: float, duration: float = 3.0) -> np.ndarray:
    """Smooth two-track road that starts at unequal heights (the body starts tilted)."""
    t = roads.time_grid(duration, dt)
    return np.stack([0.01 + 0.02 * np.sin(2 * np.pi * 1.1 * t), -0.01 + 0.015 * np.sin(2 * np.pi * 1.7 * t + 1.0)])


def rel_rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b**2)))


def coupled_error(fill: float, road: np.ndarray, dt: float, *, fluid_inertia: str = "proportional",
                  halfcar_inertia: str | None = None, **kw) -> tuple[float, object]:
    """Roll error of the coupled solution with an `fluid_inertia` stand-in against the monolithic half-car
    with `halfcar_inertia` (default: the same option)."""
    lq = liquid(fill)
    monolithic = build_system(VEHICLE, lq, slosh=True, fixed_liquid_inertia=halfcar_inertia or fluid_inertia)
    reference = sim.simulate(monolithic, road[None], dt, outputs=["roll_angle"])
    res = couple(build_system(VEHICLE, lq, slosh=False), road, dt,
                 EquivalentFluid(lq, fixed_liquid_inertia=fluid_inertia), case=f"fill {fill}",
                 **{**COUPLING, "tolerance": 1e-10, "max_iterations": 60, **kw})
    return rel_rms(res.solution.motion.roll_angle, reference["roll_angle"][0]), res


# --------------------------------------------------------------------------- coupling loop
@pytest.mark.parametrize("fill", [0.1, 0.5, 0.9])
@pytest.mark.parametrize("road_name", ["bump", "offset"])
def test_coupling_converges_to_monolithic_halfcar(fill, road_name):
    dt = 5e-4
    road = bump(dt) if road_name == "bump" else offset_road(dt)
    err, res = coupled_error(fill, road, dt)
    assert err < 1e-6  # the criterion, r.m.s. relative in roll
    assert res.history[-1]["roll_residual"] < 1e-10
    assert np.isnan(res.history[0]["roll_change"]) and all(np.isfinite(h["roll_change"]) for h in res.history[1:])


@pytest.mark.parametrize("fill", [0.5, 0.9])
def test_point_mass_fluid_converges_to_the_point_mass_halfcar(fill):
    """A stand-in whose fixed part is the point mass m0 h0^2 (what the CFD's circular wall transmits): the loop
    reaches the monolithic half-car with fixed_liquid_inertia='point_mass', not the proportional one."""
    dt = 5e-4
    err, _ = coupled_error(fill, bump(dt), dt, fluid_inertia="point_mass")
    assert err < 1e-6
    wrong, _ = coupled_error(fill, bump(dt), dt, fluid_inertia="point_mass", halfcar_inertia="proportional")
    assert wrong > 1e-3  # the two options differ by far more than the loop's error


def test_coupled_error_is_the_time_discretisation():
    """The fixed point differs from the monolithic run by the O(dt^2) holds only: halving dt quarters it."""
    e1, _ = coupled_error(0.5, bump(1e-3), 1e-3)
    e2, _ = coupled_error(0.5, bump(5e-4), 5e-4)
    assert 3.6 < e1 / e2 < 4.4


def test_constant_relaxation_reaches_the_same_solution():
    dt = 1e-3
    _, aitken = coupled_error(0.5, bump(dt), dt, tolerance=1e-8)
    _, constant = coupled_error(0.5, bump(dt), dt, tolerance=1e-8, scheme="constant", relaxation=0.7,
                                max_iterations=200)
    assert constant.iterations > aitken.iterations
    assert rel_rms(constant.solution.motion.roll_angle, aitken.solution.motion.roll_angle) < 1e-7
    assert all(h["relaxation"] == 0.7 for h in constant.history)


def test_iqn_ils_step_is_exact_for_an_affine_fluid():
    """With as many independent secants as unknowns, the IQN-ILS step lands on an affine map's fixed point."""
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(2, 2)), rng.normal(size=2)
    fixed = np.linalg.solve(np.eye(2) - a, b)  # Q = A Q + b
    qs = [rng.normal(size=(1, 2)) for _ in range(3)]
    answers = [(a @ q.ravel() + b).reshape(1, 2) for q in qs]
    residuals = [s - q for s, q in zip(answers, qs)]
    np.testing.assert_allclose(iqn_ils_update(residuals, answers).ravel(), fixed, rtol=1e-12, atol=1e-12)


def strong_fluid(lq: LiquidParameters, gain: float):
    """The equivalent model with its sloshing part `gain` times larger: a strongly coupled stand-in."""
    base = EquivalentFluid(lq)

    def fluid(motion: TankMotion) -> LiquidLoads:
        total, rigid = base(motion).stack(), rigid_part(motion, lq, linear=True).stack()
        return LiquidLoads(motion.time, *(rigid + gain * (total - rigid)))
    return fluid


def test_iqn_ils_reaches_the_same_solution_in_fewer_iterations_when_strongly_coupled():
    dt, lq = 1e-3, liquid(0.5, omega=9.0, share=0.6)
    off = build_system(VEHICLE, lq, slosh=False)
    runs = {scheme: couple(off, bump(dt), dt, strong_fluid(lq, 4.0), case="strong", scheme=scheme, relaxation=w,
                           tolerance=1e-6, max_iterations=60) for scheme, w in (("aitken", 1.0), ("iqn_ils", 0.5))}
    assert runs["iqn_ils"].iterations < runs["aitken"].iterations
    assert rel_rms(runs["iqn_ils"].solution.motion.roll_angle, runs["aitken"].solution.motion.roll_angle) < 1e-5
    assert runs["iqn_ils"].history[0]["relaxation"] == 0.5 and np.isnan(runs["iqn_ils"].history[1]["relaxation"])


@pytest.mark.parametrize("fill", [0.1, 0.9])
def test_iqn_ils_converges_to_the_monolithic_halfcar(fill):
    dt = 5e-4
    err, res = coupled_error(fill, bump(dt), dt, scheme="iqn_ils", relaxation=0.5)
    assert err < 1e-6 and res.history[-1]["roll_residual"] < 1e-10


def test_one_percent_criterion_and_one_way_start():
    """At the issue's 1 % the loop stops early; started from the equivalent model's own loads it is done at once."""
    dt = 1e-3
    lq, road = liquid(0.5), bump(dt)
    off = build_system(VEHICLE, lq, slosh=False)
    res = couple(off, road, dt, EquivalentFluid(lq), case="fill 0.5 / bump", **COUPLING)
    assert 2 <= res.iterations <= 6 and res.history[-1]["roll_residual"] < 0.01
    on = sim.simulate(build_system(VEHICLE, lq, slosh=True), road[None], dt, states=True,
                      outputs=["roll_angle", "roll_rate", "roll_acceleration", "body_acceleration"])
    motion = TankMotion.from_halfcar(np.arange(road.shape[1]) * dt, {k: v[0] for k, v in on.items()})
    s = sloshing_part(EquivalentFluid(lq)(motion), motion, lq)
    warm = couple(off, road, dt, EquivalentFluid(lq), case="fill 0.5 / bump", **COUPLING,
                  initial=np.stack([s.vertical_force, s.roll_moment], axis=1))
    assert warm.iterations == 1


def unstable_fluid(lq: LiquidParameters, inertia: float):
    """A "fluid" with a negative added roll inertia five times the body's: Jacobi iteration diverges."""
    frozen = EquivalentFluid(LiquidParameters.from_tank(TANK, lq.fill))

    def fluid(motion: TankMotion) -> LiquidLoads:
        loads = frozen(motion)
        return LiquidLoads(motion.time, loads.lateral_force, loads.vertical_force,
                           loads.roll_moment + 5 * inertia * motion.roll_acceleration)
    return fluid


def test_unstable_stand_in_raises_clear_error():
    dt, lq = 1e-3, liquid(0.5)
    off = build_system(VEHICLE, lq, slosh=False)
    with pytest.raises(CouplingError, match=r"coupled case 'fill 0.5 / unstable'") as info:
        couple(off, bump(dt), dt, unstable_fluid(lq, off.mass[1, 1]), case="fill 0.5 / unstable",
               **{**COUPLING, "scheme": "constant", "relaxation": 1.0, "max_iterations": 15})
    history = info.value.history
    assert len(history) == 15
    assert not history[-1]["roll_rms"] < 1e3 * history[0]["roll_rms"]  # it grew (or went non-finite)


def test_too_few_iterations_raise_with_history():
    dt, lq = 1e-3, liquid(0.9)
    with pytest.raises(CouplingError, match=r"'fill 0.9' did not converge within coupled.max_iterations=2") as info:
        couple(build_system(VEHICLE, lq, slosh=False), bump(dt), dt, EquivalentFluid(lq), case="fill 0.9",
               **{**COUPLING, "max_iterations": 2})
    assert [h["iteration"] for h in info.value.history] == [1, 2]


@pytest.mark.parametrize(("key", "value", "match"), [
    ("relaxation", 0.0, r"coupled.relaxation=0.0 must lie in \(0, 1\]"),
    ("relaxation", 1.5, r"coupled.relaxation=1.5"),
    ("max_iterations", 0, r"coupled.max_iterations=0"),
    ("tolerance", -1.0, r"coupled.tolerance=-1.0"),
    ("scheme", "newton", r"coupled.scheme='newton' is not known; allowed: aitken, constant, iqn_ils"),
])
def test_bad_coupling_settings(key, value, match):
    dt, lq = 1e-3, liquid(0.5)
    with pytest.raises(ValueError, match=match):
        couple(build_system(VEHICLE, lq, slosh=False), bump(dt, 0.1), dt, EquivalentFluid(lq), case="c",
               **{**COUPLING, key: value})


def test_coupling_refuses_a_sloshing_halfcar():
    dt, lq = 1e-3, liquid(0.5)
    with pytest.raises(ValueError, match=r"coupled case 'c': the half-car must carry the rigid liquid"):
        couple(build_system(VEHICLE, lq, slosh=True), bump(dt, 0.1), dt, EquivalentFluid(lq), case="c", **COUPLING)


# --------------------------------------------------------------------------- stand-in fluid and decomposition
def test_equivalent_fluid_closes_the_frame_balance():
    """On the monolithic slosh-on run, the stand-in's loads balance the frame's own Newton-Euler equations."""
    dt, lq = 2.5e-4, liquid(0.5)
    on = build_system(VEHICLE, lq, slosh=True)
    road = offset_road(dt)
    out = sim.simulate(on, road[None], dt, states=True)
    x = out["state"][0]
    motion = TankMotion.from_halfcar(np.arange(road.shape[1]) * dt, {k: v[0] for k, v in out.items()})
    loads = EquivalentFluid(lq)(motion)
    half, ks, cs = VEHICLE.track_width / 2, VEHICLE.suspension_stiffness, VEHICLE.suspension_damping
    zb, th, zl, zr = x[0], x[1], x[2], x[3]
    vb, vt, vl, vr = x[5], x[6], x[7], x[8]
    # upward suspension forces on the body (deviations from the static preload)
    f_left = ks * (zl - (zb - half * th)) + cs * (vl - (vb - half * vt))
    f_right = ks * (zr - (zb + half * th)) + cs * (vr - (vb + half * vt))
    frame_inertia, frame_mass = VEHICLE.frame_roll_inertia(lq), VEHICLE.frame_mass(lq)
    moment = frame_inertia * motion.roll_acceleration - half * (f_right - f_left)  # frame cog at O
    np.testing.assert_allclose(loads.roll_moment, moment, atol=1e-5 * np.max(np.abs(moment)))
    heave = frame_mass * motion.heave_acceleration - (f_left + f_right)
    np.testing.assert_allclose(loads.vertical_force + lq.liquid_mass * G, heave, atol=1e-9 * np.max(np.abs(heave)))


def test_frozen_liquid_has_no_sloshing_part():
    lq = LiquidParameters.from_tank(TANK, 0.5)  # m1 = 0, h0 = h_c
    t = np.linspace(0, 2, 401)
    motion = TankMotion(t, 0.05 * np.sin(3 * t), 0.15 * np.cos(3 * t), -0.45 * np.sin(3 * t), 0.8 * np.cos(5 * t),
                        lateral_acceleration=0.3 * np.sin(2 * t))
    s = sloshing_part(EquivalentFluid(lq, fixed_inertia=lq.rigid_roll_inertia)(motion), motion, lq)
    np.testing.assert_allclose(s.stack(), 0.0, atol=1e-9)


# --------------------------------------------------------------------------- tank motion: closed forms
def _motion(theta, omega, alpha, heave, lateral=None, n=5) -> TankMotion:
    t = np.linspace(0.0, 1.0, n)
    full = [np.full(n, float(v)) for v in (theta, omega, alpha, heave)]
    return TankMotion(t, *full, lateral_acceleration=None if lateral is None else np.full(n, float(lateral)))


def test_pure_heave_table():
    table = motion_table(_motion(0.0, 0.0, 0.0, 2.5), case="c")
    np.testing.assert_allclose(table[:, 1:], np.tile([0, 0, 2.5, 0, 0, 0, 0, 0, 0], (5, 1)), atol=1e-15)


def test_pure_lateral_table_is_todays_lateral_case():
    table = motion_table(_motion(0.0, 0.0, 0.0, 0.0, lateral=5.0), case="c")
    np.testing.assert_allclose(table[:, 1:], np.tile([0, 5.0, 0, 0, 0, 0, 0, 0, 0], (5, 1)), atol=1e-15)


@pytest.mark.parametrize("theta", [0.1, -0.3])
def test_gravity_under_a_fixed_roll_angle(theta):
    m = _motion(theta, 0.0, 0.0, 0.0)
    gy, gz = m.effective_gravity()
    np.testing.assert_allclose(gy, -G * np.sin(theta), rtol=1e-14)  # towards the lower side
    np.testing.assert_allclose(gz, -G * np.cos(theta), rtol=1e-14)
    table = motion_table(m, case="c")
    # OpenFOAM's gravity g0 - a, g0 = (0, 0, -g), is the tank-frame gravity of magnitude g
    np.testing.assert_allclose(np.hypot(-table[:, 2], -G - table[:, 3]), G, rtol=1e-14)
    np.testing.assert_allclose(table[:, 2], G * np.sin(theta), rtol=1e-14)
    np.testing.assert_allclose(table[:, 3], -G * (1 - np.cos(theta)), atol=1e-14)


def test_constant_rate_roll_centripetal_terms():
    theta, w, r = 0.2, 1.5, TANK.radius
    m = _motion(theta, w, 0.0, 0.0)
    table = motion_table(m, case="c")
    assert np.allclose(table[:, 4], w) and np.allclose(table[:, 7], 0.0)
    # mesh origin at the circle centre P = (0, R): P's centripetal acceleration -w^2 R along the tank's z
    at_centre = motion_table(m, case="c", origin=(0.0, r))
    np.testing.assert_allclose(at_centre[:, 3], -G * (1 - np.cos(theta)) - w**2 * r, rtol=1e-13)
    np.testing.assert_allclose(at_centre[:, 2], table[:, 2], rtol=1e-14)
    # frozen liquid: centrifugal force m w^2 h_c outwards (+z in the tank frame)
    lq = LiquidParameters.from_tank(TANK, 0.5)
    loads = rigid_part(m, lq, linear=False)
    mass, hc = lq.liquid_mass, lq.centroid_height
    np.testing.assert_allclose(loads.vertical_force, mass * (-G * np.cos(theta) + w**2 * hc), rtol=1e-13)
    np.testing.assert_allclose(loads.lateral_force, -mass * G * np.sin(theta), rtol=1e-13)
    np.testing.assert_allclose(loads.roll_moment, mass * hc * G * np.sin(theta), rtol=1e-13)


def test_roll_acceleration_about_another_origin():
    """Euler term: with dOmega = alpha, a point P = (y, z) has relative acceleration (-alpha z, alpha y)."""
    m = _motion(0.0, 0.0, 2.0, 0.0)
    table = motion_table(m, case="c", origin=(0.1, 0.3))
    np.testing.assert_allclose(table[:, 2], -2.0 * 0.3, rtol=1e-14)
    np.testing.assert_allclose(table[:, 3], 2.0 * 0.1, rtol=1e-14)


def test_halfcar_motion_matches_simulate_outputs():
    """Rates from x' = A x + B u agree with the block simulator's output rows (independent code path)."""
    dt, lq = 1e-3, liquid(0.5)
    off = build_system(VEHICLE, lq, slosh=False)
    road = offset_road(dt)
    run = simulate_with_loads(off, road, dt, np.zeros((road.shape[1], 2)))
    out = sim.simulate(off, road[None], dt)
    for name, ours in (("roll_angle", run.motion.roll_angle), ("roll_acceleration", run.motion.roll_acceleration),
                       ("body_acceleration", run.motion.heave_acceleration), ("roll_rate", run.motion.roll_rate)):
        np.testing.assert_allclose(ours, out[name][0], atol=1e-9 * np.max(np.abs(out[name][0])), err_msg=name)


# --------------------------------------------------------------------------- rigid part
def _analytic_motion(scale: float, n: int = 4001) -> tuple[np.ndarray, dict]:
    t = np.linspace(0.0, 2.0, n)
    y0 = scale * 0.05 * np.sin(2.1 * t)
    z0 = scale * 0.04 * np.sin(3.3 * t + 0.4)
    th = scale * 0.4 * np.sin(1.7 * t + 0.2)
    return t, {"y": y0, "z": z0, "theta": th}


def _d(f: np.ndarray, h: float, order: int) -> np.ndarray:
    """Fourth-order central differences (interior points)."""
    if order == 1:
        return (-f[4:] + 8 * f[3:-1] - 8 * f[1:-3] + f[:-4]) / (12 * h)
    return (-f[4:] + 16 * f[3:-1] - 30 * f[2:-2] + 16 * f[1:-3] - f[:-4]) / (12 * h**2)


@pytest.mark.parametrize("fill", [1.0, 0.3])
def test_rigid_part_is_newton_euler_of_the_frozen_liquid(fill):
    """F = m (g - a_C) and M_O = (r_C - r_O) x m (g - a_C) - J_C alpha, with a_C from the centroid's path."""
    lq = LiquidParameters.from_tank(TANK, fill)
    t, p = _analytic_motion(1.0)
    h = t[1] - t[0]
    th, hc, m = p["theta"], lq.centroid_height, lq.liquid_mass
    yc, zc = p["y"] - hc * np.sin(th), p["z"] + hc * np.cos(th)  # centroid, inertial
    inner = slice(2, -2)
    motion = TankMotion(t[inner], th[inner], _d(th, h, 1), _d(th, h, 2), _d(p["z"], h, 2),
                        lateral_acceleration=_d(p["y"], h, 2))
    fy_in, fz_in = -m * _d(yc, h, 2), -m * (G + _d(zc, h, 2))  # inertial components of m (g - a_C)
    s, c = np.sin(th[inner]), np.cos(th[inner])
    loads = rigid_part(motion, lq, linear=False)
    np.testing.assert_allclose(loads.lateral_force, c * fy_in + s * fz_in, atol=1e-6 * m * G)
    np.testing.assert_allclose(loads.vertical_force, -s * fy_in + c * fz_in, atol=1e-6 * m * G)
    ry, rz = -hc * s, hc * c
    j_c = lq.rigid_roll_inertia - m * hc**2
    moment = ry * fz_in - rz * fy_in - j_c * motion.roll_acceleration
    np.testing.assert_allclose(loads.roll_moment, moment, atol=1e-6 * m * G * TANK.radius)
    if fill == 1.0:  # full tank: the centroid is the circle's centre and the force is m (g - a_centre)
        assert np.isclose(hc, TANK.radius) and np.isclose(m, TANK.density * np.pi * TANK.radius**2 * TANK.length)


def test_linear_rigid_part_is_the_first_order_part():
    lq = LiquidParameters.from_tank(TANK, 0.5)
    static = np.array([0.0, -lq.liquid_mass * G, 0.0])[:, None]
    errs = []
    for scale in (0.02, 0.01):
        t, p = _analytic_motion(scale)
        h, inner = t[1] - t[0], slice(2, -2)
        th = p["theta"]
        motion = TankMotion(t[inner], th[inner], _d(th, h, 1), _d(th, h, 2), _d(p["z"], h, 2),
                            lateral_acceleration=_d(p["y"], h, 2))
        exact = rigid_part(motion, lq, linear=True).stack() - static
        remainder = np.max(np.abs(rigid_part(motion, lq, linear=False).stack() - static - exact))
        errs.append((remainder, np.max(np.abs(exact))))
    # first-order part halves with the amplitude, the remainder quarters (second order)
    assert 1.9 < errs[0][1] / errs[1][1] < 2.1 and 3.6 < errs[0][0] / errs[1][0] < 4.4
    assert errs[0][0] < 0.01 * errs[0][1]


# --------------------------------------------------------------------------- bad input, utilities
def test_motion_table_outside_admissible_roll_range():
    m = _motion(np.radians(31.0), 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"coupled case 'fill 0.1 / iso_E'.*31.00 deg.*coupled.max_roll_angle = 30"):
        motion_table(m, case="fill 0.1 / iso_E")
    motion_table(m, case="c", max_roll_angle=35.0)  # admissible with a wider range
    with pytest.raises(ValueError, match=r"coupled.max_roll_angle=95"):
        motion_table(m, case="c", max_roll_angle=95.0)


def test_fluid_output_missing_a_time_range():
    t = np.linspace(0.0, 2.0, 201)
    loads = LiquidLoads(t[:150], *(np.ones(150) for _ in range(3)))
    with pytest.raises(ValueError, match=r"coupled case 'fill 0.5 / bump': the OpenFOAM output covers "
                                         r"\[0, 1.49\] s; the motion needs \[0, 2\] s \(missing time range\)"):
        resample_loads(loads, t, case="fill 0.5 / bump", source="OpenFOAM")
    fine = np.linspace(0.0, 2.0, 1001)
    out = resample_loads(LiquidLoads(fine, fine, 2 * fine, 3 * fine), t, case="c")
    np.testing.assert_allclose(out.roll_moment, 3 * t, atol=1e-12)


def test_tank_motion_rejects_mismatched_histories():
    with pytest.raises(ValueError, match=r"TankMotion.roll_rate has shape \(3,\)"):
        TankMotion(np.zeros(4), np.zeros(4), np.zeros(3), np.zeros(4), np.zeros(4))


# --------------------------------------------------------------------------- OpenFOAM fluid adapter (fake solver)
def _motion_from_table(table: np.ndarray) -> TankMotion:
    """Invert motion_table for a motion about O without lateral acceleration (exact)."""
    theta = np.arctan2(table[:, 2], G + table[:, 3])
    heave = np.hypot(table[:, 2], G + table[:, 3]) - G
    return TankMotion(table[:, 0], theta, table[:, 4], table[:, 7], heave)


def fake_openfoam(loads_of_motion, *, stop: float | None = None, calls: list | None = None):
    """A runner that writes postProcessing/forces in model units from `loads_of_motion`, as interFoam would."""
    from sloshride.cfd.post import write_forces_dat

    def runner(spec, case_dir, log):
        if calls is not None:
            calls.append(spec)
        table = np.asarray(spec.excitation_params["table"])[:-1]  # without the guard node
        motion = _motion_from_table(table)
        loads = loads_of_motion(motion)
        s = spec.settings.scale
        keep = slice(1, None) if stop is None else (motion.time > 0) & (motion.time <= stop)
        t_model = motion.time[keep] * np.sqrt(s)
        zero = np.zeros_like(t_model)
        post = Path(case_dir) / "postProcessing" / "forces" / "0"
        for name, cols, factor in (("force.dat", (zero, loads.lateral_force[keep], loads.vertical_force[keep]), s**3),
                                   ("moment.dat", (loads.roll_moment[keep], zero, zero), s**4)):
            frame = pd.DataFrame({"time": t_model})
            for i, axis in enumerate("xyz"):
                frame[f"total_{axis}"] = cols[i] * factor
                frame[f"pressure_{axis}"] = cols[i] * factor
                frame[f"viscous_{axis}"] = zero
            write_forces_dat(post / name, frame, title="fake interFoam")
        return 1.5
    return runner


def _openfoam_fluid(tmp_path, lq, runner, fill=0.5):
    from sloshride.cfd.case import settings_from_config
    return OpenFOAMFluid(tank_radius=TANK.radius, tank_length=TANK.length, density=TANK.density, fill=fill,
                         settings=settings_from_config(), work_dir=tmp_path / "cases", case=f"fill {fill} / bump",
                         runner=runner)


def test_openfoam_fluid_units_signs_and_start(tmp_path):
    lq = liquid(0.5)
    t = np.arange(0, 2.001, 1e-3)
    c, sn = np.cos(3 * t), np.sin(3 * t)
    theta = 0.1 + 0.02 * (1 - c) ** 2  # starts at rest (rate and acceleration 0), tilted by 0.1 rad
    motion = TankMotion(t, theta, 0.12 * (1 - c) * sn, 0.36 * (sn**2 + (1 - c) * c), 0.3 * (1 - c))
    calls = []
    fluid = _openfoam_fluid(tmp_path, lq, fake_openfoam(EquivalentFluid(lq), calls=calls))
    loads = fluid(motion)
    spec = calls[0]
    assert spec.excitation == "motion" and spec.settings.end_time == pytest.approx(2.0)
    assert spec.excitation_params["initial_roll"] == pytest.approx(0.1, rel=1e-12)
    assert spec.excitation_params["table"][-1, 0] > 2.0  # guard node
    expected = EquivalentFluid(lq)(_motion_from_table(spec.excitation_params["table"][:-1]))
    # physical units back (model forces / s^3, moments / s^4, time / sqrt(s)); 11-digit text files
    np.testing.assert_allclose(loads.stack()[:, 1:], expected.stack()[:, 1:], rtol=1e-6, atol=1e-6)
    # t = 0: at rest in the tilted hydrostatic state, F = m g_eff, M_x = m g R sin(theta0)
    m = float(TANK.liquid_mass(0.5))
    np.testing.assert_allclose([loads.lateral_force[0], loads.vertical_force[0], loads.roll_moment[0]],
                               [-m * G * np.sin(0.1), -m * G * np.cos(0.1), m * G * TANK.radius * np.sin(0.1)],
                               rtol=1e-12)
    assert fluid.runs == [{"case_dir": str(tmp_path / "cases" / "iter_01"), "wall_time": 1.5}]


def test_openfoam_fluid_in_the_coupling_loop(tmp_path):
    """With a fake solver that is the equivalent model, the loop gives the stand-in's coupled solution."""
    dt, lq = 1e-3, liquid(0.5)
    road = bump(dt)
    off = build_system(VEHICLE, lq, slosh=False)
    direct = couple(off, road, dt, EquivalentFluid(lq), case="fill 0.5 / bump", **{**COUPLING, "tolerance": 1e-4})
    fluid = _openfoam_fluid(tmp_path, lq, fake_openfoam(EquivalentFluid(lq)))
    via_files = couple(off, road, dt, fluid, case="fill 0.5 / bump", **{**COUPLING, "tolerance": 1e-4})
    assert via_files.iterations == direct.iterations == len(fluid.runs)
    assert rel_rms(via_files.solution.motion.roll_angle, direct.solution.motion.roll_angle) < 1e-6
    assert [Path(r["case_dir"]).name for r in fluid.runs][:2] == ["iter_01", "iter_02"]


def test_openfoam_output_missing_a_time_range(tmp_path):
    lq = liquid(0.5)
    t = np.arange(0, 2.001, 1e-3)
    motion = TankMotion(t, 0 * t, 0 * t, 0 * t, 0 * t)
    fluid = _openfoam_fluid(tmp_path, lq, fake_openfoam(EquivalentFluid(lq), stop=1.2))
    with pytest.raises(ValueError, match=r"coupled case 'fill 0.5 / bump': the OpenFOAM output covers \[0, 1.2\] s; "
                                         r"the motion needs \[0, 2\] s \(missing time range\)"):
        fluid(motion)


def test_openfoam_fluid_needs_a_start_at_rest(tmp_path):
    t = np.arange(0, 2.001, 1e-3)
    motion = TankMotion(t, 0.1 * np.sin(t), 0.1 * np.cos(t), -0.1 * np.sin(t), 0 * t)
    fluid = _openfoam_fluid(tmp_path, liquid(0.5), fake_openfoam(EquivalentFluid(liquid(0.5))))
    with pytest.raises(ValueError, match=r"'fill 0.5 / bump': the motion must start with zero roll rate"):
        fluid(motion)
