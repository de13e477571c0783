"""Known answers for every reported ride indicator: hand-built histories, answers worked out on paper.

The definitions (``docs/model/road-metrics.md``, README "Half-car metrics") are tested once, on histories
whose indicators follow from the arithmetic in the comments, through every stage that reports them:
the half-car stage (:func:`sloshride.stages.ride.metrics_dataset`), the drain windows
(:func:`sloshride.stages.drain.window_metrics`) and the sweeps (:func:`sloshride.stages.sweep.simulate_batch`,
which must give what the same definitions give on the half-car stage's histories of the same scenario).

The ISO 2631-1 weighting factors quoted are the standard's Tables 3 and 4 (the filters themselves are
tested against those tables in ``test_metrics.py``); the weighted values below are those factors times the
r.m.s. of a pure tone. The causal filter's start-up transient changes a 20 s record's weighted r.m.s. by
less than 0.7 % (measured), so 1.5 % separates the right weighting from every other one (Wk 0.482,
Wd 1.011, We 0.880 at 1 Hz; Wk 0.967, Wd 0.512, We 0.253 at 4 Hz).
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sloshride import config
from sloshride.stages import drain, extraction, ride, sweep
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

ROOT = Path(__file__).resolve().parents[1]
DT = 1e-3
N = 20_000  # 20 s: whole periods of the 1, 2 and 4 Hz tones
T = np.arange(N) * DT
SQRT2 = np.sqrt(2.0)
# ISO 2631-1 Tables 3 and 4 at the nominal frequencies (weighting factor)
WK_1HZ, WE_1HZ, WE_4HZ = 0.482, 0.880, 0.253
WEIGHTED_RTOL = 0.015

# a bump road: left wheel's bump ends at 0.5 + 0.5 / 1.0 = 1.0 s, the right wheel's (the later) at 1.5 s
SPEED = 1.0
BUMP = {"type": "bump", "shape": "cosine", "height": 0.05, "length": 0.5, "left_start": 0.5, "right_start": 1.0}
ROUGH = {"type": "iso8608", "class": "E", "seed": 1, "coherence": 0.0}
ROADS = {"bump": BUMP, "rough": ROUGH}
STATIC = 1000.0  # N, static load of each tyre
FREE_SURFACE_WIDTH = 0.5  # m: half-width 0.25 m
ON = 1.1  # amplitude factor of the suspension and tyre signals with slosh on: slosh change +10 %
SHIFT = 50  # samples (50 ms) by which the slosh-on roll angle lags the slosh-off one


def sine(amplitude, hz):
    return amplitude * np.sin(2 * np.pi * hz * T)


def roll_pulse(shift=0):
    """0 except 1.0 on samples 1200-1299 (t = 1.200-1.299 s) and 0.3 on samples 1600-1799, shifted by `shift`."""
    x = np.zeros(N)
    x[1200 + shift:1300 + shift] = 1.0
    x[1600 + shift:1800 + shift] = 0.3
    return x


def slosh_state(s):
    """Hand-built histories of one scenario (slosh off s = 0, on s = 1)."""
    k = ON if s else 1.0
    return {
        "body_acceleration": sine(2.0, 1.0),
        "roll_angle": roll_pulse(SHIFT if s else 0),
        "roll_rate": sine(0.5, 2.0),
        "roll_acceleration": sine(3.0, 4.0),
        # right side is the worse suspension, left the worse tyre: a fixed side or `min` gets one of them wrong
        "suspension_deflection_left": sine(0.01 * k, 1.0),
        "suspension_deflection_right": k * 0.03 * np.cos(2 * np.pi * T),
        "tyre_load_dynamic_left": sine(300.0 * k, 1.0),
        "tyre_load_dynamic_right": sine(100.0 * k, 2.0),
        "slosh_displacement": sine(0.03, 1.0) if s else np.zeros(N),
        "load_transfer_ratio": 0.2 + sine(0.5 * k, 1.0),  # from -0.3 (-0.35) to 0.7 (0.75)
        # slosh off: the left wheel is in the air on samples 3000-3199 (t = 3.000-3.199 s); slosh on: never
        "tyre_contact_left": np.ones(N) if s else np.where((T >= 3.0 - DT / 2) & (T < 3.2 - DT / 2), 0.0, 1.0),
        "tyre_contact_right": np.ones(N),
    }


def histories():
    """The history Dataset of the half-car stage: fill (1) x road (2) x slosh (2) x time."""
    h = xr.Dataset(coords={"fill": [0.5], "road": list(ROADS), "slosh": [0, 1], "time": T})
    states = [slosh_state(s) for s in (0, 1)]
    for name in ride.HISTORIES:
        v = np.stack([states[0][name], states[1][name]])  # (slosh, time)
        h[name] = (("fill", "road", "slosh", "time"), np.broadcast_to(v, (1, 2, 2, N)).copy())
    h["static_tyre_load"] = (("fill", "road", "slosh"), np.full((1, 2, 2), STATIC))
    h["free_surface_width"] = ("fill", [FREE_SURFACE_WIDTH])
    # the rest of what ride.simulate_stage writes (not read by the indicators)
    h["road_left"] = h["road_right"] = (("road", "time"), np.zeros((2, N)))
    h["liquid_mass"] = ("fill", [141.4])
    return h


# Answers on paper, slosh off. r.m.s. of A sin over whole periods = A / sqrt(2); peak of a sampled
# sine whose crest falls on a sample (t = 0.25 s at 1 Hz) = A.
ROLL_RMS = np.sqrt((100 * 1.0**2 + 200 * 0.3**2) / N)  # 100 samples at 1, 200 at 0.3
EXACT_OFF = {
    "body_acceleration_rms": 2.0 / SQRT2,
    "body_acceleration_peak": 2.0,
    "roll_angle_rms": ROLL_RMS,
    "roll_angle_peak": 1.0,
    "roll_rate_rms": 0.5 / SQRT2,
    "suspension_deflection_rms": 0.03 / SQRT2,  # worse side = right (0.03 > 0.01)
    "suspension_deflection_peak": 0.03,
    "tyre_load_dynamic_rms": 300.0 / SQRT2,  # worse side = left (300 > 100)
    "tyre_load_dynamic_peak": 300.0,
    "relative_dynamic_tyre_load": 300.0 / SQRT2 / STATIC,  # r.m.s. / static, not / (2 static)
    "load_transfer_ratio_peak": 0.7,  # max |0.2 + 0.5 sin| = 0.7 (not 0.3 on the other side)
}
WEIGHTED_OFF = {
    "body_acceleration_wk_rms": 2.0 * WK_1HZ / SQRT2,  # Wk for vertical acceleration
    # VDV of a_w = A W sin: (int (A W)^4 sin^4 dt)^(1/4) = A W (3 T / 8)^(1/4), T = 20 s
    "body_acceleration_vdv": 2.0 * WK_1HZ * (3 * 20.0 / 8) ** 0.25,
    "roll_acceleration_we_rms": 3.0 * WE_4HZ / SQRT2,  # We for rotational acceleration
}
# settling: after the RIGHT wheel's bump (t0 = 1.5 s) the peak |roll| is 0.3 and the 5 % band 0.015. The
# last sample outside it is 1.799 s, the next (1.800 s) is 0; linear interpolation puts the exit
# (0.3 - 0.015) / 0.3 = 0.95 of a step later: 1.79995 s, 0.29995 s after t0. (From the left wheel's bump,
# t0 = 1.0 s, the peak would be 1.0 and the answer 0.79983 s.) Slosh on is 50 ms later: 0.34995 s.
SETTLE_OFF, SETTLE_ON = 1.799 + 0.95 * DT - 1.5, 1.849 + 0.95 * DT - 1.5
SLOSH_PEAK = 0.03
LINEARITY = 0.03 / (0.5 * FREE_SURFACE_WIDTH)  # peak / free-surface HALF-width = 0.12


# lift-off, slosh off: 200 of 20 000 samples = 1 % of the time on the left, none on the right, first at 3.000 s
LIFT_OFF = {"off": {"tyre_lift_off_left": 0.01, "tyre_lift_off_right": 0.0, "first_lift_off_time": 3.0,
                    "lift_off": 1.0},
            "on": {"tyre_lift_off_left": 0.0, "tyre_lift_off_right": 0.0, "first_lift_off_time": np.nan,
                   "lift_off": 0.0}}


@pytest.fixture(scope="module")
def half_car_metrics():
    return ride.metrics_dataset(histories(), roads=ROADS, speed=SPEED, settle_band=0.05)


@pytest.mark.parametrize("name", sorted(EXACT_OFF))
def test_halfcar_exact_indicators(half_car_metrics, name):
    for road in ROADS:
        got = float(half_car_metrics[name].sel(fill=0.5, road=road, slosh=0))
        assert got == pytest.approx(EXACT_OFF[name], rel=1e-9), (name, road)


def test_halfcar_lift_off_indicators(half_car_metrics):
    for slosh, key in ((0, "off"), (1, "on")):
        for name, want in LIFT_OFF[key].items():
            got = float(half_car_metrics[name].sel(fill=0.5, road="bump", slosh=slosh))
            assert got == pytest.approx(want, rel=1e-12, abs=1e-15, nan_ok=True), (name, key)
    assert not any(name.startswith(("tyre_lift_off", "first_lift_off", "lift_off")) and name.endswith("_change")
                   for name in half_car_metrics.data_vars)


def test_peak_load_transfer_ratio_skips_both_wheels_in_the_air():
    """LTR = 0/0 = NaN while both wheels fly; the peak is taken over the samples with a tyre down."""
    hist = {name: np.stack([v, v]) for name, v in slosh_state(0).items()}
    hist["load_transfer_ratio"][:, 100:110] = np.nan
    values = ride.indicators(hist, T, static_tyre_load=STATIC, free_surface_width=FREE_SURFACE_WIDTH,
                             settle_band=config.defaults("halfcar")["settle_band"])
    assert values["load_transfer_ratio_peak"][0] == pytest.approx(0.7, rel=1e-12)


@pytest.mark.parametrize("name", sorted(WEIGHTED_OFF))
def test_halfcar_iso_weighted_indicators(half_car_metrics, name):
    got = float(half_car_metrics[name].sel(fill=0.5, road="bump", slosh=0))
    assert got == pytest.approx(WEIGHTED_OFF[name], rel=WEIGHTED_RTOL), name


def test_halfcar_slosh_changes_are_on_over_off_minus_one(half_car_metrics):
    m = half_car_metrics.sel(fill=0.5, road="rough")
    for name in ("suspension_deflection_rms", "suspension_deflection_peak", "tyre_load_dynamic_rms",
                 "tyre_load_dynamic_peak", "relative_dynamic_tyre_load"):
        assert float(m[f"{name}_slosh_change"]) == pytest.approx(0.1, rel=1e-9), name
    assert float(m["load_transfer_ratio_peak_slosh_change"]) == pytest.approx(0.75 / 0.7 - 1, rel=1e-9)
    # the shifted roll pulse has the same r.m.s. and peak; the tones do not change with slosh
    for name in ("roll_angle_rms", "roll_angle_peak", "body_acceleration_rms", "body_acceleration_wk_rms"):
        assert float(m[f"{name}_slosh_change"]) == pytest.approx(0.0, abs=1e-12), name


def test_halfcar_slosh_peak_and_linearity_over_the_half_width(half_car_metrics):
    m = half_car_metrics.sel(fill=0.5, road="bump")
    assert float(m.slosh_displacement_peak.sel(slosh=1)) == pytest.approx(SLOSH_PEAK, rel=1e-9)
    assert float(m.slosh_linearity_ratio.sel(slosh=1)) == pytest.approx(LINEARITY, rel=1e-9)
    assert float(m.slosh_linearity_ratio.sel(slosh=0)) == 0.0


def test_halfcar_settling_counts_from_the_right_wheels_bump(half_car_metrics):
    settle = half_car_metrics.roll_settling_time.sel(fill=0.5)
    assert float(settle.sel(road="bump", slosh=0)) == pytest.approx(SETTLE_OFF, abs=1e-9)
    assert float(settle.sel(road="bump", slosh=1)) == pytest.approx(SETTLE_ON, abs=1e-9)
    assert np.isnan(settle.sel(road="rough")).all()  # bump roads only


def test_halfcar_roll_lag_is_slosh_on_behind_slosh_off(half_car_metrics):
    # the slosh-on roll angle is the slosh-off one 50 ms later: the cross-correlation peaks at +50 samples,
    # and the parabola through the symmetric neighbours does not move it
    lag = half_car_metrics.roll_angle_lag.sel(fill=0.5)
    np.testing.assert_allclose(lag.values, SHIFT * DT, atol=1e-9)


# --------------------------------------------------------------------------- drain windows
def drain_history():
    """One draining pass (time) with the slosh-on signals and a fill falling linearly 0.5 -> 0.4."""
    state = slosh_state(1)
    h = xr.Dataset(coords={"time": T})
    for name in ride.HISTORIES:
        h[name] = ("time", state[name])
    h["fill"] = ("time", 0.5 - 0.1 * T / 20.0)
    return h


def test_drain_windows_use_the_same_definitions():
    w = drain.window_metrics(drain_history(), window=10.0)  # two windows of 10 s = 10,000 samples
    assert w.window.size == 2
    # mean fill of window i: 0.5 - 0.005 * mean(t) over its samples, mean(t) = 4.9995 s and 14.9995 s
    np.testing.assert_allclose(w.fill.values, [0.5 - 0.005 * 4.9995, 0.5 - 0.005 * 14.9995], rtol=1e-12)
    for i in range(2):  # 10 s windows hold whole periods of every tone
        wi = w.isel(window=i)
        assert float(wi.suspension_deflection_rms) == pytest.approx(ON * 0.03 / SQRT2, rel=1e-9)  # right side
        assert float(wi.tyre_load_dynamic_rms) == pytest.approx(ON * 300.0 / SQRT2, rel=1e-9)  # left side
        assert float(wi.load_transfer_ratio_peak) == pytest.approx(0.2 + 0.5 * ON, rel=1e-9)
        # Wk, not Wd (1.011) or We (0.880); window 1 starts 10 s after the filter, free of its transient
        assert float(wi.body_acceleration_wk_rms) == pytest.approx(2.0 * WK_1HZ / SQRT2, rel=WEIGHTED_RTOL)
    # the shifted roll pulse lies in window 0: its r.m.s. over 10,000 samples, and 0 in window 1
    assert float(w.roll_angle_rms.isel(window=0)) == pytest.approx(np.sqrt(118.0 / 10_000), rel=1e-9)
    assert float(w.roll_angle_rms.isel(window=1)) == 0.0


# --------------------------------------------------------------------------- sweeps
TANK = Tank(radius=0.3, length=1.0, density=1000.0)
VEHICLE = halfcar.VehicleParameters.from_config()
#: Tyre law and fixed-liquid inertia of the default run (config `halfcar`, the schema's defaults).
HALFCAR = {k: config.defaults("halfcar")[k] for k in ("tyre_contact", "fixed_liquid_inertia")}
SPEC = {"source": "paper_table4", "fills": [0.3, 0.6], "road_classes": ["D"], "speeds": [2.0],
        "seeds": [4], "coherence": 0.0, "duration": 6.0, "dt": 0.002, "batches": 1}


def reference_indicators(h):
    """The README's definitions written out directly on a half-car history Dataset (fill, road, slosh, time)."""
    from sloshride.vehicle import metrics

    def rms(x):
        return np.sqrt(np.mean(np.asarray(x) ** 2, axis=-1))

    def peak(x):
        return np.max(np.abs(np.asarray(x)), axis=-1)

    dt = float(h.time[1] - h.time[0])
    worse = np.maximum
    out = {
        "body_acceleration_rms": rms(h.body_acceleration),
        "body_acceleration_peak": peak(h.body_acceleration),
        "body_acceleration_wk_rms": rms(metrics.weighted_signal(h.body_acceleration.values, dt, "Wk")),
        "body_acceleration_vdv": (dt * np.sum(metrics.weighted_signal(h.body_acceleration.values, dt, "Wk") ** 4,
                                              axis=-1)) ** 0.25,
        "roll_acceleration_we_rms": rms(metrics.weighted_signal(h.roll_acceleration.values, dt, "We")),
        "roll_angle_rms": rms(h.roll_angle),
        "roll_angle_peak": peak(h.roll_angle),
        "roll_rate_rms": rms(h.roll_rate),
        "suspension_deflection_rms": worse(rms(h.suspension_deflection_left), rms(h.suspension_deflection_right)),
        "suspension_deflection_peak": worse(peak(h.suspension_deflection_left),
                                            peak(h.suspension_deflection_right)),
        "tyre_load_dynamic_rms": worse(rms(h.tyre_load_dynamic_left), rms(h.tyre_load_dynamic_right)),
        "tyre_load_dynamic_peak": worse(peak(h.tyre_load_dynamic_left), peak(h.tyre_load_dynamic_right)),
        "load_transfer_ratio_peak": peak(h.load_transfer_ratio),
        "slosh_displacement_peak": peak(h.slosh_displacement),
    }
    out["relative_dynamic_tyre_load"] = out["tyre_load_dynamic_rms"] / h.static_tyre_load.values
    out["slosh_linearity_ratio"] = out["slosh_displacement_peak"] / (0.5 * h.free_surface_width.values[:, None, None])
    return out


def test_sweep_indicators_follow_the_definitions():
    table4 = extraction.table4_parameters(extraction.paper_table(ROOT / "data/paper/table4_equivalent.csv"),
                                          tank=TANK, attrs={})
    params = ride.select_parameters(table4, method="paper_table4", fills=SPEC["fills"], tank=TANK,
                                    allow_flagged=True, source="paper_table4")
    batch = sweep.simulate_batch(params, SPEC, batch=0, tank=TANK, vehicle=VEHICLE, hold="foh",
                                 gravity_roll_stiffness=True, settle_band=0.05, **HALFCAR)
    result = sweep.gather([batch], SPEC, params=params, tank=TANK, attrs={})
    roads = {"r": sweep.road_spec("D", 4, coherence=0.0)}
    h = ride.simulate_stage(params, tank=TANK, vehicle=dataclasses.replace(VEHICLE, speed=2.0), roads=roads,
                            duration=SPEC["duration"], dt=SPEC["dt"], hold="foh", gravity_roll_stiffness=True,
                            attrs={}, **HALFCAR)
    here = result.sel(road_class="D", speed=2.0, seed=4)
    ref = reference_indicators(h)
    for name, value in ref.items():
        np.testing.assert_allclose(here[name].transpose("fill", "slosh").values, value[:, 0, :], rtol=1e-10,
                                   err_msg=name)
    off, on = h.roll_angle.isel(road=0, slosh=0).values, h.roll_angle.isel(road=0, slosh=1).values
    # lag sign: the sweep's lag must be the shift that best aligns slosh-off with slosh-on, on behind off
    lag = here.roll_angle_lag.values
    for i in range(lag.size):
        k = round(lag[i] / SPEC["dt"])
        corr = [np.dot(off[i, :off.shape[1] - j], on[i, j:]) if j >= 0 else np.dot(off[i, -j:], on[i, :j])
                for j in (k - 1, k, k + 1)]
        assert corr[1] >= max(corr[0], corr[2]), (i, lag[i])
