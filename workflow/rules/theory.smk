# Linear sloshing theory: modes over fill, the `theory` parameter source, and figures against the fits.


rule theory_modes:
    output:
        "results/theory/modes.nc",
    log:
        "logs/theory_modes/modes.log",
    benchmark:
        "benchmarks/theory_modes/modes.tsv"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        fills=theory_fills(),
        n_modes=config["theory"]["n_modes"],
        resolution=config["theory"]["resolution"],
        viscosity=config["theory"]["viscosity"],
        section_resolution=section_resolution(config["tank"]),
        tank=config["tank"],
    script:
        "../scripts/theory_modes.py"


rule theory_parameters:
    output:
        "results/parameters/theory.nc",
    log:
        "logs/theory_parameters/theory.log",
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        fills=theory_fills(),
        resolution=config["theory"]["resolution"],
        viscosity=config["theory"]["viscosity"],
        section_resolution=section_resolution(config["tank"]),
        tank=config["tank"],
    script:
        "../scripts/theory_parameters.py"


# The linear theory of each section a dataset names (datasets.<name>.section), the reference its moments are
# validated against (validation_sources): the section scaled as in the shape comparison.
rule section_theory_parameters:
    output:
        "results/parameters/theory_{section}.nc",
    log:
        "logs/theory_parameters/theory_{section}.log",
    wildcard_constraints:
        section="|".join(dataset_sections()) or "no-section",
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        fills=theory_fills(),
        resolution=config["theory"]["resolution"],
        viscosity=config["theory"]["viscosity"],
        section_resolution=config["shapes"]["resolution"],
        tank=lambda w: section_tank(w.section),
    script:
        "../scripts/theory_parameters.py"


rule plot_theory:
    input:
        modes=rules.theory_modes.output[0],
        table3=(["data/paper/table3_coefficients.csv"] if paper_tank() else []),
        parameters=[f"results/parameters/{config['dataset']}.nc"]
        + (["results/parameters/paper_table4.nc"] if paper_tank() else []),
    output:
        frequency=report(
            "results/theory/frequency_vs_fill.png", caption="../report/theory_frequency.rst", category="Theory"
        ),
        mass=report("results/theory/mass_vs_fill.png", caption="../report/theory_mass.rst", category="Theory"),
        shapes=report("results/theory/surface_shapes.png", caption="../report/theory_shapes.rst", category="Theory"),
    log:
        "logs/plot_theory/theory.log",
    resources:
        runtime=5,
        mem_mb=1000,
    script:
        "../scripts/plot_theory.py"
