"""Exact checks of the OpenFOAM motion case (sloshride.stages.coupled_checks) as JSON numbers for PROVENANCE.md."""

import json

from sloshride import runlog
from sloshride.cfd.case import settings_from_config
from sloshride.stages.coupled_checks import run_all
from sloshride.tank import Tank


def main(output: str, *, tank: dict, settings: dict, work_dir: str, foam_bashrc: str, niceness: int) -> None:
    res = run_all(Tank(**tank), work_dir, settings_from_config(dict(settings)), foam_bashrc=foam_bashrc,
                  niceness=niceness)
    with open(output, "w") as f:
        json.dump(res, f, indent=1)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    p = snakemake.params  # noqa: F821
    main(snakemake.output[0], tank=p.tank, settings=p.settings, work_dir=p.work_dir,  # noqa: F821
         foam_bashrc=p.foam_bashrc, niceness=p.niceness)
