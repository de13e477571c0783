# Validation stage (paper Section 3, issue 6): free-surface correlation (Eq. 13, Table 6) and the equivalent
# model against the dataset's moments (Figs. 11-12), then a one-page summary per dataset.
# The free-surface check runs only for a dataset with `surfaces` (CFD free-surface CSVs) or `bench` (measured
# traces); the synthetic `paper` dataset has neither, so for it only the moment check runs (the summary says so).


# Input functions and settings: common.smk.


rule validation_bench:
    input:
        unpack(get_surface_inputs),
    output:
        result="results/validation/bench_{dataset}.nc",
        table=report(
            "results/validation/{dataset}/bench_correlation.png",
            caption="../report/validation_bench_correlation.rst",
            category="Validation",
            subcategory="{dataset}",
        ),
        curves=report(
            "results/validation/{dataset}/bench_curves.png",
            caption="../report/validation_bench_curves.rst",
            category="Validation",
            subcategory="{dataset}",
        ),
    log:
        "logs/validation_bench/{dataset}.log",
    benchmark:
        "benchmarks/validation_bench/{dataset}.tsv"
    wildcard_constraints:
        dataset="|".join(config["datasets"]),
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        dataset=lambda w: dataset_config(w.dataset),
        fills=lambda w: dataset_fills(w.dataset),
        excitation=VALIDATION["bench"]["excitation"],
        spec=config["excitations"][VALIDATION["bench"]["excitation"]],
        grid_points=VALIDATION["bench"]["grid_points"],
        min_coverage=VALIDATION["bench"]["min_coverage"],
        min_correlation=VALIDATION["bench"]["min_correlation"],
        figure_fills=VALIDATION["bench"]["figure_fills"],
        monitor_times=VALIDATION["monitoring_times"],
        n_modes=config["theory"]["n_modes"],
        resolution=config["theory"]["resolution"],
        viscosity=config["theory"]["viscosity"],
        section_resolution=lambda w: section_resolution(dataset_tank(w.dataset)),
        tank=lambda w: dataset_tank(w.dataset),
    script:
        "../scripts/validation_bench.py"


rule validation_equivalent:
    input:
        parameters="results/parameters/{dataset}.nc",
        sources=lambda w: [f"results/parameters/{s}.nc" for s in validation_sources(w.dataset)],
        moments=lambda w: list(equivalent_moments(w).values()),
    output:
        "results/validation/equivalent_{dataset}.nc",
    log:
        "logs/validation_equivalent/{dataset}.log",
    benchmark:
        "benchmarks/validation_equivalent/{dataset}.tsv"
    wildcard_constraints:
        dataset="|".join(config["datasets"]),
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        source_names=lambda w: validation_sources(w.dataset),
        moment_files=equivalent_moments,
        dataset=lambda w: dataset_config(w.dataset),
        fills=lambda w: dataset_fills(w.dataset),
        specs={exc: config["excitations"][exc] for exc in VALIDATION["equivalent"]["excitations"]},
        dt=VALIDATION["equivalent"]["dt"],
        end_time=VALIDATION["equivalent"]["end_time"],
        tank=lambda w: dataset_tank(w.dataset),
    script:
        "../scripts/validation_equivalent.py"


rule validation_equivalent_figure:
    input:
        rules.validation_equivalent.output[0],
    output:
        report(
            "results/validation/{dataset}/equivalent_{excitation}.png",
            caption="../report/validation_equivalent.rst",
            category="Validation",
            subcategory="{dataset}",
        ),
    log:
        "logs/validation_equivalent_figure/{dataset}/{excitation}.log",
    wildcard_constraints:
        dataset="|".join(config["datasets"]),
        excitation="|".join(VALIDATION["equivalent"]["excitations"]),
    resources:
        runtime=5,
        mem_mb=1000,
    script:
        "../scripts/validation_plot_equivalent.py"


rule validation_summary:
    input:
        equivalent=rules.validation_equivalent.output[0],
        bench=lambda w: [f"results/validation/bench_{w.dataset}.nc"] if has_surface_check(w.dataset) else [],
    output:
        report(
            "results/validation/summary_{dataset}.md",
            caption="../report/validation_summary.rst",
            category="Validation",
            subcategory="{dataset}",
        ),
    log:
        "logs/validation_summary/{dataset}.log",
    wildcard_constraints:
        dataset="|".join(config["datasets"]),
    resources:
        runtime=5,
        mem_mb=500,
    params:
        dataset=lambda w: dataset_config(w.dataset),
        thresholds=validation_thresholds(),
        specs={exc: config["excitations"][exc] for exc in VALIDATION["equivalent"]["excitations"]},
    script:
        "../scripts/validation_summary.py"
