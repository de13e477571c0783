"""One coupled case (road, fill) with OpenFOAM in the loop: every iteration's motion, CFD loads, residuals.

Iteration 1 is the one-way check (CFD under the slosh-on half-car's motion); cases listed in
``coupled.two_way`` are iterated to the coupled solution (settings: ``coupled_study.case_coupling``).
Needs OpenFOAM; the default run never runs this.
"""

import json
import logging

import xarray as xr

from sloshride import runlog
from sloshride.cfd.case import settings_from_config
from sloshride.results import write_netcdf
from sloshride.stages import coupled_study as cs
from sloshride.tank import Tank
from sloshride.vehicle.halfcar import VehicleParameters

log = logging.getLogger(__name__)


def main(parameters: str, output: str, *, road: str, fill: float, p: dict) -> None:
    tank = Tank(**p["tank"])
    src = p["source"]
    liquid = cs.case_liquid(xr.open_dataset(parameters), tank=tank, fill=fill, method=src["method"],
                            allow_flagged=src["allow_flagged"], source=p["motion_source"])
    vehicle = VehicleParameters.from_config(p["vehicle"])
    on, u, t0 = cs.case_input(liquid, vehicle, road=road, road_spec=p["road_spec"], dt=p["dt"],
                              duration=p["duration"], window=p["window"], ramp=p["ramp"],
                              bump_duration=p["bump_duration"], fixed_liquid_inertia=p["fixed_liquid_inertia"])
    lift = cs.lift_off_time(on, u, p["dt"])
    key = cs.case_key(road, fill)
    settings = settings_from_config(dict(p["settings"]))
    fluid = cs.case_fluid(tank, fill, settings=settings, work_dir=p["work_dir"], case=key,
                          max_roll_angle=p["max_roll_angle"], foam_bashrc=p["foam_bashrc"], niceness=p["niceness"])
    coupling = p["coupling"]
    iterations = coupling["max_iterations"]
    log.info("%s: window start %.3f s, lift-off of the unilateral half-car %.3f s, %d iteration(s) at most",
             key, t0, lift, iterations)
    attrs = {"title": f"sloshride coupled CFD case {key}",
             "data_provenance": cs.CFD_NOTE.format(scale=settings.scale, cell_mm=1000 * settings.cell_size),
             "fill": fill, "road": road, "window_start": t0, "motion_source": p["motion_source"],
             "lift_off_time_unilateral": lift,
             "settings": json.dumps({k: v for k, v in p.items() if k != "road_spec"} | {"road_spec": p["road_spec"]},
                                    sort_keys=True, default=str)}
    ds = cs.run_timed_case(fluid, on, u, p["dt"], coupling=coupling, tolerance=p["tolerance"],
                           attrs=attrs)
    write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.output[0], road=snakemake.wildcards.road,  # noqa: F821
         fill=float(snakemake.wildcards.fill), p=dict(snakemake.params))  # noqa: F821
