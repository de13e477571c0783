# OpenFOAM interFoam stage (docs/model/cfd.md): writes a fresh copy of the openfoam dataset to
# config `cfd.output_dir` (default results/cfd/openfoam), for the section `cfd.section` (default: the tank). Only the `cfd` target needs OpenFOAM. No rule writes
# data/raw/openfoam: the committed dataset is a copy of this output, so the default run never re-runs CFD.


CFD_OUT = config["cfd"]["output_dir"]


rule cfd:
    input:
        expand(
            f"{CFD_OUT}/{{excitation}}/{{kind}}_{{fill}}.{{ext}}",
            excitation=cfd_excitations(),
            kind=["fill", "force"],
            fill=[f"{f:.3f}" for f in config["fills"]],
            ext="dat",
        ),
        expand(
            f"{CFD_OUT}/{{excitation}}/surface_{{fill}}.csv",
            excitation=cfd_excitations(),
            fill=[f"{f:.3f}" for f in config["fills"]],
        ),
        f"{CFD_OUT}/PROVENANCE.md",


rule cfd_run:
    output:
        moment=f"{CFD_OUT}/{{excitation}}/fill_{{fill}}.dat",
        force=f"{CFD_OUT}/{{excitation}}/force_{{fill}}.dat",
        surface=f"{CFD_OUT}/{{excitation}}/surface_{{fill}}.csv",
        checks="results/cfd_run/{excitation}/checks_{fill}.json",
    log:
        run="logs/cfd_run/{excitation}/fill_{fill}.log",
        solver="logs/cfd_run/{excitation}/fill_{fill}.openfoam.log",
    benchmark:
        "benchmarks/cfd_run/{excitation}/fill_{fill}.tsv"
    wildcard_constraints:
        excitation="step|harmonic",
        fill=r"\d\.\d{3}",
    threads: config["cfd"]["n_procs"]  # MPI ranks of interFoam (1: serial); SLURM: --cpus-per-task
    resources:
        runtime=config["cfd"]["runtime_min"],
        mem_mb=config["cfd"]["mem_mb"],
    params:
        tank=config["tank"],
        geometry=cfd_geometry(),
        excitation_params=lambda w: config["excitations"][w.excitation],
        settings=config["cfd"]["settings"],
        case_dir=lambda w: f"{config['cfd']['work_dir']}/{w.excitation}/fill_{w.fill}",
        foam_bashrc=config["cfd"]["foam_bashrc"],
        niceness=config["cfd"]["niceness"],
        n_procs=config["cfd"]["n_procs"],
    script:
        "../scripts/cfd_run.py"


rule cfd_provenance:
    input:
        checks=expand(
            "results/cfd_run/{excitation}/checks_{fill}.json",
            excitation=cfd_excitations(),
            fill=[f"{f:.3f}" for f in config["fills"]],
        ),
    output:
        f"{CFD_OUT}/PROVENANCE.md",
    log:
        "logs/cfd_provenance/cfd_provenance.log",
    params:
        section=cfd_tank(),
        stretch=cfd_geometry()["stretch"],
        gmsh="section" in cfd_geometry(),
        excitations={name: config["excitations"][name] for name in cfd_excitations()},
        settings=config["cfd"]["settings"],
    script:
        "../scripts/cfd_provenance.py"
