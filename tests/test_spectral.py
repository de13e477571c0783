"""Expected response by random-vibration theory (sloshride.vehicle.spectral) against independent answers."""

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov
from scipy.signal import tf2ss
from scipy.special import erfc

from sloshride import GRAVITY
from sloshride.tank import Tank
from sloshride.vehicle import halfcar, metrics, road, spectral

TANK = Tank(radius=0.3, length=1.0, density=1000.0)
VEHICLE = halfcar.VehicleParameters.from_config()


def system(fill: float = 0.5, *, slosh: bool = True, xi: float = 0.05, omega: float = 6.1) -> halfcar.HalfCarSystem:
    """Half-car with illustrative slosh parameters (m1 = 0.4 m, h0 = R, h1 = R - g / omega^2)."""
    m1 = 0.4 * float(TANK.liquid_mass(fill))
    liquid = halfcar.LiquidParameters.from_tank(TANK, fill, sloshing_mass=m1, stiffness=m1 * omega**2,
                                                damping=2 * xi * omega * m1, fixed_height=TANK.radius,
                                                sloshing_height=TANK.radius - GRAVITY / omega**2)
    return halfcar.build_system(VEHICLE, liquid, slosh=slosh)


def series(first, second):
    """State space of `second` driven by the output of `first` (each (A, B, C, D))."""
    a1, b1, c1, d1 = first
    a2, b2, c2, d2 = second
    n1, n2 = a1.shape[0], a2.shape[0]
    a = np.block([[a1, np.zeros((n1, n2))], [b2 @ c1, a2]])
    return a, np.vstack([b1, b2 @ d1]), np.hstack([d2 @ c1, c2]), d2 @ d1


def weighting_ss(weighting: str):
    """ISO 2631-1 weighting as a cascade of its analog sections (the definition the metrics module filters with)."""
    ss = None
    for num, den, _ in metrics._analog_sections(metrics.weighting_parameters(weighting)):
        sec = tuple(np.atleast_2d(m) for m in tf2ss(np.trim_zeros(num, "f"), den))
        ss = sec if ss is None else series(ss, sec)
    return ss


#: ISO 2631-1 weightings of the half-car's outputs: Wk vertical, We rotational (Table 1 of the standard).
ISO2631_AXES = {"body_acceleration_wk": ("body_acceleration", "Wk"),
                "roll_acceleration_we": ("roll_acceleration", "We")}


def lyapunov_variances(sys_: halfcar.HalfCarSystem, road_class: str, speed: float, rho: float) -> dict:
    """Exact stationary variances of every spectral output: half-car + first-order road filters (+ weightings).

    Road: ``z' = -alpha z + beta w``, alpha = 2 pi n00 u, beta = 2 pi n0 sqrt(Gd0 u), w of unit one-sided PSD
    (intensity 1/2); rho = 0: two independent filters, rho = 1: one filter under both wheels.
    """
    a, b, c, d = spectral.active_state_space(sys_)
    alpha = 2 * np.pi * road.DEFAULT_N00 * speed
    beta = 2 * np.pi * road.ISO8608_N0 * np.sqrt(road.iso8608_gd0(road_class) * speed)
    mix = np.eye(2) if rho == 0 else np.ones((2, 1))  # u = mix z
    r = mix.shape[1]
    plant = (np.block([[a, b @ mix], [np.zeros((r, a.shape[0])), -alpha * np.eye(r)]]),
             np.vstack([np.zeros((a.shape[0], r)), beta * np.eye(r)]), np.hstack([c, d @ mix]),
             np.zeros((c.shape[0], r)))
    out = {}
    names = list(halfcar.LINEAR_OUTPUTS)
    for name, (base, weighting) in {None: (None, None), **ISO2631_AXES}.items():
        if name is None:
            aa, gg, cc = plant[0], plant[1], plant[2]
        else:
            row = names.index(base)
            aa, gg, cc, _ = series((plant[0], plant[1], plant[2][row:row + 1], plant[3][row:row + 1]),
                                   weighting_ss(weighting))
        p = solve_continuous_lyapunov(aa, -0.5 * gg @ gg.T)
        cov = cc @ p @ cc.T
        if name is None:
            out.update({n: cov[i, i] for i, n in enumerate(names)})
            fl, fr = sys_.static_tyre_load
            il, ir = names.index("tyre_load_dynamic_left"), names.index("tyre_load_dynamic_right")
            ltr = np.zeros(len(names))
            ltr[[il, ir]] = [-1 / (fl + fr) - (fr - fl) / (fl + fr) ** 2, 1 / (fl + fr) - (fr - fl) / (fl + fr) ** 2]
            out["load_transfer_ratio"] = ltr @ cov @ ltr
        else:
            out[name] = cov[0, 0]
    return out


ROLL_OUTPUTS = ("roll_angle", "roll_rate", "roll_acceleration", "roll_acceleration_we", "slosh_displacement",
                "load_transfer_ratio")
CASES = [(0.5, True, 0.05), (0.1, True, 0.005), (0.9, False, 0.05), (0.5, True, 0.3)]


@pytest.mark.parametrize("rho", [0.0, 1.0])
@pytest.mark.parametrize("speed", [1.4, 5.0])
@pytest.mark.parametrize("fill,slosh,xi", CASES)
def test_quadrature_matches_lyapunov(fill, slosh, xi, speed, rho):
    sys_ = system(fill, slosh=slosh, xi=xi)
    exact = lyapunov_variances(sys_, "E", speed, rho)
    sp = spectral.output_psd(sys_, spectral.TwoTrackRoad("E", speed, coherence=rho))
    for name in spectral.SPECTRAL_OUTPUTS:
        if (rho == 1.0 and name in ROLL_OUTPUTS) or (name == "slosh_displacement" and not slosh):
            continue  # zero (test_identical_tracks_give_no_roll)
        assert sp.variance(name) == pytest.approx(exact[name], rel=spectral.QUADRATURE_RTOL), name


@pytest.mark.parametrize("fill,slosh,xi", CASES)
def test_identical_tracks_give_no_roll(fill, slosh, xi):
    """Coherence 1: both wheels see the same road; the symmetric car only heaves (round-off: H_L + H_R ~ eps H)."""
    sys_ = system(fill, slosh=slosh, xi=xi)
    same = spectral.output_psd(sys_, spectral.TwoTrackRoad("E", 1.4, coherence=1.0))
    apart = spectral.output_psd(sys_, spectral.TwoTrackRoad("E", 1.4, coherence="isotropic",
                                                            track_width=VEHICLE.track_width))
    for name in ROLL_OUTPUTS[:-2] + ROLL_OUTPUTS[-1:]:
        assert abs(same.variance(name)) <= 1e3 * np.finfo(float).eps * apart.variance(name), name
    assert same.variance("body_acceleration") > apart.variance("body_acceleration")  # in-phase wheels heave more


@pytest.mark.parametrize("fill,slosh,xi", CASES)
def test_isotropic_quadrature_converges(fill, slosh, xi):
    """No rational form on the isotropic road: the rule against one with twice the order and 3x the panels."""
    sys_ = system(fill, slosh=slosh, xi=xi)
    tracks = spectral.TwoTrackRoad("E", 1.4, coherence="isotropic", track_width=VEHICLE.track_width)
    rule = spectral.output_psd(sys_, tracks)
    fine = spectral.output_psd(sys_, tracks, order=2 * spectral.PANEL_ORDER, per_decade=3 * spectral.PANELS_PER_DECADE)
    for name in spectral.SPECTRAL_OUTPUTS:
        if name == "slosh_displacement" and not slosh:
            continue
        assert rule.variance(name) == pytest.approx(fine.variance(name), rel=spectral.QUADRATURE_RTOL), name


@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.7])
def test_sdof_under_white_noise(zeta):
    """m x'' + c x' + k x = F, F white of one-sided PSD G0: sigma_x^2 = G0 / (4 k c), sigma_v^2 = G0 / (4 m c)."""
    m, k, g0 = 2.0, 800.0, 3.0
    c = 2 * zeta * np.sqrt(k * m)
    a, b = np.array([[0.0, 1.0], [-k / m, -c / m]]), np.array([[0.0], [1.0 / m]])
    f, w, f_lo, f_hi = spectral.frequency_grid(np.linalg.eigvals(a), 1e-3 * np.sqrt(k / m) / (2 * np.pi))
    h = spectral.frequency_response(a, b, np.eye(2), np.zeros((2, 1)), f)[:, :, 0]
    var = spectral.integrate(f, w, f_lo, f_hi, g0 * np.abs(h.T) ** 2)
    assert var[0] == pytest.approx(g0 / (4 * k * c), rel=spectral.QUADRATURE_RTOL)
    assert var[1] == pytest.approx(g0 / (4 * m * c), rel=spectral.QUADRATURE_RTOL)


def test_class_scales_rms_and_leaves_slosh_changes():
    """Variances are linear in Gd(n0): class D -> E (x4) doubles every r.m.s.; slosh changes stay."""
    tracks = {c: spectral.TwoTrackRoad(c, 1.4, coherence="isotropic", track_width=VEHICLE.track_width) for c in "DE"}
    values = {(c, s): spectral.expected_indicators(system(0.3, slosh=s), tracks[c], duration=20.0)
              for c in "DE" for s in (False, True)}
    ratio = np.sqrt(road.iso8608_gd0("E") / road.iso8608_gd0("D"))
    for name in spectral.RMS_INDICATORS:
        for s in (False, True):
            if name == "slosh_displacement_rms" and not s:
                continue
            assert values["E", s][name][0] == pytest.approx(ratio * values["D", s][name][0], rel=1e-12), name
        if name != "slosh_displacement_rms":
            change = [values[c, True][name][0] / values[c, False][name][0] - 1 for c in "DE"]
            assert change[1] == pytest.approx(change[0], rel=1e-10, abs=1e-14), name


def test_davenport_against_poisson_peak_distribution():
    """Davenport's two terms against the exact mean of the Poisson up-crossing law ``P(max < x) = exp(-N e^(-x^2/2))``:
    the residual is his next term, ``-(pi^2 / 12 + gamma^2 / 2) / (2 ln N)^(3/2)``, to within its own size."""
    from scipy.integrate import quad
    for n in (1e2, 1e4, 1e6):
        exact = quad(lambda x, n=n: -np.expm1(-n * np.exp(-x * x / 2)), 0, 60, points=[np.sqrt(2 * np.log(n))],
                     limit=200)[0]
        nxt = -(np.pi**2 / 12 + spectral.EULER_GAMMA**2 / 2) / (2 * np.log(n)) ** 1.5
        residual = exact - float(spectral.davenport_peak_factor(n))
        assert nxt < residual < 0.5 * nxt
    with pytest.raises(ValueError, match="more than e expected crossings"):
        spectral.davenport_peak_factor(2.0)


def test_rice_and_exceedance_closed_forms():
    """SDOF under white noise: zero-crossing rate sigma_v / (2 pi sigma_x) = f_n; Gaussian tail Phi(-1)."""
    m, k, c, g0 = 2.0, 800.0, 4.0, 1.0
    rate = spectral.rice_rate(0.0, np.sqrt(g0 / (4 * k * c)), np.sqrt(g0 / (4 * m * c)))
    assert rate == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=1e-14)
    assert spectral.rice_rate(2.0, 1.0, 2 * np.pi) == pytest.approx(np.exp(-2.0), rel=1e-14)
    assert spectral.gaussian_exceedance(1.0, 1.0) == pytest.approx(0.15865525393145705, rel=1e-14)
    assert spectral.gaussian_exceedance(3.0, 2.0) == pytest.approx(0.06680720126885807, rel=1e-14)


def test_monte_carlo_with_linear_tyre_converges_to_spectral():
    """24 isotropic class-E records of 60 s (first 10 s dropped), linear tyre: the mean of the per-record mean
    squares lies within 4 standard errors of the spectral variance, for every output; the fraction of time with a
    negative tyre load likewise."""
    from sloshride.vehicle import simulate
    n_rec, duration, dt, skip = 24, 60.0, 2e-3, 5000
    sys_ = system(0.1, slosh=True)
    tracks = spectral.TwoTrackRoad("F", 1.4, coherence="isotropic", track_width=VEHICLE.track_width)
    sp = spectral.output_psd(sys_, tracks)
    roads = np.stack([road.two_track_profiles("F", 1.4, duration, dt, seed, track_width=VEHICLE.track_width)
                      for seed in range(n_rec)])
    out = simulate.simulate([sys_] * n_rec, roads, dt, outputs=list(halfcar.LINEAR_OUTPUTS), tyre_contact="linear")
    for name, (base, weighting) in ISO2631_AXES.items():
        out[name] = metrics.weighted_signal(out[base], dt, weighting)
    for name in [*halfcar.LINEAR_OUTPUTS, *ISO2631_AXES]:
        ms = np.mean(out[name][:, skip:] ** 2, axis=1)
        se = ms.std(ddof=1) / np.sqrt(n_rec)
        assert abs(ms.mean() - sp.variance(name)) < 4 * se, name
    static = sys_.static_tyre_load[0]
    frac = np.mean(out["tyre_load_dynamic_left"][:, skip:] < -static, axis=1)
    expected = spectral.gaussian_exceedance(static, np.sqrt(sp.variance("tyre_load_dynamic_left")))
    assert expected > 1e-3  # the check has lift-offs to count
    assert abs(frac.mean() - expected) < 4 * frac.std(ddof=1) / np.sqrt(n_rec)


def test_variances_over_speeds_match_single_speeds():
    """One frequency response for many speeds: the same variances as one rule per speed."""
    sys_ = system(0.5)
    speeds = np.array([0.7, 1.4, 6.0])
    many = spectral.variances_over_speeds(sys_, "E", speeds, coherence="isotropic", track_width=VEHICLE.track_width)
    for i, u in enumerate(speeds):
        one = spectral.output_psd(sys_, spectral.TwoTrackRoad("E", u, coherence="isotropic",
                                                              track_width=VEHICLE.track_width))
        for name in spectral.SPECTRAL_OUTPUTS:
            assert many[name][i] == pytest.approx(one.variance(name), rel=spectral.QUADRATURE_RTOL), name


def test_expected_indicators_wire_the_estimates():
    """The indicators from the variances: worse side, relative tyre load, Davenport with N = 2 nu0 T (both signs of
    |roll|), P(F_dyn < -F_s) per tyre, Rice's rate on the band-limited load rate, Poisson probability in T."""
    sys_ = system(0.1)
    tracks = spectral.TwoTrackRoad("F", 1.4, coherence="isotropic", track_width=VEHICLE.track_width)
    got = {k: v[0] for k, v in spectral.expected_indicators(sys_, tracks, duration=40.0).items()}
    sp = spectral.output_psd(sys_, tracks)
    sig, rate = np.sqrt(sp.variance("roll_angle")), np.sqrt(sp.variance("roll_rate"))
    n = 2 * 40.0 * rate / (2 * np.pi * sig)
    assert got["roll_angle_peak"] == pytest.approx(
        sig * (np.sqrt(2 * np.log(n)) + 0.5772156649015329 / np.sqrt(2 * np.log(n))), rel=1e-12)
    fs = sys_.static_tyre_load[0]
    tyre = np.sqrt(sp.variance("tyre_load_dynamic_left"))
    assert got["tyre_lift_off_left"] == pytest.approx(0.5 * erfc(fs / tyre / np.sqrt(2)), rel=1e-12)
    assert got["relative_dynamic_tyre_load"] == pytest.approx(
        max(tyre, np.sqrt(sp.variance("tyre_load_dynamic_right"))) / fs, rel=1e-12)
    band = sp.frequency <= spectral.ISO8608_N_MAX * 1.4
    load_rate = np.sqrt(np.sum((sp.psd["tyre_load_dynamic_left"] * (2 * np.pi * sp.frequency) ** 2 * sp.weights)[band])
                        + sp.psd["tyre_load_dynamic_left"][0] * (2 * np.pi * sp.frequency[0]) ** 2 * sp.f_lo)
    one = load_rate / (2 * np.pi * tyre) * np.exp(-0.5 * (fs / tyre) ** 2)
    assert got["lift_off_rate"] == pytest.approx(2 * one, rel=1e-6)  # both tyres alike
    assert got["lift_off"] == pytest.approx(1 - np.exp(-got["lift_off_rate"] * 40.0), rel=1e-12)
