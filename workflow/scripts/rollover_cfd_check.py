"""Rollover CFD check, default run: the committed CFD cases (never OpenFOAM) -> cfd_check.nc and its figure."""

import xarray as xr

from sloshride import runlog
from sloshride.plotting import rollover as plots
from sloshride.results import write_netcdf
from sloshride.stages import coupled_study as cs
from sloshride.stages import rollover_cfd as rc
from sloshride.tank import Tank
from sloshride.vehicle.halfcar import VehicleParameters


def main(inp, out, *, p: dict) -> None:
    cases = {float(ds.attrs["fill"]): ds for ds in (xr.load_dataset(path) for path in inp.cases)}
    params = {src: xr.open_dataset(path) for src, path in zip(p["sources"], inp.parameters)}
    liquids = cs.case_liquids(params, p["halfcar_sources"], tank=Tank(**p["tank"]), fills=sorted(cases))
    ds = rc.check_dataset(cases, VehicleParameters.from_config(p["vehicle"]), liquids, manoeuvre=p["manoeuvre"],
                          source=p["source"], dt=p["dt"], g=p["g"], settings=p,
                          fixed_liquid_inertia=p["fixed_liquid_inertia"])
    write_netcdf(ds, out.check)
    plots.cfd_check(ds, sources=tuple(p["sources"])).savefig(out.figure, dpi=110)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input, snakemake.output, p=dict(snakemake.params))  # noqa: F821
