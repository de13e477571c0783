"""Equivalent model: the corrected Eq. 10 round trip and the constrained identification."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sloshride import GRAVITY, config, lti
from sloshride.slosh import equivalent, excitation, fitting
from sloshride.tank import Tank

STEP = {"type": "step", "acceleration": 5.0, "duration": 0.1}
TANK = Tank(radius=0.3, length=1.0, density=1000.0)
#: Fit threshold and model time step of the constrained method in the default run (the schema's defaults).
FIT = {"min_r2": config.defaults("fit")["min_r2"], "max_dt": config.defaults("equivalent")["max_dt"]}


def test_lti_foh_matches_solve_ivp_for_smooth_input():
    a = np.array([[0.0, 1.0], [-40.0, -0.8]])
    b = np.array([[0.0], [1.0]])
    t = np.arange(0, 2.0 + 1e-12, 1e-3)
    u = np.sin(7 * t)
    ad, b0, b1 = lti.discretise(a, b, 1e-3, hold="foh")
    x = lti.simulate(ad, b0, b1, u[:, None])
    ref = solve_ivp(lambda s, y: a @ y + b[:, 0] * np.sin(7 * s), (0, 2), [0, 0], t_eval=t, rtol=1e-11, atol=1e-13)
    # FOH interpolates u = sin(7t) with error <= dt^2 |u''| / 8 = 6.1e-6 of its amplitude; the response
    # inherits that relative error (4.1e-6 measured), ZOH would be O(dt) (3e-3 measured)
    err = np.abs(x[:, 0] - ref.y[0]).max() / np.abs(ref.y[0]).max()
    assert err < 6.2e-6
    ad, b0, b1 = lti.discretise(a, b, 1e-3, hold="zoh")
    err_zoh = np.abs(lti.simulate(ad, b0, b1, u[:, None])[:, 0] - ref.y[0]).max() / np.abs(ref.y[0]).max()
    assert err_zoh > 100 * err


def test_step_end_state_closed_form():
    # undamped oscillator under constant -a for T: y = -a/w^2 (1 - cos wT), v = -a/w sin wT
    w, a, T = 5.0, 5.0, 0.1
    y, v = equivalent.step_end_state(STEP, omega=w, xi=0.0)
    assert y == pytest.approx(-a / w**2 * (1 - np.cos(w * T)), rel=1e-9)
    assert v == pytest.approx(-a / w * np.sin(w * T), rel=1e-9)


def test_amplitude_phase_reproduces_initial_conditions():
    Y0, phi0 = equivalent.amplitude_phase(0.01, -0.2, omega=6.0, xi=0.1)
    wd = 6.0 * np.sqrt(1 - 0.01)
    assert Y0 * np.sin(phi0) == pytest.approx(0.01)
    assert Y0 * (-0.6 * np.sin(phi0) + wd * np.cos(phi0)) == pytest.approx(-0.2)


def test_free_decay_coefficients_match_simulated_moment():
    """Corrected Eq. 10 against the simulated moment of the same model after the step."""
    p = {"omega": 6.0, "xi": 0.12, "m1": 30.0, "h1": 0.2, "m0": 40.0, "h0": 0.3}
    t = np.arange(0, 3.0 + 1e-12, 1e-3)
    m = equivalent.moment_response(t, excitation.acceleration(STEP, t + 5e-4), hold="zoh", **p)
    y0, v0 = equivalent.step_end_state(STEP, omega=6.0, xi=0.12)
    Y0, phi0 = equivalent.amplitude_phase(y0, v0, omega=6.0, xi=0.12)
    c = equivalent.free_decay_coefficients(omega=6.0, xi=0.12, m1=30.0, h1=0.2, Y0=Y0)
    after = t >= 0.1
    np.testing.assert_allclose(m[after], fitting.damped_sinusoid(t[after] - 0.1, **c, phi0=phi0),
                               atol=1e-9 * np.abs(m).max())


def test_paper_method_round_trip():
    """parameters -> A..D (Eq. 10) -> parameters."""
    mass, hg = float(TANK.liquid_mass(0.5)), float(TANK.centroid_height(0.5))
    w, xi, m1, h1 = 6.1, 0.2, 50.0, 0.12
    y0, v0 = equivalent.step_end_state(STEP, omega=w, xi=xi)
    Y0, phi0 = equivalent.amplitude_phase(y0, v0, omega=w, xi=xi)
    c = equivalent.free_decay_coefficients(omega=w, xi=xi, m1=m1, h1=h1, Y0=Y0)
    a_fit, d_fit = fitting.rotate_phase(c["A"], c["D"], phi0, 0.0)  # as the fit (phi0 = 0) reports them
    p, flags = equivalent.paper_method({"A": a_fit, "B": c["B"], "C": c["C"], "D": d_fit}, phi0_fit=0.0,
                                       spec=STEP, liquid_mass=mass, centroid_height=hg)
    assert p["natural_frequency"] == pytest.approx(w, rel=1e-12)
    assert p["damping_ratio"] == pytest.approx(xi, rel=1e-12)
    assert p["sloshing_mass"] == pytest.approx(m1, rel=1e-6)
    assert p["sloshing_height"] == pytest.approx(h1, rel=1e-6)
    assert p["stiffness"] == pytest.approx(m1 * w**2, rel=1e-6)
    assert p["fixed_mass"] + p["sloshing_mass"] == pytest.approx(mass)
    assert p["fixed_mass"] * p["fixed_height"] + m1 * h1 == pytest.approx(mass * hg)
    assert flags == []


def test_paper_recipe_on_table3_gives_more_sloshing_mass_than_liquid():
    """The audit's finding: at 10 % fill Table 3 implies m1 ~ 40 kg, the liquid is 14.7 kg."""
    row = {"A": 4.142, "B": -0.8872, "C": 5.681, "D": -9.032}
    w = np.hypot(row["B"], row["C"])
    y0, v0 = equivalent.step_end_state(STEP, omega=w, xi=-row["B"] / w)
    _, phi0 = equivalent.amplitude_phase(y0, v0, omega=w, xi=-row["B"] / w)
    p, flags = equivalent.paper_method(row, phi0_fit=phi0, spec=STEP, liquid_mass=float(TANK.liquid_mass(0.1)),
                                       centroid_height=float(TANK.centroid_height(0.1)))
    assert 35 < p["sloshing_mass"] < 45
    assert any("m1 = " in f for f in flags)


@pytest.mark.parametrize(("b_stderr", "singular"), [(0.011, True), (0.002, False), (np.nan, False)])
def test_paper_method_is_singular_where_the_decay_rate_is_zero_within_its_error(b_stderr, singular):
    """B = -0.0057 1/s: zero within a standard error of 0.011 1/s (as at fills 0.4, 0.5 of the OpenFOAM data), Eq. 10's
    division by xi = -B/omega is then singular; resolved with a standard error of 0.002; unknown error: no flag."""
    row = {"A": -71.10, "B": -0.0057, "C": 6.609, "D": -25.67}
    w = np.hypot(row["B"], row["C"])
    y0, v0 = equivalent.step_end_state(STEP, omega=w, xi=-row["B"] / w)
    _, phi0 = equivalent.amplitude_phase(y0, v0, omega=w, xi=-row["B"] / w)
    p, flags = equivalent.paper_method(row, phi0_fit=phi0, spec=STEP, liquid_mass=float(TANK.liquid_mass(0.5)),
                                       centroid_height=float(TANK.centroid_height(0.5)), b_stderr=b_stderr)
    assert any(f.startswith(equivalent.SINGULAR) for f in flags) == singular
    assert np.isfinite(p["sloshing_mass"])  # the recipe's value is kept; the flag says it is undetermined


@pytest.mark.parametrize("with_excitation", [True, False])
def test_constrained_recovers_known_parameters(with_excitation):
    mass = float(TANK.liquid_mass(0.5))
    true = {"omega": 6.6, "xi": 0.05, "m1": 60.0, "h1": 0.15, "m0": mass - 60.0, "h0": 0.3}
    tf = np.arange(0, 5.0 + 1e-9, 1e-3)
    m = equivalent.moment_response(tf, excitation.acceleration(STEP, tf + 5e-4), hold="zoh", **true)[::10]
    t = tf[::10]
    m = m + 0.01 * np.abs(m).max() * np.random.default_rng(1).standard_normal(m.size)
    if not with_excitation:
        t, m = t[10:], m[10:]
    p, se, flags, r2 = equivalent.constrained_method(
        t, m, spec=STEP, liquid_mass=mass, centroid_height=float(TANK.centroid_height(0.5)), radius=0.3,
        guess={"natural_frequency": 6.0, "damping_ratio": 0.1}, heights="free", **FIT)
    assert r2 > 0.99
    assert p["natural_frequency"] == pytest.approx(6.6, rel=0.005)
    assert p["damping_ratio"] == pytest.approx(0.05, abs=0.005)
    # 1 % noise: m1 and h1 within 4 standard errors and 10 %
    assert abs(p["sloshing_mass"] - 60.0) < max(4 * se["sloshing_mass"], 1e-9)
    assert p["sloshing_mass"] == pytest.approx(60.0, rel=0.1)
    assert p["sloshing_height"] == pytest.approx(0.15, rel=0.1)
    if with_excitation:
        assert p["fixed_height"] == pytest.approx(0.3, rel=0.1)
        assert flags == []
    else:
        assert any("h0 not identifiable" in f for f in flags)


def test_moment_of_a_full_rigid_liquid_is_m_a_h():
    # m1 = 0: only the fixed mass, M = -m0 h0 a
    t = np.arange(0, 0.2, 1e-3)
    a = excitation.acceleration(STEP, t)
    m = equivalent.moment_response(t, a, omega=5, xi=0.1, m1=0.0, h1=0.1, m0=100.0, h0=0.3, g=GRAVITY)
    np.testing.assert_allclose(m, -100 * 0.3 * a)


def test_constrained_with_circular_heights_recovers_the_sloshing_mass():
    """h0 = R, h1 = R - g/omega^2 (the circular wall): omega, xi and m1 alone are fitted, even undamped."""
    mass, radius = float(TANK.liquid_mass(0.5)), 0.3
    omega, m1 = 6.66, 80.0
    true = {"omega": omega, "xi": 0.002, "m1": m1, "h1": radius - GRAVITY / omega**2, "m0": mass - m1, "h0": radius}
    tf = np.arange(0, 5.0 + 1e-9, 1e-3)
    m = equivalent.moment_response(tf, excitation.acceleration(STEP, tf + 5e-4), hold="zoh", **true)[::5]
    m = m + 0.01 * np.abs(m).max() * np.random.default_rng(2).standard_normal(m.size)
    p, _se, flags, r2 = equivalent.constrained_method(
        tf[::5], m, spec=STEP, liquid_mass=mass, centroid_height=float(TANK.centroid_height(0.5)), radius=radius,
        guess={"natural_frequency": 6.5, "damping_ratio": 0.01}, heights="circular", **FIT)
    assert flags == [] and r2 > 0.99
    # 1 % noise on 1001 samples: m1 to 2 %, omega to 0.1 %
    assert p["sloshing_mass"] == pytest.approx(m1, rel=0.02)
    assert p["natural_frequency"] == pytest.approx(omega, rel=1e-3)
    assert p["fixed_height"] == radius
    assert p["sloshing_height"] == pytest.approx(radius - GRAVITY / p["natural_frequency"] ** 2, rel=1e-12)
    with pytest.raises(ValueError, match="heights='round' is not known; allowed: circular, free"):
        equivalent.constrained_method(tf[::5], m, spec=STEP, liquid_mass=mass, centroid_height=0.17, radius=radius,
                                      guess={"natural_frequency": 6.5, "damping_ratio": 0.01}, heights="round",
                                      **FIT)
