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
