"""Tests of sloshride.vehicle.halfcar (model) and sloshride.vehicle.simulate (exact batched simulation).

References are independent of the code under test: the paper's Eqs. 16-21
and the Newton-Euler form of the slosh coupling written out here as ODEs and
integrated by solve_ivp (DOP853, tight tolerances), closed-form frequencies
and static deflections, an energy written from positions and velocities,
symmetry, and plain step-by-step recursion.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from sloshride import GRAVITY as G
from sloshride import lti
from sloshride.tank import Tank
from sloshride.vehicle import simulate as sim
from sloshride.vehicle.halfcar import (
    LINEAR_OUTPUTS,
    OUTPUTS,
    STATE_NAMES,
    LiquidParameters,
    VehicleParameters,
    build_system,
    static_deflection,
)

TANK = Tank(0.3, 1.0, 1000.0)
VEHICLE = VehicleParameters.from_config()
DT = 1e-3
# road components (amplitude m, frequency Hz) per track; sines, so z(0) = 0 and the start is the rest state
ROAD = {"left": ((0.02, 1.1), (0.004, 4.1)), "right": ((0.015, 1.7), (0.003, 3.3))}


def road(t: np.ndarray, *, scale_right: float = 1.0) -> np.ndarray:
    """Left and right road displacements (2, N), m."""
    t = np.asarray(t, dtype=float)
    tracks = [sum(a * np.sin(2 * np.pi * f * t) for a, f in ROAD[side]) for side in ("left", "right")]
    return np.stack([tracks[0], scale_right * tracks[1]])


def sloshing(fill: float, *, share: float = 0.5, omega: float = 6.0, xi: float = 0.05,
             fixed_height: float | None = None, sloshing_height: float | None = None) -> LiquidParameters:
    """Liquid with an equivalent model; default heights h0 = R, h1 = R - g / omega^2 (conventions)."""
    m1 = share * float(TANK.liquid_mass(fill))
    return LiquidParameters.from_tank(
        TANK, fill, sloshing_mass=m1, stiffness=m1 * omega**2, damping=2 * xi * omega * m1,
        fixed_height=TANK.radius if fixed_height is None else fixed_height,
        sloshing_height=TANK.radius - G / omega**2 if sloshing_height is None else sloshing_height)


def reference(rhs, n_states: int, t: np.ndarray) -> np.ndarray:
    """DOP853 at rtol 1e-11 from rest; its error (~1e-10 relative) is far below the tolerances used."""
    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(n_states), method="DOP853", t_eval=t, rtol=1e-11, atol=1e-14)
    assert sol.success
    return sol.y


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def recursion_roundoff(ad: np.ndarray, n_time: int) -> float:
    """Relative round-off bound (of max |x|) between two evaluations of ``x[k+1] = Ad x[k] + f[k]``.

    Each step commits about ``n eps |x|`` (n-term inner products); a committed error is carried forward by
    ``Ad^j``, whose norm is at most ``cond(V)`` for ``Ad = V diag(lambda) V^-1`` with ``|lambda| <= 1`` (the
    same factor enters the modal route of :func:`sloshride.lti.simulate`). Over ``n_time`` steps and two
    evaluations: ``2 n_time n eps cond(V)``. Machine-independent, unlike a tolerance read off one CPU.
    """
    lam, v = np.linalg.eig(ad)
    assert np.max(np.abs(lam)) <= 1 + 1e-12, "the bound assumes a stable Ad"
    return 2 * n_time * ad.shape[-1] * np.finfo(float).eps * float(np.linalg.cond(v))


# --------------------------------------------------------------------------- model against the paper


def test_slosh_off_without_gravity_stiffness_is_paper_eqs_16_21():
    fill = 0.5
    liquid = LiquidParameters.from_tank(TANK, fill)
    system = build_system(VEHICLE, liquid, slosh=False, gravity_roll_stiffness=False)
    mb = VEHICLE.sprung_mass + float(TANK.liquid_mass(fill))
    ib = VEHICLE.sprung_roll_inertia + float(TANK.rigid_roll_inertia(fill))
    mw, ks, cs, kt, b = 15.8, 16000.0, 500.0, 20000.0, 0.75

    def paper(t, x):  # Eqs. 16-21 as printed (left and right symmetric, Table 7 values)
        zb, th, zwl, zwr, vb, om, vwl, vwr = x
        ztl, ztr = road(t)
        zl, zr, vl, vr = zb - b * th / 2, zb + b * th / 2, vb - b * om / 2, vb + b * om / 2
        fr = cs * (vwr - vr) + ks * (zwr - zr)
        fl = cs * (vwl - vl) + ks * (zwl - zl)
        return [vb, om, vwl, vwr, (fr + fl) / mb, b / 2 * (fr - fl) / ib,
                (kt * (ztl - zwl) + ks * (zl - zwl) + cs * (vl - vwl)) / mw,
                (kt * (ztr - zwr) + ks * (zr - zwr) + cs * (vr - vwr)) / mw]

    t = np.arange(3001) * DT
    x = reference(paper, 8, t)
    acc = np.array([paper(ti, xi)[4] for ti, xi in zip(t, x.T)])
    out = sim.simulate(system, road(t)[None], DT, hold="cubic")
    # cubic hold: interpolation error ~ (2 pi 4.1 Hz dt)^4 / 40 ~ 1e-9 of the road; 1e-7 leaves margin
    # while a wrong coefficient changes these responses by percent
    assert rel(out["body_acceleration"][0], acc) < 1e-7
    assert rel(out["roll_angle"][0], x[1]) < 1e-7
    assert rel(out["suspension_deflection_left"][0], x[2] - (x[0] - b * x[1] / 2)) < 1e-7
    assert rel(out["tyre_load_dynamic_right"][0], kt * (road(t)[1] - x[3])) < 1e-7
    assert np.all(out["slosh_displacement"] == 0.0)
    # FOH: the road's in-band error (omega dt)^2 / 12 ~ 5e-5 at 4.1 Hz bounds the response error
    foh = sim.simulate(system, road(t)[None], DT, hold="foh")
    assert rel(foh["body_acceleration"][0], acc) < 2e-4


def fixed_inertia(liquid: LiquidParameters, option: str) -> float:
    """J0 of the fixed mass, written out: its share (m0/m) J of the frozen inertia, or m0 h0^2 (a point at h0)."""
    m0 = liquid.fixed_mass
    return {"proportional": liquid.rigid_roll_inertia * m0 / liquid.liquid_mass,
            "point_mass": m0 * liquid.fixed_height**2}[option]


@pytest.mark.parametrize("option", ["proportional", "point_mass"])
def test_slosh_coupling_matches_newton_euler_form_of_the_conventions(option):
    """Body with the liquid moment M = -m0 h0 a + h1 (k1 y1 + c1 y1') + m1 g y1 and m1 (y1'' + a) + ... = 0."""
    fill = 0.5
    liquid = sloshing(fill, share=0.6, omega=5.0, xi=0.08)
    system = build_system(VEHICLE, liquid, slosh=True, gravity_roll_stiffness=True, fixed_liquid_inertia=option)
    m0, h0, m1, h1 = liquid.fixed_mass, liquid.fixed_height, liquid.sloshing_mass, liquid.sloshing_height
    k1, c1 = liquid.stiffness, liquid.damping
    mb = VEHICLE.sprung_mass + liquid.liquid_mass
    # rigid parts about O: frame + fixed liquid (its inertia J0 per the option)
    i_rigid = VEHICLE.sprung_roll_inertia + fixed_inertia(liquid, option)
    mw, ks, cs, kt, b = 15.8, 16000.0, 500.0, 20000.0, 0.75

    def newton_euler(t, x):
        zb, th, zwl, zwr, y1, vb, om, vwl, vwr, v1 = x
        ztl, ztr = road(t)
        zl, zr, vl, vr = zb - b * th / 2, zb + b * th / 2, vb - b * om / 2, vb + b * om / 2
        fr, fl = cs * (vwr - vr) + ks * (zwr - zr), cs * (vwl - vl) + ks * (zwl - zl)
        # theta > 0 lifts the right (+y) side, so the body's top moves towards -y and a moment tipping
        # the tank towards +y is -M in theta; the fixed mass's weight at h0 acts at lateral offset -h0 theta
        moment_slosh = h1 * (k1 * y1 + c1 * v1) + m1 * G * y1
        acc_th = (b / 2 * (fr - fl) + G * m0 * h0 * th - moment_slosh) / i_rigid
        # sloshing mass driven by the lateral acceleration of its attachment, -h1 theta'', plus g theta
        acc_1 = -(c1 * v1 + k1 * y1) / m1 - (-h1 * acc_th + G * th)
        return [vb, om, vwl, vwr, v1, (fr + fl) / mb, acc_th,
                (kt * (ztl - zwl) + ks * (zl - zwl) + cs * (vl - vwl)) / mw,
                (kt * (ztr - zwr) + ks * (zr - zwr) + cs * (vr - vwr)) / mw, acc_1]

    t = np.arange(4001) * DT
    x = reference(newton_euler, 10, t)
    out = sim.simulate(system, road(t)[None], DT, hold="cubic")
    # same justification as the Eqs. 16-21 test
    assert rel(out["roll_angle"][0], x[1]) < 1e-7
    assert rel(out["slosh_displacement"][0], x[4]) < 1e-7
    assert rel(out["roll_rate"][0], x[6]) < 1e-7


# --------------------------------------------------------------------------- limits and invariants


def test_vanishing_sloshing_mass_converges_to_slosh_off():
    """With the proportional inertia (m0/m) J the slosh-on model tends to the frozen liquid as m1 -> 0."""
    fill = 0.5
    t = np.arange(3001) * DT
    u = road(t)[None]
    off = sim.simulate(build_system(VEHICLE, LiquidParameters.from_tank(TANK, fill), slosh=False), u, DT)
    hc = float(TANK.centroid_height(fill))
    diffs = []
    for eps in (1e-2, 1e-3, 1e-4, 0.0):
        liquid = sloshing(fill, share=eps, fixed_height=hc, sloshing_height=0.1)
        on = sim.simulate(build_system(VEHICLE, liquid, slosh=True, fixed_liquid_inertia="proportional"), u, DT)
        diffs.append(max(rel(on[k][0], off[k][0]) for k in ("roll_angle", "body_acceleration", "load_transfer_ratio")))
    # every coupling term is proportional to m1: first-order convergence, ratio 0.1 per decade
    assert 0.05 < diffs[1] / diffs[0] < 0.2 and 0.05 < diffs[2] / diffs[1] < 0.2
    assert diffs[2] < 1e-3
    assert diffs[3] < 1e-12  # m1 = 0 exactly with h0 = centroid: the rigid liquid, to round-off


@pytest.mark.parametrize("fill", [0.1, 0.5, 0.9])
def test_fixed_liquid_inertia_mass_matrix_entries(fill):
    """M[theta, theta] = I_frame + J0 + m1 h1^2 with J0 = (m0/m) J or m0 h0^2; slosh off: I_frame + J."""
    liquid = sloshing(fill, share=0.4)
    m, m0, m1, h1 = liquid.liquid_mass, liquid.fixed_mass, liquid.sloshing_mass, liquid.sloshing_height
    j, r, frame = float(TANK.rigid_roll_inertia(fill)), TANK.radius, VEHICLE.sprung_roll_inertia
    prop = build_system(VEHICLE, liquid, slosh=True, fixed_liquid_inertia="proportional").mass
    point = build_system(VEHICLE, liquid, slosh=True, fixed_liquid_inertia="point_mass").mass
    assert prop[1, 1] == pytest.approx(frame + j * m0 / m + m1 * h1**2, rel=1e-14)
    assert point[1, 1] == pytest.approx(frame + m0 * r**2 + m1 * h1**2, rel=1e-14)  # h0 = R here
    assert prop[1, 4] == point[1, 4] == -m1 * h1
    for option in ("proportional", "point_mass"):  # the frozen liquid keeps J whatever the option
        off = build_system(VEHICLE, liquid, slosh=False, fixed_liquid_inertia=option).mass
        assert off[1, 1] == pytest.approx(frame + j, rel=1e-14)


def test_point_mass_of_a_full_tank_is_m_r_squared_not_j():
    """m1 -> 0 at F -> 1 with the circular-wall height h0 = R: the fixed part's inertia is m R^2 (the wall
    does not spin an inviscid liquid), against the frozen disc's J = 3/2 m R^2 about its bottom point O."""
    fill, r = 1.0, TANK.radius
    liquid = LiquidParameters.from_tank(TANK, fill, fixed_height=r)
    m, j = liquid.liquid_mass, liquid.rigid_roll_inertia
    assert j == pytest.approx(1.5 * m * r**2, rel=1e-6)  # disc about a rim point: m R^2 / 2 + m R^2
    point = build_system(VEHICLE, liquid, slosh=True, fixed_liquid_inertia="point_mass").mass
    prop = build_system(VEHICLE, liquid, slosh=True, fixed_liquid_inertia="proportional").mass
    assert point[1, 1] - VEHICLE.sprung_roll_inertia == pytest.approx(m * r**2, rel=1e-12)
    assert prop[1, 1] - VEHICLE.sprung_roll_inertia == pytest.approx(j, rel=1e-12)


def test_unknown_fixed_liquid_inertia_is_a_clear_error():
    with pytest.raises(ValueError, match=r"halfcar.fixed_liquid_inertia='spinning'.*allowed: proportional, "
                                         r"point_mass"):
        build_system(VEHICLE, sloshing(0.5), slosh=True, fixed_liquid_inertia="spinning")
    with pytest.raises(ValueError, match="halfcar.fixed_liquid_inertia=.spinning."):  # slosh off too: no silent typo
        build_system(VEHICLE, sloshing(0.5), slosh=False, fixed_liquid_inertia="spinning")


def test_identical_roads_give_no_roll_and_no_slosh():
    t = np.arange(3001) * DT
    same = np.stack([road(t)[0], road(t)[0]])[None]
    system = build_system(VEHICLE, sloshing(0.5), slosh=True)
    out = sim.simulate(system, same, DT)
    rolled = sim.simulate(system, np.stack([road(t)[0], np.zeros_like(t)])[None], DT)
    # symmetry makes these zero exactly in exact arithmetic; 1e-10 of the one-sided response is round-off
    for name in ("roll_angle", "roll_rate", "slosh_displacement", "load_transfer_ratio"):
        assert np.max(np.abs(out[name])) <= 1e-10 * np.max(np.abs(rolled[name]))
    assert np.max(np.abs(out["suspension_deflection_left"] - out["suspension_deflection_right"])) <= \
        1e-10 * np.max(np.abs(out["suspension_deflection_left"]))


@pytest.mark.parametrize(("slosh", "option"), [(True, "proportional"), (True, "point_mass"), (False, "point_mass")])
def test_exact_discretisation_conserves_energy_without_damping(slosh, option):
    vehicle = VehicleParameters.from_config(suspension_damping=0.0)
    liquid = sloshing(0.5, share=0.5, xi=0.0)
    system = build_system(vehicle, liquid, slosh=slosh, gravity_roll_stiffness=True, fixed_liquid_inertia=option)
    n_time = 20001
    x0 = np.random.default_rng(3).normal(scale=[0.01, 0.01, 0.005, 0.005, 0.02, 0.1, 0.1, 0.1, 0.1, 0.1])
    if not slosh:
        x0[[4, 9]] = 0.0
    x = sim.simulate(system, np.zeros((1, 2, n_time)), DT, initial=x0[None], states=True,
                     outputs=["roll_angle"])["state"][0]
    zb, th, zwl, zwr, y1, vb, om, vwl, vwr, v1 = x
    b, ks, kt, mw = vehicle.track_width, vehicle.suspension_stiffness, vehicle.tyre_stiffness, vehicle.unsprung_mass
    m = liquid.liquid_mass
    if slosh:
        m0, h0, m1, h1 = liquid.fixed_mass, liquid.fixed_height, liquid.sloshing_mass, liquid.sloshing_height
        i_rigid = vehicle.sprung_roll_inertia + fixed_inertia(liquid, option)
    else:
        m0, h0, m1, h1 = m, liquid.centroid_height, 0.0, 0.0
        i_rigid = vehicle.sprung_roll_inertia + liquid.rigid_roll_inertia
    # kinetic: the sloshing mass moves laterally at y1' - h1 theta' (the body's top moves to -y when theta > 0)
    kinetic = 0.5 * ((vehicle.sprung_mass + m) * vb**2 + i_rigid * om**2 + mw * (vwl**2 + vwr**2)
                     + m1 * (v1 - h1 * om) ** 2)
    # potential: springs, and gravity on heights Z + y sin(theta) + h cos(theta) to second order
    springs = 0.5 * ks * ((zb - b * th / 2 - zwl) ** 2 + (zb + b * th / 2 - zwr) ** 2) + \
        0.5 * kt * (zwl**2 + zwr**2) + 0.5 * liquid.stiffness * y1**2 * slosh
    gravity = G * (m1 * y1 * th - 0.5 * th**2 * (m0 * h0 + m1 * h1))
    energy = kinetic + springs + gravity
    # only round-off accumulates in x[k+1] = Ad x[k]: ~1e-13 over 2e4 steps; a dissipative or
    # inconsistent model drifts by percent
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-9


def test_static_deflection_matches_hand_calculation():
    fill = 0.5
    m_liquid = float(TANK.liquid_mass(fill))
    for mode, sprung, mb in (("frame_plus_liquid", 103.7, 103.7 + m_liquid), ("total", 300.0, 300.0)):
        vehicle = VehicleParameters.from_config(sprung_mass=sprung, sprung_mass_mode=mode)
        system = build_system(vehicle, sloshing(fill), slosh=True)
        static = static_deflection(system)
        np.testing.assert_allclose(static["suspension"], mb * G / (2 * 16000.0), rtol=1e-12)
        np.testing.assert_allclose(static["tyre"], (mb / 2 + 15.8) * G / 20000.0, rtol=1e-12)
        np.testing.assert_allclose(system.static_tyre_load, (mb / 2 + 15.8) * G, rtol=1e-12)
    # the hand numbers for the default vehicle at half fill (m_liquid = 141.37 kg)
    static = static_deflection(build_system(VEHICLE, LiquidParameters.from_tank(TANK, fill), slosh=False))
    np.testing.assert_allclose(static["suspension"], 245.07 * 9.81 / 32000, rtol=1e-4)


def test_constant_road_from_equilibrium_stays_put_and_loads_balance_moments():
    liquid = sloshing(0.9)
    u = np.zeros((1, 2, 2001))
    u[0, 1] = 0.02  # right track 2 cm higher
    for gravity in (True, False):
        system = build_system(VEHICLE, liquid, slosh=gravity, gravity_roll_stiffness=gravity)
        out = sim.simulate(system, u, DT, initial="equilibrium")
        for name in ("body_acceleration", "roll_rate", "roll_acceleration"):
            assert np.max(np.abs(out[name])) < 1e-12  # static: only round-off
        theta = out["roll_angle"][0, 0]
        assert np.ptp(out["roll_angle"]) < 1e-12 * theta and theta > 0  # right side up; round-off only
        fl = out["static_tyre_load_left"][0] + out["tyre_load_dynamic_left"][0, 0]
        fr = out["static_tyre_load_right"][0] + out["tyre_load_dynamic_right"][0, 0]
        assert np.isclose(fl + fr, 2 * system.static_tyre_load[0], rtol=1e-12)  # total weight unchanged
        assert np.isclose(out["load_transfer_ratio"][0, 0], (fr - fl) / (fr + fl), rtol=1e-12)
        # moments about the track centre: (F_R - F_L) B / 2 equals the weight times its lateral shift,
        # -h theta for each rigid mass and y1 - h1 theta for the sloshing mass (vertical forces only
        # without the gravity terms: equal loads)
        if gravity:
            y1 = out["slosh_displacement"][0, 0]
            shift = -(liquid.fixed_mass * liquid.fixed_height + liquid.sloshing_mass * liquid.sloshing_height) * theta \
                + liquid.sloshing_mass * y1
            assert y1 < 0 and fr < fl  # liquid and weight move to the low (left) side
            np.testing.assert_allclose((fr - fl) * VEHICLE.track_width / 2, G * shift, rtol=1e-9)
        else:
            np.testing.assert_allclose(fr, fl, rtol=1e-12)


def test_decoupled_eigenfrequencies_match_closed_forms():
    fill = 0.5
    liquid = sloshing(fill, omega=5.5)
    ks, kt, mw, b = 16000.0, 20000.0, 15.8, 0.75

    def omegas(system, dofs):
        idx = np.array(dofs)
        return np.sqrt(eigh(system.stiffness[np.ix_(idx, idx)], system.mass[np.ix_(idx, idx)], eigvals_only=True))

    off = build_system(VEHICLE, liquid, slosh=False, gravity_roll_stiffness=False)
    mb, ib = VEHICLE.sprung_mass + liquid.liquid_mass, VEHICLE.sprung_roll_inertia + liquid.rigid_roll_inertia
    np.testing.assert_allclose(omegas(off, [0]), np.sqrt(2 * ks / mb), rtol=1e-12)  # wheels locked
    np.testing.assert_allclose(omegas(off, [1]), np.sqrt(ks * b**2 / (2 * ib)), rtol=1e-12)
    np.testing.assert_allclose(omegas(off, [2, 3]), [np.sqrt((ks + kt) / mw)] * 2, rtol=1e-12)  # body locked
    grav = build_system(VEHICLE, liquid, slosh=False, gravity_roll_stiffness=True)
    hc = liquid.centroid_height
    np.testing.assert_allclose(omegas(grav, [1]), np.sqrt((ks * b**2 / 2 - G * liquid.liquid_mass * hc) / ib),
                               rtol=1e-12)
    on = build_system(VEHICLE, liquid, slosh=True)
    np.testing.assert_allclose(omegas(on, [4]), 5.5, rtol=1e-12)  # body locked: sqrt(k1 / m1)
    # statically the free surface acts as if the whole liquid sat at h0 = R when h1 = R - g / omega1^2
    k = on.stiffness[np.ix_([1, 4], [1, 4])]
    condensed = k[0, 0] - k[0, 1] ** 2 / k[1, 1]
    np.testing.assert_allclose(condensed, ks * b**2 / 2 - G * liquid.liquid_mass * TANK.radius, rtol=1e-12)
    # the state matrix carries the same undamped modes as (M, K)
    undamped = build_system(VehicleParameters.from_config(suspension_damping=0.0), sloshing(fill, omega=5.5, xi=0.0),
                            slosh=True)
    lam = np.linalg.eigvals(undamped.a)
    np.testing.assert_allclose(np.sort(np.abs(lam.imag))[::2], np.sort(omegas(undamped, range(5))), rtol=1e-9)
    assert np.max(np.abs(lam.real)) < 1e-9


# --------------------------------------------------------------------------- numerics


@pytest.mark.parametrize(("hold", "order"), [("zoh", 1), ("foh", 2), ("cubic", 4)])
def test_hold_convergence_order(hold, order):
    system = build_system(VEHICLE, sloshing(0.5), slosh=True)
    a, bmat = system.a, system.b
    t_end = 2.0
    fine = np.arange(int(round(t_end / 5e-4)) + 1) * 5e-4
    x = reference(lambda t, x: a @ x + bmat @ road(t), 10, fine)
    ref = system.c_out @ x + system.d_out @ road(fine)
    row = LINEAR_OUTPUTS.index("body_acceleration")
    errors = []
    for dt in (8e-3, 4e-3, 2e-3):
        t = np.arange(int(round(t_end / dt)) + 1) * dt
        y = sim.simulate(system, road(t)[None], dt, hold=hold, outputs=["body_acceleration"])["body_acceleration"][0]
        errors.append(np.max(np.abs(y - ref[row, ::int(round(dt / 5e-4))])))
    observed = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # asymptotic order within +-25%
    assert np.all(np.abs(observed - order) < 0.25 * order), observed


@pytest.mark.parametrize("hold", sim.HOLDS)
def test_two_level_scan_equals_plain_stepping(hold):
    systems = [build_system(VEHICLE, sloshing(f), slosh=s) for f in (0.1, 0.9) for s in (True, False)]
    n_time = 1013  # not a multiple of the block length
    rng = np.random.default_rng(7)
    u = rng.normal(scale=0.01, size=(len(systems), 2, n_time))
    x0 = rng.normal(scale=0.01, size=(len(systems), 10))
    for s, sy in enumerate(systems):
        x0[s, ~np.tile(sy.active, 2)] = 0.0
    out = sim.simulate(systems, u, DT, hold=hold, initial=x0, states=True)
    ad, b_stack, offsets = sim.hold_matrices(np.stack([s.a for s in systems]), np.stack([s.b for s in systems]),
                                             DT, hold=hold)
    for s in range(len(systems)):
        if hold != "cubic":
            ad1, b0, b1 = lti.discretise(systems[s].a, systems[s].b, DT, hold=hold)
            expected = lti.simulate(ad1, b0, b1, u[s].T, x0[s]).T
        else:  # plain loop with the cubic end extrapolation written out
            ue = np.concatenate([4 * u[s, :, :1] - 6 * u[s, :, 1:2] + 4 * u[s, :, 2:3] - u[s, :, 3:4], u[s],
                                 4 * u[s, :, -1:] - 6 * u[s, :, -2:-1] + 4 * u[s, :, -3:-2] - u[s, :, -4:-3]], axis=1)
            expected = np.empty((10, n_time))
            expected[:, 0] = x0[s]
            for k in range(n_time - 1):
                v = np.concatenate([ue[:, k + 1 + o] for o in offsets])
                expected[:, k + 1] = ad[s] @ expected[:, k] + b_stack[s] @ v
        # same arithmetic in another order: round-off only, bounded from the recursion (not from one CPU's
        # result: another BLAS kernel sums in another order); outputs y = C x + D u carry |C| times the state's
        atol = recursion_roundoff(ad[s], n_time) * np.max(np.abs(expected))
        np.testing.assert_allclose(out["state"][s], expected, rtol=0, atol=atol)
        y = systems[s].c_out @ expected + systems[s].d_out @ u[s]
        c, d = np.abs(systems[s].c_out), np.abs(systems[s].d_out)
        y_tol = c.sum(axis=1) * atol + 2 * (c.shape[1] + d.shape[1]) * np.finfo(float).eps * (
            c @ np.abs(expected) + d @ np.abs(u[s])).max(axis=1)
        for i, name in enumerate(LINEAR_OUTPUTS):
            np.testing.assert_allclose(out[name][s], y[i], rtol=0, atol=y_tol[i])


def test_cubic_hold_is_exact_for_cubic_roads():
    system = build_system(VEHICLE, sloshing(0.1), slosh=True)
    t = np.arange(801) * 2.5e-3
    cubic = lambda t: np.stack([0.01 * t - 0.02 * t**2 + 0.004 * t**3, -0.005 * t**2 + 0.003 * t**3])  # noqa: E731
    x = reference(lambda tt, x: system.a @ x + system.b @ cubic(tt), 10, t)
    out = sim.simulate(system, cubic(t)[None], 2.5e-3, hold="cubic", initial="zero", states=True)
    # exact hold: only the reference's and round-off errors remain
    assert rel(out["state"][0], x) < 1e-8


def test_chunks_and_reduce_give_the_same_numbers():
    systems = [build_system(VEHICLE, sloshing(f), slosh=s) for f in (0.1, 0.5, 0.9) for s in (True, False)]
    t = np.arange(1501) * DT
    u = np.stack([road(t, scale_right=0.5 + i) for i in range(len(systems))])
    full = sim.simulate(systems, u, DT)

    def reduce(chunk, sl):
        assert chunk["roll_angle"].shape[0] == sl.stop - sl.start <= 2
        return {"peak_roll": np.max(np.abs(chunk["roll_angle"]), axis=1), "ltr": chunk["load_transfer_ratio"][:, -1]}

    small = sim.simulate(systems, lambda sl: u[sl], DT, chunk_size=2, reduce=reduce)
    np.testing.assert_array_equal(small["peak_roll"], np.max(np.abs(full["roll_angle"]), axis=1))
    np.testing.assert_array_equal(small["ltr"], full["load_transfer_ratio"][:, -1])
    assert set(full) == set(OUTPUTS)
    for name, (_, _, dims) in OUTPUTS.items():
        assert full[name].shape == (len(systems), t.size)[:len(dims)]


# --------------------------------------------------------------------------- validation


def test_bad_parameters_raise_clear_errors():
    with pytest.raises(ValueError, match="vehicle.sprung_mass=-1"):
        VehicleParameters.from_config(sprung_mass=-1)
    with pytest.raises(ValueError, match="sprung_mass_mode='half'.*frame_plus_liquid, total"):
        VehicleParameters.from_config(sprung_mass_mode="half")
    with pytest.raises(ValueError, match="liquid.sloshing_mass.*m1 <= liquid_mass"):
        LiquidParameters.from_tank(TANK, 0.5, sloshing_mass=500.0, stiffness=1.0)
    with pytest.raises(ValueError, match="liquid.stiffness.*k1 > 0"):
        LiquidParameters.from_tank(TANK, 0.5, sloshing_mass=5.0)
    with pytest.raises(ValueError, match="liquid.fixed_mass"):
        LiquidParameters(liquid_mass=10, rigid_roll_inertia=1, centroid_height=0.1, fixed_mass=9, fixed_height=0.3,
                         sloshing_mass=2, sloshing_height=0.1, stiffness=10, damping=0)
    with pytest.raises(ValueError, match="less than the liquid mass .* at fill 0.9"):
        build_system(VehicleParameters.from_config(sprung_mass_mode="total"), LiquidParameters.from_tank(TANK, 0.9),
                     slosh=False)
    system = build_system(VEHICLE, LiquidParameters.from_tank(TANK, 0.5), slosh=False)
    with pytest.raises(ValueError, match="hold='linear' is not known; allowed: zoh, foh, cubic"):
        sim.simulate(system, np.zeros((1, 2, 10)), DT, hold="linear")
    with pytest.raises(ValueError, match=r"road has shape \(2, 10\); expected \(scenario=1"):
        sim.simulate(system, np.zeros((2, 10)), DT)
    with pytest.raises(ValueError, match="outputs=.*'pitch'"):
        sim.simulate(system, np.zeros((1, 2, 10)), DT, outputs=["pitch"])
    with pytest.raises(ValueError, match="initial='rest' is not known"):
        sim.simulate(system, np.zeros((1, 2, 10)), DT, initial="rest")
    assert len(STATE_NAMES) == 10


# --------------------------------------------------------------------------- tank above the roll axis


def _positions(q: np.ndarray, points: np.ndarray, *, slosh_point: float | None = None) -> np.ndarray:
    """Exact positions (N, 2) of body points ``(y, h)`` (h above the roll axis) for ``q = (Z_b, theta, y1)``.

    ``(y cos(theta) - h sin(theta), Z_b + y sin(theta) + h cos(theta))`` (docs/model/halfcar.md); with
    `slosh_point` the last row is the sloshing mass at ``(y1, slosh_point)`` in the body.
    """
    zb, th, y1 = q
    pts = points if slosh_point is None else np.vstack([points, [y1, slosh_point]])
    y, h = pts[:, 0], pts[:, 1]
    return np.stack([y * np.cos(th) - h * np.sin(th), zb + y * np.sin(th) + h * np.cos(th)], axis=1)


def _lagrangian_matrices(masses: np.ndarray, points: np.ndarray, *, slosh_point: float | None = None,
                         m1: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Mass matrix and gravity Hessian over ``(Z_b, theta, y1)`` by finite differences of the exact energies.

    ``T = 1/2 sum m |dp/dq q'|^2`` gives ``M = sum m J^T J`` (central differences, step 1e-6);
    ``V = g sum m z(q)``, Hessian by central second differences (step 1e-4).
    """
    mass = masses if slosh_point is None else np.append(masses, m1)

    def jac(q):
        cols = []
        for k in range(3):
            dq = np.zeros(3)
            dq[k] = 1e-6
            cols.append((_positions(q + dq, points, slosh_point=slosh_point)
                         - _positions(q - dq, points, slosh_point=slosh_point)) / 2e-6)
        return np.stack(cols, axis=-1)  # (N, 2, 3)

    j = jac(np.zeros(3))
    m_matrix = np.einsum("n,nia,nib->ab", mass, j, j)

    def potential(q):
        return G * float(mass @ _positions(q, points, slosh_point=slosh_point)[:, 1])

    step, hess = 1e-4, np.zeros((3, 3))
    for a in range(3):
        for b in range(3):
            da, db = np.eye(3)[a] * step, np.eye(3)[b] * step
            hess[a, b] = (potential(da + db) - potential(da - db) - potential(db - da) + potential(-da - db)) / (
                4 * step**2)
    return m_matrix, hess


def _two_points(mass: float, inertia: float, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Two points of mass/2 at ``(+-a, height)`` with roll inertia `inertia` about the origin: a rigid part."""
    a2 = inertia / mass - height**2  # 0: a point mass (both points at the same place)
    assert a2 >= -1e-12 * height**2, "the part cannot be two points: pick a lower height"
    a = np.sqrt(max(a2, 0.0))
    return np.full(2, mass / 2), np.array([[-a, height], [a, height]])


@pytest.mark.parametrize(("slosh", "option"), [(False, "point_mass"), (True, "proportional"), (True, "point_mass")])
def test_tank_height_zero_reproduces_the_roll_centre_model(slosh, option):
    # the module docstring's matrices, written out (heights and inertias about O)
    liquid = sloshing(0.5, share=0.4)
    vehicle = VehicleParameters.from_config(frame_cog_height=0.05, tank_height=0.0)
    system = build_system(vehicle, liquid, slosh=slosh, fixed_liquid_inertia=option)
    m = liquid.liquid_mass
    if slosh:
        m0, h0, m1, h1 = liquid.fixed_mass, liquid.fixed_height, liquid.sloshing_mass, liquid.sloshing_height
        j0 = liquid.rigid_roll_inertia * m0 / m if option == "proportional" else m0 * h0**2
        i_rigid = vehicle.sprung_roll_inertia + j0
    else:
        m0, h0, m1, h1 = m, liquid.centroid_height, 0.0, 0.0
        i_rigid = vehicle.sprung_roll_inertia + liquid.rigid_roll_inertia
    ks, b = vehicle.suspension_stiffness, vehicle.track_width
    kappa = G * (vehicle.sprung_mass * 0.05 + m0 * h0 + m1 * h1)
    np.testing.assert_allclose(system.mass[1, [1, 4]], [i_rigid + m1 * h1**2, -m1 * h1], rtol=1e-15)
    np.testing.assert_allclose(system.stiffness[1, [1, 4]], [ks * b**2 / 2 - kappa, m1 * G], rtol=1e-14)
    default = build_system(VehicleParameters.from_config(frame_cog_height=0.05), liquid, slosh=slosh,
                           fixed_liquid_inertia=option)
    for name in ("mass", "stiffness", "damping", "a", "b", "c_out", "d_out", "static_tyre_load"):
        np.testing.assert_array_equal(getattr(system, name), getattr(default, name), err_msg=name)


@pytest.mark.parametrize("mode", ["frame_plus_liquid", "total"])
def test_tank_height_closed_forms_of_the_frozen_liquid(mode):
    # slosh off: the frozen liquid (m, centroid h_c, J about O) rolls about an axis e below O:
    # J_axis = J + 2 m h_c e + m e^2 and the gravity roll stiffness g m (h_c + e); the frame stays as given
    e, fill, hf = 0.35, 0.5, 0.05
    liquid = LiquidParameters.from_tank(TANK, fill)
    m, hc, j = liquid.liquid_mass, liquid.centroid_height, liquid.rigid_roll_inertia
    sprung, inertia = (103.7, 89.7) if mode == "frame_plus_liquid" else (400.0, 150.0)
    vehicle = VehicleParameters.from_config(sprung_mass=sprung, sprung_roll_inertia=inertia, sprung_mass_mode=mode,
                                frame_cog_height=hf, tank_height=e)
    system = build_system(vehicle, liquid, slosh=False)
    ks, b = vehicle.suspension_stiffness, vehicle.track_width
    m_frame = sprung if mode == "frame_plus_liquid" else sprung - m
    # "total": the given inertia is the whole body's about the roll axis
    i_body = inertia + j + 2 * m * hc * e + m * e**2 if mode == "frame_plus_liquid" else inertia
    np.testing.assert_allclose(system.mass[1, 1], i_body, rtol=1e-14)
    np.testing.assert_allclose(system.mass[0, 0], m_frame + m, rtol=1e-15)
    np.testing.assert_allclose(system.stiffness[1, 1], ks * b**2 / 2 - G * (m_frame * hf + m * (hc + e)), rtol=1e-13)
    # only the roll entries change: translation, wheels and suspension rows are those of the roll-centre model
    ref = build_system(VehicleParameters.from_config(sprung_mass=sprung, sprung_roll_inertia=inertia,
                                                     sprung_mass_mode=mode, frame_cog_height=hf), liquid, slosh=False)
    keep = np.ones((5, 5), bool)
    keep[1, 1] = False
    np.testing.assert_array_equal(system.mass[keep], ref.mass[keep])
    np.testing.assert_array_equal(system.stiffness[keep], ref.stiffness[keep])
    np.testing.assert_allclose(system.static_tyre_load, ref.static_tyre_load, rtol=1e-14)  # solve's round-off


@pytest.mark.parametrize(("slosh", "option"), [(False, "point_mass"), (True, "proportional"), (True, "point_mass")])
def test_tank_height_matrices_equal_a_lagrangian_of_point_masses(slosh, option):
    # independent: the energies of explicit point masses in the rolled body, differentiated numerically.
    # The frozen liquid is a mirror-symmetric random cloud of points in the tank's section (its m, h_c and J
    # about O are the cloud's own sums); the frame is two points with its mass, inertia and centre-of-mass
    # height about the roll axis; with slosh, the fixed part is two points with m0, h0, (m0/m) J and the
    # sloshing mass a point (inertia of the fixed part about O: (m0/m) J, or m0 h0^2 for `point_mass`).
    e, hf = 0.4, 0.08
    rng = np.random.default_rng(7)
    half = rng.uniform([0.0, 0.0], [0.3, 0.3], size=(200, 2))
    cloud = np.vstack([half, half * [-1.0, 1.0]])  # mirrored: the centroid on the vertical through O, as modelled
    weights = np.tile(rng.uniform(0.5, 1.5, size=200), 2)
    weights *= 150.0 / weights.sum()
    m = float(weights.sum())
    hc = float(weights @ cloud[:, 1]) / m
    j = float(weights @ (cloud**2).sum(axis=1))
    m1, h0, h1, k1 = 0.35 * m, 0.12, 0.05, 0.35 * m * 30.0
    liquid = LiquidParameters(liquid_mass=m, rigid_roll_inertia=j, centroid_height=hc, fixed_mass=m - m1,
                              fixed_height=h0, sloshing_mass=m1, sloshing_height=h1, stiffness=k1, damping=1.0)
    vehicle = VehicleParameters.from_config(frame_cog_height=hf, tank_height=e)
    system = build_system(vehicle, liquid, slosh=slosh, fixed_liquid_inertia=option)
    fm, fp = _two_points(vehicle.sprung_mass, vehicle.sprung_roll_inertia, hf)
    if slosh:
        lm, lp = _two_points(m - m1, j * (m - m1) / m if option == "proportional" else (m - m1) * h0**2, h0)
        lp = lp + [0.0, e]
        masses, points = np.concatenate([fm, lm]), np.vstack([fp, lp])
        m_ref, v_ref = _lagrangian_matrices(masses, points, slosh_point=h1 + e, m1=m1)
        dofs = [0, 1, 4]
    else:
        masses, points = np.concatenate([fm, weights]), np.vstack([fp, cloud + [0.0, e]])
        m_ref, v_ref = _lagrangian_matrices(masses, points)
        dofs = [0, 1]
    sub = np.ix_(dofs, dofs)
    np.testing.assert_allclose(system.mass[sub], m_ref[np.ix_(range(len(dofs)), range(len(dofs)))],
                               rtol=1e-9, atol=1e-9)
    # stiffness = suspension + gravity Hessian (+ k1 on y1): remove the suspension and k1, compare gravity
    s = np.array([[1.0, -vehicle.track_width / 2], [1.0, vehicle.track_width / 2]])
    gravity = system.stiffness[np.ix_([0, 1], [0, 1])] - vehicle.suspension_stiffness * s.T @ s
    # atol: round-off of second differences of a ~700 J potential at step 1e-4 (~1e-5 N m); the e terms are ~600
    np.testing.assert_allclose(gravity, v_ref[:2, :2], rtol=1e-6, atol=1e-3)
    if slosh:
        np.testing.assert_allclose(system.stiffness[1, 4], v_ref[1, 2], rtol=1e-6)
        np.testing.assert_allclose(system.stiffness[4, 4], k1 + v_ref[2, 2], rtol=1e-9, atol=1e-3)


def test_raising_the_tank_lowers_the_roll_frequency_and_raises_the_gravity_term():
    liquid = LiquidParameters.from_tank(TANK, 0.7)
    heights = (0.0, 0.1, 0.2, 0.4)  # fill 0.7: roll unstable beyond e ~ 0.97 m
    systems = [build_system(VehicleParameters.from_config(tank_height=e), liquid, slosh=False) for e in heights]
    kappa = [s.vehicle.suspension_stiffness * s.vehicle.track_width**2 / 2 - s.stiffness[1, 1] for s in systems]
    # the destabilising term grows by g m per metre the tank is raised
    np.testing.assert_allclose(np.diff(kappa) / np.diff(heights), G * liquid.liquid_mass, rtol=1e-12)
    assert kappa[0] > 0

    def roll_frequency(system):  # the antisymmetric (roll) modes: theta and (Z_wR - Z_wL) / sqrt 2
        basis = np.zeros((5, 2))
        basis[1, 0] = 1.0
        basis[[2, 3], 1] = [-1.0 / np.sqrt(2), 1.0 / np.sqrt(2)]
        return np.sqrt(eigh(basis.T @ system.stiffness @ basis, basis.T @ system.mass @ basis, eigvals_only=True)[0])

    freqs = [roll_frequency(s) for s in systems]
    assert all(np.diff(freqs) < 0), freqs
    # with the slosh on the same holds, and the metacentre moves up with the tank: static roll stiffness
    # k_s B^2 / 2 - g (m_frame h_frame + m (R + e)) for the inviscid heights (h0 = R, h1 = R - g / omega1^2)
    on = [build_system(VehicleParameters.from_config(tank_height=e), sloshing(0.7, omega=5.5), slosh=True)
          for e in heights]
    for e, system in zip(heights, on):
        k = system.stiffness[np.ix_([1, 4], [1, 4])]
        ks, b = system.vehicle.suspension_stiffness, system.vehicle.track_width
        np.testing.assert_allclose(k[0, 0] - k[0, 1] ** 2 / k[1, 1],
                                   ks * b**2 / 2 - G * liquid.liquid_mass * (TANK.radius + e), rtol=1e-12)
    assert all(np.diff([roll_frequency(s) for s in on]) < 0)
