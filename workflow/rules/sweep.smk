# Ride sweeps (optional config.yaml `sweep` block): fill x ISO 8608 class x speed x seed x slosh off/on,
# metrics only. `snakemake -j2 sweep` runs every configured sweep: `batches` jobs per sweep, each a
# contiguous slice of its road cases, gathered into results/sweep/<name>.nc. Not part of `all`.
# `snakemake -j2 sweep` also draws design maps per sweep (results/sweep/<name>/map_<indicator>.png, report
# category "Sweep"). Input functions and resource models: common.smk.


rule sweep:
    input:
        get_sweep_outputs,
        get_sweep_maps,


rule sweep_batch:
    input:
        parameters=sweep_parameters,
    output:
        "results/sweep/{name}/batch_{batch}.nc",
    log:
        "logs/sweep_batch/{name}/batch_{batch}.log",
    benchmark:
        "benchmarks/sweep_batch/{name}/batch_{batch}.tsv"
    wildcard_constraints:
        name=r"[A-Za-z0-9_\-]+",
        batch=r"\d+",
    threads: 1
    resources:
        runtime=sweep_batch_runtime,
        mem_mb=sweep_batch_mem_mb,
    params:
        spec=lambda w: sweep_config(w.name),
        sources=sweep_sources,
        vehicle=config["halfcar"]["vehicle"],
        hold=config["halfcar"]["hold"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        tyre_contact=config["halfcar"]["tyre_contact"],
        settle_band=config["halfcar"]["settle_band"],
        tank=config["tank"],
    script:
        "../scripts/sweep_batch.py"


rule sweep_gather:
    input:
        batches=get_sweep_batches,
        parameters=sweep_parameters,
    output:
        "results/sweep/{name}.nc",
    log:
        "logs/sweep_gather/{name}.log",
    wildcard_constraints:
        name=r"[A-Za-z0-9_\-]+",
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        spec=lambda w: sweep_config(w.name),
        sources=sweep_sources,
        tank=config["tank"],
        vehicle=config["halfcar"]["vehicle"],
        hold=config["halfcar"]["hold"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        settle_band=config["halfcar"]["settle_band"],
    script:
        "../scripts/sweep_gather.py"


rule sweep_maps:
    input:
        "results/sweep/{name}.nc",
    output:
        **{
            stem: report(
                f"results/sweep/{{name}}/map_{stem}.png",
                caption=f"../report/sweep_{stem}.rst",
                category="Sweep",
                subcategory="{name}",
            )
            for stem in sweep_plots.map_names()
        },
    log:
        "logs/sweep_maps/{name}.log",
    wildcard_constraints:
        name=r"[A-Za-z0-9_\-]+",
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    script:
        "../scripts/sweep_maps.py"
