"""An elliptical tank through the whole pipeline (tests/config/elliptical.yaml): every stage reads the tank's
section, and the stages that compute the same quantity by different routes agree.

The shape comparison (rule shapes_comparison) evaluates the same ellipse from shapes.sections, scaled to the
tank's capacity: the tank's own theory parameters, quasi-static rollover threshold and expected slosh change of
the r.m.s. roll must equal its elliptical row (the same functions on the same section, so to rounding: 1e-9).
Liquid masses and the draining tank are checked against the ellipse's closed-form segment area.
"""

import json
import shutil

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import ROOT, config_with, run_snakemake

from sloshride.slosh import excitation
from sloshride.tank import Tank
from sloshride.theory import section_response

pytestmark = pytest.mark.slow

CONFIG = yaml.safe_load(config_with("elliptical.yaml"))
A, B = 0.5 * CONFIG["tank"]["width"], 0.5 * CONFIG["tank"]["height"]


def segment_area(fill):
    """Liquid area of the ellipse (semi-axes A lateral, B vertical) at `fill`: the affine image of the unit
    circle's segment, A B (theta - sin theta cos theta) with cos theta = 1 - 2 fill."""
    theta = np.arccos(1 - 2 * np.asarray(fill, dtype=float))
    return A * B * (theta - np.sin(theta) * np.cos(theta))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("elliptical")
    shutil.copytree(ROOT / "data", wd / "data")
    (wd / "config.yaml").write_text(config_with("elliptical.yaml"))
    proc = run_snakemake(wd, "all", "sweep")
    assert proc.returncode == 0, proc.stderr[-4000:]
    return wd


@pytest.fixture(scope="module")
def compared(run):
    return xr.open_dataset(run / "results/shapes/comparison.nc").sel(shape="elliptical")


def test_the_compared_ellipse_is_the_tank(compared):
    assert float(compared.section_width) == pytest.approx(2 * A, rel=1e-12)
    assert float(compared.section_height) == pytest.approx(2 * B, rel=1e-12)


def test_theory_stage_solves_the_section(run, compared):
    modes = xr.open_dataset(run / "results/theory/modes.nc")
    assert modes.attrs["section_shape"] == "elliptical"
    params = xr.open_dataset(run / "results/parameters/theory.nc").sel(identification="theory")
    fill = float(compared.fill.sel(fill=0.5))
    assert float(params.natural_frequency.sel(fill=fill)) == pytest.approx(float(compared.natural_frequency.sel(
        fill=fill)), rel=1e-9)
    assert float(params.sloshing_mass.sel(fill=fill) / params.liquid_mass.sel(fill=fill)) == pytest.approx(
        float(compared.sloshing_mass_fraction.sel(fill=fill)), rel=1e-9)
    # the modes file's first mode is the parameter source's (same section finite elements)
    assert float(modes.natural_frequency.sel(fill=fill, mode=1)) == pytest.approx(
        float(params.natural_frequency.sel(fill=fill)), rel=1e-9)
    section = json.loads(params.attrs["tank_section"])
    assert section["shape"] == "elliptical" and "tank_radius_m" not in params.attrs
    assert params.attrs["tank_height_m"] == pytest.approx(2 * B, rel=1e-12)


def test_halfcar_carries_the_ellipse_liquid(run):
    for source in CONFIG["halfcar"]["sources"]:
        ride = xr.open_dataset(run / f"results/halfcar/{source}.nc")
        np.testing.assert_allclose(ride.liquid_mass.values, 1000.0 * segment_area(ride.fill.values), rtol=1e-9)


def test_rollover_threshold_is_the_comparison_s(run, compared):
    rollover = xr.open_dataset(run / "results/rollover/theory.nc").sel(liquid_model="exact")
    fill = 0.5
    assert float(rollover.static_rollover_threshold.sel(fill=fill)) == pytest.approx(
        float(compared.static_rollover_threshold.sel(fill=fill)), rel=1e-9)
    np.testing.assert_allclose(rollover.liquid_mass.values, 1000.0 * segment_area(rollover.fill.values), rtol=1e-9)


def test_expected_slosh_change_is_the_comparison_s(run, compared):
    expected = xr.open_dataset(run / "results/halfcar/theory_expected.nc")
    assert CONFIG["shapes"].get("road", "iso_E") == "iso_E" and expected.attrs["speed"] == pytest.approx(1.4)
    assert float(expected.roll_angle_rms_slosh_change.sel(fill=0.5, road="iso_E")) == pytest.approx(
        float(compared.roll_angle_rms_slosh_change.sel(fill=0.5)), rel=1e-9)


def test_drain_empties_the_ellipse(run):
    scenario = CONFIG["drain"]["scenarios"]["short"]
    drain = xr.open_dataset(run / "results/drain/short.nc")
    rate = 1000.0 * scenario["flow_rate"] / 60e3  # kg/s
    lost = float(drain.attrs["liquid_lost_kg"])
    assert lost == pytest.approx(rate * float(drain.attrs["duration_s"]), rel=1e-12)
    # the fill at the end holds what is left: A(F_end) = A(F_0) - lost / (rho L)
    assert float(segment_area(drain.fill.values[-1])) == pytest.approx(
        float(segment_area(scenario["initial_fill"])) - lost / 1000.0, rel=1e-6)
    # and the pass takes as long as the ellipse (not the circle of the same capacity) needs to reach final_fill
    needed = 1000.0 * (segment_area(scenario["initial_fill"]) - segment_area(scenario["final_fill"])) / rate
    assert float(drain.attrs["duration_s"]) == pytest.approx(needed, abs=CONFIG["drain"]["output_dt"])


def test_paper_tables_are_left_out(run):
    findings = (run / "results/summary/findings.md").read_text()
    assert "findings:paper-tables" not in findings and "findings:halfcar-openfoam_elliptical" in findings
    assert not (run / "results/parameters/paper_table4.nc").exists()
    for figure in ("theory/surface_shapes.png", "theory/frequency_vs_fill.png", "rollover/theory/threshold_vs_fill.png",
                   "drain/short.png", "shapes/comparison.png", "validation/openfoam_elliptical/bench_curves.png"):
        assert (run / "results" / figure).stat().st_size > 0


def test_free_surface_check_uses_the_section_s_linear_theory(run):
    bench = xr.open_dataset(run / "results/validation/bench_openfoam_elliptical.nc")
    assert bench.attrs["tank_height_m"] == pytest.approx(2 * B, rel=1e-12)
    assert bench.attrs["reference_label"].startswith("reference: linear theory")
    fill, time = 0.5, float(bench.monitor_time[1])
    spec = CONFIG["excitations"]["harmonic"]
    dt = 1e-3  # linear_theory_curves' step
    accel = excitation.acceleration(spec, dt * np.arange(int(round(max(bench.monitor_time.values) / dt)) + 1))
    tank = Tank(radius=0.3, **CONFIG["tank"])
    r = section_response.surface_elevation(tank, fill, accel, dt, snapshot_times=[time],
                                           n_modes=CONFIG["theory"]["n_modes"], n_surface=201)
    at = bench.sel(fill=fill, monitor_time=time)
    expected = np.interp(at.position.values, r.lateral_position.values, 2 * B * fill + r.elevation.values[0])
    np.testing.assert_allclose(at.reference_elevation.values, expected, rtol=0, atol=1e-9)
    # the coverage is that of the ellipse's still surface: the common grid spans most of 2 a sqrt(1 - (1 - 2F)^2)
    assert 0.6 < float(at.overlap_fraction) <= 1.0
