# sloshride: liquid slosh in a horizontal cylindrical tank -> equivalent model -> half-car ride and roll.
# `snakemake -j2` runs every stage on the dataset named by `dataset:` in config.yaml.


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/extraction.smk"
include: "workflow/rules/theory.smk"
include: "workflow/rules/halfcar.smk"
include: "workflow/rules/drain.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/findings.smk"
include: "workflow/rules/rollover.smk"
include: "workflow/rules/shapes.smk"


# The coupled CFD-vehicle reference exists only with a `coupled:` block; its CFD target also needs `cfd:`.
if "coupled" in config:

    include: "workflow/rules/coupled.smk"


# The OpenFOAM stage (`snakemake -j2 cfd`) exists only with a `cfd:` block in the config.
if "cfd" in config:

    include: "workflow/rules/cfd.smk"

    if "coupled" in config:

        include: "workflow/rules/coupled_cfd.smk"


rule all:
    default_target: True
    input:
        get_final_outputs()
        + get_validation_outputs()
        + ["results/summary/findings.md"]
        + get_rollover_outputs()
        + ["results/shapes/comparison.nc", "results/shapes/comparison.png"]
        + (coupled_outputs() if "coupled" in config else []),
