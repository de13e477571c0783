"""Write data/raw/openfoam/PROVENANCE.md from the per-case checks JSON files.

Input ``snakemake.input.checks`` (from rule cfd_run), output the Markdown
file; section, excitation and solver settings arrive through ``params``.
"""


import datetime
import json
import logging
from pathlib import Path

from sloshride.cfd.post import write_provenance

logger = logging.getLogger(__name__)


def main(*, checks: list[str], output: str, section: dict, stretch: list, gmsh: bool, excitations: dict,
         settings: dict) -> None:
    """Collect the case summaries and write the provenance file."""
    cases = [json.loads(Path(p).read_text()) for p in checks]
    date = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    write_provenance(output, cases, settings=dict(settings), tank=dict(section),
                     excitations={k: dict(v) for k, v in excitations.items()}, date=date, stretch=tuple(stretch),
                     gmsh=gmsh)
    logger.info("wrote %s for %d cases", output, len(cases))


if __name__ == "__main__":
    snakemake = globals()["snakemake"]  # injected by Snakemake's script directive
    logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    try:
        main(checks=list(snakemake.input.checks), output=snakemake.output[0],
             section=snakemake.params.section, stretch=snakemake.params.stretch,
             gmsh=bool(snakemake.params.gmsh),
             excitations=snakemake.params.excitations, settings=snakemake.params.settings)
    except Exception:
        logger.exception("cfd_provenance failed")
        raise
