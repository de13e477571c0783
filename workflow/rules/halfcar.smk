# Half-car ride stage: parameter sources -> (fill, road, slosh, time) histories -> metrics -> figures.


rule table4_parameters:
    input:
        table4="data/paper/table4_equivalent.csv",
    output:
        "results/parameters/paper_table4.nc",
    log:
        "logs/table4_parameters/paper_table4.log",
    resources:
        runtime=5,
        mem_mb=500,
    params:
        tank=config["tank"],
    script:
        "../scripts/table4_parameters.py"


rule simulate_halfcar:
    input:
        parameters="results/parameters/{source}.nc",
    output:
        histories="results/halfcar/{source}.nc",
        metrics="results/halfcar/{source}_metrics.nc",
        figure=report(
            "results/halfcar/{source}/metrics_against_fill.png",
            caption="../report/halfcar_metrics.rst",
            category="Half-car",
            subcategory="{source}",
        ),
    log:
        "logs/simulate_halfcar/{source}.log",
    benchmark:
        "benchmarks/simulate_halfcar/{source}.tsv"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        source=lambda w: halfcar_source(w.source),
        fills=config["halfcar"]["fills"],
        duration=config["halfcar"]["duration"],
        dt=config["halfcar"]["dt"],
        hold=config["halfcar"]["hold"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        tyre_contact=config["halfcar"]["tyre_contact"],
        settle_band=config["halfcar"]["settle_band"],
        vehicle=config["halfcar"]["vehicle"],
        roads=config["roads"],
        tank=config["tank"],
    script:
        "../scripts/simulate_halfcar.py"


rule plot_halfcar_road:
    input:
        histories=rules.simulate_halfcar.output.histories,
    output:
        slosh=report(
            "results/halfcar/{source}/slosh_{road}.png",
            caption="../report/halfcar_slosh.rst",
            category="Half-car",
            subcategory="{source}",
        ),
        fills=report(
            "results/halfcar/{source}/fills_{road}.png",
            caption="../report/halfcar_fills.rst",
            category="Half-car",
            subcategory="{source}",
        ),
    log:
        "logs/plot_halfcar_road/{source}/{road}.log",
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        figure_fill=config["halfcar"]["figure_fill"],
    script:
        "../scripts/plot_halfcar_road.py"


rule expected_halfcar:
    input:
        parameters="results/parameters/{source}.nc",
    output:
        expected="results/halfcar/{source}_expected.nc",
        curves="results/halfcar/{source}_expected_curves.nc",
        curves_figure=report(
            "results/halfcar/{source}/expected_slosh_change.png",
            caption="../report/halfcar_expected_curves.rst",
            category="Half-car",
            subcategory="{source}",
        ),
        psd_figure=report(
            "results/halfcar/{source}/expected_roll_psd.png",
            caption="../report/halfcar_expected_psd.rst",
            category="Half-car",
            subcategory="{source}",
        ),
    log:
        "logs/expected_halfcar/{source}.log",
    benchmark:
        "benchmarks/expected_halfcar/{source}.tsv"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        source=lambda w: halfcar_source(w.source),
        fills=config["halfcar"]["fills"],
        record_duration=config["halfcar"]["ensemble"]["duration"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        vehicle=config["halfcar"]["vehicle"],
        expected_speeds=config["halfcar"]["expected"]["speeds"],
        roads=config["roads"],
        tank=config["tank"],
        grid_fills=theory_fills(),
    script:
        "../scripts/expected_halfcar.py"


rule ensemble_batch:
    input:
        parameters="results/parameters/{source}.nc",
    output:
        "results/halfcar/ensemble/{source}/batch_{batch}.nc",
    log:
        "logs/ensemble_batch/{source}/batch_{batch}.log",
    benchmark:
        "benchmarks/ensemble_batch/{source}/batch_{batch}.tsv"
    wildcard_constraints:
        batch=r"\d+",
    resources:
        runtime=ensemble_batch_runtime,
        mem_mb=3000,
    params:
        source=lambda w: halfcar_source(w.source),
        fills=config["halfcar"]["fills"],
        vehicle=config["halfcar"]["vehicle"],
        hold=config["halfcar"]["hold"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        tyre_contact=config["halfcar"]["tyre_contact"],
        settle_band=config["halfcar"]["settle_band"],
        ensemble=config["halfcar"]["ensemble"],
        roads=config["roads"],
        tank=config["tank"],
    script:
        "../scripts/ensemble_batch.py"


rule ensemble_gather:
    input:
        batches=lambda w: [
            f"results/halfcar/ensemble/{w.source}/batch_{b}.nc"
            for b in range(config["halfcar"]["ensemble"]["batches"])
        ],
        parameters="results/parameters/{source}.nc",
    output:
        "results/halfcar/{source}_ensemble.nc",
    log:
        "logs/ensemble_gather/{source}.log",
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        ensemble=config["halfcar"]["ensemble"],
        tyre_contact=config["halfcar"]["tyre_contact"],
    script:
        "../scripts/ensemble_gather.py"


rule expected_map:
    input:
        parameters="results/parameters/{source}.nc",
    output:
        map="results/halfcar/{source}_expected_map.nc",
        figure=report(
            "results/halfcar/{source}/expected_map.png",
            caption="../report/halfcar_expected_map.rst",
            category="Half-car",
            subcategory="{source}",
        ),
    log:
        "logs/expected_map/{source}.log",
    benchmark:
        "benchmarks/expected_map/{source}.tsv"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        source=lambda w: halfcar_source(w.source),
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        vehicle=config["halfcar"]["vehicle"],
        expected_map=config["halfcar"]["expected"]["map"],
        roads=config["roads"],
        tank=config["tank"],
    script:
        "../scripts/expected_map.py"
