"""Coupled reference, default run: read the committed CFD histories (never OpenFOAM) -> ride.nc, metrics, figures."""

import xarray as xr

from sloshride import runlog
from sloshride.plotting import coupled as plots
from sloshride.results import write_netcdf
from sloshride.stages import coupled_study as cs
from sloshride.tank import Tank
from sloshride.vehicle.halfcar import VehicleParameters


def main(inp, out, *, p: dict) -> None:
    tank = Tank(**p["tank"])
    cases = {}
    for path in inp.cases:
        ds = xr.load_dataset(path)
        cases[(float(ds.attrs["fill"]), str(ds.attrs["road"]))] = ds
    params = {src: xr.open_dataset(path) for src, path in zip(p["sources"], inp.parameters)}
    liquids = cs.case_liquids(params, p["halfcar_sources"], tank=tank, fills=sorted({f for f, _ in cases}))
    ride, metrics = cs.coupled_stage(cases, VehicleParameters.from_config(p["vehicle"]), liquids, dt=p["dt"], g=p["g"],
                                     settings=p, fixed_liquid_inertia=p["fixed_liquid_inertia"])
    write_netcdf(ride, out.ride)
    write_netcdf(metrics, out.metrics)
    for road, fig in zip(p["roads"], out.histories):
        plots.histories(ride, road=road).savefig(fig, dpi=110)
    plots.errors_against_fill(metrics, reference="one_way_cfd").savefig(out.errors_one_way, dpi=110)
    plots.errors_against_fill(metrics, reference="coupled_cfd").savefig(out.errors_coupled, dpi=110)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input, snakemake.output, p=dict(snakemake.params))  # noqa: F821
