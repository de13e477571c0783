"""One CFD case of the rollover check (manoeuvre, fill): every iteration's motion, CFD loads, residuals.

The manoeuvre at the frozen liquid's dynamic threshold amplitude (results/rollover/<source>.nc); iteration 1
is the one-way check, cases in ``coupled.rollover.two_way`` are iterated to the coupled solution
(sloshride.stages.rollover_cfd). Needs OpenFOAM; the default run never runs this.
"""

import json
import logging

import xarray as xr

from sloshride import runlog
from sloshride.cfd.case import settings_from_config
from sloshride.results import write_netcdf
from sloshride.stages import coupled_study as cs
from sloshride.stages import rollover_cfd as rc
from sloshride.tank import Tank
from sloshride.vehicle.halfcar import VehicleParameters

log = logging.getLogger(__name__)


def main(parameters: str, thresholds: str, output: str, *, fill: float, p: dict) -> None:
    tank = Tank(**p["tank"])
    src = p["source"]
    name, spec = p["manoeuvre"], p["manoeuvre_spec"]
    rc.check_manoeuvre(name, spec)
    amplitude = rc.rigid_amplitude(xr.open_dataset(thresholds), name, fill)
    liquid = cs.case_liquid(xr.open_dataset(parameters), tank=tank, fill=fill, method=src["method"],
                            allow_flagged=src["allow_flagged"], source=p["source_name"])
    vehicle = VehicleParameters.from_config(p["vehicle"])
    dt = p["rollover"]["dt"]
    on, u = rc.case_input(liquid, vehicle, spec, amplitude=amplitude, settle=p["rollover"]["settle"], dt=dt,
                          fixed_liquid_inertia=p["fixed_liquid_inertia"])
    lift = cs.lift_off_time(on, u, dt)
    key = rc.case_key(name, fill)
    settings = settings_from_config(dict(p["settings"]))
    fluid = cs.case_fluid(tank, fill, settings=settings, work_dir=p["work_dir"], case=key,
                          max_roll_angle=p["max_roll_angle"], foam_bashrc=p["foam_bashrc"], niceness=p["niceness"])
    coupling = p["coupling"]
    log.info("%s: amplitude %.6g g, lift-off of the unilateral half-car %.3f s, %d iteration(s) at most",
             key, amplitude, lift, coupling["max_iterations"])
    attrs = {"title": f"sloshride rollover CFD case {key}",
             "data_provenance": cs.CFD_NOTE.format(scale=settings.scale, cell_mm=1000 * settings.cell_size),
             "fill": fill, "manoeuvre": name, "amplitude": amplitude, "motion_source": p["source_name"],
             "lift_off_time_unilateral": lift,
             "settings": json.dumps(p, sort_keys=True, default=str)}
    ds = cs.run_timed_case(fluid, on, u, dt, coupling=coupling, tolerance=p["tolerance"],
                           attrs=attrs, sloshing_reference=rc.SLOSHING_REFERENCE)
    write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.input.thresholds, snakemake.output[0],  # noqa: F821
         fill=float(snakemake.wildcards.fill), p=dict(snakemake.params))  # noqa: F821
