"""Spectral fill x speed map of one parameter source on the first ISO 8608 road (random-vibration theory)."""

import numpy as np
import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import spectral as plots
from sloshride.stages import expected, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

#: The halfcar config keys this job reads (rule expected_map passes each as its own param).
SETTINGS = ("gravity_roll_stiffness", "fixed_liquid_inertia", "vehicle", "expected_map")


def main(parameters: str, output: str, figure: str, *, name: str, source: dict, settings: dict, roads: dict,
         tank: dict) -> None:
    tank_, params, grid = Tank(**tank), xr.open_dataset(parameters), settings["expected_map"]
    fills = expected.map_fills(params, method=source["method"], step=grid["fill_step"],
                               allow_flagged=source["allow_flagged"])
    p = ride.select_parameters(params, method=source["method"], fills=fills, tank=tank_,
                               allow_flagged=source["allow_flagged"], source=name)
    road_name, spec = next(iter(expected.iso_roads(roads).items()))
    attrs = dict(params.attrs, stage="halfcar_expected_map", parameter_source=f"{name} ({source['method']})",
                 road_name=road_name, settings=results.json_attr({"halfcar": settings, "roads": roads}))
    ds = expected.speed_map(p, tank=tank_, vehicle=halfcar.VehicleParameters.from_config(settings["vehicle"]),
                            road_class=spec["class"], coherence=spec["coherence"],
                            speeds=np.linspace(grid["speed_start"], grid["speed_stop"], grid["speed_count"]),
                            gravity_roll_stiffness=settings["gravity_roll_stiffness"],
                            fixed_liquid_inertia=settings["fixed_liquid_inertia"], attrs=attrs)
    results.write_netcdf(ds, output)
    plots.speed_fill_map(ds).savefig(figure, dpi=120)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.output.map, snakemake.output.figure,  # noqa: F821
         name=snakemake.wildcards.source, source=snakemake.params.source,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS}, roads=snakemake.params.roads,  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821
