# Roll stability: parameter sources -> quasi-static thresholds (fill x liquid model) and dynamic thresholds
# (manoeuvre x fill x slosh) -> figures. docs/model/rollover.md.


rule rollover:
    input:
        parameters="results/parameters/{source}.nc",
    output:
        thresholds="results/rollover/{source}.nc",
        histories="results/rollover/{source}_histories.nc",
    log:
        "logs/rollover/{source}.log",
    benchmark:
        "benchmarks/rollover/{source}.tsv"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        source=lambda w: halfcar_source(w.source),
        settings=config["rollover"],
        manoeuvres=config["manoeuvres"],
        static_fills=theory_fills(),
        vehicle=config["halfcar"]["vehicle"],
        gravity_roll_stiffness=config["halfcar"]["gravity_roll_stiffness"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        tank=config["tank"],
        roads=manoeuvre_roads(),
    script:
        "../scripts/rollover.py"


rule plot_rollover:
    input:
        thresholds=rules.rollover.output.thresholds,
        histories=rules.rollover.output.histories,
    output:
        static=report(
            "results/rollover/{source}/threshold_vs_fill.png",
            caption="../report/rollover_static.rst",
            category="Roll stability",
            subcategory="{source}",
        ),
        dynamic=report(
            "results/rollover/{source}/dynamic_vs_fill.png",
            caption="../report/rollover_dynamic.rst",
            category="Roll stability",
            subcategory="{source}",
        ),
        histories=report(
            "results/rollover/{source}/histories_at_threshold.png",
            caption="../report/rollover_histories.rst",
            category="Roll stability",
            subcategory="{source}",
        ),
    log:
        "logs/plot_rollover/{source}.log",
    resources:
        runtime=5,
        mem_mb=1000,
    script:
        "../scripts/plot_rollover.py"
