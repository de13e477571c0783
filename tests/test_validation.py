"""Validation stage: Eq. 13, resampling, the free-surface reader, model-vs-data metrics, pass/fail, the rules.

Every dataset here is a SYNTHETIC test fixture generated in the test (labelled so in its files), not CFD
output and not measured.
"""

import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import ROOT, run_snakemake

from sloshride import GRAVITY, config
from sloshride.io import InputError
from sloshride.io import surfaces as bench_traces
from sloshride.slosh import excitation
from sloshride.stages import validation_bench, validation_equivalent, validation_summary
from sloshride.tank import Tank
from sloshride.theory import modes as theory
from sloshride.theory import section_response

R = 0.3
#: Least covered share of the free-surface width a trace needs in the default run (the schema's default).
MIN_COVERAGE = config.defaults("validation.bench")["min_coverage"]
TANK = Tank(radius=R, length=1.0, density=1000.0)
STEP = {"type": "step", "acceleration": 5.0, "duration": 0.1}


# --- Eq. 13 and resampling ---------------------------------------------------------------------------------

def test_correlation_matches_numpy_corrcoef():
    rng = np.random.default_rng(6)
    for n in (5, 50, 500):
        a, b = rng.normal(size=n), rng.normal(size=n) + 0.3 * rng.normal(size=n)
        # two algebraically identical formulas in float64: agreement to rounding (1e-12 leaves 1e4 ulps)
        assert validation_bench.correlation(a, b) == pytest.approx(np.corrcoef(a, b)[0, 1], abs=1e-12)


def test_correlation_identical_negated_and_affine():
    y = np.sin(np.linspace(0, 3, 40)) + 0.1 * np.linspace(0, 3, 40) ** 2
    # exact values up to rounding of sums of 40 terms
    assert validation_bench.correlation(y, y) == pytest.approx(1.0, abs=1e-14)
    assert validation_bench.correlation(y, -y) == pytest.approx(-1.0, abs=1e-14)
    z = np.cos(np.linspace(0, 3, 40))
    r = validation_bench.correlation(y, z)
    assert abs(r) < 0.99
    assert validation_bench.correlation(y, 3.7 * z + 0.25) == pytest.approx(r, abs=1e-14)  # a > 0: unchanged
    assert validation_bench.correlation(y, -0.5 * z + 9.0) == pytest.approx(-r, abs=1e-14)  # a < 0: sign flips


def test_correlation_of_constant_curve_is_undefined():
    assert np.isnan(validation_bench.correlation(np.full(10, 0.3), np.arange(10.0)))
    with pytest.raises(ValueError, match="equal length"):
        validation_bench.correlation(np.arange(3.0), np.arange(4.0))


def test_shifted_curve_lowers_correlation_as_cos_of_the_shift():
    # sin(x) and sin(x + d) over whole periods, uniformly sampled: discrete orthogonality gives r = cos d exactly
    x = np.linspace(0, 4 * np.pi, 400, endpoint=False)
    rs = [validation_bench.correlation(np.sin(x), np.sin(x + d)) for d in (0.0, 0.3, 0.9, 1.6)]
    np.testing.assert_allclose(rs, np.cos([0.0, 0.3, 0.9, 1.6]), atol=1e-12)
    assert np.all(np.diff(rs) < 0)


def test_resampling_onto_the_overlap_of_different_grids():
    x1 = np.linspace(-1.0, 0.8, 13)
    x2 = np.sort(np.r_[-0.5, np.random.default_rng(1).uniform(-0.5, 1.0, 30), 1.0])
    grid, a, b = validation_bench.resample_pair(x1, 2 * x1 + 1, x2, -x2 + 4, n_points=51)
    assert grid[0] == -0.5 and grid[-1] == 0.8 and grid.size == 51
    np.testing.assert_allclose(np.diff(grid), 1.3 / 50, rtol=1e-12)
    # linear functions are reproduced exactly by linear interpolation
    np.testing.assert_allclose(a, 2 * grid + 1, atol=1e-14)
    np.testing.assert_allclose(b, -grid + 4, atol=1e-14)
    # a parabola: linear interpolation error <= h^2 / 8 max|f''| with h = 1.8 / 12 = 0.15, f'' = 2
    _, c, _ = validation_bench.resample_pair(x1, x1**2, x2, x2, n_points=51)
    assert np.max(np.abs(c - grid**2)) <= 0.15**2 / 8 * 2 + 1e-15
    assert np.max(np.abs(c - grid**2)) > 0.15**2 / 8 * 2 / 4  # the error is real: the bound is not vacuous


def test_resampling_rejects_disjoint_or_unsorted_curves():
    with pytest.raises(ValueError, match="do not overlap"):
        validation_bench.resample_pair(np.array([0.0, 1.0]), np.zeros(2), np.array([2.0, 3.0]), np.zeros(2),
                                       n_points=11)
    with pytest.raises(ValueError, match="strictly increasing"):
        validation_bench.resample_pair(np.array([0.0, 0.0, 1.0]), np.zeros(3), np.array([0.0, 1.0]), np.zeros(2),
                                       n_points=11)


# --- the free-surface reader --------------------------------------------------------------------------------

def _still_curve(fill, n=11, span=0.95, tilt=0.0):
    """Points across a fraction `span` of the still free surface, optionally tilted (elevation above the bottom)."""
    b = 0.5 * float(TANK.free_surface_width(fill))
    y = np.linspace(-span * b, span * b, n)
    return y, 2 * R * fill + tilt * y


def _write(path, rows, header="fill,time,y,elevation", comment="# SYNTHETIC test fixture, not measured\n"):
    """Comment on line 1, header on line 2: row k is on line k + 3."""
    path.write_text(comment + header + "\n" + "\n".join(",".join(f"{v:.6g}" for v in r) for r in rows) + "\n")
    return path


def _rows(fill, times, **kw):
    y, z = _still_curve(fill, **kw)
    return [(fill, t, yi, zi) for t in times for yi, zi in zip(y, z)]


def _read(path, **kw):
    opts = {"tank": TANK, "fills": [0.5], "monitor_times": [0.3, 0.6], "min_coverage": MIN_COVERAGE} | kw
    return bench_traces.read_surface_curves(path, **opts)


def test_reader_reads_fill_column_file_and_sorts(tmp_path):
    rows = _rows(0.5, [0.3]) + _rows(0.5, [0.6])[::-1] + _rows(0.2, [0.3, 0.6])  # one curve in decreasing y
    curves = _read(_write(tmp_path / "b.csv", rows), fills=[0.2, 0.5])
    assert [(c.fill, c.time) for c in curves] == [(0.2, 0.3), (0.2, 0.6), (0.5, 0.3), (0.5, 0.6)]
    for c in curves:
        assert np.all(np.diff(c.position) > 0)
        np.testing.assert_allclose(c.elevation, 2 * R * c.fill, atol=1e-6)


def test_reader_drops_dry_wall_points_of_a_cfd_style_file(tmp_path):
    # CFD-style: 21 lines across the whole tank; outside the free surface the level is the wall height (dry)
    y = R * (-1 + (2 * np.arange(21) + 1) / 21)
    level = np.maximum(2 * R * 0.3, bench_traces.wall_height(y, TANK))
    path = _write(tmp_path / "surface_0.300.csv", [(0.3, yi, zi) for yi, zi in zip(y, level)],
                  header="time,y,elevation")
    (c,) = bench_traces.read_surface_curves(path, tank=TANK, fills=[0.3], fill=0.3, monitor_times=[0.3],
                                           min_coverage=MIN_COVERAGE)
    b = 0.5 * float(TANK.free_surface_width(0.3))
    assert np.all(np.abs(c.position) < b) and c.position.size == np.sum(np.abs(y) < b)


ELLIPSE = Tank(radius=R, length=1.0, density=1000.0, shape="elliptical", width=0.76, height=0.47)


def test_the_ellipse_wall_height_is_the_closed_form():
    a, b = 0.38, 0.235
    y = np.linspace(-a, a, 101)
    np.testing.assert_allclose(bench_traces.wall_height(y, ELLIPSE), b - b * np.sqrt(np.clip(1 - (y / a) ** 2, 0, 1)),
                               rtol=0, atol=1e-6 * 2 * b)


def test_reader_takes_an_elliptical_tank_s_cfd_style_file(tmp_path):
    a, fill = 0.38, 0.3
    y = a * (-1 + (2 * np.arange(21) + 1) / 21)
    level = np.maximum(0.47 * fill, bench_traces.wall_height(y, ELLIPSE))
    path = _write(tmp_path / "surface_0.300.csv", [(0.3, yi, zi) for yi, zi in zip(y, level)],
                  header="time,y,elevation")
    (c,) = bench_traces.read_surface_curves(path, tank=ELLIPSE, fills=[fill], fill=fill, monitor_times=[0.3],
                                           min_coverage=MIN_COVERAGE)
    half = 0.5 * float(ELLIPSE.free_surface_width(fill))
    assert c.position.size == np.sum(np.abs(y) < half)  # the wet lines of the ellipse, not of a circle
    bad = _write(tmp_path / "wide.csv", [(0.3, 0.39, 0.2)], header="time,y,elevation")
    with pytest.raises(InputError, match=r"position y = 0\.39 m is outside the tank \(-0\.38 <= y <= 0\.38 m\)"):
        bench_traces.read_surface_curves(bad, tank=ELLIPSE, fills=[fill], fill=fill, monitor_times=[0.3],
                                         min_coverage=MIN_COVERAGE)


def test_linear_theory_curves_of_an_ellipse_come_from_its_section_modes():
    spec = {"type": "step", "acceleration": 5.0, "duration": 0.1}
    (c,) = validation_bench.linear_theory_curves([0.5], ELLIPSE, spec, monitor_times=[0.6], n_modes=3, resolution=4,
                                                 viscosity=1e-6, n_points=21, section_resolution=32)
    dt = 1e-3
    accel = excitation.acceleration(spec, dt * np.arange(601))
    r = section_response.surface_elevation(ELLIPSE, 0.5, accel, dt, snapshot_times=[0.6], n_modes=3, resolution=32,
                                           n_surface=21)
    np.testing.assert_allclose(c.elevation, 0.47 * 0.5 + r.elevation.values[0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(c.position, r.lateral_position.values, rtol=0, atol=0)


@pytest.mark.parametrize("edit, match", [
    (lambda r: r.__setitem__(4, (0.5, 0.3, r[4][2], float("nan"))), r"b\.csv, line 7: NaN or inf"),
    (lambda r: r.__setitem__(4, (0.5, 0.3, r[3][2], r[4][3])),
     r"line 7: .*duplicate position y = .* m \(also on line 6\)"),
    (lambda r: r.__setitem__(4, (0.5, 0.3, r[2][2], r[4][3])), r"line 7: .*not monotonic"),
    (lambda r: r.__setitem__(2, (0.5, 0.3, 150.0, 0.3)), r"line 5: position y = 150 m is outside the tank"),
    (lambda r: r.__setitem__(2, (0.5, 0.3, r[2][2], 300.0)), r"line 5: elevation 300 m is outside the tank"),
    (lambda r: r.__setitem__(0, (0.5, 0.3, -0.29, 0.01)), r"line 3: .*below the tank wall"),
    (lambda r: r.__setitem__(3, (1.5, 0.3, r[3][2], r[3][3])), r"line 6: fill 1.5 is not a fraction"),
])
def test_reader_bad_input_names_file_and_line(tmp_path, edit, match):
    rows = _rows(0.5, [0.3, 0.6])
    edit(rows)
    with pytest.raises(InputError, match=match):
        _read(_write(tmp_path / "b.csv", rows))


def test_reader_rejects_a_curve_covering_too_little_of_the_surface(tmp_path):
    path = _write(tmp_path / "b.csv", _rows(0.5, [0.3, 0.6], span=0.25))
    with pytest.raises(InputError, match=r"fill 0.5, time 0.3 s: the curve covers 25 % .* at least 60 %"):
        _read(path)
    assert len(_read(path, min_coverage=0.2)) == 2


def test_reader_rejects_missing_columns_times_and_fills(tmp_path):
    with pytest.raises(InputError, match=r"no column 'elevation'"):
        _read(_write(tmp_path / "a.csv", [(0.5, 0.3, 0.0)], header="fill,time,y"))
    with pytest.raises(InputError, match=r"no curve for fill 0.5 at monitoring time 0.6 s"):
        _read(_write(tmp_path / "b.csv", _rows(0.5, [0.3])))
    with pytest.raises(InputError, match=r"no 'fill' column and no fill given"):
        _read(_write(tmp_path / "c.csv", [r[1:] for r in _rows(0.5, [0.3])], header="time,y,elevation"))
    with pytest.raises(InputError, match=r"line 3: fill 0.5 differs from the file's fill 0.4"):
        _read(_write(tmp_path / "d.csv", _rows(0.5, [0.3, 0.6])), fill=0.4)
    with pytest.raises(InputError, match=r"line 3: cannot read numbers"):
        (tmp_path / "e.csv").write_text("fill,time,y,elevation\n0.5,0.3,0,0.3\n0.5,0.3,x,0.3\n")
        _read(tmp_path / "e.csv")
    with pytest.raises(InputError, match="file not found"):
        _read(tmp_path / "missing.csv")


def test_read_pattern_one_file_per_fill(tmp_path):
    for f in (0.2, 0.5):
        _write(tmp_path / f"harmonic_fill_{f:.3f}.csv", [r[1:] for r in _rows(f, [0.3])], header="time,y,elevation")
    curves = bench_traces.read_pattern(str(tmp_path / "{excitation}_fill_{fill}.csv"), excitation="harmonic",
                                       fills=[0.2, 0.5], tank=TANK, monitor_times=[0.3], min_coverage=MIN_COVERAGE)
    assert [c.fill for c in curves] == [0.2, 0.5]


# --- linear-theory reference ---------------------------------------------------------------------------------

def test_linear_theory_reference_is_quasi_static_tilt_for_slow_forcing():
    # f = 0.01 Hz, far below omega_1 = 6.66 rad/s at half fill: the surface is the quasi-static plane
    # eta = -(a/g) y (liquid piles up opposite the acceleration). Started from rest, each mode also carries a
    # free transient of w/w_n <= 0.0094 of its static amplitude (undamped oscillator under a sine from rest);
    # the dynamic amplification (w/w_1)^2 = 9e-5 is negligible. Tolerance 1.2 % of the wave height.
    w = 2 * np.pi * 0.01
    spec = {"type": "harmonic", "amplitude": 5.0, "frequency": 0.01}  # peak a = 0.0197 m/s^2
    t = 25.0  # a quarter period: a = -X w^2
    (c,) = validation_bench.linear_theory_curves([0.5], TANK, spec, monitor_times=[t], n_modes=4, resolution=6,
                                           viscosity=1e-6, n_points=41, dt=0.05)
    a = -5.0 * w**2 * np.sin(w * t)
    expected = 2 * R * 0.5 - a / GRAVITY * c.position
    np.testing.assert_allclose(c.elevation, expected, atol=0.012 * np.ptp(expected))
    # volume: the antisymmetric response leaves the mean level at the still level 2 R F
    assert np.mean(c.elevation) == pytest.approx(2 * R * 0.5, abs=1e-9)


# --- equivalent model vs moments ----------------------------------------------------------------------------

def _closed_form_step_moment(t, *, w, xi, m1, h1, m0, h0, a0, T):
    """Moment of the equivalent model under a0 for 0 <= t < T, by superposition of two step responses."""
    wd = w * np.sqrt(1 - xi**2)

    def unit(s):  # y'' + 2 xi w y' + w^2 y = -1 for s >= 0, from rest
        s = np.clip(s, 0, None)
        e = np.exp(-xi * w * s)
        y = -(1 - e * (np.cos(wd * s) + xi * w / wd * np.sin(wd * s))) / w**2
        v = -e * np.sin(wd * s) / wd
        return y, v

    y1, v1 = unit(t)
    y2, v2 = unit(t - T)
    y, v = a0 * (y1 - y2 * (t >= T)), a0 * (v1 - v2 * (t >= T))
    a = np.where(t < T, a0, 0.0)
    return -m0 * h0 * a + h1 * (m1 * w**2 * y + 2 * xi * w * m1 * v) + m1 * GRAVITY * y


PARAMS = {"natural_frequency": 6.2, "damping_ratio": 0.08, "sloshing_mass": 40.0, "sloshing_height": 0.12,
          "fixed_mass": 101.4, "fixed_height": 0.3}


def test_simulated_step_moment_matches_closed_form():
    t = 1e-3 * np.arange(3001)
    m = validation_equivalent.simulate_moment(PARAMS, STEP, t)
    ref = _closed_form_step_moment(t, w=6.2, xi=0.08, m1=40.0, h1=0.12, m0=101.4, h0=0.3, a0=5.0, T=0.1)
    # ZOH is exact for a step with its edges on the grid: rounding only
    np.testing.assert_allclose(m, ref, atol=1e-9 * np.abs(ref).max())


def test_unidentified_fixed_height_only_blanks_the_excitation_phase():
    t = 1e-3 * np.arange(1001)
    m = validation_equivalent.simulate_moment({**PARAMS, "fixed_height": np.nan}, STEP, t)
    full = validation_equivalent.simulate_moment(PARAMS, STEP, t)
    assert np.isnan(m[t < 0.1]).all()
    np.testing.assert_array_equal(m[t >= 0.1], full[t >= 0.1])
    assert np.isnan(validation_equivalent.simulate_moment({**PARAMS, "sloshing_mass": np.nan}, STEP, t)).all()


def test_metrics_of_an_exactly_reproduced_moment():
    t = 1e-3 * np.arange(4001)
    m = validation_equivalent.simulate_moment(PARAMS, STEP, t)
    res = validation_equivalent.compare_moments(t, m, t, m.copy(), period=2 * np.pi / 6.2)
    assert res["nrmse"] == 0 and res["peak_error"] == 0 and res["lag"] == 0
    assert res["correlation"] == pytest.approx(1.0, abs=1e-14)


def test_coarse_data_are_compared_at_their_own_times():
    # data every 10 ms, including the step's jump at 0.1 s: compared where they are, nothing is interpolated
    # across the jump, so an exact copy scores 0; the free decay alone (t >= 0.1 s) is compared likewise
    t = 1e-3 * np.arange(3001)
    m = validation_equivalent.simulate_moment(PARAMS, STEP, t)
    res = validation_equivalent.compare_moments(t, m, t[::10], m[::10], period=2 * np.pi / 6.2)
    assert res["nrmse"] == 0 and res["lag"] == 0
    late = t[::10] >= 0.1
    res = validation_equivalent.compare_moments(t, m, t[::10][late], m[::10][late], period=2 * np.pi / 6.2)
    assert res["nrmse"] == 0 and res["lag"] == 0
    assert np.isnan(validation_equivalent.compare_moments(t, np.full_like(t, np.nan), t, m, period=1.0)["nrmse"])


@pytest.mark.parametrize("shift", [37, -12])
def test_lag_of_a_shifted_copy(shift):
    dt, tau = 1e-3, 1e-3 * shift
    t = dt * np.arange(5000)

    def signal(s):
        return np.exp(-0.3 * s) * np.sin(6.2 * s + 0.4)

    res = validation_equivalent.compare_moments(t, signal(t - tau), t, signal(t), period=2 * np.pi / 6.2)
    assert res["lag"] == pytest.approx(tau, abs=1e-12)  # a lag on the grid is found exactly
    assert res["lag_fraction"] == pytest.approx(tau * 6.2 / (2 * np.pi), abs=1e-12)
    assert res["nrmse"] > 0.01  # the shift is seen as an error too
    off_grid = validation_equivalent.compare_moments(t, signal(t - tau - 0.4 * dt), t, signal(t), period=1.0)
    assert abs(off_grid["lag"] - tau - 0.4 * dt) <= 0.5 * dt + 1e-12  # off the grid: to dt/2


def test_metrics_scale_with_amplitude_error():
    t = 1e-3 * np.arange(3001)
    d = np.sin(2 * np.pi * t)  # 3 whole periods
    res = validation_equivalent.compare_moments(t, 1.2 * d, t, d, period=1.0)
    assert res["peak_error"] == pytest.approx(0.2, rel=1e-12)
    # rms(0.2 sin) / ptp(sin) = 0.2 / sqrt(2) / 2 over whole periods (uniform sampling)
    assert res["nrmse"] == pytest.approx(0.2 / np.sqrt(2) / 2, rel=1e-3)
    assert res["lag"] == 0 and res["correlation"] == pytest.approx(1.0, abs=1e-12)


# --- pass / fail and the summary ----------------------------------------------------------------------------

def test_within_is_inclusive_and_nan_fails():
    v = np.array([0.85, 0.8499, 0.9, np.nan, -0.95])
    np.testing.assert_array_equal(validation_summary.within(v, minimum=0.85), [True, False, True, False, False])
    np.testing.assert_array_equal(validation_summary.within(v, maximum=0.9), [True, True, True, False, False])
    np.testing.assert_array_equal(validation_summary.within(v, minimum=0.0, maximum=0.86),
                                  [True, True, False, False, False])


BENCH_SETTINGS = {"min_correlation": 0.85, "max_peak_error": 0.2, "min_wave_height": 0.002}
EQ_SETTINGS = {"max_nrmse": 0.1, "min_correlation": 0.85, "max_peak_error": 0.2, "max_lag_fraction": 0.05}


def _bench_ds(corr, peak, wave):
    dims = ("fill", "monitor_time")
    return xr.Dataset({"correlation": (dims, corr), "peak_height_error": (dims, peak),
                       "reference_wave_height": (dims, wave)},
                      coords={"fill": [0.1, 0.5], "monitor_time": [0.3, 0.6]},
                      attrs={"simulated_label": "CFD surfaces of dataset x", "excitation": "harmonic",
                             "reference_label": "reference: linear theory (forced linear response)"})


def test_bench_checks_pass_fail_and_unassessed_curves():
    wave = np.array([[0.05, 0.05], [0.05, 0.001]])
    ds = _bench_ds(np.array([[0.85, 0.99], [0.84, 0.2]]), np.array([[0.01, -0.01], [0.0, 0.0]]), wave)
    corr, peak = validation_bench.bench_checks(ds, BENCH_SETTINGS)
    assert not corr.passed and "2/3 curves pass" in corr.detail and "1 not assessed" in corr.detail
    assert "fill 0.5 at 0.3 s: r = 0.840" in corr.detail and "0.6 s" not in corr.detail
    assert peak.passed  # |0.01| / 0.05 = 0.2: on the threshold passes
    assert "reference: linear theory" in corr.data
    ds = _bench_ds(np.full((2, 2), 0.9), np.array([[0.0101, 0.0], [0.0, 0.0]]), wave)
    assert [c.passed for c in validation_bench.bench_checks(ds, BENCH_SETTINGS)] == [True, False]
    flat = validation_bench.bench_checks(_bench_ds(np.full((2, 2), 0.9), np.zeros((2, 2)), np.full((2, 2), 0.001)),
                                   BENCH_SETTINGS)
    assert [c.passed for c in flat] == [None, None] and "4 not assessed" in flat[0].detail
    text = validation_summary.summary_markdown(dataset="x", dataset_config={}, checks=flat, not_run=[], thresholds={})
    assert "**NOT ASSESSED**" in text


def _eq_ds(**metrics):
    dims = ("excitation", "identification", "fill")
    base = {"nrmse": 0.05, "correlation": 0.95, "peak_error": -0.1, "lag": 0.01, "lag_fraction": 0.01}
    data = {k: (dims, np.full((2, 2, 2), v)) for k, v in base.items()}
    for k, v in metrics.items():
        data[k][1][0, 1, 1] = v
    t = np.linspace(0, 1, 11)
    ds = xr.Dataset(data, coords={"excitation": ["step", "harmonic"], "identification": ["a", "b"], "fill": [0.1, 0.5],
                                  "time": t}, attrs={"data_provenance": "cfd", "dataset": "x"})
    obs = np.ones((2, 2, 11))
    obs[:, :, :2] = np.nan
    ds["data_moment"] = (("excitation", "fill", "time"), obs)
    ds["data_available"] = ("excitation", np.array([1, 0], dtype=np.int8))
    ds["usable"] = (("identification", "fill"), np.array([[1, 1], [1, 0]], dtype=np.int8))
    ds["method_source"] = ("identification", np.array(["p.nc", "q.nc"], dtype=object))
    return ds


@pytest.mark.parametrize("metric, value, passes", [
    ("nrmse", 0.1, True), ("nrmse", 0.11, False), ("correlation", 0.84, False), ("peak_error", -0.21, False),
    ("lag_fraction", -0.05, True), ("lag_fraction", 0.051, False), ("nrmse", np.nan, False)])
def test_equivalent_checks_each_threshold(metric, value, passes):
    checks = validation_equivalent.equivalent_checks(_eq_ds(**{metric: value}), EQ_SETTINGS)
    assert [c.name for c in checks] == [f"equivalent model `{m}` vs moments, step" for m in "ab"]
    assert checks[0].passed  # method a untouched
    assert checks[1].passed is passes
    assert "flagged (not usable) at 1/2 fills" in checks[1].data and "CFD moments" in checks[1].data
    assert "compared over t = 0.2-1 s" in checks[1].detail


def test_summary_lists_checks_not_run_and_escapes_tables():
    checks = validation_equivalent.equivalent_checks(_eq_ds(nrmse=0.5), EQ_SETTINGS)
    text = validation_summary.summary_markdown(dataset="x",
                                               dataset_config={"provenance": "synthetic", "description": "d"},
                                               checks=checks, not_run=[("free surface", "no surfaces")],
                                               thresholds={"equivalent": EQ_SETTINGS}, notes=["n1"])
    assert "SYNTHETIC (not CFD, not measured)" in text
    assert "**PASS**" in text and "**FAIL**" in text and "fail at fill 0.5" in text
    assert "* **free surface**: no surfaces" in text and "* n1" in text
    rows = [ln for ln in text.splitlines() if ln.startswith("| equivalent")]
    assert all(ln.replace("\\|", "").count("|") == 6 for ln in rows)  # five cells: no stray pipes


# --- the rules, on a small SYNTHETIC dataset -----------------------------------------------------------------

FILL = 0.5
HARMONIC = {"type": "harmonic", "amplitude": 0.005, "frequency": 1.0}
SMALL_STEP = {"type": "step", "acceleration": 0.5, "duration": 0.1}
TIMES = [0.3, 0.6, 0.9]


def _synthetic_dataset(wd: Path, settings: dict) -> None:
    """Moments of the theory equivalent model (step, harmonic), CFD-style surfaces and one bench file.

    All SYNTHETIC: moments from linear theory's first-mode model, "CFD" surfaces = linear theory's elevation
    x 1.1 on 21 lines across the tank, "bench" = x 0.9 at 15 points.
    """
    p = theory.first_mode_parameters([FILL], TANK, resolution=settings["resolution"], viscosity=settings["viscosity"])
    params = {k: float(p[k].values[0]) for k in PARAMS}
    t = 1e-3 * np.arange(3001)
    for name, spec in (("step", SMALL_STEP), ("harmonic", HARMONIC)):
        m = validation_equivalent.simulate_moment(params, spec, t)
        out = wd / f"data/raw/synth/{name}/fill_{FILL:.3f}.csv"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text("# SYNTHETIC test fixture: theory equivalent model\ntime,moment\n"
                       + "".join(f"{ti:.4f},{mi:.10e}\n" for ti, mi in zip(t[::2], m[::2])))
    curves = validation_bench.linear_theory_curves([FILL], TANK, HARMONIC, monitor_times=TIMES,
                                             n_modes=settings["n_modes"], resolution=settings["resolution"],
                                             viscosity=settings["viscosity"], n_points=101)
    still = 2 * R * FILL
    lines = R * (-1 + (2 * np.arange(21) + 1) / 21)
    cfd, bench = [], []
    for c in curves:
        level = still + 1.1 * (np.interp(lines, c.position, c.elevation) - still)
        inside = np.abs(lines) <= c.position[-1]
        level = np.maximum(np.where(inside, level, 0.0), bench_traces.wall_height(lines, TANK))
        cfd += [(c.time, y, z) for y, z in zip(lines, level)]
        y = np.linspace(0.9 * c.position[-1], 0.9 * c.position[0], 15)  # decreasing y, as a digitiser may
        z = np.interp(y, c.position, c.elevation)
        bench += [(FILL, c.time, yi, still + 0.9 * (zi - still)) for yi, zi in zip(y, z)]
    _write(wd / f"data/raw/synth/harmonic/surface_{FILL:.3f}.csv", cfd, header="time,y,elevation")
    (wd / "data/raw/bench").mkdir(parents=True)
    _write(wd / "data/raw/bench/synth.csv", bench)


@pytest.fixture(scope="module")
def synth_workdir(tmp_path_factory):
    """The repository's workflow in a temporary directory, on two SYNTHETIC datasets (with and without bench)."""
    wd = tmp_path_factory.mktemp("validation")
    shutil.copytree(ROOT / "data/paper", wd / "data/paper")
    cfg = yaml.safe_load((ROOT / "tests/config/test.yaml").read_text())
    common = {"description": "SYNTHETIC test fixture (theory equivalent model), not CFD and not measured",
              "provenance": "synthetic", "moments": "data/raw/synth/{excitation}/fill_{fill}.csv", "format": "table",
              "excitations": ["step", "harmonic"], "surfaces": "data/raw/synth/{excitation}/surface_{fill}.csv"}
    cfg.update(dataset="synth_lt", fills=[FILL], excitations={"step": SMALL_STEP, "harmonic": HARMONIC},
               datasets={"synth_lt": common, "synth_bench": {**common, "bench": "data/raw/bench/synth.csv"}})
    cfg["equivalent"]["methods"] = ["paper"]
    cfg["validation"] = {"monitoring_times": TIMES, "bench": {"grid_points": 101, "figure_fills": [FILL]},
                         "equivalent": {"end_time": 2.0}}
    (wd / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    _synthetic_dataset(wd, cfg["theory"])
    targets = [f"results/validation/summary_{d}.md" for d in ("synth_lt", "synth_bench")]
    targets += [f"results/validation/{d}/{f}.png" for d in ("synth_lt", "synth_bench")
                for f in ("bench_correlation", "bench_curves", "equivalent_step", "equivalent_harmonic")]
    proc = run_snakemake(wd, *targets)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return wd


def test_pipeline_equivalent_model_reproduces_its_own_moments(synth_workdir):
    eq = xr.open_dataset(synth_workdir / "results/validation/equivalent_synth_lt.nc")
    assert eq.attrs["data_provenance"] == "synthetic"
    assert list(eq.data_available.values) == [1, 1]
    q = eq.sel({"identification": "theory", "fill": FILL})
    # data = the theory model sampled every 2 ms and written with 11 significant digits: compared at the
    # data times, the model is the data to that rounding (1e-10 relative; 1e-8 leaves a factor 100)
    assert (q.nrmse < 1e-8).all()
    assert (q.lag == 0).all() and (q.correlation > 0.9999).all()
    summary = (synth_workdir / "results/validation/summary_synth_lt.md").read_text()
    assert "| equivalent model `theory` vs moments, step |" in summary
    line = next(ln for ln in summary.splitlines() if ln.startswith("| equivalent model `theory` vs moments, harmonic"))
    assert "**PASS**" in line and "SYNTHETIC" in line


def test_pipeline_free_surface_against_linear_theory_and_bench(synth_workdir):
    lt = xr.open_dataset(synth_workdir / "results/validation/bench_synth_lt.nc")
    assert lt.attrs["reference_label"].startswith("reference: linear theory")
    assert "bench" not in lt.attrs["reference_label"]
    assert list(lt.monitor_time.values) == TIMES
    # "CFD" = 1.1 x theory's elevation, sampled on 21 lines: Eq. 13 ignores the scale; the line sampling
    # and the dry-wall clipping cost < 1e-3 (measured 1 - r <= 3e-5)
    assert (lt.correlation > 0.999).all()
    assert (lt.peak_height_error > 0).all()  # the x 1.1 copy's crest is higher
    bench = xr.open_dataset(synth_workdir / "results/validation/bench_synth_bench.nc")
    assert bench.attrs["reference_label"].startswith("reference: bench traces")
    assert (bench.correlation > 0.999).all() and (bench.overlap_fraction < 0.91).all()
    text = (synth_workdir / "results/validation/summary_synth_lt.md").read_text()
    assert "reference: linear theory" in text and "## Checks that could not run\n\n* none" in text
    assert "reference: bench traces" in (synth_workdir / "results/validation/summary_synth_bench.md").read_text()
    for d in ("synth_lt", "synth_bench"):
        assert (synth_workdir / f"results/validation/{d}/bench_correlation.png").stat().st_size > 20_000


def test_pipeline_bad_validation_settings_stop_before_any_job(synth_workdir, tmp_path):
    cfg = yaml.safe_load((synth_workdir / "config.yaml").read_text())
    cfg["validation"]["bench"]["excitation"] = "sine"
    (synth_workdir / "config.yaml").rename(tmp_path / "good.yaml")
    try:
        (synth_workdir / "config.yaml").write_text(yaml.safe_dump(cfg))
        proc = run_snakemake(synth_workdir, "-n", "results/validation/summary_synth_lt.md")
        assert proc.returncode != 0
        assert "validation.bench.excitation = 'sine' is not a key of excitations" in proc.stderr + proc.stdout
    finally:
        (tmp_path / "good.yaml").replace(synth_workdir / "config.yaml")
