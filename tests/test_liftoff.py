"""Tests of wheel lift-off (sloshride.vehicle.liftoff through sloshride.vehicle.simulate, tyre_contact="unilateral").

References independent of the switched scheme: the linear path itself where no
tyre lifts (bit for bit), an energy written from the states with the
unilateral tyre's own potential, and an event-driven solve_ivp integration of
the non-smooth equations of motion ``M q'' + C q' + K_s q = F_t(q, z_t)``
with ``F_t = max(0, F_s + k_t (z_t - Z_w)) - F_s`` written out here from the
system's M, C, K (not from :func:`sloshride.vehicle.halfcar.contact_system`).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import circular_wall_liquid
from scipy.integrate import solve_ivp

from sloshride.tank import Tank
from sloshride.vehicle import road as rd
from sloshride.vehicle import simulate as sim
from sloshride.vehicle.halfcar import LiquidParameters, VehicleParameters, build_system

TANK = Tank(0.3, 1.0, 1000.0)
SPEED = 1.4


def sloshing(fill: float, *, omega: float = 6.0, xi: float = 0.01, share: float = 0.8) -> LiquidParameters:
    return circular_wall_liquid(TANK, fill, share=share, omega=omega, xi=xi)


def bump(t: np.ndarray, height: float) -> np.ndarray:
    return rd.two_track_bump(t, speed=SPEED, height=height, length=0.5, left_start=1.0, right_start=1.5)


def total_loads(out: dict, side: str) -> np.ndarray:
    return out[f"static_tyre_load_{side}"][:, None] + out[f"tyre_load_dynamic_{side}"]


SYSTEM = build_system(VehicleParameters.from_config(), sloshing(0.1), slosh=True)


def test_scenarios_without_lift_off_are_the_linear_ones_bit_for_bit():
    dt = 1e-3
    t = rd.time_grid(5.0, dt)
    u = np.stack([bump(t, 0.01), bump(t, 0.12)])  # 1 cm: all tyres loaded; 12 cm: both wheels leave the ground
    linear = sim.simulate([SYSTEM, SYSTEM], u, dt, tyre_contact="linear")
    unilateral = sim.simulate([SYSTEM, SYSTEM], u, dt, tyre_contact="unilateral")
    assert total_loads(linear, "left")[0].min() > 0 and total_loads(linear, "right")[0].min() > 0
    assert total_loads(linear, "left")[1].min() < 0 and total_loads(linear, "right")[1].min() < 0
    for name, values in linear.items():
        assert np.array_equal(values[0], unilateral[name][0]), name
    # the lifted scenario is the linear one up to the sample before its first lift-off
    first = int(np.argmax((total_loads(linear, "left")[1] < 0) | (total_loads(linear, "right")[1] < 0)))
    for name in ("roll_angle", "body_acceleration", "tyre_load_dynamic_left"):
        np.testing.assert_allclose(unilateral[name][1, :first], linear[name][1, :first], rtol=0, atol=1e-9)
        assert not np.allclose(unilateral[name][1, first + 50:], linear[name][1, first + 50:])


def test_airborne_tyre_carries_no_load_and_never_pulls():
    dt = 1e-3
    t = rd.time_grid(5.0, dt)
    out = sim.simulate(SYSTEM, bump(t, 0.12)[None], dt, tyre_contact="unilateral")
    for side in ("left", "right"):
        load, contact = total_loads(out, side)[0], out[f"tyre_contact_{side}"][0]
        static = out[f"static_tyre_load_{side}"][0]
        assert 0.02 < np.mean(contact == 0) < 0.5  # the wheel really flies, and lands again
        assert load.min() >= 0.0
        assert np.all(np.abs(load[contact == 0]) <= 1e-9 * static)  # exactly zero while airborne
        assert np.all(load[contact == 1] > 0)
    ltr = out["load_transfer_ratio"][0]
    both_off = (out["tyre_contact_left"][0] == 0) & (out["tyre_contact_right"][0] == 0)
    assert np.all(np.isnan(ltr[both_off])) and np.all(np.abs(ltr[~both_off]) <= 1.0 + 1e-12)
    assert np.any(np.abs(ltr[~both_off]) > 1.0 - 1e-12)  # one wheel off: |LTR| = 1


def test_energy_is_conserved_through_flights_without_damping():
    vehicle = VehicleParameters.from_config(suspension_damping=0.0)
    system = build_system(vehicle, sloshing(0.1, xi=0.0), slosh=True)
    dt, n_time = 1e-3, 4001
    x0 = np.zeros(10)
    x0[0], x0[1] = -0.08, 0.05  # body pushed down and rolled: the rebound throws both wheels off
    out = sim.simulate(system, np.zeros((1, 2, n_time)), dt, initial=x0[None], states=True,
                       tyre_contact="unilateral")
    assert np.mean(out["tyre_contact_left"] == 0) > 0.1 and np.mean(out["tyre_contact_right"] == 0) > 0.1
    q, v = out["state"][0, :5], out["state"][0, 5:]
    # linearised energy of the deviations, plus for each tyre the difference between the unilateral spring's
    # potential phi+^2 / (2 k_t) and the linear spring's phi^2 / (2 k_t), phi = F_s + k_t (z_t - Z_w)
    energy = 0.5 * np.einsum("it,ij,jt->t", v, system.mass, v) + 0.5 * np.einsum("it,ij,jt->t", q, system.stiffness, q)
    kt = vehicle.tyre_stiffness
    for side in (0, 1):
        phi = system.static_tyre_load[side] - kt * q[2 + side]
        energy += (np.maximum(phi, 0.0) ** 2 - phi**2) / (2 * kt)
    # switches located to 1e-12 of a step keep it to round-off; a switch taken at the next sample
    # instead would change it by ~1e-3
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-10


def _event_reference(system, t_eval: np.ndarray, road) -> dict[str, np.ndarray]:
    """Event-driven DOP853 solution of the non-smooth half-car (unilateral tyres), from equilibrium."""
    m, c, k = system.mass, system.damping, system.stiffness.copy()
    idx = np.flatnonzero(system.active)
    kt, fs = system.vehicle.tyre_stiffness, system.static_tyre_load
    k[2, 2] -= kt
    k[3, 3] -= kt  # suspension and gravity stiffness only; the tyres are forces
    msub, csub, ksub = m[np.ix_(idx, idx)], c[np.ix_(idx, idx)], k[np.ix_(idx, idx)]
    nq = idx.size
    wheel = [int(np.flatnonzero(idx == 2)[0]), int(np.flatnonzero(idx == 3)[0])]

    def phi(t, y, side):
        return fs[side] + kt * (road(t)[side] - y[wheel[side]])

    def rhs(t, y, contact):
        force = np.zeros(nq)
        for side in (0, 1):
            force[wheel[side]] = (phi(t, y, side) if contact[side] else 0.0) - fs[side]
        acc = np.linalg.solve(msub, force - csub @ y[nq:] - ksub @ y[:nq])
        return np.concatenate([y[nq:], acc])

    y0, t0, contact = np.zeros(2 * nq), t_eval[0], [True, True]
    ts, ys = [], []
    while t0 < t_eval[-1]:
        events = [lambda t, y, _contact, s=s: phi(t, y, s) for s in (0, 1)]
        for e in events:
            e.terminal = True
        keep = t_eval[(t_eval >= t0)]
        sol = solve_ivp(rhs, (t0, t_eval[-1]), y0, method="DOP853", t_eval=keep, rtol=1e-11, atol=1e-13,
                        args=(contact,), events=events)
        ts.append(sol.t)
        ys.append(sol.y)
        if sol.status != 1:
            break
        side = 0 if sol.t_events[0].size else 1
        t0, y0 = float(sol.t_events[side][0]), sol.y_events[side][0]
        contact[side] = not contact[side]
        t0 = np.nextafter(t0, np.inf)
    t_all, y_all = np.concatenate(ts), np.concatenate(ys, axis=1)
    _, first = np.unique(t_all, return_index=True)
    y_all = y_all[:, first]
    assert y_all.shape[1] == t_eval.size
    return {"roll_angle": y_all[int(np.flatnonzero(idx == 1)[0])],
            "wheel_left": y_all[wheel[0]], "wheel_right": y_all[wheel[1]]}


@pytest.mark.parametrize("height", [0.07])
def test_switched_scheme_converges_to_the_event_driven_reference(height):
    # proportional fixed-liquid inertia: with point_mass (J0 0.24 kg m^2 larger of 90) this bump makes the right
    # wheel graze the ground at t = 1.927 s, where the event-driven reference below re-triggers its event at every
    # restart and never advances; the switched scheme does not depend on the inertia model
    system = build_system(VehicleParameters.from_config(), sloshing(0.1), slosh=True,
                          fixed_liquid_inertia="proportional")
    t_ref = np.arange(0, 3001) * 1e-3

    def road(t):
        return bump(np.atleast_1d(t), height)[:, 0]

    ref = _event_reference(system, t_ref, road)
    errors = {}
    for dt in (2e-3, 1e-3):
        t = rd.time_grid(3.0, dt)
        out = sim.simulate(system, bump(t, height)[None], dt, tyre_contact="unilateral")
        ref_on_grid = ref["roll_angle"][::round(dt / 1e-3)]
        assert np.mean(out["tyre_contact_right"] == 0) > 0.01  # the right wheel lifts in this case
        errors[dt] = np.max(np.abs(out["roll_angle"][0] - ref_on_grid)) / np.max(np.abs(ref_on_grid))
    # only the road's linear hold differs from the reference: second order, and small at the paper's 1 ms
    assert errors[1e-3] < 2e-5  # measured 1.2e-5 (2.0e-3: 4.7e-5); switching at samples gives 3.5e-5, first order
    assert 3.0 < errors[2e-3] / errors[1e-3] < 5.0


def test_bad_contact_settings_raise_clear_errors():
    t = rd.time_grid(3.0, 1e-3)
    with pytest.raises(ValueError, match="tyre_contact='unilater'.*allowed: linear, unilateral"):
        sim.simulate(SYSTEM, bump(t, 0.12)[None], 1e-3, tyre_contact="unilater")
    with pytest.raises(ValueError, match="hold='cubic'.*lift-off.*zoh, foh"):
        sim.simulate(SYSTEM, bump(t, 0.12)[None], 1e-3, hold="cubic", tyre_contact="unilateral")
    sim.simulate(SYSTEM, bump(t, 0.01)[None], 1e-3, hold="cubic", tyre_contact="unilateral")  # no lift: fine


def test_a_start_in_flight_is_continued_from_the_first_sample():
    """A drain segment may begin with a wheel in the air: contact follows from the state, not from history."""
    x0 = np.zeros(10)
    x0[2] = 2 * SYSTEM.static_tyre_load[0] / SYSTEM.vehicle.tyre_stiffness  # left wheel lifted clear
    out = sim.simulate(SYSTEM, np.zeros((1, 2, 500)), 1e-3, initial=x0[None], tyre_contact="unilateral")
    assert out["tyre_contact_left"][0, 0] == 0
    assert total_loads(out, "left")[0, 0] == 0.0
    assert total_loads(out, "left").min() >= 0.0
