"""Ride sweeps: batching, agreement with the half-car stage, exact class scaling, the workflow target."""

import dataclasses
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import config_with

from sloshride import config
from sloshride.stages import extraction, ride, sweep
from sloshride.tank import Tank
from sloshride.vehicle import halfcar
from sloshride.vehicle.road import iso8608_gd0

ROOT = Path(__file__).resolve().parents[1]
TANK = Tank(radius=0.3, length=1.0, density=1000.0)
VEHICLE = halfcar.VehicleParameters.from_config()
# 2 fills x 2 classes x 2 speeds x 3 seeds = 12 road cases, 48 scenarios; 4 s at 2 ms keeps it fast
SPEC = {"source": "paper_table4", "fills": [0.4, 0.5], "road_classes": ["C", "E"], "speeds": [1.4, 2.8],
        "seeds": [1, 2, 3], "coherence": 0.0, "duration": 4.0, "dt": 0.002, "batches": 1}
#: Tyre law and fixed-liquid inertia of the default run (config `halfcar`, the schema's defaults).
HALFCAR = {k: config.defaults("halfcar")[k] for k in ("tyre_contact", "fixed_liquid_inertia")}
SETTINGS = {"tank": TANK, "vehicle": VEHICLE, "hold": "foh", "gravity_roll_stiffness": True, "settle_band": 0.05,
            **HALFCAR}


@pytest.fixture(scope="module")
def params():
    table4 = extraction.table4_parameters(extraction.paper_table(ROOT / "data/paper/table4_equivalent.csv"),
                                          tank=TANK, attrs={})
    return ride.select_parameters(table4, method="paper_table4", fills=SPEC["fills"], tank=TANK,
                                  allow_flagged=True, source="paper_table4")


def run(params, spec):
    batches = [sweep.simulate_batch(params, spec, batch=b, **SETTINGS) for b in range(spec["batches"])]
    return sweep.gather(batches, spec, params=params, tank=TANK, attrs={"title": "test"})


@pytest.fixture(scope="module")
def result(params):
    return run(params, SPEC)


def test_batches_are_contiguous_near_equal_slices_of_the_road_cases():
    for n in range(1, 25):
        for b in range(1, n + 1):
            slices = sweep.batch_slices(n, b)
            assert [i for s in slices for i in range(n)[s]] == list(range(n))  # contiguous, in order, all once
            sizes = [s.stop - s.start for s in slices]
            assert max(sizes) - min(sizes) <= 1 and min(sizes) >= 1
    for bad in (0, 13, 2.5):
        with pytest.raises(ValueError, match=f"batches={bad!r} is not allowed.*from 1 to the number of road cases"):
            sweep.batch_slices(12, bad)
    assert sweep.road_cases(SPEC)[:4] == [("C", 1.4, 1), ("C", 1.4, 2), ("C", 1.4, 3), ("C", 2.8, 1)]
    assert sweep.scenario_count(SPEC) == 2 * 2 * 2 * 3 * 2


def test_result_does_not_depend_on_batches_or_chunks(params, result):
    # 5 batches of 2-3 road cases vs 1 batch simulated in chunks of 8 + 4 cases: every scenario's arithmetic is
    # its own (stacked products never mix scenarios), so the numbers must agree exactly, the property that lets
    # a cluster run reproduce a local one bit for bit
    assert sweep.cases_per_chunk(len(SPEC["fills"])) == 8
    other = run(params, {**SPEC, "batches": 5})
    for name, var in result.data_vars.items():
        np.testing.assert_array_equal(other[name].values, var.values, err_msg=name)


@pytest.mark.parametrize("case", [("E", 2.8, 3), ("C", 1.4, 2)])
def test_every_scenario_equals_the_halfcar_stage(params, result, case):
    road_class, speed, seed = case
    roads = {"r": sweep.road_spec(road_class, seed, coherence=SPEC["coherence"])}
    h = ride.simulate_stage(params, tank=TANK, vehicle=dataclasses.replace(VEHICLE, speed=speed), roads=roads,
                            duration=SPEC["duration"], dt=SPEC["dt"], hold="foh", gravity_roll_stiffness=True, attrs={},
                            **HALFCAR)
    m = ride.metrics_dataset(h, roads=roads, speed=speed, settle_band=0.05)
    here = result.sel(road_class=road_class, speed=speed, seed=seed)
    assert set(m.data_vars) - set(result.data_vars) == set(sweep.BUMP_ONLY)
    for name in set(m.data_vars) - set(sweep.BUMP_ONLY):
        # same systems and road through a different grouping of scenarios; 1e-12 leaves room only for round-off
        np.testing.assert_allclose(here[name].values, m[name].isel(road=0).values, rtol=1e-12, atol=0,
                                   err_msg=name)


@pytest.fixture(scope="module")
def linear_result(params):
    batches = [sweep.simulate_batch(params, SPEC, batch=0, **{**SETTINGS, "tyre_contact": "linear"})]
    return sweep.gather(batches, SPEC, params=params, tank=TANK, attrs={"title": "test"})


def test_road_class_scales_every_linear_indicator_exactly(linear_result, result):
    # one seed and speed: class E is class C's road times sqrt(Gd_E / Gd_C) = 4 (same normal draws), and the
    # half-car with the linear tyre is linear from rest at equilibrium, so every response, r.m.s., peak,
    # weighted r.m.s. and VDV scales by exactly 4; ratios and lags do not change. rtol 1e-9: round-off of a
    # 2,000-step linear recursion.
    ratio = np.sqrt(iso8608_gd0("E") / iso8608_gd0("C"))
    assert ratio == pytest.approx(4.0)
    c, e = linear_result.sel(road_class="C"), linear_result.sel(road_class="E")
    _assert_scaled(c, e, ratio)
    # and the speed changes the road in time (not a copy): the responses differ
    assert not np.allclose(result.roll_angle_rms.sel(speed=1.4), result.roll_angle_rms.sel(speed=2.8), rtol=1e-3)
    # with the unilateral tyre (default) class E lifts wheels in some scenarios: those no longer scale, the
    # others are the linear ones
    lifted = result.lift_off.sel(road_class="E").values.astype(bool)
    assert lifted.any() and not lifted.all()
    assert not result.lift_off.sel(road_class="C").values.any()
    for name in ("roll_angle_rms", "tyre_load_dynamic_rms"):
        np.testing.assert_array_equal(result[name].sel(road_class="E").values[~lifted],
                                      linear_result[name].sel(road_class="E").values[~lifted], err_msg=name)
        assert not np.allclose(result[name].sel(road_class="E").values[lifted],
                               linear_result[name].sel(road_class="E").values[lifted], rtol=1e-6)


def _assert_scaled(c, e, ratio):
    for name in ("body_acceleration_rms", "body_acceleration_peak", "body_acceleration_wk_rms",
                 "body_acceleration_vdv", "roll_acceleration_we_rms", "roll_angle_rms", "roll_angle_peak",
                 "roll_rate_rms", "suspension_deflection_peak", "tyre_load_dynamic_rms",
                 "relative_dynamic_tyre_load", "slosh_displacement_peak"):
        np.testing.assert_allclose(e[name].values, ratio * c[name].values, rtol=1e-9, err_msg=name)
    for name in ("roll_angle_rms_slosh_change", "body_acceleration_vdv_slosh_change", "roll_angle_lag"):
        np.testing.assert_allclose(e[name].values, c[name].values, rtol=1e-9, err_msg=name)


def test_gathered_sweep_is_self_describing(params, result):
    assert result.body_acceleration_rms.dims == sweep.DIMS
    assert result.roll_angle_lag.dims == sweep.DIMS[:-1]
    assert result.roll_angle_rms_slosh_change.dims == sweep.DIMS[:-1]
    assert list(result.road_class.values) == ["C", "E"] and list(result.seed.values) == [1, 2, 3]
    assert result.speed.attrs["units"] == "m/s" and result.fill.attrs["units"] == "1"
    for name, var in result.data_vars.items():
        assert var.attrs.get("long_name"), name
        assert "units" in var.attrs or name.startswith("equivalent_"), name
    assert not set(sweep.BUMP_ONLY) & set(result.data_vars)
    assert result.attrs["n_scenarios"] == 48 and result.attrs["title"] == "test"
    part = sweep.simulate_batch(params, {**SPEC, "batches": 4}, batch=1, **SETTINGS)
    assert list(part.road_case.values) == [3, 4, 5]
    with pytest.raises(ValueError, match=r"expected each of 0 \.\. 11 once"):
        sweep.gather([part], SPEC, params=params, tank=TANK, attrs={})
    with pytest.raises(ValueError, match="batch=4 is not allowed; allowed: 0 .. 3"):
        sweep.simulate_batch(params, {**SPEC, "batches": 4}, batch=4, **SETTINGS)


def dry_run(tmp_path: Path, config_text: str) -> subprocess.CompletedProcess:
    shutil.copytree(ROOT / "data", tmp_path / "data")
    (tmp_path / "config.yaml").write_text(config_text)
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
           "-n", "sweep"]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def test_sweep_target_is_batches_plus_one_gather(tmp_path):
    text = config_with()
    proc = dry_run(tmp_path, text)
    assert proc.returncode == 0, proc.stderr[-3000:]
    batches = yaml.safe_load(text)["sweep"]["small"]["batches"]
    counts = dict(line.split()[:2] for line in proc.stdout.splitlines() if line.startswith("sweep"))
    assert counts == {"sweep_batch": str(batches), "sweep_gather": "1", "sweep_maps": "1", "sweep": "1"}


def test_no_sweep_block_or_a_bad_source_stops_with_a_message(tmp_path):
    config = yaml.safe_load((ROOT / "tests/config/test.yaml").read_text())
    del config["sweep"]
    proc = dry_run(tmp_path / "none", yaml.safe_dump(config))
    assert proc.returncode != 0 and "no `sweep` block" in proc.stderr + proc.stdout
    config = yaml.safe_load(config_with())
    config["sweep"]["small"]["source"] = "nowhere"
    proc = dry_run(tmp_path / "bad", yaml.safe_dump(config))
    message = "sweep.small.source = 'nowhere' is not a key of halfcar.sources"
    assert proc.returncode != 0 and message in proc.stderr + proc.stdout


def test_sweep_benchmark_splits_the_batch_time():
    from sloshride import benchmark as bench

    spec = {**SPEC, "batches": 2, "duration": 2.0}
    t = bench.time_sweep_batch(spec, batch=1)
    assert t["scenarios"] == 6 * 2 * 2  # 6 of the 12 road cases x 2 fills x slosh off/on
    for kind in ("wall", "cpu"):
        assert t[f"sim_{kind}"] > 0 and t[f"metrics_{kind}"] > 0
        assert t[f"sim_{kind}"] + t[f"metrics_{kind}"] <= t[kind]
    assert sweep.ride.indicators is ride.indicators and "timed" not in ride.indicators.__qualname__  # unwrapped


def test_design_map_shows_seed_medians_iqr_and_ltr_thresholds(result):
    from matplotlib.patches import Rectangle

    from sloshride.plotting import sweep as plots

    ds = result.copy()
    # seeds 1, 2, 3 give 0.5, 0.7, 1.3 times a base: median 0.7 base, IQR (1.0 - 0.6) base = 0.4 base
    base = xr_full_like(ds.load_transfer_ratio_peak, ds.fill * 1.0 + 0.1 * ds.slosh)
    ds["load_transfer_ratio_peak"] = base * ds.seed.copy(data=[0.5, 0.7, 1.3])
    fig = plots.design_map(ds, "load_transfer_ratio_peak", sweep="test")
    axes = fig.axes
    off = axes[0]  # row slosh off, class C; cells (fill 0.4, 0.5) x (speed 1.4, 2.8)
    texts = sorted(t.get_text() for t in off.texts)
    assert texts == sorted(f"{0.7 * f:.2f}\nIQR {0.4 * f:.2f}" for f in (0.4, 0.5) for _ in (1.4, 2.8))
    hatched = [p for p in off.patches if isinstance(p, Rectangle) and p.get_hatch()]
    assert hatched == []  # medians 0.28 and 0.35: below 0.6
    on = axes[len(ds.road_class)]  # row slosh on: medians 0.7 (0.4 + 0.1) = 0.35, 0.7 x 0.6 = 0.42
    assert not [p for p in on.patches if p.get_hatch()]
    ds["load_transfer_ratio_peak"] = 2.0 * ds.load_transfer_ratio_peak  # medians 0.56 .. 0.84 (off), 0.7 .. 0.84
    fig = plots.design_map(ds, "load_transfer_ratio_peak", sweep="test")
    n_hatched = [len([p for p in ax.patches if p.get_hatch() == "//"]) for ax in fig.axes[:2 * len(ds.road_class)]]
    assert n_hatched == [2, 2, 4, 4]  # off: fill 0.5 (0.70) passes 0.6, fill 0.4 (0.56) not; on: all (>= 0.7)
    assert fig.get_suptitle().startswith("Sweep test: peak |load transfer ratio|")
    assert plots.map_names() == ["ltr_peak", "wk_rms", "roll_rms"]


def xr_full_like(template, values):
    """`values` broadcast to the dimensions of `template`."""
    return values.broadcast_like(template).transpose(*template.dims)


def test_a_sweep_over_a_vehicle_parameter_gathers_it_as_a_dimension_equal_to_direct_runs(params):
    stiffness = [12000.0, 16000.0, 24000.0]
    spec = {**SPEC, "road_classes": ["D"], "speeds": [2.0], "seeds": [4, 5], "batches": 2,
            "vehicle": {"suspension_stiffness": stiffness}}
    swept = run(params, spec)
    assert swept.body_acceleration_rms.dims == ("fill", "road_class", "speed", "seed", "suspension_stiffness", "slosh")
    assert swept.roll_angle_lag.dims == ("fill", "road_class", "speed", "seed", "suspension_stiffness")
    assert list(swept.suspension_stiffness.values) == stiffness and swept.suspension_stiffness.attrs["units"] == "N/m"
    assert swept.attrs["n_scenarios"] == 3 * 2 * 2 * 2
    roads = {"r": sweep.road_spec("D", 5, coherence=0.0)}
    for k in stiffness:
        vehicle = dataclasses.replace(VEHICLE, suspension_stiffness=k, speed=2.0)
        h = ride.simulate_stage(params, tank=TANK, vehicle=vehicle, roads=roads, duration=SPEC["duration"],
                                dt=SPEC["dt"], hold="foh", gravity_roll_stiffness=True, attrs={}, **HALFCAR)
        m = ride.metrics_dataset(h, roads=roads, speed=2.0, settle_band=0.05)
        here = swept.sel(road_class="D", speed=2.0, seed=5, suspension_stiffness=k)
        for name in ("body_acceleration_wk_rms", "roll_angle_rms", "load_transfer_ratio_peak", "roll_angle_lag",
                     "suspension_deflection_peak", "roll_angle_rms_slosh_change"):
            np.testing.assert_allclose(here[name].values, m[name].isel(road=0).values, rtol=1e-12, atol=0,
                                       err_msg=f"{name} at k = {k}")
    from sloshride.plotting import sweep as plots

    fig = plots.design_map(swept, "roll_angle_rms", sweep="v")  # a map of a design sweep says which design it shows
    assert "suspension_stiffness = 12000 N/m" in fig.get_suptitle()
    # stiffer suspension, less deflection: the parameter reached the systems
    defl = swept.suspension_deflection_rms.sel(road_class="D", speed=2.0, seed=5, slosh=1, fill=0.5).values
    assert defl[0] > defl[1] > defl[2]


@pytest.mark.parametrize("vehicle, message", [
    ({"suspension_stiffness": []}, "sweep.small.vehicle.suspension_stiffness = []: give a non-empty list"),
    ({"suspension_stiffness": [-100.0, 16000.0]}, "sweep.small.vehicle.suspension_stiffness: -100.0 is not allowed"),
    ({"wheelbase": [2.0]}, ("'wheelbase' is not a vehicle parameter a sweep can vary; allowed: "
                            "suspension_stiffness, suspension_damping, track_width, tank_height")),
    ({"tank_height": [0.2, -0.1]}, "sweep.small.vehicle.tank_height: -0.1 is not allowed; allowed: finite values >= 0"),
])
def test_bad_vehicle_design_stops_before_any_job(tmp_path, vehicle, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        sweep.check_design({**SPEC, "vehicle": vehicle}, name="small")
    text = config_with()
    config = yaml.safe_load(text)
    config["sweep"]["small"]["vehicle"] = vehicle
    proc = dry_run(tmp_path, yaml.safe_dump(config))
    assert proc.returncode != 0 and "sweep_batch" not in proc.stdout
    output = proc.stderr + proc.stdout
    assert "vehicle" in output and any(k in output for k in vehicle), output[-2000:]


def test_track_width_designs_need_roads_that_do_not_depend_on_the_track_width():
    with pytest.raises(ValueError, match="makes the road itself depend on the track width"):
        sweep.check_design({**SPEC, "coherence": "isotropic", "vehicle": {"track_width": [0.7, 0.8]}}, name="s")
    sweep.check_design({**SPEC, "coherence": 0.5, "vehicle": {"track_width": [0.7, 0.8]}}, name="s")


@pytest.fixture(scope="module")
def theory_params():
    """The `theory` source at the sweep's fills, made as the theory_parameters rule makes it (resolution 4)."""
    from sloshride.slosh import equivalent
    from sloshride.theory import modes as theory

    p = theory.first_mode_parameters(SPEC["fills"], TANK, resolution=4, viscosity=1e-6)
    rows = []
    for fill in p.fill.values:
        values = {k: float(p[k].sel(fill=fill)) for k in equivalent.PARAMETERS}
        rows.append((values, {}, equivalent.physical_flags(values, float(TANK.liquid_mass(fill)), 2 * TANK.radius)))
    ds = extraction.assemble_parameters({"theory": rows}, p.fill.values, tank=TANK, attrs={})
    return ride.select_parameters(ds, method="theory", fills=SPEC["fills"], tank=TANK, allow_flagged=False,
                                  source="theory")


def test_a_sweep_over_parameter_sources_and_tank_height_equals_direct_runs(params, theory_params):
    heights = [0.0, 0.3]
    spec = {**SPEC, "source": ["paper_table4", "theory"], "road_classes": ["D"], "speeds": [2.0], "seeds": [4, 5],
            "batches": 2, "vehicle": {"tank_height": heights}}
    sources = {"paper_table4": params, "theory": theory_params}
    swept = run(sources, spec)
    assert swept.roll_angle_rms.dims == ("fill", "road_class", "speed", "seed", "parameter_source", "tank_height",
                                         "slosh")
    assert list(swept.parameter_source.values) == ["paper_table4", "theory"]
    assert swept.tank_height.attrs["units"] == "m" and swept.attrs["n_scenarios"] == 2 * 2 * 2 * 2 * 2
    assert swept.equivalent_sloshing_mass.dims == ("fill", "parameter_source")
    roads = {"r": sweep.road_spec("D", 4, coherence=0.0)}
    for src, p in sources.items():
        np.testing.assert_array_equal(swept.equivalent_sloshing_mass.sel(parameter_source=src), p.sloshing_mass)
        for e in heights:
            vehicle = dataclasses.replace(VEHICLE, tank_height=e, speed=2.0)
            h = ride.simulate_stage(p, tank=TANK, vehicle=vehicle, roads=roads, duration=SPEC["duration"],
                                    dt=SPEC["dt"], hold="foh", gravity_roll_stiffness=True, attrs={}, **HALFCAR)
            m = ride.metrics_dataset(h, roads=roads, speed=2.0, settle_band=0.05)
            here = swept.sel(road_class="D", speed=2.0, seed=4, parameter_source=src, tank_height=e)
            for name in ("body_acceleration_wk_rms", "roll_angle_rms", "load_transfer_ratio_peak", "roll_angle_lag",
                         "slosh_displacement_peak", "roll_angle_rms_slosh_change"):
                np.testing.assert_allclose(here[name].values, m[name].isel(road=0).values, rtol=1e-12, atol=0,
                                           err_msg=f"{name}, {src}, tank_height {e}")
    # the sources and the height reached the systems: theory's sloshing mass is not Table 4's, a raised tank rolls
    # more slowly, so the two differ
    roll = swept.roll_angle_rms.sel(road_class="D", speed=2.0, seed=4, slosh=1)
    assert not np.allclose(roll.sel(parameter_source="theory"), roll.sel(parameter_source="paper_table4"), rtol=1e-3)
    assert not np.allclose(roll.sel(tank_height=0.3), roll.sel(tank_height=0.0), rtol=1e-3)
    from sloshride.plotting import sweep as plots

    title = plots.design_map(swept, "roll_angle_rms", sweep="s").get_suptitle()
    assert "parameter source: paper_table4 (first of: paper_table4, theory)" in title
    assert "tank_height = 0 m" in title


@pytest.mark.parametrize("source, message", [
    ([], "sweep.small.source = []: allowed: a key of halfcar.sources (paper_table4, theory) or a non-empty list"),
    (["theory", "nowhere"], "sweep.small.source = 'nowhere' is not a key of halfcar.sources; allowed: a key of "
                            "halfcar.sources (paper_table4, theory)"),
    (["theory", "theory"], "sweep.small.source = ['theory', 'theory']: a source repeats; allowed:"),
])
def test_bad_parameter_sources_stop_before_any_job(tmp_path, source, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        sweep.check_sources({**SPEC, "source": source}, name="small", allowed=["paper_table4", "theory"])
    if source:  # one dry run (the empty list) is enough to show the workflow stops with the same message
        return
    text = config_with()
    config = yaml.safe_load(text)
    config["sweep"]["small"]["source"] = source
    proc = dry_run(tmp_path, yaml.safe_dump(config))
    assert proc.returncode != 0 and "sweep_batch" not in proc.stdout
    assert message in proc.stderr + proc.stdout, (proc.stderr + proc.stdout)[-2000:]


def test_a_single_source_or_one_dataset_keeps_the_old_layout(params):
    assert sweep.parameter_sources(SPEC) == ["paper_table4"] and sweep.source_dims(SPEC) == []
    assert sweep.source_dims({**SPEC, "source": ["paper_table4"]}) == ["parameter_source"]
    with pytest.raises(ValueError, match="one parameter Dataset given for the sources"):
        sweep.by_source(params, {**SPEC, "source": ["paper_table4", "theory"]})
    with pytest.raises(ValueError, match=r"expected \['paper_table4', 'theory'\]"):
        sweep.by_source({"theory": params, "paper_table4": params}, {**SPEC, "source": ["paper_table4", "theory"]})
