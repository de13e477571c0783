# Coupled CFD-vehicle reference (issue 17): case list and the default-run stage that reads the committed CFD
# histories (config `coupled.data_dir`, never OpenFOAM). The CFD target itself is workflow/rules/coupled_cfd.smk.
from sloshride.coupled import check_cases as coupled_check_cases
from sloshride.coupled_study import case_key as coupled_case_key


def coupled_cases():
    """Case names <road>/fill_<F> of config `coupled` (fills and roads checked against the configured ones)."""
    c = config["coupled"]
    cases = coupled_check_cases(
        c["fills"],
        c["roads"],
        configured_fills=config["fills"],
        configured_roads=list(config["roads"]),
    )
    names = [coupled_case_key(r, f) for f, r in cases]
    for i, key in enumerate(c["two_way"]):
        if key not in names:
            raise ValueError(
                f"coupled.two_way[{i}] = {key!r} is not a coupled case; cases: {', '.join(names)}"
            )
    return names


COUPLED_DATA = config["coupled"]["data_dir"]


def coupled_outputs():
    """Outputs of the default-run coupled stage (it reads the committed CFD histories, never OpenFOAM)."""
    return ["results/coupled/ride.nc", "results/coupled/ride_metrics.nc"]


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
        dt=config["halfcar"]["dt"],
        g=9.81,
    script:
        "../scripts/coupled_ride.py"
