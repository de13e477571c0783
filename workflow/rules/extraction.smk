# Parameter extraction: raw moment files -> results/moments -> Eq. 9 fits -> equivalent-model parameters.


rule synthesize_moments:
    input:
        table=lambda w: synthetic_config(w)["table"],
    output:
        "results/synthetic/{dataset}/{excitation}/fill_{fill}.out",
    log:
        "logs/synthesize_moments/{dataset}/{excitation}/fill_{fill}.log",
    resources:
        runtime=5,
        mem_mb=500,
    params:
        fill=lambda w: float(w.fill),
        spec=lambda w: config["excitations"][w.excitation],
        synthetic=synthetic_config,
        description=lambda w: dataset_config(w.dataset)["description"],
    script:
        "../scripts/synthesize_moments.py"


rule collect_moments:
    input:
        get_moment_files,
    output:
        "results/moments/{dataset}.nc",
    log:
        "logs/collect_moments/{dataset}.log",
    resources:
        runtime=5,
        mem_mb=500,
    params:
        fills=lambda w: dataset_fills(w.dataset),
        dataset=lambda w: dataset_config(w.dataset),
        excitation=lambda w: dataset_excitation(w.dataset),
        axis_height=lambda w: dataset_axis_height(w.dataset),
    script:
        "../scripts/collect_moments.py"


# The moments of a validated excitation other than the fit's (validation_equivalent reads them): the same
# reader and time grid as results/moments/<dataset>.nc.
rule collect_excitation_moments:
    input:
        get_moment_files,
    output:
        "results/moments/{dataset}/{excitation}.nc",
    log:
        "logs/collect_moments/{dataset}/{excitation}.log",
    resources:
        runtime=5,
        mem_mb=500,
    params:
        fills=lambda w: dataset_fills(w.dataset),
        dataset=lambda w: dataset_config(w.dataset),
        excitation=lambda w: w.excitation,
        axis_height=lambda w: dataset_axis_height(w.dataset),
    script:
        "../scripts/collect_moments.py"


rule fit_moments:
    input:
        moments=rules.collect_moments.output[0],
    output:
        fit="results/fit/{dataset}.nc",
        figure=report(
            "results/fit/{dataset}_overlays.png",
            caption="../report/fit_overlays.rst",
            category="Fit and parameters",
        ),
    log:
        "logs/fit_moments/{dataset}.log",
    benchmark:
        "benchmarks/fit_moments/{dataset}.tsv"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        spec=config["excitations"][config["fit"]["excitation"]],
        method=config["fit"]["method"],
        loss=config["fit"]["loss"],
        ftol=config["fit"]["ftol"],
        xtol=config["fit"]["xtol"],
        max_nfev=config["fit"]["max_nfev"],
        min_r2=config["fit"]["min_r2"],
    script:
        "../scripts/fit_moments.py"


rule extract_parameters:
    input:
        moments=rules.collect_moments.output[0],
        fit=rules.fit_moments.output.fit,
        table4="data/paper/table4_equivalent.csv",
        table3="data/paper/table3_coefficients.csv",
    output:
        parameters="results/parameters/{dataset}.nc",
        audit=report(
            "results/parameters/{dataset}_audit.csv",
            caption="../report/parameters_audit.rst",
            category="Fit and parameters",
        ),
        figure=report(
            "results/parameters/{dataset}_parameters.png",
            caption="../report/parameters.rst",
            category="Fit and parameters",
        ),
    log:
        "logs/extract_parameters/{dataset}.log",
    benchmark:
        "benchmarks/extract_parameters/{dataset}.tsv"
    wildcard_constraints:
        dataset="|".join(config["datasets"]),
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        tank=lambda w: dataset_tank(w.dataset),
        spec=config["excitations"][config["fit"]["excitation"]],
        methods=config["equivalent"]["methods"],
        loss=config["equivalent"]["loss"],
        max_nfev=config["equivalent"]["max_nfev"],
        max_dt=config["equivalent"]["max_dt"],
        heights=config["equivalent"]["heights"],
        min_r2=config["fit"]["min_r2"],
    script:
        "../scripts/extract_parameters.py"
