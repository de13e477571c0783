"""PROVENANCE.md of coupled CFD histories, road or rollover cases (run statistics from the scratch case folders)."""

import datetime
import json
from pathlib import Path

import xarray as xr

from sloshride import runlog
from sloshride.coupling.fluids import run_statistics
from sloshride.stages.coupled_provenance import write_provenance


def main(cases: list[str], checks: str, resolution: str | None, output: str, *, names: list[str], work_dir: str,
         settings: dict, coupled: dict, header: dict) -> None:
    data = {name: xr.load_dataset(path) for name, path in zip(names, cases)}
    runs = {}
    for name, ds in data.items():
        runs[name] = [run_statistics(Path(work_dir) / name / f"iter_{k:02d}",
                                     Path(work_dir) / name / f"iter_{k:02d}.log", scale=settings["scale"])
                      for k in ds.iteration.values]
    date = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    write_provenance(output, data, runs, json.loads(Path(checks).read_text()), settings=settings,
                     coupled=coupled, date=date,
                     resolution=json.loads(Path(resolution).read_text()) if resolution else [], **header)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    p = snakemake.params  # noqa: F821
    main(list(snakemake.input.cases), snakemake.input.checks, snakemake.input.get("resolution"),  # noqa: F821
         snakemake.output[0], names=p.names, work_dir=p.work_dir, settings=p.settings, coupled=p.coupled,  # noqa: F821
         header=p.header)
