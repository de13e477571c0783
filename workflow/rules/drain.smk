# Time-varying liquid mass: a draining pass on the half-car, compared with frozen-fill simulations.


rule simulate_drain:
    input:
        parameters=lambda w: f"results/parameters/{config['drain']['source']}.nc",
    output:
        result="results/drain/{scenario}.nc",
        figure=report(
            "results/drain/{scenario}.png",
            caption="../report/drain.rst",
            category="Drain",
            subcategory="{scenario}",
        ),
    log:
        "logs/simulate_drain/{scenario}.log",
    benchmark:
        "benchmarks/simulate_drain/{scenario}.tsv"
    resources:
        runtime=10,
        mem_mb=3000,
    params:
        scenario=lambda w: config["drain"]["scenarios"][w.scenario],
        road=lambda w: config["roads"][config["drain"]["scenarios"][w.scenario]["road"]],
        source_name=config["drain"]["source"],
        source=lambda w: halfcar_source(config["drain"]["source"]),
        window=config["drain"]["window"],
        segment=config["drain"]["segment"],
        output_dt=config["drain"]["output_dt"],
        vehicle=config["halfcar"]["vehicle"],
        dt=config["halfcar"]["dt"],
        hold=config["halfcar"]["hold"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        tyre_contact=config["halfcar"]["tyre_contact"],
        tank=config["tank"],
    script:
        "../scripts/simulate_drain.py"
