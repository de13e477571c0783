# Shape comparison: tank cross-sections at the capacity and length of `tank`, from linear theory, on the half-car;
# beside theory, the parameters identified from the CFD dataset of a section (`shapes.cfd`).


rule shapes_comparison:
    input:
        cfd=[f"results/parameters/{name}.nc" for name in config["shapes"]["cfd"].values()],
    output:
        data="results/shapes/comparison.nc",
        figure=report("results/shapes/comparison.png", caption="../report/shapes_comparison.rst", category="Shapes"),
    log:
        "logs/shapes_comparison/comparison.log",
    benchmark:
        "benchmarks/shapes_comparison/comparison.tsv"
    resources:
        runtime=20,
        mem_mb=1500,
    params:
        cfd_shapes=list(config["shapes"]["cfd"]),
        sections=config["shapes"]["sections"],
        tank=config["tank"],
        fills=config["shapes"]["fills"],
        resolution=config["shapes"]["resolution"],
        viscosity=config["theory"]["viscosity"],
        vehicle=config["halfcar"]["vehicle"],
        road=config["shapes"]["road"],
        road_spec=config["roads"][config["shapes"]["road"]],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
    script:
        "../scripts/shapes_comparison.py"
