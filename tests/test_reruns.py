"""Exact re-runs: editing one config key makes `snakemake -n` schedule the jobs that read it and their
dependents, nothing else (issue 13). Runs dry runs against the session pipeline run of the test config."""

import copy
import re
from collections import Counter

import pytest
import yaml
from conftest import run_snakemake


def scheduled(workdir, tmp_path, key: str, value) -> Counter:
    """Rule name -> jobs `snakemake -n` schedules after setting the dotted config `key` to `value`."""
    config = yaml.safe_load((workdir / "config.yaml").read_text())
    edited = copy.deepcopy(config)
    *parents, last = key.split(".")
    node = edited
    for part in parents:
        node = node.setdefault(part, {})
    assert node.get(last) != value, f"{key} is already {value!r}: the edit would change nothing"
    node[last] = value
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(edited, sort_keys=False))  # key order kept: params compare as given
    proc = run_snakemake(workdir, "-n", "--configfile", str(path))
    assert proc.returncode == 0, proc.stderr[-4000:]
    return Counter(re.findall(r"^(?:local)?rule (\w+):$", proc.stdout, re.M))


#: Jobs of the random-road answers (expected values, map, ensembles) that every half-car setting reaches.
RANDOM_ROAD_JOBS = ("expected_halfcar", "expected_map", "ensemble_batch", "ensemble_gather")


def test_unchanged_config_schedules_nothing(workdir, tmp_path):
    config = yaml.safe_load((workdir / "config.yaml").read_text())
    path = tmp_path / "same.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    proc = run_snakemake(workdir, "-n", "--configfile", str(path))
    assert proc.returncode == 0, proc.stderr[-4000:]
    assert "Nothing to be done" in proc.stdout + proc.stderr


@pytest.mark.parametrize(
    ("key", "value", "expected"),
    [
        # a plot-only key: only the road figures
        ("halfcar.figure_fill", 0.1, {"plot_halfcar_road"}),
        # a validation threshold: the summary, and the findings, which quote the pass counts
        ("validation.equivalent.max_nrmse", 0.2, {"validation_summary", "findings"}),
        # a vehicle parameter: every half-car and drain simulation and what reads them (the shape comparison's
        # vehicle columns too); no extraction, theory or validation job
        ("halfcar.vehicle.suspension_stiffness", 17000.0,
         {"simulate_halfcar", "plot_halfcar_road", "simulate_drain", "rollover", "plot_rollover", "findings",
          "shapes_comparison", *RANDOM_ROAD_JOBS}),
        # the fixed liquid's roll inertia: every half-car and drain simulation (each builds a half-car) and readers
        ("halfcar.fixed_liquid_inertia", "proportional",
         {"simulate_halfcar", "plot_halfcar_road", "simulate_drain", "rollover", "plot_rollover", "findings",
          "shapes_comparison", *RANDOM_ROAD_JOBS}),
        # a rollover setting: the rollover jobs of every source, their figures and the findings, nothing else
        ("rollover.tolerance", 0.002, {"rollover", "plot_rollover", "findings"}),
        # the ensemble's size: its batches, their gathering and the findings that quote it; no expected value
        ("halfcar.ensemble.seeds", 4, {"ensemble_batch", "ensemble_gather", "findings"}),
        # the speeds of the expected curves: that job (it writes expected.nc too) and the findings
        ("halfcar.expected.speeds", [1.4], {"expected_halfcar", "findings"}),
        # the spectral map's grid: the map only
        ("halfcar.expected.map.speed_count", 5, {"expected_map"}),
        # the number of theory modes: the mode table and its figure, not the first-mode parameter source
        ("theory.n_modes", 3, {"theory_modes", "plot_theory"}),
        # the shape comparison's mesh: the comparison and the findings that quote it, nothing of the circular tank
        ("shapes.resolution", 32, {"shapes_comparison", "findings"}),
    ],
)
def test_one_key_reruns_only_its_readers(workdir, tmp_path, key, value, expected):
    jobs = scheduled(workdir, tmp_path, key, value)
    assert set(jobs) - {"all"} == expected, jobs
    # every parameter source and every drain scenario, not some
    if key.startswith("halfcar.vehicle.") or key == "halfcar.fixed_liquid_inertia":
        config = yaml.safe_load((workdir / "config.yaml").read_text())
        assert jobs["simulate_halfcar"] == len(config["halfcar"]["sources"])
        assert jobs["simulate_drain"] == len(config["drain"]["scenarios"])

