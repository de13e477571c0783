"""Equivalent model (every method) vs the dataset's moments: results/validation/equivalent_<dataset>.nc (the tank
with the dataset's own section, if it names one)."""

import xarray as xr

from sloshride import results, runlog
from sloshride.stages import validation_equivalent
from sloshride.tank import Tank


def main(parameters: str, sources: list[str], output: str, *, name: str, source_names: list[str],
         moment_files: dict, dataset: dict, fills: list[float], specs: dict, settings: dict, tank: dict) -> None:
    files = {parameters: xr.open_dataset(parameters)}
    files.update({p: xr.open_dataset(p) for s, p in zip(source_names, sources) if s != name})
    sets = validation_equivalent.parameter_sets(files, fills, Tank(**tank))
    # results/moments files (rules collect_moments, collect_excitation_moments): the fit's reader and time grid
    data = {exc: xr.open_dataset(moment_files[exc]) if exc in moment_files else None for exc in specs}
    attrs = results.provenance(dataset=name, dataset_config=dataset, stage="validation (equivalent model)",
                               settings={"equivalent": settings, "sources": [name, *source_names]})
    ds = validation_equivalent.equivalent_dataset(sets, data, specs, fills, dt=settings["dt"],
                                                  end_time=settings["end_time"], attrs=attrs)
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    p = snakemake.params  # noqa: F821
    main(snakemake.input.parameters, list(snakemake.input.sources), snakemake.output[0],  # noqa: F821
         name=snakemake.wildcards.dataset, source_names=p.source_names, moment_files=p.moment_files,  # noqa: F821
         dataset=p.dataset, fills=p.fills, specs=p.specs, settings={"dt": p.dt, "end_time": p.end_time}, tank=p.tank)
