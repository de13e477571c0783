# Coupled CFD-vehicle reference (issue 17, docs/model/coupled.md): `snakemake -j2 coupled` needs OpenFOAM and
# writes the CFD histories to config `coupled.output_dir`. No rule writes data/raw/coupled: the committed copy
# is made by hand from this output after its checks pass, so the default run never runs OpenFOAM.


COUPLED_OUT = config["coupled"]["output_dir"]


rule coupled:
    input:
        expand(f"{COUPLED_OUT}/{{case}}.nc", case=coupled_cases()),
        f"{COUPLED_OUT}/exact_checks.json",
        f"{COUPLED_OUT}/resolution.json",
        f"{COUPLED_OUT}/PROVENANCE.md",


rule coupled_resolution:
    input:
        cases=expand(f"{COUPLED_OUT}/{{case}}.nc", case=coupled_resolution_cases(config["coupled"]["resolution"])),
        parameters=f"results/parameters/{config['coupled']['motion_source']}.nc",
    output:
        f"{COUPLED_OUT}/resolution.json",
    log:
        "logs/coupled/resolution.log",
    resources:
        runtime=config["coupled"]["runtime_min"],
        mem_mb=1500,
    params:
        names=coupled_resolution_cases(config["coupled"]["resolution"]),
        resolution=config["coupled"]["resolution"],
        tank=config["tank"],
        source=config["halfcar"]["sources"][config["coupled"]["motion_source"]],
        motion_source=config["coupled"]["motion_source"],
        vehicle=config["halfcar"]["vehicle"],
        dt=config["halfcar"]["dt"],
        settings=config["cfd"]["settings"],
        max_roll_angle=config["coupled"]["max_roll_angle"],
        work_dir=f"{config['coupled']['work_dir']}/resolution",
        foam_bashrc=config["cfd"]["foam_bashrc"],
        niceness=config["cfd"]["niceness"],
    script:
        "../scripts/coupled_resolution.py"


rule coupled_provenance:
    input:
        cases=expand(f"{COUPLED_OUT}/{{case}}.nc", case=coupled_cases()),
        checks=f"{COUPLED_OUT}/exact_checks.json",
        resolution=f"{COUPLED_OUT}/resolution.json",
    output:
        f"{COUPLED_OUT}/PROVENANCE.md",
    log:
        "logs/coupled/provenance.log",
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        names=coupled_cases(),
        work_dir=config["coupled"]["work_dir"],
        settings=config["cfd"]["settings"],
        coupled=config["coupled"],
        header={},
    script:
        "../scripts/coupled_provenance.py"


rule coupled_exact_checks:
    output:
        f"{COUPLED_OUT}/exact_checks.json",
    log:
        "logs/coupled/exact_checks.log",
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        tank=config["tank"],
        settings=config["cfd"]["settings"],
        work_dir=f"{config['coupled']['work_dir']}/exact_checks",
        foam_bashrc=config["cfd"]["foam_bashrc"],
        niceness=config["cfd"]["niceness"],
    script:
        "../scripts/coupled_exact_checks.py"


rule coupled_cfd_case:
    input:
        parameters=f"results/parameters/{config['coupled']['motion_source']}.nc",
    output:
        f"{COUPLED_OUT}/{{road}}/fill_{{fill}}.nc",
    log:
        "logs/coupled/{road}/fill_{fill}.log",
    benchmark:
        "benchmarks/coupled/{road}/fill_{fill}.tsv"
    wildcard_constraints:
        fill=r"\d\.\d{3}",
        road=r"[^/]+",
    resources:
        runtime=config["coupled"]["runtime_min"],
        mem_mb=1500,
    params:
        tank=config["tank"],
        source=config["halfcar"]["sources"][config["coupled"]["motion_source"]],
        motion_source=config["coupled"]["motion_source"],
        vehicle=config["halfcar"]["vehicle"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        dt=config["halfcar"]["dt"],
        duration=config["halfcar"]["duration"],
        road_spec=lambda w: config["roads"][w.road],
        window=config["coupled"]["window"],
        ramp=config["coupled"]["ramp"],
        bump_duration=config["coupled"]["bump_duration"],
        coupling=lambda w: coupled_case_coupling(config["coupled"], coupled_case_key(w.road, float(w.fill))),
        tolerance=config["coupled"]["tolerance"],
        max_roll_angle=config["coupled"]["max_roll_angle"],
        settings=config["cfd"]["settings"],
        work_dir=config["coupled"]["work_dir"],
        foam_bashrc=config["cfd"]["foam_bashrc"],
        niceness=config["cfd"]["niceness"],
    script:
        "../scripts/coupled_cfd_case.py"


# CFD check of the dynamic rollover threshold (issue 23; sloshride.stages.rollover_cfd): `snakemake -j2
# coupled_rollover` needs OpenFOAM and writes under `coupled.output_dir`/rollover; the committed copy in
# `coupled.rollover.data_dir` is made by hand after its checks pass.
ROLLOVER_CFD = config["coupled"]["rollover"]


rule coupled_rollover:
    input:
        rollover_cfd_cases(f"{COUPLED_OUT}/rollover"),
        f"{COUPLED_OUT}/rollover/PROVENANCE.md",


rule coupled_rollover_provenance:
    input:
        cases=rollover_cfd_cases(f"{COUPLED_OUT}/rollover"),
        checks=f"{config['coupled']['data_dir']}/exact_checks.json",
    output:
        f"{COUPLED_OUT}/rollover/PROVENANCE.md",
    log:
        "logs/coupled/rollover/provenance.log",
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        names=[rollover_cfd_case_key(ROLLOVER_CFD["manoeuvre"], f) for f in ROLLOVER_CFD["fills"]],
        work_dir=f"{config['coupled']['work_dir']}/rollover",
        settings=config["cfd"]["settings"],
        coupled=config["coupled"],
        header={
            "data_dir": ROLLOVER_CFD["data_dir"],
            "target": "coupled_rollover",
            "files": ROLLOVER_CFD_FILES,
            "method": 'docs/model/rollover.md, "CFD check of the dynamic threshold"',
            "output_dir": f"{COUPLED_OUT}/rollover",
        },
    script:
        "../scripts/coupled_provenance.py"


rule coupled_rollover_case:
    input:
        parameters=f"results/parameters/{ROLLOVER_CFD['source']}.nc",
        thresholds=f"results/rollover/{ROLLOVER_CFD['source']}.nc",
    output:
        f"{COUPLED_OUT}/rollover/{{manoeuvre}}/fill_{{fill}}.nc",
    log:
        "logs/coupled/rollover/{manoeuvre}/fill_{fill}.log",
    benchmark:
        "benchmarks/coupled/rollover/{manoeuvre}/fill_{fill}.tsv"
    wildcard_constraints:
        fill=r"\d\.\d{3}",
        manoeuvre=r"[^/]+",
    resources:
        runtime=config["coupled"]["runtime_min"],
        mem_mb=1500,
    params:
        tank=config["tank"],
        source=config["halfcar"]["sources"][ROLLOVER_CFD["source"]],
        source_name=ROLLOVER_CFD["source"],
        manoeuvre=lambda w: w.manoeuvre,
        manoeuvre_spec=lambda w: config["manoeuvres"][w.manoeuvre],
        rollover=config["rollover"],
        vehicle=config["halfcar"]["vehicle"],
        fixed_liquid_inertia=config["halfcar"]["fixed_liquid_inertia"],
        coupling=lambda w: coupled_case_coupling(
            {**config["coupled"], "two_way": ROLLOVER_CFD["two_way"]}, f"{w.manoeuvre}/fill_{w.fill}"
        ),
        tolerance=config["coupled"]["tolerance"],
        max_roll_angle=config["coupled"]["max_roll_angle"],
        settings=config["cfd"]["settings"],
        work_dir=f"{config['coupled']['work_dir']}/rollover",
        foam_bashrc=config["cfd"]["foam_bashrc"],
        niceness=config["cfd"]["niceness"],
    script:
        "../scripts/coupled_rollover_case.py"
