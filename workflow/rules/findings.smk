# The findings: every number the README quotes, as named markdown blocks generated from the results.
# README.md and docs/findings.md quote these blocks; tests/test_findings.py checks they agree.


rule findings:
    input:
        halfcar=expand("results/halfcar/{source}_metrics.nc", source=config["halfcar"]["sources"]),
        parameters=f"results/parameters/{config['dataset']}.nc",
        theory="results/parameters/theory.nc",
        equivalent=f"results/validation/equivalent_{config['dataset']}.nc",
        bench=([f"results/validation/bench_{config['dataset']}.nc"] if has_surface_check(config["dataset"]) else []),
        drains=expand("results/drain/{scenario}.nc", scenario=config["drain"]["scenarios"]),
        moments=f"results/moments/{config['dataset']}.nc",
        road_histories=f"results/halfcar/{findings_road_source()}.nc",
        expected=([f"results/halfcar/{findings_road_source()}_expected.nc"] if has_iso_roads() else []),
        ensemble=([f"results/halfcar/{findings_road_source()}_ensemble.nc"] if has_iso_roads() else []),
        table3=(["data/paper/table3_coefficients.csv"] if paper_tank() else []),
        table4=(["results/parameters/paper_table4.nc"] if paper_tank() else []),
        coupled=(["results/coupled/ride_metrics.nc"] if "coupled" in config else []),
        resolution=coupled_resolution_file(),
        rollover=expand("results/rollover/{source}.nc", source=config["halfcar"]["sources"]),
        shapes="results/shapes/comparison.nc",
        rollover_cfd=rollover_cfd_outputs(),
        section_validation=[f"results/validation/equivalent_{n}.nc" for n in section_cfd_datasets()],
        section_bench=[f"results/validation/bench_{n}.nc" for n in section_cfd_datasets() if has_surface_check(n)],
    output:
        report(
            "results/summary/findings.md",
            caption="../report/findings.rst",
            category="Findings",
        ),
    log:
        "logs/findings.log",
    resources:
        runtime=5,
        mem_mb=500,
    params:
        dataset=config["dataset"],
        provenance=dataset_config(config["dataset"])["provenance"],
        sources=list(config["halfcar"]["sources"]),
        scenarios=list(config["drain"]["scenarios"]),
        method=findings_method(),
        thresholds=validation_thresholds(),
        road_source=findings_road_source(),
        roads=config["roads"],
        track_width=config["halfcar"]["vehicle"]["track_width"],
        coupled_sources=coupled_setting("sources"),
        agreement_roll_rms=coupled_setting("agreement_roll_rms"),
        agreement_peak_ltr=coupled_setting("agreement_peak_ltr"),
        coupled_tolerance=coupled_setting("tolerance"),
        rollover_fills=config["rollover"]["fills"],
        equivalent_tolerance=config["rollover"]["equivalent_tolerance"],
        section_datasets=section_cfd_datasets(),
    script:
        "../scripts/findings.py"
