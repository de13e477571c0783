"""Run one interFoam tank case and write its raw dataset files.

Outputs (``snakemake.output``): ``moment`` (fill_<F>.dat), ``force``
(force_<F>.dat), ``surface`` (surface_<F>.csv) in physical units, and
``checks`` (JSON: run statistics and exact-check numbers for PROVENANCE.md).
Settings arrive through ``snakemake.params`` (``geometry``: radius,
stretch, walls and, for a gmsh mesh, the section block,
`sloshride.cfd.case.geometry_from_tank`; ``n_procs``: MPI ranks of
interFoam, 1 = serial); the solver output (with ``decomposePar`` and
``reconstructPar`` when parallel) goes to ``log.solver``, this script's
messages to ``log.run``.
"""


import json
import logging
from pathlib import Path

from sloshride.cfd.case import CaseSpec, run_case, settings_from_config
from sloshride.cfd.post import run_summary, write_raw_dataset

logger = logging.getLogger(__name__)


def main(*, tank: dict, geometry: dict, fill: float, excitation: str, excitation_params: dict, settings: dict,
         case_dir: str, out_dir: str, checks: str, solver_log: str, foam_bashrc: str,
         niceness: int, n_procs: int) -> dict:
    """Build, run and post-process the case; write ``checks``; return its content."""
    spec = CaseSpec(radius=geometry["radius"], stretch=tuple(geometry["stretch"]),
                    walls=tuple(geometry.get("walls", ())), section=geometry.get("section"), length=tank["length"],
                    density=tank["density"], fill=fill, excitation=excitation,
                    excitation_params=dict(excitation_params), settings=settings_from_config(dict(settings)))
    logger.info("running %s fill %.3f in %s on %d MPI rank(s)", excitation, fill, case_dir, n_procs)
    wall = run_case(spec, case_dir, log=solver_log, foam_bashrc=foam_bashrc, niceness=niceness,
                    n_procs=n_procs)
    result = {"excitation": excitation, "fill": fill, "wall_time": wall, "n_procs": n_procs,
              **run_summary(solver_log, spec),
              **write_raw_dataset(case_dir, spec, out_dir, log=solver_log)}
    logger.info("checks: %s", result)
    Path(checks).parent.mkdir(parents=True, exist_ok=True)
    Path(checks).write_text(json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    snakemake = globals()["snakemake"]  # injected by Snakemake's script directive
    logging.basicConfig(filename=snakemake.log.run, level=logging.INFO,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    try:
        main(tank=snakemake.params.tank, geometry=snakemake.params.geometry, fill=float(snakemake.wildcards.fill),
             excitation=snakemake.wildcards.excitation,
             excitation_params=snakemake.params.excitation_params,
             settings=snakemake.params.settings, case_dir=snakemake.params.case_dir,
             out_dir=str(Path(snakemake.output.moment).parent), checks=snakemake.output.checks,
             solver_log=snakemake.log.solver, foam_bashrc=snakemake.params.foam_bashrc,
             niceness=int(snakemake.params.niceness), n_procs=int(snakemake.params.n_procs))
    except Exception:
        logger.exception("cfd_run failed")
        raise
