"""Tests of sloshride.vehicle.metrics against ISO 2631-1 tables and closed forms."""

import numpy as np
import pytest
from scipy.optimize import brentq

from sloshride.vehicle import metrics

# ISO 2631-1:1997 Tables 3 and 4, weighting factor x 1000 at the nominal
# one-third-octave frequencies, as reprinted in two independent public code
# bases (a Python ISO 2631 analyser and a C# ride-comfort tool found with the
# code search; the two agree on every shared entry).
NOMINAL_HZ = [0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5,
              3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80]
TABLE = {
    "Wk": [31.2, 48.6, 79.0, 121, 182, 263, 352, 418, 459, 477, 482, 484, 494, 531, 631,
           804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132],
    "Wd": [62.4, 97.3, 158, 243, 365, 530, 713, 853, 944, 992, 1011, 1008, 968, 890, 776,
           642, 512, 409, 323, 253, 212, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1],
    "We": [62.5, 97.5, 159, 245, 368, 536, 723, 862, 939, 941, 880, 772, 632, 512, 409,
           323, 253, 202, 160, 125, 100, 80.1, 62.5, 50.0, 39.9, 31.6, 24.7, 19.4, 14.8, 10.5],
}
# Wd at 10 Hz is printed 212, but the standard's own transfer function gives
# 202, and so does the 1/f slope between its tabulated neighbours (see
# test_wd_10hz_table_entry_is_a_misprint); excluded from the table comparison.
MISPRINTS = {("Wd", 10)}


def half_unit_in_last_digit(value):
    """Rounding half-width of a 3-significant-figure table entry."""
    return 0.5 * 10.0 ** (np.floor(np.log10(value)) - 2)


@pytest.mark.parametrize("name", ["Wk", "Wd", "We"])
def test_weighting_matches_iso2631_tables(name):
    # The tables are evaluated at the nominal frequencies (checked: at the exact
    # centres 10^(n/10) the 0.125 and 0.16 Hz entries would be off by 1.5-2 %).
    for f, entry in zip(NOMINAL_HZ, TABLE[name]):
        if (name, f) in MISPRINTS:
            continue
        got = 1000 * float(metrics.iso2631_weighting(f, name))
        # rounding of the printed value, plus 1e-3 of it for the 2-3 digit constants
        assert got == pytest.approx(entry, abs=half_unit_in_last_digit(entry) + 1e-3 * entry), (name, f)


def test_wd_10hz_table_entry_is_a_misprint():
    w10 = 1000 * float(metrics.iso2631_weighting(10.0, "Wd"))
    # Above f4 = 2 Hz, Wd falls as 1/f: the geometric mean of the 8 and 12.5 Hz
    # entries (253, 161) interpolates 10 Hz to 201.8; within their rounding.
    assert w10 == pytest.approx(np.sqrt(253 * 161), rel=0.005)
    assert abs(w10 - 212) > 0.04 * 212


@pytest.mark.parametrize("name, f, value", [
    # ISO 8041-1:2017 Annex B design-goal factors at the exact band centres,
    # 4 significant figures (phonometry reference data, tests/reference_data/vibration.py)
    ("Wk", 10 ** 0.8, 1.054), ("Wd", 1.0, 1.011), ("We", 10 ** 0.9, 0.1263)])
def test_weighting_matches_iso8041_design_goals(name, f, value):
    half_unit = 0.5e-3 * 10 ** np.floor(np.log10(value))  # rounding of 4 significant figures
    assert float(metrics.iso2631_weighting(f, name)) == pytest.approx(value, abs=half_unit)


def test_digital_filter_rms_of_sinusoids():
    dt = 1e-3
    t = np.arange(0, 20.0, dt)
    freqs = np.array([0.5, 1, 2, 4, 8, 16, 31.5, 63])
    x = 2.0 * np.sin(2 * np.pi * freqs[:, None] * t)  # (frequency, time)
    steady = t >= 10.0  # high-pass transient ~ exp(-1.78 t): < 1e-7 after 10 s
    for name in ["Wk", "Wd", "We"]:
        y = metrics.weighted_signal(x, dt, name)  # vectorised over the leading axis
        got = metrics.rms(y[:, steady])  # 10 s = whole periods of every tone
        expected = 2.0 / np.sqrt(2) * metrics.iso2631_weighting(freqs, name)
        # documented bilinear (pre-warped) error at dt = 1 ms: 0.13 % to 20 Hz, 1.4 % at 80 Hz
        tol = np.where(freqs <= 20, 0.0013, 0.014)
        np.testing.assert_array_less(np.abs(got / expected - 1), tol)


def test_weighted_rms_equals_rms_of_weighted_signal_and_scales():
    dt = 1e-3
    x = np.random.default_rng(0).standard_normal((3, 5000))
    np.testing.assert_allclose(metrics.weighted_rms(x, dt, "Wk"),
                               metrics.rms(metrics.weighted_signal(x, dt, "Wk")), rtol=1e-12)
    np.testing.assert_allclose(metrics.weighted_rms(3 * x, dt, "Wk"),
                               3 * metrics.weighted_rms(x, dt, "Wk"), rtol=1e-12)


def test_rms_and_peak_closed_forms():
    t = np.arange(0, 2.0, 1e-3)
    x = 3.0 * np.sin(2 * np.pi * 5 * t)  # whole periods
    assert float(metrics.rms(x)) == pytest.approx(3 / np.sqrt(2), rel=1e-12)
    assert float(metrics.peak(-x)) == pytest.approx(3.0, rel=1e-9)


def test_vdv_of_sinusoid_closed_form():
    dt, amplitude, f = 1e-3, 1.5, 4.0
    t = np.arange(0, 10.0, dt)  # 40 whole periods, 250 samples each
    x = amplitude * np.sin(2 * np.pi * f * t)
    # integral_0^T A^4 sin^4 = 3 A^4 T / 8; the sample sum is exact for whole periods
    assert float(metrics.vdv(x, dt, None)) == pytest.approx(amplitude * (3 * 10.0 / 8) ** 0.25, rel=1e-12)


def test_weighted_vdv_of_long_sinusoid():
    dt, f, duration = 1e-3, 4.0, 400.0
    t = np.arange(0, duration, dt)
    x = np.sin(2 * np.pi * f * t)
    expected = metrics.iso2631_weighting(f, "Wk") * (3 * duration / 8) ** 0.25
    # Filter error at 4 Hz < 0.01 %; the start-up transient lasts ~2 s out of 400 s,
    # at most 0.5 % of the fourth-power integral, hence < 0.13 % on its fourth root.
    assert float(metrics.vdv(x, dt, "Wk")) == pytest.approx(expected, rel=0.002)


@pytest.mark.parametrize("aw, label", [
    (0.0, "not uncomfortable"),
    (0.3, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.4, "a little uncomfortable"),
    (0.55, "a little uncomfortable to fairly uncomfortable"),
    (0.7, "fairly uncomfortable"),
    (0.9, "fairly uncomfortable to uncomfortable"),
    (1.1, "uncomfortable"),
    (1.3, "uncomfortable to very uncomfortable"),
    (2.0, "very uncomfortable"),
    (2.2, "very uncomfortable to extremely uncomfortable"),
    (3.0, "extremely uncomfortable"),
])
def test_comfort_label_annex_c(aw, label):
    assert metrics.comfort_label(aw) == label


def test_comfort_label_keeps_array_shape():
    labels = metrics.comfort_label([[0.1, 3.0]])
    assert labels.shape == (1, 2) and labels[0, 1] == "extremely uncomfortable"


def test_load_transfer_ratio_limits():
    assert float(metrics.load_transfer_ratio(800.0, 800.0)) == 0.0
    assert float(metrics.load_transfer_ratio(0.0, 900.0)) == 1.0  # left wheel unloaded
    assert float(metrics.load_transfer_ratio(900.0, 0.0)) == -1.0
    fl = np.full((3, 10), 500.0)
    fr = np.linspace(0, 1000, 30).reshape(3, 10)
    np.testing.assert_allclose(metrics.load_transfer_ratio(fl, fr), (fr - 500) / (fr + 500))


def damped(t, sigma, omega):
    return np.exp(-sigma * t) * np.sin(omega * t)


def analytic_settling(sigma, omega, band):
    """Last exit of |x| from band * peak for x = exp(-sigma t) sin(omega t), by root finding."""
    phase = np.arctan2(omega, sigma)  # local maxima of |x| at (phase + k pi) / omega
    extrema = (phase + np.pi * np.arange(200)) / omega
    values = np.abs(damped(extrema, sigma, omega))
    threshold = band * values[0]
    k = np.nonzero(values > threshold)[0][-1]
    zero = (k + 1) * np.pi / omega  # next zero after that maximum
    return brentq(lambda s: abs(damped(s, sigma, omega)) - threshold, extrema[k], zero, xtol=1e-12)


def test_settling_time_of_damped_sinusoids():
    dt = 1e-3
    t = np.arange(0, 20.0, dt)
    params = [(0.5, 2 * np.pi * 1.5), (1.2, 2 * np.pi * 0.8)]
    x = np.stack([damped(t, s, w) for s, w in params])  # (scenario, time)
    got = metrics.settling_time(t, x, after=0.0, band=0.05)
    expected = [analytic_settling(s, w, 0.05) for s, w in params]
    # sampled peak low by <= (omega dt)^2 / 8 relative and linear interpolation
    # of |x| in the crossing: both < 1e-5 s here; 1e-4 s leaves margin
    np.testing.assert_allclose(got, expected, atol=1e-4)


def test_settling_time_counts_from_after_and_flags_unsettled():
    dt = 1e-3
    t = np.arange(0, 20.0, dt)
    sigma, omega = 0.5, 2 * np.pi * 1.5
    delayed = np.where(t >= 2.0, damped(t - 2.0, sigma, omega), 0.0)
    assert float(metrics.settling_time(t, delayed, after=2.0, band=0.05)) == pytest.approx(
        analytic_settling(sigma, omega, 0.05), abs=1e-4)
    ringing = np.sin(omega * t)  # never settles
    end = t.size - 5  # a record ending outside the band: |x| = 0.057 > 0.05
    assert abs(ringing[end - 1]) > 0.05
    assert np.isnan(metrics.settling_time(t[:end], ringing[:end], after=0.0, band=0.05))
    # the full record ends inside the band, near a zero crossing: a hold of one period exposes it
    assert abs(ringing[-1]) < 0.05
    assert np.isnan(metrics.settling_time(t, ringing, after=0.0, band=0.05, hold=1 / 1.5))
    assert float(metrics.settling_time(t, np.zeros_like(t), after=0.0, band=0.05)) == 0.0


def test_response_lag_of_shifted_tone_bursts():
    dt = 5e-3
    t = np.arange(0, 12.0 + dt / 2, dt)
    omega = 2 * np.pi * 2.0

    def burst(s):  # Gaussian-windowed 2 Hz tone, negligible (1e-8) at the record ends
        return np.exp(-0.5 * (s - 6.0) ** 2) * np.sin(omega * s)

    lags = np.array([0.0373, -0.0612, 0.2, 0.0])
    signals = np.stack([burst(t - lag) for lag in lags])
    got = metrics.response_lag(t, burst(t), signals, max_lag=0.5)
    # parabolic-peak error <= 0.02 (omega dt)^2 dt = 4e-7 s (closed form for a cosine
    # peak); the burst lies inside the record, so no end bias: 1e-3 dt = 5e-6 s
    np.testing.assert_allclose(got, lags, atol=1e-3 * dt)
    # a true lag outside the search window is reported as unresolved
    assert np.isnan(metrics.response_lag(t, burst(t), burst(t - 0.2), max_lag=0.1))


@pytest.mark.parametrize("call, match", [
    (lambda: metrics.iso2631_weighting(1.0, "Wb"), "Wk, Wd, We"),
    (lambda: metrics.weighting_sos("Wk", 0.01), "dt < 0.005"),
    (lambda: metrics.comfort_label(-0.1), "aw=-0.1"),
    (lambda: metrics.settling_time([0, 1, 2], [1, 0, 0], after=0.0, band=1.5), r"\(0, 1\)"),
    (lambda: metrics.response_lag(np.arange(10.0), np.ones(10), np.ones(10), max_lag=0.5), "max_lag=0.5"),
    (lambda: metrics.response_lag(np.array([0, 1, 3.0]), np.ones(3), np.ones(3), max_lag=1), "uniformly"),
])
def test_bad_inputs_raise(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_reductions_along_any_axis_equal_their_plain_definitions():
    x = np.random.default_rng(4).standard_normal((3, 50, 7))
    for axis in (0, 1, -1):
        np.testing.assert_allclose(metrics.rms(x, axis=axis), np.sqrt(np.mean(x * x, axis=axis)), rtol=1e-14)
        np.testing.assert_array_equal(metrics.peak(x, axis=axis), np.max(np.abs(x), axis=axis))
        np.testing.assert_allclose(metrics.vdv(x, 0.01, None, axis=axis), (0.01 * np.sum(x**4, axis=axis)) ** 0.25,
                                   rtol=1e-14)
    sos = metrics.weighting_sos("Wk", 1e-3)
    sos[:] = 0.0  # callers get a copy: the cached design is not changed
    assert np.any(metrics.weighting_sos("Wk", 1e-3) != 0.0)


def direct_lag(t, ref, sig, max_lag):
    """Lag by the plain sum c_k = sum_m r_m s_(m+k), |k| <= K, and a parabola through the maximum."""
    dt, n = t[1] - t[0], t.size
    k_max = int(np.floor(max_lag / dt + 1e-9))
    c = np.array([np.dot(ref[max(0, -k):n - max(0, k)], sig[max(0, k):n - max(0, -k)])
                  for k in range(-k_max, k_max + 1)])
    i = int(np.argmax(c))
    if i in (0, 2 * k_max):
        return np.nan
    cm, c0, cp = c[i - 1], c[i], c[i + 1]
    return (i - k_max + 0.5 * (cm - cp) / (cm - 2 * c0 + cp)) * dt


def test_response_lag_equals_the_direct_cross_correlation_sum():
    rng = np.random.default_rng(7)
    t = np.arange(1500) * 0.002
    ref = np.cumsum(rng.standard_normal((4, t.size)), axis=1)
    sig = np.roll(ref, 37, axis=1) + 0.1 * rng.standard_normal(ref.shape)
    for max_lag in (0.3, 1.0):
        got = metrics.response_lag(t, ref, sig, max_lag=max_lag)
        want = [direct_lag(t, r, s, max_lag) for r, s in zip(ref, sig)]
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)


def test_halfcar_metrics_equal_their_definitions_computed_one_scenario_at_a_time():
    # ride.metrics_dataset works on whole arrays; here every indicator is recomputed per scenario in plain numpy
    import xarray as xr
    from scipy.signal import sosfilt

    from sloshride.stages import ride

    rng = np.random.default_rng(11)
    dt, n = 1e-3, 2501
    t = np.arange(n) * dt
    shape = (2, 2, 2)  # fill, road, slosh
    dims = ("fill", "road", "slosh", "time")
    decay = np.exp(-t)
    h = xr.Dataset(coords={"fill": [0.3, 0.7], "road": ["bump", "rough"], "slosh": [0, 1], "time": t})
    for name in ride.INDICATOR_INPUTS:
        h[name] = (dims, decay * np.cumsum(rng.standard_normal((*shape, n)), axis=-1) * 1e-2)
    # roll: damped oscillations that settle inside the record; slosh on lags slosh off
    freq, phase = np.linspace(1.0, 1.5, 8).reshape(*shape, 1), np.linspace(0, 1, 8).reshape(*shape, 1)
    h["roll_angle"] = (dims, 0.02 * np.exp(-3 * t) * np.sin(2 * np.pi * freq * (t - 0.05 * phase)))
    # contact: 1 on the ground, 0 in the air, in random bursts; some scenarios never lift
    for side in ("left", "right"):
        h[f"tyre_contact_{side}"] = (dims, (rng.uniform(size=(*shape, n)) > 0.02 * rng.integers(0, 2, (*shape, 1)))
                                     .astype(float))
    h["static_tyre_load"] = (dims[:3], rng.uniform(500, 900, shape))
    h["free_surface_width"] = ("fill", [0.5, 0.55])
    roads = {"bump": {"type": "bump", "right_start": 0.5, "length": 0.5}, "rough": {"type": "iso8608"}}
    speed, band = 1.25, 0.05
    m = ride.metrics_dataset(h, roads=roads, speed=speed, settle_band=band)

    def rms(x):
        return np.sqrt(np.mean(x * x))

    def peak(x):
        return np.max(np.abs(x))

    wk, we = metrics.weighting_sos("Wk", dt), metrics.weighting_sos("We", dt)
    per = {}
    for index in np.ndindex(*shape):
        i, j, _ = index
        x = {name: h[name].values[index] for name in ride.INDICATOR_INPUTS}
        aw = sosfilt(wk, x["body_acceleration"])
        tyre_rms = max(rms(x["tyre_load_dynamic_left"]), rms(x["tyre_load_dynamic_right"]))
        values = {
            "body_acceleration_rms": rms(x["body_acceleration"]),
            "body_acceleration_peak": peak(x["body_acceleration"]),
            "body_acceleration_wk_rms": rms(aw),
            "body_acceleration_vdv": (dt * np.sum(aw**4)) ** 0.25,
            "roll_acceleration_we_rms": rms(sosfilt(we, x["roll_acceleration"])),
            "roll_angle_rms": rms(x["roll_angle"]), "roll_angle_peak": peak(x["roll_angle"]),
            "roll_rate_rms": rms(x["roll_rate"]),
            "suspension_deflection_rms": max(rms(x["suspension_deflection_left"]),
                                             rms(x["suspension_deflection_right"])),
            "suspension_deflection_peak": max(peak(x["suspension_deflection_left"]),
                                              peak(x["suspension_deflection_right"])),
            "tyre_load_dynamic_rms": tyre_rms,
            "tyre_load_dynamic_peak": max(peak(x["tyre_load_dynamic_left"]), peak(x["tyre_load_dynamic_right"])),
            "relative_dynamic_tyre_load": tyre_rms / h.static_tyre_load.values[index],
            "load_transfer_ratio_peak": peak(x["load_transfer_ratio"]),
            "tyre_lift_off_left": np.mean(x["tyre_contact_left"] == 0),
            "tyre_lift_off_right": np.mean(x["tyre_contact_right"] == 0),
            "first_lift_off_time": next((t[k] for k in range(n) if min(x["tyre_contact_left"][k],
                                                                      x["tyre_contact_right"][k]) == 0), np.nan),
            "lift_off": float(np.any(x["tyre_contact_left"] == 0) or np.any(x["tyre_contact_right"] == 0)),
            "slosh_displacement_peak": peak(x["slosh_displacement"]),
            "slosh_linearity_ratio": peak(x["slosh_displacement"]) / (0.5 * h.free_surface_width.values[i]),
            "roll_settling_time": (float(metrics.settling_time(t, x["roll_angle"], after=0.5 + 0.5 / speed, band=band))
                                   if j == 0 else np.nan),
        }
        for name, v in values.items():
            per.setdefault(name, np.empty(shape))[index] = v
    changed = [k for k in per if not k.startswith("slosh_") and k not in ride.LIFT_OFF_INDICATORS]
    assert list(m.data_vars) == [*per, *(f"{k}_slosh_change" for k in changed), "roll_angle_lag"]
    assert 0 < per["lift_off"].sum() < per["lift_off"].size  # both kinds of scenario are exercised
    for name, want in per.items():
        assert m[name].dims == dims[:3]
        np.testing.assert_allclose(m[name].values, want, rtol=1e-12, atol=0, err_msg=name)
        if name in changed:
            np.testing.assert_allclose(m[f"{name}_slosh_change"].values, want[..., 1] / want[..., 0] - 1,
                                       rtol=1e-10, atol=1e-14, err_msg=name)
    assert np.isfinite(per["roll_settling_time"][:, 0]).all()
    lag = [[direct_lag(t, h.roll_angle.values[i, j, 0], h.roll_angle.values[i, j, 1], 1.0) for j in range(2)]
           for i in range(2)]
    np.testing.assert_allclose(m.roll_angle_lag.values, lag, rtol=1e-9, atol=1e-12)
    assert m.body_acceleration_vdv.attrs["units"] == "m s^-1.75" and m.roll_angle_lag.dims == ("fill", "road")
