# Shared helpers and input functions. Config validation runs first, so a bad config.yaml stops the
# run before any job starts, with a message naming the key and the allowed values.
import dataclasses
from pathlib import Path

from snakemake.exceptions import WorkflowError

from sloshride import config as sloshride_config
from sloshride import config_checks as sloshride_config_checks
from sloshride import io as sloshride_io
from sloshride import tank as sloshride_tank

_SCHEMA = sloshride_config.load_schema()  # workflow/schemas/config.schema.yaml, as the library reads its defaults
try:
    sloshride_config_checks.validate(config, _SCHEMA)
except sloshride_config.ConfigError as err:
    raise WorkflowError(f"invalid configuration:\n{err}") from None
config = sloshride_config.with_defaults(config, _SCHEMA)


wildcard_constraints:
    dataset=r"[A-Za-z0-9_\-]+",
    excitation=r"[A-Za-z0-9_\-]+",
    fill=r"\d\.\d{3}",


def fill_label(fill):
    """File-name form of a fill fraction: 0.5 -> '0.500'."""
    return f"{float(fill):.3f}"


def dataset_config(name):
    if name not in config["datasets"]:
        raise WorkflowError(
            f"dataset {name!r} is not in config.yaml datasets; allowed: {', '.join(config['datasets'])}"
        )
    return config["datasets"][name]


def dataset_excitation(name):
    """Excitation whose moment files the fit reads: fit.excitation, or free_decay for a free-decay dataset."""
    exc, own = config["fit"]["excitation"], dataset_config(name)["excitations"]
    return sloshride_config.FREE_DECAY if exc not in own and sloshride_config.FREE_DECAY in own else exc


def dataset_fills(name):
    """Fills of a dataset: its own `fills`, else the top-level `fills`; `auto`: those its moment files exist for."""
    ds = dataset_config(name)
    fills = ds.get("fills", config["fills"])
    if fills == "auto":
        try:
            return sloshride_io.discover_fills(ds["moments"], dataset_excitation(name))
        except ValueError as err:
            raise WorkflowError(f"config.yaml: datasets.{name}.fills = 'auto': {err}") from None
    return fills


def dataset_tank(name):
    """The tank keys of a dataset: `tank`, or `tank` with the section of its `section` key (checked by
    sloshride.config_checks.validate)."""
    return dataclasses.asdict(
        sloshride_tank.tank_with_section(config, dataset_config(name).get("section"), key=f"datasets.{name}.section")
    )


def paper_tank():
    """True when `tank` is a circular section without walls, the paper's: its Tables 3 and 4 are overlaid and
    compared (a figure, a findings block) only then."""
    return sloshride_tank.Tank(**config["tank"]).circular


def section_resolution(tank):
    """shapes.resolution for the theory of a non-circular tank (tank keys `tank`: section finite elements); None
    for a circular one, whose theory does not read it (so that the key reruns nothing of it)."""
    return None if sloshride_tank.Tank(**tank).circular else config["shapes"]["resolution"]


def section_tank(section):
    """The tank keys of `tank` with the section of the shapes.sections entry `section` (the shape comparison's)."""
    return dataclasses.asdict(sloshride_tank.tank_with_section(config, section, key="section"))


def dataset_axis_height(name):
    """Height of the dataset tank's axis above the bottom, m (a `moment_about: axis` file's centre)."""
    return sloshride_tank.Tank(**dataset_tank(name)).axis_height


def dataset_fill_labels(name):
    return [fill_label(f) for f in dataset_fills(name)]


def get_moment_files(wildcards):
    """Raw moment files (or postProcessing directories) of one dataset, one per fill: of the `excitation` wildcard
    (rule collect_excitation_moments), else of the fit excitation (rule collect_moments)."""
    ds = dataset_config(wildcards.dataset)
    exc = wildcards.get("excitation") or dataset_excitation(wildcards.dataset)
    paths = [ds["moments"].format(excitation=exc, fill=label) for label in dataset_fill_labels(wildcards.dataset)]
    if "synthetic" not in ds:
        missing = [p for p in paths if not Path(p).exists()]
        if missing:
            raise WorkflowError(
                f"dataset {wildcards.dataset!r}: no raw moment file for fill(s) "
                f"{', '.join(missing)}. Each fill of the dataset (datasets.{wildcards.dataset}.fills, default "
                f"config.yaml `fills`) needs a file named by the dataset's `moments` pattern {ds['moments']!r}; "
                "add the file, remove the fill, or set the dataset's `fills: auto`."
            )
    return paths


def synthetic_config(wildcards):
    ds = dataset_config(wildcards.dataset)
    if "synthetic" not in ds:
        raise WorkflowError(f"dataset {wildcards.dataset!r} has no `synthetic` block, so no file is reconstructed")
    return ds["synthetic"]


def halfcar_source(name):
    """The halfcar.sources entry `name` (method, allow_flagged)."""
    sources = config["halfcar"]["sources"]
    if name not in sources:
        raise WorkflowError(f"{name!r} is not in halfcar.sources; configured: {', '.join(sources)}")
    return {"allow_flagged": False, **sources[name]}


def theory_fills():
    """Fills of the theory stage: config fills plus the plotting grid of `theory.grid`."""
    g = config["theory"]["grid"]
    grid = [round(g["start"] + k * g["step"], 6) for k in range(int(round((g["stop"] - g["start"]) / g["step"])) + 1)]
    return sorted({round(float(f), 6) for f in [*config["fills"], *grid]})


def get_theory_outputs():
    return [
        "results/theory/modes.nc",
        "results/parameters/theory.nc",
        "results/theory/frequency_vs_fill.png",
        "results/theory/mass_vs_fill.png",
        "results/theory/surface_shapes.png",
    ]


def get_halfcar_outputs():
    out = []
    for source in config["halfcar"]["sources"]:
        out += [f"results/halfcar/{source}.nc", f"results/halfcar/{source}_metrics.nc"]
        if has_iso_roads():  # expected values and ensembles exist for ISO 8608 roads only
            out += [f"results/halfcar/{source}_expected.nc", f"results/halfcar/{source}_expected_curves.nc"]
            out += [f"results/halfcar/{source}/expected_{kind}.png" for kind in ("slosh_change", "roll_psd", "map")]
            out += [f"results/halfcar/{source}_expected_map.nc", f"results/halfcar/{source}_ensemble.nc"]
        out += [
            f"results/halfcar/{source}/{kind}_{road}.png" for road in config["roads"] for kind in ("slosh", "fills")
        ]
    return out


def get_rollover_outputs():
    """Rollover results and figures of every half-car source (workflow/rules/rollover.smk)."""
    stems = ("threshold_vs_fill", "dynamic_vs_fill", "histories_at_threshold")
    out = []
    for source in config["halfcar"]["sources"]:
        out += [f"results/rollover/{source}.nc", f"results/rollover/{source}_histories.nc"]
        out += [f"results/rollover/{source}/{stem}.png" for stem in stems]
    return out


def manoeuvre_roads():
    """The roads the manoeuvres drive (rule rollover's param); each `road` is a key of `roads`
    (checked by sloshride.config_checks.validate before any job starts)."""
    return {m["road"]: config["roads"][m["road"]] for m in config["manoeuvres"].values() if "road" in m}


#: Wall time of an ensemble batch per scenario-second, s (two-level ensemble, 2 ms steps, lift-off at 10 % fill:
#: 2.0e-3 s measured at load average 13 on the 2-core machine, docs/timings.md; asked for twice that), and the
#: least runtime, min.
ENSEMBLE_SECONDS_PER_SCENARIO_SECOND = 0.004
ENSEMBLE_MIN_RUNTIME = 5


def ensemble_batch_runtime(wildcards):
    """resources.runtime (min) of one ensemble batch: its scenario-seconds at the measured CPU cost."""
    e = config["halfcar"]["ensemble"]
    iso = [r for r in config["roads"].values() if r.get("type") == "iso8608"]
    scenario_seconds = e["seeds"] / e["batches"] * len(iso) * len(config["halfcar"]["fills"]) * 2 * e["duration"]
    return max(ENSEMBLE_MIN_RUNTIME, math.ceil(scenario_seconds * ENSEMBLE_SECONDS_PER_SCENARIO_SECOND / 60))


def has_iso_roads():
    """Whether `roads:` has an ISO 8608 road (the expected values and ensembles are taken on those)."""
    return any(spec.get("type") == "iso8608" for spec in config["roads"].values())


def get_drain_outputs():
    return [f"results/drain/{name}.{ext}" for name in config["drain"]["scenarios"] for ext in ("nc", "png")]


def get_final_outputs():
    name = config["dataset"]
    return (
        get_theory_outputs()
        + get_halfcar_outputs()
        + get_drain_outputs()
        + [
            f"results/moments/{name}.nc",
            f"results/fit/{name}.nc",
            f"results/fit/{name}_overlays.png",
            f"results/parameters/{name}.nc",
            f"results/parameters/{name}_audit.csv",
            f"results/parameters/{name}_parameters.png",
        ]
    )


# --- ride sweeps (workflow/rules/sweep.smk) ---
import math

from sloshride.plotting import sweep as sweep_plots
from sloshride.stages import sweep as sloshride_sweep
from sloshride.vehicle.road import time_grid
from sloshride.stages.coupled_resolution import resolution_cases as coupled_resolution_cases
from sloshride.stages.coupled_study import case_coupling as coupled_case_coupling
from sloshride.stages.coupled_study import case_key as coupled_case_key
from sloshride.stages.rollover_cfd import case_key as rollover_cfd_case_key
from sloshride.stages.rollover_cfd import FILES_NOTE as ROLLOVER_CFD_FILES

#: Resource model of a sweep batch job, from the 1,000-scenario sweep of config.yaml on the 2-core development
#: machine (20,001 samples each: 14-20 s of CPU, peak RSS 320 MB with about 190 MB of interpreter and
#: libraries): CPU time per scenario and sample, s (measured 1 us; four times the 3 us of a loaded machine is
#: asked for), base memory, MB, and chunk memory per scenario and sample, bytes (measured about 230; twice that).
SWEEP_SECONDS_PER_SAMPLE = 12e-6
SWEEP_BASE_MB = 1000
SWEEP_BYTES_PER_SAMPLE = 480


def sweep_config(name):
    """The config.yaml `sweep` entry `name`."""
    sweeps = config.get("sweep", {})
    if name not in sweeps:
        raise WorkflowError(f"sweep {name!r} is not in config.yaml sweep; configured: {', '.join(sweeps) or '(none)'}")
    return sweeps[name]


def get_sweep_outputs(wildcards):
    """Every configured sweep's NetCDF (an input function, so the error only concerns runs that ask for it)."""
    if not config.get("sweep"):
        raise WorkflowError(
            "config.yaml has no `sweep` block, so the sweep target has nothing to run; add one "
            "(keys: workflow/schemas/config.schema.yaml, property `sweep`)"
        )
    return [f"results/sweep/{name}.nc" for name in config["sweep"]]


def get_sweep_maps(wildcards):
    """Every configured sweep's design maps (the sweep target; the NetCDFs come from get_sweep_outputs)."""
    return [
        f"results/sweep/{name}/map_{stem}.png" for name in config.get("sweep", {}) for stem in sweep_plots.map_names()
    ]


def get_sweep_batches(wildcards):
    spec = sweep_config(wildcards.name)
    return [f"results/sweep/{wildcards.name}/batch_{b}.nc" for b in range(spec["batches"])]


def sweep_parameters(wildcards):
    """Parameter files of the sweep's sources, in the order of sweep.<name>.source."""
    return [f"results/parameters/{s}.nc" for s in sloshride_sweep.parameter_sources(sweep_config(wildcards.name))]


def sweep_sources(wildcards):
    """halfcar.sources entry of each of the sweep's sources (a param of the sweep jobs)."""
    return {s: halfcar_source(s) for s in sloshride_sweep.parameter_sources(sweep_config(wildcards.name))}


def _sweep_sizes(wildcards):
    """(scenarios in the largest batch, scenarios in one simulation chunk, time samples) of a sweep."""
    spec = sweep_config(wildcards.name)
    per_case = sloshride_sweep.scenarios_per_case(spec)
    n_cases = len(sloshride_sweep.road_cases(spec))
    samples = time_grid(spec["duration"], spec["dt"]).size
    n_designs = len(sloshride_sweep.sweep_points(spec))
    return (
        math.ceil(n_cases / spec["batches"]) * per_case,
        sloshride_sweep.cases_per_chunk(len(spec["fills"]), n_designs) * per_case,
        samples,
    )


def sweep_batch_runtime(wildcards, attempt):
    """Minutes: four times the measured cost, at least 10, growing with each retry."""
    scenarios, _, samples = _sweep_sizes(wildcards)
    return attempt * max(10, math.ceil(SWEEP_SECONDS_PER_SAMPLE * scenarios * samples / 60))


def sweep_batch_mem_mb(wildcards, attempt):
    """MB: the interpreter and libraries plus one simulation chunk's working arrays, growing with each retry."""
    _, chunk, samples = _sweep_sizes(wildcards)
    return attempt * (SWEEP_BASE_MB + math.ceil(SWEEP_BYTES_PER_SAMPLE * chunk * samples / 2**20))


# --- validation (workflow/rules/validation.smk) ---
VALIDATION = sloshride_config_checks.validation_settings(config, _SCHEMA)


def validation_thresholds():
    """The pass/fail thresholds (`min_*`, `max_*` keys) of validation.bench and validation.equivalent."""
    return {
        part: {k: v for k, v in VALIDATION[part].items() if k.startswith(("min_", "max_"))}
        for part in ("bench", "equivalent")
    }


def has_surface_check(name):
    """True if the dataset has CFD free surfaces or bench traces (the free-surface check can run) and its tank one
    free surface (the linear-theory reference of a section with compartment walls is not built)."""
    ds = dataset_config(name)
    return ("surfaces" in ds or "bench" in ds) and not sloshride_tank.Tank(**dataset_tank(name)).compartments


def validation_sources(name):
    """Parameter sources the dataset's moments are compared with: validation.equivalent.sources, or for a
    dataset of its own section (datasets.<name>.section) that section's linear theory, theory_<section>."""
    section = dataset_config(name).get("section")
    return [f"theory_{section}"] if section is not None else VALIDATION["equivalent"]["sources"]


def section_cfd_datasets():
    """The CFD datasets of the shape comparison (shapes.cfd) that have their own section (not the default's)."""
    return [n for n in dict.fromkeys(config["shapes"]["cfd"].values()) if dataset_config(n).get("section") is not None]


def dataset_sections():
    """The shapes.sections keys that datasets name as their section (each gets results/parameters/theory_<key>.nc)."""
    return sorted({d["section"] for d in config["datasets"].values() if d.get("section") is not None})


def _existing(name, key, paths):
    missing = [p for p in paths if not Path(p).exists()]
    if missing:
        raise WorkflowError(
            f"dataset {name!r}: {', '.join(missing)} not found; the dataset's `{key}` pattern "
            f"{dataset_config(name)[key]!r} names one file per fill (or one file without "
            "{fill}); add the file or remove the key"
        )
    return paths


def get_surface_inputs(wildcards):
    """Free-surface files of a dataset (`surfaces`, `bench`) and the paper's Table 6."""
    name = wildcards.dataset
    if not has_surface_check(name):
        raise WorkflowError(
            f"dataset {name!r} has neither `surfaces` nor `bench` in config.yaml: no free-surface "
            "check (results/validation/bench_<dataset>.nc) for it"
        )
    ds, exc = dataset_config(name), VALIDATION["bench"]["excitation"]
    out = {"table6": "data/paper/table6_correlation.csv"}
    for key in ("surfaces", "bench"):
        if key in ds:
            out[key] = _existing(
                name, key, sorted({ds[key].format(excitation=exc, fill=f) for f in dataset_fill_labels(name)})
            )
    return out


def equivalent_moments(wildcards):
    """Excitation -> collected moments (results/moments) for the validated excitations the dataset has: the fit's
    own file for the fit excitation, results/moments/<dataset>/<excitation>.nc for the others (same reader, grid)."""
    name = wildcards.dataset
    fit_excitation = dataset_excitation(name)
    return {
        exc: f"results/moments/{name}.nc" if exc == fit_excitation else f"results/moments/{name}/{exc}.nc"
        for exc in VALIDATION["equivalent"]["excitations"]
        if exc in dataset_config(name)["excitations"]
    }


def get_validation_outputs():
    """Validation results of the default dataset (config `dataset`) and of the CFD datasets of the shape
    comparison (shapes.cfd), for `rule all`."""
    out = []
    for name in dict.fromkeys([config["dataset"], *config["shapes"]["cfd"].values()]):
        out += _validation_outputs(name)
    return out


def _validation_outputs(name):
    out = [f"results/validation/equivalent_{name}.nc", f"results/validation/summary_{name}.md"]
    out += [f"results/validation/{name}/equivalent_{exc}.png" for exc in VALIDATION["equivalent"]["excitations"]]
    if has_surface_check(name):
        out += [
            f"results/validation/bench_{name}.nc",
            f"results/validation/{name}/bench_correlation.png",
            f"results/validation/{name}/bench_curves.png",
        ]
    return out


def findings_road_source():
    """Half-car source of the findings' road table: the dataset's own, else the first configured."""
    sources = config["halfcar"]["sources"]
    return config["dataset"] if config["dataset"] in sources else next(iter(sources))


def findings_method():
    """Identification method shown against theory: the dataset's half-car method, else `constrained`."""
    return config["halfcar"]["sources"].get(config["dataset"], {}).get("method", "constrained")


def coupled_cases():
    """Case names <road>/fill_<F> of config `coupled` (checked by sloshride.config_checks.validate)."""
    c = config["coupled"]
    return [coupled_case_key(r, f) for f in c["fills"] for r in c["roads"]]


def rollover_cfd_cases(root=None):
    """Files <root>/<manoeuvre>/fill_<F>.nc of config `coupled.rollover` (root: its data_dir)."""
    r = config["coupled"]["rollover"]
    root = r["data_dir"] if root is None else root
    return [f"{root}/{rollover_cfd_case_key(r['manoeuvre'], f)}.nc" for f in r["fills"]]


def rollover_cfd_sources():
    """Sources compared in the rollover CFD check: `coupled.rollover.source`, then `coupled.sources`."""
    c = config["coupled"]
    return list(dict.fromkeys([c["rollover"]["source"], *c["sources"]]))


def coupled_setting(key):
    """config `coupled.<key>` for the coupled blocks; None when the config has no coupled stage."""
    return config["coupled"][key] if "coupled" in config else None


def coupled_resolution_file():
    """The committed mesh/scale check of the coupled reference (`coupled.data_dir`), if the config has one."""
    if "coupled" not in config or not config["coupled"]["resolution"]["variants"]:
        return []
    return [f"{config['coupled']['data_dir']}/resolution.json"]


def coupled_outputs():
    """Outputs of the default-run coupled stage (it reads the committed CFD histories, never OpenFOAM)."""
    return [
        "results/coupled/ride.nc",
        "results/coupled/ride_metrics.nc",
        *rollover_cfd_outputs(),
        "results/rollover/cfd_check.png",
    ]


def rollover_cfd_outputs():
    """The rollover CFD check of the default run (rule rollover_cfd_check), when the config has a coupled block."""
    return ["results/rollover/cfd_check.nc"] if "coupled" in config else []


# --- OpenFOAM stage (workflow/rules/cfd.smk) ---
from sloshride.cfd import case as sloshride_cfd_case


def cfd_excitations():
    """The excitations the cfd target runs: `cfd.excitations`, else every key of `excitations`."""
    return config["cfd"]["excitations"] or list(config["excitations"])


def cfd_tank():
    """The tank keys of the cfd target (`cfd.section`, checked by sloshride.config_checks.validate)."""
    return dataclasses.asdict(sloshride_cfd_case.tank_from_config(config))


def cfd_geometry():
    """CaseSpec geometry keys of the cfd target's section (radius, stretch; walls, section where they apply)."""
    return sloshride_cfd_case.geometry_from_tank(sloshride_cfd_case.tank_from_config(config))
