# Coupled CFD-vehicle reference (issue 17): case list and the default-run stage that reads the committed CFD
# histories (config `coupled.data_dir`, never OpenFOAM). The CFD target itself is workflow/rules/coupled_cfd.smk.
COUPLED_DATA = config["coupled"]["data_dir"]


rule coupled_ride:
    input:
        cases=[f"{COUPLED_DATA}/{c}.nc" for c in coupled_cases()],
        parameters=[f"results/parameters/{s}.nc" for s in config["coupled"]["sources"]],
    output:
        ride="results/coupled/ride.nc",
        metrics="results/coupled/ride_metrics.nc",
        histories=[
            report(
                f"results/coupled/histories_{r}.png",
                caption="../report/coupled_histories.rst",
                category="Coupled CFD",
            )
            for r in config["coupled"]["roads"]
        ],
        errors_one_way=report(
            "results/coupled/errors_one_way.png",
            caption="../report/coupled_errors.rst",
            category="Coupled CFD",
        ),
        errors_coupled=report(
            "results/coupled/errors_coupled.png",
            caption="../report/coupled_errors.rst",
            category="Coupled CFD",
        ),
    log:
        "logs/coupled/ride.log",
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        tank=config["tank"],
        sources=config["coupled"]["sources"],
        halfcar_sources=config["halfcar"]["sources"],
        roads=config["coupled"]["roads"],
        vehicle=config["halfcar"]["vehicle"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        dt=config["halfcar"]["dt"],
        g=9.81,
    script:
        "../scripts/coupled_ride.py"


# CFD check of the dynamic threshold (sloshride.stages.rollover_cfd): reads the committed CFD cases of
# `snakemake coupled_rollover` (config `coupled.rollover.data_dir`), never OpenFOAM.
rule rollover_cfd_check:
    input:
        cases=rollover_cfd_cases(),
        parameters=[f"results/parameters/{s}.nc" for s in rollover_cfd_sources()],
    output:
        check="results/rollover/cfd_check.nc",
        figure=report(
            "results/rollover/cfd_check.png",
            caption="../report/rollover_cfd_check.rst",
            category="Roll stability",
        ),
    log:
        "logs/rollover/cfd_check.log",
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        tank=config["tank"],
        sources=rollover_cfd_sources(),
        source=config["coupled"]["rollover"]["source"],
        halfcar_sources=config["halfcar"]["sources"],
        vehicle=config["halfcar"]["vehicle"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        manoeuvre=config["coupled"]["rollover"]["manoeuvre"],
        dt=config["rollover"]["dt"],
        g=9.81,
    script:
        "../scripts/rollover_cfd_check.py"
